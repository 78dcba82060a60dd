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
        "case,law,elements,order,unknowns,time_ms,value,error_converged,error_reference,pareto,reference,reference_value,reference_error"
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

/// The rows of `bench --quick --format csv`, split at commas (no field contains one).
fn quick_csv_rows() -> Vec<Vec<String>> {
    let out = softbeam(&["bench", "--quick", "--repeats", "1", "--format", "csv"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// Issue 10: the reference of a path case is the converged plane-strain strip of the same
/// scene, not a beam law, and it carries its own finite error estimate, small against what it
/// is used to measure: the spread of the laws' converged values. The critical cases keep the
/// exact slab (estimate 0).
///
/// The bound `spread / 10`: a reference whose own error is below a tenth of the model
/// differences still ranks the laws and gives their model errors to one digit. Measured
/// (this code, `--quick`): estimates 1.4e-4 (cantilever) and 3.7e-4 (platen), spreads 9.1e-3
/// and 8.1e-2 (margins about 6 and 20 over the bound).
#[test]
fn path_references_are_the_strip_with_an_estimate_below_the_law_spread() {
    let rows = quick_csv_rows();
    for (case, mesh) in [
        (
            "cantilever tip FL^2/EI=5 L/H=20",
            "plane-strain 80x4 graded 8:1",
        ),
        (
            "platen post-buckling theta(L/2)=90deg L/H=20",
            "plane-strain 80x4 uniform",
        ),
    ] {
        let of_case: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == case).collect();
        assert_eq!(of_case.len(), 15, "{case}");
        for r in &of_case {
            assert_eq!(r[10], mesh, "{case}");
        }
        let reference: f64 = of_case[0][11].parse().unwrap();
        let estimate: f64 = of_case[0][12].parse().unwrap();
        assert!(estimate.is_finite() && estimate > 0.0, "{case}: {estimate}");
        // Each law's converged value: its finest (most unknowns) run.
        let mut converged = Vec::new();
        for law in [
            "linear-unshearable",
            "linear",
            "eb",
            "timoshenko",
            "timoshenko-exact",
        ] {
            let finest = of_case
                .iter()
                .filter(|r| r[1] == law)
                .max_by_key(|r| r[4].parse::<usize>().unwrap())
                .unwrap_or_else(|| panic!("{case}: no {law} row"));
            converged.push(finest[6].parse::<f64>().unwrap());
        }
        let spread = (converged.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - converged.iter().copied().fold(f64::INFINITY, f64::min))
            / reference.abs();
        assert!(
            estimate < spread / 10.0,
            "{case}: estimate {estimate:e}, spread {spread:e}"
        );
        // The rows' errors are against this reference.
        for r in &of_case {
            let v: f64 = r[6].parse().unwrap();
            let e: f64 = r[8].parse().unwrap();
            let want = (v / reference - 1.0).abs();
            // 1e-3 relative: the CSV prints the error to 4 digits.
            assert!((e - want).abs() <= 1e-3 * want + 1e-15, "{case}: {r:?}");
        }
    }
    for case in ["critical pinned L/H=5", "critical pinned L/H=20"] {
        for r in rows.iter().filter(|r| r[0] == case) {
            assert_eq!(
                (r[10].as_str(), r[12].as_str()),
                ("exact slab closed form", "0.000e0")
            );
        }
    }
}

/// The table prints every case's reference with its estimate beside it.
#[test]
fn the_table_prints_each_reference_and_its_estimate() {
    let out = softbeam(&["bench", "--quick", "--repeats", "1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        text.matches("  reference: exact slab closed form (theory Sec. 9), exact (value ")
            .count(),
        2,
        "{text}"
    );
    for mesh in ["80x4 graded 8:1", "80x4 uniform"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("  reference: plane-strain {mesh}, est. error ")))
            .unwrap_or_else(|| panic!("{mesh}: {text}"));
        let est: f64 = line
            .split("est. error ")
            .nth(1)
            .and_then(|x| x.split(' ').next())
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        // Below 1e-3, the tolerance of docs/tradeoff.md's choices (measured: 1.4e-4, 3.7e-4).
        assert!(est.is_finite() && est > 0.0 && est < 1e-3, "{line}");
    }
}
