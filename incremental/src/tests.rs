//! Unit tests of the discrete problem: finite-difference consistency, uniaxial tension and
//! pure bending against closed forms, support mechanisms.

use crate::discretisation::{Discretisation, Need};
use crate::fdcheck;
use crate::newton::{solve, NewtonOptions, Stats};
use crate::scene::*;
use softbeam_model::{LawKind, Strain};

fn scene(
    law: LawKind,
    left: Support,
    right: Support,
    loads: Vec<Load>,
    ne: usize,
    order: usize,
) -> Scene {
    Scene {
        law,
        slenderness: 4.0,
        left,
        right,
        loads,
        resolution: Resolution {
            elements: ne,
            order,
        },
    }
}

fn all_loads() -> Vec<Load> {
    vec![
        Load::scaled(LoadKind::EndForce {
            end: End::Right,
            force: [-0.3, 0.2],
        }),
        Load::scaled(LoadKind::EndMoment {
            end: End::Right,
            moment: 0.05,
        }),
        Load::fixed(LoadKind::Distributed { force: [0.1, -0.2] }),
        Load::scaled(LoadKind::PointForce {
            at: 0.37,
            force: [0.05, 0.1],
        }),
        Load::fixed(LoadKind::EndMoment {
            end: End::Left,
            moment: -0.02,
        }),
    ]
}

/// A deterministic, smooth, non-trivial state.
fn wavy(n: usize, amp: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amp * ((i as f64 * 0.61).sin() + 0.3 * (i as f64 * 1.7).cos()))
        .collect()
}

#[test]
fn residual_tangent_and_load_derivative_match_finite_differences() {
    // Central differences with h = 1e-6: truncation ~1e-12 * third derivatives; round-off
    // ~1e-16 * |Pi| / h ~ 1e-10. Tolerance 1e-6 relative to the largest entry leaves margin for
    // the largest third derivatives of the finite-strain laws at these O(0.1) states.
    for law in [
        LawKind::Timoshenko,
        LawKind::EulerBernoulli,
        LawKind::Linear,
        LawKind::LinearUnshearable,
        LawKind::TimoshenkoExact,
    ] {
        for order in [1, 2, 3, 4] {
            for (l, r) in [
                (Support::Clamped, Support::Free),
                (
                    Support::Pinned,
                    Support::Sliding {
                        direction: [0.8, 0.6],
                    },
                ),
            ] {
                let d = Discretisation::new(&scene(law, l, r, all_loads(), 3, order)).unwrap();
                let u = wavy(d.ndof(), 0.01);
                let rep = fdcheck::check(&d, &u, 0.7, 1e-6).unwrap();
                assert!(rep.residual < 1e-6, "{law} p={order}: residual {rep:?}");
                assert!(rep.tangent < 1e-6, "{law} p={order}: tangent {rep:?}");
                assert!(rep.load < 1e-6, "{law} p={order}: load {rep:?}");
            }
        }
    }
}

#[test]
fn plain_and_mapped_elements_and_the_residual_only_path_agree() {
    // Five elements: the three interior ones go through the direct band scatter, the end
    // ones through their support maps. (a) The tangent matches central differences of the
    // residual and the residual those of the energy (fdcheck, h = 1e-6, tolerance 1e-6
    // relative to the largest entry, as above) for Lagrange 1..4 and Hermite; (b) the
    // residual-only evaluation gives the same energy and residual bit for bit.
    for law in [
        LawKind::Timoshenko,
        LawKind::EulerBernoulli,
        LawKind::Consistent,
    ] {
        for order in 1..=4 {
            let (l, r) = (Support::Pinned, Support::ROLLER_X);
            let d = Discretisation::new(&scene(law, l, r, all_loads(), 5, order)).unwrap();
            // Small enough for the consistent law's shear-stiffness limit at degree 4.
            let u = wavy(d.ndof(), 0.003);
            let rep = fdcheck::check(&d, &u, 0.7, 1e-6).unwrap();
            assert!(rep.residual < 1e-6, "{law} p={order}: residual {rep:?}");
            assert!(rep.tangent < 1e-6, "{law} p={order}: tangent {rep:?}");
            let full = d
                .evaluate(
                    &u,
                    0.7,
                    Need {
                        residual: true,
                        tangent: true,
                    },
                )
                .unwrap();
            let trial = d
                .evaluate(
                    &u,
                    0.7,
                    Need {
                        residual: true,
                        tangent: false,
                    },
                )
                .unwrap();
            assert!(trial.tangent.is_none());
            assert_eq!(
                trial.energy.to_bits(),
                full.energy.to_bits(),
                "{law} p={order}"
            );
            assert_eq!(trial.residual, full.residual, "{law} p={order}");
        }
    }
}

