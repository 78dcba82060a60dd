//! Symmetric banded matrices and their `LDL^T` factorisation with inertia.
//!
//! The global tangent of a beam discretisation is symmetric and banded (nodes are numbered
//! along the axis). We store the lower band (`kd` sub-diagonals) and factor `K = L D L^T`
//! without pivoting, in `O(n kd^2)` flops and `O(n kd)` memory. By Sylvester's law of inertia
//! the signs of `D` count the negative eigenvalues of `K` (the stability index) at no extra
//! cost. Without pivoting the factorisation is backward stable for definite matrices; when a
//! pivot is tiny relative to its column (an indefinite matrix near a singular leading minor),
//! [`BandLdlt::pivot_growth`] is large and the caller falls back to a pivoted sparse LU (faer),
//! see [`crate::linsolve`]. Narrow bands (the beams') are factored by column kernels, bands
//! of `kd >= BLOCKED_MIN_KD` (the strip's) by panels whose update of the trailing block is one
//! faer matrix product (`factor_blocked`).

use thiserror::Error;

/// Rows summed together by [`BandMatrix::mul_vec`].
pub const MUL_VEC_ROWS: usize = 8;

/// The narrowest band whose product [`BandMatrix::mul_vec`] sums rows together: below it one
/// column at a time is faster. Measured with `band_profile 200 4000 [kd]` (n = 1200; the
/// third figure n = 2160), one column at a time / in groups of 8: kd = 8 (the beams' band)
/// 13.5 / 15.1 us, kd = 16 25.2 / 16.8 us, 32 49.2 / 23.7 us, 64 101 / 42 us, 139 (the
/// strip's, 16 Q2 elements across) 378 / 164 us.
pub const MUL_VEC_MIN_KD: usize = 12;
/// Columns per block of [`BandMatrix::mul_vecs`] (a multiple of [`MUL_VEC_ROWS`]): at the
/// strip's `kd` of 100-500, 64 columns are 50-250 KB of the band, within the L2 cache of
/// this project's machine.
pub const MUL_VECS_COLUMNS: usize = 64;

