//! The column loop of the banded `LDL^T` for the half-bandwidth 11 (the cubic Timoshenko
//! element's band: 3 unknowns per node, 3 nodes per element past the shared one) in explicit
//! AVX2 + FMA: [`super::narrow_avx2`]'s scheme with a third register per column.
//!
//! The same algorithm, the same operations on every entry in the same order, as
//! `factor_fixed::<11, 22, Fused>` (bit for bit up to the sign of zero entries;
//! `tests::avx2_column_kernels_are_the_portable_loop_bit_for_bit`). Step `j` with
//! `c = D_j L_{., j}` (rows `j + 1 ..= j + 11` in three 4-lane registers, lane 11 zero):
//! - `L_{., j} = c / D_j`: three 4-lane divisions; the store of its twelfth lane writes a
//!   zero over column `j + 1`'s diagonal, which the next step overwrites with `D_{j+1}`
//!   (column `j + 1` is carried in registers).
//! - The windows `c[s ..]`, `s = 1 ..= 10`, that column `j + 1 + s` takes: three lane
//!   rotations across register pairs (`permute2f128`) and six in-register shuffles
//!   (`shuffle_pd`) give every shift.
//! - Column `j + 1` in registers (its diagonal, and offsets `1 ..= 11`): `D_{j+1}` and the
//!   next multiplier column. Column `j + 2` is read at offsets `1 ..= 12` into registers
//!   (the twelfth lane, the next column's diagonal, zeroed).
//! - Columns `j + d`, `d = 3 ..= 11`, in memory: only the registers whose window is not all
//!   zero (offsets `0 ..= 11` for `d = 3`, `0 ..= 7` for `d = 4 ..= 7`, `0 ..= 3` beyond);
//!   the rest would receive `x - 0 L = x`.
//!
//! Cost per column: three 4-lane divisions, 21 4-lane and 2 scalar fused multiply-adds (15
//! of them updates in memory), 18 loads and 15 stores of the trailing columns, 9 shuffles,
//! the maxima of the entering column.

use super::narrow_avx2::{splat, store_last_two, update_in_memory};
use super::{check_pivot, fixed_finish, fixed_start, raise_maxima, BandError};
use std::arch::x86_64::{
    __m256d, _mm256_blend_pd, _mm256_cvtsd_f64, _mm256_div_pd, _mm256_fnmadd_pd, _mm256_loadu_pd,
    _mm256_permute2f128_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_shuffle_pd, _mm256_storeu_pd,
};

const KD: usize = 11;

/// `v` with lane 3 zeroed (the padding past row `j + 11`).
#[inline]
#[target_feature(enable = "avx2")]
fn padded(v: __m256d) -> __m256d {
    _mm256_blend_pd::<0b1000>(v, _mm256_setzero_pd())
}

/// The windows `c[s .. s + 12]` of `c = (a, b, e)` (zero past lane 11) for `s = 0 ..= 10`,
/// each as three registers: `w[s][k]` holds lanes `4 k + s ..= 4 k + s + 3`.
#[inline]
#[target_feature(enable = "avx2")]
fn windows(a: __m256d, b: __m256d, e: __m256d) -> [[__m256d; 3]; 11] {
    let z = _mm256_setzero_pd();
    // m_q: lanes 4 q + 2 ..= 4 q + 5; o1_q: 4 q + 1 ..; o3_q: 4 q + 3 ...
    let (m0, m1, m2) = (
        _mm256_permute2f128_pd::<0x21>(a, b),
        _mm256_permute2f128_pd::<0x21>(b, e),
        _mm256_permute2f128_pd::<0x21>(e, z),
    );
    let (o1_0, o1_1, o1_2) = (
        _mm256_shuffle_pd::<0b0101>(a, m0),
        _mm256_shuffle_pd::<0b0101>(b, m1),
        _mm256_shuffle_pd::<0b0101>(e, m2),
    );
    let (o3_0, o3_1, o3_2) = (
        _mm256_shuffle_pd::<0b0101>(m0, b),
        _mm256_shuffle_pd::<0b0101>(m1, e),
        _mm256_shuffle_pd::<0b0101>(m2, z),
    );
    // Shift s = 4 q + t, register k: lanes from 4 (q + k) + t (zero past lane 11).
    [
        [a, b, e],
        [o1_0, o1_1, o1_2],
        [m0, m1, m2],
        [o3_0, o3_1, o3_2],
        [b, e, z],
        [o1_1, o1_2, z],
        [m1, m2, z],
        [o3_1, o3_2, z],
        [e, z, z],
        [o1_2, z, z],
        [m2, z, z],
    ]
}

