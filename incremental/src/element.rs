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
    /// Lagrange: the products of [`Self::n`] and [`Self::d1`] of the node pairs `i >= j` that
    /// the tangent blocks of [`timoshenko`] need, [`PairProducts`].
    pub pairs: PairProducts,
}

/// Largest number of node pairs `i >= j` of an element (5 nodes: 15), padded to whole 4-wide
/// vectors.
pub(crate) const MAX_PAIRS: usize = 16;

/// Per Gauss point `g` and node pair `l = i (i + 1) / 2 + j` (`i >= j`): `dd = D_i D_j`,
/// `dn = D_i N_j`, `nd = N_i D_j`, `nn = N_i N_j` and `ndn = nd + dn` (`N = n[g]`,
/// `D = d1[g]`), the same products, rounded the same way, that the blocks would otherwise
/// form per element; lanes past the last pair are zero. Tabulated once per element family
/// (they do not depend on the element's length).
#[derive(Debug, Clone)]
pub(crate) struct PairProducts {
    pub dd: [[f64; MAX_PAIRS]; MAX_GAUSS],
    pub dn: [[f64; MAX_PAIRS]; MAX_GAUSS],
    pub nd: [[f64; MAX_PAIRS]; MAX_GAUSS],
    pub nn: [[f64; MAX_PAIRS]; MAX_GAUSS],
    pub ndn: [[f64; MAX_PAIRS]; MAX_GAUSS],
}

impl PairProducts {
    fn zero() -> Self {
        let z = [[0.0; MAX_PAIRS]; MAX_GAUSS];
        Self {
            dd: z,
            dn: z,
            nd: z,
            nn: z,
            ndn: z,
        }
    }

    /// The products of `nodes` nodes at `nq` Gauss points.
    fn of(
        n: &[[f64; MAX_NODES]; MAX_GAUSS],
        d1: &[[f64; MAX_NODES]; MAX_GAUSS],
        nodes: usize,
        nq: usize,
    ) -> Self {
        let mut t = Self::zero();
        for g in 0..nq {
            let (nv, dv) = (&n[g], &d1[g]);
            for i in 0..nodes {
                for j in 0..=i {
                    let l = i * (i + 1) / 2 + j;
                    t.dd[g][l] = dv[i] * dv[j];
                    t.dn[g][l] = dv[i] * nv[j];
                    t.nd[g][l] = nv[i] * dv[j];
                    t.nn[g][l] = nv[i] * nv[j];
                    t.ndn[g][l] = t.nd[g][l] + t.dn[g][l];
                }
            }
        }
        t
    }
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
        r.pairs = PairProducts::of(&r.n, &r.d1, order + 1, r.nq);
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
            pairs: PairProducts::zero(),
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

/// Where [`timoshenko`] puts entry `(col + off, col)` of its lower triangle (`off >= 0`,
/// local indices): the element's own band-layout block [`Work::ke`] (overwritten), or
/// straight into the global band from the element's first column (added; interior elements,
/// whose dof map is the identity), which saves writing and re-reading the local block.
pub(crate) trait TangentSink {
    fn put(&mut self, col: usize, off: usize, v: f64);
}

/// [`Work::ke`]'s layout: `ke[col * nl + off]`, overwritten.
struct LocalSink<'a> {
    ke: &'a mut [f64],
    nl: usize,
}

impl TangentSink for LocalSink<'_> {
    #[inline(always)]
    fn put(&mut self, col: usize, off: usize, v: f64) {
        self.ke[col * self.nl + off] = v;
    }
}

/// The global band's columns from the element's first one (`data[col * w + off]`, `w` the
/// band's `kd + 1`, [`crate::band::BandMatrix::band_from_mut`]), added to.
pub(crate) struct BandSink<'a> {
    pub data: &'a mut [f64],
    pub w: usize,
}

impl TangentSink for BandSink<'_> {
    #[inline(always)]
    fn put(&mut self, col: usize, off: usize, v: f64) {
        self.data[col * self.w + off] += v;
    }
}

