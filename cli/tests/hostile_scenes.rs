//! Hostile scene files, on stable and in CI (the cargo-fuzz targets in `fuzz/` need
//! `RUSTC_BOOTSTRAP`): the fuzz seed corpus and every crash regression replayed through the
//! parser and `plan()`; a proptest mutation fuzz of the example scenes; the binary on hostile
//! files (exit code 2 and a message, never a panic).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use softbeam_cli::scene_file::{AnalysisPlan, SceneFile, MAX_POINTS};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Largest number of elements a plan may have (`resolution.elements`).
const MAX_ELEMENTS: usize = 1_000_000;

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

/// Every key of the format, and the table names: an input error names one of them.
const KEYS: &[&str] = &[
    "beam",
    "supports",
    "load",
    "analysis",
    "resolution",
    "law",
    "slenderness",
    "shear_modulus",
    "width",
    "thickness",
    "left",
    "right",
    "kind",
    "at",
    "direction",
    "scale",
    "fixed",
    "method",
    "max_load",
    "max_load_ei",
    "max_points",
    "mode",
    "count",
    "max_end_rotation",
    "branch",
    "elements",
    "order",
];

/// An error message names a key of the format, or says where the TOML is malformed.
fn explains(msg: &str) -> bool {
    let located = msg.contains("at line ") || msg.contains("line ") && msg.contains("column ");
    located
        || KEYS.iter().any(|k| {
            msg.match_indices(k).any(|(i, _)| {
                // As a word, not inside another one (`kind` in `kinds`).
                let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
                let before = msg[..i].chars().next_back().is_none_or(|c| !word(c));
                let after = msg[i + k.len()..].chars().next().is_none_or(|c| !word(c));
                before && after
            })
        })
}

/// Parses and plans `text`; panics (with the input) on a bad outcome: an unexplained error, or
/// a plan bigger than the limits. `Ok(true)` if the scene planned.
fn check(text: &str) -> Result<bool, String> {
    let scene = match SceneFile::from_toml(text) {
        Ok(s) => s,
        Err(e) => {
            let msg = e.to_string();
            return if explains(&msg) {
                Ok(false)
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
            Ok(true)
        }
        Err(e) => {
            let msg = e.to_string();
            if explains(&msg) {
                Ok(false)
            } else {
                Err(format!("plan error names no key: {msg:?}"))
            }
        }
    }
}

/// Runs `check` with panics caught, naming the input.
fn check_caught(name: &str, bytes: &[u8]) -> Result<(), String> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        // Not UTF-8: `softbeam run` refuses it when reading (tested below); the parser
        // takes `&str`, so the lossy text is what can reach it.
        let lossy = String::from_utf8_lossy(bytes).into_owned();
        return check_caught(name, lossy.as_bytes());
    };
    match std::panic::catch_unwind(|| check(text)) {
        Ok(Ok(_)) => Ok(()),
        Ok(Err(e)) => Err(format!("{name}: {e}")),
        Err(_) => Err(format!("{name}: panicked")),
    }
}

#[test]
fn corpus_and_regressions_never_panic() {
    let mut inputs = files(&root().join("fuzz/corpus/scene_parse"));
    assert!(inputs.len() >= 20, "fuzz/corpus/scene_parse/ is missing");
    inputs.extend(files(&root().join("fuzz/regressions")));
    let failures: Vec<String> = inputs
        .iter()
        .filter_map(|p| {
            let bytes = std::fs::read(p).unwrap();
            check_caught(&p.display().to_string(), &bytes).err()
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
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
                Ok(ok) => {
                    planned.set(planned.get() + ok as usize);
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

/// Scenes that keep their structure and only get extreme numbers: the same checks, with
/// more of them reaching `plan()` validation.
#[test]
fn extreme_numbers_in_examples_are_refused_or_planned() {
    let ex = examples();
    let mut runner = TestRunner::new(Config {
        cases: 10_000,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (
        0..ex.len(),
        prop::collection::vec(
            (any::<usize>(), prop::sample::select(EXTREMES))
                .prop_map(|(i, v)| Mutation::Number(i, v)),
            1..=3,
        ),
    );
    runner
        .run(&strategy, |(k, ms)| {
            let bytes = mutate(&ex[k].1, &ms);
            let text = String::from_utf8(bytes).expect("number replacements keep UTF-8");
            check(&text)
                .map(|_| ())
                .map_err(|e| TestCaseError::fail(format!("{}: {e}\n{text}", ex[k].0)))
        })
        .unwrap();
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
}

#[test]
fn binary_refuses_hostile_files_with_exit_code_2() {
    let corpus = root().join("fuzz/corpus/scene_parse");
    for name in [
        "elements-1e9.toml",
        "max-points-1e12.toml",
        "elements-overflow.toml",
        "nan-slenderness.toml",
        "negative-thickness.toml",
        "slenderness-zero.toml",
        "invalid-utf8.toml",
        "empty.toml",
        "deep-nesting-array.toml",
        "malformed-unclosed.toml",
        "wrong-type-slenderness.toml",
        "unknown-key-typo.toml",
    ] {
        let path = corpus.join(name);
        assert!(path.is_file(), "{name} is missing");
        for cmd in ["run", "trace"] {
            let o = Command::new(env!("CARGO_BIN_EXE_softbeam"))
                .arg(cmd)
                .arg(&path)
                .output()
                .expect("binary runs");
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(!stderr.contains("panicked"), "{cmd} {name}: {stderr}");
            assert_eq!(o.status.code(), Some(2), "{cmd} {name}: {stderr}");
            assert!(stderr.starts_with("error: "), "{cmd} {name}: {stderr}");
            assert!(stderr.trim().len() > "error: ".len(), "{cmd} {name}");
        }
    }
}

/// `max_load_ei / (3 s^2)` overflowing (tiny L/H) or underflowing (huge L/H) is bad input
/// naming the key, not a run that fails later (found by the fuzz corpus: exit 1, "singular
/// tangent" / "invalid continuation option p_max = 0").
#[test]
fn load_bound_out_of_range_at_extreme_slenderness_is_refused() {
    let corpus = root().join("fuzz/corpus/scene_parse");
    for name in ["max-load-ei-tiny-s.toml", "slenderness-huge.toml"] {
        let text = std::fs::read_to_string(corpus.join(name)).unwrap();
        let err = SceneFile::from_toml(&text)
            .unwrap()
            .plan()
            .expect_err(name)
            .to_string();
        assert!(err.contains("analysis.max_load_ei"), "{name}: {err}");
        let o = Command::new(env!("CARGO_BIN_EXE_softbeam"))
            .arg("run")
            .arg(corpus.join(name))
            .output()
            .expect("binary runs");
        assert_eq!(o.status.code(), Some(2), "{name}");
    }
}
