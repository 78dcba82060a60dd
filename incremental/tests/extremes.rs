//! The discrete problem at extreme loads and slenderness, and the objectivity of its strain
//! maps (proptest).

use nalgebra::Vector4;
use proptest::prelude::*;
use softbeam_incremental::kinematics::{euler_bernoulli, timoshenko};
use softbeam_incremental::{
    solve, Discretisation, End, Load, LoadKind, NewtonOptions, Resolution, Scene, Stats, Support,
};
use softbeam_model::roots::brent;
use softbeam_model::LawKind;

fn bar(law: LawKind, s: f64) -> Discretisation {
    Discretisation::new(&Scene {
        law,
        slenderness: s,
        left: Support::Pinned,
        right: Support::ROLLER_X,
        loads: vec![Load::scaled(LoadKind::EndForce {
            end: End::Right,
            force: [1.0, 0.0],
        })],
        resolution: Resolution {
            elements: 4,
            order: 2,
        },
    })
    .unwrap()
}

#[test]
fn axial_loads_from_1e_minus_12_to_1e6() {
    // Stretch from N = a - a^-3 = F, solved independently by Brent in ext = a - 1 (relative
    // 1e-14), against Newton on the discrete bar (uniform state: exact on any mesh), L/H from 1
    // to 1e5. Relative agreement 1e-9 in a - 1 from |F| = 1e-12 to 1e6 in compression
    // (a -> 0.01) and to 1e3 in tension (a ~ 1e3). Beyond a ~ 1e4 the section-rotation
    // stiffness of the stretched neo-Hookean strip, G a^2 - N_n a = a^-2, is the difference of
    // two terms of size a^2 and drowns in round-off (the tangent turns indefinite): Newton then
    // reports a singular tangent, a typed outcome.
    for s in [1.0, 1e5] {
        for law in [
            LawKind::Timoshenko,
            LawKind::EulerBernoulli,
            LawKind::TimoshenkoExact,
        ] {
            let d = bar(law, s);
            // At L/H = 1e5 the bending stiffness of a strip stretched a-fold, 1/(3 a^6 s^2), is
            // below round-off of the other entries once a >~ 100, and the reduced-integration
            // Lagrange elements then keep a near-zero-energy mode (a pivot ~1e-22 at a = 210):
            // tension is tested there up to F = 10 (a ~ 10).
            let tension_max = if s > 1e3 { 10.0 } else { 1e3 };
            for f in [1e-12, -1e-12, 1e-6, -1e-6, 1.0, -1.0, 10.0, 1e3, -1e3, -1e6] {
                if f > tension_max {
                    continue;
                }
                let n = |e: f64| {
                    let a: f64 = 1.0 + e;
                    e * (2.0 + e) * (a * a + 1.0) / a.powi(3) - f
                };
                let (lo, hi) = if f > 0.0 {
                    (0.0, 2e6)
                } else {
                    (-1.0 + 1e-9, 0.0)
                };
                let ext = brent("stretch", &n, lo, hi, 1e-15 * f.abs().min(1.0)).unwrap();
                let mut st = Stats::default();
                let u0 = vec![0.0; d.ndof()];
                // Large loads: reach them in load steps (Newton from a = 1 to a = 1e6 in one go
                // is a needless stress test of the line search).
                let steps = if f.abs() > 10.0 { 40 } else { 1 };
                let mut u = u0;
                for i in 1..=steps {
                    let fi = f * (i as f64 / steps as f64).powi(3);
                    u = solve(&d, &u, fi, &NewtonOptions::default(), &mut st)
                        .unwrap_or_else(|e| panic!("{law} s={s} F={fi}: {e}"))
                        .u;
                }
                for (_, e) in d.strains(&u) {
                    assert!(e.ext.is_finite());
                    assert!(
                        (e.ext / ext - 1.0).abs() < 1e-9,
                        "{law} s={s} F={f}: ext {} vs {ext}",
                        e.ext
                    );
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn strains_are_objective_under_rigid_rotation(
        du in -0.5f64..0.5, dv in -0.5f64..0.5, phi in -3.0f64..3.0,
        d2u in -2.0f64..2.0, d2v in -2.0f64..2.0, theta in -3.0f64..3.0, s in 0.5f64..100.0,
    ) {
        // Rotating the deformed configuration by theta: x0' -> R x0', x0'' -> R x0'',
        // phi -> phi + theta. Strains (a, gamma, kappa) must not change (to round-off).
        let (st, ct) = theta.sin_cos();
        let rot = |x: f64, y: f64| (ct * x - st * y, st * x + ct * y);
        let (xp, yp) = rot(1.0 + du, dv);
        let t0 = timoshenko(&Vector4::new(du, dv, phi, d2u), s).strain;
        let t1 = timoshenko(&Vector4::new(xp - 1.0, yp, phi + theta, d2u), s).strain;
        prop_assert!((t0.a() - t1.a()).abs() < 1e-12 && (t0.gamma - t1.gamma).abs() < 1e-12);
        prop_assert!((t0.kappa - t1.kappa).abs() < 1e-15);
        let (xpp, ypp) = rot(d2u, d2v);
        let e0 = euler_bernoulli(&Vector4::new(du, dv, d2u, d2v), s).strain;
        let e1 = euler_bernoulli(&Vector4::new(xp - 1.0, yp, xpp, ypp), s).strain;
        prop_assert!((e0.ext - e1.ext).abs() < 1e-12);
        prop_assert!((e0.kappa - e1.kappa).abs() < 1e-12 * (1.0 + e0.kappa.abs()));
    }
}
