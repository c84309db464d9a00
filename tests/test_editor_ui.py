"""The editor's interface on a real EGL context (Mesa llvmpipe) and, for the window, a real X
server (Xvfb): the headless screenshot against a stored reference, the four panels and the
selected joint's curves, picking by a click at a joint's projected position, mouse and keys
driving the command layer, errors shown in the interface."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from editor_helpers import frames, offscreen_editor
from render_helpers import Xvfb, compare_reference

import varteng
from varteng.cli import main
from varteng.editor import Editor, KeyRef
from varteng.editor.app import PANELS, App
from varteng.editor.curves import DOF_COLORS
from varteng.render.meshes import world_points
from varteng.render.picking import project

SIZE = (960, 600)


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


@pytest.fixture
def ui(scene):
    """(app, surface, editor): the interface over the walk, drawn offscreen."""
    with offscreen_editor(scene, SIZE) as ui:
        yield ui


def colour_pixels(img, rgb, tol=40) -> np.ndarray:
    want = np.round(np.asarray(rgb) * 255).astype(np.int16)
    return np.abs(img.astype(np.int16) - want).max(axis=2) <= tol


def crop(img, rect):
    x, y, w, h = (int(v) for v in rect)
    return img[y:y + h, x:x + w]


def test_screenshot_command_matches_the_reference(tmp_path):
    out = tmp_path / "editor.png"
    rc = main(["edit", "--screenshot", str(out), "--size", f"{SIZE[0]}x{SIZE[1]}", "--at", "0.3",
               "--select", "L_armJoint"])
    assert rc == 0 and out.is_file()
    from PIL import Image

    with Image.open(out) as im:
        img = np.asarray(im.convert("RGB"))
    assert img.shape == (SIZE[1], SIZE[0], 3)
    compare_reference("editor_walk_L_arm", img)


def test_all_four_panels_and_the_selected_joints_curves(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    ed.seek(0.3)
    img = frames(app, surf, 3)
    assert set(app.panel_rects) == set(PANELS)
    rects = app.panel_rects
    for name, (x, y, w, h) in rects.items():
        assert w > 150 and h > 120, name
        assert x >= 0 and y >= 0 and x + w <= SIZE[0] + 1 and y + h <= SIZE[1] + 1, name
    names = list(rects)
    for i, a in enumerate(names):           # docked side by side: no two panels overlap
        for b in names[i + 1:]:
            ax, ay, aw, ah = rects[a]
            bx, by, bw, bh = rects[b]
            assert ax + aw <= bx + 1 or bx + bw <= ax + 1 or ay + ah <= by + 1 or by + bh <= ay + 1, (a, b)
    curves = crop(img, rects["Curves"])
    flex = colour_pixels(curves, DOF_COLORS[0]).sum()
    adduct = colour_pixels(curves, DOF_COLORS[1]).sum()
    twist = colour_pixels(curves, DOF_COLORS[2], tol=25).sum()
    assert flex > 300 and adduct > 300      # the walk keys the arm's FLEX and ADDUCT
    assert twist < 50                       # ... and not its TWIST
    # the 3D view shows the body with the selected joint highlighted (the renderer's orange)
    view = crop(img, rects["3D view"])
    assert colour_pixels(view, (1.0, 0.55, 0.1), tol=60).sum() > 200
    ed.select(None)
    img = frames(app, surf, 2)
    assert colour_pixels(crop(img, app.panel_rects["Curves"]), DOF_COLORS[0]).sum() < 50


def _joint_pixel(app, ed, joint: str) -> tuple[float, float]:
    """Screen position of the centre of ``joint``'s geometry in the 3D view."""
    r = app.view.renderer
    m = r.meshes[0]
    slots = np.concatenate([ed.world, r.placement[:1]])
    j = ed.skeleton.joint_index(joint)
    pts = world_points(m, slots)[m.joints == j]
    x, y = project(r.view_proj, pts.mean(axis=0), app.view.size)
    return app.view.origin[0] + x, app.view.origin[1] + y


