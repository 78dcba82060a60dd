//! Every beam law against the plane-strain strip (issue 10's table, `docs/strip.md`).
//!
//! ```text
//! cargo run --release -p softbeam-tests --example strip_table
//! ```
//!
//! Three scenes, each computed with the strip (`beam.law = "plane-strain"`, Q2 / discontinuous
//! P1, the exact problem) on three nested meshes and with every discretisable beam law on a
//! mesh fine enough that its own discretisation error is below 1e-7 (checked: the generator
//! also runs each law at half the elements and fails if the two differ by more):
//!
//! 1. the bonded cantilever under a dead transverse tip force (uniform shear traction on the
//!    free face for the strip), tip deflection `-v/L` at `F L^2/EI = 2` and `10`,
//!    `L/H = 3, 5, 10, 20`;
//! 2. the column between two frictionless platens, post-buckled in its first (sway) mode: the
//!    load `F L^2/EI` and the end shortening where the sway `|v(L) - v(0)| / L` equals the
//!    inextensible elastica's at 45 and 90 degrees of rotation of its inflection section
//!    (`2 k / K(k)`, `k = sin(alpha / 2)`), `L/H = 5, 10`;
//! 3. the column bonded to two rigid plates (one moving axially), first critical load,
//!    `L/H = 2 .. 20`.
//!
//! Strip meshes: `ny = 2, 4, 8` elements across, `nx = ny L/H` along (square elements on
//! average), geometrically graded 8:1 towards bonded faces (their corners are singular). The
//! strip's error estimate is `|Q_8 - Q_4|`, which bounds the error of `Q_8` whenever the mesh
//! converges at order 1 or better (observed: about 1.4 at bonded corners, 3.6 - 3.9 on the
//! platen slab). Where the strip's path stops before the target (the compressed corner of the
//! bonded face creases: an element inverts, theory Sec. 14), the table says where it stopped
//! on each mesh instead of giving a number.

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_incremental::{
    Discretisation, End, Load, LoadKind, Resolution, Scene, StripResolution, Support,
};
use softbeam_model::{LawKind, Support as Column};
use softbeam_scene::choose::CANDIDATE_LAWS;
use softbeam_scene::critical::{evaluate, Model};
use softbeam_scene::{RunResult, SceneFile};
use std::process::ExitCode;

/// The beam laws compared, cheapest model first: the tolerance chooser's candidates (their
/// `name()` is the scene-file name).
const LAWS: [LawKind; 6] = CANDIDATE_LAWS;

/// Strip meshes: elements across the thickness (along: `ny L/H`).
const STRIP_NY: [usize; 3] = [2, 4, 8];

/// Grading towards bonded faces (longest / shortest element along the axis).
const GRADING: f64 = 8.0;

/// Beam mesh: elements (order 3 for the shearable laws; EB-type laws use cubic Hermite).
const BEAM_ELEMENTS: usize = 128;

/// Largest accepted change between `BEAM_ELEMENTS / 2` and `BEAM_ELEMENTS` (relative). A
/// converged law changes by about 1e-8 between the two (order 3 elements, `O(h^4)`), plus the
/// 4-point interpolation along a post-buckled branch (below 1e-7 at the beams' `max_step =
/// 0.02`; at 0.1 it was 1e-5, enough to flip this test); a law past its moment-capacity fold
/// changes by 1e-3 or more. The printed percentages resolve 1e-5.
const BEAM_CHECK: f64 = 1e-5;

/// A cantilever case: `(L/H, F L^2/EI)`.
type Case = (f64, f64);

/// A scene of the table: writes its section into the string.
type SceneFn = fn(&mut String) -> Result<(), String>;

/// `println!` into a `String`.
macro_rules! out {
    ($o:expr, $($arg:tt)*) => {{
        $o.push_str(&format!($($arg)*));
        $o.push('\n');
    }};
}

