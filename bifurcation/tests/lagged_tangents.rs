//! Lagged tangents (`ContinuationOptions::lagged_tangent_step`): a point may keep the previous
//! Newton iterate's factorisation for its tangent and stability index. These tests trace the
//! same paths with exact tangents (`lagged_tangent_step = 0`), with the default lag and with
//! an aggressive one (`1e-3`, ten thousand times the default, so that lagged indices and fold
//! signs are often wrong) and require the same special points: kinds, index changes, and loads
//! to the localisation's accuracy. The aggressive lag must go through the verification of
//! lagged points, and undo steps, on the way.

mod common;

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;

fn res(elements: usize) -> Resolution {
    Resolution { elements, order: 2 }
}

/// A special point's kind, index change, load and arclength.
type Special = (SpecialKind, (Option<usize>, Option<usize>), f64, f64);

/// The special points past the start.
fn specials(br: &Branch) -> Vec<Special> {
    br.specials()
        .filter(|(p, _)| p.step > 0)
        .map(|(p, sp)| (sp.kind.clone(), sp.index_change, p.p, p.s))
        .collect()
}

/// Runs `run` with the exact, default and aggressive lags and compares their special points
/// (`p_scale`: the load scale of the comparison; `tol`: the tolerance on the loads, relative
/// to it). Returns the three branches.
///
/// Tolerance `2e-8 p_scale` where the localisation resolves the load: each run localises its
/// special points to `localisation_tol = 1e-9` of the bracketing step in arclength (steps here
/// are at most 1, and `|dp/ds| <= p_ref`), and its points are Newton solutions to
/// `rtol = 1e-10`; the runs step differently, so the two errors do not cancel. Measured on
/// the columns: at most 7.4e-11 of the load scale (see the output).
///
/// The slender elastica's second branch point (`p = 7.1876e-6`) is fixed only to the
/// localisation's floor there: across its final bracket the test function, the eigenvalue of
/// `K` nearest zero, is at the round-off level of `K` (`|lambda| <= 3e-14`, changing sign
/// erratically between probes `1e-9` of a step apart), which fixes the load to about `1e-8`
/// of it (noise over slope). Measured 2026-12-25 over 18 runs that step differently (exact,
/// default and aggressive lags; second- and third-order predictors; `ds0` 0.005 and 0.0049,
/// `ds_max` 0.01 and 0.0099): all within 3.1e-8 of the load of each other, 6.8e-8 of
/// `P_cr`. Its tolerance is that floor with a margin of 1.5: `1e-7 P_cr` (measured here with
/// the default third-order predictor: 9.1e-9 and 8.2e-9 of `P_cr`). With the third-order
/// predictor and neither the verified base's own tangent (`Continuation::verify_base`) nor
/// the stagnation condition after two Newton steps (`palc::correct`), the default lag put
/// it 1e-6 of `P_cr` away; either one alone brings it back within the floor.
fn compare_lags(tag: &str, p_scale: f64, tol: f64, run: impl Fn(f64) -> Branch) -> [Branch; 3] {
    let exact = run(0.0);
    let default = run(ContinuationOptions::default().lagged_tangent_step);
    let aggressive = run(1e-3);
    let reference = specials(&exact);
    assert!(!reference.is_empty(), "{tag}: no special point to compare");
    for (name, br) in [("default", &default), ("aggressive", &aggressive)] {
        let got = specials(br);
        println!(
            "{tag}, {name} lag: {} points ({} exact), {} factorisations ({} exact), {:?}",
            br.points.len(),
            exact.points.len(),
            br.stats.factorisations,
            exact.stats.factorisations,
            br.lag
        );
        assert_eq!(
            got.len(),
            reference.len(),
            "{tag}, {name}: {got:?} vs {reference:?}"
        );
        for (g, r) in got.iter().zip(&reference) {
            // (Kinds compared without their payload: a convexity loss carries its strain.)
            assert_eq!(
                std::mem::discriminant(&g.0),
                std::mem::discriminant(&r.0),
                "{tag}, {name}: kinds {:?} vs {:?}",
                g.0,
                r.0
            );
            assert_eq!(g.1, r.1, "{tag}, {name}: index changes");
            let e = (g.2 - r.2).abs() / p_scale;
            println!("  {:?} at p = {:.12e}: {e:.2e} of the load scale", r.0, r.2);
            assert!(
                e <= tol,
                "{tag}, {name}: {:?} at p = {} vs {}",
                r.0,
                g.2,
                r.2
            );
        }
        assert_eq!(
            std::mem::discriminant(&br.stop),
            std::mem::discriminant(&exact.stop),
            "{tag}, {name}: stop {} vs {}",
            br.stop,
            exact.stop
        );
        // Points in order along the branch (held-back points delivered once, in order).
        for w in br.points.windows(2) {
            assert!(w[1].s >= w[0].s, "{tag}, {name}: arclength decreases");
            assert_eq!(w[1].step, w[0].step + 1);
        }
    }
    assert!(
        default.lag.lagged_points > 0 && default.stats.factorisations < exact.stats.factorisations,
        "{tag}: the default lag saves factorisations"
    );
    assert_eq!(exact.lag, LagStats::default(), "{tag}: no lag at 0");
    [exact, default, aggressive]
}

