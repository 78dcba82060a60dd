//! Hostile scene files, on stable and in CI (the cargo-fuzz targets in `fuzz/` need
//! `RUSTC_BOOTSTRAP`): the fuzz seed corpus and every crash regression replayed through the
//! parser and `plan()`; a proptest mutation fuzz of the example scenes. The binary on hostile
//! files (exit code 2 and a message, never a panic) is `cli/tests/hostile_binary.rs`.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use softbeam_scene::scene_file::{AnalysisPlan, Plan, SceneFile, MAX_POINTS};
use softbeam_scene::RunResult;
use std::path::{Path, PathBuf};

/// Largest number of elements a plan may have (`resolution.elements`).
const MAX_ELEMENTS: usize = 100_000;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The files of a directory, sorted (none if it does not exist).
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    v.retain(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"));
    v.sort();
    v
}

fn examples() -> Vec<(String, String)> {
    let v: Vec<(String, String)> = files(&root().join("examples"))
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    assert!(v.len() >= 5, "examples/*.toml not found");
    v
}

/// The dotted keys of the format (`load[i]` written `load[]`), and the tables.
const KEYS: &[&str] = &[
    "beam",
    "supports",
    "load",
    "analysis",
    "resolution",
    "beam.law",
    "beam.slenderness",
    "beam.shear_modulus",
    "beam.width",
    "beam.thickness",
    "supports.left",
    "supports.right",
    "supports.left.kind",
    "supports.left.direction",
    "supports.right.kind",
    "supports.right.direction",
    "load[]",
    "load[].kind",
    "load[].at",
    "load[].direction",
    "load[].scale",
    "load[].fixed",
    "analysis.kind",
    "analysis.method",
    "analysis.max_load",
    "analysis.max_load_ei",
    "analysis.max_points",
    "analysis.mode",
    "analysis.count",
    "analysis.max_end_rotation",
    "analysis.max_end_deflection",
    "analysis.branch",
    "analysis.max_step",
    "analysis.predictor",
    "analysis.tolerance",
    "resolution.elements",
    "resolution.thickness_elements",
    "resolution.order",
    "resolution.grading",
];

/// The key an error message names in its key slot: `invalid KEY = ...`, `unknown key
/// `KEY``, or `KEY: TOML parse error ...`.
fn named_key(msg: &str) -> Option<String> {
    if let Some(rest) = msg.strip_prefix("invalid ") {
        return rest.split_once(" = ").map(|(k, _)| k.to_string());
    }
    if let Some(rest) = msg.strip_prefix("unknown key `") {
        return rest.split_once('`').map(|(k, _)| k.to_string());
    }
    msg.split_once(": TOML parse error")
        .map(|(k, _)| k.to_string())
}

/// A key with its load index erased (`load[3].kind` -> `load[].kind`).
fn schema_key(key: &str) -> String {
    match key.strip_prefix("load[") {
        Some(rest) => match rest.split_once(']') {
            Some((_, tail)) => format!("load[]{tail}"),
            None => key.to_string(),
        },
        None => key.to_string(),
    }
}

/// A TOML syntax or type error, located by line and column.
fn located(msg: &str) -> bool {
    msg.contains("TOML parse error at line ") && msg.contains(", column ")
}

/// An error message names the offending key: a key of the format in its key slot (any key
/// the user wrote, for an unknown key), or, for TOML that does not parse, the line and column.
fn explains(msg: &str) -> bool {
    if msg.starts_with("unknown key `") {
        return named_key(msg).is_some_and(|k| !k.is_empty());
    }
    if located(msg) {
        return true;
    }
    named_key(msg).is_some_and(|k| KEYS.contains(&schema_key(&k).as_str()))
}

