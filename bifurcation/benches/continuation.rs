//! Continuation throughput: points per second and Newton iterations per point on the pinned
//! column's post-buckling path (paper's Timoshenko law, L/H = 20, quadratic elements), from the
//! critical state onto mode 1, 10 PALC steps per run, N = 50, 200, 1000, 5000 elements.
//!
//! Group `pinned_column_trace`: issue 13's case, L/H = 10, the library's default step bounds
//! (`ds0 = 0.05`, `ds_max = 1`), the first 50 steps from the critical state, N = 200 and 5000.
//!
//! `cargo bench -p softbeam-bifurcation --bench continuation -- --warm-up-time 1 --measurement-time 3`
//! Criterion's throughput line is in points per second ("elem/s"); the Newton iterations per
//! point are printed once per N before measuring.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use softbeam_bifurcation::continuation::{
    fundamental_critical_state, switch_from_critical, ContinuationOptions,
};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::LawKind;
use std::hint::black_box;

const STEPS: usize = 10;
const TRACE_STEPS: usize = 50;

/// One group: the pinned column at `L/H = s`, `steps` PALC steps per run from the critical
/// state onto mode 1 with `opts`, for each `N` in `sizes`; prints `{label}N = n: ... Newton
/// iterations per point ...` once per `N` (parsed by `.ci/bench-tables`).
fn group(
    c: &mut Criterion,
    name: &str,
    label: &str,
    s: f64,
    sizes: &[usize],
    steps: usize,
    opts: ContinuationOptions,
) {
    let mut g = c.benchmark_group(name);
    g.sample_size(10);
    for &n in sizes {
        let scene = Scene::column(
            LawKind::Timoshenko,
            s,
            ColumnSupports::Pinned,
            Resolution {
                elements: n,
                order: 2,
            },
        );
        let disc = Discretisation::new(&scene).expect("valid scene");
        let crit = fundamental_critical_state(&disc, 1).expect("critical state");
        let opts = ContinuationOptions {
            max_points: steps + 1,
            ..opts.clone()
        };
        let run = || {
            switch_from_critical(&disc, &crit, 1.0, opts.clone())
                .expect("switch")
                .run()
        };
        let br = run();
        let its: usize = br.points.iter().skip(1).map(|p| p.newton_iterations).sum();
        println!(
            "{label}N = {n}: {} unknowns, {} points, {:.2} Newton iterations per point, {} factorisations, stop: {}",
            disc.ndof(),
            br.points.len() - 1,
            its as f64 / (br.points.len() - 1) as f64,
            br.stats.factorisations,
            br.stop
        );
        g.throughput(Throughput::Elements(steps as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(run()))
        });
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    let opts = ContinuationOptions {
        ds0: 0.02,
        ds_max: 0.1,
        ..Default::default()
    };
    group(
        c,
        "pinned_column_post_buckling",
        "",
        20.0,
        &[50, 200, 1000, 5000],
        STEPS,
        opts,
    );
}

fn trace(c: &mut Criterion) {
    group(
        c,
        "pinned_column_trace",
        "trace ",
        10.0,
        &[200, 5000],
        TRACE_STEPS,
        ContinuationOptions::default(),
    );
}

criterion_group!(benches, bench, trace);
criterion_main!(benches);
