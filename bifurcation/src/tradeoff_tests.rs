//! The `--tolerance` rule against a brute-force search with its own runs and, where exact, the
//! closed forms (issue 12), and the Pareto marking.

use crate::continuation::{Continuation, ContinuationOptions, StopReason};
use crate::critical::{critical_points, CriticalOptions};
use crate::tradeoff::*;
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::analytic::buckling::closed_form;
use softbeam_model::slab::slab_critical;
use softbeam_model::LawKind;

fn res(list: &[usize]) -> Vec<Resolution> {
    list.iter()
        .map(|&elements| Resolution { elements, order: 2 })
        .collect()
}

#[test]
fn pareto_front_keeps_exactly_the_non_dominated_rows() {
    let mk = |t: f64, e: f64| Row {
        run: Run {
            law: LawKind::Linear,
            resolution: Resolution::default(),
            unknowns: 1,
            value: 1.0,
            seconds: t,
        },
        error_converged: 0.0,
        error_reference: e,
        pareto: false,
    };
    let mut rows = vec![
        mk(1.0, 1e-2),
        mk(2.0, 1e-3),
        mk(2.5, 1e-2),
        mk(3.0, 1e-4),
        mk(0.5, 1e-1),
    ];
    mark_pareto(&mut rows);
    let flags: Vec<bool> = rows.iter().map(|r| r.pareto).collect();
    assert_eq!(flags, vec![true, true, false, true, true]);
}

/// The brute force's own value of a case for one law and resolution: the discretisation built
/// and solved here (not through `tradeoff::run`), same methods as documented for the study.
fn own_value(case: &Case, law: LawKind, r: Resolution) -> Option<(usize, f64)> {
    match *case {
        Case::CriticalPinned { slenderness } => {
            let d =
                Discretisation::new(&Scene::column(law, slenderness, ColumnSupports::Pinned, r))
                    .ok()?;
            let rep = critical_points(&d, 1, &CriticalOptions::default()).ok()?;
            Some((d.ndof(), rep.points[0].p))
        }
        Case::CantileverTip {
            slenderness,
            load_ei,
        } => {
            let d = Discretisation::new(&Scene::tip_loaded_cantilever(law, slenderness, r)).ok()?;
            let opts = ContinuationOptions {
                p_max: load_ei / (3.0 * slenderness * slenderness),
                max_points: 2000,
                ..ContinuationOptions::default()
            };
            let br = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
                .ok()?
                .run();
            match (&br.stop, br.points.last()) {
                (StopReason::LoadBound { .. }, Some(pt)) => {
                    Some((d.ndof(), -d.field(&pt.u, 1.0).1))
                }
                _ => None,
            }
        }
        Case::PlatenPostBuckling { .. } => None,
    }
}

/// Every run of a case, computed once: `(law, resolution, unknowns, value)`.
fn own_runs(
    case: &Case,
    laws: &[LawKind],
    rs: &[Resolution],
) -> Vec<(LawKind, Resolution, usize, f64)> {
    laws.iter()
        .flat_map(|&l| rs.iter().map(move |&r| (l, r)))
        .filter_map(|(l, r)| own_value(case, l, r).map(|(n, v)| (l, r, n, v)))
        .collect()
}

/// The brute force's reference and converged values, independent of `tradeoff::reference`:
/// for the pinned critical load the closed forms (exact slab; each law's own closed form,
/// theory Sec. 8), otherwise its own finest runs (exact-thickness law for the reference).
fn own_reference_and_converged(
    case: &Case,
    runs: &[(LawKind, Resolution, usize, f64)],
    law: LawKind,
) -> (f64, Option<f64>) {
    let finest = |l: LawKind| {
        runs.iter()
            .filter(|x| x.0 == l)
            .max_by_key(|x| x.1.elements * x.1.order)
            .map(|x| x.3)
    };
    match *case {
        Case::CriticalPinned { slenderness } => (
            slab_critical(ColumnSupports::Pinned, slenderness, 1)
                .unwrap()
                .load,
            closed_form(law, ColumnSupports::Pinned, slenderness, 1)
                .ok()
                .map(|c| c.load),
        ),
        _ => (finest(LawKind::TimoshenkoExact).unwrap(), finest(law)),
    }
}

/// Brute force over every (law, resolution) with the rule's criterion (the law's converged
/// result within `tol / 2` of the reference, the run within `tol / 2` of its law's converged
/// result): the fewest unknowns, ties to the cheaper law of `LAW_COST_ORDER`. Returns the law,
/// resolution, unknowns and error against the reference.
fn brute_force_split(
    case: &Case,
    tol: f64,
    runs: &[(LawKind, Resolution, usize, f64)],
) -> Option<(LawKind, Resolution, usize, f64)> {
    let cost = |l: LawKind| LAW_COST_ORDER.iter().position(|x| *x == l).unwrap();
    runs.iter()
        .filter_map(|&(l, r, n, v)| {
            let (reference, conv) = own_reference_and_converged(case, runs, l);
            let conv = conv?;
            ((conv / reference - 1.0).abs() <= 0.5 * tol && (v / conv - 1.0).abs() <= 0.5 * tol)
                .then_some((l, r, n, (v / reference - 1.0).abs()))
        })
        .min_by_key(|&(l, r, n, _)| (n, cost(l), r.elements))
}

