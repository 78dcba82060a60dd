//! The Scott-Vogelius macro element of the incompressible neo-Hookean strip: continuous P2
//! displacement and discontinuous P1 pressure on the barycentric (Alfeld, Hsieh-Clough-Tocher)
//! split of the two triangles of each rectangle of the structured mesh.
//!
//! Same Lagrangian density as [`super::element`] (nondimensional, units `mu B H L`):
//! `s [ (1/2)(F:F + 1 - 3) - pi (det F - 1) ]`, `pi` an exact multiplier of `det F = 1`.
//!
//! # Why this element
//! On a barycentric split, `div` maps continuous P2 onto discontinuous P1, so the pair is
//! inf-sup stable and the discrete incompressible fields are divergence-free pointwise
//! (Arnold and Qin, "Quadratic velocity / linear pressure Stokes elements", *Advances in
//! Computer Methods for PDEs VII*, 1992; Guzman and Neilan, *Math. Comp.* 83, 2014). At a
//! homogeneous state `F0` (the compressed platen column) the linearised constraint
//! `cof F0 : grad v = 0` is the divergence of `v` on the mesh mapped by `F0`, again a
//! barycentric split with `v` in P2 on it: the weak constraint holds pointwise. The discrete
//! admissible increments are then a subspace of the exact ones and the discrete second
//! variation is the exact one restricted to them (the 6-point rule integrates its degree-2
//! integrands exactly), so every discrete critical strain of the homogeneous column is at or
//! above the exact one: **no spurious compressed-element instability**, the weakness of the
//! Qk / P(k-1)-disc elements ([`super::SPURIOUS_ONSET`]), which satisfy the linearised
//! constraint only weakly. Convergence is that of P2: critical loads of smooth problems as
//! `h^4`.
//!
//! # Layout
//! Parent coordinates `(xi, eta) in [0, 1]^2` of the rectangle (`X = X0 + xi hx`,
//! `Y = Y0 + eta hy`). Nodes `0..9` are the Q2 grid (`a = i + 3 j` at `(i / 2, j / 2)`,
//! shared with the neighbours); nodes `9..17` lie inside the rectangle (the two barycentres
//! and the midpoints of the six edges to them), private to the element. The diagonal runs from
//! `(0, 0)` to `(1, 1)`, or from `(1, 0)` to `(0, 1)` when flipped (the discretisation flips it
//! by quadrant so that the mesh is symmetric about the midline and mid-span). Local dofs: the
//! displacements of the 17 nodes (`2 a`, `2 a + 1`), then the 18 pressure coefficients, three
//! per triangle `t`: `pi = c0 + c1 (L1 - 1/3) + c2 (L2 - 1/3)` in its barycentric coordinates,
//! so `c0` is its mean pressure.
//!
//! Cost: 6 triangles of 6 points (Dunavant's degree-4 rule), each point `O(6^2)`.

use super::element::{Geometry, Inverted};

/// Nodes shared with the neighbours (the Q2 grid of the rectangle).
pub const GRID_NODES: usize = 9;
/// All nodes of the macro element.
pub const NODES: usize = 17;
/// Sub-triangles.
pub const TRIANGLES: usize = 6;
/// Pressure coefficients (3 per triangle).
pub const NP: usize = 3 * TRIANGLES;
/// Dofs private to the element: the inner nodes' displacements, then the pressures.
pub const PRIVATE: usize = 2 * (NODES - GRID_NODES) + NP;
/// Displacement dofs of the grid nodes.
pub const NU_GRID: usize = 2 * GRID_NODES;
/// All local dofs.
pub const NL: usize = NU_GRID + PRIVATE;
/// Quadrature points.
pub const POINTS: usize = 6 * TRIANGLES;
/// Index of the first pressure coefficient among the private dofs.
pub const FIRST_PRESSURE: usize = PRIVATE - NP;

/// Dunavant's 6-point rule of degree 4 on a triangle (area normalised to 1): the points
/// `(a, a, 1 - 2a)` and permutations with weight `w` for each `(a, w)` (D. A. Dunavant, *Int.
/// J. Numer. Methods Eng.* 21, 1985, 1129-1148).
const DUNAVANT4: [(f64, f64); 2] = [
    (0.445_948_490_915_964_9, 0.223_381_589_678_011_47),
    (0.091_576_213_509_770_74, 0.109_951_743_655_321_87),
];

