//! Linear (small-strain) critical loads: Reissner's extensible shearable elastica, Haringx,
//! Engesser, and the extensible unshearable column (spec Sec. 8 example values).

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::analytic::buckling::{closed_form, engesser, haringx, Support};
use softbeam_model::LawKind;
use softbeam_tests::{read, rel};
use std::f64::consts::PI;

/// The data carry 7 significant digits.
const DIGITS7: f64 = 5e-7;

#[test]
fn linear_members_match_the_published_formulas() {
    for row in read("shear_corrected.csv") {
        let s = row["slenderness"].unwrap();
        let ex = |k: &str| row[k].unwrap();
        let lin = closed_form(LawKind::Linear, Support::Pinned, s, 1)
            .unwrap()
            .load;
        assert!(rel(lin, ex("extensible_shearable")) < DIGITS7, "{lin}");
        let un = closed_form(LawKind::LinearUnshearable, Support::Pinned, s, 1)
            .unwrap()
            .load;
        assert!(rel(un, ex("extensible_unshearable")) < DIGITS7, "{un}");
        assert!(rel(haringx(s, PI), ex("haringx")) < DIGITS7);
        assert!(rel(engesser(s, PI), ex("engesser")) < DIGITS7);
        // The discrete Reissner elastica (quadratic elements, 64: error ~2e-8).
        let sc = Scene::column(
            LawKind::Linear,
            s,
            ColumnSupports::Pinned,
            Resolution {
                elements: 64,
                order: 2,
            },
        );
        let d = Discretisation::new(&sc).unwrap();
        let p = critical_points(&d, 1, &CriticalOptions::default())
            .unwrap()
            .points[0]
            .p;
        assert!(rel(p, ex("extensible_shearable")) < DIGITS7, "discrete {p}");
    }
}
