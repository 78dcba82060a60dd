//! The speed-accuracy trade, measured: for representative scenes, every law and resolution is
//! run, timed, and compared with (a) the converged result of the same law (its finest
//! resolution: the discretisation error) and (b) a [`Reference`], the truth of the same scene
//! as far as it can be computed: the exact plane-strain slab's closed form for critical loads
//! (theory Sec. 9), the converged plane-strain strip of the same scene otherwise (the
//! `plane-strain` law on nested meshes, [`softbeam_incremental::strip_problem::reference_levels`],
//! graded [`REFERENCE_GRADING`]:1 towards bonded faces: the meshes of the `--tolerance`
//! chooser's strip references), with its own discretisation error estimated from the levels
//! ([`reference()`]). The error against the reference is then the
//! model-plus-discretisation error, up to the reference's own estimate. Points not dominated in
//! (time, error against the reference) form the Pareto front.
//!
//! [`choose`] is the documented rule behind `--tolerance`: split the tolerance evenly between
//! model and discretisation error; among the laws whose converged result is within `tol / 2`
//! of the reference (the reference's own error estimate counted against the law), take the law
//! and resolution with the fewest unknowns whose result is within `tol / 2` of that law's
//! converged result. Splitting guarantees the total error but forgoes lucky cancellations of
//! model and discretisation error (a coarse mesh of a stiff law can land closer to the
//! reference than its converged result).

use crate::continuation::{
    switch_from_critical, Continuation, ContinuationOptions, MonitorBound, Quantity, StopReason,
};
use crate::critical::{critical_points, CriticalOptions};
use serde::{Deserialize, Serialize};
use softbeam_incremental::strip_problem::{
    reference_levels, REFERENCE_GRADING, REFERENCE_ROUND_OFF,
};
use softbeam_incremental::{
    ColumnSupports, Discretisation, Resolution, Scene, StripResolution, Support,
};
use softbeam_model::slab::slab_critical;
use softbeam_model::LawKind;
use std::time::Instant;
use thiserror::Error;

/// The laws that can be discretised, from the cheapest model to the richest.
pub const LAW_COST_ORDER: [LawKind; 5] = [
    LawKind::LinearUnshearable,
    LawKind::Linear,
    LawKind::EulerBernoulli,
    LawKind::Timoshenko,
    LawKind::TimoshenkoExact,
];

/// A representative scene of the study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "case")]
pub enum Case {
    /// Critical load `P / (mu B H)` of the pinned column.
    CriticalPinned {
        /// `L / H`.
        slenderness: f64,
    },
    /// Tip deflection `-v(L) / L` of a cantilever under a dead vertical tip force `F L^2/EI`.
    CantileverTip {
        /// `L / H`.
        slenderness: f64,
        /// `F L^2 / EI`.
        load_ei: f64,
    },
    /// Load `P / P_cr(law, mesh)` of the column between frictionless platens (`platen` at
    /// both ends, the right one loaded by an axial compressive end force), post-buckled in its
    /// first (sway) mode, where the rotation of the mid-span section (the inflection) reaches
    /// `theta0` (degrees). For every beam law this is the pinned column's post-buckling path
    /// measured at the end rotation (the pinned column shifted by half a wave: the same values,
    /// converged). The platen is the slab's own boundary condition, so the plane-strain strip
    /// takes this column without idealisation; a pinned end has only the strip's
    /// midpoint-pinned face (a point force, singular in 2-D) as its counterpart.
    PlatenPostBuckling {
        /// `L / H`.
        slenderness: f64,
        /// Rotation of the mid-span section (degrees).
        theta0_deg: f64,
    },
}

impl Case {
    /// A short label.
    pub fn label(&self) -> String {
        match self {
            Case::CriticalPinned { slenderness } => format!("critical pinned L/H={slenderness}"),
            Case::CantileverTip {
                slenderness,
                load_ei,
            } => format!("cantilever tip FL^2/EI={load_ei} L/H={slenderness}"),
            Case::PlatenPostBuckling {
                slenderness,
                theta0_deg,
            } => format!("platen post-buckling theta(L/2)={theta0_deg}deg L/H={slenderness}"),
        }
    }

