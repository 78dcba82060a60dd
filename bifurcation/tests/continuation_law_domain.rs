//! A path that leaves the law's domain (issue 4): reported as a law limit, not as a solver
//! failure.
//!
//! Scene: a stubby pinned column (`L/H = 0.4`) with the linear law (and `L/H = 1.5` with the
//! linear unshearable law, threshold `pi / sqrt 3`), `N_n = EA (a - 1)`,
//! `EA = 4 mu B H`. Below the linear law's threshold `L/H = pi / sqrt(EA^2/(EI GA)) =
//! pi / sqrt 48 = 0.4534` (`model::analytic::buckling::threshold`) the straight state never
//! bifurcates, so the homogeneous compression `a = 1 - P / EA` runs into the edge of the law's
//! domain `a > 0` at the finite load `P = EA = 4` (independent reference: the linear law
//! itself). Continuation must stop there with `StopReason::LawLimit` and a
//! `SpecialKind::LawLimit(LawLimitEvent::Domain)` special point, the last point within the
//! smallest step of `P = 4`.

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::analytic::buckling::{threshold, Support as Cf};
use softbeam_model::{LawKind, LawLimit};

#[test]
fn compression_to_zero_stretch_is_a_law_limit() {
    // Shearable (Lagrange elements: the law's check rejects a <= 0) and unshearable (Hermite
    // elements, a = |x0'|: the step would reverse the centreline tangent, reported as the same
    // law limit). Unshearable threshold: L/H = pi sqrt(4 EI / EA) = 1.8138.
    for (law, s) in [(LawKind::Linear, 0.4), (LawKind::LinearUnshearable, 1.5)] {
        check(law, s);
    }
}

fn check(law: LawKind, s: f64) {
    let thr = threshold(law, Cf::Pinned, 1).unwrap().unwrap();
    assert!(s < thr, "{thr}");
    let d = Discretisation::new(&Scene::column(
        law,
        s,
        ColumnSupports::Pinned,
        Resolution {
            elements: 4,
            order: 2,
        },
    ))
    .unwrap();
    let br = Continuation::new(
        &d,
        &vec![0.0; d.ndof()],
        0.0,
        ContinuationOptions {
            ds0: 0.1,
            ds_max: 2.0,
            ds_min: 1e-6,
            p_max: 10.0,
            ..Default::default()
        },
    )
    .unwrap()
    .run();
    println!("{law}: {} points, stop: {}", br.points.len(), br.stop);
    match &br.stop {
        StopReason::LawLimit { error } => {
            assert!(
                matches!(error.limit, LawLimit::NonPositiveStretch { .. }),
                "{error}"
            );
        }
        other => panic!("expected a law limit, got {other}"),
    }
    let sp = br.special_points.last().expect("special point");
    assert!(matches!(
        sp.kind,
        SpecialKind::LawLimit(LawLimitEvent::Domain(_))
    ));
    let last = br.points.last().unwrap();
    // The last point is within the step control's reach of P = EA = 4: the arclength step
    // ds_min = 1e-6 is ds_min * p_ref = 1e-6 / (3 s^2) = 2e-6 in p.
    println!("last p = {}", last.p);
    assert!(last.p < 4.0 && last.p > 4.0 - 1e-4, "{}", last.p);
    // Stable and straight all the way (no bifurcation below the threshold).
    assert!(br.points.iter().all(|p| p.stability_index == Some(0)));
    assert!(br.points.iter().all(|p| p.special.is_none()));
    let (ux, v, _) = d.field(&last.u, 1.0);
    assert!(
        (ux - (-last.p / 4.0)).abs() < 1e-9 && v.abs() < 1e-12,
        "{ux} {v}"
    );
}
