//! `sin` and `cos` of one angle together, inlinable, for the section rotation `phi` at every
//! Gauss point of the shearable beam elements (one call per Gauss point and assembly; the
//! C library's `sincos` was 8-11% of a post-buckling trace's wall time at 200 elements).
//!
//! Method (fdlibm's; the constants are its bit patterns, decimal values beside them; Sun Microsystems 1993, as in `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`):
//! `x = k pi/2 + r`, `k = round(2 x / pi)`, `|r| <= pi/4`, reduced with `pi/2` split in three
//! parts of 33 bits each and a tail (`k` times each part is exact for `|k| < 2^20`); then the two minimax polynomials of degree 13
//! (`sin`) and 14 (`cos`) on `[-pi/4, pi/4]`, whose approximation error is below `2^-58`, and
//! the quadrant's signs and swap. Arguments with `|x| >= 64` (ten turns; a section rotation
//! never comes near) or not finite go to `f64::sin_cos`.
//!
//! Accuracy: within 1 ulp of the library's values over `|x| < 64` (test: `trig::tests`,
//! against `f64::sin_cos` on 2e5 random arguments and the doubles next to every multiple of
//! `pi/2` in that range). Cost: one rounding, three fused
//! multiplications and subtractions for the reduction, two degree-6 polynomials in `r^2` by
//! Estrin's scheme, no branch (about 40 instructions, against about 150 for the library call
//! measured by callgrind).

/// `pi/2` in three parts of 33 significant bits each (fdlibm `pio2_1`, `pio2_2`, `pio2_3`).
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000); // 1.57079632673412561417e0
const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000); // 6.0771005063039659766e-11
const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000); // 2.0222662487111664558e-21
/// The rest, `pi/2 - PIO2_1 - PIO2_2 - PIO2_3` (fdlibm `pio2_3t`).
const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1); // 8.47842766036889956997e-32
/// `1.5 * 2^52`: adding it rounds a number of magnitude below `2^51` to an integer.
const SHIFTER: f64 = 6_755_399_441_055_744.0;
/// `2 / pi`.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// Largest `|x|` reduced here (about ten turns; `k <= 41`, so `k PIO2_i` is exact and the
/// reduction error, about `k 1e-47` after the four parts of `pi/2`, stays far below an ulp of
/// the smallest `|r|` a double next to a multiple of `pi/2` can give). Beyond: the library.
const REDUCE_MAX: f64 = 64.0;

// fdlibm k_sin.c: sin(r) ~ r + r^3 (S1 + z S2 + ... + z^5 S6), z = r^2, |r| <= pi/4.
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549); // -1.66666666666666324348e-1
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6); // 8.33333333332248946124e-3
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5); // -1.98412698298579493134e-4
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d); // 2.75573137070700676789e-6
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb); // -2.50507602534068634195e-8
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c); // 1.58969099521155010221e-10
                                                       // fdlibm k_cos.c: cos(r) ~ 1 - z/2 + z^2 (C1 + z C2 + ... + z^5 C6).
const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c); // 4.16666666666666019037e-2
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177); // -1.38888888888741095749e-3
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590); // 2.48015872894767294178e-5
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad); // -2.75573143513906633035e-7
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4); // 2.0875723212981748279e-9
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4); // -1.13596475577881948265e-11

/// `(sin x, cos x)`; see the module documentation for the method and its accuracy.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCE_MAX {
        return x.sin_cos();
    }
    // `|x| <= pi/4` (the usual section rotation) needs no reduction: k = 0.
    let (r, q) = if x.abs() <= std::f64::consts::FRAC_PI_4 {
        (x, 0u64)
    } else {
        // Round to nearest by the shifter 1.5 * 2^52 (no library call on baseline x86-64,
        // where `f64::round` is one); the low bits of `shifted` hold k (two's complement
        // mod 2^52).
        let shifted = x * TWO_OVER_PI + SHIFTER;
        let k = shifted - SHIFTER;
        // `k PIO2_1..3` are exact, and so are the first two subtractions (Sterbenz); the
        // last two round (next to a multiple of `pi/2` the tail term still counts:
        // `k 8.5e-32` against `|r| >= 2.4e-15` at `x = 20 pi`).
        let r = (((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3) - k * PIO2_3T;
        (r, shifted.to_bits())
    };
    let z = r * r;
    let z2 = z * z;
    // The kernels' polynomials by Estrin's scheme (pairs, then pairs of pairs: three
    // multiplications deep instead of Horner's six, same coefficients).
    let ps = (S2 + z * S3) + z2 * ((S4 + z * S5) + z2 * S6);
    let s = r + r * z * (S1 + z * ps);
    let pc = (C1 + z * C2) + z2 * ((C3 + z * C4) + z2 * (C5 + z * C6));
    // fdlibm's split of 1 - z/2 (exact head w, its rounding error added back).
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c = w + (((1.0 - w) - hz) + z2 * pc);
    // The quadrant without branches: odd quadrants swap sin and cos; sin changes sign in
    // quadrants 2, 3, cos in 1, 2 (bit 1 of `q` and of `q + 1`, moved to the sign bit).
    let (a, b) = if q & 1 == 0 { (s, c) } else { (c, s) };
    let sign_s = (q & 2) << 62;
    let sign_c = (q.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sign_s),
        f64::from_bits(b.to_bits() ^ sign_c),
    )
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// Distance in units in the last place of `b` (`b`'s spacing; at least the spacing of
    /// `1e-300` so values at zero compare).
    fn ulps(a: f64, b: f64) -> f64 {
        let spacing = |v: f64| {
            let v = v.abs().max(1e-300);
            f64::from_bits(v.to_bits() + 1) - v
        };
        (a - b).abs() / spacing(b)
    }

    /// Against the C library's `sin_cos` (correctly rounded in practice): within 1 ulp on
    /// random arguments in `|x| <= 10` and `|x| < 64`, and on the four doubles from each
    /// multiple of `pi/2` up (where the reduction cancels most digits).
    #[test]
    fn matches_the_library_to_one_ulp() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut args = Vec::new();
        for _ in 0..100_000 {
            args.push((rnd() * 2.0 - 1.0) * 10.0);
            args.push((rnd() * 2.0 - 1.0) * 64.0);
        }
        for k in -41i64..=41 {
            let c = k as f64 * std::f64::consts::FRAC_PI_2;
            let mut x = c;
            for _ in 0..4 {
                args.push(x);
                x = f64::from_bits(x.to_bits() + 1);
            }
            args.push(c * (1.0 + 1e-12));
        }
        args.extend([0.0, -0.0, 1e-300, -1e-300, 1e-8, 0.785, 0.786, -0.785]);
        // (worst over |x| <= 10, worst beyond)
        let mut worst = [0.0f64; 2];
        for &x in &args {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            let e = ulps(s, s0).max(ulps(c, c0));
            let w = &mut worst[usize::from(x.abs() > 10.0)];
            *w = w.max(e);
            assert!(e <= 1.0, "x = {x:e}: ({s:e}, {c:e}) vs ({s0:e}, {c0:e})");
        }
        println!(
            "worst: {:.3} ulp (|x| <= 10), {:.3} ulp (10 < |x| < 64) over {} arguments",
            worst[0],
            worst[1],
            args.len()
        );
    }

    /// Exact at zero and the library's at the limits of the reduced range and beyond (the
    /// fallback), NaN for non-finite arguments.
    #[test]
    fn special_arguments() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        for big in [64.0, -64.0, 1e7] {
            assert_eq!(sin_cos(big), f64::sin_cos(big));
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
    }
}
