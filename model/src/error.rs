//! Typed errors of the model crate.

use thiserror::Error;

/// A parameter outside its valid range. Carries the parameter's name, the offending value and the
/// valid range in words, so a CLI can pass it straight to the user.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid {name} = {}: must be {range}", crate::error::show(*.value))]
pub struct InvalidParameter {
    /// Name of the parameter as the user knows it (e.g. `"slenderness"`).
    pub name: &'static str,
    /// The value that was given.
    pub value: f64,
    /// The valid range, in words (e.g. `"finite and > 0"`).
    pub range: &'static str,
}

impl InvalidParameter {
    /// Checks that `value` is finite and strictly positive.
    pub fn check_positive(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(InvalidParameter {
                name,
                value,
                range: "finite and > 0",
            })
        }
    }

    /// Checks that `value` is finite.
    pub fn check_finite(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(InvalidParameter {
                name,
                value,
                range: "finite",
            })
        }
    }
}

/// A strain state outside the domain where a section law is defined or convex.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LawLimit {
    /// The normal stretch `a` is not positive (the section is crushed through itself).
    #[error("normal stretch a = {a} is not positive")]
    NonPositiveStretch {
        /// The offending stretch.
        a: f64,
    },
    /// The plane-strain strip: `det F` is not positive at a quadrature point (an inverted
    /// element; near a bonded face's compressed corner, the onset of a crease).
    #[error(
        "det F = {det} is not positive at a quadrature point: an element of the strip inverts"
    )]
    InvertedElement {
        /// `det F` there.
        det: f64,
    },
    /// The exact-thickness law needs `|kappa H| < a^2` (the inner face would reach zero stretch).
    #[error("curvature |kappa H| = {kappa_h} reached a^2 = {a2} (inner face collapses)")]
    CurvatureLimit {
        /// The curvature kappa*H.
        kappa_h: f64,
        /// The limit a^2.
        a2: f64,
    },
    /// The `consistent` law's shear stiffness `G(a)` vanishes at `a = a_min` (docs/consistent.md):
    /// compression beyond it is outside the law's derivation.
    #[error(
        "normal stretch a = {a} is at or below a_min = {a_min}, where the consistent law's \
         shear stiffness vanishes"
    )]
    ShearStiffnessLost {
        /// The offending stretch.
        a: f64,
        /// The law's smallest stretch.
        a_min: f64,
    },
    /// A strain component is NaN or infinite.
    #[error("strain component {name} = {value} is not finite")]
    NonFinite {
        /// Which component.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// A scalar root search that could not be completed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RootError {
    /// The function has the same sign at both ends of the bracket.
    #[error("no sign change of {what} on [{lo}, {hi}]")]
    NoBracket {
        /// What was being solved for.
        what: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The root finder stopped at its iteration limit without meeting its convergence test.
    #[error("root finder for {what} did not converge in {iterations} iterations (best iterate {})", crate::error::show(*.best))]
    NotConverged {
        /// What was being solved for.
        what: &'static str,
        /// Iterations done.
        iterations: u64,
        /// The best iterate (not a root to the requested tolerance).
        best: f64,
    },
    /// The root finder failed (reports argmin's message).
    #[error("root finder failed for {what}: {message}")]
    Solver {
        /// What was being solved for.
        what: &'static str,
        /// The solver's message.
        message: String,
    },
}

/// A number for messages: plain decimal for moderate magnitudes, scientific notation for
/// very large or very small ones (Rust's `{}` prints `1e-300` as 300 decimal digits).
pub fn show(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
