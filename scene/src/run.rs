//! Running a scene: `SceneFile::run` computes only what the scene asks for and returns typed,
//! serialisable results.

use crate::scene_file::{AnalysisPlan, Method, Model, Plan, SceneFile, SceneFileError, Units};
use serde::Serialize;
use softbeam_bifurcation::continuation::{
    fundamental_critical_state, measures, past_spurious_onset, switch_from_critical, Branch,
    BranchPoint, Continuation, ContinuationOptions, MonitorBound, Quantity, SpecialKind,
    SwitchError,
};
use softbeam_bifurcation::critical::{
    critical_points, CriticalError, CriticalKind, CriticalOptions,
};
use softbeam_incremental::{Discretisation, SceneError, StripResolution};
use softbeam_model::analytic::closed_form;
use softbeam_model::slab::slab_critical;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Largest change of the end-section rotations per step of a default trace (rad, about
/// 1.15 degrees): with [`SMOOTH_LOAD_STEPS`], the step rule that makes a default trace smooth
/// to the eye (a 1 rad post-buckling path has at least 50 points). An explicit
/// `analysis.max_step` replaces both by the user's bound.
pub const SMOOTH_ROTATION_STEP: f64 = 0.02;

/// A default trace with a load bound changes the load by at most this fraction of the bound
/// per step (`analysis.max_load`: at least 50 points from zero to the bound).
pub const SMOOTH_LOAD_STEPS: f64 = 50.0;

/// Why a run failed: bad input (exit code 2) or a runtime failure (exit code 1).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RunError {
    /// The scene is invalid (names the key).
    #[error(transparent)]
    Input(#[from] SceneFileError),
    /// The computation failed.
    #[error("{0}")]
    Runtime(String),
    /// The cancellation flag was set; a path keeps the points computed before it.
    #[error("cancelled{}", .0.as_ref().map_or_else(String::new, |p| format!(" after {} points", p.records.len())))]
    Cancelled(Option<Box<PathResult>>),
}

impl RunError {
    /// The process exit code: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            RunError::Input(_) => 2,
            RunError::Runtime(_) => 1,
            RunError::Cancelled(_) => 130,
        }
    }
}

/// One critical load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalValue {
    /// Mode number.
    pub mode: u32,
    /// Critical load parameter `p` (`mu B H`, or `mu B H / L` for distributed loads).
    pub load: f64,
    /// `3 s^2 p`: `F L^2 / EI` or `q L^3 / EI`.
    pub load_ei: f64,
    /// Midline stretch at midspan at the critical state.
    pub stretch: Option<f64>,
    /// `1 - stretch`.
    pub strain: Option<f64>,
    /// `bifurcation` or `limit-point`.
    pub kind: &'static str,
    /// Force (N; N/m... times L for distributed loads: `p mu B H`) when SI values are given.
    pub force_si: Option<f64>,
    /// Model-error estimate: `P / P_slab - 1` against the exact plane-strain slab (theory Sec. 9)
    /// at this L/H and mode, where the scene is a column with a slab analogue (pinned: lubricated
    /// slab; clamped, symmetric modes: sliding-clamp slab; cantilever: mirror analogue).
    pub model_error: Option<f64>,
    /// Discrete only: the mode shape, `(X/L, v/max|v|)` at 41 points.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Vec<[f64; 2]>>,
}

/// The result of a critical analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalResult {
    /// The name of `load_ei`: `F L^2/EI` (end and point forces) or `q L^3/EI` (distributed).
    pub load_ei_name: &'static str,
    /// `analytic` or `discrete`.
    pub method: &'static str,
    /// Elements (discrete only).
    pub elements: Option<usize>,
    /// Element order (discrete only).
    pub order: Option<usize>,
    /// Law name.
    pub law: &'static str,
    /// `L / H`.
    pub slenderness: f64,
    /// The critical loads found, in mode order.
    pub points: Vec<CriticalValue>,
    /// `ok`, or why there are fewer points than asked for.
    pub outcome: String,
    /// SI units, if given.
    pub units: Option<Units>,
    /// The plane-strain strip's elements across the thickness (`None` for the beams): the
    /// mesh of the result, after any refinement ([`Plan::refine_thickness`]).
    pub thickness_elements: Option<usize>,
    /// The plane-strain strip's element family (`None` for the beams).
    pub strip_element: Option<&'static str>,
}

