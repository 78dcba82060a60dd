//! Sweeps of a scene over any of its keys: the cartesian product of `--vary KEY=VALUES`, one
//! row per point (the varied keys, then the results, then `error`), computed in parallel and
//! written in order as chunks complete.
//!
//! A sweep with a tolerance ([`sweep_tolerance`], [`run_points_tolerance`]; [`sweep`] when the
//! scene has `analysis.tolerance`) chooses the law and resolution ([`crate::choose`]) on a
//! stated sample of its points ([`Sampling`]: along each numeric varied key the indices
//! `0, k, 2k, ...` and the last, `k` = [`SAMPLE_EVERY`] by default; every value of a
//! non-numeric key) and reuses a choice at a point between sampled points only where all the
//! sampled corners of its cell met `T` with the same law and resolution (the point then
//! carries the worst of their estimates); every other point is chosen itself.

use crate::range::Vary;
use crate::run::{RunError, RunResult};
use crate::scene_file::{SceneFile, SceneFileError};
use rayon::prelude::*;
use serde_json::Value;
use std::collections::{HashMap, HashSet};
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Largest number of points in one sweep.
pub const MAX_SWEEP_POINTS: usize = 10_000_000;

/// Result columns of a critical scene.
pub const CRITICAL_COLUMNS: [&str; 8] = [
    "method",
    "elements",
    "mode",
    "critical_load",
    "critical_load_ei",
    "critical_stretch",
    "critical_strain",
    "outcome",
];

/// Result columns of a path scene.
pub const PATH_COLUMNS: [&str; 11] = [
    "points",
    "last_load",
    "last_load_ei",
    "peak_load_ei",
    "last_tip_x",
    "last_tip_y",
    "last_tip_rotation",
    "last_mid_deflection",
    "last_end_shortening",
    "specials",
    "stop",
];

const INTEGER_KEYS: [&str; 7] = [
    "resolution.elements",
    "resolution.order",
    "analysis.max_points",
    "analysis.mode",
    "analysis.count",
    "analysis.branch",
    "elements",
];

/// Sets a dotted key (`beam.law`, `load.0.scale`) in a TOML table, creating missing tables.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let value = match value {
        toml::Value::Float(f)
            if INTEGER_KEYS.contains(&key) && f.is_finite() && f.abs() < 9.0e15 =>
        {
            toml::Value::Integer(f.round() as i64)
        }
        v => v,
    };
    fn go(
        cur: &mut toml::Value,
        parts: &[&str],
        full: &str,
        value: toml::Value,
    ) -> Result<(), String> {
        let Some((head, rest)) = parts.split_first() else {
            *cur = value;
            return Ok(());
        };
        match cur {
            toml::Value::Table(t) => {
                let e = t
                    .entry(head.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if rest.is_empty() {
                    *e = value;
                    Ok(())
                } else {
                    go(e, rest, full, value)
                }
            }
            toml::Value::Array(a) => {
                let i: usize = head.parse().map_err(|_| {
                    format!("--vary {full}: `{head}` must be an array index (e.g. load.0.scale)")
                })?;
                let n = a.len();
                let e = a.get_mut(i).ok_or_else(|| {
                    format!("--vary {full}: index {i} is out of range (the scene has {n})")
                })?;
                if rest.is_empty() {
                    *e = value;
                    Ok(())
                } else {
                    go(e, rest, full, value)
                }
            }
            _ => Err(format!(
                "--vary {full}: `{head}` is inside a value that is not a table"
            )),
        }
    }
    let mut root = toml::Value::Table(std::mem::take(table));
    let r = go(&mut root, &parts, key, value);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    r
}

/// The JSON cell of a TOML value.
fn cell(v: &toml::Value) -> Value {
    match v {
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(f) => {
            serde_json::Number::from_f64(*f).map_or(Value::Null, Value::Number)
        }
        toml::Value::Boolean(b) => Value::Bool(*b),
        toml::Value::String(s) => Value::String(s.clone()),
        other => Value::String(other.to_string()),
    }
}

/// The CSV text of a cell (also the resume key).
pub fn render(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.to_string(),
            (None, Some(f)) => f.to_string(),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// One sweep point: its index in the full product and the values of the varied keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Index in the cartesian product (first `--vary` slowest).
    pub index: usize,
    /// One value per `--vary`.
    pub values: Vec<toml::Value>,
}

