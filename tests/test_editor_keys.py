"""Key identity: key times are snapped to the microsecond grid (varteng.limits.TIME_GRID) on load,
edit and save, so a key is found by its time — the built-in walk's keys at 0.4125, 0.825 and
0.9625 s (1.1 s × 3/8, 6/8, 7/8, which float arithmetic makes 0.41250000000000003, ...) can be
selected, moved and deleted like the others, and files carry the short times."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lxml import etree

import varteng
from varteng.editor import Editor, KeyRef
from varteng.errors import VartengError
from varteng.limits import TIME_GRID, snap_time
from varteng.runtime import KeyframeAction

ROOT = Path(__file__).resolve().parents[1]
WALK = ROOT / "examples" / "actions" / "walk.xml"
DEAD = (0.4125, 0.825, 0.9625)   # the walk's key columns whose float times carried noise


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def _frame_times(text: str) -> list[str]:
    return re.findall(r'<frame time="([^"]+)"', text)


def test_the_grid_is_the_microsecond_and_snapped_times_print_short():
    assert TIME_GRID == 1e-6
    assert snap_time(1.1 * 3 / 8) == 0.4125 and repr(snap_time(1.1 * 3 / 8)) == "0.4125"
    assert snap_time(0.1 * 3) == 0.3
    assert repr(snap_time(-0.0)) == "0.0"
    assert snap_time(22 / 60) == 0.366667


@settings(max_examples=300, deadline=None)
@given(st.integers(min_value=0, max_value=10**12))
def test_every_grid_time_is_written_with_at_most_six_decimals(k):
    t = snap_time(k * 1e-6 * (1 + 1e-15))      # a hair off the grid, as arithmetic leaves times
    assert snap_time(t) == t                  # idempotent
    text = repr(t)
    assert "e" in text or len(text.split(".")[1]) <= 6, text
    assert round(t * 1e6) == k


def test_the_example_walk_file_has_short_times_and_is_the_built_in_walk(scene):
    text = WALK.read_text()
    times = _frame_times(text)
    walk = varteng.walk_action(scene)
    keyed = {k.time for c in walk.channels.values() for k in c.keys} | {k.time for k in walk.root}
    assert len(times) == len(keyed) == 137  # 9 phase keys and 133 root keys, 5 at the same times
    for s in times:
        assert s == repr(snap_time(float(s))).removesuffix(".0"), s
    for t in DEAD:
        assert f'<frame time="{t!r}">' in text
    assert varteng.load_action(WALK, scene) == varteng.walk_action(scene)


def test_a_file_with_float_noise_loads_on_the_grid_and_saves_short(scene, tmp_path):
    """A file written before the grid (times like 0.41250000000000003) loads onto it."""
    text = WALK.read_text()
    for t in DEAD:
        text = text.replace(f'time="{t!r}"', f'time="{t + 5e-17!r}"' if t + 5e-17 != t else f'time="{t}00000000000003"')
    noisy = tmp_path / "noisy.xml"
    noisy.write_text(text)
    assert 'time="0.41250000000000003"' in text
    act = varteng.load_action(noisy, scene)
    times = sorted({k.time for c in act.channels.values() for k in c.keys})
    for t in DEAD:
        assert t in times
    # the edit API finds them by their short time, and by a time a hair off the grid
    k = act.set_key("R_thighJoint", "FLEX", 0.4125, 0.3)
    assert k.time == 0.4125 and act.keys("R_thighJoint", "FLEX")[3].value == 0.3
    act.set_key("R_thighJoint", "FLEX", 1.1 * 3 / 8, 0.31)
    act.move_key("L_thighJoint", "FLEX", 0.825, 0.8300004)
    assert [x.time for x in act.keys("L_thighJoint", "FLEX")][6] == 0.83
    act.delete_key("R_legJoint", "FLEX", 0.9625000000000001)
    out = tmp_path / "out.xml"
    act.save(out)
    written = out.read_text()
    assert all(len(s.split(".")[-1]) <= 6 for s in _frame_times(written))
    assert 'time="0.4125"' in written and 'time="0.83"' in written
    assert varteng.load_action(out, scene) == act


def test_keys_added_and_moved_by_arithmetic_land_on_the_grid(scene):
    act = varteng.walk_action(scene)
    k = act.add_key("L_handJoint", "FLEX", 0.1 + 0.2, 0.5)
    assert k.time == 0.3
    with pytest.raises(VartengError, match="already has a key at 0.3 s"):
        act.add_key("L_handJoint", "FLEX", 0.3, 0.6)
    m = act.add_marker("m", 0.7 * 3 / 7)
    assert m.time == 0.3
    r = act.set_root_key(0.1 * 3, (0.0, 0.0, 0.1))
    assert r.time == 0.3
    act.delete_root_key(0.30000000000000004)
    root = etree.tostring(act.to_tree()).decode()
    assert "0.30000000000000004" not in root


def test_two_frames_one_grid_step_apart_are_accepted_and_closer_ones_merge_into_an_error(scene, tmp_path):
    act = KeyframeAction(name="g", skeleton=scene.skeleton)
    act.add_key("headJoint", "FLEX", 0.3, 0.2)
    act.add_key("headJoint", "FLEX", 0.300001, 0.4)    # 0.300001 - 0.3 is a hair under 1e-6
    p = tmp_path / "g.xml"
    act.save(p)
    assert varteng.load_action(p, scene) == act
    text = p.read_text().replace('time="0.300001"', 'time="0.3000001"')
    p.write_text(text)
    with pytest.raises(VartengError, match=r"g\.xml:\d+: duplicated frame at time 0.3 s.*TIME_GRID"):
        varteng.load_action(p, scene)


@pytest.mark.parametrize("t", DEAD)
def test_the_walks_dead_key_columns_are_found_selected_moved_and_deleted(scene, t):
    ed = Editor(scene, recent=None)           # the built-in walk
    assert t in ed.key_times("R_thighJoint")
    refs = ed.keys_at("R_thighJoint", t)
    assert refs == [KeyRef("R_thighJoint", "FLEX", t)]
    ed.select_keys(refs)
    new = ed.move_keys(None, 2 / 60)
    assert new == [KeyRef("R_thighJoint", "FLEX", snap_time(t + 2 / 60))]
    ed.undo()
    assert ed.keys_at("R_thighJoint", t) == refs
    assert ed.delete_keys(refs) == 1
    assert t not in ed.key_times("R_thighJoint")
