//! The work of one strip critical-load search between platens (issue 13): the linearised
//! estimate's wall time, then the search's wall time, factorisations and method (fast path or
//! scan, with the fast path's reason for giving up).
//!
//! `cargo run --release -p softbeam-tests --example strip_critical_work -- L/H MODE ORDER NX NY`
//! (default `5 2 4 8 8`).

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_bifurcation::linear_buckling::linear_buckling_to;
use softbeam_incremental::{Discretisation, Resolution, Scene, StripResolution};
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(d);
    let (s, mode) = (num(0, 5.0), num(1, 2.0) as usize);
    let (order, nx, ny) = (
        num(2, 4.0) as usize,
        num(3, 8.0) as usize,
        num(4, 8.0) as usize,
    );
    let scene = Scene::platen_column(
        softbeam_model::LawKind::TimoshenkoExact,
        s,
        Resolution {
            elements: nx,
            order,
        },
    );
    let res = StripResolution {
        thickness_elements: ny,
        ..StripResolution::default()
    };
    let d = match Discretisation::plane_strain(&scene, res) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("strip_critical_work: {e}");
            return ExitCode::from(2);
        }
    };
    let t = Instant::now();
    let lin = linear_buckling_to(&d, mode, 1e-4);
    let t_lin = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let r = critical_points(&d, mode, &CriticalOptions::default());
    let t_crit = t.elapsed().as_secs_f64();
    println!(
        "Q{order} {nx} x {ny}, L/H {s}, mode {mode}: {} unknowns, half-bandwidth {}",
        d.ndof(),
        d.bandwidth()
    );
    match lin {
        Ok(m) => println!(
            "linearised estimate: {t_lin:.3} s, p = {:?}",
            m.iter().map(|x| x.p).collect::<Vec<_>>()
        ),
        Err(e) => println!("linearised estimate: {t_lin:.3} s, failed: {e}"),
    }
    match r {
        Ok(r) => {
            println!(
                "search: {t_crit:.3} s, {} factorisations, p = {:?}",
                r.stats.factorisations,
                r.points.iter().map(|c| c.p).collect::<Vec<_>>()
            );
            println!("method: {:?}", r.method);
            ExitCode::SUCCESS
        }
        Err(e) => {
            println!("search: {t_crit:.3} s, failed: {e}");
            ExitCode::FAILURE
        }
    }
}
