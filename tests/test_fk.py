"""Forward kinematics against hand-computed cases, on both back ends (numpy and the JIT kernel).

Every case builds a real V-ART scene file, loads it through the reader and compares the world
matrices with numbers worked out by hand (rotations by right angles, so they are exact)."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import varteng
from varteng.scene import fk

BACKENDS = {"numpy": fk.forward_numpy, "jit": fk.forward_jit}
PI = math.pi


def scene(write, body: str):
    return varteng.load_scene(write("s.xml", f'<scene description="t">{body}</scene>'))


def dof(axis="0 0 1", pos="0 0 0", lo=-PI, hi=PI, extra="", desc="d"):
    ax, ay, az = axis.split()
    px, py, pz = pos.split()
    return (f'<dof description="{desc}"><position x="{px}" y="{py}" z="{pz}"/>'
            f'<axis x="{ax}" y="{ay}" z="{az}"/><range min="{lo!r}" max="{hi!r}"/>{extra}</dof>')


def joint(name, dofs, children=""):
    kind = {1: "uniaxial", 2: "biaxial", 3: "polyaxial"}[len(dofs)]
    return f'<node><joint description="{name}" type="{kind}">{"".join(dofs)}</joint>{children}</node>'


def p_of(angle, lo=-PI, hi=PI):
    return (angle - lo) / (hi - lo)


def apply(W, x):
    return (W @ np.append(np.asarray(x, float), 1.0))[:3]


@pytest.fixture(params=list(BACKENDS))
def forward(request):
    return BACKENDS[request.param]


def test_single_dof_rotates_about_an_off_origin_pivot(write, forward):
    sk = scene(write, joint("j", [dof(axis="0 0 1", pos="1 0 0")])).skeleton
    W = forward(sk, np.array([p_of(PI / 2)]))
    assert W.shape == (1, 4, 4)
    # +90° about z through (1, 0, 0): (2, 0, 0) → (1, 1, 0), the pivot stays
    np.testing.assert_allclose(apply(W[0], [2, 0, 0]), [1, 1, 0], atol=1e-12)
    np.testing.assert_allclose(apply(W[0], [1, 0, 5]), [1, 0, 5], atol=1e-12)
    np.testing.assert_allclose(W[0, 3], [0, 0, 0, 1])
    # the zero position is the identity
    np.testing.assert_allclose(forward(sk, sk.zero_pose())[0], np.eye(4), atol=1e-12)


def test_two_joint_chain(write, forward):
    child = joint("b", [dof(axis="0 0 1", pos="0 1 0")])
    sk = scene(write, joint("a", [dof(axis="0 0 1")], child)).skeleton
    assert sk.joint_names == ["a", "b"]
    W = forward(sk, np.array([p_of(PI / 2), p_of(PI / 2)]))
    # tip (0, 2, 0): b turns it about (0, 1, 0) to (-1, 1, 0), then a about the origin to (-1, -1, 0)
    np.testing.assert_allclose(apply(W[1], [0, 2, 0]), [-1, -1, 0], atol=1e-12)
    np.testing.assert_allclose(apply(W[0], [0, 1, 0]), [-1, 0, 0], atol=1e-12)
    # only the child moves: the parent's point is untouched, the tip swings about (0, 1, 0)
    W = forward(sk, np.array([p_of(0.0), p_of(-PI / 2)]))
    np.testing.assert_allclose(apply(W[1], [0, 2, 0]), [1, 1, 0], atol=1e-12)
    np.testing.assert_allclose(W[0], np.eye(4), atol=1e-12)


def test_joint_order_dof1_dof2_dof3_column_vectors(write, forward):
    # M = R(dof1) R(dof2): dof2 (about y) acts first, then dof1 (about z)
    sk = scene(write, joint("j", [dof(axis="0 0 1"), dof(axis="0 1 0")])).skeleton
    W = forward(sk, np.array([p_of(PI / 2), p_of(PI / 2)]))
    # (0, 0, 1) → about y by 90° → (1, 0, 0) → about z by 90° → (0, 1, 0)
    np.testing.assert_allclose(apply(W[0], [0, 0, 1]), [0, 1, 0], atol=1e-12)


def test_transform_with_column_major_matrix_above_a_joint(write, forward):
    # m_ij at 4i + j, column-major: columns (0 1 0), (-1 0 0), (0 0 1), translation (5, 0, 0)
    vals = dict(m00=0, m01=1, m02=0, m03=0, m10=-1, m11=0, m12=0, m13=0,
                m20=0, m21=0, m22=1, m23=0, m30=5, m31=0, m32=0, m33=1)
    attrs = " ".join(f'{k}="{v}"' for k, v in vals.items())
    body = (f'<node><transform description="t"><matrix {attrs}/></transform>'
            + joint("j", [dof(axis="1 0 0", pos="0 1 0")]) + "</node>")
    sk = scene(write, body).skeleton
    W0 = forward(sk, sk.zero_pose())
    # zero rotation: the world matrix is the transform, +90° about z then +5 x
    np.testing.assert_allclose(apply(W0[0], [1, 0, 0]), [5, 1, 0], atol=1e-12)
    W = forward(sk, np.array([p_of(PI / 2)]))
    # the joint turns (0, 1, 1) about x through (0, 1, 0) by 90°: (0, 0, 0); then the transform
    np.testing.assert_allclose(apply(W[0], [0, 1, 1]), [5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(apply(W[0], [0, 2, 0]), [5 - 1, 0, 1], atol=1e-12)


def test_evoluta_moves_the_centre_with_the_dof(write, forward):
    # control points on a line: B(p) = (p, 0, 0), so the pivot is (p, 0, 0) at position p
    evo = ('<evoluta><ponto1 x="0" y="0" z="0"/><ponto2 x="0.3333333333333333" y="0" z="0"/>'
           '<ponto3 x="0.6666666666666666" y="0" z="0"/><ponto4 x="1" y="0" z="0"/></evoluta>')
    sk = scene(write, joint("j", [dof(axis="0 0 1", lo=0.0, hi=PI, extra=evo)])).skeleton
    W = forward(sk, np.array([[0.5], [1.0]]))
    # p = 0.5: 90° about z through (0.5, 0, 0): (1.5, 0, 0) → (0.5, 1, 0)
    np.testing.assert_allclose(apply(W[0, 0], [1.5, 0, 0]), [0.5, 1, 0], atol=1e-12)
    # p = 1: 180° about z through (1, 0, 0): the origin → (2, 0, 0)
    np.testing.assert_allclose(apply(W[1, 0], [0, 0, 0]), [2, 0, 0], atol=1e-12)


def test_coupled_limits_clamp_before_fk(write, forward):
    # dof 2's range [-1, 1] narrowed by its modifier to [-0.1, 0.1] whatever dof 1 is
    lo = "".join(f'<point x="{x}" y="-0.1"/>' for x in (0, 0.3, 0.7, 1))
    hi = "".join(f'<point x="{x}" y="0.1"/>' for x in (0, 0.3, 0.7, 1))
    mod = f'<modifier><relation dof="FLEX"/>{lo}{hi}</modifier>'
    sk = scene(write, joint("j", [dof(axis="0 1 0", desc="f"),
                                  dof(axis="0 0 1", lo=-1.0, hi=1.0, extra=mod, desc="a")])).skeleton
    pose = np.array([[p_of(0.0), 1.0], [p_of(0.0), 0.0], [p_of(0.0), 0.52], [p_of(0.0), 7.0]])
    W = forward(sk, pose)
    for k, angle in enumerate([0.1, -0.1, 0.04, 0.1]):
        expect = [math.cos(angle), math.sin(angle), 0]
        np.testing.assert_allclose(apply(W[k, 0], [1, 0, 0]), expect, atol=1e-9)
    # the same as clamping first with the skeleton's own clamp
    np.testing.assert_allclose(W, forward(sk, sk.clamp(pose)), atol=1e-9)


def test_wide_ranges_reduce_angles_exactly(write, forward):
    # angles far outside [-π, π]: the kernel's sincos reduces them to a quarter turn
    sk = scene(write, joint("j", [dof(axis="0 1 0", pos="0 0 2", lo=-40.0, hi=40.0)])).skeleton
    for angle in (-39.5, -7.0, -3.3, 0.4, 12.25, 33.0):
        W = forward(sk, np.array([p_of(angle, -40.0, 40.0)]))
        np.testing.assert_allclose(W[0], rot([0, 1, 0], [0, 0, 2], angle), atol=1e-12)


def test_positions_clip_to_unit_range(write, forward):
    sk = scene(write, joint("j", [dof(axis="0 0 1", lo=0.0, hi=PI / 2)])).skeleton
    np.testing.assert_allclose(forward(sk, np.array([1.7])), forward(sk, np.array([1.0])), atol=1e-15)
    np.testing.assert_allclose(forward(sk, np.array([-3.0]))[0], np.eye(4), atol=1e-15)


def test_nan_and_inf_positions(forward):
    # NaN stays NaN (no crash in the coupled-limit tables), infinities clip like any position
    sk = varteng.humanoid().skeleton
    rest = sk.rest_pose()
    hand = sk.dof_by_name("L_handJoint.FLEX")       # the DOF the wrist's coupled limits read
    p = np.tile(rest, (3, 1))
    p[0, hand] = np.nan
    p[1, :] = np.nan
    p[2, 0], p[2, 1] = np.inf, -np.inf
    W = forward(sk, p)
    j = sk.joint_index("L_handJoint")
    assert np.isnan(W[0, j]).any() and not np.isnan(W[0, :j]).any()
    assert np.isnan(W[1]).any()
    q = rest.copy()
    q[0], q[1] = 1.0, 0.0
    np.testing.assert_allclose(W[2], forward(sk, q), atol=1e-12)


@pytest.mark.parametrize("batch", [(), (3,), (2, 5), (0,)])
def test_batch_shapes(batch, forward):
    sk = varteng.humanoid().skeleton
    rng = np.random.default_rng(1)
    pose = rng.random(batch + (sk.n_dofs,))
    W = forward(sk, pose)
    assert W.shape == batch + (sk.n_joints, 4, 4) and W.dtype == np.float64
    flat = pose.reshape(-1, sk.n_dofs)
    for i, p in enumerate(flat):
        np.testing.assert_allclose(W.reshape(-1, sk.n_joints, 4, 4)[i], forward(sk, p), atol=1e-13)


def test_float32_matches_float64(forward):
    sk = varteng.humanoid().skeleton
    pose = np.random.default_rng(2).random((50, sk.n_dofs))
    W64 = forward(sk, pose)
    W32 = forward(sk, pose.astype(np.float32))
    assert W32.dtype == np.float32
    np.testing.assert_allclose(W32, W64, atol=2e-5)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_numpy_path_equals_jit_path(dtype):
    sk = varteng.humanoid().skeleton
    rng = np.random.default_rng(3)
    # out-of-range positions too, and more bodies than one block of either path
    pose = (rng.random((1300, sk.n_dofs)) * 1.4 - 0.2).astype(dtype)
    a = fk.forward_numpy(sk, pose)
    b = fk.forward_jit(sk, pose)
    assert a.dtype == b.dtype == dtype
    np.testing.assert_allclose(a, b, atol=1e-12 if dtype == np.float64 else 2e-6)


def test_threaded_split_equals_one_thread():
    sk = varteng.humanoid().skeleton
    pose = np.random.default_rng(6).random((fk.PARALLEL_MIN * 2 + 37, sk.n_dofs)).astype(np.float32)
    before = fk.threads()
    try:
        fk.set_threads(1)
        one = fk.forward_jit(sk, pose)
        fk.set_threads(3)
        three = fk.forward_jit(sk, pose)
    finally:
        fk.set_threads(before)
    np.testing.assert_array_equal(one, three)
    np.testing.assert_allclose(one, fk.forward_numpy(sk, pose), atol=2e-6)


def test_numpy_equals_jit_with_rotated_offsets_and_evoluta(write):
    evo = ('<evoluta><ponto1 x="0" y="0" z="0"/><ponto2 x="0" y="0.1" z="0"/>'
           '<ponto3 x="0.2" y="0.1" z="0"/><ponto4 x="0.3" y="0" z="0.1"/></evoluta>')
    inner = joint("c", [dof(axis="1 1 0", pos="0.2 0.5 0", extra=evo), dof(axis="0 0 1", pos="0 1 0"),
                        dof(axis="0.3 -1 0.2", pos="1 0 2")])
    body = (joint("a", [dof(axis="0 1 0")],
                  '<node><transform description="r"><rotation axis="x" radians="0.7"/></transform>'
                  '<node><transform description="s"><translation x="0.1" y="2" z="-1"/></transform>'
                  + inner + "</node></node>")
            + joint("root2", [dof(axis="1 0 0", pos="3 0 0")]))
    sk = scene(write, body).skeleton
    pose = np.random.default_rng(4).random((200, sk.n_dofs))
    np.testing.assert_allclose(fk.forward_numpy(sk, pose), fk.forward_jit(sk, pose), atol=1e-12)
    # by hand for one body: W_a = A_a, W_c = W_a · Rx(0.7) · T(0.1, 2, -1) · A1 A2 A3, the first
    # pivot moved along its evoluta: position + B(p)
    q = pose[0]
    ang = -PI + q * 2 * PI
    p = q[1]
    bez = (3 * (1 - p) ** 2 * p * np.array([0, 0.1, 0]) + 3 * (1 - p) * p * p * np.array([0.2, 0.1, 0])
           + p ** 3 * np.array([0.3, 0, 0.1]))
    Wa = rot([0, 1, 0], [0, 0, 0], ang[0])
    off = np.eye(4)
    off[1:3, 1:3] = [[math.cos(0.7), -math.sin(0.7)], [math.sin(0.7), math.cos(0.7)]]
    T = np.eye(4)
    T[:3, 3] = [0.1, 2, -1]
    Wc = (Wa @ off @ T @ rot([1, 1, 0], np.array([0.2, 0.5, 0]) + bez, ang[1])
          @ rot([0, 0, 1], [0, 1, 0], ang[2]) @ rot([0.3, -1, 0.2], [1, 0, 2], ang[3]))
    for f in BACKENDS.values():
        W = f(sk, pose[:1])[0]
        np.testing.assert_allclose(W[0], Wa, atol=1e-12)
        np.testing.assert_allclose(W[1], Wc, atol=1e-12)
        np.testing.assert_allclose(W[2], rot([1, 0, 0], [3, 0, 0], ang[4]), atol=1e-12)


def rot(axis, pivot, theta):
    """The 4×4 rotation by ``theta`` about the line through ``pivot`` along ``axis`` (Rodrigues)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R = np.eye(3) + math.sin(theta) * K + (1 - math.cos(theta)) * K @ K
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = R, np.asarray(pivot, float) - R @ np.asarray(pivot, float)
    return m


