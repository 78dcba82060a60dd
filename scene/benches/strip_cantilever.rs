//! Issue 10's performance case: the plane-strain strip bonded at `X = 0`, free at `X = L`,
//! `L/H = 10`, under a dead tip force traced to `F L^2/EI = 10`, run as a scene file
//! (`beam.law = "plane-strain"`, the same path as `softbeam run`). Meshes `nx x ny` Q2 /
//! discontinuous P1, graded 8:1 towards the bonded face: `20 x 2`, `40 x 4` (the README's
//! NGSolve comparison: tip within 1e-4 of the reference) and `80 x 8`.
//!
//! Before timing, each mesh's run is checked once and its figures printed: it must reach the
//! load (a bench of a run that stopped early would time the wrong thing), and `40 x 4` must
//! put the tip `v/L` within 1e-4 of NGSolve's `-0.82944` (docs/scripts/ngsolve_results.md
//! Sec. 3: 3.7e-5 measured; the bound is the accuracy target). The printed points per
//! run give the cost per continuation step against `nx ny`.
//!
//! `cargo bench -p softbeam-scene --bench strip_cantilever` (add `-- --warm-up-time 1
//! --measurement-time 3` for a quick run). 2026-12-25, this 2-core machine (shared, noisy),
//! criterion medians: 20 x 2 41 ms, 40 x 4 306 ms, 80 x 8 2.31 s, each 88-89 points (the
//! step control does not depend on the mesh), i.e. 0.46, 3.4 and 26 ms per point, 11.6, 21.5
//! and 40.6 us per point and element: not `O(nx ny)` but growing about as `ny` at fixed
//! aspect, as the banded `LDL^T` (`O(n kd^2)`, `kd ~ 15 ny` for the strip numbered across
//! the thickness) takes over from the `O(n)` assembly. Tips: -0.8293569 (-1.0e-4 from
//! NGSolve), -0.8294715 (+3.8e-5), -0.8295376 (+1.2e-4: the bonded corner's mesh dependence,
//! see the reference's notes).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use softbeam_scene::{RunResult, SceneFile};
use std::hint::black_box;
use std::time::Instant;

/// `F L^2/EI` of the traced load.
const LOAD_EI: f64 = 10.0;

/// NGSolve's tip deflection `v/L` of this scene (Scott-Vogelius P3/P2, graded; ±7e-5 from its
/// own corner grading).
const NGSOLVE_TIP: f64 = -0.82944;

fn scene(nx: usize, ny: usize) -> SceneFile {
    let toml = format!(
        "[beam]\nlaw = \"plane-strain\"\nslenderness = 10.0\n\
         [supports]\nleft = \"clamped\"\nright = \"free\"\n\
         [[load]]\nkind = \"end-force\"\nat = \"right\"\ndirection = [0.0, -1.0]\n\
         [analysis]\nkind = \"path\"\nmax_load_ei = {LOAD_EI:?}\nmax_points = 1000\n\
         [resolution]\nelements = {nx}\nthickness_elements = {ny}\ngrading = 8.0\n"
    );
    SceneFile::from_toml(&toml).expect("a valid scene")
}

/// The traced path's point count and last tip deflection `v/L`; panics unless it reached
/// `LOAD_EI`.
fn run(sc: &SceneFile) -> (usize, f64) {
    let RunResult::Path(path) = sc.run().expect("the run") else {
        panic!("not a path");
    };
    let last = path.records.last().expect("a point");
    assert!(
        (last.load_ei - LOAD_EI).abs() < 1e-9,
        "stopped at F L^2/EI = {} ({})",
        last.load_ei,
        path.stop
    );
    (path.records.len(), last.tip_y)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("strip_cantilever");
    g.sample_size(10);
    for (nx, ny) in [(20usize, 2usize), (40, 4), (80, 8)] {
        let sc = scene(nx, ny);
        let t = Instant::now();
        let (points, tip) = run(&sc);
        let dt = t.elapsed().as_secs_f64();
        let rel = tip / NGSOLVE_TIP - 1.0;
        println!(
            "strip_cantilever {nx}x{ny}: {points} points, tip v/L {tip:.7} ({rel:+.2e} from \
             NGSolve), first run {dt:.3} s, {:.2} ms per point, {:.3} us per point and element",
            1e3 * dt / points as f64,
            1e6 * dt / (points * nx * ny) as f64
        );
        if (nx, ny) == (40, 4) {
            assert!(rel.abs() < 1e-4, "40x4: tip {tip} is {rel:e} from NGSolve");
        }
        g.bench_with_input(
            BenchmarkId::from_parameter(format!("{nx}x{ny}")),
            &sc,
            |b, sc| b.iter(|| black_box(run(sc))),
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
