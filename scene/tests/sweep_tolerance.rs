//! Sweeps with a tolerance (`softbeam_scene::sweep::sweep_tolerance`), the library's
//! `analysis.tolerance` (`SceneFile::run`) and the platen column's exact reference.
//!
//! The sweep test is the discrete pinned column over L/H = 3..40, whose exact answer is the
//! slab's closed form (theory Sec. 9), so every row can be checked independently of the
//! chooser. Tolerance T = 1e-2: large enough that the cheap laws meet it at the slender end
//! and small enough that they do not at the stubby end (the chosen law must change with L/H).
//! The chooser is limited (orders 2-3, 2..=16 elements) to keep the debug-build test short;
//! the brute force below re-chooses every reused point itself with the same options.

use softbeam_model::slab::slab_critical;
use softbeam_model::Support;
use softbeam_scene::choose::{choose, ChooseOptions};
use softbeam_scene::range::parse_vary;
use softbeam_scene::sweep::{self, Sampling, Tolerance};
use softbeam_scene::{RunError, RunResult, SceneFile};
use std::sync::atomic::AtomicBool;

fn column(supports: (&str, &str), method: &str) -> toml::Table {
    toml::from_str(&format!(
        r#"
        [beam]
        law = "timoshenko"
        slenderness = 10.0
        [supports]
        left = "{}"
        right = "{}"
        [[load]]
        kind = "end-force"
        [analysis]
        kind = "critical"
        method = "{method}"
        "#,
        supports.0, supports.1
    ))
    .unwrap()
}

fn small() -> ChooseOptions {
    ChooseOptions {
        orders: vec![2, 3],
        min_elements: 2,
        max_elements: 16,
        ..ChooseOptions::default()
    }
}

fn col(t: &sweep::SweepTable, name: &str) -> usize {
    t.columns
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", t.columns))
}

fn load_of(r: &RunResult) -> f64 {
    match r {
        RunResult::Critical(c) => c.points[0].load,
        RunResult::Path(_) => panic!("not critical"),
    }
}

#[test]
fn sampling_is_the_corners_and_every_kth_point() {
    let vary = [
        parse_vary("beam.slenderness=1:10:10").unwrap(),
        parse_vary("supports.right=sliding,free").unwrap(),
    ];
    let g = Sampling::new(&vary, 4);
    // Slenderness indices 0, 4, 8, 9 are sampled; the support (not numeric) at every value.
    let sampled: Vec<usize> = (0..20).filter(|&i| g.is_sampled(i)).collect();
    assert_eq!(sampled, vec![0, 1, 8, 9, 16, 17, 18, 19]);
    // Point (slenderness index 5, free) = 11: between indices 4 and 8, same support.
    assert_eq!(g.corners(11), vec![9, 17]);
    assert_eq!(g.corners(8), vec![8]);
    // k = 1: everything sampled.
    assert!((0..20).all(|i| Sampling::new(&vary, 1).is_sampled(i)));
}

#[test]
fn slenderness_sweep_changes_law_and_reused_rows_match_their_own_choice() {
    let t_rel = 1e-2;
    let base = column(("pinned", "sliding"), "discrete");
    let vary = [parse_vary("beam.slenderness=3:40:12:log").unwrap()];
    let tol = Tolerance {
        tolerance: t_rel,
        every: 4,
        choose: small(),
    };
    let (table, summary) =
        sweep::sweep_tolerance(&base, &vary, &tol, &AtomicBool::new(false)).unwrap();
    assert!(table.complete && table.rows.len() == 12);
    let (law, how, from, load, met, me, de) = (
        col(&table, "law"),
        col(&table, "choice"),
        col(&table, "estimates_from"),
        col(&table, "critical_load"),
        col(&table, "tolerance_met"),
        col(&table, "model_error"),
        col(&table, "discretisation_error"),
    );
    let hows: Vec<&str> = table
        .rows
        .iter()
        .map(|r| r[how].as_str().unwrap())
        .collect();
    // Indices 0, 4, 8 and the last (11) are the sample.
    for (i, h) in hows.iter().enumerate() {
        assert_eq!(*h == "sampled", [0, 4, 8, 11].contains(&i), "row {i}: {h}");
    }
    assert_eq!(
        (summary.sampled, summary.reused + summary.chosen),
        (4, 8),
        "{summary:?}"
    );
    assert!(summary.reused > 0, "nothing reused: {hows:?}");
    assert!(summary.choosing_share > 0.0 && summary.choosing_share <= 1.0);
    // The chosen law changes with L/H: the stubby end needs a richer law than the slender end.
    let laws: Vec<&str> = table
        .rows
        .iter()
        .map(|r| r[law].as_str().unwrap())
        .collect();
    assert_ne!(laws[0], laws[11], "{laws:?}");
    for (i, r) in table.rows.iter().enumerate() {
        let s = r[0].as_f64().unwrap();
        assert!(
            r[me].as_f64().is_some() && r[de].as_f64().is_some(),
            "row {i}"
        );
        let slab = slab_critical(Support::Pinned, s, 1).unwrap().load;
        let p = r[load].as_f64().unwrap();
        if r[met].as_bool() == Some(true) {
            // Independent of the chooser: the exact answer.
            assert!(
                (p / slab - 1.0).abs() <= t_rel,
                "row {i} (L/H = {s}): {p} vs slab {slab}"
            );
        }
        if hows[i] != "reused" {
            continue;
        }
        // Brute force: the point chosen itself, with the same options.
        let mut t = base.clone();
        sweep::set_key(&mut t, "beam.slenderness", toml::Value::Float(s)).unwrap();
        let own = choose(&t, t_rel, &small()).unwrap();
        let q = load_of(&own.result);
        assert!(
            (p / q - 1.0).abs() <= t_rel,
            "reused row {i} (L/H = {s}): {p} vs its own choice {q} ({})",
            own.law
        );
        // It carries the worse of its two sampled neighbours' estimates.
        let f = r[from].as_str().unwrap();
        let nb: Vec<usize> = f
            .trim_start_matches("worst of sampled points ")
            .split(';')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(nb.len(), 2, "{f}");
        assert!(nb[0] < i && i < nb[1], "{f}");
        let worst = nb
            .iter()
            .map(|&j| table.rows[j][me].as_f64().unwrap())
            .fold(0.0, f64::max);
        assert_eq!(r[me].as_f64(), Some(worst));
        assert_eq!(r[law], table.rows[nb[0]][law]);
        assert_eq!(r[law], table.rows[nb[1]][law]);
    }
}

