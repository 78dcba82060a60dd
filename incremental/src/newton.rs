//! Newton's method with a backtracking line search on the residual norm.
//!
//! At fixed load `p`, solves `R(u, p) = 0`: `K du = -R`, then `u += alpha du` with the largest
//! `alpha = 2^-k` that satisfies Armijo's condition (`c = 1e-4`) on the total potential (when
//! `K` is positive definite, so `du` descends it) or on `||R||_2` (always a descent direction
//! of `||R||_2^2`) and stays inside the law's domain.
//!
//! **Convergence criterion** (exactly as coded in [`criterion`]): with `F` =
//! `Discretisation::force_scale`, `tol = rtol F` and `K = K(u, p)` the tangent at the iterate,
//! the iterate is converged when every entry satisfies
//! `|R_i| <= tol + c_k 64 eps (|K| |u|)_i`,
//! where `c_0 = 0` at the start point and `c_k = 1` after at least one Newton iteration. The
//! second term is the round-off floor of the residual: entry `i` sums terms of size
//! `(|K| |u|)_i`, so below ~`64 eps` of that no iteration can reduce it (slender beams:
//! `EA / h >> loads`). Nothing else is called converged. A full Newton step of round-off size
//! (`||du||_inf <= 1e-13 ||u||_inf`) after which the criterion still fails is reported as
//! [`SolveError::Stagnated`]; a line search that cannot reduce the merit as
//! [`SolveError::Diverged`].

use crate::discretisation::{Discretisation, EvalError, Need};
use crate::linsolve::{Factor, SingularTangent};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Work counters (russell_nonlin style), accumulated across calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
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
    /// `||R||_inf` of the converged solve with the largest [`Stats::residual_ratio`] among
    /// those counted (0 before any).
    pub residual: f64,
    /// That solve's bound on `||R||_inf`: `rtol F + c 64 eps max_i (|K| |u|)_i` (module docs;
    /// the criterion bounds every entry by its own term, so `residual <= residual_bound`).
    pub residual_bound: f64,
    /// That solve's `max_i |R_i| / (rtol F + c 64 eps (|K| |u|)_i)`: at most 1 exactly when
    /// the criterion holds.
    pub residual_ratio: f64,
}