/// One point of a path (the `trace` record).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceRecord {
    /// Point number (0 = start).
    pub step: usize,
    /// Load parameter `p`.
    pub load: f64,
    /// `3 s^2 p` (`F L^2 / EI`, `q L^3 / EI`).
    pub load_ei: f64,
    /// Axial displacement of `X = L`, / L.
    pub tip_x: f64,
    /// Transverse displacement of `X = L`, / L.
    pub tip_y: f64,
    /// Cross-section rotation at `X = L` (rad).
    pub tip_rotation: f64,
    /// Transverse displacement at `X = L/2`, / L.
    pub mid_deflection: f64,
    /// `-(u(L) - u(0)) / L`.
    pub end_shortening: f64,
    /// Stability (index 0); `None` where the inertia is unavailable.
    pub stable: Option<bool>,
    /// `fold`, `branch_point`, `limit` or `None`.
    pub special: Option<&'static str>,
    /// `||R||_inf` of the equilibrium equations at the point (`mu B H` units; the corrector's
    /// convergence test bounds it).
    pub residual: f64,
}

/// A deformed shape: `(x/L, y/L)` of the centreline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shape {
    /// Point number.
    pub step: usize,
    /// `3 s^2 p`.
    pub load_ei: f64,
    /// Centreline points.
    pub points: Vec<[f64; 2]>,
}

/// The result of a path or post-buckling analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathResult {
    /// The name of `load_ei`: `F L^2/EI` (end and point forces) or `q L^3/EI` (distributed).
    pub load_ei_name: &'static str,
    /// `path` or `post-buckling`.
    pub kind: &'static str,
    /// Law name.
    pub law: &'static str,
    /// `L / H`.
    pub slenderness: f64,
    /// Elements.
    pub elements: usize,
    /// Element order.
    pub order: usize,
    /// Post-buckling: the critical load the branch starts from.
    pub critical_load: Option<f64>,
    /// The points.
    pub records: Vec<TraceRecord>,
    /// Why the path stopped.
    pub stop: String,
    /// What the labels of the records do not claim, if anything: on the plane-strain strip,
    /// from the first point whose largest compressive principal strain passes the onset of its
    /// elements' spurious compressed-element modes
    /// ([`softbeam_incremental::DiscreteProblem::spurious_onset_strain`]), `stable` is `None`
    /// and no branch point is located or labelled (the continuation does not locate index
    /// changes there; the note gives how far the index rose): there the stability index
    /// counts the elements' own modes, not the continuum's. Folds (a turn of the load along
    /// the computed path, not read from the index) stay labelled.
    pub note: Option<String>,
    /// Deformed shapes at up to 7 points along the path.
    pub shapes: Vec<Shape>,
    /// The plane-strain strip's elements across the thickness (`None` for the beams).
    pub thickness_elements: Option<usize>,
    /// The plane-strain strip's element family (`None` for the beams).
    pub strip_element: Option<&'static str>,
}

/// The result of running a scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "analysis", rename_all = "kebab-case")]
pub enum RunResult {
    /// Critical loads.
    Critical(CriticalResult),
    /// A path.
    Path(PathResult),
}

impl SceneFile {
    /// Validates and runs the scene. With `analysis.tolerance = T` the result is computed with
    /// the cheapest law and resolution meeting `T` ([`crate::choose`]); a tolerance that is
    /// not met or cannot be verified is an error ([`RunError::Runtime`] with the chooser's
    /// outcome), never a result. The chosen law, resolution and error estimates are in
    /// [`SceneFile::run_with_choice`], which also returns an unmet choice's best attempt.
    /// [`Plan::run`] runs the scene as written, ignoring the tolerance.
    pub fn run(&self) -> Result<RunResult, RunError> {
        match self.run_with_choice()? {
            (_, Some(c)) if !c.met => Err(RunError::Runtime(c.outcome)),
            (r, _) => Ok(r),
        }
    }

    /// Validates and runs the scene, stopping when `cancel` is set (see
    /// [`Plan::run_cancellable`]). With `analysis.tolerance` the chooser runs as in
    /// [`SceneFile::run`]; it checks `cancel` only before it starts.
    pub fn run_cancellable(&self, cancel: &AtomicBool) -> Result<RunResult, RunError> {
        if self.analysis.tolerance.is_some() {
            if cancel.load(Ordering::SeqCst) {
                return Err(RunError::Cancelled(None));
            }
            return self.run();
        }
        self.plan()?.run_cancellable(cancel)
    }
}

