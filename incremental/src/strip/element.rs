//! The Q2/P1-discontinuous element of the incompressible neo-Hookean strip.
//!
//! Nondimensional Lagrangian density (units `mu`, lengths `/ L`, multiplied by `s = L / H` so
//! that the element integral is an energy in `mu B H L`):
//! `s [ (1/2)(F:F + 1 - 3) - pi (det F - 1) ]`, `F = I + grad u` (2 x 2, plane strain),
//! `pi` the pressure `/ mu`, an exact Lagrange multiplier of `det F = 1`.
//!
//! Nominal stress `P = F - pi cof F` (`cof F = det F F^-T`); the second derivative of
//! `det F` is `d2J[dF, DF] = dF11 DF22 + dF22 DF11 - dF12 DF21 - dF21 DF12`.
//!
//! Displacement: 9-node biquadratic Lagrange (local node `a = i + 3 k`, `i` along `X`, `k`
//! across). Pressure: `pi = p0 + p1 xi + p2 eta` in the parent coordinates of the (rectangular)
//! element, discontinuous between elements. Q2/P1-disc is inf-sup stable (Boffi, Brezzi,
//! Fortin, *Mixed Finite Element Methods*, Springer 2013, Sec. 8.6.3) and locking-free;
//! 3 x 3 Gauss points.

use crate::quadrature::gauss_legendre;
use crate::shape;

/// Local displacement dofs (9 nodes x 2).
pub const NU: usize = 18;
/// Local pressure dofs.
pub const NP: usize = 3;
/// All local dofs.
pub const NL: usize = NU + NP;

/// Shape-function tables at the 3 x 3 Gauss points of the parent square `[-1, 1]^2`.
#[derive(Debug, Clone)]
pub struct Reference {
    /// Gauss weights (product rule).
    pub w: [f64; 9],
    /// Parent coordinates of the points.
    pub xi: [f64; 9],
    /// Parent coordinates of the points.
    pub eta: [f64; 9],
    /// `N_a` at point `g`: `n[g][a]`.
    pub n: [[f64; 9]; 9],
    /// `dN_a / dxi`.
    pub dxi: [[f64; 9]; 9],
    /// `dN_a / deta`.
    pub deta: [[f64; 9]; 9],
}

impl Reference {
    /// Tables for the 3 x 3 Gauss rule.
    pub fn new() -> Self {
        let (x, w1) = gauss_legendre(3);
        let mut r = Self {
            w: [0.0; 9],
            xi: [0.0; 9],
            eta: [0.0; 9],
            n: [[0.0; 9]; 9],
            dxi: [[0.0; 9]; 9],
            deta: [[0.0; 9]; 9],
        };
        for gk in 0..3 {
            for gi in 0..3 {
                let g = gi + 3 * gk;
                r.w[g] = w1[gi] * w1[gk];
                r.xi[g] = x[gi];
                r.eta[g] = x[gk];
                let (nx, dx) = shape::lagrange(2, x[gi]);
                let (ny, dy) = shape::lagrange(2, x[gk]);
                for k in 0..3 {
                    for i in 0..3 {
                        let a = i + 3 * k;
                        r.n[g][a] = nx[i] * ny[k];
                        r.dxi[g][a] = dx[i] * ny[k];
                        r.deta[g][a] = nx[i] * dy[k];
                    }
                }
            }
        }
        r
    }
}

impl Default for Reference {
    fn default() -> Self {
        Self::new()
    }
}

/// A Gauss point where `det F` is not positive (or not finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverted {
    /// Gauss point index (`0..9`).
    pub point: usize,
    /// `det F` there.
    pub det: f64,
}

/// Geometry of a rectangular element: lengths `hx`, `hy` (in `L`) and the factor `s`.
#[derive(Debug, Clone, Copy)]
pub struct Geometry {
    /// Length along `X`, `/ L`.
    pub hx: f64,
    /// Height across, `/ L`.
    pub hy: f64,
    /// Slenderness `L / H` (energy factor).
    pub s: f64,
}

/// `F` at Gauss point `g` from the local displacements.
#[inline]
fn deformation(r: &Reference, g: usize, geo: &Geometry, ue: &[f64; NU]) -> [f64; 4] {
    let (cx, cy) = (2.0 / geo.hx, 2.0 / geo.hy);
    let mut f = [1.0, 0.0, 0.0, 1.0];
    for a in 0..9 {
        let gx = r.dxi[g][a] * cx;
        let gy = r.deta[g][a] * cy;
        let (ux, uy) = (ue[2 * a], ue[2 * a + 1]);
        f[0] += ux * gx;
        f[1] += ux * gy;
        f[2] += uy * gx;
        f[3] += uy * gy;
    }
    f
}