/// `factor_fixed::<11, 22, Fused>` (see there for the contract: the band `src`, `n` columns,
/// the pivot growth raised in `max_ratio`, the factor in `storage`'s vector; `None` when
/// `n < 13`).
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::type_complexity)]
pub(super) unsafe fn factor(
    src: &[f64],
    n: usize,
    max_ratio: &mut f64,
    storage: &mut Option<Vec<f64>>,
) -> Result<Option<(Vec<f64>, Vec<f64>, usize)>, BandError> {
    let w = KD + 1;
    if n < KD + 2 {
        return Ok(None);
    }
    assert_eq!(src.len(), n * w, "band storage");
    let cols = n - KD - 1;
    let (mut l, mut m) = fixed_start::<KD>(src, n, storage);
    let lp = l.as_mut_ptr();
    // SAFETY (all `unsafe` blocks): `l.len() = n w` (asserted on `src`), and every access is
    // inside it: the farthest is the twelfth entry read from column j + 2 at offset 12, i.e.
    // `(j + 3) w`, and the last entry of column j + 3, `(j + 3) w + 11`, at the last step
    // `j = n - 13`: `(n - 10) w + 11 < n w`.
    let mut dj = l[0];
    // c = D_j L_{., j}: rows j+1..=j+4, j+5..=j+8, j+9..=j+11 (lane 3 zero).
    let (mut ca, mut cb, mut cc) = unsafe {
        (
            _mm256_loadu_pd(lp.add(1)),
            _mm256_loadu_pd(lp.add(5)),
            padded(_mm256_loadu_pd(lp.add(9))),
        )
    };
    // Column j + 1: its diagonal and offsets 1..=11 (lane 3 of the third register zero).
    let mut nx0 = l[w];
    let (mut nx1, mut nx2, mut nx3) = unsafe {
        (
            _mm256_loadu_pd(lp.add(w + 1)),
            _mm256_loadu_pd(lp.add(w + 5)),
            padded(_mm256_loadu_pd(lp.add(w + 9))),
        )
    };
    for j in 0..cols {
        check_pivot(j, n, dj)?;
        let base = unsafe { lp.add(j * w) };
        let vd = _mm256_set1_pd(dj);
        let la = _mm256_div_pd(ca, vd);
        let lb = _mm256_div_pd(cb, vd);
        let lc = _mm256_div_pd(cc, vd);
        unsafe {
            *base = dj;
            _mm256_storeu_pd(base.add(1), la);
            _mm256_storeu_pd(base.add(5), lb);
            _mm256_storeu_pd(base.add(9), lc);
        }
        let win = windows(ca, cb, cc);
        // Column j + 1, in registers: D_{j+1} on the pivot chain, and the next multiplier
        // column (its entries r take c[r]).
        let l0 = _mm256_cvtsd_f64(la);
        let dn = (-_mm256_cvtsd_f64(ca)).mul_add(l0, nx0);
        let v0 = _mm256_set1_pd(l0);
        let cn = [
            _mm256_fnmadd_pd(win[1][0], v0, nx1),
            _mm256_fnmadd_pd(win[1][1], v0, nx2),
            _mm256_fnmadd_pd(win[1][2], v0, nx3),
        ];
        // Column j + 2 from memory into registers at offsets 1..=12 (its entries r take
        // c[r + 1]); the twelfth lane, column j + 3's diagonal, zeroed.
        let v1 = splat::<0x55>(la);
        let col2 = unsafe { base.add(2 * w) };
        let nn0 = (-_mm256_cvtsd_f64(win[1][0])).mul_add(_mm256_cvtsd_f64(v1), unsafe { *col2 });
        let (nn1, nn2, nn3) = unsafe {
            (
                _mm256_fnmadd_pd(win[2][0], v1, _mm256_loadu_pd(col2.add(1))),
                _mm256_fnmadd_pd(win[2][1], v1, _mm256_loadu_pd(col2.add(5))),
                padded(_mm256_fnmadd_pd(
                    win[2][2],
                    v1,
                    _mm256_loadu_pd(col2.add(9)),
                )),
            )
        };
        // Columns j + 3 ..= j + 11 in memory: column j + d takes c[d - 1 ..] and L_{j+d, j},
        // in the registers whose window is not all zero.
        unsafe {
            update_in_memory(base.add(3 * w), &win[2], splat::<0xAA>(la), 3);
            update_in_memory(base.add(4 * w), &win[3], splat::<0xFF>(la), 2);
            update_in_memory(base.add(5 * w), &win[4], splat::<0x00>(lb), 2);
            update_in_memory(base.add(6 * w), &win[5], splat::<0x55>(lb), 2);
            update_in_memory(base.add(7 * w), &win[6], splat::<0xAA>(lb), 2);
            update_in_memory(base.add(8 * w), &win[7], splat::<0xFF>(lb), 1);
            update_in_memory(base.add(9 * w), &win[8], splat::<0x00>(lc), 1);
            update_in_memory(base.add(10 * w), &win[9], splat::<0x55>(lc), 1);
            update_in_memory(base.add(11 * w), &win[10], splat::<0xAA>(lc), 1);
        }
        dj = dn;
        (ca, cb, cc) = (cn[0], cn[1], padded(cn[2]));
        (nx0, nx1, nx2, nx3) = (nn0, nn1, nn2, nn3);
        raise_maxima::<KD>(src, &mut m, j + KD + 1);
    }
    store_last_two(
        &mut l,
        cols,
        w,
        (dj, &[ca, cb, cc]),
        (nx0, &[nx1, nx2, nx3]),
    );
    Ok(Some(fixed_finish::<KD>(l, m, n, cols, max_ratio)))
}
