//! Factorisation of the global tangent: banded `LDL^T` (inertia) with a pivoted sparse-LU
//! fallback (faer) for solves when `LDL^T` without pivoting is unreliable: at a zero pivot, or
//! when its pivot growth is large and a solve's backward error shows it.
//!
//! Cost per factorisation: `O(n kd^2)` for the band (`kd` = half-bandwidth, 8 for quadratic
//! Timoshenko elements, 7 for Hermite), plus, only when needed, faer's sparse LU.

use crate::band::{BandLdlt, BandMatrix};
use faer::prelude::*;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::SparseColMat;
use std::cell::RefCell;
use std::sync::OnceLock;
use thiserror::Error;

/// Pivot growth above which `LDL^T` solves are replaced by a pivoted LU.
pub const PIVOT_GROWTH_LIMIT: f64 = 1e10;

/// The symbolic analysis (column ordering, elimination structure) of the last sparse LU,
/// with the sparsity pattern it belongs to.
struct SymbolicCache {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicLu<usize>,
}

thread_local! {
    /// Per thread: the pattern of every tangent of one discretisation is the same band, so the
    /// symbolic analysis (over half of a fresh `sp_lu` at these sizes) is done once per
    /// pattern.
    static SYMBOLIC: RefCell<Option<SymbolicCache>> = const { RefCell::new(None) };
}

/// faer's pivoted sparse LU of `sp`, reusing the symbolic analysis when the pattern is the
/// cached one (compared entry by entry). The same computation as `sp.sp_lu()`, which is
/// `Lu::try_new_with_symbolic(SymbolicLu::try_new(pattern), sp)`: the numeric factor is
/// identical.
fn sparse_lu(sp: &SparseColMat<usize, f64>) -> Result<Lu<usize, f64>, String> {
    let pattern = sp.symbolic();
    let symbolic = SYMBOLIC.with(|cache| -> Result<SymbolicLu<usize>, String> {
        let mut cache = cache.borrow_mut();
        if let Some(c) = cache.as_ref() {
            if pattern.col_nnz().is_none()
                && c.col_ptr == pattern.col_ptr()
                && c.row_idx == pattern.row_idx()
            {
                return Ok(c.symbolic.clone());
            }
        }
        let symbolic =
            SymbolicLu::try_new(pattern).map_err(|e| format!("sparse LU (symbolic): {e:?}"))?;
        if pattern.col_nnz().is_none() {
            *cache = Some(SymbolicCache {
                col_ptr: pattern.col_ptr().to_vec(),
                row_idx: pattern.row_idx().to_vec(),
                symbolic: symbolic.clone(),
            });
        }
        Ok(symbolic)
    })?;
    Lu::try_new_with_symbolic(symbolic, sp.as_ref()).map_err(|e| format!("sparse LU: {e:?}"))
}

/// The tangent could not be factored.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("singular tangent ({n} x {n}): {reason}")]
pub struct SingularTangent {
    /// Matrix size.
    pub n: usize,
    /// What failed.
    pub reason: String,
}

/// Largest componentwise backward error `max_i |b - K x|_i / (|K| |x| + |b|)_i` (Oettli-Prager)
/// accepted from a solve with an `LDL^T` whose pivot growth exceeds [`PIVOT_GROWTH_LIMIT`]:
/// `64 eps` times the bandwidth (a backward-stable banded solve gives a few `eps` per term of
/// a row; faer's pivoted LU, the alternative, reaches about `eps`).
fn accepted_backward_error(kd: usize) -> f64 {
    64.0 * f64::EPSILON * (2 * kd + 1) as f64
}

/// The matrix of an `LDL^T` whose pivot growth exceeds [`PIVOT_GROWTH_LIMIT`] (or that broke
/// down), kept to check each solve's backward error, and the pivoted LU, built on the first
/// solve that needs it.
struct Checked {
    k: BandMatrix,
    lu: OnceLock<Result<Lu<usize, f64>, String>>,
}

