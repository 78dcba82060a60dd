//! The interface the solvers drive: a discretised equilibrium problem `R(u, p) = 0`.
//!
//! [`DiscreteProblem`] is everything Newton's method, the critical-load search (stability
//! index and eigenpairs of the tangent), pseudo-arclength continuation, branch switching and
//! the two-parameter curve need from a discretisation: the residual and banded tangent, the
//! load derivative `dR/dp`, a force scale for convergence tests, the midline fields and the
//! trace measures, the number of negative pivots owed to constraints (so that the stability
//! index is `negative pivots - constraint_count`), and a factory rebuilding the problem at
//! another slenderness.
//!
//! [`Discretisation`] is the handle the solvers take: a cheap-to-clone shared pointer to any
//! implementor, dereferencing to `dyn DiscreteProblem`. [`Discretisation::new`] builds the beam
//! discretisation of a [`Scene`] ([`crate::discretisation::BeamDiscretisation`]); other
//! implementors are wrapped with [`Discretisation::from_problem`].
//!
//! Units as in the rest of the crate: positions `X / L`, displacements `/ L`, energies
//! `/ (mu B H L)`, forces `/ (mu B H)`.

use crate::band::BandMatrix;
use crate::discretisation::{BeamDiscretisation, EvalError, Evaluation, Need};
use crate::linsolve::Factor;
use crate::scene::{Scene, SceneError};
use softbeam_model::{SectionLaw, Strain};
use std::fmt::Debug;
use std::ops::Deref;
use std::sync::Arc;

/// End and midspan quantities of a state, nondimensional, as the `trace` records report them.
///
/// For a beam these are the centreline displacements and the cross-section rotation; for a
/// plane-strain strip the displacements of the midline point `Y = 0` and the rotation of the
/// chord of the cross-section (end face) at that `X`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    /// Axial displacement of the end `X = L`, `(x - X) / L`.
    pub tip_x: f64,
    /// Transverse displacement of the end `X = L`, `y / L`.
    pub tip_y: f64,
    /// Cross-section rotation `phi` at `X = L` (rad).
    pub tip_rotation: f64,
    /// Cross-section rotation `phi` at `X = 0` (rad).
    pub base_rotation: f64,
    /// Transverse displacement at `X = L/2`, `y / L`.
    pub mid_deflection: f64,
    /// End shortening `(u(0) - u(L)) / L`.
    pub end_shortening: f64,
}

/// A discretised equilibrium problem: unknowns `u` (length [`ndof`](Self::ndof)), load
/// parameter `p`, total potential `Pi(u, p)`, residual `R = dPi/du`, symmetric banded tangent
/// `K = d^2 Pi / du^2`.
pub trait DiscreteProblem: Send + Sync + Debug {
    /// The problem description (validated). For a problem that is not a beam, `law` is not
    /// used by the mechanics (see [`DiscreteProblem::law`]).
    fn scene(&self) -> &Scene;

    /// Number of unknowns.
    fn ndof(&self) -> usize;

    /// Half-bandwidth of the tangent.
    fn bandwidth(&self) -> usize;

    /// Slenderness `s = L / H`.
    fn slenderness(&self) -> f64 {
        self.scene().slenderness
    }

    /// Energy, residual and tangent at `(u, p)`.
    fn evaluate(&self, u: &[f64], p: f64, need: Need) -> Result<Evaluation, EvalError>;

    /// [`DiscreteProblem::evaluate`], assembling the tangent (when `need.tangent`) into
    /// `spare`'s storage where it is a band of this problem's shape (zeroed first): a caller
    /// that evaluates again and again (the continuation's corrector) hands back a tangent it
    /// no longer needs and saves the allocation and, for large problems, the page faults of
    /// fresh memory. The same result as `evaluate`'s; by default `evaluate` itself.
    fn evaluate_reusing(
        &self,
        u: &[f64],
        p: f64,
        need: Need,
        spare: Option<BandMatrix>,
    ) -> Result<Evaluation, EvalError> {
        let _ = spare;
        self.evaluate(u, p, need)
    }

    /// `dR/dp` at `u` (minus the derivative of the load potential).
    fn load_derivative(&self, u: &[f64]) -> Vec<f64>;

    /// The force scale of Newton's convergence test (`||R||_inf <= rtol * force_scale(p)`).
    fn force_scale(&self, p: f64) -> f64;
    /// The smallest relative residual tolerance (times [`DiscreteProblem::force_scale`]) that
    /// this problem's residual can honour in double precision; Newton and the continuation
    /// corrector use `max(rtol, attainable_rtol())`. 0 (no limit) for the beams, whose
    /// residual terms vanish with the strains.
    fn attainable_rtol(&self) -> f64 {
        0.0
    }

    /// False when a step from `u_old` to `u_new` must not be taken although both states are
    /// inside the domain (e.g. a reversed centreline tangent of an unshearable element).
    fn step_is_continuous(&self, _u_old: &[f64], _u_new: &[f64]) -> bool {
        true
    }

    /// The midline fields at `X / L = x` (clamped to `[0, 1]`): `(u, v, phi)` with
    /// `u = (x - X) / L`, `v = y / L` of the centreline (midline) point and `phi` the rotation
    /// of the cross-section (its chord, for a continuum). Linear in `u` for a mode vector only
    /// where the discretisation is; used for mode shapes and signs at small amplitude.
    fn field(&self, u: &[f64], x: f64) -> (f64, f64, f64);

