//! The `--tolerance` chooser: the cheapest law and resolution whose estimated total error on a
//! scene's reported quantities is at most a relative tolerance `T`.
//!
//! The chooser works on a scene as a TOML table, like a sweep: it runs variants of the scene
//! with `beam.law`, `resolution.elements` and `resolution.order` (and, for a closed-form column's
//! critical load, `analysis.method`) set, and compares their results. It does not depend on the
//! command line's output code. Paths are compared at their own points (interpolated), so a path
//! scene without `analysis.max_step` is chosen on a default trace's smooth steps
//! (`crate::run::SMOOTH_ROTATION_STEP`): with the library's coarser steps the interpolation
//! error alone (~1e-4 on the bonded cantilever at L/H = 20) kept the strip ladder from
//! converging (`docs/tolerance.md`).
//!
//! # The rule
//!
//! `T` is split evenly: the **model error** (the chosen law, converged, against the reference)
//! must be at most `T / 2`, and the **discretisation error** (the chosen resolution against the
//! same law converged) at most `T / 2`; by the triangle inequality the total error is then at
//! most `T`. Among the (law, elements, order) meeting both halves the one with the fewest
//! unknowns is chosen (ties: the cheaper law of [`CANDIDATE_LAWS`], then the lower order). A
//! closed form costs nothing and has no discretisation error: on a closed-form column with
//! `analysis.method = "analytic"` (the default there) the candidates are the laws' closed forms
//! and the cheapest law whose closed form meets `T` is chosen. Splitting guarantees the bound
//! but forgoes lucky cancellations of model and discretisation error.
//!
//! # The error measure
//!
//! - critical loads: `max_n |P_n / P_n,ref - 1|` over the reported modes;
//! - paths (`analysis.kind = "path"`): each of `tip_x, tip_y, tip_rotation, mid_deflection,
//!   end_shortening` as a function of the load `p`, interpolated (local cubic through the four
//!   nearest points) at the reference's loads over the common load range, the worst point over
//!   the path, divided by the largest `|value|` of that quantity on the reference path
//!   (quantities identically zero on the reference, e.g. `tip_y` of a column on a roller, are
//!   skipped); the worst quantity;
//! - post-buckling: the same with the parameter `|tip_rotation|` (monotone along the branch,
//!   the monitor of `max_end_rotation`) and the quantities `load, tip_x, tip_y, mid_deflection,
//!   end_shortening` in absolute value (the branch's sign can differ between meshes); with
//!   `max_end_deflection` (a column between platens, whose end rotations are held at 0) the
//!   parameter is its monitor `|tip_y|` (the sway) and the quantities `load, tip_x,
//!   tip_rotation, mid_deflection, end_shortening`. Paths are compared over the same parameter
//!   range, so a post-buckling scene is choosable only with the bound on its parameter (the
//!   rotation or the deflection bound, reached exactly by the continuation).
//!
//! # Discretisation error (a posteriori)
//!
//! For a law and order, the elements double along a ladder `min_elements, 2 min_elements, ...,
//! max_elements`. At level `h` the error of `Q_h` is estimated by Richardson extrapolation from
//! `Q_h, Q_{h/2}, Q_{h/4}`: the observed order `r_obs = log2(|Q_h - Q_{h/2}| / |Q_{h/2} -
//! Q_{h/4}|)`, the order used `r = min(r_obs, r_nominal)` (the smaller order gives the larger,
//! safer estimate), `e_h = |Q_h - Q_{h/2}| 2^r / (2^r - 1)`. Nominal orders: critical loads
//! `O(h^2p)` for Lagrange elements of degree `p`, `O(h^4)` for the cubic Hermite elements of the
//! unshearable laws; paths `O(h^(p+1))` and `O(h^4)`. A level whose observed order is below 1
//! (not in the asymptotic range) is never accepted unless `|Q_h - Q_{h/2}|` is at round-off
//! (`1e-11`). So a resolution is only chosen if two finer ones exist on the ladder.
//!
//! # Model error
//!
//! Against the reference, in this order: (1) the exact slab's closed form where it is exact:
//! the critical loads of the closed-form pinned column (`pinned` + axial `sliding`, whose
//! reference is the slab between platens, theory Sec. 9.3) and of the platen column
//! (`platen` at both ends, one scaled axial compressive end force: the slab is the exact
//! strip between platens for every mode, theory Sec. 9.2 and 14; the beam laws' platen column
//! buckles in its sway mode at the pinned load `k L = n pi`); (2) the
//! plane-strain strip (`beam.law = "plane-strain"`) on the levels `2s x 2`, `4s x 4`,
//! `8s x 8` Q2 elements (`s = ceil(L/H)`, graded [`STRIP_GRADING`]:1 towards bonded faces), the finest being the reference with its own error
//! estimated from the two finer levels as above (nominal order 2: the corners of bonded faces
//! are singular); a strip whose observed order is below 1 is mesh-dependent: the choice is
//! then made against the placeholder and reported as NOT verified (never as met), and so is
//! a choice where the strip takes the scene but its solver fails;
//! (3) only where the strip cannot take the scene (e.g. a `sliding` support, `L/H` beyond
//! its range [`softbeam_incremental::strip::SLENDERNESS_RANGE`], or a reference level too
//! large for its banded solver: bad input at that level, not a solver failure),
//! [`PLACEHOLDER_REFERENCE`], the richest beam law converged on its ladder, labelled
//! `PLACEHOLDER` in the answer with the strip's reason. A law's model error is the upper
//! estimate `|Q_h - Q_ref| + e_h + e_ref` at the cheapest level that decides it (`<= T/2`: the
//! law qualifies; `|Q_h - Q_ref| - e_h - e_ref > T/2`: it does not) or, if none decides it,
//! at the finest level (the law does not qualify).
//!
//! Where no beam law qualifies and the strip is the reference, the strip is the answer (model
//! error 0: it is the exact problem) at its cheapest level whose error estimate is within
//! `T/2`; if even its finest level is not, the tolerance is reported as not met. On the platen
//! column's critical load (reference: the closed form, which is exact for the strip) the strip
//! is likewise the answer where no beam law qualifies, at its cheapest level within `T/2` of
//! the closed form (its discretisation error, known exactly there), among the Q2 levels
//! (`2s x 2`, `4s x 4`, `8s x 8`) and Q4 levels of elements about four times as long as thick
//! (`m x 2`, `2m x 4`, `4m x 8`, `m = ceil(s / 2)`), cheapest first ([`platen_strip_levels`]).
//!
//! If no candidate meets both halves, the outcome says so and the result of the richest law at
//! the finest resolution is returned with its estimates; the tolerance is then reported as not
//! met.