#[test]
fn uniaxial_tension_and_compression_match_the_closed_form() {
    // Spec Sec. 11.1: N = a - a^-3 for the paper's law. Choose a, apply F = a - a^-3 through a
    // roller end, and recover a at every Gauss point (uniform states are exact for any mesh).
    for law in [
        LawKind::Timoshenko,
        LawKind::EulerBernoulli,
        LawKind::TimoshenkoExact,
    ] {
        for a in [0.5f64, 0.8, 1.5, 3.0] {
            let f = a - a.powi(-3);
            let sc = scene(
                law,
                Support::Pinned,
                Support::ROLLER_X,
                vec![Load::scaled(LoadKind::EndForce {
                    end: End::Right,
                    force: [1.0, 0.0],
                })],
                8,
                2,
            );
            let d = Discretisation::new(&sc).unwrap();
            let mut st = Stats::default();
            let sol = solve(
                &d,
                &vec![0.0; d.ndof()],
                f,
                &NewtonOptions::default(),
                &mut st,
            )
            .unwrap();
            for (_, e) in d.strains(&sol.u) {
                assert!((e.a() - a).abs() < 1e-10 * a, "{law} a={a}: {}", e.a());
                assert!(e.gamma.abs() < 1e-12 && e.kappa.abs() < 1e-12);
            }
            let (ul, _, _) = d.field(&sol.u, 1.0);
            assert!(
                (ul - (a - 1.0)).abs() < 1e-10,
                "{law}: end displacement {ul}"
            );
        }
    }
}

#[test]
fn pure_bending_matches_the_closed_form() {
    // Spec Sec. 11.3, paper's law: a^4 = [1 + sqrt(1 + 4 k^2)]/2, M = k / (3 a^6), N_n = 0.
    // A cantilever under an end couple C is in pure bending. With p-point reduced integration
    // the uniform state is reproduced exactly at the Gauss points (x', y' of degree p - 1 are
    // fixed by their p Gauss values), so the only error is Newton's tolerance.
    for k in [0.1f64, 0.5, 1.0] {
        let a: f64 = ((1.0 + (1.0 + 4.0 * k * k).sqrt()) / 2.0).powf(0.25);
        let c = k / (3.0 * a.powi(6));
        let sc = Scene {
            slenderness: 2.0,
            ..scene(
                LawKind::Timoshenko,
                Support::Clamped,
                Support::Free,
                vec![Load::scaled(LoadKind::EndMoment {
                    end: End::Right,
                    moment: 1.0,
                })],
                6,
                2,
            )
        };
        let d = Discretisation::new(&sc).unwrap();
        let mut st = Stats::default();
        // Load in a few steps (a large rotation from the straight start).
        // Load control in small steps: near the law's moment maximum (kappa H = sqrt 2) a large
        // load step overshoots into the softening branch.
        let mut u = vec![0.0; d.ndof()];
        for i in 1..=16 {
            u = solve(
                &d,
                &u,
                c * i as f64 / 16.0,
                &NewtonOptions::default(),
                &mut st,
            )
            .unwrap()
            .u;
        }
        let law = LawKind::Timoshenko.law();
        for (_, e) in d.strains(&u) {
            assert!((e.a() - a).abs() < 1e-10, "k={k}: a = {} vs {a}", e.a());
            assert!((e.kappa - k).abs() < 1e-10, "k={k}: kappa = {}", e.kappa);
            assert!(law.forces(&e).n.abs() < 1e-10);
        }
        // End rotation phi(L) = kappa L = k s (nodal value, exact since phi is linear).
        let (_, _, phi) = d.field(&u, 1.0);
        assert!((phi - k * 2.0).abs() < 1e-10, "{phi}");
    }
}