/// What a kernel does with its tangent.
pub(crate) enum TangentOut<'a> {
    /// No tangent (the residual alone: the line-search trial).
    Skip,
    /// Into [`Work::ke`].
    Local,
    /// Added straight into the global band ([`BandSink`]). Only [`timoshenko`] takes it; the
    /// element loop never passes it to [`hermite`], which fills [`Work::ke`].
    Band(BandSink<'a>),
}

impl TangentOut<'_> {
    /// True unless [`TangentOut::Skip`].
    #[inline(always)]
    pub fn wanted(&self) -> bool {
        !matches!(self, TangentOut::Skip)
    }
}

/// A law limit at Gauss point `g` of the element.
pub(crate) type GaussLimit = (usize, LawLimit);

/// Timoshenko element with `N` nodes (degree `N - 1`, `N - 1` Gauss points): returns the
/// element energy and fills `wk.ge` (and the tangent as `out` says: the lower band of
/// `wk.ke`, see [`Work`], or added straight into the global band, [`BandSink`]) from the
/// local dofs `d` (`3 N` of them). `P`: the lanes of [`timoshenko_blocks`].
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
pub(crate) fn timoshenko<const N: usize, const P: usize, L: SectionLaw + ?Sized>(
    rf: &Reference,
    h: f64,
    s: f64,
    law: &L,
    d: &[f64],
    out: TangentOut<'_>,
    wk: &mut Work,
) -> Result<f64, GaussLimit> {
    let tangent = out.wanted();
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
    match out {
        TangentOut::Skip => {}
        TangentOut::Local => {
            timoshenko_blocks::<N, P>(rf, &hs, &mut LocalSink { ke: &mut wk.ke, nl })
        }
        TangentOut::Band(mut sink) => timoshenko_blocks::<N, P>(rf, &hs, &mut sink),
    }
    Ok(energy)
}

/// The tangent blocks of [`timoshenko`] from the scaled Gauss-point Hessians `hs` (packed
/// lower triangles of `H~`), each entry put once into `sink`. Block `(i, j)`, `i >= j`, entry
/// `(a, b)` is `k_ab = sum_g c_a(i)^T H~_g c_b(j)`, e.g.
/// `k_22 = sum_g N_i N_j H~_22 + (N_i D_j + D_i N_j) H~_32 + D_i D_j H~_33`; the products of
/// the tabulated values come from [`PairProducts`], and the nine entries of all `P` pair
/// lanes (`P >= N (N + 1) / 2`, a multiple of 4) are summed together, lane by lane, in the
/// order of the one-block-at-a-time loop (so the same bits). The diagonal blocks' upper
/// entries are summed and not put.
///
/// Cost: `nq x 9 x P` lanes of about two flops (quadratic: 2 x 9 x 8 four-wide multiply-adds
/// in 36 vector operations), then `9 N (N - 1) / 2 + 6 N` puts.
#[inline(always)]
fn timoshenko_blocks<const N: usize, const P: usize>(
    rf: &Reference,
    hs: &[[f64; 10]; MAX_GAUSS],
    sink: &mut impl TangentSink,
) {
    const { assert!(P <= MAX_PAIRS && P >= N * (N + 1) / 2) };
    let nq = N - 1;
    let t = &rf.pairs;
    let mut k = [[0.0f64; P]; 9];
    for (g, hg) in hs.iter().enumerate().take(nq) {
        let [h00, h10, h11, h20, h21, h22, h30, h31, h32, h33] = *hg;
        let (dd, dn, nd, nn, ndn) = (
            &t.dd[g][..P],
            &t.dn[g][..P],
            &t.nd[g][..P],
            &t.nn[g][..P],
            &t.ndn[g][..P],
        );
        let [k00, k10, k11, k20, k21, k22, k01, k02, k12] = &mut k;
        for l in 0..P {
            k00[l] += dd[l] * h00;
            k10[l] += dd[l] * h10;
            k11[l] += dd[l] * h11;
            k20[l] += nd[l] * h20 + dd[l] * h30;
            k21[l] += nd[l] * h21 + dd[l] * h31;
            k22[l] += nn[l] * h22 + ndn[l] * h32 + dd[l] * h33;
            k01[l] += dd[l] * h10;
            k02[l] += dn[l] * h20 + dd[l] * h30;
            k12[l] += dn[l] * h21 + dd[l] * h31;
        }
    }
    let [k00, k10, k11, k20, k21, k22, k01, k02, k12] = &k;
    for i in 0..N {
        for j in 0..=i {
            let l = i * (i + 1) / 2 + j;
            // Entry (3 i + a, 3 j + b) at column 3 j + b, offset 3 (i - j) + a - b.
            let o = 3 * (i - j);
            let c = 3 * j;
            sink.put(c, o, k00[l]);
            sink.put(c, o + 1, k10[l]);
            sink.put(c, o + 2, k20[l]);
            sink.put(c + 1, o, k11[l]);
            sink.put(c + 1, o + 1, k21[l]);
            sink.put(c + 2, o, k22[l]);
            if i != j {
                sink.put(c + 1, o - 1, k01[l]);
                sink.put(c + 2, o - 2, k02[l]);
                sink.put(c + 2, o - 1, k12[l]);
            }
        }
    }
}

