"""Natural IK on the built-in humanoid: chains stop at the limb, the rest of the body holds still,
poses stay comfortable and no limb passes through another part.

A fixed set of 50 reach targets per hand and foot is generated here (deterministic seeds): 40
reachable ones, the effector's position in random limb poses inside the comfort ranges whose
capsules clear every other part, and 10 out of reach, along directions away from the body. Each
is solved from the rest pose with the defaults (the limb chain, natural solves) by every solver,
and the figures the issue asks for are checked: the error at reachable targets, the motion of the
feet (and hips) while a hand is solved, the capsule overlap between body parts and the share of
DOFs that end inside their comfort range.

The capsules come from the scene's own geometry: every cylinder a body part is drawn with, a
segment along its axis with its radius.
"""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng import VartengError, ik
from varteng.cli import main

EFFECTORS = ("L_handJoint", "R_handJoint", "L_footJoint", "R_footJoint")
METHODS = ("two-bone", "ccd", "dls")
N_REACH, N_FAR = 40, 10
CLEARANCE = 0.02  # metres between capsules in the poses targets are made from (or as at rest)
DEPTH = 0.01      # metres of overlap that count as passing through another part
MAX_DEEP = 1      # out-of-reach targets of 10 allowed to end deeper (see test_fifty_reaches_are_natural)


@pytest.fixture(scope="module")
def sk():
    return varteng.humanoid().skeleton


# -- capsules from the scene's geometry ------------------------------------------------------------
def capsules(sk):
    """Per cylinder attachment: (joint, local end points (2, 3) in the joint's frame, radius)."""
    out = []
    for a in sk.attachments:
        n = a.node
        if n.kind != "cylinder" or a.joint < 0:
            continue
        ends = (a.local @ np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, n.height, 1.0]]).T).T[:, :3]
        out.append((a.joint, ends, float(n.radius), n.description))
    return out


def segment_distance(p0, p1, q0, q1) -> float:
    """Shortest distance between segments p0-p1 and q0-q1 (metres), by clamped parameters."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    c, b = d1 @ r, d1 @ d2
    den = a * e - b * b
    s = np.clip((b * f - c * e) / den, 0.0, 1.0) if den > 1e-14 else 0.0
    t = (b * s + f) / e
    if t < 0.0 or t > 1.0:
        t = float(np.clip(t, 0.0, 1.0))
        s = float(np.clip((b * t - c) / a, 0.0, 1.0))
    return float(np.linalg.norm((p0 + d1 * s) - (q0 + d2 * t)))


def limb_joints(sk, effector):
    """The joints of ``effector``'s limb (from its limb root down, the effector and below)."""
    root = {"L_handJoint": "L_armJoint", "R_handJoint": "R_armJoint", "L_footJoint": "L_thighJoint",
            "R_footJoint": "R_thighJoint"}[effector]
    r = sk.joint_index(root)
    out = set()
    for j in range(sk.n_joints):
        k = j
        while k >= 0 and k != r:
            k = int(sk.parent[k])
        if k == r:
            out.add(j)
    return out, r


def overlaps(sk, pose, effector, caps) -> dict[tuple[int, int], tuple[float, str]]:
    """Per pair (limb capsule, other part's capsule): the overlap depth (metres; < 0 is clearance)
    and the parts' names, except the part the limb hangs from (upper arm on chest, thigh on pelvis)."""
    W = sk.forward(pose)
    limb, root = limb_joints(sk, effector)
    attach = int(sk.parent[root])
    world = [(j, (W[j] @ np.c_[e, np.ones(2)].T).T[:, :3], r, name) for j, e, r, name in caps]
    out = {}
    for a, (ja, ea, ra, na) in enumerate(world):
        if ja not in limb:
            continue
        for b, (jb, eb, rb, nb) in enumerate(world):
            if jb in limb or (jb == attach and ja == root):
                continue
            out[a, b] = (ra + rb - segment_distance(ea[0], ea[1], eb[0], eb[1]), f"{na}/{nb}")
    return out


_REST: dict = {}


def rest_overlaps(sk, effector, caps) -> dict:
    if effector not in _REST:
        _REST[effector] = overlaps(sk, sk.rest_pose(), effector, caps)
    return _REST[effector]


def clear(sk, pose, effector, caps) -> bool:
    """Every pair at least ``CLEARANCE`` apart, or no closer than in the rest pose."""
    rest = rest_overlaps(sk, effector, caps)
    return all(d <= max(-CLEARANCE, rest[k][0]) for k, (d, _) in overlaps(sk, pose, effector, caps).items())