def click(app, surf, x, y):
    io = app.imgui.get_io()
    io.add_mouse_pos_event(x, y)
    frames(app, surf)
    io.add_mouse_button_event(0, True)
    frames(app, surf)
    io.add_mouse_button_event(0, False)
    frames(app, surf)


@pytest.mark.parametrize("joint", ["headJoint", "chestJoint", "L_forearmJoint", "R_legJoint", "L_legJoint"])
def test_a_click_at_a_joints_projected_position_selects_it(ui, joint):
    app, surf, ed = ui
    frames(app, surf, 2)
    x, y = _joint_pixel(app, ed, joint)
    click(app, surf, x, y)
    assert ed.selected_name == joint


def test_a_click_on_the_background_clears_the_selection(ui):
    app, surf, ed = ui
    ed.select("headJoint")
    frames(app, surf, 2)
    ox, oy = app.view.origin
    click(app, surf, ox + 8, oy + app.view.size[1] - 8)   # the floor's far corner
    assert ed.selected is None


def test_dragging_the_selected_joint_turns_its_dofs(ui):
    app, surf, ed = ui
    ed.select("L_forearmJoint")
    frames(app, surf, 2)
    d = ed.skeleton.dof_index("L_forearmJoint", "FLEX")
    before = float(ed.pose[d])
    x, y = _joint_pixel(app, ed, "L_forearmJoint")
    io = app.imgui.get_io()
    io.add_mouse_pos_event(x, y)
    frames(app, surf)
    io.add_mouse_button_event(0, True)
    frames(app, surf)
    for k in range(1, 6):
        io.add_mouse_pos_event(x + 12 * k, y)
        frames(app, surf)
    io.add_mouse_button_event(0, False)
    frames(app, surf)
    assert ed.pose[d] == pytest.approx(before + 60 / 300, abs=1e-6)
    assert ed.selected_name == "L_forearmJoint" and ed.pose_edit
    # K keys the moved pose at the current time
    io.add_key_event(app.imgui.Key.k, True)
    frames(app, surf)
    io.add_key_event(app.imgui.Key.k, False)
    frames(app, surf)
    assert not ed.pose_edit
    k = next(k for k in ed.action.keys("L_forearmJoint", "FLEX") if k.time == 0.0)
    assert k.value == pytest.approx(before + 60 / 300, abs=1e-6)
    # Ctrl+Z undoes it
    io.add_key_event(app.imgui.Key.mod_ctrl, True)
    io.add_key_event(app.imgui.Key.z, True)
    frames(app, surf)
    io.add_key_event(app.imgui.Key.z, False)
    io.add_key_event(app.imgui.Key.mod_ctrl, False)
    frames(app, surf)
    assert ed.pose[d] == pytest.approx(before)


def test_dragging_a_key_mark_on_the_timeline_moves_the_keys(ui):
    app, surf, ed = ui
    frames(app, surf, 2)
    tl = app.timeline
    rows = tl.rows()
    row = rows.index(("chestJoint", None))   # a track in view without scrolling
    t0 = ed.key_times("chestJoint")[1]
    x = tl.x_of(t0)
    y = tl.row_y(row)
    io = app.imgui.get_io()
    io.add_mouse_pos_event(x, y)
    frames(app, surf)
    io.add_mouse_button_event(0, True)
    frames(app, surf)
    assert ed.selected_keys == set(ed.keys_at("chestJoint", t0))
    dx = 6 / 60 * tl.geom[1]                     # six ticks later
    for k in range(1, 4):
        io.add_mouse_pos_event(x + dx * k / 3, y)
        frames(app, surf)
    io.add_mouse_button_event(0, False)
    frames(app, surf)
    times = ed.key_times("chestJoint")
    assert t0 not in times and round(t0 + 0.1, 6) in times
    assert ed.history.undo_label.startswith("move")