/// The points of the product, `shard = (k, n)` keeping indices `i` with `i % n == k - 1`.
pub fn points(vary: &[Vary], shard: (usize, usize)) -> Result<Vec<Point>, String> {
    let total = vary
        .iter()
        .try_fold(1usize, |acc, v| acc.checked_mul(v.values.len()))
        .filter(|&t| t <= MAX_SWEEP_POINTS)
        .ok_or_else(|| format!("--vary: the product has more than {MAX_SWEEP_POINTS} points"))?;
    let (k, n) = shard;
    Ok((0..total)
        .filter(|i| i % n == k - 1)
        .map(|index| {
            let mut rem = index;
            let mut values = vec![toml::Value::Boolean(false); vary.len()];
            for (j, v) in vary.iter().enumerate().rev() {
                values[j] = v.values[rem % v.values.len()].clone();
                rem /= v.values.len();
            }
            Point { index, values }
        })
        .collect())
}

/// Which result columns a sweep has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Kinds {
    /// Some point is a critical analysis.
    pub critical: bool,
    /// Some point is a path.
    pub path: bool,
}

/// The column names: varied keys, results, `error`.
pub fn columns(vary: &[Vary], kinds: Kinds) -> Vec<String> {
    let mut c: Vec<String> = vary.iter().map(|v| v.key.clone()).collect();
    if kinds.critical {
        c.extend(CRITICAL_COLUMNS.iter().map(|s| s.to_string()));
    }
    if kinds.path {
        c.extend(PATH_COLUMNS.iter().map(|s| s.to_string()));
    }
    c.push("error".into());
    c
}

/// The scene table of one point: `base` with the point's values set.
pub fn table_at(
    base: &toml::Table,
    vary: &[Vary],
    p: &Point,
) -> Result<toml::Table, SceneFileError> {
    let mut t = base.clone();
    for (v, val) in vary.iter().zip(&p.values) {
        set_key(&mut t, &v.key, val.clone()).map_err(SceneFileError::Parse)?;
    }
    Ok(t)
}

/// The scene of one point.
pub fn scene_at(base: &toml::Table, vary: &[Vary], p: &Point) -> Result<SceneFile, SceneFileError> {
    SceneFile::from_table(&table_at(base, vary, p)?)
}

/// The analysis kind of every point (for the columns); points whose scene does not parse
/// count as the base kind.
pub fn kinds(base: &toml::Table, vary: &[Vary], pts: &[Point]) -> Kinds {
    let kind_of = |t: &toml::Table| {
        t.get("analysis")
            .and_then(|a| a.get("kind"))
            .and_then(|k| k.as_str())
            .map(|s| s.trim().to_ascii_lowercase())
    };
    let mut k = Kinds {
        critical: false,
        path: false,
    };
    let mut mark = |s: Option<String>| match s.as_deref() {
        Some("critical") => k.critical = true,
        Some("path") | Some("post-buckling") => k.path = true,
        _ => {}
    };
    mark(kind_of(base));
    if let Some(i) = vary.iter().position(|v| v.key == "analysis.kind") {
        for p in pts {
            mark(p.values[i].as_str().map(|s| s.trim().to_ascii_lowercase()));
        }
    }
    if !k.critical && !k.path {
        k.critical = true;
    }
    k
}

/// Runs `f`, turning a panic into a runtime error (one bad point must not end a sweep).
fn guarded<T>(f: impl FnOnce() -> Result<T, RunError>) -> Result<T, RunError> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|e| {
        let msg = e
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| e.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(RunError::Runtime(format!("internal error: {msg}")))
    })
}

/// Runs one point: the row's cells (without the key cells).
pub fn evaluate(base: &toml::Table, vary: &[Vary], p: &Point, kinds: Kinds) -> Vec<Value> {
    let result = guarded(|| {
        scene_at(base, vary, p)
            .map_err(RunError::Input)
            .and_then(|s| s.run())
    });
    result_cells(result, kinds)
}

/// The result cells of a row (critical columns, path columns, `error`) from a run's outcome.
pub fn result_cells(result: Result<RunResult, RunError>, kinds: Kinds) -> Vec<Value> {
    let ncrit = if kinds.critical {
        CRITICAL_COLUMNS.len()
    } else {
        0
    };
    let npath = if kinds.path { PATH_COLUMNS.len() } else { 0 };
    let mut crit = vec![Value::Null; ncrit];
    let mut path = vec![Value::Null; npath];
    let error = match result {
        Ok(RunResult::Critical(c)) if kinds.critical => {
            crit[0] = Value::from(c.method);
            crit[1] = c.elements.map_or(Value::Null, Value::from);
            if let Some(v) = c.points.first() {
                crit[2] = Value::from(v.mode);
                crit[3] = num(v.load);
                crit[4] = num(v.load_ei);
                crit[5] = v.stretch.map_or(Value::Null, num);
                crit[6] = v.strain.map_or(Value::Null, num);
            }
            crit[7] = Value::from(c.outcome);
            Value::Null
        }
        Ok(RunResult::Path(r)) if kinds.path => {
            path[0] = Value::from(r.records.len());
            if let Some(last) = r.records.last() {
                path[1] = num(last.load);
                path[2] = num(last.load_ei);
                path[4] = num(last.tip_x);
                path[5] = num(last.tip_y);
                path[6] = num(last.tip_rotation);
                path[7] = num(last.mid_deflection);
                path[8] = num(last.end_shortening);
            }
            path[3] = r
                .records
                .iter()
                .map(|x| x.load_ei)
                .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
                .map_or(Value::Null, num);
            let specials: Vec<String> = r
                .records
                .iter()
                .filter_map(|x| x.special.map(|s| format!("{s}@{}", x.load_ei)))
                .collect();
            path[9] = Value::from(specials.join(";"));
            path[10] = Value::from(r.stop);
            Value::Null
        }
        Ok(_) => Value::from("analysis kind changed within the sweep"),
        Err(e) => Value::from(e.to_string()),
    };
    let mut row = crit;
    row.extend(path);
    row.push(error);
    row
}

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// Writes rows as CSV or JSON lines.
pub struct RowWriter<W: Write> {
    out: W,
    format: Format,
    columns: Vec<String>,
}