    /// The trace measures of state `u`; by default from [`DiscreteProblem::field`] at
    /// `X = 0, L/2, L`.
    fn measures(&self, u: &[f64]) -> Measures {
        let (u0, _, phi0) = self.field(u, 0.0);
        let (u1, v1, phi1) = self.field(u, 1.0);
        let (_, vm, _) = self.field(u, 0.5);
        Measures {
            tip_x: u1,
            tip_y: v1,
            tip_rotation: phi1,
            base_rotation: phi0,
            mid_deflection: vm,
            end_shortening: u0 - u1,
        }
    }

    /// The second variation `x^T K(u, p) x`. By default the product with the assembled
    /// tangent; implementors may sum it in a form that keeps relative accuracy (the beam sums
    /// it in strain form).
    fn second_variation(&self, u: &[f64], p: f64, x: &[f64]) -> Result<f64, EvalError> {
        let ev = self.evaluate(
            u,
            p,
            Need {
                residual: false,
                tangent: true,
            },
        )?;
        Ok(ev.tangent.map_or(f64::NAN, |k| {
            k.mul_vec(x).iter().zip(x).map(|(a, b)| a * b).sum()
        }))
    }

    /// Section strains `(X / L, strain)` at sample points along the axis (the Gauss points of
    /// a beam). A continuum reports the strains of its midline (stretch of the midline, shear
    /// and curvature of the cross-section chord) where it can, or nothing.
    fn strains(&self, u: &[f64]) -> Vec<(f64, Strain)>;

    /// The section law, for a beam; `None` for a continuum (which has no section law: its
    /// convexity and forces are not those of a law).
    fn law(&self) -> Option<&'static dyn SectionLaw>;
    /// The first Gauss point of state `u`, in the order of [`Self::strains`], where the law
    /// is not convex ([`SectionLaw::is_convex`] false): `(X / L, strain)`; `None` when there
    /// is none or no section law (the strip: its instabilities show in the stability index
    /// only). The default searches [`Self::strains`]; a discretisation may do it faster.
    fn first_non_convex(&self, u: &[f64]) -> Option<(f64, Strain)> {
        let law = self.law()?;
        self.strains(u).into_iter().find(|(_, e)| !law.is_convex(e))
    }

    /// The number of negative pivots of the tangent's factorisation that are owed to
    /// constraints (e.g. one per pressure multiplier of an uncondensed mixed element): the
    /// stability index is the negative pivot count minus this. 0 for beams.
    fn constraint_count(&self) -> usize {
        0
    }

    /// The unknowns that are constraint multipliers (the strip's pressure coefficients), in
    /// increasing order: rows and columns of the tangent's zero block at the unloaded state.
    /// Empty for beams. The linearised buckling analysis projects them out of the geometric
    /// stiffness where the full pencil has no real leading eigenvalues
    /// (`softbeam_bifurcation::linear_buckling`).
    fn constraint_dofs(&self) -> Vec<usize> {
        Vec::new()
    }

    /// The stability index of a factored tangent: negative pivots minus
    /// [`DiscreteProblem::constraint_count`] (`None` when the factorisation gives no inertia,
    /// or fewer negative pivots than the constraints owe, i.e. a rank-deficient constraint).
    fn stability_index(&self, factor: &Factor) -> Option<usize> {
        factor
            .negative_eigenvalues()
            .and_then(|n| n.checked_sub(self.constraint_count()))
    }

    /// The same problem at slenderness `s` (mesh, supports, loads and resolution kept): the
    /// factory the two-parameter curve rebuilds through.
    fn with_slenderness(&self, s: f64) -> Result<Discretisation, SceneError>;
    /// The compressive strain `1 - a` (mid-span) past which the discretisation's own spurious
    /// instabilities can appear, so that a critical point found beyond it is not verified;
    /// `None` when there is no such limit (the beam elements).
    fn spurious_onset_strain(&self) -> Option<f64> {
        None
    }

    /// The largest compressive principal strain `1 - lambda_min` of the state `u` over the
    /// discretisation's quadrature points (`lambda_min` the smallest principal stretch of the
    /// in-plane `F`), to compare with [`DiscreteProblem::spurious_onset_strain`]; `None` where
    /// that onset is `None` (the beam elements).
    fn max_compressive_strain(&self, _u: &[f64]) -> Option<f64> {
        None
    }

    /// The model's name as the command line spells it (the law's name for a beam).
    fn model_name(&self) -> &'static str;
}

/// The handle the solvers take: a shared pointer to any [`DiscreteProblem`] (cheap to clone),
/// dereferencing to it.
#[derive(Debug, Clone)]
pub struct Discretisation(Arc<dyn DiscreteProblem>);

impl Deref for Discretisation {
    type Target = dyn DiscreteProblem;
    fn deref(&self) -> &Self::Target {
        &*self.0
    }
}

impl Discretisation {
    /// The beam discretisation of `scene` (see [`BeamDiscretisation::new`]).
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        Ok(Self::from_problem(BeamDiscretisation::new(scene)?))
    }

    /// Wraps any implementor.
    pub fn from_problem<P: DiscreteProblem + 'static>(problem: P) -> Self {
        Self(Arc::new(problem))
    }

    /// The problem as a trait object.
    pub fn problem(&self) -> &dyn DiscreteProblem {
        &*self.0
    }
}
