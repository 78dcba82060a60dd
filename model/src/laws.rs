//! The laws of the family (theory Sec. 4): the paper's neo-Hookean Timoshenko law, its
//! Euler-Bernoulli predecessor, the exact-thickness variant and the linear (Reissner) elastica.
//!
//! All in nondimensional units (energy per reference length in `mu B H`, `kappa` = `kappa H`).

use crate::error::LawLimit;
use crate::law::{check_basic, Constraint, SectionLaw};
use crate::strain::{Forces, Strain};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// `a^2 - 1 = ext (2 + ext)`, free of cancellation near `a = 1`.
#[inline]
fn a2_minus_1(ext: f64) -> f64 {
    ext * (2.0 + ext)
}

/// The paper's law (its Eq. 21), theory Sec. 4:
/// `Phi = (1/2)(a^2 + gamma^2 + a^-2 - 2) + kappa^2 / (6 a^6)`,
/// `N_n = a - a^-3 - kappa^2 / a^7`, `N_s = gamma`, `M = kappa / (3 a^6)`.
///
/// Convex only while `5 kappa^2 < a^8 + 3 a^4`; at `N_n = 0` its moment peaks at `M = 1/6` for
/// `kappa H = sqrt 2` (a spurious maximum of the `O(kappa^2)` truncation, theory Sec. 4).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Timoshenko;

/// The Euler-Bernoulli predecessor: the paper's energy with `gamma = 0` held by the kinematics
/// (`phi = theta`), theory Sec. 4.3. `N_s` is a reaction. (Assumed form, theory Sec. 0.)
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EulerBernoulli;

/// Same kinematics as [`Timoshenko`] with the thickness integral of the neo-Hookean energy taken
/// exactly (theory Sec. 4.2): `Phi = (1/2)(a^2 + gamma^2 - 2) + atanh(x) / (2 kappa)`,
/// `x = kappa / a^2`, defined for `|x| < 1`. Reproduces Rivlin's pure bending exactly and has the
/// truncated law's buckling loads.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TimoshenkoExactThickness;

/// The classical extensible, shearable (Reissner) elastica, the infinitesimal-strain limit
/// (theory Sec. 4.3): `Phi = (1/2)(EA (a-1)^2 + GA gamma^2 + EI kappa^2)` with `EA = 4`,
/// `GA = 1`, `EI = 1/3` (times `mu B H`, `H^2`); no shear correction factor.
/// `extensible = false` holds `a = 1`, `shearable = false` holds `gamma = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct LinearElastica {
    /// Axial strain free (`EA = 4`) or held at zero.
    pub extensible: bool,
    /// Shear free (`GA = 1`) or held at zero.
    pub shearable: bool,
}

/// Plane-strain axial stiffness `EA / (mu B H) = 4`.
pub const EA: f64 = 4.0;
/// Shear stiffness `GA / (mu B H) = 1`.
pub const GA: f64 = 1.0;
/// Bending stiffness `EI / (mu B H^3) = 1/3`.
pub const EI: f64 = 1.0 / 3.0;

fn neo_hookean_membrane(e: &Strain) -> (f64, f64, f64) {
    // returns (energy part (1/2)(a - 1/a)^2, its derivative a - a^-3, second derivative 1 + 3a^-4)
    let a = e.a();
    let w = a2_minus_1(e.ext);
    let a3 = a * a * a;
    (
        0.5 * (w / a) * (w / a),
        w * (a * a + 1.0) / a3,
        1.0 + 3.0 / (a3 * a),
    )
}

