//! The `consistent` law (issue 11) through the discrete route: the finite-element critical
//! loads of the straight column (nonlinear fundamental path + stability index, as for every
//! law) against the law's closed form (`analytic::buckling::closed_form`, docs/consistent.md
//! Sec. 5). The law is local (a `SectionLaw`), so the existing shear-deformable elements apply;
//! the check is that its closed form and its discretisation agree, with the elements' order.

use softbeam_bifurcation::continuation::*;
use softbeam_bifurcation::critical::{critical_points, CriticalKind, CriticalOptions};
use softbeam_incremental::*;
use softbeam_model::analytic::buckling::{closed_form, Support as Bc};
use softbeam_model::LawKind;

#[test]
fn discrete_critical_loads_converge_to_the_closed_form() {
    // Quadratic elements: the critical load converges like h^4 (measured ratio 16 per mesh
    // halving for the Timoshenko law in continuation_robustness). Cases: pinned L/H = 4 and 10,
    // clamped L/H = 6 (modes 1 symmetric and 2 antisymmetric), cantilever L/H = 3.
    let cases = [
        (ColumnSupports::Pinned, Bc::Pinned, 4.0, 2),
        (ColumnSupports::Pinned, Bc::Pinned, 10.0, 1),
        (ColumnSupports::Clamped, Bc::Clamped, 6.0, 2),
        (ColumnSupports::Cantilever, Bc::Cantilever, 3.0, 1),
    ];
    for (sup, bc, s, count) in cases {
        let mut errs = Vec::new();
        for ne in [16, 32] {
            let d = Discretisation::new(&Scene::column(
                LawKind::Consistent,
                s,
                sup,
                Resolution {
                    elements: ne,
                    order: 2,
                },
            ))
            .unwrap();
            let r = critical_points(&d, count, &CriticalOptions::default()).unwrap();
            assert_eq!(r.points.len(), count);
            let mut e = Vec::new();
            for (i, c) in r.points.iter().enumerate() {
                assert_eq!(c.kind, CriticalKind::Bifurcation);
                let cf = closed_form(LawKind::Consistent, bc, s, i as u32 + 1)
                    .unwrap()
                    .load;
                e.push(c.p / cf - 1.0);
            }
            println!("{bc} L/H = {s}, {ne} elements: relative errors {e:?}");
            errs.push(e);
        }
        for (i, (e16, e32)) in errs[0].iter().zip(&errs[1]).enumerate() {
            assert!(e32.abs() < 5e-5, "{bc} {s} mode {}: {e32:e}", i + 1);
            let rate = (e16 / e32).abs().log2();
            assert!(rate > 3.5, "{bc} {s} mode {}: order {rate}", i + 1);
        }
    }
}

fn cantilever(law: LawKind, s: f64, ne: usize) -> Discretisation {
    Discretisation::new(&Scene::tip_loaded_cantilever(
        law,
        s,
        Resolution {
            elements: ne,
            order: 2,
        },
    ))
    .unwrap()
}

/// Tip measures at `F L^2/EI = alpha`: continuation to it, then Newton from the last point.
fn tip(law: LawKind, s: f64, alpha: f64) -> Measures {
    let d = cantilever(law, s, 32);
    let opts = ContinuationOptions {
        ds0: 0.1,
        ds_max: 0.5,
        max_points: 400,
        p_max: alpha / (3.0 * s * s),
        ..Default::default()
    };
    let br = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
        .unwrap()
        .run();
    let from = br
        .points
        .iter()
        .rev()
        .find(|pt| load_ei(&d, pt.p) <= alpha)
        .unwrap();
    let mut st = Stats::default();
    let eq = solve(
        &d,
        &from.u,
        alpha / (3.0 * s * s),
        &NewtonOptions::default(),
        &mut st,
    )
    .unwrap();
    measures(&d, &eq.u)
}

#[test]
fn bonded_cantilever_against_the_plane_strain_strip() {
    // Reference: the independent 2-D computation quoted in issue 11 (NGSolve, Scott-Vogelius
    // P3, bonded root, uniform dead shear traction on the free face, midline tip point), at
    // L/H = 20, F L^2/EI = 10: u/L = -0.554878, v/L = -0.814137, end rotation -1.430745
    // (two meshes agree to 4e-6). The consistent law has no model of the bonded root's
    // boundary layer (docs/consistent.md Sec. 6), which stiffens the strip by about
    // 0.15 H/L = 0.75 % in small-load tip deflection at L/H = 20: so the law is expected
    // *more flexible* than the strip by O(H/L), not within O(H^2/L^2). We assert that it is
    // too flexible, by less than 1.2 % in v/L (the bound 0.15 H/L at small load plus margin
    // for the nonlinear regime), and print every law's error for the docs.
    let (u_ref, v_ref, r_ref) = (-0.554878, -0.814137, -1.430745);
    for law in [
        LawKind::Consistent,
        LawKind::TimoshenkoExact,
        LawKind::Timoshenko,
        LawKind::Linear,
    ] {
        let m = tip(law, 20.0, 10.0);
        let ev = m.tip_y / v_ref - 1.0;
        println!(
            "{law}: u/L {:.6} ({:+.3}%), v/L {:.6} ({:+.3}%), rotation {:.6} ({:+.3}%)",
            m.tip_x,
            100.0 * (m.tip_x / u_ref - 1.0),
            m.tip_y,
            100.0 * ev,
            m.tip_rotation,
            100.0 * (m.tip_rotation / r_ref - 1.0)
        );
        if law == LawKind::Consistent {
            assert!(ev > 0.0 && ev < 0.012, "{ev}");
        }
    }
}
