//! Critical loads of the classical columns, by closed form or by the discretised column:
//! one [`Record`] per (model, support, slenderness, mode), the rows of `softbeam critical`
//! and `softbeam sweep --model`.

use serde::Serialize;
use softbeam_bifurcation::critical::{critical_points, CriticalError, CriticalOptions};
use softbeam_incremental::strip::StripElement;
use softbeam_incremental::{Discretisation, Resolution, Scene};
use softbeam_model::analytic::{closed_form, Critical, NoCritical};
use softbeam_model::slab::slab_critical;
use softbeam_model::{LawKind, Support};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// A model of a closed-form critical load: a beam law of the family or the exact slab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// A beam section law.
    Law(LawKind),
    /// The exact plane-strain neo-Hookean slab (theory Sec. 9).
    Slab,
    /// The plane-strain neo-Hookean strip discretised in 2-D (discrete critical loads only).
    PlaneStrain,
}

/// Valid model names, for error messages.
pub const MODEL_NAMES: &str =
    "euler, eb, timoshenko, timoshenko-exact, linear, linear-unshearable, consistent, slab, plane-strain";

impl FromStr for Model {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        if t.eq_ignore_ascii_case("slab") {
            return Ok(Model::Slab);
        }
        if t.eq_ignore_ascii_case("plane-strain") {
            return Ok(Model::PlaneStrain);
        }
        t.parse::<LawKind>()
            .map(Model::Law)
            .map_err(|_| format!("unknown model `{t}`: expected one of {MODEL_NAMES}"))
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Model::Law(k) => f.write_str(k.name()),
            Model::Slab => f.write_str("slab"),
            Model::PlaneStrain => f.write_str("plane-strain"),
        }
    }
}

/// The slenderness range of the closed-form commands (`critical`, `sweep --model`):
/// `1e-100 <= L/H <= 1e100`. Every critical load of modes `n <= MAX_MODE` is then a normal
/// double: the beam laws' `p ~ pi^2 n^2 k / (3 s^2)` (`k = 1/4 .. 4`) stays above
/// `f64::MIN_POSITIVE` (`2.2e-308`, below which digits are lost and then `p = 0`) for
/// `s <= 1e100` and below `f64::MAX` for `s >= 1e-100` (the inextensible Euler law has no
/// threshold and grows as `1/s^2`). Checked at `s = 1e-100, 1e100` and modes 1 and 1000 for
/// every model and support by `cli/tests/cli.rs`.
pub const SLENDERNESS_RANGE: (f64, f64) = (1e-100, 1e100);

/// The highest mode number of the command line and of scene files (`analysis.mode`).
pub const MAX_MODE: u32 = 1000;

/// Checks a slenderness value: finite and in [`SLENDERNESS_RANGE`], where every closed-form
/// result is representable.
pub fn check_slenderness(v: f64) -> Result<f64, String> {
    let (lo, hi) = SLENDERNESS_RANGE;
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "slenderness L/H = {v:e} must be in [1e-100, 1e100] (outside it the critical load \
             p ~ 1/(L/H)^2 underflows or overflows double precision)"
        ))
    }
}

/// One critical-point result, as printed (`None` -> JSON null / empty CSV field; never NaN).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// Model name.
    pub model: String,
    /// Support name.
    pub bc: String,
    /// Mode number.
    pub mode: u32,
    /// Slenderness `L/H`.
    pub slenderness: f64,
    /// Critical stretch `a_cr`.
    pub critical_stretch: Option<f64>,
    /// Critical load `P_cr / (mu B H)`.
    pub critical_load: Option<f64>,
    /// Critical strain `1 - a_cr`.
    pub critical_strain: Option<f64>,
    /// `P_model / P_slab - 1` for beam laws where both exist.
    pub error_vs_slab: Option<f64>,
    /// `ok`, or why there is no critical point.
    pub outcome: String,
    /// `analytic` or `discrete`.
    pub method: &'static str,
    /// Number of elements (`None` for the closed form); along the axis for the strip.
    pub elements: Option<usize>,
    /// The strip's elements across the thickness (`None` for the beams and the closed forms):
    /// the mesh the result was computed on, after any refinement of
    /// [`evaluate_discrete`]'s default mesh.
    pub thickness_elements: Option<usize>,
    /// The strip's element family (`quadrilateral` or `scott-vogelius`; `None` for the beams
    /// and the closed forms).
    pub strip_element: Option<&'static str>,
}

