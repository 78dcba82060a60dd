//! Strain maps of the two element families, with first and second derivatives.
//!
//! Coordinates are nondimensional: `X^ = X / L in [0, 1]`, displacements `u = (x - X)/L`,
//! `v = y / L`; a prime is `d/dX^`; `s = L / H` is the slenderness. Spec Sec. 3:
//!
//! - **Timoshenko** (`q = (u', v', phi, phi')`):
//!   `a - 1 = u' cos(phi) - 2 sin^2(phi/2) + v' sin(phi)` (cancellation-free form of
//!   `x' cos(phi) + y' sin(phi) - 1`), `gamma = -(1 + u') sin(phi) + v' cos(phi)`,
//!   `kappa H = phi' / s`. Derivatives: `d a = e_n . d x0' + gamma d phi`,
//!   `d gamma = e_phi . d x0' - a d phi`; Hessians as in theory Sec. 3.
//! - **Euler-Bernoulli** (`q = (u', v', u'', v'')`, `phi = theta = atan2(y', x')`):
//!   `a = lambda = |x0'|`, `gamma = 0`, `kappa H = (x' y'' - y' x'') / (lambda^2 s)`.

use nalgebra::{Matrix3, SMatrix, Vector4};
use softbeam_model::{Forces, Strain};

/// 3x4 Jacobian `d(a, gamma, kappa) / dq`.
pub type Jac = SMatrix<f64, 3, 4>;
/// 4x4 Hessian of one strain component.
pub type Hess = SMatrix<f64, 4, 4>;

/// A strain and its first and second derivatives w.r.t. the 4 local kinematic variables `q`.
#[derive(Debug, Clone)]
pub struct StrainPoint {
    /// The strain `(a - 1, gamma, kappa H)`.
    pub strain: Strain,
    /// `d strain / dq`.
    pub jac: Jac,
    /// `d^2 strain_i / dq^2`, `i = a, gamma, kappa`.
    pub hess: [Hess; 3],
}

/// `1 - cos(phi) = 2 sin^2(phi / 2)` without cancellation and without a second transcendental:
/// `sin^2(phi) / (1 + cos(phi))` where `cos(phi) > 0`, else `1 - cos(phi)` (no cancellation
/// either way; a few ulps).
#[inline(always)]
fn versine(sp: f64, cp: f64) -> f64 {
    if cp > 0.0 {
        sp * sp / (1.0 + cp)
    } else {
        1.0 - cp
    }
}

/// The Timoshenko strain at one point with the trigonometric values its derivatives need: the
/// fast path of the assembly (no 4x4 Hessian matrices are formed).
///
/// `J = d(a, gamma, kappa)/dq` has the rows `(cos, sin, gamma, 0)`, `(-sin, cos, -a, 0)` and
/// `(0, 0, 0, 1/s)`; the only non-zero second derivatives are
/// `a_{,u'phi} = -sin`, `a_{,v'phi} = cos`, `a_{,phi phi} = -a` and
/// `gamma_{,u'phi} = -cos`, `gamma_{,v'phi} = -sin`, `gamma_{,phi phi} = -gamma`.
#[derive(Debug, Clone, Copy)]
pub struct TimoshenkoPoint {
    /// The strain `(a - 1, gamma, kappa H)`.
    pub strain: Strain,
    /// `sin(phi)`.
    pub sin: f64,
    /// `cos(phi)`.
    pub cos: f64,
    /// `1 / s`.
    pub inv_s: f64,
}

impl TimoshenkoPoint {
    /// The strain at `q = (u', v', phi, phi')`: one `sin_cos`, one division by `1 + cos`.
    #[inline(always)]
    pub fn new(q: [f64; 4], s: f64) -> Self {
        let [du, dv, phi, dphi] = q;
        let (sp, cp) = crate::trig::sin_cos(phi);
        let ext = du * cp - versine(sp, cp) + dv * sp;
        let gamma = -(1.0 + du) * sp + dv * cp;
        Self {
            strain: Strain::new(ext, gamma, dphi / s),
            sin: sp,
            cos: cp,
            inv_s: 1.0 / s,
        }
    }

