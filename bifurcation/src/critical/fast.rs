//! The fast path of [`super::critical_points`]: Newton's method on the critical-point
//! conditions `R(u, p) = 0`, `tau(u, p) = 0` from the linearised (`K0 + p KG`) estimate, with
//! the inertia of the tangent confirming which critical point was found (issue 13).
//!
//! Unknowns `(u, p)` and an approximate null vector `phi`; `tau = phi^T K(u, p) phi` in strain
//! form ([`softbeam_incremental::DiscreteProblem::second_variation`], `|phi| = 1`) is the test
//! function of the scan. Each iteration assembles `R` and `K` at `(u, p)`, factors `K` once
//! (banded `LDL^T`, kept even where its pivot growth would send [`Factor`] to the sparse LU:
//! every result below is checked) and spends three solves on it:
//!
//! - one inverse-iteration step `phi <- K^-1 phi`: near the critical load `K` is nearly
//!   singular, so each step reduces the error of `phi` by `|lambda_c / lambda_next|`;
//! - the Newton correction `du = -K^-1 R` and the path tangent `t = du/dp = -K^-1 dR/dp`.
//!   Once the previous load step is below [`PROJECT_BELOW`] (`phi` converged, `du` small) the
//!   component of `du` along `phi` is removed: it is the residual's over `lambda`, noise that
//!   Newton's criterion cannot see (at the critical load `u + c phi` is an equilibrium to
//!   `O(c^2)`). Earlier it is kept, and `t` is never projected: a projection with a not yet
//!   converged `phi` would itself put a mode component into the state;
//! - `tau` at the corrected state `u + du`, its derivative along the path by a forward
//!   difference of step `h = 1e-7 p` along `(t, 1)`, and the load step to the root of the
//!   quadratic through the previous iteration's `tau` with this value and slope (Newton's
//!   `-tau / tau'` when there is none); the state moves with it, `u <- u + du + dp t`.
//!
//! **Start.** One critical point: the unloaded state. Its iteration factors `K0`, takes
//! [`UNLOADED_STEPS`] inverse-iteration steps from a fixed smooth vector (the softest mode of
//! `K0`), and its load step is the Rayleigh quotient `-phi^T K0 phi / phi^T KG phi` of the
//! linearised problem (`KG` the derivative of `K` along the linear path `(t, 1)`, by the same
//! forward difference): the linearised estimate without the subspace iteration of
//! [`crate::linear_buckling`], which costs four times the whole Newton search at 200
//! elements. Several points (or when the first does not confirm): the estimates of
//! `linear_buckling_to` and their modes, each start state predicted from the previous point.
//! Pinned Timoshenko column, L/H = 20, 200 elements: the load error is 5e-3 after the first
//! step (the pre-buckling deformation), 2e-8 after the second, 1e-15 after the third; four
//! assemblies and five factorisations in all.
//!
//! **End.** When the previous step was below [`FINAL_TRY`] the next evaluation first checks
//! Newton's criterion ([`softbeam_incremental::newton::criterion`], the fundamental path's
//! tolerance) and `tau` with the last slope, without factoring `K`: the point is accepted when
//! the criterion holds and the load step is at most `rtol / 10` relative. The reported load is
//! that of the evaluated equilibrium; quadratic convergence makes its error about that last
//! step, within `rtol`, which is what `localised` states.
//!
//! **Confirmation.** The tangent `K_c` of the accepted state is shifted by `+-sigma`,
//! `sigma = |tau'| CONFIRM_WIDTH p` (the change of the critical eigenvalue over a relative load
//! change of [`CONFIRM_WIDTH`]), and both shifted matrices are factored: their stability
//! indices ([`softbeam_incremental::DiscreteProblem::stability_index`], negative pivots minus
//! the constraints') count the eigenvalues below `-sigma` and below `+sigma`. The point is the
//! `k`-th critical point when they are `k - 1` and `k` (one simple eigenvalue near zero, `k - 1`
//! below), `tau' < 0` (the index rises with the load, as the scan counts), and the mode is
//! orthogonal to the load (a bifurcation, `|phi . f| / (|phi| |f|) < 1e-6`): limit points are
//! left to the scan, which confirms them by continuation. The mode is then refined by inverse
//! iteration on `K_c - sigma I` to the scan's residual `1e-12 ||K||_max`. Any failure (law
//! limit, factorisation, a step leaving the estimate's neighbourhood, no convergence in
//! [`MAX_ITERATIONS`], a point that does not confirm, orders that are not `1..=count`) returns
//! its reason and [`super::critical_points`] runs the scan, which reports it
//! ([`super::SearchMethod::Scan`]).

