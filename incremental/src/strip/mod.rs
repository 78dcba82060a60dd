//! The exact level: plane-strain finite elasticity of the incompressible neo-Hookean strip
//! (issue 10), discretised as a banded equilibrium problem like [`crate::Discretisation`].
//!
//! Problem: the strip `X in [0, L]`, `Y in [-H/2, H/2]`, `W = (mu/2)(I1 - 3)` with
//! `I1 = F:F + 1` (plane strain) and `det F = 1`. Nominal stress `P = mu F - p F^-T`. Total
//! potential, nondimensional in `mu B H L` (displacements `/ L`, positions `/ L`):
//! `Pi(u, pi, p) = s int int [ (1/2)(F:F - 2) - pi (det F - 1) ] dX dY - W_fixed(u) - p W_ref(u)`
//! (`s = L / H`, `pi` = pressure `/ mu`). Loads are dead, in the beam's units (theory Sec. 1):
//! end forces `F / (mu B H)`, couples `C / (mu B H^2)`, distributed loads `q L / (mu B H)`.
//!
//! # Formulation and inertia
//! Qk displacement (`k = 2, 3, 4`; `(k + 1)^2` nodes) with a discontinuous P(k-1) pressure
//! (`k (k + 1) / 2` dofs per element) as an exact multiplier ([`element`]); the default and
//! the scenes' usual choice is Q2 / P1. Homogeneous states are therefore exact to round-off. The tangent is
//! the symmetric saddle-point (KKT) matrix `[[K, B^T], [B, 0]]`; when `B` has full rank (it has:
//! Qk/P(k-1)-disc is inf-sup stable and the lateral faces are free) its inertia is
//! `In(Z^T K Z) + (n_p, n_p, 0)`, `Z` a basis of `ker B`, `n_p` = [`StripDiscretisation::constraint_count`].
//! So the stability index (negative eigenvalues of the constrained second variation) is the
//! number of negative `LDL^T` pivots minus `n_p`.
//!
//! [`StripElement::ScottVogelius`] instead splits each rectangle into six triangles carrying
//! P2 / discontinuous P1 ([`alfeld`]): no spurious compressed-element instability, upper
//! bounds for the platen column, order 2 only. Its inner nodes' displacements and its 18
//! pressures are private to the element, like the Qk pressures; `n_p` counts the pressures.
//!
//! # Numbering
//! Along the shorter direction of the mesh. Where `nx >= ny` dofs are numbered column by
//! column along `X` (x-major, across the thickness inside a column); each element's pressure
//! dofs come right after the displacement dofs of its last node column, and a face's plate
//! dof (see [`FaceSupport`]) sits with its face column. Where `nx < ny` (short strips, meshes
//! refined across the thickness) the same by node rows (across the axis inside a row,
//! pressures after their element's last node row), and the plate dofs, each coupled to a
//! whole face column, come last as the dense border of the tangent
//! ([`crate::band::BandMatrix::zeros_bordered`]: the band and the `p x p` Schur complement
//! are factored, their inertias add). Half-bandwidth about `15 min(nx, ny)` for Q2
//! (8 x 32 Q2 elements: 488 by columns, 122 by rows; the critical search of
//! `softbeam critical --model plane-strain --bc pinned --slenderness 2 --mode 2 --method
//! discrete --elements 8 --thickness-elements 32` 6.1 s -> 1.3 s, the same load to 1e-14).
//! The pressure dofs of an element are `(pi_0 - 1, pi_1, pi_2, ...)` with
//! `pi = pi_0 + pi_1 xi + pi_2 eta + ...` (Legendre basis in the parent coordinates, see
//! [`element`]), so the zero vector is the stress-free reference state (`F = I`, `pi = 1`,
//! `P = 0`).
//! Every pressure dof is then eliminated after all displacement dofs it couples to, so its
//! `LDL^T` pivot is the Schur complement `-b^T K^-1 b < 0` of a stable state and the unpivoted
//! banded factorisation of [`crate::band`] applies. Half-bandwidth about
//! `(k + 1) 2 (k ny + 1) + n_p ny` by columns (Q2: about `15 ny`; by rows `nx` for `ny`). The Scott-Vogelius element's 34
//! private dofs come right after its middle node column (half-bandwidth about `43 ny`; after
//! the last column it would be `77 ny`), so its pressures precede the displacements of its
//! last column: the inertia does not depend on the order (Sylvester), and the tests check
//! that the stable states' negative pivots are exactly `n_p` with a bounded pivot growth.
//!
//! # Supports
//! See [`FaceSupport`]. An end force on a `Bonded` or `Platen` face frees that face's axial
//! plate dof (uniform `u_X` over the face) which then carries the force as its resultant;
//! otherwise the plate is held (`u_X = 0`).

pub mod alfeld;
pub mod element;
pub mod mesh;
#[cfg(test)]
mod tests;

use crate::band::BandMatrix;
use crate::discretisation::{EvalError, Evaluation, Need};
use crate::scene::End;
use element::{Geometry, Reference, MAX_NL, MAX_NU};
use serde::{Deserialize, Serialize};
use softbeam_model::LawLimit;
use thiserror::Error;

/// Largest number of elements along the axis.
pub const MAX_ALONG: usize = 20_000;
/// Largest number of elements across the thickness.
pub const MAX_ACROSS: usize = 512;
/// Largest total number of Q2 elements `nx * ny`.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// Largest total number of elements of degree `k`: as many nodes as [`MAX_ELEMENTS`] Q2
/// elements (`4 MAX_ELEMENTS / k^2`).
pub const fn max_elements(k: usize) -> usize {
    if k < 2 {
        MAX_ELEMENTS
    } else {
        4 * MAX_ELEMENTS / (k * k)
    }
}
/// Largest number of private dofs of an element.
const MAX_PRIVATE: usize = if alfeld::PRIVATE > element::MAX_NP {
    alfeld::PRIVATE
} else {
    element::MAX_NP
};
/// Admissible slenderness `L / H` of the strip. Above 500 the strip is not needed (the beam
/// laws' own error against it is of order `(H/L)^2`, 4e-6 there) and not usable: its bending
/// stiffness is `(H/L)^2` of the axial one, so the tangent loses it to round-off. Measured on
/// the platen column's default mesh (`4 L/H x 4` Q2, release, this project's 2-core machine,
/// 2026-12-22): the slab's load to 8.8e-6 at `L/H = 300` (16 s) and 1.6e-5 at 500 (27 s), the
/// fast path failing from 300 on (its slope differences are round-off, the scan runs); at 700
/// the search had not ended after 9 minutes, at 1e4 the unloaded tangent was indefinite.
pub const SLENDERNESS_RANGE: (f64, f64) = (1e-2, 500.0);
/// Measured onsets of the Qk / P(k-1)-disc elements' spurious compressed-element
/// instabilities (element-scale modes that do not converge with refinement, a known weakness
/// of mixed elements that satisfy `det F = 1` only weakly): `(aspect hx / hy, [onset strain
/// for k = 2, 3, 4])`, the compressive strain `1 - a` of the platen column's homogeneous
/// compression at which its stability index first exceeds the number of slab modes below
/// that strain, scanned in steps of 0.0025, the smallest over the meshes measured, less 0.01
/// (the spread between meshes of one aspect was at most 0.0025). `None`: none up to 0.45
/// (Biot's surface instability of the half-space is at 0.456). The onset does not depend on
/// the mesh size or `L/H` (element-scale modes; `L/H = 5` and 10, `ny = 2, 4, 8`): it depends
/// on the degree and the shape, not monotonically (lowest near aspect 0.5-1). Elements long
/// along the axis push it back; higher degrees bring it forward. (Very coarse meshes show an
/// earlier index rise that is the slab's own mode resolved more than 2% off, e.g. Q2 on 3 x 2
/// elements at `L/H = 5`: not a spurious mode, and not in the table.) Measured by
/// `strip::tests::explore_onset` (ignored; release, 2026-12-17; aspect 16 on 2026-12-24:
/// none on Q2, Q3 and Q4 at `L/H = 5` on 5 x 16 and 10 x 32, Q3 and Q4 at `L/H = 2` on
/// 4 x 32, Q4 at `L/H = 2` on 8 x 64 and at `L/H = 3` on 6 x 32; aspect 32, Q3 and Q4 on
/// 5 x 32 at `L/H = 5`: none either). E.g. Q2 between platens at
/// `L/H = 5` on 20 x 4 (square) elements finds a critical load `p = 1.48` for mode 3 (strain
/// 0.236, the spurious onset) where the slab has `1.96` (strain 0.28).
pub const SPURIOUS_ONSET: [(f64, [Option<f64>; 3]); 8] = [
    (0.125, [Some(0.3525), Some(0.33), Some(0.2925)]),
    (0.25, [Some(0.30), Some(0.2425), Some(0.235)]),
    (0.5, [Some(0.1975), Some(0.20), Some(0.19)]),
    (1.0, [Some(0.2275), Some(0.1625), Some(0.1375)]),
    (2.0, [Some(0.3175), Some(0.2275), Some(0.1825)]),
    (4.0, [Some(0.3725), Some(0.33), Some(0.275)]),
    (8.0, [None, Some(0.415), Some(0.3775)]),
    (16.0, [None, None, None]),
];