fn unreachable_load(key_load: f64, p_cr: f64) -> RunError {
    RunError::Input(SceneFileError::Invalid {
        key: "analysis.max_load".into(),
        value: format!("{key_load}"),
        expected: format!(
            "unreachable: the critical load is p = {p_cr} (max_load_ei = 3 s^2 p); raise the bound or remove it"
        ),
    })
}

/// A library scene error as a scene-file error naming the scene-file key.
fn scene_error(e: SceneError) -> RunError {
    use crate::scene_file::{show, support_name};
    let (key, value, expected) = match e {
        SceneError::Mechanism { left, right } => (
            "supports".to_string(),
            format!(
                "left = \"{}\", right = \"{}\"",
                support_name(left),
                support_name(right)
            ),
            "the supports leave a rigid-body motion free".to_string(),
        ),
        SceneError::UnsupportedLaw { law, reason } => (
            "beam.law".to_string(),
            format!("\"{}\"", law.name()),
            format!("cannot be discretised: {reason}"),
        ),
        SceneError::Invalid {
            field,
            value,
            range,
        } => (
            match field.as_str() {
                "slenderness" => "beam.slenderness".to_string(),
                _ => field,
            },
            show(value),
            format!("must be {range}"),
        ),
        SceneError::NotForStrip {
            field,
            value,
            reason,
        } => (field, value, reason.to_string()),
        SceneError::Strip(e) => {
            use softbeam_incremental::strip::StripError;
            match &e {
                StripError::OutOfRange { name, value, range } => {
                    // The strip's own field names, as scene-file keys.
                    let key = match *name {
                        "slenderness" => "beam.slenderness",
                        n if n.starts_with("nx") => "resolution.elements",
                        n if n.starts_with("ny") => "resolution.thickness_elements",
                        "order" => "resolution.order",
                        "grading" => "resolution.grading",
                        _ => "resolution",
                    };
                    (
                        key.to_string(),
                        show(*value),
                        format!("must be in {range} for the plane-strain strip ({name})"),
                    )
                }
                StripError::Mechanism { .. } => {
                    ("supports".to_string(), String::new(), e.to_string())
                }
                StripError::UnsupportedLoad { .. } => {
                    ("load".to_string(), String::new(), e.to_string())
                }
                StripError::TooLarge { .. } => {
                    ("resolution".to_string(), String::new(), e.to_string())
                }
            }
        }
    };
    RunError::Input(SceneFileError::Invalid {
        key,
        value,
        expected,
    })
}

impl Plan {
    fn discretisation(&self) -> Result<Discretisation, RunError> {
        let sc = self
            .scene
            .as_ref()
            .ok_or_else(|| RunError::Runtime("no discrete scene".into()))?;
        match self.strip {
            Some(res) => Discretisation::plane_strain(sc, res),
            None => Discretisation::new(sc),
        }
        .map_err(scene_error)
    }

    fn load_ei(&self, p: f64) -> f64 {
        3.0 * self.slenderness * self.slenderness * p
    }

    /// Runs the plan.
    pub fn run(&self) -> Result<RunResult, RunError> {
        self.run_cancellable(&AtomicBool::new(false))
    }

    /// Runs the plan, stopping when `cancel` is set (by another thread, a signal handler or
    /// a notebook's interrupt): a path checks it at every point and returns
    /// [`RunError::Cancelled`] with the points computed so far; a critical search checks it
    /// before it starts (a single search is not interrupted).
    pub fn run_cancellable(&self, cancel: &AtomicBool) -> Result<RunResult, RunError> {
        if cancel.load(Ordering::SeqCst) {
            return Err(RunError::Cancelled(None));
        }
        if matches!(
            self.analysis,
            AnalysisPlan::Path { .. } | AnalysisPlan::PostBuckling { .. }
        ) {
            let p = self.path_with(|_| {
                if cancel.load(Ordering::SeqCst) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })?;
            return if cancel.load(Ordering::SeqCst) {
                Err(RunError::Cancelled(Some(Box::new(p))))
            } else {
                Ok(RunResult::Path(p))
            };
        }
        match &self.analysis {
            AnalysisPlan::Critical {
                method,
                mode,
                count,
                max_load,
            } => match method {
                Method::Analytic => self.critical_analytic(*mode, *count, *max_load),
                Method::Discrete => self.critical_discrete(*mode, *count, *max_load),
            }
            .map(RunResult::Critical),
            AnalysisPlan::Path { .. } | AnalysisPlan::PostBuckling { .. } => self
                .path_with(|_| ControlFlow::Continue(()))
                .map(RunResult::Path),
        }
    }

