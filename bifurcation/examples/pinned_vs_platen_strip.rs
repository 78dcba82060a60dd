//! The measurement behind the post-buckling case of `softbeam bench` (issue 10): does the
//! plane-strain strip with midpoint-pinned faces converge, and how far is it from the column
//! between platens?
//!
//! ```text
//! cargo run --release -p softbeam-bifurcation --example pinned_vs_platen_strip -- halfpin 2 4 8 16
//! cargo run --release -p softbeam-bifurcation --example pinned_vs_platen_strip -- platen 1 2 4 8
//! cargo run --release -p softbeam-bifurcation --example pinned_vs_platen_strip -- cantilever 1 2 4 8 16
//! cargo run --release -p softbeam-bifurcation --example pinned_vs_platen_strip -- beam-pinned 16 32 64
//! ```
//!
//! The arguments after the scene are the strip's elements across the thickness `ny` (`ny L/H`
//! along), or the beam's elements (`timoshenko-exact`, order 3). Scenes, all at L/H = 20 or
//! its exact half:
//! - `halfpin`: the strip's pinned column (both faces `MidpointPinned`) cannot carry the end
//!   force on a pinned face, nor take a roller; its exact half by the mid-span symmetry (the
//!   symmetry plane of mode 1 is a frictionless platen) can: L/H = 10, left face pinned, right
//!   face a platen carrying the force, `P / P_cr` where the pinned face's rotation is 90 deg;
//! - `platen`: the column between platens at L/H = 20, `P / P_cr` at a mid-span rotation of
//!   90 deg (the bench's case);
//! - `cantilever`: the bench's bonded cantilever, tip `-v/L` at `F L^2/EI = 5` (graded 8:1);
//! - `beam-pinned`, `beam-platen`, `beam-half`: `timoshenko-exact` on the pinned column, the
//!   platen column and the half column (the same converged value: one problem for a beam law).

use softbeam_bifurcation::continuation::{
    fundamental_critical_state, switch_from_critical, Continuation, ContinuationOptions,
    MonitorBound, Quantity, StopReason,
};
use softbeam_incremental::{
    Discretisation, End, Load, LoadKind, Resolution, Scene, StripResolution, Support,
};
use softbeam_model::LawKind;
use std::process::ExitCode;
use std::time::Instant;

fn scene(left: Support, right: Support, s: f64, force: [f64; 2], nx: usize, order: usize) -> Scene {
    Scene {
        law: LawKind::TimoshenkoExact,
        slenderness: s,
        left,
        right,
        loads: vec![Load::scaled(LoadKind::EndForce {
            end: End::Right,
            force,
        })],
        resolution: Resolution {
            elements: nx,
            order,
        },
    }
}

/// `P / P_cr` where the rotation at `X/L = at` reaches `deg`, and the number of points.
fn post(d: &Discretisation, at: f64, deg: f64) -> Result<(f64, usize), String> {
    let crit = fundamental_critical_state(d, 1).map_err(|e| e.to_string())?;
    let opts = ContinuationOptions {
        max_points: 2000,
        monitor: Some(MonitorBound {
            quantity: Quantity::Rotation { at },
            bound: deg.to_radians(),
        }),
        ..ContinuationOptions::default()
    };
    let br = switch_from_critical(d, &crit, 1.0, opts)
        .map_err(|e| e.to_string())?
        .run();
    match (&br.stop, br.points.last()) {
        (StopReason::MonitorBound { .. }, Some(pt)) => Ok((pt.p / crit.p, br.points.len())),
        (stop, _) => Err(format!("stopped: {stop}")),
    }
}

/// Tip `-v/L` of the cantilever at `F L^2/EI = load_ei`.
fn tip(d: &Discretisation, s: f64, load_ei: f64) -> Result<(f64, usize), String> {
    let opts = ContinuationOptions {
        p_max: load_ei / (3.0 * s * s),
        max_points: 2000,
        ..ContinuationOptions::default()
    };
    let br = Continuation::new(d, &vec![0.0; d.ndof()], 0.0, opts)
        .map_err(|e| e.to_string())?
        .run();
    match (&br.stop, br.points.last()) {
        (StopReason::LoadBound { .. }, Some(pt)) => Ok((-d.field(&pt.u, 1.0).1, br.points.len())),
        (stop, _) => Err(format!("stopped: {stop}")),
    }
}

fn strip(sc: &Scene, ny: usize, grading: f64) -> Result<Discretisation, String> {
    Discretisation::plane_strain(
        sc,
        StripResolution {
            thickness_elements: ny,
            grading,
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())
}

fn one(which: &str, n: usize) -> Result<(f64, usize), String> {
    let axial = [-1.0, 0.0];
    match which {
        "cantilever" => {
            let sc = scene(
                Support::Clamped,
                Support::Free,
                20.0,
                [0.0, -1.0],
                20 * n,
                2,
            );
            tip(&strip(&sc, n, 8.0)?, 20.0, 5.0)
        }
        "halfpin" => {
            let sc = scene(Support::Pinned, Support::Platen, 10.0, axial, 10 * n, 2);
            post(&strip(&sc, n, 1.0)?, 0.0, 90.0)
        }
        "platen" => {
            let sc = scene(Support::Platen, Support::Platen, 20.0, axial, 20 * n, 2);
            post(&strip(&sc, n, 1.0)?, 0.5, 90.0)
        }
        "beam-pinned" | "beam-platen" | "beam-half" => {
            let (l, r, s, at) = match which {
                "beam-platen" => (Support::Platen, Support::Platen, 20.0, 0.5),
                "beam-half" => (Support::Pinned, Support::Platen, 10.0, 0.0),
                _ => (Support::Pinned, Support::ROLLER_X, 20.0, 0.0),
            };
            let d = Discretisation::new(&scene(l, r, s, axial, n, 3)).map_err(|e| e.to_string())?;
            post(&d, at, 90.0)
        }
        _ => Err(format!("unknown scene {which}")),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((which, ns)) = args.split_first() else {
        eprintln!("usage: pinned_vs_platen_strip SCENE N...");
        return ExitCode::from(2);
    };
    for a in ns {
        let Ok(n) = a.parse::<usize>() else {
            eprintln!("not a count: {a}");
            return ExitCode::from(2);
        };
        let t = Instant::now();
        match one(which, n) {
            Ok((v, pts)) => println!(
                "{which} {n}: {v:.12e} ({pts} points, {:.2} s)",
                t.elapsed().as_secs_f64()
            ),
            Err(e) => {
                eprintln!("{which} {n}: {e}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}
