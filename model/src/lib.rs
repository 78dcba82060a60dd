//! # softbeam-model
//!
//! Section laws and analytic solutions of the planar finite-strain beam of He, Lou, Dong et al.,
//! "A shearable and thickness stretchable finite strain beam model for soft structures",
//! Meccanica 53 (2018) 3759-3777, and of the cheaper members of its family. The model
//! is written out in the repository's `docs/theory.md` (cited below as "theory Sec. N").
//!
//! Everything here is nondimensional: energies per reference length and forces in `mu B H`,
//! moments in `mu B H^2`, curvature as `kappa H`, slenderness `s = L / H` (theory Sec. 1).
//!
//! - [`strain`]: the strains `(a, gamma, kappa)` and forces `(N_n, N_s, M)`;
//! - [`law`] and [`laws`]: the [`SectionLaw`] trait and the laws of the family;
//! - [`stiffness`]: the paper's Appendix-2 stiffnesses in its `(lambda, alpha)` variables;
//! - [`analytic`]: uniaxial tension, simple shear, pure bending, Rivlin's exact bending and the
//!   closed-form critical loads of an axially loaded straight beam;
//! - [`slab`]: the exact plane-strain bifurcation of the incompressible neo-Hookean slab;
//! - [`consistent`]: the `consistent` law, exact to the next order in `H/L` (docs/consistent.md).

pub mod analytic;
pub mod consistent;
pub mod error;
pub mod law;
pub mod laws;
pub mod roots;
pub mod section;
pub mod slab;
pub mod stiffness;
pub mod strain;

pub use analytic::{Critical, NoCritical, Support};
pub use consistent::Consistent;
pub use error::{InvalidParameter, LawLimit, RootError};
pub use law::{Constraint, SectionLaw};
pub use laws::{EulerBernoulli, LawKind, LinearElastica, Timoshenko, TimoshenkoExactThickness};
pub use section::Section;
pub use stiffness::{appendix2, Appendix2};
pub use strain::{Forces, Strain};

#[cfg(test)]
mod law_tests;
