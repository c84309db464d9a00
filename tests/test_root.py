"""The root transform's data model: joint positions, quaternion maths, root keys, root tracks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import varteng
from varteng.errors import VartengError
from varteng.runtime import root as rt


def _ry(deg):
    a = math.radians(deg)
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def _rx(deg):
    a = math.radians(deg)
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def _rz(deg):
    a = math.radians(deg)
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


# -- joint positions ------------------------------------------------------------------------------

def test_joint_positions_are_world_times_pivot_for_every_joint():
    sk = varteng.humanoid().skeleton
    rng = np.random.default_rng(3)
    poses = rng.uniform(0, 1, (5, sk.n_dofs))
    world = sk.forward(poses)
    got = sk.joint_positions(world)
    assert got.shape == (5, sk.n_joints, 3)
    for b in range(5):
        for j in range(sk.n_joints):
            d = sk.joint_dofs[j, 0]
            pivot = np.append(sk.centre[d], 1.0)
            np.testing.assert_allclose(got[b, j], (world[b, j] @ pivot)[:3], atol=1e-12)
    # at rest the pivots are where the scene file puts them, and the translation column is not
    rest = sk.joint_positions(sk.forward(sk.zero_pose()))
    np.testing.assert_allclose(rest[sk.joint_index("headJoint")], [0.0, 1.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(rest[sk.joint_index("L_footJoint")], [0.09, 0.08, 0.0], atol=1e-12)
    assert np.allclose(sk.forward(sk.zero_pose())[:, :3, 3], 0.0)


def test_joint_positions_of_the_robot_arm_by_hand():
    scene = varteng.load_scene("examples/robot/robot.xml")
    sk = scene.skeleton
    base, pitch, bend = 0.4, 0.5, -0.9  # radians
    pose = sk.zero_pose()
    pose[sk.dof_index("baseJoint", 0)] = sk.positions(np.full(sk.n_dofs, base))[sk.dof_index("baseJoint", 0)]
    d = sk.dof_index("shoulderJoint", 0)
    pose[d] = (pitch - sk.lo[d]) / (sk.hi[d] - sk.lo[d])
    d = sk.dof_index("elbowJoint", 0)
    pose[d] = (bend - sk.lo[d]) / (sk.hi[d] - sk.lo[d])
    got = sk.joint_positions(sk.forward(pose))
    # in the base's coordinates: the shoulder at 0.38 m up, the upper arm 0.49 m and the forearm
    # 0.38 m long, both turning about +X; then the base yaw about +Y; then the mount (30° about
    # Y, 0.15 m along +X)
    shoulder = np.array([0.0, 0.38, 0.0])
    elbow = shoulder + np.array([0.0, 0.49 * math.cos(pitch), 0.49 * math.sin(pitch)])
    wrist = elbow + np.array([0.0, 0.38 * math.cos(pitch + bend), 0.38 * math.sin(pitch + bend)])
    mount_r, mount_t = _ry(30.0), np.array([0.15, 0.0, 0.0])
    yaw = _ry(math.degrees(base))
    for name, p in (("shoulderJoint", shoulder), ("elbowJoint", elbow), ("wristJoint", wrist)):
        want = mount_r @ (yaw @ p) + mount_t
        np.testing.assert_allclose(got[sk.joint_index(name)], want, atol=2e-7)  # the mount's 7 digits


def test_joint_positions_float32_and_bad_shape():
    sk = varteng.humanoid().skeleton
    w = sk.forward(sk.rest_pose().astype(np.float32))
    assert sk.joint_positions(w).dtype == np.float32
    with pytest.raises(VartengError, match="shape"):
        sk.joint_positions(np.zeros((3, 4, 4)))


# -- quaternions ----------------------------------------------------------------------------------

def test_euler_convention_is_ry_rx_rz_in_degrees():
    q = rt.quat_from_euler(30.0, 20.0, -40.0)
    np.testing.assert_allclose(rt.quat_to_matrix(q), _ry(30) @ _rx(20) @ _rz(-40), atol=1e-15)
    v = np.array([0.3, -1.2, 0.7])
    np.testing.assert_allclose(rt.quat_rotate(q, v), _ry(30) @ _rx(20) @ _rz(-40) @ v, atol=1e-15)
    # a yaw of +90° turns the body's facing (+Z) to +X
    np.testing.assert_allclose(rt.quat_rotate(rt.quat_from_euler(90, 0, 0), [0, 0, 1]), [1, 0, 0], atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(st.floats(-179.9, 179.9), st.floats(-89.9, 89.9), st.floats(-179.9, 179.9))
def test_euler_round_trip(yaw, pitch, roll):
    e = rt.euler_from_quat(rt.quat_from_euler(yaw, pitch, roll))
    np.testing.assert_allclose(e, [yaw, pitch, roll], atol=1e-9)


def test_euler_gimbal_lock_keeps_the_rotation():
    q = rt.quat_from_euler(40.0, 90.0, 25.0)
    e = rt.euler_from_quat(q)
    assert e[2] == 0.0
    np.testing.assert_allclose(rt.quat_to_matrix(rt.quat_from_euler(*e)), rt.quat_to_matrix(q), atol=1e-7)


def test_slerp_takes_the_shortest_arc_at_constant_speed():
    a, b = rt.quat_from_euler(170.0, 0, 0), rt.quat_from_euler(-170.0, 0, 0)
    u = np.linspace(0, 1, 11)
    yaws = rt.euler_from_quat(rt.slerp(a, b, u))[:, 0]
    # 170 → 180 → -170 through the back, 2° a step
    steps = np.diff(np.unwrap(np.radians(yaws)))
    np.testing.assert_allclose(np.degrees(steps), 2.0, atol=1e-9)
    # the far side of the hemisphere is the same rotation: same result
    np.testing.assert_allclose(rt.quat_to_matrix(rt.slerp(a, -b, u)), rt.quat_to_matrix(rt.slerp(a, b, u)),
                               atol=1e-12)
    # equal rotations: no division by zero
    np.testing.assert_allclose(rt.slerp(a, a, 0.3), a, atol=1e-15)


def test_quat_mul_composes_like_matrices():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(50, 2, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    m = rt.quat_to_matrix(rt.quat_mul(q[:, 0], q[:, 1]))
    np.testing.assert_allclose(m, rt.quat_to_matrix(q[:, 0]) @ rt.quat_to_matrix(q[:, 1]), atol=1e-14)
    np.testing.assert_allclose(rt.quat_mul(q[:, 0], rt.quat_conj(q[:, 0])), np.tile([0, 0, 0, 1.0], (50, 1)),
                               atol=1e-15)
    np.testing.assert_allclose(rt.quat_yaw(rt.quat_from_euler(37.0, 0, 0)), math.radians(37.0), atol=1e-15)


# -- root keys and tracks -------------------------------------------------------------------------

def test_root_key_is_checked_and_normalised():
    k = rt.RootKey(0.5, (1, 2, 3), (0, 0, 0, 2))
    assert k.rotation == (0.0, 0.0, 0.0, 1.0) and k.position == (1.0, 2.0, 3.0)
    assert varteng.RootKey is rt.RootKey and varteng.runtime.RootKey is rt.RootKey
    with pytest.raises(VartengError, match="position"):
        rt.RootKey(0.0, (0.0, math.nan, 0.0))
    with pytest.raises(VartengError, match="rotation"):
        rt.RootKey(0.0, (0, 0, 0), (0, 0, 0, 0))
    with pytest.raises(VartengError, match="time"):
        rt.RootKey(-1.0)
    with pytest.raises(VartengError, match="rotation"):
        rt.RootKey(0.0, (0, 0, 0), (0, 0, 1))
    with pytest.raises(VartengError, match="degrees"):
        rt.root_key(0.0, yaw=math.inf)
    with pytest.raises(VartengError, match="degrees"):
        rt.root_key(0.0, yaw=720.0)
    k = rt.root_key(1.0, (0, 0, 1), yaw=30.0, pitch=5.0)
    np.testing.assert_allclose(k.euler, (30.0, 5.0, 0.0), atol=1e-12)


def test_root_track_samples_linear_position_and_slerp_rotation():
    keys = [rt.root_key(0.0, (0, 0, 0), yaw=0.0), rt.root_key(1.0, (0, 0.1, 2.0), yaw=90.0),
            rt.root_key(2.0, (1.0, 0, 2.0), yaw=-170.0)]
    tr = rt.RootTrack(keys, 2.0)
    pos, rot = tr.sample(np.array([-1.0, 0.0, 0.25, 1.0, 1.5, 2.0, 3.0]))
    np.testing.assert_allclose(pos[:, 2], [0, 0, 0.5, 2, 2, 2, 2], atol=1e-15)
    np.testing.assert_allclose(pos[:, 1], [0, 0, 0.025, 0.1, 0.05, 0, 0], atol=1e-15)
    yaw = rt.euler_from_quat(rot)[:, 0]
    # 90° → -170° is 100° forward through 180° (shortest), so halfway is 140°
    np.testing.assert_allclose(yaw, [0, 0, 22.5, 90, 140, -170, -170], atol=1e-9)
    m = tr.matrices(np.array([1.0]))[0]
    np.testing.assert_allclose(m[:3, 3], [0, 0.1, 2.0], atol=1e-15)
    np.testing.assert_allclose(m[:3, :3], _ry(90), atol=1e-15)
    assert tr.rotates
    single = rt.RootTrack([rt.RootKey(0.3, (1, 2, 3))], 1.0)
    np.testing.assert_allclose(single.sample(np.array([0.0, 5.0]))[0], [[1, 2, 3], [1, 2, 3]])
    assert not single.rotates


# -- the root channel in keyframe actions and their XML ---------------------------------------------

ROOT_ACTION = """<?xml version="1.0"?>
<action action_name="slide" speed="1" cycle="false" numframes="3">
  <frame time="0">
    <root/>
    <joint joint_name="R_armJoint"><dof dofID="FLEX" position="0.3"/></joint>
  </frame>
  <frame time="0.5">
    <root x="0.25" y="-0.02" z="1" yaw="30" pitch="5" roll="-2"/>
  </frame>
  <frame time="1">
    {last}
    <joint joint_name="R_armJoint"><dof dofID="FLEX" position="0.6"/></joint>
  </frame>
