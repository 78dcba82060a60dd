//! Cost of the beam assembly (issue 13): one evaluation of energy + residual + banded tangent,
//! and one residual-only evaluation (the line-search trial), per element, for the pinned column
//! `L/H = 20` at a buckled state `u = (a - 1) X`, `v = A sin(pi X)` (so the law is evaluated
//! away from the trivial state):
//!
//! - `timoshenko`: the paper's law on quadratic Lagrange elements (2 Gauss points each);
//! - `eb-hermite`: the unshearable predecessor on cubic Hermite elements (3 Gauss points each).
//!
//! Reported as time per element (`Throughput::Elements`). Target: <= 100 ns per quadratic
//! element for residual and tangent together. `evaluate` allocates and zeroes a new band each
//! time (an upper bound on the kernels' cost); `residual+tangent-reusing` assembles into the
//! previous tangent's storage (zeroed, not allocated), as the continuation's corrector does.
//!
//! `cargo bench -p softbeam-incremental --bench assembly -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use softbeam_incremental::{
    BeamDiscretisation, ColumnSupports, DiscreteProblem, Need, Resolution, Scene,
};
use softbeam_model::LawKind;
use std::hint::black_box;

#[path = "support/column.rs"]
mod column;
use column::buckled;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("assembly");
    let p = 2.0;
    for (name, law, hermite) in [
        ("timoshenko", LawKind::Timoshenko, false),
        ("eb-hermite", LawKind::EulerBernoulli, true),
    ] {
        for ne in [200usize, 5000] {
            let res = Resolution {
                elements: ne,
                order: 2,
            };
            let d = BeamDiscretisation::new(&Scene::column(law, 20.0, ColumnSupports::Pinned, res))
                .expect("valid column");
            let u = buckled(&d, hermite);
            g.throughput(Throughput::Elements(ne as u64));
            for (path, tangent) in [("residual+tangent", true), ("residual", false)] {
                let need = Need {
                    residual: true,
                    tangent,
                };
                d.evaluate(&u, p, need).expect("admissible");
                g.bench_with_input(
                    BenchmarkId::new(format!("{name}/{path}"), ne),
                    &ne,
                    |b, _| b.iter(|| black_box(d.evaluate(black_box(&u), p, need))),
                );
            }
            // As the continuation's corrector assembles: into the storage of the tangent it
            // no longer needs (zeroed, not allocated; DiscreteProblem::evaluate_reusing).
            let need = Need {
                residual: true,
                tangent: true,
            };
            let mut spare = d.evaluate(&u, p, need).expect("admissible").tangent;
            g.bench_with_input(
                BenchmarkId::new(format!("{name}/residual+tangent-reusing"), ne),
                &ne,
                |b, _| {
                    b.iter(|| {
                        let ev = d
                            .evaluate_reusing(black_box(&u), p, need, spare.take())
                            .expect("admissible");
                        black_box(ev.energy);
                        spare = ev.tangent;
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
