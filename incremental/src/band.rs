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

    /// Column `j` of the stored lower band: entry `d` is `(j + d, j)`, `d = 0..=kd` (entries
    /// past row `n - 1` are padding and must stay zero). For scattering element blocks directly.
    #[inline]
    pub fn band_column_mut(&mut self, j: usize) -> &mut [f64] {
        let w = self.kd + 1;
        &mut self.data[j * w..(j + 1) * w]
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

    /// Factors `K = L D L^T` (no pivoting), right-looking by columns:
    /// `D_j = K_jj^{(j)}`, `L_ij = K_ij^{(j)} / D_j`, `K_ik^{(j+1)} = K_ik^{(j)} - L_ij D_j L_kj`
    /// for `j < i, k <= j + kd` (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 4.1.2
    /// restricted to the band, Sec. 4.3).
    ///
    /// Cost: `n kd (kd + 1) / 2 ~ n kd^2 / 2` multiply-adds and `n kd` divisions; memory
    /// `n (kd + 1)` numbers (the factor overwrites a copy of the band). Interior columns of
    /// the common half-bandwidths (5, 7, 8, 11) run a kernel with the bandwidth fixed at
    /// compile time (unrolled, bounds checks hoisted); every entry sees the same operations in
    /// the same order as in the generic loop, so the factor is bit-for-bit the same.
    pub fn ldlt(&self) -> Result<BandLdlt, BandError> {
        let n = self.n;
        let kd = self.kd;
        let mut l = self.data.clone();
        let colmax = self.row_col_max_abs();
        let mut max_ratio = 0.0f64;
        // Columns j with j + kd <= n - 1 have a full-length sub-diagonal part.
        let interior = n.saturating_sub(kd);
        let done = match kd {
            5 => factor_fixed::<5>(&mut l, &colmax, interior, n, &mut max_ratio)?,
            7 => factor_fixed::<7>(&mut l, &colmax, interior, n, &mut max_ratio)?,
            8 => factor_fixed::<8>(&mut l, &colmax, interior, n, &mut max_ratio)?,
            11 => factor_fixed::<11>(&mut l, &colmax, interior, n, &mut max_ratio)?,
            _ => 0,
        };
        for j in done..n {
            factor_column(&mut l, &colmax, j, kd, n, &mut max_ratio)?;
        }
        Ok(BandLdlt {
            n,
            kd,
            l,
            pivot_growth: max_ratio,
        })
    }

    /// `max_i |K_ij|` over row/column `j` of the band (diagonal included), for every `j`:
    /// the numerator of [`BandLdlt::pivot_growth`]. One pass, `O(n kd)`.
    fn row_col_max_abs(&self) -> Vec<f64> {
        let (n, w) = (self.n, self.kd + 1);
        let mut m = vec![0.0f64; n];
        for (j, col) in self.data.chunks_exact(w).enumerate() {
            let len = w.min(n - j);
            for (d, v) in col[..len].iter().enumerate() {
                let a = v.abs();
                m[j] = m[j].max(a);
                if d > 0 {
                    m[j + d] = m[j + d].max(a);
                }
            }
        }
        m
    }
}

/// One column `j` of the factorisation (any bandwidth; also the last `kd` columns, whose
/// sub-diagonal part is shorter).
#[inline]
fn factor_column(
    l: &mut [f64],
    colmax: &[f64],
    j: usize,
    kd: usize,
    n: usize,
    max_ratio: &mut f64,
) -> Result<(), BandError> {
    let w = kd + 1;
    let base = j * w;
    let dj = l[base];
    if !(dj.is_finite()) || dj == 0.0 {
        return Err(BandError::ZeroPivot {
            row: j,
            n,
            value: dj,
        });
    }
    let m = kd.min(n - 1 - j);
    // Column j below the diagonal holds D_j * L_ij; convert to L_ij and update the trailing
    // band: K_ik -= L_ij D_j L_kj.
    let mut col = [0.0f64; 64];
    let mut heap = Vec::new();
    let c: &mut [f64] = if m <= 64 {
        &mut col[..m]
    } else {
        heap.resize(m, 0.0);
        &mut heap[..]
    };
    c.copy_from_slice(&l[base + 1..base + 1 + m]);
    for d in 1..=m {
        let lij = c[d - 1] / dj;
        l[base + d] = lij;
        let ibase = (j + d) * w;
        // update column i = j + d, rows i..=j+m: K[r, i] -= c_r * L_ij
        for (x, cr) in l[ibase..ibase + m + 1 - d].iter_mut().zip(&c[d - 1..]) {
            *x -= cr * lij;
        }
    }
    *max_ratio = max_ratio.max(colmax[j] / dj.abs());
    Ok(())
}

