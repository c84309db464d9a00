"""The robot-arm example scene (examples/robot): a V-ART column-major matrix, several objects of
one OBJ file with a .mtl, primitives, joints of all three types, the scene's lights and camera.
Every mesh shows up where forward kinematics puts it, in its material's colour."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from render_helpers import background_mask

import varteng
from varteng.render import Offscreen, Renderer
from varteng.render.meshes import build_body

ROBOT = Path(__file__).resolve().parent.parent / "examples" / "robot"
SIZE = (240, 180)


@pytest.fixture(scope="module")
def robot():
    return varteng.load_scene(ROBOT / "robot.xml")


@pytest.fixture(scope="module")
def surf():
    s = Offscreen(SIZE)
    yield s
    s.release()


def project(vp, pts):
    h = np.c_[pts, np.ones(len(pts))] @ vp.T
    ndc = h[:, :3] / h[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * SIZE[0], (1 - ndc[:, 1]) / 2 * SIZE[1]]


def part_pixels(body, world, part, vp):
    """Projected pixel box ((x0, y0), (x1, y1)) of one merged part in the pose ``world``."""
    a, b = body.ranges[body.parts.index(part)]
    slots = np.concatenate([world, np.eye(4)[None]])
    M = slots[body.joints[a:b]]
    p = np.einsum("vij,vj->vi", M[:, :3, :3], body.positions[a:b].astype(np.float64)) + M[:, :3, 3]
    px = project(vp, p)
    return px.min(0), px.max(0)


def test_every_object_of_the_obj_file_is_a_part(robot):
    body = build_body(robot.skeleton)
    names = {"base", "upper_arm", "forearm", "wrist", "finger_l", "finger_r"}
    assert names <= set(body.parts)
    assert {"turret", "shoulder", "elbow"} <= set(body.parts)
    assert len(body.ranges) == len(body.parts) and body.ranges[-1][1] == len(body.positions)
    tris = {name: body.indices[np.isin(body.indices[:, 0], np.arange(*rng))] for name, rng in
            zip(body.parts, body.ranges, strict=True)}
    for name, (a, b) in zip(body.parts, body.ranges, strict=True):
        assert ((tris[name] >= a) & (tris[name] < b)).all()  # a part's triangles use its own vertices
    objs = varteng.scene.read_obj(ROBOT / "robot.obj")
    assert len(tris["forearm"]) == objs["forearm"].n_triangles == 12  # normals computed, faces kept
    colors = {name: tuple(body.colors[a]) for name, (a, _) in zip(body.parts, body.ranges, strict=True)}
    np.testing.assert_allclose(colors["upper_arm"], (0.95, 0.48, 0.08), atol=1e-6)  # from robot.mtl
    np.testing.assert_allclose(colors["finger_r"], (200 / 255, 30 / 255, 30 / 255), atol=1e-6)  # <material>
    sk = robot.skeleton
    types = sorted(int((sk.joint_dofs[j] >= 0).sum()) for j in range(sk.n_joints))
    assert types == [1, 1, 2, 3]


def test_the_robot_renders_its_meshes_where_fk_puts_them(surf, robot):
    sk = robot.skeleton
    r = Renderer(surf.ctx, robot)
    pose = sk.rest_pose()
    pose[sk.dof_by_name("shoulderJoint.FLEX")] = 0.75
    pose[sk.dof_by_name("elbowJoint.FLEX")] = 0.5
    world = sk.forward(pose)
    r.draw(world, surf.fbo)
    img = surf.read()
    fg = background_mask(img, r.background)
    body = r.meshes[0]
    for part in ("base", "turret", "upper_arm", "forearm", "wrist", "finger_r"):
        (x0, y0), (x1, y1) = part_pixels(body, world, part, r.view_proj)
        box = fg[max(int(y0), 0):int(np.ceil(y1)), max(int(x0), 0):int(np.ceil(x1))]
        assert box.size and box.mean() > 0.3, part
    # the .mtl's orange and the red material override show up
    rgb = img.astype(int)
    orange = (rgb[..., 0] > 150) & (rgb[..., 1] > 60) & (rgb[..., 1] < rgb[..., 0] - 50) & (rgb[..., 2] < 60)
    red = (rgb[..., 0] > 120) & (rgb[..., 1] < 60) & (rgb[..., 2] < 60)
    assert orange.sum() > 100 and red.sum() > 3
    r.release()


def test_moving_the_elbow_moves_only_what_hangs_below_it(surf, robot):
    sk = robot.skeleton
    r = Renderer(surf.ctx, robot)
    rest = sk.forward(sk.rest_pose())
    r.draw(rest, surf.fbo)
    a = surf.read()
    pose = sk.rest_pose()
    pose[sk.dof_by_name("elbowJoint.FLEX")] = 0.2
    r.draw(sk.forward(pose), surf.fbo)
    b = surf.read()
    changed = np.abs(a.astype(int) - b).max(axis=2) > 12
    assert changed.mean() > 0.005
    body = r.meshes[0]
    (x0, y0), (x1, y1) = part_pixels(body, rest, "base", r.view_proj)
    base_box = changed[int(y0) + 2:int(y1) - 2, int(x0) + 2:int(x1) - 2]
    assert base_box.size and not base_box.any()
    r.release()


def test_the_scene_camera_is_used_and_moved_back_until_the_robot_fits(surf, robot):
    r = Renderer(surf.ctx, robot)
    cam = robot.cameras[0]
    # the file's line of sight and target are kept ...
    np.testing.assert_allclose(r.camera.target, cam.target, atol=1e-9)
    look = np.subtract(cam.position, cam.target)
    along = (r.camera.eye - r.camera.target) / r.camera.distance
    np.testing.assert_allclose(along, look / np.linalg.norm(look), atol=1e-9)
    # ... but the file's distance cuts the top of the arm off: the default camera stands further back
    assert r.camera.distance > np.linalg.norm(look) + 0.05
    sk = robot.skeleton
    rest = sk.forward(sk.rest_pose())
    for size in (SIZE, (120, 200)):  # landscape and portrait views (the editor's panel)
        with Offscreen(size) as s:
            rr = Renderer(s.ctx, robot)
            rr.draw(rest, s.fbo)
            pts = np.concatenate([world_vertices(rr.meshes[0], rest)])
            h = np.c_[pts, np.ones(len(pts))] @ rr.view_proj.T
            ndc = h[:, :3] / h[:, 3:]
            assert np.abs(ndc[:, :2]).max() <= 1.0, size  # every vertex of the robot is in the picture
            rr.release()
    r.release()


def world_vertices(body, world):
    slots = np.concatenate([world, np.eye(4)[None]])
    M = slots[body.joints]
    return np.einsum("vij,vj->vi", M[:, :3, :3], body.positions.astype(np.float64)) + M[:, :3, 3]


def test_the_robot_plays_its_joint_mover_action(surf, robot):
    player = varteng.Player(robot, rate=60)
    player.play(varteng.load_action(ROBOT / "reach.xml", robot))
    r = Renderer(surf.ctx, robot)
    shots = []
    for tick in (1, 96, 150):
        player.step(tick - player.tick)
        r.draw(player.world, surf.fbo)
        shots.append(surf.read())
    r.release()
    assert not np.array_equal(shots[0], shots[1]) and not np.array_equal(shots[1], shots[2])
