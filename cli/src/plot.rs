//! SVG plots (plotters, SVG backend, no system libraries): load against displacement with
//! stable parts solid and unstable parts dashed and special points marked, deformed shapes to
//! scale, mode shapes, and sweep curves (one per series, e.g. per law).

use crate::run::{CriticalResult, PathResult};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

type DrawResult<T> = Result<T, String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("plot: {e}")
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];

/// The colour of series `i`.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// Load (`F L^2/EI`) against the displacements of a path, and its deformed shapes to scale.
pub fn path_plot(file: &Path, r: &PathResult) -> DrawResult<()> {
    let root = SVGBackend::new(file, (1200, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (a, b) = root.split_horizontally(640);
    load_displacement(&a, r)?;
    shapes(&b, r)?;
    root.present().map_err(err)
}

fn load_displacement(area: &DrawingArea<SVGBackend, Shift>, r: &PathResult) -> DrawResult<()> {
    type Get = fn(&crate::run::TraceRecord) -> f64;
    let all: [(&str, Get); 4] = [
        ("midspan deflection v(L/2)/L", |x| x.mid_deflection),
        ("tip deflection v(L)/L", |x| x.tip_y),
        ("tip axial displacement u(L)/L", |x| x.tip_x),
        ("end shortening (u(0) - u(L))/L", |x| x.end_shortening),
    ];
    // The measures that tell the story: the tip if it moves sideways (cantilever), else the
    // midspan deflection and the end shortening (columns, beams).
    let moving = |g: Get| r.records.iter().map(|x| g(x).abs()).fold(0.0, f64::max) > 1e-9;
    let curves: Vec<(&str, Get)> = if moving(all[1].1) {
        vec![all[1], all[2]]
    } else {
        vec![all[0], all[3]]
    };
    let (x0, x1) = bounds(
        curves
            .iter()
            .flat_map(|(_, g)| r.records.iter().map(*g))
            .chain([0.0]),
    );
    let from_zero = r.kind == "path";
    let (y0, y1) = bounds(
        r.records
            .iter()
            .map(|x| x.load_ei)
            .chain(from_zero.then_some(0.0)),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{} {}, L/H = {}", r.law, r.kind, r.slenderness),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("displacement / L (-)")
        .y_desc(format!("load {} (-)", r.load_ei_name))
        .draw()
        .map_err(err)?;
    for (i, (name, g)) in curves.iter().enumerate() {
        let c = colour(i);
        // Runs of equal stability: solid where stable, dashed where not (or unknown).
        let mut start = 0;
        let n = r.records.len();
        while start + 1 < n {
            let st = r.records[start + 1].stable;
            let mut end = start + 1;
            while end + 1 < n && r.records[end + 1].stable == st {
                end += 1;
            }
            let pts: Vec<(f64, f64)> = r.records[start..=end]
                .iter()
                .map(|x| (g(x), x.load_ei))
                .collect();
            if st == Some(true) {
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2)))
                    .map_err(err)?;
            }
            start = end;
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(g(&r.records[0]), r.records[0].load_ei)],
                c,
            )))
            .map_err(err)?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2)));
        let specials: Vec<(f64, f64, &str)> = r
            .records
            .iter()
            .filter_map(|x| x.special.map(|s| (g(x), x.load_ei, s)))
            .collect();
        chart
            .draw_series(specials.iter().map(|&(x, y, s)| {
                EmptyElement::at((x, y))
                    + Circle::new((0, 0), 6, BLACK.stroke_width(2))
                    + Text::new(
                        if i == 0 {
                            s.replace('_', " ")
                        } else {
                            String::new()
                        },
                        (8, -14),
                        ("sans-serif", 13),
                    )
            }))
            .map_err(err)?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(vec![(x0, y0)], BLACK)))
        .map_err(err)?
        .label("solid: stable, dashed: unstable, o: special point")
        .legend(|(x, y)| EmptyElement::at((x, y)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(err)
}

fn shapes(area: &DrawingArea<SVGBackend, Shift>, r: &PathResult) -> DrawResult<()> {
    let xs = r
        .shapes
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[0]))
        .chain([0.0, 1.0]);
    let ys = r
        .shapes
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[1]))
        .chain([0.0]);
    let (mut x0, mut x1) = bounds(xs);
    let (mut y0, mut y1) = bounds(ys);
    // Equal scales: the plot area is about 470 x 420 pixels.
    let (w, h) = (470.0, 420.0);
    let sx = (x1 - x0) / w;
    let sy = (y1 - y0) / h;
    let s = sx.max(sy);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    (x0, x1) = (cx - 0.5 * s * w, cx + 0.5 * s * w);
    (y0, y1) = (cy - 0.5 * s * h, cy + 0.5 * s * h);
    let mut chart = ChartBuilder::on(area)
        .caption("deformed shapes (to scale)", ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x / L (-)")
        .y_desc("y / L (-)")
        .draw()
        .map_err(err)?;
    for (i, sh) in r.shapes.iter().enumerate() {
        let c = colour(i);
        chart
            .draw_series(LineSeries::new(
                sh.points.iter().map(|p| (p[0], p[1])),
                c.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!(
                "step {}: load {} = {:.3}",
                sh.step, r.load_ei_name, sh.load_ei
            ))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(err)
}

/// The (normalised) mode shapes of a discrete critical analysis.
pub fn critical_plot(file: &Path, r: &CriticalResult) -> DrawResult<()> {
    if r.points.iter().all(|p| p.shape.is_none()) {
        return Err(format!(
            "--plot: an {} critical load has no mode shape to draw; set analysis.method = \"discrete\" (or critical --method discrete)",
            r.method
        ));
    }
    let root = SVGBackend::new(file, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{} buckling modes, L/H = {} ({} elements)",
                r.law,
                r.slenderness,
                r.elements.unwrap_or(0)
            ),
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..1.0, -1.15..1.15)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("X / L (-)")
        .y_desc("transverse mode v / max|v| (-)")
        .draw()
        .map_err(err)?;
    for (i, p) in r.points.iter().enumerate() {
        let c = colour(i);
        if let Some(sh) = &p.shape {
            chart
                .draw_series(LineSeries::new(
                    sh.iter().map(|q| (q[0], q[1])),
                    c.stroke_width(2),
                ))
                .map_err(err)?
                .label(format!(
                    "mode {}: p = {:.6e}, {} = {:.5}",
                    p.mode, p.load, r.load_ei_name, p.load_ei
                ))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(2))
                });
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

/// One curve of a sweep plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points `(x, y)` (non-finite ones are skipped).
    pub points: Vec<(f64, f64)>,
    /// Draw dashed (e.g. the exact reference).
    pub dashed: bool,
}