/// The closed-form sweep's row (the columns of `softbeam sweep --model ...`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRecord<'a> {
    model: &'a str,
    bc: &'a str,
    mode: u32,
    slenderness: f64,
    critical_stretch: Option<f64>,
    critical_load: Option<f64>,
    critical_strain: Option<f64>,
    error_vs_slab: Option<f64>,
    outcome: &'a str,
}

impl<'a> From<&'a Record> for SweepRecord<'a> {
    fn from(r: &'a Record) -> Self {
        Self {
            model: &r.model,
            bc: &r.bc,
            mode: r.mode,
            slenderness: r.slenderness,
            critical_stretch: r.critical_stretch,
            critical_load: r.critical_load,
            critical_strain: r.critical_strain,
            error_vs_slab: r.error_vs_slab,
            outcome: &r.outcome,
        }
    }
}

/// `Some(why)` when a computed critical load is not a result: not finite, or not a normal
/// positive double (a subnormal `p` has lost digits, `p = 0` has lost them all). Used so that
/// an underflowed or overflowed load is never reported as `ok`.
pub fn unrepresentable(load: f64, slenderness: f64, mode: u32) -> Option<String> {
    (!(load.is_normal() && load > 0.0)).then(|| {
        format!(
            "not representable: the critical load of mode {mode} at L/H = {slenderness:e} \
             evaluates to p = {load:e}, outside the normal double range [2.2e-308, 1.8e308]"
        )
    })
}

/// Evaluates one (model, support, slenderness, mode) point with the library. A load that
/// is not a normal double is reported as such in `outcome`, with no values.
pub fn evaluate(model: Model, bc: Support, slenderness: f64, mode: u32) -> Record {
    let result: Result<Critical, NoCritical> = match model {
        Model::Law(kind) => closed_form(kind, bc, slenderness, mode),
        Model::Slab => slab_critical(bc, slenderness, mode),
        Model::PlaneStrain => {
            return Record {
                model: model.to_string(),
                bc: bc.to_string(),
                mode,
                slenderness,
                critical_stretch: None,
                critical_load: None,
                critical_strain: None,
                error_vs_slab: None,
                outcome: "the plane-strain strip has no closed form: use --method discrete".into(),
                method: "analytic",
                elements: None,
                thickness_elements: None,
                strip_element: None,
            }
        }
    };
    let finite = |x: f64| x.is_finite().then_some(x);
    let (stretch, load, strain, outcome) = match &result {
        Ok(c) => match unrepresentable(c.load, slenderness, mode) {
            Some(why) => (None, None, None, why),
            None => (
                finite(c.stretch),
                finite(c.load),
                finite(c.strain),
                "ok".to_string(),
            ),
        },
        Err(e) => (None, None, None, e.to_string()),
    };
    let error_vs_slab = match (model, load) {
        (Model::Law(_), Some(p)) => slab_critical(bc, slenderness, mode)
            .ok()
            .filter(|s| s.load.is_normal())
            .map(|s| p / s.load - 1.0),
        _ => None,
    };
    Record {
        model: model.to_string(),
        bc: bc.to_string(),
        mode,
        slenderness,
        critical_stretch: stretch,
        critical_load: load,
        critical_strain: strain,
        error_vs_slab: error_vs_slab.and_then(finite),
        outcome,
        method: "analytic",
        elements: None,
        thickness_elements: None,
        strip_element: None,
    }
}

/// Why [`evaluate_discrete`] gave no record.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DiscreteError {
    /// Bad input, naming the option (exit code 2).
    #[error("{0}")]
    Input(String),
    /// The discrete solver failed (exit code 1), in its own words.
    #[error("{0}")]
    Solver(String),
}

impl DiscreteError {
    /// The process exit code: 2 for bad input, 1 for a solver failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            DiscreteError::Input(_) => 2,
            DiscreteError::Solver(_) => 1,
        }
    }
}

