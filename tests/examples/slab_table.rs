//! `docs/slab.md`: the strip between two platens (`softbeam critical --model plane-strain --bc
//! pinned`, the same code path: `softbeam_scene::critical::evaluate_plane_strain`) against the
//! slab's closed-form critical loads (theory Sec. 9), modes 1-3 at `L/H = 2, 3, 5, 10, 20`, at
//! the named resolutions, and the observed convergence order of each element degree.
//!
//! `cargo run --release -p softbeam-tests --example slab_table` (about 3.5 min on 2 cores).
//! Exits 1, naming the case, when a case listed as reachable misses `1e-7`, when a point is
//! labelled otherwise than its strain and the element's tabulated spurious onset say, or when
//! an element degree does not converge at order `2k - 1/2` or better.

use softbeam_incremental::strip::spurious_onset_strain;
use softbeam_incremental::Resolution;
use softbeam_model::slab::slab_critical;
use softbeam_model::Support;
use softbeam_scene::critical::evaluate_plane_strain;
use std::process::ExitCode;
use std::time::Instant;

/// The accuracy the issue asks for.
const TARGET: f64 = 1e-7;

/// One case: `L/H`, mode, and the named mesh `(k, nx, ny)`.
struct Case {
    s: f64,
    mode: u32,
    mesh: (usize, usize, usize),
}

fn cases() -> Vec<Case> {
    let c = |s, mode, mesh| Case { s, mode, mesh };
    vec![
        c(2.0, 1, (4, 4, 8)),
        // Aspect 16 (no spurious onset up to 0.45): Q4 on 4 x 32 gives +1.5e-6, 8 x 64
        // +7.7e-9 (85 s).
        c(2.0, 2, (4, 6, 48)),
        // Strain 0.449, next to Biot's 0.456: 6 x 48 gives +7.0e-7.
        c(2.0, 3, (4, 8, 64)),
        c(3.0, 1, (4, 5, 4)),
        // Aspect 8 (onset 0.3775): 3 s since the strip is numbered by rows where nx < ny
        // (280 s when first measured by hand, numbered by columns on a loaded machine).
        c(3.0, 2, (4, 6, 16)),
        // The same half-wave and strain as L/H 2 mode 2 (6 x 32: +1.5e-6; 12 x 64: +7.7e-9).
        c(3.0, 3, (4, 9, 48)),
        c(5.0, 1, (4, 4, 4)),
        c(5.0, 2, (4, 8, 8)),
        // Aspect 8: Q4 on 5 x 8 gives 2.8e-6, 10 x 16 +3.7e-8 (about 10 s by rows; 174 s by
        // columns before the panel kernel).
        c(5.0, 3, (4, 10, 16)),
        c(10.0, 1, (4, 8, 4)),
        c(10.0, 2, (4, 8, 4)),
        c(10.0, 3, (4, 16, 4)),
        c(20.0, 1, (4, 16, 4)),
        c(20.0, 2, (4, 16, 4)),
        c(20.0, 3, (4, 16, 4)),
    ]
}

/// `(relative load error vs the slab, strain, outcome, seconds)`, or why there is none.
type Outcome = Result<(f64, f64, String, f64), String>;

/// One strip critical load against the slab.
fn run(s: f64, mode: u32, k: usize, nx: usize, ny: usize) -> Outcome {
    let t = Instant::now();
    let r = evaluate_plane_strain(
        Support::Pinned,
        s,
        mode,
        Resolution {
            elements: nx,
            order: k,
        },
        ny,
        softbeam_incremental::strip::StripElement::Quadrilateral,
    )
    .map_err(|e| format!("L/H {s} mode {mode} Q{k} {nx} x {ny}: {e}"))?;
    let secs = t.elapsed().as_secs_f64();
    let slab = slab_critical(Support::Pinned, s, mode)
        .map_err(|e| format!("slab L/H {s} mode {mode}: {e:?}"))?;
    let (Some(p), Some(e)) = (r.critical_load, r.critical_strain) else {
        return Err(format!(
            "L/H {s} mode {mode} Q{k} {nx} x {ny}: no critical point ({})",
            r.outcome
        ));
    };
    Ok((p / slab.load - 1.0, e, r.outcome, secs))
}

