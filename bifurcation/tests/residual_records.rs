//! Every point record carries the residual of its state (issue 12), and it is the true one:
//! `||R||_inf` re-evaluated here from the record's own `(u, p)` is the recorded value, and it
//! satisfies the solver's stated convergence criterion.

use softbeam_bifurcation::continuation::{
    critical_curve, Continuation, ContinuationOptions, CurveOptions, SlendernessDirection,
};
use softbeam_incremental::newton::criterion;
use softbeam_incremental::{ColumnSupports, Discretisation, Need, Resolution, Scene};
use softbeam_model::LawKind;

fn residual_and_tangent(
    d: &Discretisation,
    u: &[f64],
    p: f64,
) -> (Vec<f64>, softbeam_incremental::band::BandMatrix) {
    let ev = d
        .evaluate(
            u,
            p,
            Need {
                residual: true,
                tangent: true,
            },
        )
        .expect("recorded state evaluates");
    (ev.residual, ev.tangent.expect("tangent requested"))
}

#[test]
fn branch_points_record_their_residual() {
    let d = Discretisation::new(&Scene::tip_loaded_cantilever(
        LawKind::Timoshenko,
        20.0,
        Resolution {
            elements: 8,
            order: 2,
        },
    ))
    .unwrap();
    let opts = ContinuationOptions {
        p_max: 5.0 / (3.0 * 400.0),
        ..ContinuationOptions::default()
    };
    let b = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts.clone())
        .unwrap()
        .run();
    assert!(b.points.len() > 5);
    for pt in &b.points {
        let (r, k) = residual_and_tangent(&d, &pt.u, pt.p);
        let norm = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert_eq!(pt.residual, norm, "step {}", pt.step);
        // The corrector's criterion (palc module docs): rtol F, the stagnation bound
        // 1e-14 ||K||_max ||u||_inf, or Newton's per-entry criterion.
        let tol = opts.rtol * d.force_scale(pt.p);
        let stagnation = 1e-14 * k.max_abs() * pt.u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let newton = criterion(&r, Some(&k), &pt.u, tol, true);
        assert!(
            norm <= tol.max(stagnation) || newton.holds(),
            "step {}: {norm:e} > {tol:e}, {stagnation:e}, {newton:?}",
            pt.step
        );
    }
}

#[test]
fn critical_curve_points_record_their_residual() {
    let template = Scene::column(
        LawKind::Timoshenko,
        10.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 8,
            order: 2,
        },
    );
    let opts = CurveOptions {
        direction: SlendernessDirection::Increasing,
        s_max: 20.0,
        ..CurveOptions::default()
    };
    let c = critical_curve(&template, 10.0, 1, opts.clone()).unwrap();
    assert!(c.points.len() > 2);
    for pt in &c.points {
        let mut sc = template.clone();
        sc.slenderness = pt.s;
        let d = Discretisation::new(&sc).unwrap();
        let (r, k) = residual_and_tangent(&d, &pt.u, pt.p);
        let tol = opts.newton_rtol * d.force_scale(pt.p);
        let crit = criterion(&r, Some(&k), &pt.u, tol, true);
        assert_eq!(pt.residual, crit.norm, "step {}", pt.step);
        assert!(crit.holds(), "step {}: {crit:?}", pt.step);
    }
}
