//! The subcommands: argument handling, output and exit codes around the library.

use crate::{CriticalMethod, Format, RowFormat};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde_json::Value;
use softbeam_cli::args::{Model, ModelList};
use softbeam_cli::output;
use softbeam_cli::plot::{self, Series};
use softbeam_cli::range::{Slenderness, Vary};
use softbeam_cli::run::{CriticalResult, PathResult, RunResult, TraceRecord};
use softbeam_cli::scene_file::SceneFile;
use softbeam_incremental::strip::StripElement;
use softbeam_incremental::Resolution;
use softbeam_model::Support;
use softbeam_scene::{critical, sweep};
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

type CmdResult = Result<(), (u8, String)>;

/// The built-in default scene (`sweep --default`): the pinned-pinned column's critical load.
use softbeam_scene::DEFAULT_SCENE;

fn io_err(e: impl std::fmt::Display) -> (u8, String) {
    (1, format!("error: writing output: {e}"))
}

fn create(path: &Path, option: &str) -> Result<std::fs::File, (u8, String)> {
    std::fs::File::create(path).map_err(|e| {
        (
            2,
            format!("error: {option}: cannot create `{}`: {e}", path.display()),
        )
    })
}

fn read_scene(path: &Path) -> Result<(String, SceneFile), (u8, String)> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        (
            2,
            format!("error: SCENE: cannot read `{}`: {e}", path.display()),
        )
    })?;
    let scene =
        SceneFile::from_toml(&text).map_err(|e| (2, format!("error: {}: {e}", path.display())))?;
    Ok((text, scene))
}

fn run_scene(path: &Path) -> Result<RunResult, (u8, String)> {
    let (_, scene) = read_scene(path)?;
    crate::progress::with_spinner(&format!("running {}", path.display()), || scene.run())
        .map_err(|e| (e.exit_code(), format!("error: {}: {e}", path.display())))
}

fn plot_result(file: &Path, r: &RunResult) -> CmdResult {
    let res = match r {
        RunResult::Critical(c) => plot::critical_plot(file, c),
        RunResult::Path(p) => plot::path_plot(file, p),
    };
    res.map_err(|e| {
        let code = if e.starts_with("--plot") { 2 } else { 1 };
        (code, format!("error: {e}"))
    })?;
    eprintln!("wrote {}", file.display());
    Ok(())
}

#[allow(clippy::too_many_arguments)]
pub fn critical(
    model: Model,
    bc: Support,
    slenderness: f64,
    mode: u32,
    method: CriticalMethod,
    elements: Option<usize>,
    order: Option<usize>,
    thickness_elements: Option<usize>,
    strip_element: Option<StripElement>,
    format: Format,
) -> CmdResult {
    if thickness_elements.is_some() && model != Model::PlaneStrain {
        return Err((
            2,
            "error: --thickness-elements applies only to --model plane-strain".into(),
        ));
    }
    if strip_element.is_some() && model != Model::PlaneStrain {
        return Err((
            2,
            "error: --strip-element applies only to --model plane-strain".into(),
        ));
    }
    if strip_element == Some(StripElement::ScottVogelius) && order.is_some_and(|k| k != 2) {
        return Err((
            2,
            "error: --order: the Scott-Vogelius element is of order 2 only (P2 / P1-disc)".into(),
        ));
    }
    let method = if model == Model::PlaneStrain {
        // The strip has no closed form: always the discretised column.
        CriticalMethod::Discrete
    } else {
        method
    };
    let r = match method {
        CriticalMethod::Analytic => {
            if elements.is_some() || order.is_some() {
                return Err((
                    2,
                    "error: --elements and --order apply only to --method discrete".into(),
                ));
            }
            critical::evaluate(model, bc, slenderness, mode)
        }
        CriticalMethod::Discrete => {
            let d = Resolution::default();
            let along = if model == Model::PlaneStrain {
                softbeam_cli::scene_file::plane_strain_elements(slenderness)
            } else {
                d.elements
            };
            let res = Resolution {
                elements: elements.unwrap_or(along),
                order: order.unwrap_or(d.order),
            };
            let what = format!(
                "critical load, {} elements of order {}",
                res.elements, res.order
            );
            crate::progress::with_spinner(&what, || match model {
                Model::PlaneStrain => critical::evaluate_plane_strain_as_asked(
                    bc,
                    slenderness,
                    mode,
                    res,
                    thickness_elements,
                    strip_element,
                ),
                _ => critical::evaluate_discrete(model, bc, slenderness, mode, res),
            })
            .map_err(|e| (e.exit_code(), format!("error: {e}")))?
        }
    };
    let stdout = std::io::stdout();
    match format {
        Format::Table => write!(stdout.lock(), "{}", output::table(&r)).map_err(io_err),
        Format::Json => {
            let s = serde_json::to_string_pretty(&r).map_err(io_err)?;
            writeln!(stdout.lock(), "{s}").map_err(io_err)
        }
        Format::Csv => output::write_csv(stdout.lock(), &[r]).map_err(io_err),
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.10}"))
}

