//! Factorisation of the global tangent: banded `LDL^T` (inertia) with a pivoted sparse-LU
//! fallback (faer) for solves when `LDL^T` without pivoting is unreliable.
//!
//! Cost per factorisation: `O(n kd^2)` for the band (`kd` = half-bandwidth, 8 for quadratic
//! Timoshenko elements, 7 for Hermite), plus, only when needed, faer's sparse LU.

use crate::band::{BandLdlt, BandMatrix};
use faer::prelude::*;
use faer::sparse::SparseColMat;
use thiserror::Error;

/// Pivot growth above which `LDL^T` solves are replaced by a pivoted LU.
pub const PIVOT_GROWTH_LIMIT: f64 = 1e10;

/// The tangent could not be factored.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("singular tangent ({n} x {n}): {reason}")]
pub struct SingularTangent {
    /// Matrix size.
    pub n: usize,
    /// What failed.
    pub reason: String,
}

/// A factored tangent.
pub struct Factor {
    ldlt: Option<BandLdlt>,
    lu: Option<faer::sparse::linalg::solvers::Lu<usize, f64>>,
    n: usize,
}

impl std::fmt::Debug for Factor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Factor")
            .field("n", &self.n)
            .field("ldlt", &self.ldlt.is_some())
            .field("lu_fallback", &self.lu.is_some())
            .finish()
    }
}

impl Factor {
    /// Factors `k`: `LDL^T` first; a sparse LU too when a pivot is zero or its growth exceeds
    /// [`PIVOT_GROWTH_LIMIT`].
    pub fn new(k: &BandMatrix) -> Result<Self, SingularTangent> {
        let n = k.n();
        let ldlt = k.ldlt().ok();
        let need_lu = match &ldlt {
            None => true,
            Some(f) => f.pivot_growth().is_nan() || f.pivot_growth() >= PIVOT_GROWTH_LIMIT,
        };
        let lu = if need_lu {
            let sp = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &k.triplets())
                .map_err(|e| SingularTangent {
                    n,
                    reason: format!("sparse assembly: {e:?}"),
                })?;
            Some(sp.sp_lu().map_err(|e| SingularTangent {
                n,
                reason: format!("sparse LU: {e:?}"),
            })?)
        } else {
            None
        };
        if ldlt.is_none() && lu.is_none() {
            return Err(SingularTangent {
                n,
                reason: "no factorisation".into(),
            });
        }
        Ok(Self { ldlt, lu, n })
    }

    /// Number of negative eigenvalues of the tangent (its stability index), when the `LDL^T`
    /// factorisation exists.
    pub fn negative_eigenvalues(&self) -> Option<usize> {
        self.ldlt.as_ref().map(|f| f.inertia().0)
    }

    /// True when solves go through the pivoted LU fallback.
    pub fn uses_lu(&self) -> bool {
        self.lu.is_some()
    }

    /// Solves `K x = b`; fails when the result is not finite (singular matrix).
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, SingularTangent> {
        let x = if let Some(lu) = &self.lu {
            let mut rhs = Mat::<f64>::from_fn(self.n, 1, |i, _| b[i]);
            lu.solve_in_place(rhs.as_mut());
            (0..self.n).map(|i| rhs[(i, 0)]).collect::<Vec<_>>()
        } else if let Some(f) = &self.ldlt {
            f.solve(b)
        } else {
            unreachable!("Factor::new guarantees one factorisation")
        };
        if x.iter().all(|v| v.is_finite()) {
            Ok(x)
        } else {
            Err(SingularTangent {
                n: self.n,
                reason: "solution not finite".into(),
            })
        }
    }
}