def test_opening_a_bad_file_shows_the_error_in_the_interface(ui, tmp_path):
    app, surf, ed = ui
    menu = lambda img: img[:22]  # noqa: E731 - the menu bar carries the status line
    img = frames(app, surf, 2)
    assert colour_pixels(menu(img), (0.95, 0.35, 0.3), tol=40).sum() == 0
    bad = tmp_path / "broken.xml"
    bad.write_text("<action action_name='x' speed='1' cycle='false' numframes='1'>\n  <frame time='0'>")
    act = ed.action
    assert not ed.open(bad, force=True)
    img = frames(app, surf, 2)
    assert colour_pixels(menu(img), (0.95, 0.35, 0.3), tol=40).sum() > 30   # the message, in red
    assert ed.action is act and "broken.xml" in ed.error


def test_unsaved_changes_prompt_in_the_interface(ui, tmp_path):
    app, surf, ed = ui
    ed.set_speed(2.0)
    p = tmp_path / "w.xml"
    ed.action.copy().save(p)
    assert not ed.open(p)
    frames(app, surf, 2)
    assert app.shown_popup == "Unsaved changes"
    ed.answer("cancel")
    frames(app, surf, 2)
    assert app.shown_popup is None
    assert ed.dirty and ed.action.speed == 2.0


def test_screenshot_errors_are_messages(tmp_path, capsys):
    assert main(["edit", "--screenshot", str(tmp_path / "x.png"), "--select", "tailJoint"]) == 1
    assert "tailJoint" in capsys.readouterr().err
    assert main(["edit", "--screenshot", str(tmp_path / "x.jpg")]) == 1
    assert main(["edit", "--screenshot", str(tmp_path / "x.png"), "--size", "10x99999"]) == 1


def test_edit_opens_a_window_under_xvfb(tmp_path):
    with Xvfb("1280x800x24") as display:
        env = dict(os.environ, DISPLAY=display, VARTENG_CONFIG=str(tmp_path))
        p = subprocess.run([sys.executable, "-m", "varteng", "edit", "--frames", "5", "--size", "800x560",
                            "--select", "headJoint"], capture_output=True, text=True, timeout=240, env=env)
    assert p.returncode == 0, p.stderr
    assert "edited for 5 frames" in p.stdout


def test_window_input_reaches_the_editor(scene, tmp_path, monkeypatch):
    """Real GLFW callbacks (as the window system calls them) feed ImGui and reach the commands."""
    from varteng.editor.glfw_input import ImGuiInput
    from varteng.render import Window

    with Xvfb("1024x768x24") as display:
        monkeypatch.setenv("DISPLAY", display)
        ed = Editor(scene, recent=None)
        with Window((800, 560), visible=True) as win:
            app = App(ed, win.ctx, win.size)
            try:
                inp = ImGuiInput(win, app)
                g = win.glfw
                app.frame(1 / 60, win.begin())
                win.swap()
                inp.on_key(win.handle, g.KEY_SPACE, 0, g.PRESS, 0)
                app.frame(1 / 60, win.begin())
                inp.on_key(win.handle, g.KEY_SPACE, 0, g.RELEASE, 0)
                assert ed.playing
                app.frame(0.5, win.begin())
                assert ed.time > 0.3
                inp.on_key(win.handle, g.KEY_SPACE, 0, g.PRESS, 0)
                app.frame(1 / 60, win.begin())
                inp.on_key(win.handle, g.KEY_SPACE, 0, g.RELEASE, 0)
                assert not ed.playing
                app.frame(1 / 60, win.begin())
                x, y = _joint_pixel(app, ed, "headJoint")
                inp.on_cursor(win.handle, x, y)
                app.frame(1 / 60, win.begin())
                inp.on_button(win.handle, g.MOUSE_BUTTON_LEFT, g.PRESS, 0)
                app.frame(0.0, win.begin())
                inp.on_button(win.handle, g.MOUSE_BUTTON_LEFT, g.RELEASE, 0)
                app.frame(0.0, win.begin())
                assert ed.selected_name == "headJoint"
                win.swap()
            finally:
                app.release()


