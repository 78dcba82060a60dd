//! Cost of one Newton step's linear algebra on the global tangent: assembly, banded `LDL^T`
//! (with inertia), and faer's pivoted sparse LU for comparison, for N = 50..5000 quadratic
//! Timoshenko elements (3 dofs per node, half-bandwidth 8).
//!
//! `cargo bench -p softbeam-incremental --bench factorisation`
//!
//! The `band_ldlt` and `band_solve` rows report their throughput in multiply-adds per second
//! ("elem/s"): `n kd (kd + 1) / 2` for the factorisation, `2 n kd` for a solve. The
//! `dense_bound` group is the reference rate of this machine: faer's dense matrix product
//! `C = A B` of in-cache 64 x 64 matrices (`64^3` multiply-adds, one thread), and an
//! in-cache length-8 axpy loop (the shape of the band update) for comparison, and the two
//! dependency-chain floors of the band kernels at n = 1200 (`pivot_chain_1200`: one division
//! and one multiply-add per column, what a factorisation cannot beat; `fma_chain_2400`: one
//! multiply-add per row of two sweeps, what a solve cannot beat). `band_solve2` solves two
//! right-hand sides with one factor (`BandLdlt::solve2_in_place`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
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
        let (n, kd) = (k.n() as u64, k.kd() as u64);
        g.throughput(Throughput::Elements(n * kd * (kd + 1) / 2));
        g.bench_with_input(BenchmarkId::new("band_ldlt", ne), &ne, |b, _| {
            b.iter(|| black_box(k.ldlt().expect("factor")))
        });
        let f = k.ldlt().expect("factor");
        g.throughput(Throughput::Elements(2 * n * kd));
        g.bench_with_input(BenchmarkId::new("band_solve", ne), &ne, |b, _| {
            b.iter(|| black_box(f.solve(&u)))
        });
        // Two right-hand sides with one factor (the continuation's K a = -R, K b = R_p).
        g.throughput(Throughput::Elements(4 * n * kd));
        let (mut xa, mut xb) = (u.clone(), u.clone());
        g.bench_with_input(BenchmarkId::new("band_solve2", ne), &ne, |b, _| {
            b.iter(|| {
                xa.copy_from_slice(&u);
                xb.copy_from_slice(&u);
                f.solve2_in_place(&mut xa, &mut xb);
                black_box((&xa, &xb));
            })
        });
        g.throughput(Throughput::Elements(1));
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

/// The dense-kernel reference rate (multiply-adds per second) of this machine.
fn dense_bound(c: &mut Criterion) {
    let mut g = c.benchmark_group("dense_bound");
    let m = 64usize;
    let a = faer::Mat::<f64>::from_fn(m, m, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 - 0.5);
    let bm = faer::Mat::<f64>::from_fn(m, m, |i, j| ((i * 5 + j * 2) % 13) as f64 * 0.1 - 0.6);
    let mut cm = faer::Mat::<f64>::zeros(m, m);
    g.throughput(Throughput::Elements((m * m * m) as u64));
    g.bench_function("faer_matmul_64", |b| {
        b.iter(|| {
            faer::linalg::matmul::matmul(
                cm.as_mut(),
                faer::Accum::Replace,
                a.as_ref(),
                bm.as_ref(),
                1.0,
                faer::Par::Seq,
            );
            black_box(&cm);
        })
    });
    // 512 independent length-8 axpys on an in-cache 4 KiB block, repeated.
    let x: Vec<f64> = (0..8).map(|i| 0.1 * i as f64).collect();
    let mut y = vec![1.0f64; 512 * 8];
    g.throughput(Throughput::Elements(512 * 8));
    g.bench_function("axpy8_in_cache", |b| {
        b.iter(|| {
            for (k, blk) in y.chunks_exact_mut(8).enumerate() {
                let s = 1e-9 * (k & 7) as f64;
                for (yi, xi) in blk.iter_mut().zip(&x) {
                    *yi -= xi * s;
                }
            }
            black_box(&y);
        })
    });
    // The latency floors of the band kernels at n = 1200 (200 quadratic elements), run with
    // AVX2 + FMA as the kernels are (pulp::x86::V3, when the CPU has it). A factorisation
    // cannot beat its pivot chain `D_{j+1} = K - c (c / D_j)` (one division and one
    // multiply-add per column), a solve its two substitution chains (one multiply-add per
    // row and sweep). Throughput is in chain steps per second.
    let n = 1200usize;
    let cs: Vec<f64> = (0..n).map(|i| 0.3 + 1e-3 * (i % 7) as f64).collect();
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("pivot_chain_1200", |b| {
        b.iter(|| black_box(with_fma(|| pivot_chain(black_box(&cs)))))
    });
    g.throughput(Throughput::Elements(2 * n as u64));
    g.bench_function("fma_chain_2400", |b| {
        b.iter(|| black_box(with_fma(|| fma_chain(black_box(&cs)))))
    });
    g.finish();
}

/// `d <- 4 - c (c / d)` over `c`: the factorisation's pivot chain.
#[inline(always)]
fn pivot_chain(cs: &[f64]) -> f64 {
    let mut d = 4.0f64;
    for c in cs {
        d = (-c).mul_add(c / d, 4.0);
    }
    d
}

/// `x <- b - l x`, twice over `c` (a forward and a backward sweep): a solve's chains.
#[inline(always)]
fn fma_chain(cs: &[f64]) -> f64 {
    let mut x = 1.0f64;
    for c in cs.iter().chain(cs.iter().rev()) {
        x = (-c).mul_add(x, 1.0);
    }
    x
}

/// Runs `f` compiled for AVX2 + FMA when the CPU has them (as the band kernels are).
#[inline(always)]
fn with_fma<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return simd.vectorize(f);
    }
    f()
}

criterion_group!(benches, bench, dense_bound);
criterion_main!(benches);
