"""IK solvers on V-ART's DOF model: the chain FK against the skeleton's FK, reaching targets made
from random poses, limits, unreachable targets, determinism, batches, several effectors, options
and errors."""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng import UnknownNameError, VartengError, ik
from varteng.runtime.ik import ccd, common

METHODS = ("ccd", "dls", "two-bone")
ARM = ["L_armJoint", "L_forearmJoint"]
LEG = ["R_thighJoint", "R_legJoint"]

OBLIQUE = """<?xml version="1.0"?>
<scene description="oblique">
  <node>
    <transform description="tilt"><rotation axis="z" radians="0.3"/></transform>
    <node>
      <transform description="lift"><translation x="0.1" y="1.0" z="-0.2"/></transform>
      <node>
        <joint description="base" type="biaxial">
          <dof description="yaw"><position x="0" y="0" z="0"/><axis x="0.2" y="1" z="0.1"/>
            <range min="-2.5" max="2.5"/></dof>
          <dof description="pitch"><position x="0" y="0.05" z="0"/><axis x="1" y="0" z="0.3"/>
            <range min="-1.2" max="1.6"/></dof>
        </joint>
        <node>
          <transform description="bend"><rotation axis="x" radians="-0.4"/></transform>
          <node>
            <joint description="mid" type="uniaxial">
              <dof description="elbow"><position x="0" y="0.6" z="0"/><axis x="1" y="0.1" z="0"/>
                <range min="0" max="2.4"/>
                <evoluta><ponto1 x="0" y="0" z="0"/><ponto2 x="0" y="0.01" z="0.005"/>
                  <ponto3 x="0" y="0.02" z="0.01"/><ponto4 x="0" y="0.025" z="0.02"/></evoluta></dof>
            </joint>
            <node>
              <joint description="tip" type="uniaxial">
                <dof description="t"><position x="0" y="1.1" z="0"/><axis x="0" y="0" z="1"/>
                  <range min="-1" max="1"/></dof>
              </joint>
            </node>
          </node>
        </node>
      </node>
    </node>
  </node>
</scene>
"""


@pytest.fixture(scope="module")
def sk():
    return varteng.humanoid().skeleton


def world_point(sk, pose, joint, point_rest):
    """The effector point (given in rest coordinates) where ``pose`` puts it, by the skeleton's FK."""
    j = sk.joint_index(joint)
    local = np.linalg.solve(sk.rest_world()[j], np.append(point_rest, 1.0))
    W = sk.forward(pose)
    return (W[..., j, :, :] @ local)[..., :3]


def random_targets(sk, chain, joint, n, seed, point=None):
    """Targets made by moving ``chain`` to random poses within its limits (from the rest pose)."""
    rng = np.random.default_rng(seed)
    P = np.tile(sk.rest_pose(), (n, 1))
    for name in chain:
        for d in sk.joint_dofs[sk.joint_index(name)]:
            if d >= 0:
                P[:, d] = rng.uniform(size=n)
    P = sk.clamp(P)
    pt = ik.effector_point(sk, joint) if point is None else point
    return P, world_point(sk, P, joint, pt)


def assert_within_limits(sk, pose):
    assert ((pose >= 0.0) & (pose <= 1.0)).all()
    lo, hi = sk.limits(pose)
    ang = sk.angles(pose)
    assert (ang >= lo - 1e-12).all() and (ang <= hi + 1e-12).all()


