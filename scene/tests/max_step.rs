//! `analysis.max_step`: a smaller continuation step gives more points on the same path; without
//! it the default trace is smooth (at most `SMOOTH_ROTATION_STEP` of end rotation per step,
//! plus the quarter a step may exceed it by before it is rejected).

use softbeam_scene::{RunResult, SceneFile};

fn scene(extra: &str) -> String {
    format!(
        r#"
[beam]
law = "timoshenko"
slenderness = 10.0
[supports]
left = "pinned"
right = "sliding"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
kind = "post-buckling"
max_end_rotation = 1.0
max_points = 2000
{extra}
[resolution]
elements = 16
"#
    )
}

fn path(extra: &str) -> softbeam_scene::PathResult {
    match SceneFile::from_toml(&scene(extra)).unwrap().run().unwrap() {
        RunResult::Path(p) => p,
        other => panic!("{other:?}"),
    }
}

#[test]
fn smaller_steps_give_more_points_on_the_same_path() {
    let coarse = path("max_step = 1.0");
    let fine = path("max_step = 0.01");
    assert!(
        fine.records.len() >= 4 * coarse.records.len(),
        "{} vs {}",
        fine.records.len(),
        coarse.records.len()
    );
    // Both end on the monitor bound, localised to ~1e-9: same end state.
    let (a, b) = (coarse.records.last().unwrap(), fine.records.last().unwrap());
    assert!(
        (a.load - b.load).abs() < 1e-8 * a.load,
        "{} vs {}",
        a.load,
        b.load
    );
    assert!((a.mid_deflection - b.mid_deflection).abs() < 1e-8);
}

#[test]
fn the_default_trace_bounds_the_rotation_step_and_ends_where_the_explicit_one_does() {
    let smooth = path("");
    let coarse = path("max_step = 1.0");
    let bound = softbeam_scene::run::SMOOTH_ROTATION_STEP * 1.25;
    let largest = |p: &softbeam_scene::PathResult| {
        p.records
            .windows(2)
            .map(|w| (w[1].tip_rotation - w[0].tip_rotation).abs())
            .fold(0.0f64, f64::max)
    };
    assert!(largest(&smooth) <= bound, "{}", largest(&smooth));
    assert!(
        largest(&coarse) > 5.0 * bound,
        "not vacuous: {}",
        largest(&coarse)
    );
    // 1 rad at <= 0.025 rad per step.
    assert!(smooth.records.len() >= 41, "{}", smooth.records.len());
    let (a, b) = (
        smooth.records.last().unwrap(),
        coarse.records.last().unwrap(),
    );
    assert!(
        (a.load - b.load).abs() < 1e-8 * a.load,
        "{} vs {}",
        a.load,
        b.load
    );
}

#[test]
fn max_step_out_of_range_is_refused_naming_the_key() {
    for bad in ["0.0", "-1.0", "1e9", "nan"] {
        let e = SceneFile::from_toml(&scene(&format!("max_step = {bad}")))
            .and_then(|s| s.plan())
            .unwrap_err();
        assert!(e.to_string().contains("analysis.max_step"), "{bad}: {e}");
    }
}

/// `analysis.predictor`: absent, the third-order predictor on this beam
/// (`Predictor::Auto`); `2` the second-order one, `3` the third-order one. The two orders end
/// at the same state, on the monitor bound localised to ~1e-9 (the same tolerance as above);
/// absent and `3` are the same run.
#[test]
fn the_two_predictor_orders_end_at_the_same_state_and_the_default_is_the_third() {
    let default = path("");
    let second = path("predictor = 2");
    let third = path("predictor = 3");
    let (a, b) = (
        second.records.last().unwrap(),
        third.records.last().unwrap(),
    );
    assert!(
        (a.load - b.load).abs() < 1e-8 * a.load,
        "{} vs {}",
        a.load,
        b.load
    );
    assert!((a.mid_deflection - b.mid_deflection).abs() < 1e-8);
    let loads =
        |p: &softbeam_scene::PathResult| -> Vec<f64> { p.records.iter().map(|r| r.load).collect() };
    assert_eq!(loads(&default), loads(&third));
    assert_ne!(
        loads(&second),
        loads(&third),
        "the two orders step differently"
    );
}

#[test]
fn a_predictor_order_other_than_2_or_3_names_the_key() {
    for (extra, kind) in [
        ("predictor = 4", "post-buckling"),
        ("predictor = 3", "critical"),
    ] {
        let text = scene(extra).replace("kind = \"post-buckling\"", &format!("kind = \"{kind}\""));
        let text = if kind == "critical" {
            text.replace("max_end_rotation = 1.0\nmax_points = 2000\n", "")
        } else {
            text
        };
        let err = match SceneFile::from_toml(&text) {
            Err(e) => e.to_string(),
            Ok(f) => f.run().map(|_| ()).expect_err(extra).to_string(),
        };
        assert!(err.contains("analysis.predictor"), "{kind}: {err}");
    }
}