/// Evaluates one point by the discretised column (`Scene::column` + `critical_points`): the
/// `mode`-th critical load of the fundamental path. A scan that ends without that mode (load
/// bound reached, or a limit point of the fundamental path) is a result whose `outcome` is
/// the scan's own reason; a solver failure (Newton, factorisation, no load scale) is
/// [`DiscreteError::Solver`], never an outcome.
pub fn evaluate_discrete(
    model: Model,
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
) -> Result<Record, DiscreteError> {
    let kind = match model {
        Model::Slab => {
            return Err(DiscreteError::Input(
                "--method: the exact slab is analytic only (use --method analytic)".into(),
            ))
        }
        Model::Law(LawKind::Euler) => {
            return Err(DiscreteError::Input(
                "--model: the inextensible euler law has closed forms only; for \
                 --method discrete use linear-unshearable (EA = 4 mu B H)"
                    .into(),
            ))
        }
        Model::PlaneStrain => {
            return evaluate_plane_strain_refining(bc, slenderness, mode, resolution)
        }
        Model::Law(k) => k,
    };
    let scene = Scene::column(kind, slenderness, bc, resolution);
    let d = Discretisation::new(&scene)
        .map_err(|e| DiscreteError::Input(format!("--elements/--order: {e}")))?;
    discrete_record(model, &d, bc, slenderness, mode, resolution).map(|(r, _)| r)
}

/// The most elements across the thickness that [`evaluate_plane_strain_refining`] goes to:
/// from the default 4, three doublings, to elements 8 times as long as thick on the default
/// mesh (`4 L/H` along; Q2: no onset found below 0.45, so the slab's modes at strains
/// 0.418-0.449, `L/H = 2` modes 2-3 and `L/H = 3` mode 3, are verified there: +8.3e-4,
/// +2.5e-3, +8.3e-4 on 8 x 32, 8 x 32, 12 x 32). Measured at `L/H = 5`, mode 3, 20 elements
/// along: 0.18 s, 0.65 s, 2.8 s and 9.0 s on 4, 8, 16 and 32 across (2026-12-24; the strip
/// is numbered along the shorter direction, so 32 across costs like 20 along). Only a point
/// past the onset of every mesh before it goes to the last.
pub const MAX_REFINED_THICKNESS_ELEMENTS: usize = 32;

/// The strip column's critical load on the default mesh across the thickness
/// ([`softbeam_incremental::StripResolution::default`], 4 elements), refined when needed.
///
/// A point found past the mesh's spurious onset ([`strip_critical_note`]: the largest
/// compressive strain `e` of its state, at mid-span or, on a bonded face, at its corners) can
/// be the elements' own compressed-element instability. Those come before the strip's own
/// mode, so the strip's point lies further along the path, at a strain `e' >= e`, and only a
/// mesh whose onset exceeds `e` can verify it. The elements across the thickness are doubled until the
/// mesh's onset ([`softbeam_incremental::DiscreteProblem::spurious_onset_strain`]) exceeds `e`
/// (elements longer along the axis than thick push it back: Q2 0.2275 at aspect 1, 0.3175 at
/// 2, 0.3725 at 4), and the search is repeated, while the mesh stays within
/// [`MAX_REFINED_THICKNESS_ELEMENTS`] and the strip's limits. Otherwise the point stays NOT
/// verified, with the meshes tried. The record names the mesh it was computed on
/// (`thickness_elements`). E.g. pinned, `L/H = 5`, mode 3: 20 x 4 finds the spurious point
/// at strain 0.236 (-24.6% against the slab), 20 x 8 the slab's to -1.8e-5.
pub fn evaluate_plane_strain_refining(
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
) -> Result<Record, DiscreteError> {
    let nx = resolution.elements;
    let ny = softbeam_incremental::StripResolution::default().thickness_elements;
    let build = |ny| plane_strain_column(bc, slenderness, resolution, ny, QUAD);
    let first = strip_record(&build(ny)?, bc, slenderness, mode, resolution, ny, QUAD)?;
    refine_across(
        nx,
        ny,
        first,
        |next| build(next).ok(),
        |d, next| strip_record(d, bc, slenderness, mode, resolution, next, QUAD),
        |r| &mut r.outcome,
    )
}

