"""Tests of the Python bindings: closed forms, agreement with the CLI, dtypes, bad input.

Independent references: the closed-form critical loads (docs/theory.md Sec. 8) are evaluated
here in Python from their formulas; the CLI's JSON output is the same library seen through
another front end, so agreement is exact (same code, same floating-point operations).
"""

import json
import math
import subprocess

import numpy as np
import pytest

import softbeam


# --- critical ------------------------------------------------------------------------------

@pytest.mark.parametrize("s", [2.0, 5.0, 10.0, 100.0, 1e4])
def test_critical_timoshenko_pinned_closed_form(s):
    # Paper's law, pinned mode 1: c = pi^2 / (3 s^2), a^4 = 1 - c, P = c / (1 - c)^(3/4).
    c = math.pi**2 / (3 * s * s)
    r = softbeam.critical("timoshenko", "pinned", s)
    assert r["outcome"] == "ok"
    assert r["critical_load"] == pytest.approx(c / (1 - c) ** 0.75, rel=1e-13)
    assert r["critical_stretch"] == pytest.approx((1 - c) ** 0.25, rel=1e-14)
    assert r["method"] == "analytic" and r["elements"] is None


def test_critical_euler_mode_n():
    # Classical Euler: P = beta^2 H^2 / (3 L^2) with beta = n pi (pinned).
    for n in (1, 2, 3):
        r = softbeam.critical("euler", "pinned", 20.0, mode=n)
        assert r["critical_load"] == pytest.approx((n * math.pi) ** 2 / (3 * 400.0), rel=1e-14)
        assert r["mode"] == n


def test_critical_below_threshold_is_an_outcome_not_a_number():
    # The paper's law has no pinned bifurcation below L/H = pi/sqrt(3) = 1.8138.
    r = softbeam.critical("timoshenko", "pinned", 1.5)
    assert r["critical_load"] is None and r["outcome"] != "ok"


def test_critical_discrete_agrees_with_closed_form():
    a = softbeam.critical("timoshenko", "pinned", 10.0)
    d = softbeam.critical("timoshenko", "pinned", 10.0, method="discrete", elements=32, order=3)
    assert d["method"] == "discrete" and d["elements"] == 32
    # 32 cubic elements: O(h^6) critical loads, ~1e-10 (README); 1e-8 leaves margin.
    assert d["critical_load"] == pytest.approx(a["critical_load"], rel=1e-8)


@pytest.mark.parametrize(
    "args",
    [
        ("timoshenko", "pinned", 10.0, 1, "analytic"),
        ("eb", "clamped", 20.0, 2, "analytic"),
        ("slab", "cantilever", 5.0, 1, "analytic"),
        ("linear", "pinned", 7.0, 1, "discrete"),
    ],
)
def test_critical_matches_cli_json(cli, args):
    model, bc, s, mode, method = args
    out = subprocess.run(
        [cli, "critical", "--model", model, "--bc", bc, "--slenderness", repr(s), "--mode", str(mode),
         "--method", method, "--format", "json"],
        capture_output=True, text=True, check=True,
    ).stdout
    assert softbeam.critical(model, bc, s, mode=mode, method=method) == json.loads(out)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        (dict(model="neo", bc="pinned", slenderness=5.0), "model"),
        (dict(model="timoshenko", bc="hinged", slenderness=5.0), "bc"),
        (dict(model="timoshenko", bc="pinned", slenderness=-1.0), "slenderness"),
        (dict(model="timoshenko", bc="pinned", slenderness=float("nan")), "slenderness"),
        (dict(model="timoshenko", bc="pinned", slenderness=5.0, mode=0), "mode"),
        (dict(model="timoshenko", bc="pinned", slenderness=5.0, method="fem"), "method"),
        (dict(model="timoshenko", bc="pinned", slenderness=5.0, elements=8), "elements"),
        (dict(model="timoshenko", bc="pinned", slenderness=5.0, method="discrete",
              thickness_elements=4), "thickness_elements"),
        (dict(model="plane-strain", bc="pinned", slenderness=5.0, thickness_elements=0),
         "thickness_elements"),
        (dict(model="timoshenko", bc="pinned", slenderness=5.0, method="discrete",
              strip_element="scott-vogelius"), "strip_element"),
        (dict(model="plane-strain", bc="pinned", slenderness=5.0, method="discrete",
              strip_element="triangle"), "strip_element"),
        (dict(model="plane-strain", bc="pinned", slenderness=5.0, method="discrete", order=3,
              strip_element="scott-vogelius"), "order"),
    ],
)
def test_critical_bad_input_names_the_argument(kwargs, word):
    with pytest.raises(softbeam.SceneError) as e:
        softbeam.critical(**kwargs)
    assert word in str(e.value)
    assert isinstance(e.value, ValueError)



