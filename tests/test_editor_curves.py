"""The curve editor and the status line as an animator uses them (issue 15, item 1), on the real
interface drawn offscreen (EGL): the nearest key within a few pixels is picked, press and drag is
one motion (for every selected key), the curves are redrawn while dragging, a box selects keys,
Shift+click adds, a newly keyed curve comes into view, arrow keys nudge, and an error in the
status line goes away at the next command that succeeds."""

from __future__ import annotations

import numpy as np
import pytest
from editor_helpers import frames, offscreen_editor

import varteng
from varteng.editor import KeyRef
from varteng.editor.curves import joint_curves
from varteng.limits import snap_time

SIZE = (960, 720)


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


@pytest.fixture
def ui(scene):
    with offscreen_editor(scene, SIZE) as ui:
        yield ui


def press(app, surf, x, y):
    io = app.imgui.get_io()
    io.add_mouse_pos_event(x, y)
    frames(app, surf)
    io.add_mouse_button_event(0, True)
    frames(app, surf)


def move(app, surf, x, y):
    app.imgui.get_io().add_mouse_pos_event(x, y)
    frames(app, surf)


def release(app, surf):
    app.imgui.get_io().add_mouse_button_event(0, False)
    frames(app, surf, 2)


def key(app, surf, k, shift=False):
    io, K = app.imgui.get_io(), app.imgui.Key
    io.add_key_event(K.mod_shift, shift)
    io.add_key_event(k, True)
    frames(app, surf)
    io.add_key_event(k, False)
    io.add_key_event(K.mod_shift, False)
    frames(app, surf)


def committed(ed, joint, dof):
    return next(c.values for c in joint_curves(ed.action, ed.handle.clip, ed.skeleton, joint, 240) if c.dof == dof)