/// Refinement across the thickness of a strip's critical search (shared by
/// [`evaluate_plane_strain_refining`] and a scene's critical analysis): from the search
/// `first` on `nx x ny` elements, which returns its result and the strain by which the result
/// lies past the mesh's spurious onset (`None`: it does not), the thickness elements double
/// ([`refined_mesh`], meshes from `build`) and `search(mesh, ny)` runs again until a result is
/// not past its mesh's onset. If no mesh within the strip's limits has an onset past the
/// strain found, the last result's outcome (`outcome_of`) says so
/// ([`refinement_exhausted`]). Cost: one search per mesh tried, at most
/// `log2(MAX_REFINED_THICKNESS_ELEMENTS / ny)` of them.
pub fn refine_across<R, E>(
    nx: usize,
    ny: usize,
    first: (R, Option<f64>),
    build: impl Fn(usize) -> Option<Discretisation>,
    mut search: impl FnMut(&Discretisation, usize) -> Result<(R, Option<f64>), E>,
    outcome_of: impl Fn(&mut R) -> &mut String,
) -> Result<R, E> {
    let (mut r, mut past) = first;
    let mut ny = ny;
    let mut tried = vec![format!("{nx} x {ny}")];
    while let Some(found) = past {
        match refined_mesh(ny, found, &build) {
            Some((finer, next)) => {
                (r, past) = search(&finer, next)?;
                ny = next;
                tried.push(format!("{nx} x {ny}"));
            }
            None => {
                let outcome = outcome_of(&mut r);
                *outcome = refinement_exhausted(outcome, &tried, nx, found);
                break;
            }
        }
    }
    Ok(r)
}

/// The refinement step of [`evaluate_plane_strain_refining`] and of a scene's critical
/// analysis: the first doubling of `ny` across whose mesh (`build(ny)`; `None`: outside the
/// strip's limits) has its spurious onset past the strain `found` (or none), within
/// [`MAX_REFINED_THICKNESS_ELEMENTS`]; `None` when there is no such mesh.
pub fn refined_mesh(
    ny: usize,
    found: f64,
    build: impl Fn(usize) -> Option<Discretisation>,
) -> Option<(Discretisation, usize)> {
    let mut next = 2 * ny;
    while next <= MAX_REFINED_THICKNESS_ELEMENTS {
        let finer = build(next)?;
        match finer.spurious_onset_strain() {
            Some(onset) if onset <= found => next *= 2,
            _ => return Some((finer, next)),
        }
    }
    None
}

/// The outcome of a refinement across the thickness that found no mesh with an onset past
/// the strain `found`: the last search's `outcome` (NOT verified), the meshes `tried` (`nx`
/// along) and what would help.
pub fn refinement_exhausted(outcome: &str, tried: &[String], nx: usize, found: f64) -> String {
    format!(
        "{outcome}; meshes tried (along x across): {}; no mesh up to {nx} x \
         {MAX_REFINED_THICKNESS_ELEMENTS} within the strip's limits has an onset past \
         {found:.4} (the Scott-Vogelius element has none; between platens its loads are upper \
         bounds, e.g. +0.6% at L/H 2, mode 2, on 8 x 16)",
        tried.join(", ")
    )
}

/// The outcome of a critical point at mid-span stretch `a` of a discretisation whose own
/// spurious instabilities can appear past the compressive strain `onset`
/// ([`softbeam_incremental::DiscreteProblem::spurious_onset_strain`]; the strip's depends on
/// the element degree and shape, [`softbeam_incremental::strip::spurious_onset_strain`]):
/// past it, not verified (the element's own compressed-element instability can be what was
/// found). `None`: nothing to say.
///
/// The strain compared is the larger of the mid-span strain `1 - a` and `largest`, the
/// largest compressive principal strain of the critical state over the quadrature points
/// ([`softbeam_incremental::DiscreteProblem::max_compressive_strain`]): the same measure as a
/// path's labels. They are equal on the homogeneous platen column; at the bonded corners of
/// a clamped column the local strain is several times the mid-span one (`L/H = 3` on 12 x 4:
/// 0.564 against 0.226). Returns the note and the strain compared.
pub fn strip_critical_note(
    mode: usize,
    a: f64,
    largest: Option<f64>,
    onset: Option<f64>,
) -> Option<(String, f64)> {
    let onset = onset?;
    let mid = 1.0 - a;
    let e = largest.map_or(mid, |l| l.max(mid));
    let at = if e > mid + 1e-4 {
        format!("compressive strain {e:.4} (the largest at a quadrature point; mid-span {mid:.4})")
    } else {
        format!("strain {e:.4}")
    };
    (e > onset).then(|| {
        (
            format!(
                "NOT verified: mode {mode} at {at} > {onset:.3}: past it this mesh's \
                 elements have spurious compressed-element instabilities that can be what was \
                 found (README, known limits: elements longer along the axis than thick push \
                 it back)"
            ),
            e,
        )
    })
}