def worst_overlap(sk, pose, effector, caps) -> tuple[float, str]:
    """The deepest overlap (metres, and the pair) of ``effector``'s limb with another part, leaving
    out the pairs already deeper than ``DEPTH`` in the rest pose (the parts that meet at a joint by
    design: a thigh and the belly at the hip)."""
    joined = {k for k, (d, _) in rest_overlaps(sk, effector, caps).items() if d > DEPTH}
    rest = [v for k, v in overlaps(sk, pose, effector, caps).items() if k not in joined]
    return max(rest)


# -- the fixed target set ----------------------------------------------------------------------------
def limb_dofs(sk, effector):
    """The movable DOFs of the joints from ``effector``'s parent up to its limb root."""
    _, root = limb_joints(sk, effector)
    j = sk.joint_index(effector)
    up = []
    k = int(sk.parent[j])
    while k >= 0:
        up.append(k)
        if k == root:
            break
        k = int(sk.parent[k])
    return [int(d) for k in up for d in sk.joint_dofs[k] if d >= 0 and sk.hi[d] > sk.lo[d]]


def world_point(sk, pose, joint):
    j = sk.joint_index(joint)
    local = np.linalg.solve(sk.rest_world()[j], np.append(ik.effector_point(sk, joint), 1.0))
    return (sk.forward(pose)[j] @ local)[:3]


def target_set(sk, effector, caps):
    """(targets (50, 3), reachable (50,) bool) for ``effector``, the same on every run."""
    seed = EFFECTORS.index(effector) + 100
    rng = np.random.default_rng(seed)
    dofs = limb_dofs(sk, effector)
    rest = sk.rest_pose()
    reach = []
    while len(reach) < N_REACH:
        p = rest.copy()
        for d in dofs:
            p[d] = (rng.uniform(sk.comfort_lo[d], sk.comfort_hi[d]) - sk.lo[d]) / (sk.hi[d] - sk.lo[d])
        p = sk.clamp(p)
        if not clear(sk, p, effector, caps):
            continue
        reach.append(world_point(sk, p, effector))
    limb, root = limb_joints(sk, effector)
    base = sk.forward(rest)[root] @ np.append(sk.centre[sk.joint_dofs[root, 0]], 1.0)
    length = np.linalg.norm(world_point(sk, rest, effector) - base[:3])
    side = np.sign(base[0])
    far = []
    while len(far) < N_FAR:
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        # away from the body: a hand outward or forward; a foot forward, back or down, not
        # sideways (the straight leg would sweep through the hanging hand)
        away = side * d[0] + d[2] if "hand" in effector else abs(d[2]) - d[1]
        if away < 0.5 or ("foot" in effector and (abs(d[0]) > 0.15 or d[1] > 0.5)):
            continue
        far.append(base[:3] + d * length * rng.uniform(1.2, 1.8))
    return np.array(reach + far), np.r_[np.ones(N_REACH, bool), np.zeros(N_FAR, bool)]


@pytest.fixture(scope="module")
def targets(sk):
    caps = capsules(sk)
    return caps, {e: target_set(sk, e, caps) for e in EFFECTORS}


def feet_and_hips(sk, pose):
    W = sk.forward(pose)
    pts = [world_point(sk, pose, f) for f in ("L_footJoint", "R_footJoint")]
    return np.array(pts + [W[sk.joint_index("hipJoint"), :3, 3]])


def comfort_share(sk, poses, dofs) -> float:
    ang = sk.angles(np.asarray(poses))[:, dofs]
    inside = (ang >= sk.comfort_lo[dofs] - 1e-9) & (ang <= sk.comfort_hi[dofs] + 1e-9)
    return float(inside.mean())


# -- the figures ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("effector", EFFECTORS)
def test_fifty_reaches_are_natural(sk, targets, method, effector):
    caps, sets = targets
    T, reachable = sets[effector]
    rest = sk.rest_pose()
    still = feet_and_hips(sk, rest)
    dofs = limb_dofs(sk, effector)
    poses, errors, overlaps = [], [], []
    for t in T:
        r = ik.solve(sk, rest, effector, t, method=method)
        poses.append(r.pose)
        errors.append(r.error)
        # only the limb moved: every other DOF is where it was
        moved = np.flatnonzero(r.pose != rest)
        assert set(moved) <= set(dofs), (method, effector, [sk.dof_names[d] for d in moved])
        if "hand" in effector:  # feet and hips pinned while an arm is posed
            assert np.abs(feet_and_hips(sk, r.pose) - still).max() <= 1e-3
        else:  # the other foot and the hips stay while a foot is posed
            other = "R_footJoint" if effector == "L_footJoint" else "L_footJoint"
            assert np.linalg.norm(world_point(sk, r.pose, other) - world_point(sk, rest, other)) <= 1e-3
        overlaps.append(worst_overlap(sk, r.pose, effector, caps))
    errors = np.array(errors)
    assert (errors[reachable] <= 1e-4).all(), (method, effector, errors[reachable].max())
    assert (errors[~reachable] > 1e-2).all()  # out of reach: reported as such
    deep = [(i, o) for i, o in enumerate(overlaps) if o[0] > DEPTH]
    assert not [d for d in deep if reachable[d[0]]], (method, effector, deep[:5])
    # out of reach the closest pose is the straight limb, one pose: for one foot target of each
    # foot it brushes the hanging hand (1.5-1.7 cm), which no solver can avoid and still reach
    assert len(deep) <= MAX_DEEP, (method, effector, deep[:5])
    share = comfort_share(sk, poses, dofs)
    assert share >= 0.9, (method, effector, share)