use crate::run::{RunError, RunResult, TraceRecord};
use crate::scene_file::SceneFile;
use softbeam_incremental::Discretisation;
use softbeam_model::slab::slab_critical;
use softbeam_model::LawKind;
use std::collections::HashMap;
use std::time::Instant;
use thiserror::Error;

/// The discretisable laws, from the cheapest model to the richest (the tie-break order).
pub const CANDIDATE_LAWS: [LawKind; 6] = [
    LawKind::LinearUnshearable,
    LawKind::Linear,
    LawKind::EulerBernoulli,
    LawKind::Timoshenko,
    LawKind::TimoshenkoExact,
    LawKind::Consistent,
];

/// The reference where neither an exact closed form nor the plane-strain strip applies.
pub const PLACEHOLDER_REFERENCE: LawKind = LawKind::TimoshenkoExact;

/// Grading of the strip's reference meshes towards bonded faces (longest / shortest element;
/// the corners of a bonded face are singular). The meshes of `docs/strip.md`; no effect on a
/// strip without a bonded face.
pub const STRIP_GRADING: f64 = softbeam_incremental::strip_problem::REFERENCE_GRADING;

/// A change below this relative size is round-off (the critical-load search converges to a few
/// eps; continuation to its Newton tolerance).
const ROUND_OFF: f64 = 1e-11;

/// What the chooser may use.
#[derive(Debug, Clone, PartialEq)]
pub struct ChooseOptions {
    /// Candidate laws (order of [`CANDIDATE_LAWS`] is used for ties).
    pub laws: Vec<LawKind>,
    /// Candidate Lagrange degrees of the shearable laws.
    pub orders: Vec<usize>,
    /// Coarsest number of elements.
    pub min_elements: usize,
    /// Finest number of elements (the ladder doubles from `min_elements` up to this).
    pub max_elements: usize,
    /// Use the plane-strain strip as the reference (and as the answer where no beam law
    /// meets `T`) on scenes it can take; `false`: the labelled placeholder reference.
    pub strip: bool,
}

impl Default for ChooseOptions {
    /// All candidate laws, orders 1 to 4, elements 2 to 256, the strip as the reference.
    fn default() -> Self {
        ChooseOptions {
            laws: CANDIDATE_LAWS.to_vec(),
            orders: vec![1, 2, 3, 4],
            min_elements: 2,
            max_elements: 256,
            strip: true,
        }
    }
}

/// Why the chooser could not run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChooseError {
    /// The tolerance is not a finite number in `(0, 1)`.
    #[error("invalid tolerance {0}: must be finite and in (0, 1) (relative, e.g. 1e-3)")]
    Tolerance(f64),
    /// The scene itself is invalid, or its reference could not be computed.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// The chooser's answer (serialised without the result, which is serialised on its own).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Choice {
    /// The tolerance `T`.
    pub tolerance: f64,
    /// `true` when both halves of `T` are met (see the module documentation).
    pub met: bool,
    /// Chosen law.
    pub law: &'static str,
    /// Chosen elements (`None`: a closed form).
    pub elements: Option<usize>,
    /// Chosen Lagrange order (`None`: a closed form, or the cubic Hermite elements of an
    /// unshearable law, which have no order to choose).
    pub order: Option<usize>,
    /// Plane-strain strip only: elements across the thickness (of degree [`Self::order`]).
    pub thickness_elements: Option<usize>,
    /// Unknowns of the chosen discretisation (0 for a closed form).
    pub unknowns: usize,
    /// Upper estimate of the model error (relative, see the module documentation).
    pub model_error: f64,
    /// Estimate of the discretisation error (relative; 0 for a closed form).
    pub discretisation_error: f64,
    /// What the model error is measured against.
    pub reference: String,
    /// The rule, one line.
    pub rule: &'static str,
    /// `ok`, or why the tolerance is not met.
    pub outcome: String,
    /// The chosen run's result.
    #[serde(skip)]
    pub result: RunResult,
    /// The scene as chosen: the input scene with the chosen `beam.law`, `[resolution]` and
    /// (critical scenes) `analysis.method`, `analysis.tolerance` removed. Running it gives
    /// [`Choice::result`] again; a sweep runs it at the points where it reuses the choice.
    #[serde(skip)]
    pub scene: toml::Table,
    /// Each candidate law's model-error estimate (upper estimate at the level that decided
    /// it; `None` where no level of the ladder could estimate it).
    pub law_errors: Vec<(&'static str, Option<f64>)>,
    /// Runs made while choosing.
    pub runs: usize,
    /// Wall time of choosing, all runs included (s).
    pub seconds: f64,
}

/// The rule of the module documentation, one line.
pub const RULE: &str = "T split evenly: model error <= T/2 (law converged vs reference) and \
discretisation error <= T/2 (Richardson, observed order); fewest unknowns";

