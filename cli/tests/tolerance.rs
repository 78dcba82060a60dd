//! The `--tolerance` chooser (`softbeam_cli::choose`) on the pinned column's critical load
//! (between platens: the scene `pinned` + axial `sliding`, whose exact answer is the slab's
//! closed form, theory Sec. 9), checked independently of the choice:
//!
//! 1. the chosen critical load is within `T` of the slab's closed form
//!    (`softbeam_model::slab::slab_critical`, computed here, not by the chooser);
//! 2. a brute force over the family the chooser may pick from (laws of `CANDIDATE_LAWS`, orders
//!    1-4, elements 2..=max/4 doubling) finds no candidate with fewer unknowns meeting the same
//!    rule (model error <= T/2 and discretisation error <= T/2), with its OWN errors: the
//!    exact ones, since on this column every law has a closed form
//!    (`softbeam_model::analytic::closed_form`): model error `|P_law / P_slab - 1|`,
//!    discretisation error `|P_h / P_law - 1|`.
//!
//! The grid is L/H = 5, 10, 20 x T = 1e-2, 3e-3, 1e-3. Where no beam law's converged load is
//! within T/2 of the slab (L/H = 5 for every T: the best law is 2% off), the chooser must say
//! that the tolerance is not met, and the brute force confirms no law qualifies.

use softbeam_cli::choose::{choose, ChooseOptions, CANDIDATE_LAWS};
use softbeam_cli::{RunResult, SceneFile};
use softbeam_incremental::Discretisation;
use softbeam_model::analytic::closed_form;
use softbeam_model::slab::slab_critical;
use softbeam_model::{LawKind, Support};

fn column(s: f64, method: &str) -> toml::Table {
    toml::from_str(&format!(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = {s:?}
        [supports]
        left = "pinned"
        right = "sliding"
        [[load]]
        kind = "end-force"
        [analysis]
        kind = "critical"
        method = "{method}"
        "#
    ))
    .unwrap()
}

fn discrete(s: f64, law: LawKind, n: usize, p: usize) -> (usize, f64) {
    let sf = SceneFile::from_toml(&format!(
        r#"
        [beam]
        law = "{}"
        slenderness = {s:?}
        [supports]
        left = "pinned"
        right = "sliding"
        [[load]]
        kind = "end-force"
        [analysis]
        kind = "critical"
        method = "discrete"
        [resolution]
        elements = {n}
        order = {p}
        "#,
        law.name()
    ))
    .unwrap();
    let ndof = Discretisation::new(sf.plan().unwrap().scene.as_ref().unwrap())
        .unwrap()
        .ndof();
    let RunResult::Critical(c) = sf.run().unwrap() else {
        panic!("not critical")
    };
    (ndof, c.points[0].load)
}

fn check_discrete(s: f64, t: f64, opts: &ChooseOptions) {
    let slab = slab_critical(Support::Pinned, s, 1).unwrap().load;
    let c = choose(&column(s, "discrete"), t, opts).unwrap();
    let qualifying: Vec<LawKind> = CANDIDATE_LAWS
        .into_iter()
        .filter(|l| {
            (closed_form(*l, Support::Pinned, s, 1).unwrap().load / slab - 1.0).abs() <= 0.5 * t
        })
        .collect();
    if !c.met {
        // Honest failure: no beam law's converged load is within T/2 of the slab (the strip
        // is not yet a candidate), and the outcome says the tolerance is not met.
        eprintln!(
            "L/H = {s}, T = {t:e}: not met ({} runs, {:.2} s)",
            c.runs, c.seconds
        );
        assert!(
            qualifying.is_empty(),
            "L/H = {s}, T = {t}: {qualifying:?} qualify but: {}",
            c.outcome
        );
        assert!(c.outcome.contains("NOT met"));
        return;
    }
    assert!(!qualifying.is_empty());
    let RunResult::Critical(r) = &c.result else {
        panic!("not critical")
    };
    let p = r.points[0].load;
    eprintln!(
        "L/H = {s}, T = {t:e}: {} n = {:?} order {:?} ({} unknowns), model {:.2e}, disc {:.2e}, {} runs, {:.2} s",
        c.law, c.elements, c.order, c.unknowns, c.model_error, c.discretisation_error, c.runs, c.seconds
    );
    // 1. Within T of the exact slab.
    let total = (p / slab - 1.0).abs();
    assert!(
        total <= t,
        "L/H = {s}, T = {t}: chosen {} n = {:?} p = {:?}: error {total:e} > T",
        c.law,
        c.elements,
        c.order
    );
    // The estimates bound the true errors.
    let law: LawKind = c.law.parse().unwrap();
    let p_law = closed_form(law, Support::Pinned, s, 1).unwrap().load;
    let true_model = (p_law / slab - 1.0).abs();
    let true_disc = (p / p_law - 1.0).abs();
    assert!(
        true_model <= c.model_error + 1e-12,
        "{true_model} {}",
        c.model_error
    );
    assert!(
        true_disc <= c.discretisation_error + 1e-12,
        "{true_disc} {}",
        c.discretisation_error
    );
    // 2. Brute force: nothing cheaper meets the rule with the exact errors.
    let top = opts.max_elements / 4;
    for law in qualifying {
        let p_law = closed_form(law, Support::Pinned, s, 1).unwrap().load;
        for order in 1..=4 {
            let mut n = opts.min_elements;
            while n <= top {
                let (ndof, p) = discrete(s, law, n, order);
                if ndof >= c.unknowns {
                    break;
                }
                assert!(
                    (p / p_law - 1.0).abs() > 0.5 * t,
                    "L/H = {s}, T = {t}: {} n = {n} order {order} ({ndof} unknowns) meets the rule, \
                     cheaper than the chosen {} ({} unknowns)",
                    law.name(),
                    c.law,
                    c.unknowns
                );
                n *= 2;
            }
        }
    }
}

