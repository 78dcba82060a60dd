//! The plane-strain strip driven by the unchanged solvers of this crate (issue 10).

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_incremental::strip::StripElement;
use softbeam_incremental::{
    solve, Discretisation, Linearisation, NewtonOptions, Resolution, Scene, Stats, StripResolution,
};
use softbeam_model::analytic::buckling::Support as ColumnSupports;
use softbeam_model::slab::slab_critical;
use softbeam_model::LawKind;

fn platen_column(s: f64, nx: usize, ny: usize) -> Discretisation {
    platen_column_of(StripElement::Quadrilateral, s, nx, ny)
}

fn platen_column_of(element: StripElement, s: f64, nx: usize, ny: usize) -> Discretisation {
    let sc = Scene::platen_column(
        LawKind::Timoshenko,
        s,
        Resolution {
            elements: nx,
            order: 2,
        },
    );
    Discretisation::plane_strain(
        &sc,
        StripResolution {
            thickness_elements: ny,
            grading: 1.0,
            element,
        },
    )
    .unwrap()
}

#[test]
fn platen_strip_critical_load_is_the_slab_closed_form() {
    // Mode 1 at L/H = 5 between two platens (the slab's own boundary conditions). Observed
    // discretisation error of the Q2/P1 strip: 2.3e-4 at 10 x 2 elements, 4.6e-5 at 20 x 4;
    // the tolerance 1e-4 at 20 x 4 is that error with margin, and refining must reduce it.
    let exact = slab_critical(ColumnSupports::Pinned, 5.0, 1).unwrap();
    let err = |nx: usize, ny: usize| {
        let d = platen_column(5.0, nx, ny);
        let r = critical_points(&d, 1, &CriticalOptions::default()).unwrap();
        let c = &r.points[0];
        assert!(c.localised && c.load_alignment < 1e-6, "{c:?}");
        // The stability index (negative pivots minus the pressure dofs) is 0 below the
        // critical load and 1 above it; the raw pivot count carries the n_p pressure pivots.
        for (f, index) in [(0.9, 0), (1.1, 1)] {
            let p = f * c.p;
            let mut st = Stats::default();
            let eq = solve(
                &d,
                &vec![0.0; d.ndof()],
                p,
                &NewtonOptions::default(),
                &mut st,
            )
            .unwrap();
            let lin = Linearisation::at(&d, &eq.u, p).unwrap();
            assert_eq!(d.stability_index(&lin.factor), Some(index), "p = {p}");
            assert_eq!(
                lin.stability_index(),
                Some(index + d.constraint_count()),
                "p = {p}"
            );
        }
        (c.p / exact.load - 1.0).abs()
    };
    let (coarse, fine) = (err(10, 2), err(20, 4));
    assert!(fine < 1e-4, "20 x 4: {fine:e}");
    assert!(fine < coarse / 3.0, "{coarse:e} -> {fine:e}");
}

#[test]
fn homogeneous_compression_gives_the_exact_stretch_in_strains_and_measures() {
    // Between platens below the critical load the strip is homogeneously compressed:
    // F = diag(a, 1/a) with p = a^-3 - a (theory Sec. 14), exact in Q2/P1 to round-off. The
    // midline strains and the trace measures must report it: a - 1 = -end_shortening.
    let d = platen_column(5.0, 4, 2);
    let mut st = Stats::default();
    for p in [0.01, 0.05, 0.1] {
        let eq = solve(
            &d,
            &vec![0.0; d.ndof()],
            p,
            &NewtonOptions::default(),
            &mut st,
        )
        .unwrap();
        let m = d.measures(&eq.u);
        let a = 1.0 - m.end_shortening;
        assert!((a.powi(-3) - a - p).abs() < 1e-12, "p = {p}: a = {a}");
        assert!(m.tip_y.abs() < 1e-14 && m.mid_deflection.abs() < 1e-14);
        assert!(m.tip_rotation.abs() < 1e-14 && m.base_rotation.abs() < 1e-14);
        for (x, e) in d.strains(&eq.u) {
            assert!(
                (e.a() - a).abs() < 1e-13,
                "p = {p}, X/L = {x}: {e:?} vs a = {a}"
            );
            assert!(e.gamma.abs() < 1e-13 && e.kappa.abs() < 1e-13);
        }
        assert!(d.law().is_none());
        assert_eq!(d.model_name(), "plane-strain");
        assert!(d.constraint_count() > 0);
    }
}