/// The reported quantities of one run.
#[derive(Debug, Clone, PartialEq)]
enum Quantities {
    /// Critical loads `p` of the reported modes.
    Critical(Vec<f64>),
    /// A path: parameter and the compared values at each point.
    Path {
        param: Vec<f64>,
        values: Vec<Vec<f64>>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Critical,
    Path,
    /// Post-buckling, parameter `|tip_rotation|`.
    PostBuckling,
    /// Post-buckling with `max_end_deflection`: parameter `|tip_y|`.
    PostBucklingSway,
}

fn quantities(r: &RunResult, kind: Kind) -> Option<Quantities> {
    match r {
        RunResult::Critical(c) => {
            if c.points.is_empty() {
                return None;
            }
            Some(Quantities::Critical(
                c.points.iter().map(|p| p.load).collect(),
            ))
        }
        RunResult::Path(p) => {
            let recs: &[TraceRecord] = &p.records;
            let (param, values): (Vec<f64>, Vec<Vec<f64>>) = if kind == Kind::PostBucklingSway {
                recs.iter()
                    .map(|r| {
                        (
                            r.tip_y.abs(),
                            vec![
                                r.load.abs(),
                                r.tip_x.abs(),
                                r.tip_rotation.abs(),
                                r.mid_deflection.abs(),
                                r.end_shortening.abs(),
                            ],
                        )
                    })
                    .unzip()
            } else if kind == Kind::PostBuckling {
                recs.iter()
                    .map(|r| {
                        (
                            r.tip_rotation.abs(),
                            vec![
                                r.load.abs(),
                                r.tip_x.abs(),
                                r.tip_y.abs(),
                                r.mid_deflection.abs(),
                                r.end_shortening.abs(),
                            ],
                        )
                    })
                    .unzip()
            } else {
                recs.iter()
                    .map(|r| {
                        (
                            r.load,
                            vec![
                                r.tip_x,
                                r.tip_y,
                                r.tip_rotation,
                                r.mid_deflection,
                                r.end_shortening,
                            ],
                        )
                    })
                    .unzip()
            };
            // Keep the monotone prefix of the parameter (interpolation needs it).
            let mut n = 1;
            while n < param.len() && param[n] > param[n - 1] {
                n += 1;
            }
            if n < 2 {
                return None;
            }
            Some(Quantities::Path {
                param: param[..n].to_vec(),
                values: values[..n].to_vec(),
            })
        }
    }
}

/// Local cubic Lagrange interpolation of `ys(xs)` at `x` through the four nearest points
/// (`xs` strictly increasing, `x` within their range).
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let i = xs.partition_point(|&v| v < x).clamp(1, n - 1);
    let lo = i.saturating_sub(2).min(n.saturating_sub(4));
    let hi = (lo + 4).min(n);
    let mut s = 0.0;
    for j in lo..hi {
        let mut w = 1.0;
        for k in lo..hi {
            if k != j {
                w *= (x - xs[k]) / (xs[j] - xs[k]);
            }
        }
        s += w * ys[j];
    }
    s
}

/// The relative distance of `a` from the reference `b` (module documentation). Infinite when
/// they cannot be compared (different mode counts, a path that stops short of the other).
fn distance(a: &Quantities, b: &Quantities) -> f64 {
    match (a, b) {
        (Quantities::Critical(a), Quantities::Critical(b)) => {
            if a.len() != b.len() {
                return f64::INFINITY;
            }
            a.iter()
                .zip(b)
                .map(|(x, y)| (x / y - 1.0).abs())
                .fold(0.0, f64::max)
        }
        (
            Quantities::Path {
                param: pa,
                values: va,
            },
            Quantities::Path {
                param: pb,
                values: vb,
            },
        ) => {
            let (Some(&a_end), Some(&b_end)) = (pa.last(), pb.last()) else {
                return f64::INFINITY;
            };
            let lo = pa[0].max(pb[0]);
            let hi = a_end.min(b_end);
            let span = b_end - pb[0];
            // Both paths must cover the same range (to a relative 1e-6 of it).
            if (a_end - b_end).abs() > 1e-6 * span.abs().max(1e-300)
                || (pa[0] - pb[0]).abs() > 1e-6 * span.abs().max(1e-300)
            {
                return f64::INFINITY;
            }
            let nq = vb.first().map_or(0, Vec::len);
            let mut worst = 0.0f64;
            for q in 0..nq {
                let yb: Vec<f64> = vb.iter().map(|v| v[q]).collect();
                let ya: Vec<f64> = va.iter().map(|v| v[q]).collect();
                let scale = yb.iter().fold(0.0f64, |m, y| m.max(y.abs()));
                if scale < 1e-12 {
                    continue;
                }
                for (x, y) in pb.iter().zip(&yb) {
                    if *x < lo || *x > hi {
                        continue;
                    }
                    let d = (interpolate(pa, &ya, *x) - y).abs() / scale;
                    worst = worst.max(if d.is_finite() { d } else { f64::INFINITY });
                }
            }
            worst
        }
        _ => f64::INFINITY,
    }
}

/// One run, cached.
#[derive(Debug, Clone)]
struct Sample {
    result: RunResult,
    q: Quantities,
    unknowns: usize,
}

/// A variant: `None` elements = the closed form.
type Key = (LawKind, Option<(usize, usize)>);

struct Runner<'a> {
    base: &'a toml::Table,
    kind: Kind,
    cache: HashMap<Key, Option<Sample>>,
    runs: usize,
}