/// A path scene as TOML.
fn path_toml(
    law: &str,
    s: f64,
    supports: (&str, &str),
    load: &str,
    analysis: &str,
    res: &str,
) -> String {
    format!(
        "[beam]\nlaw = \"{law}\"\nslenderness = {s:?}\n[supports]\nleft = \"{}\"\nright = \"{}\"\n\
         [[load]]\n{load}\n[analysis]\n{analysis}\n[resolution]\n{res}\n",
        supports.0, supports.1
    )
}

fn beam_res(elements: usize) -> String {
    format!("elements = {elements}\norder = 3")
}

fn strip_res(s: f64, ny: usize) -> String {
    format!(
        "elements = {}\nthickness_elements = {ny}\ngrading = {GRADING:?}",
        (ny as f64 * s).round() as usize
    )
}

/// Runs a path scene: the records, and the stop reason.
fn run_path(toml: &str) -> Result<(Vec<softbeam_scene::TraceRecord>, String), String> {
    let sf = SceneFile::from_toml(toml).map_err(|e| e.to_string())?;
    match sf.run().map_err(|e| e.to_string())? {
        RunResult::Path(p) => Ok((p.records, p.stop)),
        RunResult::Critical(_) => Err("not a path".into()),
    }
}

/// Four-point Lagrange interpolation of `ys(xs)` at `x`, on the first interval of the
/// (ordered) records that brackets `x`; `None` if no interval does.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let i = (1..xs.len()).find(|&i| (xs[i - 1] - x) * (xs[i] - x) <= 0.0)?;
    let lo = i.saturating_sub(2).min(xs.len().saturating_sub(4));
    let idx: Vec<usize> = (lo..(lo + 4).min(xs.len())).collect();
    let mut y = 0.0;
    for &j in &idx {
        let mut w = 1.0;
        for &k in &idx {
            if k != j {
                w *= (x - xs[k]) / (xs[j] - xs[k]);
            }
        }
        y += w * ys[j];
    }
    Some(y)
}

/// `|a / b - 1|` in percent, signed, 3 significant digits.
fn pct(a: f64, b: f64) -> String {
    let e = 100.0 * (a / b - 1.0);
    format!("{e:+.3}%")
}

/// A strip value on three meshes: the finest, the estimate, or where each mesh stopped.
enum StripValue {
    Converged { value: f64, error: f64 },
    Failed(String),
}

/// The largest relative estimate `|Q_8 - Q_4| / |Q_8|` of a strip value the table uses as a
/// reference: the laws' errors in it span 0.03% to 16%, so a reference less certain than 5%
/// cannot rank them; such a row gives the three meshes' values instead (the platen column at
/// L/H 5 to 90 degrees: 3.4e-1, past the elements' spurious onset on every mesh).
const STRIP_ESTIMATE_MAX: f64 = 5e-2;

impl StripValue {
    fn from_meshes(vals: &[Result<f64, String>]) -> StripValue {
        match vals {
            [_, Ok(mid), Ok(fine)] if (fine - mid).abs() <= STRIP_ESTIMATE_MAX * fine.abs() => {
                StripValue::Converged {
                    value: *fine,
                    error: (fine - mid).abs(),
                }
            }
            _ => StripValue::Failed(
                vals.iter()
                    .zip(STRIP_NY)
                    .map(|(v, ny)| match v {
                        Ok(x) => format!("ny {ny}: {x:.5}"),
                        Err(e) => format!("ny {ny}: {e}"),
                    })
                    .collect::<Vec<_>>()
                    .join("; "),
            ),
        }
    }
}

/// One law's value in a row.
enum LawCell {
    /// Converged on the beam mesh.
    Value(f64),
    /// Converged, on a branch that passed a fold (a load maximum) before this point.
    PastFold(f64),
    /// A short note instead of a value.
    Note(String),
}

