"""The built-in humanoid's skin (tools/make_humanoid_skin.py): a closed, outward-facing body mesh
with a thumb on each hand, a nose and eye sockets, weighted to the bones near it."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pygltflib")

import varteng  # noqa: E402
from varteng.scene import GltfMesh  # noqa: E402
from varteng.scene.skin import skin_binds, skin_vertices  # noqa: E402


@pytest.fixture(scope="module")
def skinned():
    sc = varteng.humanoid(style="skinned")
    mesh = [n for n in sc.walk() if isinstance(n, GltfMesh)]
    assert len(mesh) == 1 and mesh[0].skin == 0
    return sc, mesh[0].data


def test_same_joints_as_the_capsule_humanoid(skinned):
    sc, _ = skinned
    parts = varteng.humanoid(style="parts")
    assert sc.skeleton.joint_names == parts.skeleton.joint_names
    np.testing.assert_array_equal(sc.skeleton.forward(sc.skeleton.rest_pose()),
                                  parts.skeleton.forward(parts.skeleton.rest_pose()))
    assert not sc.skeleton.attachments  # no capsules left
    with pytest.raises(varteng.VartengError, match="style"):
        varteng.humanoid(style="robot")


def test_mesh_is_closed_and_faces_outwards(skinned):
    _, data = skinned
    p = data.pieces[0]
    t = p.indices.astype(np.int64)
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()
    v = p.positions.astype(np.float64)
    volume = np.einsum("ij,ij->i", v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
    assert 0.04 < volume < 0.12  # m³: a 1.75 m body (water weight 40-120 kg), wound outwards
    assert 5_000 < p.n_triangles < 40_000


def test_hands_have_a_thumb_and_the_head_a_nose_and_eye_sockets(skinned):
    _, data = skinned
    v = data.pieces[0].positions.astype(np.float64)
    for s in (-1, 1):
        hand = v[(np.abs(v[:, 0] - s * 0.2) < 0.05) & (v[:, 1] > 0.68) & (v[:, 1] < 0.86)]
        assert hand[:, 2].max() > 0.07  # the thumb reaches forward past the mitten (front at ~0.045)
        socket = v[(np.abs(v[:, 0] - s * 0.034) < 0.012) & (np.abs(v[:, 1] - 1.672) < 0.012) & (v[:, 2] > 0)]
        cheek = v[(np.abs(v[:, 0] - s * 0.034) < 0.012) & (np.abs(v[:, 1] - 1.625) < 0.012) & (v[:, 2] > 0)]
        assert socket[:, 2].max() < cheek[:, 2].max() - 0.005  # carved in
    face = v[(np.abs(v[:, 0]) < 0.01) & (np.abs(v[:, 1] - 1.64) < 0.02)]
    assert face[:, 2].max() > 0.115  # the nose: facing is readable
    assert abs(v[:, 1].min()) < 0.01 and 1.72 < v[:, 1].max() < 1.8


def test_weights_follow_the_bones(skinned):
    sc, data = skinned
    p = data.pieces[0]
    np.testing.assert_allclose(p.weights.sum(axis=1), 1.0, atol=1e-5)
    sk = sc.skeleton
    v = p.positions
    top = np.array(data.joint_names)[p.joints[np.arange(len(v)), np.argmax(p.weights, axis=1)]]
    probe = {"L_forearmJoint": (0.2, 1.0), "R_legJoint": (-0.09, 0.3), "headJoint": (0.0, 1.7),
             "L_handJoint": (0.2, 0.75), "chestJoint": (0.0, 1.3)}
    for name, (x, y) in probe.items():
        near = (np.abs(v[:, 0] - x) < 0.03) & (np.abs(v[:, 1] - y) < 0.02)
        assert near.any()
        assert (top[near] == name).mean() > 0.9, name
    # the skin moves with the walk and stays on the body
    p2 = varteng.Player(sc, rate=30)
    p2.play(varteng.walk_action(sc))
    p2.step(10)
    idx, bind = skin_binds(data, sk)
    rest = skin_vertices(p, idx, bind, sk.forward(sk.rest_pose()))
    np.testing.assert_allclose(rest, v, atol=1e-5)
    moved = skin_vertices(p, idx, bind, np.asarray(p2.world, dtype=np.float64))
    assert np.abs(moved - rest).max() > 0.05


def test_a_limb_skin_never_follows_another_limb(skinned):
    """The weights stay on a body region's own bones: no hip skin on a wrist, no inside of one
    thigh on the other thigh (which webbed the legs and tied a hand to the hip in the walk)."""
    sc, data = skinned
    p = data.pieces[0]
    names = np.array(data.joint_names)
    weight = {n: np.where(names[p.joints] == n, p.weights, 0.0).sum(1) for n in names}
    chain = {s: [f"{s}_thighJoint", f"{s}_legJoint", f"{s}_footJoint"] for s in "LR"}
    arm = {s: [f"{s}_armJoint", f"{s}_forearmJoint", f"{s}_handJoint"] for s in "LR"}
    for s, o in (("L", "R"), ("R", "L")):
        in_leg = sum(weight[n] for n in chain[s][1:]) > 0.5  # shin and foot skin
        assert in_leg.sum() > 500
        assert max(sum(weight[n] for n in chain[o] + arm[s] + arm[o])[in_leg]) == 0.0
        in_hand = sum(weight[n] for n in arm[s][1:]) > 0.5  # forearm and hand skin
        assert in_hand.sum() > 300
        assert max(sum(weight[n] for n in chain[s] + chain[o] + ["hipJoint", "bellyJoint"])[in_hand]) == 0.0


def test_the_walk_stretches_no_skin_edge_past_three_times(skinned):
    sc, data = skinned
    p = data.pieces[0]
    sk = sc.skeleton
    t = p.indices.astype(np.int64)
    edges = np.unique(np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1), axis=0)
    idx, bind = skin_binds(data, sk)
    rest = skin_vertices(p, idx, bind, sk.forward(sk.rest_pose()))
    length0 = np.linalg.norm(rest[edges[:, 0]] - rest[edges[:, 1]], axis=1)
    player = varteng.Player(sc, rate=30)
    player.play(varteng.walk_action(sc), root_motion="in_place")
    worst = 0.0
    for _ in range(36):  # a whole cycle at 30 Hz
        player.step(1)
        m = skin_vertices(p, idx, bind, np.asarray(player.world, dtype=np.float64))
        worst = max(worst, float((np.linalg.norm(m[edges[:, 0]] - m[edges[:, 1]], axis=1) / length0).max()))
    assert 1.1 < worst < 3.0  # 2.2 at the armpits; 5.5 when a wrist's skin was joined to the hip
