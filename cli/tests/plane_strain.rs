//! `beam.law = "plane-strain"` and `critical --model plane-strain` (issue 10) through the
//! binary: the strip against the slab's closed form, like-for-like trace columns with the beam
//! laws, and bad input naming the key (exit 2).

use softbeam_model::slab::slab_critical;
use softbeam_model::Support;
use std::process::{Command, Output};

fn bin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softbeam"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn ok_stdout(args: &[&str]) -> String {
    let o = bin(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn example(name: &str) -> String {
    format!("{}/../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn critical_plane_strain_pinned_is_the_slab_closed_form_with_the_same_fields() {
    // Between two platens the strip's mode-1 load is the slab's (theory Sec. 9). At the default
    // mesh of L/H = 5 (20 x 4 Q2 elements) the observed discretisation error is 4.6e-5
    // (2.3e-4 at 10 x 2), so the tolerance is 1e-4.
    let args = [
        "critical",
        "--model",
        "plane-strain",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--format",
        "json",
    ];
    let v: serde_json::Value = serde_json::from_str(&ok_stdout(&args)).unwrap();
    let exact = slab_critical(Support::Pinned, 5.0, 1).unwrap();
    let p = v["critical_load"].as_f64().unwrap();
    assert!((p / exact.load - 1.0).abs() < 1e-4, "{p} vs {}", exact.load);
    let a = v["critical_stretch"].as_f64().unwrap();
    assert!((a - exact.stretch).abs() < 1e-4, "{a} vs {}", exact.stretch);
    assert_eq!(v["model"], "plane-strain");
    assert_eq!(v["method"], "discrete");
    let beam: serde_json::Value = serde_json::from_str(&ok_stdout(&[
        "critical",
        "--model",
        "timoshenko",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--method",
        "discrete",
        "--format",
        "json",
    ]))
    .unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&v), keys(&beam));
}

