//! The section-law trait: everything a solver needs from a constitutive law.
//!
//! A law maps the strains `(a, gamma, kappa)` of [`Strain`] to a stored energy per reference
//! length `Phi` (in `mu B H`), its gradient (the forces `N_n, N_s, M`) and its Hessian (the 3x3
//! symmetric tangent in the order `(a, gamma, kappa H)`). Spec Sec. 4.

use crate::error::LawLimit;
use crate::strain::{Forces, Strain};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// Whether a strain component is free or constrained to its reference value by the kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Constraint {
    /// The component is a free field; its force comes from the law.
    Free,
    /// The component is held at its reference value (`gamma = 0`, or `a = 1`); its force is a
    /// reaction the law does not give (reported as 0 by [`SectionLaw::forces`]).
    Fixed,
}

/// A hyperelastic beam section law `Phi(a, gamma, kappa)`, nondimensional (theory Sec. 4).
///
/// Conventions: energy per reference length in `mu B H`; `kappa` means `kappa H`; forces in
/// `mu B H`, moment in `mu B H^2`; tangent `d^2 Phi / d(a, gamma, kappa)^2`. For a component
/// whose [`Constraint`] is `Fixed`, the energy is evaluated with that component at its reference
/// value and its force and tangent row are zero.
pub trait SectionLaw: std::fmt::Debug + Send + Sync {
    /// Short name (as on the command line).
    fn name(&self) -> &'static str;
    /// Shear: free (Timoshenko type) or fixed at `gamma = 0` (Euler-Bernoulli type).
    fn shear(&self) -> Constraint;
    /// Extension: free or fixed at `a = 1` (inextensible).
    fn extension(&self) -> Constraint;
    /// The law's domain: `Err` where the law is not defined (e.g. `a <= 0`).
    fn check(&self, e: &Strain) -> Result<(), LawLimit>;
    /// Stored energy per reference length, `Phi / (mu B H)`.
    fn energy(&self, e: &Strain) -> f64;
    /// The forces `grad Phi`.
    fn forces(&self, e: &Strain) -> Forces;
    /// The tangent `Hess Phi` in `(a, gamma, kappa)` order (symmetric).
    fn tangent(&self, e: &Strain) -> Matrix3<f64>;

    /// Energy, forces and tangent in one call (laws override it to share the work).
    fn evaluate(&self, e: &Strain) -> (f64, Forces, Matrix3<f64>) {
        (self.energy(e), self.forces(e), self.tangent(e))
    }

    /// True when the tangent restricted to the free components is positive definite (the law is
    /// locally convex: a section in this state is materially stable). Spec Sec. 4 "Convexity".
    fn is_convex(&self, e: &Strain) -> bool {
        let t = self.tangent(e);
        let free = free_components(self.shear(), self.extension());
        let n = free.len();
        let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
        for (i, &fi) in free.iter().enumerate() {
            for (j, &fj) in free.iter().enumerate() {
                m[(i, j)] = t[(fi, fj)];
            }
        }
        m.cholesky().is_some()
    }
}

/// Indices (into `(a, gamma, kappa)`) of the components a law leaves free.
pub fn free_components(shear: Constraint, extension: Constraint) -> Vec<usize> {
    let mut v = Vec::with_capacity(3);
    if extension == Constraint::Free {
        v.push(0);
    }
    if shear == Constraint::Free {
        v.push(1);
    }
    v.push(2);
    v
}

/// Validates that every strain component is finite and `a > 0`.
pub(crate) fn check_basic(e: &Strain) -> Result<(), LawLimit> {
    // Fast path (the assembly calls this at every Gauss point).
    if e.ext.is_finite() && e.gamma.is_finite() && e.kappa.is_finite() && e.a() > 0.0 {
        return Ok(());
    }
    for (name, value) in [("a - 1", e.ext), ("gamma", e.gamma), ("kappa H", e.kappa)] {
        if !value.is_finite() {
            return Err(LawLimit::NonFinite { name, value });
        }
    }
    if e.a() <= 0.0 {
        return Err(LawLimit::NonPositiveStretch { a: e.a() });
    }
    Ok(())
}
