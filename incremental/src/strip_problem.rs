//! The plane-strain strip ([`crate::strip`]) as a [`DiscreteProblem`]: a [`Scene`] read as a
//! strip problem, so that every solver of `softbeam-bifurcation` runs on it unchanged.
//!
//! Reading of a beam scene as a strip (issue 10): supports `Clamped` = bonded face
//! ([`FaceSupport::Bonded`]), `Platen` = frictionless platen, `Free` = free face, `Pinned` =
//! midpoint of the face held ([`FaceSupport::MidpointPinned`], an idealisation); loads
//! `EndForce` = uniform dead traction over the reference face (on a platen or a bonded
//! face's plate: its resultant), `EndMoment` = linear dead traction with that couple,
//! `Distributed` = dead load per reference length on the **upper face** `Y = +H/2`.
//! Rollers, sliding clamps and point forces have no strip counterpart and are refused naming
//! the field. `scene.law` is not used (the strip has no section law). Resolution: `elements`
//! along the axis, [`StripResolution::thickness_elements`] across, `order` the displacement
//! degree `k = 2..=4` (Qk displacement, discontinuous P(k-1) pressure; `k ny` even).

use crate::discretisation::{EvalError, Evaluation, Need};
use crate::problem::{DiscreteProblem, Discretisation, Measures};
use crate::scene::{LoadKind, Scene, SceneError, Support};
use crate::strip::{FaceSupport, StripConfig, StripDiscretisation, StripLoad};
use softbeam_model::{LawKind, SectionLaw, Strain};

/// Largest number of elements across the thickness a scene may ask for.
pub const MAX_THICKNESS_ELEMENTS: usize = crate::strip::MAX_ACROSS;

/// The across-the-thickness resolution of a plane-strain scene (the along-the-axis one is
/// `scene.resolution.elements`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripResolution {
    /// Elements across the thickness `ny`.
    pub thickness_elements: usize,
    /// Geometric grading towards bonded faces: longest / shortest element length along the
    /// axis (`>= 1`; 1 = uniform).
    pub grading: f64,
    /// The element family (default: Q2 / P1-disc quadrilaterals).
    pub element: crate::strip::StripElement,
}

impl Default for StripResolution {
    /// 4 Q2 elements across the thickness, uniform along the axis.
    fn default() -> Self {
        Self {
            thickness_elements: 4,
            grading: 1.0,
            element: crate::strip::StripElement::Quadrilateral,
        }
    }
}

/// Grading of the strip's reference meshes towards bonded faces (longest / shortest element
/// along the axis; the corners of a bonded face are singular). The meshes of `docs/strip.md`,
/// of the `--tolerance` chooser and of `softbeam bench`; no effect on a strip without a bonded
/// face.
pub const REFERENCE_GRADING: f64 = 8.0;

/// A change below this relative size is round-off (the continuation's Newton tolerance); added
/// to every [`reference_estimates`] so that an estimate is never 0.
pub const REFERENCE_ROUND_OFF: f64 = 1e-11;

/// The nested reference meshes of the strip of a beam of slenderness `L/H`:
/// `(2 s, 2), (4 s, 4), (8 s, 8)` Q2 elements (along, across), `s = ceil(L/H)`: elements of
/// aspect ratio 1/2 (before grading), each level the previous one halved.
pub fn reference_levels(slenderness: f64) -> [(usize, usize); 3] {
    let s = reference_scale(slenderness);
    [(2 * s, 2), (4 * s, 4), (8 * s, 8)]
}

/// `s = ceil(L/H)` of [`reference_levels`] (1 for `L/H < 1` or not finite).
pub fn reference_scale(slenderness: f64) -> usize {
    if slenderness.is_finite() && slenderness >= 1.0 {
        slenderness.ceil() as usize
    } else {
        1
    }
}