/// The strain past which Qk elements of aspect `hx / hy = aspect` may have spurious modes
/// ([`SPURIOUS_ONSET`]): between two tabulated aspects, the smaller of their onsets; below
/// the smallest tabulated aspect, its onset less 0.05 (not measured there); beyond the
/// largest, its onset (0.45 where none was found).
pub fn spurious_onset_strain(order: usize, aspect: f64) -> f64 {
    let k = order.clamp(2, element::MAX_ORDER) - 2;
    let at = |i: usize| SPURIOUS_ONSET[i].1[k].unwrap_or(0.45);
    // An aspect within round-off of a tabulated one is that one (`hx` comes from a sum).
    let near = |a: f64| (aspect - a).abs() <= 1e-9 * a;
    if let Some(i) = SPURIOUS_ONSET.iter().position(|&(a, _)| near(a)) {
        return at(i);
    }
    match SPURIOUS_ONSET.iter().position(|&(a, _)| aspect < a) {
        Some(0) => at(0) - 0.05,
        Some(i) => at(i - 1).min(at(i)),
        None if aspect.is_nan() => at(0) - 0.05,
        None => at(SPURIOUS_ONSET.len() - 1),
    }
}

/// The closed Newton-Cotes weights of degree `k` on `[0, 1]` (`int_0^1 N_a`, `N_a` the Lagrange
/// basis on `k + 1` equally spaced nodes), `k = 2, 3, 4`.
pub fn newton_cotes(k: usize) -> Vec<f64> {
    match k {
        2 => vec![1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0],
        3 => vec![1.0 / 8.0, 3.0 / 8.0, 3.0 / 8.0, 1.0 / 8.0],
        _ => vec![
            7.0 / 90.0,
            32.0 / 90.0,
            12.0 / 90.0,
            32.0 / 90.0,
            7.0 / 90.0,
        ],
    }
}

/// Largest `ndof kd^2` of a strip mesh (the banded `LDL^T` takes `ndof kd^2 / 2`
/// multiply-adds; its storage `ndof (kd + 1)` numbers is then at most `2e10 / kd` numbers):
/// 2.9 s per factorisation on this project's 2-core machine when set (3.3 G multiply-adds/s,
/// `band_profile 14000 1 480`: `n = 84000`, `kd = 480`, 323 MB; a loaded machine), 0.98 s
/// with the column kernels and 0.51 s with the panel kernel on an unloaded one (2026-12-24),
/// so that the largest accepted mesh's critical search (tens of factorisations) finishes in
/// minutes. Not raised with the faster kernel: the memory at the limit, `8 n (kd + 1)` bytes,
/// grows with it (about 3.7 GB at most within [`MAX_ELEMENTS`]). Before this limit a
/// 20000 x 50 Q2 mesh was accepted and aborted allocating 67 GB.
pub const MAX_FACTOR_WORK: f64 = 2e10;

/// Largest grading ratio.
pub const MAX_GRADING: f64 = 1e4;

/// How an end face `X = 0` or `X = L` is supported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaceSupport {
    /// Bonded to a rigid plate (a clamp): `u = 0` on the face. If an end force acts on the
    /// face, the plate moves axially carrying it (`u_X` uniform over the face, `u_Y = 0`).
    Bonded,
    /// Frictionless rigid platen: the face stays plane and perpendicular to the axis (`u_X`
    /// uniform), slides freely in `Y` (zero shear traction). It carries an axial end force as
    /// its resultant (then `u_X` is free), otherwise `u_X = 0`. If no face fixes `Y`, the
    /// rigid transverse translation is removed by holding the midline node's `u_Y` on the
    /// first platen face.
    Platen,
    /// Free face: zero traction, or the dead traction of an applied end load.
    Free,
    /// The midline point of the face held (`u = 0` there), the face otherwise free. An
    /// idealisation: the point force is singular in 2-D elasticity, so local fields near the
    /// pin do not converge; global measures do.
    MidpointPinned,
}

/// The element family of the strip's mesh of rectangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StripElement {
    /// Qk displacement with a discontinuous P(k-1) pressure on each rectangle
    /// ([`element`], `k` = [`StripConfig::order`]); spurious compressed-element instabilities
    /// past [`SPURIOUS_ONSET`].
    #[default]
    Quadrilateral,
    /// Scott-Vogelius: P2 displacement with a discontinuous P1 pressure on the barycentric
    /// split of each rectangle's two triangles ([`alfeld`]; `order` must be 2). No spurious
    /// compressed-element instability, about 3 times the half-bandwidth of Q2.
    ScottVogelius,
}

impl StripElement {
    /// Its name in scene files, the CLI and records.
    pub fn name(self) -> &'static str {
        match self {
            StripElement::Quadrilateral => "quadrilateral",
            StripElement::ScottVogelius => "scott-vogelius",
        }
    }
}