def test_keys_mark_and_key_refs_shown(ui):
    """The timeline marks come from the action: a new key appears as a mark on its track."""
    app, surf, ed = ui
    ed.add_key("L_handJoint", "FLEX", 0.5, 0.7)
    frames(app, surf)
    marks = [h for h in app.timeline.hits if h[2][0] == "mark" and h[2][1] == "L_handJoint"]
    assert [m[2][2] for m in marks] == [0.5]
    assert KeyRef("L_handJoint", "FLEX", 0.5) in set(ed.keys_at("L_handJoint", 0.5))


def drag(app, surf, start, end, steps=4):
    """Press at ``start``, move to ``end`` in ``steps`` frames, release (screen pixels)."""
    io = app.imgui.get_io()
    io.add_mouse_pos_event(*start)
    frames(app, surf)
    io.add_mouse_button_event(0, True)
    frames(app, surf)
    for k in range(1, steps + 1):
        io.add_mouse_pos_event(start[0] + (end[0] - start[0]) * k / steps,
                               start[1] + (end[1] - start[1]) * k / steps)
        frames(app, surf)
    io.add_mouse_button_event(0, False)
    frames(app, surf, 2)


def test_dragging_a_key_in_the_curve_editor_moves_it_in_time_and_value(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    frames(app, surf, 3)
    times = [k.time for k in ed.action.keys("L_armJoint", "FLEX")]
    k0 = ed.action.keys("L_armJoint", "FLEX")[3]
    ref = KeyRef("L_armJoint", "FLEX", k0.time)
    x, y = app.curves.key_pixels[ref]
    drag(app, surf, (x, y), (x + 25, y - 30))
    assert ed.history.undo_label.startswith("drag")
    keys = ed.action.keys("L_armJoint", "FLEX")
    moved = [k for k in keys if k.time not in times]
    assert len(keys) == len(times) and len(moved) == 1
    k1 = moved[0]
    assert k1.time > k0.time and k1.value > k0.value + 0.01
    ticks = (k1.time - k0.time) * 60                                     # moved by whole ticks
    assert ticks == pytest.approx(round(ticks), abs=1e-4)
    assert KeyRef("L_armJoint", "FLEX", k1.time) in ed.selected_keys
    ed.seek(k1.time)                                     # and the player plays it there
    assert ed.pose[ed.skeleton.dof_index("L_armJoint", "FLEX")] == pytest.approx(k1.value, abs=1e-9)
    ed.undo()
    assert [k.time for k in ed.action.keys("L_armJoint", "FLEX")] == times


def test_dragging_a_hermite_tangent_handle_sets_the_slope(ui):
    app, surf, ed = ui
    ed.select("L_armJoint")
    ed.set_interpolation("hermite", "L_armJoint", "FLEX")
    ref = KeyRef("L_armJoint", "FLEX", 0.275)
    ed.select_key(ref)
    frames(app, surf, 3)
    assert (ref, "out_slope") in app.curves.handle_pixels and (ref, "in_slope") in app.curves.handle_pixels
    x, y = app.curves.handle_pixels[(ref, "out_slope")]
    ed.seek(0.3)
    before = float(ed.pose[ed.skeleton.dof_index("L_armJoint", "FLEX")])
    drag(app, surf, (x, y), (x, y - 60))                # steeper upwards
    k = next(k for k in ed.action.keys("L_armJoint", "FLEX") if k.time == ref.time)
    assert k.out_slope is not None and k.out_slope > 0.5 and k.in_slope is None
    ed.seek(0.3)
    value_mid = float(ed.pose[ed.skeleton.dof_index("L_armJoint", "FLEX")])
    assert value_mid > before + 0.005                    # the curve leaves the key going up


def test_dragging_a_dof_start_handle_on_the_timeline_sets_its_delay(ui):
    app, surf, ed = ui
    ed.select("chestJoint")
    frames(app, surf, 2)
    tl = app.timeline
    rows = tl.rows()
    row = rows.index(("chestJoint", "TWIST"))
    y = tl.row_y(row)
    x = tl.x_of(0.0)
    drag(app, surf, (x, y), (x + 12 / 60 * tl.geom[1], y))
    s = ed.action.channels[("chestJoint", "TWIST")].settings
    assert s.delay == pytest.approx(0.2)
    d = ed.skeleton.dof_index("chestJoint", "TWIST")
    first = ed.action.keys("chestJoint", "TWIST")[0].value
    ed.seek(0.15)
    assert ed.pose[d] == pytest.approx(first)            # held until its delayed start


def test_ik_mode_drag_pulls_the_joint_and_k_keys_the_result(ui):
    app, surf, ed = ui
    app.ik_mode = True
    frames(app, surf, 2)
    hand = "L_handJoint"
    start = ed.effector(hand)
    x, y = _joint_pixel(app, ed, hand)
    drag(app, surf, (x, y), (x + 20, y - 40), steps=5)
    assert ed.selected_name == hand
    target = app.view.ik_target
    assert np.linalg.norm(ed.effector(hand) - target) < 0.02          # CCD followed the mouse
    assert np.linalg.norm(ed.effector(hand) - start) > 0.05
    assert ed.pose_edit and not ed.history.can_undo                   # moved, not keyed yet
    moved = np.array(ed.pose)
    ed.key(whole_body=True)
    ed.seek(0.0)
    np.testing.assert_allclose(ed.pose, moved, atol=1e-9)


def test_dragging_a_bezier_handle_sets_it(ui):
    app, surf, ed = ui
    ed.select("R_legJoint")
    ed.set_interpolation("bezier", "R_legJoint", "FLEX")
    k = ed.action.keys("R_legJoint", "FLEX")[2]
    ref = KeyRef("R_legJoint", "FLEX", k.time)
    ed.select_key(ref)
    frames(app, surf, 3)
    assert {(ref, "out"), (ref, "in")} <= set(app.curves.handle_pixels)
    x, y = app.curves.handle_pixels[(ref, "out")]
    drag(app, surf, (x, y), (x + 10, y - 35))
    k2 = ed.key_at(ref)
    assert k2.out_dt is not None and k2.out_dt > 0 and k2.out_dv > 0.02
    assert k2.in_dt is None
    ed.undo()
    assert ed.key_at(ref).out_dv is None


def test_orbit_pan_and_zoom_in_the_3d_view(ui):
    app, surf, ed = ui
    frames(app, surf, 2)
    cam = app.view.renderer.camera
    ox, oy = app.view.origin
    w, h = app.view.size
    az, dist, target = cam.azimuth, cam.distance, np.array(cam.target)
    drag(app, surf, (ox + 20, oy + h - 20), (ox + 80, oy + h - 20))   # from the floor: orbit
    assert cam.azimuth == pytest.approx((az - 60 * 0.4) % 360)
    assert ed.selected is None                                        # a drag is not a click
    io = app.imgui.get_io()
    io.add_mouse_pos_event(ox + w / 2, oy + h / 2)
    frames(app, surf)
    io.add_mouse_wheel_event(0.0, 2.0)
    frames(app, surf)
    assert cam.distance == pytest.approx(dist * 0.81)
    io.add_mouse_button_event(1, True)
    frames(app, surf)
    io.add_mouse_pos_event(ox + w / 2 + 30, oy + h / 2)
    frames(app, surf)
    io.add_mouse_button_event(1, False)
    frames(app, surf)
    assert np.linalg.norm(np.array(cam.target) - target) > 0.01