/// The post-buckled pinned column (Timoshenko, L/H 10, 40 quadratic elements) from its first
/// critical point: folds and branch points of the higher modes come as the ends approach.
///
/// Steps at most 0.05: at `p = 0.02227` and `0.02202`, `0.076` apart in arclength, an
/// eigenvalue of `K` dips below zero and back (index 2 -> 3 -> 2, two branch points, found
/// at the same loads by every run with steps of at most 0.02). A step that contains both
/// shows no index change, and the detection, which compares the index at the step's ends,
/// does not see them. With the default step bounds the exact-tangent runs stepped over the
/// pair and the aggressive lag (third-order predictor) did not; the bound makes every run
/// resolve it, so the comparison is of the lag alone.
#[test]
fn post_buckled_column_keeps_its_special_points() {
    let s = 10.0;
    let d = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        s,
        ColumnSupports::Pinned,
        res(40),
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let runs = compare_lags("post-buckled column", crit.p, 2e-8, |lag| {
        let opts = ContinuationOptions {
            max_points: 2600,
            ds_max: 0.05,
            lagged_tangent_step: lag,
            ..Default::default()
        };
        switch_from_critical(&d, &crit, 1.0, opts).unwrap().run()
    });
    assert!(runs[2].lag.verified > 0, "the aggressive lag is verified");
}

/// The imperfect Euler-Bernoulli column (L/H 10, midspan force 2e-5): two folds within 6e-5
/// of `p_cr` of each other (`continuation_robustness`).
#[test]
fn imperfect_column_keeps_its_two_folds() {
    let s = 10.0;
    let mut sc = Scene::column(LawKind::EulerBernoulli, s, ColumnSupports::Pinned, res(32));
    sc.loads.push(Load::fixed(LoadKind::PointForce {
        at: 0.5,
        force: [0.0, 2e-5],
    }));
    let d = Discretisation::new(&sc).unwrap();
    let p_scale = 1.0 / (3.0 * s * s);
    let runs = compare_lags("imperfect column", p_scale, 2e-8, |lag| {
        let opts = ContinuationOptions {
            ds0: 0.01,
            max_points: 400,
            monitor: Some(MonitorBound {
                quantity: Quantity::Deflection { at: 0.5 },
                bound: 0.25,
            }),
            lagged_tangent_step: lag,
            ..Default::default()
        };
        Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
            .unwrap()
            .run()
    });
    let folds = specials(&runs[0])
        .iter()
        .filter(|s| s.0 == SpecialKind::Fold)
        .count();
    assert_eq!(folds, 2);
}

/// The pinned elastica at L/H 1e3 (linear-unshearable, 32 Hermite elements, steps <= 0.01)
/// to 150 degrees: the branch point where the ends meet. Its bending eigenvalues are ~1e-6 of
/// the membrane scale, so a lag of `1e-3` of the state moves them by far more than their
/// size near the branch point.
#[test]
fn slender_elastica_keeps_its_branch_point() {
    let s = 1e3;
    let d = Discretisation::new(&Scene::column(
        LawKind::LinearUnshearable,
        s,
        ColumnSupports::Pinned,
        res(32),
    ))
    .unwrap();
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let runs = compare_lags("slender elastica", crit.p, 1e-7, |lag| {
        let opts = ContinuationOptions {
            ds0: 0.005,
            ds_max: 0.01,
            max_points: 3000,
            monitor: Some(MonitorBound {
                quantity: Quantity::Rotation { at: 0.0 },
                bound: 150f64.to_radians(),
            }),
            lagged_tangent_step: lag,
            ..Default::default()
        };
        switch_from_critical(&d, &crit, 1.0, opts).unwrap().run()
    });
    assert!(runs[2].lag.verified > 0, "the aggressive lag is verified");
}