/// A dead load on the strip (units of [`crate::scene`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StripLoad {
    /// End force `F / (mu B H)`: a uniform dead traction `F / H` over the reference face (on a
    /// platen or moving plate: its resultant).
    EndForce {
        /// Which end.
        end: End,
        /// Components `[F_X, F_Y]`.
        force: [f64; 2],
    },
    /// End couple `C / (mu B H^2)`, counter-clockwise positive: the linear dead traction
    /// `t_X = -12 C Y / H^3` over the reference face (free or pinned faces only).
    EndCouple {
        /// Which end.
        end: End,
        /// The couple.
        couple: f64,
    },
    /// Dead load per reference length on the upper face `Y = +H/2`, `q L / (mu B H)`.
    UpperFace {
        /// Components.
        q: [f64; 2],
    },
    /// Body force per reference length, uniform over the thickness (self weight),
    /// `q L / (mu B H)`.
    Body {
        /// Components.
        q: [f64; 2],
    },
}

impl StripLoad {
    fn name(&self) -> &'static str {
        match self {
            StripLoad::EndForce { .. } => "end force",
            StripLoad::EndCouple { .. } => "end couple",
            StripLoad::UpperFace { .. } => "upper-face load",
            StripLoad::Body { .. } => "body force",
        }
    }
}

/// Description of a strip problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StripConfig {
    /// Slenderness `s = L / H`.
    pub slenderness: f64,
    /// Support of the face `X = 0`.
    pub left: FaceSupport,
    /// Support of the face `X = L`.
    pub right: FaceSupport,
    /// Loads; `true` = fixed (not scaled by the load parameter `p`).
    pub loads: Vec<(StripLoad, bool)>,
    /// Elements along the axis.
    pub nx: usize,
    /// Elements across the thickness.
    pub ny: usize,
    /// Displacement polynomial degree `k`, 2..=4 (Qk / P(k-1)-disc; `k ny` must be even so
    /// that the midline is a node row).
    pub order: usize,
    /// Geometric grading towards bonded faces: longest / shortest element length (>= 1).
    pub grading: f64,
    /// The element family (default: Qk / P(k-1)-disc quadrilaterals).
    #[serde(default)]
    pub element: StripElement,
}

impl StripConfig {
    /// An unloaded, uniform Q2 mesh.
    pub fn new(
        slenderness: f64,
        left: FaceSupport,
        right: FaceSupport,
        nx: usize,
        ny: usize,
    ) -> Self {
        Self {
            slenderness,
            left,
            right,
            loads: Vec::new(),
            nx,
            ny,
            order: 2,
            grading: 1.0,
            element: StripElement::Quadrilateral,
        }
    }

    /// The strip between two platens, compressed by `p` (the slab of theory Sec. 9):
    /// `EndForce { Right, [-1, 0] }` scaled, so `p > 0` is compression.
    pub fn platen_column(slenderness: f64, nx: usize, ny: usize) -> Self {
        let mut c = Self::new(
            slenderness,
            FaceSupport::Platen,
            FaceSupport::Platen,
            nx,
            ny,
        );
        c.loads.push((
            StripLoad::EndForce {
                end: End::Right,
                force: [-1.0, 0.0],
            },
            false,
        ));
        c
    }
}

/// Invalid strip description.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StripError {
    /// A parameter outside its valid range.
    #[error("{name} = {value:e} is outside its valid range {range}")]
    OutOfRange {
        /// Which field.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        range: String,
    },
    /// A load the support of its face cannot take.
    #[error("{load} on the {end:?} face is not supported by a {support:?} face: {reason}")]
    UnsupportedLoad {
        /// The load.
        load: &'static str,
        /// Its face.
        end: End,
        /// The face's support.
        support: FaceSupport,
        /// Why.
        reason: &'static str,
    },
    /// The mesh's banded tangent would take more work per factorisation than
    /// [`MAX_FACTOR_WORK`] (and its memory with it).
    #[error(
        "the mesh ({nx} x {ny} elements) is too large for the strip's banded solver: {ndof} \
         unknowns x half-bandwidth {kd} take n kd^2 = {work:.2e} per factorisation (at most \
         {MAX_FACTOR_WORK:.0e}, about 3 s on 2 cores; a search takes tens) and {gb:.1} GB: use \
         fewer elements along or across"
    )]
    TooLarge {
        /// Elements along.
        nx: usize,
        /// Elements across.
        ny: usize,
        /// Unknowns.
        ndof: usize,
        /// Half-bandwidth.
        kd: usize,
        /// `ndof kd^2`.
        work: f64,
        /// The band's storage, GB.
        gb: f64,
    },
    /// The supports leave a rigid-body motion free.
    #[error(
        "supports {left:?} (X = 0) and {right:?} (X = L) leave a rigid-body motion free: {reason}"
    )]
    Mechanism {
        /// Left face.
        left: FaceSupport,
        /// Right face.
        right: FaceSupport,
        /// Which motion.
        reason: &'static str,
    },
}

/// End and midspan quantities of a state (the beam's trace records), nondimensional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StripMeasures {
    /// Axial displacement of the midline point of the face `X = L`, `/ L`.
    pub tip_x: f64,
    /// Transverse displacement of that point, `/ L`.
    pub tip_y: f64,
    /// Rotation of the chord of the face `X = L` (bottom to top corner), rad, ccw positive.
    pub tip_rotation: f64,
    /// Transverse displacement of the midline at `X = L/2`, `/ L`.
    pub mid_deflection: f64,
    /// `(u_X(0) - u_X(L)) / L` of the midline points of the end faces.
    pub end_shortening: f64,
}

/// Local node dof -> list of (global dof, coefficient).
type DofMap = Vec<(usize, f64)>;

#[derive(Debug, Clone)]
struct Elem {
    /// Global node indices (local `a = i + (k + 1) j`) from `conn[first_node..]`.
    first_node: usize,
    /// Global pressure dofs from `pconn[first_pressure..]`.
    first_pressure: usize,
    geo: Geometry,
    /// Left end `X / L`.
    x0: f64,
    /// Row across the thickness (`0..ny`, from the bottom face).
    row: usize,
    /// Scott-Vogelius: the diagonal from `(1, 0)` to `(0, 1)` ([`alfeld::Reference::flipped`]).
    flipped: bool,
}

#[derive(Debug, Clone, Default)]
struct LoadSet {
    /// Global load vector `T^T f`.
    global: Vec<f64>,
    /// `f . offset` (the work of the nodal loads on the prescribed node displacements).
    constant: f64,
}

/// The discretised strip.
#[derive(Debug, Clone)]
pub struct StripDiscretisation {
    config: StripConfig,
    /// Node columns `X / L` (`k nx + 1`).
    xs: Vec<f64>,
    /// Node rows `Y / L` (`k ny + 1`), from `-1/(2s)` to `1/(2s)`.
    ys: Vec<f64>,
    /// Element node lists, `(k + 1)^2` per element.
    conn: Vec<usize>,
    /// Element-private dofs (Qk: the `k (k + 1) / 2` pressure coefficients; Scott-Vogelius:
    /// [`alfeld::PRIVATE`], the inner nodes' displacements then the pressures), per element.
    pconn: Vec<usize>,
    /// Private dofs per element.
    npe: usize,
    node_map: Vec<[DofMap; 2]>,
    node_offset: Vec<[f64; 2]>,
    elements: Vec<Elem>,
    reference: Reference,
    /// The Scott-Vogelius tables (diagonal not flipped, flipped).
    alfeld: Option<Box<[alfeld::Reference; 2]>>,
    ndof: usize,
    /// Half-bandwidth of the band part of the tangent.
    kd: usize,
    /// Dense border rows of the tangent (the plate dofs, numbered last, when numbered by
    /// rows).
    border: usize,
    np: usize,
    fixed: LoadSet,
    scaled: LoadSet,
}