#[test]
fn the_two_parameter_curve_rebuilds_the_strip_at_each_slenderness() {
    // critical_curve_of traces p_cr(L/H) by rebuilding the problem through
    // DiscreteProblem::with_slenderness: for the strip between platens each point must be the
    // slab's closed form at its own L/H, to the discretisation error of the 10 x 2 mesh
    // (2.3e-4 at L/H = 5; elements lengthen with L/H, so 1e-3 over L/H in [5, 6.5]).
    use softbeam_bifurcation::continuation::{
        critical_curve_of, CurveOptions, SlendernessDirection,
    };
    use std::ops::ControlFlow;
    let d = platen_column(5.0, 10, 2);
    let opts = CurveOptions {
        s_max: 6.5,
        direction: SlendernessDirection::Increasing,
        max_points: 4,
        ..CurveOptions::default()
    };
    let curve = critical_curve_of(&d, 1, opts, |_| ControlFlow::Continue(())).unwrap();
    assert!(curve.points.len() >= 2, "{:?}", curve.stop);
    for pt in &curve.points {
        let exact = slab_critical(ColumnSupports::Pinned, pt.s, 1).unwrap();
        let e = (pt.p / exact.load - 1.0).abs();
        assert!(
            e < 1e-3,
            "L/H = {}: {} vs {} ({e:e})",
            pt.s,
            pt.p,
            exact.load
        );
    }
    assert!(curve.points.last().unwrap().s > 5.0);
}

/// The stability index of the linearised pencil `K0 + p KG` (negative pivots minus the
/// pressure dofs), `KG` by the same central difference along the linear pre-buckling state
/// as `linear_buckling` (an independent assembly of the pencil, factored by the banded
/// `LDL^T`); `projected`: without `KG`'s entries in the pressure rows and columns (the
/// constraint held at its unloaded linearisation).
fn pencil_index(d: &Discretisation, p: f64, projected: bool) -> usize {
    let need = softbeam_incremental::Need {
        residual: false,
        tangent: true,
    };
    let n = d.ndof();
    let k = |u: &[f64], q: f64| d.evaluate(u, q, need).unwrap().tangent.unwrap();
    let k0 = k(&vec![0.0; n], 0.0);
    let f_ref: Vec<f64> = d
        .load_derivative(&vec![0.0; n])
        .iter()
        .map(|v| -v)
        .collect();
    let u1 = k0.ldlt().unwrap().solve(&f_ref);
    let h = 1e-6 / u1.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let kp = k(&u1.iter().map(|v| h * v).collect::<Vec<_>>(), h);
    let km = k(&u1.iter().map(|v| -h * v).collect::<Vec<_>>(), -h);
    let mut m = k0.clone();
    // Every stored entry: the band and (numbered by rows, `nx < ny`) the dense border rows.
    let (kd, first_border) = (m.kd(), n - m.border());
    let mut multiplier = vec![false; n];
    d.constraint_dofs()
        .into_iter()
        .for_each(|i| multiplier[i] = true);
    assert_eq!(
        multiplier.iter().filter(|&&b| b).count(),
        d.constraint_count()
    );
    for j in 0..n {
        for i in j..n {
            if projected && (multiplier[i] || multiplier[j]) {
                continue;
            }
            if i - j <= kd || i >= first_border {
                m.add(i, j, p * (kp.get(i, j) - km.get(i, j)) / (2.0 * h));
            }
        }
    }
    m.ldlt().unwrap().inertia().0 - d.constraint_count()
}

