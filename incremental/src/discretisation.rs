//! The discrete equilibrium problem of a [`Scene`]: mesh, dof map, energy, residual, tangent.
//!
//! Total potential (theory Sec. 5), nondimensional in `mu B H L`:
//! `Pi(u, p) = sum_e int Phi(a, gamma, kappa) dX^ - W_fixed(u) - p W_ref(u)`,
//! residual `R = dPi/du`, tangent `K = d^2 Pi / du^2` (symmetric, banded), `dR/dp = -dW_ref/du`.
//!
//! Elements (see [`crate::scene::Resolution`]):
//! - shearable laws: Lagrange elements of degree `p` for `(u, v, phi)` with `p`-point Gauss
//!   (uniform reduced integration), which removes shear locking for any `L/H`; the energy error
//!   is `O(h^p)` and critical loads converge as `O(h^(2p))`;
//! - unshearable laws (`gamma = 0` exactly): cubic Hermite elements for `(u, v)` with nodal
//!   dofs `(u, u', v, v')`, `phi = atan2(y', x')`, 3-point Gauss; critical loads `O(h^4)`.
//!
//! Storage is O(1) per element: the mesh is uniform, the shape functions are tabulated once at
//! the reference Gauss points (`element::Reference`) and interior nodes own
//! consecutive unknowns, so only the two end nodes carry explicit (support) dof maps. The
//! element kernels are in the crate's private `element` module.

use crate::band::BandMatrix;
use crate::element::{self, Reference, Work, MAX_LOCAL};
use crate::kinematics::{self, StrainPoint};
use crate::problem::DiscreteProblem;
pub use crate::problem::Discretisation;
use crate::quadrature::gauss_legendre;
use crate::scene::{End, LoadKind, Scene, SceneError, Support};
use crate::shape;
use nalgebra::Vector4;
use softbeam_model::{
    Constraint, EulerBernoulli, LawKind, LawLimit, SectionLaw, Strain, Timoshenko,
};
use thiserror::Error;

/// An element kernel of [`BeamDiscretisation`]'s loop: `(reference, h, s, law, local dofs,
/// what to do with the tangent, work) -> energy` ([`element::timoshenko`],
/// [`element::hermite`]).
trait ElementKernel<L: ?Sized>:
    Fn(
    &Reference,
    f64,
    f64,
    &L,
    &[f64],
    element::TangentOut<'_>,
    &mut Work,
) -> Result<f64, element::GaussLimit>
{
}

impl<L: ?Sized, F> ElementKernel<L> for F where
    F: Fn(
        &Reference,
        f64,
        f64,
        &L,
        &[f64],
        element::TangentOut<'_>,
        &mut Work,
    ) -> Result<f64, element::GaussLimit>
{
}

/// [`BeamDiscretisation`]'s element loop compiled with the tangent.
const WITH_TANGENT: u8 = 1;
/// ... compiled without it.
const WITHOUT_TANGENT: u8 = 2;
/// ... with the tangent decided at run time.
const RUNTIME_TANGENT: u8 = 0;

/// Which element family a scene uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Lagrange `(u, v, phi)` of the given degree; 3 dofs per node.
    Timoshenko {
        /// Polynomial degree.
        order: usize,
    },
    /// Cubic Hermite `(u, u', v, v')`; 4 dofs per node.
    EulerBernoulli,
}

impl Family {
    /// Dofs per node.
    pub fn node_dofs(self) -> usize {
        match self {
            Family::Timoshenko { .. } => 3,
            Family::EulerBernoulli => 4,
        }
    }
}

/// A state outside the law's domain, met while evaluating the discrete problem.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("law limit at X/L = {x:.6} (element {element}): {limit}")]
pub struct EvalError {
    /// Element index.
    pub element: usize,
    /// Position `X / L` of the Gauss point.
    pub x: f64,
    /// The limit.
    pub limit: LawLimit,
}

/// What [`crate::DiscreteProblem::evaluate`] should compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Need {
    /// The residual `R`.
    pub residual: bool,
    /// The tangent `K`.
    pub tangent: bool,
}

/// One evaluation of the discrete problem.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Total potential `Pi`.
    pub energy: f64,
    /// Residual `R = dPi/du` (empty if not asked).
    pub residual: Vec<f64>,
    /// Tangent `K` (if asked).
    pub tangent: Option<BandMatrix>,
}

/// Local dof -> list of (global dof, coefficient).
type DofMap = Vec<(usize, f64)>;

/// The dof map, in O(1) memory: an interior node `n` owns the `nd` consecutive unknowns from
/// `left_count + (n - 1) nd` (identity, coefficient 1); only the two end nodes, whose supports
/// leave a subspace free, carry explicit maps.
#[derive(Debug, Clone)]
struct DofLayout {
    /// Dofs per node.
    nd: usize,
    /// Number of nodes.
    nn: usize,
    /// Node 0: per node component, its (global dof, coefficient) list.
    left: Vec<DofMap>,
    /// Node `nn - 1`.
    right: Vec<DofMap>,
    /// Number of unknowns node 0 owns.
    left_count: usize,
}

impl DofLayout {
    /// First unknown of interior node `n` (`0 < n < nn - 1`).
    #[inline]
    fn first(&self, n: usize) -> usize {
        self.left_count + (n - 1) * self.nd
    }

    /// Calls `f(global, coefficient)` for each unknown that component `k` of node `n` depends on.
    #[inline]
    fn for_each(&self, n: usize, k: usize, mut f: impl FnMut(usize, f64)) {
        if n == 0 {
            self.left[k].iter().for_each(|&(g, c)| f(g, c));
        } else if n == self.nn - 1 {
            self.right[k].iter().for_each(|&(g, c)| f(g, c));
        } else {
            f(self.first(n) + k, 1.0);
        }
    }

    /// The (global dof, coefficient) list of component `k` of node `n`.
    fn node_map(&self, n: usize, k: usize) -> DofMap {
        let mut m = Vec::new();
        self.for_each(n, k, |g, c| m.push((g, c)));
        m
    }
}

/// Most (global dof, coefficient) entries one local dof can have: one per free column of its
/// node's support basis (at most 4).
const MAX_ENTRIES: usize = 4 * MAX_LOCAL;

/// The dof map of one element on the stack: local dof `l` depends on
/// `entries[start[l]..start[l + 1]]`.
struct LocalMap {
    nloc: usize,
    start: [usize; MAX_LOCAL + 1],
    entries: [(usize, f64); MAX_ENTRIES],
}

impl LocalMap {
    #[inline]
    fn dof(&self, l: usize) -> &[(usize, f64)] {
        &self.entries[self.start[l]..self.start[l + 1]]
    }

