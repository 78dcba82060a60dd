//! Tests of the strip discretisation against independent results: finite differences,
//! the exact homogeneous stretch, the slab's closed-form critical loads (theory Sec. 9,
//! `softbeam_model::slab`) and Rivlin's pure bending (`softbeam_model::analytic::rivlin`).

use super::*;
use crate::linsolve::Factor;

const ALL: Need = Need {
    residual: true,
    tangent: true,
};

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Central-difference check of residual vs energy and tangent vs residual at `(u, p)`:
/// returns the largest discrepancies relative to the largest analytic entry.
fn fd_check(d: &StripDiscretisation, u: &[f64], p: f64, h: f64) -> (f64, f64) {
    let ev = d.evaluate(u, p, ALL).expect("admissible");
    let k = ev.tangent.as_ref().expect("tangent");
    let rmax = max_abs(&ev.residual).max(1e-300);
    let kmax = k.max_abs();
    let (mut er, mut ek) = (0.0f64, 0.0f64);
    for j in 0..u.len() {
        let mut up = u.to_vec();
        up[j] += h;
        let mut um = u.to_vec();
        um[j] -= h;
        let ep = d.evaluate(&up, p, ALL).expect("admissible");
        let em = d.evaluate(&um, p, ALL).expect("admissible");
        er = er.max(((ep.energy - em.energy) / (2.0 * h) - ev.residual[j]).abs() / rmax);
        for i in 0..u.len() {
            let fdk = (ep.residual[i] - em.residual[i]) / (2.0 * h);
            ek = ek.max((fdk - k.get(i, j)).abs() / kmax);
        }
    }
    (er, ek)
}

/// A smooth non-trivial state: bending-like displacement plus a varying pressure.
fn wavy(d: &StripDiscretisation, amp: f64) -> Vec<f64> {
    let s = d.slenderness();
    let mut u = d.interpolate(
        |x, y| {
            [
                amp * (0.3 * x * x - 0.7 * s * y * (2.0 * x).sin()),
                amp * (0.5 * x * x + 0.2 * (3.0 * x).cos() * s * y),
            ]
        },
        |x, y| 1.0 + 0.3 * x - 0.4 * s * y,
    );
    // Break any symmetry the interpolation might keep.
    for (i, v) in u.iter_mut().enumerate() {
        *v += amp * 1e-2 * ((i as f64) * 0.7).sin();
    }
    u
}

#[test]
fn residual_and_tangent_match_finite_differences() {
    // h = 1e-6 on O(1) states: truncation O(h^2) ~ 1e-12, round-off ~ eps |Pi| / h ~ 1e-10
    // relative; 1e-7 leaves two orders of margin and catches any wrong term (O(1) errors).
    let mut cant = StripConfig::new(4.0, FaceSupport::Bonded, FaceSupport::Free, 3, 2);
    cant.grading = 3.0;
    cant.loads = vec![
        (
            StripLoad::EndForce {
                end: End::Right,
                force: [0.1, -0.2],
            },
            false,
        ),
        (
            StripLoad::EndCouple {
                end: End::Right,
                couple: 0.05,
            },
            true,
        ),
        (StripLoad::UpperFace { q: [0.01, -0.03] }, false),
        (StripLoad::Body { q: [0.0, -0.02] }, true),
    ];
    let mut pinned = StripConfig::new(3.0, FaceSupport::MidpointPinned, FaceSupport::Platen, 2, 2);
    pinned.loads = vec![(
        StripLoad::EndForce {
            end: End::Right,
            force: [-1.0, 0.0],
        },
        false,
    )];
    let platen = StripConfig::platen_column(2.0, 2, 2);
    let rotated = StripConfig::new(1.0, FaceSupport::Platen, FaceSupport::Platen, 2, 2);
    // Every element degree: Q2 / P1, Q3 / P2, Q4 / P3.
    let mut cases = Vec::new();
    for order in 2..=element::MAX_ORDER {
        let k = |c: &StripConfig| StripConfig { order, ..c.clone() };
        cases.push((StripDiscretisation::new(&k(&cant)).unwrap(), 0.7));
        cases.push((StripDiscretisation::new(&k(&platen)).unwrap(), 0.3));
        cases.push((StripDiscretisation::new(&k(&pinned)).unwrap(), 0.2));
        // The reference state's face nodes sit rotated by the platen angle, so the angles
        // shrink with the node spacing (at 0.3 rad the Q4 face nodes would overtake their
        // neighbours: an inverted element).
        let a = 2.0 / order as f64;
        cases.push((
            StripDiscretisation::with_platen_angles(&k(&rotated), [-0.2 * a, 0.3 * a]).unwrap(),
            0.0,
        ));
    }
    // The Scott-Vogelius macro element on the same problems (its inner nodes and six
    // triangles' pressures; body and face loads on its own weights).
    let sv = |c: &StripConfig| StripConfig {
        element: StripElement::ScottVogelius,
        ..c.clone()
    };
    cases.push((StripDiscretisation::new(&sv(&cant)).unwrap(), 0.7));
    cases.push((StripDiscretisation::new(&sv(&platen)).unwrap(), 0.3));
    cases.push((StripDiscretisation::new(&sv(&pinned)).unwrap(), 0.2));
    cases.push((
        StripDiscretisation::with_platen_angles(&sv(&rotated), [-0.05, 0.075]).unwrap(),
        0.0,
    ));
    for (i, (d, p)) in cases.iter().enumerate() {
        let u = wavy(d, 0.05);
        let (er, ek) = fd_check(d, &u, *p, 1e-6);
        assert!(
            er < 1e-7 && ek < 1e-7,
            "case {i}: residual {er:e}, tangent {ek:e}"
        );
        // The load derivative is -f_ref exactly (dead loads): compare with R(p + 1) - R(p).
        let r0 = d.evaluate(&u, *p, ALL).unwrap().residual;
        let r1 = d.evaluate(&u, p + 1.0, ALL).unwrap().residual;
        let dl = d.load_derivative(&u);
        for j in 0..u.len() {
            assert!(
                (r1[j] - r0[j] - dl[j]).abs() <= 1e-12 * (1.0 + max_abs(&r0)),
                "case {i}"
            );
        }
    }
}

/// Newton on `R(u, p) = 0` from `u` (test helper; the crate's solver takes a beam
/// discretisation). Converged when `||R||_inf <= tol`; a step that inverts an element is halved.
fn newton(d: &StripDiscretisation, mut u: Vec<f64>, p: f64, tol: f64) -> Result<Vec<f64>, String> {
    for _ in 0..40 {
        let ev = d.evaluate(&u, p, ALL).map_err(|e| e.to_string())?;
        if max_abs(&ev.residual) <= tol {
            return Ok(u);
        }
        let f = Factor::new(ev.tangent.as_ref().expect("tangent")).map_err(|e| e.to_string())?;
        let neg: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
        let du = f.solve(&neg).map_err(|e| e.to_string())?;
        let mut alpha = 1.0;
        loop {
            let trial: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + alpha * b).collect();
            if d.evaluate(
                &trial,
                p,
                Need {
                    residual: false,
                    tangent: false,
                },
            )
            .is_ok()
            {
                u = trial;
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-6 {
                return Err("line search: every step inverts an element".into());
            }
        }
    }
    Err("Newton did not converge in 40 iterations".into())
}

