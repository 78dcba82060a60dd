//! Time (and, under callgrind, instructions) of the banded `LDL^T`, its solves (one
//! right-hand side, and two by `solve2_in_place`) and `K x` on the
//! tangent of the pinned Timoshenko column (quadratic elements), issue 13.
//!
//! `cargo run --release -p softbeam-incremental --example band_profile [elements] [reps] [kd]`
//!
//! Under `valgrind --tool=callgrind`, divide the inclusive instructions of `BandMatrix::ldlt`
//! and `BandLdlt::solve_in_place` by `reps` (each is called `reps` times, plus once to warm up).

use softbeam_incremental::{ColumnSupports, Discretisation, Need, Resolution, Scene};
use softbeam_model::LawKind;
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let elements: usize = args.get(1).map_or(Ok(200), |a| a.parse())?;
    let reps: usize = args.get(2).map_or(Ok(2000), |a| a.parse())?;
    let sc = Scene::column(
        LawKind::Timoshenko,
        20.0,
        ColumnSupports::Pinned,
        Resolution { elements, order: 2 },
    );
    let d = Discretisation::new(&sc)?;
    let amp = 0.05 / elements as f64;
    let u: Vec<f64> = (0..d.ndof()).map(|i| amp * (i as f64).sin()).collect();
    let need = Need {
        residual: true,
        tangent: true,
    };
    let k = d.evaluate(&u, 0.01, need)?.tangent.ok_or("no tangent")?;
    // A third argument: a synthetic band of that half-bandwidth and the same size instead
    // (diagonally dominant, so its LDL^T exists), e.g. kd = 139 for the strip's 16 Q2
    // elements across.
    let (k, u) = match args.get(3) {
        Some(a) => {
            let kd: usize = a.parse()?;
            let n = k.n();
            let mut b = softbeam_incremental::band::BandMatrix::zeros(n, kd);
            for j in 0..n {
                for i in j..=(j + kd).min(n - 1) {
                    let v = if i == j {
                        4.0 * kd as f64 + 1.0
                    } else {
                        ((i * 7 + j * 3) as f64).sin()
                    };
                    b.add(i, j, v);
                }
            }
            let u: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            (b, u)
        }
        None => (k, u),
    };
    let (n, kd) = (k.n(), k.kd());
    let f = k.ldlt()?;
    // Minimum over batches of 20 calls: the machine is shared, the minimum filters out
    // preemption.
    let batches = reps.div_ceil(20);
    let mut tf = f64::INFINITY;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..20 {
            black_box(k.ldlt()?);
        }
        tf = tf.min(t.elapsed().as_secs_f64() / 20.0);
    }
    let mut x = u.clone();
    let mut ts = f64::INFINITY;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..20 {
            x.copy_from_slice(&u);
            f.solve_in_place(black_box(&mut x));
        }
        ts = ts.min(t.elapsed().as_secs_f64() / 20.0);
    }
    let (mut xa, mut xb) = (u.clone(), u.clone());
    let mut ts2 = f64::INFINITY;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..20 {
            xa.copy_from_slice(&u);
            xb.copy_from_slice(&u);
            f.solve2_in_place(black_box(&mut xa), black_box(&mut xb));
        }
        ts2 = ts2.min(t.elapsed().as_secs_f64() / 20.0);
    }
    let mut tm = f64::INFINITY;
    for _ in 0..batches {
        let t = Instant::now();
        for _ in 0..20 {
            black_box(k.mul_vec(black_box(&u)));
        }
        tm = tm.min(t.elapsed().as_secs_f64() / 20.0);
    }
    let madd_m = (n * (2 * kd + 1)) as f64;
    let madd_f = (n * kd * (kd + 1) / 2) as f64;
    let madd_s = (2 * n * kd) as f64;
    println!(
        "n {n} kd {kd}: ldlt {:.2} us ({:.2} G madd/s), solve {:.2} us ({:.2} G madd/s), two solves {:.2} us, K x {:.2} us ({:.2} G madd/s), negative pivots {}",
        tf * 1e6,
        madd_f / tf * 1e-9,
        ts * 1e6,
        madd_s / ts * 1e-9,
        ts2 * 1e6,
        tm * 1e6,
        madd_m / tm * 1e-9,
        f.inertia().0
    );
    Ok(())
}
