//! The binary on every example scene, checked against the library; bad scenes; scene sweeps.

use softbeam_bifurcation::continuation::{measures, Continuation, ContinuationOptions};
use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_cli::{RunResult, SceneFile};
use softbeam_incremental::{
    ColumnSupports, Discretisation, Load, LoadKind, Resolution, Scene, Support,
};
use softbeam_model::analytic::closed_form;
use softbeam_model::LawKind;
use std::path::PathBuf;
use std::process::{Command, Output};

fn bin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn example(name: &str) -> String {
    format!("{}/../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn ok_stdout(args: &[&str]) -> String {
    let o = bin(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok_stdout(args)).expect("valid JSON")
}

fn jsonl(args: &[&str]) -> Vec<serde_json::Value> {
    ok_stdout(args)
        .lines()
        .map(|l| serde_json::from_str(l).expect("valid JSON line"))
        .collect()
}

/// Equal up to JSON's float parsing (serde_json without `float_roundtrip` may be 1 ulp off).
#[track_caller]
fn close(a: Option<f64>, b: f64) {
    let a = a.expect("a number");
    assert!((a - b).abs() <= 1e-14 * b.abs().max(1e-300), "{a} vs {b}");
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("softbeam-scenes-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn pinned_critical_example_is_the_closed_form() {
    let v = json(&["run", &example("pinned-critical.toml"), "--format", "json"]);
    assert_eq!(v["analysis"], "critical");
    assert_eq!(v["method"], "analytic");
    assert!(v["elements"].is_null());
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    for (i, p) in pts.iter().enumerate() {
        let c = closed_form(
            LawKind::Timoshenko,
            ColumnSupports::Pinned,
            10.0,
            i as u32 + 1,
        )
        .unwrap();
        close(p["load"].as_f64(), c.load);
        close(p["stretch"].as_f64(), c.stretch);
        close(p["load_ei"].as_f64(), 300.0 * c.load);
    }
    // The same scene, discretised, agrees with the closed form at the mesh's accuracy.
    let text = std::fs::read_to_string(example("pinned-critical.toml")).unwrap();
    let text = text.replace("count = 3", "count = 1\nmethod = \"discrete\"");
    let RunResult::Critical(c) = SceneFile::from_toml(&text).unwrap().run().unwrap() else {
        panic!("critical expected")
    };
    assert_eq!(c.method, "discrete");
    assert_eq!(c.elements, Some(64));
    let exact = closed_form(LawKind::Timoshenko, ColumnSupports::Pinned, 10.0, 1).unwrap();
    assert!(
        (c.points[0].load / exact.load - 1.0).abs() < 1e-7,
        "{:?}",
        c.points[0]
    );
}

#[test]
fn self_weight_example_is_greenhill() {
    let v = json(&[
        "run",
        &example("self-weight-critical.toml"),
        "--format",
        "json",
    ]);
    assert_eq!(v["method"], "discrete");
    assert_eq!(v["elements"], 32);
    let sc = Scene {
        law: LawKind::Linear,
        slenderness: 1000.0,
        left: Support::Clamped,
        right: Support::Free,
        loads: vec![Load::scaled(LoadKind::Distributed { force: [-1.0, 0.0] })],
        resolution: Resolution {
            elements: 32,
            order: 3,
        },
    };
    let d = Discretisation::new(&sc).unwrap();
    let r = critical_points(&d, 1, &CriticalOptions::default()).unwrap();
    let p = &v["points"][0];
    close(p["load"].as_f64(), r.points[0].p);
    let q_ei = p["load_ei"].as_f64().unwrap();
    assert!((q_ei / 7.83735 - 1.0).abs() < 2e-5, "{q_ei}");
}

#[test]
fn cantilever_trace_is_the_library_path() {
    let recs = jsonl(&["trace", &example("cantilever-tip-load.toml")]);
    // The library directly: clamped-free, dead vertical tip force, up to F L^2/EI = 10.
    let s = 10.0;
    let sc = Scene::tip_loaded_cantilever(
        LawKind::Timoshenko,
        s,
        Resolution {
            elements: 32,
            order: 2,
        },
    );
    let d = Discretisation::new(&sc).unwrap();
    let p_max = 10.0 / (3.0 * s * s);
    // The scene's step rule for a trace without `analysis.max_step` (smooth to the eye).
    let opts = ContinuationOptions {
        max_points: 400,
        p_max,
        p_min: -p_max,
        max_rotation_step: softbeam_cli::run::SMOOTH_ROTATION_STEP,
        max_load_step: 10.0 / softbeam_cli::run::SMOOTH_LOAD_STEPS,
        ..ContinuationOptions::default()
    };
    let b = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
        .unwrap()
        .run();
    assert_eq!(recs.len(), b.points.len());
    for (r, bp) in recs.iter().zip(&b.points) {
        let m = measures(&d, &bp.u);
        close(r["load"].as_f64(), bp.p);
        close(r["tip_y"].as_f64(), m.tip_y);
        close(r["tip_rotation"].as_f64(), m.tip_rotation);
        close(r["residual"].as_f64(), bp.residual);
    }
    let last = recs.last().unwrap();
    assert!((last["load_ei"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert!(last["tip_y"].as_f64().unwrap() < -0.5);
    for k in [
        "step",
        "load",
        "load_ei",
        "tip_x",
        "tip_y",
        "tip_rotation",
        "mid_deflection",
        "end_shortening",
        "stable",
        "special",
        "residual",
    ] {
        assert!(last.get(k).is_some(), "{k}");
    }
    // CSV has the same records.
    let csv = ok_stdout(&[
        "trace",
        &example("cantilever-tip-load.toml"),
        "--format",
        "csv",
    ]);
    assert_eq!(csv.lines().count(), recs.len() + 1);
    assert!(csv.starts_with(
        "step,load,load_ei,tip_x,tip_y,tip_rotation,mid_deflection,end_shortening,stable,special,residual\n"
    ));
}

#[test]
fn immovable_and_post_buckling_examples_match_the_library() {
    for ex in ["immovable-uniform-load.toml", "pinned-post-buckling.toml"] {
        let path = example(ex);
        let recs = jsonl(&["trace", &path]);
        let RunResult::Path(p) = SceneFile::from_toml(&std::fs::read_to_string(&path).unwrap())
            .unwrap()
            .run()
            .unwrap()
        else {
            panic!("path expected")
        };
        assert_eq!(recs.len(), p.records.len(), "{ex}");
        for (r, q) in recs.iter().zip(&p.records) {
            close(r["load"].as_f64(), q.load);
            close(r["mid_deflection"].as_f64(), q.mid_deflection);
        }
    }
    // Immovable ends: symmetric sag, no end shortening, up to q L^3/EI = 100.
    let recs = jsonl(&["trace", &example("immovable-uniform-load.toml")]);
    let last = recs.last().unwrap();
    assert!((last["load_ei"].as_f64().unwrap() - 100.0).abs() < 1e-8);
    assert!(last["mid_deflection"].as_f64().unwrap() < -0.1);
    close(last["end_shortening"].as_f64(), 0.0);
    // Post-buckling starts at the (discrete) critical load, a branch point, and buckles.
    let recs = jsonl(&["trace", &example("pinned-post-buckling.toml")]);
    let exact = closed_form(LawKind::Timoshenko, ColumnSupports::Pinned, 10.0, 1).unwrap();
    assert!((recs[0]["load"].as_f64().unwrap() / exact.load - 1.0).abs() < 1e-5);
    assert_eq!(recs[0]["special"], "branch_point");
    assert!(
        recs.last().unwrap()["mid_deflection"]
            .as_f64()
            .unwrap()
            .abs()
            > 0.1
    );
}

#[test]
fn plots_are_written() {
    for (args, file) in [
        (
            vec!["trace", &example("cantilever-tip-load.toml") as &str],
            "c.svg",
        ),
        (vec!["run", &example("self-weight-critical.toml")], "s.svg"),
    ] {
        let f = tmp(file);
        let mut a = args.clone();
        let fs = f.to_str().unwrap().to_string();
        a.extend(["--plot", &fs]);
        ok_stdout(&a);
        let svg = std::fs::read_to_string(&f).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{file}");
    }
}

fn bad(scene: &str, key: &str) {
    let f = tmp(&format!("bad-{}.toml", key.replace(['.', '[', ']'], "_")));
    std::fs::write(&f, scene).unwrap();
    let o = bin(&["run", f.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{key}: {err}");
    assert!(err.contains(key), "{key}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

const BASE: &str = r#"
[beam]
law = "timoshenko"
slenderness = 10.0

[supports]
left = "pinned"
right = "sliding"

[[load]]
kind = "end-force"

[analysis]
kind = "critical"
"#;

#[test]
fn bad_scenes_exit_2_naming_the_key() {
    bad(&BASE.replace("10.0", "\"ten\""), "beam.slenderness");
    bad(
        &BASE.replace("slenderness", "slendernes"),
        "did you mean `slenderness`",
    );
    bad(
        &BASE.replace(
            "slenderness = 10.0",
            "slenderness = 10.0\nthickness = -0.01\nwidth = 0.1\nshear_modulus = 1e6",
        ),
        "beam.thickness",
    );
    bad(&BASE.replace("10.0", "0.0"), "beam.slenderness");
    bad(&BASE.replace("10.0", "nan"), "beam.slenderness");
    bad(&format!("{BASE}max_load = 0.001\n"), "analysis.max_load");
    bad(
        &format!("{BASE}method = \"discrete\"\nmax_load = 0.01\n"),
        "analysis.max_load",
    );
    bad(
        &BASE.replace("timoshenko", "timoshenco"),
        "did you mean `timoshenko`",
    );
    bad(
        &BASE.replace("right = \"sliding\"", "right = \"pinned\""),
        "supports.right = \"sliding\"",
    );
    bad(
        &format!("{BASE}[resolution]\nelements = 2000000\n"),
        "resolution.elements",
    );
    bad(
        &BASE.replace(
            "\"critical\"",
            "\"path\"\nmax_points = 100000000\nmax_load = 1.0",
        ),
        "analysis.max_points",
    );
    bad(
        &BASE.replace("\"critical\"", "\"path\""),
        "analysis.max_load",
    );
    bad(&format!("{BASE}colour = 1\n"), "analysis.colour");
    bad(
        &BASE
            .replace("law = \"timoshenko\"", "law = \"euler\"")
            .replace("\"critical\"", "\"path\"\nmax_load = 1.0"),
        "beam.law",
    );
    bad(
        &BASE
            .replace("right = \"sliding\"", "right = \"free\"")
            .replace("left = \"pinned\"", "left = \"free\""),
        "supports",
    );
}

#[test]
fn critical_method_discrete_on_the_command_line() {
    let v = json(&[
        "critical",
        "--model",
        "timoshenko",
        "--bc",
        "cantilever",
        "--slenderness",
        "5",
        "--method",
        "discrete",
        "--elements",
        "16",
        "--order",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(v["method"], "discrete");
    assert_eq!(v["elements"], 16);
    let sc = Scene::column(
        LawKind::Timoshenko,
        5.0,
        ColumnSupports::Cantilever,
        Resolution {
            elements: 16,
            order: 3,
        },
    );
    let d = Discretisation::new(&sc).unwrap();
    let r = critical_points(&d, 1, &CriticalOptions::default()).unwrap();
    close(v["critical_load"].as_f64(), r.points[0].p);
    let v = json(&[
        "critical",
        "--model",
        "eb",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(v["method"], "analytic");
    assert!(v["elements"].is_null());
    for (args, opt) in [
        (vec!["--method", "numeric"], "--method"),
        (
            vec!["--method", "discrete", "--elements", "0"],
            "--elements",
        ),
        (vec!["--method", "discrete", "--order", "7"], "--order"),
        (vec!["--elements", "8"], "--elements"),
    ] {
        let mut a = vec![
            "critical",
            "--model",
            "eb",
            "--bc",
            "pinned",
            "--slenderness",
            "5",
        ];
        a.extend(args);
        let o = bin(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(opt), "{a:?}");
    }
    let o = bin(&[
        "critical",
        "--model",
        "slab",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--method",
        "discrete",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn scene_sweeps_stream_resume_and_shard() {
    let out = tmp("sw.csv");
    let o = out.to_str().unwrap();
    let args = [
        "sweep",
        "--default",
        "--vary",
        "beam.law=eb,timoshenko",
        "--vary",
        "beam.slenderness=2:20:4",
        "--out",
        o,
    ];
    ok_stdout(&args);
    let full = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    assert_eq!(lines.len(), 1 + 8);
    assert!(lines[0].starts_with("beam.law,beam.slenderness,method,elements,mode,critical_load,"));
    assert!(lines[0].ends_with(",error"));
    assert!(lines[1].starts_with("eb,2,analytic,"));
    assert!(lines[8].starts_with("timoshenko,20,analytic,"));
    let c = closed_form(LawKind::Timoshenko, ColumnSupports::Pinned, 20.0, 1).unwrap();
    assert_eq!(
        lines[8].split(',').nth(5).unwrap().parse::<f64>().unwrap(),
        c.load
    );
    // Kill-and-resume: keep the header, 3 rows and a torn line; --resume completes the file.
    let partial: String = lines[..4]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        + "timosh";
    std::fs::write(&out, partial).unwrap();
    let mut a = args.to_vec();
    a.push("--resume");
    ok_stdout(&a);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), full);
    // Shards are disjoint and cover the sweep.
    let mut rows = Vec::new();
    for k in ["1/3", "2/3", "3/3"] {
        let mut a = args[..6].to_vec();
        a.extend(["--shard", k]);
        let text = ok_stdout(&a);
        rows.extend(text.lines().skip(1).map(str::to_string));
    }
    rows.sort();
    let mut all: Vec<String> = lines[1..].iter().map(|s| s.to_string()).collect();
    all.sort();
    assert_eq!(rows, all);
    // A failed point is a row with its error; JSON lines.
    let recs = jsonl(&[
        "sweep",
        "--default",
        "--vary",
        "beam.slenderness=-1,5",
        "--format",
        "jsonl",
    ]);
    assert_eq!(recs.len(), 2);
    assert!(recs[0]["error"]
        .as_str()
        .unwrap()
        .contains("beam.slenderness"));
    assert!(recs[0]["critical_load"].is_null());
    assert!(recs[1]["error"].is_null());
    assert_eq!(recs[1]["beam.slenderness"], 5);
    // Unknown --vary keys are bad input.
    let o = bin(&["sweep", "--default", "--vary", "beam.slendernes=1,2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("slenderness"));
}

#[test]
fn default_scene_is_the_pinned_example() {
    let scene =
        SceneFile::from_toml(&std::fs::read_to_string(example("pinned-critical.toml")).unwrap())
            .unwrap();
    assert_eq!(scene.analysis.kind, "critical");
    // Euler has closed forms only: fine for the analytic critical load.
    let text = std::fs::read_to_string(example("pinned-critical.toml")).unwrap();
    let RunResult::Critical(c) = SceneFile::from_toml(&text.replace("timoshenko", "euler"))
        .unwrap()
        .run()
        .unwrap()
    else {
        panic!("critical expected")
    };
    let e = closed_form(LawKind::Euler, ColumnSupports::Pinned, 10.0, 1).unwrap();
    assert_eq!(c.points[0].load, e.load);
    // Every example parses and validates.
    for ex in std::fs::read_dir(format!("{}/../examples", env!("CARGO_MANIFEST_DIR"))).unwrap() {
        let p = ex.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let s = SceneFile::from_toml(&std::fs::read_to_string(&p).unwrap()).unwrap();
            s.plan().unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
    }
}
