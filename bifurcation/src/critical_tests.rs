//! Discrete critical loads against the closed forms of `softbeam-model` (theory Sec. 8), their
//! observed convergence order, and a published value without closed form (Greenhill).

use crate::critical::{critical_points, CriticalError, CriticalKind, CriticalOptions};
use crate::linear_buckling::linear_buckling;
use softbeam_incremental::{
    ColumnSupports, Discretisation, Load, LoadKind, Resolution, Scene, Support,
};
use softbeam_model::analytic::buckling::closed_form;
use softbeam_model::LawKind;

fn discrete(
    law: LawKind,
    bc: ColumnSupports,
    s: f64,
    ne: usize,
    order: usize,
    count: usize,
) -> Vec<f64> {
    let sc = Scene::column(
        law,
        s,
        bc,
        Resolution {
            elements: ne,
            order,
        },
    );
    let d = Discretisation::new(&sc).unwrap();
    let r = critical_points(&d, count, &CriticalOptions::default()).unwrap();
    for c in &r.points {
        assert_eq!(c.kind, CriticalKind::Bifurcation, "{law} {bc}: {c:?}");
        assert!(c.localised);
        assert!(c.load_alignment < 1e-6, "{c:?}");
    }
    r.points.iter().map(|c| c.p).collect()
}

fn observed_order(law: LawKind, bc: ColumnSupports, order: usize, ns: [usize; 3]) -> f64 {
    let exact = closed_form(law, bc, 10.0, 1).unwrap().load;
    let e: Vec<f64> = ns
        .iter()
        .map(|&n| (discrete(law, bc, 10.0, n, order, 1)[0] / exact - 1.0).abs())
        .collect();
    (e[1] / e[2]).log2()
}

#[test]
fn critical_loads_converge_at_the_theoretical_order() {
    // Lagrange degree p with p-point Gauss: energy error O(h^p), eigenvalues O(h^2p);
    // cubic Hermite: O(h^4). Observed on meshes 4-8-16 (p = 1: 8-16-32) at L/H = 10, mode 1;
    // +-0.3 allows for the pre-asymptotic range.
    let o1 = observed_order(LawKind::Timoshenko, ColumnSupports::Pinned, 1, [8, 16, 32]);
    assert!((o1 - 2.0).abs() < 0.3, "p=1: {o1}");
    let o2 = observed_order(LawKind::Timoshenko, ColumnSupports::Pinned, 2, [4, 8, 16]);
    assert!((o2 - 4.0).abs() < 0.3, "p=2: {o2}");
    let o3 = observed_order(
        LawKind::Timoshenko,
        ColumnSupports::Cantilever,
        3,
        [2, 4, 8],
    );
    assert!((o3 - 6.0).abs() < 0.4, "p=3: {o3}");
    let oh = observed_order(
        LawKind::EulerBernoulli,
        ColumnSupports::Cantilever,
        2,
        [4, 8, 16],
    );
    assert!((oh - 4.0).abs() < 0.3, "hermite: {oh}");
}

#[test]
fn fine_meshes_reach_the_closed_forms_to_1e_8() {
    // Every law, every support pair, modes 1-3 where the law has them (EB has no mode 3 pinned
    // at L/H = 10: theory Sec. 8 threshold). p = 3 with 48 elements (Hermite: 320): discretisation
    // error below 1e-8 for modes 1-2 and 3e-8 for mode 3 (h^6 resp. h^4 from the measured
    // errors at 32 elements), round-off ~1e-12.
    for law in [
        LawKind::Timoshenko,
        LawKind::TimoshenkoExact,
        LawKind::EulerBernoulli,
        LawKind::Linear,
        LawKind::LinearUnshearable,
    ] {
        for bc in [
            ColumnSupports::Pinned,
            ColumnSupports::Clamped,
            ColumnSupports::Cantilever,
        ] {
            let exact: Vec<f64> = (1..=3)
                .map_while(|m| closed_form(law, bc, 10.0, m).ok().map(|c| c.load))
                .collect();
            let hermite = law.law().shear() == softbeam_model::Constraint::Fixed;
            for (m, e) in exact.iter().enumerate() {
                // Lagrange p = 3, 48 elements: O(h^6), below 1e-8 for modes 1-2 and 3e-8 for
                // mode 3. Hermite: O(h^4) with a round-off floor that rises as N^4 (5e-8 at 320
                // elements for the cantilever), so 1e-8 is not reachable for every case near
                // the EB threshold (clamped mode 1 at L/H = 10 is c = 0.13 of 0.25): 3e-8.
                let (ne, order, tol) = match (hermite, m) {
                    (false, 0 | 1) => (48, 3, 1e-8),
                    (false, _) => (48, 3, 3e-8),
                    (true, 0 | 1) => (160, 2, 3e-8),
                    (true, _) => (320, 2, 3e-8),
                };
                let got = discrete(law, bc, 10.0, ne, order, m + 1)[m];
                assert!(
                    (got / e - 1.0).abs() < tol,
                    "{law} {bc} mode {}: {got} vs {e}",
                    m + 1
                );
            }
        }
    }
}