#[test]
fn plane_strain_cantilever_trace_has_the_beam_columns() {
    let path = example("plane-strain-cantilever.toml");
    let strip = ok_stdout(&["trace", &path, "--format", "csv"]);
    let text = std::fs::read_to_string(&path).unwrap();
    let beam_scene = text
        .replace("law = \"plane-strain\"", "law = \"timoshenko\"")
        .lines()
        .filter(|l| !l.starts_with("thickness_elements"))
        .collect::<Vec<_>>()
        .join("\n");
    let dir = std::env::temp_dir().join(format!("softbeam-ps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let beam_path = dir.join("timoshenko.toml");
    std::fs::write(&beam_path, beam_scene).unwrap();
    let beam = ok_stdout(&["trace", beam_path.to_str().unwrap(), "--format", "csv"]);
    let header = |s: &str| s.lines().next().unwrap().to_string();
    assert_eq!(header(&strip), header(&beam));
    // Both reach the load bound F L^2/EI = 1. The bonded strip is stiffer than the paper's
    // law by O(H/L) (theory Sec. 14: bonded root ~0.15 H/L, shear correction ~(H/L)^2): at
    // L/H = 5 the tip deflections agree to 10% but not to 1%.
    let last = |s: &str| -> Vec<f64> {
        let row = s.lines().rfind(|l| !l.starts_with("step")).unwrap();
        row.split(',')
            .take(7)
            .map(|c| c.parse::<f64>().unwrap())
            .collect()
    };
    let (ls, lb) = (last(&strip), last(&beam));
    assert!((ls[2] - 1.0).abs() < 1e-12 && (lb[2] - 1.0).abs() < 1e-12);
    let ratio = ls[4] / lb[4];
    assert!(ratio > 0.9 && ratio < 0.99, "tip_y strip / beam = {ratio}");
    std::fs::remove_dir_all(&dir).ok();
}

fn assert_key_error(scene: &str, key: &str) {
    let dir = std::env::temp_dir().join(format!("softbeam-psbad-{}-{key}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.toml");
    std::fs::write(&path, scene).unwrap();
    let o = bin(&["run", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{key}: {err}");
    assert!(err.contains(key), "{key}: {err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_plane_strain_input_exits_2_naming_the_key() {
    let base = std::fs::read_to_string(example("plane-strain-cantilever.toml")).unwrap();
    let with = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replace(from, to)
    };
    assert_key_error(
        &with("thickness_elements = 2", "thickness_elements = 0"),
        "resolution.thickness_elements",
    );
    assert_key_error(
        &with("thickness_elements = 2", "thickness_elements = 100000"),
        "resolution.thickness_elements",
    );
    assert_key_error(
        &with("elements = 10 ", "elements = 100000 "),
        "resolution.elements",
    );
    // Beyond the strip's slenderness range (500: incremental::strip::SLENDERNESS_RANGE).
    assert_key_error(
        &with("slenderness = 5.0", "slenderness = 1000.0"),
        "beam.slenderness",
    );
    assert_key_error(&with("order = 2 ", "order = 5 "), "resolution.order");
    assert_key_error(&with("order = 2 ", "order = 1 "), "resolution.order");
    assert_key_error(
        &with("right = \"free\"", "right = \"sliding\""),
        "supports.right",
    );
    assert_key_error(
        &with(
            "kind = \"end-force\"\nat = \"right\"",
            "kind = \"point-force\"\nat = 0.5",
        ),
        "load[0].kind",
    );
    // A thickness mesh for a beam law.
    assert_key_error(
        &with("law = \"plane-strain\"", "law = \"timoshenko\""),
        "resolution.thickness_elements",
    );
    // Grading: below 1, above 1e4, NaN, and for a beam law.
    for g in ["0.5", "2e4", "nan"] {
        assert_key_error(
            &with("order = 2 ", &format!("grading = {g}\norder = 2 ")),
            "resolution.grading",
        );
    }
    assert_key_error(
        &with("law = \"plane-strain\"", "law = \"timoshenko\"")
            .replace("thickness_elements = 2", "grading = 8.0"),
        "resolution.grading",
    );
    // The element family: a name it does not know, an order it does not have, a beam law.
    let sv = |order: &str, law: &str| {
        with(
            "order = 2 ",
            &format!("strip_element = \"scott-vogelius\"\norder = {order} "),
        )
        .replace("law = \"plane-strain\"", law)
        .replace("thickness_elements = 2", "thickness_elements = 4")
    };
    assert_key_error(
        &with("order = 2 ", "strip_element = \"triangle\"\norder = 2 "),
        "resolution.strip_element",
    );
    assert_key_error(&sv("3", "law = \"plane-strain\""), "resolution.order");
    assert_key_error(
        &sv("2", "law = \"timoshenko\"")
            .replace("thickness_elements = 4\n", "")
            .replace("thickness_elements = 4 ", ""),
        "resolution.strip_element",
    );
}

#[test]
fn a_scott_vogelius_post_buckling_scene_labels_every_point() {
    // The platen column L/H = 10 post-buckled on 40 x 2 elements, 31 points: with Q2 the
    // points past its onset (strain 0.1975, from step 21) have no stability label and the
    // note says why; with resolution.strip_element = "scott-vogelius" (no spurious modes,
    // theory Sec. 14.1) every point is labelled stable and there is no note (measured: the
    // largest compressive strain reaches 0.384; bifurcation/tests/plane_strain.rs).
    let q2 = "[beam]\nlaw = \"plane-strain\"\nslenderness = 10.0\n[supports]\nleft = \"platen\"\n\
              right = \"platen\"\n[[load]]\nkind = \"end-force\"\nat = \"right\"\n\
              direction = [-1.0, 0.0]\n[analysis]\nkind = \"post-buckling\"\nmax_points = 31\n\
              [resolution]\nelements = 40\nthickness_elements = 2\n";
    let run = |scene: &str| -> serde_json::Value {
        let dir = std::env::temp_dir().join(format!("softbeam-pssv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("s{}.toml", scene.len()));
        std::fs::write(&path, scene).unwrap();
        let v = serde_json::from_str(&ok_stdout(&[
            "run",
            path.to_str().unwrap(),
            "--format",
            "json",
        ]))
        .unwrap();
        std::fs::remove_file(&path).ok();
        v
    };
    let stable = |v: &serde_json::Value| -> Vec<serde_json::Value> {
        let r = v["records"].as_array().unwrap();
        r.iter().map(|x| x["stable"].clone()).collect()
    };
    let q = run(q2);
    assert!(stable(&q).iter().any(|s| s.is_null()), "{q}");
    assert!(q["note"].as_str().unwrap().contains("spurious"), "{q}");
    let v = run(&format!("{q2}strip_element = \"scott-vogelius\"\n"));
    let labels = stable(&v);
    assert_eq!(labels.len(), 31);
    assert!(labels.iter().all(|s| s == true), "{v}");
    assert!(v["note"].is_null(), "{v}");
    // The result names its mesh and element family.
    assert_eq!(v["thickness_elements"], 2, "{v}");
    assert_eq!(v["strip_element"], "scott-vogelius", "{v}");
    assert_eq!(q["strip_element"], "quadrilateral", "{q}");
}

#[test]
fn grading_concentrates_elements_at_the_bonded_face() {
    // The bonded cantilever L/H = 20 to F L^2/EI = 10 on 40 x 2 elements: graded 8:1
    // towards the bonded face, its tip deflection is closer to the independent NGSolve value
    // v/L = -0.814137 (docs/theory.md) than on the uniform mesh (measured: uniform 4.1e-4,
    // graded 9.3e-5 off), so the key reaches the mesh.
    let base = std::fs::read_to_string(example("plane-strain-cantilever.toml"))
        .unwrap()
        .replace("slenderness = 5.0", "slenderness = 20.0")
        .replace("max_load_ei = 1.0 ", "max_load_ei = 10.0 ")
        .replace("elements = 10 ", "elements = 40 ");
    let tip = |scene: &str| -> f64 {
        let dir = std::env::temp_dir().join(format!("softbeam-psgrad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("s{}.toml", scene.len()));
        std::fs::write(&path, scene).unwrap();
        let o = bin(&["run", path.to_str().unwrap(), "--format", "csv"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        let last = out.lines().last().unwrap().to_string();
        last.split(',').nth(4).unwrap().parse().unwrap()
    };
    let uniform = tip(&base);
    let graded = tip(&base.replace("order = 2 ", "grading = 8.0\norder = 2 "));
    let reference = -0.814137;
    assert!(
        (graded - reference).abs() < 0.5 * (uniform - reference).abs(),
        "graded {graded}, uniform {uniform}"
    );
}

#[test]
fn a_strip_critical_load_past_the_elements_spurious_onset_is_not_verified() {
    // Between platens at L/H = 5 on 20 x 4 (square) Q2 elements the search finds mode 3 at
    // p = 1.48 (strain 0.236), the element's spurious compressed-element instability (onset
    // 0.2375 measured, 0.2275 tabulated), where the slab has 1.96 (strain 0.28): the outcome
    // must not say "ok". Mode 1 (strain 0.033) is within 2e-4 of the slab and says "ok".
    let run = |mode: &str| -> String {
        let o = bin(&[
            "critical",
            "--model",
            "plane-strain",
            "--bc",
            "pinned",
            "--slenderness",
            "5",
            "--mode",
            mode,
            "--method",
            "discrete",
            "--elements",
            "20",
            "--thickness-elements",
            "4",
            "--format",
            "csv",
        ]);
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let m1 = run("1");
    assert!(m1.lines().last().unwrap().contains(",ok,"), "{m1}");
    let m3 = run("3");
    let last = m3.lines().last().unwrap();
    assert!(last.contains("NOT verified: mode 3 at strain 0.23"), "{m3}");
    assert!(!last.contains(",ok,"), "{m3}");
}

/// `softbeam critical --model plane-strain --bc pinned ARGS --format json`, parsed.
fn pinned_strip_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["critical", "--model", "plane-strain", "--bc", "pinned"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    serde_json::from_str(&ok_stdout(&all)).unwrap()
}

#[test]
fn the_default_mesh_is_refined_across_the_thickness_past_the_spurious_onset() {
    // The same column without --thickness-elements: 20 x 4 finds the spurious point at strain
    // 0.236 (past the square Q2 elements' onset 0.2275), so the search is repeated on 20 x 8
    // (aspect 2, onset 0.3175), which finds the slab's mode 3 (strain 0.280) to -1.8e-5
    // (measured). Tolerance 1e-4: the strip's default accuracy (issue 10) on a mesh whose
    // mode-1 error is 1.1e-5; the spurious point is 25% off, so it cannot pass.
    let v = pinned_strip_json(&["--slenderness", "5", "--mode", "3"]);
    assert_eq!(v["outcome"], "ok", "{v}");
    assert_eq!(v["elements"], 20, "{v}");
    assert_eq!(v["thickness_elements"], 8, "{v}");
    let err = v["error_vs_slab"].as_f64().unwrap();
    assert!(err.abs() < 1e-4, "{err}");
    // The table names the mesh.
    let t = ok_stdout(&[
        "critical",
        "--model",
        "plane-strain",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--mode",
        "1",
    ]);
    assert!(t.contains("(20 x 4 elements, along x across)"), "{t}");
}

#[test]
fn the_refinement_reaches_elements_8_times_as_long_as_thick() {
    // L/H = 2, mode 2 (strain 0.418) on 8 elements along: 8 x 4 finds a point past its
    // onset; 8 x 8 (aspect 2, onset 0.3175) and 8 x 16 (aspect 4, 0.3725) cannot verify it
    // and are skipped; 8 x 32 (aspect 8, no onset found below 0.45) finds the slab's mode,
    // verified. Its error is the mesh's: +8.3e-4 measured, where 4 x 16, 8 x 32 and 16 x 64
    // (all aspect 8) give 1.03e-2, 8.3e-4, 5.8e-5 (order 3.6-3.8, Q2's 4 for eigenvalues).
    // Tolerance 1e-3: from 4 x 16's 1.03e-2 the halving stays below it for any observed
    // order above 3.4 (2^3.4 = 10.6). Numbered by rows (nx < ny), about 2 s.
    let v = pinned_strip_json(&["--slenderness", "2", "--mode", "2"]);
    assert_eq!(v["outcome"], "ok", "{v}");
    assert_eq!(v["thickness_elements"], 32, "{v}");
    let err = v["error_vs_slab"].as_f64().unwrap();
    assert!(err.abs() < 1e-3, "{err}");
}

#[test]
fn the_refinement_stops_at_its_cap_and_names_the_meshes_tried() {
    // L/H = 1, mode 1 (strain 0.409) on the default 8 elements along: up to 8 x 32 the
    // elements are at most 4 times as long as thick (onset 0.3725), so every mesh finds its
    // point past its onset; 8 x 64 would exceed the cap of 32 across: NOT verified, with the
    // four meshes.
    let v = pinned_strip_json(&["--slenderness", "1", "--mode", "1"]);
    let outcome = v["outcome"].as_str().unwrap();
    assert!(outcome.starts_with("NOT verified: mode 1"), "{outcome}");
    assert!(
        outcome.contains("meshes tried (along x across): 8 x 4, 8 x 8, 8 x 16, 8 x 32;"),
        "{outcome}"
    );
    assert_eq!(v["thickness_elements"], 32, "{v}");
}

#[test]
fn q4_strip_between_platens_meets_the_slab_to_1e_7() {
    // Issue 10's 1e-7 at a named resolution: Q4 / P3 on 4 x 4 elements at L/H = 5 (mode 1)
    // and 8 x 4 at L/H = 10 (mode 1), measured -1.29e-8 and -1.3e-11 (docs/slab.md has modes
    // 1-3 at L/H = 2..20). The Newton floor of the strip (rtol 1e-10) is far below 1e-7, so
    // the tolerance is the issue's own.
    for (s, nx) in [("5", "4"), ("10", "8")] {
        let v: serde_json::Value = serde_json::from_str(&ok_stdout(&[
            "critical",
            "--model",
            "plane-strain",
            "--bc",
            "pinned",
            "--slenderness",
            s,
            "--order",
            "4",
            "--elements",
            nx,
            "--thickness-elements",
            "4",
            "--format",
            "json",
        ]))
        .unwrap();
        let exact = slab_critical(Support::Pinned, s.parse().unwrap(), 1).unwrap();
        let p = v["critical_load"].as_f64().unwrap();
        assert!(
            (p / exact.load - 1.0).abs() < 1e-7,
            "L/H {s}: {p} vs {}",
            exact.load
        );
        assert_eq!(v["outcome"], "ok");
    }
}

#[test]
fn the_scott_vogelius_strip_is_spurious_free_and_above_the_slab() {
    // L/H = 2, mode 1 on 4 x 2 elements: the strain of the slab's mode (about 0.2) is near the
    // square Q2 elements' onset; the Scott-Vogelius column's load is an upper bound (its
    // admissible increments are exact ones, theory Sec. 14.1), measured +8.7% here and the same
    // to 1e-9 by the library's independent index bisection (strip::tests, which holds the
    // tight comparison and the convergence order). Here: above the slab (the bound, which a
    // Q2-like spurious point would break), and below +12% only to catch a gross error.
    const SV_4X2: [&str; 8] = [
        "--slenderness",
        "2",
        "--elements",
        "4",
        "--thickness-elements",
        "2",
        "--strip-element",
        "scott-vogelius",
    ];
    let v = pinned_strip_json(&SV_4X2);
    assert_eq!(v["outcome"], "ok", "{v}");
    assert_eq!(v["strip_element"], "scott-vogelius", "{v}");
    assert_eq!(v["thickness_elements"], 2, "{v}");
    let err = v["error_vs_slab"].as_f64().unwrap();
    assert!(err > 0.0 && err < 0.12, "{err}");
    // The quadrilaterals say which element they are; the table names the Scott-Vogelius one.
    let q = pinned_strip_json(&["--slenderness", "5", "--thickness-elements", "2"]);
    assert_eq!(q["strip_element"], "quadrilateral", "{q}");
    let mut table = vec!["critical", "--model", "plane-strain", "--bc", "pinned"];
    table.extend_from_slice(&SV_4X2);
    let t = ok_stdout(&table);
    assert!(t.contains("(4 x 2 Scott-Vogelius elements"), "{t}");
}

#[test]
fn a_bonded_corner_past_the_onset_is_not_verified_although_mid_span_is_below_it() {
    // The bonded column L/H = 3 on 12 x 4 square Q2 elements (onset 0.2275): its first index
    // rise is at mid-span strain 0.2261, just below the onset, but the corners of the bonded
    // faces are compressed to 0.564 there (measured), where the elements' own modes can be
    // what was found; no mesh up to 16 across has an onset that high (0.3725 at most), so it
    // stays NOT verified after one search. A path labels its points by the same largest
    // strain.
    let clamped = |s: &str| -> serde_json::Value {
        let args = [
            "critical",
            "--model",
            "plane-strain",
            "--bc",
            "clamped",
            "--slenderness",
            s,
            "--format",
            "json",
        ];
        serde_json::from_str(&ok_stdout(&args)).unwrap()
    };
    let v = clamped("3");
    let outcome = v["outcome"].as_str().unwrap();
    assert!(
        outcome.starts_with("NOT verified: mode 1 at compressive strain 0.56"),
        "{outcome}"
    );
    assert!(outcome.contains("mid-span 0.226"), "{outcome}");
    assert!(
        outcome.contains("meshes tried (along x across): 12 x 4;"),
        "{outcome}"
    );
    assert_eq!(v["thickness_elements"], 4);
    // At L/H = 10 the corners stay far below the onset: ok on the default mesh.
    let v = clamped("10");
    assert_eq!(v["outcome"], "ok", "{v}");
}

#[test]
fn strip_element_flag_is_checked_and_named() {
    let fails = |args: &[&str], needle: &str| {
        let o = bin(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    let base = ["critical", "--bc", "pinned", "--slenderness", "5"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().chain(extra.iter()).cloned().collect()
    };
    fails(
        &with(&["--model", "timoshenko", "--strip-element", "scott-vogelius"]),
        "--strip-element applies only to --model plane-strain",
    );
    fails(
        &with(&[
            "--model",
            "plane-strain",
            "--strip-element",
            "scott-vogelius",
            "--order",
            "3",
        ]),
        "--order",
    );
    fails(
        &with(&["--model", "plane-strain", "--strip-element", "triangle"]),
        "scott-vogelius",
    );
}

#[test]
fn thickness_elements_flag_is_checked_and_named() {
    let fails = |args: &[&str], needle: &str| {
        let o = bin(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    let base = [
        "critical",
        "--bc",
        "pinned",
        "--slenderness",
        "5",
        "--method",
        "discrete",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().chain(extra.iter()).cloned().collect()
    };
    fails(
        &with(&["--model", "plane-strain", "--thickness-elements", "0"]),
        "thickness",
    );
    fails(
        &with(&["--model", "plane-strain", "--thickness-elements", "513"]),
        "1..=512",
    );
    fails(
        &with(&["--model", "timoshenko", "--thickness-elements", "4"]),
        "--thickness-elements applies only to --model plane-strain",
    );
    // Order 3 needs an even number across (the midline is a node row).
    fails(
        &with(&[
            "--model",
            "plane-strain",
            "--order",
            "3",
            "--thickness-elements",
            "3",
        ]),
        "thickness_elements",
    );
    fails(
        &with(&["--model", "plane-strain", "--order", "1"]),
        "resolution.order",
    );
    // Within every count's limit but too large for the banded solver (it used to abort
    // allocating 67 GB): exit 2, saying so, at once.
    fails(
        &with(&[
            "--model",
            "plane-strain",
            "--elements",
            "20000",
            "--thickness-elements",
            "50",
        ]),
        "too large for the strip's banded solver",
    );
}

#[test]
fn a_q4_spurious_mode_is_not_verified_although_its_stretch_is_mild() {
    // Q4 on 6 x 4 elements between platens at L/H = 2 (aspect 1.33): the search's first index
    // rise is the element's spurious mode at strain 0.156, 32 % below the slab's load (mode 1
    // at strain 0.206). The fixed stretch-0.8 rule of the Q2 element called it "ok"; the
    // onset measured for Q4 at this aspect (0.1375) does not.
    let o = bin(&[
        "critical",
        "--model",
        "plane-strain",
        "--bc",
        "pinned",
        "--slenderness",
        "2",
        "--order",
        "4",
        "--elements",
        "6",
        "--thickness-elements",
        "4",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let err = v["error_vs_slab"].as_f64().unwrap();
    assert!(err < -0.2, "the spurious point itself: {err}");
    let outcome = v["outcome"].as_str().unwrap();
    assert!(
        outcome.starts_with("NOT verified: mode 1 at strain 0.15"),
        "{outcome}"
    );
}

/// A tolerance run on a scene beyond the strip's slenderness range (the shipped self-weight
/// column, L/H = 1000) takes the labelled placeholder reference with the strip's reason, as
/// for a scene the strip cannot take. Before the range ended at 500 the strip's reference
/// levels were attempted there and the run had not ended after 2 minutes.
#[test]
fn a_tolerance_run_beyond_the_strips_range_names_the_range() {
    let o = bin(&[
        "run",
        &example("self-weight-critical.toml"),
        "--tolerance",
        "1e-3",
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}");
    assert!(out.contains("PLACEHOLDER"), "{out}");
    assert!(
        out.contains(
            "the plane-strain strip is not available at L/H = 1000 (its range is [1e-2, 500]"
        ),
        "{out}"
    );
}
