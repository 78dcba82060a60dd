//! TOML scene files: the format, its parser (unknown keys are errors with a suggestion) and
//! its validation into a runnable [`Plan`].
//!
//! ```toml
//! [beam]
//! law = "timoshenko"   # euler | linear-inextensible | eb | timoshenko | timoshenko-exact
//!                      # | linear | linear-unshearable | slab (closed-form critical loads only)
//!                      # | plane-strain (the 2-D neo-Hookean strip, any analysis kind)
//! slenderness = 10.0   # L/H, finite and > 0
//! # shear_modulus = 1e6, width = 0.01, thickness = 0.01   (SI, all three or none)
//!
//! [supports]
//! left = "clamped"     # clamped | pinned | immovable | sliding | sliding-clamp | free | platen
//! right = "free"       # or { kind = "sliding", direction = [0.0, 1.0] }
//!
//! [[load]]
//! kind = "end-force"   # end-force | end-moment | distributed | point-force
//! at = "right"         # end loads: "left" | "right"; point-force: X/L in [0, 1]
//! direction = [0.0, -1.0]
//! scale = 1.0
//! fixed = false
//!
//! [analysis]
//! kind = "path"        # critical | path | post-buckling
//! max_load = 0.05
//! # tolerance = 1e-3  # relative: `softbeam run` and `SceneFile::run` pick the cheapest law
//!                     # and resolution meeting it (`crate::choose`)
//!
//! [resolution]
//! elements = 64        # along the axis (plane-strain default: 4 L/H, at least 8)
//! order = 2            # plane-strain: element degree 2..=4 (Qk / P(k-1)-disc)
//! # thickness_elements = 4   (plane-strain only: elements across, 1..=512)
//! # grading = 1.0            (plane-strain only: longest / shortest element along the axis,
//! #                          #  graded towards bonded faces, 1..=1e4)
//! ```
//!
//! Supports constrain `x, y` and the cross-section rotation `phi`: `clamped` all three,
//! `pinned` (= `immovable`) `x` and `y`, `sliding` the displacement normal to `direction`
//! (default `[1, 0]`, the beam axis), `sliding-clamp` that and `phi`, `free` nothing. A pinned
//! end does not move, so a dead force applied at it does no work: a scene that loads a pinned
//! or clamped end is rejected (use `sliding` / `sliding-clamp`: docs/theory.md's pinned-pinned column
//! is `left = "pinned"`, `right = "sliding"`). `platen` holds `phi`, leaves `y` free and moves
//! axially with an axial end force at that end (held otherwise); the rigid transverse
//! translation is removed when the other end leaves it free.
//!
//! `law = "plane-strain"` reads the scene as the strip `X in [0, L]`, `Y in [-H/2, H/2]`:
//! `clamped` = bonded to a rigid plate (an axial end force there moves the plate), `platen` =
//! frictionless platen, `free`, `pinned` = the midline point of the face held (an
//! idealisation); an end force on a free face is a uniform dead traction over the reference
//! face, an end moment a linear one, a distributed load acts on the upper face `Y = +H/2`.
//! `sliding`, `sliding-clamp` and `point-force` have no strip counterpart (exit 2 naming the
//! key).

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use softbeam_bifurcation::continuation::Predictor;
use softbeam_incremental::scene::MAX_ELEMENTS;
use softbeam_incremental::scene::{End, Load, LoadKind, Resolution, Scene, Support};
use softbeam_incremental::ColumnSupports;
use softbeam_model::LawKind;
use std::fmt;
use thiserror::Error;

/// Largest `analysis.max_points`.
pub const MAX_POINTS: i64 = 10_000_000;

/// A scene file as written (every field as in the TOML). See the module documentation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[beam]`.
    pub beam: Beam,
    /// `[supports]`.
    pub supports: Supports,
    /// `[[load]]`, any number.
    #[serde(default, rename = "load", skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadSpec>,
    /// `[analysis]`.
    pub analysis: AnalysisSpec,
    /// `[resolution]` (defaults: 64 elements of order 2).
    #[serde(default)]
    pub resolution: ResolutionSpec,
}

/// `[beam]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Beam {
    /// Law name.
    pub law: String,
    /// `L / H`.
    pub slenderness: f64,
    /// Shear modulus `mu` in Pa (optional, for dimensional output).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Width `B` in m (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Thickness `H` in m (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
}

/// `[supports]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Supports {
    /// At `X = 0`.
    pub left: SupportSpec,
    /// At `X = L`.
    pub right: SupportSpec,
}

/// A support: a name, or `{ kind = "...", direction = [x, y] }`.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSpec {
    /// Support name.
    pub kind: String,
    /// Sliding direction (sliding supports only).
    pub direction: Option<[f64; 2]>,
}