def test_critical_plane_strain_q4_matches_cli_and_the_slab(cli):
    # Q4 / P3 on 4 x 4 elements between platens at L/H = 5: the slab to 1e-7 (docs/slab.md),
    # and the same record as `softbeam critical --order 4 --elements 4 --thickness-elements 4`.
    args = ["critical", "--model", "plane-strain", "--bc", "pinned", "--slenderness", "5",
            "--order", "4", "--elements", "4", "--thickness-elements", "4", "--format", "json"]
    out = json.loads(subprocess.run([cli, *args], capture_output=True, text=True, check=True).stdout)
    got = softbeam.critical("plane-strain", "pinned", 5.0, method="discrete", elements=4, order=4,
                            thickness_elements=4)
    assert got == out
    assert abs(got["error_vs_slab"]) < 1e-7


def test_critical_plane_strain_default_mesh_is_the_clis(cli):
    # Without elements the strip's mesh follows L/H as in the CLI (20 x 4 at L/H = 5).
    args = ["critical", "--model", "plane-strain", "--bc", "pinned", "--slenderness", "5",
            "--format", "json"]
    out = json.loads(subprocess.run([cli, *args], capture_output=True, text=True, check=True).stdout)
    got = softbeam.critical("plane-strain", "pinned", 5.0, method="discrete")
    assert got == out
    assert got["elements"] == 20 and got["thickness_elements"] == 4


def test_critical_plane_strain_scott_vogelius_matches_cli(cli):
    # The Scott-Vogelius column at L/H = 2 on 4 x 2 elements: the CLI's record, an upper bound
    # of the slab (theory Sec. 14.1; +8.7% measured at this mesh).
    args = ["critical", "--model", "plane-strain", "--bc", "pinned", "--slenderness", "2",
            "--elements", "4", "--thickness-elements", "2", "--strip-element", "scott-vogelius",
            "--format", "json"]
    out = json.loads(subprocess.run([cli, *args], capture_output=True, text=True, check=True).stdout)
    got = softbeam.critical("plane-strain", "pinned", 2.0, method="discrete", elements=4,
                            thickness_elements=2, strip_element="scott-vogelius")
    assert got == out
    assert got["strip_element"] == "scott-vogelius"
    assert 0.0 < got["error_vs_slab"] < 0.12


# --- run -----------------------------------------------------------------------------------

CANTILEVER = """
[beam]
law = "timoshenko"
slenderness = 20.0
[supports]
left = "clamped"
right = "free"
[[load]]
kind = "end-force"
at = "right"
direction = [0.0, -1.0]
[analysis]
kind = "path"
max_load_ei = 2.0
[resolution]
elements = 8
"""


def test_run_path_columns_are_numpy_arrays():
    r = softbeam.run(CANTILEVER)
    assert r["analysis"] == "path" and r["kind"] == "path"
    rec = r["records"]
    n = len(rec["step"])
    assert n >= 3
    for key in ("load", "load_ei", "tip_x", "tip_y", "tip_rotation", "mid_deflection", "end_shortening"):
        a = rec[key]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), key
    assert rec["step"].dtype == np.int64
    assert list(rec["step"]) == list(range(n))
    assert isinstance(rec["stable"], list) and len(rec["stable"]) == n
    assert rec["load_ei"][-1] == pytest.approx(2.0, abs=1e-9)
    # A downward tip load bends the tip down and shortens the projection: tip_x < 0.
    assert rec["tip_y"][-1] < 0 and rec["tip_x"][-1] < 0
    # load_ei = 3 s^2 p (EI = mu B H^3 / 3).
    np.testing.assert_allclose(rec["load_ei"], 3 * 20.0**2 * rec["load"], rtol=1e-14)


def test_run_accepts_a_dict_and_a_path(root):
    as_dict = {
        "beam": {"law": "timoshenko", "slenderness": 20.0},
        "supports": {"left": "clamped", "right": "free"},
        "load": [{"kind": "end-force", "at": "right", "direction": [0.0, -1.0]}],
        "analysis": {"kind": "path", "max_load_ei": 2.0},
        "resolution": {"elements": np.int64(8)},
    }
    a = softbeam.run(CANTILEVER)
    b = softbeam.run(as_dict)
    np.testing.assert_array_equal(a["records"]["tip_y"], b["records"]["tip_y"])
    c = softbeam.run(root / "examples" / "pinned-critical.toml")
    assert c["analysis"] == "critical" and c["points"][0]["load"] > 0


