//! The column loop of the banded `LDL^T` for the half-bandwidth 14 (the quartic Timoshenko
//! element's band) in explicit AVX2 + FMA: [`super::kd11_avx2`]'s loop with a fourth register
//! per column.
//!
//! The same algorithm, the same operations on every entry in the same order, as
//! `factor_fixed::<14, 28, Fused>` (bit for bit up to the sign of zero entries;
//! `tests::avx2_column_kernels_are_the_portable_loop_bit_for_bit` covers kd 14 too).
//! Step `j` with `c = D_j L_{., j}` (rows `j + 1 ..= j + 14` in four 4-lane registers, lanes 14
//! and 15 zero):
//! - `L_{., j} = c / D_j`: four 4-lane divisions; the fourth register's store keeps to its
//!   two lanes inside column `j` (the other two are column `j + 1`'s first entries).
//! - The windows `c[s ..]`, `s = 1 ..= 13`: four lane rotations across register pairs and
//!   eight in-register shuffles give every shift.
//! - Column `j + 1` in registers (its diagonal, and offsets `1 ..= 14`), column `j + 2` read
//!   at offsets `1 ..= 16` into registers (the lanes past its band, column `j + 3`'s first
//!   entries, zeroed), columns `j + 3 ..= j + 14` in memory, only the registers whose window
//!   is not all zero, as in [`super::kd11_avx2`].
//!
//! Cost per column: four 4-lane divisions, 32 4-lane and 2 scalar fused multiply-adds (24 of
//! them updates in memory), 28 loads and 24 stores of the trailing columns, 12 shuffles, the
//! maxima of the entering column.

use super::narrow_avx2::{splat, store_last_two, update_in_memory};
use super::{check_pivot, fixed_finish, fixed_start, raise_maxima, BandError};
use std::arch::x86_64::{
    __m256d, _mm256_blend_pd, _mm256_castpd256_pd128, _mm256_cvtsd_f64, _mm256_div_pd,
    _mm256_fnmadd_pd, _mm256_loadu_pd, _mm256_permute2f128_pd, _mm256_set1_pd, _mm256_setzero_pd,
    _mm256_shuffle_pd, _mm256_storeu_pd, _mm_storeu_pd,
};

const KD: usize = 14;

/// `v` with lanes 2 and 3 zeroed (the padding past row `j + 14`).
#[inline]
#[target_feature(enable = "avx2")]
fn padded(v: __m256d) -> __m256d {
    _mm256_blend_pd::<0b1100>(v, _mm256_setzero_pd())
}

/// The windows `c[s .. s + 16]` of `c = (a, b, e, f)` (zero past lane 13) for
/// `s = 0 ..= 13`, each as four registers: `w[s][k]` holds lanes `4 k + s ..= 4 k + s + 3`.
#[inline]
#[target_feature(enable = "avx2")]
fn windows(a: __m256d, b: __m256d, e: __m256d, f: __m256d) -> [[__m256d; 4]; 14] {
    let z = _mm256_setzero_pd();
    // m_q: lanes 4 q + 2 ..= 4 q + 5; o1_q: 4 q + 1 ..; o3_q: 4 q + 3 ...
    let (m0, m1, m2, m3) = (
        _mm256_permute2f128_pd::<0x21>(a, b),
        _mm256_permute2f128_pd::<0x21>(b, e),
        _mm256_permute2f128_pd::<0x21>(e, f),
        _mm256_permute2f128_pd::<0x21>(f, z),
    );
    let (o1_0, o1_1, o1_2, o1_3) = (
        _mm256_shuffle_pd::<0b0101>(a, m0),
        _mm256_shuffle_pd::<0b0101>(b, m1),
        _mm256_shuffle_pd::<0b0101>(e, m2),
        _mm256_shuffle_pd::<0b0101>(f, m3),
    );
    let (o3_0, o3_1, o3_2, o3_3) = (
        _mm256_shuffle_pd::<0b0101>(m0, b),
        _mm256_shuffle_pd::<0b0101>(m1, e),
        _mm256_shuffle_pd::<0b0101>(m2, f),
        _mm256_shuffle_pd::<0b0101>(m3, z),
    );
    // Shift s = 4 q + t, register k: lanes from 4 (q + k) + t (zero past lane 13).
    [
        [a, b, e, f],
        [o1_0, o1_1, o1_2, o1_3],
        [m0, m1, m2, m3],
        [o3_0, o3_1, o3_2, o3_3],
        [b, e, f, z],
        [o1_1, o1_2, o1_3, z],
        [m1, m2, m3, z],
        [o3_1, o3_2, o3_3, z],
        [e, f, z, z],
        [o1_2, o1_3, z, z],
        [m2, m3, z, z],
        [o3_2, o3_3, z, z],
        [f, z, z, z],
        [o1_3, z, z, z],
    ]
}