# -- the lean chain FK ---------------------------------------------------------------------------
@pytest.mark.parametrize("scene", ["humanoid", "allkinds", "oblique"])
def test_chain_fk_equals_skeleton_forward(scene, data_dir, write):
    if scene == "humanoid":
        sk = varteng.humanoid().skeleton
        effectors = ["L_handJoint", "R_footJoint", "headJoint"]
    elif scene == "allkinds":
        sk = varteng.load_scene(data_dir / "allkinds.xml").skeleton
        effectors = ["wristJoint"]
    else:
        sk = varteng.load_scene(write("oblique.xml", OBLIQUE)).skeleton
        effectors = ["tip"]
    rng = np.random.default_rng(5)
    P = sk.clamp(rng.uniform(-0.1, 1.1, size=(7, sk.n_dofs)))
    W = sk.forward(P)
    pts = [(sk.joint_index(e), tuple(rng.normal(size=3) * 0.1)) for e in effectors]
    geoms = common.dof_geoms(sk)
    on_path = set()
    for j, _ in pts:
        while j >= 0:
            on_path.add(j)
            j = int(sk.parent[j])
    # every joint on the way moves, and a chain that leaves some joints fixed (folded into constants)
    for chain, effs in ((sorted(on_path), pts), ([int(sk.parent[pts[0][0]])], pts[:1])):
        ch = common.get_chain(sk, tuple(effs), tuple(chain))
        for b in [*range(len(P)), None]:  # one body at a time on floats, then all as a batch
            if b is not None:
                cols, bk, Wb, shape = P[b].tolist(), common.SCALAR, W[b], ()
            else:
                cols, bk, Wb, shape = [P[:, d].copy() for d in range(sk.n_dofs)], common.ARRAY, W, (len(P),)
            steps, q = ch.setup(cols, bk)
            Wc, Pc, E, Fin, Fout = ch.fk(steps, q, [cols[d] for d in ch.movable], bk)
            for k, (j, pt) in enumerate(effs):
                expect = (Wb[..., j, :, :] @ np.append(pt, 1.0))[..., :3]
                np.testing.assert_allclose(stack3(E[k], shape), expect, atol=1e-12)
                frame = common.tuple_matrix(ch.effector_frames(q, Fout)[k])
                np.testing.assert_allclose(frame, Wb[..., j, :, :], atol=1e-12)
            for i, d in enumerate(ch.movable):  # first DOFs: pivot and axis where FK puts them
                j = int(sk.dof_joint[d])
                if sk.dof_slot[d] != 0:
                    continue
                par = int(sk.parent[j])
                base = (Wb[..., par, :, :] if par >= 0 else np.eye(4)) @ sk.offset[j]
                c = stack3(common.dof_centre(geoms[d], np.clip(cols[d], 0.0, 1.0)), shape)
                pivot = np.einsum("...ij,...j->...i", base[..., :3, :3], c) + base[..., :3, 3]
                np.testing.assert_allclose(stack3(Pc[i], shape), pivot, atol=1e-12)
                np.testing.assert_allclose(stack3(Wc[i], shape), np.broadcast_to(base[..., :3, :3] @ sk.axis[d],
                                                                                 shape + (3,)), atol=1e-12)


def stack3(v, shape):
    """Three components (floats or arrays) as an array of shape ``shape + (3,)``."""
    return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), shape) for c in v], -1)


def test_scalar_interp_is_numpys_bit_for_bit(sk):
    # one body clamps coupled limits with a float copy of np.interp, a batch with np.interp itself
    (xs, ylo, yhi) = common.skeleton_cache(sk)["modifier_tables"][0]
    x = np.concatenate([np.random.default_rng(0).uniform(size=2000), np.linspace(0, 1, 1025), [0.0, 1.0]])
    got = np.array([common.SCALAR.interp(float(v), xs, ylo) for v in x])
    assert np.array_equal(got, np.interp(x, np.array(xs), np.array(ylo)))


def test_effector_point_is_the_first_dof_pivot(sk):
    np.testing.assert_allclose(ik.effector_point(sk, "L_handJoint"), sk.centre[sk.dof_index("L_handJoint", 0)],
                               atol=1e-15)
    np.testing.assert_allclose(ik.effector_point(sk, "R_footJoint"), sk.centre[sk.dof_index("R_footJoint", 0)],
                               atol=1e-15)
    with pytest.raises(UnknownNameError, match="L_hand'"):
        ik.effector_point(sk, "L_hand")


# -- reaching --------------------------------------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("limb", ["arm", "leg"])
def test_targets_from_random_poses_are_reached(sk, method, limb):
    chain, joint = (ARM, "L_handJoint") if limb == "arm" else (LEG, "R_footJoint")
    _, targets = random_targets(sk, chain, joint, 25, seed=11 if limb == "arm" else 12)
    rest = sk.rest_pose()
    pt = ik.effector_point(sk, joint)
    for t in targets:
        r = ik.solve(sk, rest, joint, t, method=method, chain=chain, tol=1e-4, max_iter=100)
        assert r.reached and r.error <= 1e-4, (method, t, r)
        # r.error is the true distance, by the skeleton's own FK of the returned pose
        assert abs(np.linalg.norm(world_point(sk, r.pose, joint, pt) - t) - r.error) < 1e-12
        assert_within_limits(sk, r.pose)
        moved = np.flatnonzero(r.pose != rest)
        assert set(sk.dof_joint[moved]) <= {sk.joint_index(c) for c in chain}