/// The tangent blocks one at a time, as they were before [`PairProducts`]: the reference
/// that [`timoshenko_blocks`] must match bit for bit.
#[cfg(test)]
fn timoshenko_blocks_one_by_one<const N: usize>(
    rf: &Reference,
    hs: &[[f64; 10]; MAX_GAUSS],
    sink: &mut impl TangentSink,
) {
    let nq = N - 1;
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
            let c = 3 * j;
            sink.put(c, o, k[0][0]);
            sink.put(c, o + 1, k[1][0]);
            sink.put(c, o + 2, k[2][0]);
            sink.put(c + 1, o, k[1][1]);
            sink.put(c + 1, o + 1, k[2][1]);
            sink.put(c + 2, o, k[2][2]);
            if i != j {
                sink.put(c + 1, o - 1, k[0][1]);
                sink.put(c + 2, o - 2, k[0][2]);
                sink.put(c + 2, o - 1, k[1][2]);
            }
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Pseudo-random values in [-1, 1) (xorshift64*), reproducible.
    fn values(seed: u64, n: usize) -> Vec<f64> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x >> 12;
                x ^= x << 25;
                x ^= x >> 27;
                (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The tangent blocks of `N` nodes with `P` lanes: the tabulated, lane-by-lane sums give
    /// the one-block-at-a-time loop's entries bit for bit, into the local block and added
    /// straight into a band (stride `w > 3 N`, as in the global band) alike.
    fn blocks_match<const N: usize, const P: usize>(seed: u64) {
        let rf = Reference::lagrange(N - 1);
        let nl = 3 * N;
        let v = values(seed, 10 * MAX_GAUSS);
        let mut hs = [[0.0; 10]; MAX_GAUSS];
        for (g, h) in hs.iter_mut().enumerate() {
            h.copy_from_slice(&v[10 * g..10 * g + 10]);
        }
        let mut ke_ref = [0.0; MAX_LOCAL * MAX_LOCAL];
        timoshenko_blocks_one_by_one::<N>(
            &rf,
            &hs,
            &mut LocalSink {
                ke: &mut ke_ref,
                nl,
            },
        );
        let mut ke = [0.0; MAX_LOCAL * MAX_LOCAL];
        timoshenko_blocks::<N, P>(&rf, &hs, &mut LocalSink { ke: &mut ke, nl });
        for (a, b) in ke.iter().zip(&ke_ref) {
            assert_eq!(a.to_bits(), b.to_bits(), "N = {N}");
        }
        let w = nl + 3;
        let mut band = vec![0.0; nl * w];
        timoshenko_blocks::<N, P>(&rf, &hs, &mut BandSink { data: &mut band, w });
        for c in 0..nl {
            for off in 0..w {
                let want = if off < nl { ke_ref[c * nl + off] } else { 0.0 };
                assert_eq!(band[c * w + off].to_bits(), want.to_bits(), "N = {N}");
            }
        }
    }

    #[test]
    fn tabulated_blocks_match_the_block_loop_bit_for_bit() {
        for seed in [1u64, 0x9e37_79b9_7f4a_7c15, 12345] {
            blocks_match::<2, 4>(seed);
            blocks_match::<3, 8>(seed);
            blocks_match::<4, 12>(seed);
            blocks_match::<5, 16>(seed);
        }
    }
}