impl Stats {
    /// Records a converged solve's residual when it is the worst (largest ratio) so far.
    fn record(&mut self, c: &Criterion) {
        if c.ratio >= self.residual_ratio {
            self.residual = c.norm;
            self.residual_bound = c.bound;
            self.residual_ratio = c.ratio;
        }
    }
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.residuals += o.residuals;
        self.tangents += o.tangents;
        self.factorisations += o.factorisations;
        self.iterations += o.iterations;
        self.backtracks += o.backtracks;
        if o.residual_ratio >= self.residual_ratio && (o.residual_bound > 0.0) {
            self.residual = o.residual;
            self.residual_bound = o.residual_bound;
            self.residual_ratio = o.residual_ratio;
        }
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
    /// A full Newton step of round-off size (`||du||_inf <= 1e-13 ||u||_inf`) left the
    /// convergence criterion unmet: the residual cannot be reduced to the requested bound.
    #[error("Newton stagnated after {iterations} iterations: ||R||_inf = {residual:.3e} above the criterion's bound {bound:.3e} with a round-off-size step")]
    Stagnated {
        /// Iterations done.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
        /// The criterion's bound on `||R||_inf` there.
        bound: f64,
        /// Last iterate.
        last: Vec<f64>,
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
    /// The criterion's bound on `||R||_inf` at `u` (see the module docs).
    pub residual_bound: f64,
    /// `max_i |R_i| / bound_i` (at most 1: the criterion holds).
    pub residual_ratio: f64,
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

/// `||x||_inf`; NaN if an entry is NaN (`f64::max` would skip it, and a residual with a NaN
/// entry would then look small).
///
/// Four independent maxima by plain comparisons (vectorised; `f64::max`'s NaN rule keeps a
/// fold from vectorising: the corrector's norms were 1.7% of a trace's instructions), and a
/// NaN check by `sum 0 |x_i|` (zero unless an entry is NaN or infinite; the exact
/// reason is then looked up).
pub fn norm_inf(x: &[f64]) -> f64 {
    max_abs(x)
}

/// `max_i |x_i|` as [`norm_inf`] (shared with [`crate::band::BandMatrix::max_abs`]).
pub(crate) fn max_abs(x: &[f64]) -> f64 {
    let mut m = [0.0f64; 4];
    let mut poison = [0.0f64; 4];
    let mut chunks = x.chunks_exact(4);
    for c in &mut chunks {
        for i in 0..4 {
            let a = c[i].abs();
            m[i] = if a > m[i] { a } else { m[i] };
            poison[i] += a * 0.0;
        }
    }
    let mut top = m[0].max(m[1]).max(m[2].max(m[3]));
    let mut bad = poison.iter().sum::<f64>().is_nan();
    for v in chunks.remainder() {
        let a = v.abs();
        top = if a > top { a } else { top };
        bad |= a.is_nan();
    }
    if bad && x.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    top
}

/// The convergence test of one iterate (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criterion {
    /// `||R||_inf`.
    pub norm: f64,
    /// `tol + c 64 eps max_i (|K| |u|)_i`.
    pub bound: f64,
    /// `max_i |R_i| / (tol + c 64 eps (|K| |u|)_i)`.
    pub ratio: f64,
}

impl Criterion {
    /// Whether the criterion holds (`ratio <= 1`; false for a NaN residual).
    pub fn holds(&self) -> bool {
        self.ratio <= 1.0
    }
}

/// Evaluates the criterion at `u` from its residual `r` and tangent `k`: every entry must
/// satisfy `|R_i| <= tol + (64 eps (|K| |u|)_i if floor)`. Without a tangent, or with
/// `floor = false`, the bound is `tol` alone. A tolerance of zero with a zero residual entry
/// counts as met.
pub fn criterion(
    r: &[f64],
    k: Option<&crate::band::BandMatrix>,
    u: &[f64],
    tol: f64,
    floor: bool,
) -> Criterion {
    let f = match k {
        Some(k) if floor => k.abs_mul_vec(u),
        _ => vec![0.0; r.len()],
    };
    let mut c = Criterion {
        norm: norm_inf(r),
        bound: tol,
        ratio: 0.0,
    };
    for (ri, fi) in r.iter().zip(&f) {
        let b = tol + 64.0 * f64::EPSILON * fi;
        c.bound = c.bound.max(b);
        let q = if ri.abs() == 0.0 { 0.0 } else { ri.abs() / b };
        // NaN compares false: propagate it as an unmet criterion.
        c.ratio = if q.is_nan() { f64::NAN } else { c.ratio.max(q) };
        if c.ratio.is_nan() {
            break;
        }
    }
    c
}

/// What Newton needs of a discrete problem (implemented by [`Discretisation`]; a seam for
/// testing the solver on problems with prescribed defects).
pub(crate) trait Problem {
    fn evaluate(
        &self,
        u: &[f64],
        p: f64,
        need: Need,
    ) -> Result<crate::discretisation::Evaluation, EvalError>;
    fn step_is_continuous(&self, u_old: &[f64], u_new: &[f64]) -> bool;
    fn force_scale(&self, p: f64) -> f64;
    fn attainable_rtol(&self) -> f64 {
        0.0
    }
}

impl Problem for Discretisation {
    fn evaluate(
        &self,
        u: &[f64],
        p: f64,
        need: Need,
    ) -> Result<crate::discretisation::Evaluation, EvalError> {
        crate::problem::DiscreteProblem::evaluate(&**self, u, p, need)
    }
    fn step_is_continuous(&self, u_old: &[f64], u_new: &[f64]) -> bool {
        crate::problem::DiscreteProblem::step_is_continuous(&**self, u_old, u_new)
    }
    fn force_scale(&self, p: f64) -> f64 {
        crate::problem::DiscreteProblem::force_scale(&**self, p)
    }
    fn attainable_rtol(&self) -> f64 {
        crate::problem::DiscreteProblem::attainable_rtol(&**self)
    }
}

/// Solves `R(u, p) = 0` from `u0`. Converged means exactly the criterion of the module docs;
/// the returned [`Equilibrium`] and `stats` carry the achieved residual and its bound.
pub fn solve(
    disc: &Discretisation,
    u0: &[f64],
    p: f64,
    opts: &NewtonOptions,
    stats: &mut Stats,
) -> Result<Equilibrium, SolveError> {
    solve_problem(disc, u0, p, opts, stats)
}

pub(crate) fn solve_problem(
    disc: &impl Problem,
    u0: &[f64],
    p: f64,
    opts: &NewtonOptions,
    stats: &mut Stats,
) -> Result<Equilibrium, SolveError> {
    let scale = disc.force_scale(p);
    let tol = opts.rtol.max(disc.attainable_rtol()) * scale;
    let mut u = u0.to_vec();
    let need = Need {
        residual: true,
        tangent: true,
    };
    let mut ev = disc.evaluate(&u, p, need).map_err(SolveError::LawLimit)?;
    stats.residuals += 1;
    stats.tangents += 1;
    let mut r2 = norm2(&ev.residual);
    // Whether the last accepted step was a full step of round-off size.
    let mut roundoff_step = false;
    for it in 0..=opts.max_iterations {
        let c = criterion(&ev.residual, ev.tangent.as_ref(), &u, tol, it > 0);
        if c.holds() {
            stats.record(&c);
            return Ok(Equilibrium {
                u,
                p,
                residual: c.norm,
                residual_bound: c.bound,
                residual_ratio: c.ratio,
                iterations: it,
                tangent: ev.tangent.take(),
            });
        }
        if roundoff_step {
            return Err(SolveError::Stagnated {
                iterations: it,
                residual: c.norm,
                bound: c.bound,
                last: u,
            });
        }
        if it == opts.max_iterations || !c.norm.is_finite() {
            return Err(SolveError::Diverged {
                iterations: it,
                residual: c.norm,
                last: u,
            });
        }
        stats.iterations += 1;
        let Some(k) = ev.tangent.take() else {
            return Err(SolveError::Singular {
                iteration: it,
                source: SingularTangent {
                    n: u.len(),
                    reason: "no tangent assembled".into(),
                },
            });
        };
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
        let tiny = norm_inf(&du) <= 1e-13 * norm_inf(&u).max(1e-300);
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
                let rt2 = norm2(&e.residual);
                let energy_ok = slope.is_some_and(|g| {
                    g < 0.0 && e.energy.is_finite() && e.energy <= energy0 + 1e-4 * alpha * g
                });
                if rt2.is_finite() && (energy_ok || rt2 <= (1.0 - 1e-4 * alpha) * r2) {
                    accepted = Some((trial, e, rt2));
                    break;
                }
                if alpha == 1.0 && tiny {
                    // A round-off-size step that does not reduce the merit: halving it cannot
                    // help. Converged only if the criterion holds at the trial point.
                    accepted = Some((trial, e, rt2));
                    break;
                }
            }
            alpha *= 0.5;
            stats.backtracks += 1;
        }
        match accepted {
            Some((t, e, rt2)) => {
                roundoff_step = alpha == 1.0 && tiny;
                u = t;
                ev = e;
                r2 = rt2;
            }
            None => {
                return Err(SolveError::Diverged {
                    iterations: it + 1,
                    residual: c.norm,
                    last: u,
                })
            }
        }
    }
    // The loop returns at it == max_iterations at the latest.
    Err(SolveError::Diverged {
        iterations: opts.max_iterations,
        residual: norm_inf(&ev.residual),
        last: u,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::BandMatrix;
    use crate::discretisation::Evaluation;

    /// `R(u) = K (u - u*) + noise(u)` with `K = diag(k, -k)` (indefinite, so the merit is
    /// `||R||_2`) and a deterministic noise of fixed size `eta` and pseudo-random sign: a
    /// residual that no iteration can push below `eta`, as a defective evaluation would have.
    struct Noisy {
        k: f64,
        eta: f64,
    }

    impl Problem for Noisy {
        fn evaluate(&self, u: &[f64], _p: f64, _need: Need) -> Result<Evaluation, EvalError> {
            let sign = |x: f64, i: u64| {
                let h = (x.to_bits() ^ (i + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15))
                    .wrapping_mul(0xbf58_476d_1ce4_e5b9);
                if (h >> 40) & 1 == 0 {
                    1.0
                } else {
                    -1.0
                }
            };
            let d = [self.k, -self.k];
            let residual = (0..2)
                .map(|i| d[i] * (u[i] - 1.0) + self.eta * sign(u[i], i as u64))
                .collect();
            let mut k = BandMatrix::zeros(2, 0);
            k.add(0, 0, d[0]);
            k.add(1, 1, d[1]);
            Ok(Evaluation {
                energy: 0.0,
                residual,
                tangent: Some(k),
            })
        }
        fn step_is_continuous(&self, _: &[f64], _: &[f64]) -> bool {
            true
        }
        fn force_scale(&self, _p: f64) -> f64 {
            1.0
        }
    }

    #[test]
    fn a_residual_above_the_criterion_is_never_called_converged() {
        // k = 1e4, |u| = 1: the round-off floor is 64 eps k = 1.4e-11 and the Newton step
        // eta / k = 5e-14 is of round-off size (<= 1e-13 |u|). With rtol = 1e-12 the
        // residual eta = 5e-10 is 500x the tolerance and 35x the floor: not converged. (The
        // former code accepted any round-off-size step with ||R|| <= 1e3 tol as converged.)
        let pb = Noisy { k: 1e4, eta: 5e-10 };
        let opts = NewtonOptions {
            rtol: 1e-12,
            ..NewtonOptions::default()
        };
        let mut st = Stats::default();
        let r = solve_problem(&pb, &[1.0, 1.0], 0.0, &opts, &mut st);
        match r {
            Err(SolveError::Stagnated {
                residual, bound, ..
            }) => {
                // After a step, K (u - u*) cancels the previous noise: |R_i| <= 2 eta.
                assert!(
                    residual > bound && residual <= 1e-9 * (1.0 + 1e-6),
                    "{residual}"
                );
                // The bound: tol + 64 eps k |u|, u within 1e-13 of 1.
                let b = 1e-12 + 64.0 * f64::EPSILON * 1e4;
                assert!((bound / b - 1.0).abs() < 1e-9, "{bound} vs {b}");
            }
            other => panic!("expected Stagnated, got {other:?}"),
        }
        assert_eq!(st.residual_ratio, 0.0, "no converged solve recorded");
    }

    #[test]
    fn a_residual_below_the_floor_converges_and_reports_its_bound() {
        // Same problem with eta = 1e-12 < floor 1.4e-11: converged after one iteration, and
        // the reported bound and ratio are the criterion's.
        let pb = Noisy { k: 1e4, eta: 1e-12 };
        let opts = NewtonOptions {
            rtol: 1e-20,
            ..NewtonOptions::default()
        };
        let mut st = Stats::default();
        let e = solve_problem(&pb, &[1.5, 0.5], 0.0, &opts, &mut st).unwrap();
        assert!(e.iterations >= 1);
        assert!(e.residual <= 2e-12 * (1.0 + 1e-9), "{}", e.residual);
        let b = 1e-20 + 64.0 * f64::EPSILON * 1e4 * 1.0;
        assert!((e.residual_bound / b - 1.0).abs() < 1e-9);
        assert!((e.residual_ratio - e.residual / b).abs() <= 1e-9 * e.residual_ratio);
        assert_eq!(st.residual, e.residual);
        assert_eq!(st.residual_bound, e.residual_bound);
        assert_eq!(st.residual_ratio, e.residual_ratio);
    }

    #[test]
    fn at_the_start_point_only_the_tolerance_counts() {
        // Iteration 0 has no floor term: a start point at the noise level 1e-12 with
        // tol = 1e-20 is iterated (then converges on the floor), not returned as is.
        let pb = Noisy { k: 1e4, eta: 1e-12 };
        let opts = NewtonOptions {
            rtol: 1e-20,
            ..NewtonOptions::default()
        };
        let c = criterion(&[1e-12, -1e-12], None, &[1.0, 1.0], 1e-20, false);
        assert!(!c.holds());
        let e = solve_problem(&pb, &[1.0, 1.0], 0.0, &opts, &mut Stats::default()).unwrap();
        assert_eq!(e.iterations, 1);
    }

    #[test]
    fn norm_inf_is_the_largest_magnitude_and_keeps_nan_and_infinity() {
        for n in 0..12 {
            let x: Vec<f64> = (0..n).map(|i| ((i * 7) % 5) as f64 - 2.5).collect();
            let plain = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert_eq!(norm_inf(&x), plain);
            for k in 0..n {
                let mut y = x.clone();
                y[k] = f64::NAN;
                assert!(norm_inf(&y).is_nan(), "n {n}, NaN at {k}");
                y[k] = f64::NEG_INFINITY;
                assert_eq!(norm_inf(&y), f64::INFINITY, "n {n}, -inf at {k}");
            }
        }
    }

    #[test]
    fn criterion_is_per_entry() {
        // |K||u| = (1e4, 1): the floor is per entry, so a residual of 1e-12 in the second
        // (small) entry fails although it is below the first entry's floor.
        let mut k = BandMatrix::zeros(2, 0);
        k.add(0, 0, 1e4);
        k.add(1, 1, 1.0);
        let u = [1.0, 1.0];
        assert!(criterion(&[1e-12, 0.0], Some(&k), &u, 0.0, true).holds());
        assert!(!criterion(&[0.0, 1e-12], Some(&k), &u, 0.0, true).holds());
        assert!(!criterion(&[f64::NAN, 0.0], Some(&k), &u, 1.0, true).holds());
    }
}