#[test]
fn linearised_buckling_of_the_strip_brackets_its_pencil_index() {
    // The strip's K0 is a saddle point (pressure multipliers), so linear_buckling uses the
    // unsymmetric Rayleigh-Ritz variant. Its loads must be where the index of the pencil
    // rises by one: within 1e-3 either side (the estimate's tolerance is 1e-4 on the loads).
    // That is the full pencil K0 + p KG where its iteration converges, and the projected one
    // (KG without its pressure rows and columns) where the full pencil's leading eigenvalues
    // are complex: Q2 2 x 8 at L/H = 2 (its iteration ran out of its 250 sweeps before the
    // projected fallback). The K0-symmetric variant gave p = 109 for the first load at
    // L/H = 2 on Q4 4 x 8 elements (the full pencil's is 1.73) after 6 s.
    for (s, nx, ny, order, projected) in [
        (5.0, 10usize, 2usize, 2usize, false),
        (5.0, 4, 4, 4, false),
        (2.0, 4, 8, 4, false),
        (2.0, 2, 8, 2, true),
    ] {
        let mut d = platen_column(s, nx, ny);
        if order != 2 {
            let mut sc = d.scene().clone();
            sc.resolution.order = order;
            d = Discretisation::plane_strain(
                &sc,
                StripResolution {
                    thickness_elements: ny,
                    grading: 1.0,
                    ..Default::default()
                },
            )
            .unwrap();
        }
        let modes = softbeam_bifurcation::linear_buckling::linear_buckling_to(&d, 2, 1e-4)
            .expect("estimates");
        assert_eq!(modes.len(), 2);
        if s == 2.0 && !projected {
            // Here the pencil's lowest pair is within 1e-3 of each other (index 0 -> 2 across
            // the first estimate, 4 at 1.1 p, 8 at 1.5 p: the element's spurious modes), so
            // only the first load is checked: no eigenvalue below it, one or more just above.
            assert_eq!(pencil_index(&d, modes[0].p * (1.0 - 1e-3), false), 0);
            assert!(pencil_index(&d, modes[0].p * (1.0 + 1e-3), false) >= 1);
            continue;
        }
        for (i, m) in modes.iter().enumerate() {
            assert_eq!(
                pencil_index(&d, m.p * (1.0 - 1e-3), projected),
                i,
                "Q{order} mode {}",
                i + 1
            );
            assert_eq!(
                pencil_index(&d, m.p * (1.0 + 1e-3), projected),
                i + 1,
                "Q{order} mode {}",
                i + 1
            );
        }
    }
}

#[test]
fn the_fast_path_finds_the_strips_third_mode_from_the_second() {
    // L/H = 20 between platens, Q4 on 16 x 4 elements: the third point is predicted from the
    // second along its path tangent. With the tangent's round-off component along the mode
    // left in, the prediction inverted an element (stretch -2.6e5) and the scan took over
    // (112 factorisations); without it Newton confirms all three (15 factorisations). The
    // loads are the slab's to 1e-7 (docs/slab.md: <= 8.7e-10 here).
    assert_q4_fast_path_meets_the_slab(20.0, 3);
}

#[test]
fn the_fast_path_finds_two_strip_modes_from_the_unloaded_state_when_the_estimate_fails() {
    // L/H = 20 between platens, Q4 on 16 x 4 elements, two points: Newton from the first
    // linearised estimate (at the zero state) does not converge in 12 iterations, and the
    // scan took over (73 factorisations, 2.4 s). The chain is now run again from the unloaded
    // state's first point: 26 factorisations in all. The loads are the slab's to 1e-7
    // (docs/slab.md: <= 8.7e-10 here).
    assert_q4_fast_path_meets_the_slab(20.0, 2);
}