def test_target_set_is_fixed_and_mixed(sk, targets):
    caps, sets = targets
    for e in EFFECTORS:
        T, reachable = sets[e]
        assert T.shape == (50, 3) and reachable.sum() == N_REACH
        again, _ = target_set(sk, e, caps)
        assert np.array_equal(T, again)
        r = ik.solve(sk, None, e, T[~reachable][0], method="dls")
        assert not r.reached


def test_capsule_test_sees_a_hand_through_the_thigh(sk, targets):
    """The overlap test itself: the hand pushed into the thigh counts, the rest pose does not."""
    caps, _ = targets
    assert worst_overlap(sk, sk.rest_pose(), "L_handJoint", caps)[0] <= DEPTH
    r = ik.solve(sk, None, "L_handJoint", [0.09, 0.8, 0.0], method="dls", natural=False)
    depth, pair = worst_overlap(sk, r.pose, "L_handJoint", caps)
    assert depth > DEPTH and "thigh" in pair


# -- chains ----------------------------------------------------------------------------------------------
def test_default_chain_stops_at_the_limb_and_extends_to_the_spine(sk):
    t = [0.3, 1.2, 0.35]
    rest = sk.rest_pose()
    joints = {}
    for extent in ("limb", "spine", "root"):
        r = ik.solve(sk, None, "L_handJoint", [0.45, 1.5, 0.45], method="dls", extent=extent)
        joints[extent] = {sk.joint_names[j] for j in sk.dof_joint[np.flatnonzero(r.pose != rest)]}
    assert joints["limb"] <= {"L_armJoint", "L_forearmJoint"}
    assert joints["spine"] - joints["limb"] and joints["spine"] <= {"L_armJoint", "L_forearmJoint",
                                                                      "chestJoint", "bellyJoint"}
    r = ik.solve(sk, None, "L_handJoint", t, method="dls", extent="spine")
    assert np.abs(feet_and_hips(sk, r.pose) - feet_and_hips(sk, rest)).max() <= 1e-3
    r = ik.solve(sk, None, "R_footJoint", [-0.1, 0.3, 0.3], method="ccd")
    assert {sk.joint_names[j] for j in sk.dof_joint[np.flatnonzero(r.pose != rest)]} <= {
        "R_thighJoint", "R_legJoint"}
    with pytest.raises(VartengError, match="extent"):
        ik.solve(sk, None, "L_handJoint", t, extent="arm")


def test_the_issue_reach_is_natural(sk, targets, capsys):
    """``varteng ik --effector L_handJoint --target 0.3,1.2,0.35 --method dls``: reached, the
    spine straight, the forearm clear of the thigh, every DOF comfortable."""
    caps, _ = targets
    assert main(["ik", "--effector", "L_handJoint", "--target", "0.3,1.2,0.35", "--method", "dls"]) == 0
    out = capsys.readouterr().out
    assert "(reached)" in out
    assert "belly" not in out and "chest" not in out and "hipJoint" not in out
    r = ik.solve(sk, None, "L_handJoint", [0.3, 1.2, 0.35], method="dls")
    assert r.reached
    assert worst_overlap(sk, r.pose, "L_handJoint", caps)[0] < 0
    assert comfort_share(sk, [r.pose], limb_dofs(sk, "L_handJoint")) == 1.0


# -- comfort, rest and pole ------------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_comfort_weights_keep_dofs_comfortable(sk, targets, method):
    """Against the plain solvers on the same targets, natural solves end more often in comfort."""
    _, sets = targets
    T, reachable = sets["L_handJoint"]
    dofs = limb_dofs(sk, "L_handJoint")
    nat = [ik.solve(sk, None, "L_handJoint", t, method=method).pose for t in T[reachable]]
    plain = [ik.solve(sk, None, "L_handJoint", t, method=method, natural=False).pose for t in T[reachable]]
    assert comfort_share(sk, nat, dofs) >= comfort_share(sk, plain, dofs)
    # DLS prefers the rest pose in the null space: the natural poses are nearer to it
    if method == "dls":
        rest = sk.angles(sk.rest_pose())[dofs]
        dist = [np.abs(sk.angles(np.array(p))[:, dofs] - rest).sum() for p in (nat, plain)]
        assert dist[0] < dist[1]


