//! Symmetric banded matrices and their `LDL^T` factorisation with inertia.
//!
//! The global tangent of a beam discretisation is symmetric and banded (nodes are numbered
//! along the axis). We store the lower band (`kd` sub-diagonals) and factor `K = L D L^T`
//! without pivoting, in `O(n kd^2)` flops and `O(n kd)` memory. By Sylvester's law of inertia
//! the signs of `D` count the negative eigenvalues of `K` (the stability index) at no extra
//! cost. Without pivoting the factorisation is backward stable for definite matrices; when a
//! pivot is tiny relative to its column (an indefinite matrix near a singular leading minor),
//! [`BandLdlt::pivot_growth`] is large and the caller falls back to a pivoted sparse LU (faer),
//! see [`crate::linsolve`].

use thiserror::Error;

/// A symmetric matrix stored by its lower band: entry `(i, j)` with `j <= i <= j + kd`.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    n: usize,
    kd: usize,
    /// Column-major lower band: `data[j * (kd + 1) + (i - j)]`.
    data: Vec<f64>,
}

/// Failure of the banded factorisation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BandError {
    /// An exactly zero (or non-finite) pivot: the matrix (or a leading minor) is singular.
    #[error("zero or non-finite pivot {value} at row {row} of {n}")]
    ZeroPivot {
        /// Row of the pivot.
        row: usize,
        /// Matrix size.
        n: usize,
        /// Pivot value.
        value: f64,
    },
}

impl BandMatrix {
    /// An `n x n` zero matrix with `kd` sub-diagonals.
    pub fn zeros(n: usize, kd: usize) -> Self {
        let kd = kd.min(n.saturating_sub(1));
        Self {
            n,
            kd,
            data: vec![0.0; n * (kd + 1)],
        }
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of sub-diagonals.
    pub fn kd(&self) -> usize {
        self.kd
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.kd, "({i},{j}) outside band {}", self.kd);
        j * (self.kd + 1) + (i - j)
    }

    /// Entry `(i, j)` (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if i.abs_diff(j) > self.kd {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }

    /// Adds `v` to entry `(i, j)` (and so to `(j, i)`). Panics (debug) outside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.data[k] += v;
    }

    /// `y = K x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for j in 0..self.n {
            let base = j * (self.kd + 1);
            y[j] += self.data[base] * x[j];
            for d in 1..=self.kd.min(self.n - 1 - j) {
                let a = self.data[base + d];
                y[j + d] += a * x[j];
                y[j] += a * x[j + d];
            }
        }
        y
    }

    /// `y = |K| |x|` (entrywise absolute values): the size of the terms that make up `K x`,
    /// hence the round-off floor `~ eps |K| |x|` of a residual assembled from them.
    pub fn abs_mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for j in 0..self.n {
            let base = j * (self.kd + 1);
            y[j] += self.data[base].abs() * x[j].abs();
            for d in 1..=self.kd.min(self.n - 1 - j) {
                let a = self.data[base + d].abs();
                y[j + d] += a * x[j].abs();
                y[j] += a * x[j + d].abs();
            }
        }
        y
    }

    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n).map(|j| self.data[j * (self.kd + 1)]).collect()
    }

    /// Dense copy (row-major `Vec<Vec<f64>>` is avoided: returns a faer matrix).
    pub fn to_dense(&self) -> faer::Mat<f64> {
        faer::Mat::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }

    /// The nonzero pattern as triplets of the full (both triangles) matrix.
    pub fn triplets(&self) -> Vec<faer::sparse::Triplet<usize, usize, f64>> {
        let mut t = Vec::with_capacity(self.n * (2 * self.kd + 1));
        for j in 0..self.n {
            for d in 0..=self.kd.min(self.n - 1 - j) {
                let v = self.data[j * (self.kd + 1) + d];
                t.push(faer::sparse::Triplet::new(j + d, j, v));
                if d > 0 {
                    t.push(faer::sparse::Triplet::new(j, j + d, v));
                }
            }
        }
        t
    }

    /// Factors `K = L D L^T` (no pivoting). Cost `O(n kd^2)`.
    pub fn ldlt(&self) -> Result<BandLdlt, BandError> {
        let n = self.n;
        let kd = self.kd;
        let w = kd + 1;
        let mut l = self.data.clone();
        let mut max_ratio = 0.0f64;
        for j in 0..n {
            let base = j * w;
            let dj = l[base];
            if !(dj.is_finite()) || dj == 0.0 {
                return Err(BandError::ZeroPivot {
                    row: j,
                    n,
                    value: dj,
                });
            }
            let orig = self.data[base].abs();
            let m = kd.min(n - 1 - j);
            // Column j below the diagonal holds D_j * L_ij; convert to L_ij and update the
            // trailing band: K_ik -= L_ij D_j L_kj.
            let mut col = [0.0f64; 64];
            let use_stack = m <= 64;
            let mut heap = Vec::new();
            let c: &mut [f64] = if use_stack {
                &mut col[..m]
            } else {
                heap.resize(m, 0.0);
                &mut heap[..]
            };
            c.copy_from_slice(&l[base + 1..base + 1 + m]);
            for d in 1..=m {
                let lij = c[d - 1] / dj;
                l[base + d] = lij;
                let i = j + d;
                let ibase = i * w;
                // update column i, rows i..=j+m: K[r, i] -= L_rj * D_j * L_ij = c_r * L_ij
                for r in d..=m {
                    l[ibase + (r - d)] -= c[r - 1] * lij;
                }
            }
            let ratio = orig.max(self.col_norm(j)) / dj.abs();
            max_ratio = max_ratio.max(ratio);
        }
        Ok(BandLdlt {
            n,
            kd,
            l,
            pivot_growth: max_ratio,
        })
    }

    fn col_norm(&self, j: usize) -> f64 {
        let mut m = 0.0f64;
        let lo = j.saturating_sub(self.kd);
        let hi = (j + self.kd).min(self.n - 1);
        for i in lo..=hi {
            m = m.max(self.get(i, j).abs());
        }
        m
    }
}

