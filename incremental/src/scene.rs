//! Library description of a planar beam problem: law, slenderness, supports, loads, resolution.
//!
//! Units (theory Sec. 1): end forces `F / (mu B H)`, end moments `C / (mu B H^2)`, distributed
//! forces per reference length `q L / (mu B H)`, positions `X / L`. All loads are dead. Every
//! load is multiplied by the load parameter `p` unless it is `fixed`.

use serde::{Deserialize, Serialize};
use softbeam_model::LawKind;
use thiserror::Error;

/// Largest number of (Lagrange) elements a scene may ask for: where round-off starts to cost
/// digits. Measured relative change of the discrete critical load against 1000 elements
/// (Timoshenko law, pinned, quadratic elements, `critical_work` example): `L/H = 20`: 1e-12 at
/// 3e4 elements, 1.4e-10 at 1e5, 2e-9 at 2e5, 7e-8 at 6e5 (where the fast path can no longer
/// confirm the point and the scan takes ~8 minutes), 3e-7 at 1e6 (15 minutes, 5.8 GB);
/// `L/H = 100`: 7e-12 at 3e4, 5e-8 at 1e5. A search at the limit takes seconds.
pub const MAX_ELEMENTS: usize = 100_000;

/// Largest number of cubic Hermite elements (the unshearable laws): their bending stiffness
/// grows as `N^3` against the `N^-1` of the load's geometric stiffness, so round-off eats the
/// critical point much sooner. Measured (EB law, pinned): the critical load changes by at most
/// 1.2e-10 from 1000 to 2000 elements at `L/H` = 5, 20, 100 and 1000; at 3000 elements the
/// search fails or loses 3e-8 at every one of these slendernesses.
pub const MAX_HERMITE_ELEMENTS: usize = 2_000;

/// One end of the beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum End {
    /// `X = 0`.
    Left,
    /// `X = L`.
    Right,
}

/// A support at one end. Supports constrain the cross-section rotation `phi`, not the tangent
/// angle (theory Sec. 6). Directions are in the global frame, `[1, 0]` being the beam axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Support {
    /// `x, y, phi` fixed.
    Clamped,
    /// `x, y` fixed, `phi` free (hinge). "Immovable" ends are pinned ends.
    Pinned,
    /// Roller: free to slide along `direction`, fixed normal to it, `phi` free.
    Sliding {
        /// Sliding direction (normalised on validation).
        direction: [f64; 2],
    },
    /// Sliding clamp: free to slide along `direction`, fixed normal to it, `phi = 0`.
    SlidingClamp {
        /// Sliding direction (normalised on validation).
        direction: [f64; 2],
    },
    /// No constraint.
    Free,
    /// Frictionless rigid platen perpendicular to the beam axis: `phi = 0` held, the end free
    /// to slide across the axis (`y` free, no transverse reaction). Axially the platen moves
    /// carrying an end force as its resultant when an end force with an axial component acts
    /// at this end, and is held (`x = X`) otherwise; an unloaded platen is therefore
    /// `SlidingClamp { direction: [0, 1] }`. When the other end does not fix `y` either (a
    /// platen, a free end, a roller or sliding clamp across the axis), the rigid transverse
    /// translation is removed by holding `y` at this end (at the left one if both are platens);
    /// its reaction vanishes whenever the loads have no net transverse component, which is
    /// the only case with an equilibrium. The beam counterpart of the strip's lubricated end
    /// face (theory Sec. 9.3: guided ends `psi = 0, Q = 0` give `k L = n pi` like pinned ends).
    Platen,
}

impl Support {
    /// Whether an end force with an axial component acts at `end` (a [`Support::Platen`] there
    /// then moves axially, carrying it).
    pub fn loaded_axially(loads: &[Load], end: End) -> bool {
        loads.iter().any(|l| {
            matches!(l.kind, LoadKind::EndForce { end: e, force } if e == end && force[0] != 0.0)
        })
    }

    /// Whether the support fixes the transverse (`y`) translation of its end.
    pub fn fixes_transverse(self) -> bool {
        match self {
            Support::Clamped | Support::Pinned => true,
            Support::Sliding { direction } | Support::SlidingClamp { direction } => {
                direction[0] != 0.0
            }
            Support::Free | Support::Platen => false,
        }
    }

    /// A roller sliding along the beam axis.
    pub const ROLLER_X: Support = Support::Sliding {
        direction: [1.0, 0.0],
    };
    /// A clamp sliding along the beam axis.
    pub const SLIDING_CLAMP_X: Support = Support::SlidingClamp {
        direction: [1.0, 0.0],
    };
}