@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_extent_root_runs_up_to_the_hip(sk, method):
    _, targets = random_targets(sk, ["chestJoint", *ARM], "L_handJoint", 6, seed=3)
    for t in targets:
        r = ik.solve(sk, None, "L_handJoint", t, method=method, extent="root")
        assert r.reached
        moved = set(sk.dof_joint[np.flatnonzero(r.pose != sk.rest_pose())])
        assert moved <= {sk.joint_index(n) for n in ("hipJoint", "bellyJoint", "chestJoint", *ARM)}


@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_coupled_limits_hold_when_the_hand_moves(sk, method):
    # a fingertip 8 cm below the wrist: the hand's own DOFs (whose ADDUCT range depends on FLEX) move
    tip = ik.effector_point(sk, "L_handJoint") + [0.0, -0.08, 0.0]
    chain = [*ARM, "L_handJoint"]
    starts, targets = random_targets(sk, chain, "L_handJoint", 12, seed=4, point=tip)
    for t in targets:
        r = ik.solve(sk, sk.rest_pose(), "L_handJoint", t, method=method, chain=chain, point=tip)
        assert r.reached, r
        assert_within_limits(sk, r.pose)
        assert abs(np.linalg.norm(world_point(sk, r.pose, "L_handJoint", tip) - t) - r.error) < 1e-12


def test_oblique_axes_offsets_and_evoluta(write):
    sk = varteng.load_scene(write("oblique.xml", OBLIQUE)).skeleton
    _, targets = random_targets(sk, ["base", "mid"], "tip", 10, seed=8)
    for method in METHODS:
        for t in targets:
            # one target here needs an almost straight limb, where CCD crawls: ~270 sweeps
            r = ik.solve(sk, None, "tip", t, method=method, max_iter=300)
            assert r.reached, (method, r)
            assert abs(np.linalg.norm(world_point(sk, r.pose, "tip", ik.effector_point(sk, "tip")) - t)
                       - r.error) < 1e-12


# -- unreachable, limits of the input, determinism --------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
def test_unreachable_target_gives_the_closest_pose(sk, method):
    S = sk.centre[sk.dof_index("L_armJoint", 0)]  # the shoulder: the arm chain turns about it
    reach = np.linalg.norm(ik.effector_point(sk, "L_handJoint") - S)  # straight arm
    for direction in ([1.0, 0.3, 0.4], [0.2, -1.0, 0.6]):
        t = S + 2.0 * np.asarray(direction) / np.linalg.norm(direction)
        r = ik.solve(sk, None, "L_handJoint", t, method=method, chain=ARM)
        assert not r.reached
        closest = 2.0 - reach  # a straight arm pointing at the target
        assert r.error >= closest - 1e-9
        assert r.error <= closest + 1e-3, (method, r.error, closest)
        assert_within_limits(sk, r.pose)


def test_start_pose_out_of_range_is_clamped_and_result_stays_in_limits(sk):
    start = sk.rest_pose()
    start[sk.dof_index("L_armJoint", 0)] = 1.7
    start[sk.dof_index("L_handJoint", 1)] = -0.5
    r = ik.solve(sk, start, "L_handJoint", [0.35, 1.1, 0.3], chain=ARM)
    assert r.reached
    assert_within_limits(sk, r.pose)


@pytest.mark.parametrize("method", METHODS)
def test_results_are_deterministic(sk, method):
    _, targets = random_targets(sk, ARM, "L_handJoint", 4, seed=21)
    for t in targets:
        a = ik.solve(sk, None, "L_handJoint", t, method=method, chain=ARM)
        b = ik.solve(sk, None, "L_handJoint", t, method=method, chain=ARM)
        assert np.array_equal(a.pose, b.pose) and a.iterations == b.iterations and a.error == b.error