#[test]
fn tolerance_rule_matches_a_brute_force_search() {
    let laws = LAW_COST_ORDER.to_vec();
    let rs = res(&[2, 4, 8, 16, 32]);
    let mut chosen = 0;
    for (case, tols) in [
        (
            Case::CriticalPinned { slenderness: 20.0 },
            [3e-2, 1e-2, 3e-3],
        ),
        (
            Case::CriticalPinned { slenderness: 5.0 },
            [1.5e-1, 1e-1, 3e-2],
        ),
        (
            Case::CantileverTip {
                slenderness: 20.0,
                load_ei: 5.0,
            },
            [1e-2, 1e-3, 1e-4],
        ),
    ] {
        let runs = own_runs(&case, &laws, &rs);
        assert_eq!(
            runs.len(),
            laws.len() * rs.len(),
            "{}: a run failed",
            case.label()
        );
        // The rule is tested against a given reference (where it comes from is `reference`'s
        // business, tested below): the brute force's own (the exact slab, or its finest
        // exact-thickness run on the cantilever: no strip runs in this test).
        let (given, _) = own_reference_and_converged(&case, &runs, LawKind::TimoshenkoExact);
        let given = Reference {
            value: given,
            error_estimate: 0.0,
            source: ReferenceSource::Slab,
        };
        for tol in tols {
            let choice = choose(&case, tol, &laws, &rs, &given);
            let brute = brute_force_split(&case, tol, &runs);
            let at = format!("{} tol {tol}", case.label());
            match (choice, brute) {
                (Some(c), Some((l, r, n, err))) => {
                    chosen += 1;
                    assert_eq!((c.law, c.resolution, c.unknowns), (l, r, n), "{at}: {c:?}");
                    // The same run, so the same error (up to the closed-form vs. finest-run
                    // reference: identical here, both use the exact slab or the same run).
                    assert!(
                        (c.error_reference - err).abs() <= 1e-12 * err.max(1e-300),
                        "{at}: {c:?} vs {err}"
                    );
                    // The split guarantees the total error.
                    assert!(c.error_reference <= tol, "{at}: {c:?}");
                    // A search on the total error alone can only be cheaper (it may exploit a
                    // cancellation of model and discretisation error), never dearer.
                    let (reference, _) = own_reference_and_converged(&case, &runs, l);
                    let total = runs
                        .iter()
                        .filter(|x| (x.3 / reference - 1.0).abs() <= tol)
                        .map(|x| x.2)
                        .min()
                        .unwrap();
                    assert!(total <= c.unknowns, "{at}");
                }
                (None, None) => {}
                (c, b) => panic!("{at}: choose {c:?} vs brute force {b:?}"),
            }
        }
    }
    // Not vacuous: most tolerances have a choice.
    assert!(chosen >= 6, "{chosen}");
}

/// The strip reference of a path case (issue 10): the estimate of the halved (`--quick`)
/// ladder covers the change to the next, finer level, and the full ladder's own estimate is
/// smaller. On the bonded cantilever, whose singular corners make it the slowest
/// to converge of the bench's cases (measured: observed order 0.85 on 40x2, 80x4, 160x8).
/// Measured: quick estimate 1.4e-4 against a change of 3.9e-5 to 160x8 (margin 3.6); the
/// three-level estimate 7.8e-5 (true error about 2.2e-5 by a 320x16 run, not repeated here: it
/// takes 50 s in release).
#[test]
fn strip_reference_estimate_covers_the_next_level() {
    let case = Case::CantileverTip {
        slenderness: 20.0,
        load_ei: 5.0,
    };
    let levels = strip_levels(&case, false);
    assert_eq!(levels, vec![(40, 2), (80, 4), (160, 8)]);
    let full = reference(&case, &levels).unwrap();
    let ReferenceSource::Strip {
        levels: runs,
        observed_order,
    } = &full.source
    else {
        panic!("{full:?}: not the strip");
    };
    assert_eq!(runs.len(), 3);
    assert!(runs.iter().all(|l| l.grading == 8.0), "{runs:?}");
    assert!(*observed_order >= STRIP_MIN_ORDER, "{full:?}");
    assert_eq!(strip_levels(&case, true), vec![(20, 1), (40, 2), (80, 4)]);
    let quick = reference(&case, &strip_levels(&case, true)).unwrap();
    assert_eq!(quick.value, runs[1].value, "the same run");
    let ReferenceSource::Strip {
        observed_order: quick_order,
        ..
    } = quick.source
    else {
        panic!("{quick:?}: not the strip");
    };
    assert!(quick_order >= STRIP_MIN_ORDER, "{quick:?}");
    let change = (quick.value / full.value - 1.0).abs();
    assert!(
        change <= quick.error_estimate,
        "{change:e} > {:e}",
        quick.error_estimate
    );
    assert!(
        full.error_estimate < quick.error_estimate,
        "{full:?} vs {quick:?}"
    );
    assert_eq!(full.source_name(), "plane-strain 160x8 graded 8:1");
}

/// A ladder that cannot check itself is refused, not given an estimate of 0.
#[test]
fn a_one_level_strip_ladder_is_refused() {
    let case = Case::CantileverTip {
        slenderness: 20.0,
        load_ei: 5.0,
    };
    assert!(matches!(
        reference(&case, &[(40, 2)]),
        Err(ReferenceError::MeshDependent { .. })
    ));
}
