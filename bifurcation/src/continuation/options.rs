//! Validated options of a continuation run.
//!
//! [`ContinuationOptions`] is plain data (serde); [`ContinuationOptions::validate`] checks every
//! field and names the offending one in a typed [`OptionsError`]. The tracer validates before it
//! does any work.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Largest number of points a run may ask for (a safeguard against absurd input such as
/// `1e12`: every point keeps its state vector).
pub const MAX_POINTS: usize = 10_000_000;

/// Largest corrector iteration count a run may ask for.
pub const MAX_CORRECTOR_ITERATIONS: usize = 1000;

/// Largest number of localisation iterations per special point.
pub const MAX_LOCALISATION_ITERATIONS: usize = 200;

/// An invalid option: which field, its value, what is valid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptionsError {
    /// A field outside its valid range.
    #[error("invalid continuation option {field} = {value}: must be {requirement}")]
    Invalid {
        /// The field name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is valid.
        requirement: &'static str,
    },
}

fn invalid(field: &'static str, value: f64, requirement: &'static str) -> OptionsError {
    OptionsError::Invalid {
        field,
        value,
        requirement,
    }
}

/// How the path is parametrised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Pseudo-arclength continuation in `(u, p)` with the bordered solve (passes folds).
    PseudoArclength,
    /// Natural-parameter continuation: steps in `p`, Newton in `u` at fixed `p`, tangent
    /// predictor `du/dp = -K^-1 dR/dp`. Cannot pass a fold (it stops there with
    /// [`super::StopReason::StepTooSmall`]); the simple fallback.
    Natural,
}

/// Order of the PALC predictor (`continuation::palc`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Predictor {
    /// [`Predictor::ThirdOrder`] on a beam discretisation (one with a section law),
    /// [`Predictor::SecondOrder`] on a continuum (the plane-strain strip). On the strip, past
    /// its elements' spurious onset, the third-order predictor changed the platen column's
    /// paths: at L/H 5 on 40 x 8 Q2 elements it ended on an inverted element at a sway of
    /// 0.714 where the second-order one reaches 90 degrees, and at L/H 20 the nested-mesh
    /// estimate of the platen reference went from 3.1e-7 (observed order 5.4) to 1.3e-5 (no
    /// order) (`docs/strip.md`, `docs/tolerance.md`, 2026-12-25).
    #[default]
    Auto,
    /// The second-order Taylor step with the difference-quotient curvature.
    SecondOrder,
    /// The cubic Hermite extrapolation through the last two points and their tangents.
    ThirdOrder,
}

impl Predictor {
    /// True when the third-order predictor is used on `disc`.
    pub fn is_third_order_on(self, disc: &softbeam_incremental::Discretisation) -> bool {
        match self {
            Self::Auto => disc.law().is_some(),
            Self::SecondOrder => false,
            Self::ThirdOrder => true,
        }
    }
}

/// Initial direction of the path when it starts from an equilibrium without a given tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// `dp/ds > 0` at the start.
    IncreasingLoad,
    /// `dp/ds < 0` at the start.
    DecreasingLoad,
}

/// A scalar field value that can be monitored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantity {
    /// Cross-section rotation `phi` (rad) at `X / L = at`.
    Rotation {
        /// Position `X / L`.
        at: f64,
    },
    /// Transverse displacement `v = y / L` at `X / L = at`.
    Deflection {
        /// Position `X / L`.
        at: f64,
    },
    /// Axial displacement `u = (x - X) / L` at `X / L = at`.
    AxialDisplacement {
        /// Position `X / L`.
        at: f64,
    },
}

impl Quantity {
    /// The position `X / L`.
    pub fn at(self) -> f64 {
        match self {
            Quantity::Rotation { at }
            | Quantity::Deflection { at }
            | Quantity::AxialDisplacement { at } => at,
        }
    }

    /// The value on state `u` of `disc`.
    pub fn value(self, disc: &softbeam_incremental::Discretisation, u: &[f64]) -> f64 {
        let (ux, vy, phi) = disc.field(u, self.at());
        match self {
            Quantity::Rotation { .. } => phi,
            Quantity::Deflection { .. } => vy,
            Quantity::AxialDisplacement { .. } => ux,
        }
    }
}