impl Checked {
    fn lu(&self) -> Result<&Lu<usize, f64>, SingularTangent> {
        let n = self.k.n();
        self.lu
            .get_or_init(|| {
                let sp =
                    SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &self.k.triplets())
                        .map_err(|e| format!("sparse assembly: {e:?}"))?;
                sparse_lu(&sp)
            })
            .as_ref()
            .map_err(|reason| SingularTangent {
                n,
                reason: reason.clone(),
            })
    }

    /// `max_i |b - K x|_i / (|K| |x| + |b|)_i` and the residual `b - K x`.
    fn backward_error(&self, x: &[f64], b: &[f64]) -> (f64, Vec<f64>) {
        let (kx, scale) = self.k.mul_vec_and_abs(x);
        let mut worst = 0.0f64;
        let r: Vec<f64> = kx
            .iter()
            .zip(b)
            .zip(&scale)
            .map(|((kxi, bi), si)| {
                let ri = bi - kxi;
                let d = si + bi.abs();
                let w = if d > 0.0 {
                    ri.abs() / d
                } else if ri == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                };
                // (NaN compares false: a non-finite solution is caught by the caller.)
                if w > worst {
                    worst = w;
                }
                ri
            })
            .collect();
        (worst, r)
    }
}

/// A factored tangent.
pub struct Factor {
    ldlt: Option<BandLdlt>,
    checked: Option<Checked>,
    n: usize,
}

impl std::fmt::Debug for Factor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Factor")
            .field("n", &self.n)
            .field("ldlt", &self.ldlt.is_some())
            .field("checked", &self.checked.is_some())
            .field(
                "lu_built",
                &self.checked.as_ref().is_some_and(|c| c.lu.get().is_some()),
            )
            .finish()
    }
}

impl Factor {
    /// Factors `k` by banded `LDL^T`. When a pivot is zero the pivoted sparse LU (faer) is
    /// factored at once; when the `LDL^T`'s pivot growth exceeds [`PIVOT_GROWTH_LIMIT`], `k` is
    /// kept and every solve is checked (see [`Self::solve`]), the LU built only if a check
    /// fails. Cost: `O(n kd^2)`; the kept copy `O(n kd)`.
    pub fn new(k: &BandMatrix) -> Result<Self, SingularTangent> {
        Self::new_reusing(k, None)
    }

    /// [`Self::new`] with the `LDL^T` factor written into `storage` (from
    /// [`Self::into_storage`] of an earlier factorisation of the same size; see
    /// [`BandMatrix::ldlt_reusing`]): the same factorisation, without its allocation.
    pub fn new_reusing(k: &BandMatrix, storage: Option<Vec<f64>>) -> Result<Self, SingularTangent> {
        let n = k.n();
        let ldlt = k.ldlt_reusing(storage).ok();
        let need_check = match &ldlt {
            None => true,
            Some(f) => f.pivot_growth().is_nan() || f.pivot_growth() >= PIVOT_GROWTH_LIMIT,
        };
        let checked = need_check.then(|| Checked {
            k: k.clone(),
            lu: OnceLock::new(),
        });
        if let (None, Some(c)) = (&ldlt, &checked) {
            // No LDL^T: the LU is the factorisation (its failure is this one's).
            c.lu()?;
        }
        Ok(Self { ldlt, checked, n })
    }

    /// The `LDL^T` factor's storage (none if it broke down), for [`Self::new_reusing`].
    pub fn into_storage(self) -> Option<Vec<f64>> {
        self.ldlt.map(BandLdlt::into_storage)
    }

    /// Number of negative eigenvalues of the tangent (its stability index), when the `LDL^T`
    /// factorisation exists.
    pub fn negative_eigenvalues(&self) -> Option<usize> {
        self.ldlt.as_ref().map(|f| f.inertia().0)
    }

    /// True when the `LDL^T` alone is not trusted: it broke down, or its pivot growth exceeds
    /// [`PIVOT_GROWTH_LIMIT`] (solves are checked and may go through the pivoted LU).
    pub fn uses_lu(&self) -> bool {
        self.checked.is_some()
    }

    /// True when the pivoted LU has been built (a zero pivot, or a solve whose check failed).
    pub fn lu_built(&self) -> bool {
        self.checked.as_ref().is_some_and(|c| c.lu.get().is_some())
    }