    /// Local values `d_l = sum c u[g]`.
    fn gather(&self, u: &[f64]) -> [f64; MAX_LOCAL] {
        let mut d = [0.0; MAX_LOCAL];
        for (l, v) in d[..self.nloc].iter_mut().enumerate() {
            *v = self.dof(l).iter().map(|&(g, c)| c * u[g]).sum();
        }
        d
    }
}

/// A couple on a Hermite end node: the maps of its `(u', v')` dofs and `C / s`.
type EndCouple = ([DofMap; 2], f64);

/// A linear-in-`u` load vector and the nonlinear end-couple potentials (Hermite elements).
#[derive(Debug, Clone, Default)]
struct LoadSet {
    linear: Vec<f64>,
    /// The indices of the non-zero entries of `linear` when they are few (point and end
    /// loads), so that applying the load costs O(1) instead of O(ndof); `None`: dense.
    sparse: Option<Vec<usize>>,
    moments: Vec<EndCouple>,
}

impl LoadSet {
    /// Calls `f(g, f_g)` for every non-zero entry of the linear load (all entries if dense).
    #[inline]
    fn for_each_linear(&self, mut f: impl FnMut(usize, f64)) {
        match &self.sparse {
            Some(idx) => idx.iter().for_each(|&g| f(g, self.linear[g])),
            None => self.linear.iter().enumerate().for_each(|(g, &v)| f(g, v)),
        }
    }
}

/// The discretised beam scene: implements the equilibrium problem ([`DiscreteProblem`]).
#[derive(Debug, Clone)]
pub struct BeamDiscretisation {
    scene: Scene,
    law: &'static dyn SectionLaw,
    family: Family,
    /// Nodal positions `X / L`.
    nodes: Vec<f64>,
    /// Lagrange degree (1 for Hermite): element `e` has nodes `e order ..= (e + 1) order`.
    order: usize,
    /// Number of elements.
    ne: usize,
    layout: DofLayout,
    /// Shape functions at the reference Gauss points.
    reference: Reference,
    ndof: usize,
    kd: usize,
    fixed: LoadSet,
    scaled: LoadSet,
}

/// How a [`Support::Platen`] end moves: axially (loaded) and transversely (unless it holds
/// the rigid transverse translation).
#[derive(Debug, Clone, Copy, Default)]
struct PlatenFreedom {
    axial: bool,
    transverse: bool,
}

/// Local column basis of the dofs a support leaves free, per family (rows = node dofs).
/// `platen`: the freedoms of a [`Support::Platen`] end (ignored for other supports).
fn support_basis(family: Family, support: &Support, platen: PlatenFreedom) -> Vec<Vec<f64>> {
    // Each inner Vec is one free column of T (length = node dofs).
    match (family, *support) {
        (Family::Timoshenko { .. }, Support::Platen) => {
            let mut cols = Vec::new();
            if platen.axial {
                cols.push(vec![1.0, 0.0, 0.0]);
            }
            if platen.transverse {
                cols.push(vec![0.0, 1.0, 0.0]);
            }
            cols
        }
        // Hermite (u, u', v, v'): phi = 0 <=> v' = 0; u' (the stretch) stays free.
        (Family::EulerBernoulli, Support::Platen) => {
            let mut cols = vec![vec![0.0, 1.0, 0.0, 0.0]];
            if platen.axial {
                cols.push(vec![1.0, 0.0, 0.0, 0.0]);
            }
            if platen.transverse {
                cols.push(vec![0.0, 0.0, 1.0, 0.0]);
            }
            cols
        }
        (Family::Timoshenko { .. }, Support::Free) => vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ],
        (Family::Timoshenko { .. }, Support::Clamped) => vec![],
        (Family::Timoshenko { .. }, Support::Pinned) => vec![vec![0.0, 0.0, 1.0]],
        (Family::Timoshenko { .. }, Support::Sliding { direction: d }) => {
            vec![vec![d[0], d[1], 0.0], vec![0.0, 0.0, 1.0]]
        }
        (Family::Timoshenko { .. }, Support::SlidingClamp { direction: d }) => {
            vec![vec![d[0], d[1], 0.0]]
        }
        // Hermite node dofs (u, u', v, v'); phi = 0 <=> v' = 0 (x' > 0).
        (Family::EulerBernoulli, Support::Free) => (0..4)
            .map(|k| (0..4).map(|i| if i == k { 1.0 } else { 0.0 }).collect())
            .collect(),
        (Family::EulerBernoulli, Support::Clamped) => vec![vec![0.0, 1.0, 0.0, 0.0]],
        (Family::EulerBernoulli, Support::Pinned) => {
            vec![vec![0.0, 1.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 1.0]]
        }
        (Family::EulerBernoulli, Support::Sliding { direction: d }) => vec![
            vec![d[0], 0.0, d[1], 0.0],
            vec![0.0, 1.0, 0.0, 0.0],
            vec![0.0, 0.0, 0.0, 1.0],
        ],
        (Family::EulerBernoulli, Support::SlidingClamp { direction: d }) => {
            vec![vec![d[0], 0.0, d[1], 0.0], vec![0.0, 1.0, 0.0, 0.0]]
        }
    }
}