    fn slenderness(&self) -> f64 {
        match *self {
            Case::CriticalPinned { slenderness }
            | Case::CantileverTip { slenderness, .. }
            | Case::PlatenPostBuckling { slenderness, .. } => slenderness,
        }
    }
}

/// Why one run of the study failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{law} with {elements} elements (order {order}): {reason}")]
pub struct RunError {
    /// Law.
    pub law: LawKind,
    /// Elements.
    pub elements: usize,
    /// Order.
    pub order: usize,
    /// What failed.
    pub reason: String,
}

/// One run: its value, unknowns and wall time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Law.
    pub law: LawKind,
    /// Resolution.
    pub resolution: Resolution,
    /// Number of unknowns (the deterministic cost proxy).
    pub unknowns: usize,
    /// The case's output value.
    pub value: f64,
    /// Wall time (s), best of the repeats.
    pub seconds: f64,
}

/// A row of the study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The run.
    pub run: Run,
    /// `|value / converged(same law) - 1|`.
    pub error_converged: f64,
    /// `|value / reference - 1|`.
    pub error_reference: f64,
    /// On the Pareto front of (time, error_reference).
    pub pareto: bool,
}

fn scene(case: &Case, law: LawKind, res: Resolution) -> Scene {
    let s = case.slenderness();
    match case {
        Case::CriticalPinned { .. } => Scene::column(law, s, ColumnSupports::Pinned, res),
        Case::PlatenPostBuckling { .. } => Scene::platen_column(law, s, res),
        Case::CantileverTip { .. } => Scene::tip_loaded_cantilever(law, s, res),
    }
}

/// Runs one law and resolution on a case (best wall time of `repeats`).
pub fn run(case: &Case, law: LawKind, res: Resolution, repeats: usize) -> Result<Run, RunError> {
    let err = |reason: String| RunError {
        law,
        elements: res.elements,
        order: res.order,
        reason,
    };
    let d = Discretisation::new(&scene(case, law, res)).map_err(|e| err(e.to_string()))?;
    let mut best = f64::INFINITY;
    let mut value = f64::NAN;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        value = evaluate(case, &d).map_err(err)?;
        best = best.min(t.elapsed().as_secs_f64());
    }
    Ok(Run {
        law,
        resolution: res,
        unknowns: d.ndof(),
        value,
        seconds: best,
    })
}

fn evaluate(case: &Case, d: &Discretisation) -> Result<f64, String> {
    match *case {
        Case::CriticalPinned { .. } => critical_points(d, 1, &CriticalOptions::default())
            .map(|r| r.points[0].p)
            .map_err(|e| e.to_string()),
        Case::CantileverTip {
            slenderness,
            load_ei,
        } => {
            let p_max = load_ei / (3.0 * slenderness * slenderness);
            let opts = ContinuationOptions {
                p_max,
                max_points: 2000,
                ..ContinuationOptions::default()
            };
            let br = Continuation::new(d, &vec![0.0; d.ndof()], 0.0, opts)
                .map_err(|e| e.to_string())?
                .run();
            match (&br.stop, br.points.last()) {
                (StopReason::LoadBound { .. }, Some(pt)) => Ok(-d.field(&pt.u, 1.0).1),
                (stop, _) => Err(format!("path stopped before the load: {stop}")),
            }
        }
        Case::PlatenPostBuckling { theta0_deg, .. } => {
            let crit =
                crate::continuation::fundamental_critical_state(d, 1).map_err(|e| e.to_string())?;
            let opts = ContinuationOptions {
                max_points: 2000,
                monitor: Some(MonitorBound {
                    quantity: Quantity::Rotation { at: 0.5 },
                    bound: theta0_deg.to_radians(),
                }),
                ..ContinuationOptions::default()
            };
            let br = switch_from_critical(d, &crit, 1.0, opts)
                .map_err(|e| e.to_string())?
                .run();
            match (&br.stop, br.points.last()) {
                (StopReason::MonitorBound { .. }, Some(pt)) => Ok(pt.p / crit.p),
                (stop, _) => Err(format!("path stopped before theta0: {stop}")),
            }
        }
    }
}