/// A symmetric matrix stored by its lower band: entry `(i, j)` with `j <= i <= j + kd`; with a
/// border ([`Self::zeros_bordered`]) also every entry of its last `p` rows.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix {
    /// Size of the banded part (the matrix is `n + p` square).
    n: usize,
    kd: usize,
    /// Column-major lower band: `data[j * (kd + 1) + (i - j)]`.
    data: Vec<f64>,
    /// Border rows: the last `p` rows `n + r` are dense (a bordered band, [`Self::zeros_bordered`]).
    p: usize,
    /// Row `n + r` of the border, entries `(n + r, j)` for `j <= n + r`, at
    /// `border[r * (n + p) + j]` (the rest of the row unused, zero).
    border: Vec<f64>,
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
        Self::zeros_bordered(n, kd, 0)
    }

    /// An `n x n` zero matrix whose first `n - p` rows and columns form a band of `kd`
    /// sub-diagonals and whose last `p` rows (and columns) are dense: a bordered band, for
    /// the few unknowns that couple to many (a rigid plate's displacement shared by a whole
    /// face). Storage `(n - p)(kd + 1) + p n` numbers; its factorisation
    /// ([`Self::ldlt`]) factors the band and the `p x p` Schur complement of the border.
    /// `p <= n`.
    pub fn zeros_bordered(n: usize, kd: usize, p: usize) -> Self {
        let p = p.min(n);
        let m = n - p;
        let kd = kd.min(m.saturating_sub(1));
        Self {
            n: m,
            kd,
            data: vec![0.0; m * (kd + 1)],
            p,
            border: vec![0.0; p * n],
        }
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.n + self.p
    }

    /// Number of dense border rows (0 for a plain band).
    pub fn border(&self) -> usize {
        self.p
    }

    /// The border entry `(i, j)`, `i >= n_band` (the lower triangle: `j <= i`).
    #[inline]
    fn border_idx(&self, i: usize, j: usize) -> usize {
        (i - self.n) * (self.n + self.p) + j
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

    /// Entry `(i, j)` (zero outside the band and border).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i >= self.n {
            self.border[self.border_idx(i, j)]
        } else if i - j > self.kd {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }

    /// Adds `v` to entry `(i, j)` (and so to `(j, i)`). Panics (debug) outside the band and
    /// border.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i >= self.n {
            let k = self.border_idx(i, j);
            self.border[k] += v;
        } else {
            let k = self.idx(i, j);
            self.data[k] += v;
        }
    }

    /// Column `j` of the stored lower band: entry `d` is `(j + d, j)`, `d = 0..=kd` (entries
    /// past row `n - 1` are padding and must stay zero). For scattering element blocks directly.
    #[inline]
    pub fn band_column_mut(&mut self, j: usize) -> &mut [f64] {
        let w = self.kd + 1;
        &mut self.data[j * w..(j + 1) * w]
    }

    /// The stored lower band from column `j` on and its column stride `kd + 1`: entry
    /// `(j + c + d, j + c)` at `[c * (kd + 1) + d]`, `d = 0..=kd` (for adding an element block
    /// whose first column is `j` without a bounds check per column).
    #[inline]
    pub fn band_from_mut(&mut self, j: usize) -> (&mut [f64], usize) {
        let w = self.kd + 1;
        (&mut self.data[j * w..], w)
    }

    /// `c (A - B)` entry by entry (`A = self`), or `None` unless `A` and `B` have the same size
    /// and band. Cost `n (kd + 1)`.
    pub fn scaled_difference(&self, b: &BandMatrix, c: f64) -> Option<BandMatrix> {
        let diff = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(x, y)| c * (x - y)).collect();
        (self.n == b.n && self.kd == b.kd && self.p == b.p).then(|| BandMatrix {
            n: self.n,
            kd: self.kd,
            data: diff(&self.data, &b.data),
            p: self.p,
            border: diff(&self.border, &b.border),
        })
    }

    /// `y += K x` for the border's entries (rows `n..n+p` and, by symmetry, their columns);
    /// with `abs`, `|K| |x|`.
    fn border_mul_add(&self, x: &[f64], y: &mut [f64], abs: bool) {
        let m = self.n;
        let f = |v: f64| if abs { v.abs() } else { v };
        for r in 0..self.p {
            let i = m + r;
            let row = &self.border[r * (m + self.p)..r * (m + self.p) + i + 1];
            let mut acc = 0.0;
            for (j, &a) in row.iter().enumerate() {
                acc += f(a) * f(x[j]);
                if j < i {
                    y[j] += f(a) * f(x[i]);
                }
            }
            y[i] += acc;
        }
    }

    /// `y = K x`, column by column: column `j` adds `K_ij x_j` to `y_i` for `i > j` and then
    /// sums row `j`'s diagonal and upper part onto `y_j` in increasing order. The sums of
    /// [`MUL_VEC_ROWS`] consecutive columns are interleaved (each still in its own order, so
    /// the bits are those of one column at a time): one row's sum is a chain of dependent
    /// additions, bound by their latency (bands of at least [`MUL_VEC_MIN_KD`]). Cost
    /// `2 n (2 kd + 1)` flops.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = self.band_mul_vec(x);
        self.border_mul_add(x, &mut y, false);
        y
    }

    /// `K x` for every `x` of `xs`, bit for bit [`Self::mul_vec`] of each: the same operations
    /// per vector, taken over blocks of [`MUL_VECS_COLUMNS`] columns for all vectors in turn,
    /// so each block of the band is read from memory once for all of them (a band larger than
    /// the cache otherwise streams once per vector: the strip's, tens of MB). Cost
    /// `2 n (2 kd + 1)` flops per vector.
    pub fn mul_vecs(&self, xs: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut ys: Vec<Vec<f64>> = xs.iter().map(|_| vec![0.0; n + self.p]).collect();
        let mut j = 0;
        while j < n {
            let end = (j + MUL_VECS_COLUMNS).min(n);
            for (x, y) in xs.iter().zip(ys.iter_mut()) {
                self.band_mul_columns(x, y, j, end);
            }
            j = end;
        }
        for (x, y) in xs.iter().zip(ys.iter_mut()) {
            self.border_mul_add(x, y, false);
        }
        ys
    }

    /// [`Self::mul_vec`] of the band part (`y` has the full length, its border rows zero).
    fn band_mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n + self.p];
        self.band_mul_columns(x, &mut y, 0, self.n);
        y
    }

    /// The band part's contributions of columns `start..end` to `y += K x`, in
    /// [`Self::band_mul_vec`]'s order: `start` a multiple of [`MUL_VEC_ROWS`] (the groups of
    /// columns start at 0), so that consecutive ranges give the operations of one pass.
    /// Compiled for AVX2 where the CPU has it ([`dispatch`]; separate multiplies and adds, as
    /// elsewhere: the same operations, bit for bit).
    fn band_mul_columns(&self, x: &[f64], y: &mut [f64], start: usize, end: usize) {
        dispatch(MulColumnsOp {
            k: self,
            x,
            y,
            range: (start, end),
        })
    }

    /// [`Self::band_mul_columns`] in the caller's instruction set.
    #[inline(always)]
    fn band_mul_columns_with(&self, x: &[f64], y: &mut [f64], start: usize, end: usize) {
        const R: usize = MUL_VEC_ROWS;
        debug_assert_eq!(start % R, 0, "column ranges start at a group");
        let (n, kd, w) = (self.n, self.kd, self.kd + 1);
        let mut j = start;
        // Groups whose rows' bands end inside the matrix (`end` a multiple of R or n: a
        // group never straddles two ranges).
        while kd >= MUL_VEC_MIN_KD && j + R - 1 + kd < n && j + R <= end {
            // The lower parts first: row j + r's sum needs column j + r - 1's contribution.
            for r in 0..R {
                let col = &self.data[(j + r) * w + 1..(j + r + 1) * w];
                let xj = x[j + r];
                for (yi, a) in y[j + r + 1..j + r + 1 + kd].iter_mut().zip(col) {
                    *yi += a * xj;
                }
            }
            let mut acc = [0.0f64; R];
            for (r, a) in acc.iter_mut().enumerate() {
                *a = y[j + r] + self.data[(j + r) * w] * x[j + r];
            }
            // Each row's upper part: column j + r's entries 1..=kd against x[j + r + 1..].
            let c: [&[f64]; R] =
                std::array::from_fn(|r| &self.data[(j + r) * w + 1..(j + r) * w + 1 + kd]);
            let xs: [&[f64]; R] = std::array::from_fn(|r| &x[j + r + 1..j + r + 1 + kd]);
            for d in 0..kd {
                for r in 0..R {
                    acc[r] += c[r][d] * xs[r][d];
                }
            }
            y[j..j + R].copy_from_slice(&acc);
            j += R;
        }
        for j in j..end {
            let base = j * w;
            y[j] += self.data[base] * x[j];
            for d in 1..=kd.min(n - 1 - j) {
                let a = self.data[base + d];
                y[j + d] += a * x[j];
                y[j] += a * x[j + d];
            }
        }
    }

    /// `y = |K| |x|` (entrywise absolute values): the size of the terms that make up `K x`,
    /// hence the round-off floor `~ eps |K| |x|` of a residual assembled from them.
    pub fn abs_mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n + self.p];
        for j in 0..self.n {
            let base = j * (self.kd + 1);
            y[j] += self.data[base].abs() * x[j].abs();
            for d in 1..=self.kd.min(self.n - 1 - j) {
                let a = self.data[base + d].abs();
                y[j + d] += a * x[j].abs();
                y[j] += a * x[j + d].abs();
            }
        }
        self.border_mul_add(x, &mut y, true);
        y
    }

    /// `(K x, |K| |x|)` in one pass over the band, each entry bit for bit that of
    /// [`Self::mul_vec`] and [`Self::abs_mul_vec`] (the same operations in the same order):
    /// the two products of a backward-error check. Cost `4 n (kd + 1)` multiply-adds.
    pub fn mul_vec_and_abs(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut y = vec![0.0; self.n + self.p];
        let mut z = vec![0.0; self.n + self.p];
        for j in 0..self.n {
            let base = j * (self.kd + 1);
            let (xj, axj) = (x[j], x[j].abs());
            y[j] += self.data[base] * xj;
            z[j] += self.data[base].abs() * axj;
            for d in 1..=self.kd.min(self.n - 1 - j) {
                let a = self.data[base + d];
                let aa = a.abs();
                y[j + d] += a * xj;
                y[j] += a * x[j + d];
                z[j + d] += aa * axj;
                z[j] += aa * x[j + d].abs();
            }
        }
        self.border_mul_add(x, &mut y, false);
        self.border_mul_add(x, &mut z, true);
        (y, z)
    }

    /// Largest absolute entry (NaN if an entry is NaN), as [`crate::newton::norm_inf`].
    pub fn max_abs(&self) -> f64 {
        crate::newton::max_abs(&self.data).max(crate::newton::max_abs(&self.border))
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n + self.p).map(|j| self.get(j, j)).collect()
    }

    /// Dense copy (row-major `Vec<Vec<f64>>` is avoided: returns a faer matrix).
    pub fn to_dense(&self) -> faer::Mat<f64> {
        let n = self.n + self.p;
        faer::Mat::from_fn(n, n, |i, j| self.get(i, j))
    }

    /// The nonzero pattern as triplets of the full (both triangles) matrix (the border's
    /// entries all, zero or not).
    pub fn triplets(&self) -> Vec<faer::sparse::Triplet<usize, usize, f64>> {
        let mut t = Vec::with_capacity(self.n * (2 * self.kd + 1) + 2 * self.border.len());
        for r in 0..self.p {
            let i = self.n + r;
            for j in 0..=i {
                let v = self.border[self.border_idx(i, j)];
                t.push(faer::sparse::Triplet::new(i, j, v));
                if j < i {
                    t.push(faer::sparse::Triplet::new(j, i, v));
                }
            }
        }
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
    /// `D_j = K_jj^{(j)}`, `L_ij = K_ij^{(j)} / D_j`, `K_ik^{(j+1)} = K_ik^{(j)} - K_ij^{(j)} L_kj`
    /// for `j < k <= i <= j + kd` (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 4.1.2
    /// restricted to the band, Sec. 4.3).
    ///
    /// Cost: `n kd (kd + 1) / 2 ~ n kd^2 / 2` multiply-adds and `n kd` divisions; memory
    /// `n (kd + 1)` numbers (the factor overwrites a copy of the band). The pivots form a
    /// dependency chain of one division and one multiply-add per column, so for small `kd`
    /// the time is `~ n (t_div + t_fma)` latency rather than the multiply-add count.
    ///
    /// Kernels: the half-bandwidths of the beam elements (5, 7, 8, 11, 14) run a kernel with
    /// `kd` fixed at compile time that keeps the next pivot column in registers (the chain
    /// never goes through memory); other `kd < BLOCKED_MIN_KD` run the generic column loop,
    /// two columns at a time where both have a whole band below them (`factor_two_columns`:
    /// each trailing entry is loaded and stored once per two pivots), and wider bands (the
    /// strip's) go by panels whose trailing update is one faer matrix product
    /// (`factor_blocked`, [`BLOCKED_MIN_KD`]). On
    /// x86-64 CPUs with AVX2 and FMA (detected at run time, `pulp::x86::V3`) the kernels are
    /// compiled for that instruction set and every `K_ik -= K_ij L_kj` is one fused
    /// multiply-add (one rounding); elsewhere it is a multiply and a subtraction, and the
    /// factor is bit-for-bit the one of the plain column loop. Both orders apply the updates
    /// of each entry in increasing `j`; the two factors differ by round-off. There `kd = 7`
    /// and `8` (the unshearable laws' Hermite band, the quadratic Timoshenko element's) run
    /// an explicit AVX2 loop (`narrow_avx2`: the multiplier windows built by register
    /// shuffles, not reloaded from the stack; about half the compiled loop's time), bit for
    /// bit the compiled loop's factor.
    ///
    /// A bordered band ([`Self::zeros_bordered`], `K = [A B; B^T C]`) factors its band `A`
    /// so, then `Z = A^-1 B` and the `LDL^T` of the Schur complement `S = C - B^T Z`; its
    /// pivots are `A`'s then `S`'s, and by Haynsworth's inertia additivity their signs count
    /// `K`'s eigenvalues. A solve adds `O(p n)` to the band's.
    pub fn ldlt(&self) -> Result<BandLdlt, BandError> {
        self.ldlt_reusing(None)
    }

    /// [`Self::ldlt`] with the factor written into `storage` (the storage of an earlier
    /// factor of the same size, [`BandLdlt::into_storage`], or any vector: its contents are
    /// overwritten, it grows if short): the same factor bit for bit, without allocating the
    /// `n (kd + 1)` numbers (and, for large `n`, without the page faults of fresh memory).
    pub fn ldlt_reusing(&self, storage: Option<Vec<f64>>) -> Result<BandLdlt, BandError> {
        self.with_border(dispatch(LdltOp(self, storage))?)
    }

    /// The band's factor `f` completed with the border's ([`Self::border_factor`]; `f` as it
    /// is for a plain band).
    fn with_border(&self, mut f: BandLdlt) -> Result<BandLdlt, BandError> {
        if self.p > 0 {
            let b = self.border_factor(&f)?;
            f.pivot_growth = f.pivot_growth.max(b.growth);
            f.border = Some(Box::new(b));
        }
        Ok(f)
    }

    /// [`Self::ldlt_reusing`] with the multiply-add `M` (tests: the portable kernels).
    #[cfg(test)]
    fn ldlt_with_border<M: Madd>(&self) -> BandLdlt {
        let f = self.ldlt_with::<M>(None).expect("factorable");
        self.with_border(f).expect("factorable border")
    }

    /// The border's part of the factorisation of `K = [A B; B^T C]` (`A` the band, `f` its
    /// factor): `Z = A^-1 B` (`p` banded solves) and the `LDL^T` of the Schur complement
    /// `S = C - B^T Z` (`p x p`, no pivoting). By Haynsworth's inertia additivity,
    /// `In(K) = In(A) + In(S)`. Cost `p` solves, `p^2 (n - p)` multiply-adds, `O(p^3)`.
    fn border_factor(&self, f: &BandLdlt) -> Result<BorderFactor, BandError> {
        let (m, p) = (self.n, self.p);
        let nt = m + p;
        let b: Vec<f64> = (0..p)
            .flat_map(|r| self.border[r * nt..r * nt + m].iter().copied())
            .collect();
        let mut z = b.clone();
        for zr in z.chunks_exact_mut(m.max(1)).take(p) {
            f.band_solve_in_place(&mut zr[..m]);
        }
        let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
        // S (lower triangle, row-major p x p), then its LDL^T in place (unit L below, D on
        // the diagonal).
        let mut sl = vec![0.0; p * p];
        for r in 0..p {
            for c in 0..=r {
                sl[r * p + c] = self.border[r * nt + m + c]
                    - dot(&b[r * m..(r + 1) * m], &z[c * m..(c + 1) * m]);
            }
        }
        let smax: Vec<f64> = (0..p)
            .map(|j| (0..p).fold(0.0f64, |a, i| a.max(sl[i.max(j) * p + i.min(j)].abs())))
            .collect();
        let mut growth = 0.0f64;
        for j in 0..p {
            let mut d = sl[j * p + j];
            for k in 0..j {
                d -= sl[j * p + k] * sl[j * p + k] * sl[k * p + k];
            }
            check_pivot(m + j, nt, d)?;
            sl[j * p + j] = d;
            for i in j + 1..p {
                let mut v = sl[i * p + j];
                for k in 0..j {
                    v -= sl[i * p + k] * sl[j * p + k] * sl[k * p + k];
                }
                sl[i * p + j] = v / d;
            }
            growth = growth.max(smax[j] / d.abs());
        }
        Ok(BorderFactor {
            p,
            b,
            z,
            sl,
            growth,
        })
    }

    /// An `n x n` zero matrix with `kd` sub-diagonals in `spare`'s storage when `spare` has
    /// that shape (zeroed; a bordered `spare` never has), else newly allocated:
    /// [`Self::zeros`] without the allocation.
    pub fn zeros_reusing(n: usize, kd: usize, spare: Option<BandMatrix>) -> Self {
        let kd_eff = kd.min(n.saturating_sub(1));
        match spare {
            Some(mut m) if m.n == n && m.kd == kd_eff && m.p == 0 => {
                m.data.fill(0.0);
                m
            }
            _ => Self::zeros(n, kd),
        }
    }

    /// [`Self::ldlt`] with the multiply-add `M` (inlined into [`dispatch`]'s instruction-set
    /// context).
    #[inline(always)]
    fn ldlt_with<M: Madd>(&self, mut storage: Option<Vec<f64>>) -> Result<BandLdlt, BandError> {
        let n = self.n;
        let kd = self.kd;
        let mut max_ratio = 0.0f64;
        let st = &mut storage;
        let fixed = match kd {
            5 => factor_fixed::<5, 10, M>(&self.data, n, &mut max_ratio, st)?,
            7 => factor_avx2::<7, 14, M>(&self.data, n, &mut max_ratio, st)?,
            8 => factor_avx2::<8, 16, M>(&self.data, n, &mut max_ratio, st)?,
            11 => factor_avx2::<11, 22, M>(&self.data, n, &mut max_ratio, st)?,
            14 => factor_avx2::<14, 28, M>(&self.data, n, &mut max_ratio, st)?,
            _ => None,
        };
        let (mut l, colmax, done) = fixed.unwrap_or_else(|| {
            (
                copy_into(&mut storage, &self.data),
                self.row_col_max_abs(),
                0,
            )
        });
        if kd >= BLOCKED_MIN_KD && done == 0 {
            factor_blocked::<M>(&mut l, &colmax, kd, n, &mut max_ratio)?;
            return Ok(BandLdlt {
                n,
                kd,
                l,
                pivot_growth: max_ratio,
                border: None,
            });
        }
        // The column kernels' copies of the undivided columns and multipliers (4 kd numbers),
        // once per factorisation: on the stack for the beams' bands, else one allocation.
        let mut small = [0.0f64; 64];
        let mut big = Vec::new();
        let scratch: &mut [f64] = if 4 * kd <= small.len() {
            &mut small[..4 * kd]
        } else {
            big.resize(4 * kd, 0.0);
            &mut big
        };
        // Two columns at a time while both have a whole band below them (and there is a
        // band: kd >= 1), then one at a time.
        let mut j = done;
        while kd > 0 && j + kd + 2 <= n {
            factor_two_columns::<M>(&mut l, &colmax, j, kd, n, &mut max_ratio, scratch)?;
            j += 2;
        }
        for j in j..n {
            factor_column::<M>(&mut l, &colmax, j, kd, n, &mut max_ratio, scratch, n)?;
        }
        Ok(BandLdlt {
            n,
            kd,
            l,
            pivot_growth: max_ratio,
            border: None,
        })
    }

    /// `max_i |K_ij|` over row/column `j` of the band (diagonal included), for every `j`:
    /// the numerator of [`BandLdlt::pivot_growth`]. One pass over the columns, `O(n kd)`:
    /// column `j` raises `m[j..=j+kd]` (its rows, the row parts of later `j`) and `m[j]`.
    #[inline(always)]
    fn row_col_max_abs(&self) -> Vec<f64> {
        match self.kd + 1 {
            6 => self.row_col_max_abs_w::<6>(),
            8 => self.row_col_max_abs_w::<8>(),
            9 => self.row_col_max_abs_w::<9>(),
            12 => self.row_col_max_abs_w::<12>(),
            15 => self.row_col_max_abs_w::<15>(),
            w => {
                let n = self.n;
                // Padded by w so every window is whole (the band's entries past row n - 1 are
                // never added to, so zero).
                let mut m = vec![0.0f64; n + w];
                for (j, col) in self.data.chunks_exact(w).enumerate() {
                    let mut cmax = 0.0f64;
                    for (mi, v) in m[j..j + w].iter_mut().zip(col) {
                        let a = v.abs();
                        cmax = cmax.max(a);
                        *mi = mi.max(a);
                    }
                    m[j] = m[j].max(cmax);
                }
                m.truncate(n);
                m
            }
        }
    }

    /// [`Self::row_col_max_abs`] with the band width `W = kd + 1` fixed at compile time.
    #[inline(always)]
    fn row_col_max_abs_w<const W: usize>(&self) -> Vec<f64> {
        let n = self.n;
        let mut m = vec![0.0f64; n + W];
        for (j, col) in self.data.chunks_exact(W).enumerate() {
            let mut a = [0.0f64; W];
            for (ai, v) in a.iter_mut().zip(col) {
                *ai = v.abs();
            }
            let mw = &mut m[j..j + W];
            for (mi, ai) in mw.iter_mut().zip(&a) {
                *mi = mi.max(*ai);
            }
            let cmax = a.iter().fold(0.0f64, |x, y| x.max(*y));
            m[j] = m[j].max(cmax);
        }
        m.truncate(n);
        m
    }
}

