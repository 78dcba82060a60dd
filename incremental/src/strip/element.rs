//! The Qk / P(k-1)-discontinuous elements (`k = 2, 3, 4`) of the incompressible neo-Hookean
//! strip.
//!
//! Nondimensional Lagrangian density (units `mu`, lengths `/ L`, multiplied by `s = L / H` so
//! that the element integral is an energy in `mu B H L`):
//! `s [ (1/2)(F:F + 1 - 3) - pi (det F - 1) ]`, `F = I + grad u` (2 x 2, plane strain),
//! `pi` the pressure `/ mu`, an exact Lagrange multiplier of `det F = 1`.
//!
//! Nominal stress `P = F - pi cof F` (`cof F = det F F^-T`); the second derivative of
//! `det F` is `d2J[dF, DF] = dF11 DF22 + dF22 DF11 - dF12 DF21 - dF21 DF12`.
//!
//! Displacement: `(k + 1)^2`-node tensor Lagrange on equally spaced nodes (local node
//! `a = i + (k + 1) j`, `i` along `X`, `j` across). Pressure: the complete polynomial of degree
//! `k - 1` in the parent coordinates of the (rectangular) element, discontinuous between
//! elements, in the Legendre basis `P_m(xi) P_n(eta)`, `m + n <= k - 1` (ordered by total
//! degree, then by falling `m`: `1, xi, eta, P2(xi), xi eta, P2(eta), ...`), so the first
//! coefficient is the element's mean pressure. `Qk / P(k-1)`-disc is inf-sup stable for
//! `k >= 2` on rectangles (Boffi, Brezzi, Fortin, *Mixed Finite Element Methods*, Springer
//! 2013, Sec. 8.6.3) and locking-free; `(k + 1) x (k + 1)` Gauss points. The critical loads of
//! smooth problems converge as `h^(2k)`.
//!
//! Cost: `(k + 1)^2` Gauss points, each `O(n_u^2)` for the tangent, `n_u = 2 (k + 1)^2`.

use crate::quadrature::gauss_legendre;
use crate::shape;

/// Highest displacement degree.
pub const MAX_ORDER: usize = 4;
/// Largest number of nodes per element (`(k + 1)^2` at `k = 4`).
pub const MAX_NODES: usize = (MAX_ORDER + 1) * (MAX_ORDER + 1);
/// Largest number of Gauss points per element.
pub const MAX_GAUSS: usize = MAX_NODES;
/// Largest number of local displacement dofs.
pub const MAX_NU: usize = 2 * MAX_NODES;
/// Largest number of local pressure dofs (`k (k + 1) / 2` at `k = 4`).
pub const MAX_NP: usize = MAX_ORDER * (MAX_ORDER + 1) / 2;
/// Largest number of local dofs.
pub const MAX_NL: usize = MAX_NU + MAX_NP;

/// Nodes of the degree-`k` element.
pub const fn nodes(k: usize) -> usize {
    (k + 1) * (k + 1)
}
/// Local displacement dofs.
pub const fn nu(k: usize) -> usize {
    2 * nodes(k)
}
/// Local pressure dofs.
pub const fn np(k: usize) -> usize {
    k * (k + 1) / 2
}
/// All local dofs.
pub const fn nl(k: usize) -> usize {
    nu(k) + np(k)
}

/// Legendre polynomial `P_m(x)`.
fn legendre(m: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if m == 0 {
        return p0;
    }
    for j in 1..m {
        let p2 = ((2 * j + 1) as f64 * x * p1 - j as f64 * p0) / (j + 1) as f64;
        p0 = p1;
        p1 = p2;
    }
    p1
}

/// The pressure basis of degree `k - 1` at `(xi, eta)`: `P_m(xi) P_n(eta)` in the order of the
/// module documentation (the first `np(k)` entries are set).
pub fn pressure_basis(k: usize, xi: f64, eta: f64) -> [f64; MAX_NP] {
    let mut out = [0.0; MAX_NP];
    let mut i = 0;
    for d in 0..k {
        for m in (0..=d).rev() {
            out[i] = legendre(m, xi) * legendre(d - m, eta);
            i += 1;
        }
    }
    out
}

