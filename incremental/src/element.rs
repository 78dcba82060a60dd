//! Element kernels of the beam assembly: energy, local residual and local tangent of one
//! element from its local dofs, allocation-free.
//!
//! The shape functions are tabulated once per mesh at the reference Gauss points
//! ([`Reference`]); an element only rescales them by its length `h`. Per Gauss point, with
//! `q = B d` the local kinematic variables (Timoshenko `(u', v', phi, phi')`, Hermite
//! `(u', v', u'', v'')`), strains `E(q)`, `J = dE/dq`, law `(Phi, f, C)`:
//!
//! - energy `w Phi`,
//! - residual `r_e += w B^T J^T f`,
//! - tangent `k_e += w B^T (J^T C J + sum_i f_i d^2E_i/dq^2) B`,
//!
//! where `w` is the Gauss weight times `h / 2`. `B` is never formed: each local dof touches one
//! or two entries of `q`, so `B^T H B` is assembled column by column from `H` (4x4) at about
//! `2 nloc (nloc + 1)` multiply-adds per Gauss point.
//!
//! Local dof order is node-major: Lagrange `(u, v, phi)` per node, Hermite `(u, u', v, v')`.

use crate::kinematics::{self, TimoshenkoPoint};
use crate::quadrature::gauss_legendre;
use crate::shape;
use nalgebra::{Vector3, Vector4};
use softbeam_model::{LawLimit, SectionLaw};

/// Largest number of nodes of an element (Lagrange degree 4).
pub(crate) const MAX_NODES: usize = 5;
/// Largest number of Gauss points of an element (Lagrange degree 4).
pub(crate) const MAX_GAUSS: usize = 4;
/// Largest number of element-local dofs (Lagrange degree 4: 5 nodes x 3 dofs; Hermite 8).
pub(crate) const MAX_LOCAL: usize = 15;

/// Shape functions at the reference Gauss points, shared by all elements of one family and
/// degree (only `h` differs between elements).
///
/// Lagrange: `n[g][i] = N_i(xi_g)`, `d1[g][i] = 2 dN_i/dxi (xi_g)` (so `dN_i/dX = d1 / h`).
/// Hermite: the basis of [`shape::hermite`] for `h = 2` (`dX/dxi = 1`), rescaled per element
/// by [`Reference::hermite_rows`].
#[derive(Debug, Clone)]
pub(crate) struct Reference {
    /// Number of Gauss points.
    pub nq: usize,
    /// Gauss points `xi_g`.
    pub xi: [f64; MAX_GAUSS],
    /// Gauss weights.
    pub w: [f64; MAX_GAUSS],
    pub n: [[f64; MAX_NODES]; MAX_GAUSS],
    pub d1: [[f64; MAX_NODES]; MAX_GAUSS],
    /// Hermite second derivatives (zero for Lagrange).
    pub d2: [[f64; MAX_NODES]; MAX_GAUSS],
}

impl Reference {
    /// Degree-`order` Lagrange with `order`-point Gauss (`order` in 1..=4).
    pub fn lagrange(order: usize) -> Self {
        let mut r = Self::empty(order);
        for g in 0..r.nq {
            let (n, dn) = shape::lagrange(order, r.xi[g]);
            for i in 0..=order {
                r.n[g][i] = n[i];
                r.d1[g][i] = dn[i] * 2.0;
            }
        }
        r
    }

    /// Cubic Hermite with 3-point Gauss.
    pub fn hermite() -> Self {
        let mut r = Self::empty(3);
        for g in 0..r.nq {
            let (n, d1, d2) = shape::hermite(2.0, r.xi[g]);
            r.n[g][..4].copy_from_slice(&n);
            r.d1[g][..4].copy_from_slice(&d1);
            r.d2[g][..4].copy_from_slice(&d2);
        }
        r
    }