/// What a load is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadKind {
    /// Dead end force `F / (mu B H)` (global components).
    EndForce {
        /// Which end.
        end: End,
        /// Force components.
        force: [f64; 2],
    },
    /// Dead end couple `C / (mu B H^2)`, counter-clockwise positive.
    EndMoment {
        /// Which end.
        end: End,
        /// The couple.
        moment: f64,
    },
    /// Uniform dead distributed force per reference length, `q L / (mu B H)`.
    Distributed {
        /// Force components.
        force: [f64; 2],
    },
    /// Dead point force `F / (mu B H)` at `X / L = at`.
    PointForce {
        /// Position `X / L` in `[0, 1]`.
        at: f64,
        /// Force components.
        force: [f64; 2],
    },
}

/// A load and whether the load parameter scales it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Load {
    /// The load.
    pub kind: LoadKind,
    /// `true`: a fixed part that `p` does not scale.
    pub fixed: bool,
}

impl Load {
    /// A load scaled by `p`.
    pub fn scaled(kind: LoadKind) -> Self {
        Self { kind, fixed: false }
    }
    /// A load `p` does not scale.
    pub fn fixed(kind: LoadKind) -> Self {
        Self { kind, fixed: true }
    }
}

/// Mesh resolution.
///
/// Laws with free shear use Lagrange elements of degree `order` (1-4) for `(x, y, phi)` with
/// `order`-point (reduced) Gauss integration; laws with `gamma = 0` use cubic Hermite elements
/// for `(x, y)` (C1, `phi = theta` exactly) with 3-point Gauss integration and ignore `order`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resolution {
    /// Number of elements.
    pub elements: usize,
    /// Lagrange degree for shearable laws.
    pub order: usize,
}

impl Default for Resolution {
    /// 64 quadratic elements: mode-1 critical loads to better than 1e-7 relative
    /// (see the convergence test in `softbeam-bifurcation`).
    fn default() -> Self {
        Self {
            elements: 64,
            order: 2,
        }
    }
}

/// A planar beam problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Section law.
    pub law: LawKind,
    /// Slenderness `L / H`.
    pub slenderness: f64,
    /// Support at `X = 0`.
    pub left: Support,
    /// Support at `X = L`.
    pub right: Support,
    /// Loads.
    pub loads: Vec<Load>,
    /// Resolution.
    pub resolution: Resolution,
}