/// The multiply-add of the kernels, `c - a b`: fused (one rounding, where the CPU has FMA)
/// or a multiply and a subtraction (two roundings).
trait Madd {
    /// Whether this is [`Fused`] (one rounding).
    const FUSED: bool;
    fn nmadd(c: f64, a: f64, b: f64) -> f64;
}

/// `c - a b` as one fused multiply-add. Only fast inside [`dispatch`]'s AVX2 + FMA branch
/// (elsewhere `mul_add` may be a library call).
struct Fused;

impl Madd for Fused {
    const FUSED: bool = true;
    #[inline(always)]
    fn nmadd(c: f64, a: f64, b: f64) -> f64 {
        (-a).mul_add(b, c)
    }
}

/// `c - a b` as a multiply and a subtraction (any CPU).
struct Separate;

impl Madd for Separate {
    const FUSED: bool = false;
    #[inline(always)]
    fn nmadd(c: f64, a: f64, b: f64) -> f64 {
        c - a * b
    }
}

/// A kernel call, generic over the multiply-add.
trait KernelOp {
    type Output;
    fn run<M: Madd>(self) -> Self::Output;
}

/// Runs `op` compiled for AVX2 + FMA with [`Fused`] when the CPU has them (x86-64-v3,
/// detected at run time by `pulp`), otherwise portably with [`Separate`].
#[inline(always)]
fn dispatch<Op: KernelOp>(op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(
            #[inline(always)]
            move || op.run::<Fused>(),
        );
    }
    op.run::<Separate>()
}

struct MulColumnsOp<'a> {
    k: &'a BandMatrix,
    x: &'a [f64],
    y: &'a mut [f64],
    range: (usize, usize),
}

impl KernelOp for MulColumnsOp<'_> {
    type Output = ();
    #[inline(always)]
    fn run<M: Madd>(self) {
        self.k
            .band_mul_columns_with(self.x, self.y, self.range.0, self.range.1)
    }
}

struct LdltOp<'a>(&'a BandMatrix, Option<Vec<f64>>);

impl KernelOp for LdltOp<'_> {
    type Output = Result<BandLdlt, BandError>;
    #[inline(always)]
    fn run<M: Madd>(self) -> Self::Output {
        self.0.ldlt_with::<M>(self.1)
    }
}

struct SolveOp<'a, const R: usize> {
    f: &'a BandLdlt,
    x: &'a mut [[f64; R]],
}

impl<const R: usize> KernelOp for SolveOp<'_, R> {
    type Output = ();
    #[inline(always)]
    fn run<M: Madd>(self) {
        self.f.solve_with::<R, M>(self.x)
    }
}

/// `src` copied into `storage`'s vector (taken; overwritten, grown if short) or a new one.
#[inline(always)]
fn copy_into(storage: &mut Option<Vec<f64>>, src: &[f64]) -> Vec<f64> {
    match storage.take() {
        Some(mut v) => {
            v.clear();
            v.extend_from_slice(src);
            v
        }
        None => src.to_vec(),
    }
}

/// `Err(ZeroPivot)` unless the pivot `value` of row `row` (of `n`) is finite and non-zero.
#[inline(always)]
fn check_pivot(row: usize, n: usize, value: f64) -> Result<(), BandError> {
    if !(value.is_finite()) || value == 0.0 {
        Err(BandError::ZeroPivot { row, n, value })
    } else {
        Ok(())
    }
}

/// The narrowest band factored by panels (`factor_blocked`; narrower bands by the column
/// kernels). `band_profile 200 400 KD` (n = 1200), column kernels / panels of 16:
/// kd 24 98 / 91 us, kd 40 182 / 159 us, kd 68 374 / 315 us, kd 96 649 / 474 us,
/// kd 139 1120 / 782 us; `band_profile 1000 5 KD` (n = 6000): kd 300 24.2 / 14.3 ms,
/// kd 600 92.3 / 38.8 ms (2026-12-24).
pub const BLOCKED_MIN_KD: usize = 32;

/// Columns per panel of [`factor_blocked`]: 8, 12 and 16 measured alike at kd 40-139, 32
/// and 64 slower there (the panel's own column updates grow as `kd nb^2`); at kd 600, 32
/// is 6% faster than 16.
const PANEL: usize = 16;

/// The banded `LDL^T` by panels of [`PANEL`] columns (LAPACK `dpbtrf`'s scheme, without
/// pivoting), for wide bands (`kd >= BLOCKED_MIN_KD`, the strip's). Per panel `[j0, j1)`:
/// 1. its columns are factored one at a time as in [`factor_column`], each updating only the
///    panel's later columns (`O(kd nb^2 / 2)` multiply-adds);
/// 2. the trailing block `A22` (rows and columns `j1 .. j1 + mt`, `mt = min(kd, n - j1)`, the
///    entries the panel reaches) receives all the panel's updates at once,
///    `A22 -= C21 L21^T` on its lower triangle, `C21` the panel's columns before their
///    division (`C = L D`) and `L21` the multipliers, both `mt x nb` with zeros outside the
///    band: one matrix product by faer (`O(kd^2 nb / 2)`, at its kernel's speed).
///
/// In the band's storage, entry `(i, j)` is at `i + j kd`, so `A22` is a dense `mt x mt`
/// view with column stride `kd` whose lower triangle lies inside the band (its strict upper
/// triangle aliases other entries and is neither read nor written: faer's
/// `BlockStructure::TriangularLower`). The same algorithm as the column kernels, the sums in
/// another order: the factor differs by rounding only (tested against them), the inertia is
/// the same away from exactly singular minors. Cost `n kd^2 / 2` multiply-adds; `3 kd nb`
/// numbers of scratch.
#[inline(always)]
fn factor_blocked<M: Madd>(
    l: &mut [f64],
    colmax: &[f64],
    kd: usize,
    n: usize,
    max_ratio: &mut f64,
) -> Result<(), BandError> {
    use faer::linalg::matmul::triangular::{matmul, BlockStructure};
    use faer::{Accum, MatMut, MatRef, Par};
    let w = kd + 1;
    // The panel's columns before their division, then C21 and L21 (each `kd x PANEL`).
    let mut buffers = vec![0.0f64; 3 * kd * PANEL];
    let (v, rest) = buffers.split_at_mut(kd * PANEL);
    let (lt, ct) = rest.split_at_mut(kd * PANEL);
    let mut j0 = 0;
    while j0 < n {
        let j1 = (j0 + PANEL).min(n);
        let b = j1 - j0;
        // Panel columns one at a time, each updating the panel's later columns only; its
        // undivided column stays in `v`.
        for (q, vq) in v.chunks_exact_mut(kd).take(b).enumerate() {
            factor_column::<M>(l, colmax, j0 + q, kd, n, max_ratio, vq, j1)?;
        }
        let mt = kd.min(n - j1);
        if mt > 0 {
            // C21 and L21: row r is global row j1 + r, at offset j1 + r - c in column c.
            for q in 0..b {
                let c = j0 + q;
                let (lq, cq) = (&mut lt[q * mt..(q + 1) * mt], &mut ct[q * mt..(q + 1) * mt]);
                for (r, (lv, cv)) in lq.iter_mut().zip(cq.iter_mut()).enumerate() {
                    let off = j1 + r - c;
                    (*lv, *cv) = if off <= kd {
                        (l[c * w + off], v[q * kd + off - 1])
                    } else {
                        (0.0, 0.0)
                    };
                }
            }
            let dst = MatMut::from_column_major_slice_with_stride_mut(&mut l[j1 * w..], mt, mt, kd);
            let c21 = MatRef::from_column_major_slice(&ct[..mt * b], mt, b);
            let l21 = MatRef::from_column_major_slice(&lt[..mt * b], mt, b);
            matmul(
                dst,
                BlockStructure::TriangularLower,
                Accum::Add,
                c21,
                BlockStructure::Rectangular,
                l21.transpose(),
                BlockStructure::Rectangular,
                -1.0,
                Par::Seq,
            );
        }
        j0 = j1;
    }
    Ok(())
}

/// One column `j` of the factorisation (any bandwidth; also the last columns of the fixed
/// kernels, whose sub-diagonal part is shorter): the updates of the trailing band are
/// contiguous axpys of length `m + 1 - d`, into the columns before `last` only (`n`: all;
/// a panel's end in [`factor_blocked`], whose later columns are updated by one product).
/// `scratch` holds at least `kd` numbers: the column before its division, left there.
#[allow(clippy::too_many_arguments)] // the column's position, its scratch and its reach
#[inline(always)]
fn factor_column<M: Madd>(
    l: &mut [f64],
    colmax: &[f64],
    j: usize,
    kd: usize,
    n: usize,
    max_ratio: &mut f64,
    scratch: &mut [f64],
    last: usize,
) -> Result<(), BandError> {
    let w = kd + 1;
    let base = j * w;
    let dj = l[base];
    check_pivot(j, n, dj)?;
    let m = kd.min(n - 1 - j);
    let reach = m.min(last - 1 - j);
    // Column j below the diagonal holds D_j * L_ij; convert to L_ij and update the trailing
    // band: K_ik -= (D_j L_ij) L_kj.
    let c = &mut scratch[..m];
    c.copy_from_slice(&l[base + 1..base + 1 + m]);
    for d in 1..=m {
        let lij = c[d - 1] / dj;
        l[base + d] = lij;
        if d <= reach {
            let ibase = (j + d) * w;
            // update column i = j + d, rows i..=j+m: K[r, i] -= c_r * L_ij
            for (x, cr) in l[ibase..ibase + m + 1 - d].iter_mut().zip(&c[d - 1..]) {
                *x = M::nmadd(*x, *cr, lij);
            }
        }
    }
    *max_ratio = max_ratio.max(colmax[j] / dj.abs());
    Ok(())
}