/// The exact homogeneous state `x = (a X, Y / a)`, pressure `1 / a^2` (traction-free lateral
/// faces), of a platen column.
fn homogeneous(d: &StripDiscretisation, a: f64) -> Vec<f64> {
    d.interpolate(
        |x, y| [(a - 1.0) * x, (1.0 / a - 1.0) * y],
        |_, _| 1.0 / (a * a),
    )
}

/// Negative pivots of the banded `LDL^T` of the tangent at `(u, p)` and its pivot growth.
fn pivots(d: &StripDiscretisation, u: &[f64], p: f64) -> (usize, f64) {
    let k = d.evaluate(u, p, ALL).unwrap().tangent.unwrap();
    let f = k.ldlt().expect("factorable");
    (f.inertia().0, f.pivot_growth())
}

#[test]
fn homogeneous_compression_and_tension_are_exact() {
    // P / (mu B H) = a^-3 - a (compression positive), theory Sec. 14. The discrete state is
    // exact (Qk contains the linear field, P(k-1) the constant pressure), so the residual is
    // at round-off: entries are sums of O(10) terms of size <= s |P| h ~ 1, hence 1e-13.
    let sv = StripElement::ScottVogelius;
    let q = StripElement::Quadrilateral;
    for (s, order, element) in [
        (0.5, 2, q),
        (3.0, 2, q),
        (3.0, 3, q),
        (0.5, 4, q),
        (3.0, 4, q),
        (0.5, 2, sv),
        (3.0, 2, sv),
    ] {
        let c = StripConfig {
            order,
            element,
            ..StripConfig::platen_column(s, 3, 2)
        };
        let d = StripDiscretisation::new(&c).unwrap();
        // The zero vector is the stress-free reference: R(0, 0) = 0 exactly.
        let r0 = d.evaluate(&vec![0.0; d.ndof()], 0.0, ALL).unwrap().residual;
        assert_eq!(max_abs(&r0), 0.0);
        for a in [0.6f64, 0.8, 0.95, 1.05, 1.3, 2.0] {
            let p = a.powi(-3) - a;
            let u = homogeneous(&d, a);
            let r = d.evaluate(&u, p, ALL).unwrap().residual;
            assert!(max_abs(&r) < 1e-13, "s {s} a {a}: |R| = {:e}", max_abs(&r));
            // Newton from the reference state lands on it (stable states only: tension and
            // mild compression, below the first critical strain of the slab).
            if a > 0.9 {
                let un = newton(&d, vec![0.0; d.ndof()], p, 1e-13).unwrap();
                // Newton stops at |R| <= 1e-13; the state error is that times |K^-1|, which
                // the Scott-Vogelius element's small triangles make about 20 times larger
                // (measured 1.7e-12 in tip_x at s 0.5): 1e-11 there, as the state; the
                // quadrilaterals keep 1e-12.
                let tol = if element == sv { 1e-11 } else { 1e-12 };
                let m = d.measures(&un);
                assert!(
                    (1.0 + m.tip_x - a).abs() < tol,
                    "s {s} a {a}: tip_x {}",
                    m.tip_x
                );
                assert!(m.end_shortening - (1.0 - a) < tol && m.tip_y.abs() < tol);
                let err = un
                    .iter()
                    .zip(&u)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(err < 1e-11, "s {s} a {a}: state error {err:e}");
                // Stable: the only negative pivots are the n_p owed to the multiplier.
                let (neg, growth) = pivots(&d, &un, p);
                assert_eq!(neg, d.constraint_count(), "s {s} a {a}");
                assert!(growth < 1e8, "pivot growth {growth:e}");
            }
        }
    }
}

/// The eigenvalue of smallest magnitude of the constrained second variation
/// (`K x + B^T y = lambda x`, `B x = 0`, identity metric on the non-pressure dofs) at `(u, p)`,
/// by inverse iteration with the factored saddle-point tangent: `[x; 0] -> [S x; .]`,
/// `S = Z (Z^T K Z)^-1 Z^T`. Returns `(lambda, stability index)`.
fn constrained_eigen(d: &StripDiscretisation, u: &[f64], p: f64) -> (f64, usize) {
    let k = d.evaluate(u, p, ALL).unwrap().tangent.unwrap();
    let f = Factor::new(&k).expect("factorable");
    let index = f.negative_eigenvalues().expect("LDL^T inertia") - d.constraint_count();
    let mut is_p = vec![false; d.ndof()];
    for pd in d.pressure_dofs() {
        for &g in pd {
            is_p[g] = true;
        }
    }
    let mut x: Vec<f64> = (0..d.ndof())
        .map(|i| {
            if is_p[i] {
                0.0
            } else {
                ((i as f64) * 1.37).sin() + 0.1
            }
        })
        .collect();
    let mut lambda = 0.0;
    for it in 0..200 {
        let mut y = f.solve(&x).expect("solve");
        for (v, &pp) in y.iter_mut().zip(&is_p) {
            if pp {
                *v = 0.0;
            }
        }
        let xx: f64 = x.iter().map(|v| v * v).sum();
        let xy: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        let new = xx / xy;
        let yn = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        x = y.iter().map(|v| v / yn).collect();
        if it > 2 && (new - lambda).abs() <= 1e-14 * new.abs() {
            return (new, index);
        }
        lambda = new;
    }
    (lambda, index)
}

