//! Integration tests of the `softbeam` binary.

use softbeam_model::analytic::closed_form;
use softbeam_model::slab::slab_critical;
use softbeam_model::{LawKind, Support};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = run(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

#[test]
fn critical_json_equals_the_library() {
    let v = json(&[
        "critical",
        "--model",
        "timoshenko",
        "--bc",
        "clamped",
        "--slenderness",
        "10",
        "--mode",
        "2",
        "--format",
        "json",
    ]);
    let c = closed_form(LawKind::Timoshenko, Support::Clamped, 10.0, 2).unwrap();
    assert_eq!(v["model"], "timoshenko");
    assert_eq!(v["bc"], "clamped");
    assert_eq!(v["mode"], 2);
    assert_eq!(v["slenderness"], 10.0);
    assert_eq!(v["outcome"], "ok");
    // serde_json round-trips f64 exactly: equality, not tolerance.
    assert_eq!(v["critical_stretch"].as_f64(), Some(c.stretch));
    assert_eq!(v["critical_load"].as_f64(), Some(c.load));
    assert_eq!(v["critical_strain"].as_f64(), Some(c.strain));
    // The slab has no antisymmetric clamped mode: no error_vs_slab.
    assert!(v["error_vs_slab"].is_null());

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
    let c = closed_form(LawKind::EulerBernoulli, Support::Pinned, 5.0, 1).unwrap();
    let s = slab_critical(Support::Pinned, 5.0, 1).unwrap();
    assert_eq!(v["critical_load"].as_f64(), Some(c.load));
    assert_eq!(v["error_vs_slab"].as_f64(), Some(c.load / s.load - 1.0));

    let v = json(&[
        "critical",
        "--model",
        "slab",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(v["critical_load"].as_f64(), Some(s.load));
}

#[test]
fn no_critical_point_is_null_with_a_reason() {
    let v = json(&[
        "critical",
        "--model",
        "timoshenko",
        "--bc",
        "pinned",
        "--slenderness",
        "1.5",
        "--format",
        "json",
    ]);
    assert!(v["critical_load"].is_null());
    assert!(v["critical_stretch"].is_null());
    assert!(v["critical_strain"].is_null());
    assert!(v["outcome"].as_str().unwrap().contains("threshold"), "{v}");
    let o = run(&[
        "critical",
        "--model",
        "eb",
        "--bc",
        "pinned",
        "--slenderness",
        "2",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(!text.to_ascii_lowercase().contains("nan"));
    assert!(text
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("eb,pinned,1,2.0,,,,,"));
}

fn assert_usage_error(args: &[&str], option: &str) {
    let o = run(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(option), "{args:?}: {err}");
}

#[test]
fn bad_inputs_exit_2_naming_the_option() {
    let base = [
        "critical",
        "--model",
        "eb",
        "--bc",
        "pinned",
        "--slenderness",
    ];
    for bad in ["-1", "0", "nan", "inf", "abc"] {
        let mut a = base.to_vec();
        a.push(bad);
        assert_usage_error(&a, "--slenderness");
    }
    assert_usage_error(
        &[
            "critical",
            "--model",
            "eb",
            "--bc",
            "pinned",
            "--slenderness",
            "5",
            "--mode",
            "0",
        ],
        "--mode",
    );
    assert_usage_error(
        &[
            "critical",
            "--model",
            "neo",
            "--bc",
            "pinned",
            "--slenderness",
            "5",
        ],
        "timoshenko-exact",
    );
    assert_usage_error(
        &[
            "critical",
            "--model",
            "eb",
            "--bc",
            "free",
            "--slenderness",
            "5",
        ],
        "cantilever",
    );
    for (spec, what) in [
        ("1:10:0", "COUNT"),
        ("0:10:5:log", "START > 0"),
        ("1:2", "--slenderness"),
    ] {
        assert_usage_error(
            &[
                "sweep",
                "--model",
                "eb",
                "--bc",
                "pinned",
                "--slenderness",
                spec,
            ],
            what,
        );
    }
    // No arguments: help, exit 2.
    assert_eq!(run(&[]).status.code(), Some(2));
}

#[test]
fn sweep_rows_and_order() {
    let dir = std::env::temp_dir().join(format!("softbeam-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("sweep.csv");
    let o = run(&[
        "sweep",
        "--model",
        "timoshenko,slab,euler",
        "--bc",
        "pinned",
        "--slenderness",
        "1:100:7:log",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "model,bc,mode,slenderness,critical_stretch,critical_load,critical_strain,error_vs_slab,outcome"
    );
    assert_eq!(lines.len(), 1 + 3 * 7);
    for (i, model) in ["timoshenko", "slab", "euler"].iter().enumerate() {
        let mut prev = 0.0;
        for line in &lines[1 + 7 * i..1 + 7 * (i + 1)] {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f[0], *model);
            let s: f64 = f[3].parse().unwrap();
            assert!(s > prev, "slenderness ascending within a model");
            prev = s;
        }
    }
    // The first Timoshenko row (L/H = 1 < pi/sqrt 3) has no critical point; the last is L/H = 100.
    assert!(lines[1].starts_with("timoshenko,pinned,1,1.0,,,,,"));
    assert!(lines[7].starts_with("timoshenko,pinned,1,100.0,"));
    std::fs::remove_dir_all(&dir).ok();
}