/// What a corpus file must give.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    /// A valid scene: it plans and runs (with the caps of [`capped`]).
    Runs,
    /// An error naming this key in its key slot.
    Key(&'static str),
    /// A TOML syntax error located by line and column, with no key to name.
    Located,
    /// Plans, and its run fails as bad input naming this key.
    RunKey(&'static str),
}

/// Every file of `fuzz/corpus/scene_parse/` and `fuzz/regressions/` and what it must give,
/// read off the file itself (a new file without an entry fails the test).
const CORPUS: &[(&str, Expect)] = &[
    ("all-fixed.toml", Expect::Key("load[0].fixed")),
    ("base-critical.toml", Expect::Runs),
    // BOM + a [beam] with a law only: the first missing table is named.
    ("bom.toml", Expect::Key("supports")),
    ("both-max-loads.toml", Expect::Key("analysis.max_load_ei")),
    ("branch-zero.toml", Expect::Key("analysis.branch")),
    ("count-i64-min.toml", Expect::Key("analysis.count")),
    ("datetime-value.toml", Expect::Key("beam.slenderness")),
    ("deep-dotted-key.toml", Expect::Located),
    ("deep-nesting-array.toml", Expect::Key("analysis.method")),
    (
        "deep-nesting-inline-table.toml",
        Expect::Key("resolution.elements"),
    ),
    ("duplicate-key.toml", Expect::Key("beam.slenderness")),
    ("duplicate-table.toml", Expect::Located),
    ("elements-1e9.toml", Expect::Key("resolution.elements")),
    ("elements-i64-max.toml", Expect::Key("resolution.elements")),
    ("elements-negative.toml", Expect::Key("resolution.elements")),
    ("elements-overflow.toml", Expect::Key("resolution.elements")),
    ("empty.toml", Expect::Key("beam")),
    ("end-moment-clamped.toml", Expect::Key("load[0].at")),
    ("euler-discrete.toml", Expect::Key("beam.law")),
    ("ex-cantilever-tip-load.toml", Expect::Runs),
    ("ex-immovable-uniform-load.toml", Expect::Runs),
    ("ex-pinned-critical.toml", Expect::Runs),
    ("ex-pinned-post-buckling.toml", Expect::Runs),
    ("ex-self-weight-critical.toml", Expect::Runs),
    ("hex-int.toml", Expect::Runs),
    ("inf-slenderness.toml", Expect::Key("beam.slenderness")),
    // Not UTF-8 (the lossy text has `law = "timo\u{fffd}\u{fffd}shenko"`), and [beam] only.
    ("invalid-utf8.toml", Expect::Key("supports")),
    ("malformed-string.toml", Expect::Key("beam.law")),
    ("malformed-unclosed.toml", Expect::Located),
    (
        "max-load-ei-overflow.toml",
        Expect::Key("analysis.max_load_ei"),
    ),
    ("max-load-ei-tiny-s.toml", Expect::Key("beam.slenderness")),
    (
        "max-load-ei-underflow.toml",
        Expect::Key("analysis.max_load_ei"),
    ),
    ("max-points-1e12.toml", Expect::Key("analysis.max_points")),
    ("max-points-zero.toml", Expect::Key("analysis.max_points")),
    ("mechanism.toml", Expect::RunKey("supports")),
    ("missing-analysis.toml", Expect::Key("analysis")),
    ("mode-huge.toml", Expect::Key("analysis.mode")),
    ("nan-direction.toml", Expect::Key("load[0].direction")),
    ("nan-scale.toml", Expect::Key("load[0].scale")),
    ("nan-slenderness.toml", Expect::Key("beam.slenderness")),
    ("neg-inf-max-load.toml", Expect::Key("analysis.max_load")),
    ("negative-thickness.toml", Expect::Key("beam.thickness")),
    ("nul-crlf.toml", Expect::Located),
    ("only-comment.toml", Expect::Key("beam")),
    ("partial-si.toml", Expect::Key("beam.shear_modulus")),
    ("point-force-at-string.toml", Expect::Key("load[0].at")),
    ("point-force-outside.toml", Expect::Key("load[0].at")),
    ("slab-path.toml", Expect::Key("beam.law")),
    ("slenderness-huge.toml", Expect::Key("beam.slenderness")),
    ("slenderness-neg-zero.toml", Expect::Key("beam.slenderness")),
    (
        "slenderness-subnormal.toml",
        Expect::Key("beam.slenderness"),
    ),
    ("slenderness-zero.toml", Expect::Key("beam.slenderness")),
    ("unicode-keys.toml", Expect::Key("beam.läw")),
    ("unicode-values.toml", Expect::Key("supports.left")),
    ("unknown-key-load.toml", Expect::Key("load[0].magnitude")),
    (
        "unknown-key-support-table.toml",
        Expect::Key("supports.right.angle"),
    ),
    ("unknown-key-top.toml", Expect::Key("extra")),
    ("unknown-key-typo.toml", Expect::Key("beam.slendernes")),
    (
        "wrong-type-direction.toml",
        Expect::Key("load[0].direction"),
    ),
    (
        "wrong-type-elements-float.toml",
        Expect::Key("resolution.elements"),
    ),
    ("wrong-type-law.toml", Expect::Key("beam.law")),
    (
        "wrong-type-slenderness.toml",
        Expect::Key("beam.slenderness"),
    ),
    (
        "wrong-type-supports-array.toml",
        Expect::Key("supports.left"),
    ),
];

/// The plan made cheap enough to run in a test: at most 16 elements, 60 path points and
/// modes up to 4. The caps change sizes only, so what the run can report (and how it
/// fails) is the same as at full size.
fn capped(mut plan: Plan) -> Plan {
    if let Some(sc) = plan.scene.as_mut() {
        sc.resolution.elements = sc.resolution.elements.min(16);
    }
    match &mut plan.analysis {
        AnalysisPlan::Critical { mode, count, .. } => {
            *mode = (*mode).min(4);
            *count = (*count).min(5 - *mode);
        }
        AnalysisPlan::Path { max_points, .. } => *max_points = (*max_points).min(60),
        AnalysisPlan::PostBuckling {
            mode, max_points, ..
        } => {
            *mode = (*mode).min(4);
            *max_points = (*max_points).min(60);
        }
    }
    plan
}

/// Runs a (capped) plan: an error is a message for people; a result has no non-finite
/// number and no zero critical load, and says why it has fewer points than asked for.
fn run_checked(plan: &Plan) -> Result<String, String> {
    match plan.run() {
        Err(e) => {
            let msg = e.to_string();
            if msg.is_empty()
                || msg.contains(" { ")
                || msg.contains("Some(")
                || msg.contains(" = :")
            {
                return Err(format!("run error not for people: {msg:?}"));
            }
            Ok(format!("error: {msg}"))
        }
        Ok(RunResult::Critical(c)) => {
            for p in &c.points {
                if !(p.load.is_normal() && p.load_ei.is_finite()) {
                    return Err(format!("critical load {} ({})", p.load, c.outcome));
                }
            }
            if c.points.is_empty() && c.outcome == "ok" {
                return Err("no critical point, outcome ok".into());
            }
            Ok(format!("{} points, {}", c.points.len(), c.outcome))
        }
        Ok(RunResult::Path(p)) => {
            for r in &p.records {
                let v = [
                    r.load,
                    r.tip_x,
                    r.tip_y,
                    r.tip_rotation,
                    r.mid_deflection,
                    r.end_shortening,
                ];
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(format!("non-finite record {r:?}"));
                }
            }
            if p.records.is_empty() || p.stop.is_empty() {
                return Err(format!("{} records, stop {:?}", p.records.len(), p.stop));
            }
            Ok(format!("{} records, stop: {}", p.records.len(), p.stop))
        }
    }
}