/// Columns `0..cols` of the factorisation with the half-bandwidth `KD` fixed at compile time
/// (every column must have a full sub-diagonal part: `cols + KD <= n`). Returns `cols`.
fn factor_fixed<const KD: usize>(
    l: &mut [f64],
    colmax: &[f64],
    cols: usize,
    n: usize,
    max_ratio: &mut f64,
) -> Result<usize, BandError> {
    let w = KD + 1;
    for (j, &cm) in colmax[..cols].iter().enumerate() {
        let base = j * w;
        // Column j and the KD columns it updates: entries (j + d) * w + (r - d), r <= KD.
        let win = &mut l[base..base + KD * w + 1];
        let dj = win[0];
        if !(dj.is_finite()) || dj == 0.0 {
            return Err(BandError::ZeroPivot {
                row: j,
                n,
                value: dj,
            });
        }
        let mut c = [0.0f64; KD];
        c.copy_from_slice(&win[1..=KD]);
        let mut lv = [0.0f64; KD];
        for (v, cr) in lv.iter_mut().zip(&c) {
            *v = cr / dj;
        }
        win[1..=KD].copy_from_slice(&lv);
        for d in 1..=KD {
            let lij = lv[d - 1];
            let col = &mut win[d * w..d * w + (KD + 1 - d)];
            for (x, cr) in col.iter_mut().zip(&c[d - 1..]) {
                *x -= cr * lij;
            }
        }
        *max_ratio = max_ratio.max(cm / dj.abs());
    }
    Ok(cols)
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

    /// Solves `K x = b` in place: `L y = b` (forward, by columns), `z = D^-1 y`,
    /// `L^T x = z` (backward, by rows). Cost `2 n kd` multiply-adds and `n` divisions.
    /// Interior columns of the common half-bandwidths run a fixed-bandwidth kernel with the
    /// same operations in the same order (bit-for-bit the generic result).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, kd) = (self.n, self.kd);
        let interior = n.saturating_sub(kd);
        let l = &self.l;
        let fwd_done = match kd {
            5 => forward_fixed::<5>(l, x, interior),
            7 => forward_fixed::<7>(l, x, interior),
            8 => forward_fixed::<8>(l, x, interior),
            11 => forward_fixed::<11>(l, x, interior),
            _ => 0,
        };
        let w = kd + 1;
        for j in fwd_done..n {
            let xj = x[j];
            let m = kd.min(n - 1 - j);
            for (xi, lij) in x[j + 1..j + 1 + m].iter_mut().zip(&l[j * w + 1..]) {
                *xi -= lij * xj;
            }
        }
        for (xj, dj) in x.iter_mut().zip(l.iter().step_by(w)) {
            *xj /= dj;
        }
        let bwd_from = if matches!(kd, 5 | 7 | 8 | 11) {
            interior
        } else {
            0
        };
        for j in (bwd_from..n).rev() {
            let m = kd.min(n - 1 - j);
            let mut s = x[j];
            for (lij, xi) in l[j * w + 1..j * w + 1 + m].iter().zip(&x[j + 1..]) {
                s -= lij * xi;
            }
            x[j] = s;
        }
        match kd {
            5 => backward_fixed::<5>(l, x, bwd_from),
            7 => backward_fixed::<7>(l, x, bwd_from),
            8 => backward_fixed::<8>(l, x, bwd_from),
            11 => backward_fixed::<11>(l, x, bwd_from),
            _ => {}
        }
    }

    /// Solves `K x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }
}

/// Forward substitution `x_{j+d} -= L_{j+d,j} x_j` over columns `0..cols` (`cols + KD <= n`),
/// bandwidth fixed at compile time. Returns `cols`.
fn forward_fixed<const KD: usize>(l: &[f64], x: &mut [f64], cols: usize) -> usize {
    let w = KD + 1;
    for j in 0..cols {
        let lc = &l[j * w + 1..j * w + 1 + KD];
        let (head, tail) = x.split_at_mut(j + 1);
        let xj = head[j];
        for (xi, lij) in tail[..KD].iter_mut().zip(lc) {
            *xi -= lij * xj;
        }
    }
    cols
}