fn check_range(name: &'static str, v: f64, lo: f64, hi: f64) -> Result<f64, StripError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(StripError::OutOfRange {
            name,
            value: v,
            range: format!("[{lo:e}, {hi:e}]"),
        })
    }
}

fn check_count(name: &'static str, v: usize, lo: usize, hi: usize) -> Result<usize, StripError> {
    if v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(StripError::OutOfRange {
            name,
            value: v as f64,
            range: format!("[{lo}, {hi}]"),
        })
    }
}

impl StripDiscretisation {
    /// Validates the description (every field by name, its valid range), builds the mesh and
    /// dof map and assembles the load vectors.
    pub fn new(c: &StripConfig) -> Result<Self, StripError> {
        Self::build(c, [0.0, 0.0], false, None)
    }

    /// As [`Self::new`], with the platens rotated rigidly by `angles = [alpha_0, alpha_L]`
    /// (rad, ccw) about the midline points of their reference faces: the face at `X = 0` lies
    /// on the line through `(0, 0)` with normal `(cos alpha_0, sin alpha_0)`, its position
    /// along that normal held; the platen at `X = L` may translate along its normal
    /// (zero force unless an end force is applied) and both slide freely along themselves.
    /// With `alpha_L = -alpha_0 = theta / 2` and no load this is pure bending by end rotations
    /// (Rivlin). Non-zero angles need `Platen` faces. The dof layout does not depend on the
    /// angles (so states carry over between angles).
    pub fn with_platen_angles(c: &StripConfig, angles: [f64; 2]) -> Result<Self, StripError> {
        Self::build(c, angles, true, None)
    }

    /// [`Self::new`] numbered by node rows (`Some(true)`) or columns (`Some(false)`) whatever
    /// the mesh (tests: the two numberings are one problem).
    #[cfg(test)]
    pub(crate) fn numbered(c: &StripConfig, by_rows: bool) -> Result<Self, StripError> {
        Self::build(c, [0.0, 0.0], false, Some(by_rows))
    }