fn check_analytic(s: f64, t: f64) {
    let slab = slab_critical(Support::Pinned, s, 1).unwrap().load;
    let c = choose(&column(s, "analytic"), t, &ChooseOptions::default()).unwrap();
    let RunResult::Critical(r) = &c.result else {
        panic!("not critical")
    };
    assert_eq!(c.elements, None);
    assert_eq!(c.discretisation_error, 0.0);
    // The brute force: the first law (cost order, Euler first) whose closed form is within
    // T/2 of the slab.
    let mut all = vec![LawKind::Euler];
    all.extend(CANDIDATE_LAWS);
    let first = all.iter().find(|l| {
        (closed_form(**l, Support::Pinned, s, 1).unwrap().load / slab - 1.0).abs() <= 0.5 * t
    });
    match first {
        Some(l) => {
            assert!(c.met);
            assert_eq!(c.law, l.name(), "L/H = {s}, T = {t}");
            assert!((r.points[0].load / slab - 1.0).abs() <= t);
        }
        None => {
            assert!(!c.met, "{}", c.outcome);
            assert!(c.outcome.contains("NOT met"));
        }
    }
}

#[test]
fn closed_form_choice_matches_brute_force() {
    for s in [5.0, 10.0, 20.0] {
        for t in [1e-2, 3e-3, 1e-3] {
            check_analytic(s, t);
        }
    }
}

/// The full grid (about 3 s in a debug build).
#[test]
fn discrete_choice_full_grid() {
    for s in [5.0, 10.0, 20.0] {
        for t in [1e-2, 3e-3, 1e-3] {
            check_discrete(s, t, &ChooseOptions::default());
        }
    }
}

/// The strip as the reference: the cantilever's critical load (bonded at X = 0, free at L) at
/// L/H = 5, T = 1e-2. Checked independently: the chosen load is within T of a finer strip run
/// made here (60 x 12 Q2 elements, finer than the chooser's finest 40 x 8).
/// `cargo test --release -p softbeam-cli --test tolerance -- --ignored`
#[test]
#[ignore = "heavy: plane-strain strip runs up to 60 x 12 (release: a few minutes)"]
fn cantilever_critical_against_the_strip() {
    let text = r#"
        [beam]
        law = "timoshenko"
        slenderness = 5.0
        [supports]
        left = "clamped"
        right = "free"
        [[load]]
        kind = "end-force"
        [analysis]
        kind = "critical"
        method = "discrete"
    "#;
    let t = 1e-2;
    let table: toml::Table = toml::from_str(text).unwrap();
    let c = choose(&table, t, &ChooseOptions::default()).unwrap();
    eprintln!("{}\n  law errors {:?}", c.line(), c.law_errors);
    if c.reference.starts_with("PLACEHOLDER") {
        // The strip takes this scene; if it failed or is mesh-dependent the choice must not
        // be reported as met.
        assert!(
            !c.met && c.outcome.contains("NOT verified"),
            "{}",
            c.outcome
        );
        return;
    }
    assert!(
        c.reference.contains("plane-strain strip"),
        "{}",
        c.reference
    );
    let RunResult::Critical(r) = &c.result else {
        panic!("not critical")
    };
    let fine = SceneFile::from_toml(&format!(
        "{}\n[resolution]\nelements = 60\nthickness_elements = 12\n",
        text.replace("law = \"timoshenko\"", "law = \"plane-strain\"")
    ))
    .unwrap();
    let RunResult::Critical(f) = fine.run().unwrap() else {
        panic!("not critical")
    };
    let e = (r.points[0].load / f.points[0].load - 1.0).abs();
    eprintln!("  error against the 60 x 12 strip: {e:e}");
    if c.met {
        assert!(e <= t, "{e:e} > T");
    } else {
        assert!(c.outcome.contains("NOT met"));
    }
}

/// The platen column's critical load (`platen` at both ends; reference: the slab's closed form,
/// exact for the strip between platens) where no beam law meets the model share: at L/H = 5,
/// T = 1e-3 every law's load is more than T/2 off the slab (checked here with the laws' closed
/// forms: the beam laws' platen column buckles at the pinned load), so the strip is the answer,
/// within T of the slab (before, the chooser reported the tolerance NOT met).
#[test]
fn platen_critical_falls_back_to_the_strip() {
    let (s, t) = (5.0, 1e-3);
    let slab = slab_critical(Support::Pinned, s, 1).unwrap().load;
    assert!(CANDIDATE_LAWS.into_iter().all(|l| {
        (closed_form(l, Support::Pinned, s, 1).unwrap().load / slab - 1.0).abs() > 0.5 * t
    }));
    let table: toml::Table = toml::from_str(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = 5.0
        [supports]
        left = "platen"
        right = "platen"
        [[load]]
        kind = "end-force"
        at = "right"
        direction = [-1.0, 0.0]
        [analysis]
        kind = "critical"
        "#,
    )
    .unwrap();
    let c = choose(&table, t, &ChooseOptions::default()).unwrap();
    eprintln!("{}", c.line());
    assert!(c.met, "{}", c.outcome);
    assert_eq!(c.law, "plane-strain");
    let RunResult::Critical(r) = &c.result else {
        panic!("not critical")
    };
    let e = (r.points[0].load / slab - 1.0).abs();
    assert!(e <= 0.5 * t, "{e:e}");
    assert!((e - c.discretisation_error).abs() < 1e-12);
}
