//! Issue 12, "every result honest", on the command line: a discrete solver failure is a
//! failure (exit 1, its own words), a load that underflows is never `ok`, sizes are bounded
//! before anything is allocated, messages carry no Rust debug formatting, and the
//! `bench --tolerance` choice agrees with a brute force computed here.

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_bifurcation::tradeoff::{Case, LAW_COST_ORDER};
use softbeam_cli::bench;
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::analytic::closed_form;
use softbeam_model::slab::slab_critical;
use softbeam_model::Support;
use std::f64::consts::PI;
use std::process::{Command, Output};

fn softbeam(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// No Rust debug formatting in a message meant for people: no `Sliding { direction: ... }`,
/// no `[1.0, 0.0]`-style derived output, no `Some(`, no empty `= :` value.
fn assert_for_people(msg: &str) {
    for bad in [
        " { ",
        "{ direction",
        "Some(",
        "None",
        " = :",
        "Free",
        "Pinned",
        "Clamped",
    ] {
        assert!(!msg.contains(bad), "debug formatting `{bad}` in: {msg}");
    }
}

/// `critical --method discrete`: below the EB law's threshold the discrete search finds no
/// load scale. That is the solver giving up, not a result: exit 1 with the solver's words,
/// not the closed form's "below the threshold" (which was printed with exit 0).
#[test]
fn discrete_solver_failure_exits_1_with_its_own_reason() {
    let o = softbeam(&[
        "critical",
        "--model",
        "eb",
        "--bc",
        "pinned",
        "--slenderness",
        "2",
        "--method",
        "discrete",
        "--elements",
        "8",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.starts_with("error: no load scale"), "{err}");
    assert!(!err.contains("threshold"), "{err}");
    assert!(o.stdout.is_empty());
}

/// A scan that ends without the mode is a result, in the scan's words (the load it searched
/// to), not the closed form's wording.
#[test]
fn discrete_scan_without_the_mode_reports_the_scan() {
    let o = softbeam(&[
        "critical",
        "--model",
        "timoshenko",
        "--bc",
        "pinned",
        "--slenderness",
        "1",
        "--method",
        "discrete",
        "--elements",
        "8",
        "--format",
        "json",
    ]);
    let v = json(&o);
    let outcome = v["outcome"].as_str().unwrap();
    assert!(
        outcome.starts_with("found 0 of 1 critical points up to p = "),
        "{outcome}"
    );
    assert!(v["critical_load"].is_null());
}

/// `critical --slenderness 1e300` printed `critical_load: 0.0`, outcome `ok`. Outside
/// [1e-100, 1e100] (and for modes above 1000) the command refuses, stating the range.
#[test]
fn slenderness_and_mode_outside_the_representable_range_exit_2() {
    for (s, mode) in [
        ("1e300", "1"),
        ("1e101", "1"),
        ("1e160", "1"),
        ("1e-101", "1"),
        ("1e-300", "1"),
        ("5", "1001"),
        ("5", "4000000000"),
    ] {
        for model in ["euler", "eb", "linear", "slab"] {
            let o = softbeam(&[
                "critical",
                "--model",
                model,
                "--bc",
                "pinned",
                "--slenderness",
                s,
                "--mode",
                mode,
            ]);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{model} {s} {mode}: {err}");
            let named = if mode == "1" {
                "[1e-100, 1e100]"
            } else {
                "1..=1000"
            };
            assert!(err.contains(named), "{model} {s} {mode}: {err}");
        }
    }
    let o = softbeam(&[
        "sweep",
        "--model",
        "eb",
        "--bc",
        "pinned",
        "--slenderness",
        "1e50,1e200",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// The `m`-th positive root of `tan z = z` (the antisymmetric clamped-clamped Euler mode,
/// `P = 4 z^2 EI / L^2`), by bisection on `(m pi, m pi + pi/2)` where `sin z - z cos z`
/// changes sign.
fn tan_root(m: u32) -> f64 {
    let f = |z: f64| z.sin() - z * z.cos();
    let (mut a, mut b) = (m as f64 * PI + 1e-9, m as f64 * PI + PI / 2.0 - 1e-9);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if f(a) * f(c) <= 0.0 {
            b = c;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The Euler load `3 s^2 p = F L^2 / EI` of mode `n` (Timoshenko & Gere, Theory of Elastic
/// Stability, 1961, Sec. 2.1-2.3): pinned `(n pi)^2`; cantilever `((2n - 1) pi / 2)^2`;
/// clamped, odd `n` (symmetric) `((n + 1) pi)^2`, even `n = 2m` `(2 z_m)^2` with
/// `tan z = z`.
fn euler_load_ei(bc: &str, n: u32) -> f64 {
    let n_f = n as f64;
    match bc {
        "pinned" => (n_f * PI).powi(2),
        "cantilever" => ((2.0 * n_f - 1.0) * PI / 2.0).powi(2),
        "clamped" if n % 2 == 1 => ((n_f + 1.0) * PI).powi(2),
        "clamped" => (2.0 * tan_root(n / 2)).powi(2),
        _ => unreachable!(),
    }
}

/// At both ends of the accepted range, for every model, support and modes 1 and 1000, the
/// answer is a normal double or an explained absence, never `ok` with a zero or a null. At
/// `L/H = 1e100` every model is the Euler column to O((H/L)^2) = 1e-200, so the load must be
/// the Euler load: relative 1e-12 (the round-off of a few dozen operations; the root of
/// `tan z = z` is bisected to the last bit).
#[test]
fn every_model_at_the_ends_of_the_range_is_representable() {
    let models = [
        "euler",
        "eb",
        "timoshenko",
        "timoshenko-exact",
        "linear",
        "linear-unshearable",
        "slab",
    ];
    for model in models {
        for bc in ["pinned", "clamped", "cantilever"] {
            for s in ["1e100", "1e-100"] {
                for mode in ["1", "1000"] {
                    let what = format!("{model} {bc} L/H={s} mode {mode}");
                    let v = json(&softbeam(&[
                        "critical",
                        "--model",
                        model,
                        "--bc",
                        bc,
                        "--slenderness",
                        s,
                        "--mode",
                        mode,
                        "--format",
                        "json",
                    ]));
                    let outcome = v["outcome"].as_str().unwrap();
                    if outcome != "ok" {
                        assert!(v["critical_load"].is_null(), "{what}: {v}");
                        assert!(
                            outcome.contains("below the law's threshold")
                                || outcome.starts_with("not available"),
                            "{what}: {outcome}"
                        );
                        continue;
                    }
                    let p = v["critical_load"].as_f64().expect(&what);
                    assert!(p.is_normal() && p > 0.0, "{what}: p = {p}");
                    let strain = v["critical_strain"].as_f64().expect(&what);
                    assert!(strain.is_normal(), "{what}: strain = {strain}");
                    if s == "1e100" {
                        let expected = euler_load_ei(bc, mode.parse().unwrap());
                        let got = 3.0 * 1e100 * 1e100 * p;
                        assert!(
                            (got / expected - 1.0).abs() < 1e-12,
                            "{what}: F L^2/EI = {got} vs Euler {expected}"
                        );
                    }
                }
            }
        }
    }
}

fn scene_file(dir: &std::path::Path, name: &str, text: &str) -> std::path::PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn tmp() -> std::path::PathBuf {
    std::env::temp_dir().join(format!("softbeam-honest-{}", std::process::id()))
}

/// A critical scene at L/H = 1e300 printed load 0 and `ok`: refused, naming the key.
#[test]
fn scene_slenderness_outside_the_range_is_refused_naming_the_key() {
    let dir = tmp().join("slenderness");
    for s in ["1e300", "1e-300", "1e101"] {
        let p = scene_file(
            &dir,
            "s.toml",
            &format!(
                "[beam]\nlaw = \"timoshenko\"\nslenderness = {s}\n[supports]\nleft = \"pinned\"\n\
                 right = \"sliding\"\n[[load]]\nkind = \"end-force\"\n[analysis]\nkind = \"critical\"\n"
            ),
        );
        let o = softbeam(&["run", p.to_str().unwrap(), "--format", "json"]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{s}: {err}");
        assert!(err.contains("beam.slenderness"), "{s}: {err}");
        assert!(err.contains("[1e-100, 1e100]"), "{s}: {err}");
        // Scientific notation, not 300 digits.
        assert!(err.len() < 300, "{s}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `sweep --slenderness 1:2:1e15` aborted on a failed allocation (exit 134).
#[test]
fn sweep_sizes_are_bounded_before_allocation() {
    for spec in [
        "1:2:1000000000000000",
        "1:2:10000001",
        "1:2:18446744073709551615",
    ] {
        let o = softbeam(&[
            "sweep",
            "--model",
            "timoshenko",
            "--bc",
            "pinned",
            "--slenderness",
            spec,
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{spec}: {err}");
        assert!(err.contains("10000000"), "{spec}: {err}");
    }
    // 7 models x 10^7 values: each option within its bound, the product not.
    let o = softbeam(&[
        "sweep",
        "--model",
        "euler,eb,timoshenko",
        "--bc",
        "pinned",
        "--slenderness",
        "1:2:10000000",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("more than 10000000"), "{err}");
    // --vary products and counts.
    for vary in [
        vec!["--vary", "beam.slenderness=1:2:10000001"],
        vec![
            "--vary",
            "beam.slenderness=1:2:10000",
            "--vary",
            "load.0.scale=1:2:10000",
        ],
    ] {
        let mut args = vec!["sweep", "--default"];
        args.extend(vary.iter());
        let o = softbeam(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{vary:?}: {err}");
        assert!(err.contains("10000000"), "{vary:?}: {err}");
    }
}

/// A mechanism printed `invalid supports = : the supports (Free at X = 0, Sliding {
/// direction: [1.0, 0.0] } at X = L) ...`.
#[test]
fn mechanism_message_is_for_people() {
    let dir = tmp().join("mechanism");
    for (left, right) in [("free", "sliding"), ("free", "free"), ("sliding", "free")] {
        let p = scene_file(
            &dir,
            "m.toml",
            &format!(
                "[beam]\nlaw = \"timoshenko\"\nslenderness = 10.0\n[supports]\nleft = \"{left}\"\n\
                 right = \"{right}\"\n[[load]]\nkind = \"point-force\"\nat = 0.5\n[analysis]\n\
                 kind = \"critical\"\n"
            ),
        );
        let o = softbeam(&["run", p.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("invalid supports = left = "), "{err}");
        assert!(err.contains(&format!("\"{left}\"")), "{err}");
        assert_for_people(&err);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The library's own mechanism message (incremental/src/scene.rs) is for people too.
#[test]
fn library_mechanism_message_is_for_people() {
    let sc = Scene {
        left: softbeam_incremental::Support::Free,
        right: softbeam_incremental::Support::ROLLER_X,
        ..Scene::column(
            softbeam_model::LawKind::Timoshenko,
            10.0,
            ColumnSupports::Pinned,
            Resolution::default(),
        )
    };
    let Err(e) = Discretisation::new(&sc) else {
        panic!("a mechanism")
    };
    let msg = e.to_string();
    assert!(
        msg.contains("free at X = 0, sliding along [1, 0] at X = L"),
        "{msg}"
    );
    assert_for_people(&msg);
}

/// `bench --tolerance`: a failed reference run was printed as "none of the candidates
/// meets it". A case whose reference cannot be computed (here L/H = NaN: the slab refuses
/// it) reports the failure.
#[test]
fn bench_choice_failure_is_reported_as_a_failure() {
    let reports = bench::run_cases(
        vec![Case::CriticalPinned {
            slenderness: f64::NAN,
        }],
        true,
        Some(1e-2),
        1,
    );
    let choice = reports[0].choice.as_ref().expect("asked for");
    let e = choice
        .as_ref()
        .expect_err("the reference cannot be computed");
    assert!(e.to_string().contains("exact slab's closed form"), "{e}");
    assert!(reports[0].reference.is_err() && reports[0].rows.is_empty());
    let table = bench::table(&reports);
    assert!(table.contains("--tolerance choice failed: "), "{table}");
    assert!(!table.contains("none of the candidates"), "{table}");
}

/// The `--tolerance` rule computed here, independently of `tradeoff::choose`, for the two
/// critical-load cases of `bench --quick` (4, 8, 16 quadratic elements): the reference is the
/// exact slab (closed form), each law's converged value is its own closed form (exact for the
/// continuum law), its discrete values come from `critical_points`; the choice is the (law,
/// resolution) with the fewest unknowns among those with model error and discretisation error
/// each within tol/2 (ties: the cheaper law). `choose` takes the finest run (16 elements) as
/// converged value instead of the closed form, which moves any error by at most about the
/// 16-element error `e16` (below 1e-5, checked); the test requires every error to be more
/// than `3 e16` away from tol/2, so that the two readings cannot pick differently.
#[test]
fn bench_tolerance_choice_matches_a_brute_force() {
    let res: Vec<Resolution> = [4, 8, 16]
        .iter()
        .map(|&e| Resolution {
            elements: e,
            order: 2,
        })
        .collect();
    struct Cand {
        law_index: usize,
        law: &'static str,
        elements: usize,
        order: usize,
        unknowns: usize,
        model_error: f64,
        disc_error: f64,
    }
    let mut cases: Vec<(f64, Vec<Cand>)> = Vec::new();
    // The largest 16-element discretisation error: how far the two readings of "converged"
    // can move any error.
    let mut e16 = 0.0f64;
    for s in [5.0, 20.0] {
        let reference = slab_critical(Support::Pinned, s, 1).unwrap().load;
        let mut cands = Vec::new();
        for (li, law) in LAW_COST_ORDER.iter().enumerate() {
            let exact = closed_form(*law, Support::Pinned, s, 1).unwrap().load;
            for r in &res {
                let d = Discretisation::new(&Scene::column(*law, s, ColumnSupports::Pinned, *r))
                    .unwrap();
                let p = critical_points(&d, 1, &CriticalOptions::default())
                    .unwrap()
                    .points[0]
                    .p;
                let disc_error = (p / exact - 1.0).abs();
                if r.elements == 16 {
                    assert!(disc_error < 1e-5, "{law:?} at L/H = {s}: {disc_error}");
                    e16 = e16.max(disc_error);
                }
                cands.push(Cand {
                    law_index: li,
                    law: law.name(),
                    elements: r.elements,
                    order: r.order,
                    unknowns: d.ndof(),
                    model_error: (exact / reference - 1.0).abs(),
                    disc_error,
                });
            }
        }
        cases.push((s, cands));
    }
    let margin = 3.0 * e16 + 1e-12;
    let mut checked_some = 0;
    let mut checked_none = 0;
    for tol in [0.3, 0.1, 2e-2, 5e-3, 2e-3] {
        let o = softbeam(&[
            "bench",
            "--quick",
            "--repeats",
            "1",
            "--tolerance",
            &tol.to_string(),
        ]);
        let out = String::from_utf8(o.stdout.clone()).unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        for (s, cands) in &cases {
            let half = 0.5 * tol;
            for c in cands {
                for e in [c.model_error, c.disc_error] {
                    assert!(
                        (e - half).abs() > margin,
                        "tolerance {tol} is borderline for {} {} elements at L/H = {s}: {e}",
                        c.law,
                        c.elements
                    );
                }
            }
            let best = cands
                .iter()
                .filter(|c| c.model_error <= half && c.disc_error <= half)
                .min_by_key(|c| (c.unknowns, c.law_index));
            let label = format!("critical pinned L/H={s} ");
            let section = out
                .split("\n\n")
                .find(|sec| sec.starts_with(&label))
                .unwrap_or_else(|| panic!("no section {label}: {out}"));
            let line = section
                .lines()
                .find(|l| l.trim_start().starts_with("--tolerance choice"))
                .unwrap_or_else(|| panic!("no choice line: {section}"));
            match best {
                Some(c) => {
                    let want = format!(
                        "--tolerance choice: {} with {} elements of order {} ({} unknowns,",
                        c.law, c.elements, c.order, c.unknowns
                    );
                    assert!(
                        line.contains(&want),
                        "tol {tol}, L/H = {s}: {line} vs {want}"
                    );
                    checked_some += 1;
                }
                None => {
                    assert!(
                        line.contains("none of the candidates meets it"),
                        "tol {tol}, L/H = {s}: {line}"
                    );
                    checked_none += 1;
                }
            }
        }
    }
    // The tolerances exercise both outcomes and more than one choice.
    assert!(
        checked_some >= 3 && checked_none >= 1,
        "{checked_some} {checked_none}"
    );
}