fn set(table: &mut toml::Table, section: &str, key: &str, value: toml::Value) {
    let entry = table
        .entry(section.to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let toml::Value::Table(t) = entry {
        t.insert(key.to_string(), value);
    }
}

impl Runner<'_> {
    fn variant(&self, key: Key) -> toml::Table {
        let mut t = self.base.clone();
        if let Some(toml::Value::Table(a)) = t.get_mut("analysis") {
            a.remove("tolerance");
        }
        set(
            &mut t,
            "beam",
            "law",
            toml::Value::String(key.0.name().into()),
        );
        match key.1 {
            Some((n, p)) => {
                set(
                    &mut t,
                    "resolution",
                    "elements",
                    toml::Value::Integer(n as i64),
                );
                set(
                    &mut t,
                    "resolution",
                    "order",
                    toml::Value::Integer(p as i64),
                );
                if self.kind == Kind::Critical {
                    set(
                        &mut t,
                        "analysis",
                        "method",
                        toml::Value::String("discrete".into()),
                    );
                }
            }
            None => {
                set(
                    &mut t,
                    "analysis",
                    "method",
                    toml::Value::String("analytic".into()),
                );
                t.remove("resolution");
            }
        }
        t
    }

    /// Runs a variant (cached); `None` if it fails or reports nothing comparable.
    fn get(&mut self, key: Key) -> Option<Sample> {
        if let Some(s) = self.cache.get(&key) {
            return s.clone();
        }
        self.runs += 1;
        let sample = SceneFile::from_table(&self.variant(key))
            .ok()
            .and_then(|sf| {
                let unknowns = match key.1 {
                    None => 0,
                    Some(_) => {
                        let plan = sf.plan().ok()?;
                        Discretisation::new(plan.scene.as_ref()?).ok()?.ndof()
                    }
                };
                let result = sf.run().ok()?;
                let q = quantities(&result, self.kind)?;
                Some(Sample {
                    result,
                    q,
                    unknowns,
                })
            });
        self.cache.insert(key, sample.clone());
        sample
    }

    /// The scene of the plane-strain strip at `nx x ny` elements of degree `order`.
    fn strip_variant(&self, nx: usize, ny: usize, order: usize) -> toml::Table {
        let mut t = self.variant((LawKind::TimoshenkoExact, Some((nx, order))));
        // The reference levels are Q2 meshes (REFERENCE_LEVELS): the scene's element family,
        // like its resolution, is the chooser's.
        if let Some(toml::Value::Table(r)) = t.get_mut("resolution") {
            r.remove("strip_element");
        }
        set(
            &mut t,
            "beam",
            "law",
            toml::Value::String("plane-strain".into()),
        );
        set(
            &mut t,
            "resolution",
            "thickness_elements",
            toml::Value::Integer(ny as i64),
        );
        set(
            &mut t,
            "resolution",
            "grading",
            toml::Value::Float(STRIP_GRADING),
        );
        t
    }

    /// The plane-strain strip at `nx x ny` elements of degree `order`: `Err` with the reason if
    /// it fails.
    fn strip(&mut self, nx: usize, ny: usize, order: usize) -> Result<Sample, String> {
        self.runs += 1;
        let t = self.strip_variant(nx, ny, order);
        let sf = SceneFile::from_table(&t).map_err(|e| e.to_string())?;
        let plan = sf.plan().map_err(|e| e.to_string())?;
        // The strip's own unknowns (displacement, plate and pressure dofs), not a beam's.
        let unknowns = match (plan.scene.as_ref(), plan.strip) {
            (Some(sc), Some(res)) => Discretisation::plane_strain(sc, res)
                .ok()
                .map_or(0, |d| d.ndof()),
            _ => 0,
        };
        // A failure past validation is marked: the strip takes the scene but did not solve it.
        // A refusal at run time (bad input, e.g. a level too large for the banded solver) is
        // not: the strip cannot take the scene at that level, so the placeholder applies.
        let result = plan.run().map_err(|e| match e {
            RunError::Input(_) => format!("cannot take this level: {e}"),
            _ => format!("SOLVER: {e}"),
        })?;
        let q = quantities(&result, self.kind).ok_or("SOLVER: nothing comparable reported")?;
        Ok(Sample {
            result,
            q,
            unknowns,
        })
    }

    /// Unknowns of a variant without running it.
    fn unknowns(&self, law: LawKind, n: usize, p: usize) -> Option<usize> {
        let sf = SceneFile::from_table(&self.variant((law, Some((n, p))))).ok()?;
        let plan = sf.plan().ok()?;
        Some(Discretisation::new(plan.scene.as_ref()?).ok()?.ndof())
    }
}

/// Where the slab's closed form is the exact reference of a critical scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ExactCase {
    /// The closed-form pinned column (`pinned` + axial `sliding`): its reference is the slab
    /// between platens (theory Sec. 9.3).
    Pinned,
    /// The platen column (`platen` + `platen`): the slab between platens is the exact answer
    /// for every mode (theory Sec. 9.2, 14), and the beam laws' platen column buckles in the
    /// sway mode at the pinned load (`k L = n pi`).
    Platen,
}

/// The strip meshes tried, cheapest first, for the platen column's critical load when no
/// beam law meets the tolerance (the closed form is exact there, so each level's error is
/// known): the reference ladder's Q2 levels `(2s, 2), (4s, 4), (8s, 8)` and Q4 levels
/// `(m, 2), (2m, 4), (4m, 8)`, `m = ceil(s / 2)`, `s = ceil(L/H)`, whose elements are about
/// four times as long as thick (their spurious onset, strain 0.275 at aspect 4, lies past
/// the platen column's first critical strains for `L/H >= 3`), ordered by unknowns
/// `2 (k nx + 1)(k ny + 1) + k (k + 1) / 2 nx ny` (ties: Q2 first). Q4 converges as `h^8`
/// on the slab (docs/slab.md), so where Q2 needs its finest level Q4 meets the tolerance on a
/// coarse one.
pub fn platen_strip_levels(slenderness: f64) -> Vec<(usize, usize, usize)> {
    use softbeam_incremental::strip_problem::{reference_levels, reference_scale};
    let q2 = reference_levels(slenderness);
    let m = reference_scale(slenderness).div_ceil(2);
    let mut levels: Vec<(usize, usize, usize)> = q2.iter().map(|&(nx, ny)| (nx, ny, 2)).collect();
    levels.extend([(m, 2, 4), (2 * m, 4, 4), (4 * m, 8, 4)]);
    let unknowns = |&(nx, ny, k): &(usize, usize, usize)| {
        2 * (k * nx + 1) * (k * ny + 1) + k * (k + 1) / 2 * nx * ny
    };
    levels.sort_by_key(|l| (unknowns(l), l.2));
    levels
}

/// The platen column's load scale (`P = scale p`): supports `platen` at both ends and one
/// scaled (not fixed) axial compressive end force, at either end. `None` for any other scene.
fn platen_column(plan: &crate::scene_file::Plan) -> Option<f64> {
    use softbeam_incremental::{End, LoadKind, Support};
    let sc = plan.scene.as_ref()?;
    if !(matches!(sc.left, Support::Platen) && matches!(sc.right, Support::Platen)) {
        return None;
    }
    let [load] = sc.loads.as_slice() else {
        return None;
    };
    let LoadKind::EndForce { end, force } = load.kind else {
        return None;
    };
    if load.fixed || force[1] != 0.0 {
        return None;
    }
    match end {
        End::Right if force[0] < 0.0 => Some(-force[0]),
        End::Left if force[0] > 0.0 => Some(force[0]),
        _ => None,
    }
}