def test_out_parameter(forward):
    sk = varteng.humanoid().skeleton
    pose = np.random.default_rng(5).random((4, sk.n_dofs)).astype(np.float32)
    out = np.full((4, sk.n_joints, 4, 4), np.nan, np.float32)
    got = forward(sk, pose, out)
    assert got is out and not np.isnan(out).any()
    np.testing.assert_allclose(out, forward(sk, pose), atol=1e-6)
    with pytest.raises(ValueError):
        forward(sk, pose, np.empty((4, sk.n_joints, 4, 4)))  # float64 for a float32 pose
    with pytest.raises(ValueError):
        forward(sk, pose, np.empty((3, sk.n_joints, 4, 4), np.float32))
    with pytest.raises(ValueError):
        forward(sk, pose[:, :5])


def test_skeleton_forward_uses_the_switch():
    sk = varteng.humanoid().skeleton
    pose = sk.rest_pose()
    np.testing.assert_allclose(sk.forward(pose), fk.forward_numpy(sk, pose), atol=1e-13)


def test_no_jit_switch_and_lazy_numba_import():
    code = ("import sys, varteng; assert 'numba' not in sys.modules, 'import varteng imported numba';"
            "from varteng.scene import fk; sk = varteng.humanoid().skeleton; sk.forward(sk.rest_pose());"
            "print(fk.jit_enabled(), 'numba' in sys.modules)")
    env = {k: v for k, v in os.environ.items() if k != "VARTENG_NO_JIT"}
    on = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert on.stdout.split() == ["True", "True"]
    off = subprocess.run([sys.executable, "-c", code], env={**env, "VARTENG_NO_JIT": "1"},
                         capture_output=True, text=True, check=True)
    assert off.stdout.split() == ["False", "False"]


@pytest.mark.parametrize("value", ["0", "two", "-1", "1.5", "1000"])
def test_fk_threads_variable_must_be_a_thread_count(value, monkeypatch):
    from varteng.errors import VartengError

    before = fk.threads()
    try:
        monkeypatch.setenv("VARTENG_FK_THREADS", value)
        fk.reset_threads()  # the count is read once per process: read it again
        with pytest.raises(VartengError, match="VARTENG_FK_THREADS"):
            fk.threads()
        monkeypatch.setenv("VARTENG_FK_THREADS", "3")
        assert fk.threads() == 3
    finally:
        fk.set_threads(before)