fn critical_table(c: &CriticalResult) -> String {
    let mut s = format!(
        "law              {}\nslenderness L/H  {}\nmethod           {}{}\n",
        c.law,
        c.slenderness,
        c.method,
        match (c.elements, c.thickness_elements) {
            (Some(n), Some(ny)) => format!(
                " ({n} x {ny} {}elements of order {}, along x across)",
                output::family_words(c.strip_element),
                c.order.unwrap_or(0)
            ),
            (Some(n), None) => format!(" ({n} elements of order {})", c.order.unwrap_or(0)),
            _ => String::new(),
        }
    );
    for p in &c.points {
        s += &format!(
            "mode {}           load p = {:.10e}  ({} = {:.10})  stretch {}  {}{}{}\n",
            p.mode,
            p.load,
            c.load_ei_name,
            p.load_ei,
            opt(p.stretch),
            p.kind,
            p.force_si
                .map_or_else(String::new, |f| format!("  ({f:.6e} N)")),
            p.model_error.map_or_else(String::new, |e| format!(
                "  model error vs exact slab {:+.3}%",
                100.0 * e
            ))
        );
    }
    s + &format!("outcome          {}\n", c.outcome)
}

fn path_table(p: &PathResult) -> String {
    let mut s = format!(
        "{} of {} at L/H = {} ({}){}\n{:>5} {:>14} {:>13} {:>13} {:>13} {:>13} {:>13} {:>6} special\n",
        p.kind,
        p.law,
        p.slenderness,
        match p.thickness_elements {
            Some(ny) => format!(
                "{} x {ny} {}elements of order {}, along x across",
                p.elements,
                output::family_words(p.strip_element),
                p.order
            ),
            None => format!("{} elements of order {}", p.elements, p.order),
        },
        p.critical_load
            .map_or_else(String::new, |c| format!(", from the critical load p = {c:.10e}")),
        "step", "load_ei", "tip_x", "tip_y", "tip_rot", "mid_defl", "shortening", "stable"
    );
    for r in &p.records {
        s += &format!(
            "{:>5} {:>14.8} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>6} {}\n",
            r.step,
            r.load_ei,
            r.tip_x,
            r.tip_y,
            r.tip_rotation,
            r.mid_deflection,
            r.end_shortening,
            r.stable.map_or("?", |b| if b { "yes" } else { "no" }),
            r.special.unwrap_or("")
        );
    }
    s + &format!("stop: {}\n", p.stop)
        + &p.note
            .as_ref()
            .map_or_else(String::new, |n| format!("note: {n}\n"))
}

fn write_records<W: Write>(w: W, format: RowFormat, recs: &[TraceRecord]) -> Result<(), String> {
    match format {
        RowFormat::Csv => {
            let mut wr = csv::Writer::from_writer(w);
            for r in recs {
                wr.serialize(r).map_err(|e| e.to_string())?;
            }
            wr.flush().map_err(|e| e.to_string())
        }
        RowFormat::Jsonl => {
            let mut w = std::io::BufWriter::new(w);
            for r in recs {
                let s = serde_json::to_string(r).map_err(|e| e.to_string())?;
                writeln!(w, "{s}").map_err(|e| e.to_string())?;
            }
            w.flush().map_err(|e| e.to_string())
        }
    }
}

