//! The localisation floor of the slender elastica's second branch point (pinned, linear
//! unshearable law, L/H = 1e3, 32 Hermite elements, to 150 degrees; `tests/lagged_tangents.rs`):
//! 18 runs that step differently (exact, default and aggressive lags; second- and third-order
//! predictors; `ds0` 0.005 and 0.0049, `ds_max` 0.01 and 0.0099) print the branch point's load,
//! and the spread of all of them, relative to the load and to `P_cr`. 2026-12-25: 3.1e-8 of the
//! load, 6.8e-8 of `P_cr` (the test's tolerance is 1e-7 of `P_cr`).
//!
//! `cargo run --release -p softbeam-bifurcation --example branch_point_floor`

use softbeam_bifurcation::continuation::{
    fundamental_critical_state, switch_from_critical, ContinuationOptions, MonitorBound, Predictor,
    Quantity,
};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::LawKind;

fn main() {
    let scene = Scene::column(
        LawKind::LinearUnshearable,
        1e3,
        ColumnSupports::Pinned,
        Resolution {
            elements: 32,
            order: 2,
        },
    );
    let d = Discretisation::new(&scene).expect("valid scene");
    let crit = fundamental_critical_state(&d, 1).expect("critical state");
    let mut loads = Vec::new();
    for predictor in [Predictor::SecondOrder, Predictor::ThirdOrder] {
        for lag in [
            0.0,
            ContinuationOptions::default().lagged_tangent_step,
            1e-3,
        ] {
            for (ds0, ds_max) in [(0.005, 0.01), (0.0049, 0.01), (0.005, 0.0099)] {
                let opts = ContinuationOptions {
                    ds0,
                    ds_max,
                    max_points: 3000,
                    monitor: Some(MonitorBound {
                        quantity: Quantity::Rotation { at: 0.0 },
                        bound: 150f64.to_radians(),
                    }),
                    lagged_tangent_step: lag,
                    predictor,
                    ..Default::default()
                };
                let br = switch_from_critical(&d, &crit, 1.0, opts)
                    .expect("switch")
                    .run();
                let found: Vec<f64> = br
                    .specials()
                    .filter(|(p, _)| p.step > 0)
                    .map(|(p, _)| p.p)
                    .collect();
                println!("{predictor:?}, lag {lag:e}, ds0 {ds0}, ds_max {ds_max}: {found:?}");
                loads.extend(found);
            }
        }
    }
    let lo = loads.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = loads.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "{} branch points; spread {:.2e} of the load, {:.2e} of P_cr",
        loads.len(),
        (hi - lo) / lo,
        (hi - lo) / crit.p
    );
}
