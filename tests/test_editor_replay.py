"""Scripted editor runs (`varteng edit --replay events.json`): recorded mouse and keyboard events
fed to the real interface, headless (EGL) and through a real window's input callbacks under Xvfb,
then `--save`/`--screenshot`. The dead-key, drag and undo cases of issue 15 as a person does them:
look at the screen (the probe below reads where the interface drew a key mark, as a recorder
would see it), press, drag, type."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from editor_helpers import offscreen_editor
from render_helpers import Xvfb

import varteng
from varteng.cli import main
from varteng.limits import snap_time

SIZE = (960, 720)
JOINT = "chestJoint"      # its track is in view without scrolling at this size


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


@pytest.fixture(scope="module")
def layout(scene):
    """Where the interface draws things at SIZE (the layout is built in code: the same every run)."""
    with offscreen_editor(scene, SIZE, frames_first=3) as (app, _, _):
        tl = app.timeline
        row = tl.rows().index((JOINT, None))
        return {"y": tl.row_y(row), "x_of": (tl.geom[0], tl.geom[1])}


def mark_xy(layout, t: float) -> tuple[float, float]:
    x0, pps = layout["x_of"]
    return round(x0 + t * pps, 1), layout["y"]


def write(tmp_path: Path, events, name="events.json") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps({"size": list(SIZE), "events": events}))
    return p


def click(x, y, t0):
    return [{"t": t0, "type": "move", "x": x, "y": y}, {"t": t0 + 0.05, "type": "press"},
            {"t": t0 + 0.1, "type": "release"}]


def drag(start, end, t0, steps=4):
    ev = [{"t": t0, "type": "move", "x": start[0], "y": start[1]}, {"t": t0 + 0.05, "type": "press"}]
    for k in range(1, steps + 1):
        ev.append({"t": t0 + 0.05 + 0.05 * k, "type": "move", "x": start[0] + (end[0] - start[0]) * k / steps,
                   "y": start[1] + (end[1] - start[1]) * k / steps})
    ev.append({"t": t0 + 0.1 + 0.05 * steps, "type": "release"})
    return ev


def run(tmp_path, events, *extra) -> tuple[int, Path]:
    out = tmp_path / "out.xml"
    rc = main(["edit", "--size", f"{SIZE[0]}x{SIZE[1]}", "--replay", str(write(tmp_path, events)),
               "--headless", "--save", str(out), *extra])
    return rc, out


def key_times(path: Path, scene, joint=JOINT) -> dict[str, list[float]]:
    act = varteng.load_action(path, scene)
    return {d: [k.time for k in act.keys(joint, d)] for (j, d) in act.channels if j == joint}


@pytest.mark.parametrize("t", [0.4125, 0.825, 0.9625])
def test_a_dead_key_column_is_clicked_and_deleted(tmp_path, scene, layout, t):
    """The walk's key columns at 0.4125, 0.825 and 0.9625 s could not be selected: a click then
    Delete removed nothing."""
    x, y = mark_xy(layout, t)
    rc, out = run(tmp_path, click(x, y, 0.1) + [{"t": 0.3, "type": "key", "key": "delete"}])
    assert rc == 0
    before = {d: [k.time for k in varteng.walk_action(scene).keys(JOINT, d)]
              for d in ("FLEX", "ADDUCT", "TWIST")}
    after = key_times(out, scene)
    for d, times in before.items():
        if t in times:
            assert t not in after[d], d
            assert len(after[d]) == len(times) - 1
    assert any(t in times for times in before.values())


def test_a_dead_key_column_drags_in_one_motion_and_undo_puts_it_back(tmp_path, scene, layout):
    t = 0.825
    x, y = mark_xy(layout, t)
    dx = 6 / 60 * layout["x_of"][1]     # six ticks of the 60 Hz clock later
    events = drag((x, y), (x + dx, y), 0.1)
    rc, out = run(tmp_path, events)
    assert rc == 0
    moved = key_times(out, scene)
    for times in moved.values():
        assert t not in times and snap_time(t + 0.1) in times
    # the same drag, then Ctrl+Z: the file is the walk again
    rc, out = run(tmp_path, events + [{"t": 1.0, "type": "key", "key": "z", "mods": ["ctrl"]}])
    assert rc == 0
    assert varteng.load_action(out, scene) == varteng.walk_action(scene)


def test_box_selection_then_arrow_keys_nudge_the_keys(tmp_path, scene, layout):
    """A box over two key columns selects them; Right moves them one tick, Shift+Right ten."""
    x1, y = mark_xy(layout, 0.1375)
    x2, _ = mark_xy(layout, 0.275)
    events = drag((x1 - 8, y - 6), (x2 + 8, y + 6), 0.1) + [
        {"t": 0.6, "type": "key", "key": "right"},
        {"t": 0.7, "type": "key", "key": "right", "mods": ["shift"]}]
    rc, out = run(tmp_path, events)
    assert rc == 0
    for times in key_times(out, scene).values():
        assert 0.1375 not in times and 0.275 not in times
        for t in (0.1375, 0.275):   # each press moves the keys on the time grid
            assert snap_time(snap_time(t + 1 / 60) + 10 / 60) in times


def test_shift_click_adds_a_column_and_delete_removes_both(tmp_path, scene, layout):
    xa, y = mark_xy(layout, 0.4125)
    xb, _ = mark_xy(layout, 0.9625)
    events = click(xa, y, 0.1) + [{"t": 0.25, "type": "key_down", "key": "shift"}] + click(xb, y, 0.3) + [
        {"t": 0.5, "type": "key_up", "key": "shift"}, {"t": 0.6, "type": "key", "key": "delete"}]
    rc, out = run(tmp_path, events)
    assert rc == 0
    for times in key_times(out, scene).values():
        assert 0.4125 not in times and 0.9625 not in times and 0.825 in times


def test_the_screenshot_shows_the_end_of_the_replay(tmp_path, layout):
    shot = tmp_path / "end.png"
    rc, _ = run(tmp_path, [{"t": 0.0, "type": "key", "key": "space"}, {"t": 0.5, "type": "wait"}],
                "--screenshot", str(shot))
    assert rc == 0 and shot.is_file()
    from PIL import Image

    with Image.open(shot) as im:
        assert im.size == SIZE


@pytest.mark.parametrize("events, message", [
    ([{"type": "move", "x": 10, "y": 10}, {"type": "jump"}], r"event 1 \(jump\): unknown event type 'jump'"),
    ([{"type": "move", "x": 2000, "y": 10}], r"event 0 \(move\): x=2000 is outside the 960x720 window"),
    ([{"type": "move", "x": 5, "y": -1}], r"event 0 \(move\): y=-1 is outside"),
    ([{"type": "key", "key": "hyper"}], r"event 0 \(key\): unknown key 'hyper'"),
    ([{"t": 1.0, "type": "wait"}, {"t": 0.5, "type": "wait"}], r"event 1 \(wait\): t=0.5 s is before"),
    ([{"type": "press", "button": "left", "x": 3}], r"event 0 \(press\): unknown field\(s\) x"),
    ({"events": [], "size": [640, 480]}, r"recorded in a \[640, 480\] window.*--size 640x480"),
])
def test_bad_events_files_are_errors_naming_the_event(tmp_path, capsys, events, message):
    import re

    p = tmp_path / "bad.json"
    p.write_text(json.dumps(events))
    out = tmp_path / "out.xml"
    rc = main(["edit", "--size", f"{SIZE[0]}x{SIZE[1]}", "--replay", str(p), "--headless", "--save", str(out)])
    err = capsys.readouterr().err
    assert rc == 1
    assert re.search(message, err), err
    assert str(p) in err and not out.exists()     # checked before anything ran: nothing written


def test_a_file_that_is_not_json_names_its_line(tmp_path, capsys):
    p = tmp_path / "bad.json"
    p.write_text('[\n{"type": "wait"},\n{"type": oops}\n]')
    assert main(["edit", "--replay", str(p), "--headless"]) == 1
    assert f"{p}:3: not JSON" in capsys.readouterr().err


def test_the_replay_goes_through_a_real_window_under_xvfb(tmp_path, scene, layout):
    """The same dead-key case through the window's GLFW input callbacks (a real X server)."""
    x, y = mark_xy(layout, 0.4125)
    ev = write(tmp_path, click(x, y, 0.1) + [{"t": 0.3, "type": "key", "key": "delete"}])
    out = tmp_path / "win.xml"
    shot = tmp_path / "win.png"
    with Xvfb("1280x900x24") as display:
        env = dict(os.environ, DISPLAY=display, VARTENG_CONFIG=str(tmp_path))
        p = subprocess.run([sys.executable, "-m", "varteng", "edit", "--size", f"{SIZE[0]}x{SIZE[1]}",
                            "--replay", str(ev), "--save", str(out), "--screenshot", str(shot)],
                           capture_output=True, text=True, timeout=300, env=env)
    assert p.returncode == 0, p.stderr
    assert "(window)" in p.stdout
    after = key_times(out, scene)
    assert all(0.4125 not in times for times in after.values())
    assert shot.is_file()


