//! The `--tolerance` chooser on paths (a cantilever under a dead tip force, the pinned column's
//! post-buckling branch) with the PLACEHOLDER reference (`strip: false`: `timoshenko-exact`
//! converged; the strip reference is too slow for a debug-build test); these tests check the chooser against that
//! reference independently: the chosen path's end point (at the load bound / rotation bound,
//! exactly hit by the continuation) is within T of a fine `timoshenko-exact` run made here
//! (128 elements of order 4), quantity by quantity, normalised as the chooser does (by the
//! largest |value| on the path, here the end value since the paths are monotone).

use softbeam_cli::choose::{choose, ChooseOptions};
use softbeam_cli::{RunResult, SceneFile, TraceRecord};

fn cantilever(s: f64, load_ei: f64) -> String {
    format!(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = {s:?}
        [supports]
        left = "clamped"
        right = "free"
        [[load]]
        kind = "end-force"
        at = "right"
        direction = [0.0, -1.0]
        [analysis]
        kind = "path"
        max_load_ei = {load_ei:?}
        "#
    )
}

fn last(text: &str, law: Option<(&str, usize, usize)>) -> TraceRecord {
    let mut t: toml::Table = toml::from_str(text).unwrap();
    if let Some((law, n, p)) = law {
        t["beam"]["law"] = toml::Value::String(law.into());
        let mut r = toml::Table::new();
        r.insert("elements".into(), toml::Value::Integer(n as i64));
        r.insert("order".into(), toml::Value::Integer(p as i64));
        t.insert("resolution".into(), toml::Value::Table(r));
    }
    let RunResult::Path(p) = SceneFile::from_table(&t).unwrap().run().unwrap() else {
        panic!("not a path")
    };
    p.records.last().unwrap().clone()
}

fn check(text: &str, t: f64) {
    let table: toml::Table = toml::from_str(text).unwrap();
    let opts = ChooseOptions {
        strip: false,
        ..ChooseOptions::default()
    };
    let c = choose(&table, t, &opts).unwrap();
    eprintln!(
        "T = {t:e}: {} n = {:?} order {:?} ({} unknowns), model {:.2e}, disc {:.2e}, {} runs, {:.2} s; {}",
        c.law, c.elements, c.order, c.unknowns, c.model_error, c.discretisation_error, c.runs, c.seconds, c.reference
    );
    eprintln!("  law model errors: {:?}", c.law_errors);
    assert!(c.met, "{}", c.outcome);
    assert!(c.reference.starts_with("PLACEHOLDER"));
    let RunResult::Path(p) = &c.result else {
        panic!("not a path")
    };
    // A scene without `analysis.max_step`: the chosen trace is reported with the default
    // smooth steps (at most `SMOOTH_ROTATION_STEP`, plus the quarter a step may exceed it by),
    // although the chooser's own runs take the library's steps.
    let written: toml::Table = toml::from_str(text).unwrap();
    if written["analysis"].get("max_step").is_none() {
        let largest = p
            .records
            .windows(2)
            .map(|w| (w[1].tip_rotation - w[0].tip_rotation).abs())
            .fold(0.0f64, f64::max);
        let bound = 1.25 * softbeam_cli::run::SMOOTH_ROTATION_STEP;
        assert!(largest <= bound, "largest rotation step {largest}");
        assert!(c.scene["analysis"].get("max_step").is_none());
    }
    let got = p.records.last().unwrap();
    let fine = last(text, Some(("timoshenko-exact", 128, 4)));
    for (name, a, b) in [
        ("load", got.load, fine.load),
        ("tip_x", got.tip_x, fine.tip_x),
        ("tip_y", got.tip_y, fine.tip_y),
        ("tip_rotation", got.tip_rotation, fine.tip_rotation),
        ("mid_deflection", got.mid_deflection, fine.mid_deflection),
    ] {
        if b.abs() < 1e-12 {
            continue; // zero by the supports (tip_y on a roller)
        }
        let e = (a.abs() - b.abs()).abs() / b.abs();
        assert!(e <= t, "{name}: {a} vs {b}: {e:e} > T = {t:e}");
    }
}

#[test]
fn cantilever_l_h_10_load_2() {
    let text = cantilever(10.0, 2.0);
    for t in [1e-2, 1e-3] {
        check(&text, t);
    }
}

fn post_buckling(s: f64, rotation: f64) -> String {
    format!(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = {s:?}
        [supports]
        left = "pinned"
        right = "sliding"
        [[load]]
        kind = "end-force"
        [analysis]
        kind = "post-buckling"
        max_end_rotation = {rotation:?}
        "#
    )
}

#[test]
fn pinned_post_buckling_l_h_10() {
    let text = post_buckling(10.0, 0.5);
    for t in [1e-2, 1e-3] {
        check(&text, t);
    }
}

/// A column between platens post-buckled to a sway `|v(L)|` (`max_end_deflection`): its end
/// rotations are held at 0, so the chooser's parameter is the sway. Before it was, no variant
/// of this scene had comparable quantities and the chooser failed ("the reference could not be
/// computed").
fn platen_post_buckling(s: f64, sway: f64) -> String {
    format!(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = {s:?}
        [supports]
        left = "platen"
        right = "platen"
        [[load]]
        kind = "end-force"
        at = "right"
        direction = [-1.0, 0.0]
        [analysis]
        kind = "post-buckling"
        max_end_deflection = {sway:?}
        max_step = 0.1
        "#
    )
}

#[test]
fn platen_post_buckling_by_sway() {
    let text = platen_post_buckling(10.0, 0.3);
    // The bound is hit exactly.
    let end = last(&text, Some(("linear", 8, 2)));
    assert!((end.tip_y.abs() - 0.3).abs() < 1e-9, "{}", end.tip_y);
    assert_eq!(end.tip_rotation, 0.0);
    let table: toml::Table = toml::from_str(&text).unwrap();
    let opts = ChooseOptions {
        strip: false,
        max_elements: 64,
        ..ChooseOptions::default()
    };
    let t = 1e-2;
    let c = choose(&table, t, &opts).unwrap();
    eprintln!("{}", c.line());
    assert!(c.met, "{}", c.outcome);
    let RunResult::Path(p) = &c.result else {
        panic!("not a path")
    };
    let got = p.records.last().unwrap();
    let fine = last(&text, Some(("timoshenko-exact", 128, 4)));
    for (name, a, b) in [
        ("load", got.load, fine.load),
        ("tip_x", got.tip_x, fine.tip_x),
        ("mid_deflection", got.mid_deflection, fine.mid_deflection),
    ] {
        let e = (a.abs() - b.abs()).abs() / b.abs();
        assert!(e <= t, "{name}: {a} vs {b}: {e:e} > T = {t:e}");
    }
}
