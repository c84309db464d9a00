"""glTF import: synthetic rigs written with pygltflib, compared with an independent numpy
evaluation of the same file (tests/gltf_synth.py)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

pytest.importorskip("pygltflib")

import gltf_synth as gs  # noqa: E402

import varteng  # noqa: E402
from varteng.scene import GltfMesh, save_scene  # noqa: E402
from varteng.scene.skin import skin_binds, skin_vertices  # noqa: E402


def _positions_at(scene, action, rate, ticks):
    """Joint positions (len, J, 3) at ``tick / rate`` for each tick: the action's DOF curves
    through forward kinematics under its root channel (``world = R(t) @ fk``, the Root contract)."""
    from varteng.runtime.root import RootTrack

    sk = scene.skeleton
    t = np.array(list(ticks), dtype=np.float64) / rate
    clip = action.compile(sk)
    vals, _ = clip.sample(t)
    pose = np.tile(sk.rest_pose(), (len(t), 1))
    pose[:, clip.dofs] = vals
    world = sk.forward(pose)
    if action.root:
        world = RootTrack(action.root, action.length).matrices(clip.local_time(t))[:, None] @ world
    return sk.joint_positions(world)


def _ref_positions(ref, names, anim, times):
    return np.array([[ref.world(ref.index(n), anim, t)[:3, 3] for n in names] for t in times])


def test_arm_rest_and_structure(tmp_path):
    path = gs.arm(tmp_path / "arm.glb")
    sc = varteng.load_scene(path)
    sk = sc.skeleton
    assert sk.joint_names == ["shoulder", "elbow"]  # the animated nodes; 'hand' is a fixed transform
    for j in sc.joints():
        assert j.type == "poliaxial" and len(j.dofs) == 3
        assert sorted(tuple(d.axis) for d in j.dofs) == [(0, 0, 1), (0, 1, 0), (1, 0, 0)]
        assert all(d.min == -math.pi and d.max == math.pi for d in j.dofs)
    ref = gs.Reference(path)
    pos = sk.joint_positions(sk.forward(sk.rest_pose()))
    want = _ref_positions(ref, sk.joint_names, None, [0.0])[0]
    np.testing.assert_allclose(pos, want, atol=1e-12)


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_arm_animation_matches_the_file(tmp_path, suffix):
    path = gs.arm(tmp_path / f"arm{suffix}")
    sc = varteng.load_scene(path)
    act = varteng.load_action(path, sc, animation="swing")
    assert act.length == pytest.approx(2.0)
    ref = gs.Reference(path)
    rate = 40  # keys every 0.5 s are ticks 0, 20, 40, 60; the ticks between are between keys
    ticks = list(range(0, 80))
    got = _positions_at(sc, act, rate, ticks)
    want = _ref_positions(ref, sc.skeleton.joint_names, 0, [k / rate for k in ticks])
    at_keys = [k for k in ticks if k % 20 == 0]
    np.testing.assert_allclose(got[at_keys], want[at_keys], atol=1e-5)
    assert np.abs(got - want).max() < 1e-3


@pytest.fixture(scope="module")
def biped(tmp_path_factory):
    path = gs.biped(tmp_path_factory.mktemp("biped") / "biped.glb")
    sc = varteng.load_scene(path)
    return path, sc, varteng.load_action(path, sc, animation=0)


def test_biped_cubic_spline_positions(biped):
    path, sc, act = biped
    assert act.root, "the hips' translation becomes the root channel"
    interp = {k.interpolation for ch in act.channels.values() for k in ch.keys}
    assert interp == {"hermite"}
    ref = gs.Reference(path)
    rate = 32  # keys every 0.25 s: every 8th tick
    ticks = list(range(0, 64))
    got = _positions_at(sc, act, rate, ticks)
    want = _ref_positions(ref, sc.skeleton.joint_names, 0, [k / rate for k in ticks])
    keys = ticks[::8]
    np.testing.assert_allclose(got[keys], want[keys], atol=1e-5)
    assert np.abs(got - want).max() < 1e-3


def test_player_joint_positions_are_the_files_world_positions(biped):
    """Player.joint_positions() (root channel applied) is where the glTF's own node hierarchy
    puts each skin joint, parents above the skeleton included."""
    path, sc, act = biped
    ref = gs.Reference(path)
    p = varteng.Player(sc, rate=32)
    p.play(act)
    for k in (0, 8, 20, 40):
        p.step(k - p.tick) if k > p.tick else None
        want = _ref_positions(ref, sc.skeleton.joint_names, 0, [k / 32])[0]
        tol = 1e-5 if k % 8 == 0 else 1e-3
        np.testing.assert_allclose(p.joint_positions(), want, atol=tol)


def test_biped_rest_pose_and_parents_above_the_skeleton(biped):
    path, sc, _ = biped
    sk = sc.skeleton
    assert sk.n_joints == 20
    ref = gs.Reference(path)
    pos = sk.joint_positions(sk.forward(sk.rest_pose()))
    # the Armature node above the hips (turned, scaled by 0.5) is part of the world frame
    np.testing.assert_allclose(pos, _ref_positions(ref, sk.joint_names, None, [0.0])[0], atol=1e-12)


def test_skinned_vertices_match_numpy_lbs(biped):
    path, sc, act = biped
    skins = [n for n in sc.walk() if isinstance(n, GltfMesh) and n.skin is not None]
    assert len(skins) == 1
    data = skins[0].data
    sk = sc.skeleton
    idx, bind = skin_binds(data, sk)
    ref = gs.Reference(path)
    body = ref.index("body")
    np.testing.assert_allclose(skin_vertices(data.pieces[0], idx, bind, sk.forward(sk.rest_pose())),
                               ref.skinned(body), atol=1e-5)
    from varteng.runtime.root import RootTrack

    clip = act.compile(sk)
    track = RootTrack(act.root, act.length)
    for k in (8, 16, 19):  # two keys and a time between keys
        vals, _ = clip.sample(np.array([k / 32]))
        pose = sk.rest_pose()
        pose[clip.dofs] = vals[0]
        world = track.matrices(np.array([k / 32]))[0] @ sk.forward(pose)
        got = skin_vertices(data.pieces[0], idx, bind, world)
        tol = 1e-5 if k % 8 == 0 else 1e-3
        np.testing.assert_allclose(got, ref.skinned(body, 0, k / 32), atol=tol)
    assert data.pieces[0].color[:3] == pytest.approx((0.8, 0.4, 0.3))


def test_euler_order_avoids_gimbal_lock_and_curves_unwrap(tmp_path):
    """A joint turning 90 deg about Y then spinning about X: XYZ would lock (Y in the middle);
    the chosen order keeps the middle angle away from 90 deg; a 300 deg spin stays continuous."""
    b = gs.Builder()
    tip = b.node("tip", t=(0, 0.5, 0))
    j = b.node("j", t=(0, 1, 0), children=[tip])
    spin = b.node("spin", t=(1, 0, 0))
    b.doc.scenes = [gs.pg.Scene(nodes=[j, spin])]
    b.doc.scene = 0
    times = np.linspace(0, 1, 11)
    q = np.array([gs.quat_mul(gs.axis_angle((0, 1, 0), np.pi / 2), gs.axis_angle((1, 0, 0), 0.5 * t))
                  for t in times])
    qs = np.array([gs.axis_angle((0, 0, 1), math.radians(300) * t) for t in times])
    b.animation("a", [(j, "rotation", times, q, "LINEAR"), (spin, "rotation", times, qs, "LINEAR")])
    path = b.save(tmp_path / "lock.glb")
    sc = varteng.load_scene(path)
    order = "".join("XYZ"[int(np.argmax(np.abs(d.axis)))] for d in sc.skeleton.joint_of("j").dofs)
    assert order[1] != "Y"
    sp = sc.skeleton.joint_of("spin")
    assert sp.dofs[0].max > math.radians(300)  # the range widened to hold the spin
    act = varteng.load_action(path, sc)
    for ch in act.channels.values():
        v = np.array([k.value for k in ch.keys])
        assert np.abs(np.diff(v)).max() < 0.25  # no ±180° flip (a flip is 0.5 in normalised units)
    ref = gs.Reference(path)
    got = _positions_at(sc, act, 20, range(20))
    want = _ref_positions(ref, sc.skeleton.joint_names, 0, [k / 20 for k in range(20)])
    assert np.abs(got - want).max() < 1e-3


def test_names_missing_and_duplicate(tmp_path):
    b = gs.Builder()
    c = b.node(None, t=(0, 0.3, 0))
    bb = b.node("bone", t=(0, 0.3, 0), children=[c])
    a = b.node("bone", t=(0, 1, 0), children=[bb])
    b.doc.scenes = [gs.pg.Scene(nodes=[a])]
    times = np.array([0.0, 1.0])
    qs = np.array([[0, 0, 0, 1], gs.axis_angle((1, 0, 0), 0.4)])
    b.animation("a", [(n, "rotation", times, qs, "LINEAR") for n in (a, bb, c)])
    sc = varteng.load_scene(b.save(tmp_path / "names.glb"))
    # names are given in node index order: node 1 keeps "bone", node 2 (the root) becomes "bone_2"
    assert sc.skeleton.joint_names == ["bone_2", "bone", "node0"]


def test_saved_scene_references_the_glb_and_loads_identically(biped, tmp_path):
    path, sc, act = biped
    import shutil

    glb = tmp_path / "biped.glb"
    shutil.copy(path, glb)
    sc = varteng.load_scene(glb)
    out = tmp_path / "biped.xml"
    save_scene(sc, out)
    text = out.read_text()
    assert '<gltfmesh description="body" filename="biped.glb" mesh="0" skin="0"/>' in text
    again = varteng.load_scene(out)
    assert again == sc
    sk, sk2 = sc.skeleton, again.skeleton
    pose = np.random.default_rng(3).uniform(0.3, 0.7, sk.n_dofs)
    np.testing.assert_array_equal(sk.forward(pose), sk2.forward(pose))
    m1 = [n for n in sc.walk() if isinstance(n, GltfMesh)][0].data
    m2 = [n for n in again.walk() if isinstance(n, GltfMesh)][0].data
    np.testing.assert_array_equal(m1.pieces[0].positions, m2.pieces[0].positions)
    np.testing.assert_array_equal(m1.bind, m2.bind)
    # the action of the .glb plays on the scene read back from XML
    act2 = varteng.load_action(glb, again)
    assert act2 == varteng.load_action(glb, sc)


def test_weights_and_quaternions_normalised_with_one_warning(tmp_path):
    b = gs.Builder()
    j1 = b.node("a", t=(0, 1, 0), r=(0, 0, 0, 1.02))
    pos = b.accessor(np.array([[0, 1, 0], [0, 1.1, 0], [0.1, 1, 0]], float), "VEC3", minmax=True)
    jt = b.accessor(np.zeros((3, 4)), "VEC4", gs.pg.UNSIGNED_SHORT)
    wt = b.accessor(np.array([[0.5, 0, 0, 0], [2, 0, 0, 0], [0, 0, 0, 0]], float), "VEC4")
    b.doc.meshes = [gs.pg.Mesh(primitives=[gs.pg.Primitive(attributes=gs.pg.Attributes(
        POSITION=pos, JOINTS_0=jt, WEIGHTS_0=wt))])]
    b.doc.skins = [gs.pg.Skin(joints=[j1])]
    m = b.node("m", mesh=0, skin=0)
    b.doc.scenes = [gs.pg.Scene(nodes=[j1, m])]
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        sc = varteng.load_scene(b.save(tmp_path / "w.glb"))
    msgs = [str(x.message) for x in w]
    assert sum("do not sum to 1" in s for s in msgs) == 1 and sum("non-unit quaternions" in s for s in msgs) == 1
    data = [n for n in sc.walk() if isinstance(n, GltfMesh)][0].data
    np.testing.assert_allclose(data.pieces[0].weights.sum(axis=1), 1.0, atol=1e-6)


def test_rotation_helpers_agree_with_their_matrix_forms():
    """The batched helpers the importer's curve check runs on: Euler angles → quaternions for
    joints of mixed orders in one call (against the matrix product), the quaternion angle
    ``2 acos |q0 . q1|`` (against the matrix angle), and the unwrap of runs in one pass (against
    ``np.unwrap`` of each run)."""
    from varteng.interop.gltf.importer import unwrap_runs
    from varteng.interop.gltf.rotations import (
        ORDERS,
        angle_between,
        euler_to_matrix,
        euler_to_quat,
        matrix_to_quat,
        order_axes,
        quat_to_matrix,
    )

    rng = np.random.default_rng(5)
    e = rng.uniform(-3.5, 3.5, (6, 50, 3))
    q = euler_to_quat(e, order_axes(ORDERS)[:, None, :])
    for g, o in enumerate(ORDERS):
        np.testing.assert_allclose(quat_to_matrix(q[g]), euler_to_matrix(e[g], o), atol=1e-12)
        ref = matrix_to_quat(euler_to_matrix(e[g], o))
        np.testing.assert_allclose(np.abs(np.sum(q[g] * ref, axis=-1)), 1.0, atol=1e-12)
    q2 = euler_to_quat(e + rng.normal(scale=1e-3, size=e.shape), order_axes(ORDERS)[:, None, :])
    angle = 2 * np.arccos(np.minimum(np.abs(np.sum(q * q2, axis=-1)), 1.0))
    np.testing.assert_allclose(angle, angle_between(quat_to_matrix(q), quat_to_matrix(q2)), atol=1e-7)
    runs = np.array([7, 1, 30, 12])
    x = np.cumsum(rng.uniform(-2.0, 2.0, (runs.sum(), 3)), axis=0)
    wrapped = np.angle(np.exp(1j * x))
    starts = np.cumsum(runs) - runs
    want = np.concatenate([np.unwrap(wrapped[s:s + n], axis=0) for s, n in zip(starts, runs, strict=True)])
    np.testing.assert_allclose(unwrap_runs(wrapped, runs), want, atol=1e-12)


@pytest.mark.parametrize("rig", ["biped", "spin"])
def test_curve_check_kernel_equals_numpy(tmp_path, rig):
    """The numba kernel of the curve check (LINEAR rotations) gives the numpy reference's errors
    and so the same keys: a 20-joint biped, and joints turning far (a 300° spin, a 90° tilt)."""
    from varteng.interop.gltf.animation import RotationBatch, joint_orders, rotation_keys, segment_errors
    from varteng.interop.gltf.rig import load_rig

    if rig == "biped":
        path = gs.biped(tmp_path / "b.glb", interp="LINEAR", keys=13)
    else:
        b = gs.Builder()
        j = b.node("j", t=(0, 1, 0), children=[b.node("tip", t=(0, 0.5, 0))])
        spin = b.node("spin", t=(1, 0, 0))
        b.doc.scenes = [gs.pg.Scene(nodes=[j, spin])]
        b.doc.scene = 0
        times = np.linspace(0, 1, 11)
        q = np.array([gs.quat_mul(gs.axis_angle((0, 1, 0), np.pi / 2 * t), gs.axis_angle((1, 0, 0), 2.0 * t))
                      for t in times])
        tilted = np.array([1.0, 1.0, 0.2]) / np.linalg.norm([1.0, 1.0, 0.2])
        qs = np.array([gs.axis_angle(tilted, math.radians(300) * t) for t in times])
        b.animation("a", [(j, "rotation", times, q, "LINEAR"), (spin, "rotation", times, qs, "LINEAR")])
        path = b.save(tmp_path / "spin.glb")
    sc = varteng.load_scene(path)
    r = load_rig(path)
    anim = r.animation(0)
    nodes = list(anim.rotation)
    batch = RotationBatch([anim.rotation[n] for n in nodes], np.array([r.nodes[n].r for n in nodes]),
                          joint_orders(sc, [r.name_of(n) for n in nodes]))
    t = batch.times.copy()
    e = batch.angles(None)
    seg = np.arange(len(t) - 1)
    want = segment_errors(batch, t, e, None, None, "linear", seg, jit=False)
    got = segment_errors(batch, t, e, None, None, "linear", seg, jit=True)
    assert want.max() > 1e-3  # the curves do stray: the check has work to do
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-7)  # atol: the angle of |cos| ~ 1
    k_np, k_jit = rotation_keys(batch, "linear", jit=False), rotation_keys(batch, "linear", jit=True)
    np.testing.assert_array_equal(k_jit[0], k_np[0])
    np.testing.assert_array_equal(k_jit[1], k_np[1])