    /// `F L^2/EI` or, for a distributed load parameter, `q L^3/EI`.
    fn load_ei_name(&self) -> &'static str {
        if self.distributed {
            "q L^3/EI"
        } else {
            "F L^2/EI"
        }
    }

    /// `P / P_slab - 1` for a column scene with a slab analogue (`None` otherwise, and for the
    /// slab itself). `load` is `P / (mu B H)`.
    fn model_error(&self, load: f64, mode: u32) -> Option<f64> {
        if self.model == Model::Slab {
            return None;
        }
        let (bc, _) = self.column?;
        slab_critical(bc, self.slenderness, mode)
            .ok()
            .map(|c| load / c.load - 1.0)
            .filter(|e| e.is_finite())
    }

    fn critical_analytic(
        &self,
        mode: u32,
        count: u32,
        max_load: Option<f64>,
    ) -> Result<CriticalResult, RunError> {
        let (bc, scale) = self
            .column
            .ok_or_else(|| RunError::Runtime("no closed form for this scene".into()))?;
        let mut points = Vec::new();
        let mut outcome = "ok".to_string();
        for n in mode..mode + count {
            let r = match self.model {
                Model::Law(k) => closed_form(k, bc, self.slenderness, n),
                Model::Slab => slab_critical(bc, self.slenderness, n),
                Model::PlaneStrain => {
                    return Err(RunError::Runtime(
                        "the plane-strain strip has no closed form".into(),
                    ))
                }
            };
            match r {
                Ok(c)
                    if crate::critical::unrepresentable(c.load / scale, self.slenderness, n)
                        .is_none() =>
                {
                    let p = c.load / scale;
                    if let Some(m) = max_load {
                        if p > m {
                            if points.is_empty() {
                                return Err(unreachable_load(m, p));
                            }
                            outcome =
                                format!("modes above {} are beyond analysis.max_load = {m}", n - 1);
                            break;
                        }
                    }
                    points.push(CriticalValue {
                        mode: n,
                        load: p,
                        load_ei: self.load_ei(p),
                        stretch: Some(c.stretch).filter(|x| x.is_finite()),
                        strain: Some(c.strain).filter(|x| x.is_finite()),
                        kind: "bifurcation",
                        force_si: self.units.map(|u| p * u.force),
                        model_error: self.model_error(c.load, n),
                        shape: None,
                    });
                }
                Ok(c) => {
                    outcome = crate::critical::unrepresentable(c.load / scale, self.slenderness, n)
                        .unwrap_or_default();
                    break;
                }
                Err(e) => {
                    outcome = format!("mode {n}: {e}");
                    break;
                }
            }
        }
        Ok(CriticalResult {
            load_ei_name: self.load_ei_name(),
            method: "analytic",
            elements: None,
            order: None,
            law: self.model.name(),
            slenderness: self.slenderness,
            points,
            outcome,
            units: self.units,
            thickness_elements: None,
            strip_element: None,
        })
    }

    /// The discrete critical loads on the scene's mesh; a plane-strain scene without
    /// `resolution.thickness_elements` whose point lies past its mesh's spurious onset is
    /// searched again on meshes refined across the thickness, as `softbeam critical` does
    /// ([`crate::critical::evaluate_plane_strain_refining`]: the first doubling whose onset
    /// exceeds the strain found, up to
    /// [`crate::critical::MAX_REFINED_THICKNESS_ELEMENTS`]).
    fn critical_discrete(
        &self,
        mode: u32,
        count: u32,
        max_load: Option<f64>,
    ) -> Result<CriticalResult, RunError> {
        let d = self.discretisation()?;
        let (r, past) = self.critical_search(&d, self.strip, mode, count, max_load)?;
        let (Some(strip), Some(sc), true) =
            (self.strip, self.scene.as_ref(), self.refine_thickness)
        else {
            return Ok(r);
        };
        let res = |ny| StripResolution {
            thickness_elements: ny,
            ..strip
        };
        crate::critical::refine_across(
            sc.resolution.elements,
            strip.thickness_elements,
            (r, past),
            |next| Discretisation::plane_strain(sc, res(next)).ok(),
            |finer, next| self.critical_search(finer, Some(res(next)), mode, count, max_load),
            |r| &mut r.outcome,
        )
    }

    /// The discrete critical loads of `d` (`strip`: its thickness mesh, for the record) and
    /// the strain by which the first reported point lies past `d`'s spurious onset (`None`:
    /// none does).
    fn critical_search(
        &self,
        d: &Discretisation,
        strip: Option<StripResolution>,
        mode: u32,
        count: u32,
        max_load: Option<f64>,
    ) -> Result<(CriticalResult, Option<f64>), RunError> {
        let opts = CriticalOptions {
            max_load,
            ..CriticalOptions::default()
        };
        let wanted = (mode + count - 1) as usize;
        let (found, outcome) = match critical_points(d, wanted, &opts) {
            Ok(r) => (r.points, "ok".to_string()),
            Err(CriticalError::NotFound {
                found, searched_to, ..
            }) => {
                if let (Some(m), true) = (max_load, found.len() < mode as usize) {
                    return Err(RunError::Input(SceneFileError::Invalid {
                        key: "analysis.max_load".into(),
                        value: format!("{m}"),
                        expected: format!(
                            "unreachable: mode {mode} has no critical point up to p = {searched_to:e}; raise the bound"
                        ),
                    }));
                }
                let msg = format!(
                    "found {} of {wanted} critical points up to p = {searched_to:e}",
                    found.len()
                );
                (found, msg)
            }
            Err(CriticalError::LimitPoint { p, found, .. }) => (
                found,
                format!("the fundamental path has a limit point near p = {p:e}"),
            ),
            // A solver failure (Newton, factorisation, no load scale) is a failure, not an
            // outcome.
            Err(e) => return Err(RunError::Runtime(e.to_string())),
        };
        let mut outcome = outcome;
        let mut found = found;
        if let Some(i) = found
            .iter()
            .position(|c| crate::critical::unrepresentable(c.p, self.slenderness, 1).is_some())
        {
            outcome = format!(
                "mode {}: the critical load p = {:e} is not a normal double",
                i + 1,
                found[i].p
            );
            found.truncate(i);
        }
        // Past the discretisation's spurious onset (the strip's elements; none for beams).
        let mut past = None;
        if outcome == "ok" {
            if let Some((note, e)) = found
                .iter()
                .enumerate()
                .filter(|(i, _)| *i + 1 >= mode as usize)
                .find_map(|(i, c)| {
                    crate::critical::strip_critical_note(
                        i + 1,
                        c.stretch_mid,
                        d.max_compressive_strain(&c.state),
                        d.spurious_onset_strain(),
                    )
                })
            {
                outcome = note;
                past = Some(e);
            }
        }
        let points = found
            .iter()
            .enumerate()
            .filter(|(i, _)| *i + 1 >= mode as usize)
            .map(|(i, c)| {
                let shape: Vec<[f64; 2]> = (0..=40)
                    .map(|k| {
                        let x = k as f64 / 40.0;
                        [x, d.field(&c.mode, x).1]
                    })
                    .collect();
                let m = shape.iter().fold(0.0f64, |m, p| m.max(p[1].abs()));
                let shape = shape
                    .into_iter()
                    .map(|[x, v]| [x, if m > 0.0 { v / m } else { 0.0 }])
                    .collect();
                CriticalValue {
                    mode: (i + 1) as u32,
                    load: c.p,
                    load_ei: self.load_ei(c.p),
                    stretch: Some(c.stretch_mid).filter(|x| x.is_finite()),
                    strain: Some(c.strain_mid).filter(|x| x.is_finite()),
                    kind: match c.kind {
                        CriticalKind::Bifurcation => "bifurcation",
                        CriticalKind::LimitPoint => "limit-point",
                    },
                    force_si: self.units.map(|u| c.p * u.force),
                    model_error: self
                        .column
                        .and_then(|(_, scale)| self.model_error(c.p * scale, (i + 1) as u32)),
                    shape: Some(shape),
                }
            })
            .collect();
        let sc = d.scene();
        Ok((
            CriticalResult {
                load_ei_name: self.load_ei_name(),
                method: "discrete",
                elements: Some(sc.resolution.elements),
                order: Some(sc.resolution.order),
                law: self.model.name(),
                slenderness: self.slenderness,
                points,
                outcome,
                units: self.units,
                thickness_elements: strip.map(|r| r.thickness_elements),
                strip_element: strip.map(|r| r.element.name()),
            },
            past,
        ))
    }

    fn continuation_options(
        &self,
        max_load: Option<f64>,
        max_points: usize,
        max_end_rotation: Option<f64>,
        max_end_deflection: Option<f64>,
    ) -> ContinuationOptions {
        // A default trace is smooth to the eye (see `SMOOTH_ROTATION_STEP`); an explicit
        // `analysis.max_step` leaves the step to the user.
        let (max_rotation_step, max_load_step) = match (self.max_step, max_load) {
            (Some(_), _) => (f64::INFINITY, f64::INFINITY),
            (None, bound) => (
                SMOOTH_ROTATION_STEP,
                bound.map_or(f64::INFINITY, |p| {
                    let s = self.slenderness;
                    3.0 * s * s * p.abs() / SMOOTH_LOAD_STEPS
                }),
            ),
        };
        ContinuationOptions {
            max_rotation_step,
            max_load_step,
            max_points,
            p_max: max_load.unwrap_or(f64::INFINITY),
            p_min: if max_load.is_some() {
                -max_load.unwrap_or(0.0)
            } else {
                f64::NEG_INFINITY
            },
            monitor: match (max_end_rotation, max_end_deflection) {
                (Some(bound), _) => Some(MonitorBound {
                    quantity: Quantity::Rotation { at: 0.0 },
                    bound,
                }),
                (None, Some(bound)) => Some(MonitorBound {
                    quantity: Quantity::Deflection { at: 1.0 },
                    bound,
                }),
                (None, None) => None,
            },
            ..self.step_bounds()
        }
    }

    /// The library's step defaults, with `analysis.max_step` (if given) as the largest step and
    /// a first step no larger than it.
    fn step_bounds(&self) -> ContinuationOptions {
        let d = ContinuationOptions {
            predictor: self.predictor,
            ..ContinuationOptions::default()
        };
        match self.max_step {
            Some(m) => ContinuationOptions {
                ds_max: m,
                ds0: d.ds0.min(m),
                ds_min: d.ds_min.min(m),
                ..d
            },
            None => d,
        }
    }

    /// Runs a path or post-buckling analysis, handing every record to `on_record` as soon as
    /// its point is computed (so a long run can be streamed and nothing is lost if it stops
    /// early); `ControlFlow::Break` stops the continuation (stop reason: observer).
    pub fn path_with(
        &self,
        mut on_record: impl FnMut(&TraceRecord) -> ControlFlow<()>,
    ) -> Result<PathResult, RunError> {
        let d = self.discretisation()?;
        // Each delivered point's record and spurious-onset strain, computed once: streamed to
        // `on_record` and kept for the result.
        let mut records: Vec<TraceRecord> = Vec::new();
        let mut past: Vec<Option<f64>> = Vec::new();
        let mut observer = |bp: &BranchPoint| {
            let e = past_spurious_onset(&d, &bp.u);
            let r = self.record(&d, bp, e.is_some());
            let flow = on_record(&r);
            records.push(r);
            past.push(e);
            flow
        };
        let (branch, kind, critical_load): (Branch, &'static str, Option<f64>) = match &self
            .analysis
        {
            AnalysisPlan::Path {
                max_load,
                max_points,
                max_end_rotation,
                max_end_deflection,
            } => {
                let opts = self.continuation_options(
                    Some(*max_load),
                    *max_points,
                    *max_end_rotation,
                    *max_end_deflection,
                );
                let c = Continuation::new(&d, &vec![0.0; d.ndof()], 0.0, opts)
                    .map_err(|e| RunError::Runtime(e.to_string()))?;
                (c.run_with(&mut observer), "path", None)
            }
            AnalysisPlan::PostBuckling {
                mode,
                sign,
                max_load,
                max_points,
                max_end_rotation,
                max_end_deflection,
            } => {
                let crit = fundamental_critical_state(&d, *mode as usize).map_err(|e| match e {
                    SwitchError::NotFound { .. } => RunError::Input(SceneFileError::Invalid {
                        key: "analysis.mode".into(),
                        value: mode.to_string(),
                        expected: format!(
                            "the fundamental path has no critical point of this mode: {e}"
                        ),
                    }),
                    other => RunError::Runtime(other.to_string()),
                })?;
                if let Some(m) = max_load {
                    if crit.p >= *m {
                        return Err(unreachable_load(*m, crit.p));
                    }
                }
                // The post-buckling load of a softening column falls: bound it below at 0.
                let mut opts = self.continuation_options(
                    *max_load,
                    *max_points,
                    *max_end_rotation,
                    *max_end_deflection,
                );
                opts.p_min = 0.0;
                let c = switch_from_critical(&d, &crit, *sign, opts)
                    .map_err(|e| RunError::Runtime(e.to_string()))?;
                (c.run_with(&mut observer), "post-buckling", Some(crit.p))
            }
            AnalysisPlan::Critical { .. } => {
                return Err(RunError::Runtime(
                    "a critical analysis has no path; use `run`".into(),
                ))
            }
        };
        debug_assert_eq!(records.len(), branch.points.len());
        let note = unverified_note(&d, &branch, &past);
        let n = branch.points.len();
        let picks: Vec<usize> = if n <= 7 {
            (0..n).collect()
        } else {
            (0..7).map(|k| k * (n - 1) / 6).collect()
        };
        let shapes = picks
            .into_iter()
            .map(|i| {
                let bp = &branch.points[i];
                Shape {
                    step: bp.step,
                    load_ei: self.load_ei(bp.p),
                    points: (0..=60)
                        .map(|k| {
                            let x = k as f64 / 60.0;
                            let (u, v, _) = d.field(&bp.u, x);
                            [x + u, v]
                        })
                        .collect(),
                }
            })
            .collect();
        let sc = d.scene();
        Ok(PathResult {
            load_ei_name: self.load_ei_name(),
            kind,
            law: self.model.name(),
            slenderness: self.slenderness,
            elements: sc.resolution.elements,
            order: sc.resolution.order,
            critical_load,
            records,
            stop: branch.stop.to_string(),
            note,
            shapes,
            thickness_elements: self.strip.map(|r| r.thickness_elements),
            strip_element: self.strip.map(|r| r.element.name()),
        })
    }

    /// The point's record; `unverified` (past the discretisation's spurious onset, see
    /// [`PathResult::note`]): without a stability label or a branch point label.
    fn record(&self, d: &Discretisation, bp: &BranchPoint, unverified: bool) -> TraceRecord {
        let m = measures(d, &bp.u);
        TraceRecord {
            step: bp.step,
            load: bp.p,
            load_ei: self.load_ei(bp.p),
            tip_x: m.tip_x,
            tip_y: m.tip_y,
            tip_rotation: m.tip_rotation,
            mid_deflection: m.mid_deflection,
            end_shortening: m.end_shortening,
            stable: if unverified { None } else { bp.is_stable() },
            special: bp
                .special
                .as_ref()
                .filter(|s| !(unverified && s.kind == SpecialKind::BranchPoint))
                .map(|s| s.kind.name()),
            residual: bp.residual,
        }
    }
}