/// `factor_fixed::<14, 28, Fused>` (see there for the contract: the band `src`, `n` columns,
/// the pivot growth raised in `max_ratio`, the factor in `storage`'s vector; `None` when
/// `n < 16`).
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
    // inside it: the farthest are the entries read from column j + 2 up to offset 16, i.e.
    // `(j + 3) w + 1`, and the last register of column j + 3 (offsets 8..=11), at the last
    // step `j = n - 16`: `(n - 13) w + 1 < n w`; at the start, columns 0 and 1 up to offset
    // 16 of column 1, `2 w + 1 < 16 w <= n w`.
    let mut dj = l[0];
    // c = D_j L_{., j}: rows j+1..=j+4, ..=j+8, ..=j+12, j+13..=j+14 (lanes 2, 3 zero).
    let (mut ca, mut cb, mut cc, mut cd) = unsafe {
        (
            _mm256_loadu_pd(lp.add(1)),
            _mm256_loadu_pd(lp.add(5)),
            _mm256_loadu_pd(lp.add(9)),
            padded(_mm256_loadu_pd(lp.add(13))),
        )
    };
    // Column j + 1: its diagonal and offsets 1..=14 (lanes 2, 3 of the fourth register zero).
    let mut nx0 = l[w];
    let (mut nx1, mut nx2, mut nx3, mut nx4) = unsafe {
        (
            _mm256_loadu_pd(lp.add(w + 1)),
            _mm256_loadu_pd(lp.add(w + 5)),
            _mm256_loadu_pd(lp.add(w + 9)),
            padded(_mm256_loadu_pd(lp.add(w + 13))),
        )
    };
    for j in 0..cols {
        check_pivot(j, n, dj)?;
        let base = unsafe { lp.add(j * w) };
        let vd = _mm256_set1_pd(dj);
        let la = _mm256_div_pd(ca, vd);
        let lb = _mm256_div_pd(cb, vd);
        let lc = _mm256_div_pd(cc, vd);
        let ld = _mm256_div_pd(cd, vd);
        unsafe {
            *base = dj;
            _mm256_storeu_pd(base.add(1), la);
            _mm256_storeu_pd(base.add(5), lb);
            _mm256_storeu_pd(base.add(9), lc);
            _mm_storeu_pd(base.add(13), _mm256_castpd256_pd128(ld));
        }
        let win = windows(ca, cb, cc, cd);
        // Column j + 1, in registers: D_{j+1} on the pivot chain, and the next multiplier
        // column (its entries r take c[r]).
        let l0 = _mm256_cvtsd_f64(la);
        let dn = (-_mm256_cvtsd_f64(ca)).mul_add(l0, nx0);
        let v0 = _mm256_set1_pd(l0);
        let cn = [
            _mm256_fnmadd_pd(win[1][0], v0, nx1),
            _mm256_fnmadd_pd(win[1][1], v0, nx2),
            _mm256_fnmadd_pd(win[1][2], v0, nx3),
            _mm256_fnmadd_pd(win[1][3], v0, nx4),
        ];
        // Column j + 2 from memory into registers at offsets 1..=16 (its entries r take
        // c[r + 1]); the lanes past its band, column j + 3's first two entries, zeroed.
        let v1 = splat::<0x55>(la);
        let col2 = unsafe { base.add(2 * w) };
        let nn0 = (-_mm256_cvtsd_f64(win[1][0])).mul_add(_mm256_cvtsd_f64(v1), unsafe { *col2 });
        let (nn1, nn2, nn3, nn4) = unsafe {
            (
                _mm256_fnmadd_pd(win[2][0], v1, _mm256_loadu_pd(col2.add(1))),
                _mm256_fnmadd_pd(win[2][1], v1, _mm256_loadu_pd(col2.add(5))),
                _mm256_fnmadd_pd(win[2][2], v1, _mm256_loadu_pd(col2.add(9))),
                padded(_mm256_fnmadd_pd(
                    win[2][3],
                    v1,
                    _mm256_loadu_pd(col2.add(13)),
                )),
            )
        };
        // Columns j + 3 ..= j + 14 in memory: column j + d takes c[d - 1 ..] and L_{j+d, j},
        // in the registers whose window is not all zero (`(14 - d) / 4 + 1` of them).
        unsafe {
            update_in_memory(base.add(3 * w), &win[2], splat::<0xAA>(la), 3);
            update_in_memory(base.add(4 * w), &win[3], splat::<0xFF>(la), 3);
            update_in_memory(base.add(5 * w), &win[4], splat::<0x00>(lb), 3);
            update_in_memory(base.add(6 * w), &win[5], splat::<0x55>(lb), 3);
            update_in_memory(base.add(7 * w), &win[6], splat::<0xAA>(lb), 2);
            update_in_memory(base.add(8 * w), &win[7], splat::<0xFF>(lb), 2);
            update_in_memory(base.add(9 * w), &win[8], splat::<0x00>(lc), 2);
            update_in_memory(base.add(10 * w), &win[9], splat::<0x55>(lc), 2);
            update_in_memory(base.add(11 * w), &win[10], splat::<0xAA>(lc), 1);
            update_in_memory(base.add(12 * w), &win[11], splat::<0xFF>(lc), 1);
            update_in_memory(base.add(13 * w), &win[12], splat::<0x00>(ld), 1);
            update_in_memory(base.add(14 * w), &win[13], splat::<0x55>(ld), 1);
        }
        dj = dn;
        (ca, cb, cc, cd) = (cn[0], cn[1], cn[2], padded(cn[3]));
        (nx0, nx1, nx2, nx3, nx4) = (nn0, nn1, nn2, nn3, nn4);
        raise_maxima::<KD>(src, &mut m, j + KD + 1);
    }
    store_last_two(
        &mut l,
        cols,
        w,
        (dj, &[ca, cb, cc, cd]),
        (nx0, &[nx1, nx2, nx3, nx4]),
    );
    Ok(Some(fixed_finish::<KD>(l, m, n, cols, max_ratio)))
}
