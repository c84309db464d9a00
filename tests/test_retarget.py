"""Retargeting onto the humanoid's constrained joints: a capture made by playing the humanoid's own
walk on a ball-joint copy of it comes back within 1 cm; a CMU-named T-pose capture (BVH) too; a
capture beyond a DOF limit is clamped, never out of [0, 1]; the result opens in the editor and
saves; a joint map naming joints that do not exist is an error naming them."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import varteng
from varteng import VartengError
from varteng.cli import main
from varteng.interop import curves, synth
from varteng.interop.retarget import retarget, retarget_report
from varteng.limits import snap_time
from varteng.scene.model import Dof


@pytest.fixture(scope="module")
def hum():
    return varteng.humanoid()


def ball_copy(scene):
    """The humanoid with every joint a ball: three DOFs about x, y, z at its pivot, ±180°."""
    ball = copy.deepcopy(scene)
    for j in ball.joints():
        c = j.dofs[0].position
        j.dofs = [Dof(description=a, position=c, axis=ax, min=-math.pi, max=math.pi)
                  for a, ax in (("x", (1, 0, 0)), ("y", (0, 1, 0)), ("z", (0, 0, 1)))]
        j.type = "poliaxial"
    ball.recompile()
    return ball


def ball_capture(hum, ball, pose):
    """A dense action on ``ball`` giving every joint the local rotation ``pose`` gives it on the
    humanoid (an Euler decomposition in the ball's x, y, z order)."""
    sk, bsk = hum.skeleton, ball.skeleton
    R = sk.forward(pose)[..., :3, :3]
    out = np.zeros((pose.shape[0], bsk.n_dofs))
    for j in range(sk.n_joints):
        p = sk.parent[j]
        L = R[:, j] if p < 0 else np.swapaxes(R[:, p], 1, 2) @ R[:, j]
        out[:, bsk.joint_dofs[j]] = (Rotation.from_matrix(L).as_euler("XYZ") + math.pi) / (2 * math.pi)
    return out


def points(scene, act, times):
    d = curves.sample(act, scene.skeleton, times)
    return curves.world_points(scene.skeleton, d.pose, d.root)


def test_walk_on_a_ball_joint_copy_comes_back_within_1cm(hum):
    ball = ball_copy(hum)
    times = np.array([snap_time(k / 120.0) for k in range(265)])  # key times are on the 1e-6 s grid
    walk = varteng.walk_action(hum, root=False)  # in place: the capture has no root channel
    d = curves.sample(walk, hum.skeleton, times)
    cap = curves.dense_action("ballwalk", times, ball_capture(hum, ball, d.pose), ball.skeleton.dof_names)
    res = retarget_report(ball, cap, hum)
    assert res.joint_map.source == "same names" and len(res.joint_map.pairs) == 16
    err = np.linalg.norm(points(hum, res.action, times) - points(hum, walk, times), axis=2)
    assert err.max() < 0.01
    assert res.reduction is not None and res.reduction.keys_after * 10 < res.reduction.keys_before
    assert max(f.max_error for f in res.fits.values()) < 1e-6  # the walk is inside every limit
    unreduced = retarget(ball, cap, hum, tolerance=None)
    err = np.linalg.norm(points(hum, unreduced, times) - points(hum, walk, times), axis=2)
    assert err.max() < 1e-6


def test_cmu_capture_in_a_t_pose_retargets_with_the_builtin_map(hum, tmp_path, capsys):
    bvh = synth.write_cmu_walk(tmp_path / "walk.bvh", seconds=2.0, fps=120)
    out = tmp_path / "walk.xml"
    assert main(["retarget", bvh, "--scale", str(synth.CMU_UNIT), "--to", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "built-in cmu" in text and "L_forearmJoint" in text and "keys" in text
    act = varteng.load_action(out, hum)
    times = np.arange(240) / 120.0
    ref_act = varteng.walk_action(hum, root=False)  # the capture carries its own root (1.2 m/s)
    ref = points(hum, ref_act, times)
    ref[..., 2] += 1.2 * times[:, None]  # the capture walks forward at 1.2 m/s
    got = points(hum, act, times)  # the file read back: its DOFs and its root channel
    assert np.linalg.norm(got - ref, axis=2).max() < 0.01
    # at the capture's rest (a T-pose) the humanoid lifts its arms sideways: rest alignment
    src = varteng.load_scene(bvh, scale=synth.CMU_UNIT)
    still = synth.cmu_walk(0.1, 10)
    still.motion[:, 3:] = 0.0
    still.motion[:, :3] = [0.0, 0.95 / synth.CMU_UNIT, 0.0]
    f = tmp_path / "tpose.bvh"
    from varteng.interop.bvh import write_bvh

    write_bvh(f, still)
    tpose = retarget(src, varteng.load_action(f, src, scale=synth.CMU_UNIT), hum)
    p = points(hum, tpose, [0.0])[0]
    hand = hum.skeleton.joint_index("L_handJoint")
    arm = hum.skeleton.joint_index("L_armJoint")
    assert abs(p[hand, 1] - p[arm, 1]) < 0.01 and p[hand, 0] > p[arm, 0] + 0.5


def test_capture_beyond_a_limit_is_clamped(hum):
    ball = ball_copy(hum)
    bsk = ball.skeleton
    n = 60
    pose = np.full((n, bsk.n_dofs), 0.5)
    knee = bsk.dof_index("L_legJoint", 0)
    pose[:, knee] = 0.5 - np.linspace(0, 40, n) / 360.0  # the knee bends backwards up to 40°
    shoulder = bsk.dof_index("R_armJoint", 1)
    pose[:, shoulder] = 0.5 + np.linspace(0, 170, n) / 360.0  # the right arm swings far up and over
    times = np.arange(n) / 60.0
    cap = curves.dense_action("bent", times, pose, bsk.dof_names)
    res = retarget_report(ball, cap, hum, tolerance=None)
    act = res.action
    act.validate()  # every key in [0, 1]
    values = [k.value for c in act.channels.values() for k in c.keys]
    assert min(values) >= 0.0 and max(values) <= 1.0
    assert all(k.value == 0.0 for k in act.keys("L_legJoint", "FLEX")[n // 4:])  # held at the limit
    assert res.fits["L_legJoint"].clamped > 0 and res.fits["L_legJoint"].max_error > 0.05


def test_retargeted_action_opens_in_the_editor_and_saves(hum, tmp_path):
    from varteng.editor import Editor

    bvh = synth.write_cmu_walk(tmp_path / "walk.bvh", seconds=1.0, fps=60)
    src = varteng.load_scene(bvh, scale=synth.CMU_UNIT)
    act = retarget(src, varteng.load_action(bvh, src, scale=synth.CMU_UNIT), hum)
    path = tmp_path / "retargeted.xml"
    act.save(path)
    ed = Editor(hum, None, recent=tmp_path / "recent.json")
    try:
        assert ed.open(path, force=True), ed.error
        assert ed.action.channels and ed.length == pytest.approx(act.length)
        ed.seek(0.5)
        assert np.all((ed.pose >= 0) & (ed.pose <= 1))
        out = tmp_path / "saved.xml"
        assert ed.save(out), ed.error
        assert varteng.load_action(out, hum) == act
    finally:
        ed.close()


def test_joint_map_naming_missing_joints_is_an_error(hum, tmp_path):
    ball = ball_copy(hum)
    cap = curves.dense_action("one", np.zeros(1), np.full((1, ball.skeleton.n_dofs), 0.5), ball.skeleton.dof_names)
    with pytest.raises(VartengError, match=r"'NoSuchBone'.*'NoSuchJoint'"):
        retarget(ball, cap, hum, {"hipJoint": "hipJoint", "NoSuchBone": "L_legJoint", "L_legJoint": "NoSuchJoint"})
    with pytest.raises(VartengError, match="root joint 'hipJoint'"):
        retarget(ball, cap, hum, {"L_legJoint": "L_legJoint"})
    m = tmp_path / "map.json"
    m.write_text(json.dumps({"hipJoint": "hipJoint", "Nope": "L_armJoint"}))
    bvh = synth.write_cmu_walk(tmp_path / "w.bvh", seconds=0.2, fps=30)
    assert main(["retarget", bvh, "--map", str(m), "-o", str(tmp_path / "o.xml")]) == 1
    m.write_text("{not json")
    assert main(["retarget", bvh, "--map", str(m), "-o", str(tmp_path / "o.xml")]) == 1


def test_automatic_map_by_name_and_topology(hum, tmp_path):
    from varteng.interop.jointmap import automatic_map

    bvh = synth.write_cmu_walk(tmp_path / "w.bvh", seconds=0.1, fps=30)
    src = varteng.load_scene(bvh)
    m = automatic_map(src.skeleton, hum.skeleton)
    assert m["L_thighJoint"] == "LeftUpLeg" and m["R_legJoint"] == "RightLeg" and m["L_forearmJoint"] == "LeftForeArm"
    assert m["hipJoint"] == "Hips" and m["L_handJoint"] == "LeftHand"
