"""Several GL contexts in one process: the renderer makes its own context current for every GL call,
so whichever surface was used last cannot receive (or break) another's objects and frames."""

from __future__ import annotations

import numpy as np

import varteng
from varteng.render import Offscreen, Renderer


def test_renderer_works_whatever_context_is_current():
    scene = varteng.humanoid()
    world = scene.skeleton.forward(scene.skeleton.rest_pose())
    size = (96, 72)
    with Offscreen(size) as alone:
        r = Renderer(alone.ctx, scene)
        r.draw(world, alone.fbo)
        expected = alone.read()
        r.release()
    with Offscreen(size) as a:
        b = Offscreen(size)  # made last: its context is current now
        ra = Renderer(a.ctx, scene)  # objects must still be made in a's context
        b.use()
        ra.draw(world, a.fbo)
        b.use()
        got = a.read()
        rb = Renderer(b.ctx, scene)
        a.use()
        rb.draw(world, b.fbo)
        a.use()
        got_b = b.read()
        ra.release()
        rb.release()
        b.release()
    assert expected.std() > 5  # a real picture, not a blank one
    np.testing.assert_array_equal(got, expected)
    np.testing.assert_array_equal(got_b, expected)
