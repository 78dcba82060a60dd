//! Pinned-pinned column under an axial dead load: post-buckling paths by branch switching from
//! the straight state, against the elastica's elliptic integrals (theory Sec. 12, issue 4 scene 1).
//!
//! References (independent of the code under test):
//! - the inextensible elastica, pinned ends, mode 1: `P / P_E = (2 K(k) / pi)^2`,
//!   `k = sin(theta_0 / 2)`, `theta_0` the end rotation; midspan deflection `w / L = k / K(k)`
//!   (`w = 2k / sqrt(P/EI)` with `sqrt(P/EI) L = 2K`, Timoshenko & Gere Sec. 2.7); end
//!   shortening `Delta / L = 2 - 2 E(k) / K(k)`; mode `n` is mode 1 on `L / n`, so
//!   `P / (n^2 P_E)` follows the same curve. `K`, `E` by the AGM (`common`).
//! - the ends meet at `2E/K = 1` (`k = 0.9089`, `theta_0 = 130.7 deg`); there the pinned +
//!   roller column under dead load loses stability on the mode-1 path (a branch point: the
//!   index goes 0 -> 1 without a fold; the dense eigenvalues confirm it).
//!
//! Measured error of `P / P_E` against the elastica up to `theta_0 = 170 deg`,
//! `L/H = 1e4`, `linear-unshearable` (Hermite elements), max over the path:
//!
//! | elements | 16 | 64 | 128 | 256 | 512 |
//! |---|---|---|---|---|---|
//! | max rel. error | 8.7e-3 | 1.5e-4 | 1.2e-5 | 8.9e-7 | 4.1e-7 |
//!
//! The error at coarse meshes is membrane locking of the cubic Hermite element (it grows with
//! `L/H`); at 512 elements the floor is round-off plus extensibility (`P / EA ~ 5e-8`).
//!
//! Timoshenko vs EB post-buckling (32 elements, `p / p_cr` at midspan deflection `w / L`):
//!
//! | L/H, law | w/L = 0.05 | 0.10 | 0.15 | 0.20 | 0.25 | 0.30 |
//! |---|---|---|---|---|---|---|
//! | 5, Timoshenko | 0.9906 | 0.9624 | 0.9218 | 0.8721 | 0.8178 | 0.7607 |
//! | 5, EB | 0.9789 | 0.9301 | 0.8662 | 0.7948 | 0.7235 | 0.6556 |
//! | 10, Timoshenko | 1.0002 | 1.0013 | 1.0023 | 1.0058 | 1.0114 | 1.0162 |
//! | 10, EB | 0.9997 | 0.9992 | 0.9989 | (fold 0.9988 at 0.176) | 1.0004 | 1.0046 |
//!
//! (Columns are the nearest points at or past each `w / L`.) Softening at `L/H = 5` for both
//! laws (unstable, index 1: a subcritical pitchfork), nearly flat at 10, as theory Sec. 12 says.

mod common;

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;
use std::f64::consts::PI;

fn column(law: LawKind, s: f64, ne: usize) -> Discretisation {
    Discretisation::new(&Scene::column(
        law,
        s,
        ColumnSupports::Pinned,
        Resolution {
            elements: ne,
            order: 2,
        },
    ))
    .unwrap()
}

