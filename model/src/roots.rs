//! Scalar root finding (Brent's method from argmin), with bracketing helpers.
//!
//! Brent's method combines bisection, secant and inverse quadratic interpolation; it needs a
//! bracket `[lo, hi]` with a sign change and converges superlinearly. Cost: one function
//! evaluation per iteration, typically 5-15 iterations to machine precision.

use crate::error::RootError;
use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentRoot;

struct Scalar<'a>(&'a dyn Fn(f64) -> f64);

impl CostFunction for Scalar<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        Ok((self.0)(*x))
    }
}

/// Finds a root of `f` in `[lo, hi]` to absolute tolerance `tol` (argmin `BrentRoot`).
///
/// `f(lo)` and `f(hi)` must differ in sign (or one of them be zero). `what` names the quantity
/// for error messages.
pub fn brent(
    what: &'static str,
    f: &dyn Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    tol: f64,
) -> Result<f64, RootError> {
    let (flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Ok(lo);
    }
    if fhi == 0.0 {
        return Ok(hi);
    }
    if !(flo.is_finite() && fhi.is_finite()) || flo.signum() == fhi.signum() {
        return Err(RootError::NoBracket { what, lo, hi });
    }
    let solver = BrentRoot::new(lo, hi, tol);
    let res = Executor::new(Scalar(f), solver)
        .configure(|s| s.max_iters(200))
        .run()
        .map_err(|e| RootError::Solver {
            what,
            message: e.to_string(),
        })?;
    res.state()
        .get_best_param()
        .copied()
        .ok_or(RootError::Solver {
            what,
            message: "no best parameter".into(),
        })
}

/// Scans `grid` (ordered) and returns the first adjacent pair `(x_i, x_{i+1})` where `f` changes
/// sign, or `None`.
pub fn first_bracket(f: &dyn Fn(f64) -> f64, grid: &[f64]) -> Option<(f64, f64)> {
    let mut prev: Option<(f64, f64)> = None;
    for &x in grid {
        let fx = f(x);
        if let Some((xp, fp)) = prev {
            if fx == 0.0 || (fp.is_finite() && fx.is_finite() && fp.signum() != fx.signum()) {
                return Some((xp, x));
            }
        }
        prev = Some((x, fx));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_sqrt2() {
        let r = brent("x", &|x| x * x - 2.0, 0.0, 2.0, 1e-15).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
    }

    #[test]
    fn brent_reports_missing_bracket() {
        assert!(matches!(
            brent("x", &|x| x * x + 1.0, -1.0, 1.0, 1e-12),
            Err(RootError::NoBracket { .. })
        ));
    }

    #[test]
    fn bracket_scan_finds_first_change() {
        let grid: Vec<f64> = (0..=10).map(|i| i as f64).collect();
        let b = first_bracket(&|x| (x - 3.5) * (x - 7.5), &grid).unwrap();
        assert_eq!(b, (3.0, 4.0));
    }
}