    fn empty(nq: usize) -> Self {
        let (x, w) = gauss_legendre(nq);
        let mut r = Self {
            nq,
            xi: [0.0; MAX_GAUSS],
            w: [0.0; MAX_GAUSS],
            n: [[0.0; MAX_NODES]; MAX_GAUSS],
            d1: [[0.0; MAX_NODES]; MAX_GAUSS],
            d2: [[0.0; MAX_NODES]; MAX_GAUSS],
        };
        r.xi[..nq].copy_from_slice(&x);
        r.w[..nq].copy_from_slice(&w);
        r
    }

    /// The Hermite `(dN/dX, d^2N/dX^2)` at Gauss point `g` of an element of length `h`, for
    /// the dofs `[w_a, w'_a, w_b, w'_b]` (slopes per unit `X`): with `j = h / 2`, values scale
    /// by `1/j`, `1/j^2`, slopes by `1`, `1/j`.
    #[inline]
    pub fn hermite_rows(&self, g: usize, h: f64) -> ([f64; 4], [f64; 4]) {
        let ij = 2.0 / h;
        let (r1, r2) = (&self.d1[g], &self.d2[g]);
        (
            [r1[0] * ij, r1[1], r1[2] * ij, r1[3]],
            [r2[0] * ij * ij, r2[1] * ij, r2[2] * ij * ij, r2[3] * ij],
        )
    }
}

/// Local residual and tangent of one element. The kernels fill the tangent's lower triangle
/// in band layout, like the global band: entry `(l1, l2)`, `l1 >= l2`, at
/// `ke[l2 * nloc + (l1 - l2)]`; the other entries of each column (`l1 - l2 >= nloc - l2`)
/// stay zero, so a column adds to the global band's column as a whole `nloc`-vector.
pub(crate) struct Work {
    pub ge: [f64; MAX_LOCAL],
    pub ke: [f64; MAX_LOCAL * MAX_LOCAL],
}

impl Work {
    pub fn new() -> Self {
        Self {
            ge: [0.0; MAX_LOCAL],
            ke: [0.0; MAX_LOCAL * MAX_LOCAL],
        }
    }

    /// Entry `(l1, l2)` of the symmetric `nloc x nloc` tangent (either triangle).
    #[inline]
    pub fn entry(&self, nloc: usize, l1: usize, l2: usize) -> f64 {
        let (r, c) = if l1 >= l2 { (l1, l2) } else { (l2, l1) };
        self.ke[c * nloc + (r - c)]
    }
}

/// A law limit at Gauss point `g` of the element.
pub(crate) type GaussLimit = (usize, LawLimit);