#[test]
fn chosen_keys_cannot_be_varied() {
    let base = column(("pinned", "sliding"), "analytic");
    for key in ["beam.law=eb,timoshenko", "resolution.elements=4,8"] {
        let vary = [parse_vary(key).unwrap()];
        let e =
            sweep::sweep_tolerance(&base, &vary, &Tolerance::new(1e-2), &AtomicBool::new(false))
                .unwrap_err();
        assert!(
            e.to_string().contains(key.split('=').next().unwrap()),
            "{e}"
        );
    }
}

#[test]
fn the_library_sweep_honours_analysis_tolerance() {
    // The closed-form column (cheap): analysis.tolerance switches the sweep to choosing.
    let mut base = column(("pinned", "sliding"), "analytic");
    sweep::set_key(&mut base, "analysis.tolerance", toml::Value::Float(1e-2)).unwrap();
    let vary = [parse_vary("beam.slenderness=5:40:6:log").unwrap()];
    let t = sweep::sweep(&base, &vary, &AtomicBool::new(false)).unwrap();
    let s = t.tolerance.as_ref().expect("a tolerance summary");
    assert_eq!(s.sampled + s.reused + s.chosen, 6);
    let law = col(&t, "law");
    assert!(t.rows.iter().all(|r| r[law].is_string()));
}