impl BeamDiscretisation {
    /// Validates the scene, builds the mesh and dof map, assembles the load vectors and checks
    /// that the supports prevent rigid-body motion.
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        let d = Self::build(scene)?;
        // Whether the supports leave a rigid-body mode free does not depend on the mesh or the
        // slenderness: check on a 2-element probe at L/H = 1 so that stiffness ratios are O(1).
        let mut probe_scene = d.scene.clone();
        probe_scene.slenderness = 1.0;
        probe_scene.resolution.elements = 2;
        // End forces stay: they decide whether a platen moves axially (they do not enter
        // the tangent).
        probe_scene
            .loads
            .retain(|l| matches!(l.kind, LoadKind::EndForce { .. }));
        Self::build(&probe_scene)?.check_supports()?;
        Ok(d)
    }

    fn build(scene: &Scene) -> Result<Self, SceneError> {
        let scene = scene.validated()?;
        let law = scene.law.law();
        let family = match (law.shear(), law.extension()) {
            (Constraint::Free, Constraint::Free) => Family::Timoshenko {
                order: scene.resolution.order,
            },
            (Constraint::Fixed, Constraint::Free) => Family::EulerBernoulli,
            _ => {
                return Err(SceneError::UnsupportedLaw {
                    law: scene.law,
                    reason: "inextensible laws are not discretised; use an extensible one",
                })
            }
        };
        let ne = scene.resolution.elements;
        let order = match family {
            Family::Timoshenko { order } => order,
            Family::EulerBernoulli => 1,
        };
        let nn = ne * order + 1;
        let nodes: Vec<f64> = (0..nn).map(|i| i as f64 / (nn - 1) as f64).collect();
        let nd = family.node_dofs();
        // Dof map: supports act on the end nodes only; interior nodes own `nd` unknowns each.
        // A platen removes the rigid transverse translation when the other end leaves it free.
        let hold_left = scene.left == Support::Platen && !scene.right.fixes_transverse();
        let hold_right =
            scene.right == Support::Platen && !hold_left && !scene.left.fixes_transverse();
        let platen = |end: End, hold: bool| PlatenFreedom {
            axial: Support::loaded_axially(&scene.loads, end),
            transverse: !hold,
        };
        let end_map = |sup: &Support, pf: PlatenFreedom, next: &mut usize| -> Vec<DofMap> {
            let mut local: Vec<DofMap> = vec![Vec::new(); nd];
            for col in &support_basis(family, sup, pf) {
                for (k, &c) in col.iter().enumerate() {
                    if c != 0.0 {
                        local[k].push((*next, c));
                    }
                }
                *next += 1;
            }
            local
        };
        let mut next = 0usize;
        let left = end_map(&scene.left, platen(End::Left, hold_left), &mut next);
        let left_count = next;
        next += (nn - 2) * nd;
        let right = end_map(&scene.right, platen(End::Right, hold_right), &mut next);
        let ndof = next;
        let layout = DofLayout {
            nd,
            nn,
            left,
            right,
            left_count,
        };
        let reference = match family {
            Family::Timoshenko { order } => Reference::lagrange(order),
            Family::EulerBernoulli => Reference::hermite(),
        };
        let mut d = Self {
            scene,
            law,
            family,
            nodes,
            order,
            ne,
            layout,
            reference,
            ndof,
            kd: 0,
            fixed: LoadSet::default(),
            scaled: LoadSet::default(),
        };
        // Half-bandwidth: the widest spread of unknowns one element couples.
        // Elements 1..ne-2 all couple the same spread.
        d.kd = [0, 1.min(ne - 1), ne - 1]
            .into_iter()
            .map(|e| {
                let m = d.local_map(e);
                let gl = m.entries[..m.start[m.nloc]].iter().map(|&(g, _)| g);
                match (gl.clone().min(), gl.max()) {
                    (Some(lo), Some(hi)) => hi - lo,
                    _ => 0,
                }
            })
            .max()
            .unwrap_or(0);
        d.fixed = d.load_set(true);
        d.scaled = d.load_set(false);
        Ok(d)
    }

    /// The validated scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The section law.
    pub fn law(&self) -> &'static dyn SectionLaw {
        self.law
    }

    /// The element family.
    pub fn family(&self) -> Family {
        self.family
    }

    /// Number of unknowns.
    pub fn ndof(&self) -> usize {
        self.ndof
    }

    /// Half-bandwidth of the tangent.
    pub fn bandwidth(&self) -> usize {
        self.kd
    }

    /// Nodal positions `X / L`.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// Slenderness `s = L / H`.
    pub fn slenderness(&self) -> f64 {
        self.scene.slenderness
    }

    fn check_supports(&self) -> Result<(), SceneError> {
        // The tangent at the reference state with the linear elastica must be positive
        // definite: otherwise a rigid-body motion (or a support mechanism) is free. A free
        // mode shows as a pivot at round-off level of the diagonal.
        let probe = self;
        let lin_law = if self.family == Family::EulerBernoulli {
            LawKind::LinearUnshearable
        } else {
            LawKind::Linear
        };
        let mut k = BandMatrix::zeros(self.ndof, self.kd);
        let u = vec![0.0; self.ndof];
        let need = Need {
            residual: false,
            tangent: true,
        };
        let ok = self.ndof > 0
            && probe.assemble(lin_law, &u, 0.0, need, Some(&mut k)).is_ok()
            && k.ldlt()
                .map(|f| {
                    let dmax = k.diagonal().iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    f.pivots().iter().all(|&d| d > 1e-9 * dmax)
                })
                .unwrap_or(false);
        if ok {
            Ok(())
        } else {
            Err(SceneError::Mechanism {
                left: self.scene.left,
                right: self.scene.right,
            })
        }
    }

    fn load_set(&self, fixed: bool) -> LoadSet {
        let mut set = LoadSet {
            linear: vec![0.0; self.ndof],
            sparse: None,
            moments: Vec::new(),
        };
        let s = self.scene.slenderness;
        let (iu, iv, iphi) = match self.family {
            Family::Timoshenko { .. } => (0, 1, 2),
            Family::EulerBernoulli => (0, 2, usize::MAX),
        };
        let last = self.nodes.len() - 1;
        let add_node = |set: &mut LoadSet, node: usize, k: usize, v: f64| {
            self.layout.for_each(node, k, |g, c| set.linear[g] += c * v);
        };
        for load in self.scene.loads.iter().filter(|l| l.fixed == fixed) {
            match load.kind {
                LoadKind::EndForce { end, force } => {
                    let n = if end == End::Left { 0 } else { last };
                    add_node(&mut set, n, iu, force[0]);
                    add_node(&mut set, n, iv, force[1]);
                }
                LoadKind::EndMoment { end, moment } => {
                    let n = if end == End::Left { 0 } else { last };
                    match self.family {
                        Family::Timoshenko { .. } => add_node(&mut set, n, iphi, moment / s),
                        Family::EulerBernoulli => set.moments.push((
                            [self.layout.node_map(n, 1), self.layout.node_map(n, 3)],
                            moment / s,
                        )),
                    }
                }
                LoadKind::Distributed { force } => {
                    let (gx, gw) = gauss_legendre(6);
                    for e in 0..self.ne {
                        let (_, h) = self.geometry(e);
                        let map = self.local_map(e);
                        for (&xi, &w) in gx.iter().zip(&gw) {
                            let nv = self.value_rows(h, xi);
                            for l in 0..map.nloc {
                                let val = w * h / 2.0 * (nv.0[l] * force[0] + nv.1[l] * force[1]);
                                for &(g, c) in map.dof(l) {
                                    set.linear[g] += c * val;
                                }
                            }
                        }
                    }
                }
                LoadKind::PointForce { at, force } => {
                    let (e, xi) = self.locate(at);
                    let nv = self.value_rows(self.geometry(e).1, xi);
                    let map = self.local_map(e);
                    for l in 0..map.nloc {
                        let val = nv.0[l] * force[0] + nv.1[l] * force[1];
                        for &(g, c) in map.dof(l) {
                            set.linear[g] += c * val;
                        }
                    }
                }
            }
        }
        let nnz = set.linear.iter().filter(|v| **v != 0.0).count();
        if nnz <= self.ndof / 8 {
            set.sparse = Some((0..self.ndof).filter(|&g| set.linear[g] != 0.0).collect());
        }
        set
    }

    /// Start `X / L` and length `h` of element `e`.
    #[inline]
    fn geometry(&self, e: usize) -> (f64, f64) {
        let xa = self.nodes[e * self.order];
        (xa, self.nodes[(e + 1) * self.order] - xa)
    }

    /// Number of element-local dofs.
    fn nloc(&self) -> usize {
        (self.order + 1) * self.layout.nd
    }

    /// First unknown of element `e` if its dof map is the identity (no end node), else `None`.
    #[inline]
    fn plain_first(&self, e: usize) -> Option<usize> {
        (e > 0 && e + 1 < self.ne).then(|| self.layout.first(e * self.order))
    }

    /// The dof map of element `e` (nodes `e order ..= (e + 1) order`, node-major).
    fn local_map(&self, e: usize) -> LocalMap {
        let mut m = LocalMap {
            nloc: self.nloc(),
            start: [0; MAX_LOCAL + 1],
            entries: [(0, 0.0); MAX_ENTRIES],
        };
        let mut next = 0;
        for (i, node) in (e * self.order..=(e + 1) * self.order).enumerate() {
            for k in 0..self.layout.nd {
                self.layout.for_each(node, k, |g, c| {
                    m.entries[next] = (g, c);
                    next += 1;
                });
                m.start[i * self.layout.nd + k + 1] = next;
            }
        }
        m
    }

    /// The local dofs of element `e`.
    #[inline]
    fn gather(&self, e: usize, u: &[f64]) -> [f64; MAX_LOCAL] {
        match self.plain_first(e) {
            Some(g0) => {
                let mut d = [0.0; MAX_LOCAL];
                let n = self.nloc();
                d[..n].copy_from_slice(&u[g0..g0 + n]);
                d
            }
            None => self.local_map(e).gather(u),
        }
    }

    /// `X / L` of Gauss point `g` of an element starting at `xa` of length `h`.
    #[inline]
    fn gauss_x(&self, xa: f64, h: f64, g: usize) -> f64 {
        xa + (self.reference.xi[g] + 1.0) * h / 2.0
    }

    /// `B` (4 x nloc, dense rows) at Gauss point `g` of an element of length `h`: maps the
    /// element dofs to `q` (Timoshenko `(u', v', phi, phi')`, Hermite `(u', v', u'', v'')`),
    /// derivatives w.r.t. `X / L`. The same numbers as the assembly kernels use.
    fn b_gauss(&self, h: f64, g: usize) -> [[f64; MAX_LOCAL]; 4] {
        let rf = &self.reference;
        let mut b = [[0.0; MAX_LOCAL]; 4];
        match self.family {
            Family::Timoshenko { order } => {
                let ih = 1.0 / h;
                for i in 0..=order {
                    let d = rf.d1[g][i] * ih;
                    b[0][3 * i] = d;
                    b[1][3 * i + 1] = d;
                    b[2][3 * i + 2] = rf.n[g][i];
                    b[3][3 * i + 2] = d;
                }
            }
            Family::EulerBernoulli => {
                let (d1, d2) = rf.hermite_rows(g, h);
                hermite_b(&mut b, &d1, &d2);
            }
        }
        b
    }

    /// `q = B d` at Gauss point `g`.
    #[inline]
    fn q_gauss(&self, h: f64, g: usize, d: &[f64]) -> Vector4<f64> {
        if let Family::Timoshenko { order } = self.family {
            // `B`'s non-zero entries only, summed in the same order as the dense rows below
            // (whose other terms add exact zeros): the same `q` bit for bit, without
            // building `B` (the dense version was 420 instructions per point, most of the
            // continuation's convexity check).
            let rf = &self.reference;
            let ih = 1.0 / h;
            let mut q = [0.0f64; 4];
            for i in 0..=order {
                let di = rf.d1[g][i] * ih;
                q[0] += di * d[3 * i];
                q[1] += di * d[3 * i + 1];
                q[2] += rf.n[g][i] * d[3 * i + 2];
                q[3] += di * d[3 * i + 2];
            }
            return Vector4::new(q[0], q[1], q[2], q[3]);
        }
        let b = self.b_gauss(h, g);
        let n = self.nloc();
        let row = |r: usize| b[r][..n].iter().zip(d).map(|(a, b)| a * b).sum::<f64>();
        Vector4::new(row(0), row(1), row(2), row(3))
    }

    /// Element and parent coordinate of `X / L = x`.
    fn locate(&self, x: f64) -> (usize, f64) {
        let e = ((x * self.ne as f64).floor() as usize).min(self.ne - 1);
        let (xa, h) = self.geometry(e);
        let xi = (2.0 * (x - xa) / h - 1.0).clamp(-1.0, 1.0);
        (e, xi)
    }

    /// Interpolation rows for `u` and `v` at parent coordinate `xi` of an element of length `h`.
    fn value_rows(&self, h: f64, xi: f64) -> ([f64; MAX_LOCAL], [f64; MAX_LOCAL]) {
        let mut ru = [0.0; MAX_LOCAL];
        let mut rv = [0.0; MAX_LOCAL];
        match self.family {
            Family::Timoshenko { order } => {
                let (n, _) = shape::lagrange(order, xi);
                for (i, ni) in n.iter().enumerate() {
                    ru[3 * i] = *ni;
                    rv[3 * i + 1] = *ni;
                }
            }
            Family::EulerBernoulli => {
                let (n, _, _) = shape::hermite(h, xi);
                for (k, (a, b)) in [(0, 1), (4, 5)].iter().enumerate() {
                    ru[*a] = n[2 * k];
                    ru[*b] = n[2 * k + 1];
                    rv[*a + 2] = n[2 * k];
                    rv[*b + 2] = n[2 * k + 1];
                }
            }
        }
        (ru, rv)
    }

    fn strain_point(&self, q: &Vector4<f64>) -> StrainPoint {
        match self.family {
            Family::Timoshenko { .. } => kinematics::timoshenko(q, self.scene.slenderness),
            Family::EulerBernoulli => kinematics::euler_bernoulli(q, self.scene.slenderness),
        }
    }

    /// The strain alone at `q` (the same values as [`Self::strain_point`]'s; the Timoshenko
    /// family without its Jacobian and Hessians, which the per-point convexity check and the
    /// measures do not need).
    #[inline]
    fn strain_at(&self, q: &Vector4<f64>) -> Strain {
        match self.family {
            Family::Timoshenko { .. } => {
                kinematics::TimoshenkoPoint::new([q[0], q[1], q[2], q[3]], self.scene.slenderness)
                    .strain
            }
            Family::EulerBernoulli => self.strain_point(q).strain,
        }
    }

    /// Energy, residual and tangent of the law's internal energy plus the loads.
    pub fn evaluate(&self, u: &[f64], p: f64, need: Need) -> Result<Evaluation, EvalError> {
        self.evaluate_into(u, p, need, None)
    }

    /// [`Self::evaluate`] with the tangent assembled into `spare`'s storage where it has the
    /// band's shape ([`DiscreteProblem::evaluate_reusing`]).
    fn evaluate_into(
        &self,
        u: &[f64],
        p: f64,
        need: Need,
        spare: Option<BandMatrix>,
    ) -> Result<Evaluation, EvalError> {
        let mut k = need
            .tangent
            .then(|| BandMatrix::zeros_reusing(self.ndof, self.kd, spare));
        let (mut energy, mut r) = self.assemble(self.scene.law, u, p, need, k.as_mut())?;
        // Loads: W = (f_fixed + p f_ref) . u  +  nonlinear end couples (Hermite).
        for (set, scale) in [(&self.fixed, 1.0), (&self.scaled, p)] {
            if scale == 0.0 {
                continue;
            }
            set.for_each_linear(|g, f| {
                energy -= scale * f * u[g];
                if need.residual {
                    r[g] -= scale * f;
                }
            });
            for (maps, c) in &set.moments {
                let (phi, grad, hess) = end_angle(maps, u);
                energy -= scale * c * phi;
                if need.residual {
                    for (i, m) in maps.iter().enumerate() {
                        for &(g, cg) in m {
                            r[g] -= scale * c * grad[i] * cg;
                        }
                    }
                }
                if let Some(k) = k.as_mut() {
                    for (i, mi) in maps.iter().enumerate() {
                        for (j, mj) in maps.iter().enumerate() {
                            for &(gi, ci) in mi {
                                for &(gj, cj) in mj {
                                    if gi >= gj {
                                        k.add(gi, gj, -scale * c * hess[i][j] * ci * cj);
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(Evaluation {
            energy,
            residual: r,
            tangent: k,
        })
    }

    /// `dR/dp = -dW_ref/du` at `u`.
    pub fn load_derivative(&self, u: &[f64]) -> Vec<f64> {
        let mut d: Vec<f64> = self.scaled.linear.iter().map(|f| -f).collect();
        for (maps, c) in &self.scaled.moments {
            let (_, grad, _) = end_angle(maps, u);
            for (i, m) in maps.iter().enumerate() {
                for &(g, cg) in m {
                    d[g] -= c * grad[i] * cg;
                }
            }
        }
        d
    }

    /// The reference load vector `f_ref` (linear part), for scaling norms.
    pub fn reference_load(&self) -> &[f64] {
        &self.scaled.linear
    }

    /// The fixed load vector (linear part).
    pub fn fixed_load(&self) -> &[f64] {
        &self.fixed.linear
    }

    /// The law's part of the energy, residual and tangent: for each element, the kernel of
    /// [`crate::element`] (`w Phi`, `w B^T J^T f`, `w B^T (J^T C J + sum f_i H_i) B` per Gauss
    /// point), then the scatter. Interior elements (identity dof map) are added straight into
    /// the band columns (the Lagrange kernels put each entry there themselves,
    /// [`element::BandSink`]; the Hermite kernel's local block is added column by column);
    /// the two end elements go through their support maps, `K += T^T k_e T`. Without
    /// `need.tangent` no Hessian work is done (the line-search trial). No allocation besides
    /// the output residual.
    ///
    /// Cost: `O(ne)`; per quadratic Timoshenko element ~2 x 250 flops and 2 law evaluations
    /// with the tangent, ~2 x 40 flops and 2 law evaluations without.
    fn assemble(
        &self,
        law: LawKind,
        u: &[f64],
        _p: f64,
        need: Need,
        k: Option<&mut BandMatrix>,
    ) -> Result<(f64, Vec<f64>), EvalError> {
        let mut r = if need.residual {
            vec![0.0; self.ndof]
        } else {
            Vec::new()
        };
        let tangent = need.tangent && k.is_some();
        // The paper's law and its unshearable form, the scenes' defaults, are inlined into
        // the kernels (the same operations as through the trait object, so the same bits);
        // the other laws are called through it.
        let energy = self.in_kernel_context(
            #[inline(always)]
            || match law {
                LawKind::Timoshenko => self.assemble_family(&Timoshenko, u, tangent, &mut r, k),
                LawKind::EulerBernoulli => {
                    self.assemble_family(&EulerBernoulli, u, tangent, &mut r, k)
                }
                _ => self.assemble_family(law.law(), u, tangent, &mut r, k),
            },
        )?;
        Ok((energy, r))
    }

    /// Runs `f` compiled for AVX2 (x86-64-v3, detected at run time by `pulp`) where the CPU
    /// has it, else as is. The kernels inlined into `f` then use 4-wide vectors; Rust never
    /// contracts a multiply and an add into a fused one, so the results are bit for bit those
    /// of the portable build.
    #[inline(always)]
    fn in_kernel_context<R>(&self, f: impl FnOnce() -> R) -> R {
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return simd.vectorize(f);
        }
        f()
    }

    /// The element loop of [`Self::assemble`] for the mesh's family.
    #[inline(always)]
    fn assemble_family<L: SectionLaw + ?Sized>(
        &self,
        law: &L,
        u: &[f64],
        tangent: bool,
        r: &mut [f64],
        mut k: Option<&mut BandMatrix>,
    ) -> Result<f64, EvalError> {
        let r = &mut *r;
        match self.family {
            Family::Timoshenko { order: 1 } => self.assemble_with::<6, true, L>(
                law,
                u,
                tangent,
                r,
                k.as_deref_mut(),
                #[inline(always)]
                |rf, h, s, law, d, out, wk| {
                    element::timoshenko::<2, 4, L>(rf, h, s, law, d, out, wk)
                },
            ),
            Family::Timoshenko { order: 2 } => self.assemble_with::<9, true, L>(
                law,
                u,
                tangent,
                r,
                k.as_deref_mut(),
                #[inline(always)]
                |rf, h, s, law, d, out, wk| {
                    element::timoshenko::<3, 8, L>(rf, h, s, law, d, out, wk)
                },
            ),
            Family::Timoshenko { order: 3 } => self.assemble_with::<12, true, L>(
                law,
                u,
                tangent,
                r,
                k.as_deref_mut(),
                #[inline(always)]
                |rf, h, s, law, d, out, wk| {
                    element::timoshenko::<4, 12, L>(rf, h, s, law, d, out, wk)
                },
            ),
            Family::Timoshenko { .. } => self.assemble_with::<15, true, L>(
                law,
                u,
                tangent,
                r,
                k.as_deref_mut(),
                #[inline(always)]
                |rf, h, s, law, d, out, wk| {
                    element::timoshenko::<5, 16, L>(rf, h, s, law, d, out, wk)
                },
            ),
            Family::EulerBernoulli => self.assemble_with::<8, false, L>(
                law,
                u,
                tangent,
                r,
                k,
                #[inline(always)]
                |rf, h, s, law, d, out, wk| element::hermite(rf, h, s, law, d, out.wanted(), wk),
            ),
        }
    }

    /// The element loop of [`BeamDiscretisation::assemble`] for one kernel with `NL` local
    /// dofs. `r` is empty when the residual is not asked. With `DIRECT` the kernel adds an
    /// interior element's tangent straight into the band when given the band's columns
    /// ([`element::BandSink`]); otherwise, and for the end elements, it fills [`Work::ke`]
    /// and the loop scatters it.
    #[inline(always)]
    fn assemble_with<const NL: usize, const DIRECT: bool, L: SectionLaw + ?Sized>(
        &self,
        law: &L,
        u: &[f64],
        tangent: bool,
        r: &mut [f64],
        k: Option<&mut BandMatrix>,
        kernel: impl ElementKernel<L>,
    ) -> Result<f64, EvalError> {
        // The Lagrange kernels: one loop with the tangent and one without (the line-search
        // trials), each compiled on its own (measured: 36-38 ns per quadratic element for the
        // residual instead of 46). The Hermite kernel keeps one loop (split, its loop with
        // the tangent was 4-6% slower).
        match (DIRECT, tangent) {
            (true, true) => {
                self.element_loop::<NL, DIRECT, WITH_TANGENT, L>(law, u, tangent, r, k, &kernel)
            }
            (true, false) => {
                self.element_loop::<NL, DIRECT, WITHOUT_TANGENT, L>(law, u, tangent, r, k, &kernel)
            }
            (false, _) => {
                self.element_loop::<NL, DIRECT, RUNTIME_TANGENT, L>(law, u, tangent, r, k, &kernel)
            }
        }
    }

    /// The loop of [`Self::assemble_with`], with the tangent fixed at compile time by `MODE`
    /// ([`WITH_TANGENT`], [`WITHOUT_TANGENT`]) or given by `tangent` ([`RUNTIME_TANGENT`]).
    #[inline(always)]
    fn element_loop<const NL: usize, const DIRECT: bool, const MODE: u8, L: SectionLaw + ?Sized>(
        &self,
        law: &L,
        u: &[f64],
        tangent: bool,
        r: &mut [f64],
        mut k: Option<&mut BandMatrix>,
        kernel: &impl ElementKernel<L>,
    ) -> Result<f64, EvalError> {
        let tangent = match MODE {
            WITH_TANGENT => true,
            WITHOUT_TANGENT => false,
            _ => tangent,
        };
        let s = self.scene.slenderness;
        let nloc = NL;
        debug_assert_eq!(nloc, self.nloc());
        let residual = !r.is_empty();
        let mut wk = Work::new();
        let mut buf: [f64; MAX_LOCAL];
        let mut energy = 0.0;
        for e in 0..self.ne {
            let (xa, h) = self.geometry(e);
            let plain = self.plain_first(e);
            let d = match plain {
                Some(g0) => &u[g0..g0 + nloc],
                None => {
                    buf = self.local_map(e).gather(u);
                    &buf[..nloc]
                }
            };
            // An interior element's tangent straight into the band's columns g0.. .
            let out = match (tangent, DIRECT, plain, k.as_deref_mut()) {
                (false, ..) => element::TangentOut::Skip,
                (true, true, Some(g0), Some(k)) => {
                    let (data, w) = k.band_from_mut(g0);
                    element::TangentOut::Band(element::BandSink { data, w })
                }
                _ => element::TangentOut::Local,
            };
            let added = matches!(out, element::TangentOut::Band(_));
            energy +=
                kernel(&self.reference, h, s, law, d, out, &mut wk).map_err(|(g, limit)| {
                    EvalError {
                        element: e,
                        x: self.gauss_x(xa, h, g),
                        limit,
                    }
                })?;
            match plain {
                Some(g0) => {
                    if residual {
                        for (rg, ge) in r[g0..g0 + nloc].iter_mut().zip(&wk.ge) {
                            *rg += ge;
                        }
                    }
                    if let Some(k) = k.as_deref_mut().filter(|_| tangent && !added) {
                        // Column l2 of k_e's lower band into column g0 + l2 (rows
                        // g0 + l2 ..): whole columns of NL entries, the ones past the
                        // element's last row zero (the band has at least NL - 1
                        // sub-diagonals, and padding rows past the matrix).
                        for (l2, src) in wk.ke[..NL * NL].chunks_exact(NL).enumerate() {
                            let col = &mut k.band_column_mut(g0 + l2)[..NL];
                            for (c, v) in col.iter_mut().zip(src) {
                                *c += v;
                            }
                        }
                    }
                }
                None => {
                    let map = self.local_map(e);
                    if residual {
                        for l in 0..nloc {
                            for &(g, c) in map.dof(l) {
                                r[g] += c * wk.ge[l];
                            }
                        }
                    }
                    if let Some(k) = k.as_deref_mut().filter(|_| tangent) {
                        for l1 in 0..nloc {
                            for l2 in 0..nloc {
                                let v = wk.entry(nloc, l1, l2);
                                if v == 0.0 {
                                    continue;
                                }
                                for &(g1, c1) in map.dof(l1) {
                                    for &(g2, c2) in map.dof(l2) {
                                        if g1 >= g2 {
                                            k.add(g1, g2, c1 * c2 * v);
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(energy)
    }

    /// The fields at `X / L = x`: `(u, v, phi)` with `u = (x - X)/L`, `v = y/L`.
    pub fn field(&self, u: &[f64], x: f64) -> (f64, f64, f64) {
        let (e, xi) = self.locate(x.clamp(0.0, 1.0));
        let h = self.geometry(e).1;
        let d = self.gather(e, u);
        let (ru, rv) = self.value_rows(h, xi);
        let uu: f64 = ru.iter().zip(d.iter()).map(|(a, b)| a * b).sum();
        let vv: f64 = rv.iter().zip(d.iter()).map(|(a, b)| a * b).sum();
        let phi = match self.family {
            Family::Timoshenko { order } => {
                let (n, _) = shape::lagrange(order, xi);
                n.iter().enumerate().map(|(i, ni)| ni * d[3 * i + 2]).sum()
            }
            Family::EulerBernoulli => {
                let (_, d1, d2) = shape::hermite(h, xi);
                let mut b = [[0.0; MAX_LOCAL]; 4];
                hermite_b(&mut b, &d1, &d2);
                let row = |r: usize| b[r].iter().zip(&d).map(|(a, b)| a * b).sum::<f64>();
                row(1).atan2(1.0 + row(0))
            }
        };
        (uu, vv, phi)
    }

    /// False when a step from `u_old` to `u_new` reverses the centreline tangent `x0'` at some
    /// Gauss point (`x0'_old . x0'_new <= 0`). For unshearable elements `a = |x0'|` cannot
    /// tell an inverted (folded-through) section from a stretched one, so Newton must not jump
    /// across `x0' = 0`; for shearable elements the law's `a > 0` check covers this.
    pub fn step_is_continuous(&self, u_old: &[f64], u_new: &[f64]) -> bool {
        if self.family != Family::EulerBernoulli {
            return true;
        }
        (0..self.ne).all(|e| {
            let h = self.geometry(e).1;
            let (d0, d1) = (self.gather(e, u_old), self.gather(e, u_new));
            (0..self.reference.nq).all(|g| {
                let (q0, q1) = (self.q_gauss(h, g, &d0), self.q_gauss(h, g, &d1));
                (1.0 + q0[0]) * (1.0 + q1[0]) + q0[1] * q1[1] > 0.0
            })
        })
    }

    /// The second variation `x^T K(u, p) x` summed in strain form,
    /// `sum_gp w [dE^T C dE + sum_i f_i dq^T H_i dq]` with `dq = B x`, `dE = J dq` (plus the
    /// nonlinear end-couple terms). Unlike a product with the assembled `K`, this never forms
    /// the large shear and membrane stiffnesses times nearly cancelling displacement
    /// differences, so it keeps its relative accuracy for very slender beams.
    pub fn second_variation(&self, u: &[f64], p: f64, x: &[f64]) -> Result<f64, EvalError> {
        let mut total = 0.0;
        for e in 0..self.ne {
            let (xa, h) = self.geometry(e);
            let d = self.gather(e, u);
            let dx = self.gather(e, x);
            for g in 0..self.reference.nq {
                let w = self.reference.w[g] * h / 2.0;
                let q = self.q_gauss(h, g, &d);
                let dq = self.q_gauss(h, g, &dx);
                let sp = self.strain_point(&q);
                self.law.check(&sp.strain).map_err(|limit| EvalError {
                    element: e,
                    x: self.gauss_x(xa, h, g),
                    limit,
                })?;
                let f = self.law.forces(&sp.strain);
                let c = self.law.tangent(&sp.strain);
                let de = sp.jac * dq;
                let geo = f.n * (dq.transpose() * sp.hess[0] * dq)[0]
                    + f.s * (dq.transpose() * sp.hess[1] * dq)[0]
                    + f.m * (dq.transpose() * sp.hess[2] * dq)[0];
                total += w * ((de.transpose() * c * de)[0] + geo);
            }
        }
        for (set, scale) in [(&self.fixed, 1.0), (&self.scaled, p)] {
            for (maps, c) in &set.moments {
                let (_, _, hess) = end_angle(maps, u);
                let val = |m: &Vec<(usize, f64)>| m.iter().map(|&(g, cg)| cg * x[g]).sum::<f64>();
                let (a, b) = (val(&maps[0]), val(&maps[1]));
                total -= scale
                    * c
                    * (hess[0][0] * a * a + 2.0 * hess[0][1] * a * b + hess[1][1] * b * b);
            }
        }
        Ok(total)
    }

    /// Strains at every Gauss point: `(X / L, strain)`.
    pub fn strains(&self, u: &[f64]) -> Vec<(f64, Strain)> {
        let mut out = Vec::with_capacity(self.ne * self.reference.nq);
        self.for_each_strain(u, |x, e| {
            out.push((x, e));
            true
        });
        out
    }

    /// Calls `f(X / L, strain)` at every Gauss point in element order while it returns `true`;
    /// `Some` of the point where it returned `false`.
    #[inline(always)]
    fn for_each_strain(
        &self,
        u: &[f64],
        mut f: impl FnMut(f64, Strain) -> bool,
    ) -> Option<(f64, Strain)> {
        for e in 0..self.ne {
            let (xa, h) = self.geometry(e);
            let d = self.gather(e, u);
            for g in 0..self.reference.nq {
                let (x, strain) = (
                    self.gauss_x(xa, h, g),
                    self.strain_at(&self.q_gauss(h, g, &d)),
                );
                if !f(x, strain) {
                    return Some((x, strain));
                }
            }
        }
        None
    }

    /// The first Gauss point, in element order, of state `u` where the law is not convex
    /// ([`SectionLaw::is_convex`] false): `(X / L, strain)`, or `None`. The answer of
    /// searching [`Self::strains`], without building the list, compiled like the assembly
    /// (`in_kernel_context`; the paper's law and its unshearable form inlined): the
    /// continuation asks it once per step. Cost: one strain and one law tangent per Gauss
    /// point up to the first non-convex one.
    pub fn first_non_convex(&self, u: &[f64]) -> Option<(f64, Strain)> {
        self.in_kernel_context(
            #[inline(always)]
            || match self.scene.law {
                LawKind::Timoshenko => self.first_non_convex_with(&Timoshenko, u),
                LawKind::EulerBernoulli => self.first_non_convex_with(&EulerBernoulli, u),
                _ => self.first_non_convex_with(self.law, u),
            },
        )
    }

    #[inline(always)]
    fn first_non_convex_with<L: SectionLaw + ?Sized>(
        &self,
        law: &L,
        u: &[f64],
    ) -> Option<(f64, Strain)> {
        self.for_each_strain(u, |_, e| law.is_convex(&e))
    }

    /// A force scale for convergence tests: the largest load entry at `p` (couples as `C / s`).
    /// Residuals are measured relative to it, so tiny loads are solved to the same relative
    /// accuracy as large ones; the round-off floor of the residual is handled by the solvers.
    pub fn force_scale(&self, p: f64) -> f64 {
        let m = self
            .fixed
            .linear
            .iter()
            .zip(&self.scaled.linear)
            .fold(0.0f64, |m, (f, r)| m.max((f + p * r).abs()));
        let mm = self
            .fixed
            .moments
            .iter()
            .map(|(_, c)| c.abs())
            .chain(self.scaled.moments.iter().map(|(_, c)| (p * c).abs()))
            .fold(0.0f64, f64::max);
        m.max(mm).max(f64::MIN_POSITIVE)
    }
}

/// Fills the Hermite `B` rows (`q = (u', v', u'', v'')`) from the first and second
/// derivatives of the basis `[w_a, w'_a, w_b, w'_b]`; local order
/// `u_a, u'_a, v_a, v'_a, u_b, u'_b, v_b, v'_b`.
fn hermite_b(b: &mut [[f64; MAX_LOCAL]; 4], d1: &[f64; 4], d2: &[f64; 4]) {
    for (k, &base) in [0usize, 4].iter().enumerate() {
        b[0][base] = d1[2 * k];
        b[0][base + 1] = d1[2 * k + 1];
        b[1][base + 2] = d1[2 * k];
        b[1][base + 3] = d1[2 * k + 1];
        b[2][base] = d2[2 * k];
        b[2][base + 1] = d2[2 * k + 1];
        b[3][base + 2] = d2[2 * k];
        b[3][base + 3] = d2[2 * k + 1];
    }
}

/// `phi = atan2(v', 1 + u')` at a Hermite node, with its gradient and Hessian w.r.t. `(u', v')`.
fn end_angle(maps: &[Vec<(usize, f64)>; 2], u: &[f64]) -> (f64, [f64; 2], [[f64; 2]; 2]) {
    let val = |m: &Vec<(usize, f64)>| m.iter().map(|&(g, c)| c * u[g]).sum::<f64>();
    let x = 1.0 + val(&maps[0]);
    let y = val(&maps[1]);
    let rho = x * x + y * y;
    let phi = y.atan2(x);
    let grad = [-y / rho, x / rho];
    let r2 = rho * rho;
    let hess = [
        [2.0 * x * y / r2, (y * y - x * x) / r2],
        [(y * y - x * x) / r2, -2.0 * x * y / r2],
    ];
    (phi, grad, hess)
}

impl DiscreteProblem for BeamDiscretisation {
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn ndof(&self) -> usize {
        self.ndof
    }
    fn bandwidth(&self) -> usize {
        self.kd
    }
    fn slenderness(&self) -> f64 {
        self.scene.slenderness
    }
    fn evaluate(&self, u: &[f64], p: f64, need: Need) -> Result<Evaluation, EvalError> {
        BeamDiscretisation::evaluate(self, u, p, need)
    }
    fn evaluate_reusing(
        &self,
        u: &[f64],
        p: f64,
        need: Need,
        spare: Option<BandMatrix>,
    ) -> Result<Evaluation, EvalError> {
        self.evaluate_into(u, p, need, spare)
    }
    fn load_derivative(&self, u: &[f64]) -> Vec<f64> {
        BeamDiscretisation::load_derivative(self, u)
    }
    fn force_scale(&self, p: f64) -> f64 {
        BeamDiscretisation::force_scale(self, p)
    }
    fn step_is_continuous(&self, u_old: &[f64], u_new: &[f64]) -> bool {
        BeamDiscretisation::step_is_continuous(self, u_old, u_new)
    }
    fn field(&self, u: &[f64], x: f64) -> (f64, f64, f64) {
        BeamDiscretisation::field(self, u, x)
    }
    fn second_variation(&self, u: &[f64], p: f64, x: &[f64]) -> Result<f64, EvalError> {
        BeamDiscretisation::second_variation(self, u, p, x)
    }
    fn strains(&self, u: &[f64]) -> Vec<(f64, Strain)> {
        BeamDiscretisation::strains(self, u)
    }
    fn law(&self) -> Option<&'static dyn SectionLaw> {
        Some(self.law)
    }
    fn first_non_convex(&self, u: &[f64]) -> Option<(f64, Strain)> {
        BeamDiscretisation::first_non_convex(self, u)
    }
    fn with_slenderness(&self, s: f64) -> Result<Discretisation, SceneError> {
        let mut scene = self.scene.clone();
        scene.slenderness = s;
        Discretisation::new(&scene)
    }
    fn model_name(&self) -> &'static str {
        self.scene.law.name()
    }
}

#[cfg(test)]
mod kernel_path_tests {
    use super::*;
    use crate::scene::{ColumnSupports, Resolution};

    /// The assembly's fast path (the paper's law and its unshearable form inlined into the
    /// kernels, compiled for AVX2 where the CPU has it) gives the residual, tangent and energy
    /// of the portable path (every law through the trait object, no instruction-set context)
    /// bit for bit: the same operations in the same order, and Rust never fuses a multiply
    /// and an add. Every law on every element family, at a deformed, loaded state.
    #[test]
    fn fast_assembly_equals_the_portable_one_bit_for_bit() {
        let mut cases = 0;
        // (`euler` is inextensible: not discretised.)
        for law in LawKind::ALL.into_iter().filter(|l| *l != LawKind::Euler) {
            for order in [1, 2, 3, 4] {
                let res = Resolution { elements: 7, order };
                let scene = Scene::column(law, 12.0, ColumnSupports::Pinned, res);
                let d = BeamDiscretisation::new(&scene).expect("a valid scene");
                let u: Vec<f64> = (0..d.ndof())
                    .map(|i| 0.002 * (0.7 * i as f64).sin())
                    .collect();
                for tangent in [false, true] {
                    let need = Need {
                        residual: true,
                        tangent,
                    };
                    let mut k_fast = BandMatrix::zeros(d.ndof, d.kd);
                    let mut k_port = BandMatrix::zeros(d.ndof, d.kd);
                    let (e_fast, r_fast) = d
                        .assemble(law, &u, 0.3, need, Some(&mut k_fast))
                        .expect("fast path");
                    let mut r_port = vec![0.0; d.ndof];
                    let e_port = d
                        .assemble_family(law.law(), &u, tangent, &mut r_port, Some(&mut k_port))
                        .expect("portable path");
                    assert_eq!(e_fast.to_bits(), e_port.to_bits(), "{law:?} order {order}");
                    assert!(
                        r_fast
                            .iter()
                            .zip(&r_port)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{law:?} order {order}: residual"
                    );
                    assert_eq!(k_fast, k_port, "{law:?} order {order}: tangent");
                    if tangent {
                        assert!(k_fast.max_abs() > 0.0);
                    }
                    cases += 1;
                }
            }
        }
        // 6 laws x 4 orders x 2 (the Hermite laws ignore the order).
        assert_eq!(cases, 48);
    }

    /// The fast convexity search finds the point (and the strain there, bit for bit) that
    /// searching the list of Gauss-point strains with the law's own test finds, or none when
    /// that finds none: every law, every element family, states from nearly straight to
    /// strongly deformed (both answers occur).
    #[test]
    fn fast_convexity_search_equals_the_search_of_the_strains() {
        let (mut some, mut none) = (0, 0);
        for law in LawKind::ALL.into_iter().filter(|l| *l != LawKind::Euler) {
            for order in [1, 2, 3, 4] {
                let res = Resolution { elements: 9, order };
                let scene = Scene::column(law, 6.0, ColumnSupports::Pinned, res);
                let d = BeamDiscretisation::new(&scene).expect("a valid scene");
                for amplitude in [0.002, 0.05, 0.2, 0.6] {
                    let u: Vec<f64> = (0..d.ndof())
                        .map(|i| -amplitude * (0.7 * i as f64).sin().abs())
                        .collect();
                    let slow = d
                        .strains(&u)
                        .into_iter()
                        .find(|(_, e)| !d.law().is_convex(e));
                    let fast = d.first_non_convex(&u);
                    let bits = |r: &Option<(f64, Strain)>| {
                        r.map(|(x, e)| [x, e.ext, e.gamma, e.kappa].map(f64::to_bits))
                    };
                    assert_eq!(
                        bits(&fast),
                        bits(&slow),
                        "{law:?} order {order} {amplitude}"
                    );
                    if slow.is_some() {
                        some += 1;
                    } else {
                        none += 1;
                    }
                }
            }
        }
        assert!(
            some > 0 && none > 0,
            "{some} non-convex, {none} convex states"
        );
    }
}