#[test]
fn mode_one_reproduces_the_elastica_to_170_degrees() {
    // L/H = 1e4: the extensibility error O(P/EA) is ~5e-8 at 170 deg. 256 elements: 8.9e-7
    // measured (table above); tolerance 1e-6 for P/P_E, the deflection and the shortening.
    let s = 1e4;
    let d = column(LawKind::LinearUnshearable, s, 256);
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let pe = PI * PI / (3.0 * s * s);
    // Discrete critical load: extensible unshearable closed form P(1 - P/EA) = EI k^2, i.e.
    // P/P_E = 1 + P/EA + ..., and the Hermite discretisation error O(h^4).
    assert!((crit.p / pe - 1.0).abs() < 1e-7, "{}", crit.p / pe);
    let opts = ContinuationOptions {
        ds0: 0.05,
        ds_max: 2.0,
        max_points: 400,
        monitor: Some(MonitorBound {
            quantity: Quantity::Rotation { at: 0.0 },
            bound: 170f64.to_radians(),
        }),
        ..Default::default()
    };
    let br = switch_from_critical(&d, &crit, 1.0, opts).unwrap().run();
    assert!(
        matches!(br.stop, StopReason::MonitorBound { .. }),
        "{}",
        br.stop
    );
    let last = br.points.last().unwrap();
    let th_last = measures(&d, &last.u).base_rotation.abs();
    assert!((th_last - 170f64.to_radians()).abs() < 1e-9, "{th_last}");
    let (mut ep, mut ew, mut es) = (0.0f64, 0.0f64, 0.0f64);
    for pt in &br.points[1..] {
        let m = measures(&d, &pt.u);
        let th = m.base_rotation.abs();
        let k = (th / 2.0).sin();
        let (kk, e) = common::elliptic_ke(k);
        ep = ep.max((pt.p / pe / (2.0 * kk / PI).powi(2) - 1.0).abs());
        ew = ew.max((m.mid_deflection - k / kk).abs());
        es = es.max((m.end_shortening - (2.0 - 2.0 * e / kk)).abs());
    }
    assert!(ep < 1e-6, "P/P_E error {ep:.3e}");
    assert!(ew < 1e-6, "deflection error {ew:.3e}");
    // The shortening, an integral of 1 - cos(theta), has no nodal superconvergence:
    // measured 1.6e-6, tolerance 3e-6.
    assert!(es < 3e-6, "shortening error {es:.3e}");
    // Stable until the ends meet; one branch point there, localised, index 0 -> 1.
    let bps: Vec<_> = br
        .specials()
        .filter(|(p, s)| p.step > 0 && s.kind == SpecialKind::BranchPoint)
        .collect();
    assert_eq!(
        bps.len(),
        1,
        "{:?}",
        bps.iter().map(|b| b.0.p).collect::<Vec<_>>()
    );
    let (bp, sp) = bps[0];
    assert!(sp.localised);
    assert_eq!(sp.index_change, (Some(0), Some(1)));
    let th_bp = measures(&d, &bp.u).base_rotation.abs();
    let th_meet = 2.0 * common::ends_meet_modulus().asin();
    // The branch point's position is limited by round-off, not by the mesh. Near it the
    // corrector's matrix is nearly singular (K is, and at a branch point so is the bordered
    // PALC matrix): Newton stalls at residuals 1e-13..3e-11 and the test function, the
    // eigenvalue of K nearest zero (slope ~1e-11 per unit arclength there, max |K_ij| ~2.5e3),
    // scatters by ~1e-13 from probe to probe, so its computed sign change lies anywhere in a
    // band ~1e-2 of arclength wide, ~5e-4 rad of end rotation. Measured |theta_bp - theta_meet|
    // (issue 13): 1.97e-4 rad with the scalar band kernels of before, 4.1e-5 with the
    // portable kernels, 2.80e-4 with the AVX2 + FMA kernels (round-off only); with relative
    // 1e-16 noise on the factored band or on the assembled tangent, 32 runs: 2.8e-5..5.5e-4,
    // one 2.9e-3; 512 elements: 3.5e-5..4.9e-4 (8 runs, the same floor). Localising the
    // eigenvalue's zero instead of the inertia's change gives the same points (the inertia
    // agrees with the computed eigenvalue's sign at every probe: the scatter is in the
    // corrected state). Tolerance 5e-3 rad (0.29 deg; the path points are 1-3 deg apart here).
    assert!(
        (th_bp - th_meet).abs() < 5e-3,
        "BP at {} deg, ends meet at {} deg",
        th_bp.to_degrees(),
        th_meet.to_degrees()
    );
    for pt in &br.points[1..] {
        if pt.special.is_some() {
            continue;
        }
        let th = measures(&d, &pt.u).base_rotation.abs();
        let expect = if th < th_meet { 0 } else { 1 };
        assert_eq!(
            pt.stability_index,
            Some(expect),
            "at {} deg",
            th.to_degrees()
        );
    }
}

#[test]
fn both_directions_of_the_pitchfork_are_mirror_images() {
    let d = column(LawKind::LinearUnshearable, 100.0, 16);
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let opts = ContinuationOptions {
        max_points: 6,
        ..Default::default()
    };
    let up = switch_from_critical(&d, &crit, 1.0, opts.clone())
        .unwrap()
        .run();
    let down = switch_from_critical(&d, &crit, -1.0, opts).unwrap().run();
    assert_eq!(up.points.len(), 6);
    assert_eq!(down.points.len(), 6);
    for (a, b) in up.points.iter().zip(&down.points).skip(1) {
        let (ma, mb) = (measures(&d, &a.u), measures(&d, &b.u));
        assert!(ma.mid_deflection > 0.0 && mb.mid_deflection < 0.0);
        // Exact symmetry of the discrete problem: equal to round-off.
        assert!((ma.mid_deflection + mb.mid_deflection).abs() < 1e-10);
        assert!((a.p - b.p).abs() < 1e-10 * a.p);
        assert!(a.p > crit.p, "supercritical at L/H = 100");
    }
}

