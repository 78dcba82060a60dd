//! The beam laws against the plane-strain strip on the bonded cantilever under a small tip
//! load, `L/H = 5, 10, 20, 40`: how fast each law's tip deflection approaches the strip's.
//!
//! Issue 10 asked for `(H/L)^2`. That cannot hold on a bonded root (between frictionless
//! platens there is no such boundary layer; `docs/strip.md`): the strip's face bonded to the
//! wall (`u = 0`, no Poisson contraction, no warping) stiffens it at *first* order in `H/L`,
//! like a clamp moved about `0.05 H` into the beam, and no section law contains that term
//! (docs/theory.md Sec. 14: `v_strip ~ v_elastica (1 - 0.15 H/L + 1.2 (H/L)^2)` at small load,
//! from an independent 2-D computation). So every law's relative error tends to `+0.15 H/L`
//! and its observed order in `H/L` tends to 1. This test measures both, prints the table
//! (`cargo test -p softbeam-tests --test bonded_root -- --nocapture`), and fails if the order
//! were 2 or the first-order coefficient were not the root's.

use softbeam_scene::{RunResult, SceneFile};

/// Slendernesses `L/H`, each twice the last (the observed order is `log2` of an error ratio).
const SLENDERNESS: [f64; 4] = [5.0, 10.0, 20.0, 40.0];

/// The beam laws compared (scene-file names), cheapest first.
const LAWS: [&str; 6] = [
    "linear-unshearable",
    "linear",
    "euler-bernoulli",
    "timoshenko",
    "timoshenko-exact",
    "consistent",
];

/// `F L^2/EI` of the load: small, so the response is linear to about 1e-4 relative (the
/// deflection is 1/300 of the length) and every law is in its small-strain regime.
const LOAD_EI: f64 = 0.01;

/// Tip deflection `-v/L` of the bonded cantilever at `F L^2/EI = LOAD_EI`. The strip: Q2 /
/// discontinuous P1, 4 elements across, `4 L/H` along, graded 8:1 towards the bonded face.
/// Measured against 8 across (`4 L/H` -> `8 L/H` along): it moves by 2e-4 relative at
/// `L/H = 5` and 4e-5 at 40, 1-2% of the laws' errors below, so the printed orders are good to
/// about 0.03. The laws: 128 cubic elements (32 -> 128 moves their tips by 3e-12 relative).
fn tip_deflection(law: &str, s: f64) -> f64 {
    let res = if law == "plane-strain" {
        format!(
            "elements = {}\nthickness_elements = 4\ngrading = 8.0",
            (4.0 * s) as usize
        )
    } else {
        "elements = 128\norder = 3".to_string()
    };
    let toml = format!(
        "[beam]\nlaw = \"{law}\"\nslenderness = {s:?}\n\
         [supports]\nleft = \"clamped\"\nright = \"free\"\n\
         [[load]]\nkind = \"end-force\"\nat = \"right\"\ndirection = [0.0, -1.0]\n\
         [analysis]\nkind = \"path\"\nmax_load_ei = {LOAD_EI:?}\nmax_points = 20\nmax_step = 1.0\n\
         [resolution]\n{res}\n"
    );
    let scene = SceneFile::from_toml(&toml).unwrap_or_else(|e| panic!("{law} at {s}: {e}"));
    let RunResult::Path(path) = scene.run().unwrap_or_else(|e| panic!("{law} at {s}: {e}")) else {
        panic!("{law} at {s}: not a path");
    };
    let last = path.records.last().expect("a point");
    assert!(
        (last.load_ei - LOAD_EI).abs() < 1e-9,
        "{law} at {s}: stopped at F L^2/EI = {} ({})",
        last.load_ei,
        path.stop
    );
    -last.tip_y
}

#[test]
fn on_a_bonded_root_every_law_approaches_the_strip_at_first_order_in_h_over_l() {
    let strip: Vec<f64> = SLENDERNESS
        .iter()
        .map(|&s| tip_deflection("plane-strain", s))
        .collect();
    // The strip against the inextensible elastica `F L^3 / 3 EI` (i.e. `-v/L = LOAD_EI / 3`):
    // its expansion in H/L, printed beside the theory's 1 - 0.15 H/L + 1.2 (H/L)^2.
    println!("L/H | strip -v/L | strip / elastica - 1 | theory Sec. 14");
    for (s, v) in SLENDERNESS.iter().zip(&strip) {
        let theory = -0.15 / s + 1.2 / (s * s);
        println!(
            "{s} | {v:.9} | {:+.4e} | {theory:+.4e}",
            v / (LOAD_EI / 3.0) - 1.0
        );
    }
    println!("law | error at L/H = 5, 10, 20, 40 | observed order 5->10, 10->20, 20->40 | (L/H) error at 40");
    for law in LAWS {
        let err: Vec<f64> = SLENDERNESS
            .iter()
            .zip(&strip)
            .map(|(&s, vs)| tip_deflection(law, s) / vs - 1.0)
            .collect();
        let orders: Vec<f64> = err.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        let scaled = SLENDERNESS[3] * err[3];
        println!(
            "{law} | {} | {} | {scaled:.4}",
            err.iter()
                .map(|e| format!("{:+.4}%", 100.0 * e))
                .collect::<Vec<_>>()
                .join(", "),
            orders
                .iter()
                .map(|o| if o.is_finite() {
                    format!("{o:.2}")
                } else {
                    "sign change".to_string()
                })
                .collect::<Vec<_>>()
                .join(", "),
        );
        // At L/H = 40 every law is more flexible than the strip by the root's first-order
        // term, 0.15 H/L, give or take its own second-order terms: these are at most
        // 1.4 (H/L)^2 (the consistent law's shear term; 0.035 H/L here) plus the strip's
        // 1.2 (H/L)^2 (0.03 H/L). So (L/H) err must lie in 0.15 +- 0.07; an O((H/L)^2)
        // error would give at most 0.07.
        assert!(
            (scaled - 0.15).abs() < 0.07,
            "{law}: (L/H) err at L/H = 40 is {scaled}, not the bonded root's 0.15"
        );
        // A law whose own second-order terms do not cancel the root's (the shearable ones, all
        // but the two unshearable laws, where shear and root terms change sign between
        // L/H = 5 and 10): the error falls at first order between 20 and 40 (measured 0.95;
        // 2 for an O((H/L)^2) error; the band is the 1/(L/H) correction of 0.15 seen at 20).
        if !law.contains("unshearable") && law != "euler-bernoulli" {
            assert!(
                (orders[2] - 1.0).abs() < 0.2,
                "{law}: observed order 20 -> 40 is {}",
                orders[2]
            );
        }
    }
}