/// An invalid scene: which field, what value, what is valid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// A numeric field outside its range.
    #[error("invalid {field} = {value}: must be {range}")]
    Invalid {
        /// Field name.
        field: String,
        /// Offending value.
        value: f64,
        /// Valid range.
        range: &'static str,
    },
    /// The law cannot be discretised.
    #[error("law `{law}` cannot be discretised: {reason}")]
    UnsupportedLaw {
        /// The law.
        law: LawKind,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The supports leave a rigid-body motion free.
    #[error(
        "the supports ({} at X = 0, {} at X = L) do not prevent rigid-body motion",
        support_words(.left),
        support_words(.right)
    )]
    Mechanism {
        /// Left support.
        left: Support,
        /// Right support.
        right: Support,
    },
    /// A support or load the plane-strain strip cannot take.
    #[error("{field} = {value}: not available for the plane-strain strip: {reason}")]
    NotForStrip {
        /// Field name.
        field: String,
        /// Offending value.
        value: String,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The strip discretisation refused the description.
    #[error("plane-strain strip: {0}")]
    Strip(#[from] crate::strip::StripError),
}

/// A support in words, for messages: `clamped`, `pinned`, `free`, `sliding along [1, 0]`,
/// `sliding-clamp along [0, 1]`.
fn support_words(s: &Support) -> String {
    match s {
        Support::Clamped => "clamped".into(),
        Support::Pinned => "pinned".into(),
        Support::Free => "free".into(),
        Support::Sliding { direction: d } => format!("sliding along [{}, {}]", d[0], d[1]),
        Support::SlidingClamp { direction: d } => {
            format!("sliding-clamp along [{}, {}]", d[0], d[1])
        }
        Support::Platen => "platen".into(),
    }
}

fn invalid(field: impl Into<String>, value: f64, range: &'static str) -> SceneError {
    SceneError::Invalid {
        field: field.into(),
        value,
        range,
    }
}

fn check_direction(field: &str, d: [f64; 2]) -> Result<[f64; 2], SceneError> {
    let n = d[0].hypot(d[1]);
    if !(d[0].is_finite() && d[1].is_finite()) || n == 0.0 {
        return Err(invalid(
            format!("{field}.direction"),
            n,
            "a finite, non-zero vector",
        ));
    }
    Ok([d[0] / n, d[1] / n])
}

fn check_vec(field: &str, v: [f64; 2]) -> Result<(), SceneError> {
    for (k, c) in v.iter().enumerate() {
        if !c.is_finite() {
            return Err(invalid(format!("{field}[{k}]"), *c, "finite"));
        }
    }
    Ok(())
}

impl Scene {
    /// Axially compressed straight column, load parameter `p = P / (mu B H)` (compression
    /// positive), theory Sec. 6: `pinned` = hinge + axial roller, `clamped` = clamp + sliding
    /// clamp, `cantilever` = clamp + free end.
    pub fn column(law: LawKind, slenderness: f64, bc: ColumnSupports, res: Resolution) -> Self {
        let (left, right) = match bc {
            ColumnSupports::Pinned => (Support::Pinned, Support::ROLLER_X),
            ColumnSupports::Clamped => (Support::Clamped, Support::SLIDING_CLAMP_X),
            ColumnSupports::Cantilever => (Support::Clamped, Support::Free),
        };
        Self {
            law,
            slenderness,
            left,
            right,
            loads: vec![Load::scaled(LoadKind::EndForce {
                end: End::Right,
                force: [-1.0, 0.0],
            })],
            resolution: res,
        }
    }

    /// Cantilever under a transverse tip force: clamped at the left end, free at the right,
    /// where a dead force `p = F / (mu B H)` acts downwards (`-y`, across the undeformed
    /// axis; `F L^2 / EI = 3 p (L/H)^2`). The classical large-deflection benchmark
    /// (Mattiasson's elliptic-integral solution).
    pub fn tip_loaded_cantilever(law: LawKind, slenderness: f64, res: Resolution) -> Self {
        Self {
            law,
            slenderness,
            left: Support::Clamped,
            right: Support::Free,
            loads: vec![Load::scaled(LoadKind::EndForce {
                end: End::Right,
                force: [0.0, -1.0],
            })],
            resolution: res,
        }
    }

    /// Straight column between two frictionless rigid platens (each end face plane,
    /// perpendicular to the axis, free to slide across it; `Support::Platen`), compressed by
    /// the right platen's end force, load parameter `p = P / (mu B H)` (compression
    /// positive): the slab's boundary conditions (theory Sec. 9), for the strip and the beam
    /// laws alike.
    pub fn platen_column(law: LawKind, slenderness: f64, res: Resolution) -> Self {
        Self {
            left: Support::Platen,
            right: Support::Platen,
            ..Self::column(law, slenderness, ColumnSupports::Pinned, res)
        }
    }

    /// Checks every field and returns the scene with normalised directions.
    pub fn validated(&self) -> Result<Scene, SceneError> {
        let mut s = self.clone();
        if !(s.slenderness.is_finite() && s.slenderness > 0.0) {
            return Err(invalid("slenderness", s.slenderness, "finite and > 0"));
        }
        if s.resolution.elements == 0 || s.resolution.elements > MAX_ELEMENTS {
            return Err(invalid(
                "resolution.elements",
                s.resolution.elements as f64,
                "an integer in 1..=100000",
            ));
        }
        let law = s.law.law();
        if law.shear() == softbeam_model::Constraint::Fixed
            && s.resolution.elements > MAX_HERMITE_ELEMENTS
        {
            return Err(invalid(
                "resolution.elements",
                s.resolution.elements as f64,
                "an integer in 1..=2000 for an unshearable law (cubic Hermite elements lose \
                 digits to round-off beyond)",
            ));
        }
        if !(1..=4).contains(&s.resolution.order) {
            return Err(invalid(
                "resolution.order",
                s.resolution.order as f64,
                "1, 2, 3 or 4",
            ));
        }
        if s.law == LawKind::Euler {
            return Err(SceneError::UnsupportedLaw {
                law: s.law,
                reason: "it is inextensible; use `linear-unshearable` (EA = 4 mu B H), which \
                         differs by O((H/L)^2)",
            });
        }
        for (name, sup) in [
            ("supports.left", &mut s.left),
            ("supports.right", &mut s.right),
        ] {
            match sup {
                Support::Sliding { direction } | Support::SlidingClamp { direction } => {
                    *direction = check_direction(name, *direction)?;
                }
                _ => {}
            }
        }
        for (i, load) in s.loads.iter().enumerate() {
            let f = format!("load[{i}]");
            match load.kind {
                LoadKind::EndForce { force, .. } | LoadKind::Distributed { force } => {
                    check_vec(&format!("{f}.force"), force)?
                }
                LoadKind::EndMoment { moment, .. } => {
                    if !moment.is_finite() {
                        return Err(invalid(format!("{f}.moment"), moment, "finite"));
                    }
                }
                LoadKind::PointForce { at, force } => {
                    check_vec(&format!("{f}.force"), force)?;
                    if !(0.0..=1.0).contains(&at) {
                        return Err(invalid(format!("{f}.at"), at, "in [0, 1] (X / L)"));
                    }
                }
            }
        }
        Ok(s)
    }
}

/// The three classical column support pairs (theory Sec. 6), shared with the closed forms of
/// `softbeam-model`: pinned = hinge + axial roller, clamped = clamp + sliding clamp,
/// cantilever = clamp + free end.
pub use softbeam_model::analytic::buckling::Support as ColumnSupports;
