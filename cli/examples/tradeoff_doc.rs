//! The tables of `docs/tradeoff.md` (and, unless `SOFTBEAM_GENDOCS=check`, the figure
//! `docs/tradeoff.svg` when `--svg FILE` is given):
//!
//! ```text
//! cargo run --release -p softbeam-cli --example tradeoff_doc -- --svg docs/tradeoff.svg
//! ```
//!
//! Runs the study of `softbeam bench --tolerance 1e-3` (`softbeam_cli::bench::run`: every
//! discretisable law at 4-64 elements of degree 1-3, each run timed as the best of 3) and
//! writes, per case, (1) the reference (the exact slab, or the plane-strain strip's finest
//! level with its error estimate, every level's value and the observed order), the converged
//! result of every law (its finest run), its model error against the reference and the
//! cheapest resolution within `1e-4` of it, and the `--tolerance 1e-3` choice: deterministic,
//! compared by `.ci/check-docs`; (2) inside a `<!-- timing -->` section, the strip levels'
//! wall times and the Pareto front of wall time against error, which depend on the machine's
//! timings and are not compared.

use softbeam_bifurcation::tradeoff::{ReferenceSource, Row, LAW_COST_ORDER};
use softbeam_cli::bench::{plot, run, CaseReport};
use softbeam_model::{Constraint, LawKind};
use std::path::PathBuf;
use std::process::ExitCode;

const TOLERANCE: f64 = 1e-3;
const DISCRETISATION: f64 = 1e-4;

/// "order P" (Lagrange), or "Hermite" for unshearable laws, whose cubic Hermite elements
/// ignore the degree.
fn element(law: LawKind, order: usize) -> String {
    if law.law().shear() == Constraint::Fixed {
        "Hermite".to_string()
    } else {
        format!("order {order}")
    }
}

fn deterministic(r: &CaseReport) {
    println!("### {}\n", r.case.label());
    match &r.reference {
        Ok(refc) => {
            println!("Reference: {}, value {:.9e}.", refc.label(), refc.value);
            if let ReferenceSource::Strip {
                levels,
                observed_order,
            } = &refc.source
            {
                let ls: Vec<String> = levels
                    .iter()
                    .map(|l| {
                        format!(
                            "{}x{} ({} unknowns) {:.9e}",
                            l.elements, l.thickness_elements, l.unknowns, l.value
                        )
                    })
                    .collect();
                println!(
                    "Strip levels: {}; observed order {observed_order:.2}.",
                    ls.join(", ")
                );
            }
            println!();
        }
        Err(e) => println!("failed: {e}\n"),
    }
    println!("| law | converged value (finest run) | model error vs reference | cheapest run within 1e-4 of converged |");
    println!("|---|---|---|---|");
    for law in LAW_COST_ORDER {
        let rows: Vec<&Row> = r.rows.iter().filter(|x| x.run.law == law).collect();
        let Some(conv) = rows.iter().max_by_key(|x| x.run.unknowns) else {
            continue;
        };
        let cheapest = rows
            .iter()
            .filter(|x| x.error_converged <= DISCRETISATION)
            .min_by_key(|x| (x.run.unknowns, x.run.resolution.order))
            .map_or("none".to_string(), |x| {
                format!(
                    "{} x {} ({} unknowns, {:.2e})",
                    x.run.resolution.elements,
                    element(law, x.run.resolution.order),
                    x.run.unknowns,
                    x.error_converged
                )
            });
        println!(
            "| {} | {:.9e} | {:.3e} | {cheapest} |",
            law.name(),
            conv.run.value,
            conv.error_reference
        );
    }
    match &r.choice {
        Some(Ok(Some(c))) => println!(
            "\n`--tolerance {TOLERANCE:e}` choice: {} with {} elements of order {} ({} unknowns, error {:.2e} against the reference).",
            c.law, c.resolution.elements, c.resolution.order, c.unknowns, c.error_reference
        ),
        Some(Ok(None)) => println!("\n`--tolerance {TOLERANCE:e}` choice: none of the candidates meets it."),
        Some(Err(e)) => println!("\n`--tolerance {TOLERANCE:e}` choice failed: {e}"),
        None => {}
    }
    for f in &r.failures {
        println!("\nfailed: {f}");
    }
    println!();
}

fn pareto(r: &CaseReport) {
    println!(
        "{} — Pareto front (time vs error against the reference):\n",
        r.case.label()
    );
    if let Ok(refc) = &r.reference {
        if let ReferenceSource::Strip { levels, .. } = &refc.source {
            let t: Vec<String> = levels
                .iter()
                .map(|l| format!("{}x{} {:.2} s", l.elements, l.thickness_elements, l.seconds))
                .collect();
            println!("Reference runs: {}.\n", t.join(", "));
        }
    }
    println!("| law | elements | element | unknowns | time (ms) | err (conv.) | err (ref.) |");
    println!("|---|---:|---|---:|---:|---:|---:|");
    let mut front: Vec<&Row> = r.rows.iter().filter(|x| x.pareto).collect();
    front.sort_by(|a, b| a.run.seconds.total_cmp(&b.run.seconds));
    for x in front {
        println!(
            "| {} | {} | {} | {} | {:.3} | {:.2e} | {:.2e} |",
            x.run.law.name(),
            x.run.resolution.elements,
            element(x.run.law, x.run.resolution.order),
            x.run.unknowns,
            1e3 * x.run.seconds,
            x.error_converged,
            x.error_reference
        );
    }
    println!();
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let svg = match args.as_slice() {
        [] => None,
        [flag, file] if flag == "--svg" => Some(PathBuf::from(file)),
        _ => {
            eprintln!("usage: tradeoff_doc [--svg FILE]");
            return ExitCode::from(2);
        }
    };
    let reports = run(false, Some(TOLERANCE), 3);
    println!("## Converged results and the `--tolerance` choice\n");
    for r in &reports {
        deterministic(r);
    }
    println!("## Pareto fronts\n");
    println!("<!-- timing -->");
    for r in &reports {
        pareto(r);
    }
    println!("<!-- end timing -->");
    let checking = std::env::var("SOFTBEAM_GENDOCS").is_ok_and(|m| m == "check");
    if let (Some(file), false) = (svg, checking) {
        if let Err(e) = plot(&file, &reports) {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
        eprintln!("wrote {}", file.display());
    }
    ExitCode::SUCCESS
}