impl<W: Write> RowWriter<W> {
    /// A writer; `header` writes the CSV header first.
    pub fn new(
        mut out: W,
        format: Format,
        columns: Vec<String>,
        header: bool,
    ) -> std::io::Result<Self> {
        if header && format == Format::Csv {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record(&columns).map_err(std::io::Error::other)?;
            out.write_all(
                &w.into_inner()
                    .map_err(|e| std::io::Error::other(e.to_string()))?,
            )?;
        }
        Ok(Self {
            out,
            format,
            columns,
        })
    }

    /// JSON lines only: writes the summary of a sweep with a tolerance as its own line,
    /// `{"sweep_summary": {...}}` (which `--resume` skips); CSV: nothing (it is on stderr).
    pub fn summary(&mut self, s: &ToleranceSummary) -> std::io::Result<()> {
        if self.format == Format::Jsonl {
            let v = serde_json::json!({ "sweep_summary": s });
            self.out.write_all(format!("{v}\n").as_bytes())?;
            self.out.flush()?;
        }
        Ok(())
    }

    /// Writes one row and flushes.
    pub fn row(&mut self, cells: &[Value]) -> std::io::Result<()> {
        match self.format {
            Format::Csv => {
                let mut w = csv::Writer::from_writer(Vec::new());
                w.write_record(cells.iter().map(render))
                    .map_err(std::io::Error::other)?;
                let bytes = w
                    .into_inner()
                    .map_err(|e| std::io::Error::other(e.to_string()))?;
                self.out.write_all(&bytes)?;
            }
            Format::Jsonl => {
                let mut s = String::from("{");
                for (i, (k, v)) in self.columns.iter().zip(cells).enumerate() {
                    if i > 0 {
                        s.push(',');
                    }
                    s.push_str(&serde_json::to_string(k).unwrap_or_default());
                    s.push(':');
                    s.push_str(&serde_json::to_string(v).unwrap_or_default());
                }
                s.push_str("}\n");
                self.out.write_all(s.as_bytes())?;
            }
        }
        self.out.flush()
    }
}

/// The key tuples (rendered) of the rows already in an output file, for `--resume`. Also
/// returns the byte length of the complete lines (a torn last line is dropped) and whether the
/// file has a header.
pub fn done_keys(
    text: &str,
    format: Format,
    columns: &[String],
    nkeys: usize,
) -> Result<(HashSet<Vec<String>>, usize), String> {
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let text = &text[..complete];
    let mut set = HashSet::new();
    match format {
        Format::Csv => {
            let mut r = csv::ReaderBuilder::new()
                .has_headers(true)
                .from_reader(text.as_bytes());
            if !text.is_empty() {
                let h = r.headers().map_err(|e| e.to_string())?;
                let have: Vec<&str> = h.iter().collect();
                if have != columns.iter().map(String::as_str).collect::<Vec<_>>() {
                    return Err(format!(
                        "--resume: the file's columns ({}) differ from this sweep's ({})",
                        have.join(","),
                        columns.join(",")
                    ));
                }
            }
            for rec in r.records() {
                let rec = rec.map_err(|e| format!("--resume: {e}"))?;
                set.insert(rec.iter().take(nkeys).map(str::to_string).collect());
            }
        }
        Format::Jsonl => {
            for line in text.lines().filter(|l| !l.trim().is_empty()) {
                let v: Value = serde_json::from_str(line).map_err(|e| format!("--resume: {e}"))?;
                if v.get("sweep_summary").is_some() {
                    continue;
                }
                set.insert(
                    columns[..nkeys]
                        .iter()
                        .map(|k| render(v.get(k).unwrap_or(&Value::Null)))
                        .collect(),
                );
            }
        }
    }
    Ok((set, complete))
}

/// The key cells of a point.
pub fn key_cells(p: &Point) -> Vec<Value> {
    p.values.iter().map(cell).collect()
}

