"""Renderer.pick: an ID pass on a real EGL context picks the joint whose geometry is under a pixel."""

from __future__ import annotations

import numpy as np

import varteng
from varteng.render import Offscreen, Renderer, project


def test_pick_selects_the_joint_under_its_projected_geometry():
    scene = varteng.humanoid()
    sk = scene.skeleton
    pose = sk.rest_pose()
    pose[sk.dof_index("L_armJoint", "ADDUCT")] = 0.2  # arm out to the side, clear of the body
    world = sk.forward(pose)
    size = (320, 240)
    with Offscreen(size) as surf:
        r = Renderer(surf.ctx, scene)
        r.draw(world, surf.fbo)
        for joint, point in (("headJoint", (0.0, 1.645, 0.01)), ("L_thighJoint", (0.09, 0.75, 0.0)),
                             ("R_legJoint", (-0.09, 0.3, 0.0))):
            j = sk.joint_index(joint)
            p = (world[j] @ np.append(point, 1.0))[:3]
            x, y = project(r.view_proj, p, size)
            assert r.pick(x, y, size) == j, joint
        assert r.pick(2, 2, size) is None  # the sky
        assert r.pick(-5, 10, size) is None  # outside the view
        r.release()
