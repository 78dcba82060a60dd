//! Branch switching: onto the bifurcated branch at a simple branch point, and from the straight
//! state of a column directly onto mode `n`'s post-buckling path.
//!
//! At a simple branch point `(u_c, p_c)` with null vector `phi` of `K` and traced-branch tangent
//! `t_0`, the bifurcated branch leaves along `t_1 = (phi, 0) - <(phi, 0), t_0>_W t_0`
//! (normalised): exact for a symmetric pitchfork (the perfect column: `t_0` is axial, `phi`
//! transverse, the two are already orthogonal and the new branch has `dp/ds = 0` there), the
//! usual perpendicular approximation otherwise (the corrector hyperplane through
//! `x_c + ds t_1`, orthogonal to `t_1`, does not contain the old branch near `x_c`, so Newton
//! lands on the new one). Both directions: `sign = +1` and `-1`.

use super::palc::{Continuation, ContinuationError, Metric, Tangent};
use super::{BranchPoint, ContinuationOptions, SpecialKind, SpecialPoint};
use crate::critical::{critical_points, CriticalError, CriticalOptions};
use softbeam_incremental::linsolve::SingularTangent;
use softbeam_incremental::{Discretisation, Linearisation, LinearisationError, SolveError};
use thiserror::Error;

/// Why a switch could not be set up.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SwitchError {
    /// Mode numbers start at 1.
    #[error("mode must be >= 1 (got {0})")]
    Mode(usize),
    /// `sign` must be `+1` or `-1`.
    #[error("sign must be +1 or -1 (got {0})")]
    Sign(f64),
    /// The point given is not a branch point.
    #[error("point {step} is not a branch point")]
    NotBranchPoint {
        /// Its step.
        step: usize,
    },
    /// Newton failed on the fundamental path.
    #[error("fundamental path at p = {p}: {source}")]
    Fundamental {
        /// Load.
        p: f64,
        /// Cause.
        source: SolveError,
    },
    /// No critical point of that mode along the fundamental path up to `p`.
    #[error("no critical point of mode {mode} found up to p = {p}")]
    NotFound {
        /// Mode.
        mode: usize,
        /// Largest load tried.
        p: f64,
    },
    /// The tangent could not be factored.
    #[error(transparent)]
    Linearisation(#[from] LinearisationError),
    /// The eigen-solve failed.
    #[error(transparent)]
    Eigen(#[from] SingularTangent),
    /// The continuation could not start.
    #[error(transparent)]
    Continuation(#[from] ContinuationError),
    /// The critical-load search failed otherwise (e.g. a limit point of the fundamental path).
    #[error(transparent)]
    Critical(Box<CriticalError>),
}

/// A critical state on the fundamental path and its mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalState {
    /// Mode number (the `mode`-th eigenvalue of `K` crosses zero here).
    pub mode: usize,
    /// Critical load (midpoint of the final bracket).
    pub p: f64,
    /// The fundamental state at `p`.
    pub u: Vec<f64>,
    /// Unit null vector of `K` (sign: positive transverse displacement at `X / L = 1/(2 mode)`).
    pub vector: Vec<f64>,
    /// The Rayleigh quotient of `K` for the mode at `p` (the residual singularity).
    pub eigenvalue: f64,
    /// Final bracket `(p_lo, p_hi)` of the localisation.
    pub bracket: (f64, f64),
    /// Newton iterations of the search.
    pub iterations: usize,
}

const EIG_TOL: f64 = 1e-12;

/// The `mode`-th critical state on the fundamental path from `u = 0`, `p = 0` (the straight
/// column under its axial load; any scene whose fundamental path starts at the reference).
///
/// Delegates to [`crate::critical::critical_points`]: Newton on the fundamental path, the
/// `LDL^T` inertia to bracket, Brent's method on the strain-form Rayleigh quotient of the
/// eigenvalue nearest zero to `1e-10` relative. The mode is that eigenvector, with the sign
/// convention below; `iterations` counts the Newton iterations of the search.
pub fn fundamental_critical_state(
    disc: &Discretisation,
    mode: usize,
) -> Result<CriticalState, SwitchError> {
    if mode == 0 {
        return Err(SwitchError::Mode(mode));
    }
    let report = critical_points(disc, mode, &CriticalOptions::default()).map_err(|e| match e {
        CriticalError::NotFound { searched_to, .. } => SwitchError::NotFound {
            mode,
            p: searched_to,
        },
        CriticalError::Solve { p, source, .. } => SwitchError::Fundamental { p, source },
        CriticalError::Linearisation { source, .. } => SwitchError::Linearisation(source),
        other => SwitchError::Critical(Box::new(other)),
    })?;
    let c = report
        .points
        .into_iter()
        .nth(mode - 1)
        .ok_or(SwitchError::NotFound { mode, p: f64::NAN })?;
    let mut vector = c.mode;
    let (_, v, _) = disc.field(&vector, 0.5 / mode as f64);
    if v < 0.0 {
        vector.iter_mut().for_each(|x| *x = -*x);
    }
    let norm2: f64 = vector.iter().map(|x| x * x).sum();
    let eigenvalue = disc
        .second_variation(&c.state, c.p, &vector)
        .map(|q| q / norm2.max(f64::MIN_POSITIVE))
        .unwrap_or(f64::NAN);
    Ok(CriticalState {
        mode,
        p: c.p,
        u: c.state,
        vector,
        eigenvalue,
        bracket: c.bracket,
        iterations: report.stats.iterations,
    })
}

fn check_sign(sign: f64) -> Result<(), SwitchError> {
    if sign == 1.0 || sign == -1.0 {
        Ok(())
    } else {
        Err(SwitchError::Sign(sign))
    }
}

/// Continuation onto mode `crit.mode`'s post-buckling path, starting at the critical state
/// with tangent `sign (phi, 0)` (the pitchfork's bifurcated direction). The start point is
/// delivered with a [`SpecialKind::BranchPoint`] special point.
pub fn switch_from_critical<'a>(
    disc: &'a Discretisation,
    crit: &CriticalState,
    sign: f64,
    opts: ContinuationOptions,
) -> Result<Continuation<'a>, SwitchError> {
    check_sign(sign)?;
    let sp = SpecialPoint {
        kind: SpecialKind::BranchPoint,
        p: crit.p,
        s: 0.0,
        bracket_p: crit.bracket,
        bracket_s: (0.0, 0.0),
        localised: true,
        iterations: crit.iterations,
        index_change: (Some(crit.mode - 1), Some(crit.mode)),
        eigenvalue: Some(crit.eigenvalue),
        null_vector: Some(crit.vector.clone()),
        branch_tangent: None,
    };
    let t = Tangent {
        u: crit.vector.iter().map(|v| sign * v).collect(),
        p: 0.0,
    };
    Ok(Continuation::with_tangent(
        disc,
        &crit.u,
        crit.p,
        t,
        Some(sp),
        opts,
    )?)
}