    /// `K x = a` and `K y = b` together: with a trusted `LDL^T` in one pass over the factor
    /// ([`BandLdlt::solve2_in_place`]: the two dependency chains overlap, for about the time
    /// of one solve), bit for bit the results of two [`Self::solve`] calls; otherwise those
    /// two calls.
    pub fn solve2(&self, a: &[f64], b: &[f64]) -> Result<(Vec<f64>, Vec<f64>), SingularTangent> {
        if let (Some(f), None) = (&self.ldlt, &self.checked) {
            let (mut x, mut y) = (a.to_vec(), b.to_vec());
            f.solve2_in_place(&mut x, &mut y);
            return Ok((self.finite(x)?, self.finite(y)?));
        }
        Ok((self.solve(a)?, self.solve(b)?))
    }

    /// Solves `K x = b`; fails when the result is not finite (singular matrix).
    ///
    /// With a trusted `LDL^T`: its two triangular solves, `O(n kd)`. Otherwise the `LDL^T`
    /// solution is accepted when its componentwise backward error is at most
    /// `accepted_backward_error` (one product with `K` and one with `|K|`), else after one
    /// step of iterative refinement that meets it; else the pivoted LU's solution is returned.
    /// (A large pivot growth flags ill-conditioning as well as instability; the check tells
    /// them apart: an ill-conditioned but stable factorisation passes.)
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, SingularTangent> {
        let x = match (&self.ldlt, &self.checked) {
            (Some(f), None) => f.solve(b),
            (Some(f), Some(c)) => {
                let tol = accepted_backward_error(c.k.kd());
                let finite = |x: &[f64]| x.iter().all(|v| v.is_finite());
                let mut x = f.solve(b);
                let mut passed = false;
                if finite(&x) {
                    let (w, r) = c.backward_error(&x, b);
                    passed = w <= tol;
                    if !passed {
                        let dx = f.solve(&r);
                        x.iter_mut().zip(&dx).for_each(|(xi, di)| *xi += di);
                        passed = finite(&x) && c.backward_error(&x, b).0 <= tol;
                    }
                }
                if passed {
                    x
                } else {
                    lu_solve(c.lu()?, b, self.n)
                }
            }
            (None, Some(c)) => lu_solve(c.lu()?, b, self.n),
            (None, None) => unreachable!("Factor::new keeps the matrix when LDL^T fails"),
        };
        self.finite(x)
    }