fn main() -> ExitCode {
    let mut failures = Vec::new();
    let mut rows = Vec::new();
    let cs = cases();
    // Two workers (the machine's cores), rows printed in order.
    // A worker that panicked leaves its cases without a result (reported as failures).
    let results: Vec<Option<Outcome>> = std::thread::scope(|sc| {
        let chunks: Vec<Vec<(usize, &Case)>> = (0..2)
            .map(|w| cs.iter().enumerate().filter(|(i, _)| i % 2 == w).collect())
            .collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                sc.spawn(move || {
                    chunk
                        .into_iter()
                        .map(|(i, c)| {
                            let (k, nx, ny) = c.mesh;
                            (i, run(c.s, c.mode, k, nx, ny))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<Option<Outcome>> = cs.iter().map(|_| None).collect();
        for (i, r) in handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
        {
            all[i] = Some(r);
        }
        all
    });
    println!("| L/H | mode | slab strain | element | mesh (nx x ny) | aspect hx/hy | spurious onset (strain) | rel. error vs slab | within 1e-7 | s |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (c, r) in cs.iter().zip(results) {
        let slab = slab_critical(Support::Pinned, c.s, c.mode)
            .map(|x| x.strain)
            .unwrap_or(f64::NAN);
        let (k, nx, ny) = c.mesh;
        match r {
            Some(Ok((err, e, outcome, secs))) => {
                let aspect = c.s * ny as f64 / nx as f64;
                let onset = spurious_onset_strain(k, aspect);
                let met = err.abs() <= TARGET;
                if !met {
                    failures.push(format!(
                        "L/H {} mode {}: error {err:e} > {TARGET:e}",
                        c.s, c.mode
                    ));
                }
                // The label must follow the tabulated onset.
                if (outcome == "ok") != (e <= onset) {
                    failures.push(format!(
                        "L/H {} mode {}: outcome {outcome:?} at strain {e} with onset {onset}",
                        c.s, c.mode
                    ));
                }
                rows.push(format!(
                    "| {} | {} | {slab:.4} | Q{k} / P{} | {nx} x {ny} | {aspect:.2} | {onset:.4} | {err:+.2e} | {} | {secs:.1} |",
                    c.s,
                    c.mode,
                    k - 1,
                    if met { "yes" } else { "NO" }
                ));
            }
            Some(Err(e)) => {
                failures.push(e.clone());
                rows.push(format!(
                    "| {} | {} | {slab:.4} | | | | | failed: {e} | NO | |",
                    c.s, c.mode
                ));
            }
            None => {
                let e = format!(
                    "L/H {} mode {}: no result (its worker panicked)",
                    c.s, c.mode
                );
                failures.push(e.clone());
                rows.push(format!(
                    "| {} | {} | {slab:.4} | | | | | failed: {e} | NO | |",
                    c.s, c.mode
                ));
            }
        }
    }
    for r in &rows {
        println!("{r}");
    }
    // Convergence: L/H = 5, mode 1, meshes 4 x 2, 8 x 4, 16 x 8 (aspect 2.5), each degree.
    println!();
    println!("| element | error 4 x 2 | error 8 x 4 | error 16 x 8 | observed order (last pair above 1e-10) | expected 2k |");
    println!("|---|---|---|---|---|---|");
    for k in 2..=4usize {
        let mut errs = Vec::new();
        for m in [1usize, 2, 4] {
            match run(5.0, 1, k, 4 * m, 2 * m) {
                Ok((e, ..)) => errs.push(e),
                Err(e) => {
                    failures.push(e);
                    errs.push(f64::NAN);
                }
            }
        }
        // Orders of consecutive pairs whose finer error is above the Newton floor (1e-10).
        let order = (0..2)
            .rev()
            .find(|&i| errs[i + 1].abs() > 1e-10)
            .map(|i| (errs[i] / errs[i + 1]).abs().log2());
        let shown = order.map_or("-".to_string(), |o| format!("{o:.2}"));
        if !order.is_some_and(|o| o >= 2.0 * k as f64 - 0.5) {
            failures.push(format!(
                "Q{k}: observed order {shown} below {}",
                2.0 * k as f64 - 0.5
            ));
        }
        println!(
            "| Q{k} / P{} | {:+.2e} | {:+.2e} | {:+.2e} | {shown} | {} |",
            k - 1,
            errs[0],
            errs[1],
            errs[2],
            2 * k
        );
    }
    if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        for f in failures {
            eprintln!("slab_table: {f}");
        }
        ExitCode::FAILURE
    }
}