/// Illinois (modified regula falsi) root of `f` on a sign-changing bracket, to `tol` in `x`.
fn illinois(mut f: impl FnMut(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let (mut fa, mut fb) = (f(a), f(b));
    assert!(
        fa * fb <= 0.0,
        "no sign change on [{a}, {b}]: {fa:e}, {fb:e}"
    );
    let mut side = 0;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = f(c);
        if fc == 0.0 || (b - a).abs() <= tol {
            return c;
        }
        if fc * fb < 0.0 {
            a = b;
            fa = fb;
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() <= tol {
            return b;
        }
    }
    b
}

/// Critical strain `1 - a` of the platen column near the slab's mode-`n` value `e_slab`:
/// the stability index along the exact fundamental path must rise by exactly one across
/// `[e_slab (1 - delta), e_slab (1 + delta)]` (so a discrete critical point lies within
/// `delta` of the closed form, else the test fails), then the constrained eigenvalue's zero
/// is located (Illinois, to 1e-14 relative).
fn platen_critical(d: &StripDiscretisation, e_slab: f64, delta: f64) -> f64 {
    let at = |e: f64| {
        let a = 1.0 - e;
        let p = (1.0 - a.powi(4)) / a.powi(3);
        constrained_eigen(d, &homogeneous(d, a), p)
    };
    let (lo, hi) = (e_slab * (1.0 - delta), e_slab * (1.0 + delta));
    let (l0, i0) = at(lo);
    let (l1, i1) = at(hi);
    assert!(
        i1 == i0 + 1,
        "index does not rise across the slab value: {i0} -> {i1} ({l0:e}, {l1:e})"
    );
    illinois(|e| at(e).0, lo, hi, 1e-14 * e_slab)
}

fn slab(s: f64, n: u32) -> f64 {
    softbeam_model::slab::slab_critical(softbeam_model::Support::Pinned, s, n)
        .unwrap()
        .strain
}

fn load_of(e: f64) -> f64 {
    let a = 1.0 - e;
    e * (1.0 + a) * (1.0 + a * a) / (a * a * a)
}

/// All critical strains of the platen column's fundamental path in `(0, e_max)`: the index
/// is scanned on `m` points, each rise bracketed and its constrained-eigenvalue zero located.
fn platen_criticals(d: &StripDiscretisation, e_max: f64, m: usize) -> Vec<(f64, usize)> {
    let at = |e: f64| {
        let a = 1.0 - e;
        let p = (1.0 - a.powi(4)) / a.powi(3);
        constrained_eigen(d, &homogeneous(d, a), p)
    };
    let mut out = Vec::new();
    let mut prev = (1e-6, at(1e-6).1);
    for i in 1..=m {
        let e = e_max * i as f64 / m as f64;
        let idx = at(e).1;
        if idx != prev.1 {
            let (mut lo, mut hi) = (prev.0, e);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if at(mid).1 == prev.1 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let root = if at(lo).0 * at(hi).0 <= 0.0 {
                illinois(|x| at(x).0, lo, hi, 1e-15)
            } else {
                0.5 * (lo + hi)
            };
            out.push((root, idx));
        }
        prev = (e, idx);
    }
    out
}

/// Relative error of the platen column's discrete critical load against the slab (theory
/// Sec. 9) for mode `n` on the mesh `hx = hy = H / m` (`nx = m s`, `ny = m`).
fn slab_load_error(s: f64, n: u32, m: usize, delta: f64) -> f64 {
    let nx = (m as f64 * s).round() as usize;
    let d = StripDiscretisation::new(&StripConfig::platen_column(s, nx, m)).unwrap();
    let es = slab(s, n);
    let e = platen_critical(&d, es, delta);
    (load_of(e) - load_of(es)) / load_of(es)
}

#[test]
fn platen_column_critical_loads_match_the_slab() {
    // L/H = 10, modes 1-3 on the mesh H/4 (40 x 4 elements): the index must rise by one within
    // 1 % of each closed-form strain, and the located critical load must match the slab to
    // 1e-3 (measured errors at H/4 are ~1e-5..1e-4; the O(h^4) convergence to much smaller
    // errors is the ignored test below).
    let s = 10.0;
    let d = StripDiscretisation::new(&StripConfig::platen_column(s, 40, 4)).unwrap();
    for n in 1..=3u32 {
        let es = slab(s, n);
        let e = platen_critical(&d, es, 1e-2);
        let rel = (load_of(e) - load_of(es)) / load_of(es);
        println!("L/H {s} mode {n}: strain {e:.10} slab {es:.10} load error {rel:.3e}");
        assert!(rel.abs() < 1e-3, "mode {n}: {rel:e}");
    }
    // Below the first critical strain the state is stable: index 0.
    let a = 1.0 - 0.5 * slab(s, 1);
    let (_, index) = constrained_eigen(&d, &homogeneous(&d, a), a.powi(-3) - a);
    assert_eq!(index, 0);
}

/// `cargo test --release -p softbeam-incremental --lib strip::tests::slab_convergence -- --ignored --nocapture`
/// (several minutes: meshes up to H/16).
#[test]
#[ignore = "minutes: meshes up to H/16 for L/H = 2..20"]
fn slab_convergence_table() {
    // Errors of the critical load against the slab on hx = hy = H/m, m = 4, 8, 16, and the
    // observed orders. Q2/P1-disc eigenvalues: O(h^4) expected asymptotically (refining
    // across alone at L/H = 5, mode 1 gives 9.8e-4, 5.6e-5, 3.8e-6 for ny = 2, 4, 8: orders
    // 4.1, 3.9); the axial and thickness errors have opposite signs on coarse meshes, so the
    // order is only meaningful once both are small. Asserted: the error falls by more than
    // 2^3 from H/8 to H/16.
    //
    // Measured (release, 2026-12-15): L/H 2 mode 1: -1.57e-4, +2.44e-5, +2.80e-6 (order
    // 3.12); L/H 3 mode 1: +1.32e-4, +1.28e-5, +9.51e-7 (3.76); L/H 5 mode 1: +4.57e-5,
    // +3.78e-6, +2.66e-7 (3.83); mode 2: +1.63e-4, +2.02e-5, +1.60e-6 (3.66); L/H 10 mode 1:
    // +1.09e-5, +8.61e-7, +5.97e-8 (3.85).
    //
    // Slab strains above 0.21 (L/H = 2 modes 2-3, L/H = 3 modes 2-3, L/H = 5 mode 3) are
    // skipped: there the element has mesh-independent spurious element-scale instabilities
    // (index rises near strain 0.236 on square elements, earlier on elongated ones), so the
    // index no longer isolates the slab mode.
    for s in [2.0, 3.0, 5.0, 10.0, 20.0] {
        for n in 1..=3u32 {
            if slab(s, n) > 0.21 {
                println!("L/H {s:>4} mode {n}: skipped (strain {:.3} beyond the spurious-mode threshold)", slab(s, n));
                continue;
            }
            let e: Vec<f64> = [4usize, 8, 16]
                .iter()
                .map(|&m| slab_load_error(s, n, m, 0.02))
                .collect();
            let o = (e[1] / e[2]).abs().log2();
            println!(
                "L/H {s:>4} mode {n}: H/4 {:+.3e}  H/8 {:+.3e}  H/16 {:+.3e}  order(8->16) {o:.2}",
                e[0], e[1], e[2]
            );
            assert!(o > 3.0, "L/H {s} mode {n}: order {o}");
        }
    }
}

#[test]
#[ignore = "exploration: anisotropic refinement"]
fn explore_slab_anisotropic() {
    // L/H = 5, mode 1 (strain 0.033, far from the element-scale spurious instabilities near
    // 0.2): refine across at fixed nx, then along at fixed ny.
    let s = 5.0;
    let es = slab(s, 1);
    for (nx, ny) in [
        (40usize, 2usize),
        (40, 4),
        (40, 8),
        (40, 16),
        (10, 8),
        (20, 8),
    ] {
        let d = StripDiscretisation::new(&StripConfig::platen_column(s, nx, ny)).unwrap();
        let e = platen_critical(&d, es, 0.01);
        println!(
            "nx {nx} ny {ny}: rel load error {:.4e}",
            (load_of(e) - load_of(es)) / load_of(es)
        );
    }
}

#[test]
#[ignore = "exploration of the resolution"]
fn explore_slab_resolution() {
    for s in [2.0, 5.0, 20.0] {
        let es: Vec<f64> = (1..=3).map(|n| slab(s, n)).collect();
        println!("s {s}: slab {es:?}");
        for (nx, ny) in [(4, 2), (8, 2), (8, 4), (16, 4), (32, 4), (16, 8)] {
            let nxs = (nx as f64 * s / 2.0).ceil() as usize;
            let d = StripDiscretisation::new(&StripConfig::platen_column(s, nxs, ny)).unwrap();
            let found = platen_criticals(&d, es[2] * 1.2, 60);
            let errs: Vec<String> = found
                .iter()
                .map(|(e, i)| {
                    let best = es
                        .iter()
                        .map(|x| (load_of(*e) - load_of(*x)) / load_of(*x))
                        .fold(
                            f64::INFINITY,
                            |m: f64, v| if v.abs() < m.abs() { v } else { m },
                        );
                    format!("({e:.9}, idx {i}, {best:.2e})")
                })
                .collect();
            println!("  nx {nxs} ny {ny}: {}", errs.join(" "));
        }
    }
}

/// Moment `M / (mu B H^2)` of a block bent by platens rotated to `-theta/2`, `theta/2` (no
/// force), on an `nx x ny` mesh: `M = s dPi*/dtheta` (`Pi*` the equilibrium energy in
/// `mu B H L`, `theta = kappa L`), by the envelope theorem `dPi*/dtheta = dPi/dtheta` at fixed
/// dofs, taken by central differences (h = 1e-5: truncation ~1e-10, round-off ~1e-11
/// relative). The path is followed in rotation increments small enough that the platens'
/// first move does not invert the face elements (`steps > 2 theta nx / s`), by Newton.
fn bending_moment(s: f64, nx: usize, ny: usize, kappa_h: f64) -> f64 {
    let c = StripConfig::new(s, FaceSupport::Platen, FaceSupport::Platen, nx, ny);
    let theta = kappa_h * s;
    let disc = |t: f64| StripDiscretisation::with_platen_angles(&c, [-t / 2.0, t / 2.0]).unwrap();
    let d0 = disc(0.0);
    let mut u = d0.interpolate(|_, _| [0.0, 0.0], |_, _| 1.0);
    let steps = ((2.0 * theta * nx as f64 / s).ceil() as usize).max(4);
    for j in 1..=steps {
        let d = disc(theta * j as f64 / steps as f64);
        u = newton(&d, u, 0.0, 1e-12).unwrap();
    }
    let h = 1e-5;
    let none = Need {
        residual: false,
        tangent: false,
    };
    let ep = disc(theta + h).evaluate(&u, 0.0, none).unwrap().energy;
    let em = disc(theta - h).evaluate(&u, 0.0, none).unwrap().energy;
    s * (ep - em) / (2.0 * h)
}

#[test]
#[ignore = "exploration of the bending resolution"]
fn explore_bending_resolution() {
    for kh in [0.1, 0.5] {
        let exact = softbeam_model::analytic::rivlin(kh).unwrap().moment;
        for (nx, ny) in [(2, 2), (4, 4), (8, 8)] {
            let m = bending_moment(1.0, nx, ny, kh);
            println!(
                "kH {kh} mesh {nx}x{ny}: M {m:.12} Rivlin {exact:.12} rel {:.3e}",
                (m - exact) / exact
            );
        }
    }
}

fn check_rivlin(kh: f64, nx: usize, ny: usize) {
    let exact = softbeam_model::analytic::rivlin(kh).unwrap().moment;
    let m = bending_moment(1.0, nx, ny, kh);
    let rel = (m - exact) / exact;
    println!("kappa H {kh} on {nx} x {ny}: M {m:.10}, Rivlin {exact:.10}, relative {rel:.2e}");
    assert!(rel.abs() < 1e-6, "kappa H {kh}: {rel:e}");
}

#[test]
fn pure_bending_by_rotated_platens_gives_rivlins_moment() {
    // Rivlin's exact solution (model::analytic::rivlin, theory Sec. 11.3) of a square block
    // (L = H) bent by frictionless platens. The arcs are not polynomial, so the discrete
    // moment converges at O(h^4) (measured -7.5e-5, -4.8e-6, -3.0e-7 on 2x2, 4x4, 8x8 at
    // kappa H = 0.1: orders 3.98, 4.00); the meshes below are within 1e-6.
    check_rivlin(0.1, 8, 8);
    check_rivlin(0.25, 12, 12);
}

/// `cargo test -p softbeam-incremental --lib strip::tests::pure_bending_large -- --ignored`
#[test]
#[ignore = "about 2 minutes: 16 x 24 mesh, 16 rotation steps"]
fn pure_bending_large_curvature() {
    // kappa H = 0.5: the thickness error dominates (32 x 16 gave -1.03e-6, 8 x 8 -1.5e-5;
    // 16 x 24 measured -1.66e-7, 175 s in the test profile on a loaded 2-core machine).
    check_rivlin(0.5, 16, 24);
}

#[test]
fn bad_descriptions_are_typed_errors_naming_the_field() {
    let ok = StripConfig::platen_column(5.0, 4, 2);
    let field = |c: &StripConfig| match StripDiscretisation::new(c) {
        Err(StripError::OutOfRange { name, .. }) => name,
        other => panic!("expected OutOfRange, got {other:?}"),
    };
    let mut c = ok.clone();
    c.slenderness = f64::NAN;
    assert_eq!(field(&c), "slenderness");
    c.slenderness = 1e5;
    assert_eq!(field(&c), "slenderness");
    // The strip's range ends at L/H = 500 (SLENDERNESS_RANGE: beyond it the tangent loses the
    // bending stiffness to round-off); 500 itself is a strip.
    c.slenderness = 501.0;
    assert_eq!(field(&c), "slenderness");
    assert!(StripDiscretisation::new(&StripConfig::platen_column(500.0, 4, 2)).is_ok());
    let mut c = ok.clone();
    c.nx = 0;
    assert_eq!(field(&c), "nx (elements along)");
    let mut c = ok.clone();
    c.ny = MAX_ACROSS + 1;
    assert_eq!(field(&c), "ny (thickness elements)");
    for order in [0, 1, 5] {
        let mut c = ok.clone();
        c.order = order;
        assert_eq!(field(&c), "order");
    }
    // Order 3 with an odd number of thickness elements has no midline node row.
    let mut c = ok.clone();
    c.order = 3;
    c.ny = 3;
    assert_eq!(field(&c), "ny (thickness elements)");
    c.ny = 2;
    assert!(StripDiscretisation::new(&c).is_ok());
    let mut c = ok.clone();
    c.grading = 0.5;
    assert_eq!(field(&c), "grading");
    let mut c = ok.clone();
    c.loads[0].0 = StripLoad::EndForce {
        end: End::Right,
        force: [f64::INFINITY, 0.0],
    };
    assert_eq!(field(&c), "end force");
    // A transverse force on a platen, a couple on a bonded face.
    let mut c = ok.clone();
    c.loads[0].0 = StripLoad::EndForce {
        end: End::Right,
        force: [-1.0, 0.1],
    };
    assert!(matches!(
        StripDiscretisation::new(&c),
        Err(StripError::UnsupportedLoad {
            support: FaceSupport::Platen,
            ..
        })
    ));
    let mut c = StripConfig::new(5.0, FaceSupport::Bonded, FaceSupport::Bonded, 4, 2);
    c.loads.push((
        StripLoad::EndCouple {
            end: End::Right,
            couple: 1.0,
        },
        false,
    ));
    assert!(matches!(
        StripDiscretisation::new(&c),
        Err(StripError::UnsupportedLoad {
            support: FaceSupport::Bonded,
            ..
        })
    ));
    // Rigid-body motions left free.
    for (l, r) in [
        (FaceSupport::Free, FaceSupport::Free),
        (FaceSupport::MidpointPinned, FaceSupport::Free),
    ] {
        assert!(matches!(
            StripDiscretisation::new(&StripConfig::new(5.0, l, r, 4, 2)),
            Err(StripError::Mechanism { .. })
        ));
    }
    let mut c = StripConfig::new(5.0, FaceSupport::Free, FaceSupport::Platen, 4, 2);
    c.loads = ok.loads.clone();
    assert!(matches!(
        StripDiscretisation::new(&c),
        Err(StripError::Mechanism { .. })
    ));
    // Messages name the field and the range.
    let mut c = ok.clone();
    c.ny = 0;
    let msg = StripDiscretisation::new(&c).unwrap_err().to_string();
    assert!(msg.contains("ny") && msg.contains("[1, 512]"), "{msg}");
}

#[test]
fn an_inverted_element_is_a_law_limit_not_a_nan() {
    let d = StripDiscretisation::new(&StripConfig::platen_column(2.0, 2, 2)).unwrap();
    // x = (-X, Y): det F = -1 everywhere.
    let u = d.interpolate(|x, _| [-2.0 * x, 0.0], |_, _| 1.0);
    let e = d.evaluate(&u, 0.0, ALL).unwrap_err();
    assert!(matches!(e.limit, LawLimit::InvertedElement { det } if (det + 1.0).abs() < 1e-12));
    let ok = homogeneous(&d, 0.9);
    assert!(d.evaluate(&ok, 0.9f64.powi(-3) - 0.9, ALL).is_ok());
}

/// The bonded cantilever `L/H = 20` under a uniform dead shear traction on the free face,
/// `F L^2 / EI = 10`, followed in `steps` load steps by Newton: returns the measures.
fn cantilever(
    s: f64,
    nx: usize,
    ny: usize,
    grading: f64,
    load_ei: f64,
    steps: usize,
) -> StripMeasures {
    cantilever_of(
        StripElement::Quadrilateral,
        s,
        nx,
        ny,
        grading,
        load_ei,
        steps,
    )
}

fn cantilever_of(
    element: StripElement,
    s: f64,
    nx: usize,
    ny: usize,
    grading: f64,
    load_ei: f64,
    steps: usize,
) -> StripMeasures {
    let mut c = StripConfig::new(s, FaceSupport::Bonded, FaceSupport::Free, nx, ny);
    c.grading = grading;
    c.element = element;
    c.loads.push((
        StripLoad::EndForce {
            end: End::Right,
            force: [0.0, -1.0],
        },
        false,
    ));
    let d = StripDiscretisation::new(&c).unwrap();
    let p_max = load_ei / (3.0 * s * s);
    let mut u = d.interpolate(|_, _| [0.0, 0.0], |_, _| 0.0);
    for j in 1..=steps {
        u = newton(&d, u, p_max * j as f64 / steps as f64, 1e-11).unwrap();
    }
    d.measures(&u)
}

#[test]
#[ignore = "exploration: cantilever against docs/theory.md's NGSolve values"]
fn explore_cantilever() {
    // Spec Sec. 14 (an independent NGSolve Scott-Vogelius computation): u/L = -0.554878,
    // v/L = -0.814137, end-face rotation -1.430745 rad.
    for (nx, ny, g) in [(40usize, 2usize, 1.0), (80, 4, 1.0), (80, 4, 8.0)] {
        let m = cantilever(20.0, nx, ny, g, 10.0, 20);
        println!(
            "{nx} x {ny} grading {g}: u/L {:.6} v/L {:.6} rot {:.6} (ref -0.554878 -0.814137 -1.430745)",
            m.tip_x, m.tip_y, m.tip_rotation
        );
    }
}

#[test]
fn bonded_cantilever_matches_the_independent_ngsolve_result() {
    // Spec Sec. 14: an independent NGSolve computation (Scott-Vogelius P3/P2-disc, nested
    // meshes agreeing to 4e-6) of the bonded cantilever L/H = 20 under a uniform dead shear
    // traction on the free face, F L^2/EI = 10: u/L = -0.554878, v/L = -0.814137, end-face
    // rotation -1.430745. Here 80 x 4 elements graded 8:1 towards the bonded face (measured
    // differences 3.6e-5, 4.2e-5, 2.7e-5; uniform 40 x 2 and 80 x 4 give 4e-4 and 1.7e-4, so
    // the mesh converges towards the reference); 1e-4 absolute allows for the singular
    // bonded corners.
    let m = cantilever(20.0, 80, 4, 8.0, 10.0, 20);
    for (got, want, name) in [
        (m.tip_x, -0.554878, "u/L"),
        (m.tip_y, -0.814137, "v/L"),
        (m.tip_rotation, -1.430745, "rotation"),
    ] {
        assert!((got - want).abs() < 1e-4, "{name}: {got} vs {want}");
    }
}

#[test]
#[ignore = "exploration: stability index along the cantilever path"]
fn explore_cantilever_index() {
    let s = 20.0;
    let mut c = StripConfig::new(s, FaceSupport::Bonded, FaceSupport::Free, 80, 4);
    c.grading = 8.0;
    c.loads.push((
        StripLoad::EndForce {
            end: End::Right,
            force: [0.0, -1.0],
        },
        false,
    ));
    let d = StripDiscretisation::new(&c).unwrap();
    let p_max = 10.0 / (3.0 * s * s);
    let mut u = vec![0.0; d.ndof()];
    for j in 1..=20 {
        let p = p_max * j as f64 / 20.0;
        u = newton(&d, u, p, 1e-11).unwrap();
        let (neg, growth) = pivots(&d, &u, p);
        println!(
            "F L^2/EI {:.1}: index {} (neg pivots {neg}, n_p {}), pivot growth {growth:.2e}",
            10.0 * j as f64 / 20.0,
            neg as i64 - d.constraint_count() as i64,
            d.constraint_count()
        );
    }
}

#[test]
#[ignore = "exploration: smallest principal stretch along bonded cantilever paths"]
fn explore_cantilever_min_stretch() {
    for (s, nx, ny) in [(5.0, 20, 4), (5.0, 40, 8), (10.0, 80, 8)] {
        let mut c = StripConfig::new(s, FaceSupport::Bonded, FaceSupport::Free, nx, ny);
        c.grading = 8.0;
        c.loads.push((
            StripLoad::EndForce {
                end: End::Right,
                force: [0.0, -1.0],
            },
            false,
        ));
        let d = StripDiscretisation::new(&c).unwrap();
        let mut u = vec![0.0; d.ndof()];
        for j in 1..=100 {
            let load_ei = 0.1 * j as f64;
            match newton(&d, u.clone(), load_ei / (3.0 * s * s), 1e-10) {
                Ok(v) => u = v,
                Err(e) => {
                    println!("L/H {s} {nx}x{ny}: Newton fails at F L^2/EI {load_ei:.1}: {e}");
                    break;
                }
            }
            if j % 5 == 0 {
                println!(
                    "L/H {s} {nx}x{ny}: F L^2/EI {load_ei:.1}: min stretch {:.4}",
                    d.min_principal_stretch(&u),
                );
            }
        }
    }
}

#[test]
#[ignore = "exploration: element degree"]
fn explore_orders() {
    // Critical loads against the slab for Qk / P(k-1), and where the index first exceeds the
    // number of slab modes below the strain (a spurious mode).
    for order in [2usize, 3, 4] {
        for (s, nx, ny) in [
            (5.0, 10, 2),
            (5.0, 20, 2),
            (5.0, 10, 4),
            (2.0, 4, 2),
            (2.0, 8, 2),
        ] {
            let c = StripConfig {
                order,
                ..StripConfig::platen_column(s, nx, ny)
            };
            let d = StripDiscretisation::new(&c).unwrap();
            let slabs: Vec<f64> = (1..=60).map(|n| slab(s, n)).collect();
            let t = std::time::Instant::now();
            let found = platen_criticals(&d, 0.45, 90);
            let mut line = String::new();
            for (e, idx) in found.iter().take(6) {
                let below = slabs.iter().filter(|x| **x < *e * (1.0 + 1e-3)).count();
                let n = slabs
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - e).abs().total_cmp(&(b.1 - e).abs()))
                    .map(|(i, _)| i + 1)
                    .unwrap_or(0);
                let rel = (load_of(*e) - load_of(slabs[n - 1])) / load_of(slabs[n - 1]);
                line += &format!(" [e {e:.5} idx {idx} slab<= {below} n {n} {rel:+.2e}]");
            }
            println!(
                "k {order} s {s} {nx}x{ny} ({} dof, {:.1} s):{line}",
                d.ndof(),
                t.elapsed().as_secs_f64()
            );
        }
    }
}