/// Parses and plans `text`; `Err` on a bad outcome: an error that names no key, or a plan
/// bigger than the limits. `Ok(Some(plan))` if the scene planned, `Ok(None)` for an
/// explained error.
fn check(text: &str) -> Result<Option<Plan>, String> {
    let scene = match SceneFile::from_toml(text) {
        Ok(s) => s,
        Err(e) => {
            let msg = e.to_string();
            return if explains(&msg) {
                Ok(None)
            } else {
                Err(format!("parse error names no key or place: {msg:?}"))
            };
        }
    };
    let written_elements = scene.resolution.elements;
    let written_points = scene.analysis.max_points;
    match scene.plan() {
        Ok(plan) => {
            if written_elements.is_some_and(|n| n > MAX_ELEMENTS as i64)
                || written_points.is_some_and(|n| n > MAX_POINTS)
            {
                return Err(format!(
                    "planned elements = {written_elements:?}, max_points = {written_points:?}"
                ));
            }
            if let Some(sc) = &plan.scene {
                if sc.resolution.elements > MAX_ELEMENTS {
                    return Err(format!("plan has {} elements", sc.resolution.elements));
                }
            }
            if let AnalysisPlan::Path { max_points, .. }
            | AnalysisPlan::PostBuckling { max_points, .. } = plan.analysis
            {
                if max_points > MAX_POINTS as usize {
                    return Err(format!("plan has max_points = {max_points}"));
                }
            }
            Ok(Some(plan))
        }
        Err(e) => {
            let msg = e.to_string();
            if explains(&msg) {
                Ok(None)
            } else {
                Err(format!("plan error names no key: {msg:?}"))
            }
        }
    }
}