impl Serialize for SupportSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        match self.direction {
            None => s.serialize_str(&self.kind),
            Some(d) => {
                let mut m = s.serialize_map(Some(2))?;
                m.serialize_entry("kind", &self.kind)?;
                m.serialize_entry("direction", &d)?;
                m.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for SupportSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SupportSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(
                    f,
                    "a support name ({SUPPORT_NAMES}) or a table {{ kind = \"sliding\", direction = [x, y] }}"
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<SupportSpec, E> {
                Ok(SupportSpec {
                    kind: v.to_string(),
                    direction: None,
                })
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<SupportSpec, A::Error> {
                let (mut kind, mut direction) = (None, None);
                while let Some(k) = m.next_key::<String>()? {
                    match k.as_str() {
                        "kind" => kind = Some(m.next_value::<String>()?),
                        "direction" => direction = Some(m.next_value::<[f64; 2]>()?),
                        other => {
                            return Err(de::Error::unknown_field(other, &["kind", "direction"]))
                        }
                    }
                }
                Ok(SupportSpec {
                    kind: kind.ok_or_else(|| de::Error::missing_field("kind"))?,
                    direction,
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// Where a load acts: an end, or `X / L` for a point force.
#[derive(Debug, Clone, PartialEq)]
pub enum At {
    /// `"left"` or `"right"` (validated later).
    End(String),
    /// `X / L`.
    Position(f64),
}

impl Serialize for At {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            At::End(e) => s.serialize_str(e),
            At::Position(x) => s.serialize_f64(*x),
        }
    }
}

impl<'de> Deserialize<'de> for At {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = At;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"left\", \"right\" or a position X/L in [0, 1]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<At, E> {
                Ok(At::End(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<At, E> {
                Ok(At::Position(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<At, E> {
                Ok(At::Position(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<At, E> {
                Ok(At::Position(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// One `[[load]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// `end-force | end-moment | distributed | point-force`.
    pub kind: String,
    /// End (end loads, default `"right"`) or `X / L` (point force, required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<At>,
    /// Force direction (normalised). Default: axial compression at the loaded end for an end
    /// force (`[-1, 0]` at the right end, `[1, 0]` at the left), `[0, -1]` for distributed and
    /// point forces. Not allowed for an end moment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 2]>,
    /// Magnitude per unit load parameter (default 1; an end moment's sign is its sense,
    /// counter-clockwise positive).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// `true`: this load is not scaled by `p` (a fixed part of magnitude `scale`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed: Option<bool>,
}

/// `[analysis]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// `critical | path | post-buckling`.
    pub kind: String,
    /// `auto` (default: closed form where one exists) | `analytic` | `discrete` (critical).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    /// Load bound `p` (mu B H, or mu B H / L for distributed loads).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_load: Option<f64>,
    /// Load bound in EI units: `F L^2 / EI` or `q L^3 / EI` (`= 3 s^2 p`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_load_ei: Option<f64>,
    /// Most points of a path (default 500).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_points: Option<i64>,
    /// Critical: the first mode reported; post-buckling: the mode followed (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<i64>,
    /// Critical: how many critical loads, modes `mode .. mode + count - 1` (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<i64>,
    /// Path / post-buckling: stop where `|phi(0)|` reaches this end rotation (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_end_rotation: Option<f64>,
    /// Path / post-buckling: stop where `|v(L)|` (the tip's transverse displacement `tip_y`,
    /// in `L`; the sway of a column between platens) reaches this bound. Not with
    /// `max_end_rotation` (one monitored quantity per path).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_end_deflection: Option<f64>,
    /// Post-buckling: the branch direction, `+1` (default) or `-1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<i64>,
    /// Path / post-buckling: largest continuation step (the scaled arclength of
    /// `softbeam_bifurcation::continuation`, default 1); smaller values give more points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
    /// Path / post-buckling: order of the continuation predictor, 3 (the cubic Hermite
    /// extrapolation) or 2 (the second-order Taylor step, about 20% more Newton iterations
    /// per point on beams). Absent: 3 for beam laws, 2 for `law = "plane-strain"`
    /// (`softbeam_bifurcation::continuation::Predictor::Auto`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predictor: Option<i64>,
    /// Relative tolerance `T` in `(0, 1)`: `softbeam run` / `trace` / `sweep` and
    /// [`SceneFile::run`] then compute the scene with the cheapest law and resolution meeting
    /// it ([`crate::choose`]; [`SceneFile::run_with_choice`] also returns the choice and its
    /// estimates); [`Plan::run`] computes the scene as written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// `[resolution]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolutionSpec {
    /// Number of elements, `1..=100000` (`1..=2000` for unshearable laws; default 64).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<i64>,
    /// Lagrange degree of shearable laws, `1..=4` (default 2); `2..=4` for `plane-strain` (the strip's element degree).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub order: Option<i64>,
    /// `plane-strain` only: elements across the thickness, `1..=512` (default 4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_elements: Option<i64>,
    /// `plane-strain` only: geometric grading of the elements along the axis towards bonded
    /// (`clamped`) faces, the ratio of the longest to the shortest element, `1..=1e4`
    /// (default 1: uniform). The corners of a bonded face are singular; grading concentrates
    /// elements there (a mesh without a bonded face is uniform whatever this says).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grading: Option<f64>,
    /// `plane-strain` only: the element family, `"quadrilateral"` (default: Qk / P(k-1)-disc)
    /// or `"scott-vogelius"` (P2 / P1-disc on split triangles, `order = 2`: no spurious
    /// compressed-element modes, less accurate per unknown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strip_element: Option<String>,
}

/// Accepted support names.
pub const SUPPORT_NAMES: &str = "clamped, pinned, immovable, sliding, sliding-clamp, free, platen";
/// Accepted law names.
pub const LAW_NAMES: &str =
    "euler, linear-inextensible, eb, timoshenko, timoshenko-exact, linear, linear-unshearable, consistent, slab, plane-strain";
const LOAD_NAMES: &str = "end-force, end-moment, distributed, point-force";
const ANALYSIS_NAMES: &str = "critical, path, post-buckling";
const METHOD_NAMES: &str = "auto, analytic, discrete";

/// A bad scene: always names the key.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneFileError {
    /// Not TOML, or a value of the wrong type.
    #[error("{0}")]
    Parse(String),
    /// A key the format does not have.
    #[error("unknown key `{key}`{hint}; valid keys {place}: {valid}")]
    UnknownKey {
        /// Dotted key.
        key: String,
        /// ` (did you mean `...`?)` or empty.
        hint: String,
        /// `in [beam]` etc.
        place: String,
        /// The valid keys there.
        valid: String,
    },
    /// A value outside its range.
    #[error("invalid {key} = {value}: {expected}")]
    Invalid {
        /// Dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// What is valid.
        expected: String,
    },
}

fn invalid(
    key: impl Into<String>,
    value: impl fmt::Display,
    expected: impl Into<String>,
) -> SceneFileError {
    SceneFileError::Invalid {
        key: key.into(),
        value: value.to_string(),
        expected: expected.into(),
    }
}

/// The keys of each table, for the unknown-key check.
fn schema(path: &str) -> Option<&'static [&'static str]> {
    Some(match path {
        "" => &["beam", "supports", "load", "analysis", "resolution"],
        "beam" => &["law", "slenderness", "shear_modulus", "width", "thickness"],
        "supports" => &["left", "right"],
        "supports.left" | "supports.right" => &["kind", "direction"],
        "load" => &["kind", "at", "direction", "scale", "fixed"],
        "analysis" => &[
            "kind",
            "method",
            "max_load",
            "max_load_ei",
            "max_points",
            "mode",
            "count",
            "max_end_rotation",
            "max_end_deflection",
            "branch",
            "max_step",
            "predictor",
            "tolerance",
        ],
        "resolution" => &[
            "elements",
            "thickness_elements",
            "order",
            "grading",
            "strip_element",
        ],
        _ => return None,
    })
}

/// The closest valid key, if it is close enough to be a likely typo.
pub fn suggest<'a>(key: &str, valid: &[&'a str]) -> Option<&'a str> {
    valid
        .iter()
        .map(|v| (strsim::damerau_levenshtein(key, v), *v))
        .filter(|(d, v)| *d <= 2.max(v.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

fn check_keys(t: &toml::Table, path: &str, shown: &str) -> Result<(), SceneFileError> {
    let Some(valid) = schema(path) else {
        return Ok(());
    };
    for (k, v) in t {
        let full = if shown.is_empty() {
            k.clone()
        } else {
            format!("{shown}.{k}")
        };
        if !valid.contains(&k.as_str()) {
            let hint = suggest(k, valid)
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            return Err(SceneFileError::UnknownKey {
                key: full,
                hint,
                place: if path.is_empty() {
                    "at the top level".into()
                } else {
                    format!("in [{path}]")
                },
                valid: valid.join(", "),
            });
        }
        let sub = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        match v {
            toml::Value::Table(t2) => check_keys(t2, &sub, &full)?,
            toml::Value::Array(a) if sub == "load" => {
                for (i, item) in a.iter().enumerate() {
                    if let toml::Value::Table(t2) = item {
                        check_keys(t2, "load", &format!("load[{i}]"))?;
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Every required key is present (so that a missing one is named as a dotted key, not as
/// serde's bare field name).
fn check_required(t: &toml::Table) -> Result<(), SceneFileError> {
    let missing = |key: String, what: &str| invalid(key, "missing", format!("required: {what}"));
    for (k, what) in [
        ("beam", "the [beam] table (law, slenderness)"),
        ("supports", "the [supports] table (left, right)"),
        ("analysis", "the [analysis] table (kind)"),
    ] {
        if !t.contains_key(k) {
            return Err(missing(k.into(), what));
        }
    }
    let sub = |k: &str| t.get(k).and_then(toml::Value::as_table);
    let need = |table: Option<&toml::Table>, path: &str, keys: &[(&str, &str)]| {
        if let Some(tab) = table {
            for (k, what) in keys {
                if !tab.contains_key(*k) {
                    return Err(missing(format!("{path}.{k}"), what));
                }
            }
        }
        Ok(())
    };
    need(
        sub("beam"),
        "beam",
        &[
            ("law", &format!("the section law, one of {LAW_NAMES}")),
            ("slenderness", "L/H, in [1e-100, 1e100]"),
        ],
    )?;
    need(
        sub("supports"),
        "supports",
        &[
            (
                "left",
                &format!("the support at X = 0, one of {SUPPORT_NAMES}"),
            ),
            (
                "right",
                &format!("the support at X = L, one of {SUPPORT_NAMES}"),
            ),
        ],
    )?;
    if let Some(sup) = sub("supports") {
        for side in ["left", "right"] {
            let table = sup.get(side).and_then(toml::Value::as_table);
            need(
                table,
                &format!("supports.{side}"),
                &[("kind", &format!("one of {SUPPORT_NAMES}"))],
            )?;
        }
    }
    need(
        sub("analysis"),
        "analysis",
        &[("kind", &format!("one of {ANALYSIS_NAMES}"))],
    )?;
    if let Some(loads) = t.get("load").and_then(toml::Value::as_array) {
        for (i, l) in loads.iter().enumerate() {
            need(
                l.as_table(),
                &format!("load[{i}]"),
                &[("kind", &format!("one of {LOAD_NAMES}"))],
            )?;
        }
    }
    Ok(())
}

/// The dotted key whose value starts at byte `pos` (`[table]` header + `key =`), if simple.
fn key_at(text: &str, pos: usize) -> Option<String> {
    let before = text.get(..pos)?;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text.get(line_start..)?.lines().next()?;
    let key = line.split_once('=')?.0.trim();
    if key.is_empty() || key.starts_with('[') {
        return None;
    }
    let header = before[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|h| h.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match header {
        Some(h) if h == "load" => {
            let n = before[..line_start]
                .lines()
                .filter(|l| l.trim() == "[[load]]")
                .count();
            format!("load[{}].{key}", n.saturating_sub(1))
        }
        Some(h) => format!("{h}.{key}"),
        None => key.to_string(),
    })
}

impl SceneFile {
    /// Parses a scene from TOML text: unknown keys and wrong types are errors naming the key.
    /// The scene is not validated: see [`SceneFile::plan`] (which [`SceneFile::run`] calls).
    pub fn from_toml(text: &str) -> Result<Self, SceneFileError> {
        let located = |e: toml::de::Error| {
            let key = e.span().and_then(|sp| key_at(text, sp.start));
            SceneFileError::Parse(match key {
                Some(k) => format!("{k}: {e}"),
                None => e.to_string(),
            })
        };
        let table: toml::Table = toml::from_str(text).map_err(located)?;
        check_keys(&table, "", "")?;
        check_required(&table)?;
        toml::from_str(text).map_err(|e| {
            let key = e.span().and_then(|sp| key_at(text, sp.start));
            SceneFileError::Parse(match key {
                Some(k) => format!("{k}: {e}"),
                None => e.to_string(),
            })
        })
    }

    /// Parses a scene from a TOML table (as [`SceneFile::from_toml`]).
    pub fn from_table(table: &toml::Table) -> Result<Self, SceneFileError> {
        let text = toml::to_string(table).map_err(|e| SceneFileError::Parse(e.to_string()))?;
        Self::from_toml(&text)
    }

    /// The scene as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// A law of the family, or the exact slab (closed-form critical loads only).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// A beam section law.
    Law(LawKind),
    /// The exact plane-strain neo-Hookean slab.
    Slab,
    /// The plane-strain neo-Hookean strip, discretised in 2-D (not a section law: the exact
    /// problem every law approximates; `softbeam_incremental::strip_problem`).
    PlaneStrain,
}

impl Model {
    /// The name as printed.
    pub fn name(self) -> &'static str {
        match self {
            Model::Law(k) => k.name(),
            Model::Slab => "slab",
            Model::PlaneStrain => "plane-strain",
        }
    }
}

/// Default elements along the axis of a plane-strain scene: `4 L/H` (about square Q2
/// elements at 4 across the thickness; the slab's mode-1 load to ~5e-5 at L/H = 5),
/// at least 8.
pub fn plane_strain_elements(slenderness: f64) -> usize {
    let n = (4.0 * slenderness).ceil();
    if n.is_finite() && n >= 8.0 {
        (n as usize).min(softbeam_incremental::strip::MAX_ALONG)
    } else {
        8
    }
}

/// How a critical load is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The closed form of `softbeam-model` (or the exact slab).
    Analytic,
    /// The discretised scene (`softbeam-bifurcation::critical`).
    Discrete,
}

impl Method {
    /// `analytic` or `discrete`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Analytic => "analytic",
            Method::Discrete => "discrete",
        }
    }
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisPlan {
    /// Critical loads of modes `mode .. mode + count - 1`.
    Critical {
        /// Method.
        method: Method,
        /// First mode.
        mode: u32,
        /// How many.
        count: u32,
        /// Load bound (`None`: the library's default).
        max_load: Option<f64>,
    },
    /// Load-controlled path from the unloaded state (`p` from 0 up to `max_load`).
    Path {
        /// Load bound `p`.
        max_load: f64,
        /// Most points.
        max_points: usize,
        /// Optional end-rotation bound (rad).
        max_end_rotation: Option<f64>,
        /// Optional bound on `|v(L)|` (in `L`).
        max_end_deflection: Option<f64>,
    },
    /// Post-buckling path of mode `mode` from the critical state.
    PostBuckling {
        /// Mode followed.
        mode: u32,
        /// Branch direction `+1` / `-1`.
        sign: f64,
        /// Load bound `p` (`None`: unbounded).
        max_load: Option<f64>,
        /// Most points.
        max_points: usize,
        /// Optional end-rotation bound (rad).
        max_end_rotation: Option<f64>,
        /// Optional bound on `|v(L)|` (in `L`).
        max_end_deflection: Option<f64>,
    },
}

/// A validated scene, ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Law, slab or plane-strain strip.
    pub model: Model,
    /// The across-the-thickness resolution of a plane-strain scene (`None` for beam laws).
    pub strip: Option<softbeam_incremental::StripResolution>,
    /// `L / H`.
    pub slenderness: f64,
    /// The library scene (`None` for the slab).
    pub scene: Option<Scene>,
    /// The closed-form column case and the load scale (`P = scale p`), if the scene is one.
    pub column: Option<(ColumnSupports, f64)>,
    /// What to compute.
    pub analysis: AnalysisPlan,
    /// Whether the load parameter is a distributed load (`q L / (mu B H)`).
    pub distributed: bool,
    /// Force unit `mu B H` in N and length `L` in m, when SI values are given.
    pub units: Option<Units>,
    /// Largest continuation step of a path (`None`: the library default).
    pub max_step: Option<f64>,
    /// Continuation predictor (`analysis.predictor`: absent `Auto`, 2 or 3).
    pub predictor: Predictor,
    /// A plane-strain scene of quadrilaterals without `resolution.thickness_elements`: its
    /// critical analysis refines across the thickness past the spurious onset, as
    /// `softbeam critical` does (an explicit count means exactly that mesh).
    pub refine_thickness: bool,
}

/// SI units of a scene with `shear_modulus`, `width`, `thickness`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Units {
    /// `mu B H` in N.
    pub force: f64,
    /// `L` in m.
    pub length: f64,
}

/// A number as written in messages: scientific notation when extreme (`1e308`, not 309
/// digits).
pub(crate) fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn positive(key: &str, v: f64) -> Result<f64, SceneFileError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(key, show(v), "must be finite and > 0"))
    }
}

fn int_in(key: &str, v: i64, lo: i64, hi: i64) -> Result<i64, SceneFileError> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(invalid(
            key,
            v,
            format!("must be an integer in {lo}..={hi}"),
        ))
    }
}

fn direction(key: &str, d: [f64; 2]) -> Result<[f64; 2], SceneFileError> {
    let n = d[0].hypot(d[1]);
    if d[0].is_finite() && d[1].is_finite() && n > 0.0 {
        Ok([d[0] / n, d[1] / n])
    } else {
        Err(invalid(
            key,
            format!("[{}, {}]", d[0], d[1]),
            "must be a finite, non-zero vector [x, y]",
        ))
    }
}

fn unknown_name(key: &str, v: &str, names: &str) -> SceneFileError {
    let list: Vec<&str> = names.split(", ").collect();
    let hint = suggest(v, &list)
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default();
    invalid(
        key,
        format!("\"{v}\""),
        format!("must be one of {names}{hint}"),
    )
}

fn parse_law(v: &str) -> Result<Model, SceneFileError> {
    if v.trim().eq_ignore_ascii_case("slab") {
        return Ok(Model::Slab);
    }
    if v.trim().eq_ignore_ascii_case("plane-strain") {
        return Ok(Model::PlaneStrain);
    }
    v.parse::<LawKind>()
        .map(Model::Law)
        .map_err(|_| unknown_name("beam.law", v, LAW_NAMES))
}

fn parse_support(key: &str, s: &SupportSpec) -> Result<Support, SceneFileError> {
    let kind = s.kind.trim().to_ascii_lowercase();
    let sliding = matches!(kind.as_str(), "sliding" | "sliding-clamp");
    if s.direction.is_some() && !sliding {
        return Err(invalid(
            format!("{key}.direction"),
            "given",
            format!(
                "only a sliding or sliding-clamp support takes a direction (this one is `{kind}`)"
            ),
        ));
    }
    let dir = match s.direction {
        Some(d) => direction(&format!("{key}.direction"), d)?,
        None => [1.0, 0.0],
    };
    Ok(match kind.as_str() {
        "clamped" => Support::Clamped,
        "pinned" | "immovable" => Support::Pinned,
        "free" => Support::Free,
        "sliding" => Support::Sliding { direction: dir },
        "sliding-clamp" => Support::SlidingClamp { direction: dir },
        "platen" => Support::Platen,
        _ => return Err(unknown_name(key, &s.kind, SUPPORT_NAMES)),
    })
}

/// The component of a unit force direction that a support leaves free (0: all taken).
fn free_component(s: Support, f: [f64; 2]) -> f64 {
    match s {
        Support::Clamped | Support::Pinned => 0.0,
        Support::Free => 1.0,
        // A platen is axially free (the end force is its resultant); it slides across freely.
        Support::Platen => f[0].abs(),
        Support::Sliding { direction } | Support::SlidingClamp { direction } => {
            (direction[0] * f[0] + direction[1] * f[1]).abs()
        }
    }
}

fn parse_load(
    i: usize,
    l: &LoadSpec,
    left: Support,
    right: Support,
) -> Result<(Load, bool), SceneFileError> {
    let key = |k: &str| format!("load[{i}].{k}");
    let kind = l.kind.trim().to_ascii_lowercase();
    let scale = l.scale.unwrap_or(1.0);
    // A subnormal scale has lost digits, and the load parameter p = P / scale overflows.
    if !scale.is_finite() || (scale != 0.0 && !scale.is_normal()) {
        return Err(invalid(
            key("scale"),
            show(scale),
            "must be finite, and 0 or of magnitude >= 2.2e-308 (a normal double)",
        ));
    }
    let fixed = l.fixed.unwrap_or(false);
    let end = |default: End| -> Result<End, SceneFileError> {
        match &l.at {
            None => Ok(default),
            Some(At::End(e)) => match e.trim().to_ascii_lowercase().as_str() {
                "left" => Ok(End::Left),
                "right" => Ok(End::Right),
                _ => Err(unknown_name(&key("at"), e, "left, right")),
            },
            Some(At::Position(x)) => Err(invalid(
                key("at"),
                x,
                format!(
                    "an {kind} acts at an end: \"left\" or \"right\" (a point-force takes X/L)"
                ),
            )),
        }
    };
    let dir = |default: [f64; 2]| -> Result<[f64; 2], SceneFileError> {
        l.direction
            .map_or(Ok(default), |d| direction(&key("direction"), d))
    };
    let times = |d: [f64; 2]| [scale * d[0], scale * d[1]];
    let mut distributed = false;
    let k = match kind.as_str() {
        "end-force" => {
            let e = end(End::Right)?;
            let d = dir(if e == End::Right {
                [-1.0, 0.0]
            } else {
                [1.0, 0.0]
            })?;
            let sup = if e == End::Right { right } else { left };
            if free_component(sup, d) < 1e-12 {
                let side = if e == End::Right { "right" } else { "left" };
                return Err(invalid(
                    key("at"),
                    format!("\"{side}\""),
                    format!(
                        "the {side} support ({}) takes this whole force: a dead force at a fixed \
                         end does no work. Use supports.{side} = \"sliding\" (a roller along the \
                         beam axis) or \"sliding-clamp\" for an axially loaded end",
                        support_name(sup)
                    ),
                ));
            }
            LoadKind::EndForce {
                end: e,
                force: times(d),
            }
        }
        "end-moment" => {
            if l.direction.is_some() {
                return Err(invalid(key("direction"), "given", "an end-moment has no direction: its sign is the sign of scale (counter-clockwise positive)"));
            }
            let e = end(End::Right)?;
            let sup = if e == End::Right { right } else { left };
            if matches!(
                sup,
                Support::Clamped | Support::SlidingClamp { .. } | Support::Platen
            ) {
                return Err(invalid(
                    key("at"),
                    match e {
                        End::Left => "\"left\"",
                        End::Right => "\"right\"",
                    },
                    "an end moment at a clamped end does no work: free the rotation there",
                ));
            }
            LoadKind::EndMoment {
                end: e,
                moment: scale,
            }
        }
        "distributed" => {
            if l.at.is_some() {
                return Err(invalid(
                    key("at"),
                    "given",
                    "a distributed load acts along the whole beam: remove `at`",
                ));
            }
            distributed = !fixed;
            LoadKind::Distributed {
                force: times(dir([0.0, -1.0])?),
            }
        }
        "point-force" => {
            let at =
                match &l.at {
                    Some(At::Position(x)) if (0.0..=1.0).contains(x) => *x,
                    Some(At::Position(x)) => {
                        return Err(invalid(key("at"), x, "must be X/L in [0, 1]"))
                    }
                    Some(At::End(e)) => return Err(invalid(
                        key("at"),
                        format!("\"{e}\""),
                        "a point-force takes a position X/L in [0, 1] (use end-force at an end)",
                    )),
                    None => {
                        return Err(invalid(
                            key("at"),
                            "missing",
                            "a point-force needs its position X/L in [0, 1]",
                        ))
                    }
                };
            LoadKind::PointForce {
                at,
                force: times(dir([0.0, -1.0])?),
            }
        }
        _ => return Err(unknown_name(&key("kind"), &l.kind, LOAD_NAMES)),
    };
    Ok((Load { kind: k, fixed }, distributed))
}

/// A support's scene-file name.
pub(crate) fn support_name(s: Support) -> &'static str {
    match s {
        Support::Clamped => "clamped",
        Support::Pinned => "pinned",
        Support::Free => "free",
        Support::Sliding { .. } => "sliding",
        Support::SlidingClamp { .. } => "sliding-clamp",
        Support::Platen => "platen",
    }
}

/// The closed-form case of a straight column with one scaled axial end force at `X = L`.
fn column_case(left: Support, right: Support, loads: &[Load]) -> Option<(ColumnSupports, f64)> {
    let axial = |s: Support| matches!(s, Support::Sliding { direction } | Support::SlidingClamp { direction } if direction[1].abs() < 1e-14);
    let [load] = loads else { return None };
    let LoadKind::EndForce {
        end: End::Right,
        force,
    } = load.kind
    else {
        return None;
    };
    if load.fixed || force[1] != 0.0 || force[0] >= 0.0 {
        return None;
    }
    let bc = match (left, right) {
        (Support::Pinned, Support::Sliding { .. }) if axial(right) => ColumnSupports::Pinned,
        (Support::Clamped, Support::SlidingClamp { .. }) if axial(right) => ColumnSupports::Clamped,
        (Support::Clamped, Support::Free) => ColumnSupports::Cantilever,
        _ => return None,
    };
    Some((bc, -force[0]))
}

impl SceneFile {
    /// Validates every key and builds the [`Plan`]. Errors name the key and the valid range.
    pub fn plan(&self) -> Result<Plan, SceneFileError> {
        let model = parse_law(&self.beam.law)?;
        let s = self.beam.slenderness;
        let (lo, hi) = crate::critical::SLENDERNESS_RANGE;
        if !(s.is_finite() && (lo..=hi).contains(&s)) {
            return Err(invalid(
                "beam.slenderness",
                show(s),
                "must be in [1e-100, 1e100] (outside it loads ~ 1/(L/H)^2 underflow or overflow \
                 double precision)",
            ));
        }
        let units = match (
            self.beam.shear_modulus,
            self.beam.width,
            self.beam.thickness,
        ) {
            (None, None, None) => None,
            (Some(mu), Some(b), Some(h)) => {
                let mu = positive("beam.shear_modulus", mu)?;
                let b = positive("beam.width", b)?;
                let h = positive("beam.thickness", h)?;
                Some(Units {
                    force: mu * b * h,
                    length: s * h,
                })
            }
            (mu, b, h) => {
                for (k, v) in [
                    ("beam.shear_modulus", mu),
                    ("beam.width", b),
                    ("beam.thickness", h),
                ] {
                    if let Some(v) = v {
                        positive(k, v)?;
                    }
                }
                let missing = [
                    ("beam.shear_modulus", mu),
                    ("beam.width", b),
                    ("beam.thickness", h),
                ]
                .iter()
                .find(|(_, v)| v.is_none())
                .map(|(k, _)| *k)
                .unwrap_or("beam.thickness");
                return Err(invalid(
                    missing,
                    "missing",
                    "SI output needs shear_modulus, width and thickness together",
                ));
            }
        };
        let left = parse_support("supports.left", &self.supports.left)?;
        let right = parse_support("supports.right", &self.supports.right)?;
        let mut loads = Vec::new();
        let mut distributed = false;
        for (i, l) in self.loads.iter().enumerate() {
            let (load, d) = parse_load(i, l, left, right)?;
            distributed |= d;
            loads.push(load);
        }
        if loads.is_empty() {
            return Err(invalid(
                "load",
                "missing",
                "at least one [[load]] scaled by the load parameter (fixed = false)",
            ));
        }
        if !loads.iter().any(|l| !l.fixed) {
            let key = if loads.len() == 1 {
                "load[0].fixed".to_string()
            } else {
                format!("load[0..{}].fixed", loads.len())
            };
            return Err(invalid(
                key,
                "true",
                "at least one [[load]] must be scaled by the load parameter (fixed = false)",
            ));
        }
        let r = &self.resolution;
        let plane_strain = model == Model::PlaneStrain;
        let (elements, strip) = if plane_strain {
            use softbeam_incremental::strip::element::MAX_ORDER;
            use softbeam_incremental::strip::{MAX_ACROSS, MAX_ALONG, MAX_ELEMENTS as MAX_STRIP};
            let nx = int_in(
                "resolution.elements",
                r.elements.unwrap_or(plane_strain_elements(s) as i64),
                1,
                MAX_ALONG as i64,
            )? as usize;
            let ny = int_in(
                "resolution.thickness_elements",
                r.thickness_elements.unwrap_or(4),
                1,
                MAX_ACROSS as i64,
            )? as usize;
            let order = r.order.unwrap_or(2);
            if !(2..=MAX_ORDER as i64).contains(&order) {
                return Err(invalid(
                    "resolution.order",
                    order,
                    "2..=4 for beam.law = \"plane-strain\" (Qk displacement, discontinuous P(k-1) pressure)",
                ));
            }
            use softbeam_incremental::strip::StripElement;
            let element = match r.strip_element.as_deref().map(str::trim) {
                None => StripElement::Quadrilateral,
                Some(e) if e.eq_ignore_ascii_case("quadrilateral") => StripElement::Quadrilateral,
                Some(e) if e.eq_ignore_ascii_case("scott-vogelius") => StripElement::ScottVogelius,
                Some(e) => {
                    return Err(invalid(
                        "resolution.strip_element",
                        format!("{e:?}"),
                        "\"quadrilateral\" or \"scott-vogelius\"",
                    ))
                }
            };
            if element == StripElement::ScottVogelius && order != 2 {
                return Err(invalid(
                    "resolution.order",
                    order,
                    "2 for resolution.strip_element = \"scott-vogelius\" (P2 / P1-disc)",
                ));
            }
            // The Scott-Vogelius element's band is about that of Q4.
            let limit_order = match element {
                StripElement::ScottVogelius => MAX_ORDER,
                StripElement::Quadrilateral => order as usize,
            };
            let most = softbeam_incremental::strip::max_elements(limit_order);
            if nx.saturating_mul(ny) > most {
                return Err(invalid(
                    "resolution.thickness_elements",
                    ny,
                    format!(
                        "elements x thickness_elements = {nx} x {ny} exceeds {most} elements of order {order} ({MAX_STRIP} Q2, as many nodes for higher orders)"
                    ),
                ));
            }
            if !(order as usize * ny).is_multiple_of(2) {
                return Err(invalid(
                    "resolution.thickness_elements",
                    ny,
                    "an even number for order = 3 (the midline must be a node row)",
                ));
            }
            for (i, l) in self.loads.iter().enumerate() {
                if l.kind.trim().eq_ignore_ascii_case("point-force") {
                    return Err(invalid(
                        format!("load[{i}].kind"),
                        "\"point-force\"",
                        "the plane-strain strip takes end-force, end-moment and distributed \
                         (upper-face) loads: a point force is singular in 2-D elasticity",
                    ));
                }
            }
            let grading = r.grading.unwrap_or(1.0);
            if !(1.0..=softbeam_incremental::strip::MAX_GRADING).contains(&grading) {
                return Err(invalid(
                    "resolution.grading",
                    grading,
                    format!(
                        "must be in [1, {:e}] (longest / shortest element along the axis)",
                        softbeam_incremental::strip::MAX_GRADING
                    ),
                ));
            }
            let strip = softbeam_incremental::StripResolution {
                thickness_elements: ny,
                grading,
                element,
            };
            (nx, Some(strip))
        } else {
            if let Some(ny) = r.thickness_elements {
                return Err(invalid(
                    "resolution.thickness_elements",
                    ny,
                    "applies only to beam.law = \"plane-strain\" (beams have no thickness mesh)",
                ));
            }
            if let Some(g) = r.grading {
                return Err(invalid(
                    "resolution.grading",
                    g,
                    "applies only to beam.law = \"plane-strain\" (beam elements are uniform)",
                ));
            }
            if let Some(e) = &r.strip_element {
                return Err(invalid(
                    "resolution.strip_element",
                    format!("{e:?}"),
                    "applies only to beam.law = \"plane-strain\"",
                ));
            }
            let elements = int_in(
                "resolution.elements",
                r.elements.unwrap_or(64),
                1,
                MAX_ELEMENTS as i64,
            )? as usize;
            (elements, None)
        };
        let order = int_in("resolution.order", r.order.unwrap_or(2), 1, 4)? as usize;
        let a = &self.analysis;
        let kind = a.kind.trim().to_ascii_lowercase();
        let max_load = match (a.max_load, a.max_load_ei) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "analysis.max_load_ei",
                    "given",
                    "give max_load or max_load_ei, not both",
                ))
            }
            (Some(p), None) => Some(positive("analysis.max_load", p)?),
            (None, Some(q)) => {
                let q = positive("analysis.max_load_ei", q)?;
                let p = q / (3.0 * s * s);
                if !(p.is_normal() && p > 0.0) {
                    return Err(invalid(
                        "analysis.max_load_ei",
                        show(q),
                        format!("at slenderness {} the load bound p = max_load_ei / (3 s^2) = {p:e} is not a normal double: give max_load (p) instead", show(s)),
                    ));
                }
                Some(p)
            }
            (None, None) => None,
        };
        let max_points = int_in(
            "analysis.max_points",
            a.max_points.unwrap_or(500),
            1,
            MAX_POINTS,
        )? as usize;
        let mode = int_in("analysis.mode", a.mode.unwrap_or(1), 1, 1000)? as u32;
        let max_end_rotation = a
            .max_end_rotation
            .map(|r| positive("analysis.max_end_rotation", r))
            .transpose()?;
        let max_end_deflection = a
            .max_end_deflection
            .map(|r| positive("analysis.max_end_deflection", r))
            .transpose()?;
        if max_end_rotation.is_some() && max_end_deflection.is_some() {
            return Err(invalid(
                "analysis.max_end_deflection",
                "given",
                "give max_end_rotation or max_end_deflection, not both (one monitored quantity per path)",
            ));
        }
        let max_step = match a.max_step {
            None => None,
            Some(v) if v.is_finite() && (1e-6..=1e3).contains(&v) => Some(v),
            Some(v) => return Err(invalid("analysis.max_step", v, "must be in [1e-6, 1e3]")),
        };
        let predictor = match a.predictor {
            None => Predictor::Auto,
            Some(2) => Predictor::SecondOrder,
            Some(3) => Predictor::ThirdOrder,
            Some(v) => return Err(invalid("analysis.predictor", v, "must be 2 or 3")),
        };
        if let Some(t) = a.tolerance {
            if !(t.is_finite() && t > 0.0 && t < 1.0) {
                return Err(invalid(
                    "analysis.tolerance",
                    t,
                    "must be finite and in (0, 1) (relative, e.g. 1e-3)",
                ));
            }
        }
        let column = column_case(left, right, &loads);
        let only = |key: &str, given: bool, kinds: &str| -> Result<(), SceneFileError> {
            if given {
                Err(invalid(
                    format!("analysis.{key}"),
                    "given",
                    format!("applies only to analysis.kind = {kinds} (this one is \"{kind}\")"),
                ))
            } else {
                Ok(())
            }
        };
        let analysis = match kind.as_str() {
            "critical" => {
                only(
                    "max_points",
                    a.max_points.is_some(),
                    "path or post-buckling",
                )?;
                only(
                    "max_end_rotation",
                    a.max_end_rotation.is_some(),
                    "path or post-buckling",
                )?;
                only(
                    "max_end_deflection",
                    a.max_end_deflection.is_some(),
                    "path or post-buckling",
                )?;
                only("branch", a.branch.is_some(), "post-buckling")?;
                only("max_step", a.max_step.is_some(), "path or post-buckling")?;
                only("predictor", a.predictor.is_some(), "path or post-buckling")?;
                let count = int_in("analysis.count", a.count.unwrap_or(1), 1, 100)? as u32;
                let method = match a.method.as_deref().map(|m| m.trim().to_ascii_lowercase()) {
                    None => None,
                    Some(m) if m == "auto" => None,
                    Some(m) if m == "analytic" => Some(Method::Analytic),
                    Some(m) if m == "discrete" => Some(Method::Discrete),
                    Some(m) => return Err(unknown_name("analysis.method", &m, METHOD_NAMES)),
                };
                let can_analytic = column.is_some() && !plane_strain;
                let method = match method {
                    Some(Method::Analytic) if plane_strain => {
                        return Err(invalid("analysis.method", "\"analytic\"", "the plane-strain strip has no closed form (the slab's is beam.law = \"slab\"); use \"discrete\" or \"auto\""));
                    }
                    Some(Method::Analytic) if !can_analytic => {
                        return Err(invalid("analysis.method", "\"analytic\"", "a closed form exists only for a straight column under one scaled axial end force at X = L with supports pinned + sliding, clamped + sliding-clamp or clamped + free; use \"discrete\" or \"auto\""));
                    }
                    Some(m) => m,
                    None if can_analytic => Method::Analytic,
                    None => Method::Discrete,
                };
                AnalysisPlan::Critical {
                    method,
                    mode,
                    count,
                    max_load,
                }
            }
            "path" | "post-buckling" => {
                only("count", a.count.is_some(), "critical")?;
                only("method", a.method.is_some(), "critical")?;
                if kind == "path" {
                    only("mode", a.mode.is_some(), "post-buckling or critical")?;
                    only("branch", a.branch.is_some(), "post-buckling")?;
                    let max_load = max_load.ok_or_else(|| invalid("analysis.max_load", "missing", "a path needs its load bound: max_load (p) or max_load_ei (F L^2/EI, q L^3/EI), finite and > 0"))?;
                    AnalysisPlan::Path {
                        max_load,
                        max_points,
                        max_end_rotation,
                        max_end_deflection,
                    }
                } else {
                    let sign = match a.branch.unwrap_or(1) {
                        1 => 1.0,
                        -1 => -1.0,
                        b => return Err(invalid("analysis.branch", b, "must be 1 or -1")),
                    };
                    AnalysisPlan::PostBuckling {
                        mode,
                        sign,
                        max_load,
                        max_points,
                        max_end_rotation,
                        max_end_deflection,
                    }
                }
            }
            _ => return Err(unknown_name("analysis.kind", &a.kind, ANALYSIS_NAMES)),
        };
        let discrete = !matches!(
            analysis,
            AnalysisPlan::Critical {
                method: Method::Analytic,
                ..
            }
        );
        let scene = match model {
            Model::Slab if discrete => {
                return Err(invalid("beam.law", "\"slab\"", "the exact slab has closed-form critical loads only: use analysis.kind = \"critical\" on a closed-form column, or a beam law"));
            }
            Model::Slab => None,
            // A closed-form critical load needs no discretisation.
            Model::Law(_) if !discrete => None,
            Model::PlaneStrain => {
                // The strip has no section law; `law` is a placeholder it does not read.
                let sc = Scene {
                    law: LawKind::TimoshenkoExact,
                    slenderness: s,
                    left,
                    right,
                    loads,
                    resolution: Resolution { elements, order },
                };
                let res = strip.unwrap_or_default();
                let sc = sc
                    .validated()
                    .map_err(|e| SceneFileError::Parse(e.to_string()))?;
                softbeam_incremental::strip_problem::strip_config(&sc, &res).map_err(
                    |e| match e {
                        softbeam_incremental::SceneError::NotForStrip {
                            field,
                            value,
                            reason,
                        } => invalid(field, format!("\"{value}\""), reason),
                        other => SceneFileError::Parse(other.to_string()),
                    },
                )?;
                Some(sc)
            }
            Model::Law(LawKind::Euler) => {
                return Err(invalid("beam.law", format!("\"{}\"", self.beam.law), "the inextensible Euler law has closed-form critical loads only; for a discrete analysis use \"linear-unshearable\" (EA = 4 mu B H), which differs by O((H/L)^2)"));
            }
            Model::Law(law) => {
                let sc = Scene {
                    law,
                    slenderness: s,
                    left,
                    right,
                    loads,
                    resolution: Resolution { elements, order },
                };
                Some(sc.validated().map_err(|e| match e {
                    softbeam_incremental::SceneError::Mechanism { .. } => invalid(
                        "supports",
                        format!("{} + {}", support_name(left), support_name(right)),
                        "the supports leave a rigid-body motion free",
                    ),
                    other => SceneFileError::Parse(other.to_string()),
                })?)
            }
        };
        let refine_thickness = self.resolution.thickness_elements.is_none()
            && strip.is_some_and(|r| {
                r.element == softbeam_incremental::strip::StripElement::Quadrilateral
            });
        Ok(Plan {
            model,
            strip,
            slenderness: s,
            scene,
            column,
            analysis,
            distributed,
            units,
            max_step,
            predictor,
            refine_thickness,
        })
    }
}