    /// `x`, or the error of a solution that is not finite.
    fn finite(&self, x: Vec<f64>) -> Result<Vec<f64>, SingularTangent> {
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

/// `x = K^-1 b` by the pivoted LU.
fn lu_solve(lu: &Lu<usize, f64>, b: &[f64], n: usize) -> Vec<f64> {
    let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
    lu.solve_in_place(rhs.as_mut());
    (0..n).map(|i| rhs[(i, 0)]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric band matrix with a zero leading pivot (so `LDL^T` fails and the LU is
    /// used): `K_00 = 0`, off-diagonals `c`, diagonal `4 + j % 3` elsewhere.
    fn zero_pivot_matrix(n: usize, kd: usize, c: f64) -> BandMatrix {
        let mut k = BandMatrix::zeros(n, kd);
        for j in 0..n {
            if j > 0 {
                k.add(j, j, 4.0 + (j % 3) as f64);
            }
            for d in 1..=kd.min(n - 1 - j) {
                k.add(j + d, j, c * (1.0 + 0.1 * d as f64));
            }
        }
        k
    }

    /// A bordered band (`BandMatrix::zeros_bordered`, the strip numbered by rows) takes the
    /// same fallback as a plain one: with a zero pivot in its band, or in its Schur
    /// complement (`S = [[0, 1], [1, 0]]`: `K` nonsingular, its unpivoted `LDL^T` not), the
    /// pivoted LU (built from `triplets`, border included) solves it: residual `<= 1e-13`
    /// of `max |K| |x|`, as for the plain band.
    #[test]
    fn bordered_matrices_fall_back_to_the_lu() {
        let (n, kd, p) = (30usize, 4usize, 2usize);
        let m = n - p;
        let build = |zero_band: bool| {
            let mut k = BandMatrix::zeros_bordered(n, kd, p);
            for j in 0..m {
                if !(zero_band && j == 0) {
                    k.add(j, j, 4.0 + (j % 3) as f64);
                }
                for d in 1..=kd.min(m - 1 - j) {
                    k.add(j + d, j, 0.5 / d as f64);
                }
            }
            for r in 0..p {
                for j in 0..m {
                    k.add(m + r, j, ((j + 3 * r) as f64 * 0.7).sin());
                }
            }
            k
        };
        // Band pivot zero: LDL^T fails, LU at once.
        let k = build(true);
        assert!(k.ldlt().is_err());
        // Schur pivot zero: C = B^T A^-1 B + [[0, 1], [1, 0]].
        let mut k2 = build(false);
        let a = {
            let mut a = BandMatrix::zeros(m, kd);
            for j in 0..m {
                for i in j..=(j + kd).min(m - 1) {
                    a.add(i, j, k2.get(i, j));
                }
            }
            a.ldlt().unwrap()
        };
        let b: Vec<Vec<f64>> = (0..p)
            .map(|r| (0..m).map(|j| k2.get(m + r, j)).collect())
            .collect();
        for (r, br) in b.iter().enumerate() {
            let z = a.solve(br);
            for (c, bc) in b.iter().enumerate().take(r + 1) {
                let btz: f64 = bc.iter().zip(&z).map(|(x, y)| x * y).sum();
                k2.add(m + r, m + c, btz + if r == c { 0.0 } else { 1.0 });
            }
        }
        assert!(k2.ldlt().is_err());
        for k in [k, k2] {
            let f = Factor::new(&k).unwrap();
            assert!(f.lu_built());
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let x = f.solve(&rhs).unwrap();
            let (res, scale) = residual(&k, &x, &rhs);
            assert!(res <= 1e-13 * scale, "residual {res:e}");
        }
    }

    /// The paired solve is bit for bit two single solves, on a trusted factor and on a
    /// checked one (large pivot growth).
    #[test]
    fn paired_solves_equal_two_single_solves() {
        for (n, kd, delta) in [(40, 8, 1.0), (25, 3, 1e-12)] {
            let mut k = BandMatrix::zeros(n, kd);
            for i in 0..n {
                k.add(i, i, 4.0 + (i as f64 * 0.3).sin());
                for d in 1..=kd.min(n - 1 - i) {
                    k.add(i + d, i, 0.3 / d as f64);
                }
            }
            // A tiny leading pivot makes the factor's growth large (a checked factor).
            k.add(0, 0, delta - k.get(0, 0));
            let f = Factor::new(&k).unwrap();
            assert_eq!(
                f.uses_lu(),
                delta < 1e-6,
                "n {n}: checked only with the tiny pivot"
            );
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.11).cos() - 0.5).collect();
            let (x, y) = f.solve2(&a, &b).unwrap();
            assert_eq!(x, f.solve(&a).unwrap());
            assert_eq!(y, f.solve(&b).unwrap());
        }
    }

    /// The LU fallback with a cached symbolic analysis (same pattern, new values; then a new
    /// pattern) gives exactly faer's fresh `sp_lu` solution, and that solution solves the
    /// system: residual `<= 1e-13 max (|K| |x|)` (pivoted LU backward error `~ n eps` times
    /// a small growth factor, here `n <= 40`).
    #[test]
    fn lu_fallback_with_cached_symbolic_matches_fresh_lu() {
        for (n, kd, c) in [
            (30usize, 4usize, 0.7),
            (30, 4, -0.3),
            (40, 5, 0.5),
            (30, 4, 0.9),
        ] {
            let k = zero_pivot_matrix(n, kd, c);
            let f = Factor::new(&k).unwrap();
            assert!(f.uses_lu());
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let x = f.solve(&b).unwrap();
            let sp =
                SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &k.triplets()).unwrap();
            let fresh = sp.sp_lu().unwrap();
            let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
            fresh.solve_in_place(rhs.as_mut());
            for (i, xi) in x.iter().enumerate() {
                assert_eq!(xi.to_bits(), rhs[(i, 0)].to_bits(), "n {n} c {c} row {i}");
            }
            let (res, scale) = residual(&k, &x, &b);
            assert!(res <= 1e-13 * scale, "residual {res:e}");
        }
    }

    /// `(max |K x - b|, max |K| |x|)`: the residual of `x` and the size of its terms.
    fn residual(k: &BandMatrix, x: &[f64], b: &[f64]) -> (f64, f64) {
        let res = k
            .mul_vec(x)
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (a, bi)| m.max((a - bi).abs()));
        let scale = k.abs_mul_vec(x).iter().fold(0.0f64, |m, v| m.max(*v));
        (res, scale)
    }