/// Columns `j` and `j + 1` of the factorisation (any bandwidth `kd >= 1`; `j + kd + 2 <= n`,
/// so both have `kd` sub-diagonal rows): pivot `j` and its update of column `j + 1`, pivot
/// `j + 1`, then the trailing columns `j + 2 ..= j + kd + 1` receive the updates of both
/// pivots in one pass (`K_ri -= C_rj L_ij`, then `K_ri -= C_r,j+1 L_i,j+1`, `C` the columns
/// before their division): each trailing entry is loaded and stored once for the two pivots
/// instead of twice. Every entry receives the same operations in the same order as from two
/// calls of [`factor_column`], so the factor is the same bit for bit. `scratch` holds at
/// least `4 kd` numbers (both columns before and after their division).
#[allow(clippy::too_many_arguments)] // factor_column's arguments and its scratch
#[inline(always)]
fn factor_two_columns<M: Madd>(
    l: &mut [f64],
    colmax: &[f64],
    j: usize,
    kd: usize,
    n: usize,
    max_ratio: &mut f64,
    scratch: &mut [f64],
) -> Result<(), BandError> {
    let w = kd + 1;
    let (c0, rest) = scratch[..4 * kd].split_at_mut(kd);
    let (l0, rest) = rest.split_at_mut(kd);
    let (c1, l1) = rest.split_at_mut(kd);
    // Pivot j: C_rj (rows j+1..=j+kd) and L_rj = C_rj / D_j.
    let b0 = j * w;
    let dj = l[b0];
    check_pivot(j, n, dj)?;
    c0.copy_from_slice(&l[b0 + 1..b0 + w]);
    for (lv, cv) in l0.iter_mut().zip(c0.iter()) {
        *lv = cv / dj;
    }
    l[b0 + 1..b0 + w].copy_from_slice(l0);
    // Column j + 1, rows j+1..=j+kd: pivot j's update.
    let b1 = (j + 1) * w;
    let lj1 = l0[0];
    for (x, cr) in l[b1..b1 + kd].iter_mut().zip(c0.iter()) {
        *x = M::nmadd(*x, *cr, lj1);
    }
    // Pivot j + 1.
    let dj1 = l[b1];
    check_pivot(j + 1, n, dj1)?;
    c1.copy_from_slice(&l[b1 + 1..b1 + w]);
    for (lv, cv) in l1.iter_mut().zip(c1.iter()) {
        *lv = cv / dj1;
    }
    l[b1 + 1..b1 + w].copy_from_slice(l1);
    // Columns i = j + 1 + e, e = 1..=kd: offsets o = 0..kd-e from both pivots (j's rows end
    // at j + kd, one before j + 1's), offset kd - e from pivot j + 1 alone.
    for e in 1..=kd {
        let bi = (j + 1 + e) * w;
        let m = kd - e;
        let col = &mut l[bi..bi + m + 1];
        let le = l1[e - 1];
        if e < kd {
            let lje = l0[e];
            for ((x, a), b) in col[..m].iter_mut().zip(&c0[e..]).zip(&c1[e - 1..]) {
                *x = M::nmadd(M::nmadd(*x, *a, lje), *b, le);
            }
        }
        col[m] = M::nmadd(col[m], c1[kd - 1], le);
    }
    *max_ratio = max_ratio.max(colmax[j] / dj.abs());
    *max_ratio = max_ratio.max(colmax[j + 1] / dj1.abs());
    Ok(())
}

/// Columns `0..n - KD - 1` of the factorisation with the half-bandwidth `KD` fixed at
/// compile time (`P >= 2 KD - 1` the length of the zero-padded multiplier column), from the
/// band `src` of `K`. Returns the band (the factored columns; the last `KD + 1` updated, not
/// factored), the row/column maxima `|K_ij|` of [`BandMatrix::row_col_max_abs`] and the
/// count of factored columns; the caller finishes the last `KD + 1` columns with
/// [`factor_column`]. `None` when `n < KD + 2`.
///
/// The maxima of column `j + KD + 1` of `K` are taken at the end of step `j`, when it first
/// enters the window (no separate pass). Column `j + 1`, the next pivot column, is updated
/// into registers and never stored before it is factored, so the pivot chain
/// `D_j -> L_{j+1,j} -> D_{j+1}` is a division and a multiply-add; column `j + 2` is updated
/// from memory into registers too (it is the next step's column `j + 1`: storing it and
/// reloading it shifted by one entry would stall the pivot chain on store-to-load
/// forwarding); the other `KD - 2` columns are updated in memory, each as `KD` lanes (the
/// multipliers padded with zeros past row `j + KD`: those entries get `x - 0 L_kj = x`), i.e.
/// whole 4-wide vectors where `KD` is a multiple of 4. Each entry receives the same operations in the same order as in
/// [`factor_column`].
#[allow(clippy::type_complexity)]
#[inline(always)]
fn factor_fixed<const KD: usize, const P: usize, M: Madd>(
    src: &[f64],
    n: usize,
    max_ratio: &mut f64,
    storage: &mut Option<Vec<f64>>,
) -> Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError> {
    let w = KD + 1;
    const { assert!(P >= 2 * KD - 1) };
    if n < KD + 2 {
        return Ok(None);
    }
    let cols = n - KD - 1;
    let (mut l, mut m) = fixed_start::<KD>(src, n, storage);
    // Column j: pivot dj and the sub-diagonal part c (D_j L_ij), rows j+1..=j+KD, in cp
    // padded with zeros.
    let mut dj = l[0];
    let mut cp = [0.0f64; P];
    cp[..KD].copy_from_slice(&l[1..=KD]);
    // Column j + 1 (offsets 0..=KD), kept in registers from the step that updated it last.
    let mut nx = [0.0f64; P];
    nx[..w].copy_from_slice(&l[w..2 * w]);
    for j in 0..cols {
        // Columns j..=j+KD (entries (j + d) * w + (r - d), r <= KD, relative).
        let win = &mut l[j * w..(j + KD + 1) * w];
        check_pivot(j, n, dj)?;
        let mut lv = [0.0f64; KD];
        for (v, cr) in lv.iter_mut().zip(&cp[..KD]) {
            *v = cr / dj;
        }
        win[0] = dj;
        win[1..=KD].copy_from_slice(&lv);
        // Column j + 1 (rows j+1..=j+1+KD), in registers; its last row is outside j's band
        // (multiplier 0).
        let l0 = lv[0];
        let dn = M::nmadd(nx[0], cp[0], l0);
        let mut cn = [0.0f64; P];
        for ((v, x), cr) in cn[..KD].iter_mut().zip(&nx[1..=KD]).zip(&cp[1..=KD]) {
            *v = M::nmadd(*x, *cr, l0);
        }
        // Column j + 2 (rows j+2..=j+2+KD) from memory into registers, the next step's
        // column j + 1 (not stored and reloaded shifted, which would stall on the
        // store-to-load forwarding); its last row is outside j's band.
        let l1 = lv[1];
        let mut nn = [0.0f64; P];
        let c2 = &win[2 * w..3 * w];
        for ((v, x), cr) in nn[..KD].iter_mut().zip(&c2[..KD]).zip(&cp[1..=KD]) {
            *v = M::nmadd(*x, *cr, l1);
        }
        nn[KD] = c2[KD];
        // Columns j + d, d = 3..=KD, rows j+d..j+d+KD-1, in memory.
        for d in 3..=KD {
            let ld = lv[d - 1];
            let col = &mut win[d * w..d * w + KD];
            for (x, cr) in col.iter_mut().zip(&cp[d - 1..d - 1 + KD]) {
                *x = M::nmadd(*x, *cr, ld);
            }
        }
        dj = dn;
        cp = cn;
        nx = nn;
        raise_maxima::<KD>(src, &mut m, j + KD + 1);
    }
    l[cols * w] = dj;
    l[cols * w + 1..cols * w + 1 + KD].copy_from_slice(&cp[..KD]);
    l[(cols + 1) * w..(cols + 2) * w].copy_from_slice(&nx[..w]);
    Ok(Some(fixed_finish::<KD>(l, m, n, cols, max_ratio)))
}

/// The start of the column kernels with `KD` fixed ([`factor_fixed`], `narrow_avx2`): the
/// factor's copy of the band `src` (in `storage`'s vector) and the row/column maxima of its
/// first `KD + 1` columns, padded by `KD + 1` so that every column's window is whole.
#[inline(always)]
fn fixed_start<const KD: usize>(
    src: &[f64],
    n: usize,
    storage: &mut Option<Vec<f64>>,
) -> (Vec<f64>, Vec<f64>) {
    let l = copy_into(storage, src);
    let mut m = vec![0.0f64; n + KD + 1];
    for k in 0..=KD {
        raise_maxima::<KD>(src, &mut m, k);
    }
    (l, m)
}

/// The end of the column kernels with `KD` fixed: the pivot growth of the `cols` factored
/// columns raised in `max_ratio` (off the pivot chain; max is exact, any order gives the same
/// value) and the maxima cut to `n`.
#[inline(always)]
fn fixed_finish<const KD: usize>(
    l: Vec<f64>,
    mut m: Vec<f64>,
    n: usize,
    cols: usize,
    max_ratio: &mut f64,
) -> (Vec<f64>, Vec<f64>, usize) {
    let mut ratio = *max_ratio;
    for (mj, dcol) in m[..cols].iter().zip(l.chunks_exact(KD + 1)) {
        ratio = ratio.max(mj / dcol[0].abs());
    }
    *max_ratio = ratio;
    m.truncate(n);
    (l, m, cols)
}

/// The explicit AVX2 + FMA column loops, by half-bandwidth: [`narrow_avx2`] (7, 8),
/// [`kd11_avx2`], [`kd14_avx2`]; `None` for the other bandwidths.
#[cfg(target_arch = "x86_64")]
#[allow(clippy::type_complexity)]
fn explicit_kernel<const KD: usize>() -> Option<
    unsafe fn(
        &[f64],
        usize,
        &mut f64,
        &mut Option<Vec<f64>>,
    ) -> Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError>,
> {
    match KD {
        7 => Some(narrow_avx2::factor::<7>),
        8 => Some(narrow_avx2::factor::<8>),
        11 => Some(kd11_avx2::factor),
        14 => Some(kd14_avx2::factor),
        _ => None,
    }
}

/// [`factor_fixed`] for the beams' bandwidths `KD = 7, 8, 11, 14`: with [`Fused`] on a CPU
/// with AVX2 and FMA, the explicit loop of [`explicit_kernel`] (the same operations, bit for
/// bit up to the sign of zeros; `tests::avx2_column_kernels_are_the_portable_loop_bit_for_bit`).
#[allow(clippy::type_complexity)]
#[inline(always)]
fn factor_avx2<const KD: usize, const P: usize, M: Madd>(
    src: &[f64],
    n: usize,
    max_ratio: &mut f64,
    storage: &mut Option<Vec<f64>>,
) -> Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError> {
    #[cfg(target_arch = "x86_64")]
    if let Some(kernel) = explicit_kernel::<KD>() {
        if M::FUSED
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX2 and FMA (detected above), all the kernels need.
            return unsafe { kernel(src, n, max_ratio, storage) };
        }
    }
    factor_fixed::<KD, P, M>(src, n, max_ratio, storage)
}

#[cfg(target_arch = "x86_64")]
mod kd11_avx2;
#[cfg(target_arch = "x86_64")]
mod kd14_avx2;
#[cfg(target_arch = "x86_64")]
mod narrow_avx2;

/// Raises the maxima `m` of the rows of column `k` of the band `src` (half-bandwidth `KD`)
/// and of the column itself, as [`BandMatrix::row_col_max_abs`] does (a comparison instead of
/// `f64::max`: the same values unless an entry is NaN, and then the factorisation fails).
#[inline(always)]
fn raise_maxima<const KD: usize>(src: &[f64], m: &mut [f64], k: usize) {
    let w = KD + 1;
    let col = &src[k * w..(k + 1) * w];
    let mw = &mut m[k..k + w];
    let mut cmax = 0.0f64;
    for (mi, v) in mw.iter_mut().zip(col) {
        let a = v.abs();
        cmax = if a > cmax { a } else { cmax };
        *mi = if a > *mi { a } else { *mi };
    }
    m[k] = if cmax > m[k] { cmax } else { m[k] };
}