/// Runs `pts` in parallel chunks, calling `sink` with each full row in order. `cancel` is
/// checked before every chunk: `Ok(false)` when it stopped early, every finished row written.
pub fn run_points(
    base: &toml::Table,
    vary: &[Vary],
    pts: &[Point],
    kinds: Kinds,
    cancel: &AtomicBool,
    mut sink: impl FnMut(&Point, Vec<Value>) -> std::io::Result<()>,
) -> std::io::Result<bool> {
    let chunk = 4 * rayon::current_num_threads().max(1);
    for c in pts.chunks(chunk) {
        if cancel.load(Ordering::SeqCst) {
            return Ok(false);
        }
        let rows: Vec<Vec<Value>> = c
            .par_iter()
            .with_max_len(1)
            .map(|p| {
                let mut row = key_cells(p);
                row.extend(evaluate(base, vary, p, kinds));
                row
            })
            .collect();
        for (p, r) in c.iter().zip(rows) {
            sink(p, r)?;
        }
    }
    Ok(true)
}

/// A sweep's table in memory: the column names and one row per point of the product, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// The column names: the varied keys, the results, `error`.
    pub columns: Vec<String>,
    /// One row per point computed (JSON values: numbers, strings, `null`).
    pub rows: Vec<Vec<Value>>,
    /// `false` if `cancel` stopped the sweep (the rows are the points before it).
    pub complete: bool,
    /// A sweep with a tolerance (`analysis.tolerance` in the scene): what was sampled, reused
    /// and chosen, and what choosing cost.
    pub tolerance: Option<ToleranceSummary>,
}

/// Sweeps `base` over the cartesian product of `vary` (first key slowest), in parallel.
/// A point that fails has its message in the `error` column; a `--vary` key that is not a
/// key of the format, or a product of more than [`MAX_SWEEP_POINTS`] points, is an error.
/// A scene with `analysis.tolerance` is swept with it ([`sweep_tolerance`] with the default
/// sampling and chooser options; the columns are then [`tolerance_columns`]).
pub fn sweep(
    base: &toml::Table,
    vary: &[Vary],
    cancel: &AtomicBool,
) -> Result<SweepTable, SceneFileError> {
    if let Some(t) = scene_tolerance(base) {
        let (mut table, summary) = sweep_tolerance(base, vary, &Tolerance::new(t), cancel)?;
        table.tolerance = Some(summary);
        return Ok(table);
    }
    let pts = points(vary, (1, 1)).map_err(SceneFileError::Parse)?;
    if let Some(p0) = pts.first() {
        if let Err(e @ SceneFileError::UnknownKey { .. }) = scene_at(base, vary, p0) {
            return Err(e);
        }
    }
    let kinds = kinds(base, vary, &pts);
    let columns = columns(vary, kinds);
    let mut rows = Vec::with_capacity(pts.len());
    let complete = run_points(base, vary, &pts, kinds, cancel, |_, r| {
        rows.push(r);
        Ok(())
    })
    .map_err(|e| SceneFileError::Parse(e.to_string()))?;
    Ok(SweepTable {
        columns,
        rows,
        complete,
        tolerance: None,
    })
}

// ---- Sweeps with a tolerance (`--tolerance T`, `analysis.tolerance`) ----
//
// The rule (also in README "Sweeps"):
//
// - Sample: along each varied key with numeric values, the indices `0, k, 2k, ...` and the
//   last one (`k` = [`SAMPLE_EVERY`] unless given); along a key with any non-numeric value
//   (a support, a load kind) every value. The sampled points are the product of the sampled
//   indices: the sweep's corners and every k-th point along each key. Each sampled point is
//   chosen by [`crate::choose::choose`] (which verifies the choice against the strip, or the
//   slab's closed form where it is exact).
// - Every other point lies in one cell of that grid: along each key it sits on a sampled index
//   or between the two nearest ones. Its choice is **reused** only if all the sampled corners
//   of its cell met `T` with the same law and resolution; it is then computed with that law and
//   resolution and carries the worst (largest) model and discretisation error estimates of
//   those corners. Otherwise it is **chosen** itself, like a sampled point.

use crate::choose::{choose, Choice, ChooseOptions};
use std::time::Instant;

/// Default sampling interval `k` of a sweep with a tolerance (every k-th point along each
/// numeric varied key, plus its last point).
pub const SAMPLE_EVERY: usize = 4;

/// Largest sampling interval.
pub const MAX_SAMPLE_EVERY: usize = 1_000_000;

/// The columns a sweep with a tolerance has after the varied keys (the critical `elements`
/// column is this `elements`: the chosen resolution).
pub const TOLERANCE_COLUMNS: [&str; 10] = [
    "law",
    "elements",
    "order",
    "thickness_elements",
    "model_error",
    "discretisation_error",
    "choice",
    "estimates_from",
    "tolerance_met",
    "tolerance_outcome",
];

