//! The strip's tangent (platen column, fundamental state scaled to 0.97 and 1.03 of the first
//! critical state) factored by softbeam's banded LDL^T and by rivrs-sparse's APTP LDL^T
//! (METIS ordering with MC64 matching, its default for saddle-point matrices): negative
//! pivots (the stability index plus one per pressure), residual of a solve, and time.
use faer::sparse::SparseColMat;
use faer::Col;
use rivrs_sparse::symmetric::{AnalyzeOptions, FactorOptions, OrderingStrategy, SparseLDLT};
use softbeam_bifurcation::continuation::fundamental_critical_state;
use softbeam_incremental::strip::StripElement;
use softbeam_incremental::{
    ColumnSupports, Discretisation, Need, Resolution, Scene, StripResolution, Support,
};
use softbeam_model::LawKind;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let s: f64 = a.get(1).and_then(|v| v.parse().ok()).unwrap_or(2.0);
    let nx: usize = a.get(2).and_then(|v| v.parse().ok()).unwrap_or(8);
    let ny: usize = a.get(3).and_then(|v| v.parse().ok()).unwrap_or(8);
    let element = match a.get(4).map(String::as_str) {
        Some("sv") => StripElement::ScottVogelius,
        _ => StripElement::Quadrilateral,
    };
    let ordering = match a.get(5).map(String::as_str) {
        Some("amd") => OrderingStrategy::Amd,
        Some("metis") => OrderingStrategy::Metis,
        _ => OrderingStrategy::MatchOrderMetis,
    };
    let mut scene = Scene::column(
        LawKind::Timoshenko,
        s,
        ColumnSupports::Pinned,
        Resolution {
            elements: nx,
            order: 2,
        },
    );
    (scene.left, scene.right) = (Support::Platen, Support::Platen);
    let res = StripResolution {
        thickness_elements: ny,
        grading: 1.0,
        element,
    };
    let d = Discretisation::plane_strain(&scene, res).expect("strip");
    let np = d.constraint_count();
    let t0 = Instant::now();
    // `ref` as the sixth argument: the unloaded reference state only (no critical search;
    // the inertia is then the constraints' count).
    let reference_only = a.get(6).map(String::as_str) == Some("ref");
    let crit = if reference_only {
        softbeam_bifurcation::continuation::CriticalState {
            mode: 1,
            p: 0.0,
            u: vec![0.0; d.ndof()],
            vector: vec![],
            eigenvalue: 0.0,
            bracket: (0.0, 0.0),
            iterations: 0,
        }
    } else {
        fundamental_critical_state(&d, 1).expect("critical state")
    };
    println!(
        "L/H {s}, {nx} x {ny} {element:?}: n = {}, kd = {}, constraints {np}, p_cr = {:.8}, search {:.2} s",
        d.ndof(),
        d.bandwidth(),
        crit.p,
        t0.elapsed().as_secs_f64()
    );
    let need = Need {
        residual: true,
        tangent: true,
    };
    let scales: &[f64] = if reference_only {
        &[1.0]
    } else {
        &[0.97, 1.03]
    };
    for &scale in scales {
        let u: Vec<f64> = crit.u.iter().map(|x| x * scale).collect();
        let k = d
            .evaluate(&u, crit.p * scale, need)
            .expect("evaluate")
            .tangent
            .expect("tangent");
        let n = k.n();
        let reps = 3;
        let t = Instant::now();
        let mut f = k.ldlt().expect("band ldlt");
        for _ in 1..reps {
            f = k.ldlt().expect("band ldlt");
        }
        let t_band = t.elapsed().as_secs_f64() / reps as f64;
        let neg_band = f.inertia().0;
        let b: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64) - 5.0).collect();
        let x_band = f.solve(&b);
        let res_band = rel_residual(&k.mul_vec(&x_band), &b);

        let sp = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &k.triplets())
            .expect("triplets");
        let t = Instant::now();
        let mut ldlt = SparseLDLT::analyze_with_matrix(
            &sp,
            &AnalyzeOptions {
                ordering: ordering.clone(),
            },
        )
        .expect("analyze");
        let t_an = t.elapsed().as_secs_f64();
        let t = Instant::now();
        for _ in 0..reps {
            ldlt.factor(&sp, &FactorOptions::default()).expect("factor");
        }
        let t_sp = t.elapsed().as_secs_f64() / reps as f64;
        let inertia = ldlt.inertia().expect("inertia");
        let bc = Col::from_fn(n, |i| b[i]);
        let mut stack_buf = faer::dyn_stack::MemBuffer::new(ldlt.solve_scratch(1));
        let xs = ldlt
            .solve(
                &bc,
                faer::dyn_stack::MemStack::new(&mut stack_buf),
                faer::Par::Seq,
            )
            .expect("solve");
        let x_sp: Vec<f64> = (0..n).map(|i| xs[i]).collect();
        let res_sp = rel_residual(&k.mul_vec(&x_sp), &b);
        println!(
            "  state x {scale}: band: negative {neg_band} (index {}), {:.2} ms, residual {res_band:.1e}; sparse: negative {} zero {} (index {}), analyse {:.2} ms, factor {:.2} ms, residual {res_sp:.1e}",
            neg_band as i64 - np as i64,
            t_band * 1e3,
            inertia.negative,
            inertia.zero,
            inertia.negative as i64 - np as i64,
            t_an * 1e3,
            t_sp * 1e3
        );
    }
}

fn rel_residual(kx: &[f64], b: &[f64]) -> f64 {
    let num: f64 = kx
        .iter()
        .zip(b)
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt();
    let den: f64 = b.iter().map(|q| q * q).sum::<f64>().sqrt();
    num / den
}