use super::CriticalOptions;
use softbeam_incremental::band::{BandLdlt, BandMatrix};
use softbeam_incremental::linsolve::Factor;
use softbeam_incremental::newton::{criterion, norm2};
use softbeam_incremental::{Discretisation, Need, Stats};

/// Most Newton iterations per critical point (fewer when
/// [`softbeam_incremental::NewtonOptions::max_iterations`] of the fundamental path is smaller).
pub(super) const MAX_ITERATIONS: usize = 12;

/// Relative load half-width of the inertia confirmation (the scan's single-crossing bracket).
pub(super) const CONFIRM_WIDTH: f64 = 1e-3;

/// The smallest `rtol` the fast path accepts: its load steps cannot resolve less than a few
/// ulps of `p` (the scan reports such a point as not localised).
pub(super) const MIN_RTOL: f64 = 1e-14;

/// A critical point found and confirmed by the fast path.
pub(super) struct FastPoint {
    /// Order `k` (index just past the point).
    pub order: usize,
    /// Load.
    pub p: f64,
    /// Equilibrium state at `p`.
    pub u: Vec<f64>,
    /// Unit null vector.
    pub mode: Vec<f64>,
    /// The last load step (the error bound of `p`).
    pub last_step: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `x / |x|` with the sign that makes `x . reference >= 0`.
fn unit_like(mut x: Vec<f64>, reference: &[f64]) -> Result<Vec<f64>, String> {
    let nrm = norm2(&x);
    if !(nrm.is_finite() && nrm > 0.0) {
        return Err("the inverse iteration gave no vector".into());
    }
    let s = if dot(&x, reference) < 0.0 { -1.0 } else { 1.0 } / nrm;
    x.iter_mut().for_each(|v| *v *= s);
    Ok(x)
}

/// The stability index of `K + shift I` and its factorisation.
fn shifted(
    d: &Discretisation,
    k: &BandMatrix,
    shift: f64,
    stats: &mut Stats,
) -> Result<(usize, Factor), String> {
    let mut ks = k.clone();
    for i in 0..ks.n() {
        ks.add(i, i, shift);
    }
    let f = Factor::new(&ks).map_err(|e| format!("shifted tangent: {e}"))?;
    stats.factorisations += 1;
    if f.uses_lu() {
        return Err("the shifted tangent needed the LU fallback (no inertia)".into());
    }
    let index = d
        .stability_index(&f)
        .ok_or("the shifted tangent gives no stability index")?;
    Ok((index, f))
}

/// Where a Newton search starts.
pub(super) enum Start<'a> {
    /// The unloaded state `p = 0` with no mode estimate: the first iteration factors `K0`,
    /// takes a few inverse-iteration steps on it from a fixed vector, and its Newton step in
    /// the load is the Rayleigh estimate of the linearised problem `(K0 + p KG) phi = 0`
    /// for that vector (`KG` the derivative of `K` along the linear path, by the same forward
    /// difference as every slope).
    Unloaded,
    /// A linearised estimate `(p, mode)` and a predicted state at `p`.
    Estimate {
        /// Load.
        p: f64,
        /// Mode.
        mode: &'a [f64],
        /// State.
        u: Vec<f64>,
    },
}

/// Inverse-iteration steps on `K0` from the fixed start vector ([`Start::Unloaded`]).
const UNLOADED_STEPS: usize = 4;