/// The strain at which the constrained second variation of the platen column's homogeneous
/// compression first has more negative eigenvalues than the slab has modes below that
/// strain (+2 %, for the discretisation's shift of the physical ones): the onset of the
/// element's spurious modes, scanned in steps of 0.0025 to 0.45 (Biot's surface instability is
/// at 0.456). `None` if none up to there.
fn spurious_onset(d: &StripDiscretisation) -> Option<f64> {
    let s = d.slenderness();
    let slabs: Vec<f64> = (1..=200).map(|n| slab(s, n)).collect();
    (1..=180).map(|i| 0.45 * i as f64 / 180.0).find(|&e| {
        let a = 1.0 - e;
        let p = (1.0 - a.powi(4)) / a.powi(3);
        let (_, idx) = constrained_eigen(d, &homogeneous(d, a), p);
        idx > slabs.iter().filter(|x| **x < e * 1.02).count()
    })
}

/// `cargo test --release -p softbeam-incremental --lib strip::tests::explore_onset -- --ignored
/// --nocapture`; `ONSET_CASES="k:L/H:nx:ny,..."` replaces the default cases.
#[test]
#[ignore = "exploration: spurious onset against the element aspect"]
fn explore_onset() {
    let default: Vec<(usize, f64, usize, usize)> = [2usize, 3, 4]
        .into_iter()
        .flat_map(|k| {
            [
                (5.0, 80, 4),
                (5.0, 80, 2),
                (5.0, 7, 4),
                (5.0, 3, 4),
                (5.0, 3, 2),
            ]
            .map(|(s, nx, ny)| (k, s, nx, ny))
        })
        .collect();
    let cases = match std::env::var("ONSET_CASES") {
        Ok(v) => v
            .split(',')
            .map(|c| {
                let f: Vec<&str> = c.split(':').collect();
                (
                    f[0].parse().unwrap(),
                    f[1].parse().unwrap(),
                    f[2].parse().unwrap(),
                    f[3].parse().unwrap(),
                )
            })
            .collect(),
        Err(_) => default,
    };
    for (order, s, nx, ny) in cases {
        let c = StripConfig {
            order,
            ..StripConfig::platen_column(s, nx, ny)
        };
        let d = StripDiscretisation::new(&c).unwrap();
        let t = std::time::Instant::now();
        let onset = spurious_onset(&d);
        println!(
            "k {order} s {s} {nx}x{ny} hx/hy {:.2}: onset {onset:?} ({:.1} s)",
            s * ny as f64 / nx as f64,
            t.elapsed().as_secs_f64()
        );
    }
}