/// Timoshenko element with `N` nodes (degree `N - 1`, `N - 1` Gauss points): returns the
/// element energy and fills `wk.ge` (and the lower band of `wk.ke` if `tangent`, see
/// [`Work`]) from the local dofs `d` (`3 N` of them).
///
/// The columns of `B` for node `j` are `dN_j/dX e_0`, `dN_j/dX e_1`, `N_j e_2 + dN_j/dX e_3`;
/// with `dN_j/dX = D_j / h` (`D_j` the tabulated `2 dN_j/dxi`) the `1/h` factors are folded
/// into `H~_rs = w sigma_r sigma_s H_rs`, `sigma = (1/h, 1/h, 1, 1/h)`, so that
/// `k_(i a)(j b) = sum_g c_a(i)^T H~_g c_b(j)` needs only products of tabulated values, e.g.
/// `k_(i 2)(j 2) = sum_g N_i N_j H~_22 + (N_i D_j + D_i N_j) H~_23 + D_i D_j H~_33`. The Gauss
/// sum runs inside each entry, so every entry is written once.
///
/// Cost per Gauss point: one `sin_cos`, one law evaluation, `~14 N` flops for `q` and the
/// residual; with the tangent ~50 flops for `H~` plus ~30 flops per node pair `i >= j`
/// (quadratic element: ~230 flops per Gauss point).
#[inline(always)]
pub(crate) fn timoshenko<const N: usize, L: SectionLaw + ?Sized>(
    rf: &Reference,
    h: f64,
    s: f64,
    law: &L,
    d: &[f64],
    tangent: bool,
    wk: &mut Work,
) -> Result<f64, GaussLimit> {
    let nl = 3 * N;
    let nq = N - 1;
    debug_assert_eq!(rf.nq, nq);
    let ih = 1.0 / h;
    let d = &d[..nl];
    let mut ge = [0.0; MAX_LOCAL];
    // Per Gauss point: the packed lower triangle of H~ (see `hessian_lower`).
    let mut hs = [[0.0; 10]; MAX_GAUSS];
    let mut energy = 0.0;
    for (g, hg) in hs.iter_mut().enumerate().take(nq) {
        let w = rf.w[g] * h / 2.0;
        let (nv, dv) = (&rf.n[g], &rf.d1[g]);
        let mut q = [0.0; 4];
        for i in 0..N {
            q[0] += dv[i] * d[3 * i];
            q[1] += dv[i] * d[3 * i + 1];
            q[2] += nv[i] * d[3 * i + 2];
            q[3] += dv[i] * d[3 * i + 2];
        }
        q[0] *= ih;
        q[1] *= ih;
        q[3] *= ih;
        let pt = TimoshenkoPoint::new(q, s);
        law.check(&pt.strain).map_err(|l| (g, l))?;
        let (phi, f, c) = law.evaluate(&pt.strain);
        energy += w * phi;
        let gq = pt.gradient(&f);
        let wh = w * ih;
        let gw = [wh * gq[0], wh * gq[1], w * gq[2], wh * gq[3]];
        for i in 0..N {
            ge[3 * i] += dv[i] * gw[0];
            ge[3 * i + 1] += dv[i] * gw[1];
            ge[3 * i + 2] += nv[i] * gw[2] + dv[i] * gw[3];
        }
        if tangent {
            let hq = pt.hessian_lower(&f, &c);
            // w sigma_r sigma_c: w / h^2, w / h, or w (both indices 2).
            let (w2, w1) = (wh * ih, wh);
            let scale = [w2, w2, w2, w1, w1, w, w2, w2, w1, w2];
            for (hv, (sv, qv)) in hg.iter_mut().zip(scale.iter().zip(&hq)) {
                *hv = sv * qv;
            }
        }
    }
    wk.ge[..nl].copy_from_slice(&ge[..nl]);
    if tangent {
        let ke = &mut wk.ke;
        for i in 0..N {
            for j in 0..=i {
                // Entries k[a][b] of block (i, j); a >= b suffices on the diagonal block.
                let mut k = [[0.0; 3]; 3];
                for (g, hg) in hs.iter().enumerate().take(nq) {
                    let (nv, dv) = (&rf.n[g], &rf.d1[g]);
                    let dd = dv[i] * dv[j];
                    let dn = dv[i] * nv[j];
                    let nd = nv[i] * dv[j];
                    let nn = nv[i] * nv[j];
                    let [h00, h10, h11, h20, h21, h22, h30, h31, h32, h33] = *hg;
                    k[0][0] += dd * h00;
                    k[1][0] += dd * h10;
                    k[1][1] += dd * h11;
                    k[2][0] += nd * h20 + dd * h30;
                    k[2][1] += nd * h21 + dd * h31;
                    k[2][2] += nn * h22 + (nd + dn) * h32 + dd * h33;
                    if i != j {
                        k[0][1] += dd * h10;
                        k[0][2] += dn * h20 + dd * h30;
                        k[1][2] += dn * h21 + dd * h31;
                    }
                }
                // Entry (3 i + a, 3 j + b) at column 3 j + b, offset 3 (i - j) + a - b.
                let o = 3 * (i - j);
                let c0 = 3 * j * nl + o;
                let (c1, c2) = (c0 + nl, c0 + 2 * nl);
                ke[c0] = k[0][0];
                ke[c0 + 1] = k[1][0];
                ke[c0 + 2] = k[2][0];
                ke[c1] = k[1][1];
                ke[c1 + 1] = k[2][1];
                ke[c2] = k[2][2];
                if i != j {
                    ke[c1 - 1] = k[0][1];
                    ke[c2 - 2] = k[0][2];
                    ke[c2 - 1] = k[1][2];
                }
            }
        }
    }
    Ok(energy)
}