/// Tables of one macro element (one diagonal direction).
#[derive(Debug, Clone)]
pub struct Reference {
    /// Diagonal from `(1, 0)` to `(0, 1)` instead of `(0, 0)` to `(1, 1)`.
    pub flipped: bool,
    /// Parent coordinates of the nodes.
    pub node_xi: [[f64; 2]; NODES],
    /// The macro nodes of each triangle: vertices 0, 1, 2, then the midpoints of the edges
    /// 01, 12, 20.
    pub tri: [[usize; 6]; TRIANGLES],
    /// Weights (parent, summing to 1 over the rectangle); point `g` is in triangle `g / 6`.
    pub w: [f64; POINTS],
    /// Parent coordinates of the points.
    pub xi: [f64; POINTS],
    /// Parent coordinates of the points.
    pub eta: [f64; POINTS],
    /// `N_i` of the point's triangle's six nodes.
    pub n: [[f64; 6]; POINTS],
    /// `dN_i / dxi`.
    pub dxi: [[f64; 6]; POINTS],
    /// `dN_i / deta`.
    pub deta: [[f64; 6]; POINTS],
    /// Pressure basis `(1, L1 - 1/3, L2 - 1/3)`.
    pub psi: [[f64; 3]; POINTS],
    /// `int N_a` over the rectangle (parent, summing to 1): consistent nodal weights of a
    /// uniform body load.
    pub load_weights: [f64; NODES],
}

impl Reference {
    /// The tables of the macro element with the given diagonal.
    pub fn new(flipped: bool) -> Self {
        // Node positions in twelfths of the parent square: every node of the split is on
        // that lattice, so nodes shared by triangles are found exactly.
        let mut pos: Vec<[i64; 2]> = Vec::with_capacity(NODES);
        for j in 0..3 {
            for i in 0..3 {
                pos.push([6 * i, 6 * j]);
            }
        }
        let mut id = |p: [i64; 2]| match pos.iter().position(|q| *q == p) {
            Some(i) => i,
            None => {
                pos.push(p);
                pos.len() - 1
            }
        };
        let (c00, c10, c01, c11) = ([0, 0], [12, 0], [0, 12], [12, 12]);
        let halves = if flipped {
            [[c00, c10, c01], [c10, c11, c01]]
        } else {
            [[c00, c10, c11], [c00, c11, c01]]
        };
        let mid = |a: [i64; 2], b: [i64; 2]| [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
        let mut tri = [[0usize; 6]; TRIANGLES];
        let mut t = 0;
        for [a, b, c] in halves {
            let g = [(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3];
            for [p, q] in [[a, b], [b, c], [c, a]] {
                tri[t] = [
                    id(p),
                    id(q),
                    id(g),
                    id(mid(p, q)),
                    id(mid(q, g)),
                    id(mid(g, p)),
                ];
                t += 1;
            }
        }
        debug_assert_eq!(pos.len(), NODES);
        let mut node_xi = [[0.0; 2]; NODES];
        for (x, p) in node_xi.iter_mut().zip(&pos) {
            *x = [p[0] as f64 / 12.0, p[1] as f64 / 12.0];
        }
        let mut r = Self {
            flipped,
            node_xi,
            tri,
            w: [0.0; POINTS],
            xi: [0.0; POINTS],
            eta: [0.0; POINTS],
            n: [[0.0; 6]; POINTS],
            dxi: [[0.0; 6]; POINTS],
            deta: [[0.0; 6]; POINTS],
            psi: [[0.0; 3]; POINTS],
            load_weights: [0.0; NODES],
        };
        let mut g = 0;
        for (t, nodes) in tri.iter().enumerate() {
            let v = [node_xi[nodes[0]], node_xi[nodes[1]], node_xi[nodes[2]]];
            let two_a = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1])
                - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
            // grad L_i = (y_j - y_k, x_k - x_j) / 2A over the cyclic (i, j, k).
            let dl: [[f64; 2]; 3] = std::array::from_fn(|i| {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                [(v[j][1] - v[k][1]) / two_a, (v[k][0] - v[j][0]) / two_a]
            });
            for &(a, wq) in &DUNAVANT4 {
                for perm in 0..3 {
                    let mut l = [a; 3];
                    l[perm] = 1.0 - 2.0 * a;
                    r.w[g] = wq * two_a.abs() / 2.0;
                    r.xi[g] = (0..3).map(|i| l[i] * v[i][0]).sum();
                    r.eta[g] = (0..3).map(|i| l[i] * v[i][1]).sum();
                    let edges = [(0, 1), (1, 2), (2, 0)];
                    for i in 0..3 {
                        r.n[g][i] = l[i] * (2.0 * l[i] - 1.0);
                        r.dxi[g][i] = (4.0 * l[i] - 1.0) * dl[i][0];
                        r.deta[g][i] = (4.0 * l[i] - 1.0) * dl[i][1];
                        let (p, q) = edges[i];
                        r.n[g][3 + i] = 4.0 * l[p] * l[q];
                        r.dxi[g][3 + i] = 4.0 * (l[p] * dl[q][0] + l[q] * dl[p][0]);
                        r.deta[g][3 + i] = 4.0 * (l[p] * dl[q][1] + l[q] * dl[p][1]);
                    }
                    r.psi[g] = [1.0, l[1] - 1.0 / 3.0, l[2] - 1.0 / 3.0];
                    for (i, &a) in nodes.iter().enumerate() {
                        r.load_weights[a] += r.w[g] * r.n[g][i];
                    }
                    debug_assert_eq!(g / 6, t);
                    g += 1;
                }
            }
        }
        r
    }
}

