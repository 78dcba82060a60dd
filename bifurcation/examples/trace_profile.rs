//! A 500-point post-buckling trace for profiling (issue 13): pinned column, Timoshenko law,
//! L/H = 10, quadratic elements (default 200, or the first argument), default continuation
//! options with `max_points = 501`. Prints the wall time of the trace (without the critical-load
//! search), points per second, Newton iterations per point and the work counters.
//!
//! With `strip NY` after the element count: the plane-strain strip between two frictionless
//! platens instead (the slab's supports, L/H = 10, `ELEMENTS x NY` Q2 elements, uniform), the
//! same default options with `POINTS` points (default 100): the strip's points per second
//! (issue 13). The first 20 points stay below the elements' spurious onset (strain 0.19 of
//! 0.1975-0.2275); further on, each step whose index changes past it adds the continuity check
//! of `continuation::events` (4 correctors).
//!
//! `cargo run --release -p softbeam-bifurcation --example trace_profile [-- ELEMENTS [strip NY [POINTS]]]`
//! Profile: `valgrind --tool=callgrind target/release/examples/trace_profile`.
//! `LAG=x` in the environment sets `ContinuationOptions::lagged_tangent_step` (default `1e-7`);
//! `TARGET=k` sets `ContinuationOptions::target_iterations` (default 5; 2026-12-24 at 5000
//! elements: 5 -> 2.10, 4 -> 2.22, 3 -> 2.59 Newton iterations per point, as shorter steps
//! start nearer the round-off floor of the residual);
//! `ORDER=k` sets the beam's Lagrange degree (default 2; 1, 3, 4 give the half-bandwidths 5,
//! 11, 14);
//! `PREDICTOR=2` or `3` sets `ContinuationOptions::predictor` (default `Auto`: 3 on beams;
//! 2026-12-25: 1.56 -> 1.36 Newton iterations per point at 200 elements, 2.10 -> 1.70 at
//! 5000);
//! `SPECIALS=1` prints the special points of the branch after the summary line, and the Newton
//! iterations per point on the points of the step control and on the special points apart.

use softbeam_bifurcation::continuation::{
    fundamental_critical_state, switch_from_critical, ContinuationOptions, Predictor,
};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene, StripResolution};
use softbeam_model::LawKind;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let args: Vec<String> = std::env::args().collect();
    let strip_ny: Option<usize> = match args.get(2).map(String::as_str) {
        Some("strip") => Some(args.get(3).and_then(|a| a.parse().ok()).unwrap_or(4)),
        _ => None,
    };
    let res = Resolution {
        elements: n,
        order: std::env::var("ORDER")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(2),
    };
    let disc = match strip_ny {
        Some(ny) => {
            let scene = Scene::platen_column(LawKind::Timoshenko, 10.0, res);
            let res = StripResolution {
                thickness_elements: ny,
                grading: 1.0,
                ..Default::default()
            };
            Discretisation::plane_strain(&scene, res).expect("valid strip")
        }
        None => {
            let scene = Scene::column(LawKind::Timoshenko, 10.0, ColumnSupports::Pinned, res);
            Discretisation::new(&scene).expect("valid scene")
        }
    };
    let crit = fundamental_critical_state(&disc, 1).expect("critical state");
    let opts = ContinuationOptions {
        max_points: match strip_ny {
            Some(_) => args.get(4).and_then(|a| a.parse().ok()).unwrap_or(100) + 1,
            None => 501,
        },
        lagged_tangent_step: std::env::var("LAG")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(ContinuationOptions::default().lagged_tangent_step),
        target_iterations: std::env::var("TARGET")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(ContinuationOptions::default().target_iterations),
        predictor: match std::env::var("PREDICTOR").as_deref() {
            Ok("2") => Predictor::SecondOrder,
            Ok("3") => Predictor::ThirdOrder,
            _ => Predictor::Auto,
        },
        ..Default::default()
    };
    let t0 = Instant::now();
    let br = switch_from_critical(&disc, &crit, 1.0, opts)
        .expect("switch")
        .run();
    let dt = t0.elapsed().as_secs_f64();
    let pts = br.points.len() - 1;
    let its: usize = br.points.iter().skip(1).map(|p| p.newton_iterations).sum();
    let last = br.points.last().expect("points");
    println!(
        "N = {n}{}: {pts} points in {dt:.3} s = {:.0} points/s, {:.2} Newton iterations per point, {:?}, {} rejected, s = {:.3}, p = {:.6e}, stop: {}",
        strip_ny.map_or(String::new(), |ny| format!(" x {ny} (strip)")),
        pts as f64 / dt,
        its as f64 / pts.max(1) as f64,
        br.stats,
        br.rejected_steps,
        last.s,
        last.p,
        br.stop
    );
    if std::env::var_os("SPECIALS").is_some() {
        println!("{:?}", br.lag);
        // The average split between the points of the step control and the located special
        // points (whose localisation corrections count in their own point).
        let (mut plain, mut special) = ((0usize, 0usize), (0usize, 0usize));
        for q in br.points.iter().skip(1) {
            let acc = if q.special.is_some() {
                &mut special
            } else {
                &mut plain
            };
            *acc = (acc.0 + q.newton_iterations, acc.1 + 1);
        }
        let mut hist = [0usize; 8];
        for q in br.points.iter().skip(1).filter(|q| q.special.is_none()) {
            hist[q.newton_iterations.min(7)] += 1;
        }
        println!("points of the step control by Newton iterations 0..=7+: {hist:?}");
        println!(
            "Newton iterations per point: {:.2} on {} points of the step control, {:.2} on {} special points",
            plain.0 as f64 / plain.1.max(1) as f64,
            plain.1,
            special.0 as f64 / special.1.max(1) as f64,
            special.1
        );
        for (i, q) in br.points.iter().enumerate() {
            if let Some(sp) = &q.special {
                println!("point {i}: s = {:.4}, p = {:.6}, {sp:?}", q.s, q.p);
            }
        }
    }
}