/// The factors of [`BandMatrix::ldlt`].
#[derive(Debug, Clone)]
pub struct BandLdlt {
    /// Size of the band part.
    n: usize,
    kd: usize,
    /// Unit lower factor below the diagonal, `D` on the diagonal (same layout as the matrix).
    l: Vec<f64>,
    pivot_growth: f64,
    /// The border's factors (a bordered band, [`BandMatrix::zeros_bordered`]).
    border: Option<Box<BorderFactor>>,
}

/// The border's part of a bordered band's factorisation ([`BandMatrix::border_factor`]).
#[derive(Debug, Clone)]
struct BorderFactor {
    p: usize,
    /// `B` (the border rows' band columns), column `r` at `[r n .. (r + 1) n]`.
    b: Vec<f64>,
    /// `Z = A^-1 B`, the same layout.
    z: Vec<f64>,
    /// `LDL^T` of the Schur complement, row-major `p x p`: unit `L` below, `D` on the
    /// diagonal.
    sl: Vec<f64>,
    growth: f64,
}

impl BorderFactor {
    /// The border's correction of a solve: `x[..n]` holds `A^-1 b_1` on entry, `x[n..]`
    /// `b_2`; on exit `x = K^-1 b` (`x_2 = S^-1 (b_2 - B^T A^-1 b_1)`,
    /// `x_1 = A^-1 b_1 - Z x_2`).
    fn correct(&self, x: &mut [f64]) {
        let p = self.p;
        let m = x.len() - p;
        let (x1, x2) = x.split_at_mut(m);
        for (r, t) in x2.iter_mut().enumerate() {
            *t -= self.b[r * m..(r + 1) * m]
                .iter()
                .zip(x1.iter())
                .map(|(a, v)| a * v)
                .sum::<f64>();
        }
        let sl = &self.sl;
        for i in 0..p {
            for k in 0..i {
                x2[i] -= sl[i * p + k] * x2[k];
            }
        }
        for i in 0..p {
            x2[i] /= sl[i * p + i];
        }
        for i in (0..p).rev() {
            for k in i + 1..p {
                x2[i] -= sl[k * p + i] * x2[k];
            }
        }
        for (r, &y) in x2.iter().enumerate() {
            for (v, zr) in x1.iter_mut().zip(&self.z[r * m..(r + 1) * m]) {
                *v -= zr * y;
            }
        }
    }
}

impl BandLdlt {
    /// Matrix size.
    pub fn n(&self) -> usize {
        self.n + self.border.as_ref().map_or(0, |b| b.p)
    }

    /// The border's pivots (the Schur complement's `D`; empty for a plain band).
    fn border_pivots(&self) -> Vec<f64> {
        self.border.as_ref().map_or(Vec::new(), |b| {
            (0..b.p).map(|j| b.sl[j * b.p + j]).collect()
        })
    }

    /// The factor's storage, for [`BandMatrix::ldlt_reusing`].
    pub fn into_storage(self) -> Vec<f64> {
        self.l
    }

    /// The pivots `D`.
    pub fn pivots(&self) -> Vec<f64> {
        let mut d: Vec<f64> = (0..self.n).map(|j| self.l[j * (self.kd + 1)]).collect();
        d.extend(self.border_pivots());
        d
    }

    /// Inertia `(negative, zero, positive)` pivot counts: by Sylvester's law, the numbers of
    /// negative, zero and positive eigenvalues of `K`.
    pub fn inertia(&self) -> (usize, usize, usize) {
        let mut neg = 0;
        let mut zero = 0;
        let border = self.border_pivots();
        for d in (0..self.n).map(|j| self.l[j * (self.kd + 1)]).chain(border) {
            if d < 0.0 {
                neg += 1;
            } else if d == 0.0 {
                zero += 1;
            }
        }
        (neg, zero, self.n() - neg - zero)
    }

    /// Largest ratio `max|K_ij| (column j) / |D_j|`: ~1 for well-conditioned definite matrices;
    /// very large values flag a near-singular leading minor (unstable without pivoting).
    pub fn pivot_growth(&self) -> f64 {
        self.pivot_growth
    }

    /// Solves `K x = b` in place (`x` holds `b` on entry, length `n`): `L y = b` (forward),
    /// `L^T x = D^-1 y` (backward, the division by `D_j` folded into row `j`).
    ///
    /// Cost `2 n kd` multiply-adds and `n` divisions. Each sweep is a dependency chain of one
    /// multiply-add per row (`x_i` needs `x_{i-1}`), so for small `kd` the time is
    /// `~ 2 n t_fma` latency. For the beam bandwidths (5, 7, 8, 11, 14) both sweeps are
    /// row-oriented, farthest term first (the nearest, on the chain, last and
    /// held in a register; up to kd 8 the last `kd` unknowns stay in registers, so a row is
    /// `kd` loads of `L` and `kd` multiply-adds, 4.9 us at n = 1200, kd 8, against 8.0 us
    /// re-reading them, `WINDOW_MAX_KD`); other `kd` use column axpys forward and four
    /// partial sums per row backward. Multiply-adds are fused on AVX2 + FMA CPUs (see
    /// [`BandMatrix::ldlt`]). To solve two right-hand sides with one factor use
    /// [`Self::solve2_in_place`]: the two chains interleave, for about the time of one.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n(), "right-hand side length");
        self.band_solve_in_place(&mut x[..self.n]);
        if let Some(b) = &self.border {
            b.correct(x);
        }
    }

    /// The band part's solve (`x` of the band's length).
    fn band_solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n, "right-hand side length");
        let (xs, _) = x.as_chunks_mut::<1>();
        dispatch(SolveOp { f: self, x: xs });
    }

    /// Solves `K a' = a` and `K b' = b` in place with one pass over the factor: the same
    /// operations per right-hand side as [`Self::solve_in_place`] (the results are bit-for-bit
    /// those of two single solves), on interleaved pairs so each multiply-add is one 2-lane
    /// vector instruction and the two dependency chains overlap. Cost `2 n kd` multiply-adds
    /// per right-hand side, `2 n` scalar copies in and out.
    pub fn solve2_in_place(&self, a: &mut [f64], b: &mut [f64]) {
        assert_eq!(a.len(), self.n(), "right-hand side length");
        assert_eq!(b.len(), self.n(), "right-hand side length");
        let m = self.n;
        let mut pairs: Vec<[f64; 2]> = a[..m]
            .iter()
            .zip(b[..m].iter())
            .map(|(p, q)| [*p, *q])
            .collect();
        dispatch(SolveOp {
            f: self,
            x: &mut pairs,
        });
        for ((p, q), v) in a.iter_mut().zip(b.iter_mut()).zip(&pairs) {
            *p = v[0];
            *q = v[1];
        }
        if let Some(f) = &self.border {
            f.correct(a);
            f.correct(b);
        }
    }

    /// Solves `K x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }

    /// The solve on `R` interleaved right-hand sides with the multiply-add `M`.
    #[inline(always)]
    fn solve_with<const R: usize, M: Madd>(&self, x: &mut [[f64; R]]) {
        let l = &self.l[..];
        match self.kd {
            5 => {
                forward_fixed::<5, R, M>(l, x);
                backward_fixed::<5, R, M>(l, x);
            }
            7 => {
                forward_fixed::<7, R, M>(l, x);
                backward_fixed::<7, R, M>(l, x);
            }
            8 => {
                forward_fixed::<8, R, M>(l, x);
                backward_fixed::<8, R, M>(l, x);
            }
            11 => {
                forward_fixed::<11, R, M>(l, x);
                backward_fixed::<11, R, M>(l, x);
            }
            14 => {
                forward_fixed::<14, R, M>(l, x);
                backward_fixed::<14, R, M>(l, x);
            }
            kd => {
                forward_generic::<R, M>(l, kd, x);
                backward_generic::<R, M>(l, kd, x);
            }
        }
    }
}

/// `s -= a x` on each of `R` lanes.
#[inline(always)]
fn nmadd_lanes<const R: usize, M: Madd>(s: &mut [f64; R], a: f64, x: &[f64; R]) {
    for (sr, xr) in s.iter_mut().zip(x) {
        *sr = M::nmadd(*sr, a, *xr);
    }
}

/// The widest band whose solves keep a window of `2 KD` unknowns in registers
/// ([`forward_fixed`], [`backward_fixed`]). Measured (`band_profile 200 5000 KD`, n = 1200,
/// one right-hand side, 2026-12-25): kd 5 / 7 / 8 take 4.24 / 4.76 / 4.96 us with the window
/// against 6.14 / 7.55 / 7.96 us without; at kd 11 and 14 the window spills (16 vector
/// registers) and took 19.7 and 24.2 us against 9.9 and 12.5 us. With two right-hand sides
/// (pairs, [`BandLdlt::solve2_in_place`]) it took 7.6 / 8.0 / 8.6 us against 6.5 / 7.5 /
/// 8.8 us at kd 5 / 7 / 8, and 8.5-16.6 us with its row loop unrolled by hand, so it is used
/// for one right-hand side only.
const WINDOW_MAX_KD: usize = 8;

/// Forward substitution `x_i -= sum_{d = KD..1} L_{i,i-d} x_{i-d}` by rows, farthest term
/// first (the nearest, on the dependency chain `x_i <- x_{i-1}`, last). For `KD <=`
/// [`WINDOW_MAX_KD`] blocks of `KD` rows keep the `KD` unknowns before the block and the
/// block's own in registers, so each row is `KD` loads of `L` and `KD` multiply-adds, no
/// re-read of `x`; the rows left over (and wider bands) keep the two nearest unknowns in
/// registers and re-read the others (stored at least two rows earlier). The order of the
/// operations on each `x_i` is that of the column axpys in [`forward_generic`], so the
/// blocks change no bit (`windowed_solves_are_the_row_sweeps_bit_for_bit`).
#[inline(always)]
fn forward_fixed<const KD: usize, const R: usize, M: Madd>(l: &[f64], x: &mut [[f64; R]]) {
    let n = x.len();
    let w = KD + 1;
    for i in 0..KD.min(n) {
        let mut s = x[i];
        for (j, xj) in x[..i].iter().enumerate() {
            nmadd_lanes::<R, M>(&mut s, l[j * w + (i - j)], xj);
        }
        x[i] = s;
    }
    if n <= KD {
        return;
    }
    // Blocks of KD rows with the KD unknowns before the block in registers (`win[k]` =
    // `x_{i-KD+k}`) and the block's own as they are found (`new[r]` = `x_{i+r}`): with the
    // loops over `r` and `q` unrolled every index is a constant, so no unknown is re-read.
    let mut i = KD;
    let mut win: [[f64; R]; KD] = [[0.0; R]; KD];
    win.copy_from_slice(&x[..KD]);
    while R == 1 && KD <= WINDOW_MAX_KD && i + KD <= n {
        // Rows i..i+KD read L_{row,row-d} = l[(row - d) w + d], from (i - KD) w to
        // (i + KD - 2) w + 1.
        let blk = &l[(i - KD) * w..(i + KD - 1) * w];
        let mut new: [[f64; R]; KD] = [[0.0; R]; KD];
        for r in 0..KD {
            let mut s = x[i + r];
            for q in 0..KD {
                // d = KD - q, farthest first; x_{i+r-d}.
                let xv = if q + r >= KD {
                    new[q + r - KD]
                } else {
                    win[q + r]
                };
                nmadd_lanes::<R, M>(&mut s, blk[(r + q) * w + KD - q], &xv);
            }
            new[r] = s;
        }
        x[i..i + KD].copy_from_slice(&new);
        win = new;
        i += KD;
    }
    let (mut p2, mut p1) = (x[i - 2], x[i - 1]);
    for i in i..n {
        // L_{i,i-d} = l[(i - d) w + d]; relative to (i - KD) w with q = KD - d: q w + KD - q.
        let lr = &l[(i - KD) * w..i * w];
        let mut s = x[i];
        for (q, xq) in x[i - KD..i - 2].iter().enumerate() {
            nmadd_lanes::<R, M>(&mut s, lr[q * w + (KD - q)], xq);
        }
        nmadd_lanes::<R, M>(&mut s, lr[(KD - 2) * w + 2], &p2);
        nmadd_lanes::<R, M>(&mut s, lr[(KD - 1) * w + 1], &p1);
        x[i] = s;
        p2 = p1;
        p1 = s;
    }
}