/// Shape-function tables at the `(k + 1) x (k + 1)` Gauss points of the parent square
/// `[-1, 1]^2`.
#[derive(Debug, Clone)]
pub struct Reference {
    /// Displacement degree `k`.
    pub order: usize,
    /// Gauss weights (product rule).
    pub w: [f64; MAX_GAUSS],
    /// Parent coordinates of the points.
    pub xi: [f64; MAX_GAUSS],
    /// Parent coordinates of the points.
    pub eta: [f64; MAX_GAUSS],
    /// `N_a` at point `g`: `n[g][a]`.
    pub n: [[f64; MAX_NODES]; MAX_GAUSS],
    /// `dN_a / dxi`.
    pub dxi: [[f64; MAX_NODES]; MAX_GAUSS],
    /// `dN_a / deta`.
    pub deta: [[f64; MAX_NODES]; MAX_GAUSS],
    /// Pressure basis at point `g`.
    pub psi: [[f64; MAX_NP]; MAX_GAUSS],
}

impl Reference {
    /// Tables of the degree-`k` element (`2 <= k <=` [`MAX_ORDER`]; the caller validates).
    pub fn new(k: usize) -> Self {
        let k = k.clamp(2, MAX_ORDER);
        let (x, w1) = gauss_legendre(k + 1);
        let mut r = Self {
            order: k,
            w: [0.0; MAX_GAUSS],
            xi: [0.0; MAX_GAUSS],
            eta: [0.0; MAX_GAUSS],
            n: [[0.0; MAX_NODES]; MAX_GAUSS],
            dxi: [[0.0; MAX_NODES]; MAX_GAUSS],
            deta: [[0.0; MAX_NODES]; MAX_GAUSS],
            psi: [[0.0; MAX_NP]; MAX_GAUSS],
        };
        let m = k + 1;
        for gk in 0..m {
            for gi in 0..m {
                let g = gi + m * gk;
                r.w[g] = w1[gi] * w1[gk];
                r.xi[g] = x[gi];
                r.eta[g] = x[gk];
                r.psi[g] = pressure_basis(k, x[gi], x[gk]);
                let (nx, dx) = shape::lagrange(k, x[gi]);
                let (ny, dy) = shape::lagrange(k, x[gk]);
                for j in 0..m {
                    for i in 0..m {
                        let a = i + m * j;
                        r.n[g][a] = nx[i] * ny[j];
                        r.dxi[g][a] = dx[i] * ny[j];
                        r.deta[g][a] = nx[i] * dy[j];
                    }
                }
            }
        }
        r
    }

    /// Number of Gauss points.
    pub fn points(&self) -> usize {
        nodes(self.order)
    }
}

impl Default for Reference {
    /// The Q2 element.
    fn default() -> Self {
        Self::new(2)
    }
}

/// A Gauss point where `det F` is not positive (or not finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverted {
    /// Gauss point index.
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