/// Stop when `|quantity| >= bound` (the crossing is localised: the last point has
/// `|quantity| = bound` to the localisation tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonitorBound {
    /// What is monitored.
    pub quantity: Quantity,
    /// The bound on its absolute value (`> 0`).
    pub bound: f64,
}

/// Options of a continuation run. Step lengths are in the scaled arclength of
/// [`super::palc`]: `ds^2 = |du|^2 / n + (dp / p_ref)^2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuationOptions {
    /// Parametrisation.
    pub method: Method,
    /// Initial step length.
    pub ds0: f64,
    /// Smallest step length: a step that fails at `ds_min` stops the run.
    pub ds_min: f64,
    /// Largest step length.
    pub ds_max: f64,
    /// Largest number of delivered points (regular and special), `1..=MAX_POINTS`.
    pub max_points: usize,
    /// Lower load bound `p_min` (`mu B H`, or `mu B H / L` for distributed loads): the run
    /// stops where `p` reaches it (localised).
    pub p_min: f64,
    /// Upper load bound `p_max` (localised like `p_min`).
    pub p_max: f64,
    /// Optional monitored quantity and its bound.
    pub monitor: Option<MonitorBound>,
    /// Corrector iterations the step control aims at.
    pub target_iterations: usize,
    /// Corrector iterations after which a step is rejected and halved.
    pub max_corrector_iterations: usize,
    /// Largest angle (rad) between successive unit tangents; a step exceeding it is rejected
    /// and halved, and steps are sized to aim at half of it.
    pub max_angle: f64,
    /// Largest step growth factor per accepted step (`> 1`).
    pub max_growth: f64,
    /// Largest change per step of the end-section rotations `phi(0)` and `phi(L)` (rad; the
    /// trace's `base_rotation` and `tip_rotation`), `> 0`; `+inf` (the default): no bound.
    /// Each step is sized so that its change predicted by the tangent is at most this; a
    /// step whose actual change exceeds it by more than a quarter is rejected and retried
    /// shorter. A bound on what a plot of the trace shows, not on accuracy (`palc`).
    #[serde(default = "unbounded")]
    pub max_rotation_step: f64,
    /// Largest change per step of the load in units of the load scale, `|dp| / p_ref` (of
    /// `F L^2 / EI` by default), `> 0`; `+inf` (the default): no bound. Enforced like
    /// [`Self::max_rotation_step`].
    #[serde(default = "unbounded")]
    pub max_load_step: f64,
    /// Newton tolerance: `||R||_inf <= rtol * force_scale(p)` (as in
    /// `softbeam_incremental::newton`).
    pub rtol: f64,
    /// Load scale `p_ref` of the arclength; `None`: `EI / L^2 = 1 / (3 s^2)` in `mu B H`, so
    /// that `p / p_ref` is `F L^2 / EI` (or `q L^3 / EI` for distributed loads).
    pub load_scale: Option<f64>,
    /// Initial direction when the start has no given tangent.
    pub direction: Direction,
    /// Detect and localise folds (sign changes of `dp/ds`).
    pub detect_folds: bool,
    /// Detect and localise branch points (stability-index changes without a fold).
    pub detect_branch_points: bool,
    /// Detect and localise the first loss of the law's convexity at some Gauss point.
    pub detect_convexity_loss: bool,
    /// Stop at the first convexity loss (default `false`: the path continues through the law's
    /// softening, e.g. past its moment capacity).
    pub stop_at_convexity_loss: bool,
    /// Localisation tolerance on the step length, relative to the bracketing step.
    pub localisation_tol: f64,
    /// Most localisation iterations per special point.
    pub max_localisation_iterations: usize,
    /// Relative size of a full Newton step (displacements against `||u||_inf`, the load
    /// against `|p|`) after which the corrector assembles only the residual of the new
    /// iterate and, if it has converged, keeps the previous iterate's factorisation for the
    /// point: its tangent (the next predictor) and its stability index, so the point costs no
    /// factorisation of its own. `0`: never. `[0, 1)`.
    ///
    /// The two states are at most this far apart, so the tangent differs from the point's own
    /// by about as much, and the index can differ only where an eigenvalue of `K` crosses zero
    /// between them. To keep every event where it is: a lagged point is accepted only with the
    /// base's index and no fold against the base (else `K` is factored at the point); and
    /// when the step after a lagged point shows a fold or a stability change, `K` is factored
    /// at that point first, and if its index or fold sign differ from the lagged ones the
    /// event lies in that point's lag window, so the step that ended there is computed again
    /// with exact tangents (its points are held back until then). Default `1e-7`: on the
    /// 500-point post-buckling trace (200 quadratic elements, L/H 10) 499 of the 505 full
    /// steps of at most `1e-7` converged at the next residual; 1442 -> 982 factorisations.
    #[serde(default = "default_lagged_tangent_step")]
    pub lagged_tangent_step: f64,
    /// Order of the PALC predictor: the cubic Hermite extrapolation through the last two
    /// points and their tangents (third order), or the second-order Taylor step with the
    /// difference-quotient curvature (`continuation::palc`, `TaylorTerms`); with the third
    /// order a step whose corrected point lies more than 4 times the predictor's own error
    /// estimate from it is halved. Default [`Predictor::Auto`]: the third order on beams, the
    /// second on the strip. On the 500-point post-buckling trace (pinned, L/H 10) the third
    /// order takes 1.55 -> 1.36 Newton iterations per point at 200 elements and 2.10 -> 1.69
    /// at 5000 (`trace_profile`, `PREDICTOR=2` for the second order). It became the default
    /// once a lagged base verified before its step's scan or after a predictor miss took its
    /// own tangent (`Continuation::verify_base`): before that, on the pinned elastica at
    /// L/H = 1e3, the default lag's branch point moved by 1e-6 of `P_cr` with it
    /// (`tests/lagged_tangents.rs`); now 9.1e-9, within the localisation's floor there (and
    /// the stagnation condition after two Newton steps of `palc::correct` keeps the L/H = 1e4
    /// elastica at its discretisation error).
    #[serde(default)]
    pub predictor: Predictor,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            method: Method::PseudoArclength,
            ds0: 0.05,
            ds_min: 1e-8,
            ds_max: 1.0,
            max_points: 500,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            monitor: None,
            target_iterations: 5,
            max_corrector_iterations: 12,
            max_angle: 0.3,
            max_growth: 2.0,
            max_rotation_step: f64::INFINITY,
            max_load_step: f64::INFINITY,
            rtol: 1e-10,
            load_scale: None,
            direction: Direction::IncreasingLoad,
            detect_folds: true,
            detect_branch_points: true,
            detect_convexity_loss: true,
            stop_at_convexity_loss: false,
            localisation_tol: 1e-9,
            max_localisation_iterations: 60,
            predictor: Predictor::Auto,
            lagged_tangent_step: default_lagged_tangent_step(),
        }
    }
}