/// Scene keys a sweep with a tolerance may not vary: the chooser sets them (and one sweep has
/// one tolerance).
pub const CHOSEN_KEYS: [&str; 7] = [
    "beam.law",
    "resolution",
    "resolution.elements",
    "resolution.order",
    "resolution.thickness_elements",
    "resolution.strip_element",
    "analysis.tolerance",
];

/// A sweep's tolerance and how it is sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// The relative tolerance `T` in `(0, 1)`.
    pub tolerance: f64,
    /// The sampling interval `k >= 1` (1: every point is chosen itself).
    pub every: usize,
    /// What the chooser may use.
    pub choose: ChooseOptions,
}

impl Tolerance {
    /// `T` with [`SAMPLE_EVERY`] and the chooser's default options.
    pub fn new(tolerance: f64) -> Self {
        Tolerance {
            tolerance,
            every: SAMPLE_EVERY,
            choose: ChooseOptions::default(),
        }
    }
}

/// Why a sweep with a tolerance cannot run (a bad option: exit 2).
pub fn check_tolerance(vary: &[Vary], tol: &Tolerance) -> Result<(), String> {
    let t = tol.tolerance;
    if !(t.is_finite() && t > 0.0 && t < 1.0) {
        return Err(format!(
            "--tolerance: {t} must be finite and in (0, 1) (relative, e.g. 1e-3)"
        ));
    }
    if !(1..=MAX_SAMPLE_EVERY).contains(&tol.every) {
        return Err(format!(
            "--sample-every: {} must be in 1..={MAX_SAMPLE_EVERY}",
            tol.every
        ));
    }
    if let Some(v) = vary
        .iter()
        .find(|v| CHOSEN_KEYS.contains(&v.key.as_str()) || v.key.starts_with("resolution."))
    {
        return Err(format!(
            "--vary {}: with a tolerance the law and the resolution are chosen (and one sweep has one tolerance): remove it",
            v.key
        ));
    }
    Ok(())
}

/// What a sweep with a tolerance did and what its choosing cost.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToleranceSummary {
    /// The tolerance `T`.
    pub tolerance: f64,
    /// The sampling interval `k`.
    pub sample_every: usize,
    /// Rows written that are sampled points.
    pub sampled: usize,
    /// Rows whose choice was reused from their sampled corners.
    pub reused: usize,
    /// Rows (not sampled) whose corners disagreed or missed `T`: chosen themselves.
    pub chosen: usize,
    /// Sampled points computed only as corners of other rows (outside `--shard`, or already
    /// in the output with `--resume`).
    pub extra_samples: usize,
    /// Rows whose tolerance is not met (or whose choice failed).
    pub not_met: usize,
    /// Time spent in the chooser, summed over the threads (s).
    pub choosing_seconds: f64,
    /// Time of the reused rows' single runs, summed over the threads (s).
    pub reused_seconds: f64,
    /// Wall time of the sweep (s).
    pub wall_seconds: f64,
    /// `choosing_seconds / (choosing_seconds + reused_seconds)`: the share of the sweep's
    /// computing time (and so of its wall time, the threads being kept busy) spent choosing.
    pub choosing_share: f64,
}

impl ToleranceSummary {
    /// One line for stderr.
    pub fn line(&self) -> String {
        format!(
            "tolerance {:e}: {} sampled (every {} along each numeric key, corners included{}), {} reused, {} chosen themselves; {} NOT met; choosing {:.3} s of {:.3} s computing ({:.1}%), wall {:.3} s",
            self.tolerance,
            self.sampled,
            self.sample_every,
            if self.extra_samples > 0 {
                format!(", {} more as corners of these rows", self.extra_samples)
            } else {
                String::new()
            },
            self.reused,
            self.chosen,
            self.not_met,
            self.choosing_seconds,
            self.choosing_seconds + self.reused_seconds,
            100.0 * self.choosing_share,
            self.wall_seconds,
        )
    }
}

/// The sample grid of a sweep (module comment above).
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    dims: Vec<usize>,
    /// Per key: sampled value indices, increasing.
    samples: Vec<Vec<usize>>,
}

impl Sampling {
    /// The grid of `vary` with interval `every` (>= 1).
    pub fn new(vary: &[Vary], every: usize) -> Self {
        let every = every.max(1);
        let dims: Vec<usize> = vary.iter().map(|v| v.values.len()).collect();
        let samples = vary
            .iter()
            .map(|v| {
                let n = v.values.len();
                let numeric = v
                    .values
                    .iter()
                    .all(|x| matches!(x, toml::Value::Integer(_) | toml::Value::Float(_)));
                let step = if numeric { every } else { 1 };
                let mut s: Vec<usize> = (0..n).step_by(step).collect();
                if n > 0 && s.last() != Some(&(n - 1)) {
                    s.push(n - 1);
                }
                s
            })
            .collect();
        Sampling { dims, samples }
    }

