//! # softbeam-bifurcation
//!
//! Where the discrete equilibrium of a `softbeam-incremental` scene loses stability: critical
//! loads and modes along the fundamental path ([`critical`]), the classical linearised
//! buckling eigenproblem for comparison ([`linear_buckling`]), and branch following through
//! folds and bifurcation points ([`continuation`]).

pub mod continuation;
pub mod critical;
pub mod linear_buckling;
pub mod tradeoff;

#[cfg(test)]
mod critical_tests;

#[cfg(test)]
mod tradeoff_tests;