/// Richardson estimate of the error of level `k` from levels `k, k+1, k+2` (module docs).
fn richardson(q0: &Quantities, q1: &Quantities, q2: &Quantities, nominal: f64) -> f64 {
    let d01 = distance(q0, q1);
    let d12 = distance(q1, q2);
    if !d01.is_finite() || !d12.is_finite() {
        return f64::INFINITY;
    }
    if d01 <= ROUND_OFF {
        return d01 + ROUND_OFF;
    }
    let r_obs = if d12 > 0.0 {
        (d01 / d12).log2()
    } else {
        nominal
    };
    if r_obs.is_nan() || r_obs < 1.0 {
        return f64::INFINITY;
    }
    let r = r_obs.min(nominal);
    let f = 2f64.powf(r);
    d01 * f / (f - 1.0)
}

/// Chooses the cheapest law and resolution for the scene `base` (a scene file as a table)
/// meeting the relative tolerance `tolerance` (module documentation).
pub fn choose(
    base: &toml::Table,
    tolerance: f64,
    opts: &ChooseOptions,
) -> Result<Choice, ChooseError> {
    let start = Instant::now();
    // The scene first (its errors name the key, `analysis.tolerance` included).
    let sf = SceneFile::from_table(base).map_err(RunError::from)?;
    let plan = sf.plan().map_err(RunError::from)?;
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(ChooseError::Tolerance(tolerance));
    }
    let kind = match &plan.analysis {
        crate::scene_file::AnalysisPlan::Critical { .. } => Kind::Critical,
        crate::scene_file::AnalysisPlan::Path { .. } => Kind::Path,
        crate::scene_file::AnalysisPlan::PostBuckling {
            max_end_deflection: Some(_),
            ..
        } => Kind::PostBucklingSway,
        crate::scene_file::AnalysisPlan::PostBuckling { .. } => Kind::PostBuckling,
    };
    let analytic = matches!(
        plan.analysis,
        crate::scene_file::AnalysisPlan::Critical {
            method: crate::scene_file::Method::Analytic,
            ..
        }
    );
    let mut runner = Runner {
        base,
        kind,
        cache: HashMap::new(),
        runs: 0,
    };
    let half = 0.5 * tolerance;
    let ladder: Vec<usize> = std::iter::successors(Some(opts.min_elements.max(1)), |n| {
        Some(n * 2).filter(|m| *m <= opts.max_elements)
    })
    .collect();
    let laws: Vec<LawKind> = CANDIDATE_LAWS
        .iter()
        .copied()
        .filter(|l| opts.laws.contains(l))
        .collect();
    let hermite = |runner: &Runner, law: LawKind| -> bool {
        let n = ladder[0];
        runner.unknowns(law, n, 1) == runner.unknowns(law, n, 2)
    };
    let nominal = |herm: bool, p: usize| -> f64 {
        match (herm, kind) {
            (true, _) => 4.0,
            (false, Kind::Critical) => 2.0 * p as f64,
            (false, _) => p as f64 + 1.0,
        }
    };

    // The reference.
    let exact_scale = match (kind, plan.column) {
        (Kind::Critical, Some((softbeam_incremental::ColumnSupports::Pinned, scale))) => {
            Some((scale, ExactCase::Pinned))
        }
        (Kind::Critical, _) => platen_column(&plan).map(|scale| (scale, ExactCase::Platen)),
        _ => None,
    };
    let exact_ref = match exact_scale {
        Some((scale, _)) => {
            let (mode, count) = match plan.analysis {
                crate::scene_file::AnalysisPlan::Critical { mode, count, .. } => (mode, count),
                _ => (1, 1),
            };
            let loads: Option<Vec<f64>> = (mode..mode + count)
                .map(|n| {
                    slab_critical(softbeam_model::Support::Pinned, plan.slenderness, n)
                        .ok()
                        .map(|c| c.load / scale)
                        .filter(|p| p.is_finite())
                })
                .collect();
            loads.map(Quantities::Critical)
        }
        _ => None,
    };
    // Each (law, order) ladder's levels with their Richardson estimates.
    let mut estimates: HashMap<(LawKind, usize, usize), f64> = HashMap::new();
    let estimate = |runner: &mut Runner,
                    estimates: &mut HashMap<(LawKind, usize, usize), f64>,
                    law: LawKind,
                    p: usize,
                    k: usize,
                    herm: bool|
     -> Option<f64> {
        if let Some(e) = estimates.get(&(law, p, ladder[k])) {
            return Some(*e);
        }
        if k + 2 >= ladder.len() {
            return None;
        }
        let q0 = runner.get((law, Some((ladder[k], p))))?.q;
        let q1 = runner.get((law, Some((ladder[k + 1], p))))?.q;
        let q2 = runner.get((law, Some((ladder[k + 2], p))))?.q;
        let e = richardson(&q0, &q1, &q2, nominal(herm, p));
        estimates.insert((law, p, ladder[k]), e);
        Some(e)
    };
    let orders_of = |herm: bool| -> Vec<usize> {
        if herm {
            opts.orders.iter().copied().take(1).collect()
        } else {
            let mut o = opts.orders.clone();
            o.sort_unstable();
            o.dedup();
            o
        }
    };

    // The strip: levels (2s, 2), (4s, 4), (8s, 8) Q2 elements (s = L/H rounded up), the
    // finest is the reference; its error from the two finer levels (nominal order 2: the
    // corners of bonded faces are singular).
    let strip_levels = softbeam_incremental::strip_problem::reference_levels(plan.slenderness);
    let mut strip_note = String::from("was not used (options)");
    let mut mesh_dependent = false;
    let mut strip_samples: Vec<Sample> = Vec::new();
    let mut strip_ref: Option<(Quantities, f64, [f64; 3])> = None;
    let (strip_lo, strip_hi) = softbeam_incremental::strip::SLENDERNESS_RANGE;
    let strip_in_range = (strip_lo..=strip_hi).contains(&plan.slenderness);
    if opts.strip && exact_ref.is_none() && !strip_in_range {
        // Outside the strip's range: no reference from it (not a solver failure, and not a
        // mesh dependence of the scene).
        strip_note = format!(
            "is not available at L/H = {} (its range is [{strip_lo:e}, {strip_hi}]: beyond it the beam laws' error against it is of order (H/L)^2 and its tangent loses the bending stiffness to round-off)",
            plan.slenderness
        );
    } else if opts.strip && exact_ref.is_none() {
        let mut failed = None;
        for (nx, ny) in strip_levels {
            match runner.strip(nx, ny, 2) {
                Ok(smp) => strip_samples.push(smp),
                Err(e) => {
                    mesh_dependent |= e.starts_with("SOLVER");
                    failed = Some(format!("failed at {nx}x{ny}: {e}"));
                    break;
                }
            }
        }
        match failed {
            Some(f) => strip_note = f,
            None => {
                let [a, b, c] = [
                    &strip_samples[0].q,
                    &strip_samples[1].q,
                    &strip_samples[2].q,
                ];
                match softbeam_incremental::strip_problem::reference_estimates(
                    distance(a, b),
                    distance(b, c),
                ) {
                    Ok(errs) => strip_ref = Some((c.clone(), errs[2], errs)),
                    Err(r) => {
                        mesh_dependent = true;
                        strip_note = format!(
                        "is not in its asymptotic range on {:?} (observed order {r:.2}): its answer depends on the mesh",
                        strip_levels
                    );
                    }
                }
            }
        }
    }
    let (reference, ref_q, ref_err) = match (exact_ref, strip_ref.as_ref()) {
        (Some(q), _) => (
            match exact_scale.map(|(_, c)| c) {
                Some(ExactCase::Platen) => {
                    "the exact slab's closed form (platen column: exact between platens, theory Sec. 9.2 and 14)"
                }
                _ => "the exact slab's closed form (pinned column between platens)",
            }
            .to_string(),
            q,
            0.0,
        ),
        (None, Some((q, e, _))) => (
            format!(
                "the plane-strain strip at {}x{} Q2 elements (discretisation error {e:.1e})",
                strip_levels[2].0, strip_levels[2].1
            ),
            q.clone(),
            *e,
        ),
        (None, None) => {
            // The placeholder: the richest beam law, at the cheapest level whose
            // discretisation error is within T / 20 (best order first).
            let law = PLACEHOLDER_REFERENCE;
            let mut best: Option<(Quantities, f64)> = None;
            if analytic {
                best = runner.get((law, None)).map(|s| (s.q, 0.0));
            } else {
                let herm = hermite(&runner, law);
                let mut orders = orders_of(herm);
                orders.reverse();
                'outer: for p in orders {
                    #[allow(clippy::needless_range_loop)] // k also indexes the finer levels
                    for k in 0..ladder.len() {
                        let Some(e) = estimate(&mut runner, &mut estimates, law, p, k, herm) else {
                            break;
                        };
                        if e <= tolerance / 20.0 {
                            if let Some(s) = runner.get((law, Some((ladder[k], p)))) {
                                best = Some((s.q, e));
                                break 'outer;
                            }
                        }
                    }
                }
            }
            let Some((q, e)) = best else {
                return Err(ChooseError::Run(RunError::Runtime(format!(
                    "the reference ({} converged to T/20 = {:e}) could not be computed on the ladder {}..={} elements",
                    law.name(),
                    tolerance / 20.0,
                    ladder[0],
                    ladder[ladder.len() - 1]
                ))));
            };
            (
                format!(
                    "PLACEHOLDER: {} converged (discretisation error {e:.1e}); the plane-strain strip {}",
                    law.name(),
                    strip_note
                ),
                q,
                e,
            )
        }
    };

    // Candidates.
    struct Best {
        key: Key,
        unknowns: usize,
        model: f64,
        disc: f64,
        rank: (usize, usize),
    }
    let mut best: Option<Best> = None;
    let mut fallback: Option<(Key, f64, f64)> = None;
    let mut law_errors: Vec<(&'static str, Option<f64>)> = Vec::new();
    if analytic {
        let mut all = vec![LawKind::Euler];
        all.extend(laws.iter().copied());
        for law in all {
            let Some(s) = runner.get((law, None)) else {
                continue;
            };
            let m = distance(&s.q, &ref_q) + ref_err;
            law_errors.push((law.name(), Some(m)));
            fallback = Some(((law, None), m, 0.0));
            if m <= half {
                best = Some(Best {
                    key: (law, None),
                    unknowns: 0,
                    model: m,
                    disc: 0.0,
                    rank: (0, 0),
                });
                break;
            }
        }
    } else {
        for (li, &law) in laws.iter().enumerate() {
            let herm = hermite(&runner, law);
            let orders = orders_of(herm);
            // Model error: decided at the cheapest level (best order first).
            let mut model: Option<f64> = None;
            let mut last: Option<f64> = None;
            'model: for &p in orders.iter().rev() {
                #[allow(clippy::needless_range_loop)] // k also indexes the finer levels
                for k in 0..ladder.len() {
                    let Some(e) = estimate(&mut runner, &mut estimates, law, p, k, herm) else {
                        break;
                    };
                    if !e.is_finite() {
                        continue;
                    }
                    let Some(s) = runner.get((law, Some((ladder[k], p)))) else {
                        continue;
                    };
                    let d = distance(&s.q, &ref_q);
                    let upper = d + e + ref_err;
                    last = Some(upper);
                    if upper <= half {
                        model = Some(upper);
                        break 'model;
                    }
                    if d - e - ref_err > half {
                        break 'model;
                    }
                }
            }
            law_errors.push((law.name(), last));
            // The fallback (tolerance not met): the law with the smallest model-error
            // estimate, at its level with the smallest discretisation-error estimate.
            if let Some(u) = last {
                if fallback.as_ref().is_none_or(|f| u < f.1) {
                    let finest = estimates
                        .iter()
                        .filter(|((l, _, _), e)| *l == law && e.is_finite())
                        .min_by(|a, b| a.1.total_cmp(b.1))
                        .map(|((_, p, n), e)| ((law, Some((*n, *p))), u, *e));
                    if finest.is_some() {
                        fallback = finest;
                    }
                }
            }
            let Some(model) = model else {
                continue;
            };
            // Discretisation: the cheapest level of each order within T / 2.
            for (oi, &p) in orders.iter().enumerate() {
                #[allow(clippy::needless_range_loop)] // k also indexes the finer levels
                for k in 0..ladder.len() {
                    let Some(n) = runner.unknowns(law, ladder[k], p) else {
                        continue;
                    };
                    let rank = (li, oi);
                    if best
                        .as_ref()
                        .is_some_and(|b| (b.unknowns, b.rank) <= (n, rank))
                    {
                        break;
                    }
                    let Some(e) = estimate(&mut runner, &mut estimates, law, p, k, herm) else {
                        break;
                    };
                    if e <= half {
                        best = Some(Best {
                            key: (law, Some((ladder[k], p))),
                            unknowns: n,
                            model,
                            disc: e,
                            rank,
                        });
                        break;
                    }
                }
            }
        }
    }

    // The platen column's critical load with no beam law meeting T: the strip (which the
    // closed form is exact for) is the answer, at its cheapest level within T/2 of the closed
    // form (its discretisation error, known exactly here; model error 0).
    let mut platen_strip_note = String::new();
    if best.is_none() && opts.strip && matches!(exact_scale, Some((_, ExactCase::Platen))) {
        let mut tried: Vec<String> = Vec::new();
        // An order whose level failed or was not verified (past its elements' spurious onset,
        // which finer levels of the same aspect share) is not tried further.
        let mut given_up: Vec<usize> = Vec::new();
        for (nx, ny, k) in platen_strip_levels(plan.slenderness) {
            if given_up.contains(&k) {
                continue;
            }
            let smp = match runner.strip(nx, ny, k) {
                Ok(smp) => smp,
                Err(e) => {
                    tried.push(format!("Q{k} {nx}x{ny} failed: {e}"));
                    given_up.push(k);
                    continue;
                }
            };
            let unverified = match &smp.result {
                RunResult::Critical(c) => c.outcome != "ok",
                RunResult::Path(_) => true,
            };
            let e = distance(&smp.q, &ref_q);
            if unverified {
                tried.push(format!("Q{k} {nx}x{ny} not verified"));
                given_up.push(k);
                continue;
            }
            if e <= half {
                return Ok(Choice {
                    tolerance,
                    met: true,
                    law: "plane-strain",
                    elements: Some(nx),
                    order: Some(k),
                    thickness_elements: Some(ny),
                    unknowns: smp.unknowns,
                    model_error: 0.0,
                    discretisation_error: e,
                    reference,
                    rule: RULE,
                    outcome: "ok: no beam law meets T, the strip does".into(),
                    result: smp.result,
                    scene: runner.strip_variant(nx, ny, k),
                    law_errors,
                    runs: runner.runs,
                    seconds: start.elapsed().as_secs_f64(),
                });
            }
            tried.push(format!("Q{k} {nx}x{ny} {e:.1e} off"));
        }
        platen_strip_note = format!(
            "; nor does the plane-strain strip within T/2 ({})",
            tried.join(", ")
        );
    }
    if best.is_none() {
        if let Some((_, _, errs)) = &strip_ref {
            // Nothing cheaper than the strip meets T: the strip is the answer (model error 0
            // by definition: it is the exact problem), at its cheapest level within T/2.
            let j = errs.iter().position(|e| *e <= half);
            let jj = j.unwrap_or(2);
            let smp = strip_samples[jj].clone();
            let met = j.is_some();
            return Ok(Choice {
                tolerance,
                met,
                law: "plane-strain",
                elements: Some(strip_levels[jj].0),
                order: Some(2),
                thickness_elements: Some(strip_levels[jj].1),
                unknowns: smp.unknowns,
                model_error: 0.0,
                discretisation_error: errs[jj],
                reference,
                rule: RULE,
                outcome: if met {
                    "ok: no beam law meets T, the strip does".into()
                } else {
                    format!(
                        "tolerance {tolerance:e} NOT met: no beam law meets it and the strip at its finest level {:?} has an estimated discretisation error {:.1e} > T/2",
                        strip_levels[2], errs[2]
                    )
                },
                result: smp.result,
                scene: runner.strip_variant(strip_levels[jj].0, strip_levels[jj].1, 2),
                law_errors,
                runs: runner.runs,
                seconds: start.elapsed().as_secs_f64(),
            });
        }
    }
    let (key, model_error, discretisation_error, met, outcome) = match best {
        // The strip takes the scene but its answer depends on the mesh (or its solver failed):
        // the choice is made against the placeholder and cannot be verified, so the tolerance
        // is not reported met.
        Some(b) if mesh_dependent => (
            b.key,
            b.model,
            b.disc,
            false,
            format!(
                "tolerance {tolerance:e} NOT verified: the plane-strain strip {strip_note}; chosen against the placeholder {}",
                PLACEHOLDER_REFERENCE.name()
            ),
        ),
        Some(b) => (b.key, b.model, b.disc, true, "ok".to_string()),
        None => {
            let Some((key, m, d)) = fallback else {
                return Err(ChooseError::Run(RunError::Runtime(
                    "no candidate law could be run on this scene".into(),
                )));
            };
            (
                key,
                m,
                d,
                false,
                format!(
                    "tolerance {tolerance:e} NOT met: no law of {} at elements {}..={} (checked up to {}) and orders {:?} meets T/2 = {half:e} for both model and discretisation error{platen_strip_note}; shown: the law with the smallest model error, at its most accurate level",
                    laws.iter().map(|l| l.name()).collect::<Vec<_>>().join(", "),
                    ladder[0],
                    ladder[ladder.len().saturating_sub(3)],
                    ladder[ladder.len() - 1],
                    opts.orders
                ),
            )
        }
    };
    let sample = runner.get(key).ok_or_else(|| {
        ChooseError::Run(RunError::Runtime(
            "the chosen variant failed on re-run".into(),
        ))
    })?;
    let herm = key.1.is_some() && hermite(&runner, key.0);
    Ok(Choice {
        tolerance,
        met,
        law: key.0.name(),
        elements: key.1.map(|(n, _)| n),
        order: key.1.filter(|_| !herm).map(|(_, p)| p),
        thickness_elements: None,
        unknowns: sample.unknowns,
        model_error,
        discretisation_error,
        reference,
        rule: RULE,
        outcome,
        result: sample.result,
        scene: runner.variant(key),
        law_errors,
        runs: runner.runs,
        seconds: start.elapsed().as_secs_f64(),
    })
}