/// The displacement of macro node `a` (grid nodes from `ue`, inner nodes from `pe`).
#[inline]
fn node_u(ue: &[f64], pe: &[f64], a: usize) -> [f64; 2] {
    if a < GRID_NODES {
        [ue[2 * a], ue[2 * a + 1]]
    } else {
        let b = a - GRID_NODES;
        [pe[2 * b], pe[2 * b + 1]]
    }
}

/// `F` at point `g`.
#[inline]
fn deformation(r: &Reference, g: usize, geo: &Geometry, ue: &[f64], pe: &[f64]) -> [f64; 4] {
    let (cx, cy) = (1.0 / geo.hx, 1.0 / geo.hy);
    let nodes = &r.tri[g / 6];
    let mut f = [1.0, 0.0, 0.0, 1.0];
    for (i, &a) in nodes.iter().enumerate() {
        let (gx, gy) = (r.dxi[g][i] * cx, r.deta[g][i] * cy);
        let [ux, uy] = node_u(ue, pe, a);
        f[0] += ux * gx;
        f[1] += ux * gy;
        f[2] += uy * gx;
        f[3] += uy * gy;
    }
    f
}

/// The smallest principal stretch of `F` over the element's points.
pub fn min_principal_stretch(r: &Reference, geo: &Geometry, ue: &[f64], pe: &[f64]) -> f64 {
    (0..POINTS)
        .map(|g| super::element::smallest_stretch(deformation(r, g, geo, ue, pe)))
        .fold(f64::INFINITY, f64::min)
}

