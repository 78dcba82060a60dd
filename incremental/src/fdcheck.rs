//! Finite-difference checks of the discrete problem: one shared helper that every element,
//! law and load combination is tested with (russell_nonlin style).
//!
//! Central differences with step `h` have truncation error `O(h^2)`; with `h = 1e-6` on O(1)
//! states the expected agreement is ~1e-8 relative to the largest entry.

use crate::discretisation::{Discretisation, EvalError, Need};

/// Largest discrepancies found: `(residual vs dEnergy, tangent vs dResidual, dR/dp vs FD)`,
/// each relative to the largest entry of the analytic quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FdReport {
    /// `max |R - dPi/du| / max |R|`.
    pub residual: f64,
    /// `max |K - dR/du| / max |K|`.
    pub tangent: f64,
    /// `max |dR/dp - FD| / max |dR/dp|`.
    pub load: f64,
}

/// Compares the analytic residual, tangent and load derivative at `(u, p)` with central
/// differences of step `h`.
pub fn check(disc: &Discretisation, u: &[f64], p: f64, h: f64) -> Result<FdReport, EvalError> {
    let all = Need {
        residual: true,
        tangent: true,
    };
    let ev = disc.evaluate(u, p, all)?;
    let k = ev.tangent.as_ref().expect("tangent");
    let n = u.len();
    let rmax = ev
        .residual
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    let kmax = k.max_abs().max(1e-300);
    let (mut er, mut ek) = (0.0f64, 0.0f64);
    for j in 0..n {
        let mut up = u.to_vec();
        up[j] += h;
        let mut um = u.to_vec();
        um[j] -= h;
        let ep = disc.evaluate(&up, p, all)?;
        let em = disc.evaluate(&um, p, all)?;
        let fd = (ep.energy - em.energy) / (2.0 * h);
        er = er.max((fd - ev.residual[j]).abs() / rmax);
        for i in 0..n {
            let fdk = (ep.residual[i] - em.residual[i]) / (2.0 * h);
            ek = ek.max((fdk - k.get(i, j)).abs() / kmax);
        }
    }
    let dp = disc.load_derivative(u);
    let dmax = dp.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let rp = disc.evaluate(u, p + h, all)?.residual;
    let rm = disc.evaluate(u, p - h, all)?.residual;
    let el = (0..n).fold(0.0f64, |m, i| {
        m.max(((rp[i] - rm[i]) / (2.0 * h) - dp[i]).abs() / dmax)
    });
    Ok(FdReport {
        residual: er,
        tangent: ek,
        load: el,
    })
}