/// The factors of [`BandMatrix::ldlt`].
#[derive(Debug, Clone)]
pub struct BandLdlt {
    n: usize,
    kd: usize,
    /// Unit lower factor below the diagonal, `D` on the diagonal (same layout as the matrix).
    l: Vec<f64>,
    pivot_growth: f64,
}

impl BandLdlt {
    /// The pivots `D`.
    pub fn pivots(&self) -> Vec<f64> {
        (0..self.n).map(|j| self.l[j * (self.kd + 1)]).collect()
    }

    /// Inertia `(negative, zero, positive)` pivot counts: by Sylvester's law, the numbers of
    /// negative, zero and positive eigenvalues of `K`.
    pub fn inertia(&self) -> (usize, usize, usize) {
        let mut neg = 0;
        let mut zero = 0;
        for j in 0..self.n {
            let d = self.l[j * (self.kd + 1)];
            if d < 0.0 {
                neg += 1;
            } else if d == 0.0 {
                zero += 1;
            }
        }
        (neg, zero, self.n - neg - zero)
    }

    /// Largest ratio `max|K_ij| (column j) / |D_j|`: ~1 for well-conditioned definite matrices;
    /// very large values flag a near-singular leading minor (unstable without pivoting).
    pub fn pivot_growth(&self) -> f64 {
        self.pivot_growth
    }

    /// Solves `K x = b` in place. Cost `O(n kd)`.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, kd, w) = (self.n, self.kd, self.kd + 1);
        for j in 0..n {
            let xj = x[j];
            for d in 1..=kd.min(n - 1 - j) {
                x[j + d] -= self.l[j * w + d] * xj;
            }
        }
        for (j, xj) in x.iter_mut().enumerate() {
            *xj /= self.l[j * w];
        }
        for j in (0..n).rev() {
            let mut s = x[j];
            for d in 1..=kd.min(n - 1 - j) {
                s -= self.l[j * w + d] * x[j + d];
            }
            x[j] = s;
        }
    }

    /// Solves `K x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test_matrix(n: usize, kd: usize, shift: f64) -> BandMatrix {
        let mut k = BandMatrix::zeros(n, kd);
        for j in 0..n {
            for d in 0..=kd.min(n - 1 - j) {
                let v = if d == 0 {
                    4.0 + shift + (j % 3) as f64
                } else {
                    ((j * 7 + d * 3) % 5) as f64 * 0.3 - 0.6
                };
                k.add(j + d, j, v);
            }
        }
        k
    }

    #[test]
    fn solve_matches_product() {
        let k = test_matrix(40, 5, 0.0);
        let x: Vec<f64> = (0..40).map(|i| (i as f64 * 0.37).sin()).collect();
        let b = k.mul_vec(&x);
        let f = k.ldlt().unwrap();
        let y = f.solve(&b);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn inertia_matches_dense_eigenvalues() {
        // Shift the diagonal down so the matrix is indefinite; compare the negative pivot count
        // with the eigenvalues of the dense copy (faer).
        for shift in [-1.0, -3.0, -4.5, -6.0] {
            let k = test_matrix(30, 4, shift);
            let evals = k
                .to_dense()
                .self_adjoint_eigenvalues(faer::Side::Lower)
                .unwrap();
            let neg = evals.iter().filter(|&&e| e < 0.0).count();
            let f = k.ldlt().unwrap();
            assert_eq!(f.inertia().0, neg, "shift {shift}");
        }
    }
}
