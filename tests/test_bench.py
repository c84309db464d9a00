"""The benchmark suite: the V-ART-style baseline computes the same matrices as varteng, the
harness and formatter report what they measured, and ``varteng bench`` runs end to end.
No timing is asserted here."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng.commands.bench import bench_dir, load_suite

suite = load_suite(bench_dir())
from varteng_benchmarks import baseline, harness  # noqa: E402
from varteng_benchmarks import format as fmt  # noqa: E402


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def test_baseline_world_matrices_equal_skeleton_forward(scene):
    sk = scene.skeleton
    body = baseline.Body(scene)
    body.traverse()
    np.testing.assert_allclose(body.world_matrices(), sk.forward(sk.rest_pose()), atol=1e-12)
    rng = np.random.default_rng(0)
    for pose in rng.random((6, sk.n_dofs)) * 1.2 - 0.1:
        body.set_pose(pose)
        body.traverse()
        # coupled limits: the skeleton tabulates the modifier curves (within 1e-6 rad)
        np.testing.assert_allclose(body.world_matrices(), sk.forward(pose), atol=1e-6)


def test_baseline_walk_equals_the_player(scene):
    walk = varteng.walk_action(scene)
    phase = 0.37
    body = baseline.Body(scene, walk)
    shifted = baseline.Body(scene, walk, phase=phase)
    p = varteng.Player(scene, rate=60)
    p.play(walk)
    q = varteng.Player(scene, rate=60)
    q.play(walk, offset=-phase)
    for k in (1, 17, 66, 133, 200):
        while p.tick < k:
            p.tick_once()
            q.tick_once()
        body.update(k / 60)
        shifted.update(k / 60)
        np.testing.assert_allclose(body.world_matrices(), p.local_world, atol=1e-12)
        np.testing.assert_allclose(shifted.world_matrices(), q.local_world, atol=1e-12)
    # and it is moving: two ticks apart the legs differ
    a = body.world_matrices().copy()
    body.update(201 / 60)
    assert np.abs(body.world_matrices() - a).max() > 1e-4


def test_measure_reports_runs_and_range():
    calls = []
    st = harness.measure(lambda: calls.append(1), runs=5, warmup=3, min_time=0.0)
    assert st.runs == 5 and len(calls) >= 3 + 1 + 5
    assert st.min <= st.median <= st.max
    s = harness.summarise([3.0, 1.0, 2.0])
    assert (s.median, s.min, s.max, s.runs) == (2.0, 1.0, 3.0, 3)


def test_figure_targets():
    f = harness.Figure("a", "a", "ms", median=4.0, target="<= 5")
    assert f.met is True
    f.median = 6.0
    assert f.met is False
    assert harness.Figure("b", "b", "×", median=900.0, target=">= 800").met is True
    assert harness.Figure("c", "c", "ms", target="<= 5", status="not available").met is None
    assert harness.Figure("d", "d", "ms", median=1.0).met is None


def _results():
    sec = harness.Section("fk", quick=True)
    sec.add("fk.10000", "FK alone, 10,000", "ms", harness.Stats(0.004, 0.0035, 0.006, 9), 1e3, target="<= 5")
    sec.add("tick.total", "tick, 10,000", "ms", harness.Stats(0.012, 0.011, 0.02, 9), 1e3, target="<= 8")
    sec.missing("ik.ccd.single", "IK CCD", "ms", "IK not available (no module)", target="<= 0.2")
    return {"header": harness.header(), "quick": True, "elapsed_s": 1.0,
            "sections": [{"name": "fk", "title": "Forward kinematics", "elapsed_s": 1.0,
                          "figures": [f.as_dict() for f in sec.figures]}]}


def test_markdown_marks_met_missed_and_missing():
    md = fmt.markdown(_results())
    rows = {line.split("|")[1].strip(): line for line in md.splitlines() if line.startswith("| ")}
    assert "4.00 ms" in rows["FK alone, 10,000"] and "≤ 5 ms" in rows["FK alone, 10,000"]
    assert "| met" in rows["FK alone, 10,000"]
    assert "**missed**" in rows["tick, 10,000"]
    assert "not available: IK not available" in rows["IK CCD"]
    assert "1 of 3 targeted figures met" in md
    text = fmt.table(_results())
    assert "MISSED" in text and "not available" in text and "cpu:" in text


def test_merge_rewrites_only_the_sections_that_ran():
    """``--md`` into an existing RESULTS.md replaces the sections of this run and keeps the rest:
    other benchmark sections and sections written by hand."""
    old = ("# varteng benchmark results\n\nintro\n\n## Forward kinematics\n\nold fk table\n\n"
           "## Loading\n\n| figure | median | min – max | target | |\n|---|---:|---:|---|---|\n"
           "| load | 9 ms | 8 – 10 | ≤ 20 ms | met |\n\n"
           "## Front door (by hand)\n\nkept as written\n\n## Targets\n\n9 of 9 targeted figures met.\n")
    md = fmt.merge(old, _results())
    assert "old fk table" not in md and "FK alone, 10,000" in md  # the section that ran: replaced
    assert "| load | 9 ms" in md and "kept as written" in md and md.startswith("# varteng benchmark results\n\nintro")
    assert md.index("## Forward kinematics") < md.index("## Loading") < md.index("## Front door")
    assert md.count("## Targets") == 1 and md.rstrip().endswith("targeted figures met; missed: tick, 10,000.")
    assert "2 of 3 targeted figures met" in md  # recounted over the whole file: load + FK met, tick missed
    assert "_Measured " in md.split("## Forward kinematics")[1].split("## Loading")[0]


def test_cli_bench_quick_writes_json_and_markdown(tmp_path):
    js, md = tmp_path / "r.json", tmp_path / "RESULTS.md"
    r = subprocess.run([sys.executable, "-m", "varteng", "bench", "--quick", "--only", "load", "tick",
                        "--json", str(js), "--md", str(md)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    res = json.loads(js.read_text())
    assert set(res["header"]) >= {"date", "cpu", "cores", "numpy", "blas"}
    figs = {f["key"]: f for s in res["sections"] for f in s["figures"]}
    load = figs["load.humanoid"]
    assert load["status"] == "ok" and load["runs"] >= 5 and load["min"] <= load["median"] <= load["max"]
    assert load["target"] == "<= 20" and load["met"] in (True, False)
    assert "load humanoid scene" in r.stdout and "load humanoid scene" in md.read_text()
    # the tick section found the runtime and timed every stage, the baseline and the speed-up
    for key in ("tick.10000.sample", "tick.10000.blend", "tick.10000.fk", "tick.10000.total",
                "baseline.per_body", "speedup.per_body", "speedup.paired"):
        assert figs[key]["status"] == "ok" and figs[key]["median"] > 0, key
    assert figs["tick.10000.total"]["target"] == "<= 2.5" and figs["speedup.per_body"]["target"] == ">= 800"
    # the crowds doing what crowds do, their ratios to the walk alone, the threads, the memory
    for key in ("tick.mix.walk", "tick.mix.crossfade.ratio", "tick.mix.additive.ratio", "tick.mix.four.ratio",
                "tick.threads_speedup", "tick.memory_per_body"):
        assert figs[key]["status"] == "ok" and figs[key]["median"] > 0 and figs[key]["target"], key
    # the same tick in CPU time, and the second thread judged from CPU times (no target: measured figures)
    for key in ("tick.10000.total.cpu", "tick.threads_speedup.cpu", "tick.threads_cpu_ratio"):
        assert figs[key]["status"] == "ok" and figs[key]["median"] > 0, key


def test_cli_bench_unknown_section():
    r = subprocess.run([sys.executable, "-m", "varteng", "bench", "--only", "nosuch"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "unknown section" in r.stderr and "Traceback" not in r.stderr


def test_suite_lists_its_sections():
    here = Path(suite.__file__).parent
    for name in suite.SECTIONS:
        assert (here / f"{name}.py").is_file()


def test_cli_bench_render_writes_the_render_digest(tmp_path):
    """``varteng bench --only render --json OUT``: the renderer beside its floor for 1, 100 and
    1,000 bodies, with draw calls, as ``results["render"]`` (and as rows of the table)."""
    js = tmp_path / "r.json"
    r = subprocess.run([sys.executable, "-m", "varteng", "bench", "--quick", "--only", "render", "--json", str(js)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    res = json.loads(js.read_text())
    d = res["render"]
    assert d["bodies"] == [1, 100, 1000]
    for key in ("fps", "floor_fps", "ratio", "draw_calls"):
        assert len(d[key]) == 3, key
    assert all(f > 0 for f in d["fps"] + d["floor_fps"]) and all(1 <= c <= 10 for c in d["draw_calls"])
    for fps, floor, ratio in zip(d["fps"], d["floor_fps"], d["ratio"], strict=True):
        assert 0.2 * fps / floor < ratio < 5 * fps / floor  # the median of pair ratios, near fps / floor
    figs = {f["key"]: f for s in res["sections"] for f in s["figures"]}
    assert figs["render.1000.ratio"]["target"] == ">= 0.9" and figs["render.1000.ratio"]["status"] == "ok"
    assert figs["render.capture.fps"]["status"] == "ok" and d["capture_fps"] > 0
    assert "renderer ÷ floor" in r.stdout


def test_merge_keeps_the_notes_written_around_a_replaced_table():
    """A section that ran gets this run's table and ``_Measured`` line; the paragraphs its authors
    wrote before and after the old table stay (they say when they were measured)."""
    old = ("# varteng benchmark results\n\nintro\n\n## Forward kinematics\n\n_Measured 2026-01-01 00:00 UTC._\n\n"
           "_Note before, 09:00 UTC: a quiet run gave 1 ms._\n\n"
           "| figure | median | min – max | target | |\n|---|---:|---:|---|---|\n"
           "| FK alone, 10,000 | 9 ms | 8 – 10 | ≤ 5 ms | **missed** |\n\n"
           "Where the time goes (by hand):\n\n| pass | ms |\n|---|---:|\n| write-out | 2 |\n\n"
           "## Targets\n\n0 of 1 targeted figures met.\n")
    md = fmt.merge(old, _results())
    sec = md.split("## Forward kinematics")[1].split("## Targets")[0]
    assert "2026-01-01" not in sec and sec.count("_Measured ") == 1  # this run's provenance only
    assert "| 9 ms" not in sec and "4.00 ms" in sec  # the table is this run's
    assert "_Note before, 09:00 UTC" in sec and "Where the time goes (by hand)" in sec and "| write-out | 2 |" in sec
    assert sec.index("_Measured ") < sec.index("_Note before") < sec.index("4.00 ms") < sec.index("Where the time")