/// `|dp| / p` of the previous step below which the Newton correction of the state is projected
/// against the mode (module docs): there the mode has converged (its error is reduced by
/// about this factor per inverse-iteration step) and the correction is small.
const PROJECT_BELOW: f64 = 1e-4;

/// `|dp| / p` of the previous step below which the next evaluation tries to be the last: it
/// checks the criterion and `tau` before factoring, and factors only the two shifted tangents
/// of the confirmation when both pass (quadratic convergence: the next step is about the
/// square of this).
const FINAL_TRY: f64 = 1e-5;

/// Newton's method from `start`, then the inertia confirmation (module docs). Also returns the
/// path tangent `du/dp` near the point (the predictor of a following estimate's start state)
/// and, from [`Start::Unloaded`], the linearised estimate (the first load step).
pub(super) fn newton_point(
    d: &Discretisation,
    start: Start<'_>,
    max_load: f64,
    opts: &CriticalOptions,
    stats: &mut Stats,
) -> Result<(FastPoint, Vec<f64>, Option<f64>), String> {
    let newton_tol = opts.newton.rtol.max(d.attainable_rtol());
    let need = Need {
        residual: true,
        tangent: true,
    };
    let n = d.ndof();
    let (mut u, mut p, mut phi, unloaded) = match start {
        Start::Unloaded => {
            // Smooth deterministic vector (as the linearised analysis starts from).
            let x: Vec<f64> = (0..n)
                .map(|i| ((i as f64 + 1.0) * 0.7548776662).sin() + 0.01)
                .collect();
            (vec![0.0; n], 0.0, x, true)
        }
        Start::Estimate { p, mode, u } => (u, p, mode.to_vec(), false),
    };
    phi = unit_like(phi.clone(), &phi)?;
    let mut slope_prev: Option<f64> = None;
    let mut dp_prev = f64::INFINITY;
    let mut t_prev: Vec<f64> = Vec::new();
    let mut linear = None;
    // (load, tau) of the previous iteration: the quadratic term of the load step.
    let mut last_tau: Option<(f64, f64)> = None;
    let max_iterations = MAX_ITERATIONS.min(opts.newton.max_iterations);
    for it in 0..max_iterations {
        let first_unloaded = unloaded && it == 0;
        if !(p.is_finite() && p <= max_load && (p > 0.0 || first_unloaded)) {
            return Err(format!("the Newton iterate left (0, max_load]: p = {p:e}"));
        }
        let ev = d
            .evaluate(&u, p, need)
            .map_err(|e| format!("evaluation at p = {p:e}: {e}"))?;
        stats.residuals += 1;
        stats.tangents += 1;
        stats.iterations += 1;
        let k = ev.tangent.ok_or("no tangent assembled")?;
        // The round-off floor of the criterion (a product with |K|) only where it can decide:
        // near convergence, after the first iteration.
        let floor = it > 0 && dp_prev <= FINAL_TRY * p;
        let crit = criterion(
            &ev.residual,
            Some(&k),
            &u,
            newton_tol * d.force_scale(p),
            floor,
        );
        if first_unloaded && !crit.holds() {
            return Err("the unloaded state is not the start of the path (fixed loads)".into());
        }
        if let Some(slope) = slope_prev.filter(|_| crit.holds() && dp_prev <= FINAL_TRY * p) {
            // The last evaluation, if tau confirms it: no factorisation of K itself.
            let tau = sv(d, &u, p, &phi)?;
            let dp = -tau / slope;
            if dp.abs() <= 0.1 * opts.rtol * p.abs() {
                let fp = confirm(d, &k, &u, p, phi, slope, dp, stats)?;
                return Ok((fp, t_prev, linear));
            }
        }
        let factor = Solver::new(&k).map_err(|e| format!("tangent at p = {p:e}: {e}"))?;
        stats.factorisations += 1;
        let solve = |b: &[f64]| factor.solve(b).map_err(|e| format!("p = {p:e}: {e}"));
        // At an estimate's start state (not yet an equilibrium) the estimate's mode is the
        // better vector; on the unloaded tangent a few steps find its softest mode.
        let steps = if first_unloaded {
            UNLOADED_STEPS
        } else if it > 0 {
            1
        } else {
            0
        };
        for _ in 0..steps {
            phi = unit_like(solve(&phi)?, &phi)?;
        }
        let neg_r: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
        let mut du = if ev.residual.iter().all(|r| *r == 0.0) {
            vec![0.0; n]
        } else {
            solve(&neg_r)?
        };
        if dp_prev <= PROJECT_BELOW * p {
            // Near the critical load: the Newton correction's component along the (converged)
            // mode is the residual's over lambda, noise that the criterion cannot see.
            let c = dot(&du, &phi);
            du.iter_mut().zip(&phi).for_each(|(x, m)| *x -= c * m);
        }
        let neg_rp: Vec<f64> = d.load_derivative(&u).iter().map(|v| -v).collect();
        let t = solve(&neg_rp)?;
        let ut: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + b).collect();
        let tau = sv(d, &ut, p, &phi)?;
        // Forward difference along the path (t, 1): step h = 1e-7 p, or at p = 0 the step that
        // moves the state by 1e-9 (units of L).
        let h = if p > 0.0 {
            1e-7 * p
        } else {
            1e-9 / t.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300)
        };
        let uh: Vec<f64> = ut.iter().zip(&t).map(|(a, b)| a + h * b).collect();
        let slope = (sv(d, &uh, p + h, &phi)? - tau) / h;
        if !(slope.is_finite() && slope < 0.0) {
            return Err(format!(
                "the critical eigenvalue does not decrease with the load at p = {p:e} (slope {slope:e})"
            ));
        }
        let dp = load_step(tau, slope, last_tau.map(|(q, t)| (q - p, t)));
        last_tau = Some((p, tau));
        if !first_unloaded && dp.abs() > 0.5 * p.abs() {
            return Err(format!(
                "the load step {dp:e} at p = {p:e} leaves the estimate's neighbourhood"
            ));
        }
        if first_unloaded {
            linear = Some(dp);
        }
        u = ut.iter().zip(&t).map(|(a, b)| a + dp * b).collect();
        p += dp;
        dp_prev = dp.abs();
        slope_prev = Some(slope);
        // From the unloaded state, the predictor tangent for a following point is kept without
        // its component along this iteration's inverse-iteration image `phi ~ K^-1 phi_old`:
        // near the critical load `t` is amplified along the direction `K^-1` amplifies, which
        // is `phi`'s, not that of the refined mode (the search from the unloaded state ends
        // closer to the singular tangent; a projection against the refined mode left
        // `max |t|` = 15 instead of 0.5, L/H 5 strip, Q4 8 x 8, and the next start crushed).
        // (From an estimate the caller's projection suffices, and keeps those searches as
        // they were.)
        t_prev = if unloaded && steps > 0 {
            let c = dot(&t, &phi);
            t.iter().zip(&phi).map(|(a, m)| a - c * m).collect()
        } else {
            t
        };
    }
    Err(format!(
        "Newton did not converge in {max_iterations} iterations"
    ))
}

