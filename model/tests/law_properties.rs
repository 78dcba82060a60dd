//! Property-based tests of the section laws (proptest): symmetry of the tangent, forces as
//! energy derivatives, the paper's convexity condition, and positive definiteness of the linear
//! laws, on random strain states inside each law's domain.

use proptest::prelude::*;
use softbeam_model::{Constraint, LawKind, SectionLaw, Strain};

fn strain() -> impl Strategy<Value = Strain> {
    (-0.6f64..1.5, -1.0f64..1.0, -1.5f64..1.5).prop_map(|(e, g, k)| Strain::new(e, g, k))
}

fn law() -> impl Strategy<Value = LawKind> {
    prop::sample::select(LawKind::ALL.to_vec())
}

fn shift(e: &Strain, i: usize, h: f64) -> Strain {
    let mut v = e.to_array();
    v[i] += h;
    Strain::new(v[0], v[1], v[2])
}

fn fixed(law: &dyn SectionLaw, i: usize) -> bool {
    (i == 0 && law.extension() == Constraint::Fixed) || (i == 1 && law.shear() == Constraint::Fixed)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn tangent_is_symmetric_and_forces_are_gradients(kind in law(), e in strain()) {
        let law = kind.law();
        // Stay a step away from the domain boundary so the central differences are defined.
        let h = 1e-6;
        prop_assume!((0..3).all(|i| law.check(&shift(&e, i, 2.0 * h)).is_ok()
            && law.check(&shift(&e, i, -2.0 * h)).is_ok()));
        let t = law.tangent(&e);
        let f = law.forces(&e).to_array();
        // Central differences, h = 1e-6: truncation ~ h^2 * |Phi'''| (up to ~1e3 near the
        // domain edge a = 0.4, |k| -> a^2) plus round-off ~1e-16 |Phi| / h: 1e-5 relative to
        // the largest entry (floored at 1, the natural force scale).
        let fscale = f.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let tscale = t.abs().max().max(1.0);
        for i in 0..3 {
            for j in 0..3 {
                prop_assert_eq!(t[(i, j)], t[(j, i)]);
            }
            if fixed(law, i) {
                prop_assert_eq!(f[i], 0.0);
                continue;
            }
            let fd = (law.energy(&shift(&e, i, h)) - law.energy(&shift(&e, i, -h))) / (2.0 * h);
            prop_assert!((fd - f[i]).abs() <= 1e-5 * fscale, "{} force {}: {} vs {}", kind, i, f[i], fd);
            let fp = law.forces(&shift(&e, i, h)).to_array();
            let fm = law.forces(&shift(&e, i, -h)).to_array();
            for r in 0..3 {
                let fdk = (fp[r] - fm[r]) / (2.0 * h);
                prop_assert!((fdk - t[(r, i)]).abs() <= 1e-5 * tscale, "{} K({},{}): {} vs {}", kind, r, i, t[(r, i)], fdk);
            }
        }
        prop_assert!(law.energy(&e).is_finite() && law.energy(&e) >= 0.0);
    }

    #[test]
    fn paper_law_convexity_matches_the_spec_determinant(e in strain()) {
        // Spec Sec. 4: the (a, kappa) block is positive definite iff 5 kappa^2 < a^8 + 3 a^4
        // (Phi_aa > 0 and Phi_gg = 1 always).
        let law = LawKind::Timoshenko.law();
        prop_assume!(law.check(&e).is_ok());
        let a = e.a();
        let margin = a.powi(8) + 3.0 * a.powi(4) - 5.0 * e.kappa * e.kappa;
        prop_assume!(margin.abs() > 1e-9);
        prop_assert_eq!(law.is_convex(&e), margin > 0.0);
    }

    #[test]
    fn linear_laws_are_convex_everywhere(e in strain()) {
        for kind in [LawKind::Linear, LawKind::LinearUnshearable, LawKind::Euler] {
            prop_assert!(kind.law().is_convex(&e));
        }
    }

    #[test]
    fn exact_thickness_law_is_convex_along_pure_bending(k in 0.01f64..10.0) {
        // Spec Sec. 4.2: convex along Rivlin's pure-bending path a^4 = 1 + k^2.
        let a = (1.0 + k * k).powf(0.25);
        let e = Strain::from_stretch(a, 0.0, k);
        prop_assert!(LawKind::TimoshenkoExact.law().is_convex(&e));
        // And its axial force vanishes there (it is Rivlin's solution).
        let n = LawKind::TimoshenkoExact.law().forces(&e).n;
        prop_assert!(n.abs() < 1e-12 * (1.0 + k), "{}", n);
    }
}
