//! Labels of a plane-strain path past its elements' spurious onset (`PathResult::note`): the
//! platen column L/H 10 on 80 x 4 Q2 elements (onset 0.1975), post-buckled past 90 degrees of
//! sway. That every index rise on this branch lies past the onset is checked in
//! `softbeam-bifurcation`'s `plane_strain` tests; here, that the records claim nothing there.

use softbeam_scene::{RunResult, SceneFile};

const SCENE: &str = r#"
[beam]
law = "plane-strain"
slenderness = 10.0
[supports]
left = "platen"
right = "platen"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
kind = "post-buckling"
mode = 1
max_points = 45
max_step = 0.1
[resolution]
elements = 80
thickness_elements = 4
"#;

#[test]
fn past_the_spurious_onset_a_strip_path_claims_no_stability_and_no_branch_point() {
    let p = match SceneFile::from_toml(SCENE).unwrap().run().unwrap() {
        RunResult::Path(p) => p,
        other => panic!("{other:?}"),
    };
    // Measured: the strain passes the onset at step 34 (sway 0.748; 90 degrees is 0.763);
    // the discretisation's index rises to 4 by step 44.
    let first = p
        .records
        .iter()
        .position(|r| r.stable.is_none())
        .expect("the path passes the onset");
    assert!(first > 10, "{first}");
    let before = &p.records[..first];
    assert_eq!(before[0].special, Some("branch_point"));
    // The start, a localised branch point, may carry either neighbour's index.
    assert!(before[1..].iter().all(|r| r.stable == Some(true)));
    let after = &p.records[first..];
    assert!(after
        .iter()
        .all(|r| r.stable.is_none() && r.special != Some("branch_point")));
    let note = p.note.expect("a note");
    assert!(
        note.contains(&format!("(the first: step {first},")),
        "{note}"
    );
    assert!(note.contains("stability index rises from 0 to"), "{note}");
}

#[test]
fn a_beam_path_has_no_note() {
    let beam = SCENE
        .replace("plane-strain", "timoshenko")
        .replace("thickness_elements = 4\n", "");
    match SceneFile::from_toml(&beam).unwrap().run().unwrap() {
        RunResult::Path(p) => {
            assert!(p.note.is_none(), "{:?}", p.note);
            assert!(p.records.iter().all(|r| r.stable.is_some()));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_step_past_the_onset_does_not_cross_a_fold_onto_another_branch() {
    // The bonded strip cantilever of docs/strip.md (L/H 5, 40 x 8 graded 8:1, tip force to
    // F L^2/EI = 10): its corner passes the spurious onset at step 21 and the branch turns at
    // F L^2/EI = 4.9124 (full localisation of the index changes found that fold, and so do the
    // continuity checks that replace it). With no check, the step from 4.87 went to 5.07 on
    // another branch and the path ran on to an inverted element at 5.53 without a fold. The
    // bound 5.0 lies between the fold and the crossed step.
    let toml = r#"
[beam]
law = "plane-strain"
slenderness = 5.0
[supports]
left = "clamped"
right = "free"
[[load]]
kind = "end-force"
at = "right"
direction = [0.0, -1.0]
[analysis]
kind = "path"
max_load_ei = 10.0
max_points = 80
[resolution]
elements = 40
thickness_elements = 8
grading = 8.0
"#;
    let p = match SceneFile::from_toml(toml).unwrap().run().unwrap() {
        RunResult::Path(p) => p,
        other => panic!("{other:?}"),
    };
    let fold = p
        .records
        .iter()
        .position(|r| r.special == Some("fold"))
        .expect("a fold");
    let peak = p.records[..=fold]
        .iter()
        .map(|r| r.load_ei)
        .fold(0.0, f64::max);
    assert!(
        peak < 5.0,
        "the path reached F L^2/EI = {peak} before its fold"
    );
    assert!(p.note.is_some());
}

const PLATEN_CRITICAL: &str = r#"
[beam]
law = "plane-strain"
slenderness = 5.0
[supports]
left = "platen"
right = "platen"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
kind = "critical"
method = "discrete"
mode = 3
"#;

fn critical(scene: &str) -> softbeam_scene::run::CriticalResult {
    match SceneFile::from_toml(scene).unwrap().run().unwrap() {
        RunResult::Critical(c) => c,
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_scene_critical_analysis_refines_across_the_thickness_like_the_cli() {
    // Mode 3 of the platen column L/H = 5 on the default 20 x 4 square Q2 elements is the
    // elements' own instability at strain 0.236 (past their onset 0.2275, -24.6%); without
    // resolution.thickness_elements the scene is searched again on 20 x 8 (onset 0.3175),
    // which finds the slab's mode (strain 0.280) to -1.8e-5, as `softbeam critical` does.
    // Tolerance 1e-4: the strip's default accuracy; the spurious point is 25% off.
    let c = critical(PLATEN_CRITICAL);
    assert_eq!(c.outcome, "ok");
    assert_eq!(c.thickness_elements, Some(8));
    assert_eq!(c.strip_element, Some("quadrilateral"));
    let slab =
        softbeam_model::slab::slab_critical(softbeam_model::Support::Pinned, 5.0, 3).unwrap();
    let p = c.points[0].load;
    assert!((p / slab.load - 1.0).abs() < 1e-4, "{p} vs {}", slab.load);
    // An explicit mesh is exactly that mesh: NOT verified on 20 x 4.
    let c = critical(&format!(
        "{PLATEN_CRITICAL}[resolution]\nthickness_elements = 4\n"
    ));
    assert!(
        c.outcome.starts_with("NOT verified: mode 3 at strain 0.23"),
        "{}",
        c.outcome
    );
    assert_eq!(c.thickness_elements, Some(4));
    // When no mesh up to 32 across is enough, the meshes tried are named (L/H = 1, mode 1:
    // strain 0.409 past the onset of every mesh of 8 along up to 32 across).
    let c = critical(
        &PLATEN_CRITICAL
            .replace("slenderness = 5.0", "slenderness = 1.0")
            .replace("mode = 3", "mode = 1"),
    );
    assert!(
        c.outcome
            .contains("meshes tried (along x across): 8 x 4, 8 x 8, 8 x 16, 8 x 32;"),
        "{}",
        c.outcome
    );
    assert_eq!(c.thickness_elements, Some(32));
}
