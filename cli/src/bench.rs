//! `softbeam bench`: the speed-accuracy trade on the representative scenes of issue 6, as a
//! table with the Pareto front marked, an optional SVG of error against time, and the law and
//! resolution that the `--tolerance` rule picks (`softbeam_bifurcation::tradeoff`). Every case
//! prints its reference (the exact slab for critical loads, the converged plane-strain strip of
//! the same scene for paths) with the reference's own error estimate.

use crate::plot::colour;
use plotters::prelude::*;
use softbeam_bifurcation::tradeoff::{
    choose, reference, strip_levels, study, Case, Choice, Reference, ReferenceError, Row,
    LAW_COST_ORDER,
};
use softbeam_incremental::Resolution;
use std::fmt::Write as _;
use std::path::Path;

/// The representative cases: critical load pinned at L/H = 5 and 20, cantilever tip load
/// F L^2/EI = 5 at L/H = 20, post-buckling of the column between platens to a mid-span
/// rotation of 90 degrees at L/H = 20.
///
/// The post-buckling case was the pinned column to an end rotation of 90 degrees. For every
/// beam law the platen column is the same problem (the pinned column shifted by half a wave:
/// converged values equal to 1e-10, measured for `timoshenko-exact`), but only the platen has
/// an exact plane-strain counterpart (the slab's own boundary condition). The strip's pinned
/// face holds one point of the face (`MidpointPinned`, a singular point force); measured on the
/// exact half of the pinned column (pinned face + platen at the mid-span symmetry plane,
/// L/H = 10), its `P / P_cr` at 90 degrees converges (order 2, 4 levels to 40 x 16 elements) to
/// 1.37413, 5.5e-5 below the platen strip's 1.374208: the idealised pin moves the answer by
/// about its own size, which the platen column does not need (README, `softbeam bench`).
pub fn cases() -> Vec<Case> {
    vec![
        Case::CriticalPinned { slenderness: 5.0 },
        Case::CriticalPinned { slenderness: 20.0 },
        Case::CantileverTip {
            slenderness: 20.0,
            load_ei: 5.0,
        },
        Case::PlatenPostBuckling {
            slenderness: 20.0,
            theta0_deg: 90.0,
        },
    ]
}

/// Resolutions of the study: elements x Lagrange degree (Hermite elements ignore the degree,
/// so unshearable laws are run once per element count).
pub fn resolutions(quick: bool) -> Vec<Resolution> {
    let (elements, orders): (&[usize], &[usize]) = if quick {
        (&[4, 8, 16], &[2])
    } else {
        (&[4, 8, 16, 32, 64], &[1, 2, 3])
    };
    elements
        .iter()
        .flat_map(|&e| {
            orders.iter().map(move |&o| Resolution {
                elements: e,
                order: o,
            })
        })
        .collect()
}

/// One case's study and choice.
pub struct CaseReport {
    /// The case.
    pub case: Case,
    /// Its reference (no rows when it failed).
    pub reference: Result<Reference, ReferenceError>,
    /// Its rows.
    pub rows: Vec<Row>,
    /// Failed runs, as messages.
    pub failures: Vec<String>,
    /// The `--tolerance` choice, if asked: `Ok(None)` when no candidate meets the tolerance,
    /// `Err` when the choice could not be made (its reference failed).
    pub choice: Option<Result<Option<Choice>, ReferenceError>>,
}

/// Runs the study of [`cases`] (each run timed as the best of `repeats`).
pub fn run(quick: bool, tolerance: Option<f64>, repeats: usize) -> Vec<CaseReport> {
    run_cases(cases(), quick, tolerance, repeats)
}

/// Runs the study of the given cases (each run timed as the best of `repeats`). The reference
/// of a path case is the plane-strain strip on `tradeoff::strip_levels(case, quick)`.
pub fn run_cases(
    cases: Vec<Case>,
    quick: bool,
    tolerance: Option<f64>,
    repeats: usize,
) -> Vec<CaseReport> {
    let rs = resolutions(quick);
    cases
        .into_iter()
        .map(|case| {
            let mut rows = Vec::new();
            let mut failures = Vec::new();
            let refc = reference(&case, &strip_levels(&case, quick));
            if let Ok(refc) = &refc {
                for law in LAW_COST_ORDER {
                    // Hermite elements ignore the degree: one run per element count.
                    let law_rs: Vec<Resolution> =
                        if law.law().shear() == softbeam_model::Constraint::Fixed {
                            let mut v: Vec<Resolution> = rs
                                .iter()
                                .map(|r| Resolution {
                                    elements: r.elements,
                                    order: 2,
                                })
                                .collect();
                            v.dedup();
                            v
                        } else {
                            rs.clone()
                        };
                    let (r, f) = study(&case, &[law], &law_rs, repeats, refc);
                    rows.extend(r);
                    failures.extend(f.into_iter().map(|e| e.to_string()));
                }
                softbeam_bifurcation::tradeoff::mark_pareto(&mut rows);
            }
            let choice = tolerance.map(|t| {
                refc.as_ref()
                    .map(|r| choose(&case, t, &LAW_COST_ORDER, &rs, r))
                    .map_err(Clone::clone)
            });
            CaseReport {
                case,
                reference: refc,
                rows,
                failures,
                choice,
            }
        })
        .collect()
}