    fn axes(&self, index: usize) -> Vec<usize> {
        let mut rem = index;
        let mut ix = vec![0; self.dims.len()];
        for j in (0..self.dims.len()).rev() {
            ix[j] = rem % self.dims[j].max(1);
            rem /= self.dims[j].max(1);
        }
        ix
    }

    fn flat(&self, ix: &[usize]) -> usize {
        ix.iter().zip(&self.dims).fold(0, |acc, (i, d)| acc * d + i)
    }

    /// Whether the point `index` of the product is sampled.
    pub fn is_sampled(&self, index: usize) -> bool {
        self.axes(index)
            .iter()
            .zip(&self.samples)
            .all(|(i, s)| s.binary_search(i).is_ok())
    }

    /// The sampled corners of the point's cell (itself if it is sampled), increasing.
    pub fn corners(&self, index: usize) -> Vec<usize> {
        let ix = self.axes(index);
        let mut out: Vec<Vec<usize>> = vec![Vec::new()];
        for (i, s) in ix.iter().zip(&self.samples) {
            let choices = match s.binary_search(i) {
                Ok(_) => vec![*i],
                // i lies strictly between s[k-1] and s[k] (0 and the last index are sampled).
                Err(k) => vec![s[k.saturating_sub(1)], s[k.min(s.len() - 1)]],
            };
            out = out
                .into_iter()
                .flat_map(|pre| {
                    choices.iter().map(move |c| {
                        let mut v = pre.clone();
                        v.push(*c);
                        v
                    })
                })
                .collect();
        }
        let mut flat: Vec<usize> = out.iter().map(|c| self.flat(c)).collect();
        flat.sort_unstable();
        flat.dedup();
        flat
    }
}

/// The point `index` of the product (first key slowest).
pub fn point_at(vary: &[Vary], index: usize) -> Point {
    let mut rem = index;
    let mut values = vec![toml::Value::Boolean(false); vary.len()];
    for (j, v) in vary.iter().enumerate().rev() {
        values[j] = v.values[rem % v.values.len()].clone();
        rem /= v.values.len();
    }
    Point { index, values }
}

/// The column names of a sweep with a tolerance: varied keys, [`TOLERANCE_COLUMNS`], results
/// (without the critical `elements`, which is the chosen one), `error`.
pub fn tolerance_columns(vary: &[Vary], kinds: Kinds) -> Vec<String> {
    let mut c: Vec<String> = vary.iter().map(|v| v.key.clone()).collect();
    c.extend(TOLERANCE_COLUMNS.iter().map(|s| s.to_string()));
    if kinds.critical {
        c.extend(
            CRITICAL_COLUMNS
                .iter()
                .filter(|s| **s != "elements")
                .map(|s| s.to_string()),
        );
    }
    if kinds.path {
        c.extend(PATH_COLUMNS.iter().map(|s| s.to_string()));
    }
    c.push("error".into());
    c
}

/// How a row's choice was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum How {
    Sampled,
    Reused,
    Chosen,
}

impl How {
    fn name(self) -> &'static str {
        match self {
            How::Sampled => "sampled",
            How::Reused => "reused",
            How::Chosen => "chosen",
        }
    }
}

/// A point's choice: the chooser's answer (or why it failed) and its wall time.
type Chosen = (Result<Choice, String>, f64);

fn choose_at(base: &toml::Table, vary: &[Vary], p: &Point, tol: &Tolerance) -> Chosen {
    let t0 = Instant::now();
    let r = table_at(base, vary, p)
        .map_err(|e| e.to_string())
        .and_then(|t| {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                choose(&t, tol.tolerance, &tol.choose).map_err(|e| e.to_string())
            }))
            .unwrap_or_else(|_| Err("internal error in the chooser".into()))
        });
    (r, t0.elapsed().as_secs_f64())
}

/// The law and resolution of a choice (what "the same choice" compares).
fn choice_key(c: &Choice) -> (&'static str, Option<usize>, Option<usize>, Option<usize>) {
    (c.law, c.elements, c.order, c.thickness_elements)
}

fn opt_num(x: Option<usize>) -> Value {
    x.map_or(Value::Null, Value::from)
}