/// The plane-strain strip column of `--bc` (issue 10): `pinned` = between two frictionless
/// platens (the slab's own boundary conditions), `clamped` = bonded to two plates, the one at
/// `X = L` moving axially, `cantilever` = bonded at `X = 0`, free at `X = L` under a uniform
/// compressive dead traction; `thickness_elements` across the thickness (`resolution.order`
/// is the element degree, 2..=4), on exactly that mesh (a point past its spurious onset is
/// NOT verified; [`evaluate_plane_strain_refining`] refines instead), of the element family
/// `element` (the Scott-Vogelius element has no spurious onset: its critical loads of the
/// platen column are upper bounds, [`softbeam_incremental::strip::alfeld`]).
pub fn evaluate_plane_strain(
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
    thickness_elements: usize,
    element: StripElement,
) -> Result<Record, DiscreteError> {
    let d = plane_strain_column(bc, slenderness, resolution, thickness_elements, element)?;
    strip_record(
        &d,
        bc,
        slenderness,
        mode,
        resolution,
        thickness_elements,
        element,
    )
    .map(|(r, _)| r)
}

const QUAD: StripElement = StripElement::Quadrilateral;

/// Elements across the thickness of the Scott-Vogelius strip when none are given. It needs no
/// refinement past an onset (it has none) but is less accurate per unknown than Q2: the
/// pinned column at `L/H = 2`, mode 2, is 2.4% above the slab on 8 x 8 and 0.6% on 8 x 16
/// (Q2 finds spurious modes there on every mesh up to 16 across, and verifies it on 8 x 32
/// to +8.3e-4); mode 1, on the meshes
/// `H/2, H/4, H/8, H/16`: 8.7e-2, 9.4e-3, 8.9e-4, 7.2e-5 (orders 3.2, 3.4, 3.6 towards 4).
pub const SCOTT_VOGELIUS_THICKNESS_ELEMENTS: usize = 8;

/// The strip column's critical load as `critical --model plane-strain` asks for it: the
/// Scott-Vogelius element on `thickness_elements` across
/// ([`SCOTT_VOGELIUS_THICKNESS_ELEMENTS`] if not given); the quadrilaterals on exactly
/// `thickness_elements` when given, else refined ([`evaluate_plane_strain_refining`]).
pub fn evaluate_plane_strain_as_asked(
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
    thickness_elements: Option<usize>,
    element: Option<StripElement>,
) -> Result<Record, DiscreteError> {
    match (element.unwrap_or(QUAD), thickness_elements) {
        (StripElement::ScottVogelius, ny) => evaluate_plane_strain(
            bc,
            slenderness,
            mode,
            resolution,
            ny.unwrap_or(SCOTT_VOGELIUS_THICKNESS_ELEMENTS),
            StripElement::ScottVogelius,
        ),
        (QUAD, Some(ny)) => evaluate_plane_strain(bc, slenderness, mode, resolution, ny, QUAD),
        (QUAD, None) => evaluate_plane_strain_refining(bc, slenderness, mode, resolution),
    }
}

/// [`discrete_record`] of the strip column `d` with `thickness_elements` across.
fn strip_record(
    d: &Discretisation,
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
    thickness_elements: usize,
    element: StripElement,
) -> Result<(Record, Option<f64>), DiscreteError> {
    let (mut r, past_onset) =
        discrete_record(Model::PlaneStrain, d, bc, slenderness, mode, resolution)?;
    r.thickness_elements = Some(thickness_elements);
    r.strip_element = Some(element.name());
    Ok((r, past_onset))
}