/// One level of a strip reference's mesh ladder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StripLevel {
    /// Q2 elements along the axis.
    pub elements: usize,
    /// Q2 elements across the thickness.
    pub thickness_elements: usize,
    /// Grading along the axis towards bonded faces (longest / shortest element; 1 = uniform,
    /// also where the case has no bonded face).
    pub grading: f64,
    /// The strip's unknowns.
    pub unknowns: usize,
    /// The case's output value on this mesh.
    pub value: f64,
    /// Wall time (s) of the run.
    pub seconds: f64,
}

/// Where a case's reference comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum ReferenceSource {
    /// The exact plane-strain slab's closed form (theory Sec. 9): exact, no discretisation.
    Slab,
    /// The plane-strain strip of the same scene on a nested ladder of meshes (coarsest first);
    /// the reference is the finest level.
    Strip {
        /// The levels.
        levels: Vec<StripLevel>,
        /// The observed order of convergence of the three finest levels,
        /// `log2(|Q_n-2 - Q_n-1| / |Q_n-1 - Q_n|)` (NaN with two levels).
        observed_order: f64,
    },
}

/// The reference of a case: its value, its own estimated relative discretisation error and
/// where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// The value.
    pub value: f64,
    /// Estimated relative error of `value` (0 for the closed form).
    pub error_estimate: f64,
    /// Its source.
    pub source: ReferenceSource,
}

impl Reference {
    /// What the reference is, without commas (a CSV field): `exact slab closed form` or e.g.
    /// `plane-strain 160x8 graded 8:1` (Q2 elements along x across; `uniform` without a bonded
    /// face).
    pub fn source_name(&self) -> String {
        match &self.source {
            ReferenceSource::Slab => "exact slab closed form".to_string(),
            ReferenceSource::Strip { levels, .. } => match levels.last() {
                Some(l) => format!(
                    "plane-strain {}x{} {}",
                    l.elements,
                    l.thickness_elements,
                    if l.grading > 1.0 {
                        format!("graded {}:1", l.grading)
                    } else {
                        "uniform".to_string()
                    }
                ),
                None => "plane-strain".to_string(),
            },
        }
    }

    /// [`Self::source_name`] with the error estimate, e.g.
    /// `plane-strain 160x8 uniform, est. error 2.0e-6`.
    pub fn label(&self) -> String {
        match self.source {
            ReferenceSource::Slab => format!("{} (theory Sec. 9), exact", self.source_name()),
            ReferenceSource::Strip { .. } => format!(
                "{}, est. error {:.1e}",
                self.source_name(),
                self.error_estimate
            ),
        }
    }
}

/// Why a case's reference could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReferenceError {
    /// The slab's closed form failed.
    #[error("reference: the exact slab's closed form: {0}")]
    Slab(String),
    /// A strip level failed.
    #[error("reference: the plane-strain strip at {elements}x{thickness_elements}: {reason}")]
    Strip {
        /// Elements along.
        elements: usize,
        /// Elements across.
        thickness_elements: usize,
        /// What failed.
        reason: String,
    },
    /// The strip's levels are not in their asymptotic range.
    #[error(
        "reference: the plane-strain strip does not converge on {levels:?} (observed order \
         {order:.2}, below {STRIP_MIN_ORDER:.3}, or fewer than 2 levels): its answer depends on \
         the mesh"
    )]
    MeshDependent {
        /// The levels `(along, across)`.
        levels: Vec<(usize, usize)>,
        /// The observed order.
        order: f64,
    },
}

/// The least observed order of convergence at which [`STRIP_BOUND_FACTOR`]` |Q_n - Q_n-1|`
/// bounds the finest level's error: `log2(3/2)` (the error of a sequence converging at order
/// `r` is `|Q_n - Q_n-1| / (2^r - 1)`, at most twice the last change for `2^r >= 3/2`).
pub const STRIP_MIN_ORDER: f64 = 0.584_962_500_721_156_2;

/// The factor of the strip reference's error estimate `2 |Q_n - Q_n-1| / |Q_n|`.
pub const STRIP_BOUND_FACTOR: f64 = 2.0;

