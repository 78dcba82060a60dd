//! Geometry and material of a beam, and the nondimensional units softbeam reports in.
//!
//! Spec Sec. 1: forces are reported in `mu B H`, moments in `mu B H^2`, distributed forces per
//! reference length as `q L / (mu B H)`, curvatures as `kappa H`, lengths in `H` or `L`. The
//! slenderness is `s = L / H`. Plane strain: the width stretch is 1.

use crate::error::InvalidParameter;
use serde::{Deserialize, Serialize};

/// A beam's material and reference geometry, in any consistent unit system (SI suggested).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Shear modulus `mu` (Pa).
    pub mu: f64,
    /// Width `B` (m), out of plane.
    pub width: f64,
    /// Reference thickness `H` (m).
    pub thickness: f64,
    /// Reference length `L` (m).
    pub length: f64,
}

impl Section {
    /// Validates every field (finite and > 0) and builds the section.
    pub fn new(mu: f64, width: f64, thickness: f64, length: f64) -> Result<Self, InvalidParameter> {
        Ok(Self {
            mu: InvalidParameter::check_positive("shear_modulus", mu)?,
            width: InvalidParameter::check_positive("width", width)?,
            thickness: InvalidParameter::check_positive("thickness", thickness)?,
            length: InvalidParameter::check_positive("length", length)?,
        })
    }

    /// A unit section (`mu = B = H = 1`) of slenderness `s`: nondimensional results are the
    /// dimensional ones.
    pub fn unit(slenderness: f64) -> Result<Self, InvalidParameter> {
        Self::new(1.0, 1.0, 1.0, slenderness)
    }

    /// Slenderness `s = L / H`.
    pub fn slenderness(&self) -> f64 {
        self.length / self.thickness
    }

    /// Force unit `mu B H` (N).
    pub fn force_unit(&self) -> f64 {
        self.mu * self.width * self.thickness
    }

    /// Moment unit `mu B H^2` (N m).
    pub fn moment_unit(&self) -> f64 {
        self.force_unit() * self.thickness
    }

    /// Unit of distributed force per reference length, `mu B H / L` (N/m).
    pub fn distributed_unit(&self) -> f64 {
        self.force_unit() / self.length
    }

    /// Small-strain bending stiffness `EI = mu B H^3 / 3` (plane-strain modulus `4 mu`), N m^2.
    pub fn bending_stiffness(&self) -> f64 {
        self.moment_unit() * self.thickness / 3.0
    }
}

/// Validates a slenderness `s = L/H` (finite and > 0).
pub fn check_slenderness(s: f64) -> Result<f64, InvalidParameter> {
    InvalidParameter::check_positive("slenderness", s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_fields_by_name() {
        let e = Section::new(1.0, 1.0, -2.0, 1.0).unwrap_err();
        assert_eq!(e.name, "thickness");
        let e = Section::new(f64::NAN, 1.0, 1.0, 1.0).unwrap_err();
        assert_eq!(e.name, "shear_modulus");
        let e = Section::new(1.0, 1.0, 1.0, f64::INFINITY).unwrap_err();
        assert_eq!(e.name, "length");
    }

    #[test]
    fn units() {
        let s = Section::new(2.0, 3.0, 0.5, 10.0).unwrap();
        assert_eq!(s.slenderness(), 20.0);
        assert_eq!(s.force_unit(), 3.0);
        assert_eq!(s.moment_unit(), 1.5);
        assert_eq!(s.bending_stiffness(), 0.25);
    }
}