/// The first `count` critical points of the strip between platens at `L/H = s`, Q4 on
/// 16 x 4 elements, are found by the fast path (fewer than 40 factorisations; the scan took
/// 73-112) and meet the slab's closed form to 1e-7 (docs/slab.md: <= 8.7e-10 at L/H = 20).
fn assert_q4_fast_path_meets_the_slab(s: f64, count: usize) {
    let mut sc = platen_column(s, 16, 4).scene().clone();
    sc.resolution.order = 4;
    let d = Discretisation::plane_strain(
        &sc,
        StripResolution {
            thickness_elements: 4,
            grading: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    let r = critical_points(&d, count, &CriticalOptions::default()).unwrap();
    assert_eq!(
        r.method,
        softbeam_bifurcation::critical::SearchMethod::Newton,
        "{:?}",
        r.method
    );
    assert!(r.stats.factorisations < 40, "{}", r.stats.factorisations);
    assert_eq!(r.points.len(), count);
    for (i, c) in r.points.iter().enumerate() {
        let slab = slab_critical(ColumnSupports::Pinned, s, i as u32 + 1).unwrap();
        assert!(
            (c.p / slab.load - 1.0).abs() < 1e-7,
            "mode {}: {}",
            i + 1,
            c.p
        );
    }
}

#[test]
fn past_the_spurious_onset_only_the_strips_index_rises_on_the_post_buckled_platen_column() {
    // The platen column (L/H 10, 80 x 4 Q2, aspect hx/hy = 0.5: onset 0.1975 from the
    // homogeneous-compression table) post-buckled well past 90 degrees of sway. Measured
    // (2026-12-22): the index stays 0 to strain 0.2125 on the concave face, then jumps by 4 and
    // by 2 at a time (element-scale modes, not a continuum bifurcation). What the scene layer
    // relies on (`PathResult::note`): every point whose index rises lies past the onset, and
    // the branch does reach such points (so the check is exercised); the continuation
    // locates none of those rises as a branch point.
    use softbeam_bifurcation::continuation::{
        fundamental_critical_state, switch_from_critical, ContinuationOptions, SpecialKind,
    };
    let d = platen_column(10.0, 80, 4);
    let onset = d.spurious_onset_strain().unwrap();
    assert!((onset - 0.1975).abs() < 1e-12, "{onset}");
    let crit = fundamental_critical_state(&d, 1).unwrap();
    let opts = ContinuationOptions {
        max_points: 31,
        ..Default::default()
    };
    let br = switch_from_critical(&d, &crit, 1.0, opts).unwrap().run();
    let mut risen = 0;
    for pt in br.points.iter().skip(1) {
        let strain = d.max_compressive_strain(&pt.u).unwrap();
        // Index changes past the onset are not located as branch points.
        if let Some(sp) = &pt.special {
            assert!(
                sp.kind != SpecialKind::BranchPoint || strain <= onset,
                "branch point at strain {strain}"
            );
        }
        if pt.stability_index != Some(0) {
            risen += 1;
            assert!(
                strain > onset,
                "index {:?} at strain {strain} (p = {})",
                pt.stability_index,
                pt.p
            );
        }
    }
    assert!(risen >= 3, "{risen} points with a risen index");
}

#[test]
fn the_scott_vogelius_strip_stays_stable_on_the_post_buckled_platen_column() {
    // The same column and branch as above on 40 x 2 elements (aspect 0.5). Q2 there: 8 of 31
    // points have a risen index (its spurious modes, from strain 0.1975); the Scott-Vogelius
    // element has none (theory Sec. 14.1), so its index stays 0 (the sway branch of the
    // elastica is stable) while the largest compressive strain reaches 0.38 (measured 0.384),
    // and it reports no onset, so the scene layer labels every point.
    use softbeam_bifurcation::continuation::{
        fundamental_critical_state, switch_from_critical, ContinuationOptions,
    };
    let opts = ContinuationOptions {
        max_points: 31,
        ..Default::default()
    };
    let branch = |e| {
        let d = platen_column_of(e, 10.0, 40, 2);
        let crit = fundamental_critical_state(&d, 1).unwrap();
        let br = switch_from_critical(&d, &crit, 1.0, opts.clone())
            .unwrap()
            .run();
        (d, br)
    };
    let (q2, qb) = branch(StripElement::Quadrilateral);
    assert!(q2.spurious_onset_strain().is_some());
    let risen = qb.points.iter().filter(|p| p.stability_index != Some(0));
    assert!(
        risen.count() >= 3,
        "Q2 has its spurious modes on this branch"
    );
    let (sv, br) = branch(StripElement::ScottVogelius);
    assert_eq!(sv.spurious_onset_strain(), None);
    assert_eq!(br.points.len(), 31);
    let mut strain = 0.0f64;
    for pt in &br.points {
        assert_eq!(pt.stability_index, Some(0), "at p = {}", pt.p);
        strain = strain.max(sv.max_compressive_strain(&pt.u).unwrap());
    }
    assert!(
        strain > 0.35,
        "the branch reaches past every Q2 onset: {strain}"
    );
}

#[test]
fn the_strips_constraint_dofs_are_its_pressures() {
    // One per negative pivot the constraints owe, distinct and in increasing order, and each a
    // zero row of the unloaded tangent's diagonal (the saddle point's multiplier block; every
    // displacement dof has a positive diagonal there). The linearised estimate's projected
    // pencil zeroes exactly these.
    for element in [StripElement::Quadrilateral, StripElement::ScottVogelius] {
        let d = platen_column_of(element, 3.0, 3, 2);
        let dofs = d.constraint_dofs();
        assert_eq!(dofs.len(), d.constraint_count(), "{element:?}");
        assert!(dofs.windows(2).all(|w| w[0] < w[1]), "{element:?}");
        let n = d.ndof();
        let k0 = d
            .evaluate(
                &vec![0.0; n],
                0.0,
                softbeam_incremental::Need {
                    residual: false,
                    tangent: true,
                },
            )
            .unwrap()
            .tangent
            .unwrap();
        let mut is_constraint = vec![false; n];
        dofs.iter().for_each(|&i| is_constraint[i] = true);
        for (i, c) in is_constraint.iter().enumerate() {
            let diag = k0.get(i, i);
            assert!(
                if *c { diag == 0.0 } else { diag > 0.0 },
                "{element:?} dof {i}: {diag}"
            );
        }
    }
}