/// Discretisation error estimates of three nested strip levels from the distances of their
/// results, `d01 = |Q_0 - Q_1|` and `d12 = |Q_1 - Q_2|` (the finest level last): Richardson
/// extrapolation with the observed order `r = log2(d01 / d12)` capped at 2 (the nominal order
/// with the singular corners of bonded faces; the smaller order gives the larger, safer
/// estimate), `e_2 = d12 / (2^r - 1)`, `e_1 = d12 2^r / (2^r - 1)`, `e_0 = d01 2^r / (2^r - 1)`,
/// each plus [`REFERENCE_ROUND_OFF`]. `Err(r)` with the observed order when it is below 1 (or
/// not a number): the levels are not in their asymptotic range and the strip's answer depends
/// on the mesh.
pub fn reference_estimates(d01: f64, d12: f64) -> Result<[f64; 3], f64> {
    let r = if d12 > 0.0 && d01 > 0.0 {
        (d01 / d12).log2().min(2.0)
    } else {
        2.0
    };
    if r.is_finite() && r >= 1.0 {
        let f = 2f64.powf(r);
        Ok([
            d01 * f / (f - 1.0) + REFERENCE_ROUND_OFF,
            d12 * f / (f - 1.0) + REFERENCE_ROUND_OFF,
            d12 / (f - 1.0) + REFERENCE_ROUND_OFF,
        ])
    } else {
        Err(r)
    }
}

fn not_for_strip(field: String, value: impl Into<String>, reason: &'static str) -> SceneError {
    SceneError::NotForStrip {
        field,
        value: value.into(),
        reason,
    }
}

/// The strip description of `scene` at resolution `res` (see the module documentation).
pub fn strip_config(scene: &Scene, res: &StripResolution) -> Result<StripConfig, SceneError> {
    let face = |field: &str, s: Support| -> Result<FaceSupport, SceneError> {
        Ok(match s {
            Support::Clamped => FaceSupport::Bonded,
            Support::Platen => FaceSupport::Platen,
            Support::Free => FaceSupport::Free,
            Support::Pinned => FaceSupport::MidpointPinned,
            Support::Sliding { .. } => {
                return Err(not_for_strip(
                    field.into(),
                    "sliding",
                    "the plane-strain strip takes clamped (bonded), platen, free or pinned \
                     (midpoint held) faces",
                ))
            }
            Support::SlidingClamp { .. } => {
                return Err(not_for_strip(
                    field.into(),
                    "sliding-clamp",
                    "the plane-strain strip takes clamped (bonded), platen, free or pinned \
                     (midpoint held) faces; a face kept plane and perpendicular but free to \
                     slide is a platen",
                ))
            }
        })
    };
    let left = face("supports.left", scene.left)?;
    let right = face("supports.right", scene.right)?;
    let mut loads = Vec::with_capacity(scene.loads.len());
    for (i, l) in scene.loads.iter().enumerate() {
        let k = match l.kind {
            LoadKind::EndForce { end, force } => StripLoad::EndForce { end, force },
            LoadKind::EndMoment { end, moment } => StripLoad::EndCouple {
                end,
                couple: moment,
            },
            LoadKind::Distributed { force } => StripLoad::UpperFace { q: force },
            LoadKind::PointForce { .. } => {
                return Err(not_for_strip(
                    format!("load[{i}].kind"),
                    "point-force",
                    "a point force is singular in plane strain; use an end force or a \
                     distributed (upper-face) load",
                ))
            }
        };
        loads.push((k, l.fixed));
    }
    let order = scene.resolution.order;
    if !(2..=crate::strip::element::MAX_ORDER).contains(&order) {
        return Err(SceneError::Invalid {
            field: "resolution.order".into(),
            value: order as f64,
            range: "2..=4 for the plane-strain strip (Qk displacement, P(k-1) pressure)",
        });
    }
    if !(order * res.thickness_elements).is_multiple_of(2) {
        return Err(SceneError::Invalid {
            field: "resolution.thickness_elements".into(),
            value: res.thickness_elements as f64,
            range: "an even number for order 3 (the midline must be a node row)",
        });
    }
    Ok(StripConfig {
        slenderness: scene.slenderness,
        left,
        right,
        loads,
        nx: scene.resolution.elements,
        ny: res.thickness_elements,
        order,
        grading: res.grading,
        element: res.element,
    })
}