#[test]
fn short_and_very_slender_beams_keep_their_accuracy() {
    // L/H = 1 (cantilever: Timoshenko threshold 0.907) and L/H = 2 (pinned): 1e-9.
    for (law, bc, s, ne) in [
        (LawKind::Timoshenko, ColumnSupports::Cantilever, 1.0, 64),
        (LawKind::Timoshenko, ColumnSupports::Pinned, 2.0, 64),
        // Unshearable elements carry no shear constraint: full accuracy at L/H = 1e5
        // (128 Hermite elements: discretisation error ~5e-10).
        (LawKind::EulerBernoulli, ColumnSupports::Pinned, 1e5, 128),
    ] {
        let exact = closed_form(law, bc, s, 1).unwrap().load;
        let got = discrete(law, bc, s, ne, 3, 1)[0];
        assert!(
            (got / exact - 1.0).abs() < 1e-9,
            "{law} {bc} s={s}: {got} vs {exact}"
        );
    }
    // Shearable elements at L/H = 1e5: the assembled tangent is dominated by the shear
    // stiffness (GA L^2 / EI = 3 s^2 = 3e10), so inertia and eigenvalues of K lose accuracy;
    // the test function is evaluated as a strain-form Rayleigh quotient, which keeps it:
    // measured 8.7e-9 with 16 cubic elements (2.4e-7 with 64, where the eigenvector from the
    // assembled K degrades). Critical strain 1 - a to the same relative accuracy.
    for law in [LawKind::Timoshenko, LawKind::Linear] {
        let exact = closed_form(law, ColumnSupports::Pinned, 1e5, 1).unwrap();
        let sc = Scene::column(
            law,
            1e5,
            ColumnSupports::Pinned,
            Resolution {
                elements: 16,
                order: 3,
            },
        );
        let d = Discretisation::new(&sc).unwrap();
        let c = &critical_points(&d, 1, &CriticalOptions::default())
            .unwrap()
            .points[0];
        assert!(
            (c.p / exact.load - 1.0).abs() < 2e-8,
            "{law}: {} vs {}",
            c.p,
            exact.load
        );
        assert!(
            (c.strain_mid / exact.strain - 1.0).abs() < 2e-8,
            "{law}: strain {}",
            c.strain_mid
        );
    }
}

#[test]
fn no_critical_point_below_the_law_threshold_is_a_typed_outcome() {
    // Timoshenko pinned has no bifurcation for L/H < pi/sqrt 3 = 1.81 (theory Sec. 8).
    let sc = Scene::column(
        LawKind::Timoshenko,
        1.5,
        ColumnSupports::Pinned,
        Resolution {
            elements: 8,
            order: 2,
        },
    );
    let d = Discretisation::new(&sc).unwrap();
    let e = critical_points(&d, 1, &CriticalOptions::default()).unwrap_err();
    assert!(!e.to_string().contains("NaN"), "{e}");
    // The scan ends without a single critical point, and says how far it searched.
    match &e {
        crate::critical::CriticalError::NotFound {
            found, searched_to, ..
        } => assert!(
            found.is_empty() && searched_to.is_finite() && *searched_to > 0.0,
            "{e}"
        ),
        other => panic!("expected NotFound, got {other}"),
    }
}

/// Clamped-free column under its own weight (axial dead load per reference length towards the
/// clamp), load parameter `q L / (mu B H)`.
fn self_weight_column(law: LawKind, s: f64, ne: usize) -> Scene {
    Scene {
        law,
        slenderness: s,
        left: Support::Clamped,
        right: Support::Free,
        loads: vec![Load::scaled(LoadKind::Distributed { force: [-1.0, 0.0] })],
        resolution: Resolution {
            elements: ne,
            order: 3,
        },
    }
}