ARM = {"L_armJoint", "L_forearmJoint", "L_handJoint"}


@pytest.fixture(scope="module")
def hand_xy(scene):
    """Where the left hand is drawn in the 3D view at SIZE, in window pixels: a point of the hand's
    part between the wrist and the effector that the view's picker names as the hand."""
    from varteng.render.picking import project

    with offscreen_editor(scene, SIZE, frames_first=3) as (app, _, ed):
        view, j = app.view, scene.skeleton.joint_index("L_handJoint")
        wrist, tip = scene.skeleton.joint_positions(ed.world)[j], ed.effector(j)
        for f in (0.5, 0.3, 0.7, 0.15, 0.85):
            x, y = project(view.renderer.view_proj, wrist + f * (tip - wrist), view.size)
            if view.pick(x, y) == j:
                return round(view.origin[0] + x, 1), round(view.origin[1] + y, 1)
    pytest.fail("the left hand is not under any of the points tried")


def test_an_ik_drag_moves_the_arm_alone_and_undo_gives_back_the_walk(tmp_path, scene, hand_xy):
    """IK mode (I), drag the left hand, key it (K): only the arm's DOFs are keyed (the body no
    longer leans back nor lifts a foot); then Ctrl+Z: the file is the walk again."""
    x, y = hand_xy
    events = ([{"t": 0.05, "type": "key", "key": "i"}] + drag((x, y), (x + 30, y - 30), 0.1, steps=6)
              + [{"t": 1.0, "type": "key", "key": "k"}])
    rc, out = run(tmp_path, events)
    assert rc == 0
    walk, posed = varteng.walk_action(scene), varteng.load_action(out, scene)
    changed = {j for (j, d) in posed.channels if posed.keys(j, d) != walk.keys(j, d)}
    assert changed and changed <= ARM, changed
    rc, out = run(tmp_path, events + [{"t": 1.2, "type": "key", "key": "z", "mods": ["ctrl"]}])
    assert rc == 0
    assert varteng.load_action(out, scene) == walk
