//! Cost of one Newton step's linear algebra on the global tangent: assembly, banded `LDL^T`
//! (with inertia), and faer's pivoted sparse LU for comparison, for N = 50..5000 quadratic
//! Timoshenko elements (3 dofs per node, half-bandwidth 8).
//!
//! `cargo bench -p softbeam-incremental --bench factorisation`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::sparse::SparseColMat;
use softbeam_incremental::{ColumnSupports, Discretisation, Need, Resolution, Scene};
use softbeam_model::LawKind;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("tangent");
    for ne in [50usize, 200, 1000, 5000] {
        let sc = Scene::column(
            LawKind::Timoshenko,
            20.0,
            ColumnSupports::Pinned,
            Resolution {
                elements: ne,
                order: 2,
            },
        );
        let d = Discretisation::new(&sc).expect("valid scene");
        let amp = 0.05 / ne as f64;
        let u: Vec<f64> = (0..d.ndof()).map(|i| amp * (i as f64).sin()).collect();
        let need = Need {
            residual: true,
            tangent: true,
        };
        let k = d
            .evaluate(&u, 0.01, need)
            .expect("admissible")
            .tangent
            .expect("tangent");
        g.bench_with_input(BenchmarkId::new("assemble", ne), &ne, |b, _| {
            b.iter(|| black_box(d.evaluate(&u, 0.01, need).expect("admissible")))
        });
        g.bench_with_input(BenchmarkId::new("band_ldlt", ne), &ne, |b, _| {
            b.iter(|| black_box(k.ldlt().expect("factor")))
        });
        let f = k.ldlt().expect("factor");
        g.bench_with_input(BenchmarkId::new("band_solve", ne), &ne, |b, _| {
            b.iter(|| black_box(f.solve(&u)))
        });
        let trip = k.triplets();
        g.bench_with_input(BenchmarkId::new("faer_sparse_lu", ne), &ne, |b, _| {
            b.iter(|| {
                let sp = SparseColMat::<usize, f64>::try_new_from_triplets(k.n(), k.n(), &trip)
                    .expect("triplets");
                black_box(sp.sp_lu().expect("lu"))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