pub fn run(
    scene: &Path,
    format: Format,
    plot_file: Option<&Path>,
    tolerance: Option<f64>,
) -> CmdResult {
    let (text, sf) = read_scene(scene)?;
    if let Some(t) = tolerance_of(tolerance, &sf) {
        return run_tolerance(scene, &text, t, format, plot_file);
    }
    let r = run_scene(scene)?;
    let stdout = std::io::stdout();
    match (&r, format) {
        (_, Format::Json) => {
            let s = serde_json::to_string_pretty(&r).map_err(io_err)?;
            writeln!(stdout.lock(), "{s}").map_err(io_err)?;
        }
        (RunResult::Critical(c), Format::Table) => {
            write!(stdout.lock(), "{}", critical_table(c)).map_err(io_err)?
        }
        (RunResult::Path(p), Format::Table) => {
            write!(stdout.lock(), "{}", path_table(p)).map_err(io_err)?
        }
        (RunResult::Critical(c), Format::Csv) => {
            let mut w = csv::Writer::from_writer(stdout.lock());
            w.write_record([
                "method",
                "elements",
                "law",
                "slenderness",
                "mode",
                "load",
                "load_ei",
                "stretch",
                "strain",
                "kind",
                "outcome",
            ])
            .map_err(io_err)?;
            let o = |x: Option<f64>| x.map_or_else(String::new, |v| v.to_string());
            for p in &c.points {
                w.write_record([
                    c.method.to_string(),
                    c.elements.map_or_else(String::new, |n| n.to_string()),
                    c.law.to_string(),
                    c.slenderness.to_string(),
                    p.mode.to_string(),
                    p.load.to_string(),
                    p.load_ei.to_string(),
                    o(p.stretch),
                    o(p.strain),
                    p.kind.to_string(),
                    c.outcome.clone(),
                ])
                .map_err(io_err)?;
            }
            w.flush().map_err(io_err)?;
        }
        (RunResult::Path(p), Format::Csv) => {
            write_records(stdout.lock(), RowFormat::Csv, &p.records).map_err(io_err)?
        }
    }
    if let Some(f) = plot_file {
        plot_result(f, &r)?;
    }
    Ok(())
}

pub fn trace(
    scene: &Path,
    format: RowFormat,
    out: Option<&Path>,
    plot_file: Option<&Path>,
    tolerance: Option<f64>,
) -> CmdResult {
    let (text, sf) = read_scene(scene)?;
    let kind = sf.analysis.kind.trim().to_ascii_lowercase();
    if kind != "path" && kind != "post-buckling" {
        return Err((
            2,
            format!(
                "error: {}: analysis.kind = \"{}\": trace needs \"path\" or \"post-buckling\" (use `softbeam run` for a critical load)",
                scene.display(),
                sf.analysis.kind
            ),
        ));
    }
    let plan = sf
        .plan()
        .map_err(|e| (2, format!("error: {}: {e}", scene.display())))?;
    if let Some(t) = tolerance_of(tolerance, &sf) {
        return trace_tolerance(scene, &text, t, format, out, plot_file);
    }
    // Records are written (and flushed) as the continuation delivers them, so a long run can
    // be followed live and an interrupted one (Ctrl-C) keeps every point computed.
    let sink: Box<dyn Write> = match out {
        Some(f) => Box::new(create(f, "--out")?),
        None => Box::new(std::io::stdout()),
    };
    let mut writer = RecordWriter::new(sink, format);
    let stop = interrupt_flag();
    let mut write_error: Option<String> = None;
    let result = plan.path_with(|rec| {
        if let Err(e) = writer.write(rec) {
            write_error = Some(e);
            return ControlFlow::Break(());
        }
        if stop.load(Ordering::SeqCst) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    if let Some(e) = write_error {
        return Err((1, format!("error: writing records: {e}")));
    }
    let p = result.map_err(|e| (e.exit_code(), format!("error: {}: {e}", scene.display())))?;
    if stop.load(Ordering::SeqCst) {
        return Err((
            130,
            format!("interrupted: {} points written", p.records.len()),
        ));
    }
    eprintln!("{} points; stop: {}", p.records.len(), p.stop);
    if let Some(n) = &p.note {
        eprintln!("note: {n}");
    }
    if let Some(f) = plot_file {
        plot_result(f, &RunResult::Path(p))?;
    }
    Ok(())
}

/// Writes trace records one at a time (CSV with a header, or JSON lines), flushing each.
struct RecordWriter<W: Write> {
    format: RowFormat,
    csv: Option<csv::Writer<W>>,
    raw: Option<W>,
}

impl<W: Write> RecordWriter<W> {
    fn new(w: W, format: RowFormat) -> Self {
        match format {
            RowFormat::Csv => Self {
                format,
                csv: Some(csv::Writer::from_writer(w)),
                raw: None,
            },
            RowFormat::Jsonl => Self {
                format,
                csv: None,
                raw: Some(w),
            },
        }
    }

    fn write(&mut self, r: &TraceRecord) -> Result<(), String> {
        match (self.format, self.csv.as_mut(), self.raw.as_mut()) {
            (RowFormat::Csv, Some(w), _) => {
                w.serialize(r).map_err(|e| e.to_string())?;
                w.flush().map_err(|e| e.to_string())
            }
            (RowFormat::Jsonl, _, Some(w)) => {
                let s = serde_json::to_string(r).map_err(|e| e.to_string())?;
                writeln!(w, "{s}").map_err(|e| e.to_string())?;
                w.flush().map_err(|e| e.to_string())
            }
            _ => Err("record writer misconfigured".into()),
        }
    }
}

/// A flag set by Ctrl-C (SIGINT). The first call installs the handler; later calls return the
/// same flag. If the handler cannot be installed the flag simply never rises.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        let g = f.clone();
        let _ = ctrlc::set_handler(move || g.store(true, Ordering::SeqCst));
        f
    })
    .clone()
}

