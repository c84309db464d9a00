"""The window path under a real virtual X server (Xvfb): ``varteng play`` runs frames on the fixed
clock, and the window's keys and mouse drive the session and the camera."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from render_helpers import Xvfb, background_mask

import varteng
from varteng import RenderError


@pytest.fixture(scope="module")
def display():
    with Xvfb() as d:
        yield d


def varteng_cli(*args, env):
    return subprocess.run([sys.executable, "-m", "varteng", *args], capture_output=True, text=True,
                          timeout=180, env=env)


def test_play_runs_frames_in_a_window(display):
    env = dict(os.environ, DISPLAY=display)
    p = varteng_cli("play", "--frames", "6", "--size", "320x240", "--skeleton", env=env)
    assert p.returncode == 0, p.stderr
    assert "played 6 frames" in p.stdout


def test_play_watches_action_files(display, tmp_path):
    import shutil
    from pathlib import Path

    action = tmp_path / "wave.xml"
    shutil.copy(Path(__file__).resolve().parent.parent / "examples" / "actions" / "wave.xml", action)
    env = dict(os.environ, DISPLAY=display)
    p = varteng_cli("play", str(action), "--watch", "--frames", "4", "--size", "160x120", env=env)
    assert p.returncode == 0, p.stderr
    assert "played 4 frames" in p.stdout


def test_play_without_a_display_says_how_to_get_one():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    p = varteng_cli("play", "--frames", "1", env=env)
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert "xvfb-run" in p.stderr


def test_play_on_a_display_that_does_not_exist():
    p = varteng_cli("play", "--frames", "1", env=dict(os.environ, DISPLAY=":999"))
    assert p.returncode == 1 and "Traceback" not in p.stderr and "display" in p.stderr


def test_a_window_and_offscreen_contexts_in_one_process(display, monkeypatch):
    """An EGL offscreen context made first, then a window, drawing with each in turn gives the
    same picture. (Mesa refuses a GLX context once EGL has been used, and Xlib then ends the whole
    process: the window's context is made through EGL too, so these tests run in the pytest
    process after every other test file's EGL contexts.)"""
    from varteng.render import Offscreen, Renderer, Window

    monkeypatch.setenv("DISPLAY", display)
    scene = varteng.humanoid()
    world = scene.skeleton.forward(scene.skeleton.rest_pose())
    with Offscreen((96, 72)) as off:
        ro = Renderer(off.ctx, scene)
        ro.draw(world, off.fbo)
        alone = off.read()
        with Window((96, 72), visible=False) as win:
            rw = Renderer(win.ctx, scene)
            fbo = win.begin()
            rw.draw(world, fbo)
            shown = np.frombuffer(fbo.read(components=3), np.uint8).reshape(72, 96, 3)[::-1]
            off.use()
            ro.draw(world, off.fbo)
            again = off.read()
            win.begin()
            rw.release()
        off.use()
        ro.release()
    np.testing.assert_array_equal(alone, again)
    np.testing.assert_array_equal(alone, shown)


def test_window_keys_and_mouse(display, monkeypatch):
    from varteng.commands.play import Session
    from varteng.render import Offscreen, Renderer, Window
    from varteng.render.viewer import Controls

    Offscreen((8, 8)).release()  # EGL used before the window, as in a full test run
    monkeypatch.setenv("DISPLAY", display)
    scene = varteng.humanoid()
    session = Session(scene, [varteng.walk_action(scene)], 1, False)
    with Window((320, 240), visible=True) as win:
        g = win.glfw
        r = Renderer(win.ctx, scene)
        toggled = []
        c = Controls(win, r, {g.KEY_SPACE: session.toggle_pause, g.KEY_RIGHT: lambda: session.step(1),
                              g.KEY_LEFT: lambda: session.step(-1), g.KEY_R: session.restart,
                              g.KEY_K: lambda: toggled.append(1)})
        fbo = win.begin()
        r.draw(session.player.world, fbo, viewport=(0, 0, *win.size))
        img = np.frombuffer(fbo.read(components=3), np.uint8).reshape(240, 320, 3)
        assert background_mask(img).mean() > 0.1
        win.swap()

        # keys, through the callbacks GLFW calls
        c.on_key(win.handle, g.KEY_SPACE, 0, g.PRESS, 0)
        assert session.paused
        session.advance(1.0)
        assert session.player.tick == 0  # paused: real time does not move the clock
        c.on_key(win.handle, g.KEY_RIGHT, 0, g.PRESS, 0)
        c.on_key(win.handle, g.KEY_RIGHT, 0, g.REPEAT, 0)
        assert session.player.tick == 2
        pose2 = np.array(session.player.pose)
        c.on_key(win.handle, g.KEY_RIGHT, 0, g.PRESS, 0)
        c.on_key(win.handle, g.KEY_LEFT, 0, g.PRESS, 0)
        assert session.player.tick == 2
        np.testing.assert_array_equal(session.player.pose, pose2)  # a step back is exact
        c.on_key(win.handle, g.KEY_R, 0, g.PRESS, 0)
        assert session.player.tick == 0
        c.on_key(win.handle, g.KEY_K, 0, g.PRESS, 0)
        assert toggled == [1]
        c.on_key(win.handle, g.KEY_SPACE, 0, g.PRESS, 0)
        session.advance(0.5)
        assert session.player.tick == 30

        # mouse: drag orbits, right drag pans, the wheel zooms
        cam = r.camera
        az, target, dist = cam.azimuth, cam.target.copy(), cam.distance
        c.on_button(win.handle, g.MOUSE_BUTTON_LEFT, g.PRESS, 0)
        c._last = (100.0, 100.0)
        c.on_cursor(win.handle, 150.0, 100.0)
        c.on_button(win.handle, g.MOUSE_BUTTON_LEFT, g.RELEASE, 0)
        assert cam.azimuth == pytest.approx((az - 50 * c.orbit_speed) % 360)
        c.on_cursor(win.handle, 10.0, 10.0)  # no button held: nothing moves
        assert cam.azimuth == pytest.approx((az - 50 * c.orbit_speed) % 360)
        c.on_button(win.handle, g.MOUSE_BUTTON_RIGHT, g.PRESS, 0)
        c._last = (100.0, 100.0)
        c.on_cursor(win.handle, 100.0, 60.0)
        c.on_button(win.handle, g.MOUSE_BUTTON_RIGHT, g.RELEASE, 0)
        assert cam.target[1] < target[1]  # dragging up moves the view up: the target goes down
        c.on_scroll(win.handle, 0.0, 2.0)
        assert cam.distance == pytest.approx(dist * c.zoom_step ** 2)
        c.on_key(win.handle, g.KEY_ESCAPE, 0, g.PRESS, 0)
        assert win.should_close
        r.release()


def test_window_refuses_bad_sizes(display, monkeypatch):
    from varteng.render import Window

    monkeypatch.setenv("DISPLAY", display)
    with pytest.raises(RenderError, match="1..8192"):
        Window((0, 100))