/// Curves of a sweep: `y` against `x`, log axes where asked for (and possible).
pub fn sweep_plot(
    file: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    log_x: bool,
    log_y: bool,
) -> DrawResult<()> {
    let pts = || {
        series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    if pts().next().is_none() {
        return Err("--plot: no finite results to plot".into());
    }
    let log_x = log_x && pts().all(|(x, _)| x > 0.0);
    let log_y = log_y && pts().all(|(_, y)| y > 0.0);
    let root = SVGBackend::new(file, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    // Log axes are drawn as linear axes of log10 with labels 10^v (readable ticks on any
    // range, also within one decade).
    let tx = |x: f64| if log_x { x.log10() } else { x };
    let ty = |y: f64| if log_y { y.log10() } else { y };
    let (x0, x1) = bounds(pts().map(|p| tx(p.0)));
    let (y0, y1) = bounds(pts().map(|p| ty(p.1)));
    let label = |log: bool| {
        move |v: &f64| {
            let x = if log { 10f64.powf(*v) } else { *v };
            let digits = if x.abs() >= 1.0 { 3 } else { 2 };
            let e = x.abs().log10().floor() as i32;
            let r = 10f64.powi(e - digits + 1);
            let y = (x / r).round() * r;
            if y != 0.0 && (y.abs() < 1e-3 || y.abs() >= 1e5) {
                format!("{y:.1e}")
            } else {
                format!("{}", (y * 1e9).round() / 1e9)
            }
        }
    };
    let (fx, fy) = (label(log_x), label(log_y));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(76)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(12)
        .y_labels(10)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(if log_x {
            format!("{x_desc}, log scale")
        } else {
            x_desc.to_string()
        })
        .y_desc(if log_y {
            format!("{y_desc}, log scale")
        } else {
            y_desc.to_string()
        })
        .draw()
        .map_err(err)?;
    for (i, s) in series.iter().enumerate() {
        let c = colour(i);
        let p: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (tx(x), ty(y)))
            .collect();
        let anno = if s.dashed {
            chart.draw_series(DashedLineSeries::new(p.clone(), 7, 4, c.stroke_width(2)))
        } else {
            chart.draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
        }
        .map_err(err)?;
        // The legend sample is dashed like the curve (dash 7, gap 4; gap 0 draws it solid).
        let gap = if s.dashed { 4 } else { 0 };
        anno.label(s.name.clone()).legend(move |(x, y)| {
            plotters::element::DashedPathElement::new(
                vec![(x, y), (x + 24, y)],
                7,
                gap,
                c.stroke_width(2),
            )
        });
        if p.len() <= 40 {
            chart
                .draw_series(p.iter().map(|&q| Circle::new(q, 3, c.filled())))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