/// The capped plan of a text that plans.
fn capped_plan_again(text: &str) -> Plan {
    capped(SceneFile::from_toml(text).unwrap().plan().unwrap())
}

/// The outcome of one corpus file, checked against its [`Expect`].
fn check_file(name: &str, bytes: &[u8], expect: Expect) -> Result<String, String> {
    // Not UTF-8: `softbeam run` refuses it when reading (tested below); the parser takes
    // `&str`, so the lossy text is what can reach it.
    let text = String::from_utf8_lossy(bytes).into_owned();
    let outcome = std::panic::catch_unwind(|| {
        let parsed = SceneFile::from_toml(&text).and_then(|s| s.plan());
        match (parsed, expect) {
            (Ok(plan), Expect::Runs) => run_checked(&capped(plan)),
            (Ok(plan), Expect::RunKey(k)) => match capped(plan).run() {
                Err(e) if e.exit_code() == 2 && named_key(&e.to_string()).as_deref() == Some(k) => {
                    run_checked(&capped_plan_again(&text)).map(|_| e.to_string())
                }
                other => Err(format!("expected a run error naming `{k}`: {other:?}")),
            },
            (Ok(_), other) => Err(format!("planned, expected {other:?}")),
            (Err(e), Expect::Key(k)) => {
                let msg = e.to_string();
                if named_key(&msg).as_deref() == Some(k) && explains(&msg) {
                    Ok(msg)
                } else {
                    Err(format!("expected the key `{k}` named: {msg:?}"))
                }
            }
            (Err(e), Expect::Located) => {
                let msg = e.to_string();
                if located(&msg) {
                    Ok(msg)
                } else {
                    Err(format!("expected a line and column: {msg:?}"))
                }
            }
            (Err(e), Expect::Runs | Expect::RunKey(_)) => Err(format!("expected to plan: {e}")),
        }
    });
    match outcome {
        Ok(r) => r.map_err(|e| format!("{name}: {e}")),
        Err(_) => Err(format!("{name}: panicked")),
    }
}