@pytest.mark.parametrize("method", [*METHODS, "ccd-python"])
def test_batch_equals_one_by_one(sk, method, monkeypatch):
    if method == "ccd-python":  # the reference code, which the numba kernel otherwise stands in for
        monkeypatch.setattr(ccd, "PYTHON_ONLY", True)
        method = "ccd"
    starts, targets = random_targets(sk, ARM, "L_handJoint", 16, seed=31)
    starts = np.roll(starts, 1, axis=0)  # each body starts from another body's pose
    targets[3] += [3.0, 0.0, 0.0]       # one unreachable body in the batch
    rb = ik.solve(sk, starts, "L_handJoint", targets, method=method, chain=ARM)
    assert rb.pose.shape == starts.shape and rb.error.shape == (16,) and rb.iterations.shape == (16,)
    for b in range(16):
        r1 = ik.solve(sk, starts[b], "L_handJoint", targets[b], method=method, chain=ARM)
        assert np.array_equal(r1.pose, rb.pose[b]), (method, b)
        assert r1.iterations == rb.iterations[b] and r1.error == rb.error[b] and r1.reached == rb.reached[b]
    assert not rb.reached[3] and rb.reached[np.arange(16) != 3].all()


@pytest.mark.skipif(ccd.jit_kernel() is None, reason="numba not installed or VARTENG_NO_JIT set")
def test_ccd_kernel_agrees_with_the_python_reference(sk, monkeypatch, write):
    sko = varteng.load_scene(write("oblique.xml", OBLIQUE)).skeleton
    cases = [(sk, ARM, "L_handJoint", *random_targets(sk, ARM, "L_handJoint", 12, seed=51)),
             (sk, LEG, "R_footJoint", *random_targets(sk, LEG, "R_footJoint", 6, seed=52)),  # knee evoluta
             (sko, None, "tip", *random_targets(sko, ["base", "mid"], "tip", 6, seed=53))]
    for s, chain, joint, _, targets in cases:
        targets = np.vstack([targets, targets[0] + [2.0, 0.0, 0.0]])  # and one out of reach
        j = s.joint_index(joint)
        effector = ((j, common.local_point(s, j, None)),)
        assert ccd.jit_applies(common.get_chain(s, effector, tuple(common.chain_ids(s, chain, [j]))))
        fast = [ik.solve(s, None, joint, t, method="ccd", chain=chain) for t in targets]
        monkeypatch.setattr(ccd, "PYTHON_ONLY", True)
        ref = [ik.solve(s, None, joint, t, method="ccd", chain=chain) for t in targets]
        monkeypatch.setattr(ccd, "PYTHON_ONLY", False)
        for a, b in zip(fast, ref, strict=True):
            assert a.reached == b.reached
            # libm's atan2 and numpy's differ in the last bit now and then; nothing more
            np.testing.assert_allclose(a.pose, b.pose, atol=1e-6)
            assert abs(a.error - b.error) < 1e-7


def test_one_target_for_a_whole_batch(sk):
    P = np.tile(sk.rest_pose(), (5, 1))
    r = ik.solve(sk, P, "R_handJoint", [-0.3, 1.2, 0.3], method="dls")
    assert r.reached.all()
    assert np.array_equal(r.pose[0], r.pose[4])


# -- several effectors, weights, options ----------------------------------------------------------
@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_several_effectors_at_once(sk, method):
    goals = {"L_handJoint": [0.3, 1.15, 0.3], "R_handJoint": [-0.25, 1.25, 0.35],
             "L_footJoint": [0.12, 0.3, 0.25]}
    r = ik.solve_many(sk, None, goals, method=method, max_iter=200)
    assert r.reached and r.errors.shape == (3,) and r.error == r.errors.max()
    for (j, t), e in zip(goals.items(), r.errors, strict=True):
        assert abs(np.linalg.norm(world_point(sk, r.pose, j, ik.effector_point(sk, j)) - t) - e) < 1e-12
        assert e <= 1e-4


@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_weights_trade_off_conflicting_goals(sk, method):
    # both hands 1.6 m apart in front of the body cannot both be reached: the heavier goal wins
    left, right = [0.8, 1.3, 0.4], [-0.8, 1.3, 0.4]
    a = ik.solve_many(sk, None, [("L_handJoint", left, 10.0), ("R_handJoint", right, 1.0)], method=method)
    b = ik.solve_many(sk, None, [("L_handJoint", left, 1.0), ("R_handJoint", right, 10.0)], method=method)
    assert not a.reached and not b.reached
    assert a.errors[0] < a.errors[1] and b.errors[1] < b.errors[0]