/// The paper's law and its unshearable form: energy, forces and tangent in one pass with a
/// single division (powers of `1/a`), ~35 flops.
#[inline]
fn truncated(e: &Strain, shear: bool) -> (f64, Forces, Matrix3<f64>) {
    let a = e.a();
    let g = if shear { e.gamma } else { 0.0 };
    let k = e.kappa;
    let ia = 1.0 / a;
    let ia2 = ia * ia;
    let ia3 = ia2 * ia;
    let ia4 = ia2 * ia2;
    let ia6 = ia4 * ia2;
    let ia7 = ia6 * ia;
    // Membrane part (1/2)(a - 1/a)^2 = (1/2)((a^2 - 1)/a)^2, its derivative a - a^-3 and
    // second derivative 1 + 3 a^-4, free of cancellation near a = 1.
    let w = a2_minus_1(e.ext);
    let wa = w * ia;
    let wm = 0.5 * wa * wa;
    let nm = w * (a * a + 1.0) * ia3;
    let dm = 1.0 + 3.0 * ia4;
    let kk = k * k;
    let energy = wm + 0.5 * g * g + kk * ia6 * (1.0 / 6.0);
    let f = Forces {
        n: nm - kk * ia7,
        s: g,
        m: k * ia6 * (1.0 / 3.0),
    };
    let gg = if shear { 1.0 } else { 0.0 };
    let t = Matrix3::new(
        dm + 7.0 * kk * ia7 * ia,
        0.0,
        -2.0 * k * ia7,
        0.0,
        gg,
        0.0,
        -2.0 * k * ia7,
        0.0,
        ia6 * (1.0 / 3.0),
    );
    (energy, f, t)
}

impl SectionLaw for Timoshenko {
    fn name(&self) -> &'static str {
        "timoshenko"
    }
    #[inline]
    fn shear(&self) -> Constraint {
        Constraint::Free
    }
    #[inline]
    fn extension(&self) -> Constraint {
        Constraint::Free
    }
    #[inline]
    fn check(&self, e: &Strain) -> Result<(), LawLimit> {
        check_basic(e)
    }
    fn energy(&self, e: &Strain) -> f64 {
        truncated(e, true).0
    }
    fn forces(&self, e: &Strain) -> Forces {
        truncated(e, true).1
    }
    #[inline]
    fn tangent(&self, e: &Strain) -> Matrix3<f64> {
        truncated(e, true).2
    }
    #[inline]
    fn evaluate(&self, e: &Strain) -> (f64, Forces, Matrix3<f64>) {
        truncated(e, true)
    }
}

impl SectionLaw for EulerBernoulli {
    fn name(&self) -> &'static str {
        "eb"
    }
    #[inline]
    fn shear(&self) -> Constraint {
        Constraint::Fixed
    }
    #[inline]
    fn extension(&self) -> Constraint {
        Constraint::Free
    }
    #[inline]
    fn check(&self, e: &Strain) -> Result<(), LawLimit> {
        check_basic(e)
    }
    fn energy(&self, e: &Strain) -> f64 {
        truncated(e, false).0
    }
    fn forces(&self, e: &Strain) -> Forces {
        truncated(e, false).1
    }
    #[inline]
    fn tangent(&self, e: &Strain) -> Matrix3<f64> {
        truncated(e, false).2
    }
    #[inline]
    fn evaluate(&self, e: &Strain) -> (f64, Forces, Matrix3<f64>) {
        truncated(e, false)
    }
}

/// `sum_{j>=1} c_j x^{2j}` style series helper: sums `term(j) * x2^(j-1)` for j = 1.. until the
/// terms fall below 1e-18 of the sum (at most 200 terms; used for `|x| < 0.5`).
fn series(x2: f64, term: impl Fn(f64) -> f64) -> f64 {
    let mut sum = 0.0;
    let mut p = 1.0;
    for j in 1..=200 {
        let t = term(j as f64) * p;
        sum += t;
        if t.abs() <= 1e-18 * sum.abs() {
            break;
        }
        p *= x2;
    }
    sum
}

/// Below this `|x| = |kappa H| / a^2` the exact-thickness law is evaluated by its Taylor series.
const EXACT_SERIES_LIMIT: f64 = 0.5;