    /// `by_rows`: the numbering (`None`: along the shorter direction).
    fn build(
        c: &StripConfig,
        angles: [f64; 2],
        rotated: bool,
        by_rows: Option<bool>,
    ) -> Result<Self, StripError> {
        let s = check_range(
            "slenderness",
            c.slenderness,
            SLENDERNESS_RANGE.0,
            SLENDERNESS_RANGE.1,
        )?;
        let nx = check_count("nx (elements along)", c.nx, 1, MAX_ALONG)?;
        let ny = check_count("ny (thickness elements)", c.ny, 1, MAX_ACROSS)?;
        let k = check_count("order", c.order, 2, element::MAX_ORDER)?;
        let sv = c.element == StripElement::ScottVogelius;
        if sv && k != 2 {
            return Err(StripError::OutOfRange {
                name: "order",
                value: k as f64,
                range: "2 for the Scott-Vogelius element (P2 / P1-disc)".into(),
            });
        }
        // The Scott-Vogelius element's band is about that of Q4.
        let limit = max_elements(if sv { element::MAX_ORDER } else { k });
        check_count("nx * ny", nx.saturating_mul(ny), 1, limit)?;
        if !(k * ny).is_multiple_of(2) {
            return Err(StripError::OutOfRange {
                name: "ny (thickness elements)",
                value: ny as f64,
                range: format!("an even number for order {k} (the midline must be a node row)"),
            });
        }
        check_range("grading", c.grading, 1.0, MAX_GRADING)?;
        for (i, a) in angles.iter().enumerate() {
            let name = if i == 0 {
                "platen angle at X = 0"
            } else {
                "platen angle at X = L"
            };
            check_range(name, *a, -1.5, 1.5)?;
            let sup = if i == 0 { c.left } else { c.right };
            if *a != 0.0 && sup != FaceSupport::Platen {
                return Err(StripError::OutOfRange {
                    name,
                    value: *a,
                    range: "0 (the face is not a platen)".into(),
                });
            }
        }
        // Loads: finite values, supported by their faces.
        let mut loaded = [false, false];
        for (load, _) in &c.loads {
            let vals: Vec<f64> = match load {
                StripLoad::EndForce { force, .. } => force.to_vec(),
                StripLoad::EndCouple { couple, .. } => vec![*couple],
                StripLoad::UpperFace { q } | StripLoad::Body { q } => q.to_vec(),
            };
            for v in vals {
                check_range(load.name(), v, -1e300, 1e300)?;
            }
            let face = |end: End| if end == End::Left { c.left } else { c.right };
            match *load {
                StripLoad::EndForce { end, force } => {
                    let sup = face(end);
                    if matches!(sup, FaceSupport::Bonded | FaceSupport::Platen) {
                        if force[1] != 0.0 {
                            return Err(StripError::UnsupportedLoad {
                                load: load.name(),
                                end,
                                support: sup,
                                reason: "the plate is held transversely (bonded) or slides \
                                         freely (platen): a transverse force component has no \
                                         effect; use a free face",
                            });
                        }
                        loaded[end as usize] = true;
                    }
                }
                StripLoad::EndCouple { end, .. } => {
                    let sup = face(end);
                    if matches!(sup, FaceSupport::Bonded | FaceSupport::Platen) {
                        return Err(StripError::UnsupportedLoad {
                            load: load.name(),
                            end,
                            support: sup,
                            reason: "the face's rotation is held, the couple would act on the \
                                     support only; use a free or pinned face",
                        });
                    }
                }
                _ => {}
            }
        }
        // Axial plate dofs: free when loaded; the right platen also when rotated platens ask
        // for zero force.
        let mut plate_free = loaded;
        if rotated && c.right == FaceSupport::Platen {
            plate_free[1] = true;
        }
        Self::check_mechanism(c, plate_free)?;
        let graded = (
            c.left == FaceSupport::Bonded,
            c.right == FaceSupport::Bonded,
        );
        let xb = mesh::boundaries(nx, c.grading, graded.0, graded.1);
        let xs = mesh::lagrange_nodes(&xb, k);
        let ys: Vec<f64> = (0..=k * ny)
            .map(|j| (j as f64 / (k * ny) as f64 - 0.5) / s)
            .collect();
        let (ncol, nrow) = (k * nx + 1, k * ny + 1);
        let nn = element::nodes(k);
        let npe = if sv { alfeld::PRIVATE } else { element::np(k) };
        let node = |col: usize, row: usize| col * nrow + row;
        let mut node_map: Vec<[DofMap; 2]> = vec![[Vec::new(), Vec::new()]; ncol * nrow];
        let mut node_offset = vec![[0.0; 2]; ncol * nrow];
        // The rigid transverse translation: hold one platen midline node when no face fixes Y.
        let y_fixed = matches!(c.left, FaceSupport::Bonded | FaceSupport::MidpointPinned)
            || matches!(c.right, FaceSupport::Bonded | FaceSupport::MidpointPinned);
        let hold_face = if y_fixed {
            None
        } else if c.left == FaceSupport::Platen {
            Some(0)
        } else {
            Some(ncol - 1)
        };
        // Numbered along the shorter direction (see the module's Numbering): node columns
        // (across the thickness inside a column) when `nx >= ny`, else node rows (along `X`
        // inside a row), whose plate dofs, coupled to a whole face column, are the matrix's
        // dense border ([`BandMatrix::zeros_bordered`]).
        let by_rows = by_rows.unwrap_or(nx < ny);
        let mut next = 0usize;
        let mut pconn = vec![0usize; npe * nx * ny];
        // Plate dofs: numbered first in their face column; by rows, placeholders
        // `PLACEHOLDER - f` renumbered last.
        const PLACEHOLDER: usize = usize::MAX;
        let mut plates: [Option<usize>; 2] = [None, None];
        let (nouter, ninner) = if by_rows { (nrow, ncol) } else { (ncol, nrow) };
        for outer in 0..nouter {
            for inner in 0..ninner {
                let (col, row) = if by_rows {
                    (inner, outer)
                } else {
                    (outer, inner)
                };
                let y = ys[row];
                let face = if col == 0 {
                    Some((0usize, c.left))
                } else if col == ncol - 1 {
                    Some((1usize, c.right))
                } else {
                    None
                };
                // A face's plate dof, at its first node.
                let plate = match face {
                    Some((f, FaceSupport::Bonded | FaceSupport::Platen)) if plate_free[f] => {
                        Some(*plates[f].get_or_insert_with(|| {
                            if by_rows {
                                PLACEHOLDER - f
                            } else {
                                next += 1;
                                next - 1
                            }
                        }))
                    }
                    _ => None,
                };
                let n = node(col, row);
                let midline = 2 * row == k * ny;
                match face {
                    None | Some((_, FaceSupport::Free)) => {
                        node_map[n] = [vec![(next, 1.0)], vec![(next + 1, 1.0)]];
                        next += 2;
                    }
                    Some((_, FaceSupport::MidpointPinned)) => {
                        if !midline {
                            node_map[n] = [vec![(next, 1.0)], vec![(next + 1, 1.0)]];
                            next += 2;
                        }
                    }
                    Some((_, FaceSupport::Bonded)) => {
                        if let Some(d) = plate {
                            node_map[n][0] = vec![(d, 1.0)];
                        }
                    }
                    Some((f, FaceSupport::Platen)) => {
                        // u = d n + w tau + Y (tau - e_Y), n = (cos a, sin a), tau = (-sin a, cos a).
                        let (sa, ca) = angles[f].sin_cos();
                        node_offset[n] = [-y * sa, y * (ca - 1.0)];
                        let hold = midline && hold_face == Some(col);
                        let w = if hold {
                            None
                        } else {
                            next += 1;
                            Some(next - 1)
                        };
                        let mut mx = Vec::new();
                        let mut my = Vec::new();
                        if let Some(d) = plate {
                            mx.push((d, ca));
                            if sa != 0.0 {
                                my.push((d, sa));
                            }
                        }
                        if let Some(w) = w {
                            if sa != 0.0 {
                                mx.push((w, -sa));
                            }
                            my.push((w, ca));
                        }
                        node_map[n] = [mx, my];
                    }
                }
            }
            // Private dofs of the elements whose last node line this is (Qk); of those whose
            // middle node line this is (Scott-Vogelius: its 34 private dofs per element would
            // otherwise lie between the next element's first two lines, 80 ny instead of 46 ny
            // of half-bandwidth).
            let line = outer;
            let owner = if sv {
                (line % 2 == 1).then_some(line / 2)
            } else {
                (line >= k && line % k == 0).then(|| line / k - 1)
            };
            if let Some(o) = owner {
                // The elements of element row (by rows) or column `o`, `e * ny + r`.
                for t in 0..if by_rows { nx } else { ny } {
                    let el = if by_rows { t * ny + o } else { o * ny + t };
                    let first = el * npe;
                    for slot in pconn[first..first + npe].iter_mut() {
                        *slot = next;
                        next += 1;
                    }
                }
            }
        }
        // By rows: the plate dofs last (the border), in face order.
        let mut border = 0usize;
        if by_rows {
            let mut id = [0usize; 2];
            for (f, pl) in plates.iter().enumerate() {
                if pl.is_some() {
                    id[f] = next;
                    next += 1;
                    border += 1;
                }
            }
            for m in node_map.iter_mut().flat_map(|m| m.iter_mut()) {
                for (g, _) in m.iter_mut() {
                    if *g > PLACEHOLDER - 2 {
                        *g = id[PLACEHOLDER - *g];
                    }
                }
            }
        }
        let ndof = next;
        let mut elements = Vec::with_capacity(nx * ny);
        let mut conn = Vec::with_capacity(nn * nx * ny);
        let mut kd = 0usize;
        for e in 0..nx {
            for r in 0..ny {
                let first_node = conn.len();
                for j in 0..=k {
                    for i in 0..=k {
                        conn.push(node(k * e + i, k * r + j));
                    }
                }
                let first_pressure = (e * ny + r) * npe;
                let pd = &pconn[first_pressure..first_pressure + npe];
                let mut lo = usize::MAX;
                let mut hi = 0usize;
                for g in conn[first_node..]
                    .iter()
                    .flat_map(|&n| node_map[n].iter().flatten().map(|(g, _)| *g))
                    .chain(pd.iter().cloned())
                {
                    // (The border's dofs are not in the band.)
                    if g < ndof - border {
                        lo = lo.min(g);
                        hi = hi.max(g);
                    }
                }
                kd = kd.max(hi.saturating_sub(lo));
                elements.push(Elem {
                    first_node,
                    first_pressure,
                    geo: Geometry {
                        hx: xb[e + 1] - xb[e],
                        hy: 1.0 / (s * ny as f64),
                        s,
                    },
                    x0: xb[e],
                    row: r,
                    // Diagonals mirrored about the midline and mid-span: a symmetric mesh.
                    flipped: (2 * r >= ny) != (2 * e >= nx),
                });
            }
        }
        // Too large for the banded solver: before its tangent or load vectors are allocated.
        let work = ndof as f64 * (kd as f64).powi(2);
        if work > MAX_FACTOR_WORK {
            return Err(StripError::TooLarge {
                nx,
                ny,
                ndof,
                kd,
                work,
                gb: ndof as f64 * (kd + 1) as f64 * 8e-9,
            });
        }
        let mut d = Self {
            config: c.clone(),
            xs,
            ys,
            conn,
            pconn,
            npe,
            node_map,
            node_offset,
            elements,
            reference: Reference::new(k),
            alfeld: sv
                .then(|| Box::new([alfeld::Reference::new(false), alfeld::Reference::new(true)])),
            ndof,
            kd,
            border,
            np: if sv { alfeld::NP } else { npe } * nx * ny,
            fixed: LoadSet::default(),
            scaled: LoadSet::default(),
        };
        d.fixed = d.load_set(true);
        d.scaled = d.load_set(false);
        Ok(d)
    }