/// Continuation onto the bifurcated branch at a branch point of a traced branch, direction
/// `sign` (see the module documentation).
pub fn switch_at<'a>(
    disc: &'a Discretisation,
    point: &BranchPoint,
    sign: f64,
    opts: ContinuationOptions,
) -> Result<Continuation<'a>, SwitchError> {
    check_sign(sign)?;
    let sp = match &point.special {
        Some(sp) if sp.kind == SpecialKind::BranchPoint => sp,
        _ => return Err(SwitchError::NotBranchPoint { step: point.step }),
    };
    let phi = match &sp.null_vector {
        Some(v) => v.clone(),
        None => Linearisation::at(disc, &point.u, point.p)?
            .eigenpairs_near_zero(1, EIG_TOL, None)?
            .into_iter()
            .next()
            .map(|e| e.vector)
            .ok_or_else(|| SingularTangent {
                n: disc.ndof(),
                reason: "no eigenpair".into(),
            })?,
    };
    let metric = Metric::new(disc, &opts);
    let mut t = Tangent { u: phi, p: 0.0 };
    if let Some(t0) = &sp.branch_tangent {
        let c = metric.inner(&t.u, t.p, &t0.u, t0.p);
        t.u.iter_mut().zip(&t0.u).for_each(|(a, b)| *a -= c * b);
        t.p -= c * t0.p;
    }
    t.u.iter_mut().for_each(|v| *v *= sign);
    t.p *= sign;
    Ok(Continuation::with_tangent(
        disc,
        &point.u,
        point.p,
        t,
        Some(sp.clone()),
        opts,
    )?)
}