fn exact_thickness(e: &Strain) -> (f64, Forces, Matrix3<f64>) {
    let a = e.a();
    let g = e.gamma;
    let k = e.kappa;
    let a2 = a * a;
    let a4 = a2 * a2;
    let x = k / a2;
    let x2 = x * x;
    let (wm, _, _) = neo_hookean_membrane(e);
    // Energy beyond the membrane part: (1/(2 a^2)) (atanh(x)/x - 1).
    // Bending: M = (1/a^4) sum j/(2j+1) x^(2j-1);  Phi_kk = (1/a^6) sum j(2j-1)/(2j+1) x^(2j-2).
    let (eb, m, kk) = if x.abs() < EXACT_SERIES_LIMIT {
        let s_e = x2 * series(x2, |j| 1.0 / (2.0 * j + 1.0));
        let s_m = x * series(x2, |j| j / (2.0 * j + 1.0));
        let s_k = series(x2, |j| j * (2.0 * j - 1.0) / (2.0 * j + 1.0));
        (s_e / (2.0 * a2), s_m / a4, s_k / (a4 * a2))
    } else {
        let at = x.atanh();
        let d = a4 - k * k;
        (
            (at / x - 1.0) / (2.0 * a2),
            (x / (1.0 - x2) - at) / (2.0 * k * k),
            at / (k * k * k) - a2 * (a4 - 2.0 * k * k) / (k * k * d * d),
        )
    };
    // D - 1 = a^4 - 1 - kappa^2 without cancellation.
    let w = a2_minus_1(e.ext);
    let d = a4 - k * k;
    let dm1 = w * (a2 + 1.0) - k * k;
    let energy = wm + 0.5 * g * g + eb;
    let f = Forces {
        n: a * dm1 / d,
        s: g,
        m,
    };
    let ak = -2.0 * a * k / (d * d);
    let t = Matrix3::new(
        1.0 + (3.0 * a4 + k * k) / (d * d),
        0.0,
        ak,
        0.0,
        1.0,
        0.0,
        ak,
        0.0,
        kk,
    );
    (energy, f, t)
}

impl SectionLaw for TimoshenkoExactThickness {
    fn name(&self) -> &'static str {
        "timoshenko-exact"
    }
    fn shear(&self) -> Constraint {
        Constraint::Free
    }
    fn extension(&self) -> Constraint {
        Constraint::Free
    }
    fn check(&self, e: &Strain) -> Result<(), LawLimit> {
        check_basic(e)?;
        let a2 = e.a() * e.a();
        if e.kappa.abs() >= a2 {
            return Err(LawLimit::CurvatureLimit {
                kappa_h: e.kappa.abs(),
                a2,
            });
        }
        Ok(())
    }
    fn energy(&self, e: &Strain) -> f64 {
        exact_thickness(e).0
    }
    fn forces(&self, e: &Strain) -> Forces {
        exact_thickness(e).1
    }
    fn tangent(&self, e: &Strain) -> Matrix3<f64> {
        exact_thickness(e).2
    }
    fn evaluate(&self, e: &Strain) -> (f64, Forces, Matrix3<f64>) {
        exact_thickness(e)
    }
}

impl LinearElastica {
    fn stiffness(&self) -> [f64; 3] {
        [
            if self.extensible { EA } else { 0.0 },
            if self.shearable { GA } else { 0.0 },
            EI,
        ]
    }
}