#[test]
fn greenhill_self_weight_column() {
    // Greenhill (1881), Timoshenko & Gere, Theory of Elastic Stability, Sec. 2.10:
    // (q L^3 / EI)_cr = 7.837 for the linear law; the exact value (1.5 j)^2 with j the first
    // zero of J_{-1/3} is 7.83735. At L/H = 1000 extensibility and shear shift it by O(1e-6).
    let s = 1000.0;
    let d = Discretisation::new(&self_weight_column(LawKind::Linear, s, 32)).unwrap();
    let r = critical_points(&d, 1, &CriticalOptions::default()).unwrap();
    let q_ei = 3.0 * s * s * r.points[0].p;
    assert!((q_ei / 7.83735 - 1.0).abs() < 2e-5, "{q_ei}");
    assert_eq!(r.points[0].kind, CriticalKind::Bifurcation);
}

/// The pinned linear-law column at `L/H = 1000` on 16 cubic elements.
fn slender_linear_column() -> Discretisation {
    Discretisation::new(&Scene::column(
        LawKind::Linear,
        1000.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 16,
            order: 3,
        },
    ))
    .unwrap()
}

#[test]
fn linearised_buckling_agrees_with_the_finite_strain_load_for_slender_linear_beams() {
    // For the linear law at L/H = 1000 pre-buckling deformation is O(P/EA) = O(1e-6): the
    // linearised and the finite-strain critical loads agree to that order.
    let d = slender_linear_column();
    let lin = linear_buckling(&d, 2).unwrap();
    let fin = critical_points(&d, 2, &CriticalOptions::default()).unwrap();
    for (l, f) in lin.iter().zip(&fin.points) {
        assert!((l.p / f.p - 1.0).abs() < 1e-5, "{} vs {}", l.p, f.p);
    }
}

#[test]
fn an_unmet_linearised_tolerance_is_an_error_that_keeps_the_estimate() {
    // rtol 1e-15 is below the Ritz values' round-off floor (they jitter by ~1e-9 here), so
    // the 500-sweep budget runs out: an error, not silently unconverged values, carrying
    // the last sweep's first load. It agrees with the converged one (steady to 1e-8 over two
    // sweeps, jitter up to 6e-9) to 1e-7: ten times the converged value's own tolerance.
    let d = slender_linear_column();
    let converged = linear_buckling(&d, 1).unwrap();
    match crate::linear_buckling::linear_buckling_to(&d, 1, 1e-15) {
        Err(crate::linear_buckling::LinearBucklingError::NotConverged {
            sweeps,
            estimate: Some(p),
            ..
        }) => {
            assert_eq!(sweeps, 500);
            assert!(
                (p / converged[0].p - 1.0).abs() < 1e-7,
                "{p} vs {}",
                converged[0].p
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_newton_failure_on_the_fundamental_path_is_not_a_limit_point() {
    // One Newton iteration per load step cannot follow the pinned column's (fold-free,
    // uniformly compressed) fundamental path: a solver failure. The former code reported it as
    // "a limit point near p = 0".
    let d = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        10.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 8,
            order: 2,
        },
    ))
    .unwrap();
    let opts = CriticalOptions {
        newton: softbeam_incremental::NewtonOptions {
            max_iterations: 1,
            ..CriticalOptions::default().newton
        },
        ..CriticalOptions::default()
    };
    match critical_points(&d, 1, &opts) {
        Err(CriticalError::Solve {
            last: Some(last),
            source,
            ..
        }) => {
            assert_eq!(last.u.len(), d.ndof());
            assert!(last.p.is_finite() && last.p >= 0.0, "{}", last.p);
            assert!(
                matches!(
                    source,
                    softbeam_incremental::SolveError::Diverged { .. }
                        | softbeam_incremental::SolveError::Stagnated { .. }
                ),
                "{source}"
            );
        }
        other => panic!("expected a solver failure with the last state, got {other:?}"),
    }
}

#[test]
fn a_fold_of_the_fundamental_path_is_a_limit_point_at_the_moment_capacity() {
    // Pure bending by end couples C / (mu B H^2) = p, -p: the paper's law has the moment
    // capacity 1/6 (closed form, `moment_capacity`), a fold of the fundamental path (uniform
    // state, exact on any mesh). It is confirmed by continuation and located to the
    // continuation's localisation tolerance (1e-9, relative).
    use softbeam_incremental::End;
    use softbeam_model::analytic::bending::moment_capacity;
    let cap = moment_capacity(LawKind::Timoshenko.law(), 0.0)
        .unwrap()
        .unwrap()
        .moment;
    let d = Discretisation::new(&Scene {
        law: LawKind::Timoshenko,
        slenderness: 10.0,
        left: Support::Pinned,
        right: Support::ROLLER_X,
        loads: vec![
            Load::scaled(LoadKind::EndMoment {
                end: End::Right,
                moment: 1.0,
            }),
            Load::scaled(LoadKind::EndMoment {
                end: End::Left,
                moment: -1.0,
            }),
        ],
        resolution: Resolution {
            elements: 8,
            order: 2,
        },
    })
    .unwrap();
    let opts = CriticalOptions {
        initial_step: Some(0.01),
        max_load: Some(1.0),
        ..CriticalOptions::default()
    };
    match critical_points(&d, 1, &opts) {
        Err(CriticalError::LimitPoint {
            p,
            bracket,
            localised,
            ..
        }) => {
            assert!(localised);
            assert!((p / cap - 1.0).abs() < 1e-8, "{p} vs {cap}");
            assert!(bracket.0 <= p && p <= bracket.1, "{bracket:?}");
        }
        other => panic!("expected the limit point, got {other:?}"),
    }
}

#[test]
fn localised_is_set_from_the_bracket_not_assumed() {
    // Brent's bracket cannot shrink below ~4 eps |p|: asked for rtol = 1e-20, no point can
    // honestly be called localised (the former code set `localised = true` unconditionally).
    // At the default rtol = 1e-10 it is, and the load agrees with the former one.
    let d = Discretisation::new(&Scene::column(
        LawKind::Linear,
        20.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 8,
            order: 2,
        },
    ))
    .unwrap();
    let loose = critical_points(&d, 1, &CriticalOptions::default()).unwrap();
    assert!(loose.points[0].localised);
    let tight = critical_points(
        &d,
        1,
        &CriticalOptions {
            rtol: 1e-20,
            ..CriticalOptions::default()
        },
    )
    .unwrap();
    assert!(!tight.points[0].localised, "{:?}", tight.points[0].p);
    // Both are the same crossing to the looser tolerance.
    assert!((tight.points[0].p / loose.points[0].p - 1.0).abs() < 1e-9);
}

