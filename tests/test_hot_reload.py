"""Hot reload through the Player: real files, real file-system events, real ticks."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

import varteng

ACTION = """<?xml version="1.0"?>
<action action_name="hold" speed="1" cycle="true" numframes="2">
  <interpolation type="linear"/>
  <frame time="0"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
  <frame time="1"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
</action>
"""


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def tick_until(player, kind, timeout=5.0):
    """Tick (one tick per 2 ms of real time, like a running app) until an event of ``kind``."""
    end = time.monotonic() + timeout
    seen = []
    while time.monotonic() < end:
        player.step(1)
        for ev in player.poll_events():
            seen.append(ev)
            if ev.kind == kind:
                return ev, seen
        time.sleep(0.002)
    raise AssertionError(f"no {kind} event in {timeout} s; saw {[e.kind for e in seen]}")


def arm(player, scene):
    return player.pose[scene.skeleton.dof_index("L_armJoint", "FLEX")]


def test_in_place_write_swaps_at_a_tick_boundary(tmp_path, scene):
    path = tmp_path / "hold.xml"
    path.write_text(ACTION.format(v=0.2))
    with varteng.Player(scene) as p:
        p.play(path, watch=True, reload_fade=0.0)
        p.step(2)
        assert arm(p, scene) == pytest.approx(0.2)
        path.write_text(ACTION.format(v=0.7))
        ev, _ = tick_until(p, "reload")
        assert ev.name == "hold"
        # the tick that delivers the event is the first one with the new action in it
        assert arm(p, scene) == pytest.approx(0.7)
        assert ev.tick == p.tick


def test_crossfade_blends_old_into_new(tmp_path, scene):
    path = tmp_path / "hold.xml"
    path.write_text(ACTION.format(v=0.2))
    with varteng.Player(scene, rate=60) as p:
        p.play(path, watch=True, reload_fade=0.5)
        p.step(2)
        path.write_text(ACTION.format(v=0.8))
        tick_until(p, "reload")
        values = []
        for _ in range(40):
            p.step(1)
            values.append(arm(p, scene))
        assert 0.2 < values[5] < 0.8  # in between while fading
        assert np.all(np.diff(values) >= -1e-12)  # monotone toward the new value
        assert values[-1] == pytest.approx(0.8)


def test_atomic_rename(tmp_path, scene):
    path = tmp_path / "hold.xml"
    path.write_text(ACTION.format(v=0.3))
    with varteng.Player(scene) as p:
        p.play(path, watch=True, reload_fade=0)
        tmp = tmp_path / ".hold.xml.new"
        tmp.write_text(ACTION.format(v=0.6))
        os.replace(tmp, path)
        tick_until(p, "reload")
        p.step(1)
        assert arm(p, scene) == pytest.approx(0.6)


def test_truncated_and_invalid_files_keep_the_old_action(tmp_path, scene, caplog):
    path = tmp_path / "hold.xml"
    good = ACTION.format(v=0.4)
    path.write_text(good)
    with varteng.Player(scene) as p:
        h = p.play(path, watch=True, reload_fade=0)
        p.step(3)
        before = p.pose.copy()
        path.write_text(good[: len(good) // 2])  # half-written
        ev, _ = tick_until(p, "reload_failed")
        assert isinstance(ev.detail, varteng.VartengError) and str(path) in str(ev.detail)
        p.step(1)
        np.testing.assert_array_equal(p.pose, before)
        assert h.action.name == "hold" and h.playing
        assert any("hot reload failed" in r.message for r in caplog.records)
        # valid XML but meaningless: an unknown joint, named with its line
        path.write_text(good.replace("L_armJoint", "L_wingJoint", 1))
        ev, _ = tick_until(p, "reload_failed")
        assert "L_wingJoint" in str(ev.detail) and f"{path}:4" in str(ev.detail)
        p.step(1)
        np.testing.assert_array_equal(p.pose, before)
        # and a good save afterwards is taken
        path.write_text(ACTION.format(v=0.9))
        tick_until(p, "reload")
        p.step(1)
        assert arm(p, scene) == pytest.approx(0.9)


def test_deleted_and_recreated(tmp_path, scene):
    path = tmp_path / "hold.xml"
    path.write_text(ACTION.format(v=0.25))
    with varteng.Player(scene) as p:
        p.play(path, watch=True, reload_fade=0)
        p.step(2)
        path.unlink()
        ev, _ = tick_until(p, "reload_failed")
        assert "deleted" in str(ev.detail)
        p.step(1)
        assert arm(p, scene) == pytest.approx(0.25)
        path.write_text(ACTION.format(v=0.55))
        tick_until(p, "reload")
        p.step(1)
        assert arm(p, scene) == pytest.approx(0.55)


def test_watch_needs_a_path(scene):
    p = varteng.Player(scene)
    with pytest.raises(varteng.VartengError, match="path"):
        p.play(varteng.walk_action(scene), watch=True)