#[test]
fn scene_file_run_honours_analysis_tolerance() {
    // Euler's closed form at L/H = 5 is about 3% above the slab; T = 1e-2 must replace it.
    let text = r#"
        beam = { law = "euler", slenderness = 5.0 }
        supports = { left = "pinned", right = "sliding" }
        load = [{ kind = "end-force" }]
        analysis = { kind = "critical", tolerance = 1e-2 }
    "#;
    let slab = slab_critical(Support::Pinned, 5.0, 1).unwrap().load;
    let sf = SceneFile::from_toml(text).unwrap();
    let as_written = load_of(&sf.plan().unwrap().run().unwrap());
    assert!((as_written / slab - 1.0).abs() > 1e-2);
    let chosen = load_of(&sf.run().unwrap());
    assert!((chosen / slab - 1.0).abs() <= 1e-2, "{chosen} vs {slab}");
    let (r, c) = sf.run_with_choice().unwrap();
    let c = c.expect("a choice");
    assert!(c.met && c.law != "euler");
    assert_eq!(load_of(&r), chosen);
    // An unmet tolerance is an error, not a result.
    let unmet = SceneFile::from_toml(&text.replace("1e-2", "1e-9").replace("5.0", "2.0")).unwrap();
    match unmet.run() {
        Err(RunError::Runtime(m)) => assert!(m.contains("NOT met"), "{m}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn platen_column_uses_the_slab_closed_form() {
    // Platen + platen, axial end force: the slab between platens is exact (theory Sec. 9.2,
    // 14) and the beam laws' platen column buckles at the pinned load. T = 1e-2 at L/H = 10
    // and 20 (the cheap laws meet it; the reference must not be the strip, whose 3-level
    // ladder alone would take seconds in a debug build).
    for s in [10.0, 20.0] {
        let mut base = column(("platen", "platen"), "discrete");
        sweep::set_key(&mut base, "beam.slenderness", toml::Value::Float(s)).unwrap();
        let c = choose(&base, 1e-2, &small()).unwrap();
        assert!(
            c.reference.contains("exact slab") && c.reference.contains("platen"),
            "{}",
            c.reference
        );
        assert!(c.met, "{}", c.outcome);
        let slab = slab_critical(Support::Pinned, s, 1).unwrap().load;
        let p = load_of(&c.result);
        assert!((p / slab - 1.0).abs() <= 1e-2, "L/H = {s}: {p} vs {slab}");
    }
    // Modes 2 and 3 against the slab's, and the load at the left end (pointing +x).
    let mut base = column(("platen", "platen"), "discrete");
    sweep::set_key(&mut base, "analysis.mode", toml::Value::Integer(2)).unwrap();
    sweep::set_key(&mut base, "analysis.count", toml::Value::Integer(2)).unwrap();
    sweep::set_key(&mut base, "load.0.at", toml::Value::String("left".into())).unwrap();
    let c = choose(&base, 1e-2, &small()).unwrap();
    assert!(c.reference.contains("platen"), "{}", c.reference);
    let RunResult::Critical(r) = &c.result else {
        panic!()
    };
    for (v, n) in r.points.iter().zip([2, 3]) {
        let slab = slab_critical(Support::Pinned, 10.0, n).unwrap().load;
        assert!(
            (v.load / slab - 1.0).abs() <= 1e-2,
            "mode {n}: {} vs {slab}",
            v.load
        );
    }
}

#[test]
fn platen_column_tight_tolerance_is_met_by_the_q4_strip() {
    // No beam law meets 1e-6 on the platen column's critical load (their model errors against
    // the slab are 1e-5 and more at L/H = 5); the strip does, checked against the slab's closed
    // form (the exact answer between platens). Measured against it (`softbeam run` of this
    // scene with `--tolerance`): Q2 10 x 2 2.3e-4, Q4 3 x 2 2.3e-6, Q4 6 x 4 6.0e-9; Q2 20 x 4
    // (between the two Q4 levels in unknowns) 4.6e-5 (`critical --model plane-strain`): so
    // the cheapest level within T/2 is Q4 6 x 4.
    let mut base = column(("platen", "platen"), "discrete");
    sweep::set_key(&mut base, "beam.slenderness", toml::Value::Float(5.0)).unwrap();
    let t = 1e-6;
    let c = choose(&base, t, &small()).unwrap();
    assert!(c.met, "{}", c.outcome);
    assert_eq!(c.law, "plane-strain", "{}", c.line());
    assert_eq!(
        (c.elements, c.thickness_elements, c.order),
        (Some(6), Some(4), Some(4)),
        "{}",
        c.line()
    );
    assert!(c.line().contains("Q4 elements"), "{}", c.line());
    let slab = slab_critical(Support::Pinned, 5.0, 1).unwrap().load;
    let p = load_of(&c.result);
    assert!((p / slab - 1.0).abs() <= t / 2.0, "{p} vs {slab}");
    assert!((c.discretisation_error - (p / slab - 1.0).abs()).abs() <= 1e-12);
}

#[test]
fn platen_strip_levels_are_ordered_by_unknowns() {
    // The levels are sorted by an estimate of their unknowns; the order must be that of the
    // strip discretisations' own unknowns (supports and pressures counted by the strip).
    use softbeam_scene::choose::platen_strip_levels;
    for s in [2.0, 5.0, 10.0] {
        let levels = platen_strip_levels(s);
        assert_eq!(levels.len(), 6);
        assert_eq!(levels.iter().filter(|l| l.2 == 4).count(), 3);
        let unknowns: Vec<usize> = levels
            .iter()
            .map(|&(nx, ny, k)| {
                let mut t = column(("platen", "platen"), "discrete");
                for (key, v) in [
                    ("beam.slenderness", toml::Value::Float(s)),
                    ("beam.law", toml::Value::String("plane-strain".into())),
                    ("resolution.elements", toml::Value::Integer(nx as i64)),
                    ("resolution.order", toml::Value::Integer(k as i64)),
                    (
                        "resolution.thickness_elements",
                        toml::Value::Integer(ny as i64),
                    ),
                ] {
                    sweep::set_key(&mut t, key, v).unwrap();
                }
                let plan = SceneFile::from_table(&t).unwrap().plan().unwrap();
                let (Some(sc), Some(res)) = (plan.scene.as_ref(), plan.strip) else {
                    panic!("not a strip scene: {nx} x {ny} Q{k}")
                };
                softbeam_incremental::Discretisation::plane_strain(sc, res)
                    .unwrap()
                    .ndof()
            })
            .collect();
        assert!(
            unknowns.windows(2).all(|w| w[0] <= w[1]),
            "L/H {s}: {levels:?} have {unknowns:?} unknowns"
        );
    }
}