/// Backward substitution `x_j = y_j / D_j - sum_{d = KD..1} L_{j+d,j} x_{j+d}` by rows
/// (contiguous column `j` of the factor), farthest term first: blocks of `KD` rows with a
/// register window for `KD <=` [`WINDOW_MAX_KD`] as in [`forward_fixed`], then (and for wider
/// bands) the two nearest unknowns in registers.
#[inline(always)]
fn backward_fixed<const KD: usize, const R: usize, M: Madd>(l: &[f64], x: &mut [[f64; R]]) {
    let n = x.len();
    let w = KD + 1;
    for j in (n.saturating_sub(KD)..n).rev() {
        let m = n - 1 - j;
        let dj = l[j * w];
        let mut s = x[j].map(|v| v / dj);
        for d in (1..=m).rev() {
            nmadd_lanes::<R, M>(&mut s, l[j * w + d], &x[j + d]);
        }
        x[j] = s;
    }
    if n <= KD {
        return;
    }
    // Blocks of KD rows going up, as in `forward_fixed`: `win[k]` = `x_{i+k}` (the KD unknowns
    // below the block, rows i - KD..i), `new[r]` = `x_{i-1-r}`.
    let mut i = n - KD;
    let mut win: [[f64; R]; KD] = [[0.0; R]; KD];
    win.copy_from_slice(&x[i..n]);
    while R == 1 && KD <= WINDOW_MAX_KD && i >= KD {
        // Rows i - KD..i read their columns, l[(i - KD) w..i w].
        let blk = &l[(i - KD) * w..i * w];
        let mut new: [[f64; R]; KD] = [[0.0; R]; KD];
        for r in 0..KD {
            // Row j = i - 1 - r, column j at (KD - 1 - r) w of the block.
            let c = (KD - 1 - r) * w;
            let dj = blk[c];
            let mut s = x[i - 1 - r].map(|v| v / dj);
            for d in (1..=KD).rev() {
                // x_{j+d}: below the block for d > r, else found in this block.
                let xv = if d > r { win[d - 1 - r] } else { new[r - d] };
                nmadd_lanes::<R, M>(&mut s, blk[c + d], &xv);
            }
            new[r] = s;
        }
        for (r, v) in new.iter().enumerate() {
            x[i - 1 - r] = *v;
        }
        for k in 0..KD {
            win[k] = new[KD - 1 - k];
        }
        i -= KD;
    }
    let (mut p2, mut p1) = (x[i + 1], x[i]);
    for j in (0..i).rev() {
        let lc = &l[j * w..(j + 1) * w];
        let dj = lc[0];
        let mut s = x[j].map(|v| v / dj);
        for (d, xd) in x[j + 3..=j + KD].iter().enumerate().rev() {
            nmadd_lanes::<R, M>(&mut s, lc[d + 3], xd);
        }
        nmadd_lanes::<R, M>(&mut s, lc[2], &p2);
        nmadd_lanes::<R, M>(&mut s, lc[1], &p1);
        x[j] = s;
        p2 = p1;
        p1 = s;
    }
}

/// Forward substitution by columns (any `kd`): `x_{j+1..=j+kd} -= L_{., j} x_j`, contiguous
/// axpys.
#[inline(always)]
fn forward_generic<const R: usize, M: Madd>(l: &[f64], kd: usize, x: &mut [[f64; R]]) {
    let n = x.len();
    let w = kd + 1;
    for j in 0..n {
        let m = kd.min(n - 1 - j);
        let (head, tail) = x.split_at_mut(j + 1);
        let xj = head[j];
        for (xi, lij) in tail[..m].iter_mut().zip(&l[j * w + 1..]) {
            nmadd_lanes::<R, M>(xi, *lij, &xj);
        }
    }
}

