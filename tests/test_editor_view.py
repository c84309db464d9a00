"""The editor's 3D view draws again only when what it shows changes, and what it shows is always
the current state: a paused editor costs no 3D drawing, a pose, camera, selection or overlay
change is drawn at the next frame (real EGL, the full ImGui interface)."""

from __future__ import annotations

import numpy as np
import pytest
from editor_helpers import frames, offscreen_editor

import varteng

SIZE = (800, 520)


@pytest.fixture
def ui():
    with offscreen_editor(varteng.humanoid(), SIZE) as ui:
        yield ui


def view_pixels(app, img):
    x, y, w, h = (int(v) for v in app.panel_rects["3D view"])
    return img[y + 30:y + h - 4, x + 4:x + w - 4].astype(int)


def test_a_paused_editor_draws_no_3d_frames_and_shows_every_change(ui):
    app, surf, ed = ui
    first = frames(app, surf, 3)
    n = app.view.redraws
    still = frames(app, surf, 5)
    assert app.view.redraws == n  # nothing changed: the image is reused
    np.testing.assert_array_equal(view_pixels(app, still), view_pixels(app, first))
    ed.select("L_forearmJoint")  # a selection is drawn at once
    lit = frames(app, surf)
    assert app.view.redraws == n + 1
    assert (np.abs(view_pixels(app, lit) - view_pixels(app, still)).max(axis=2) > 30).sum() > 50
    app.view.renderer.camera.orbit(40, 0)  # so is a camera move
    turned = frames(app, surf)
    assert app.view.redraws == n + 2
    assert (np.abs(view_pixels(app, turned) - view_pixels(app, lit)).max(axis=2) > 30).mean() > 0.02
    app.show_skeleton = True
    frames(app, surf)
    assert app.view.redraws == n + 3
    ed.step(5)  # a new time: a new pose
    frames(app, surf)
    assert app.view.redraws == n + 4
    frames(app, surf, 3)
    assert app.view.redraws == n + 4


def test_a_playing_editor_draws_every_frame_and_the_picture_moves(ui):
    app, surf, ed = ui
    frames(app, surf, 2)
    ed.play()
    n = app.view.redraws
    a = frames(app, surf, 3)
    b = frames(app, surf, 12)
    assert app.view.redraws == n + 15
    assert (np.abs(view_pixels(app, a) - view_pixels(app, b)).max(axis=2) > 30).sum() > 50


def test_the_interface_shows_the_3d_view_image_pixel_for_pixel(ui):
    app, surf, ed = ui
    ed.select("L_forearmJoint")
    img = frames(app, surf, 3)
    w, h = app.view.size
    view = np.frombuffer(app.view.texture.read(), np.uint8).reshape(h, w, 4)[::-1, :, :3]
    assert (view[..., 2].astype(int) - view[..., 0] > 60).sum() > 200  # the body's blue shirt is in it
    x, y = (round(v) for v in app.view.origin)
    # where it was drawn, upright, every pixel below the label line (the label is ImGui text over it)
    np.testing.assert_array_equal(img[y + 24:y + h, x:x + w], view[24:])