#[test]
fn no_spurious_mode_on_elements_16_times_as_long_as_thick() {
    // Aspect 16 is tabulated as free of spurious modes up to 0.45 (`None`). Near Biot's 0.456
    // the slab's modes crowd (from strain 0.447 on, all of them lie below the strain + 2 %),
    // and a mesh resolves only the first few, so the check is the onset's own criterion: no
    // more negative eigenvalues than slab modes below the strain (+2 %), at the strains of the
    // high-strain slab cases (0.418, 0.449) and on meshes other than those measured. A
    // spurious mode there fails it: Q4 elements 8 times as long as thick (onset 0.3875) have
    // more at 0.418 (checked below).
    let slabs = |s: f64| -> Vec<f64> { (1..=200).map(|n| slab(s, n)).collect() };
    let excess = |order: usize, s: f64, nx: usize, ny: usize, e: f64| -> i64 {
        let c = StripConfig {
            order,
            ..StripConfig::platen_column(s, nx, ny)
        };
        let d = StripDiscretisation::new(&c).unwrap();
        let a = 1.0 - e;
        let index = constrained_eigen(&d, &homogeneous(&d, a), a.powi(-3) - a).1;
        let count = slabs(s).iter().filter(|x| **x < e * 1.02).count();
        index as i64 - count as i64
    };
    for (order, s, nx, ny) in [
        (4usize, 2.0, 2usize, 16usize),
        (3, 3.0, 3, 16),
        (2, 4.0, 2, 8),
    ] {
        for e in [0.418, 0.449] {
            let x = excess(order, s, nx, ny, e);
            assert!(x <= 0, "Q{order} L/H {s} {nx} x {ny} at {e}: {x} spurious");
        }
    }
    assert!(
        excess(4, 2.0, 4, 16, 0.418) > 0,
        "aspect 8 has spurious modes at 0.418"
    );
}