/// The strip's mesh ladder of a case: the `--tolerance` chooser's nested meshes
/// ([`reference_levels`]: `(2s, 2), (4s, 4), (8s, 8)` Q2 elements, `s = ceil(L/H)`), or with
/// `quick` every level halved (`(s, 1), (2s, 2), (4s, 4)`: the reference is the full ladder's
/// middle level, its estimate the change from the level below, the order still checked).
pub fn strip_levels(case: &Case, quick: bool) -> Vec<(usize, usize)> {
    let levels = reference_levels(case.slenderness());
    if quick {
        levels
            .iter()
            .map(|&(nx, ny)| ((nx / 2).max(1), (ny / 2).max(1)))
            .collect()
    } else {
        levels.to_vec()
    }
}

fn has_bonded_face(sc: &Scene) -> bool {
    matches!(sc.left, Support::Clamped) || matches!(sc.right, Support::Clamped)
}

/// The plane-strain strip of the case at `nx x ny` Q2 elements (graded [`REFERENCE_GRADING`]:1
/// towards bonded faces).
pub fn run_strip(case: &Case, nx: usize, ny: usize) -> Result<StripLevel, ReferenceError> {
    let err = |reason: String| ReferenceError::Strip {
        elements: nx,
        thickness_elements: ny,
        reason,
    };
    let sc = scene(
        case,
        LawKind::TimoshenkoExact,
        Resolution {
            elements: nx,
            order: 2,
        },
    );
    let grading = if has_bonded_face(&sc) {
        REFERENCE_GRADING
    } else {
        1.0
    };
    let d = Discretisation::plane_strain(
        &sc,
        StripResolution {
            thickness_elements: ny,
            grading,
            ..Default::default()
        },
    )
    .map_err(|e| err(e.to_string()))?;
    let t = Instant::now();
    let value = evaluate(case, &d).map_err(err)?;
    Ok(StripLevel {
        elements: nx,
        thickness_elements: ny,
        grading,
        unknowns: d.ndof(),
        value,
        seconds: t.elapsed().as_secs_f64(),
    })
}

/// The reference of a case: the exact slab's critical load, or the plane-strain strip on the
/// nested `levels` (coarsest first, at least 2; e.g. [`strip_levels`]), the finest being the
/// reference. Its relative error estimate is [`STRIP_BOUND_FACTOR`]` |Q_n - Q_n-1| / |Q_n|`
/// (plus round-off, [`REFERENCE_ROUND_OFF`]), a bound wherever the ladder converges at an order
/// of at least [`STRIP_MIN_ORDER`]; with three or more levels the observed order of the three
/// finest is checked against it ([`ReferenceError::MeshDependent`] below it).
pub fn reference(case: &Case, levels: &[(usize, usize)]) -> Result<Reference, ReferenceError> {
    if let Case::CriticalPinned { slenderness } = case {
        return slab_critical(softbeam_model::Support::Pinned, *slenderness, 1)
            .map(|c| Reference {
                value: c.load,
                error_estimate: 0.0,
                source: ReferenceSource::Slab,
            })
            .map_err(|e| ReferenceError::Slab(e.to_string()));
    }
    if levels.len() < 2 {
        return Err(ReferenceError::MeshDependent {
            levels: levels.to_vec(),
            order: f64::NAN,
        });
    }
    let runs = levels
        .iter()
        .map(|&(nx, ny)| run_strip(case, nx, ny))
        .collect::<Result<Vec<_>, _>>()?;
    let n = runs.len();
    let q = runs[n - 1].value;
    // Relative changes, like the errors of the rows.
    let change = |i: usize| (runs[i].value - runs[i - 1].value).abs() / q.abs();
    let last = change(n - 1);
    let observed_order = if n >= 3 {
        (change(n - 2) / last).log2()
    } else {
        f64::NAN
    };
    // NaN (a zero change) passes: the levels agree to round-off.
    if observed_order < STRIP_MIN_ORDER {
        return Err(ReferenceError::MeshDependent {
            levels: levels.to_vec(),
            order: observed_order,
        });
    }
    Ok(Reference {
        value: q,
        error_estimate: STRIP_BOUND_FACTOR * last + REFERENCE_ROUND_OFF,
        source: ReferenceSource::Strip {
            levels: runs,
            observed_order,
        },
    })
}