/// The cells of one row: strip value and estimate, then each law's error in percent.
fn row_cells(strip: &StripValue, laws: &[LawCell]) -> String {
    match strip {
        StripValue::Converged { value, error } => {
            let mut cells = format!("{value:.6} | {:.1e}", error / value.abs());
            for l in laws {
                match l {
                    LawCell::Value(l) => cells.push_str(&format!(" | {}", pct(*l, *value))),
                    LawCell::PastFold(l) => cells.push_str(&format!(" | {} (f)", pct(*l, *value))),
                    LawCell::Note(why) => cells.push_str(&format!(" | {why}")),
                }
            }
            cells
        }
        StripValue::Failed(why) => {
            let mut cells = format!("no converged value | {why}");
            for _ in laws {
                cells.push_str(" | -");
            }
            cells
        }
    }
}

/// The law's cell from its values on `BEAM_ELEMENTS / 2` and `BEAM_ELEMENTS` elements: the
/// value where they agree to [`BEAM_CHECK`], else "mesh-dependent" (a branch past a law's
/// moment-capacity fold, theory Sec. 12).
fn check_beam(coarse: f64, fine: f64, past_fold: bool) -> LawCell {
    if (coarse / fine - 1.0).abs() > BEAM_CHECK || fine.is_nan() {
        LawCell::Note("mesh-dependent *".into())
    } else if past_fold {
        LawCell::PastFold(fine)
    } else {
        LawCell::Value(fine)
    }
}

// ---- scene 1: cantilever ----

fn cantilever_toml(law: &str, s: f64, load_ei: f64, res: &str) -> String {
    path_toml(
        law,
        s,
        ("clamped", "free"),
        "kind = \"end-force\"\nat = \"right\"\ndirection = [0.0, -1.0]",
        &format!("kind = \"path\"\nmax_load_ei = {load_ei:?}\nmax_points = 2000"),
        res,
    )
}

/// `-v/L` at `F L^2/EI = load_ei`, or where the path stopped; a path that passed a fold (a
/// law's moment-capacity fold: the rest is on a mesh-dependent kinked branch, theory Sec. 12;
/// for the strip the corner's local instability) gives no value.
fn cantilever_tip(toml: &str, load_ei: f64) -> Result<f64, String> {
    let (records, stop) = run_path(toml)?;
    if let Some(f) = records.iter().find(|r| r.special == Some("fold")) {
        return Err(format!("fold at {:.2} *", f.load_ei));
    }
    match records.last() {
        Some(r) if (r.load_ei - load_ei).abs() <= 1e-9 * load_ei => Ok(-r.tip_y),
        Some(r) => Err(format!("stops at {:.2} ({})", r.load_ei, short_stop(&stop))),
        None => Err(stop),
    }
}