/// The fast path and the scan on one column: both results (or both failures' kinds), and the
/// fast path's method.
fn fast_and_scan(
    law: LawKind,
    bc: ColumnSupports,
    s: f64,
    res: Resolution,
    count: usize,
) -> (
    Result<crate::critical::CriticalReport, CriticalError>,
    Result<crate::critical::CriticalReport, CriticalError>,
) {
    let d = Discretisation::new(&Scene::column(law, s, bc, res)).unwrap();
    let fast = critical_points(&d, count, &CriticalOptions::default());
    let scan = critical_points(
        &d,
        count,
        &CriticalOptions {
            fast_path: false,
            ..CriticalOptions::default()
        },
    );
    (fast, scan)
}

#[test]
fn the_fast_path_agrees_with_the_scan_to_1e_10() {
    // Timoshenko (Lagrange), Euler-Bernoulli (Hermite) and the linear law, every support pair,
    // L/H = 3, 5, 20, 100, modes 1-3 (fewer where the law has fewer: then the scan's outcome
    // is the fast path's too, through its fallback).
    use crate::critical::SearchMethod;
    let mut newton = 0;
    let mut total = 0;
    for law in [
        LawKind::Timoshenko,
        LawKind::EulerBernoulli,
        LawKind::Linear,
    ] {
        for bc in [
            ColumnSupports::Pinned,
            ColumnSupports::Clamped,
            ColumnSupports::Cantilever,
        ] {
            for s in [3.0, 5.0, 20.0, 100.0] {
                let res = Resolution {
                    elements: 16,
                    order: 2,
                };
                // The modes the law has at this L/H (closed form), at most 3.
                let count = (1..=3)
                    .take_while(|&m| closed_form(law, bc, s, m).is_ok())
                    .count();
                if count == 0 {
                    continue;
                }
                let (fast, scan) = fast_and_scan(law, bc, s, res, count);
                total += 1;
                match (&fast, &scan) {
                    (Ok(f), Ok(r)) => {
                        assert_eq!(f.points.len(), r.points.len());
                        for (a, b) in f.points.iter().zip(&r.points) {
                            assert_eq!(a.order, b.order);
                            assert_eq!(a.kind, b.kind);
                            assert!(a.localised, "{law} {bc} s={s}: {a:?}");
                            assert!(
                                (a.p / b.p - 1.0).abs() <= 1e-10,
                                "{law} {bc} s={s} mode {}: fast {} vs scan {} ({:e})",
                                a.order,
                                a.p,
                                b.p,
                                a.p / b.p - 1.0
                            );
                            // The same mode, up to sign.
                            let c: f64 = a.mode.iter().zip(&b.mode).map(|(x, y)| x * y).sum();
                            assert!((c.abs() - 1.0).abs() < 1e-6, "{law} {bc} s={s}: {c}");
                        }
                        if f.method == SearchMethod::Newton {
                            newton += 1;
                        } else {
                            println!(
                                "{law} {bc} s={s}: {:?} {:?}",
                                f.method,
                                f.points.iter().map(|c| c.p).collect::<Vec<_>>()
                            );
                        }
                    }
                    (Err(e), Err(g)) => {
                        println!("{law} {bc} s={s}: both fail: {e}");
                        assert_eq!(
                            std::mem::discriminant(e),
                            std::mem::discriminant(g),
                            "{law} {bc} s={s}: {e} vs {g}"
                        );
                    }
                    _ => panic!("{law} {bc} s={s}: fast {fast:?} vs scan {scan:?}"),
                }
            }
        }
    }
    println!("fast path used in {newton} of {total} cases");
}

