//! Branch following: pseudo-arclength continuation of `R(u, p) = 0` through folds and branch
//! points, with the stability index at every point, special points localised, and branch
//! switching (issue 4).
//!
//! Problem, options and result are separate values (BifurcationKit.jl style):
//! - the problem is a [`Discretisation`] (any scene of `softbeam-incremental`) and a start;
//! - [`ContinuationOptions`] is plain, validated data ([`ContinuationOptions::validate`]);
//! - [`Continuation`] is an iterator of [`BranchPoint`]s, each delivered as soon as it is
//!   computed; [`Continuation::run`] / [`Continuation::run_with`] collect them into a
//!   [`Branch`] with the [`StopReason`]. A failure never discards computed points: it becomes the
//!   stop reason.
//!
//! Algorithms ([`palc`]): bordered Newton corrector on the pseudo-arclength system, tangent
//! predictor from the same bordered system, step control from the corrector effort and the
//! angle between successive tangents. Cost per corrector iteration: one assembly, one banded
//! `LDL^T` (`O(n kd^2)`) and two banded solves (`O(n kd)`), i.e. `O(N)` per step.
//!
//! Special points ([`events`]): folds (sign change of `dp/ds`), branch points (change of the
//! `LDL^T` inertia without a fold), the law's limits (first loss of convexity at a Gauss point;
//! the law's domain left), each localised on the step length between the bracketing points.
//!
//! Branch switching ([`switching`]): at a simple branch point along the null vector of `K`,
//! both directions of a pitchfork; from the straight state of a column onto mode `n`.
//!
//! Two-parameter continuation ([`two_parameter`]): the critical load of a column traced in
//! the slenderness, `p_cr(L/H)`, with the existence thresholds as typed ends.

pub mod events;
pub mod measure;
pub mod options;
pub mod palc;
pub mod switching;
pub mod two_parameter;

pub use measure::{axial_force_mid, load_ei, measures, Measures};
pub use options::{
    ContinuationOptions, Direction, Method, MonitorBound, OptionsError, Predictor, Quantity,
    MAX_POINTS,
};
pub use palc::{Branch, Continuation, ContinuationError, LagStats, Tangent};
pub use switching::{
    fundamental_critical_state, switch_at, switch_from_critical, CriticalState, SwitchError,
};
pub use two_parameter::{
    critical_curve, critical_curve_of, critical_curve_with, CriticalCurve, CurveError,
    CurveFailure, CurveOptions, CurveOptionsError, CurvePoint, CurveSpecial, CurveStop,
    SlendernessDirection,
};

use softbeam_incremental::linsolve::SingularTangent;
use softbeam_incremental::{Discretisation, EvalError};
use softbeam_model::Strain;

/// Which kind of law limit was met.
#[derive(Debug, Clone, PartialEq)]
pub enum LawLimitEvent {
    /// A section first became non-convex (`SectionLaw::is_convex` false at a Gauss point),
    /// e.g. the paper's truncated law past `5 kappa^2 H^2 = a^8 + 3 a^4` (theory Sec. 4); the
    /// path continues unless [`ContinuationOptions::stop_at_convexity_loss`].
    NonConvex {
        /// Position `X / L` of the first non-convex Gauss point.
        x: f64,
        /// Its strain.
        strain: Strain,
    },
    /// The corrector left the law's domain at the smallest step: the run stops.
    Domain(EvalError),
}

/// Kind of a special point.
#[derive(Debug, Clone, PartialEq)]
pub enum SpecialKind {
    /// Limit point: `dp/ds` changes sign.
    Fold,
    /// Bifurcation point: the stability index changes without a fold.
    BranchPoint,
    /// A limit of the section law.
    LawLimit(LawLimitEvent),
}

impl SpecialKind {
    /// Short name: `fold`, `branch_point`, `limit`.
    pub fn name(&self) -> &'static str {
        match self {
            SpecialKind::Fold => "fold",
            SpecialKind::BranchPoint => "branch_point",
            SpecialKind::LawLimit(_) => "limit",
        }
    }
}

/// A special point of a branch, with its bracket and whether localisation converged.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecialPoint {
    /// What it is.
    pub kind: SpecialKind,
    /// Load parameter at the localised point.
    pub p: f64,
    /// Pseudo-arclength at the localised point.
    pub s: f64,
    /// Loads at the ends of the final bracket.
    pub bracket_p: (f64, f64),
    /// Arclengths at the ends of the final bracket.
    pub bracket_s: (f64, f64),
    /// True when the bracket shrank to the localisation tolerance.
    pub localised: bool,
    /// Localisation iterations (corrector solves).
    pub iterations: usize,
    /// Stability index before and after (the bracketing points).
    pub index_change: (Option<usize>, Option<usize>),
    /// Branch points: the eigenvalue of `K` nearest zero at the localised point.
    pub eigenvalue: Option<f64>,
    /// Branch points: the unit null vector of `K` (for switching).
    pub null_vector: Option<Vec<f64>>,
    /// Branch points: the unit tangent of the traced branch there (for switching).
    pub branch_tangent: Option<Tangent>,
}

/// One accepted point of a branch.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPoint {
    /// Position in the delivered sequence (0 = start).
    pub step: usize,
    /// Load parameter `p`.
    pub p: f64,
    /// The state (unknowns of the discretisation).
    pub u: Vec<f64>,
    /// Pseudo-arclength from the start.
    pub s: f64,
    /// `dp/ds` of the unit tangent (its sign changes at folds).
    pub dp_ds: f64,
    /// Number of negative eigenvalues of `K` (from the `LDL^T` inertia; 0 = stable); `None`
    /// when `LDL^T` without pivoting failed. At a localised fold or branch point one eigenvalue
    /// is zero to the localisation tolerance, so the index there may be either neighbour's.
    pub stability_index: Option<usize>,
    /// `||R||_inf` at the point.
    pub residual: f64,
    /// Corrector iterations.
    pub newton_iterations: usize,
    /// Step length that produced the point (0 at the start).
    pub ds: f64,
    /// Set when the point is a localised special point.
    pub special: Option<SpecialPoint>,
}