/// `det F` at every Gauss point (for admissibility checks).
pub fn determinants(r: &Reference, geo: &Geometry, ue: &[f64; NU]) -> [f64; 9] {
    let mut d = [0.0; 9];
    for (g, dg) in d.iter_mut().enumerate() {
        let f = deformation(r, g, geo, ue);
        *dg = f[0] * f[3] - f[1] * f[2];
    }
    d
}

/// The smallest principal stretch (smallest singular value of `F`) at the element's Gauss
/// points: `sqrt` of the smaller eigenvalue of `C = F^T F`.
pub fn min_principal_stretch(r: &Reference, geo: &Geometry, ue: &[f64; NU]) -> f64 {
    let mut m = f64::INFINITY;
    for g in 0..9 {
        let f = deformation(r, g, geo, ue);
        let (c11, c12, c22) = (
            f[0] * f[0] + f[2] * f[2],
            f[0] * f[1] + f[2] * f[3],
            f[1] * f[1] + f[3] * f[3],
        );
        let half_tr = 0.5 * (c11 + c22);
        let det = (f[0] * f[3] - f[1] * f[2]).powi(2);
        // lambda_min = det / lambda_max, without the cancellation of half_tr - sqrt(...).
        let lmax = half_tr + (0.25 * (c11 - c22).powi(2) + c12 * c12).sqrt();
        let lmin = if lmax > 0.0 { det / lmax } else { 0.0 };
        m = m.min(lmin.max(0.0).sqrt());
    }
    m
}

/// Element Lagrangian, gradient `ge` (length [`NL`]: 18 displacement then 3 pressure dofs)
/// and Hessian `ke` (row-major `NL x NL`), each only if the slice is given.
pub fn evaluate(
    r: &Reference,
    geo: &Geometry,
    ue: &[f64; NU],
    pe: &[f64; NP],
    mut ge: Option<&mut [f64; NL]>,
    mut ke: Option<&mut [f64; NL * NL]>,
) -> Result<f64, Inverted> {
    let (cx, cy) = (2.0 / geo.hx, 2.0 / geo.hy);
    let jac = geo.hx * geo.hy / 4.0 * geo.s;
    let mut energy = 0.0;
    let mut gx = [0.0; 9];
    let mut gy = [0.0; 9];
    for g in 0..9 {
        for a in 0..9 {
            gx[a] = r.dxi[g][a] * cx;
            gy[a] = r.deta[g][a] * cy;
        }
        let f = deformation(r, g, geo, ue);
        let det = f[0] * f[3] - f[1] * f[2];
        if !(det > 0.0 && det.is_finite()) {
            return Err(Inverted { point: g, det });
        }
        let psi = [1.0, r.xi[g], r.eta[g]];
        let pi = pe[0] + pe[1] * psi[1] + pe[2] * psi[2];
        let w = r.w[g] * jac;
        let ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + f[3] * f[3];
        energy += w * (0.5 * (ff - 2.0) - pi * (det - 1.0));
        // cof F = [[F22, -F21], [-F12, F11]] (row-major 11, 12, 21, 22).
        let cof = [f[3], -f[2], -f[1], f[0]];
        if let Some(ge) = ge.as_deref_mut() {
            let p = [
                f[0] - pi * cof[0],
                f[1] - pi * cof[1],
                f[2] - pi * cof[2],
                f[3] - pi * cof[3],
            ];
            for a in 0..9 {
                ge[2 * a] += w * (p[0] * gx[a] + p[1] * gy[a]);
                ge[2 * a + 1] += w * (p[2] * gx[a] + p[3] * gy[a]);
            }
            for (k, ps) in psi.iter().enumerate() {
                ge[NU + k] -= w * ps * (det - 1.0);
            }
        }
        if let Some(ke) = ke.as_deref_mut() {
            let wp = w * pi;
            for a in 0..9 {
                for b in 0..9 {
                    let dot = w * (gx[a] * gx[b] + gy[a] * gy[b]);
                    // u_x(a) with u_y(b): -pi (dF11 DF22 - dF12 DF21).
                    let xy = -wp * (gx[a] * gy[b] - gy[a] * gx[b]);
                    ke[(2 * a) * NL + 2 * b] += dot;
                    ke[(2 * a + 1) * NL + 2 * b + 1] += dot;
                    ke[(2 * a) * NL + 2 * b + 1] += xy;
                    ke[(2 * b + 1) * NL + 2 * a] += xy;
                }
                // d/du of -(det - 1): -cof : dF.
                let jx = cof[0] * gx[a] + cof[1] * gy[a];
                let jy = cof[2] * gx[a] + cof[3] * gy[a];
                for (k, ps) in psi.iter().enumerate() {
                    let vx = -w * ps * jx;
                    let vy = -w * ps * jy;
                    ke[(2 * a) * NL + NU + k] += vx;
                    ke[(NU + k) * NL + 2 * a] += vx;
                    ke[(2 * a + 1) * NL + NU + k] += vy;
                    ke[(NU + k) * NL + 2 * a + 1] += vy;
                }
            }
        }
    }
    Ok(energy)
}