impl SceneFile {
    /// The scene as a TOML table (the form [`choose`] and the sweeps work on).
    pub fn to_table(&self) -> Result<toml::Table, RunError> {
        toml::Table::try_from(self)
            .map_err(|e| RunError::Runtime(format!("the scene as a table: {e}")))
    }

    /// Runs the scene and, when it has `analysis.tolerance = T`, chooses its law and resolution
    /// first ([`choose`] with [`ChooseOptions::default`]; the law and resolution written in the
    /// scene are then only the starting point the chooser replaces). Returns the result and the
    /// choice (`None` without a tolerance: the scene as written). The choice says whether `T`
    /// was met ([`Choice::met`], [`Choice::outcome`]); the result of an unmet tolerance is the
    /// chooser's best attempt, not a result within `T`. An invalid tolerance is a
    /// [`RunError::Input`] naming `analysis.tolerance`.
    pub fn run_with_choice(&self) -> Result<(RunResult, Option<Choice>), RunError> {
        self.run_with_choice_opts(&ChooseOptions::default())
    }

    /// [`SceneFile::run_with_choice`] with the chooser limited by `opts`.
    pub fn run_with_choice_opts(
        &self,
        opts: &ChooseOptions,
    ) -> Result<(RunResult, Option<Choice>), RunError> {
        let Some(t) = self.analysis.tolerance else {
            return Ok((self.plan()?.run()?, None));
        };
        let table = self.to_table()?;
        let c = choose(&table, t, opts).map_err(|e| match e {
            ChooseError::Tolerance(t) => RunError::Input(crate::SceneFileError::Invalid {
                key: "analysis.tolerance".into(),
                value: format!("{t}"),
                expected: "must be finite and in (0, 1) (relative, e.g. 1e-3)".into(),
            }),
            ChooseError::Run(r) => r,
        })?;
        Ok((c.result.clone(), Some(c)))
    }
}