/// The strip discretisation of a scene, with the scene kept for [`DiscreteProblem::scene`].
#[derive(Debug, Clone)]
pub struct StripProblem {
    scene: Scene,
    res: StripResolution,
    strip: StripDiscretisation,
}

impl StripProblem {
    /// Validates the scene as a strip problem and builds the strip.
    pub fn new(scene: &Scene, res: StripResolution) -> Result<Self, SceneError> {
        // The beam checks (finite loads, slenderness, element count) apply; the law does not.
        let mut sc = scene.clone();
        sc.law = LawKind::TimoshenkoExact;
        let sc = sc.validated()?;
        let config = strip_config(&sc, &res)?;
        let strip = StripDiscretisation::new(&config)?;
        Ok(Self {
            scene: sc,
            res,
            strip,
        })
    }

    /// The strip.
    pub fn strip(&self) -> &StripDiscretisation {
        &self.strip
    }

    /// The across-the-thickness resolution.
    pub fn resolution(&self) -> StripResolution {
        self.res
    }

    /// Midline displacement, chord vector (bottom to top corner, current) and their
    /// derivatives w.r.t. `X / L`, at `X / L = x`.
    fn section(&self, u: &[f64], x: f64) -> ([f64; 2], [f64; 2], [f64; 2], [f64; 2]) {
        let (xs, ys) = self.strip.node_coordinates();
        let top = ys.len() - 1;
        let mid = top / 2;
        let k = self.strip.order();
        let (e, xi) = self.strip.locate(x);
        let (n, dn) = crate::shape::lagrange(k, xi);
        let jac = 2.0 / (xs[k * (e + 1)] - xs[k * e]);
        let (mut m, mut dm, mut c, mut dc) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        for i in 0..=k {
            let col = k * e + i;
            let um = self.strip.node_displacement(u, col, mid);
            let ub = self.strip.node_displacement(u, col, 0);
            let ut = self.strip.node_displacement(u, col, top);
            for k in 0..2 {
                m[k] += n[i] * um[k];
                dm[k] += dn[i] * jac * um[k];
                c[k] += n[i] * (ut[k] - ub[k]);
                dc[k] += dn[i] * jac * (ut[k] - ub[k]);
            }
        }
        c[1] += ys[top] - ys[0];
        (m, dm, c, dc)
    }
}

