//! Strain measures and section forces (theory Sec. 3).
//!
//! All quantities are nondimensional: the curvature is `kappa H`, forces are in `mu B H`, the
//! moment in `mu B H^2`.

use serde::{Deserialize, Serialize};

/// The section strains `(a, gamma, kappa)` of theory Sec. 3.
///
/// The normal stretch is stored as `ext = a - 1` (the paper's `lambda_n`), so that states close
/// to the reference (slender beams, `1 - a ~ 1e-10`) keep full relative precision.
/// - `a = 1 + ext = x' cos(phi) + y' sin(phi)`: stretch along the section normal `e_n`;
/// - `gamma = -x' sin(phi) + y' cos(phi)`: shear;
/// - `kappa = phi' H` (nondimensional curvature).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Strain {
    /// `a - 1` (the paper's `lambda_n`).
    pub ext: f64,
    /// Shear `gamma`.
    pub gamma: f64,
    /// Curvature `kappa H`.
    pub kappa: f64,
}

impl Strain {
    /// The reference (unstrained) state.
    pub const ZERO: Strain = Strain {
        ext: 0.0,
        gamma: 0.0,
        kappa: 0.0,
    };

    /// From `a - 1`, `gamma` and `kappa H`.
    #[inline]
    pub fn new(ext: f64, gamma: f64, kappa: f64) -> Self {
        Self { ext, gamma, kappa }
    }

    /// From the stretch `a` itself (loses relative precision in `a - 1` when `a ~ 1`).
    pub fn from_stretch(a: f64, gamma: f64, kappa: f64) -> Self {
        Self::new(a - 1.0, gamma, kappa)
    }

    /// From the paper's variables: `a = lambda cos(alpha)`, `gamma = lambda sin(alpha)`.
    pub fn from_lambda_alpha(lambda: f64, alpha: f64, kappa: f64) -> Self {
        Self::from_stretch(lambda * alpha.cos(), lambda * alpha.sin(), kappa)
    }

    /// The normal stretch `a = 1 + lambda_n`.
    #[inline]
    pub fn a(&self) -> f64 {
        1.0 + self.ext
    }

    /// The centreline stretch `lambda = sqrt(a^2 + gamma^2)`.
    pub fn lambda(&self) -> f64 {
        self.a().hypot(self.gamma)
    }

    /// The shear angle `alpha = atan2(gamma, a)` between the section normal and the tangent.
    pub fn alpha(&self) -> f64 {
        self.gamma.atan2(self.a())
    }

    /// The components as an array `[ext, gamma, kappa]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.ext, self.gamma, self.kappa]
    }

    /// True when all components are finite.
    pub fn is_finite(&self) -> bool {
        self.ext.is_finite() && self.gamma.is_finite() && self.kappa.is_finite()
    }
}

/// The section forces: energy derivatives `(N_n, N_s, M) = grad Phi` (theory Sec. 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Forces {
    /// Normal force `N_n = dPhi/da`, along `e_n`, in `mu B H`.
    pub n: f64,
    /// Shear force `N_s = dPhi/dgamma`, along `e_phi`, in `mu B H`.
    pub s: f64,
    /// Bending moment `M = dPhi/d(kappa)`, in `mu B H^2`.
    pub m: f64,
}

impl Forces {
    /// The components as an array `[n, s, m]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.n, self.s, self.m]
    }

    /// The paper's tangential force `T = N_n cos(alpha) + N_s sin(alpha)` and normal force
    /// `S = -N_n sin(alpha) + N_s cos(alpha)` (theory Sec. 4), for the shear angle of `strain`.
    pub fn tangential_normal(&self, strain: &Strain) -> (f64, f64) {
        let (sa, ca) = strain.alpha().sin_cos();
        (self.n * ca + self.s * sa, -self.n * sa + self.s * ca)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda_alpha_round_trip() {
        let e = Strain::from_lambda_alpha(1.3, 0.4, 0.2);
        assert!((e.lambda() - 1.3).abs() < 1e-15);
        assert!((e.alpha() - 0.4).abs() < 1e-15);
        assert!((e.a() - 1.3 * 0.4f64.cos()).abs() < 1e-15);
        assert!((e.gamma - 1.3 * 0.4f64.sin()).abs() < 1e-15);
    }
}