impl BranchPoint {
    /// True when the point is known to be stable (index 0).
    pub fn is_stable(&self) -> Option<bool> {
        self.stability_index.map(|i| i == 0)
    }
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The state left the law's domain and damping could not bring it back.
    LawLimit(EvalError),
    /// An unshearable element's tangent reversed (see `Discretisation::step_is_continuous`).
    Discontinuous,
    /// The corrector did not converge (or stopped contracting).
    Diverged {
        /// Iterations done.
        iterations: usize,
        /// Last `||R||_inf`.
        residual: f64,
    },
    /// The tangent or the bordered system was singular.
    Singular(SingularTangent),
    /// The angle between successive tangents exceeded the limit.
    Angle {
        /// The angle (rad).
        angle: f64,
    },
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepFailure::LawLimit(e) => write!(f, "{e}"),
            StepFailure::Discontinuous => write!(f, "centreline tangent reversed in one step"),
            StepFailure::Diverged {
                iterations,
                residual,
            } => write!(
                f,
                "corrector diverged after {iterations} iterations (||R||_inf = {residual:.3e})"
            ),
            StepFailure::Singular(e) => write!(f, "{e}"),
            StepFailure::Angle { angle } => write!(f, "tangent turned by {angle:.3} rad"),
        }
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// The load reached `p_min` or `p_max` (the last point is on the bound).
    LoadBound {
        /// The bound reached.
        p: f64,
    },
    /// `max_points` points were delivered.
    MaxPoints,
    /// The monitored quantity reached its bound (the last point is on it).
    MonitorBound {
        /// The monitored value at the last point.
        value: f64,
    },
    /// The law's domain was left at the smallest step (also reported as a
    /// [`SpecialKind::LawLimit`] special point).
    LawLimit {
        /// The evaluation error.
        error: EvalError,
    },
    /// A section became non-convex and the options asked to stop there.
    ConvexityLoss {
        /// Position `X / L`.
        x: f64,
        /// Its strain.
        strain: Strain,
    },
    /// A step failed at the smallest step length.
    StepTooSmall {
        /// The step length tried last.
        ds: f64,
        /// The last failure.
        cause: StepFailure,
    },
    /// The observer asked to stop.
    Observer,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StopReason::LoadBound { p } => write!(f, "load bound p = {p} reached"),
            StopReason::MaxPoints => write!(f, "maximum number of points reached"),
            StopReason::MonitorBound { value } => write!(f, "monitor bound reached ({value})"),
            StopReason::LawLimit { error } => write!(f, "law limit reached: {error}"),
            StopReason::ConvexityLoss { x, strain } => write!(
                f,
                "section at X/L = {x:.6} lost convexity (a - 1 = {:.4e}, gamma = {:.4e}, kappa H = {:.4e})",
                strain.ext, strain.gamma, strain.kappa
            ),
            StopReason::StepTooSmall { ds, cause } => {
                write!(f, "step too small (ds = {ds:.3e}): {cause}")
            }
            StopReason::Observer => write!(f, "stopped by the observer"),
        }
    }
}

/// The first non-convex Gauss point of state `u`, if any (none for a problem without a
/// section law, such as the plane-strain strip: its instabilities show in the stability
/// index only).
pub fn first_non_convex(disc: &Discretisation, u: &[f64]) -> Option<(f64, Strain)> {
    disc.first_non_convex(u)
}

/// `Some(strain)` when state `u`'s largest compressive principal strain passes the onset of
/// the discretisation's own spurious instabilities
/// ([`DiscreteProblem::spurious_onset_strain`](softbeam_incremental::DiscreteProblem::spurious_onset_strain);
/// the strip's elements, never a beam): past it the stability index counts the elements'
/// modes as well as the continuum's, so its changes are not located as branch points.
pub fn past_spurious_onset(disc: &Discretisation, u: &[f64]) -> Option<f64> {
    let onset = disc.spurious_onset_strain()?;
    disc.max_compressive_strain(u).filter(|&e| e > onset)
}

/// The Gauss point of state `u` with the smallest
/// [`SectionLaw::convexity_margin`](softbeam_model::SectionLaw::convexity_margin) (none without a
/// section law): at a located convexity loss, the point that loses it, also where round-off
/// leaves its margin a hair above zero and [`first_non_convex`] finds none.
pub(crate) fn least_convex(disc: &Discretisation, u: &[f64]) -> Option<(f64, Strain)> {
    let law = disc.law()?;
    disc.strains(u)
        .into_iter()
        .map(|(x, e)| (law.convexity_margin(&e), x, e))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, x, e)| (x, e))
}

/// The smallest [`SectionLaw::convexity_margin`](softbeam_model::SectionLaw::convexity_margin)
/// over the Gauss points of state `u` (none without a section law): a continuous test function
/// whose sign change locates the first convexity loss.
pub(crate) fn convexity_margin(disc: &Discretisation, u: &[f64]) -> Option<f64> {
    let law = disc.law()?;
    Some(
        disc.strains(u)
            .iter()
            .map(|(_, e)| law.convexity_margin(e))
            .fold(f64::INFINITY, f64::min),
    )
}