    fn check_mechanism(c: &StripConfig, plate_free: [bool; 2]) -> Result<(), StripError> {
        use FaceSupport::*;
        let err = |reason| {
            Err(StripError::Mechanism {
                left: c.left,
                right: c.right,
                reason,
            })
        };
        let fixes_axial = |sup: FaceSupport, free: bool| match sup {
            Bonded | Platen => !free,
            MidpointPinned => true,
            Free => false,
        };
        if !fixes_axial(c.left, plate_free[0]) && !fixes_axial(c.right, plate_free[1]) {
            return err("axial translation (no face holds X; an end force on a plate frees it)");
        }
        let rot = matches!(c.left, Bonded | Platen)
            || matches!(c.right, Bonded | Platen)
            || (c.left == MidpointPinned && c.right == MidpointPinned);
        if !rot {
            return err("rotation (a single pinned point)");
        }
        Ok(())
    }

    /// The description.
    pub fn config(&self) -> &StripConfig {
        &self.config
    }

    /// Slenderness `L / H`.
    pub fn slenderness(&self) -> f64 {
        self.config.slenderness
    }

    /// Number of unknowns (displacement, plate and pressure dofs).
    pub fn ndof(&self) -> usize {
        self.ndof
    }

    /// Half-bandwidth of the tangent.
    pub fn bandwidth(&self) -> usize {
        self.kd
    }

    /// Number of pressure dofs `n_p`: the negative pivots the saddle-point tangent owes to the
    /// multiplier (stability index = negative pivots - `n_p`).
    pub fn constraint_count(&self) -> usize {
        self.np
    }

    /// Node columns `X / L` and rows `Y / L`.
    pub fn node_coordinates(&self) -> (&[f64], &[f64]) {
        (&self.xs, &self.ys)
    }