@pytest.mark.parametrize("method", ["ccd", "dls"])
def test_pole_turns_the_elbow_and_knee(sk, method):
    for eff, t, mid in (("L_handJoint", [0.35, 1.15, 0.3], "L_forearmJoint"),
                        ("R_footJoint", [-0.1, 0.35, 0.25], "R_legJoint")):
        elbow = {}
        for name, pole in (("out", [1.0, 0.0, 0.0] if eff[0] == "L" else [-1.0, 0.0, 0.0]),
                           ("in", [-1.0, 0.0, 0.0] if eff[0] == "L" else [1.0, 0.0, 0.0])):
            r = ik.solve(sk, None, eff, t, method=method, pole=pole)
            assert r.reached, (eff, name, r)
            elbow[name] = world_point(sk, r.pose, mid)  # the elbow's (knee's) pivot
        side = 1.0 if eff[0] == "L" else -1.0
        assert side * (elbow["out"][0] - elbow["in"][0]) > 0.01, (eff, elbow)
    with pytest.raises(VartengError, match="pole"):
        ik.solve(sk, None, "L_handJoint", [0.3, 1.2, 0.3], method="dls", pole=[0.0, 0.0, 0.0])


# -- bad input: reported, pose kept -----------------------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
def test_nan_and_unreachable_targets(sk, method):
    for bad in ([np.nan, 1.0, 0.3], [0.3, np.inf, 0.3]):
        with pytest.raises(VartengError, match="NaN or infinite"):
            ik.solve(sk, None, "L_handJoint", bad, method=method)
    r = ik.solve(sk, None, "L_handJoint", [3.0, 1.4, 0.0], method=method)
    assert not r.reached and r.error > 1.0 and np.isfinite(r.pose).all()
    assert ((r.pose >= 0) & (r.pose <= 1)).all()


def test_cli_reports_bad_and_unreachable_targets(capsys):
    assert main(["ik", "--effector", "L_handJoint", "--target", "nan,1,0.3"]) == 1
    assert "--target" in capsys.readouterr().err
    assert main(["ik", "--effector", "L_handJoint", "--target", "3,1.4,0", "--method", "dls"]) == 0
    assert "not reached" in capsys.readouterr().out


def test_editor_ik_keeps_the_pose_on_bad_targets_and_undo_restores_it(sk):
    from varteng.editor.commands import Editor

    e = Editor()
    e.seek(0.2)
    before = np.array(e.pose)
    with pytest.raises(VartengError):
        e.ik_drag("L_handJoint", [np.nan, 1.0, 0.3])
    assert np.array_equal(e.pose, before)
    far = e.ik_drag("L_handJoint", [3.0, 1.4, 0.0], method="dls")
    assert far > 1.0  # reported: the distance left
    e.seek(0.2)
    assert np.array_equal(e.pose, before)
    # drag, key, undo: the keys go and the pose comes back, also after playing on
    t = e.effector("L_handJoint") + np.array([0.05, 0.1, 0.1])
    assert e.ik_drag("L_handJoint", t, method="dls") <= 1e-4
    assert np.abs(np.array(e.pose) - before).max() > 0.01
    feet = feet_and_hips(sk, before)
    assert np.abs(feet_and_hips(sk, np.array(e.pose)) - feet).max() <= 1e-3
    e.key()
    e.undo()
    assert np.abs(np.array(e.pose) - before).max() <= 1e-9
    e.play()
    e.update(0.5)
    e.pause()
    e.seek(0.2)
    assert np.abs(np.array(e.pose) - before).max() <= 1e-9


@pytest.mark.parametrize("effector", ["L_handJoint", "R_footJoint"])
def test_capsule_overlaps_of_the_kernel_equal_the_numpy_reference(sk, effector):
    """The natural solve's capsule overlaps come from a numba kernel; the numpy code is the
    reference: the same overlaps, pair by pair, for random poses of the limb (many overlapping)."""
    from varteng.runtime.ik.capsules import for_chain
    from varteng.runtime.ik.chain import default_chain, get_chain, joint_id, local_point

    j = joint_id(sk, effector)
    caps = for_chain(get_chain(sk, ((j, local_point(sk, j, None)),), tuple(default_chain(sk, j))))
    assert caps.any
    rng = np.random.default_rng(3)
    p = rng.uniform(0.0, 1.0, (1000, len(caps.movable)))
    full = caps.full(p)
    ref = caps.depths_numpy(full)
    got = caps.penetration(p)
    over = np.maximum(ref, 0.0)
    np.testing.assert_allclose(got, np.einsum("bp,bp->b", over, over), rtol=1e-9, atol=1e-15)
    deep, _ = caps.depth(p)
    np.testing.assert_allclose(deep, ref.max(axis=1), rtol=0, atol=1e-12)
    assert (ref > 0).any(axis=1).sum() >= 20  # some of the poses do make parts overlap
