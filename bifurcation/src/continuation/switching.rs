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
use softbeam_incremental::linsolve::SingularTangent;
use softbeam_incremental::newton::{solve as newton_solve, NewtonOptions};
use softbeam_incremental::{Discretisation, Linearisation, LinearisationError, SolveError, Stats};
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
    /// The eigenvalue of `K` nearest zero at `p` (the residual singularity).
    pub eigenvalue: f64,
    /// Final bracket `(p_lo, p_hi)`: index `< mode` at `p_lo`, `>= mode` at `p_hi`.
    pub bracket: (f64, f64),
    /// Bisection steps.
    pub iterations: usize,
}

const EIG_TOL: f64 = 1e-12;

fn index_at(disc: &Discretisation, u: &[f64], p: f64) -> Result<usize, SwitchError> {
    let lin = Linearisation::at(disc, u, p)?;
    lin.stability_index().ok_or_else(|| {
        SwitchError::Eigen(SingularTangent {
            n: disc.ndof(),
            reason: "LDL^T inertia unavailable".into(),
        })
    })
}

/// The `mode`-th critical state on the fundamental path from `u = 0`, `p = 0` (the straight
/// column under its axial load; any scene whose fundamental path starts at the reference).
///
/// Algorithm: Newton on the fundamental path at `p = p_ref 2^k / 2` (`p_ref = 1/(3 s^2)`, i.e.
/// `F L^2 / EI = 2^k / 2`) until the `LDL^T` inertia reaches `mode`, then bisection on `p` with
/// the inertia as the test (each step one Newton solve from the nearest state and one
/// factorisation, `O(N)`), to `|p_hi - p_lo| <= 4 eps p`. The mode is the eigenvector nearest
/// zero at the midpoint (shift-invert subspace iteration).
pub fn fundamental_critical_state(
    disc: &Discretisation,
    mode: usize,
) -> Result<CriticalState, SwitchError> {
    if mode == 0 {
        return Err(SwitchError::Mode(mode));
    }
    let s = disc.slenderness();
    let p_ref = 1.0 / (3.0 * s * s);
    let newton = NewtonOptions::default();
    let mut stats = Stats::default();
    let solve = |u: &[f64], p: f64, stats: &mut Stats| {
        newton_solve(disc, u, p, &newton, stats)
            .map(|e| e.u)
            .map_err(|source| SwitchError::Fundamental { p, source })
    };
    let (mut lo, mut u_lo) = (0.0, vec![0.0; disc.ndof()]);
    let mut hi = None;
    for k in 0..60 {
        let p = 0.5 * p_ref * 2f64.powi(k);
        let u = solve(&u_lo, p, &mut stats)?;
        if index_at(disc, &u, p)? >= mode {
            hi = Some(p);
            break;
        }
        (lo, u_lo) = (p, u);
    }
    let mut hi = hi.ok_or(SwitchError::NotFound {
        mode,
        p: 0.5 * p_ref * 2f64.powi(59),
    })?;
    let mut iterations = 0;
    while hi - lo > 4.0 * f64::EPSILON * hi && iterations < 200 {
        let mid = 0.5 * (lo + hi);
        let u = solve(&u_lo, mid, &mut stats)?;
        iterations += 1;
        if index_at(disc, &u, mid)? >= mode {
            hi = mid;
        } else {
            (lo, u_lo) = (mid, u);
        }
    }
    let p = 0.5 * (lo + hi);
    let u = solve(&u_lo, p, &mut stats)?;
    let lin = Linearisation::at(disc, &u, p)?;
    let pair = lin
        .eigenpairs_near_zero(1, EIG_TOL, None)?
        .into_iter()
        .next()
        .ok_or_else(|| SingularTangent {
            n: disc.ndof(),
            reason: "no eigenpair".into(),
        })?;
    let mut vector = pair.vector;
    let (_, v, _) = disc.field(&vector, 0.5 / mode as f64);
    if v < 0.0 {
        vector.iter_mut().for_each(|x| *x = -*x);
    }
    Ok(CriticalState {
        mode,
        p,
        u,
        vector,
        eigenvalue: pair.value,
        bracket: (lo, hi),
        iterations,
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
