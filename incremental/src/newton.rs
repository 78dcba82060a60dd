//! Newton's method with a backtracking line search on the residual norm.
//!
//! At fixed load `p`, solves `R(u, p) = 0`: `K du = -R`, then `u += alpha du` with the largest
//! `alpha = 2^-k` that satisfies Armijo's condition (`c = 1e-4`) on the total potential (when
//! `K` is positive definite, so `du` descends it) or on `||R||_2` (always a descent direction
//! of `||R||_2^2`) and stays inside the law's domain.
//! Converged when `||R||_inf <= rtol * F` (`F` = [`Discretisation::force_scale`]), when the
//! residual is at its round-off floor (`|R_i| <= 64 eps (|K| |u|)_i` for every entry) after at
//! least one iteration, or when the full step is at round-off level.

use crate::discretisation::{Discretisation, EvalError, Need};
use crate::linsolve::{Factor, SingularTangent};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Work counters (russell_nonlin style), accumulated across calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Residual evaluations.
    pub residuals: usize,
    /// Tangent evaluations.
    pub tangents: usize,
    /// Factorisations.
    pub factorisations: usize,
    /// Newton iterations.
    pub iterations: usize,
    /// Line-search step reductions.
    pub backtracks: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.residuals += o.residuals;
        self.tangents += o.tangents;
        self.factorisations += o.factorisations;
        self.iterations += o.iterations;
        self.backtracks += o.backtracks;
    }
}

/// Newton options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonOptions {
    /// Maximum iterations.
    pub max_iterations: usize,
    /// Relative residual tolerance (against the force scale).
    pub rtol: f64,
    /// Maximum line-search halvings per iteration.
    pub max_backtracks: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_iterations: 40,
            rtol: 1e-10,
            max_backtracks: 30,
        }
    }
}

/// Why Newton failed. Each variant keeps the last iterate.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// No convergence within the iteration limit, or the line search could not reduce `||R||`.
    #[error("Newton diverged after {iterations} iterations (||R||_inf = {residual:.3e})")]
    Diverged {
        /// Iterations done.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
        /// Last iterate.
        last: Vec<f64>,
    },
    /// The tangent could not be factored.
    #[error("{source} at Newton iteration {iteration}")]
    Singular {
        /// Iteration.
        iteration: usize,
        /// Cause.
        source: SingularTangent,
    },
    /// The start point is outside the law's domain.
    #[error("{0}")]
    LawLimit(EvalError),
}

/// A converged equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// Unknowns.
    pub u: Vec<f64>,
    /// Load parameter.
    pub p: f64,
    /// `||R||_inf` at `u`.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// The tangent `K(u, p)` at the returned state (assembled by the last evaluation), so that a
    /// caller can factor it without assembling it again.
    pub tangent: Option<crate::band::BandMatrix>,
}

/// `||x||_2`.
pub fn norm2(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// `||x||_inf`.
pub fn norm_inf(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Solves `R(u, p) = 0` from `u0`.
pub fn solve(
    disc: &Discretisation,
    u0: &[f64],
    p: f64,
    opts: &NewtonOptions,
    stats: &mut Stats,
) -> Result<Equilibrium, SolveError> {
    let scale = disc.force_scale(p);
    let tol = opts.rtol * scale;
    let mut u = u0.to_vec();
    let need = Need {
        residual: true,
        tangent: true,
    };
    let mut ev = disc.evaluate(&u, p, need).map_err(SolveError::LawLimit)?;
    stats.residuals += 1;
    stats.tangents += 1;
    let mut rn = norm_inf(&ev.residual);
    let mut r2 = norm2(&ev.residual);
    for it in 0..=opts.max_iterations {
        // Round-off floor of the residual: entry i sums terms of size (|K| |u|)_i, so below
        // ~64 eps (|K| |u|)_i no iteration can reduce it (slender beams: EA / h >> loads).
        let at_floor = it > 0
            && ev.tangent.as_ref().is_some_and(|k| {
                let f = k.abs_mul_vec(&u);
                ev.residual
                    .iter()
                    .zip(&f)
                    .all(|(r, fi)| r.abs() <= tol + 64.0 * f64::EPSILON * fi)
            });
        if rn <= tol || at_floor {
            return Ok(Equilibrium {
                u,
                p,
                residual: rn,
                iterations: it,
                tangent: ev.tangent.take(),
            });
        }
        if it == opts.max_iterations {
            break;
        }
        stats.iterations += 1;
        let k = ev.tangent.take().expect("tangent requested");
        let f = Factor::new(&k).map_err(|source| SolveError::Singular {
            iteration: it,
            source,
        })?;
        stats.factorisations += 1;
        let neg: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
        let du = f.solve(&neg).map_err(|source| SolveError::Singular {
            iteration: it,
            source,
        })?;
        let step = norm_inf(&du);
        // On a stable state (positive definite K) du is a descent direction of the energy, the
        // natural merit for large rotations (a full step that rotates a stiff member raises
        // ||R|| through its membrane strains although it is a good step); elsewhere ||R||_2.
        let slope = if f.negative_eigenvalues() == Some(0) {
            Some(ev.residual.iter().zip(&du).map(|(r, d)| r * d).sum::<f64>())
        } else {
            None
        };
        let energy0 = ev.energy;
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_backtracks {
            let trial: Vec<f64> = u.iter().zip(&du).map(|(a, d)| a + alpha * d).collect();
            stats.residuals += 1;
            stats.tangents += 1;
            if !disc.step_is_continuous(&u, &trial) {
                alpha *= 0.5;
                stats.backtracks += 1;
                continue;
            }
            if let Ok(e) = disc.evaluate(&trial, p, need) {
                let rt = norm_inf(&e.residual);
                let rt2 = norm2(&e.residual);
                let energy_ok = slope.is_some_and(|g| {
                    g < 0.0 && e.energy.is_finite() && e.energy <= energy0 + 1e-4 * alpha * g
                });
                if rt2.is_finite() && (energy_ok || rt2 <= (1.0 - 1e-4 * alpha) * r2) {
                    accepted = Some((trial, e, rt, rt2));
                    break;
                }
                // Round-off floor: a full step far below the solution's size that cannot
                // reduce the residual further means convergence to machine precision.
                if alpha == 1.0 && step <= 1e-13 * norm_inf(&u).max(1e-300) && rt <= 1e3 * tol {
                    accepted = Some((trial, e, rt, rt2));
                    break;
                }
            }
            alpha *= 0.5;
            stats.backtracks += 1;
        }
        match accepted {
            Some((t, e, rt, rt2)) => {
                let floor = alpha == 1.0 && step <= 1e-13 * norm_inf(&u).max(1e-300);
                u = t;
                ev = e;
                rn = rt;
                r2 = rt2;
                if floor {
                    return Ok(Equilibrium {
                        u,
                        p,
                        residual: rn,
                        iterations: it + 1,
                        tangent: ev.tangent.take(),
                    });
                }
            }
            None => {
                return Err(SolveError::Diverged {
                    iterations: it + 1,
                    residual: rn,
                    last: u,
                })
            }
        }
    }
    Err(SolveError::Diverged {
        iterations: opts.max_iterations,
        residual: rn,
        last: u,
    })
}
