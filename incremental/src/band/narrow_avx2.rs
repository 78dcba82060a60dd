//! The column loop of the banded `LDL^T` for the half-bandwidths 7 and 8 (the Hermite
//! elements' band of the unshearable laws, and the quadratic Timoshenko element's: 3 unknowns
//! per node, two elements' coupling) in explicit AVX2 + FMA.
//!
//! The same algorithm, the same operations on every entry in the same order, as
//! `factor_fixed::<KD, 2 KD, Fused>` (the compiler's version of the loop, bit for bit up to
//! the sign of zero entries; `tests::avx2_column_kernels_are_the_portable_loop_bit_for_bit`).
//! What differs is what the compiler did not do:
//! - The multiplier column `c = D_j L_{., j}` (rows `j + 1 ..= j + 8`) lives in two 4-lane
//!   registers, and its windows shifted by `s = 1 ..= 7` rows, which the update of column
//!   `j + 1 + s` multiplies, are built from them by six in-register shuffles per column
//!   (`permute2f128` / `shuffle_pd`), where the compiled loop stored `c` on the stack and
//!   reloaded it at every offset (loads that straddle two earlier stores, which the CPU cannot
//!   forward).
//! - Windows whose upper half is the zero padding past row `j + 8` (columns `j + 5 ..= j + 8`)
//!   update only their lower 4 entries: the upper 4 would receive `x - 0 L = x`.
//!
//! Cost per column (`KD = 8`): two 4-lane divisions, 14 fused multiply-adds (8 of them 4-lane updates in
//! memory), 8 loads and 8 stores of the trailing columns, the maxima of the entering column.

use super::{check_pivot, fixed_finish, fixed_start, raise_maxima, BandError};
use std::arch::x86_64::{
    __m256d, _mm256_blend_pd, _mm256_cvtsd_f64, _mm256_div_pd, _mm256_fnmadd_pd, _mm256_loadu_pd,
    _mm256_permute2f128_pd, _mm256_permute4x64_pd, _mm256_set1_pd, _mm256_setzero_pd,
    _mm256_shuffle_pd, _mm256_storeu_pd,
};

/// Lane `L` of `v` in all four lanes (`L` = `0x00`, `0x55`, `0xAA`, `0xFF` for lanes 0-3).
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn splat<const L: i32>(v: __m256d) -> __m256d {
    _mm256_permute4x64_pd::<L>(v)
}

/// `col[4 k .. 4 k + 4] -= win[k] v` for `k < regs`: the update of a trailing column in
/// memory by its window of the multiplier column (the wide kernels, `kd11_avx2` and
/// `kd14_avx2`).
///
/// # Safety
/// The CPU must have AVX2 and FMA; `col` is valid for reads and writes of `4 regs` entries,
/// `regs <= win.len()`.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn update_in_memory(col: *mut f64, win: &[__m256d], v: __m256d, regs: usize) {
    for (k, wk) in win[..regs].iter().enumerate() {
        // SAFETY: inside the `4 regs` entries of `col` (the caller's contract).
        unsafe {
            let p = col.add(4 * k);
            _mm256_storeu_pd(p, _mm256_fnmadd_pd(*wk, v, _mm256_loadu_pd(p)));
        }
    }
}

/// Columns `cols` and `cols + 1` (of `w` entries each) of the factor `l` as the portable
/// loop leaves them when the explicit loops end: each column's diagonal and its entries from
/// offset 1 in 4-lane registers (`c.0`, `c.1`; `nx.0`, `nx.1`). Registers that reach past
/// their column (its padding) are overwritten by the next column's entries or cut off.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn store_last_two(
    l: &mut [f64],
    cols: usize,
    w: usize,
    c: (f64, &[__m256d]),
    nx: (f64, &[__m256d]),
) {
    // Two columns of at most 15 entries, and one register past the second.
    let mut tail = [0.0f64; 34];
    assert!(2 * w + 4 <= tail.len() && 4 * c.1.len().max(nx.1.len()) <= w + 3);
    for (at, (d, regs)) in [(0, c), (w, nx)] {
        tail[at] = d;
        for (k, r) in regs.iter().enumerate() {
            // SAFETY: the store ends at `at + 4 k + 4 <= w + 4 regs <= 2 w + 3 < tail.len()`
            // (asserted).
            unsafe { _mm256_storeu_pd(tail.as_mut_ptr().add(at + 1 + 4 * k), *r) };
        }
    }
    l[cols * w..(cols + 2) * w].copy_from_slice(&tail[..2 * w]);
}

/// `v` with lane 3 zeroed where `KD = 7` (the multiplier column's padding past row
/// `j + 7`); `v` itself where `KD = 8`.
#[inline]
#[target_feature(enable = "avx2")]
fn padded<const KD: usize>(v: __m256d) -> __m256d {
    if KD == 7 {
        _mm256_blend_pd::<0b1000>(v, _mm256_setzero_pd())
    } else {
        v
    }
}