impl Choice {
    /// One line for the table format.
    pub fn line(&self) -> String {
        let res = match (self.elements, self.order) {
            (Some(n), k) if self.thickness_elements.is_some() => format!(
                "{n} x {} Q{} elements, {} unknowns",
                self.thickness_elements.unwrap_or(0),
                k.unwrap_or(2),
                self.unknowns
            ),
            (Some(n), Some(p)) => format!("{n} elements of order {p}, {} unknowns", self.unknowns),
            (Some(n), None) => format!("{n} cubic Hermite elements, {} unknowns", self.unknowns),
            _ => "closed form".to_string(),
        };
        format!(
            "tolerance {:e} {}: law {} ({res}), model error {:.2e}, discretisation error {:.2e}; reference: {}; {} runs, {:.3} s",
            self.tolerance,
            if self.met { "met" } else { "NOT met" },
            self.law,
            self.model_error,
            self.discretisation_error,
            self.reference,
            self.runs,
            self.seconds,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_interpolation_is_exact_on_cubics() {
        let xs = [0.0, 0.3, 0.7, 1.2, 2.0, 2.1];
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x * x;
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        for x in [0.0, 0.1, 0.5, 1.0, 1.9, 2.05, 2.1] {
            assert!((interpolate(&xs, &ys, x) - f(x)).abs() < 1e-12, "x = {x}");
        }
    }

    #[test]
    fn richardson_recovers_a_known_error() {
        // Q_h = 1 + h^2: levels h = 1, 1/2, 1/4; the error of Q_1 is exactly 1 (relative to
        // Q_ref ~ 1, the distance is relative, so use values near 1 with a small C).
        let c = 1e-3;
        let q = |h: f64| Quantities::Critical(vec![1.0 + c * h * h]);
        let e = richardson(&q(1.0), &q(0.5), &q(0.25), 4.0);
        assert!((e / c - 1.0).abs() < 1e-3, "e = {e}");
        // A non-asymptotic sequence (order < 1) is refused.
        let bad = |v: f64| Quantities::Critical(vec![v]);
        assert!(richardson(&bad(1.0), &bad(1.01), &bad(1.019), 4.0).is_infinite());
    }

    /// A level the strip refuses at run time (too large for its banded solver) is bad input,
    /// not a solver failure: it must not mark the scene as mesh-dependent (NOT verified), the
    /// placeholder applies (module docs, rule 3). The solver failure stays marked.
    #[test]
    fn a_refused_strip_level_is_not_a_solver_failure() {
        let t: toml::Table = toml::from_str(
            "[beam]\nlaw='timoshenko'\nslenderness=10.0\n[supports]\nleft='clamped'\nright='free'\n[[load]]\nkind='end-force'\nat='right'\ndirection=[0.0,-1.0]\n[analysis]\nkind='path'\nmax_load_ei=2.0\n",
        )
        .unwrap();
        let mut runner = Runner {
            base: &t,
            kind: Kind::Path,
            cache: HashMap::new(),
            runs: 0,
        };
        // 512 x 512 Q2: n kd^2 of about 1e14 in either numbering, beyond MAX_FACTOR_WORK
        // (refused before the band's allocation; 10 x 512 is numbered by rows and accepted).
        let Err(e) = runner.strip(512, 512, 2) else {
            panic!("a 512 x 512 strip level was accepted");
        };
        assert!(!e.starts_with("SOLVER"), "{e}");
        assert!(e.contains("too large for the strip's banded solver"), "{e}");
    }

    #[test]
    fn bad_tolerance_is_refused() {
        let t: toml::Table = toml::from_str(
            "[beam]\nlaw='eb'\nslenderness=10.0\n[supports]\nleft='pinned'\nright='sliding'\n[[load]]\nkind='end-force'\n[analysis]\nkind='critical'\n",
        )
        .unwrap();
        for bad in [0.0, -1.0, f64::NAN, 1.0, f64::INFINITY] {
            assert!(matches!(
                choose(&t, bad, &ChooseOptions::default()),
                Err(ChooseError::Tolerance(_))
            ));
        }
    }
}