#[test]
fn fundamental_path_branch_point_and_switch_onto_it() {
    // Trace the straight path through p_cr, find the branch point by the index change, then
    // switch at it: the new branch has the buckled shape and p > p_cr (supercritical).
    let s = 100.0;
    let d = column(LawKind::LinearUnshearable, s, 16);
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let opts = ContinuationOptions {
        ds0: 0.5,
        ds_max: 2.0,
        p_max: 1.5 * crit.p,
        ..Default::default()
    };
    let br = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts.clone())
        .unwrap()
        .run();
    assert!(
        matches!(br.stop, StopReason::LoadBound { .. }),
        "{}",
        br.stop
    );
    let (bp, sp) = br
        .specials()
        .find(|(_, s)| s.kind == SpecialKind::BranchPoint)
        .expect("branch point on the fundamental path");
    assert!(sp.localised);
    // The same critical load as the inertia bisection, to the localisation tolerance.
    assert!((bp.p / crit.p - 1.0).abs() < 1e-7, "{} vs {}", bp.p, crit.p);
    let last = br.points.last().unwrap();
    assert!((last.p - 1.5 * crit.p).abs() < 1e-12 * crit.p);
    let mut mids = Vec::new();
    for sign in [1.0, -1.0] {
        let b2 = switch_at(
            &d,
            bp,
            sign,
            ContinuationOptions {
                max_points: 5,
                ..opts.clone()
            },
        )
        .unwrap()
        .run();
        let m = measures(&d, &b2.points[4].u);
        mids.push(m.mid_deflection);
        assert!(m.mid_deflection.abs() > 1e-3, "{}", m.mid_deflection);
        assert!(b2.points[4].p > crit.p);
        assert_eq!(b2.points[4].stability_index, Some(0));
    }
    // The two directions of the pitchfork.
    assert!(mids[0] * mids[1] < 0.0, "{mids:?}");
    assert!(matches!(
        switch_at(&d, &br.points[1], 1.0, opts.clone()),
        Err(SwitchError::NotBranchPoint { .. })
    ));
}

#[test]
fn modes_two_and_three_follow_the_scaled_elastica() {
    // Mode n is mode 1 of length L/n: P/(n^2 P_E) = (2K/pi)^2 with theta_0 the end rotation.
    // L/H = 1e3, 64 elements, theta_0 <= 40 deg: extensibility n^2 P_E/EA <= 7e-6 and the
    // discretisation (n half-waves on 64 elements) dominate; tolerance 1e-4.
    let s = 1e3;
    let d = column(LawKind::LinearUnshearable, s, 64);
    let pe = PI * PI / (3.0 * s * s);
    for n in [2usize, 3] {
        let crit = fundamental_critical_state(&d, n).unwrap();
        assert!((crit.p / (n * n) as f64 / pe - 1.0).abs() < 1e-4);
        let opts = ContinuationOptions {
            max_points: 80,
            monitor: Some(MonitorBound {
                quantity: Quantity::Rotation { at: 0.0 },
                bound: 40f64.to_radians(),
            }),
            ..Default::default()
        };
        let br = switch_from_critical(&d, &crit, 1.0, opts).unwrap().run();
        assert!(
            matches!(br.stop, StopReason::MonitorBound { .. }),
            "{}",
            br.stop
        );
        for pt in &br.points[1..] {
            let m = measures(&d, &pt.u);
            let k = (m.base_rotation.abs() / 2.0).sin();
            let (kk, _) = common::elliptic_ke(k);
            let err = pt.p / ((n * n) as f64 * pe) / (2.0 * kk / PI).powi(2) - 1.0;
            assert!(err.abs() < 1e-4, "mode {n}: {err:.3e}");
            // Mode n has n - 1 lower modes below it: index n - 1.
            assert_eq!(pt.stability_index, Some(n - 1), "mode {n}");
            if n == 2 {
                // Antisymmetric: no midspan deflection.
                assert!(m.mid_deflection.abs() < 1e-9, "{}", m.mid_deflection);
            }
        }
    }
}

#[test]
fn short_columns_soften_after_buckling() {
    // Spec Sec. 12: softening (dp/dw < 0 from the start) at L/H = 5 for Timoshenko and EB;
    // nearly flat at L/H = 10 (|p/p_cr - 1| < 2% up to w/L = 0.3). Table in the module doc.
    for (s, law) in [
        (5.0, LawKind::Timoshenko),
        (5.0, LawKind::EulerBernoulli),
        (10.0, LawKind::Timoshenko),
        (10.0, LawKind::EulerBernoulli),
    ] {
        let d = column(law, s, 32);
        let crit = fundamental_critical_state(&d, 1).unwrap();
        let opts = ContinuationOptions {
            ds0: 0.01,
            ds_max: 0.05,
            max_points: 200,
            monitor: Some(MonitorBound {
                quantity: Quantity::Deflection { at: 0.5 },
                bound: 0.3,
            }),
            ..Default::default()
        };
        let br = switch_from_critical(&d, &crit, 1.0, opts).unwrap().run();
        assert!(
            matches!(br.stop, StopReason::MonitorBound { .. }),
            "{law} {s}: {}",
            br.stop
        );
        let w: Vec<f64> = br
            .points
            .iter()
            .map(|p| measures(&d, &p.u).mid_deflection)
            .collect();
        if s == 5.0 {
            for i in 1..br.points.len() {
                assert!(w[i] > w[i - 1], "{law}: deflection grows");
                assert!(
                    br.points[i].p < br.points[i - 1].p,
                    "{law}: dp/dw < 0 at {i}"
                );
                if br.points[i].special.is_none() {
                    assert_eq!(br.points[i].stability_index, Some(1), "{law}: unstable");
                }
            }
            assert!(br.points.last().unwrap().p / crit.p < 0.8);
        } else {
            for p in &br.points {
                assert!((p.p / crit.p - 1.0).abs() < 0.02, "{law}: {}", p.p / crit.p);
            }
        }
    }
}
