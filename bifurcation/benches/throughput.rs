//! Scaling and throughput (issue 6): time per discrete critical-load solve for N = 50..5000
//! elements (O(N) expected: every factorisation is banded), discrete critical loads per second
//! at the default resolution, and closed-form sweep points per second.
//!
//! `cargo bench -p softbeam-bifurcation --bench throughput -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::analytic::buckling::closed_form;
use softbeam_model::slab::slab_critical;
use softbeam_model::{LawKind, Support};
use std::hint::black_box;

fn critical_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("critical_solve");
    g.sample_size(10);
    for n in [50usize, 200, 1000, 5000] {
        let d = Discretisation::new(&Scene::column(
            LawKind::Timoshenko,
            20.0,
            ColumnSupports::Pinned,
            Resolution {
                elements: n,
                order: 2,
            },
        ))
        .expect("valid scene");
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                black_box(critical_points(&d, 1, &CriticalOptions::default()).expect("found"))
            })
        });
    }
    g.finish();
}

fn closed_form_sweep(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_form_points");
    let grid: Vec<f64> = (0..1000)
        .map(|i| 2.0 * 50f64.powf(i as f64 / 999.0))
        .collect();
    g.throughput(Throughput::Elements(grid.len() as u64));
    for law in [
        LawKind::Timoshenko,
        LawKind::EulerBernoulli,
        LawKind::Linear,
    ] {
        g.bench_function(law.name(), |b| {
            b.iter(|| {
                for &s in &grid {
                    let _ = black_box(closed_form(law, Support::Pinned, s, 1));
                }
            })
        });
    }
    g.bench_function("slab", |b| {
        b.iter(|| {
            for &s in &grid {
                let _ = black_box(slab_critical(Support::Pinned, s, 1));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, critical_scaling, closed_form_sweep);
criterion_main!(benches);