/// The strip column of [`evaluate_plane_strain`] (supports of `bc`, a unit compressive end
/// force at `X = L`) on `nx x ny` elements (`nx = resolution.elements`), uniform along the
/// axis; bad input names the options.
fn plane_strain_column(
    bc: Support,
    slenderness: f64,
    resolution: Resolution,
    thickness_elements: usize,
    element: StripElement,
) -> Result<Discretisation, DiscreteError> {
    use softbeam_incremental::{End, Load, LoadKind, StripResolution, Support as EndSupport};
    let (left, right) = match bc {
        Support::Pinned => (EndSupport::Platen, EndSupport::Platen),
        Support::Clamped => (EndSupport::Clamped, EndSupport::Clamped),
        Support::Cantilever => (EndSupport::Clamped, EndSupport::Free),
    };
    let scene = Scene {
        law: LawKind::TimoshenkoExact,
        slenderness,
        left,
        right,
        loads: vec![Load::scaled(LoadKind::EndForce {
            end: End::Right,
            force: [-1.0, 0.0],
        })],
        resolution,
    };
    let res = StripResolution {
        thickness_elements,
        element,
        ..StripResolution::default()
    };
    Discretisation::plane_strain(&scene, res).map_err(|e| {
        DiscreteError::Input(format!(
            "--elements/--order/--thickness-elements/--strip-element/--slenderness: {e}"
        ))
    })
}

/// The record of the `mode`-th discrete critical load of `d` (a scan that ends without the
/// mode is an outcome in the scan's words; a solver failure is [`DiscreteError::Solver`]),
/// and the strain by which its point lies past `d`'s spurious onset ([`strip_critical_note`];
/// `None`: not past it).
fn discrete_record(
    model: Model,
    d: &Discretisation,
    bc: Support,
    slenderness: f64,
    mode: u32,
    resolution: Resolution,
) -> Result<(Record, Option<f64>), DiscreteError> {
    let finite = |x: f64| x.is_finite().then_some(x);
    let mut past_onset = None;
    let (stretch, strain, load, outcome) =
        match critical_points(d, mode as usize, &CriticalOptions::default()) {
            Ok(r) => match r.points.get(mode as usize - 1) {
                Some(c) => match unrepresentable(c.p, slenderness, mode) {
                    Some(why) => (None, None, None, why),
                    // strain_mid is 1 - a without cancellation (1 - stretch would lose it
                    // at large L/H). A point past the discretisation's spurious
                    // onset (the strip's elements) is not verified.
                    None => (
                        finite(c.stretch_mid),
                        finite(c.strain_mid),
                        finite(c.p),
                        match strip_critical_note(
                            mode as usize,
                            c.stretch_mid,
                            d.max_compressive_strain(&c.state),
                            d.spurious_onset_strain(),
                        ) {
                            Some((note, e)) => {
                                past_onset = Some(e);
                                note
                            }
                            None => "ok".to_string(),
                        },
                    ),
                },
                None => {
                    return Err(DiscreteError::Solver(format!(
                        "the search returned {} critical points, not the {mode} asked for",
                        r.points.len()
                    )))
                }
            },
            // The scan ended without the mode: a result, in the scan's own words.
            Err(e @ CriticalError::NotFound { .. }) => (None, None, None, e.to_string()),
            // (The error's own text shows the bracket as a Rust tuple.)
            Err(CriticalError::LimitPoint { p, .. }) => (
                None,
                None,
                None,
                format!(
                    "the fundamental path has a limit point near p = {p:.6e}; \
                     load-controlled scanning stops there"
                ),
            ),
            Err(e) => return Err(DiscreteError::Solver(e.to_string())),
        };
    let error_vs_slab = load.and_then(|p| {
        slab_critical(bc, slenderness, mode)
            .ok()
            .filter(|s| s.load.is_normal())
            .and_then(|s| finite(p / s.load - 1.0))
    });
    Ok((
        Record {
            model: model.to_string(),
            bc: bc.to_string(),
            mode,
            slenderness,
            critical_stretch: stretch,
            critical_load: load,
            critical_strain: strain,
            error_vs_slab,
            outcome,
            method: "discrete",
            elements: Some(resolution.elements),
            thickness_elements: None,
            strip_element: None,
        },
        past_onset,
    ))
}