/// The factored tangent of an iteration: the banded `LDL^T` even where its pivot growth is
/// large (near the critical load, where [`Factor`] would switch to the sparse LU: the solves
/// here are inverse-iteration steps, whose error lies along the mode, and corrections with the
/// mode projected out; every result is checked: the residual criterion, the mode's residual
/// and the inertia of the shifted tangents); [`Factor`] when the `LDL^T` breaks down.
enum Solver {
    Band(BandLdlt),
    Full(Box<Factor>),
}

impl Solver {
    fn new(k: &BandMatrix) -> Result<Self, String> {
        match k.ldlt() {
            Ok(f) => Ok(Self::Band(f)),
            Err(_) => Factor::new(k)
                .map(|f| Self::Full(Box::new(f)))
                .map_err(|e| e.to_string()),
        }
    }

    fn solve(&self, b: &[f64]) -> Result<Vec<f64>, String> {
        let x = match self {
            Self::Band(f) => f.solve(b),
            Self::Full(f) => f.solve(b).map_err(|e| e.to_string())?,
        };
        if x.iter().all(|v| v.is_finite()) {
            Ok(x)
        } else {
            Err("solution not finite".into())
        }
    }
}

/// The load step to the root of `tau`: Newton's `-tau / slope`, or with a previous sample
/// `(h, tau_h)` (at load offset `h`) the root nearest zero of the quadratic through it with
/// value `tau` and slope `slope` at zero (the curvature of `tau` along the path removed from
/// the step; Newton's step where the quadratic has no real root).
fn load_step(tau: f64, slope: f64, previous: Option<(f64, f64)>) -> f64 {
    let newton = -tau / slope;
    let Some((h, tau_h)) = previous.filter(|(h, _)| *h != 0.0) else {
        return newton;
    };
    let c = (tau_h - tau - slope * h) / (h * h);
    let disc = slope * slope - 4.0 * c * tau;
    if !(c.is_finite() && disc >= 0.0) {
        return newton;
    }
    let x = -2.0 * tau / (slope + slope.signum() * disc.sqrt());
    if x.is_finite() {
        x
    } else {
        newton
    }
}

