//! # softbeam-incremental
//!
//! Turns a planar beam [`Scene`] (any law of `softbeam-model`, supports, dead loads scaled by
//! one load parameter `p`) into a discrete nonlinear equilibrium problem, solves it by Newton's
//! method, and linearises it about any equilibrium: the paper's incremental equilibrium
//! equations in discrete form, whose tangent gives the stability index and buckling modes.
//!
//! - [`scene`]: the problem description;
//! - [`problem`]: the [`DiscreteProblem`] trait the solvers drive and its handle [`Discretisation`];
//! - [`discretisation`]: the beam's mesh, dof map, energy, residual `R(u, p)`, tangent `K(u, p)`, `dR/dp`;
//! - [`newton`]: Newton with line search, [`Stats`], typed [`SolveError`];
//! - [`linearisation`]: factorisation, inertia (stability index), eigenpairs near zero;
//! - [`strip`], [`strip_problem`]: the plane-strain strip and its reading of a [`Scene`];
//! - [`band`], [`linsolve`]: banded `LDL^T` with inertia, faer sparse-LU fallback;
//! - [`fdcheck`]: the shared finite-difference check of residuals and tangents.
//!
//! Nondimensional coordinates: `X / L`, displacements `/ L`, energy `/ (mu B H L)`.

pub mod band;
pub mod discretisation;
mod element;
pub mod fdcheck;
pub mod kinematics;
pub mod linearisation;
pub mod linsolve;
pub mod newton;
pub mod problem;
pub mod quadrature;
pub mod scene;
pub mod shape;
pub mod strip;
pub mod strip_problem;
pub mod trig;

pub use discretisation::{BeamDiscretisation, EvalError, Evaluation, Family, Need};
pub use linearisation::{EigenPair, Linearisation, LinearisationError};
pub use newton::{solve, Equilibrium, NewtonOptions, SolveError, Stats};
pub use problem::{DiscreteProblem, Discretisation, Measures};
pub use scene::{ColumnSupports, End, Load, LoadKind, Resolution, Scene, SceneError, Support};
pub use strip_problem::{StripProblem, StripResolution};

#[cfg(test)]
mod tests;