#[test]
fn the_fast_path_confirms_the_mode_number_by_inertia() {
    // Each point's order is the stability index just past it: equilibria solved 0.2% below and
    // above give index k - 1 and k.
    use crate::critical::SearchMethod;
    use softbeam_incremental::{solve, Linearisation, NewtonOptions, Stats};
    for (law, bc) in [
        (LawKind::Timoshenko, ColumnSupports::Pinned),
        (LawKind::EulerBernoulli, ColumnSupports::Clamped),
        (LawKind::Linear, ColumnSupports::Cantilever),
    ] {
        let d = Discretisation::new(&Scene::column(
            law,
            20.0,
            bc,
            Resolution {
                elements: 16,
                order: 2,
            },
        ))
        .unwrap();
        let r = critical_points(&d, 3, &CriticalOptions::default()).unwrap();
        assert_eq!(r.method, SearchMethod::Newton, "{law} {bc}");
        for (i, c) in r.points.iter().enumerate() {
            assert_eq!(c.order, i + 1);
            assert!(c.bracket.0 < c.p && c.p < c.bracket.1);
            for (f, want) in [(1.0 - 2e-3, i), (1.0 + 2e-3, i + 1)] {
                // (Not from the critical state itself, where K is singular.)
                let guess: Vec<f64> = c.state.iter().map(|v| f * v).collect();
                let e = solve(
                    &d,
                    &guess,
                    f * c.p,
                    &NewtonOptions::default(),
                    &mut Stats::default(),
                )
                .unwrap();
                let lin = Linearisation::at(&d, &e.u, e.p).unwrap();
                assert_eq!(
                    d.stability_index(&lin.factor),
                    Some(want),
                    "{law} {bc} mode {} at {f} p_c",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn the_fast_path_falls_back_to_the_scan_and_says_why() {
    // Timoshenko cantilever at L/H = 5: the linearised estimate of mode 3 (1.43) is far from the
    // finite-strain load (3.01), where the tangent's eigenvalue nearest zero does not decrease:
    // no confirmed point, the scan runs, and the report names the reason.
    use crate::critical::SearchMethod;
    let res = Resolution {
        elements: 16,
        order: 2,
    };
    let (fast, scan) = fast_and_scan(LawKind::Timoshenko, ColumnSupports::Cantilever, 5.0, res, 3);
    let (fast, scan) = (fast.unwrap(), scan.unwrap());
    match &fast.method {
        SearchMethod::Scan {
            fallback: Some(why),
        } => assert!(why.contains("linearised estimate"), "{why}"),
        other => panic!("expected a fallback, got {other:?}"),
    }
    assert_eq!(scan.method, SearchMethod::Scan { fallback: None });
    // The fallback is the scan: the same points; its counters include the attempt.
    assert_eq!(fast.points, scan.points);
    assert!(fast.stats.factorisations > scan.stats.factorisations);
    // An unattainable rtol is not tried (the scan reports the point as not localised).
    let d = Discretisation::new(&Scene::column(
        LawKind::Linear,
        20.0,
        ColumnSupports::Pinned,
        res,
    ))
    .unwrap();
    let tight = critical_points(
        &d,
        1,
        &CriticalOptions {
            rtol: 1e-20,
            ..CriticalOptions::default()
        },
    )
    .unwrap();
    assert!(matches!(
        &tight.method,
        SearchMethod::Scan { fallback: Some(why) } if why.contains("floor")
    ));
}