    /// Global pressure dofs of every element (element `e * ny + r`, `r` across).
    pub fn pressure_dofs(&self) -> impl Iterator<Item = &[usize]> + '_ {
        let first = if self.alfeld.is_some() {
            alfeld::FIRST_PRESSURE
        } else {
            0
        };
        self.pconn.chunks(self.npe).map(move |c| &c[first..])
    }

    /// The element family.
    pub fn element(&self) -> StripElement {
        self.config.element
    }

    /// The Scott-Vogelius tables of an element.
    fn alfeld_of(&self, el: &Elem) -> Option<&alfeld::Reference> {
        self.alfeld.as_ref().map(|r| &r[el.flipped as usize])
    }

    /// The displacement degree `k` of the elements.
    pub fn order(&self) -> usize {
        self.config.order
    }

    fn nodes_of(&self, el: &Elem) -> &[usize] {
        &self.conn[el.first_node..el.first_node + element::nodes(self.config.order)]
    }

    /// The element's private dofs (see `pconn`).
    fn pdofs_of(&self, el: &Elem) -> &[usize] {
        &self.pconn[el.first_pressure..el.first_pressure + self.npe]
    }

    fn node_index(&self, col: usize, row: usize) -> usize {
        col * self.ys.len() + row
    }

    /// Displacement `/ L` of node `(col, row)` in state `u`.
    pub fn node_displacement(&self, u: &[f64], col: usize, row: usize) -> [f64; 2] {
        self.nodal(u, self.node_index(col, row))
    }

    fn nodal(&self, u: &[f64], n: usize) -> [f64; 2] {
        let m = &self.node_map[n];
        let o = self.node_offset[n];
        [
            o[0] + m[0].iter().map(|&(g, c)| c * u[g]).sum::<f64>(),
            o[1] + m[1].iter().map(|&(g, c)| c * u[g]).sum::<f64>(),
        ]
    }

    /// The dofs that best represent (least squares per node) the displacement field
    /// `disp(X, Y)` (`/ L`) and the pressure `pressure(X, Y)` (`/ mu`, interpolated exactly
    /// when linear). Exact for any field the dof map can represent (e.g. homogeneous states).
    pub fn interpolate(
        &self,
        disp: impl Fn(f64, f64) -> [f64; 2],
        pressure: impl Fn(f64, f64) -> f64,
    ) -> Vec<f64> {
        let mut u = vec![0.0; self.ndof];
        let nrow = self.ys.len();
        for (col, &x) in self.xs.iter().enumerate() {
            // Face dofs are shared by the column: solve the column's least-squares problem.
            let mut rows: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
            for (row, &y) in self.ys.iter().enumerate() {
                let n = col * nrow + row;
                let v = disp(x, y);
                for (k, vk) in v.iter().enumerate() {
                    if !self.node_map[n][k].is_empty() {
                        rows.push((self.node_map[n][k].clone(), vk - self.node_offset[n][k]));
                    }
                }
            }
            let mut dofs: Vec<usize> = rows
                .iter()
                .flat_map(|(m, _)| m.iter().map(|p| p.0))
                .collect();
            dofs.sort_unstable();
            dofs.dedup();
            let m = dofs.len();
            if m == 0 {
                continue;
            }
            let mut a = faer::Mat::<f64>::zeros(m, m);
            let mut b = faer::Mat::<f64>::zeros(m, 1);
            for (map, v) in &rows {
                for &(gi, ci) in map {
                    let i = dofs.binary_search(&gi).unwrap_or(0);
                    b[(i, 0)] += ci * v;
                    for &(gj, cj) in map {
                        let j = dofs.binary_search(&gj).unwrap_or(0);
                        a[(i, j)] += ci * cj;
                    }
                }
            }
            use faer::prelude::*;
            let x = a.partial_piv_lu().solve(&b);
            for (i, g) in dofs.iter().enumerate() {
                u[*g] = x[(i, 0)];
            }
        }
        for el in &self.elements {
            let (hx, hy) = (el.geo.hx, el.geo.hy);
            let pd = self.pdofs_of(el);
            if let Some(r) = self.alfeld_of(el) {
                // Inner nodes' displacements; each triangle's linear pressure from its
                // vertex values (`c0` the mean, `c1 = p1 - p0`, `c2 = p2 - p0`).
                let at =
                    |x: [f64; 2]| (el.x0 + x[0] * hx, self.ys[0] + hy * (el.row as f64 + x[1]));
                for (b, x) in r.node_xi[alfeld::GRID_NODES..].iter().enumerate() {
                    let (xx, yy) = at(*x);
                    let v = disp(xx, yy);
                    u[pd[2 * b]] = v[0];
                    u[pd[2 * b + 1]] = v[1];
                }
                for (t, nodes) in r.tri.iter().enumerate() {
                    let pv: [f64; 3] = std::array::from_fn(|i| {
                        let (xx, yy) = at(r.node_xi[nodes[i]]);
                        pressure(xx, yy)
                    });
                    let c = &pd[alfeld::FIRST_PRESSURE + 3 * t..];
                    u[c[0]] = (pv[0] + pv[1] + pv[2]) / 3.0 - 1.0;
                    u[c[1]] = pv[1] - pv[0];
                    u[c[2]] = pv[2] - pv[0];
                }
                continue;
            }
            let xc = el.x0 + hx / 2.0;
            let yc = self.ys[0] + hy * (el.row as f64 + 0.5);
            let p0 = pressure(xc, yc);
            // Constant and linear Legendre coefficients; the higher ones stay 0.
            u[pd[0]] = p0 - 1.0;
            u[pd[1]] = 0.5 * (pressure(xc + hx / 2.0, yc) - pressure(xc - hx / 2.0, yc));
            u[pd[2]] = 0.5 * (pressure(xc, yc + hy / 2.0) - pressure(xc, yc - hy / 2.0));
        }
        u
    }

    fn gather(&self, el: &Elem, u: &[f64]) -> ([f64; MAX_NU], [f64; MAX_PRIVATE]) {
        let mut ue = [0.0; MAX_NU];
        for (a, &n) in self.nodes_of(el).iter().enumerate() {
            let d = self.nodal(u, n);
            ue[2 * a] = d[0];
            ue[2 * a + 1] = d[1];
        }
        // The first (mean) pressure dof is `pi - 1`: the zero vector is the stress-free
        // reference; Scott-Vogelius: that of each triangle.
        let mut pe = [0.0; MAX_PRIVATE];
        for (slot, &g) in pe.iter_mut().zip(self.pdofs_of(el)) {
            *slot = u[g];
        }
        if self.alfeld.is_some() {
            for t in 0..alfeld::TRIANGLES {
                pe[alfeld::FIRST_PRESSURE + 3 * t] += 1.0;
            }
        } else {
            pe[0] += 1.0;
        }
        (ue, pe)
    }

    fn limit(&self, ie: usize, el: &Elem, point: usize, det: f64) -> EvalError {
        let x = match self.alfeld_of(el) {
            Some(r) => el.x0 + r.xi[point] * el.geo.hx,
            None => el.x0 + (self.reference.xi[point] + 1.0) * el.geo.hx / 2.0,
        };
        let limit = if det.is_finite() {
            LawLimit::InvertedElement { det }
        } else {
            LawLimit::NonFinite {
                name: "det F",
                value: det,
            }
        };
        EvalError {
            element: ie,
            x,
            limit,
        }
    }

    /// Lagrangian `Pi`, residual `R = dPi/d(u, pi)` and saddle-point tangent (see the module
    /// documentation). Fails with the first Gauss point where `det F <= 0` (an inverted
    /// element), reported as [`LawLimit::InvertedElement`].
    pub fn evaluate(&self, u: &[f64], p: f64, need: Need) -> Result<Evaluation, EvalError> {
        let mut k = need
            .tangent
            .then(|| BandMatrix::zeros_bordered(self.ndof, self.kd, self.border));
        let mut r = if need.residual {
            vec![0.0; self.ndof]
        } else {
            Vec::new()
        };
        let mut energy = 0.0;
        let order = self.config.order;
        let nu = element::nu(order);
        let nl = if self.alfeld.is_some() {
            alfeld::NL
        } else {
            element::nl(order)
        };
        let mut ge_buf = [0.0; MAX_NL];
        let mut ke_buf = vec![0.0; MAX_NL * MAX_NL];
        let ge = &mut ge_buf[..nl];
        let ke = &mut ke_buf[..nl * nl];
        let mut pmap = [(0usize, 1.0f64); MAX_PRIVATE];
        for (ie, el) in self.elements.iter().enumerate() {
            let (ue, pe) = self.gather(el, u);
            ge.iter_mut().for_each(|v| *v = 0.0);
            if need.tangent {
                ke.iter_mut().for_each(|v| *v = 0.0);
            }
            let (ge_in, ke_in) = (
                need.residual.then_some(&mut *ge),
                need.tangent.then_some(&mut *ke),
            );
            energy += match self.alfeld_of(el) {
                Some(r) => alfeld::evaluate(r, &el.geo, &ue, &pe, ge_in, ke_in),
                None => element::evaluate(&self.reference, &el.geo, &ue, &pe, ge_in, ke_in),
            }
            .map_err(|inv| self.limit(ie, el, inv.point, inv.det))?;
            for (slot, &g) in pmap.iter_mut().zip(self.pdofs_of(el)) {
                slot.0 = g;
            }
            let nodes = self.nodes_of(el);
            let map_of = |l: usize| -> &[(usize, f64)] {
                if l < nu {
                    &self.node_map[nodes[l / 2]][l % 2]
                } else {
                    std::slice::from_ref(&pmap[l - nu])
                }
            };
            if need.residual {
                for (l, g) in ge.iter().enumerate() {
                    for &(gl, c) in map_of(l) {
                        r[gl] += c * g;
                    }
                }
            }
            if let Some(k) = k.as_mut() {
                // Where every local dof has one (global dof, coefficient), as in every element
                // away from supports and plates: the same operations in the same order,
                // without walking the maps per entry.
                let mut one = [(0usize, 0.0f64); MAX_NL];
                let mut single = true;
                for (l, slot) in one[..nl].iter_mut().enumerate() {
                    match map_of(l) {
                        [e] => *slot = *e,
                        _ => single = false,
                    }
                }
                if single {
                    for (l1, row) in ke.chunks_exact(nl).enumerate() {
                        let (g1, c1) = one[l1];
                        for (&v, &(g2, c2)) in row.iter().zip(&one[..nl]) {
                            if v != 0.0 && g1 >= g2 {
                                k.add(g1, g2, c1 * c2 * v);
                            }
                        }
                    }
                } else {
                    for l1 in 0..nl {
                        let m1 = map_of(l1);
                        for l2 in 0..nl {
                            let v = ke[l1 * nl + l2];
                            if v == 0.0 {
                                continue;
                            }
                            for &(g1, c1) in m1 {
                                for &(g2, c2) in map_of(l2) {
                                    if g1 >= g2 {
                                        k.add(g1, g2, c1 * c2 * v);
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        for (set, scale) in [(&self.fixed, 1.0), (&self.scaled, p)] {
            if scale == 0.0 {
                continue;
            }
            energy -= scale * set.constant;
            for (g, f) in set.global.iter().enumerate() {
                energy -= scale * f * u[g];
                if need.residual {
                    r[g] -= scale * f;
                }
            }
        }
        Ok(Evaluation {
            energy,
            residual: r,
            tangent: k,
        })
    }

    /// `dR/dp = -f_ref` (dead loads: independent of `u`).
    pub fn load_derivative(&self, _u: &[f64]) -> Vec<f64> {
        self.scaled.global.iter().map(|f| -f).collect()
    }

    /// The reference load vector `f_ref`.
    pub fn reference_load(&self) -> &[f64] {
        &self.scaled.global
    }

    /// The fixed load vector.
    pub fn fixed_load(&self) -> &[f64] {
        &self.fixed.global
    }

    /// Largest load entry at `p` (as `Discretisation::force_scale`).
    pub fn force_scale(&self, p: f64) -> f64 {
        self.fixed
            .global
            .iter()
            .zip(&self.scaled.global)
            .fold(0.0f64, |m, (f, r)| m.max((f + p * r).abs()))
            .max(f64::MIN_POSITIVE)
    }

    /// The compressive strain past which this mesh's elements may have spurious
    /// compressed-element modes: [`spurious_onset_strain`] at the degree and the smallest
    /// element aspect `hx / hy` of the mesh; `None` for the Scott-Vogelius element, which has
    /// none ([`alfeld`]).
    pub fn spurious_onset_strain(&self) -> Option<f64> {
        if self.alfeld.is_some() {
            return None;
        }
        let aspect = self
            .elements
            .iter()
            .map(|e| e.geo.hx / e.geo.hy)
            .fold(f64::INFINITY, f64::min);
        Some(spurious_onset_strain(self.config.order, aspect))
    }

    /// The smallest principal stretch of `F` over every Gauss point of the mesh (1 in the
    /// reference state; compare [`Self::spurious_onset_strain`]).
    pub fn min_principal_stretch(&self, u: &[f64]) -> f64 {
        self.elements
            .iter()
            .map(|el| {
                let (ue, pe) = self.gather(el, u);
                match self.alfeld_of(el) {
                    Some(r) => alfeld::min_principal_stretch(r, &el.geo, &ue, &pe),
                    None => element::min_principal_stretch(&self.reference, &el.geo, &ue),
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Element `e` along the axis and its parent coordinate `xi in [-1, 1]` at `X / L = x`.
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let k = self.config.order;
        let x = x.clamp(0.0, 1.0);
        let mut e = 0;
        while e + 1 < self.config.nx && self.xs[k * (e + 1)] < x {
            e += 1;
        }
        let (xa, xb) = (self.xs[k * e], self.xs[k * (e + 1)]);
        (e, 2.0 * (x - xa) / (xb - xa) - 1.0)
    }

    /// Midline displacement at `X / L = x` (1-D Lagrange interpolation of degree `k` along the
    /// midline row).
    fn midline(&self, u: &[f64], x: f64) -> [f64; 2] {
        let k = self.config.order;
        let mid = (self.ys.len() - 1) / 2;
        let (e, xi) = self.locate(x);
        let (n, _) = crate::shape::lagrange(k, xi);
        let mut out = [0.0; 2];
        for (i, ni) in n.iter().enumerate() {
            let d = self.node_displacement(u, k * e + i, mid);
            out[0] += ni * d[0];
            out[1] += ni * d[1];
        }
        out
    }

    /// The beam's trace quantities of state `u`.
    pub fn measures(&self, u: &[f64]) -> StripMeasures {
        let last = self.xs.len() - 1;
        let top = self.ys.len() - 1;
        let tip = self.midline(u, 1.0);
        let base = self.midline(u, 0.0);
        let mid = self.midline(u, 0.5);
        let ub = self.node_displacement(u, last, 0);
        let ut = self.node_displacement(u, last, top);
        // Current chord bottom -> top: reference (0, 1/s) plus the displacement difference.
        let dx = ut[0] - ub[0];
        let dy = self.ys[top] - self.ys[0] + ut[1] - ub[1];
        StripMeasures {
            tip_x: tip[0],
            tip_y: tip[1],
            tip_rotation: (-dx).atan2(dy),
            mid_deflection: mid[1],
            end_shortening: base[0] - tip[0],
        }
    }

    /// Node-space loads of one kind (fixed or scaled), then `T^T f` and `f . offset`.
    fn load_set(&self, fixed: bool) -> LoadSet {
        let s = self.config.slenderness;
        let nn = self.node_map.len();
        let mut f = vec![[0.0f64; 2]; nn];
        let nrow = self.ys.len();
        let ncol = self.xs.len();
        let last = ncol - 1;
        // Nodal weights int N_a / h of the 1-D Lagrange element of degree k on its k + 1
        // equally spaced nodes: the closed Newton-Cotes weights (Simpson's (1, 4, 1) / 6, the
        // 3/8 rule, Boole's (7, 32, 12, 32, 7) / 90), written out so that Q2 loads are exact
        // to the last bit (`strip::tests` checks them against Gauss integration).
        let k = self.config.order;
        let simpson = newton_cotes(k);
        let (gx, gw) = crate::quadrature::gauss_legendre(k + 1);
        let hy = 1.0 / (s * self.config.ny as f64);
        // Loads on the Scott-Vogelius element's inner nodes: (global dof, value).
        let mut inner: Vec<(usize, f64)> = Vec::new();
        for (load, fx) in &self.config.loads {
            if *fx != fixed {
                continue;
            }
            match *load {
                StripLoad::EndForce { end, force } => {
                    // Uniform traction F / H over the face: nodal s F int N dY.
                    let col = if end == End::Left { 0 } else { last };
                    for r in 0..self.config.ny {
                        for (j, wj) in simpson.iter().enumerate() {
                            let n = col * nrow + k * r + j;
                            f[n][0] += s * force[0] * wj * hy;
                            f[n][1] += s * force[1] * wj * hy;
                        }
                    }
                }
                StripLoad::EndCouple { end, couple } => {
                    // t_X = -12 C Y / H^3: nodal -12 C s^2 int Y N dY (Y / L); exact by
                    // (k + 1)-point Gauss (integrand of degree k + 1).
                    let col = if end == End::Left { 0 } else { last };
                    for r in 0..self.config.ny {
                        let y0 = self.ys[k * r];
                        for (xi, w) in gx.iter().zip(&gw) {
                            let (n, _) = crate::shape::lagrange(k, *xi);
                            let y = y0 + (xi + 1.0) * hy / 2.0;
                            for (j, nj) in n.iter().enumerate() {
                                let node = col * nrow + k * r + j;
                                f[node][0] += -12.0 * couple * s * s * y * nj * w * hy / 2.0;
                            }
                        }
                    }
                }
                StripLoad::UpperFace { q } => {
                    for e in 0..self.config.nx {
                        let h = self.xs[k * (e + 1)] - self.xs[k * e];
                        for (i, wi) in simpson.iter().enumerate() {
                            let n = (k * e + i) * nrow + nrow - 1;
                            f[n][0] += q[0] * wi * h;
                            f[n][1] += q[1] * wi * h;
                        }
                    }
                }
                StripLoad::Body { q } if self.alfeld.is_some() => {
                    // s q int int N dX dY with the split's P2 weights; the inner nodes'
                    // share goes straight to their private dofs.
                    for el in &self.elements {
                        let Some(r) = self.alfeld_of(el) else {
                            continue;
                        };
                        let nodes = self.nodes_of(el);
                        let pd = self.pdofs_of(el);
                        let area = s * el.geo.hx * el.geo.hy;
                        for (a, wa) in r.load_weights.iter().enumerate() {
                            let w = wa * area;
                            if a < alfeld::GRID_NODES {
                                f[nodes[a]][0] += q[0] * w;
                                f[nodes[a]][1] += q[1] * w;
                            } else {
                                let b = a - alfeld::GRID_NODES;
                                inner.push((pd[2 * b], q[0] * w));
                                inner.push((pd[2 * b + 1], q[1] * w));
                            }
                        }
                    }
                }
                StripLoad::Body { q } => {
                    // s q int int N dX dY: tensor weights per element.
                    for el in &self.elements {
                        let nodes = self.nodes_of(el);
                        for j in 0..=k {
                            for i in 0..=k {
                                let n = nodes[i + (k + 1) * j];
                                let w = s * simpson[i] * simpson[j] * el.geo.hx * el.geo.hy;
                                f[n][0] += q[0] * w;
                                f[n][1] += q[1] * w;
                            }
                        }
                    }
                }
            }
        }
        let mut global = vec![0.0; self.ndof];
        for (g, v) in inner {
            global[g] += v;
        }
        let mut constant = 0.0;
        for (n, fv) in f.iter().enumerate() {
            for (k, fk) in fv.iter().enumerate() {
                for &(g, c) in &self.node_map[n][k] {
                    global[g] += c * fk;
                }
                constant += fk * self.node_offset[n][k];
            }
        }
        LoadSet { global, constant }
    }
}