    /// `J^T f`: the generalised force conjugate to `q` (8 flops).
    #[inline(always)]
    pub fn gradient(&self, f: &Forces) -> [f64; 4] {
        let (sp, cp) = (self.sin, self.cos);
        let a = 1.0 + self.strain.ext;
        [
            cp * f.n - sp * f.s,
            sp * f.n + cp * f.s,
            self.strain.gamma * f.n - a * f.s,
            self.inv_s * f.m,
        ]
    }

    /// The lower triangle of `H = J^T C J + N_n d^2a/dq^2 + N_s d^2gamma/dq^2` (symmetric
    /// 4x4), packed by rows: `[H00, H10, H11, H20, H21, H22, H30, H31, H32, H33]`. About 40
    /// flops (the curvature is linear in `q`).
    #[inline(always)]
    pub fn hessian_lower(&self, f: &Forces, c: &Matrix3<f64>) -> [f64; 10] {
        let (sp, cp) = (self.sin, self.cos);
        let a = 1.0 + self.strain.ext;
        let gamma = self.strain.gamma;
        let is = self.inv_s;
        let (c00, c01, c02) = (c[(0, 0)], c[(0, 1)], c[(0, 2)]);
        let (c11, c12, c22) = (c[(1, 1)], c[(1, 2)], c[(2, 2)]);
        // Columns 0..3 of the a- and gamma-rows of J: t = (cos, sin, gamma), g = (-sin, cos, -a);
        // (C J)_a = c00 t + c01 g, (C J)_gamma = c01 t + c11 g.
        let (t0, t1, t2) = (cp, sp, gamma);
        let (g0, g1, g2) = (-sp, cp, -a);
        let (a0, a1, a2) = (
            c00 * t0 + c01 * g0,
            c00 * t1 + c01 * g1,
            c00 * t2 + c01 * g2,
        );
        let (b0, b1, b2) = (
            c01 * t0 + c11 * g0,
            c01 * t1 + c11 * g1,
            c01 * t2 + c11 * g2,
        );
        [
            t0 * a0 + g0 * b0,
            t1 * a0 + g1 * b0,
            t1 * a1 + g1 * b1,
            t2 * a0 + g2 * b0 - f.n * sp - f.s * cp,
            t2 * a1 + g2 * b1 + f.n * cp - f.s * sp,
            t2 * a2 + g2 * b2 - f.n * a - f.s * gamma,
            is * (c02 * t0 + c12 * g0),
            is * (c02 * t1 + c12 * g1),
            is * (c02 * t2 + c12 * g2),
            is * is * c22,
        ]
    }

    /// `H` of [`TimoshenkoPoint::hessian_lower`] as a full symmetric matrix.
    pub fn hessian(&self, f: &Forces, c: &Matrix3<f64>) -> [[f64; 4]; 4] {
        const PACKED: [(usize, usize); 10] = [
            (0, 0),
            (1, 0),
            (1, 1),
            (2, 0),
            (2, 1),
            (2, 2),
            (3, 0),
            (3, 1),
            (3, 2),
            (3, 3),
        ];
        let mut h = [[0.0; 4]; 4];
        for (&(i, j), v) in PACKED.iter().zip(self.hessian_lower(f, c)) {
            h[i][j] = v;
            h[j][i] = v;
        }
        h
    }
}

