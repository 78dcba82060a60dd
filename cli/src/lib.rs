//! # softbeam-cli
//!
//! The `softbeam` command line and its library: TOML scene files ([`scene_file`]), running
//! them ([`run`]: typed, serialisable results), parameter sweeps over any scene key
//! ([`sweep`]), and SVG plots ([`plot`]).
//!
//! ```
//! use softbeam_cli::{RunResult, SceneFile};
//! let scene = SceneFile::from_toml(r#"
//!     [beam]
//!     law = "timoshenko"
//!     slenderness = 10.0
//!     [supports]
//!     left = "pinned"
//!     right = "sliding"
//!     [[load]]
//!     kind = "end-force"
//!     [analysis]
//!     kind = "critical"
//! "#).unwrap();
//! let RunResult::Critical(c) = scene.run().unwrap() else { panic!() };
//! assert_eq!(c.method, "analytic");
//! assert!((c.points[0].load - 0.03373451798).abs() < 1e-10);
//! ```

pub mod args;
pub mod bench;
pub mod output;
pub mod plot;
pub mod range;
pub mod run;
pub mod scene_file;
pub mod sweep;

pub use run::{CriticalResult, CriticalValue, PathResult, RunError, RunResult, Shape, TraceRecord};
pub use scene_file::{Plan, SceneFile, SceneFileError};