def test_stiff_joint_does_not_move(sk):
    t = [0.3, 1.15, 0.3]
    r = ik.solve(sk, None, "L_handJoint", t, method="ccd", stiffness={"hipJoint": 1.0, "bellyJoint": 1.0},
                 extent="root")
    assert r.reached
    for j in ("hipJoint", "bellyJoint"):
        d = [x for x in sk.joint_dofs[sk.joint_index(j)] if x >= 0]
        assert np.array_equal(r.pose[d], sk.rest_pose()[d])
    free = ik.solve(sk, None, "L_handJoint", t, method="ccd", extent="root")
    assert not np.array_equal(free.pose[[0, 1, 2, 3]], sk.rest_pose()[[0, 1, 2, 3]])


def test_dls_orientation_goal(sk):
    # position and rotation of the hand from random arm poses: the forearm's twist, which cannot
    # move the wrist, now has work to do
    P, targets = random_targets(sk, ARM, "L_handJoint", 10, seed=41)
    W = sk.forward(P)
    hand = sk.joint_index("L_handJoint")
    for b in range(10):
        R = W[b, hand, :3, :3]
        r = ik.solve(sk, None, "L_handJoint", targets[b], method="dls", chain=ARM, orientation=R, max_iter=300)
        assert r.reached and r.error <= 1e-4 and r.rot_error <= 1e-3, r
        got = sk.forward(r.pose)[hand, :3, :3]
        angle = np.arccos(np.clip((np.trace(got.T @ R) - 1) / 2, -1, 1))
        assert abs(angle - r.rot_error) < 1e-6
        twist = sk.dof_index("L_forearmJoint", "ADDUCT")
        assert abs(r.pose[twist] - P[b, twist]) < 1e-2
    r = ik.solve(sk, None, "L_handJoint", targets[0], method="dls", chain=ARM)
    assert r.reached and r.rot_error is None


def test_two_bone_pole_turns_the_elbow(sk):
    S = sk.centre[sk.dof_index("L_armJoint", 0)]
    t = S + [0.15, -0.1, 0.35]  # in front, the elbow well bent
    elbow = sk.joint_index("L_forearmJoint")
    for pole in ([0.6, -1.0, 0.0], [-0.5, -1.0, 0.0], [1.0, -0.3, 0.0]):
        r = ik.solve(sk, None, "L_handJoint", t, method="two-bone", pole=pole)
        assert r.reached and r.iterations == 1  # exact, analytic
        E = world_point(sk, r.pose, "L_forearmJoint", sk.centre[sk.dof_index(elbow, 0)])
        axis = (t - S) / np.linalg.norm(t - S)
        off = (E - S) - ((E - S) @ axis) * axis  # where the elbow points, away from the line S → target
        p = np.asarray(pole) - (np.asarray(pole) @ axis) * axis
        assert off @ p / (np.linalg.norm(off) * np.linalg.norm(p)) > 0.999


# -- bad requests ---------------------------------------------------------------------------------
def test_bad_requests_raise_clear_errors(sk):
    t = [0.3, 1.2, 0.3]
    with pytest.raises(UnknownNameError, match="L_hnd"):
        ik.solve(sk, None, "L_hnd", t)
    with pytest.raises(VartengError, match="R_armJoint.*does not move the effector 'L_handJoint'"):
        ik.solve(sk, None, "L_handJoint", t, chain=["R_armJoint", "L_armJoint"])
    with pytest.raises(VartengError, match="unknown IK method 'fabrik'"):
        ik.solve(sk, None, "L_handJoint", t, method="fabrik")
    with pytest.raises(VartengError, match="x, y, z"):
        ik.solve(sk, None, "L_handJoint", [0.3, 1.2])
    with pytest.raises(VartengError, match="NaN"):
        ik.solve(sk, None, "L_handJoint", [0.3, np.nan, 0.2])
    with pytest.raises(VartengError, match="two joints"):
        ik.solve(sk, None, "L_handJoint", t, method="two-bone", chain=["chestJoint", *ARM])
    with pytest.raises(VartengError, match="weight must be > 0"):
        ik.solve_many(sk, None, [("L_handJoint", t, 0.0)])
    with pytest.raises(VartengError, match="shape"):
        ik.solve(sk, np.zeros(5), "L_handJoint", t)
    with pytest.raises(VartengError, match="3 rows for 2 bodies"):
        ik.solve(sk, np.zeros((2, sk.n_dofs)), "L_handJoint", np.zeros((3, 3)))
    with pytest.raises(VartengError, match="orientation goals need method='dls'"):
        ik.solve(sk, None, "L_handJoint", t, orientation=np.eye(3))