</action>
"""


def _root_action(last='<root z="2" yaw="90deg"/>'):
    return ROOT_ACTION.format(last=last)


def test_root_channel_reads_and_round_trips_through_xml(tmp_path):
    scene = varteng.humanoid()
    path = tmp_path / "slide.xml"
    path.write_text(_root_action())
    act = varteng.load_action(path, scene)
    assert [k.time for k in act.root] == [0.0, 0.5, 1.0]
    k = act.root[1]
    assert k.position == (0.25, -0.02, 1.0) and k.line == 8
    np.testing.assert_allclose(k.euler, (30.0, 5.0, -2.0), atol=1e-12)
    np.testing.assert_allclose(rt.quat_to_matrix(np.array(k.rotation)), _ry(30) @ _rx(5) @ _rz(-2), atol=1e-15)
    np.testing.assert_allclose(act.root[2].euler, (90.0, 0.0, 0.0), atol=1e-12)
    assert act.length == 1.0 and act.numframes == 3
    out = tmp_path / "again.xml"
    act.save(out)
    again = varteng.load_action(out, scene)
    assert again == act
    assert 'yaw="30"' in out.read_text()  # degrees, written as the author would
    # an edit of the root channel is a difference
    again.set_root_key(0.5, (0.25, -0.02, 1.0))
    assert again != act


def test_root_key_edits():
    scene = varteng.humanoid()
    act = varteng.walk_action(scene)
    assert act.root_version >= 0
    v = act.root_version
    act.set_root_key(0.2, (0, 0, 0.3))
    act.set_root_key(0.1, (0, 0, 0.1), rt.quat_from_euler(10, 0, 0))
    act.set_root_key(0.2, (0, 0, 0.25))  # replaces
    assert [k.time for k in act.root][:2] == [0.1, 0.2] and act.root[1].position == (0.0, 0.0, 0.25)
    assert act.root_version > v
    act.delete_root_key(0.1)
    assert 0.1 not in [k.time for k in act.root]
    with pytest.raises(VartengError, match="no key"):
        act.delete_root_key(0.1)
    with pytest.raises(VartengError, match="duration"):
        act.set_root_key(5.0)
    with pytest.raises(VartengError, match="finite"):
        act.set_root_key(0.3, (0, math.nan, 0))
    assert act.copy() == act and act.copy().root == act.root


@pytest.mark.parametrize("last, message", [
    ('<root z="nan"/>', "not a finite number"),
    ('<root x="inf"/>', "not a finite number"),
    ('<root yaw="1.5708rad"/>', "degrees, not radians"),
    ('<root pitch="720"/>', "outside"),
    ('<root roll="NaN"/>', "not a finite number"),
    ('<root yaw="north"/>', "not a number of degrees"),
    ('<root/><root/>', "one at most"),
])
def test_bad_root_keys_name_file_and_line(tmp_path, last, message):
    path = tmp_path / "bad.xml"
    path.write_text(_root_action(last))
    with pytest.raises(VartengError, match=message) as e:
        varteng.load_action(path, varteng.humanoid())
    assert e.value.file == str(path) and e.value.line == 11


def test_root_keys_on_a_scene_without_joints(tmp_path):
    scene_path = tmp_path / "ball.xml"
    scene_path.write_text('<scene description="ball"><node><sphere description="ball">'
                          '<radius value="0.1"/><material r="200" g="0" b="0"/></sphere></node></scene>')
    scene = varteng.load_scene(scene_path)
    path = tmp_path / "move.xml"
    path.write_text('<action action_name="m" speed="1" cycle="false" numframes="1">'
                    '<frame time="0">\n<root z="1"/></frame></action>')
    with pytest.raises(VartengError, match="no joints") as e:
        varteng.load_action(path, scene)
    assert e.value.line == 2
    loose = varteng.load_action(path)  # no scene: fine until it meets one
    with pytest.raises(VartengError, match="no joints"):
        varteng.Player(scene).play(loose)