/// A row of a sweep with a tolerance (key cells included).
#[allow(clippy::too_many_arguments)]
fn tolerance_row(
    p: &Point,
    kinds: Kinds,
    how: How,
    choice: Option<&Choice>,
    model_error: Option<f64>,
    discretisation_error: Option<f64>,
    from: String,
    met: bool,
    outcome: String,
    result: Result<RunResult, RunError>,
) -> Vec<Value> {
    let mut row = key_cells(p);
    row.push(choice.map_or(Value::Null, |c| Value::from(c.law)));
    row.push(opt_num(choice.and_then(|c| c.elements)));
    row.push(opt_num(choice.and_then(|c| c.order)));
    row.push(opt_num(choice.and_then(|c| c.thickness_elements)));
    row.push(model_error.map_or(Value::Null, num));
    row.push(discretisation_error.map_or(Value::Null, num));
    row.push(Value::from(how.name()));
    row.push(Value::from(from));
    row.push(Value::Bool(met));
    row.push(Value::from(outcome));
    let mut cells = result_cells(result, kinds);
    if kinds.critical {
        cells.remove(1); // the critical `elements`: the chosen one, above
    }
    row.extend(cells);
    row
}

/// The row of a point with its own choice (sampled, or chosen because its corners disagree).
fn own_row(p: &Point, kinds: Kinds, how: How, c: &Chosen, why: &str) -> Vec<Value> {
    match &c.0 {
        Ok(ch) => tolerance_row(
            p,
            kinds,
            how,
            Some(ch),
            Some(ch.model_error),
            Some(ch.discretisation_error),
            format!("own{why}"),
            ch.met,
            ch.outcome.clone(),
            Ok(ch.result.clone()),
        ),
        Err(e) => tolerance_row(
            p,
            kinds,
            how,
            None,
            None,
            None,
            format!("own{why}"),
            false,
            "no choice made".into(),
            Err(RunError::Runtime(e.clone())),
        ),
    }
}

/// What one non-sampled point did, for the summary.
struct Done {
    row: Vec<Value>,
    how: How,
    met: bool,
    choosing: f64,
    reused: f64,
}

fn compute_unsampled(
    base: &toml::Table,
    vary: &[Vary],
    p: &Point,
    kinds: Kinds,
    tol: &Tolerance,
    corners: &[usize],
    samples: &HashMap<usize, Chosen>,
) -> Done {
    let cs: Vec<Option<&Choice>> = corners
        .iter()
        .map(|i| samples.get(i).and_then(|c| c.0.as_ref().ok()))
        .collect();
    let agree = cs.iter().all(|c| c.is_some_and(|c| c.met))
        && cs
            .windows(2)
            .all(|w| w[0].map(choice_key) == w[1].map(choice_key));
    let list = corners
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(";");
    if let (true, Some(Some(first))) = (agree, cs.first()) {
        // Reuse: the corners' law and resolution, at this point's values.
        let t0 = Instant::now();
        let run = guarded(|| {
            let t = table_at(&first.scene, vary, p).map_err(RunError::Input)?;
            SceneFile::from_table(&t).map_err(RunError::Input)?.run()
        });
        let secs = t0.elapsed().as_secs_f64();
        if let Ok(r) = run {
            let worst =
                |f: fn(&Choice) -> f64| cs.iter().flatten().map(|c| f(c)).fold(0.0f64, f64::max);
            return Done {
                row: tolerance_row(
                    p,
                    kinds,
                    How::Reused,
                    Some(first),
                    Some(worst(|c| c.model_error)),
                    Some(worst(|c| c.discretisation_error)),
                    format!("worst of sampled points {list}"),
                    true,
                    format!("ok: reused from sampled points {list} (all met T with this law and resolution); not verified at this point"),
                    Ok(r),
                ),
                how: How::Reused,
                met: true,
                choosing: 0.0,
                reused: secs,
            };
        }
        // The reused run failed here: choose this point itself.
        let c = choose_at(base, vary, p, tol);
        let met = c.0.as_ref().is_ok_and(|c| c.met);
        return Done {
            row: own_row(
                p,
                kinds,
                How::Chosen,
                &c,
                &format!(" (the choice of sampled points {list} failed here)"),
            ),
            how: How::Chosen,
            met,
            choosing: c.1,
            reused: secs,
        };
    }
    let c = choose_at(base, vary, p, tol);
    let met = c.0.as_ref().is_ok_and(|c| c.met);
    Done {
        row: own_row(
            p,
            kinds,
            How::Chosen,
            &c,
            &format!(" (sampled points {list} differ or miss T)"),
        ),
        how: How::Chosen,
        met,
        choosing: c.1,
        reused: 0.0,
    }
}

