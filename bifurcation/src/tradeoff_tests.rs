//! The `--tolerance` rule against a brute-force search, and the Pareto marking.

use crate::tradeoff::*;
use softbeam_incremental::Resolution;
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

/// Brute force over every (law, resolution) with the rule's criterion (model error of the
/// converged law and discretisation error each within `tol / 2`): the fewest unknowns.
fn brute_force_split(case: &Case, tol: f64, laws: &[LawKind], rs: &[Resolution]) -> Option<usize> {
    let reference = reference(case, rs).unwrap();
    let finest = *rs.iter().max_by_key(|r| r.elements).unwrap();
    let mut best = None;
    for &l in laws {
        let Ok(conv) = run(case, l, finest, 1) else {
            continue;
        };
        if (conv.value / reference - 1.0).abs() > 0.5 * tol {
            continue;
        }
        for &r in rs {
            let Ok(x) = run(case, l, r, 1) else { continue };
            if (x.value / conv.value - 1.0).abs() <= 0.5 * tol {
                best = Some(best.map_or(x.unknowns, |b: usize| b.min(x.unknowns)));
            }
        }
    }
    best
}

/// Brute force on the measured total error alone (error cancellation allowed).
fn brute_force_total(case: &Case, tol: f64, laws: &[LawKind], rs: &[Resolution]) -> Option<usize> {
    let reference = reference(case, rs).unwrap();
    laws.iter()
        .flat_map(|&l| rs.iter().map(move |&r| (l, r)))
        .filter_map(|(l, r)| run(case, l, r, 1).ok())
        .filter(|r| (r.value / reference - 1.0).abs() <= tol)
        .map(|r| r.unknowns)
        .min()
}

#[test]
fn tolerance_rule_matches_a_brute_force_search() {
    let laws = LAW_COST_ORDER.to_vec();
    let rs = res(&[2, 4, 8, 16, 32]);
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
        for tol in tols {
            let choice = choose(&case, tol, &laws, &rs).unwrap();
            let split = brute_force_split(&case, tol, &laws, &rs);
            assert_eq!(
                choice.map(|c| c.unknowns),
                split,
                "{} tol {tol}: {choice:?}",
                case.label()
            );
            if let Some(c) = choice {
                // The split guarantees the total error.
                assert!(c.error_reference <= tol, "{}: {c:?}", case.label());
                // A search on the total error alone can only be cheaper (it may exploit a
                // cancellation of model and discretisation error), never dearer.
                let total = brute_force_total(&case, tol, &laws, &rs).unwrap();
                assert!(total <= c.unknowns);
            }
        }
    }
}