#[test]
fn euler_bernoulli_pure_bending_converges() {
    // Hermite elements do not contain the circular arc; the error in the midline stretch falls
    // as the mesh is refined (observed ~h^2 or better at Gauss points).
    let k = 0.5f64;
    let a: f64 = ((1.0 + (1.0 + 4.0 * k * k).sqrt()) / 2.0).powf(0.25);
    let c = k / (3.0 * a.powi(6));
    let mut errs = Vec::new();
    for ne in [4, 8, 16] {
        let sc = Scene {
            slenderness: 2.0,
            ..scene(
                LawKind::EulerBernoulli,
                Support::Clamped,
                Support::Free,
                vec![Load::scaled(LoadKind::EndMoment {
                    end: End::Right,
                    moment: 1.0,
                })],
                ne,
                2,
            )
        };
        let d = Discretisation::new(&sc).unwrap();
        let mut st = Stats::default();
        let mut u = vec![0.0; d.ndof()];
        for i in 1..=4 {
            u = solve(
                &d,
                &u,
                c * i as f64 / 4.0,
                &NewtonOptions::default(),
                &mut st,
            )
            .unwrap()
            .u;
        }
        let err = d
            .strains(&u)
            .iter()
            .map(|(_, e)| (e.a() - a).abs().max((e.kappa - k).abs()))
            .fold(0.0f64, f64::max);
        errs.push(err);
    }
    assert!(errs[2] < 1e-4, "{errs:?}");
    assert!(
        errs[1] / errs[2] > 3.5 && errs[0] / errs[1] > 3.5,
        "{errs:?}"
    );
}

#[test]
fn mechanisms_are_refused() {
    for (l, r) in [
        (Support::Free, Support::Free),
        (Support::Pinned, Support::Free),
        (Support::ROLLER_X, Support::ROLLER_X),
    ] {
        let e = Discretisation::new(&scene(LawKind::Timoshenko, l, r, vec![], 4, 2)).unwrap_err();
        assert!(
            matches!(e, SceneError::Mechanism { .. }),
            "{l:?} {r:?}: {e}"
        );
    }
    assert!(Discretisation::new(&scene(
        LawKind::Timoshenko,
        Support::Pinned,
        Support::ROLLER_X,
        vec![],
        4,
        2
    ))
    .is_ok());
}

#[test]
fn bad_scenes_name_the_field() {
    let mut s = scene(
        LawKind::Timoshenko,
        Support::Clamped,
        Support::Free,
        vec![],
        4,
        2,
    );
    s.slenderness = f64::NAN;
    let e = Discretisation::new(&s).unwrap_err();
    assert!(e.to_string().contains("slenderness"), "{e}");
    s.slenderness = 5.0;
    s.resolution.elements = 1_000_000_000;
    assert!(Discretisation::new(&s)
        .unwrap_err()
        .to_string()
        .contains("elements"));
    s.resolution.elements = 4;
    s.loads.push(Load::scaled(LoadKind::PointForce {
        at: 1.5,
        force: [0.0, 1.0],
    }));
    assert!(Discretisation::new(&s)
        .unwrap_err()
        .to_string()
        .contains("load[0].at"));
}

#[test]
fn zero_strain_reference_is_an_equilibrium_at_zero_load() {
    let d = Discretisation::new(&scene(
        LawKind::Timoshenko,
        Support::Clamped,
        Support::Free,
        all_loads().into_iter().filter(|l| !l.fixed).collect(),
        4,
        2,
    ))
    .unwrap();
    let law = d.law().unwrap();
    assert_eq!(law.energy(&Strain::ZERO), 0.0);
    let mut st = Stats::default();
    let sol = solve(
        &d,
        &vec![0.0; d.ndof()],
        0.0,
        &NewtonOptions::default(),
        &mut st,
    )
    .unwrap();
    assert_eq!(sol.iterations, 0);
}

#[test]
fn second_variation_equals_the_tangent_quadratic_form() {
    // x^T K x from the assembled (FD-checked) tangent and from the strain-form sum agree to
    // round-off at O(1) states (1e-12 relative).
    for law in [LawKind::Timoshenko, LawKind::EulerBernoulli] {
        let d = Discretisation::new(&scene(
            law,
            Support::Clamped,
            Support::Free,
            all_loads(),
            4,
            2,
        ))
        .unwrap();
        let u = wavy(d.ndof(), 0.01);
        let x = wavy(d.ndof(), 1.0)
            .iter()
            .rev()
            .cloned()
            .collect::<Vec<_>>();
        let k = d
            .evaluate(
                &u,
                0.7,
                crate::Need {
                    residual: false,
                    tangent: true,
                },
            )
            .unwrap()
            .tangent
            .unwrap();
        let kx = k.mul_vec(&x);
        let q: f64 = x.iter().zip(&kx).map(|(a, b)| a * b).sum();
        let s = d.second_variation(&u, 0.7, &x).unwrap();
        assert!(
            (q - s).abs() < 1e-12 * q.abs().max(k.max_abs()),
            "{law}: {q} vs {s}"
        );
    }
}