#[test]
fn spurious_onset_lookup_takes_the_smaller_neighbour() {
    // Tabulated aspects give their own value; between two, the smaller; below the table, the
    // first less 0.05; beyond, the last (0.45 where none was found).
    assert_eq!(spurious_onset_strain(2, 1.0), 0.2275);
    assert_eq!(spurious_onset_strain(2, 1.0 - 1e-12), 0.2275);
    assert_eq!(spurious_onset_strain(2, 1.5), 0.2275);
    assert_eq!(spurious_onset_strain(3, 0.7), 0.1625);
    assert_eq!(spurious_onset_strain(4, 5.0), 0.275);
    assert_eq!(spurious_onset_strain(2, 100.0), 0.45);
    assert_eq!(spurious_onset_strain(4, 12.0), 0.3775);
    assert_eq!(spurious_onset_strain(4, 16.0), 0.45);
    assert_eq!(spurious_onset_strain(4, 100.0), 0.45);
    assert!((spurious_onset_strain(2, 0.01) - (0.3525 - 0.05)).abs() < 1e-15);
    assert!((spurious_onset_strain(3, f64::NAN) - (0.33 - 0.05)).abs() < 1e-15);
}

#[test]
fn no_spurious_mode_before_the_tabulated_onset() {
    // The table is a lower bound: on meshes it was not measured on (other L/H, sizes and
    // aspects between the tabulated ones), the platen column's homogeneous compression at the
    // tabulated onset has exactly as many negative eigenvalues as the slab has modes below
    // that strain (+2 %). A table value above the element's true onset fails here (its
    // spurious mode is negative there). Past the onset plus 0.04 the index does exceed the
    // count on the aspect-1 meshes (the check can fail: the spurious modes are there).
    for (order, s, nx, ny) in [
        (2usize, 8.0, 16usize, 4usize),
        (2, 3.0, 2, 2),
        (3, 8.0, 8, 4),
        (3, 4.0, 8, 2),
        (4, 3.0, 6, 2),
        (4, 8.0, 4, 2),
    ] {
        let c = StripConfig {
            order,
            ..StripConfig::platen_column(s, nx, ny)
        };
        let d = StripDiscretisation::new(&c).unwrap();
        let onset = d
            .spurious_onset_strain()
            .expect("a quadrilateral mesh has an onset");
        let slabs: Vec<f64> = (1..=200).map(|n| slab(s, n)).collect();
        let count = |e: f64| slabs.iter().filter(|x| **x < e * 1.02).count();
        let index = |e: f64| {
            let a = 1.0 - e;
            constrained_eigen(&d, &homogeneous(&d, a), a.powi(-3) - a).1
        };
        assert_eq!(
            index(onset),
            count(onset),
            "Q{order} L/H {s} {nx} x {ny}: onset {onset}"
        );
        let aspect = s * ny as f64 / nx as f64;
        if (aspect - 1.0).abs() < 1e-12 {
            let past = onset + 0.04;
            assert!(index(past) > count(past), "Q{order} {nx} x {ny} at {past}");
        }
    }
}

