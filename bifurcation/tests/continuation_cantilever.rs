//! Cantilever under a dead vertical tip force (issue 4 scene 2): `p = F / (mu B H)`,
//! `F L^2 / EI = 3 s^2 p`, traced from the unloaded state up to `F L^2 / EI = 10`.
//!
//! References: the elastica by shooting (`common::cantilever_elastica`, RK4 + bisection,
//! ~1e-14), inextensible (Mattiasson's table is this problem) and with the law's stretch
//! `lambda = 1 - (F/EA) sin(theta)` (exact for `linear-unshearable`).

mod common;

use softbeam_bifurcation::continuation::*;
use softbeam_incremental::*;
use softbeam_model::LawKind;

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

fn trace(d: &Discretisation, max_ei: f64, ds_max: f64) -> Branch {
    let s = d.slenderness();
    let p_ref = 1.0 / (3.0 * s * s);
    let opts = ContinuationOptions {
        ds0: 0.1,
        ds_max,
        max_points: 400,
        p_max: max_ei * p_ref,
        ..Default::default()
    };
    Continuation::new(d, &vec![0.0; d.ndof()], 0.0, opts)
        .unwrap()
        .run()
}

#[test]
fn slender_cantilever_matches_the_elastica() {
    // L/H = 1000, linear-unshearable, 128 Hermite elements (64 give 1.0e-6 against the extensible
    // elastica: membrane locking).
    // - against the extensible elastica of the same law: discretisation error only;
    // - against the inextensible elastica (Mattiasson): plus O(F/EA) = alpha/(12 s^2) <= 8.3e-7.
    let s = 1000.0;
    let d = cantilever(LawKind::LinearUnshearable, s, 128);
    let br = trace(&d, 10.0, 1.0);
    assert!(
        matches!(br.stop, StopReason::LoadBound { .. }),
        "{}",
        br.stop
    );
    assert!(br.special_points.is_empty(), "{:?}", br.special_points);
    let (mut e_ext, mut e_inext) = (0.0f64, 0.0f64);
    for pt in &br.points[1..] {
        let alpha = load_ei(&d, pt.p);
        let m = measures(&d, &pt.u);
        let got = [m.tip_x, m.tip_y, m.tip_rotation];
        let ext = common::cantilever_elastica(alpha, pt.p / 4.0, 4000);
        let inext = common::cantilever_elastica(alpha, 0.0, 4000);
        for (g, (a, b)) in got
            .iter()
            .zip([(ext.0, inext.0), (ext.1, inext.1), (ext.2, inext.2)])
        {
            e_ext = e_ext.max((g - a).abs());
            e_inext = e_inext.max((g - b).abs());
        }
        assert_eq!(pt.stability_index, Some(0));
    }
    let last = br.points.last().unwrap();
    assert!((load_ei(&d, last.p) - 10.0).abs() < 1e-10);
    // Measured: 1.8e-8 and 6.5e-7.
    assert!(e_ext < 1e-7, "vs extensible elastica: {e_ext:.3e}");
    assert!(e_inext < 1e-6, "vs inextensible elastica: {e_inext:.3e}");
}

#[test]
fn short_timoshenko_cantilever_reaches_its_moment_capacity_at_a_fold() {
    // Spec Secs. 4, 12: at L/H = 5 the paper's law reaches its moment capacity at the clamp
    // near F L^2/EI = 4.5: the path has a fold there (localised), after the first loss of
    // convexity at the clamp, and continues beyond it (on a mesh-dependent kinked path).
    for ne in [32, 64] {
        let d = cantilever(LawKind::Timoshenko, 5.0, ne);
        let br = trace(&d, 10.0, 0.5);
        assert!(
            matches!(br.stop, StopReason::LoadBound { .. }),
            "{}",
            br.stop
        );
        let kinds: Vec<&str> = br.specials().map(|(_, s)| s.kind.name()).collect();
        assert_eq!(kinds.first(), Some(&"limit"), "{kinds:?}");
        let (cvx, sp) = br.specials().next().unwrap();
        match &sp.kind {
            SpecialKind::LawLimit(LawLimitEvent::NonConvex { x, strain }) => {
                assert!(*x < 2.0 / ne as f64, "at the clamp: {x}");
                // Moment maximum of the law at this a: 5 kappa^2 = a^8 + 3 a^4.
                let a = strain.a();
                let kc = ((a.powi(8) + 3.0 * a.powi(4)) / 5.0).sqrt();
                // Localised to 1e-9 of the step: the located curvature is the law's maximum to
                // 1e-9 (measured 1.3e-14 and 1.1e-15 by regula falsi on the convexity margin,
                // 7-8 corrections; 1e-11 by the bisection before, 30 corrections).
                assert!(sp.localised);
                assert!((strain.kappa.abs() - kc).abs() < 1e-9 * kc, "{strain:?}");
                assert!(
                    sp.iterations <= 15,
                    "{} localisation iterations",
                    sp.iterations
                );
            }
            k => panic!("{k:?}"),
        }
        let (fold, fsp) = br
            .specials()
            .find(|(_, s)| s.kind == SpecialKind::Fold)
            .expect("fold");
        assert!(fsp.localised);
        assert!(fold.s > cvx.s);
        let ei = load_ei(&d, fold.p);
        assert!(ei > 4.5 && ei < 5.0, "fold at F L^2/EI = {ei}");
        // Root moment at the fold against the capacity 1/6 (at N_n = 0): within 2% (measured
        // +1.0% at 32 elements, the fold being mesh-dependent past the convexity loss).
        let m = measures(&d, &fold.u);
        let root = fold.p * 5.0 * (1.0 + m.tip_x);
        assert!((root * 6.0 - 1.0).abs() < 0.02, "root moment {root}");
        // Stable up to the fold, unstable just after it.
        let i = br.points.iter().position(|p| p.step == fold.step).unwrap();
        assert!(br.points[1..i].iter().all(|p| p.stability_index == Some(0)));
        assert_eq!(br.points[i + 1].stability_index, Some(1));
        assert!(br.points[i + 1].p < fold.p);
    }
}