/// Local dof `l` of a Hermite element: the shape function `k` it multiplies and the rows
/// `(first, second derivative)` of `q` it enters (`u` dofs rows 0 and 2, `v` dofs 1 and 3).
const HERMITE_DOF: [(usize, usize, usize); 8] = [
    (0, 0, 2),
    (1, 0, 2),
    (0, 1, 3),
    (1, 1, 3),
    (2, 0, 2),
    (3, 0, 2),
    (2, 1, 3),
    (3, 1, 3),
];

/// Cubic Hermite (unshearable) element: returns the element energy and fills `wk.ge` (and
/// the lower band of `wk.ke` if `tangent`, see [`Work`]) from the 8 local dofs `d`.
///
/// Cost per Gauss point: the kinematics of [`kinematics::euler_bernoulli`] (one `sqrt`, ~150
/// flops with its Hessians), one law evaluation, ~150 flops for `H`, ~260 for `B^T H B` (the
/// full 8 x 8, which vectorises).
#[inline(always)]
pub(crate) fn hermite<L: SectionLaw + ?Sized>(
    rf: &Reference,
    h: f64,
    s: f64,
    law: &L,
    d: &[f64],
    tangent: bool,
    wk: &mut Work,
) -> Result<f64, GaussLimit> {
    let d = &d[..8];
    wk.ge[..8].fill(0.0);
    // The whole 8 x 8 tangent, row-major (kl[8 m + l]): full rows of 8 vectorise, which is
    // faster than the triangle alone; its lower triangle goes to the band layout at the end.
    let mut kl = [0.0; 64];
    let mut energy = 0.0;
    for g in 0..rf.nq {
        let w = rf.w[g] * h / 2.0;
        let (d1, d2) = rf.hermite_rows(g, h);
        let mut q = [0.0; 4];
        for (l, &(k, r1, r2)) in HERMITE_DOF.iter().enumerate() {
            q[r1] += d1[k] * d[l];
            q[r2] += d2[k] * d[l];
        }
        let sp = kinematics::euler_bernoulli(&Vector4::from(q), s);
        law.check(&sp.strain).map_err(|l| (g, l))?;
        let (phi, f, c) = law.evaluate(&sp.strain);
        energy += w * phi;
        // The shear row of J and its Hessian vanish identically (gamma = 0).
        let gq = sp.jac.transpose() * Vector3::new(f.n, 0.0, f.m) * w;
        for (l, &(k, r1, r2)) in HERMITE_DOF.iter().enumerate() {
            wk.ge[l] += d1[k] * gq[r1] + d2[k] * gq[r2];
        }
        if tangent {
            let hq = (sp.jac.transpose() * c * sp.jac + sp.hess[0] * f.n + sp.hess[2] * f.m) * w;
            // t[r][l] = (H B)_{r, l}.
            let mut t = [[0.0; 8]; 4];
            for (l, &(k, r1, r2)) in HERMITE_DOF.iter().enumerate() {
                for (r, tr) in t.iter_mut().enumerate() {
                    tr[l] = hq[(r, r1)] * d1[k] + hq[(r, r2)] * d2[k];
                }
            }
            for (m, &(k, r1, r2)) in HERMITE_DOF.iter().enumerate() {
                let row = &mut kl[m * 8..m * 8 + 8];
                for ((c, a), b) in row.iter_mut().zip(&t[r1]).zip(&t[r2]) {
                    *c += d1[k] * a + d2[k] * b;
                }
            }
        }
    }
    if tangent {
        for l in 0..8 {
            for m in l..8 {
                wk.ke[l * 8 + (m - l)] = kl[m * 8 + l];
            }
        }
    }
    Ok(energy)
}