    /// Componentwise backward error of `x` for `K x = b`.
    fn omega(k: &BandMatrix, x: &[f64], b: &[f64]) -> f64 {
        let kx = k.mul_vec(x);
        let s = k.abs_mul_vec(x);
        kx.iter()
            .zip(b)
            .zip(&s)
            .map(|((a, bi), si)| (bi - a).abs() / (si + bi.abs()))
            .fold(0.0, f64::max)
    }

    /// An ill-conditioned positive definite band (`[[1, 1], [1, 1 + eps_j]]` blocks,
    /// `eps_j` down to 1e-13, weakly coupled): the pivots `~eps_j` under entries `~1` make
    /// the pivot growth exceed the limit, so solves are checked, but `LDL^T` of a positive
    /// definite matrix is backward stable and passes the check: no LU is built.
    #[test]
    fn an_ill_conditioned_stable_factor_is_checked_but_needs_no_lu() {
        let (n, kd) = (40usize, 2usize);
        let mut k = BandMatrix::zeros(n, kd);
        for j in 0..n {
            let eps = 10f64.powf(-13.0 * (j / 2) as f64 / (n / 2 - 1) as f64);
            k.add(j, j, if j % 2 == 0 { 1.0 } else { 1.0 + eps });
            if j % 2 == 0 {
                k.add(j + 1, j, 1.0);
            }
            if j + 2 < n {
                k.add(j + 2, j, 1e-3 * eps);
            }
        }
        let f = Factor::new(&k).unwrap();
        assert!(
            f.uses_lu(),
            "pivot growth below the limit: the test does not test the check"
        );
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos()).collect();
        let x = f.solve(&b).unwrap();
        assert!(!f.lu_built(), "the stable LDL^T was replaced by the LU");
        let w = omega(&k, &x, &b);
        assert!(w <= accepted_backward_error(kd), "backward error {w:e}");
    }

    /// An indefinite band with a tiny leading pivot `delta` (`[[delta, 1], [1, 1]]` blocks
    /// along the diagonal, coupled): `LDL^T` without pivoting is unstable (multipliers
    /// `1 / delta`). Every solve meets the accepted backward error, by refinement or by the LU,
    /// and the smallest `delta` needs the LU.
    #[test]
    fn an_unstable_factor_is_caught_by_its_backward_error() {
        let (n, kd) = (30usize, 2usize);
        let mut built = Vec::new();
        for delta in [1e-11, 1e-13, 1e-15] {
            let mut k = BandMatrix::zeros(n, kd);
            for j in 0..n {
                k.add(j, j, if j % 2 == 0 { delta } else { 1.0 });
                if j + 1 < n {
                    k.add(j + 1, j, if j % 2 == 0 { 1.0 } else { 0.3 });
                }
                if j + 2 < n {
                    k.add(j + 2, j, 0.01);
                }
            }
            let f = Factor::new(&k).unwrap();
            assert!(f.uses_lu(), "delta {delta:e}: growth below the limit");
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).sin() + 0.2).collect();
            let x = f.solve(&b).unwrap();
            let w = omega(&k, &x, &b);
            assert!(
                w <= accepted_backward_error(kd),
                "delta {delta:e}: backward error {w:e}"
            );
            // The unchecked LDL^T solution is worse than accepted at the smallest delta,
            // so the check matters there.
            if delta == 1e-15 {
                let plain = k.ldlt().unwrap().solve(&b);
                let wp = omega(&k, &plain, &b);
                assert!(wp > accepted_backward_error(kd), "plain LDL^T {wp:e}");
            }
            built.push(f.lu_built());
        }
        assert_eq!(built.last(), Some(&true), "{built:?}");
    }
}
