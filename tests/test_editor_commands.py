"""The editor's command layer on real actions, players and files: each edit is checked on the action
and on the pose the player then shows, then undone and redone; files are saved and read back in
both formats; bad files and unwritable paths leave the action and its changes alone."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.editor import Editor, KeyRef, RecentFiles
from varteng.editor.history import History
from varteng.runtime import KeyframeAction, load_action
from varteng.runtime.keyframe import Channel, Key

J, D = "L_armJoint", "FLEX"
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def simple_action(sk) -> KeyframeAction:
    """L_armJoint.FLEX: 0.2 at 0 s, 0.8 at 0.5 s, 0.4 at 1 s, linear; R_legJoint.FLEX 0.3 → 0.7."""
    act = KeyframeAction(name="simple", duration=1.0, skeleton=sk)
    act.channels[(J, D)] = Channel([Key(0.0, 0.2), Key(0.5, 0.8), Key(1.0, 0.4)])
    act.channels[("R_legJoint", "FLEX")] = Channel([Key(0.0, 0.3), Key(1.0, 0.7)])
    return act


@pytest.fixture
def ed(scene, tmp_path):
    e = Editor(scene, simple_action(scene.skeleton), recent=tmp_path / "recent.json")
    yield e
    e.close()


def value_at(e: Editor, t: float, joint=J, dof=D) -> float:
    e.seek(t)
    return float(e.pose[e.skeleton.dof_index(joint, dof)])


def test_starts_paused_on_the_action_it_plays(ed):
    assert not ed.playing and ed.time == 0.0
    assert ed.player.handles[0].action is ed.action
    assert value_at(ed, 0.25) == pytest.approx(0.5)       # linear 0.2 → 0.8
    assert value_at(ed, 0.75) == pytest.approx(0.6)       # linear 0.8 → 0.4
    assert not ed.dirty


def test_default_is_the_walk_on_the_humanoid():
    e = Editor()
    assert e.action.name == "walk" and e.length == pytest.approx(1.1)
    assert e.skeleton.n_dofs == 36


def test_key_selected_joint_at_the_current_time(ed):
    act = ed.action
    ed.select(J)
    ed.seek(0.25)
    d = ed.skeleton.dof_index(J, D)
    ed.set_dof(D, 0.95)                       # moved by hand: shown, not yet keyed
    assert ed.pose[d] == pytest.approx(0.95)
    assert [k.time for k in act.keys(J, D)] == [0.0, 0.5, 1.0]
    refs = ed.key()
    assert {r.dof for r in refs} == {"FLEX", "ADDUCT", "TWIST"}
    assert [k.time for k in act.keys(J, D)] == [0.0, 0.25, 0.5, 1.0]
    assert act.keys(J, D)[1].value == pytest.approx(0.95)
    assert ed.dirty
    assert value_at(ed, 0.125) == pytest.approx((0.2 + 0.95) / 2)   # the player plays the new key
    assert ed.undo() is not None
    assert [k.time for k in act.keys(J, D)] == [0.0, 0.5, 1.0]
    assert (J, "ADDUCT") not in act.channels
    assert value_at(ed, 0.25) == pytest.approx(0.5)
    assert not ed.dirty
    ed.redo()
    assert value_at(ed, 0.25) == pytest.approx(0.95)


def test_key_whole_body_and_a_hand_move_is_dropped_by_a_time_change(ed):
    ed.select("headJoint")
    ed.seek(0.6)
    ed.set_dof("FLEX", 0.9)
    ed.seek(0.6)                              # time changed: the hand-moved DOF is gone
    assert ed.pose[ed.skeleton.dof_index("headJoint", "FLEX")] != pytest.approx(0.9)
    shown = np.array(ed.pose)
    refs = ed.key(whole_body=True)
    assert len(refs) == ed.skeleton.n_dofs and {r.time for r in refs} == {0.6}
    assert len(ed.action.channels) == ed.skeleton.n_dofs
    ed.seek(0.6)
    np.testing.assert_allclose(ed.pose, shown, atol=1e-12)
    ed.undo()
    assert len(ed.action.channels) == 2


def test_move_key_in_time(ed):
    ed.move_keys([KeyRef(J, D, 0.5)], -0.25)
    assert [k.time for k in ed.action.keys(J, D)] == [0.0, 0.25, 1.0]
    assert value_at(ed, 0.25) == pytest.approx(0.8)
    assert value_at(ed, 0.625) == pytest.approx(0.8 + (0.4 - 0.8) * 0.5)
    ed.undo()
    assert value_at(ed, 0.5) == pytest.approx(0.8)
    ed.redo()
    assert value_at(ed, 0.25) == pytest.approx(0.8)


def test_drag_key_in_time_and_value_is_one_step(ed):
    new = ed.move_key(KeyRef(J, D, 0.5), time=0.4, value=0.1)
    assert new == KeyRef(J, D, 0.4)
    assert value_at(ed, 0.4) == pytest.approx(0.1)
    ed.undo()
    assert [(k.time, k.value) for k in ed.action.keys(J, D)] == [(0.0, 0.2), (0.5, 0.8), (1.0, 0.4)]


def test_a_refused_move_changes_nothing(ed):
    before = ed.action.copy()
    pose = value_at(ed, 0.3)
    refs = [KeyRef(J, D, 0.5), KeyRef("R_legJoint", "FLEX", 1.0)]
    with pytest.raises(VartengError, match="already has a key|after the action"):
        ed.move_keys(refs, 0.5)     # J's key lands on the key at 1.0; the leg key passes the end
    assert ed.action == before
    assert value_at(ed, 0.3) == pytest.approx(pose)
    assert not ed.history.can_undo


def test_moving_keys_of_one_dof_together(ed):
    ed.set_duration(2.0)
    ed.select_keys([KeyRef(J, D, 0.0), KeyRef(J, D, 0.5), KeyRef(J, D, 1.0)])
    ed.move_keys(None, 0.5)      # each lands where the next one was: moved last-first, no clash
    assert [(k.time, k.value) for k in ed.action.keys(J, D)] == [(0.5, 0.2), (1.0, 0.8), (1.5, 0.4)]
    assert ed.selected_keys == {KeyRef(J, D, 0.5), KeyRef(J, D, 1.0), KeyRef(J, D, 1.5)}
    assert value_at(ed, 0.25) == pytest.approx(0.2)      # held before the first key
    ed.move_keys(None, -0.5)
    assert [k.time for k in ed.action.keys(J, D)] == [0.0, 0.5, 1.0]


def test_delete_keys(ed):
    ed.select_key(KeyRef(J, D, 0.5))
    assert ed.delete_keys() == 1
    assert [k.time for k in ed.action.keys(J, D)] == [0.0, 1.0]
    assert value_at(ed, 0.5) == pytest.approx(0.3)
    assert not ed.selected_keys
    ed.undo()
    assert value_at(ed, 0.5) == pytest.approx(0.8)


def test_deleting_a_channel_and_undoing_restores_its_settings(ed):
    ed.set_interpolation("step", "R_legJoint", "FLEX")
    ed.delete_keys([KeyRef("R_legJoint", "FLEX", 0.0), KeyRef("R_legJoint", "FLEX", 1.0)])
    assert ("R_legJoint", "FLEX") not in ed.action.channels
    ed.undo()
    assert ed.action.channels[("R_legJoint", "FLEX")].settings.interpolation == "step"
    assert value_at(ed, 0.9, "R_legJoint") == pytest.approx(0.3)


def test_interpolation_per_key_and_per_channel(ed):
    ed.set_interpolation("step", keys=[KeyRef(J, D, 0.0)])
    assert ed.action.keys(J, D)[0].interpolation == "step"
    assert value_at(ed, 0.25) == pytest.approx(0.2)           # held until the next key
    assert value_at(ed, 0.75) == pytest.approx(0.6)           # the next segment is still linear
    ed.undo()
    ed.set_interpolation("ease-in_ease-out", J, D)
    ease = (1 - math.cos(math.pi * 0.25)) / 2
    assert value_at(ed, 0.125) == pytest.approx(0.2 + 0.6 * ease)
    ed.set_channel_interpolation(J, "linear")
    assert value_at(ed, 0.125) == pytest.approx(0.35)
    ed.undo()
    ed.undo()
    assert ed.action.channels[(J, D)].settings.interpolation is None
    assert value_at(ed, 0.125) == pytest.approx(0.35)


def test_hermite_and_bezier_tangents(ed):
    ed.set_interpolation("hermite", J, D)
    ed.set_tangents(KeyRef(J, D, 0.0), out_slope=0.0)
    ed.set_tangents(KeyRef(J, D, 0.5), in_slope=0.0)
    u = 0.25  # hermite with flat ends: h00 = 2u³ - 3u² + 1
    h00 = 2 * u**3 - 3 * u**2 + 1
    assert value_at(ed, 0.125) == pytest.approx(0.2 * h00 + 0.8 * (1 - h00))
    ed.set_tangents(KeyRef(J, D, 0.0), out_slope=4.0)           # steeper leaving the first key
    assert value_at(ed, 0.125) > 0.2 * h00 + 0.8 * (1 - h00) + 0.05
    ed.undo()
    ed.undo()
    ed.undo()
    ed.undo()
    assert value_at(ed, 0.125) == pytest.approx(0.35)
    ed.set_interpolation("bezier", J, D)
    assert value_at(ed, 0.25) == pytest.approx(0.5, abs=1e-6)    # flat default handles: symmetric
    ed.set_tangents(KeyRef(J, D, 0.0), out_dt=0.2, out_dv=0.5)
    assert value_at(ed, 0.1) > 0.2 + (0.8 - 0.2) * 0.2 + 0.05      # handle lifts the start
    k = ed.action.keys(J, D)[0]
    assert (k.out_dt, k.out_dv) == (0.2, 0.5)


def test_per_dof_delay_and_end_advance(ed):
    ed.set_delay(J, D, delay=0.5)
    assert ed.action.channels[(J, D)].settings.delay == 0.5
    assert value_at(ed, 0.25) == pytest.approx(0.2)            # not started yet
    assert value_at(ed, 0.75) == pytest.approx(0.8)            # its 0.5 s key, now at 0.75 s
    assert value_at(ed, 0.5, "R_legJoint") == pytest.approx(0.5)   # other DOFs keep their timing
    ed.set_delay(J, D, advance=0.25)                           # starts at 0.5, ends at 0.75
    assert value_at(ed, 0.625) == pytest.approx(0.8)
    assert value_at(ed, 0.9) == pytest.approx(0.4)
    with pytest.raises(VartengError):
        ed.set_delay(J, D, delay=2.0)
    ed.undo()
    ed.undo()
    assert ed.action.channels[(J, D)].settings.delay is None
    assert value_at(ed, 0.25) == pytest.approx(0.5)


def test_joint_level_delay(ed):
    ed.key("R_legJoint", time=0.5)   # a key on every DOF of the leg
    ed.set_delay("R_legJoint", delay=0.2)
    assert ed.action.joint_settings["R_legJoint"].delay == 0.2
    assert value_at(ed, 0.1, "R_legJoint") == pytest.approx(0.3)


def test_copy_and_paste_keys(ed):
    ed.select(J)
    ed.seek(0.5)
    assert ed.copy() == 1      # no selected keys: the selected joint's keys at the current time
    refs = ed.paste(0.75)
    assert refs == [KeyRef(J, D, 0.75)]
    assert value_at(ed, 0.75) == pytest.approx(0.8)
    assert value_at(ed, 0.875) == pytest.approx(0.6)
    ed.select_keys([KeyRef(J, D, 0.0), KeyRef(J, D, 0.5)])
    ed.copy()
    ed.paste(0.25)             # 0.0 → 0.25 and 0.5 → 0.75 (replacing the pasted key there)
    assert [(k.time, k.value) for k in ed.action.keys(J, D)] == [(0.0, 0.2), (0.25, 0.2), (0.5, 0.8),
                                                                  (0.75, 0.8), (1.0, 0.4)]
    ed.undo()
    ed.undo()
    assert [k.time for k in ed.action.keys(J, D)] == [0.0, 0.5, 1.0]


def test_speed_duration_loop(ed):
    ed.set_speed(2.0)
    ed.play()
    ed.update(0.25)
    assert ed.time == pytest.approx(0.5)
    ed.pause()
    ed.undo()
    assert ed.action.speed == 1.0
    ed.set_duration(2.0)
    assert value_at(ed, 1.5) == pytest.approx(0.4)       # held after the last key
    with pytest.raises(VartengError):
        ed.set_duration(0.5)                             # before the last key
    ed.set_loop("repeat")
    ed.seek(0.25)
    ed.play()
    ed.update(2.0)                                       # 2.25 s → 0.25 s into the next cycle
    assert ed.time == pytest.approx(0.25)
    assert ed.pose[ed.skeleton.dof_index(J, D)] == pytest.approx(0.5)


def test_a_once_action_stops_at_its_end_and_plays_again(ed):
    ed.play()
    ed.update(3.0)
    assert ed.time == pytest.approx(1.0, abs=1e-6)
    assert ed.pose[ed.skeleton.dof_index(J, D)] == pytest.approx(0.4, abs=1e-6)
    ed.set_value(KeyRef(J, D, 1.0), 0.1)                # still editable at its end
    assert ed.pose[ed.skeleton.dof_index(J, D)] == pytest.approx(0.1, abs=1e-6)
    ed.pause()
    ed.play()
    ed.update(0.1)
    assert ed.time == pytest.approx(0.1)


def test_undo_redo_more_than_100_steps(ed):
    start = ed.action.copy()
    for i in range(120):
        ed.set_value(KeyRef(J, D, 0.5), (i % 50) / 50)
    end = ed.action.copy()
    assert len(ed.history) == 120
    for _ in range(120):
        assert ed.undo() is not None
    assert ed.undo() is None
    assert ed.action == start and not ed.dirty
    assert value_at(ed, 0.5) == pytest.approx(0.8)
    for _ in range(120):
        ed.redo()
    assert ed.action == end
    assert value_at(ed, 0.5) == pytest.approx(119 % 50 / 50)


def test_history_limit_keeps_the_newest_steps(scene):
    h = History(limit=100)
    act = simple_action(scene.skeleton)
    from varteng.editor.history import apply_all

    for i in range(130):
        h.push("v", apply_all(act, [("speed", 1.0 + i)]))
    assert len(h) == 100
    while h.undo(act):
        pass
    assert act.speed == 1.0 + 29   # the 30 oldest steps fell off
    assert h.dirty


def test_new_edit_clears_redo(ed):
    ed.set_value(KeyRef(J, D, 0.5), 0.1)
    ed.undo()
    assert ed.history.can_redo
    ed.set_value(KeyRef(J, D, 0.5), 0.3)
    assert not ed.history.can_redo


def test_save_keyframe_round_trip_and_dirty_flag(ed, tmp_path, scene):
    ed.set_interpolation("tcb", J, D, tension=0.5)
    ed.set_delay(J, D, advance=0.1)
    ed.set_tangents(KeyRef(J, D, 0.5), bias=0.3)
    p = tmp_path / "simple.xml"
    assert ed.save(p) and not ed.dirty and ed.path == p
    back = load_action(p, scene)
    assert back == ed.action
    e2 = Editor(scene, p)
    for t in (0.1, 0.37, 0.8):
        assert value_at(e2, t) == pytest.approx(value_at(ed, t), abs=1e-12)
    ed.set_value(KeyRef(J, D, 0.5), 0.1)
    assert ed.dirty
    ed.undo()
    assert not ed.dirty            # back to what was saved
    ed.undo()
    assert ed.dirty


def test_save_as_joint_mover_and_open_it(ed, tmp_path, scene):
    ed.set_interpolation("ease-in_ease-out", keys=[KeyRef(J, D, 0.5)])
    p = tmp_path / "jm.xml"
    assert ed.save(p, format="joint-mover"), ed.error
    from lxml import etree

    assert etree.parse(str(p)).getroot().find("joint_movement") is not None
    e2 = Editor(scene, p)
    assert e2.format == "joint-mover"
    for t in (0.0, 0.2, 0.5, 0.7, 0.95):
        assert value_at(e2, t) == pytest.approx(value_at(ed, t), abs=1e-9)
    e2.set_value(KeyRef(J, D, 0.5), 0.5)
    assert e2.save()                                   # back in its own format
    assert load_action(p, scene).kind == "joint-mover"


def test_saving_what_joint_mover_cannot_express_keeps_the_changes(tmp_path):
    e = Editor()                                       # the walk: catmull-rom curves
    e.set_speed(1.5)
    p = tmp_path / "walk.xml"
    assert not e.save(p, format="joint-mover")
    assert "not saved" in e.error and "joint-mover" in e.error
    assert not p.exists()
    assert e.dirty and e.action.speed == 1.5 and e.format == "keyframe"
    assert e.save(p) and load_action(p).speed == 1.5   # the keyframe format takes it


def test_saving_to_an_unwritable_path_says_so_and_keeps_the_changes(ed, tmp_path):
    ed.set_value(KeyRef(J, D, 0.5), 0.1)
    before = ed.action.copy()
    target = tmp_path / "missing" / "sub" / "out.xml"
    assert not ed.save(target)
    assert "not saved" in ed.error and "out.xml" in ed.error
    assert ed.dirty and ed.action == before and ed.path is None
    assert value_at(ed, 0.5) == pytest.approx(0.1)
    assert ed.undo() and not ed.dirty                  # the changes are still undoable


BAD = {
    "malformed.xml": "<action action_name='x' speed='1' cycle='false' numframes='1'>\n  <frame time='0'>\n",
    "unrelated.xml": "<?xml version='1.0'?>\n<scene description='not an action'>\n"
                     "  <node><transform description='t'><translation x='0' y='0' z='0'/></transform>"
                     "</node>\n"
                     "</scene>\n",
    "unknown_joint.xml": "<action action_name='x' speed='1' cycle='false' numframes='1'>\n"
                         "  <frame time='0'>\n    <joint joint_name='tailJoint'>\n"
                         "      <dof dofID='FLEX' position='0.5'/>\n    </joint>\n  </frame>\n</action>\n",
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_opening_a_bad_file_keeps_the_current_action(ed, tmp_path, name):
    ed.set_value(KeyRef(J, D, 0.5), 0.1)     # unsaved work in progress
    act, before = ed.action, ed.action.copy()
    p = tmp_path / name
    p.write_text(BAD[name])
    assert not ed.open(p, force=True)
    assert name in ed.error and ":" in ed.error
    if name != "malformed.xml":
        assert ed.error.split(name, 1)[1][0] == ":"       # file:line
    assert ed.action is act and ed.action == before
    assert ed.player.handles[0].action is act
    assert value_at(ed, 0.5) == pytest.approx(0.1)
    assert ed.dirty and ed.history.can_undo


def test_open_asks_before_losing_unsaved_changes(ed, tmp_path, scene):
    p = tmp_path / "other.xml"
    other = simple_action(scene.skeleton)
    other.name = "other"
    other.save(p)
    ed.set_value(KeyRef(J, D, 0.5), 0.1)
    assert not ed.open(p)
    assert ed.prompt is not None and ed.prompt.kind == "open" and "unsaved" in ed.prompt.message
    assert ed.action.name == "simple"
    assert not ed.answer("cancel")
    assert ed.action.name == "simple" and ed.dirty
    ed.open(p)
    assert ed.answer("discard")
    assert ed.action.name == "other" and not ed.dirty and not ed.history.can_undo
    assert value_at(ed, 0.5) == pytest.approx(0.8)
    assert ed.request_quit()
    ed.set_value(KeyRef(J, D, 0.5), 0.2)
    assert not ed.request_quit() and ed.prompt.kind == "quit"


def test_recent_files_are_kept(ed, tmp_path, scene):
    paths = []
    for i in range(3):
        p = tmp_path / f"a{i}.xml"
        simple_action(scene.skeleton).save(p)
        assert ed.open(p, force=True)
        paths.append(p.resolve())
    assert list(ed.recent)[:3] == paths[::-1]
    again = RecentFiles(tmp_path / "recent.json")
    assert list(again)[:3] == paths[::-1]
    paths[1].unlink()
    assert paths[1] not in list(RecentFiles(tmp_path / "recent.json"))


def test_ik_drag_then_key_the_result(ed):
    hand = "L_handJoint"
    start = ed.effector(hand)
    target = start + np.array([0.0, 0.15, 0.15])
    err = ed.ik_drag(hand, target)
    assert err < np.linalg.norm(target - start) / 2
    assert np.linalg.norm(ed.effector(hand) - target) == pytest.approx(err, abs=1e-6)
    moved = np.array(ed.pose)
    changed = {ed.skeleton.joint_names[ed.skeleton.dof_joint[d]] for d in ed.pose_edit.values}
    assert changed and hand not in changed          # the chain above the hand moved
    ed.select(hand)
    refs = ed.key()                                 # K: the selected joint and the IK chain
    assert {r.joint for r in refs} == changed | {hand}
    assert ed.history.undo_label.startswith("key")
    ed.seek(0.25)
    ed.seek(0.0)
    np.testing.assert_allclose(ed.pose, moved, atol=1e-9)
    assert np.linalg.norm(ed.effector(hand) - target) == pytest.approx(err, abs=1e-6)


def test_bad_edits_are_errors_that_change_nothing(ed):
    before = ed.action.copy()
    with pytest.raises(VartengError):
        ed.add_key(J, D, 0.5, 0.3)             # already a key there
    with pytest.raises(VartengError):
        ed.add_key(J, D, 0.3, 1.5)             # outside [0, 1]
    with pytest.raises(VartengError):
        ed.add_key("tailJoint", D, 0.3, 0.5)
    with pytest.raises(VartengError):
        ed.set_interpolation("wobbly", J, D)
    with pytest.raises(VartengError):
        ed.delete_keys()                       # nothing selected
    with pytest.raises(VartengError):
        ed.key()                               # no joint selected
    with pytest.raises(VartengError):
        ed.set_speed(0)
    assert ed.action == before and not ed.history.can_undo


def test_hot_reload_of_the_open_file(scene, tmp_path):
    p = tmp_path / "live.xml"
    simple_action(scene.skeleton).save(p)
    e = Editor(scene, p, watch=True, recent=None)
    try:
        changed = simple_action(scene.skeleton)
        changed.channels[(J, D)].keys[1].value = 0.1
        changed.save(p)
        _wait(e, lambda: e.action.keys(J, D)[1].value == 0.1)
        assert value_at(e, 0.5) == pytest.approx(0.1) and not e.dirty
        p.write_text("<action action_name='broken' speed='1'")   # a half-written file
        _wait(e, lambda: e.error is not None and "reload failed" in e.error)
        assert e.action.keys(J, D)[1].value == 0.1
        e.set_value(KeyRef(J, D, 0.5), 0.9)                      # unsaved edits win over a reload
        simple_action(scene.skeleton).save(p)
        _wait(e, lambda: any("changed on disk" in m for m in e.messages))
        assert e.action.keys(J, D)[1].value == 0.9
    finally:
        e.close()


def _wait(e: Editor, cond, timeout: float = 10.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        e.update(0.0)
        if cond():
            return
        time.sleep(0.02)
    raise AssertionError("the editor did not see the change in time")


def test_a_body_without_the_walk_starts_from_its_rest_pose():
    robot = varteng.load_scene(ROOT / "examples" / "robot" / "robot.xml")
    e = Editor(robot, recent=None)
    assert e.action.name == "new"
    assert len(e.action.channels) == robot.skeleton.n_dofs
    np.testing.assert_allclose(e.pose, robot.skeleton.rest_pose())


def test_a_joint_mover_file_edits_as_it_plays(scene):
    path = ROOT / "examples" / "actions" / "arm_raise.xml"
    e = Editor(scene, path, recent=None)
    assert e.format == "joint-mover" and not e.dirty
    assert any("noise" in m for m in e.messages)          # random noise cannot be keyed: said so
    noisy = scene.skeleton.dof_index("headJoint", "TWIST")
    keep = np.arange(scene.skeleton.n_dofs) != noisy
    p = varteng.Player(scene, rate=60)
    p.play(load_action(path, scene))
    for tick in (6, 30, 55, 90, 119):
        p.step(tick - p.tick)
        e.seek(tick / 60)
        np.testing.assert_allclose(e.pose[keep], p.pose[keep], atol=1e-9)


def test_saving_the_watched_file_keeps_the_history(scene, tmp_path):
    p = tmp_path / "jm.xml"
    simple_action(scene.skeleton).save(p)
    e = Editor(scene, p, watch=True, recent=None)
    try:
        e.set_interpolation("ease-in_ease-out", J, D)
        assert e.save(p, format="joint-mover")              # read back, it converts differently
        act = e.action
        time.sleep(0.5)
        for _ in range(10):
            e.update(0.0)
            time.sleep(0.02)
        assert e.action is act and e.history.can_undo and not e.dirty
    finally:
        e.close()


def test_preview_of_a_drag_is_the_edit_compiled_and_leaves_the_action_alone(scene, tmp_path):
    """A drag frame's preview is what the action would play if the drag were released now: the
    same samples as the edit applied to a full copy and compiled afresh. It compiles only the
    dragged channel (the others come from a clip of the action as it is), and neither the
    action nor the clip the player plays changes."""
    e = Editor(scene, varteng.walk_action(scene), recent=tmp_path / "recent.json")
    try:
        act = e.action
        before = act.copy()
        version = act.version
        key = act.keys("L_thighJoint", "FLEX")[2]
        ops = e.drag_ops([KeyRef("L_thighJoint", "FLEX", key.time)], 0.05, -0.1)
        got = e.preview(ops)
        assert got is not None
        trial, clip = got
        full = act.copy()
        from varteng.editor.history import apply_all

        apply_all(full, ops)
        ref = full.compile(scene.skeleton)
        times = np.linspace(0.0, full.length, 301)
        assert list(clip.dofs) == list(ref.dofs)
        np.testing.assert_array_equal(clip.sample(times)[0], ref.sample(times)[0])
        assert act == before and act.version == version  # the action is untouched
        # a second frame of the same drag, further on: one channel compiled again, not the action
        ops2 = e.drag_ops([KeyRef("L_thighJoint", "FLEX", key.time)], 0.08, -0.15)
        _, clip2 = e.preview(ops2)
        assert clip2.channel_compiles == clip.channel_compiles
        same = [k for k in clip.codes if clip.codes[k] is clip2.codes[k]]
        assert len(same) == len(clip.codes) - 1 and ("L_thighJoint", "FLEX") not in same
        # an edit of the whole action (the speed) previews through a full copy, still exact
        _, fast = e.preview([("speed", 2.0)])
        assert fast.speed == 2.0 and act.speed != 2.0
        # a refused edit previews as None
        assert e.preview([("del", "L_thighJoint", "FLEX", 123.0)]) is None
    finally:
        e.close()


def test_trial_copy_shares_untouched_channels_and_borrows_their_compiled_code(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    c1 = w.compile(sk)
    k = ("L_thighJoint", "FLEX")
    t = w.trial_copy([k])
    assert t.based_on == w.uid and w.based_on is None and t.uid != w.uid
    assert t.channels[k] is not w.channels[k]
    assert all(t.channels[o] is w.channels[o] for o in w.channels if o != k)
    t.set_key(*k, w.keys(*k)[1].time, 0.9)
    assert w.keys(*k)[1].value != 0.9  # the original's channel did not change
    c2 = t.compile(sk, reuse=c1)
    assert c2.channel_compiles == c1.channel_compiles + 1
    # the original edits a channel the copy shares: a clip of the copy is not lent back for it
    o = ("R_thighJoint", "FLEX")
    w.set_key(*o, w.keys(*o)[1].time, 0.1)
    c3 = w.compile(sk, reuse=c2)  # c2 is the copy's clip, not the original's: nothing reused
    c4 = w.compile(sk, reuse=c1)
    np.testing.assert_array_equal(c3.sample(np.linspace(0, 1, 50))[0], c4.sample(np.linspace(0, 1, 50))[0])
    assert c4.codes[o] is not c1.codes[o] and c4.codes[k] is c1.codes[k]