fn scene1(o: &mut String) -> Result<(), String> {
    out!(
        o,
        "## 1. Bonded cantilever, dead transverse tip force: tip deflection -v/L\n"
    );
    out!(
        o,
        "| L/H | F L^2/EI | strip -v/L | strip error est. (rel.) | {} |",
        LAWS.map(LawKind::name).join(" | ")
    );
    out!(o, "|---|---|---|---|{}", "---|".repeat(LAWS.len()));
    // (L/H, F L^2/EI) -> each law's relative error, for the observed order in H/L.
    let mut errors: Vec<(Case, Vec<Option<f64>>)> = Vec::new();
    for s in [3.0, 5.0, 10.0, 20.0] {
        for load_ei in [2.0, 10.0] {
            let strip: Vec<Result<f64, String>> = STRIP_NY
                .iter()
                .map(|&ny| {
                    cantilever_tip(
                        &cantilever_toml("plane-strain", s, load_ei, &strip_res(s, ny)),
                        load_ei,
                    )
                })
                .collect();
            let strip = StripValue::from_meshes(&strip);
            let mut laws = Vec::new();
            for law in LAWS {
                let at = |n| {
                    cantilever_tip(
                        &cantilever_toml(law.name(), s, load_ei, &beam_res(n)),
                        load_ei,
                    )
                };
                laws.push(match (at(BEAM_ELEMENTS / 2), at(BEAM_ELEMENTS)) {
                    (Ok(c), Ok(f)) => check_beam(c, f, false),
                    (_, Err(why)) | (Err(why), _) => LawCell::Note(why),
                });
            }
            out!(o, "| {s} | {load_ei} | {} |", row_cells(&strip, &laws));
            if let StripValue::Converged { value, .. } = strip {
                let rel = laws
                    .iter()
                    .map(|l| match l {
                        LawCell::Value(v) => Some(v / value - 1.0),
                        _ => None,
                    })
                    .collect();
                errors.push(((s, load_ei), rel));
            }
        }
    }
    // The observed order of each law's error in H/L between L/H = 10 and 20:
    // log2(|e_10| / |e_20|) (2 for a law whose error is O((H/L)^2), 1 for O(H/L)).
    for load_ei in [2.0, 10.0] {
        let at = |s: f64| {
            errors
                .iter()
                .find(|((ss, ll), _)| *ss == s && *ll == load_ei)
                .map(|(_, e)| e.clone())
        };
        if let (Some(e10), Some(e20)) = (at(10.0), at(20.0)) {
            let cells: Vec<String> = e10
                .iter()
                .zip(&e20)
                .map(|(a, b)| match (a, b) {
                    (Some(a), Some(b)) if *a != 0.0 && *b != 0.0 => {
                        format!("{:.2}", (a.abs() / b.abs()).log2())
                    }
                    _ => "-".into(),
                })
                .collect();
            out!(
                o,
                "| order, 10 -> 20 | {load_ei} | | | {} |",
                cells.join(" | ")
            );
        }
    }
    o.push('\n');
    Ok(())
}

// ---- scene 2: platen column post-buckled ----

fn platen_toml(law: &str, s: f64, res: &str) -> String {
    path_toml(
        law,
        s,
        ("platen", "platen"),
        "kind = \"end-force\"\nat = \"right\"\ndirection = [-1.0, 0.0]",
        // The strip: steps of at most 0.1 (interpolation in the sway below 4e-6 relative at
        // L/H = 10, measured against 0.03; 0.3 gave up to 7e-5) and a point budget that passes
        // the 90-degree sway (about 40 points at L/H = 10); beams: finer steps, so the
        // interpolation stays far below BEAM_CHECK.
        &if law == "plane-strain" {
            "kind = \"post-buckling\"\nmode = 1\nmax_points = 80\nmax_step = 0.1".to_string()
        } else {
            "kind = \"post-buckling\"\nmode = 1\nmax_points = 600\nmax_step = 0.02".to_string()
        },
        res,
    )
}

/// The elastica's sway `2 k / K(k)` at rotation `alpha` of the inflection section (AGM for
/// the complete elliptic integral `K(k) = pi / (2 AGM(1, sqrt(1 - k^2)))`).
fn elastica_sway(alpha: f64) -> f64 {
    let k = (alpha / 2.0).sin();
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    let kk = std::f64::consts::PI / (2.0 * a);
    2.0 * k / kk
}

/// `(F L^2/EI, end shortening, past a fold)` at the first point of the branch where the sway
/// reaches `sway` (4-point interpolation in the sway), or how far the branch got.
fn platen_at(toml: &str, sway: f64) -> Result<(f64, f64, bool), String> {
    let (records, stop) = run_path(toml)?;
    let xs: Vec<f64> = records.iter().map(|r| r.tip_y.abs()).collect();
    let load: Vec<f64> = records.iter().map(|r| r.load_ei).collect();
    let short: Vec<f64> = records.iter().map(|r| r.end_shortening).collect();
    let first = (1..xs.len()).find(|&i| xs[i] >= sway);
    match (
        first,
        interpolate(&xs, &load, sway),
        interpolate(&xs, &short, sway),
    ) {
        (Some(i), Some(l), Some(e)) => {
            let past_fold = records[..i].iter().any(|r| r.special == Some("fold"));
            Ok((l, e, past_fold))
        }
        _ => Err(format!(
            "sway reaches {:.3} ({})",
            xs.iter().cloned().fold(0.0, f64::max),
            short_stop(&stop)
        )),
    }
}

