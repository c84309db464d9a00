"""Scene files: every element loads with its meaning; round trips are exact; the humanoid."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng.scene import Cylinder, Joint, Light, MeshObject, Sphere, Transform

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parent.parent


def all_scene_files() -> list[Path]:
    files = [DATA / "allkinds.xml", varteng.scene.humanoid_path()]
    files += sorted(p for p in (ROOT / "examples").rglob("*.xml") if p.read_bytes().lstrip().find(b"<scene") >= 0
                    and b"<action" not in p.read_bytes()[:400])
    return files


def test_allkinds_loads_every_element():
    sc = varteng.load_scene(DATA / "allkinds.xml")
    kinds = {n.kind for n in sc.walk()}
    assert kinds == {"transform", "joint", "meshobject", "sphere", "cylinder", "bezier",
                     "directionallight", "pointlight", "spotlight"}
    cam = sc.cameras[0]
    assert cam.position == (0, 3, 12) and cam.target == (0, 3, 0) and cam.up == (0, 1, 0)
    joints = {j.description: j for j in sc.joints()}
    assert [len(joints[n].dofs) for n in ("arm1Joint", "arm2Joint", "wristJoint")] == [1, 2, 3]
    assert joints["wristJoint"].type == "poliaxial"
    bend = joints["arm2Joint"].dofs[0]
    assert bend.rest == 0.5 and bend.comfort == (-1.0, 1.0, None) and bend.evoluta[3] == (0, 0.03, 0.02)
    side = joints["arm2Joint"].dofs[1]
    assert side.modifier.relation == "FLEX" and len(side.modifier.points) == 8
    lights = {n.description: n for n in sc.walk() if isinstance(n, Light)}
    assert lights["bulb"].enabled is False and lights["bulb"].attenuation == (1, 0.1, 0.01)
    assert lights["spot"].beam_width == 0.3 and lights["spot"].cut_off_angle == 0.6
    assert lights["sun"].color == (1, 1, 0.9, 1)


def test_matrix_is_column_major_translation_in_m30_m31_m32():
    sc = varteng.load_scene(DATA / "allkinds.xml")
    place = sc.roots[0]
    assert isinstance(place, Transform)
    m = place.matrix
    np.testing.assert_array_equal(m[:3, 3], [2.0, 0.0, -1.0])
    np.testing.assert_array_equal(m[:3, :3], np.eye(3))
    # a rotation written column-major: m01 is row 1 of column 0
    t = Transform(op="matrix", values=(0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1))
    np.testing.assert_allclose(t.matrix @ [1, 0, 0, 1], [0, 1, 0, 1])  # +90° about z


def test_transform_kinds_match_hand_computed_matrices():
    np.testing.assert_allclose(Transform(op="translation", values=(1, 2, 3)).matrix @ [0, 0, 0, 1], [1, 2, 3, 1])
    np.testing.assert_allclose(Transform(op="scale", values=(2, 3, 4)).matrix @ [1, 1, 1, 1], [2, 3, 4, 1])
    rz = Transform(op="rotation", values=(math.pi / 2,), axis="z").matrix
    np.testing.assert_allclose(rz @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-15)
    rx = Transform(op="rotation", values=(math.pi / 2,), axis="x").matrix
    np.testing.assert_allclose(rx @ [0, 1, 0, 1], [0, 0, 1, 1], atol=1e-15)
    ry = Transform(op="rotation", values=(math.pi / 2,), axis="y").matrix
    np.testing.assert_allclose(ry @ [0, 0, 1, 1], [1, 0, 0, 1], atol=1e-15)


def test_meshobjects_pick_their_object_and_colours():
    sc = varteng.load_scene(DATA / "allkinds.xml")
    meshes = {n.description: n for n in sc.walk() if isinstance(n, MeshObject)}
    assert meshes["base"].mesh.n_triangles == 12  # 6 quads
    assert meshes["arm"].mesh.n_triangles == 4
    assert meshes["tip"].mesh.n_triangles == 1  # negative indices
    assert meshes["base"].mesh.color == (0.6, 0.6, 0.65)
    assert meshes["arm"].material.rgb == (1.0, 0.0, 0.0)  # the scene's material overrides
    # the tip has no normals in the file: computed, unit length
    n = meshes["tip"].mesh.normals
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, rtol=1e-6)
    np.testing.assert_allclose(np.abs(n[:, 2]), 1.0, rtol=1e-6)


def test_attachments_hang_from_the_nearest_joint_with_fixed_transforms():
    sc = varteng.load_scene(DATA / "allkinds.xml")
    sk = sc.skeleton
    att = {a.node.description: a for a in sk.attachments}
    assert att["base"].joint == -1
    np.testing.assert_allclose(att["base"].local[:3, 3], [2, 0, -1])
    assert sk.joint_names[att["arm"].joint] == "arm1Joint"
    assert sk.joint_names[att["ball"].joint] == "wristJoint"
    np.testing.assert_allclose(att["ball"].local @ [0, 0, 0, 1], [0, 6.6, 0, 1])
    np.testing.assert_allclose(att["ball"].local[:3, :3], 2 * np.eye(3))
    assert isinstance(att["rod"].node, Cylinder) and isinstance(att["ball"].node, Sphere)


def test_round_trip_every_scene_is_exact(tmp_path):
    files = all_scene_files()
    assert len(files) >= 2
    for f in files:
        sc = varteng.load_scene(f)
        out = f.parent / f".roundtrip-{f.name}" if any(f.parent.glob("*.obj")) else tmp_path / f.name
        try:
            varteng.save_scene(sc, out)
            again = varteng.load_scene(out)
        finally:
            if out.parent != tmp_path:
                out.unlink(missing_ok=True)
        assert again == sc, f
        np.testing.assert_array_equal(again.skeleton.forward(again.skeleton.rest_pose()),
                                      sc.skeleton.forward(sc.skeleton.rest_pose()))


def test_round_trip_keeps_odd_numbers_exact(tmp_path):
    sc = varteng.load_scene(DATA / "allkinds.xml")
    j = sc.joints()[0]
    j.dofs[0].min = -0.1 - 0.2  # not representable in short decimal
    j.dofs[0].max = math.pi / 3
    varteng.save_scene(sc, tmp_path / "odd.xml")
    (tmp_path / "parts.obj").write_bytes((DATA / "parts.obj").read_bytes())
    (tmp_path / "parts.mtl").write_bytes((DATA / "parts.mtl").read_bytes())
    again = varteng.load_scene(tmp_path / "odd.xml")
    assert again.joints()[0].dofs[0].min == -0.1 - 0.2
    assert again == sc


def test_humanoid_api_and_names():
    sc = varteng.humanoid()
    sk = sc.skeleton
    assert sk.joint_names[0] == "hipJoint"
    expected = {"hipJoint": 1, "bellyJoint": 3, "chestJoint": 3, "headJoint": 3, "L_armJoint": 3, "R_armJoint": 3,
                "L_forearmJoint": 2, "R_forearmJoint": 2, "L_handJoint": 2, "R_handJoint": 2,
                "L_thighJoint": 3, "R_thighJoint": 3, "L_legJoint": 1, "R_legJoint": 1,
                "L_footJoint": 2, "R_footJoint": 2}
    for name, n in expected.items():
        j = sk.joint_index(name)
        assert int((sk.joint_dofs[j] >= 0).sum()) == n, name
    # topological order
    assert all(sk.parent[j] < j for j in range(sk.n_joints))
    par = {n: (sk.joint_names[sk.parent[i]] if sk.parent[i] >= 0 else None) for i, n in enumerate(sk.joint_names)}
    assert par["bellyJoint"] == "hipJoint" and par["chestJoint"] == "bellyJoint"
    assert par["headJoint"] == "chestJoint" and par["L_armJoint"] == "chestJoint"
    assert par["L_thighJoint"] == "hipJoint" and par["L_footJoint"] == "L_legJoint"
    # dof ids and aliases
    f = sk.dof_index("L_armJoint", "FLEX")
    assert sk.dof_index("L_armJoint", "FLEXION") == f == sk.dof_index("L_armJoint", 0)
    assert sk.dof_index("L_armJoint", "ADDUCTION") == sk.dof_index("L_armJoint", "adduct") == f + 1
    assert sk.dof_index("L_armJoint", "TWIST") == f + 2
    assert sk.dof_names[f] == "L_armJoint.FLEX"
    with pytest.raises(varteng.VartengError, match="has no DOF"):
        sk.dof_index("L_legJoint", "TWIST")
    with pytest.raises(varteng.VartengError, match="unknown joint 'tail'"):
        sk.joint_index("tail")
    z, r = sk.zero_pose(), sk.rest_pose()
    assert z.dtype == np.float64 and z.shape == (sk.n_dofs,) and r.shape == (sk.n_dofs,)
    assert np.all((0 <= r) & (r <= 1))


def _joint_points(sk, pose):
    w = sk.forward(pose)
    pts = {}
    for j, n in enumerate(sk.joint_names):
        c = sk.centre[sk.joint_dofs[j, 0]]
        pts[n] = (w[j] @ [*c, 1.0])[:3]
    return pts


def test_humanoid_rest_pose_stands_upright_facing_z():
    sk = varteng.humanoid().skeleton
    p = _joint_points(sk, sk.rest_pose())
    assert p["headJoint"][1] > p["chestJoint"][1] > p["bellyJoint"][1] > p["hipJoint"][1] > p["L_legJoint"][1]
    assert p["L_legJoint"][1] > p["L_footJoint"][1] > 0.0
    assert p["L_armJoint"][0] > 0 > p["R_armJoint"][0]  # facing +Z: the left is +X
    assert 1.6 < p["headJoint"][1] + 0.2 < 1.9  # an adult's height
    for n in ("headJoint", "chestJoint", "bellyJoint"):
        assert abs(p[n][0]) < 1e-9 and abs(p[n][2]) < 1e-9
    # rest pose: zero rotation, so every world matrix is the identity
    np.testing.assert_allclose(sk.forward(sk.rest_pose()), np.broadcast_to(np.eye(4), (sk.n_joints, 4, 4)),
                               atol=1e-12)


def test_humanoid_dof_axes_are_anatomical():
    sk = varteng.humanoid().skeleton

    def moved(joint, dof, angle, probe_joint):
        pose = sk.rest_pose()
        d = sk.dof_index(joint, dof)
        pose[d] = sk.positions(np.where(np.arange(sk.n_dofs) == d, angle, sk.angles(sk.rest_pose())))[d]
        return _joint_points(sk, pose)[probe_joint] - _joint_points(sk, sk.rest_pose())[probe_joint]

    assert moved("L_thighJoint", "FLEX", 0.5, "L_footJoint")[2] > 0.1  # thigh flexion swings the leg forward
    assert moved("L_legJoint", "FLEX", 0.5, "L_footJoint")[2] < -0.1  # knee flexion takes the foot back
    assert moved("L_armJoint", "FLEX", 0.5, "L_handJoint")[2] > 0.1  # arm flexion raises it forward
    assert moved("L_armJoint", "ADDUCT", -0.5, "L_handJoint")[0] > 0.1  # negative adduction: abduction, outward
    assert moved("R_armJoint", "ADDUCT", -0.5, "R_handJoint")[0] < -0.1
    assert moved("hipJoint", "FLEX", 0.3, "headJoint")[2] > 0.1  # hip flexion bends the body forward


def test_humanoid_loads_from_its_file_alone():
    a = varteng.load_scene(varteng.scene.humanoid_path())
    assert a == varteng.humanoid()
    assert a.skeleton is not varteng.humanoid().skeleton  # fresh copies


def test_joint_types_and_dof_counts_agree_with_the_model():
    for j in varteng.load_scene(DATA / "allkinds.xml").joints():
        assert isinstance(j, Joint)
        assert len(j.dofs) == {"uniaxial": 1, "biaxial": 2, "polyaxial": 3, "poliaxial": 3}[j.type]


def test_axis_is_normalised_and_range_without_rest_means_zero_rotation():
    sk = varteng.load_scene(DATA / "allkinds.xml").skeleton
    np.testing.assert_allclose(sk.axis[0], [0, 1, 0])
    d = sk.dof_index("arm1Joint", "FLEX")
    assert sk.rest[d] == pytest.approx(0.5)  # min -3.1416, max 3.1416, no rest: zero angle
    assert sk.angles(sk.rest)[d] == pytest.approx(0.0)


def test_missing_obj_normals_are_repaired_with_a_warning(tmp_path):
    from varteng.scene import read_obj

    (tmp_path / "t.obj").write_text("o tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.warns(UserWarning, match="'tri' has 1 triangle\\(s\\) without normals"):
        mesh = read_obj(tmp_path / "t.obj")["tri"]
    np.testing.assert_allclose(mesh.normals, [[0, 0, 1]] * 3)