/// Backward substitution by rows (any `kd`): `x_j = y_j / D_j - sum_d L_{j+d,j} x_{j+d}`,
/// the sum in four interleaved partial sums (`d mod 4`) so long rows are not one chain.
#[inline(always)]
fn backward_generic<const R: usize, M: Madd>(l: &[f64], kd: usize, x: &mut [[f64; R]]) {
    let n = x.len();
    let w = kd + 1;
    for j in (0..n).rev() {
        let m = kd.min(n - 1 - j);
        let lc = &l[j * w + 1..j * w + 1 + m];
        let (head, tail) = x.split_at_mut(j + 1);
        let xs = &tail[..m];
        let mut acc = [[0.0f64; R]; 4];
        let mut lq = lc.chunks_exact(4);
        let mut xq = xs.chunks_exact(4);
        for (l4, x4) in (&mut lq).zip(&mut xq) {
            for k in 0..4 {
                nmadd_lanes::<R, M>(&mut acc[k], -l4[k], &x4[k]);
            }
        }
        for (k, (lk, xk)) in lq.remainder().iter().zip(xq.remainder()).enumerate() {
            nmadd_lanes::<R, M>(&mut acc[k], -lk, xk);
        }
        let dj = l[j * w];
        let mut s = head[j];
        for (r, sr) in s.iter_mut().enumerate() {
            *sr = *sr / dj - ((acc[0][r] + acc[1][r]) + (acc[2][r] + acc[3][r]));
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
    /// straightforward column loop): the portable factor must match it bit for bit.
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

    /// `LDL^T` of the dense copy (nalgebra), no pivoting, the textbook right-looking loop:
    /// `(L, D)`. `None` at an exactly zero or non-finite pivot.
    fn dense_ldlt(k: &BandMatrix) -> Option<(nalgebra::DMatrix<f64>, Vec<f64>)> {
        let n = k.n();
        let mut a = nalgebra::DMatrix::from_fn(n, n, |i, j| k.get(i, j));
        let mut l = nalgebra::DMatrix::<f64>::identity(n, n);
        let mut d = vec![0.0; n];
        for j in 0..n {
            d[j] = a[(j, j)];
            if d[j] == 0.0 || !d[j].is_finite() {
                return None;
            }
            for i in j + 1..n {
                l[(i, j)] = a[(i, j)] / d[j];
            }
            for c in j + 1..n {
                for r in c..n {
                    a[(r, c)] -= a[(r, j)] * l[(c, j)];
                }
            }
        }
        Some((l, d))
    }

    /// Random band matrices with one tiny pivot: `K_pp` is shifted so that the `p`-th pivot
    /// of the exact factorisation is `delta` (the leading `(p+1) x (p+1)` minor is nearly
    /// singular); the later pivots then carry a growth of `~1 / delta`.
    fn tiny_pivot_band(n: usize, kd: usize, p: usize, delta: f64, rng: &mut Rng) -> BandMatrix {
        let mut k = random_band(n, kd, false, 0.0, rng);
        let (_, d) = dense_ldlt(&k).expect("factorable");
        k.add(p, p, delta - d[p]);
        k
    }

    /// The portable kernels (separate multiply and subtraction) give the factor and pivot
    /// growth of the straightforward column loop bit for bit (the same IEEE operations in the
    /// same order), for every size from below the bandwidth to many bandwidths.
    #[test]
    fn portable_factor_matches_reference_bit_for_bit() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        // kd 13, 20, 31 (generic column kernels, two columns at a time then one; wider bands
        // go to the panel kernel, `panel_factor_matches_column_loop`); n = 2 kd + 3 and
        // 2 kd + 4 end the pairs on either parity.
        for kd in [0usize, 1, 3, 5, 7, 8, 11, 13, 14, 20, BLOCKED_MIN_KD - 1] {
            for n in [
                1usize,
                2,
                kd,
                kd + 1,
                kd + 2,
                2 * kd + 3,
                2 * kd + 4,
                57,
                200,
            ] {
                for dominant in [true, false] {
                    let k = random_band(n, kd, dominant, 0.5, &mut rng);
                    let (l_ref, g_ref) = reference_ldlt(&k);
                    let Ok(f) = k.ldlt_with::<Separate>(None) else {
                        assert!(l_ref
                            .iter()
                            .step_by(k.kd() + 1)
                            .any(|d| *d == 0.0 || !d.is_finite()));
                        continue;
                    };
                    assert_eq!(f.l, l_ref, "factor kd {kd} n {n}");
                    assert_eq!(f.pivot_growth().to_bits(), g_ref.to_bits());
                }
            }
        }
    }

    /// `K x` compiled for AVX2 (`band_mul_columns`, dispatched) against the same loop in the
    /// tests' baseline instruction set: equal bit for bit (no fused multiply-adds either way),
    /// for narrow bands (the row groups of `MUL_VEC_MIN_KD` and wider, and the column loop).
    #[test]
    fn dispatched_band_product_is_the_portable_one_bit_for_bit() {
        let mut rng = Rng(0x4b58_2026_1225_0001);
        for (n, kd) in [(7usize, 2usize), (100, 8), (333, 40), (600, 139)] {
            let k = random_band(n, kd, false, 0.0, &mut rng);
            let x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
            let mut y1 = vec![0.0; n];
            let mut y2 = vec![0.0; n];
            k.band_mul_columns(&x, &mut y1, 0, n);
            k.band_mul_columns_with(&x, &mut y2, 0, n);
            assert!(
                y1.iter().zip(&y2).all(|(a, b)| a.to_bits() == b.to_bits()),
                "n {n} kd {kd}"
            );
        }
    }

    /// The explicit AVX2 loops of `explicit_kernel` (kd 7 and 8: `narrow_avx2`, 11:
    /// `kd11_avx2`, 14: `kd14_avx2`) against the compiled portable loops
    /// `factor_fixed::<KD, 2 KD, Fused>` they replace on AVX2 + FMA CPUs: the same factor
    /// entries, row/column maxima, factored-column count and pivot growth, compared with `==`
    /// (bit for bit but for the sign of zeros), on definite, indefinite and nearly singular
    /// bands, and the same error on a zero pivot. (Skipped on CPUs without AVX2 and FMA.)
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_column_kernels_are_the_portable_loop_bit_for_bit() {
        if !(std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma"))
        {
            return;
        }
        type Factored = Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError>;
        /// The compiled loop's and the explicit kernel's factor of `k` (as dispatched).
        fn both<const KD: usize, const P: usize>(
            k: &BandMatrix,
            r1: &mut f64,
            r2: &mut f64,
        ) -> (Factored, Factored) {
            let n = k.n();
            let kernel = explicit_kernel::<KD>().expect("an explicit kernel");
            (
                factor_fixed::<KD, P, Fused>(&k.data, n, r1, &mut None),
                // SAFETY: AVX2 and FMA detected by the caller.
                unsafe { kernel(&k.data, n, r2, &mut None) },
            )
        }
        let mut rng = Rng(0x0808_2026_1225_abcd);
        let mut compared = 0;
        for (kd, n) in [7usize, 8, 11, 14].into_iter().flat_map(|kd| {
            [
                1usize,
                8,
                9,
                10,
                11,
                12,
                13,
                14,
                15,
                16,
                17,
                2 * kd + 1,
                40,
                333,
            ]
            .map(|n| (kd, n))
        }) {
            let mut cases = vec![
                random_band(n, kd, true, 0.1, &mut rng),
                random_band(n, kd, false, 0.0, &mut rng),
                random_band(n, kd, true, -2.0, &mut rng),
            ];
            if n > 10 {
                for delta in [1e-9, -1e-9] {
                    let p = 1 + (rng.next().abs() * (n - 3) as f64) as usize;
                    cases.push(tiny_pivot_band(n, kd, p, delta, &mut rng));
                }
                // A zero pivot (the first column zeroed).
                let mut z = random_band(n, kd, true, 0.1, &mut rng);
                z.data[..kd + 1].fill(0.0);
                cases.push(z);
            }
            for k in &cases {
                if k.kd() != kd {
                    continue;
                }
                let (mut r1, mut r2) = (0.5, 0.5);
                let (a, b) = match kd {
                    7 => both::<7, 14>(k, &mut r1, &mut r2),
                    8 => both::<8, 16>(k, &mut r1, &mut r2),
                    11 => both::<11, 22>(k, &mut r1, &mut r2),
                    _ => both::<14, 28>(k, &mut r1, &mut r2),
                };
                match (a, b) {
                    (Ok(Some((la, ma, ca))), Ok(Some((lb, mb, cb)))) => {
                        assert_eq!(ca, cb, "kd {kd} n {n}");
                        assert!(la == lb, "kd {kd} n {n}: factors differ");
                        assert!(ma == mb, "kd {kd} n {n}: maxima differ");
                        assert_eq!(r1.to_bits(), r2.to_bits(), "kd {kd} n {n}: pivot growth");
                        compared += 1;
                    }
                    (Ok(None), Ok(None)) => assert!(n < kd + 2),
                    (Err(e1), Err(e2)) => assert_eq!(e1, e2, "kd {kd} n {n}"),
                    (a, b) => panic!(
                        "kd {kd} n {n}: {:?} vs {:?}",
                        a.map(|x| x.is_some()),
                        b.map(|x| x.is_some())
                    ),
                }
            }
        }
        assert!(compared >= 80, "{compared}");
    }

    /// Both kernel flavours (fused multiply-adds as dispatched on this CPU, and portable)
    /// against the dense nalgebra `LDL^T`: same inertia, and factor entries within
    /// `|F - F_ref| <= 1e-13 g^2 max(1, |F_ref|)` with `g` the pivot growth. The two
    /// computations are the same algorithm and differ only by the rounding of each operation
    /// (`<= 1 ulp`, 1.1e-16); a perturbation of a pivot is amplified by at most `~g` in the
    /// multipliers and again in the later pivots, hence `g^2`, with a margin of ~100 for the
    /// `<= kd + 1` terms per entry. Random SPD and indefinite matrices, and indefinite ones
    /// with a tiny pivot (`1e-6 .. 1e-9` of the entries) whose sign must come out right.
    #[test]
    fn factor_matches_dense_reference_ldlt() {
        let mut rng = Rng(0x5151_2026_dead_beef);
        let mut tiny_checked = 0;
        for kd in [1usize, 2, 5, 7, 8, 11, 13, 14, 20] {
            for n in [1usize, kd, kd + 1, kd + 2, 2 * kd + 5, 70] {
                let mut cases: Vec<BandMatrix> = vec![
                    random_band(n, kd, true, 0.1, &mut rng),
                    random_band(n, kd, false, 0.0, &mut rng),
                    random_band(n, kd, true, -2.0, &mut rng),
                ];
                if n > 4 {
                    for delta in [1e-6, -1e-6, 1e-9, -1e-9] {
                        let p = 1 + (rng.next().abs() * (n - 3) as f64) as usize;
                        cases.push(tiny_pivot_band(n, kd, p, delta, &mut rng));
                    }
                }
                for (case, k) in cases.iter().enumerate() {
                    let Some((l_ref, d_ref)) = dense_ldlt(k) else {
                        continue;
                    };
                    let kdk = k.kd();
                    for (name, f) in [
                        ("dispatched", k.ldlt()),
                        ("portable", k.ldlt_with::<Separate>(None)),
                        ("fused", k.ldlt_with::<Fused>(None)),
                    ] {
                        let f = f.unwrap_or_else(|e| panic!("{name} kd {kd} n {n}: {e}"));
                        let g = f.pivot_growth().max(1.0);
                        let tol = 1e-13 * g * g;
                        for j in 0..n {
                            let d = f.l[j * (kdk + 1)];
                            assert!(
                                (d - d_ref[j]).abs() <= tol * d_ref[j].abs().max(1.0),
                                "{name} D_{j} {d:e} vs {:e} kd {kd} n {n} case {case}",
                                d_ref[j]
                            );
                            assert_eq!(d < 0.0, d_ref[j] < 0.0, "{name} sign D_{j}");
                            for i in j + 1..=(j + kdk).min(n - 1) {
                                let v = f.l[j * (kdk + 1) + (i - j)];
                                let r = l_ref[(i, j)];
                                assert!(
                                    (v - r).abs() <= tol * r.abs().max(1.0),
                                    "{name} L_{i},{j} {v:e} vs {r:e} kd {kd} n {n} case {case}"
                                );
                            }
                        }
                        let neg = d_ref.iter().filter(|d| **d < 0.0).count();
                        assert_eq!(f.inertia(), (neg, 0, n - neg), "{name} kd {kd} n {n}");
                        if case >= 3 {
                            tiny_checked += 1;
                        }
                    }
                }
            }
        }
        assert!(tiny_checked >= 100, "only {tiny_checked} tiny-pivot checks");
    }

    /// The panel kernel of wide bands (`factor_blocked`, `kd >= BLOCKED_MIN_KD`) against the
    /// column loop (`reference_ldlt`): the same algorithm with the panel's updates of the
    /// trailing block summed by faer's matrix product, so the factor differs by rounding only:
    /// `|F - F_ref| <= 1e-13 g^2 max(1, |F_ref|)` as in `factor_matches_dense_reference_ldlt`
    /// (the reference is exact to the same bound), the same pivot growth to 1e-12 and the same
    /// inertia. SPD and shifted diagonally dominant indefinite matrices (random indefinite ones of this
    /// width are so ill-conditioned that two orders of summation differ by more than the
    /// bound: measured 1e-10 at kd 96, n 197, for the column kernels too); sizes ending a
    /// panel of 32 before, at and after the band's end.
    #[test]
    fn panel_factor_matches_column_loop() {
        let mut rng = Rng(0x7a11_2026_1224_0bad);
        for kd in [BLOCKED_MIN_KD, 139, 200] {
            for n in [kd + 1, kd + 2, kd + 31, kd + 32, kd + 33, 2 * kd + 5, 600] {
                for shift in [0.5, -0.33 * kd as f64] {
                    let k = random_band(n, kd, true, shift, &mut rng);
                    let (l_ref, g_ref) = reference_ldlt(&k);
                    let w = kd + 1;
                    let neg = (0..n).filter(|j| l_ref[j * w] < 0.0).count();
                    if shift < 0.0 {
                        assert!(neg > 0, "an indefinite case, kd {kd} n {n}");
                    }
                    for (name, f) in [
                        ("dispatched", k.ldlt()),
                        ("portable", k.ldlt_with::<Separate>(None)),
                    ] {
                        let f = f.unwrap_or_else(|e| panic!("{name} kd {kd} n {n}: {e}"));
                        let g = f.pivot_growth().max(1.0);
                        let tol = 1e-13 * g * g;
                        for (i, (v, r)) in f.l.iter().zip(&l_ref).enumerate() {
                            assert!(
                                (v - r).abs() <= tol * r.abs().max(1.0),
                                "{name} entry {i} {v:e} vs {r:e} kd {kd} n {n} shift {shift}"
                            );
                        }
                        assert!(
                            (f.pivot_growth() / g_ref - 1.0).abs() <= tol,
                            "{name} growth {:e} vs {g_ref:e} kd {kd} n {n} shift {shift}",
                            f.pivot_growth()
                        );
                        assert_eq!(f.inertia(), (neg, 0, n - neg), "{name} kd {kd} n {n}");
                    }
                }
            }
        }
    }

    /// `mul_vecs` is `mul_vec` of each vector bit for bit: bands below and above
    /// `MUL_VEC_MIN_KD` (one column at a time and grouped rows), sizes that end a block of
    /// `MUL_VECS_COLUMNS` before, at and after the band's end, with and without a border.
    #[test]
    fn mul_vecs_is_mul_vec_of_each_bit_for_bit() {
        let mut rng = Rng(0xb0de_2026_1224_0002);
        for kd in [3usize, MUL_VEC_MIN_KD, 40, 139] {
            for n in [
                1usize,
                7,
                MUL_VECS_COLUMNS,
                MUL_VECS_COLUMNS + 1,
                3 * MUL_VECS_COLUMNS + 5,
                500,
            ] {
                for p in [0usize, 2] {
                    let mut k = BandMatrix::zeros_bordered(n + p, kd, p);
                    let stored = k.kd();
                    for j in 0..n + p {
                        for i in j..n + p {
                            if i - j <= stored || i >= n {
                                k.add(i, j, rng.next());
                            }
                        }
                    }
                    let xs: Vec<Vec<f64>> = (0..3)
                        .map(|_| (0..n + p).map(|_| rng.next()).collect())
                        .collect();
                    let ys = k.mul_vecs(&xs);
                    for (x, y) in xs.iter().zip(&ys) {
                        let one = k.mul_vec(x);
                        let same = one.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits());
                        assert!(same, "kd {kd} n {n} p {p}");
                    }
                }
            }
        }
    }

    /// A random bordered band (`p` dense last rows, [`BandMatrix::zeros_bordered`]): its
    /// products, dense copy and triplets against the dense matrix, its solves against faer's
    /// dense LU (relative residual 1e-12: random matrices of condition `<~ 1e3`), its inertia
    /// against faer's dense eigenvalues (Haynsworth: band plus Schur complement), SPD and
    /// indefinite, band widths of the column and the panel kernels.
    #[test]
    fn bordered_band_matches_dense() {
        let mut rng = Rng(0xb0de_2026_1224_0001);
        let mut indefinite = 0;
        for kd in [3usize, 8, 20, BLOCKED_MIN_KD + 5] {
            for (n, p) in [(1usize, 1usize), (5, 2), (40, 1), (80, 2), (150, 3)] {
                for shift in [0.5, -0.4 * kd as f64] {
                    let m = n.saturating_sub(p);
                    let mut k = BandMatrix::zeros_bordered(n, kd, p);
                    let base = random_band(m.max(1), kd, true, shift, &mut rng);
                    for j in 0..m {
                        for i in j..=(j + base.kd()).min(m - 1) {
                            k.add(i, j, base.get(i, j));
                        }
                    }
                    for i in m..n {
                        for j in 0..=i {
                            let v = if i == j { 4.0 + kd as f64 } else { rng.next() };
                            k.add(j, i, v);
                        }
                    }
                    let dense = k.to_dense();
                    let x: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin() + 0.1).collect();
                    let y = k.mul_vec(&x);
                    let (y2, z2) = k.mul_vec_and_abs(&x);
                    let z = k.abs_mul_vec(&x);
                    for i in 0..n {
                        let (mut yi, mut zi) = (0.0, 0.0);
                        for j in 0..n {
                            yi += dense[(i, j)] * x[j];
                            zi += dense[(i, j)].abs() * x[j].abs();
                        }
                        assert!((y[i] - yi).abs() <= 1e-12 * zi, "K x row {i}");
                        assert!((z[i] - zi).abs() <= 1e-12 * zi, "|K||x| row {i}");
                        assert_eq!((y2[i], z2[i]), (y[i], z[i]));
                    }
                    let mut tri = faer::Mat::<f64>::zeros(n, n);
                    for t in k.triplets() {
                        tri[(t.row, t.col)] += t.val;
                    }
                    assert_eq!(tri, dense, "triplets");
                    let evals = dense.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
                    let amax = evals.iter().fold(0.0f64, |a, e| a.max(e.abs()));
                    if evals.iter().any(|e| e.abs() < 1e-6 * amax) {
                        continue;
                    }
                    let neg = evals.iter().filter(|&&e| e < 0.0).count();
                    indefinite += usize::from(neg > 0);
                    for f in [k.ldlt().unwrap(), k.ldlt_with_border::<Separate>()] {
                        assert_eq!(f.n(), n);
                        assert_eq!(f.inertia(), (neg, 0, n - neg), "kd {kd} n {n} p {p}");
                        assert_eq!(f.pivots().len(), n);
                        let b: Vec<f64> = (0..n).map(|i| (1.7 * i as f64).cos()).collect();
                        let sol = f.solve(&b);
                        let r = k.mul_vec(&sol);
                        let scale = k.abs_mul_vec(&sol).iter().fold(0.0f64, |a, v| a.max(*v));
                        for (ri, bi) in r.iter().zip(&b) {
                            assert!((ri - bi).abs() <= 1e-12 * scale.max(1.0), "residual");
                        }
                        let (mut a2, mut b2) = (b.clone(), x.clone());
                        f.solve2_in_place(&mut a2, &mut b2);
                        assert_eq!(a2, sol, "solve2 = solve");
                        assert_eq!(b2, f.solve(&x), "solve2 = solve");
                    }
                }
            }
        }
        assert!(indefinite >= 10, "only {indefinite} indefinite cases");
    }

    /// The inertia of matrices with a tiny pivot against faer's dense eigenvalues (Sylvester:
    /// the pivot signs count the negative eigenvalues however unstable the factorisation is,
    /// as long as no computed pivot changes sign), both kernel flavours.
    #[test]
    fn tiny_pivot_inertia_matches_eigenvalues() {
        let mut rng = Rng(0x0bad_cafe_1234_5678);
        let mut checked = 0;
        // (kd 96 and 139: the panel kernel, the tiny pivot in its second panel.)
        for kd in [5usize, 7, 8, 11, 14, 30, BLOCKED_MIN_KD, 139] {
            for n in [kd + 3, 60] {
                for delta in [1e-7, -1e-7, 1e-10, -1e-10] {
                    let p = n / 3;
                    let k = tiny_pivot_band(n, kd, p, delta, &mut rng);
                    let evals = k
                        .to_dense()
                        .self_adjoint_eigenvalues(faer::Side::Lower)
                        .unwrap();
                    let amax = evals.iter().fold(0.0f64, |m, e| m.max(e.abs()));
                    if evals.iter().any(|e| e.abs() < 1e-8 * amax) {
                        continue;
                    }
                    let neg = evals.iter().filter(|&&e| e < 0.0).count();
                    for f in [k.ldlt().unwrap(), k.ldlt_with::<Separate>(None).unwrap()] {
                        assert!(f.pivot_growth() > 1e5, "growth {:e}", f.pivot_growth());
                        assert_eq!(f.inertia(), (neg, 0, n - neg), "kd {kd} n {n} {delta:e}");
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked >= 30, "only {checked} checked");
    }

    /// `solve2_in_place` gives two single solves bit for bit (the same operations per
    /// right-hand side), for the fixed kernels and the generic path, dispatched and portable;
    /// and the portable solve is within round-off of the reference loop (same forward order,
    /// backward order reversed): `|x - x_ref| <= 1e-12 cond-free scale` checked through the
    /// The row sweeps without register windows, in the fixed-bandwidth kernels' order:
    /// forward `x_i -= L_{i,i-d} x_{i-d}` for `d = kd..1`, backward `x_j = x_j / D_j` then
    /// `x_j -= L_{j+d,j} x_{j+d}` for `d = kd..1`.
    fn row_solve_reference<M: Madd>(l: &[f64], kd: usize, x: &mut [f64]) {
        let (n, w) = (x.len(), kd + 1);
        for i in 0..n {
            let mut s = x[i];
            for d in (1..=kd.min(i)).rev() {
                s = M::nmadd(s, l[(i - d) * w + d], x[i - d]);
            }
            x[i] = s;
        }
        for j in (0..n).rev() {
            let mut s = x[j] / l[j * w];
            for d in (1..=kd.min(n - 1 - j)).rev() {
                s = M::nmadd(s, l[j * w + d], x[j + d]);
            }
            x[j] = s;
        }
    }

    /// The fixed-bandwidth solves (blocks of `kd` rows with the previous `kd` unknowns in
    /// registers, then the rows left over) are the plain row sweeps bit for bit, with both
    /// multiply-adds, for every remainder of `n` modulo `kd` around one, two and several
    /// blocks.
    #[test]
    fn windowed_solves_are_the_row_sweeps_bit_for_bit() {
        fn check<M: Madd>(f: &BandLdlt, b: &[f64], tag: &str) {
            let mut x: Vec<[f64; 1]> = b.iter().map(|v| [*v]).collect();
            f.solve_with::<1, M>(&mut x);
            let mut r = b.to_vec();
            row_solve_reference::<M>(&f.l, f.kd, &mut r);
            for (i, (a, e)) in x.iter().zip(&r).enumerate() {
                assert_eq!(a[0].to_bits(), e.to_bits(), "{tag}: row {i}");
            }
        }
        let mut rng = Rng(0x5e1f_2026_1225_0002);
        let mut compared = 0;
        for kd in [5usize, 7, 8, 11, 14] {
            let sizes = (kd + 1..=3 * kd + 2).chain([5 * kd + 3, 200]);
            for n in sizes {
                let k = random_band(n, kd, false, 0.0, &mut rng);
                let Ok(f) = k.ldlt() else { continue };
                let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                // (`Fused` off the dispatch is `mul_add`, correctly rounded on any CPU.)
                check::<Separate>(&f, &b, &format!("separate kd {kd} n {n}"));
                check::<Fused>(&f, &b, &format!("fused kd {kd} n {n}"));
                compared += 1;
            }
        }
        assert!(compared >= 100, "{compared} bands compared");
    }

    /// residual in `random_band_solves_and_inertia_match_dense`.
    #[test]
    fn solve2_matches_two_solves_bit_for_bit() {
        let mut rng = Rng(0x2222_3333_4444_5555);
        for kd in [1usize, 3, 5, 7, 8, 11, 13, 14, 20] {
            for n in [1usize, 2, kd, kd + 1, kd + 2, 3 * kd + 1, 64] {
                let k = random_band(n, kd, true, 0.5, &mut rng);
                let f = k.ldlt().unwrap();
                let a: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                let (mut a2, mut b2) = (a.clone(), b.clone());
                f.solve2_in_place(&mut a2, &mut b2);
                assert_eq!(a2, f.solve(&a), "kd {kd} n {n}");
                assert_eq!(b2, f.solve(&b), "kd {kd} n {n}");
                let mut pa: Vec<[f64; 2]> = a.iter().zip(&b).map(|(p, q)| [*p, *q]).collect();
                f.solve_with::<2, Separate>(&mut pa);
                let mut sa: Vec<[f64; 1]> = a.iter().map(|p| [*p]).collect();
                f.solve_with::<1, Separate>(&mut sa);
                for (p, s) in pa.iter().zip(&sa) {
                    assert_eq!(p[0].to_bits(), s[0].to_bits());
                }
                let xr = reference_solve(n, k.kd(), &f.l, &a);
                let scale = xr.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (s, r) in sa.iter().zip(&xr) {
                    assert!((s[0] - r).abs() <= 1e-12 * scale, "kd {kd} n {n}");
                }
            }
        }
    }

    /// Residual and solution against faer's dense LU, and inertia against faer's dense
    /// eigenvalues, on random SPD and indefinite band matrices.
    ///
    /// Tolerances: the residual `||K x - b||_inf <= 1e-12 max_i (|K| |x| + |b|)_i` is the
    /// backward error of `LDL^T` without pivoting, `~ (2 kd + 1) eps g` with pivot growth
    /// `g <= 100` (checked; matrices above it are skipped) and `kd <= 20`: `41 x 1.1e-16 x
    /// 100 = 4.5e-13`, with a factor 2 margin. The portable kernels' solution is checked
    /// against the dispatched one (`1e-10` relative: round-off times `cond <= 1e8`). The forward error against the dense solution is
    /// bounded by `cond(K)` times the relative residual (`cond` from the eigenvalues).
    #[test]
    fn random_band_solves_and_inertia_match_dense() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let mut indefinite_checked = 0;
        for kd in [2usize, 5, 7, 8, 11, 13, 14, 20] {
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
                    let mut xp: Vec<[f64; 1]> = b.iter().map(|v| [*v]).collect();
                    k.ldlt_with::<Separate>(None)
                        .unwrap()
                        .solve_with::<1, Separate>(&mut xp);
                    for (xs, xq) in x.iter().zip(&xp) {
                        assert!((xs - xq[0]).abs() <= 1e-10 * xs.abs().max(1.0));
                    }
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

    /// The column-by-column product `mul_vec` computed before it summed rows together.
    fn column_product(k: &BandMatrix, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; k.n];
        for j in 0..k.n {
            let base = j * (k.kd + 1);
            y[j] += k.data[base] * x[j];
            for d in 1..=k.kd.min(k.n - 1 - j) {
                let a = k.data[base + d];
                y[j + d] += a * x[j];
                y[j] += a * x[j + d];
            }
        }
        y
    }

    #[test]
    fn row_product_equals_the_column_product_bit_for_bit() {
        // Sizes below, at and off multiples of the rows summed together, bands from diagonal
        // to full, below and above MUL_VEC_MIN_KD, entries and x of mixed signs and magnitudes (cancellation shows any change
        // of order), zeros and a negative zero included.
        let mut rng = Rng(11);
        for (n, kd) in [
            (1, 0),
            (3, 2),
            (4, 1),
            (5, 2),
            (8, 7),
            (40, 8),
            (37, 11),
            (100, 12),
            (61, 20),
            (300, 139),
        ] {
            let k = random_band(n, kd, false, 0.0, &mut rng);
            let mut x: Vec<f64> = (0..n)
                .map(|i| ((i as f64 * 0.37).sin() - 0.2) * 10f64.powi((i % 7) as i32 - 3))
                .collect();
            x[0] = -0.0;
            if n > 2 {
                x[2] = 0.0;
            }
            let y = k.mul_vec(&x);
            let z = column_product(&k, &x);
            for (i, (a, b)) in y.iter().zip(&z).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "n {n} kd {kd} row {i}");
            }
        }
    }

    #[test]
    fn fused_products_equal_the_separate_ones_bit_for_bit() {
        let mut rng = Rng(7);
        for (n, kd) in [(1, 0), (5, 2), (40, 8), (37, 11)] {
            let k = random_band(n, kd, false, 0.0, &mut rng);
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() - 0.2).collect();
            let (y, z) = k.mul_vec_and_abs(&x);
            assert_eq!(y, k.mul_vec(&x));
            assert_eq!(z, k.abs_mul_vec(&x));
        }
    }

    /// A factor written into reused storage (longer, shorter, or holding another factor) is
    /// bit for bit the fresh one; a reused band is zeroed.
    #[test]
    fn reused_storage_gives_the_same_factor_and_a_zero_band() {
        let mut rng = Rng(11);
        for (n, kd) in [(3, 2), (40, 8), (57, 5), (33, 6)] {
            let k = random_band(n, kd, true, 0.5, &mut rng);
            let fresh = k.ldlt().unwrap();
            let w = k.kd() + 1;
            for storage in [
                vec![7.0; 3],
                vec![-1.0; n * w + 17],
                fresh.clone().into_storage(),
            ] {
                let f = k.ldlt_reusing(Some(storage)).unwrap();
                assert_eq!(f.pivots(), fresh.pivots(), "n {n}, kd {kd}");
                assert_eq!(f.l[..n * w], fresh.l[..n * w]);
            }
            let z = BandMatrix::zeros_reusing(n, kd, Some(k.clone()));
            assert_eq!(z.data, BandMatrix::zeros(n, kd).data);
            let other = BandMatrix::zeros_reusing(n + 1, kd, Some(k));
            assert_eq!(other.n(), n + 1);
        }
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