/// `factor_fixed::<KD, 2 KD, Fused>` for `KD = 7` or `8` (see there for the contract: the
/// band `src`, `n` columns, the pivot growth raised in `max_ratio`, the factor in
/// `storage`'s vector; `None` when `n < KD + 2`). For `KD = 7` (the Hermite elements' band)
/// the multiplier column's eighth lane is the zero padding, column `j + 8` does not exist,
/// and the stores of `L_{., j}` write a zero over column `j + 1`'s diagonal, which the next
/// step overwrites with `D_{j+1}` (column `j + 1` is carried in registers).
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::type_complexity)]
pub(super) unsafe fn factor<const KD: usize>(
    src: &[f64],
    n: usize,
    max_ratio: &mut f64,
    storage: &mut Option<Vec<f64>>,
) -> Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError> {
    const { assert!(KD == 7 || KD == 8) };
    let w = KD + 1;
    if n < KD + 2 {
        return Ok(None);
    }
    assert_eq!(src.len(), n * w, "band storage");
    let cols = n - KD - 1;
    let (mut l, mut m) = fixed_start::<KD>(src, n, storage);
    let lp = l.as_mut_ptr();
    // SAFETY (all `unsafe` blocks): `l.len() = n w` (asserted on `src`), and every access is
    // inside it: the farthest is entry 3 of column `j + KD` at the last step
    // `j = n - KD - 2`, offset `(n - 2) w + 3`.
    let z = _mm256_setzero_pd();
    let mut dj = l[0];
    // c = D_j L_{., j}: rows j+1..=j+4 and j+5..=j+8.
    let (mut ca, mut cb) = unsafe {
        (
            _mm256_loadu_pd(lp.add(1)),
            padded::<KD>(_mm256_loadu_pd(lp.add(5))),
        )
    };
    // Column j + 1 (offsets 0, 1..=4, 5..=8), in registers.
    let mut nx0 = l[w];
    let (mut nx1, mut nx2) = unsafe {
        (
            _mm256_loadu_pd(lp.add(w + 1)),
            _mm256_loadu_pd(lp.add(w + 5)),
        )
    };
    for j in 0..cols {
        check_pivot(j, n, dj)?;
        let base = unsafe { lp.add(j * w) };
        let vd = _mm256_set1_pd(dj);
        let la = _mm256_div_pd(ca, vd);
        let lb = _mm256_div_pd(cb, vd);
        unsafe {
            *base = dj;
            _mm256_storeu_pd(base.add(1), la);
            _mm256_storeu_pd(base.add(5), lb);
        }
        // The windows c[s..s + 4] (zero past row j + KD).
        let c2 = _mm256_permute2f128_pd::<0x21>(ca, cb);
        let c6 = _mm256_permute2f128_pd::<0x21>(cb, z);
        let c1 = _mm256_shuffle_pd::<0b0101>(ca, c2);
        let c5 = _mm256_shuffle_pd::<0b0101>(cb, c6);
        let c3 = _mm256_shuffle_pd::<0b0101>(c2, cb);
        let c7 = _mm256_shuffle_pd::<0b0101>(c6, z);
        // Column j + 1, in registers: D_{j+1} on the pivot chain.
        let l0 = _mm256_cvtsd_f64(la);
        let dn = (-_mm256_cvtsd_f64(ca)).mul_add(l0, nx0);
        let v0 = _mm256_set1_pd(l0);
        let cna = _mm256_fnmadd_pd(c1, v0, nx1);
        let cnb = _mm256_fnmadd_pd(c5, v0, nx2);
        // Column j + 2 from memory into registers (the next step's column j + 1), read at
        // offsets 1..=8 so that it needs no shift: its entries r take c[r + 1].
        let v1 = splat::<0x55>(la);
        let col2 = unsafe { base.add(2 * w) };
        let nn0 = (-_mm256_cvtsd_f64(c1)).mul_add(_mm256_cvtsd_f64(v1), unsafe { *col2 });
        let (nn1, nn2) = unsafe {
            (
                _mm256_fnmadd_pd(c2, v1, _mm256_loadu_pd(col2.add(1))),
                _mm256_fnmadd_pd(c6, v1, _mm256_loadu_pd(col2.add(5))),
            )
        };
        // Columns j + 3 ..= j + KD in memory: column j + d takes c[d - 1 ..] and L_{j+d, j}.
        unsafe {
            update_in_memory(base.add(3 * w), &[c2, c6], splat::<0xAA>(la), 2);
            update_in_memory(base.add(4 * w), &[c3, c7], splat::<0xFF>(la), 2);
            update_in_memory(base.add(5 * w), &[cb], splat::<0x00>(lb), 1);
            update_in_memory(base.add(6 * w), &[c5], splat::<0x55>(lb), 1);
            update_in_memory(base.add(7 * w), &[c6], splat::<0xAA>(lb), 1);
            if KD == 8 {
                update_in_memory(base.add(8 * w), &[c7], splat::<0xFF>(lb), 1);
            }
        }
        dj = dn;
        (ca, cb) = (cna, padded::<KD>(cnb));
        (nx0, nx1, nx2) = (nn0, nn1, nn2);
        raise_maxima::<KD>(src, &mut m, j + KD + 1);
    }
    store_last_two(&mut l, cols, w, (dj, &[ca, cb]), (nx0, &[nx1, nx2]));
    Ok(Some(fixed_finish::<KD>(l, m, n, cols, max_ratio)))
}
