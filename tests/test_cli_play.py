"""`varteng play` and `varteng edit` share their keys (varteng.editor.keys), show the help on H and
a status line (time, paused, speed, last reload result): through a real window under Xvfb, the
overlay drawn on a real EGL context, a real watched file."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
import pytest
from render_helpers import Xvfb

import varteng
from varteng.commands.play import Session
from varteng.editor import Editor
from varteng.editor.app import App
from varteng.editor.keys import KEYS, help_lines
from varteng.editor.overlay import TextOverlay
from varteng.render import Offscreen
from varteng.runtime.keyframe import KeyframeAction


def test_play_and_edit_list_the_same_keys_for_the_same_things():
    both = [k for k, _, w in KEYS if w == "both"]
    assert {"Space", "Left / Right", "Home", "S", "H", "Ctrl+Q"} <= set(both)
    play, edit = help_lines("play"), help_lines("edit")
    for k, what, w in KEYS:
        if w == "both":
            assert any(line.split()[0] == k.split()[0] and what in line for line in play)
            assert any(line.split()[0] == k.split()[0] and what in line for line in edit)
    keys = [k for k, _, _ in KEYS]
    assert len(keys) == len(set(keys))                   # one meaning a key


def test_the_status_line_shows_time_pause_speed_and_a_failed_reload(tmp_path):
    scene = varteng.humanoid()
    path = tmp_path / "w.xml"
    varteng.walk_action(scene).save(path)
    s = Session(scene, [str(path)], 1, watch=True)
    try:
        s.advance(0.5)
        assert s.status().split()[:4] == ["t", "0.500", "s", "playing"]
        s.toggle_pause()
        s.faster(2.0)
        assert "paused" in s.status() and "speed 2x" in s.status()
        s.toggle_pause()  # (a reload is taken at a tick: while playing)
        path.write_text("<action>broken")
        deadline = time.monotonic() + 20
        while "reload failed" not in (s.last_reload or "") and time.monotonic() < deadline:
            time.sleep(0.05)
            s.advance(0.02)
        assert "reload failed (kept the action)" in s.status()
    finally:
        s.player.close()


def test_a_reload_while_paused_is_taken_and_shown_without_ticking(tmp_path):
    scene = varteng.humanoid()
    path = tmp_path / "w.xml"
    walk = varteng.walk_action(scene)
    walk.save(path)
    s = Session(scene, [str(path)], 1, watch=True, options=[{"reload_fade": 0.0}])
    try:
        s.advance(0.5)
        s.toggle_pause()
        tick, before = int(s.player.tick), s.player.pose.copy()
        path.write_text("<action>broken")
        deadline = time.monotonic() + 20
        while "reload failed" not in (s.last_reload or "") and time.monotonic() < deadline:
            time.sleep(0.05)
            s.advance(0.02)
        assert "reload failed (kept the action)" in s.status() and "paused" in s.status()
        assert int(s.player.tick) == tick and np.array_equal(s.player.pose, before)
        # a valid version that holds one DOF at one end of its range: shown at once, same tick
        still = KeyframeAction(name="still", loop="cycle")
        joint, dof = next(iter(walk.channels))
        still.add_key(joint, dof, 0.0, 0.0 if float(np.max(before)) > 0.5 else 1.0)
        still.add_key(joint, dof, 1.0, 0.0 if float(np.max(before)) > 0.5 else 1.0)
        still.save(path)
        deadline = time.monotonic() + 20
        while not (s.last_reload or "").startswith("reloaded") and time.monotonic() < deadline:
            time.sleep(0.05)
            s.advance(0.02)
        assert s.last_reload.startswith("reloaded") and int(s.player.tick) == tick
        assert not np.array_equal(s.player.pose, before)
    finally:
        s.player.close()


def test_the_overlay_draws_the_status_line_and_the_help():
    size = (480, 360)
    with Offscreen(size) as surf:
        ov = TextOverlay(surf.ctx)
        try:
            def shot(help_):
                for _ in range(2):  # (ImGui sizes a new window in its first frame, draws it in the next)
                    surf.fbo.use()
                    surf.fbo.clear(0.0, 0.0, 0.0, 1.0)
                    ov.draw(surf.fbo, size, "t   1.000 s   paused   speed 1x", help_, 1 / 60)
                return surf.read().astype(np.int32).sum(axis=2)

            plain = shot(None)
            helped = shot(help_lines("play"))
        finally:
            ov.release()
    bright = lambda img: img > 400  # noqa: E731 - text pixels (the background is black)
    assert bright(plain[-40:, :300]).sum() > 100          # the status line, bottom left
    assert bright(plain[100:260, 100:380]).sum() == 0     # no help ...
    assert bright(helped[100:260, 100:380]).sum() > 300   # ... until H


def test_h_shows_the_help_in_the_editor_and_the_status_names_the_state():
    ed = Editor(recent=None)
    with Offscreen((960, 600)) as surf:
        app = App(ed, surf.ctx, (960, 600))
        try:
            app.frame(1 / 60, surf.fbo)
            assert "paused" in app.status() and "speed 1x" in app.status()
            io, K = app.imgui.get_io(), app.imgui.Key
            io.add_key_event(K.h, True)
            app.frame(1 / 60, surf.fbo)
            io.add_key_event(K.h, False)
            app.frame(1 / 60, surf.fbo)
            assert app.show_help
        finally:
            app.release()


@pytest.mark.parametrize("extra", [[], ["--play", "walk", "--weight", "0.5"]])
def test_play_runs_in_a_window_under_xvfb(tmp_path, extra):
    with Xvfb("1024x768x24") as display:
        env = dict(os.environ, DISPLAY=display, VARTENG_CONFIG=str(tmp_path))
        p = subprocess.run([sys.executable, "-m", "varteng", "play", "--frames", "8", "--size", "480x360", *extra],
                           capture_output=True, text=True, timeout=240, env=env)
    assert p.returncode == 0, p.stderr
    assert "played 8 frames" in p.stdout and "playing" in p.stdout and "speed 1x" in p.stdout