/// Backward substitution `x_j -= sum_d L_{j+d,j} x_{j+d}` over rows `cols-1..=0`
/// (`cols + KD <= n`; rows `>= cols` done), bandwidth fixed at compile time.
fn backward_fixed<const KD: usize>(l: &[f64], x: &mut [f64], cols: usize) {
    let w = KD + 1;
    for j in (0..cols).rev() {
        let lc = &l[j * w + 1..j * w + 1 + KD];
        let (head, tail) = x.split_at_mut(j + 1);
        let mut s = head[j];
        for (lij, xi) in lc.iter().zip(&tail[..KD]) {
            s -= lij * xi;
        }
        head[j] = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::prelude::*;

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

    /// The factorisation and solve as they were before the fixed-bandwidth kernels (the
    /// straightforward column loop), kept as the reference the kernels must match bit for bit.
    fn reference_ldlt(k: &BandMatrix) -> (Vec<f64>, f64) {
        let (n, kd, w) = (k.n, k.kd, k.kd + 1);
        let mut l = k.data.clone();
        let mut max_ratio = 0.0f64;
        for j in 0..n {
            let base = j * w;
            let dj = l[base];
            let m = kd.min(n - 1 - j);
            let c: Vec<f64> = l[base + 1..base + 1 + m].to_vec();
            for d in 1..=m {
                let lij = c[d - 1] / dj;
                l[base + d] = lij;
                let ibase = (j + d) * w;
                for r in d..=m {
                    l[ibase + (r - d)] -= c[r - 1] * lij;
                }
            }
            let lo = j.saturating_sub(kd);
            let hi = (j + kd).min(n - 1);
            let cn = (lo..=hi).fold(0.0f64, |m, i| m.max(k.get(i, j).abs()));
            max_ratio = max_ratio.max(k.data[base].abs().max(cn) / dj.abs());
        }
        (l, max_ratio)
    }

    fn reference_solve(n: usize, kd: usize, l: &[f64], b: &[f64]) -> Vec<f64> {
        let w = kd + 1;
        let mut x = b.to_vec();
        for j in 0..n {
            let xj = x[j];
            for d in 1..=kd.min(n - 1 - j) {
                x[j + d] -= l[j * w + d] * xj;
            }
        }
        for (j, xj) in x.iter_mut().enumerate() {
            *xj /= l[j * w];
        }
        for j in (0..n).rev() {
            let mut s = x[j];
            for d in 1..=kd.min(n - 1 - j) {
                s -= l[j * w + d] * x[j + d];
            }
            x[j] = s;
        }
        x
    }

    /// xorshift64*: reproducible pseudo-random numbers in [-1, 1) without a dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let v = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            v as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// A random symmetric band matrix: off-diagonals in [-1, 1); the diagonal is
    /// `shift + (row sum of |off-diagonals|) * (1 + 0.5 u)` (SPD by diagonal dominance when
    /// `shift > 0`), or plain `3 u` (indefinite) when `dominant` is false.
    fn random_band(n: usize, kd: usize, dominant: bool, shift: f64, rng: &mut Rng) -> BandMatrix {
        let mut k = BandMatrix::zeros(n, kd);
        let kd = k.kd();
        for j in 0..n {
            for d in 1..=kd.min(n - 1 - j) {
                k.add(j + d, j, rng.next());
            }
        }
        for j in 0..n {
            let row: f64 = (j.saturating_sub(kd)..=(j + kd).min(n - 1))
                .filter(|&i| i != j)
                .map(|i| k.get(i, j).abs())
                .sum();
            let d = if dominant {
                shift + row * (1.0 + 0.5 * rng.next())
            } else {
                3.0 * rng.next()
            };
            k.add(j, j, d);
        }
        k
    }

    /// The fixed-bandwidth kernels (kd = 5, 7, 8, 11) and the generic loop (other kd) give
    /// the reference factor, pivot growth and solution bit for bit, for every size from
    /// below the bandwidth to many bandwidths (boundary columns included). Exact equality is
    /// the claim: the kernels perform the same IEEE operations in the same order.
    #[test]
    fn kernels_match_reference_bit_for_bit() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for kd in [1usize, 3, 5, 7, 8, 11, 13] {
            for n in [1usize, 2, kd, kd + 1, 2 * kd + 3, 57] {
                for dominant in [true, false] {
                    let k = random_band(n, kd, dominant, 0.5, &mut rng);
                    let (l_ref, g_ref) = reference_ldlt(&k);
                    let Ok(f) = k.ldlt() else {
                        // A zero pivot: the reference must have one too.
                        assert!(l_ref
                            .iter()
                            .step_by(k.kd() + 1)
                            .any(|d| *d == 0.0 || !d.is_finite()));
                        continue;
                    };
                    assert_eq!(f.l, l_ref, "factor kd {kd} n {n}");
                    assert_eq!(
                        f.pivot_growth().to_bits(),
                        g_ref.to_bits(),
                        "growth kd {kd} n {n}"
                    );
                    let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                    assert_eq!(f.solve(&b), reference_solve(n, k.kd(), &l_ref, &b));
                }
            }
        }
    }

    /// Residual and solution against faer's dense LU, and inertia against faer's dense
    /// eigenvalues, on random SPD and indefinite band matrices.
    ///
    /// Tolerances: the residual `||K x - b||_inf <= 1e-12 max_i (|K| |x| + |b|)_i` is the
    /// backward error of `LDL^T` without pivoting, `~ (2 kd + 1) eps g` with pivot growth
    /// `g <= 100` (checked; matrices above it are skipped) and `kd <= 13`: `27 x 1.1e-16 x
    /// 100 = 3e-13`, with a factor 3 margin. The forward error against the dense solution is
    /// bounded by `cond(K)` times the relative residual (`cond` from the eigenvalues).
    #[test]
    fn random_band_solves_and_inertia_match_dense() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let mut indefinite_checked = 0;
        for kd in [2usize, 5, 7, 8, 11, 13] {
            for n in [kd + 1, 40, 90] {
                for (dominant, shift) in [(true, 0.1), (true, -2.0), (false, 0.0)] {
                    let k = random_band(n, kd, dominant, shift, &mut rng);
                    let dense = k.to_dense();
                    let evals = dense.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
                    let amax = evals.iter().fold(0.0f64, |m, e| m.max(e.abs()));
                    let amin = evals.iter().fold(f64::INFINITY, |m, e| m.min(e.abs()));
                    if amin < 1e-8 * amax {
                        continue; // numerically singular: inertia ambiguous
                    }
                    let Ok(f) = k.ldlt() else { continue };
                    if f.pivot_growth() > 100.0 {
                        continue;
                    }
                    let neg = evals.iter().filter(|&&e| e < 0.0).count();
                    assert_eq!(
                        f.inertia(),
                        (neg, 0, n - neg),
                        "kd {kd} n {n} shift {shift}"
                    );
                    if neg > 0 {
                        indefinite_checked += 1;
                    }
                    let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                    let x = f.solve(&b);
                    let kx = k.mul_vec(&x);
                    let scale = k
                        .abs_mul_vec(&x)
                        .iter()
                        .zip(&b)
                        .fold(0.0f64, |m, (a, bi)| m.max(a + bi.abs()));
                    let res = kx
                        .iter()
                        .zip(&b)
                        .fold(0.0f64, |m, (a, bi)| m.max((a - bi).abs()));
                    assert!(res <= 1e-12 * scale, "residual {res:e} kd {kd} n {n}");
                    let bm = faer::Mat::from_fn(n, 1, |i, _| b[i]);
                    let xd = dense.partial_piv_lu().solve(&bm);
                    let xn = (0..n).fold(0.0f64, |m, i| m.max(xd[(i, 0)].abs()));
                    let err = (0..n).fold(0.0f64, |m, i| m.max((x[i] - xd[(i, 0)]).abs()));
                    let cond = amax / amin;
                    assert!(
                        err <= 1e-12 * cond * xn,
                        "error {err:e} cond {cond:e} kd {kd} n {n}"
                    );
                }
            }
        }
        assert!(
            indefinite_checked >= 10,
            "only {indefinite_checked} indefinite cases"
        );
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