pub fn sweep_closed(
    models: &ModelList,
    bc: Support,
    s: &Slenderness,
    mode: u32,
    out: Option<&Path>,
    plot_file: Option<&Path>,
) -> CmdResult {
    // Bounded before the records are allocated.
    if models.0.len().saturating_mul(s.0.len()) > sweep::MAX_SWEEP_POINTS {
        return Err((
            2,
            format!(
                "error: --model x --slenderness: {} x {} points is more than {}",
                models.0.len(),
                s.0.len(),
                sweep::MAX_SWEEP_POINTS
            ),
        ));
    }
    let points: Vec<(Model, f64)> = models
        .0
        .iter()
        .flat_map(|&m| s.0.iter().map(move |&s| (m, s)))
        .collect();
    // Parallel over points; collect() keeps the input order.
    let records: Vec<critical::Record> = points
        .par_iter()
        .map(|&(m, s)| critical::evaluate(m, bc, s, mode))
        .collect();
    match out {
        Some(path) => {
            output::write_sweep_csv(std::io::BufWriter::new(create(path, "--out")?), &records)
                .map_err(io_err)?
        }
        None => output::write_sweep_csv(std::io::stdout().lock(), &records).map_err(io_err)?,
    }
    if let Some(f) = plot_file {
        let series: Vec<Series> = models
            .0
            .iter()
            .map(|m| Series {
                name: m.to_string(),
                points: records
                    .iter()
                    .filter(|r| r.model == m.to_string())
                    .filter_map(|r| r.critical_load.map(|p| (r.slenderness, p)))
                    .collect(),
                dashed: *m == Model::Slab,
            })
            .collect();
        plot::sweep_plot(
            f,
            &format!("critical load, {bc} column, mode {mode}"),
            "slenderness L/H (-)",
            "critical load P/(mu B H) (-)",
            &series,
            true,
            true,
        )
        .map_err(|e| (1, format!("error: {e}")))?;
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

pub struct SweepArgs<'a> {
    pub scene: Option<&'a Path>,
    pub vary: &'a [Vary],
    pub format: RowFormat,
    pub out: Option<&'a Path>,
    pub resume: bool,
    pub shard: (usize, usize),
    pub plot: Option<&'a Path>,
    /// `--tolerance T` (else the scene's `analysis.tolerance`).
    pub tolerance: Option<f64>,
    /// `--sample-every K`.
    pub sample_every: Option<usize>,
}

pub fn sweep_scene(a: SweepArgs<'_>) -> CmdResult {
    let (name, text, scene_tol) = match a.scene {
        Some(p) => {
            let (text, sf) = read_scene(p)?;
            (p.display().to_string(), text, sf.analysis.tolerance)
        }
        None => ("default scene".to_string(), DEFAULT_SCENE.to_string(), None),
    };
    let tol = match (a.tolerance, scene_tol) {
        (Some(t), _) => Some(t),
        (None, Some(t)) if !(t.is_finite() && t > 0.0 && t < 1.0) => {
            return Err((
                2,
                format!("error: {name}: analysis.tolerance = {t}: must be finite and in (0, 1) (relative, e.g. 1e-3)"),
            ))
        }
        (None, t) => t,
    };
    let tol = match (tol, a.sample_every) {
        (None, Some(_)) => {
            return Err((
                2,
                "error: --sample-every applies only to a sweep with a tolerance (--tolerance T or analysis.tolerance)".into(),
            ))
        }
        (None, None) => None,
        (Some(t), k) => {
            let tol = sweep::Tolerance {
                tolerance: t,
                every: k.unwrap_or(sweep::SAMPLE_EVERY),
                choose: softbeam_cli::choose::ChooseOptions::default(),
            };
            sweep::check_tolerance(a.vary, &tol).map_err(|e| (2, format!("error: {e}")))?;
            Some(tol)
        }
    };
    let base: toml::Table =
        toml::from_str(&text).map_err(|e| (2, format!("error: {name}: {e}")))?;
    // Every --vary key must be a key of the format: check on the first point.
    let pts = sweep::points(a.vary, a.shard).map_err(|e| (2, format!("error: {e}")))?;
    if let Some(p0) = sweep::points(a.vary, (1, 1))
        .ok()
        .and_then(|v| v.into_iter().next())
    {
        if let Err(e) = sweep::scene_at(&base, a.vary, &p0) {
            if matches!(e, softbeam_cli::SceneFileError::UnknownKey { .. })
                || e.to_string().starts_with("--vary")
            {
                return Err((2, format!("error: --vary: {e}")));
            }
        }
    }
    let kinds = sweep::kinds(&base, a.vary, &pts);
    let columns = match &tol {
        Some(_) => sweep::tolerance_columns(a.vary, kinds),
        None => sweep::columns(a.vary, kinds),
    };
    let format = match a.format {
        RowFormat::Csv => sweep::Format::Csv,
        RowFormat::Jsonl => sweep::Format::Jsonl,
    };
    let nkeys = a.vary.len();
    let (done, out): (std::collections::HashSet<Vec<String>>, Box<dyn Write>) = match a.out {
        Some(path) if a.resume && path.exists() => {
            let old = std::fs::read_to_string(path).map_err(|e| {
                (
                    2,
                    format!("error: --resume: cannot read `{}`: {e}", path.display()),
                )
            })?;
            let (done, complete) = sweep::done_keys(&old, format, &columns, nkeys)
                .map_err(|e| (2, format!("error: {e}")))?;
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| {
                    (
                        2,
                        format!("error: --out: cannot open `{}`: {e}", path.display()),
                    )
                })?;
            f.set_len(complete as u64).map_err(io_err)?;
            let mut f = f;
            std::io::Seek::seek(&mut f, std::io::SeekFrom::End(0)).map_err(io_err)?;
            (done, Box::new(f))
        }
        Some(path) => (Default::default(), Box::new(create(path, "--out")?)),
        None => (Default::default(), Box::new(std::io::stdout())),
    };
    let header = done.is_empty()
        && !(a.resume
            && a.out
                .is_some_and(|p| std::fs::metadata(p).map(|m| m.len() > 0).unwrap_or(false)));
    let todo: Vec<sweep::Point> = pts
        .into_iter()
        .filter(|p| {
            let key: Vec<String> = sweep::key_cells(p).iter().map(sweep::render).collect();
            !done.contains(&key)
        })
        .collect();
    let mut w = sweep::RowWriter::new(
        std::io::BufWriter::new(out),
        format,
        columns.clone(),
        header,
    )
    .map_err(io_err)?;
    let bar = if std::io::stderr().is_terminal() {
        let b =
            ProgressBar::with_draw_target(Some(todo.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(st) = ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points, {elapsed} elapsed, eta {eta}",
        ) {
            b.set_style(st);
        }
        Some(b)
    } else {
        None
    };
    let mut rows: Vec<Vec<Value>> = Vec::new();
    let mut failed = 0usize;
    let interrupted = interrupt_flag();
    let mut sink = |_: &sweep::Point, row: Vec<Value>| {
        if !row.last().is_none_or(Value::is_null) {
            failed += 1;
        }
        w.row(&row)?;
        if let Some(b) = &bar {
            b.inc(1);
        }
        if a.plot.is_some() {
            rows.push(row);
        }
        Ok(())
    };
    let (complete, summary) = match &tol {
        Some(tol) => {
            let (c, s) = sweep::run_points_tolerance(
                &base,
                a.vary,
                &todo,
                kinds,
                tol,
                &interrupted,
                &mut sink,
            )
            .map_err(io_err)?;
            (c, Some(s))
        }
        None => (
            sweep::run_points(&base, a.vary, &todo, kinds, &interrupted, &mut sink)
                .map_err(io_err)?,
            None,
        ),
    };
    if let Some(s) = &summary {
        if complete {
            w.summary(s).map_err(io_err)?;
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if !complete {
        return Err((
            130,
            "interrupted: every finished row is written; rerun with --resume to continue".into(),
        ));
    }
    eprintln!(
        "{} points computed{}{}",
        todo.len(),
        if done.is_empty() {
            String::new()
        } else {
            format!(", {} already in the output", done.len())
        },
        if failed > 0 {
            format!(", {failed} failed (see the error column)")
        } else {
            String::new()
        }
    );
    if let Some(s) = &summary {
        eprintln!("{}", s.line());
    }
    if let Some(f) = a.plot {
        sweep_plot(f, a.vary, &columns, &rows, &name)?;
    }
    match summary {
        Some(s) if s.not_met > 0 => Err((
            1,
            format!(
                "error: tolerance {:e} NOT met at {} of {} points (tolerance_met = false; the reason in tolerance_outcome / error)",
                s.tolerance,
                s.not_met,
                todo.len()
            ),
        )),
        _ => Ok(()),
    }
}

fn as_f64(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn sweep_plot(
    file: &Path,
    vary: &[Vary],
    columns: &[String],
    rows: &[Vec<Value>],
    name: &str,
) -> CmdResult {
    let numeric = |j: usize| rows.iter().all(|r| r[j].is_number());
    let xj = vary
        .iter()
        .position(|v| v.key == "beam.slenderness")
        .or_else(|| (0..vary.len()).find(|&j| numeric(j)))
        .ok_or((
            2,
            "error: --plot: a sweep plot needs a numeric --vary key for the x axis".to_string(),
        ))?;
    let col = |n: &str| columns.iter().position(|c| c == n);
    let (yj, y_desc, critical) = match col("critical_load") {
        Some(j) if rows.iter().any(|r| r[j].is_number()) => {
            (j, "critical load p (P/(mu B H), or q L/(mu B H)) (-)", true)
        }
        _ => (
            col("peak_load_ei").ok_or((1, "error: --plot: nothing to plot".to_string()))?,
            "largest load on the path F L^2/EI (-)",
            false,
        ),
    };
    let mut series: Vec<Series> = Vec::new();
    for r in rows {
        let label: Vec<String> = (0..vary.len())
            .filter(|&j| j != xj)
            .map(|j| {
                format!(
                    "{}={}",
                    vary[j].key.rsplit('.').next().unwrap_or(""),
                    sweep::render(&r[j])
                )
            })
            .collect();
        let label = if label.is_empty() {
            "result".to_string()
        } else {
            label.join(", ")
        };
        let pt = match (as_f64(&r[xj]), as_f64(&r[yj])) {
            (Some(x), Some(y)) => Some((x, y)),
            _ => None,
        };
        let dashed = label.contains("law=slab");
        match series.iter_mut().find(|s| s.name == label) {
            Some(s) => s.points.extend(pt),
            None => series.push(Series {
                name: label,
                points: pt.into_iter().collect(),
                dashed,
            }),
        }
    }
    let log = vary[xj].key == "beam.slenderness";
    plot::sweep_plot(
        file,
        &format!(
            "{} against {}: {name}",
            if critical {
                "critical load"
            } else {
                "largest load"
            },
            vary[xj].key
        ),
        &format!("{} (-)", vary[xj].key),
        y_desc,
        &series,
        log,
        log && critical,
    )
    .map_err(|e| (1, format!("error: {e}")))?;
    eprintln!("wrote {}", file.display());
    Ok(())
}

/// `softbeam bench`.
pub fn bench(
    quick: bool,
    tolerance: Option<f64>,
    repeats: usize,
    format: crate::BenchFormat,
    out: Option<&Path>,
    plot_file: Option<&Path>,
) -> CmdResult {
    let reports = softbeam_cli::bench::run(quick, tolerance, repeats);
    let text = match format {
        crate::BenchFormat::Table => softbeam_cli::bench::table(&reports),
        crate::BenchFormat::Csv => softbeam_cli::bench::csv(&reports),
    };
    match out {
        Some(p) => {
            let mut f = create(p, "--out")?;
            f.write_all(text.as_bytes()).map_err(io_err)?;
        }
        None => print!("{text}"),
    }
    if let Some(p) = plot_file {
        softbeam_cli::bench::plot(p, &reports).map_err(|e| (1, e))?;
    }
    let failed: Vec<String> = reports
        .iter()
        .filter_map(|r| match &r.choice {
            Some(Err(e)) => Some(format!("{}: {e}", r.case.label())),
            _ => None,
        })
        .collect();
    if !failed.is_empty() {
        return Err((
            1,
            format!("error: --tolerance: no choice made: {}", failed.join("; ")),
        ));
    }
    // Without a reference a case has no rows: the table says so, the exit status too.
    let no_reference: Vec<String> = reports
        .iter()
        .filter_map(|r| match &r.reference {
            Err(e) => Some(format!("{}: {e}", r.case.label())),
            Ok(_) => None,
        })
        .collect();
    if !no_reference.is_empty() {
        return Err((1, format!("error: bench: {}", no_reference.join("; "))));
    }
    Ok(())
}

// ---- `--tolerance` (issue 15): the chooser's output around `softbeam_cli::choose` ----

/// The tolerance of a command: the flag, else `analysis.tolerance` of the scene.
fn tolerance_of(flag: Option<f64>, sf: &SceneFile) -> Option<f64> {
    flag.or(sf.analysis.tolerance)
}

fn choose_table(
    shown: &str,
    table: &toml::Table,
    t: f64,
) -> Result<softbeam_cli::choose::Choice, (u8, String)> {
    use softbeam_cli::choose::{choose, ChooseError, ChooseOptions};
    choose(table, t, &ChooseOptions::default()).map_err(|e| match e {
        ChooseError::Tolerance(_) => (2, format!("error: --tolerance: {e}")),
        ChooseError::Run(r) => (r.exit_code(), format!("error: {shown}: {r}")),
    })
}

/// The five fields every chosen row carries.
fn choice_fields(c: &softbeam_cli::choose::Choice) -> [(&'static str, Value); 5] {
    [
        ("law", Value::from(c.law)),
        ("elements", c.elements.map_or(Value::Null, Value::from)),
        ("order", c.order.map_or(Value::Null, Value::from)),
        ("model_error", Value::from(c.model_error)),
        ("discretisation_error", Value::from(c.discretisation_error)),
    ]
}

/// The natural column order of result rows (others follow alphabetically).
const ROW_ORDER: [&str; 16] = [
    "step",
    "mode",
    "load",
    "load_ei",
    "tip_x",
    "tip_y",
    "tip_rotation",
    "mid_deflection",
    "end_shortening",
    "stretch",
    "strain",
    "kind",
    "stable",
    "special",
    "force_si",
    "model_error_vs_slab_analogue",
];

/// Rows with the choice's fields first, then the row's own in [`ROW_ORDER`].
fn chosen_rows(c: &softbeam_cli::choose::Choice, rows: Vec<Value>) -> Vec<Vec<(String, Value)>> {
    rows.into_iter()
        .map(|r| {
            let mut m: Vec<(String, Value)> = choice_fields(c)
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect();
            if let Value::Object(mut o) = r {
                for k in ROW_ORDER {
                    if let Some(v) = o.remove(k) {
                        m.push((k.to_string(), v));
                    }
                }
                for (k, v) in o {
                    if !m.iter().any(|(n, _)| *n == k) {
                        m.push((k, v));
                    }
                }
            }
            m
        })
        .collect()
}

fn write_rows<W: Write>(
    w: W,
    format: RowFormat,
    rows: &[Vec<(String, Value)>],
) -> Result<(), String> {
    match format {
        RowFormat::Csv => {
            let mut wr = csv::Writer::from_writer(w);
            if let Some(first) = rows.first() {
                wr.write_record(first.iter().map(|(k, _)| k))
                    .map_err(|e| e.to_string())?;
            }
            for r in rows {
                wr.write_record(r.iter().map(|(_, v)| match v {
                    Value::Null => String::new(),
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                }))
                .map_err(|e| e.to_string())?;
            }
            wr.flush().map_err(|e| e.to_string())
        }
        RowFormat::Jsonl => {
            let mut w = std::io::BufWriter::new(w);
            for r in rows {
                let m: serde_json::Map<String, Value> = r.iter().cloned().collect();
                let s = serde_json::to_string(&m).map_err(|e| e.to_string())?;
                writeln!(w, "{s}").map_err(|e| e.to_string())?;
            }
            w.flush().map_err(|e| e.to_string())
        }
    }
}

/// The rows of a result: critical points or path records.
fn result_rows(r: &RunResult) -> Vec<Value> {
    match r {
        RunResult::Critical(c) => c
            .points
            .iter()
            .map(|p| {
                let mut v = serde_json::to_value(p).unwrap_or(Value::Null);
                if let Value::Object(o) = &mut v {
                    o.remove("shape");
                    // The critical point's own `model_error` (vs the slab analogue) is replaced
                    // by the chooser's estimate; keep it under its own name.
                    if let Some(m) = o.remove("model_error") {
                        o.insert("model_error_vs_slab_analogue".into(), m);
                    }
                }
                v
            })
            .collect(),
        RunResult::Path(p) => p
            .records
            .iter()
            .map(|r| serde_json::to_value(r).unwrap_or(Value::Null))
            .collect(),
    }
}

/// A tolerance that was not met: the output is written, then exit 1 with the reason.
fn not_met(c: &softbeam_cli::choose::Choice) -> CmdResult {
    if c.met {
        Ok(())
    } else {
        Err((1, format!("error: {}", c.outcome)))
    }
}

/// `softbeam run SCENE --tolerance T` (or `analysis.tolerance`).
fn run_tolerance(
    scene: &Path,
    text: &str,
    t: f64,
    format: Format,
    plot_file: Option<&Path>,
) -> CmdResult {
    let table: toml::Table =
        toml::from_str(text).map_err(|e| (2, format!("error: {}: {e}", scene.display())))?;
    let c = choose_table(&scene.display().to_string(), &table, t)?;
    let stdout = std::io::stdout();
    match format {
        Format::Json => {
            let mut v = serde_json::to_value(&c.result).map_err(io_err)?;
            if let Value::Object(o) = &mut v {
                for (k, val) in choice_fields(&c) {
                    o.insert(k.into(), val);
                }
                o.insert(
                    "tolerance".into(),
                    serde_json::to_value(&c).map_err(io_err)?,
                );
            }
            let s = serde_json::to_string_pretty(&v).map_err(io_err)?;
            writeln!(stdout.lock(), "{s}").map_err(io_err)?;
        }
        Format::Table => {
            let body = match &c.result {
                RunResult::Critical(r) => critical_table(r),
                RunResult::Path(p) => path_table(p),
            };
            writeln!(stdout.lock(), "{body}{}", c.line()).map_err(io_err)?;
        }
        Format::Csv => {
            let rows = chosen_rows(&c, result_rows(&c.result));
            write_rows(stdout.lock(), RowFormat::Csv, &rows).map_err(io_err)?;
        }
    }
    if let Some(f) = plot_file {
        plot_result(f, &c.result)?;
    }
    not_met(&c)
}

/// `softbeam trace SCENE --tolerance T`: the chosen path's records, each with the choice.
fn trace_tolerance(
    scene: &Path,
    text: &str,
    t: f64,
    format: RowFormat,
    out: Option<&Path>,
    plot_file: Option<&Path>,
) -> CmdResult {
    let table: toml::Table =
        toml::from_str(text).map_err(|e| (2, format!("error: {}: {e}", scene.display())))?;
    let c = choose_table(&scene.display().to_string(), &table, t)?;
    let rows = chosen_rows(&c, result_rows(&c.result));
    let sink: Box<dyn Write> = match out {
        Some(f) => Box::new(create(f, "--out")?),
        None => Box::new(std::io::stdout()),
    };
    write_rows(sink, format, &rows).map_err(|e| (1, format!("error: writing records: {e}")))?;
    eprintln!("{}", c.line());
    if let Some(f) = plot_file {
        plot_result(f, &c.result)?;
    }
    not_met(&c)
}

/// `softbeam critical --bc B --slenderness S --tolerance T`: the column scene, chosen.
pub fn critical_tolerance(
    bc: Support,
    slenderness: f64,
    mode: u32,
    method: CriticalMethod,
    t: f64,
    format: Format,
) -> CmdResult {
    let (left, right) = match bc {
        Support::Pinned => ("pinned", "sliding"),
        Support::Clamped => ("clamped", "sliding-clamp"),
        Support::Cantilever => ("clamped", "free"),
    };
    let method = match method {
        CriticalMethod::Analytic => "analytic",
        CriticalMethod::Discrete => "discrete",
    };
    let text = format!(
        "[beam]\nlaw = \"timoshenko\"\nslenderness = {slenderness:?}\n[supports]\nleft = \"{left}\"\nright = \"{right}\"\n[[load]]\nkind = \"end-force\"\n[analysis]\nkind = \"critical\"\nmethod = \"{method}\"\nmode = {mode}\n"
    );
    run_tolerance(Path::new("critical"), &text, t, format, None)
}
