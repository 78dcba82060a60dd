//! Scaling and throughput (issue 6): time per discrete critical-load solve for N = 50..5000
//! elements (O(N) expected: every factorisation is banded), discrete critical loads per second
//! at the default resolution, the Newton fast path against the scan at 200 elements (issue 13,
//! `critical_200`), and closed-form sweep points per second.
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

/// One search at 200 elements (issue 13): the Newton fast path (the default) against the scan
/// it falls back to (`CriticalOptions::fast_path = false`, the search before the fast path).
fn critical_fast_vs_scan(c: &mut Criterion) {
    let mut g = c.benchmark_group("critical_200");
    g.sample_size(20);
    let d = Discretisation::new(&Scene::column(
        LawKind::Timoshenko,
        20.0,
        ColumnSupports::Pinned,
        Resolution {
            elements: 200,
            order: 2,
        },
    ))
    .expect("valid scene");
    for (name, fast_path) in [("newton", true), ("scan", false)] {
        let opts = CriticalOptions {
            fast_path,
            ..CriticalOptions::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(critical_points(&d, 1, &opts).expect("found")))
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

criterion_group!(
    benches,
    critical_scaling,
    critical_fast_vs_scan,
    closed_form_sweep
);
criterion_main!(benches);
