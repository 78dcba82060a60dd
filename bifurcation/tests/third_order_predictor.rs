//! The third-order predictor (`ContinuationOptions::predictor`, `Predictor::ThirdOrder`): the same branches
//! as the default second-order predictor, with fewer Newton iterations per point.

mod common;

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;
use std::f64::consts::PI;

fn third() -> ContinuationOptions {
    ContinuationOptions {
        predictor: Predictor::ThirdOrder,
        ..Default::default()
    }
}

/// The second-order predictor (the default until 2026-12-25).
fn second() -> ContinuationOptions {
    ContinuationOptions {
        predictor: Predictor::SecondOrder,
        ..Default::default()
    }
}

/// The post-buckled pinned column (Timoshenko, L/H 10, 200 quadratic elements, 300 points):
/// fewer Newton iterations per point than the second-order predictor, on the same branch:
/// the same special points (kinds and loads to `1e-8 P_cr`, the localisation's accuracy;
/// see `lagged_tangents`).
#[test]
fn post_buckling_trace_keeps_its_special_points_in_fewer_iterations() {
    let d = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        10.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 200,
            order: 2,
        },
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let run = |opts: ContinuationOptions| {
        switch_from_critical(
            &d,
            &crit,
            1.0,
            ContinuationOptions {
                max_points: 300,
                ..opts
            },
        )
        .unwrap()
        .run()
    };
    let second = run(second());
    let third = run(third());
    let per_point = |br: &Branch| {
        br.points[1..]
            .iter()
            .map(|p| p.newton_iterations)
            .sum::<usize>() as f64
            / (br.points.len() - 1) as f64
    };
    let (n2, n3) = (per_point(&second), per_point(&third));
    println!("Newton iterations per point: second order {n2:.3}, third order {n3:.3}");
    // Measured 1.93 -> 1.60 here (1.56 -> 1.36 on the 500-point trace).
    assert!(n3 < n2 - 0.2, "{n2} -> {n3}");
    // The same special points.
    let kinds = |br: &Branch| {
        br.specials()
            .map(|(p, s)| (std::mem::discriminant(&s.kind), p.p))
            .collect::<Vec<_>>()
    };
    let (k2, k3) = (kinds(&second), kinds(&third));
    assert_eq!(k2.len(), k3.len(), "{k2:?} vs {k3:?}");
    for (a, b) in k2.iter().zip(&k3) {
        assert_eq!(a.0, b.0);
        assert!((a.1 - b.1).abs() <= 1e-8 * crit.p, "{} vs {}", a.1, b.1);
    }
}

/// Without the check of the predictor's miss, the third-order step across the snap-back of
/// the short cantilever (Timoshenko, L/H 5, tip force, 32 elements) converged 0.35 of a step
/// from its prediction, on a kinked state past the law's convexity limit, and missed the
/// fold; with it the run keeps the branch: the fold and the convexity loss of the
/// second-order run, at the same loads.
#[test]
fn a_step_that_misses_its_prediction_is_halved() {
    let d = Discretisation::new(&Scene::tip_loaded_cantilever(
        LawKind::Timoshenko,
        5.0,
        Resolution {
            elements: 32,
            order: 2,
        },
    ))
    .unwrap();
    let u0 = vec![0.0; d.ndof()];
    let p_ref = 1.0 / 75.0;
    let run = |opts: ContinuationOptions| {
        Continuation::new(
            &d,
            &u0,
            0.0,
            ContinuationOptions {
                p_max: 10.0 * p_ref,
                ds_max: 0.5,
                ..opts
            },
        )
        .unwrap()
        .run()
    };
    let loads = |br: &Branch, fold: bool| {
        br.specials()
            .filter(|(_, s)| (s.kind == SpecialKind::Fold) == fold)
            .filter(|(_, s)| fold || matches!(s.kind, SpecialKind::LawLimit(_)))
            .map(|(p, _)| p.p / p_ref)
            .collect::<Vec<_>>()
    };
    let (second, third) = (run(second()), run(third()));
    for fold in [true, false] {
        let (a, b) = (loads(&second, fold), loads(&third, fold));
        println!("fold {fold}: second order {a:?}, third order {b:?}");
        assert!(!a.is_empty());
        assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            // Localised to 1e-9 of the bracketing step (steps <= 0.5, |dp/ds| <= p_ref).
            assert!((x - y).abs() < 1e-8, "{x} vs {y}");
        }
    }
}

/// The slender elastica (linear-unshearable, L/H 1e4, 256 Hermite elements) to 170 degrees:
/// the elliptic-integral load to `1e-6` at every point, as with the second-order predictor
/// (`continuation_column`), where the membrane-to-bending ratio makes a point accepted
/// after one Newton step most sensitive (`palc::CONVERGED_STEP`).
#[test]
fn slender_elastica_keeps_its_accuracy() {
    let s = 1e4;
    let d = Discretisation::new(&Scene::column(
        LawKind::LinearUnshearable,
        s,
        ColumnSupports::Pinned,
        Resolution {
            elements: 256,
            order: 2,
        },
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let pe = PI * PI / (3.0 * s * s);
    let opts = ContinuationOptions {
        ds0: 0.05,
        ds_max: 2.0,
        max_points: 400,
        monitor: Some(MonitorBound {
            quantity: Quantity::Rotation { at: 0.0 },
            bound: 170f64.to_radians(),
        }),
        ..third()
    };
    let br = switch_from_critical(&d, &crit, 1.0, opts).unwrap().run();
    assert!(
        matches!(br.stop, StopReason::MonitorBound { .. }),
        "{}",
        br.stop
    );
    let mut ep = 0.0f64;
    for pt in &br.points[1..] {
        let th = d.measures(&pt.u).base_rotation.abs();
        let k = (th / 2.0).sin();
        let (kk, _) = common::elliptic_ke(k);
        ep = ep.max((pt.p / pe / (2.0 * kk / PI).powi(2) - 1.0).abs());
    }
    println!("{} points, max |P/P_E error| = {ep:.3e}", br.points.len());
    assert!(ep < 1e-6, "P/P_E error {ep:.3e}");
}

/// `Predictor::Auto`, the default: the third order on a beam (a discretisation with a section
/// law), the second on the plane-strain strip (`ContinuationOptions::predictor`); the explicit
/// orders hold on both.
#[test]
fn the_default_predictor_is_third_order_on_beams_and_second_on_the_strip() {
    let res = Resolution {
        elements: 8,
        order: 2,
    };
    let beam = Discretisation::new(&Scene::platen_column(LawKind::Timoshenko, 10.0, res)).unwrap();
    let strip = Discretisation::plane_strain(
        &Scene::platen_column(LawKind::Timoshenko, 10.0, res),
        StripResolution {
            thickness_elements: 2,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(ContinuationOptions::default().predictor, Predictor::Auto);
    assert!(Predictor::Auto.is_third_order_on(&beam));
    assert!(!Predictor::Auto.is_third_order_on(&strip));
    for d in [&beam, &strip] {
        assert!(Predictor::ThirdOrder.is_third_order_on(d));
        assert!(!Predictor::SecondOrder.is_third_order_on(d));
    }
}
