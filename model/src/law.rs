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
    #[inline]
    fn is_convex(&self, e: &Strain) -> bool {
        ConvexityTest::new(self.shear(), self.extension()).holds(&self.tangent(e))
    }

    /// The smallest eigenvalue of the tangent restricted to the free components (units of the
    /// tangent's entries): positive where the law is convex ([`Self::is_convex`], up to
    /// round-off at zero), continuous in the strain, so a root of it locates a convexity loss
    /// by regula falsi rather than by bisection on the boolean.
    fn convexity_margin(&self, e: &Strain) -> f64 {
        let t = self.tangent(e);
        let (idx, n) = free_index(self.shear(), self.extension());
        let at = |i: usize, j: usize| t[(idx[i], idx[j])];
        match n {
            1 => at(0, 0),
            2 => {
                let (a, b, c) = (at(0, 0), at(0, 1), at(1, 1));
                0.5 * (a + c) - (0.25 * (a - c) * (a - c) + b * b).sqrt()
            }
            _ => {
                let m = Matrix3::from_fn(at);
                m.symmetric_eigenvalues().min()
            }
        }
    }
}

/// The test of [`SectionLaw::is_convex`] on an evaluated tangent: its free block positive
/// definite (the free components of a law's constraints, then about 20 flops a call).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ConvexityTest {
    idx: [usize; 3],
    n: usize,
}

impl ConvexityTest {
    /// The test for a law with these constraints.
    #[inline]
    fn new(shear: Constraint, extension: Constraint) -> Self {
        let (idx, n) = free_index(shear, extension);
        Self { idx, n }
    }

    /// True when the free block of the tangent `t` (`Hess Phi` in `(a, gamma, kappa)`
    /// order) is positive definite; the same decision as [`SectionLaw::is_convex`] at the
    /// strain whose tangent `t` is.
    #[inline(always)]
    fn holds(&self, t: &Matrix3<f64>) -> bool {
        let at = |i: usize, j: usize| t[(self.idx[i], self.idx[j])];
        let m = match self.n {
            // (All free: the block is `t` itself, read without the index table.)
            3 => [
                [t[(0, 0)], t[(0, 1)], t[(0, 2)]],
                [t[(1, 0)], t[(1, 1)], t[(1, 2)]],
                [t[(2, 0)], t[(2, 1)], t[(2, 2)]],
            ],
            2 => [
                [at(0, 0), at(0, 1), 0.0],
                [at(1, 0), at(1, 1), 0.0],
                [0.0; 3],
            ],
            _ => [[at(0, 0), 0.0, 0.0], [0.0; 3], [0.0; 3]],
        };
        leading_minors_positive(m, self.n)
    }
}

/// The free components of [`free_components`] without allocating: indices and count.
#[inline]
fn free_index(shear: Constraint, extension: Constraint) -> ([usize; 3], usize) {
    let mut idx = [0usize; 3];
    let mut n = 0;
    if extension == Constraint::Free {
        idx[n] = 0;
        n += 1;
    }
    if shear == Constraint::Free {
        idx[n] = 1;
        n += 1;
    }
    idx[n] = 2;
    (idx, n + 1)
}

/// True when the leading `n x n` block of the symmetric `m` (lower triangle read) is positive
/// definite, by Sylvester's criterion: its leading principal minors `m00`,
/// `m00 m11 - m10^2` and the determinant are all positive (a NaN fails). No square root or
/// division, about 20 flops: the continuation checks every Gauss point of every accepted
/// point (the stack Cholesky it replaces cost about 200 instructions a call, 2.3% of a trace's
/// instructions). It decides as nalgebra's `cholesky().is_some()` except within round-off of
/// singular (test below, 4000 matrices within 1e-3 of singular).
#[inline(always)]
fn leading_minors_positive(m: [[f64; 3]; 3], n: usize) -> bool {
    // (`d > 0.0` is false for NaN.)
    let d1 = m[0][0];
    if n == 1 || d1.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return d1 > 0.0;
    }
    // 2x2 minor, and the cofactors of the last row for the determinant.
    let d2 = d1 * m[1][1] - m[1][0] * m[1][0];
    if n == 2 || d2.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return d2 > 0.0;
    }
    let c0 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let c1 = m[1][0] * m[2][0] - d1 * m[2][1];
    let d3 = m[2][0] * c0 + m[2][1] * c1 + m[2][2] * d2;
    d3 > 0.0
}

/// Indices (into `(a, gamma, kappa)`) of the components a law leaves free.
pub fn free_components(shear: Constraint, extension: Constraint) -> Vec<usize> {
    let (idx, n) = free_index(shear, extension);
    idx[..n].to_vec()
}

/// Validates that every strain component is finite and `a > 0`.
#[inline]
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

#[cfg(test)]
mod convexity_tests {
    use super::leading_minors_positive;

    /// The stack Cholesky test decides as nalgebra's `cholesky().is_some()` on random
    /// symmetric matrices of size 1-3, half of them shifted to within 1e-3 of singular
    /// (a product `A A^T` minus a multiple of the identity near its smallest eigenvalue).
    #[test]
    fn stack_cholesky_decides_as_nalgebra() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut yes, mut no) = (0, 0);
        for case in 0..4000 {
            let n = 1 + case % 3;
            let a = nalgebra::DMatrix::<f64>::from_fn(n, n, |_, _| rnd());
            let mut m = &a * a.transpose();
            let lmin = m.clone().symmetric_eigen().eigenvalues.min();
            let shift = lmin * (1.0 + 1e-3 * rnd());
            for i in 0..n {
                m[(i, i)] -= shift;
            }
            let mut arr = [[0.0; 3]; 3];
            for i in 0..n {
                for j in 0..n {
                    arr[i][j] = m[(i, j)];
                }
            }
            let expected = m.clone().cholesky().is_some();
            assert_eq!(
                leading_minors_positive(arr, n),
                expected,
                "case {case}: {m}"
            );
            if expected {
                yes += 1;
            } else {
                no += 1;
            }
        }
        // Both outcomes occur often, so the comparison is not one-sided.
        assert!(yes > 1000 && no > 1000, "{yes} positive definite, {no} not");
    }
}

#[cfg(test)]
mod margin_tests {
    use crate::{LawKind, Strain};

    /// The margin's sign is the convexity test's (away from its zero), for every law, along
    /// pure bending and bending with extension and shear: both signs occur for the laws that
    /// lose convexity.
    #[test]
    fn convexity_margin_has_the_sign_of_is_convex() {
        let mut negative = 0;
        for kind in LawKind::ALL {
            let law = kind.law();
            for i in 0..200 {
                let kappa = -3.0 + 6.0 * i as f64 / 199.0;
                for (ext, gamma) in [(0.0, 0.0), (-0.2, 0.1), (0.3, -0.2)] {
                    let e = Strain::new(ext, gamma, kappa);
                    if law.check(&e).is_err() {
                        continue;
                    }
                    let m = law.convexity_margin(&e);
                    if m.abs() < 1e-9 {
                        continue;
                    }
                    assert_eq!(m > 0.0, law.is_convex(&e), "{kind:?} {e:?}: margin {m:e}");
                    negative += usize::from(m < 0.0);
                }
            }
        }
        assert!(
            negative > 0,
            "no non-convex state sampled: the test cannot fail"
        );
    }
}