impl SectionLaw for LinearElastica {
    fn name(&self) -> &'static str {
        match (self.extensible, self.shearable) {
            (true, true) => "linear",
            (true, false) => "linear-unshearable",
            (false, true) => "linear-inextensible-shearable",
            (false, false) => "euler",
        }
    }
    fn shear(&self) -> Constraint {
        if self.shearable {
            Constraint::Free
        } else {
            Constraint::Fixed
        }
    }
    fn extension(&self) -> Constraint {
        if self.extensible {
            Constraint::Free
        } else {
            Constraint::Fixed
        }
    }
    fn check(&self, e: &Strain) -> Result<(), LawLimit> {
        check_basic(e)
    }
    fn energy(&self, e: &Strain) -> f64 {
        let [ea, ga, ei] = self.stiffness();
        0.5 * (ea * e.ext * e.ext + ga * e.gamma * e.gamma + ei * e.kappa * e.kappa)
    }
    fn forces(&self, e: &Strain) -> Forces {
        let [ea, ga, ei] = self.stiffness();
        Forces {
            n: ea * e.ext,
            s: ga * e.gamma,
            m: ei * e.kappa,
        }
    }
    fn tangent(&self, _e: &Strain) -> Matrix3<f64> {
        let [ea, ga, ei] = self.stiffness();
        Matrix3::from_diagonal(&nalgebra::Vector3::new(ea, ga, ei))
    }
}

/// Every law of the family by name: the value scenes, the CLI and sweeps pass around.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LawKind {
    /// Classical Euler: linear, inextensible, unshearable (`EI = 1/3`). Alias
    /// `linear-inextensible`.
    #[serde(alias = "linear-inextensible")]
    Euler,
    /// Linear, extensible, unshearable (`EA = 4`, `EI = 1/3`).
    LinearUnshearable,
    /// Linear extensible, shearable (Reissner) elastica (`EA = 4`, `GA = 1`, `EI = 1/3`).
    Linear,
    /// Finite-strain Euler-Bernoulli predecessor ([`EulerBernoulli`]).
    #[serde(rename = "eb")]
    EulerBernoulli,
    /// The paper's finite-strain Timoshenko law ([`Timoshenko`]).
    Timoshenko,
    /// Exact-thickness Timoshenko law ([`TimoshenkoExactThickness`]).
    TimoshenkoExact,
    /// The law exact to the next order in `H/L` ([`crate::consistent::Consistent`]).
    Consistent,
}

impl LawKind {
    /// All laws, from the cheapest to the richest.
    pub const ALL: [LawKind; 7] = [
        LawKind::Euler,
        LawKind::LinearUnshearable,
        LawKind::Linear,
        LawKind::EulerBernoulli,
        LawKind::Timoshenko,
        LawKind::TimoshenkoExact,
        LawKind::Consistent,
    ];

    /// The accepted names, for error messages.
    pub const NAMES: &'static str =
        "euler (linear-inextensible), linear-unshearable, linear, eb, timoshenko, timoshenko-exact, \
         consistent";

    /// The law as a trait object.
    pub fn law(self) -> &'static dyn SectionLaw {
        match self {
            LawKind::Euler => &LinearElastica {
                extensible: false,
                shearable: false,
            },
            LawKind::LinearUnshearable => &LinearElastica {
                extensible: true,
                shearable: false,
            },
            LawKind::Linear => &LinearElastica {
                extensible: true,
                shearable: true,
            },
            LawKind::EulerBernoulli => &EulerBernoulli,
            LawKind::Timoshenko => &Timoshenko,
            LawKind::TimoshenkoExact => &TimoshenkoExactThickness,
            LawKind::Consistent => &crate::consistent::Consistent,
        }
    }

    /// The command-line name.
    pub fn name(self) -> &'static str {
        self.law().name()
    }
}

impl fmt::Display for LawKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown law name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown law `{0}`: expected one of {names}", names = LawKind::NAMES)]
pub struct UnknownLaw(pub String);

impl FromStr for LawKind {
    type Err = UnknownLaw;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s.trim().to_ascii_lowercase().as_str() {
            "euler" | "linear-inextensible" => LawKind::Euler,
            "linear-unshearable" => LawKind::LinearUnshearable,
            "linear" => LawKind::Linear,
            "eb" | "euler-bernoulli" => LawKind::EulerBernoulli,
            "timoshenko" => LawKind::Timoshenko,
            "timoshenko-exact" => LawKind::TimoshenkoExact,
            "consistent" => LawKind::Consistent,
            _ => return Err(UnknownLaw(s.to_string())),
        })
    }
}
