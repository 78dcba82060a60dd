//! The continuation API: validated options, streaming delivery, stop reasons, and stability
//! indices against dense eigenvalues.

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;
use std::ops::ControlFlow;

fn cantilever(law: LawKind, s: f64, ne: usize, load: LoadKind) -> Discretisation {
    Discretisation::new(&Scene {
        law,
        slenderness: s,
        left: Support::Clamped,
        right: Support::Free,
        loads: vec![Load::scaled(load)],
        resolution: Resolution {
            elements: ne,
            order: 2,
        },
    })
    .unwrap()
}

fn tip_force() -> LoadKind {
    LoadKind::EndForce {
        end: End::Right,
        force: [0.0, -1.0],
    }
}

#[test]
fn bad_options_are_refused_with_the_field_named() {
    let d = cantilever(LawKind::Timoshenko, 5.0, 4, tip_force());
    let u0 = vec![0.0; d.ndof()];
    for (opts, field) in [
        (
            ContinuationOptions {
                max_points: 1_000_000_000_000,
                ..Default::default()
            },
            "max_points",
        ),
        (
            ContinuationOptions {
                ds_min: -1.0,
                ..Default::default()
            },
            "ds_min",
        ),
        (
            ContinuationOptions {
                rtol: 0.0,
                ..Default::default()
            },
            "rtol",
        ),
    ] {
        let e = Continuation::new(&d, &u0, 0.0, opts).err().unwrap();
        assert!(matches!(e, ContinuationError::Options(_)), "{e}");
        assert!(e.to_string().contains(field), "{e}");
    }
    let e = Continuation::new(&d, &[0.0; 3], 0.0, ContinuationOptions::default())
        .err()
        .unwrap();
    assert!(matches!(e, ContinuationError::StateLength { .. }), "{e}");
    let e = Continuation::new(&d, &u0, f64::NAN, ContinuationOptions::default())
        .err()
        .unwrap();
    assert!(matches!(e, ContinuationError::StartLoad(_)), "{e}");
}

#[test]
fn points_are_streamed_in_order_and_kept_when_stopped() {
    let d = cantilever(LawKind::Timoshenko, 5.0, 8, tip_force());
    let u0 = vec![0.0; d.ndof()];
    // As an iterator: steps are consecutive, arclength increases.
    let mut c = Continuation::new(&d, &u0, 0.0, ContinuationOptions::default()).unwrap();
    let first: Vec<BranchPoint> = c.by_ref().take(5).collect();
    assert!(c.stop_reason().is_none());
    for (i, p) in first.iter().enumerate() {
        assert_eq!(p.step, i);
        if i > 0 {
            assert!(p.s > first[i - 1].s && p.ds > 0.0);
            assert!(p.residual.is_finite());
        }
    }
    // The observer can stop the run; everything computed is kept.
    let mut seen = 0;
    let br = Continuation::new(&d, &u0, 0.0, ContinuationOptions::default())
        .unwrap()
        .run_with(|_| {
            seen += 1;
            if seen == 7 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
    assert_eq!(br.points.len(), 7);
    assert_eq!(br.stop, StopReason::Observer);
    // max_points.
    let br = Continuation::new(
        &d,
        &u0,
        0.0,
        ContinuationOptions {
            max_points: 4,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    assert_eq!(br.points.len(), 4);
    assert_eq!(br.stop, StopReason::MaxPoints);
}

#[test]
fn natural_parameter_continuation_stops_at_the_fold() {
    // The fallback steps in p and cannot pass the fold that PALC finds (cantilever, L/H = 5).
    let d = cantilever(LawKind::Timoshenko, 5.0, 32, tip_force());
    let u0 = vec![0.0; d.ndof()];
    let p_ref = 1.0 / 75.0;
    let palc = Continuation::new(
        &d,
        &u0,
        0.0,
        ContinuationOptions {
            p_max: 10.0 * p_ref,
            ds_max: 0.5,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    let fold = palc
        .specials()
        .find(|(_, s)| s.kind == SpecialKind::Fold)
        .map(|(p, _)| p.p)
        .unwrap();
    let nat = Continuation::new(
        &d,
        &u0,
        0.0,
        ContinuationOptions {
            method: Method::Natural,
            p_max: 10.0 * p_ref,
            ds_max: 0.5,
            ds_min: 1e-6,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    assert!(
        matches!(nat.stop, StopReason::StepTooSmall { .. }),
        "{}",
        nat.stop
    );
    let pmax = nat.points.iter().map(|p| p.p).fold(0.0, f64::max);
    assert!(
        pmax <= fold * (1.0 + 1e-9) && pmax > 0.99 * fold,
        "{pmax} vs {fold}"
    );
    // Below the fold both methods trace the same path: compare tip deflection at equal p by
    // a Newton solve from the natural point (the path is unique there).
    for pt in nat.points.iter().skip(1).step_by(5) {
        let mut st = Stats::default();
        let eq = solve(&d, &pt.u, pt.p, &NewtonOptions::default(), &mut st).unwrap();
        let a = measures(&d, &eq.u).tip_y;
        let b = measures(&d, &pt.u).tip_y;
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[test]
fn stable_points_have_positive_definite_tangents() {
    // Against dense eigenvalues (faer) on small meshes: the number of negative eigenvalues is
    // the reported index at every regular point; index 0 means positive definite. Scenes:
    // the L/H = 5 cantilever through its fold (stable -> unstable -> ...) and the L/H = 5
    // Timoshenko column's softening post-buckled branch (index 1) and its fundamental path
    // through the critical load (0 -> 1).
    let mut checked = [0usize; 3];
    let d1 = cantilever(LawKind::Timoshenko, 5.0, 6, tip_force());
    let b1 = Continuation::new(
        &d1,
        &vec![0.0; d1.ndof()],
        0.0,
        ContinuationOptions {
            p_max: 8.0 / 75.0,
            ds_max: 0.5,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    let d2 = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        5.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 6,
            order: 2,
        },
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d2, 1).unwrap();
    let b2 = switch_from_critical(
        &d2,
        &crit,
        1.0,
        ContinuationOptions {
            max_points: 30,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    let b3 = Continuation::new(
        &d2,
        &vec![0.0; d2.ndof()],
        0.0,
        ContinuationOptions {
            p_max: 1.5 * crit.p,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    for (d, br) in [(&d1, &b1), (&d2, &b2), (&d2, &b3)] {
        for pt in br.points.iter().skip(1).filter(|p| p.special.is_none()) {
            let lin = Linearisation::at(d, &pt.u, pt.p).unwrap();
            let ev = lin
                .tangent
                .to_dense()
                .self_adjoint_eigenvalues(faer::Side::Lower)
                .unwrap();
            let scale = ev.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // Regular points are not singular: no eigenvalue within 1e-12 of zero (relative).
            assert!(
                ev.iter().all(|v| v.abs() > 1e-12 * scale),
                "near-singular regular point"
            );
            let neg = ev.iter().filter(|v| **v < 0.0).count();
            let idx = pt.stability_index.unwrap();
            assert_eq!(neg, idx, "p = {}", pt.p);
            if idx == 0 {
                assert!(ev[0] > 0.0);
            }
            checked[idx.min(2)] += 1;
        }
    }
    assert!(checked[0] > 5 && checked[1] > 5, "{checked:?}");
}
