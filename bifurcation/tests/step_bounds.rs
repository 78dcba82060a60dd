//! The plotted-measure step bounds (`max_rotation_step`, `max_load_step`, issue 13): a default
//! scene trace is smooth to the eye because every step changes the end rotations and the
//! load by at most a stated amount. Checked here on the pinned column's post-buckling path
//! (branch switching, rotation-bounded) and on the cantilever under a tip force (load-bounded
//! from zero): every step's change is within the bound (plus the stated quarter that a step
//! may exceed it before it is rejected), the bounds cost no accuracy (the end point at the
//! same monitor / load bound equals the unbounded run's to the Newton tolerance), and they
//! are not vacuous (the unbounded run takes steps above them).

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;

/// A step may exceed its bound by a quarter before it is rejected (`palc`, step control).
const SLACK: f64 = 1.25;

fn steps(d: &Discretisation, br: &Branch, p_ref: f64) -> (f64, f64) {
    let (mut rot, mut load) = (0.0f64, 0.0f64);
    for w in br.points.windows(2) {
        let (a, b) = (measures(d, &w[0].u), measures(d, &w[1].u));
        rot = rot
            .max((b.tip_rotation - a.tip_rotation).abs())
            .max((b.base_rotation - a.base_rotation).abs());
        load = load.max((w[1].p - w[0].p).abs() / p_ref);
    }
    (rot, load)
}

#[test]
fn rotation_bound_holds_on_the_post_buckling_path_and_keeps_the_end_point() {
    let s = 10.0;
    let d = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        s,
        ColumnSupports::Pinned,
        Resolution {
            elements: 32,
            order: 2,
        },
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let p_ref = 1.0 / (3.0 * s * s);
    let run = |bound: f64| {
        let opts = ContinuationOptions {
            max_points: 500,
            max_rotation_step: bound,
            monitor: Some(MonitorBound {
                quantity: Quantity::Rotation { at: 0.0 },
                bound: 1.0,
            }),
            ..Default::default()
        };
        switch_from_critical(&d, &crit, 1.0, opts).unwrap().run()
    };
    let free = run(f64::INFINITY);
    let bounded = run(0.02);
    for br in [&free, &bounded] {
        assert!(
            matches!(br.stop, StopReason::MonitorBound { .. }),
            "{}",
            br.stop
        );
    }
    let (rot_free, _) = steps(&d, &free, p_ref);
    let (rot, _) = steps(&d, &bounded, p_ref);
    assert!(
        rot_free > 0.1,
        "the unbounded run's largest step {rot_free} (not vacuous)"
    );
    assert!(rot <= 0.02 * SLACK, "largest rotation step {rot}");
    // 1 rad in steps of at most 0.025 rad.
    assert!(
        bounded.points.len() >= 41,
        "{} points",
        bounded.points.len()
    );
    // The same equilibrium at the monitor bound: load to 1e-9 relative (Newton's rtol is
    // 1e-10 on the residual; the end point is localised on the bound to 1e-9).
    let (a, b) = (free.points.last().unwrap(), bounded.points.last().unwrap());
    assert!((a.p / b.p - 1.0).abs() < 1e-9, "{} vs {}", a.p, b.p);
}

#[test]
fn load_bound_holds_on_the_cantilever_path_from_zero() {
    let s = 20.0;
    let d = Discretisation::new(&Scene::tip_loaded_cantilever(
        LawKind::Timoshenko,
        s,
        Resolution {
            elements: 16,
            order: 2,
        },
    ))
    .unwrap();
    let p_ref = 1.0 / (3.0 * s * s);
    let run = |load_step: f64| {
        let opts = ContinuationOptions {
            p_max: 10.0 * p_ref,
            max_load_step: load_step,
            ..Default::default()
        };
        Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
            .unwrap()
            .run()
    };
    let free = run(f64::INFINITY);
    let bounded = run(0.2);
    for br in [&free, &bounded] {
        assert!(
            matches!(br.stop, StopReason::LoadBound { .. }),
            "{}",
            br.stop
        );
    }
    let (_, load_free) = steps(&d, &free, p_ref);
    let (_, load) = steps(&d, &bounded, p_ref);
    assert!(
        load_free > 0.5,
        "the unbounded run's largest load step {load_free}"
    );
    assert!(load <= 0.2 * SLACK, "largest load step {load}");
    assert!(
        bounded.points.len() >= 41,
        "{} points",
        bounded.points.len()
    );
    // The same tip deflection at F L^2/EI = 10 (Newton tolerance, see above).
    let tip = |br: &Branch| measures(&d, &br.points.last().unwrap().u).tip_y;
    assert!((tip(&free) / tip(&bounded) - 1.0).abs() < 1e-9);
}

#[test]
fn non_positive_bounds_are_refused_by_name() {
    for (opts, field) in [
        (
            ContinuationOptions {
                max_rotation_step: 0.0,
                ..Default::default()
            },
            "max_rotation_step",
        ),
        (
            ContinuationOptions {
                max_load_step: f64::NAN,
                ..Default::default()
            },
            "max_load_step",
        ),
    ] {
        let e = opts.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}
