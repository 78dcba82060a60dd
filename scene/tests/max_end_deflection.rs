//! `analysis.max_end_deflection`: a path stops where `|v(L)|` reaches the bound (the sway of a
//! column between platens, whose end rotations are held, so `max_end_rotation` cannot bound
//! it); not with `max_end_rotation`, not on a critical analysis.

use softbeam_scene::{RunResult, SceneFile};

fn scene(analysis: &str) -> String {
    format!(
        r#"
[beam]
law = "linear"
slenderness = 10.0
[supports]
left = "platen"
right = "platen"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
{analysis}
[resolution]
elements = 8
"#
    )
}

#[test]
fn platen_post_buckling_stops_at_the_sway() {
    let sf = SceneFile::from_toml(&scene(
        "kind = \"post-buckling\"\nmax_end_deflection = 0.25\nmax_points = 2000",
    ))
    .unwrap();
    let RunResult::Path(p) = sf.run().unwrap() else {
        panic!("not a path")
    };
    let end = p.records.last().unwrap();
    assert!(
        (end.tip_y.abs() - 0.25).abs() < 1e-9,
        "{}: {}",
        end.tip_y,
        p.stop
    );
    assert!(p.stop.contains("monitor bound"), "{}", p.stop);
    assert!(p.records.iter().all(|r| r.tip_rotation == 0.0));
}

#[test]
fn bad_uses_are_refused_naming_the_key() {
    for (analysis, why) in [
        (
            "kind = \"post-buckling\"\nmax_end_deflection = 0.2\nmax_end_rotation = 0.5",
            "not both",
        ),
        (
            "kind = \"critical\"\nmax_end_deflection = 0.2",
            "applies only",
        ),
        ("kind = \"post-buckling\"\nmax_end_deflection = -1.0", "> 0"),
    ] {
        let e = SceneFile::from_toml(&scene(analysis))
            .and_then(|sf| sf.plan().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("analysis.max_end_deflection") && e.contains(why),
            "{analysis}: {e}"
        );
    }
}