fn scene2(o: &mut String) -> Result<(), String> {
    out!(
        o,
        "## 2. Column between frictionless platens, post-buckled (sway mode)\n"
    );
    out!(
        o,
        "Load F L^2/EI and end shortening at the sway |v(L) - v(0)|/L of the inextensible \
         elastica at rotation alpha of its inflection section (45 deg: {:.6}, 90 deg: {:.6}).\n",
        elastica_sway(std::f64::consts::FRAC_PI_4),
        elastica_sway(std::f64::consts::FRAC_PI_2)
    );
    out!(
        o,
        "| L/H | alpha | quantity | strip | strip error est. (rel.) | {} |",
        LAWS.map(LawKind::name).join(" | ")
    );
    out!(o, "|---|---|---|---|---|{}", "---|".repeat(LAWS.len()));
    for s in [5.0, 10.0] {
        for deg in [45.0_f64, 90.0] {
            let sway = elastica_sway(deg.to_radians());
            // A strip branch past a fold before the target is marked (f); whether the value
            // converges is what the mesh ladder's estimate says.
            let strip: Vec<Result<(f64, f64, bool), String>> = STRIP_NY
                .iter()
                .map(|&ny| platen_at(&platen_toml("plane-strain", s, &strip_res(s, ny)), sway))
                .collect();
            let strip_folded = strip.iter().any(|r| matches!(r, Ok((_, _, true))));
            let mut laws = Vec::new();
            for law in LAWS {
                let at = |n| platen_at(&platen_toml(law.name(), s, &beam_res(n)), sway);
                laws.push((at(BEAM_ELEMENTS / 2), at(BEAM_ELEMENTS)));
            }
            for (q, name) in [(0usize, "F L^2/EI"), (1, "end shortening")] {
                let pick = |v: &(f64, f64, bool)| if q == 0 { v.0 } else { v.1 };
                let lv: Vec<LawCell> = laws
                    .iter()
                    .map(|(c, f)| match (c, f) {
                        (Ok(c), Ok(f)) => check_beam(pick(c), pick(f), f.2),
                        (_, Err(why)) | (Err(why), _) => LawCell::Note(why.clone()),
                    })
                    .collect();
                let sv: Vec<Result<f64, String>> = strip
                    .iter()
                    .map(|r| r.as_ref().map(pick).map_err(Clone::clone))
                    .collect();
                let mark = if strip_folded { " (f)" } else { "" };
                out!(
                    o,
                    "| {s} | {deg}{mark} | {name} | {} |",
                    row_cells(&StripValue::from_meshes(&sv), &lv)
                );
            }
        }
    }
    o.push('\n');
    Ok(())
}

// ---- scene 3: bonded column, critical load ----