/// Element Lagrangian, gradient `ge` (length [`NL`]: the grid displacements, then the
/// private dofs) and Hessian `ke` (row-major `NL x NL`), each only if given. `ue`: the
/// [`NU_GRID`] grid displacements; `pe`: the [`PRIVATE`] private dofs (inner displacements,
/// then the pressure coefficients with the reference pressure 1 already added to each `c0`).
pub fn evaluate(
    r: &Reference,
    geo: &Geometry,
    ue: &[f64],
    pe: &[f64],
    mut ge: Option<&mut [f64]>,
    mut ke: Option<&mut [f64]>,
) -> Result<f64, Inverted> {
    let (cx, cy) = (1.0 / geo.hx, 1.0 / geo.hy);
    let jac = geo.hx * geo.hy * geo.s;
    let mut energy = 0.0;
    let mut gx = [0.0; 6];
    let mut gy = [0.0; 6];
    for g in 0..POINTS {
        let t = g / 6;
        let nodes = &r.tri[t];
        for i in 0..6 {
            gx[i] = r.dxi[g][i] * cx;
            gy[i] = r.deta[g][i] * cy;
        }
        let f = deformation(r, g, geo, ue, pe);
        let psi = &r.psi[g];
        let pc = &pe[FIRST_PRESSURE + 3 * t..FIRST_PRESSURE + 3 * t + 3];
        let pi = pc[0] * psi[0] + pc[1] * psi[1] + pc[2] * psi[2];
        let w = r.w[g] * jac;
        energy += super::element::add_point(
            &f,
            pi,
            w,
            &gx,
            &gy,
            |i| nodes[i],
            psi,
            2 * NODES + 3 * t,
            NL,
            ge.as_deref_mut(),
            ke.as_deref_mut(),
        )
        .map_err(|det| Inverted { point: g, det })?;
    }
    Ok(energy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_split_has_its_nodes_triangles_and_a_degree_4_rule() {
        for flipped in [false, true] {
            let r = Reference::new(flipped);
            // Six triangles of area 1/6 each; every node is used; the inner nodes are inside.
            let mut used = [false; NODES];
            for t in 0..TRIANGLES {
                let area: f64 = (6 * t..6 * t + 6).map(|g| r.w[g]).sum();
                assert!((area - 1.0 / 6.0).abs() < 1e-15, "triangle {t}: {area}");
                r.tri[t].iter().for_each(|&a| used[a] = true);
            }
            assert!(used.iter().all(|&u| u));
            for x in &r.node_xi[GRID_NODES..] {
                assert!(x[0] > 0.0 && x[0] < 1.0 && x[1] > 0.0 && x[1] < 1.0);
            }
            // Degree 4 exactly: int xi^m eta^n over the unit square = 1 / ((m + 1)(n + 1)).
            for m in 0..=4 {
                for n in 0..=4 - m {
                    let s: f64 = (0..POINTS)
                        .map(|g| r.w[g] * r.xi[g].powi(m) * r.eta[g].powi(n))
                        .sum();
                    let e = 1.0 / ((m + 1) * (n + 1)) as f64;
                    assert!((s - e).abs() < 1e-15, "{flipped} x^{m} y^{n}: {s} vs {e}");
                }
            }
            // The shape functions reproduce quadratics and their gradients (partition of
            // unity, xi eta): sum_a N_a f(X_a) = f, sum_a dN_a f(X_a) = df.
            for g in 0..POINTS {
                let nodes = &r.tri[g / 6];
                let q = |x: [f64; 2]| 1.0 + 2.0 * x[0] - x[1] + 3.0 * x[0] * x[1] - x[1] * x[1];
                let (mut v, mut dx, mut dy) = (0.0, 0.0, 0.0);
                for (i, &a) in nodes.iter().enumerate() {
                    let fa = q(r.node_xi[a]);
                    v += r.n[g][i] * fa;
                    dx += r.dxi[g][i] * fa;
                    dy += r.deta[g][i] * fa;
                }
                let (x, y) = (r.xi[g], r.eta[g]);
                assert!((v - q([x, y])).abs() < 1e-14);
                assert!((dx - (2.0 + 3.0 * y)).abs() < 1e-13);
                assert!((dy - (-1.0 + 3.0 * x - 2.0 * y)).abs() < 1e-13);
            }
            // Vertex weights of P2 on a triangle are 0, edge weights 1/3 of its area.
            let total: f64 = r.load_weights.iter().sum();
            assert!((total - 1.0).abs() < 1e-15);
            // Corners 0; midpoints of the rectangle's sides 1/18 (one triangle), its centre
            // 1/9 (the diagonal's midpoint, two triangles).
            for (a, c) in [
                (0, 0.0),
                (2, 0.0),
                (8, 0.0),
                (1, 1.0 / 18.0),
                (4, 1.0 / 9.0),
            ] {
                assert!((r.load_weights[a] - c).abs() < 1e-15, "node {a}");
            }
        }
    }
}