/// Timoshenko kinematics at `q = (u', v', phi, phi')`.
pub fn timoshenko(q: &Vector4<f64>, s: f64) -> StrainPoint {
    let pt = TimoshenkoPoint::new([q[0], q[1], q[2], q[3]], s);
    let (sp, cp) = (pt.sin, pt.cos);
    let ext = pt.strain.ext;
    let a = 1.0 + ext;
    let gamma = pt.strain.gamma;
    let kappa = pt.strain.kappa;
    let jac = Jac::new(
        cp,
        sp,
        gamma,
        0.0, // d a
        -sp,
        cp,
        -a,
        0.0, // d gamma
        0.0,
        0.0,
        0.0,
        1.0 / s, // d kappa
    );
    let mut ha = Hess::zeros();
    ha[(0, 2)] = -sp;
    ha[(2, 0)] = -sp;
    ha[(1, 2)] = cp;
    ha[(2, 1)] = cp;
    ha[(2, 2)] = -a;
    let mut hg = Hess::zeros();
    hg[(0, 2)] = -cp;
    hg[(2, 0)] = -cp;
    hg[(1, 2)] = -sp;
    hg[(2, 1)] = -sp;
    hg[(2, 2)] = -gamma;
    StrainPoint {
        strain: Strain::new(ext, gamma, kappa),
        jac,
        hess: [ha, hg, Hess::zeros()],
    }
}