/// The strip column bonded to two plates, the one at `X = L` moving axially: the first
/// critical load `P / (mu B H)`.
fn bonded_critical(s: f64, ny: usize) -> Result<f64, String> {
    let scene = Scene {
        law: LawKind::TimoshenkoExact,
        slenderness: s,
        left: Support::Clamped,
        right: Support::Clamped,
        loads: vec![Load::scaled(LoadKind::EndForce {
            end: End::Right,
            force: [-1.0, 0.0],
        })],
        resolution: Resolution {
            elements: (ny as f64 * s).round() as usize,
            order: 2,
        },
    };
    let d = Discretisation::plane_strain(
        &scene,
        StripResolution {
            thickness_elements: ny,
            grading: GRADING,
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())?;
    match critical_points(&d, 1, &CriticalOptions::default()) {
        Ok(r) => r
            .points
            .first()
            .map(|c| c.p)
            .ok_or_else(|| "none found".into()),
        Err(e) => Err(short_reason(&e.to_string())),
    }
}

/// A stop reason in a table cell, shortened: "no continuous step" for the step-continuity
/// stop, "max. points" for the point budget.
fn short_stop(stop: &str) -> String {
    if stop.contains("reversed in one step") {
        "no continuous step".into()
    } else if stop.contains("maximum number of points") {
        "max. points".into()
    } else {
        stop.to_string()
    }
}

/// A solver failure in a table cell: an element inverting on the fundamental path (at the
/// compressed corner of a bonded face, X/L ~ 0) as such, anything else up to its last-state
/// note.
fn short_reason(e: &str) -> String {
    let e = e.split(" (last converged").next().unwrap_or(e);
    if e.contains("an element of the strip inverts") {
        if let Some(p) = e
            .split("at p = ")
            .nth(1)
            .and_then(|r| r.split(':').next())
            .and_then(|p| p.trim().parse::<f64>().ok())
        {
            let x = e
                .split("X/L = ")
                .nth(1)
                .and_then(|r| r.split_whitespace().next())
                .unwrap_or("?");
            return format!("an element at X/L = {x} inverts at p = {p:.4}");
        }
    }
    e.to_string()
}

fn scene3(o: &mut String) -> Result<(), String> {
    out!(
        o,
        "## 3. Column bonded to two rigid plates: first critical load P/(mu B H)\n"
    );
    out!(
        o,
        "| L/H | strip | strip error est. (rel.) | {} | slab, sliding clamps |",
        LAWS.map(LawKind::name).join(" | ")
    );
    out!(o, "|---|---|---|{}---|", "---|".repeat(LAWS.len()));
    for s in [2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 20.0] {
        let strip: Vec<Result<f64, String>> =
            STRIP_NY.iter().map(|&ny| bonded_critical(s, ny)).collect();
        let strip = StripValue::from_meshes(&strip);
        let slab = evaluate(Model::Slab, Column::Clamped, s, 1).critical_load;
        let mut cells = match &strip {
            StripValue::Converged { value, error } => {
                format!("{value:.6} | {:.1e}", error / value.abs())
            }
            StripValue::Failed(why) => format!("no converged value | {why}"),
        };
        // A closed-form load: its error against the strip, or itself where the strip has none.
        let cell = |load: Option<f64>| match (load, &strip) {
            (Some(p), StripValue::Converged { value, .. }) => format!(" | {}", pct(p, *value)),
            (Some(p), StripValue::Failed(_)) => format!(" | {p:.5}"),
            (None, _) => " | none".to_string(),
        };
        for law in LAWS {
            cells.push_str(&cell(
                evaluate(Model::Law(law), Column::Clamped, s, 1).critical_load,
            ));
        }
        cells.push_str(&cell(slab));
        out!(o, "| {s} | {cells} |");
    }
    o.push('\n');
    Ok(())
}

fn main() -> ExitCode {
    // Optional arguments `1`, `2`, `3`: only those scenes (default: all). The scenes run in
    // parallel (one thread each; the machine's cores), their text printed in order.
    let only: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "Law columns: the law's error against the strip's finest mesh, (law - strip) / strip.\n"
    );
    let scenes: [(&str, SceneFn); 3] = [("1", scene1), ("2", scene2), ("3", scene3)];
    let results: Vec<Result<String, String>> = std::thread::scope(|sc| {
        let handles: Vec<_> = scenes
            .iter()
            .filter(|(name, _)| only.is_empty() || only.iter().any(|o| o == name))
            .map(|(_, scene)| {
                sc.spawn(move || {
                    let mut o = String::new();
                    scene(&mut o).map(|()| o)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| Err("a scene panicked".into())))
            .collect()
    });
    for r in results {
        match r {
            Ok(text) => print!("{text}"),
            Err(e) => {
                eprintln!("strip_table: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
