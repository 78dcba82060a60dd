//! Cost of the plane-strain strip (issue 10) against the number of elements `nx * ny`: one
//! evaluation (residual + saddle-point tangent) and one banded `LDL^T` of the tangent (with
//! inertia), for the platen column `L/H = 10` at a perturbed compressed state, and `L/H = 2`
//! on meshes of elements 8 times as long as thick (numbered by rows, `nx < ny`: the plate dof
//! a dense border). Expected: evaluation `O(nx ny)`, factorisation `O(n kd^2)` with
//! `n ~ 11 nx ny`, `kd ~ 15 min(nx, ny)`, i.e. `O(nx ny min(nx, ny)^2)`.
//!
//! `cargo bench -p softbeam-incremental --bench strip`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use softbeam_incremental::strip::{StripConfig, StripDiscretisation};
use softbeam_incremental::Need;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("strip");
    g.sample_size(10);
    for (s, nx, ny) in [
        (10.0, 20usize, 2usize),
        (10.0, 40, 4),
        (10.0, 80, 4),
        (10.0, 160, 4),
        (10.0, 80, 8),
        (10.0, 160, 8),
        (2.0, 8, 32),
        (2.0, 16, 64),
    ] {
        let d =
            StripDiscretisation::new(&StripConfig::platen_column(s, nx, ny)).expect("valid strip");
        let a: f64 = 0.98;
        let mut u = d.interpolate(
            |x, y| [(a - 1.0) * x, (1.0 / a - 1.0) * y + 1e-3 * (x * 3.0).sin()],
            |_, _| 1.0 / (a * a),
        );
        for (i, v) in u.iter_mut().enumerate() {
            *v += 1e-6 * (i as f64).sin();
        }
        let p = a.powi(-3) - a;
        let need = Need {
            residual: true,
            tangent: true,
        };
        let k = d
            .evaluate(&u, p, need)
            .expect("admissible")
            .tangent
            .expect("tangent");
        let id = format!(
            "{nx}x{ny} at L over H {s} (n = {}, kd = {})",
            d.ndof(),
            d.bandwidth()
        );
        g.bench_with_input(BenchmarkId::new("evaluate", &id), &nx, |b, _| {
            b.iter(|| black_box(d.evaluate(&u, p, need).expect("admissible")))
        });
        g.bench_with_input(BenchmarkId::new("band_ldlt", &id), &nx, |b, _| {
            b.iter(|| black_box(k.ldlt().expect("factor")))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