fn finest(resolutions: &[Resolution]) -> Resolution {
    resolutions
        .iter()
        .copied()
        .max_by_key(|r| r.elements * r.order)
        .unwrap_or_default()
}

/// The whole study of a case: every law x resolution, with errors against `reference` and the
/// Pareto front.
pub fn study(
    case: &Case,
    laws: &[LawKind],
    resolutions: &[Resolution],
    repeats: usize,
    reference: &Reference,
) -> (Vec<Row>, Vec<RunError>) {
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    let reference = reference.value;
    for &law in laws {
        let runs: Vec<Run> = resolutions
            .iter()
            .filter_map(|&res| match run(case, law, res, repeats) {
                Ok(r) => Some(r),
                Err(e) => {
                    failures.push(e);
                    None
                }
            })
            .collect();
        let Some(conv) = runs.iter().max_by_key(|r| r.unknowns).map(|r| r.value) else {
            continue;
        };
        for r in runs {
            rows.push(Row {
                run: r,
                error_converged: (r.value / conv - 1.0).abs(),
                error_reference: (r.value / reference - 1.0).abs(),
                pareto: false,
            });
        }
    }
    mark_pareto(&mut rows);
    (rows, failures)
}

/// Marks the rows not dominated in (seconds, error_reference).
pub fn mark_pareto(rows: &mut [Row]) {
    let snapshot: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.run.seconds, r.error_reference))
        .collect();
    for (i, r) in rows.iter_mut().enumerate() {
        let (t, e) = snapshot[i];
        r.pareto = !snapshot
            .iter()
            .enumerate()
            .any(|(j, &(tj, ej))| j != i && tj <= t && ej <= e && (tj < t || ej < e));
    }
}

/// The choice of [`choose`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Choice {
    /// Law.
    pub law: LawKind,
    /// Resolution.
    pub resolution: Resolution,
    /// Its unknowns.
    pub unknowns: usize,
    /// Its error against the reference (measured).
    pub error_reference: f64,
}

/// The `--tolerance` rule (module docs): among the laws whose converged result is within
/// `tol / 2` of the reference, counting the reference's own error estimate against the law
/// (`|Q_law / Q_ref - 1| + e_ref <= tol / 2`, as the scene chooser's upper estimate does), the
/// law and resolution with the fewest unknowns whose result is within `tol / 2` of that law's
/// converged result (ties: the cheaper law of [`LAW_COST_ORDER`]). The total error is then at
/// most `tol`. `None` when no candidate meets both halves.
pub fn choose(
    case: &Case,
    tolerance: f64,
    laws: &[LawKind],
    resolutions: &[Resolution],
    reference: &Reference,
) -> Option<Choice> {
    let (reference, reference_error) = (reference.value, reference.error_estimate);
    let finest = finest(resolutions);
    let mut best: Option<Choice> = None;
    for &law in LAW_COST_ORDER.iter().filter(|l| laws.contains(l)) {
        let Ok(conv) = run(case, law, finest, 1) else {
            continue;
        };
        if (conv.value / reference - 1.0).abs() + reference_error > 0.5 * tolerance {
            continue;
        }
        let mut by_cost: Vec<(usize, Resolution)> = resolutions
            .iter()
            .filter_map(|r| {
                Discretisation::new(&scene(case, law, *r))
                    .ok()
                    .map(|d| (d.ndof(), *r))
            })
            .collect();
        by_cost.sort_by_key(|(n, _)| *n);
        for (n, res) in by_cost {
            if best.is_some_and(|b| b.unknowns <= n) {
                break;
            }
            let Ok(r) = run(case, law, res, 1) else {
                continue;
            };
            if (r.value / conv.value - 1.0).abs() <= 0.5 * tolerance {
                best = Some(Choice {
                    law,
                    resolution: res,
                    unknowns: r.unknowns,
                    error_reference: (r.value / reference - 1.0).abs(),
                });
                break;
            }
        }
    }
    best
}