/// `phi^T K(u, p) phi` in strain form.
fn sv(d: &Discretisation, u: &[f64], p: f64, phi: &[f64]) -> Result<f64, String> {
    d.second_variation(u, p, phi)
        .map_err(|e| format!("second variation at p = {p:e}: {e}"))
}

/// The inertia confirmation of a converged point (module docs): its order `k`. The mode is
/// refined by inverse iteration on `K - sigma I` (at least one step, until
/// `||K phi - lambda phi|| <= 1e-12 ||K||_max`, the scan's tolerance) (the only eigenvalue in `(-sigma, sigma)` is the critical one,
/// so each step reduces the error by about `sigma / |lambda_next|`).
#[allow(clippy::too_many_arguments)]
fn confirm(
    d: &Discretisation,
    k: &BandMatrix,
    u: &[f64],
    p: f64,
    mut phi: Vec<f64>,
    slope: f64,
    last_step: f64,
    stats: &mut Stats,
) -> Result<FastPoint, String> {
    let f = d.load_derivative(u);
    let align = dot(&phi, &f).abs() / (norm2(&phi) * norm2(&f)).max(1e-300);
    if align.is_nan() || align >= 1e-6 {
        return Err(format!(
            "the mode at p = {p:e} is not orthogonal to the load (|phi . f| = {align:e}): a limit point is confirmed by the scan"
        ));
    }
    let sigma = -slope * CONFIRM_WIDTH * p.abs();
    let (below, _) = shifted(d, k, sigma, stats)?;
    let (upto, factor) = shifted(d, k, -sigma, stats)?;
    if upto != below + 1 {
        return Err(format!(
            "the inertia at p = {p:e} does not confirm one simple critical eigenvalue ({below} below -sigma, {upto} below +sigma)"
        ));
    }
    // One step always (the mode of the last iteration's tangent becomes the mode of K_c to
    // round-off), more while the residual exceeds the scan's tolerance.
    let knorm = k.max_abs().max(1e-300);
    for step in 0..=3 {
        if step > 0 {
            let kphi = k.mul_vec(&phi);
            let lam = dot(&kphi, &phi);
            let res = norm2(
                &kphi
                    .iter()
                    .zip(&phi)
                    .map(|(a, b)| a - lam * b)
                    .collect::<Vec<_>>(),
            );
            if res <= 1e-12 * knorm {
                break;
            }
            if step == 3 {
                return Err(format!(
                    "the mode at p = {p:e} did not converge (residual {res:e})"
                ));
            }
        }
        let y = factor
            .solve(&phi)
            .map_err(|e| format!("shifted tangent: {e}"))?;
        phi = unit_like(y, &phi)?;
    }
    Ok(FastPoint {
        order: upto,
        p,
        u: u.to_vec(),
        mode: phi,
        last_step,
    })
}
