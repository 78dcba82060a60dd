//! `softbeam sweep --tolerance T` on the command line: the choice's columns on every row, the
//! sample rule, the cost summary (stderr and the JSON lines' last line), `--resume` past the
//! summary line, honest exit codes (1 when a point misses T) and bad input (exit 2 naming the
//! option). The scene is the closed-form pinned column (cheap: the chooser compares closed
//! forms with the slab's), T = 1e-2 over L/H = 8..100 (met everywhere: the worst law needed
//! there is within 0.5% of the slab), T = 1e-3 at L/H = 5 (missed: no closed form is within
//! T/2 = 5e-4 of the slab there).

use std::process::Command;

fn softbeam(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

fn scene(dir: &std::path::Path, tolerance: Option<f64>) -> String {
    let p = dir.join(format!("pinned-{}.toml", tolerance.is_some()));
    let t = tolerance.map_or(String::new(), |t| format!("tolerance = {t:e}\n"));
    std::fs::write(
        &p,
        format!(
            "[beam]\nlaw = \"timoshenko\"\nslenderness = 10.0\n[supports]\nleft = \"pinned\"\nright = \"sliding\"\n[[load]]\nkind = \"end-force\"\n[analysis]\nkind = \"critical\"\n{t}"
        ),
    )
    .unwrap();
    p.display().to_string()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("softbeam-sweep-tol-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn rows_carry_the_choice_and_the_summary_the_cost() {
    let d = tmp("rows");
    let s = scene(&d, None);
    let out = d.join("sweep.jsonl");
    let out_s = out.display().to_string();
    let args = [
        "sweep",
        &s,
        "--vary",
        "beam.slenderness=8:100:9:log",
        "--tolerance",
        "1e-2",
        "--format",
        "jsonl",
        "--out",
        &out_s,
    ];
    let (code, _, err) = softbeam(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("tolerance 1e-2: 3 sampled") && err.contains("%), wall"),
        "{err}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 10, "9 rows and the summary");
    for (i, r) in lines[..9].iter().enumerate() {
        for k in [
            "law",
            "model_error",
            "discretisation_error",
            "critical_load",
        ] {
            assert!(!r[k].is_null(), "row {i}: {k} in {r}");
        }
        // Indices 0, 4, 8 are the sample (corners and every 4th point).
        let how = r["choice"].as_str().unwrap();
        assert_eq!(how == "sampled", [0, 4, 8].contains(&i), "row {i}: {how}");
        assert!(["sampled", "reused", "chosen"].contains(&how));
        assert_eq!(r["tolerance_met"], true);
        assert!(r["elements"].is_null(), "a closed form has no elements");
    }
    let sum = &lines[9]["sweep_summary"];
    assert_eq!(sum["sampled"], 3);
    assert_eq!(
        sum["reused"].as_u64().unwrap() + sum["chosen"].as_u64().unwrap(),
        6
    );
    let share = sum["choosing_share"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&share), "{sum}");
    // --resume skips the summary line and every row: nothing left to compute.
    let mut resume = args.to_vec();
    resume.push("--resume");
    let (code, _, err) = softbeam(&resume);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("0 points computed, 9 already in the output"),
        "{err}"
    );
    // analysis.tolerance in the scene does the same; --sample-every 1 chooses every point.
    let s2 = scene(&d, Some(1e-2));
    let (code, out, err) = softbeam(&[
        "sweep",
        &s2,
        "--vary",
        "beam.slenderness=8:100:5:log",
        "--sample-every",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut rdr = csv::Reader::from_reader(out.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let how = h.iter().position(|c| c == "choice").unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 5);
    assert!(rows.iter().all(|r| &r[how] == "sampled"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_unmet_tolerance_is_written_and_exits_1() {
    let d = tmp("unmet");
    let s = scene(&d, None);
    let (code, out, err) = softbeam(&[
        "sweep",
        &s,
        "--vary",
        "beam.slenderness=5,40",
        "--tolerance",
        "1e-3",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("NOT met at 1 of 2 points"), "{err}");
    let mut rdr = csv::Reader::from_reader(out.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let met = h.iter().position(|c| c == "tolerance_met").unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert_eq!((&rows[0][met], &rows[1][met]), ("false", "true"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_tolerance_sweeps_exit_2_naming_the_option() {
    let d = tmp("bad");
    let s = scene(&d, None);
    for (args, needle) in [
        (
            vec!["--vary", "beam.law=eb,linear", "--tolerance", "1e-2"],
            "--vary beam.law",
        ),
        (
            vec!["--vary", "resolution.elements=4,8", "--tolerance", "1e-2"],
            "--vary resolution.elements",
        ),
        (
            vec!["--vary", "beam.slenderness=5,6", "--sample-every", "2"],
            "--sample-every",
        ),
        (
            vec![
                "--vary",
                "beam.slenderness=5,6",
                "--tolerance",
                "1e-2",
                "--sample-every",
                "0",
            ],
            "--sample-every",
        ),
        (
            vec!["--vary", "beam.slenderness=5,6", "--tolerance", "2"],
            "--tolerance",
        ),
    ] {
        let mut a = vec!["sweep", s.as_str()];
        a.extend(args.iter().copied());
        let (code, _, err) = softbeam(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    // A bad analysis.tolerance names the key.
    let p = d.join("bad.toml");
    std::fs::write(
        &p,
        std::fs::read_to_string(scene(&d, None)).unwrap() + "tolerance = 2.0\n",
    )
    .unwrap();
    let (code, _, err) = softbeam(&[
        "sweep",
        &p.display().to_string(),
        "--vary",
        "beam.slenderness=5,6",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("analysis.tolerance"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