impl DiscreteProblem for StripProblem {
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn ndof(&self) -> usize {
        self.strip.ndof()
    }
    fn bandwidth(&self) -> usize {
        self.strip.bandwidth()
    }
    fn slenderness(&self) -> f64 {
        self.strip.slenderness()
    }
    fn evaluate(&self, u: &[f64], p: f64, need: Need) -> Result<Evaluation, EvalError> {
        self.strip.evaluate(u, p, need)
    }
    fn load_derivative(&self, u: &[f64]) -> Vec<f64> {
        self.strip.load_derivative(u)
    }
    fn force_scale(&self, p: f64) -> f64 {
        self.strip.force_scale(p)
    }
    /// `1e-10`: the strip's nodal residual is a difference of `O(mu)` stress terms
    /// (`P = mu F - p F^-T`, zero at the reference), so its round-off does not vanish with the
    /// strains as the `64 eps (|K| |u|)` floor assumes; measured at the platen column's
    /// critical state (L/H = 5, 20 x 4 elements, singular tangent) Newton stalls at
    /// `||R||_inf = 1.8e-12 = 1.3e-11 F`, so `1e-10` keeps a margin of about 8.
    fn attainable_rtol(&self) -> f64 {
        1e-10
    }
    // No `step_is_continuous` override: a trial with `det F <= 0` at a Gauss point fails in
    // `evaluate` itself (`Inverted`, reported as the domain's edge), so the solvers' damping
    // and step rejection see it once, under its own name, instead of twice and as a
    // "centreline tangent reversed".
    /// Midline point displacement and the rotation of the cross-section's chord (bottom to
    /// top corner), of the mesh's degree along the axis.
    fn field(&self, u: &[f64], x: f64) -> (f64, f64, f64) {
        let (m, _, c, _) = self.section(u, x);
        (m[0], m[1], (-c[0]).atan2(c[1]))
    }
    fn measures(&self, u: &[f64]) -> Measures {
        let m = self.strip.measures(u);
        Measures {
            tip_x: m.tip_x,
            tip_y: m.tip_y,
            tip_rotation: m.tip_rotation,
            base_rotation: self.field(u, 0.0).2,
            mid_deflection: m.mid_deflection,
            end_shortening: m.end_shortening,
        }
    }
    /// Midline section strains at the `k + 1` Gauss points of every element along the axis:
    /// `x0' = (1 + u', v')` of the midline, `phi` the chord rotation,
    /// `a - 1 = u' cos phi + v' sin phi - 2 sin^2(phi/2)`, `gamma = v' cos phi - (1 + u') sin phi`,
    /// `kappa H = phi' / s` (`'` = `d / d(X/L)`). Exact for homogeneous states.
    fn strains(&self, u: &[f64]) -> Vec<(f64, Strain)> {
        let (xs, _) = self.strip.node_coordinates();
        let k = self.strip.order();
        let nx = (xs.len() - 1) / k;
        let s = self.strip.slenderness();
        let (gx, _) = crate::quadrature::gauss_legendre(k + 1);
        let mut out = Vec::with_capacity((k + 1) * nx);
        for e in 0..nx {
            let (xa, xb) = (xs[k * e], xs[k * (e + 1)]);
            for xi in &gx {
                let x = xa + (xi + 1.0) * (xb - xa) / 2.0;
                let (_, dm, c, dc) = self.section(u, x);
                let phi = (-c[0]).atan2(c[1]);
                let dphi = (c[1] * (-dc[0]) + c[0] * dc[1]) / (c[0] * c[0] + c[1] * c[1]);
                let (sn, cs) = phi.sin_cos();
                let half = (0.5 * phi).sin();
                let ext = dm[0] * cs + dm[1] * sn - 2.0 * half * half;
                let gamma = dm[1] * cs - (1.0 + dm[0]) * sn;
                out.push((x, Strain::new(ext, gamma, dphi / s)));
            }
        }
        out
    }
    fn law(&self) -> Option<&'static dyn SectionLaw> {
        None
    }
    fn constraint_count(&self) -> usize {
        self.strip.constraint_count()
    }
    fn constraint_dofs(&self) -> Vec<usize> {
        let mut dofs: Vec<usize> = self.strip.pressure_dofs().flatten().copied().collect();
        dofs.sort_unstable();
        dofs
    }
    fn with_slenderness(&self, s: f64) -> Result<Discretisation, SceneError> {
        let mut scene = self.scene.clone();
        scene.slenderness = s;
        Discretisation::plane_strain(&scene, self.res)
    }
    fn model_name(&self) -> &'static str {
        "plane-strain"
    }
    fn spurious_onset_strain(&self) -> Option<f64> {
        self.strip.spurious_onset_strain()
    }
    fn max_compressive_strain(&self, u: &[f64]) -> Option<f64> {
        Some(1.0 - self.strip.min_principal_stretch(u))
    }
}

impl Discretisation {
    /// The plane-strain strip discretisation of `scene` (see [`StripProblem`]).
    pub fn plane_strain(scene: &Scene, res: StripResolution) -> Result<Self, SceneError> {
        Ok(Self::from_problem(StripProblem::new(scene, res)?))
    }
}