/// The seed corpus and every crash regression: parsed, planned and, where they plan, run
/// (capped); every error names the key the file gets wrong.
#[test]
fn corpus_and_regressions_name_the_offending_key_and_run() {
    let mut inputs = files(&root().join("fuzz/corpus/scene_parse"));
    assert!(inputs.len() >= 20, "fuzz/corpus/scene_parse/ is missing");
    inputs.extend(files(&root().join("fuzz/regressions")));
    let mut failures = Vec::new();
    let mut ran = 0;
    for p in &inputs {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let Some(&(_, expect)) = CORPUS.iter().find(|(n, _)| *n == name) else {
            failures.push(format!(
                "{name}: no entry in CORPUS (say what it must give)"
            ));
            continue;
        };
        let bytes = std::fs::read(p).unwrap();
        match check_file(&name, &bytes, expect) {
            Ok(_) => ran += matches!(expect, Expect::Runs | Expect::RunKey(_)) as usize,
            Err(e) => failures.push(e),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(ran >= 8, "only {ran} corpus scenes ran");
    // Every entry has its file (no stale manifest).
    for (n, _) in CORPUS {
        assert!(
            inputs
                .iter()
                .any(|p| p.file_name().is_some_and(|f| f == *n)),
            "CORPUS lists {n}, which is not in the corpus"
        );
    }
}

#[test]
fn huge_sizes_are_refused_with_the_key() {
    let base = "[beam]\nlaw = \"timoshenko\"\nslenderness = 10.0\n[supports]\nleft = \"pinned\"\n\
                right = \"sliding\"\n[[load]]\nkind = \"end-force\"\n";
    for (tail, key) in [
        (
            "[analysis]\nkind = \"critical\"\nmethod = \"discrete\"\n[resolution]\nelements = 1000000000\n",
            "resolution.elements",
        ),
        (
            "[analysis]\nkind = \"critical\"\n[resolution]\nelements = 1000001\n",
            "resolution.elements",
        ),
        (
            "[analysis]\nkind = \"path\"\nmax_load = 0.01\nmax_points = 1000000000000\n",
            "analysis.max_points",
        ),
        (
            "[analysis]\nkind = \"post-buckling\"\nmax_points = 10000001\n",
            "analysis.max_points",
        ),
        (
            "[analysis]\nkind = \"path\"\nmax_load = 0.01\nmax_points = 99999999999999999999\n",
            "max_points",
        ),
    ] {
        let text = format!("{base}{tail}");
        let err = SceneFile::from_toml(&text)
            .and_then(|s| s.plan())
            .expect_err(tail);
        assert!(err.to_string().contains(key), "{tail}: {err}");
    }
}

/// One mutation of a scene text.
#[derive(Debug, Clone)]
enum Mutation {
    /// XOR the byte at (position mod length) with a non-zero mask.
    Flip(usize, u8),
    /// Delete up to `len` bytes from (position mod length).
    Delete(usize, usize),
    /// Duplicate line (index mod lines).
    DupLine(usize),
    /// Drop line (index mod lines).
    DropLine(usize),
    /// Replace number (index mod numbers) by an extreme value.
    Number(usize, &'static str),
}

const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e309",
    "-0",
    "-0.0",
    "0",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e-320",
    "5e-324",
    "-1",
    "0.5",
    "1000000000",
    "1000001",
    "10000001",
    "1000000000000",
    "4294967296",
    "4294967297",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "0x7fffffffffffffff",
    "1_000_000",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1..=255u8).prop_map(|(i, m)| Mutation::Flip(i, m)),
        (any::<usize>(), 1..40usize).prop_map(|(i, n)| Mutation::Delete(i, n)),
        any::<usize>().prop_map(Mutation::DupLine),
        any::<usize>().prop_map(Mutation::DropLine),
        (any::<usize>(), prop::sample::select(EXTREMES)).prop_map(|(i, v)| Mutation::Number(i, v)),
        (any::<usize>(), prop::sample::select(EXTREMES)).prop_map(|(i, v)| Mutation::Number(i, v)),
    ]
}