/// Euler-Bernoulli kinematics at `q = (u', v', u'', v'')`.
#[inline]
pub fn euler_bernoulli(q: &Vector4<f64>, s: f64) -> StrainPoint {
    let (du, dv, ddu, ddv) = (q[0], q[1], q[2], q[3]);
    let xp = 1.0 + du;
    let yp = dv;
    let rho = xp * xp + yp * yp;
    let lam = rho.sqrt();
    // lambda - 1 = (rho - 1) / (lambda + 1), rho - 1 = u'(2 + u') + v'^2.
    let ext = (du * (2.0 + du) + dv * dv) / (lam + 1.0);
    let c = xp * ddv - yp * ddu;
    let kh = c / rho; // d theta / dX^
    let mut jac = Jac::zeros();
    // d lambda
    jac[(0, 0)] = xp / lam;
    jac[(0, 1)] = yp / lam;
    // d kappa = (dc / rho - c drho / rho^2) / s
    let dc = Vector4::new(ddv, -ddu, -yp, xp);
    let drho = Vector4::new(2.0 * xp, 2.0 * yp, 0.0, 0.0);
    let dk = (dc / rho - drho * (c / (rho * rho))) / s;
    for k in 0..4 {
        jac[(2, k)] = dk[k];
    }
    let mut hl = Hess::zeros();
    let (tx, ty) = (xp / lam, yp / lam);
    hl[(0, 0)] = (1.0 - tx * tx) / lam;
    hl[(1, 1)] = (1.0 - ty * ty) / lam;
    hl[(0, 1)] = -tx * ty / lam;
    hl[(1, 0)] = -tx * ty / lam;
    let mut d2c = Hess::zeros();
    d2c[(0, 3)] = 1.0;
    d2c[(3, 0)] = 1.0;
    d2c[(1, 2)] = -1.0;
    d2c[(2, 1)] = -1.0;
    let mut d2rho = Hess::zeros();
    d2rho[(0, 0)] = 2.0;
    d2rho[(1, 1)] = 2.0;
    let r2 = rho * rho;
    let hk = (d2c / rho - (dc * drho.transpose() + drho * dc.transpose()) / r2 - d2rho * (c / r2)
        + drho * drho.transpose() * (2.0 * c / (r2 * rho)))
        / s;
    StrainPoint {
        strain: Strain::new(ext, 0.0, kh / s),
        jac,
        hess: [hl, Hess::zeros(), hk],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(f: fn(&Vector4<f64>, f64) -> StrainPoint, q: Vector4<f64>, s: f64) {
        let p = f(&q, s);
        let h = 1e-6;
        for k in 0..4 {
            let mut qp = q;
            qp[k] += h;
            let mut qm = q;
            qm[k] -= h;
            let (sp, sm) = (f(&qp, s), f(&qm, s));
            let dp = sp.strain.to_array();
            let dm = sm.strain.to_array();
            for i in 0..3 {
                let fd = (dp[i] - dm[i]) / (2.0 * h);
                assert!(
                    (p.jac[(i, k)] - fd).abs() < 1e-8,
                    "jac ({i},{k}) {} {fd}",
                    p.jac[(i, k)]
                );
                for l in 0..4 {
                    let fdh = (sp.jac[(i, l)] - sm.jac[(i, l)]) / (2.0 * h);
                    assert!(
                        (p.hess[i][(k, l)] - fdh).abs() < 1e-7,
                        "hess {i} ({k},{l}) {} {fdh}",
                        p.hess[i][(k, l)]
                    );
                }
            }
        }
    }

    #[test]
    fn timoshenko_derivatives_match_finite_differences() {
        check(timoshenko, Vector4::new(0.1, -0.3, 0.7, 2.0), 3.0);
        check(timoshenko, Vector4::new(-0.2, 0.05, -1.9, -0.5), 1.0);
    }

    #[test]
    fn euler_bernoulli_derivatives_match_finite_differences() {
        check(euler_bernoulli, Vector4::new(0.1, -0.3, 0.7, 2.0), 3.0);
        check(euler_bernoulli, Vector4::new(-0.6, 0.9, -1.1, 0.4), 1.0);
    }

    #[test]
    fn timoshenko_point_matches_the_full_strain_point() {
        // The fast path's J^T f and J^T C J + sum f_i H_i against the matrices of
        // `timoshenko`, to round-off (1e-14 relative to the largest entry).
        let c = Matrix3::new(2.0, 0.3, -0.4, 0.3, 1.5, 0.2, -0.4, 0.2, 0.7);
        let f = Forces {
            n: -0.3,
            s: 0.8,
            m: 1.7,
        };
        for (q, s) in [
            ([0.1, -0.3, 0.7, 2.0], 3.0),
            ([-0.2, 0.05, -1.9, -0.5], 1.0),
            ([0.01, 0.02, 3.0, 0.1], 20.0),
        ] {
            let full = timoshenko(&Vector4::from(q), s);
            let pt = TimoshenkoPoint::new(q, s);
            assert_eq!(pt.strain, full.strain);
            let fv = nalgebra::Vector3::new(f.n, f.s, f.m);
            let g = full.jac.transpose() * fv;
            let h = full.jac.transpose() * c * full.jac
                + full.hess[0] * f.n
                + full.hess[1] * f.s
                + full.hess[2] * f.m;
            let (gf, hf) = (pt.gradient(&f), pt.hessian(&f, &c));
            let scale = h.amax().max(g.amax());
            for i in 0..4 {
                assert!((gf[i] - g[i]).abs() <= 1e-14 * scale, "g[{i}]");
                for j in 0..4 {
                    assert!((hf[i][j] - h[(i, j)]).abs() <= 1e-14 * scale, "h[{i}][{j}]");
                }
            }
        }
    }

    #[test]
    fn versine_is_accurate_on_the_whole_circle() {
        for k in -40..=40 {
            let phi = k as f64 * 0.1;
            let (sp, cp) = phi.sin_cos();
            let exact = 2.0 * (0.5 * phi).sin().powi(2);
            assert!((versine(sp, cp) - exact).abs() <= 8.0 * f64::EPSILON * exact.max(1e-300));
        }
    }

    #[test]
    fn timoshenko_ext_is_cancellation_free() {
        // a - 1 for u' = 1e-12 at phi = 0 must be exactly 1e-12.
        let p = timoshenko(&Vector4::new(1e-12, 0.0, 0.0, 0.0), 1.0);
        assert_eq!(p.strain.ext, 1e-12);
        let p = euler_bernoulli(&Vector4::new(-1e-13, 0.0, 0.0, 0.0), 1.0);
        assert!((p.strain.ext + 1e-13).abs() < 1e-28);
    }
}