/// [`PathResult::note`]: the first point past the spurious onset and the largest stability
/// index of the discretisation at the points past it, or `None` when every point is before it.
/// `past[i]`: [`past_spurious_onset`] of `branch.points[i]`.
fn unverified_note(d: &Discretisation, branch: &Branch, past: &[Option<f64>]) -> Option<String> {
    let onset = d.spurious_onset_strain()?;
    let (i, strain) = past
        .iter()
        .enumerate()
        .find_map(|(i, e)| e.map(|e| (i, e)))?;
    let first = branch.points[i].step;
    let index = |bp: &BranchPoint| bp.stability_index.unwrap_or(0);
    let before = i.checked_sub(1).map_or(0, |j| index(&branch.points[j]));
    let most = branch
        .points
        .iter()
        .zip(past)
        .filter(|(_, e)| e.is_some())
        .map(|(bp, _)| index(bp))
        .max()
        .unwrap_or(0);
    Some(format!(
        "at the points whose compressive strain passes {onset:.4}, the onset of this mesh's \
         elements' spurious compressed-element modes (the first: step {first}, strain \
         {strain:.4}), stability is not reported (?) and branch points are neither located nor \
         labelled{} (README, known limits: elements longer along the axis than thick push the \
         onset back)",
        if most > before {
            format!(
                "; there the discretisation's stability index rises from {before} to {most}, \
                 counting the elements' own modes"
            )
        } else {
            String::new()
        }
    ))
}