/// Byte ranges of the number literals of a TOML text (digits with an optional sign, fraction
/// and exponent; outside comments and strings is not checked: a mutation may hit either).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (matches!(text[i], b'-' | b'+') && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !text[i - 1].is_ascii_alphanumeric() && text[i - 1] != b'_') {
            let s = i;
            i += 1;
            while i < text.len()
                && (text[i].is_ascii_digit()
                    || matches!(text[i], b'.' | b'e' | b'E' | b'_')
                    || (matches!(text[i], b'-' | b'+') && matches!(text[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn mutate(text: &str, ms: &[Mutation]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for m in ms {
        if b.is_empty() {
            break;
        }
        match *m {
            Mutation::Flip(i, mask) => {
                let i = i % b.len();
                b[i] ^= mask;
            }
            Mutation::Delete(i, n) => {
                let i = i % b.len();
                let j = (i + n).min(b.len());
                b.drain(i..j);
            }
            Mutation::DupLine(i) | Mutation::DropLine(i) => {
                let mut lines: Vec<Vec<u8>> = b
                    .split_inclusive(|&c| c == b'\n')
                    .map(<[u8]>::to_vec)
                    .collect();
                let i = i % lines.len();
                if matches!(m, Mutation::DupLine(_)) {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                } else {
                    lines.remove(i);
                }
                b = lines.concat();
            }
            Mutation::Number(i, v) => {
                let ns = numbers(&b);
                if let Some(&(s, e)) = ns.get(i % ns.len().max(1)) {
                    b.splice(s..e, v.bytes());
                }
            }
        }
    }
    b
}

#[test]
fn mutated_examples_never_panic_and_explain_errors() {
    let ex = examples();
    let mut runner = TestRunner::new(Config {
        cases: 20_000,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..ex.len(), prop::collection::vec(mutation(), 1..=4));
    let planned = std::cell::Cell::new(0usize);
    runner
        .run(&strategy, |(k, ms)| {
            let bytes = mutate(&ex[k].1, &ms);
            let text = String::from_utf8_lossy(&bytes);
            match check(&text) {
                Ok(plan) => {
                    planned.set(planned.get() + plan.is_some() as usize);
                    Ok(())
                }
                Err(e) => Err(TestCaseError::fail(format!("{}: {e}\n{text}", ex[k].0))),
            }
        })
        .unwrap();
    // The mutations are not all fatal: some mutated scenes still plan.
    eprintln!("{} of 20000 mutated scenes planned", planned.get());
    assert!(planned.get() > 500, "only {} scenes planned", planned.get());
}

/// The dotted key of the line holding byte `pos` (the `[table]` / `[[load]]` header above it
/// and the text before `=`), as the offending key of a number written there.
fn line_key(text: &str, pos: usize) -> String {
    let start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next().unwrap_or("");
    let key = line.split_once('=').map_or("", |(k, _)| k.trim());
    let mut table = String::new();
    let mut loads = 0usize;
    for l in text[..start].lines().map(str::trim) {
        if l == "[[load]]" {
            loads += 1;
            table = format!("load[{}]", loads - 1);
        } else if l.starts_with('[') {
            table = l.trim_matches(|c| c == '[' || c == ']').to_string();
        }
    }
    if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    }
}

/// The table part of a key: `load[0]`, `beam`, `analysis`, ...
fn table_of(key: &str) -> &str {
    key.split('.').next().unwrap_or(key)
}

/// Replaces numbers by extreme values (as [`mutate`]), returning the keys whose values were
/// replaced.
fn mutate_numbers(text: &str, ms: &[(usize, &'static str)]) -> (String, Vec<String>) {
    let mut t = text.to_string();
    let mut keys = Vec::new();
    for &(i, v) in ms {
        let ns = numbers(t.as_bytes());
        if let Some(&(s, e)) = ns.get(i % ns.len().max(1)) {
            keys.push(line_key(&t, s));
            t.replace_range(s..e, v);
        }
    }
    (t, keys)
}

/// Scenes that keep their structure and only get extreme numbers: every error names (the
/// table of) a key whose number was replaced, and one planned scene in ten is run (capped).
#[test]
fn extreme_numbers_in_examples_are_refused_naming_the_key_or_run() {
    let ex = examples();
    let mut runner = TestRunner::new(Config {
        cases: 10_000,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (
        0..ex.len(),
        prop::collection::vec((any::<usize>(), prop::sample::select(EXTREMES)), 1..=3),
    );
    let planned = std::cell::Cell::new(0usize);
    let refused = std::cell::Cell::new(0usize);
    runner
        .run(&strategy, |(k, ms)| {
            let (text, keys) = mutate_numbers(&ex[k].1, &ms);
            let fail = |e: String| TestCaseError::fail(format!("{}: {e}\n{text}", ex[k].0));
            let err = match check(&text).map_err(&fail)? {
                Some(plan) => {
                    planned.set(planned.get() + 1);
                    if planned.get().is_multiple_of(10) {
                        run_checked(&capped(plan)).map_err(&fail)?;
                    }
                    return Ok(());
                }
                None => SceneFile::from_toml(&text)
                    .and_then(|s| s.plan())
                    .expect_err("check said refused")
                    .to_string(),
            };
            refused.set(refused.get() + 1);
            match named_key(&err) {
                Some(named) if keys.iter().any(|k| table_of(k) == table_of(&named)) => Ok(()),
                None if located(&err) => Ok(()),
                _ => Err(fail(format!(
                    "the error names no replaced key ({keys:?}): {err}"
                ))),
            }
        })
        .unwrap();
    eprintln!("{} planned, {} refused", planned.get(), refused.get());
    assert!(planned.get() > 500 && refused.get() > 500);
}

#[test]
fn mutation_helpers() {
    let t = "a = 1.5e-3\nb = -2\nc = [0.0, 1]\nname_2 = \"x\"\n";
    let spans: Vec<&str> = numbers(t.as_bytes())
        .iter()
        .map(|&(s, e)| &t[s..e])
        .collect();
    assert_eq!(spans, ["1.5e-3", "-2", "0.0", "1"]);
    let m = mutate(t, &[Mutation::Number(1, "nan")]);
    assert_eq!(String::from_utf8(m).unwrap(), t.replace("-2", "nan"));
    let m = mutate(t, &[Mutation::DupLine(0), Mutation::DropLine(3)]);
    assert_eq!(
        String::from_utf8(m).unwrap(),
        "a = 1.5e-3\na = 1.5e-3\nb = -2\nname_2 = \"x\"\n"
    );
    assert!(explains("unknown key `beam.slendernes`"));
    assert!(explains("TOML parse error at line 3, column 1"));
    assert!(!explains("something went wrong"));
    // Words are not enough: the key must be in the key slot, and a key of the format.
    assert!(!explains("the load at the kind mode"));
    assert!(!explains("invalid slenderness = 1: must be > 0"));
    assert!(explains("invalid load[3].scale = NaN: must be finite"));
    assert_eq!(
        named_key("beam.law: TOML parse error at line 2, column 7").as_deref(),
        Some("beam.law")
    );
    let scene = "[beam]\nlaw = \"eb\"\n[[load]]\nscale = 2\n[[load]]\nat = 0.5\n";
    let (t, keys) = mutate_numbers(scene, &[(1, "nan"), (0, "1e9")]);
    assert_eq!(t, scene.replace("0.5", "nan").replace("2", "1e9"));
    assert_eq!(keys, ["load[1].at", "load[0].scale"]);
}

/// `max_load_ei / (3 s^2)` overflowing (tiny L/H) or underflowing (huge L/H) is bad input
/// naming the key, not a run that fails later (found by the fuzz corpus: exit 1, "singular
/// tangent" / "invalid continuation option p_max = 0"). At the ends of the slenderness range
/// [1e-100, 1e100] a bound of 1e300 or 1e-300 is still out of range.
#[test]
fn load_bound_out_of_range_at_extreme_slenderness_is_refused() {
    let corpus = root().join("fuzz/corpus/scene_parse");
    for name in ["max-load-ei-overflow.toml", "max-load-ei-underflow.toml"] {
        let text = std::fs::read_to_string(corpus.join(name)).unwrap();
        let err = SceneFile::from_toml(&text)
            .unwrap()
            .plan()
            .expect_err(name)
            .to_string();
        assert!(err.contains("analysis.max_load_ei"), "{name}: {err}");
    }
}
