//! The spectrum of the strip's linearised buckling pencil, by a dense eigensolver (a check of
//! `linear_buckling`'s module docs, "Constrained problems"): the eigenvalues `mu = 1/p` of
//! `K0^-1 (-KG)` of the platen column, largest modulus and largest real part first, for the
//! full pencil and for the projected one (`KG` without its pressure rows and columns).
//!
//! `cargo run --release -p softbeam-bifurcation --example linear_pencil_spectrum -- L/H ORDER NX NY`
//! (default `2 2 4 16`: the full pencil's leading eigenvalues are a complex pair
//! `0.517 +- 0.151i`, the projected pencil's are real, 1.32, 0.43, 0.29). Dense `O(n^3)`: keep
//! `n` below a few thousand.

use nalgebra::DMatrix;
use softbeam_incremental::newton::norm_inf;
use softbeam_incremental::{Discretisation, Need, Resolution, Scene, StripResolution};
use std::process::ExitCode;

fn main() -> ExitCode {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(d);
    let (s, order) = (num(0, 2.0), num(1, 2.0) as usize);
    let (nx, ny) = (num(2, 4.0) as usize, num(3, 16.0) as usize);
    let scene = Scene::platen_column(
        softbeam_model::LawKind::TimoshenkoExact,
        s,
        Resolution {
            elements: nx,
            order,
        },
    );
    let res = StripResolution {
        thickness_elements: ny,
        ..StripResolution::default()
    };
    let d = match Discretisation::plane_strain(&scene, res) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("linear_pencil_spectrum: {e}");
            return ExitCode::from(2);
        }
    };
    let n = d.ndof();
    let need = Need {
        residual: false,
        tangent: true,
    };
    let tangent = |u: &[f64], p: f64| -> Option<DMatrix<f64>> {
        let k = d.evaluate(u, p, need).ok()?.tangent?.to_dense();
        Some(DMatrix::from_fn(n, n, |i, j| k[(i, j)]))
    };
    let zero = vec![0.0; n];
    let Some(k0) = tangent(&zero, 0.0) else {
        eprintln!("linear_pencil_spectrum: no tangent at the unloaded state");
        return ExitCode::from(1);
    };
    let lu = k0.lu();
    let f_ref = nalgebra::DVector::from_iterator(n, d.load_derivative(&zero).iter().map(|v| -v));
    let Some(u1) = lu.solve(&f_ref) else {
        eprintln!("linear_pencil_spectrum: K0 is singular");
        return ExitCode::from(1);
    };
    let h = 1e-6 / norm_inf(u1.as_slice()).max(1.0);
    let up: Vec<f64> = u1.iter().map(|v| h * v).collect();
    let um: Vec<f64> = u1.iter().map(|v| -h * v).collect();
    let (Some(kp), Some(km)) = (tangent(&up, h), tangent(&um, -h)) else {
        eprintln!("linear_pencil_spectrum: no tangent at the pre-buckling states");
        return ExitCode::from(1);
    };
    let kg = (kp - km) / (2.0 * h);
    let mut multiplier = vec![false; n];
    d.constraint_dofs()
        .into_iter()
        .for_each(|i| multiplier[i] = true);
    println!("Q{order} {nx} x {ny}, L/H {s}: {n} unknowns");
    for projected in [false, true] {
        let g = DMatrix::from_fn(n, n, |i, j| {
            if projected && (multiplier[i] || multiplier[j]) {
                0.0
            } else {
                -kg[(i, j)]
            }
        });
        let Some(t) = lu.solve(&g) else {
            return ExitCode::from(1);
        };
        let mut ev: Vec<(f64, f64)> = t
            .complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect();
        let modulus = |z: &(f64, f64)| z.0.hypot(z.1);
        ev.sort_by(|a, b| modulus(b).total_cmp(&modulus(a)));
        let name = if projected { "projected" } else { "full" };
        println!("{name} pencil, largest modulus:");
        for z in ev.iter().take(8) {
            println!("  {:+.6} {:+.6}i  |mu| {:.6}", z.0, z.1, modulus(z));
        }
        ev.sort_by(|a, b| b.0.total_cmp(&a.0));
        println!("{name} pencil, largest real part:");
        for z in ev.iter().take(4) {
            println!("  {:+.6} {:+.6}i  p = 1/Re = {:.5}", z.0, z.1, 1.0 / z.0);
        }
    }
    ExitCode::SUCCESS
}