fn default_lagged_tangent_step() -> f64 {
    1e-7
}

fn unbounded() -> f64 {
    f64::INFINITY
}

/// `v > 0`, `+inf` allowed (an absent bound).
fn positive_or_unbounded(field: &'static str, v: f64) -> Result<(), OptionsError> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "> 0 (+inf: no bound)"))
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), OptionsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, v, "finite and > 0"))
    }
}

impl ContinuationOptions {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("ds0", self.ds0)?;
        positive("ds_min", self.ds_min)?;
        positive("ds_max", self.ds_max)?;
        if self.ds_min > self.ds0 {
            return Err(invalid("ds_min", self.ds_min, "<= ds0"));
        }
        if self.ds0 > self.ds_max {
            return Err(invalid("ds0", self.ds0, "<= ds_max"));
        }
        if self.max_points == 0 || self.max_points > MAX_POINTS {
            return Err(invalid(
                "max_points",
                self.max_points as f64,
                "an integer in 1..=10000000",
            ));
        }
        if self.p_min.is_nan() {
            return Err(invalid("p_min", self.p_min, "a number (may be -inf)"));
        }
        if self.p_max.is_nan() || self.p_max <= self.p_min {
            return Err(invalid(
                "p_max",
                self.p_max,
                "a number > p_min (may be +inf)",
            ));
        }
        if let Some(m) = &self.monitor {
            let at = m.quantity.at();
            if !(0.0..=1.0).contains(&at) {
                return Err(invalid("monitor.quantity.at", at, "in [0, 1] (X / L)"));
            }
            positive("monitor.bound", m.bound)?;
        }
        if self.max_corrector_iterations == 0
            || self.max_corrector_iterations > MAX_CORRECTOR_ITERATIONS
        {
            return Err(invalid(
                "max_corrector_iterations",
                self.max_corrector_iterations as f64,
                "an integer in 1..=1000",
            ));
        }
        if self.target_iterations == 0 || self.target_iterations > self.max_corrector_iterations {
            return Err(invalid(
                "target_iterations",
                self.target_iterations as f64,
                "an integer in 1..=max_corrector_iterations",
            ));
        }
        if !(self.max_angle > 0.0 && self.max_angle <= std::f64::consts::FRAC_PI_2) {
            return Err(invalid("max_angle", self.max_angle, "in (0, pi/2] rad"));
        }
        if !(self.max_growth.is_finite() && self.max_growth > 1.0) {
            return Err(invalid("max_growth", self.max_growth, "finite and > 1"));
        }
        positive_or_unbounded("max_rotation_step", self.max_rotation_step)?;
        positive_or_unbounded("max_load_step", self.max_load_step)?;
        if !(self.rtol.is_finite() && self.rtol > 0.0 && self.rtol < 1.0) {
            return Err(invalid("rtol", self.rtol, "in (0, 1)"));
        }
        if !(0.0..1.0).contains(&self.lagged_tangent_step) {
            return Err(invalid(
                "lagged_tangent_step",
                self.lagged_tangent_step,
                "in [0, 1) (0: never)",
            ));
        }
        if let Some(s) = self.load_scale {
            positive("load_scale", s)?;
        }
        if !(self.localisation_tol.is_finite()
            && self.localisation_tol > 0.0
            && self.localisation_tol < 1.0)
        {
            return Err(invalid(
                "localisation_tol",
                self.localisation_tol,
                "in (0, 1)",
            ));
        }
        if self.max_localisation_iterations > MAX_LOCALISATION_ITERATIONS {
            return Err(invalid(
                "max_localisation_iterations",
                self.max_localisation_iterations as f64,
                "an integer in 0..=200",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_fields_are_named() {
        ContinuationOptions::default().validate().unwrap();
        let cases: Vec<(ContinuationOptions, &str)> = vec![
            (
                ContinuationOptions {
                    max_points: 1_000_000_000_000,
                    ..Default::default()
                },
                "max_points",
            ),
            (
                ContinuationOptions {
                    ds_min: 1.0,
                    ..Default::default()
                },
                "ds_min",
            ),
            (
                ContinuationOptions {
                    ds0: 2.0,
                    ..Default::default()
                },
                "ds0",
            ),
            (
                ContinuationOptions {
                    ds_max: f64::NAN,
                    ..Default::default()
                },
                "ds_max",
            ),
            (
                ContinuationOptions {
                    p_max: -1.0,
                    p_min: 0.0,
                    ..Default::default()
                },
                "p_max",
            ),
            (
                ContinuationOptions {
                    max_angle: 3.0,
                    ..Default::default()
                },
                "max_angle",
            ),
            (
                ContinuationOptions {
                    monitor: Some(MonitorBound {
                        quantity: Quantity::Rotation { at: 2.0 },
                        bound: 1.0,
                    }),
                    ..Default::default()
                },
                "monitor.quantity.at",
            ),
            (
                ContinuationOptions {
                    lagged_tangent_step: 1.0,
                    ..Default::default()
                },
                "lagged_tangent_step",
            ),
            (
                ContinuationOptions {
                    lagged_tangent_step: -1e-7,
                    ..Default::default()
                },
                "lagged_tangent_step",
            ),
        ];
        for (o, field) in cases {
            let e = o.validate().unwrap_err();
            assert!(e.to_string().contains(field), "{field}: {e}");
        }
    }
}