/// Runs `pts` of a sweep with a tolerance (see the rule above), calling `sink` with each full
/// row in order (columns: [`tolerance_columns`]). The sampled corners of every point's cell
/// are chosen first (in parallel), then the points in parallel chunks. `cancel` is checked
/// before every chunk: `Ok((false, _))` when it stopped early, every finished row written.
pub fn run_points_tolerance(
    base: &toml::Table,
    vary: &[Vary],
    pts: &[Point],
    kinds: Kinds,
    tol: &Tolerance,
    cancel: &AtomicBool,
    mut sink: impl FnMut(&Point, Vec<Value>) -> std::io::Result<()>,
) -> std::io::Result<(bool, ToleranceSummary)> {
    let start = Instant::now();
    let grid = Sampling::new(vary, tol.every);
    let mut summary = ToleranceSummary {
        tolerance: tol.tolerance,
        sample_every: tol.every,
        sampled: 0,
        reused: 0,
        chosen: 0,
        extra_samples: 0,
        not_met: 0,
        choosing_seconds: 0.0,
        reused_seconds: 0.0,
        wall_seconds: 0.0,
        choosing_share: 0.0,
    };
    let finish = |mut s: ToleranceSummary| {
        s.wall_seconds = start.elapsed().as_secs_f64();
        let total = s.choosing_seconds + s.reused_seconds;
        s.choosing_share = if total > 0.0 {
            s.choosing_seconds / total
        } else {
            0.0
        };
        s
    };
    // The sampled points these rows need.
    let mut needed: Vec<usize> = pts.iter().flat_map(|p| grid.corners(p.index)).collect();
    needed.sort_unstable();
    needed.dedup();
    let own: HashSet<usize> = pts.iter().map(|p| p.index).collect();
    summary.extra_samples = needed.iter().filter(|i| !own.contains(i)).count();
    let chunk = 4 * rayon::current_num_threads().max(1);
    let mut samples: HashMap<usize, Chosen> = HashMap::new();
    for c in needed.chunks(chunk) {
        if cancel.load(Ordering::SeqCst) {
            return Ok((false, finish(summary)));
        }
        let got: Vec<(usize, Chosen)> = c
            .par_iter()
            .with_max_len(1)
            .map(|&i| (i, choose_at(base, vary, &point_at(vary, i), tol)))
            .collect();
        for (i, ch) in got {
            summary.choosing_seconds += ch.1;
            samples.insert(i, ch);
        }
    }
    for c in pts.chunks(chunk) {
        if cancel.load(Ordering::SeqCst) {
            return Ok((false, finish(summary)));
        }
        let rows: Vec<Done> = c
            .par_iter()
            .with_max_len(1)
            .map(|p| {
                if grid.is_sampled(p.index) {
                    let none: Chosen = (Err("the sampled point was not computed".into()), 0.0);
                    let ch = samples.get(&p.index).unwrap_or(&none);
                    Done {
                        row: own_row(p, kinds, How::Sampled, ch, ""),
                        how: How::Sampled,
                        met: ch.0.as_ref().is_ok_and(|c| c.met),
                        choosing: 0.0,
                        reused: 0.0,
                    }
                } else {
                    let corners = grid.corners(p.index);
                    compute_unsampled(base, vary, p, kinds, tol, &corners, &samples)
                }
            })
            .collect();
        for (p, d) in c.iter().zip(rows) {
            match d.how {
                How::Sampled => summary.sampled += 1,
                How::Reused => summary.reused += 1,
                How::Chosen => summary.chosen += 1,
            }
            summary.not_met += usize::from(!d.met);
            summary.choosing_seconds += d.choosing;
            summary.reused_seconds += d.reused;
            sink(p, d.row)?;
        }
    }
    Ok((true, finish(summary)))
}

/// [`sweep`] with a tolerance: one row per point with the chosen law and its estimates
/// (columns [`tolerance_columns`]), and the summary of what choosing cost.
pub fn sweep_tolerance(
    base: &toml::Table,
    vary: &[Vary],
    tol: &Tolerance,
    cancel: &AtomicBool,
) -> Result<(SweepTable, ToleranceSummary), SceneFileError> {
    check_tolerance(vary, tol).map_err(SceneFileError::Parse)?;
    let pts = points(vary, (1, 1)).map_err(SceneFileError::Parse)?;
    if let Some(p0) = pts.first() {
        if let Err(e @ SceneFileError::UnknownKey { .. }) = scene_at(base, vary, p0) {
            return Err(e);
        }
    }
    let kinds = kinds(base, vary, &pts);
    let columns = tolerance_columns(vary, kinds);
    let mut rows = Vec::with_capacity(pts.len());
    let (complete, summary) = run_points_tolerance(base, vary, &pts, kinds, tol, cancel, |_, r| {
        rows.push(r);
        Ok(())
    })
    .map_err(|e| SceneFileError::Parse(e.to_string()))?;
    Ok((
        SweepTable {
            columns,
            rows,
            complete,
            tolerance: Some(summary.clone()),
        },
        summary,
    ))
}

/// The tolerance of a scene table (`analysis.tolerance`), if it has one.
pub fn scene_tolerance(base: &toml::Table) -> Option<f64> {
    let t = base.get("analysis")?.get("tolerance")?;
    t.as_float().or_else(|| t.as_integer().map(|i| i as f64))
}
