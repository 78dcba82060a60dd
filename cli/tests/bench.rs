//! `softbeam bench`: runs, reports a Pareto front per case, and refuses bad options.

use std::process::Command;

fn softbeam(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .expect("run softbeam")
}

#[test]
fn quick_bench_writes_every_run_with_a_pareto_front_per_case() {
    let out = softbeam(&["bench", "--quick", "--repeats", "1", "--format", "csv"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "case,law,elements,order,unknowns,time_ms,value,error_converged,error_reference,pareto"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 4 cases x 5 laws x 3 resolutions.
    assert_eq!(rows.len(), 60, "{text}");
    for case in ["critical pinned L/H=5", "cantilever tip FL^2/EI=5 L/H=20"] {
        assert!(
            rows.iter().any(|r| r[0] == case && r[9] == "true"),
            "{case}"
        );
    }
    for r in &rows {
        let e: f64 = r[8].parse().unwrap();
        assert!(e.is_finite() && e >= 0.0);
    }
}

#[test]
fn bad_tolerance_exits_2_naming_the_option() {
    for bad in ["0", "-1", "nan", "abc"] {
        let out = softbeam(&["bench", "--quick", "--tolerance", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("--tolerance"),
            "{bad}"
        );
    }
}