#[test]
fn newton_cotes_weights_are_the_integrals_of_the_lagrange_basis() {
    // (k + 1)-point Gauss integrates the degree-k basis exactly: 1e-15 is round-off.
    for k in 2..=element::MAX_ORDER {
        let (gx, gw) = crate::quadrature::gauss_legendre(k + 1);
        let mut w = vec![0.0; k + 1];
        for (xi, g) in gx.iter().zip(&gw) {
            let (n, _) = crate::shape::lagrange(k, *xi);
            for (a, na) in n.iter().enumerate() {
                w[a] += 0.5 * g * na;
            }
        }
        for (a, b) in w.iter().zip(newton_cotes(k)) {
            assert!((a - b).abs() < 1e-15, "k {k}: {a} vs {b}");
        }
    }
}

/// The stability index of the platen column's exact homogeneous state at compressive strain
/// `e`: negative `LDL^T` pivots less the `n_p` owed to the multiplier.
fn homogeneous_index(d: &StripDiscretisation, e: f64) -> usize {
    let a = 1.0 - e;
    let (neg, _) = pivots(d, &homogeneous(d, a), a.powi(-3) - a);
    neg - d.constraint_count()
}

fn scott_vogelius(s: f64, nx: usize, ny: usize) -> StripDiscretisation {
    StripDiscretisation::new(&StripConfig {
        element: StripElement::ScottVogelius,
        ..StripConfig::platen_column(s, nx, ny)
    })
    .unwrap()
}

#[test]
fn scott_vogelius_has_no_spurious_compressed_mode() {
    // The homogeneous column's discrete admissible increments are exact ones (alfeld module
    // documentation), so its index never exceeds the slab's count of modes below the strain;
    // scanned in steps of 0.005 to 0.45 (Biot's surface instability is at 0.456). The same
    // scan on Q2 meshes of these aspects exceeds the count from 0.2275 (aspect 1) and
    // 0.1975 (aspect 1/2) on: the check can fail, and does for the quadrilaterals.
    for (s, nx, ny) in [(5.0, 10usize, 2usize), (2.0, 8, 2), (3.0, 3, 2)] {
        let d = scott_vogelius(s, nx, ny);
        assert_eq!(d.spurious_onset_strain(), None);
        let slabs: Vec<f64> = (1..=400).map(|n| slab(s, n)).collect();
        for i in 1..=90 {
            let e = 0.005 * i as f64;
            let count = slabs.iter().filter(|x| **x < e).count();
            let index = homogeneous_index(&d, e);
            assert!(
                index <= count,
                "L/H {s} {nx} x {ny} at {e}: index {index} > {count}"
            );
        }
    }
    let q2 = StripDiscretisation::new(&StripConfig::platen_column(5.0, 10, 2)).unwrap();
    let e = 0.2275 + 0.04;
    let count = (1..=400).filter(|&n| slab(5.0, n) < e).count();
    assert!(
        homogeneous_index(&q2, e) > count,
        "Q2 10 x 2 has its spurious mode at {e}"
    );
}

