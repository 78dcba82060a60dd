//! Mattiasson's elastica cantilever (a published table, `tests/data/mattiasson.csv`) against
//! the discrete model of two laws at `L/H = 1000`, traced by load stepping (Newton from the
//! previous state, `F L^2/EI` in steps of 0.1 from the unloaded state, so that the tabulated
//! loads are reached exactly).
//!
//! Tolerance: the table prints 5 decimals, so half a unit, `0.5e-5`, plus the model's own
//! error. The model is not the inextensible elastica: at slenderness `s = L/H` its tip
//! displacements differ by the shear compliance `F/GA = alpha/(3 s^2)`, the extension
//! `F/EA = alpha/(12 s^2)` (`EA = 4 mu B H`, `GA = mu B H`, `EI = mu B H^3/3`) and, for the
//! paper's law, the thickness terms `O((kappa H)^2)`; we bound the sum by `alpha/(2 s^2)`
//! (`5e-6` at `alpha = 10`; measured vs the exact elastica: at most 4.3e-6 for `timoshenko`,
//! `linear` 1.3e-6; 32 and 64 cubic elements agree to 1e-10). `L/H = 1000` is the largest
//! slenderness where Newton's relative residual test (1e-10) is still reachable in double
//! precision from the unloaded state (at 3000 it is not).

use softbeam_bifurcation::continuation::measures;
use softbeam_incremental::{solve, Discretisation, NewtonOptions, Resolution, Scene, Stats};
use softbeam_model::LawKind;
use softbeam_tests::read;

/// Printed to 5 decimals.
const HALF_UNIT: f64 = 0.5e-5;

fn cantilever(law: LawKind, s: f64) -> Discretisation {
    Discretisation::new(&Scene::tip_loaded_cantilever(
        law,
        s,
        Resolution {
            elements: 32,
            order: 3,
        },
    ))
    .expect("valid scene")
}

#[test]
fn discrete_cantilever_reproduces_mattiasson_table() {
    let rows = read("mattiasson.csv");
    assert_eq!(rows.len(), 4);
    let s = 1000.0;
    for law in [LawKind::Timoshenko, LawKind::Linear] {
        let d = cantilever(law, s);
        let mut u = vec![0.0; d.ndof()];
        let mut st = Stats::default();
        let mut checked = 0;
        for i in 1..=100 {
            let alpha = 0.1 * i as f64;
            // F L^2 / EI = 3 s^2 p (p = F / (mu B H)).
            let p = alpha / (3.0 * s * s);
            u = solve(&d, &u, p, &NewtonOptions::default(), &mut st)
                .unwrap_or_else(|e| panic!("{law}: Newton at F L^2/EI = {alpha}: {e}"))
                .u;
            let Some(row) = rows
                .iter()
                .find(|r| r["alpha"].is_some_and(|a| (a - alpha).abs() < 1e-9))
            else {
                continue;
            };
            let m = measures(&d, &u);
            // Mattiasson: horizontal displacement towards the clamp and deflection in the
            // load direction, both positive; the model's tip_x, tip_y are signed.
            let tol = HALF_UNIT + alpha / (2.0 * s * s);
            for (got, col) in [(-m.tip_x, "u_over_l"), (-m.tip_y, "v_over_l")] {
                let want = row[col].expect("number");
                assert!(
                    (got - want).abs() < tol,
                    "{law} F L^2/EI = {alpha}: {col} {got:.7} vs Mattiasson {want} (tol {tol:.1e})"
                );
            }
            checked += 1;
        }
        assert_eq!(checked, rows.len(), "{law}: every row reached");
    }
}