/// `F` at Gauss point `g` from the local displacements (`2 (k + 1)^2` entries of `ue`).
#[inline]
fn deformation(r: &Reference, g: usize, geo: &Geometry, ue: &[f64]) -> [f64; 4] {
    let (cx, cy) = (2.0 / geo.hx, 2.0 / geo.hy);
    let mut f = [1.0, 0.0, 0.0, 1.0];
    for a in 0..nodes(r.order) {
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

/// The smallest principal stretch (smallest singular value of `F`) at the element's Gauss
/// points: `sqrt` of the smaller eigenvalue of `C = F^T F`.
pub fn min_principal_stretch(r: &Reference, geo: &Geometry, ue: &[f64]) -> f64 {
    (0..r.points())
        .map(|g| smallest_stretch(deformation(r, g, geo, ue)))
        .fold(f64::INFINITY, f64::min)
}

/// The smallest principal stretch of `F` (row-major `11, 12, 21, 22`): the square root of
/// the smaller eigenvalue of `C = F^T F`, computed as `det C / lambda_max` (no cancellation).
pub fn smallest_stretch(f: [f64; 4]) -> f64 {
    let (c11, c12, c22) = (
        f[0] * f[0] + f[2] * f[2],
        f[0] * f[1] + f[2] * f[3],
        f[1] * f[1] + f[3] * f[3],
    );
    let half_tr = 0.5 * (c11 + c22);
    let det = (f[0] * f[3] - f[1] * f[2]).powi(2);
    let lmax = half_tr + (0.25 * (c11 - c22).powi(2) + c12 * c12).sqrt();
    let lmin = if lmax > 0.0 { det / lmax } else { 0.0 };
    lmin.max(0.0).sqrt()
}

/// Element Lagrangian, gradient `ge` (length `nl(k)`: `nu(k)` displacement then `np(k)`
/// pressure dofs) and Hessian `ke` (row-major `nl(k) x nl(k)`), each only if given; `ue` has
/// `nu(k)` entries, `pe` the `np(k)` pressure coefficients.
pub fn evaluate(
    r: &Reference,
    geo: &Geometry,
    ue: &[f64],
    pe: &[f64],
    ge: Option<&mut [f64]>,
    ke: Option<&mut [f64]>,
) -> Result<f64, Inverted> {
    match r.order {
        2 => evaluate_k::<2>(r, geo, ue, pe, ge, ke),
        3 => evaluate_k::<3>(r, geo, ue, pe, ge, ke),
        _ => evaluate_k::<4>(r, geo, ue, pe, ge, ke),
    }
}

/// [`evaluate`] for degree `K` (the loop bounds are constants).
fn evaluate_k<const K: usize>(
    r: &Reference,
    geo: &Geometry,
    ue: &[f64],
    pe: &[f64],
    mut ge: Option<&mut [f64]>,
    mut ke: Option<&mut [f64]>,
) -> Result<f64, Inverted> {
    let nn = nodes(K);
    let nu = nu(K);
    let npr = np(K);
    let nl = nl(K);
    let (cx, cy) = (2.0 / geo.hx, 2.0 / geo.hy);
    let jac = geo.hx * geo.hy / 4.0 * geo.s;
    let mut energy = 0.0;
    let mut gx = [0.0; MAX_NODES];
    let mut gy = [0.0; MAX_NODES];
    for g in 0..nn {
        for a in 0..nn {
            gx[a] = r.dxi[g][a] * cx;
            gy[a] = r.deta[g][a] * cy;
        }
        let f = deformation(r, g, geo, ue);
        let psi = &r.psi[g];
        let pi: f64 = (0..npr).map(|k| pe[k] * psi[k]).sum();
        let w = r.w[g] * jac;
        energy += add_point(
            &f,
            pi,
            w,
            &gx[..nn],
            &gy[..nn],
            |a| a,
            &psi[..npr],
            nu,
            nl,
            ge.as_deref_mut(),
            ke.as_deref_mut(),
        )
        .map_err(|det| Inverted { point: g, det })?;
    }
    Ok(energy)
}

/// One quadrature point's share of the density `(1/2)(F:F - 2) - pi (det F - 1)` (returned,
/// weight `w` included; `Err(det F)` where `det F` is not positive or not finite, before
/// anything is added) and of its gradient and Hessian, shared by the Qk and the
/// Scott-Vogelius ([`super::alfeld`]) elements: node `i` has the physical gradients
/// `(gx[i], gy[i])` and the local dofs `2 a`, `2 a + 1`, `a = local(i)`; the pressure basis
/// `psi` has its coefficients at `p0..`; `nl` is the row length of `ke`. Nominal stress
/// `P = F - pi cof F`; Hessian `grad N_a . grad N_b` on both components plus
/// `-pi d2J[dF, DF]`, and `-psi_k cof F : dF` between pressure and displacement.
#[allow(clippy::too_many_arguments)] // the point's state and its place in the element
#[inline(always)]
pub(super) fn add_point(
    f: &[f64; 4],
    pi: f64,
    w: f64,
    gx: &[f64],
    gy: &[f64],
    local: impl Fn(usize) -> usize,
    psi: &[f64],
    p0: usize,
    nl: usize,
    ge: Option<&mut [f64]>,
    ke: Option<&mut [f64]>,
) -> Result<f64, f64> {
    let det = f[0] * f[3] - f[1] * f[2];
    if !(det > 0.0 && det.is_finite()) {
        return Err(det);
    }
    let ff = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + f[3] * f[3];
    let energy = w * (0.5 * (ff - 2.0) - pi * (det - 1.0));
    // cof F = [[F22, -F21], [-F12, F11]] (row-major 11, 12, 21, 22).
    let cof = [f[3], -f[2], -f[1], f[0]];
    let nn = gx.len();
    if let Some(ge) = ge {
        let p = [
            f[0] - pi * cof[0],
            f[1] - pi * cof[1],
            f[2] - pi * cof[2],
            f[3] - pi * cof[3],
        ];
        for i in 0..nn {
            let a = local(i);
            ge[2 * a] += w * (p[0] * gx[i] + p[1] * gy[i]);
            ge[2 * a + 1] += w * (p[2] * gx[i] + p[3] * gy[i]);
        }
        for (k, ps) in psi.iter().enumerate() {
            ge[p0 + k] -= w * ps * (det - 1.0);
        }
    }
    if let Some(ke) = ke {
        let wp = w * pi;
        for i in 0..nn {
            let a = local(i);
            for j in 0..nn {
                let b = local(j);
                let dot = w * (gx[i] * gx[j] + gy[i] * gy[j]);
                // u_x(a) with u_y(b): -pi (dF11 DF22 - dF12 DF21).
                let xy = -wp * (gx[i] * gy[j] - gy[i] * gx[j]);
                ke[(2 * a) * nl + 2 * b] += dot;
                ke[(2 * a + 1) * nl + 2 * b + 1] += dot;
                ke[(2 * a) * nl + 2 * b + 1] += xy;
                ke[(2 * b + 1) * nl + 2 * a] += xy;
            }
            // d/du of -(det - 1): -cof : dF.
            let jx = cof[0] * gx[i] + cof[1] * gy[i];
            let jy = cof[2] * gx[i] + cof[3] * gy[i];
            for (k, ps) in psi.iter().enumerate() {
                let vx = -w * ps * jx;
                let vy = -w * ps * jy;
                ke[(2 * a) * nl + p0 + k] += vx;
                ke[(p0 + k) * nl + 2 * a] += vx;
                ke[(2 * a + 1) * nl + p0 + k] += vy;
                ke[(p0 + k) * nl + 2 * a + 1] += vy;
            }
        }
    }
    Ok(energy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_basis_is_legendre_and_q2_keeps_its_layout() {
        // k = 2: (1, xi, eta), the layout of the Q2 / P1 element's dofs.
        let b = pressure_basis(2, 0.3, -0.7);
        assert_eq!(&b[..3], &[1.0, 0.3, -0.7]);
        // k = 3 adds P2(xi), xi eta, P2(eta); P2(x) = (3 x^2 - 1) / 2.
        let b = pressure_basis(3, 0.3, -0.7);
        let p2 = |x: f64| 1.5 * x * x - 0.5;
        let want = [1.0, 0.3, -0.7, p2(0.3), 0.3 * -0.7, p2(-0.7)];
        for (g, w) in b.iter().zip(want) {
            assert!((g - w).abs() < 1e-15);
        }
        // P3(x) = (5 x^3 - 3 x) / 2 closes the k = 4 basis.
        let b = pressure_basis(4, 0.3, -0.7);
        assert!((b[9] - 0.5 * (5.0 * -0.343 + 2.1)).abs() < 1e-15);
        assert_eq!(np(4), 10);
    }

    #[test]
    fn gauss_rule_integrates_the_degree_2k_plus_1_tensor_polynomials() {
        // (k + 1)-point Gauss is exact for degree 2k + 1 per direction: int xi^(2k) eta^(2k)
        // over the square = (2 / (2k + 1))^2.
        for k in 2..=MAX_ORDER {
            let r = Reference::new(k);
            let s: f64 = (0..r.points())
                .map(|g| r.w[g] * r.xi[g].powi(2 * k as i32) * r.eta[g].powi(2 * k as i32))
                .sum();
            let e = (2.0 / (2 * k + 1) as f64).powi(2);
            assert!((s - e).abs() < 1e-14, "k {k}: {s} vs {e}");
        }
    }
}