@pytest.mark.parametrize("name", ["pinned-critical", "cantilever-tip-load", "pinned-post-buckling"])
def test_run_matches_cli_json_on_examples(cli, root, name):
    path = root / "examples" / f"{name}.toml"
    out = subprocess.run([cli, "run", str(path), "--format", "json"], capture_output=True, text=True, check=True).stdout
    want = json.loads(out)
    got = softbeam.run(path)
    if want["analysis"] == "critical":
        assert got == want
        return
    recs = want.pop("records")
    cols = got.pop("records")
    assert got == want
    assert len(cols["step"]) == len(recs)
    for key in recs[0]:
        col = cols[key]
        want_col = [r[key] for r in recs]
        if isinstance(col, np.ndarray):
            np.testing.assert_array_equal(col, np.asarray(want_col, dtype=col.dtype), err_msg=key)
        else:
            assert col == want_col, key


STRIP_PAST_ONSET = """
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
max_points = 45
max_step = 0.1
[resolution]
elements = 40
thickness_elements = 2
"""


def test_strip_path_past_the_spurious_onset_has_a_note_and_no_stability_claim(cli, tmp_path):
    # The platen column L/H 10 on 40 x 2 Q2 passes its elements' spurious onset (strain
    # 0.1975, at step 38) past 90 degrees of sway: from there `stable` is None and the note
    # says so.
    r = softbeam.run(STRIP_PAST_ONSET)
    assert isinstance(r["note"], str) and "onset" in r["note"]
    stable = r["records"]["stable"]
    first = stable.index(None)
    assert first > 10 and all(v is None for v in stable[first:])
    assert all(v is True for v in stable[1:first])
    assert "branch_point" not in r["records"]["special"][first:]
    scene = tmp_path / "strip.toml"
    scene.write_text(STRIP_PAST_ONSET)
    out = subprocess.run([cli, "run", str(scene), "--format", "json"], capture_output=True, text=True, check=True).stdout
    assert json.loads(out)["note"] == r["note"]


@pytest.mark.parametrize(
    "scene, key",
    [
        (CANTILEVER.replace('law = "timoshenko"', 'law = "neo"'), "beam.law"),
        (CANTILEVER.replace("slenderness = 20.0", "slenderness = -3.0"), "beam.slenderness"),
        (CANTILEVER.replace("elements = 8", "elemnts = 8"), "elemnts"),
        ({"beam": {"law": "timoshenko", "slenderness": object()}}, "beam.slenderness"),
    ],
)
def test_run_bad_scene_raises_scene_error_naming_the_key(scene, key):
    with pytest.raises(softbeam.SceneError) as e:
        softbeam.run(scene)
    assert key in str(e.value)


def test_run_rejects_a_non_scene():
    with pytest.raises(softbeam.SceneError):
        softbeam.run(42)


# --- sweep ---------------------------------------------------------------------------------

def test_sweep_over_slenderness_equals_closed_forms(root):
    s = [5.0, 10.0, 20.0]
    cols = softbeam.sweep(root / "examples" / "pinned-critical.toml", {"beam.slenderness": s})
    np.testing.assert_array_equal(cols["beam.slenderness"], np.array(s))
    assert cols["error"] == [None, None, None]
    for i, si in enumerate(s):
        c = softbeam.critical("timoshenko", "pinned", si)
        assert cols["critical_load"][i] == pytest.approx(c["critical_load"], rel=1e-12)


def test_sweep_product_order_and_text_columns(root):
    cols = softbeam.sweep(
        root / "examples" / "pinned-critical.toml",
        [("beam.law", ["eb", "timoshenko"]), ("beam.slenderness", [10.0, 20.0])],
    )
    assert cols["beam.law"] == ["eb", "eb", "timoshenko", "timoshenko"]
    np.testing.assert_array_equal(cols["beam.slenderness"], [10.0, 20.0, 10.0, 20.0])
    assert cols["critical_load"].dtype == np.float64


def test_sweep_matches_cli(cli, root, tmp_path):
    out = tmp_path / "s.csv"
    scene = root / "examples" / "pinned-critical.toml"
    subprocess.run(
        [cli, "sweep", str(scene), "--vary", "beam.slenderness=4,8,16", "--out", str(out)],
        check=True, capture_output=True,
    )
    import csv

    rows = list(csv.DictReader(out.open()))
    cols = softbeam.sweep(scene, {"beam.slenderness": [4, 8, 16]})
    for i, row in enumerate(rows):
        assert float(row["critical_load"]) == pytest.approx(cols["critical_load"][i], rel=1e-15)


@pytest.mark.parametrize(
    "vary, word",
    [
        ({"beam.slendernes": [1.0]}, "slendernes"),
        ({"beam.slenderness": []}, "beam.slenderness"),
        ({"beam.slenderness": 5.0}, "beam.slenderness"),
        ({}, "vary"),
    ],
)
def test_sweep_bad_vary(root, vary, word):
    with pytest.raises(softbeam.SceneError) as e:
        softbeam.sweep(root / "examples" / "pinned-critical.toml", vary)
    assert word in str(e.value)