/// The strain at which the platen column's index first reaches `n` on `[lo, hi]`, by
/// bisection on the index (to 1e-13).
fn index_rise(d: &StripDiscretisation, n: usize, mut lo: f64, mut hi: f64) -> f64 {
    assert!(homogeneous_index(d, lo) < n && homogeneous_index(d, hi) >= n);
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if homogeneous_index(d, mid) >= n {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Relative error of the Scott-Vogelius platen column's mode-`n` critical load against the
/// slab on the mesh `hx = hy = H / m`.
fn sv_slab_load_error(s: f64, n: u32, m: usize) -> f64 {
    let nx = (m as f64 * s).round() as usize;
    let d = scott_vogelius(s, nx, m);
    let es = slab(s, n);
    let e = index_rise(&d, n as usize, 0.5 * es, 0.455);
    (load_of(e) - load_of(es)) / load_of(es)
}

#[test]
fn scott_vogelius_critical_loads_are_upper_bounds_converging_at_order_3_to_4() {
    // The platen column at L/H = 2, mode 1, on H/2 and H/4 (4 x 2, 8 x 4 macro elements):
    // the discrete admissible increments of the homogeneous column are exact ones (alfeld
    // module documentation), so both loads lie above the slab's; P2 eigenvalues converge as
    // h^4, observed 3.2 at these meshes (3.4, 3.6 on H/8, H/16: 8.9e-4, 7.2e-5, see
    // explore_scott_vogelius_slab), so 2.5..4.5 brackets it and rejects both a first-order
    // (locking) and a wrong-sign result.
    let e2 = sv_slab_load_error(2.0, 1, 2);
    let e4 = sv_slab_load_error(2.0, 1, 4);
    let rate = (e2 / e4).log2();
    assert!(e2 > 0.0 && e4 > 0.0, "upper bounds: {e2:e}, {e4:e}");
    assert!(
        (2.5..4.5).contains(&rate),
        "order {rate} ({e2:e} -> {e4:e})"
    );
}

/// `cargo test --release -p softbeam-incremental --lib strip::tests::explore_scott -- --ignored --nocapture`
/// (about a minute, most of it on H/16): the convergence table of theory Sec. 14.1.
#[test]
#[ignore = "exploration: Scott-Vogelius convergence to the slab"]
fn explore_scott_vogelius_slab() {
    for (s, n) in [(2.0, 1u32)] {
        let mut prev = None;
        for m in [2usize, 4, 8, 16] {
            let t = std::time::Instant::now();
            let e = sv_slab_load_error(s, n, m);
            let rate = prev.map(|p: f64| (p / e).abs().log2());
            println!(
                "L/H {s} mode {n} H/{m}: load error {e:.3e} rate {rate:?} ({:.2} s)",
                t.elapsed().as_secs_f64()
            );
            prev = Some(e);
        }
    }
}

/// `cargo test --release -p softbeam-incremental --lib strip::tests::explore_sv_meshes -- --ignored --nocapture`
/// (the L/H = 2 mode 2 figures of theory Sec. 14.1).
#[test]
#[ignore = "exploration: Scott-Vogelius meshes for L/H = 2, mode 2"]
fn explore_sv_meshes() {
    let s = 2.0;
    for n in [2u32] {
        let es = slab(s, n);
        for (nx, ny) in [(8usize, 8usize), (8, 16)] {
            let t = std::time::Instant::now();
            let d = scott_vogelius(s, nx, ny);
            let hi = 0.4555;
            let r = if homogeneous_index(&d, hi) >= n as usize {
                let e = index_rise(&d, n as usize, 0.5 * es, hi);
                format!("{:.3e}", (load_of(e) - load_of(es)) / load_of(es))
            } else {
                "beyond".into()
            };
            println!(
                "mode {n} {nx}x{ny} ndof {} kd {}: {r} ({:.2} s)",
                d.ndof(),
                d.bandwidth(),
                t.elapsed().as_secs_f64()
            );
        }
    }
}

#[test]
#[ignore = "exploration: Scott-Vogelius against Q2 on the bonded cantilever"]
fn explore_sv_cantilever() {
    for (e, nx, ny) in [
        (StripElement::Quadrilateral, 40usize, 8usize),
        (StripElement::ScottVogelius, 20, 4),
        (StripElement::ScottVogelius, 40, 8),
    ] {
        let m = cantilever_of(e, 5.0, nx, ny, 8.0, 2.0, 10);
        println!(
            "{e:?} {nx}x{ny}: {:.6} {:.6} {:.6}",
            m.tip_x, m.tip_y, m.tip_rotation
        );
    }
}

#[test]
fn a_mesh_too_large_for_the_banded_solver_is_a_typed_error_before_any_allocation() {
    // 20000 x 50 Q2 elements: 11.08 M unknowns, half-bandwidth 733, n kd^2 = 6e12 (the limit
    // 2e10 is 2.9 s of factorisation here); it used to abort allocating a 67 GB band. A mesh
    // under the limit (200 x 16: n kd^2 = 1.1e9) is accepted.
    let big = StripConfig::platen_column(100.0, 20_000, 50);
    match StripDiscretisation::new(&big) {
        Err(StripError::TooLarge { ndof, kd, work, .. }) => {
            assert!(
                ndof > 10_000_000 && kd > 700 && work > 1e12,
                "{ndof} {kd} {work:e}"
            );
        }
        other => panic!("{:?}", other.map(|d| d.ndof())),
    }
    let ok = StripDiscretisation::new(&StripConfig::platen_column(10.0, 200, 16)).unwrap();
    let work = ok.ndof() as f64 * (ok.bandwidth() as f64).powi(2);
    assert!(work < MAX_FACTOR_WORK, "{work:e}");
    // The half-bandwidth depends on the elements across only: the rejected 20000 x 16 mesh's
    // is the accepted 200 x 16 mesh's.
    match StripDiscretisation::new(&StripConfig::platen_column(100.0, 20_000, 16)) {
        Err(StripError::TooLarge { kd, .. }) => assert_eq!(kd, ok.bandwidth()),
        other => panic!("{:?}", other.map(|d| d.ndof())),
    }
}

/// The two numberings (by node columns, the plate dofs in their face columns; by node rows,
/// the plate dofs a dense border of the tangent) give one problem: at the same state
/// (interpolated from the same fields) the same energy, the same residual and tangent
/// eigenvalues up to the permutation (sorted, to round-off: 1e-12 of the largest), the same
/// inertia, and Newton from the reference state lands on the same measures (1e-11, its
/// tolerance's state error). Platen column (a loaded plate: one border row), bonded column
/// with a moving plate, bonded cantilever under a tip traction (no border), Q2, Q3 and
/// Scott-Vogelius; meshes longer and shorter than thick; and the row numbering has the
/// smaller half-bandwidth where `nx < ny`.
#[test]
fn the_two_numberings_are_one_problem() {
    let sv = StripElement::ScottVogelius;
    let q = StripElement::Quadrilateral;
    let mut bordered = 0;
    for (s, nx, ny, order, element, case) in [
        (2.0, 2usize, 4usize, 2usize, q, 0usize),
        (2.0, 4, 2, 2, q, 0),
        (1.0, 2, 4, 3, q, 0),
        (2.0, 2, 3, 2, sv, 0),
        (2.0, 2, 4, 2, q, 1),
        (3.0, 2, 5, 2, q, 2),
        (3.0, 2, 4, 2, sv, 2),
    ] {
        let mut c = match case {
            0 => StripConfig::platen_column(s, nx, ny),
            1 => {
                let mut c = StripConfig::new(s, FaceSupport::Bonded, FaceSupport::Bonded, nx, ny);
                c.loads.push((
                    StripLoad::EndForce {
                        end: End::Right,
                        force: [-1.0, 0.0],
                    },
                    false,
                ));
                c
            }
            _ => {
                let mut c = StripConfig::new(s, FaceSupport::Bonded, FaceSupport::Free, nx, ny);
                c.loads.push((
                    StripLoad::EndForce {
                        end: End::Right,
                        force: [0.0, -1.0],
                    },
                    false,
                ));
                c
            }
        };
        c.order = order;
        c.element = element;
        let dc = StripDiscretisation::numbered(&c, false).unwrap();
        let dr = StripDiscretisation::numbered(&c, true).unwrap();
        let what = format!("s {s} {nx} x {ny} order {order} {element:?} case {case}");
        assert_eq!(dc.ndof(), dr.ndof(), "{what}");
        assert_eq!(dc.border, 0);
        bordered += usize::from(dr.border > 0);
        if nx < ny {
            assert!(dr.bandwidth() < dc.bandwidth(), "{what}");
            assert_eq!(
                StripDiscretisation::new(&c).unwrap().bandwidth(),
                dr.bandwidth()
            );
        }
        let sorted = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v
        };
        let p = 0.05;
        // A smooth state from fields (`wavy` adds a perturbation by dof index).
        let smooth = |d: &StripDiscretisation| {
            let s = d.slenderness();
            d.interpolate(
                |x, y| [0.02 * (0.3 * x * x - 0.7 * s * y * x), 0.02 * 0.5 * x * x],
                |x, y| 1.0 + 0.03 * x - 0.04 * s * y,
            )
        };
        let (uc, ur) = (smooth(&dc), smooth(&dr));
        let (ec, er) = (
            dc.evaluate(&uc, p, ALL).unwrap(),
            dr.evaluate(&ur, p, ALL).unwrap(),
        );
        assert!(
            (ec.energy - er.energy).abs() <= 1e-13 * ec.energy.abs().max(1e-3),
            "{what}"
        );
        let (rc, rr) = (sorted(ec.residual.clone()), sorted(er.residual.clone()));
        let rmax = max_abs(&rc);
        for (a, b) in rc.iter().zip(&rr) {
            assert!(
                (a - b).abs() <= 1e-12 * rmax.max(1e-3),
                "{what}: residual {a:e} {b:e}"
            );
        }
        let (kc, kr) = (ec.tangent.unwrap(), er.tangent.unwrap());
        let eig = |k: &BandMatrix| {
            sorted(
                k.to_dense()
                    .self_adjoint_eigenvalues(faer::Side::Lower)
                    .unwrap(),
            )
        };
        let (lc, lr) = (eig(&kc), eig(&kr));
        let lmax = max_abs(&lc);
        for (a, b) in lc.iter().zip(&lr) {
            assert!(
                (a - b).abs() <= 1e-12 * lmax,
                "{what}: eigenvalue {a:e} {b:e}"
            );
        }
        assert_eq!(
            kc.ldlt().unwrap().inertia(),
            kr.ldlt().unwrap().inertia(),
            "{what}"
        );
        let zero = vec![0.0; dc.ndof()];
        let (nc, nr) = (
            newton(&dc, zero.clone(), p, 1e-12).unwrap(),
            newton(&dr, zero, p, 1e-12).unwrap(),
        );
        let (mc, mr) = (dc.measures(&nc), dr.measures(&nr));
        for (a, b) in [
            (mc.tip_x, mr.tip_x),
            (mc.tip_y, mr.tip_y),
            (mc.tip_rotation, mr.tip_rotation),
            (mc.end_shortening, mr.end_shortening),
        ] {
            assert!((a - b).abs() <= 1e-11, "{what}: measure {a:e} {b:e}");
        }
    }
    assert!(bordered >= 4, "{bordered} bordered cases");
}