/// The CSV table (one row per run; every row carries its case's reference and the
/// reference's own relative error estimate).
pub fn csv(reports: &[CaseReport]) -> String {
    let mut s = String::from(
        "case,law,elements,order,unknowns,time_ms,value,error_converged,error_reference,pareto,reference,reference_value,reference_error\n",
    );
    for r in reports {
        let Ok(refc) = &r.reference else {
            continue;
        };
        for row in &r.rows {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{:.4},{:.12e},{:.3e},{:.3e},{},{},{:.12e},{:.3e}",
                r.case.label(),
                row.run.law,
                row.run.resolution.elements,
                row.run.resolution.order,
                row.run.unknowns,
                1e3 * row.run.seconds,
                row.run.value,
                row.error_converged,
                row.error_reference,
                row.pareto,
                refc.source_name(),
                refc.value,
                refc.error_estimate
            );
        }
    }
    s
}

/// A readable table: the Pareto front of every case, then the `--tolerance` choices.
pub fn table(reports: &[CaseReport]) -> String {
    let mut s = String::new();
    for r in reports {
        let _ = writeln!(
            s,
            "{} — Pareto front (time vs error against the reference)",
            r.case.label()
        );
        match &r.reference {
            Ok(refc) => {
                let _ = writeln!(
                    s,
                    "  reference: {} (value {:.9e})",
                    refc.label(),
                    refc.value
                );
            }
            Err(e) => {
                let _ = writeln!(s, "  failed: {e}");
            }
        }
        let _ = writeln!(
            s,
            "  {:<20} {:>8} {:>5} {:>8} {:>10} {:>12} {:>12}",
            "law", "elements", "order", "unknowns", "time (ms)", "err (conv.)", "err (ref.)"
        );
        let mut front: Vec<&Row> = r.rows.iter().filter(|x| x.pareto).collect();
        front.sort_by(|a, b| a.run.seconds.total_cmp(&b.run.seconds));
        for row in front {
            let _ = writeln!(
                s,
                "  {:<20} {:>8} {:>5} {:>8} {:>10.3} {:>12.2e} {:>12.2e}",
                row.run.law.name(),
                row.run.resolution.elements,
                row.run.resolution.order,
                row.run.unknowns,
                1e3 * row.run.seconds,
                row.error_converged,
                row.error_reference
            );
        }
        if let Some(choice) = &r.choice {
            match choice {
                Err(e) => {
                    let _ = writeln!(s, "  --tolerance choice failed: {e}");
                }
                Ok(Some(c)) => {
                    let _ = writeln!(
                        s,
                        "  --tolerance choice: {} with {} elements of order {} ({} unknowns, error {:.2e})",
                        c.law, c.resolution.elements, c.resolution.order, c.unknowns, c.error_reference
                    );
                }
                Ok(None) => {
                    let _ = writeln!(s, "  --tolerance choice: none of the candidates meets it");
                }
            }
        }
        for f in &r.failures {
            let _ = writeln!(s, "  failed: {f}");
        }
        s.push('\n');
    }
    s
}

/// Error against the reference vs wall time, log-log, one panel per case, one colour per law,
/// the Pareto front joined.
pub fn plot(file: &Path, reports: &[CaseReport]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("plot: {e}");
    let root = SVGBackend::new(file, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let panels = root.split_evenly((2, 2));
    for (area, r) in panels.iter().zip(reports) {
        // The reference run itself (error 0) has no place on a log axis.
        let pts: Vec<(f64, f64)> = r
            .rows
            .iter()
            .filter(|x| x.error_reference > 0.0)
            .map(|x| (1e3 * x.run.seconds, x.error_reference))
            .collect();
        if pts.is_empty() {
            continue;
        }
        let (tmin, tmax) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        let (emin, emax) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
        let mut chart = ChartBuilder::on(area)
            .caption(r.case.label(), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                ((tmin * 0.7)..(tmax * 1.4)).log_scale(),
                ((emin * 0.5)..(emax * 2.0)).log_scale(),
            )
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(240, 240, 240))
            .x_desc("wall time (ms)")
            .y_desc("relative error vs reference")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(|e| err(&e))?;
        for (i, law) in LAW_COST_ORDER.iter().enumerate() {
            let c = colour(i);
            let series: Vec<(f64, f64)> = r
                .rows
                .iter()
                .filter(|x| x.run.law == *law && x.error_reference > 0.0)
                .map(|x| (1e3 * x.run.seconds, x.error_reference))
                .collect();
            chart
                .draw_series(series.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(|e| err(&e))?
                .label(law.name())
                .legend(move |(x, y)| Circle::new((x + 6, y), 3, c.filled()));
        }
        let mut front: Vec<(f64, f64)> = r
            .rows
            .iter()
            .filter(|x| x.pareto && x.error_reference > 0.0)
            .map(|x| (1e3 * x.run.seconds, x.error_reference))
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(front, BLACK.stroke_width(1)))
            .map_err(|e| err(&e))?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 12, y)], BLACK));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}