def test_sweep_point_failure_is_a_row_not_an_exception(root):
    # L/H = 1.5 is below the paper's law's pinned threshold: that row says why, others succeed.
    cols = softbeam.sweep(root / "examples" / "pinned-critical.toml", {"beam.slenderness": [1.5, 10.0]})
    assert cols["error"][1] is None
    assert cols["critical_load"][0] is None or cols["error"][0] is not None or cols["outcome"][0] != "ok"


def test_example_script_runs(root):
    import sys

    r = subprocess.run(
        [sys.executable, str(root / "python" / "examples" / "post_buckling.py")],
        capture_output=True, text=True, cwd=root / "target" if (root / "target").is_dir() else root,
    )
    assert r.returncode == 0, r.stderr
    assert "points, stop:" in r.stdout


def test_keyboard_interrupt_stops_a_long_sweep_cleanly(root, tmp_path):
    # A sweep of 20000 discrete post-buckling paths runs for about half a minute on 2 cores
    # (2000 take 3.5 s, 2026-12-22); SIGINT after it started must raise KeyboardInterrupt
    # within about a second, with the finished rows in `.partial`. The child installs Python's
    # own SIGINT handler, as an interactive session has: a process started in the background
    # by a non-interactive shell inherits SIGINT ignored, and Python then leaves it ignored
    # (a CI run started with `&` failed that way, the sweep running to its end).
    import signal
    import sys
    import time

    script = tmp_path / "long.py"
    script.write_text(
        "import signal, sys, time, softbeam\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"scene = {str(root / 'examples' / 'pinned-post-buckling.toml')!r}\n"
        "print('start', flush=True)\n"
        "t0 = time.monotonic()\n"
        "try:\n"
        "    softbeam.sweep(scene, {'beam.slenderness': [10.0 + 0.001 * i for i in range(20000)]})\n"
        "except KeyboardInterrupt as e:\n"
        "    cols = e.partial\n"
        "    n = len(cols['beam.slenderness'])\n"
        "    print('interrupted', n, flush=True)\n"
        "    sys.exit(0 if 0 <= n < 20000 else 3)\n"
        "print('finished uninterrupted after', time.monotonic() - t0, 's', flush=True)\n"
        "sys.exit(4)\n"
    )
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    waited = time.monotonic() - t0
    assert p.returncode == 0, f"exit {p.returncode}: {out}"
    assert out.startswith("interrupted")
    # The running chunk of points finishes first (each point is a path of ~2-10 ms); 30 s is a
    # generous bound on a loaded 2-core machine, below the half minute the sweep takes.
    assert waited < 30.0


TOLERANCE_COLUMN = """
[beam]
law = "timoshenko"
slenderness = {s}
[supports]
left = "pinned"
right = "sliding"
[[load]]
kind = "end-force"
at = "right"
direction = [-1.0, 0.0]
[analysis]
kind = "critical"
tolerance = 1e-3
"""


def test_run_honours_analysis_tolerance_like_the_cli(cli, tmp_path):
    # L/H = 20: the chooser meets T = 1e-3 against the slab's closed form; the result and the
    # choice equal the CLI's `run --format json` (same library call).
    scene = TOLERANCE_COLUMN.format(s=20.0)
    r = softbeam.run(scene)
    c = r["choice"]
    assert c["met"] is True and c["model_error"] <= 5e-4 and c["discretisation_error"] <= 5e-4
    path = tmp_path / "t.toml"
    path.write_text(scene)
    out = subprocess.run([cli, "run", str(path), "--format", "json"], capture_output=True, text=True, check=True).stdout
    want = json.loads(out)
    assert c["law"] == want["tolerance"]["law"] == r["law"]
    assert r["points"][0]["load"] == want["points"][0]["load"]
    # L/H = 3: no law meets T/2 = 5e-4 (the best, consistent, is 6.1e-3 off): never a result.
    with pytest.raises(softbeam.SolverError, match="NOT met"):
        softbeam.run(TOLERANCE_COLUMN.format(s=3.0))


def test_sweep_with_analysis_tolerance_carries_the_choice_columns():
    # The closed-form pinned column, T = 1e-2, L/H = 8..100: every row met, chosen law named
    # (the CLI's `sweep --tolerance` columns); the sampled corners are chosen themselves.
    scene = TOLERANCE_COLUMN.format(s=20.0).replace("tolerance = 1e-3", "tolerance = 1e-2")
    s = softbeam.sweep(scene, {"beam.slenderness": [8.0, 12.0, 20.0, 50.0, 100.0]})
    assert len(s["law"]) == 5
    assert all(isinstance(x, str) and x for x in s["law"])
    assert all(m is True for m in s["tolerance_met"])
    assert s["choice"][0] == "sampled" and s["choice"][-1] == "sampled"
    assert np.all(np.asarray(s["model_error"], dtype=float) <= 5e-3)