def test_the_curves_are_redrawn_while_a_key_is_dragged(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    frames(app, surf, 3)
    k = ed.action.keys("L_armJoint", "FLEX")[4]          # the lowest point of the swing
    ref = KeyRef("L_armJoint", "FLEX", k.time)
    x, y = app.curves.key_pixels[ref]
    before = committed(ed, "L_armJoint", "FLEX").copy()
    press(app, surf, x, y)
    for i in range(1, 4):
        move(app, surf, x, y - 20 * i)                   # up: a larger value
    assert not ed.history.can_undo                       # nothing committed yet ...
    drawn = app.curves.drawn["FLEX"]
    t = np.linspace(0, ed.length, 240)
    near = np.abs(t - k.time).argmin()
    assert drawn[near] > before[near] + 0.02             # ... but the curve follows the mouse
    assert app.curves.key_pixels[ref][1] < y - 50        # and so does the key
    release(app, surf)
    assert ed.history.undo_label.startswith("drag")
    np.testing.assert_allclose(app.curves.drawn["FLEX"], committed(ed, "L_armJoint", "FLEX"))
    assert ed.key_at(ref).value > k.value + 0.02


def test_the_nearest_of_two_close_keys_is_picked(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    frames(app, surf, 3)
    t = ed.action.keys("L_armJoint", "FLEX")[2].time
    a, b = KeyRef("L_armJoint", "FLEX", t), KeyRef("L_armJoint", "ADDUCT", t)
    # put the ADDUCT key 4 px above the FLEX key: both are within reach of a click between them
    (xa, ya) = app.curves.key_pixels[a]
    k2 = ed.action.keys("L_armJoint", "FLEX")[4]
    px_per_value = (app.curves.key_pixels[KeyRef("L_armJoint", "FLEX", k2.time)][1] - ya) / (
        k2.value - ed.key_at(a).value)
    ed.set_value(b, ed.key_at(a).value - 4 / px_per_value)
    frames(app, surf, 3)
    xb, yb = app.curves.key_pixels[b]
    assert abs(yb - (ya - 4)) < 1.0 and abs(xb - xa) < 0.5
    for (x, y), want in (((xa, ya - 1), a), ((xb, yb + 1), b)):
        press(app, surf, x, y)
        release(app, surf)
        assert ed.selected_keys == {want}


def test_dragging_one_of_several_selected_keys_moves_them_all_in_one_step(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    keys = ed.action.keys("L_armJoint", "FLEX")
    refs = [KeyRef("L_armJoint", "FLEX", keys[i].time) for i in (2, 3)]
    ed.select_keys(refs)
    frames(app, surf, 3)
    x, y = app.curves.key_pixels[refs[0]]
    press(app, surf, x, y)
    for i in range(1, 4):
        move(app, surf, x, y - 10 * i)
    release(app, surf)
    assert ed.history.undo_label == "drag 2 keys"
    for i in (2, 3):
        assert ed.action.keys("L_armJoint", "FLEX")[i].value > keys[i].value + 0.01
    assert ed.selected_keys == set(refs)                  # same times: only the values moved
    ed.undo()
    assert [k.value for k in ed.action.keys("L_armJoint", "FLEX")] == [k.value for k in keys]


def test_a_box_selects_the_keys_inside_and_shift_adds_to_the_selection(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    frames(app, surf, 3)
    px = app.curves.key_pixels
    flex = [r for r in px if r.dof == "FLEX"]
    first, second = sorted(flex, key=lambda r: r.time)[1:3], sorted(flex, key=lambda r: r.time)[5:6]
    xs, ys = [px[r][0] for r in first], [px[r][1] for r in first]
    press(app, surf, min(xs) - 5, min(ys) - 5)
    move(app, surf, (min(xs) + max(xs)) / 2, max(ys))
    move(app, surf, max(xs) + 5, max(ys) + 5)
    assert app.curves.box_rect is not None
    release(app, surf)
    assert ed.selected_keys == set(first)
    x, y = px[second[0]]
    io = app.imgui.get_io()
    io.add_key_event(app.imgui.Key.mod_shift, True)
    press(app, surf, x + 1, y)                            # Shift+click adds a key
    release(app, surf)
    io.add_key_event(app.imgui.Key.mod_shift, False)
    frames(app, surf)
    assert ed.selected_keys == set(first) | set(second)
    press(app, surf, x + 1, y)                            # a plain click: only that key
    release(app, surf)
    assert ed.selected_keys == set(second)


def test_a_newly_keyed_curve_comes_into_view(ui):
    app, surf, ed = ui
    ed.select("headJoint")                               # the walk nods it within 0.47 to 0.52
    frames(app, surf, 3)
    assert app.curves.view[3] < 0.7
    ed.add_key("headJoint", "ADDUCT", 0.3, 0.95)         # a new curve far above the view
    frames(app, surf, 3)
    x0, x1, y0, y1 = app.curves.view
    assert y0 <= 0.95 <= y1 and x0 <= 0.3 <= x1


def test_arrow_keys_nudge_selected_keys_and_step_time_without(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    k = ed.action.keys("L_armJoint", "FLEX")[2]
    ref = KeyRef("L_armJoint", "FLEX", k.time)
    ed.select_keys([ref])
    frames(app, surf, 2)
    K = app.imgui.Key
    key(app, surf, K.up_arrow)
    assert ed.key_at(ref).value == pytest.approx(k.value + 0.01)
    key(app, surf, K.right_arrow, shift=True)
    moved = KeyRef("L_armJoint", "FLEX", snap_time(k.time + 10 / 60))
    assert ed.selected_keys == {moved} and ed.key_at(moved).value == pytest.approx(k.value + 0.01)
    ed.selected_keys.clear()
    t = ed.time
    key(app, surf, K.right_arrow)
    assert ed.time == pytest.approx(t + 1 / 60)


def test_an_error_in_the_status_line_clears_at_the_next_success(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    ref = KeyRef("L_armJoint", "FLEX", 0.0)
    ed.select_keys([ref])
    frames(app, surf, 2)
    K = app.imgui.Key
    key(app, surf, K.left_arrow)                          # a key at 0 s cannot move earlier
    assert ed.error and "before 0 s" in ed.error
    key(app, surf, K.up_arrow)                            # the next command succeeds
    assert ed.error is None


def test_the_curves_follow_a_drag_of_key_marks_in_the_timeline(ui):
    app, surf, ed = ui
    ed.select("chestJoint")
    frames(app, surf, 3)
    tl = app.timeline
    row = tl.rows().index(("chestJoint", None))
    t0 = ed.key_times("chestJoint")[2]
    x, y = tl.x_of(t0), tl.row_y(row)
    dof = next(iter(app.curves.drawn))
    before = committed(ed, "chestJoint", dof).copy()
    press(app, surf, x, y)
    for i in range(1, 4):
        move(app, surf, x + i * 4 / 60 * tl.geom[1], y)      # twelve ticks later, not released
    assert not ed.history.can_undo
    assert np.abs(app.curves.drawn[dof] - before).max() > 1e-3
    release(app, surf)
    assert ed.history.undo_label.startswith("move")
    np.testing.assert_allclose(app.curves.drawn[dof], committed(ed, "chestJoint", dof))
