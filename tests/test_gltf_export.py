"""glTF export judged by real outside clients: the Khronos validator (npm gltf-validator) and
three.js's GLTFLoader + AnimationMixer, both run by Node on the scripts in web/."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pygltflib")

import gltf_synth as gs  # noqa: E402

import varteng  # noqa: E402
from varteng.errors import VartengError  # noqa: E402
from varteng.interop.gltf import export  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
WEB = ROOT / "web"
NODE = shutil.which("node")
needs_node = pytest.mark.skipif(NODE is None or not (WEB / "node_modules" / "three").is_dir(),
                                reason="needs node and `npm ci` in web/ (make venv does it)")


def _node(script: str, *args) -> dict:
    r = subprocess.run([NODE, str(WEB / script), *map(str, args)], capture_output=True, text=True, timeout=120,
                       check=False)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _validate(path: Path) -> None:
    rep = _node("validate.mjs", path)
    assert (rep["errors"], rep["warnings"]) == (0, 0), rep["messages"]


def _varteng_positions(scene, action, fps, ticks):
    p = varteng.Player(scene, rate=fps)
    p.play(action)
    out = {}
    for k in ticks:
        if k > p.tick:
            p.step(k - p.tick)
        out[k] = np.asarray(p.joint_positions(), dtype=np.float64)
    p.close()
    return out


def _three_matches(path: Path, scene, action, fps: float, ticks: list[int], tol: float = 1e-4) -> None:
    got = _node("joints.mjs", path, 0, *[k / fps for k in ticks])
    sk = scene.skeleton
    want = _varteng_positions(scene, action, fps, ticks)
    names = got["names"]
    idx = [(i, sk.joint_index(n)) for i, n in enumerate(names) if sk.has_joint(n)]
    assert len(idx) == sk.n_joints  # every joint is a node of the same name
    for row, k in enumerate(ticks):
        three = np.array(got["positions"][row])
        err = max(float(np.abs(three[i] - want[k][j]).max()) for i, j in idx)
        assert err < tol, f"tick {k}: three.js is {err} m from varteng"


@pytest.fixture(scope="module")
def humanoid_walk(tmp_path_factory):
    sc = varteng.humanoid()
    act = varteng.walk_action(sc)
    path = tmp_path_factory.mktemp("hw") / "walk.glb"
    info = export(sc, [act], path, fps=30)
    assert info["animations"] == 1
    return path, sc, act


@needs_node
def test_humanoid_walk_passes_the_validator(humanoid_walk):
    _validate(humanoid_walk[0])


@needs_node
def test_humanoid_walk_plays_in_threejs_with_varteng_joint_positions(humanoid_walk):
    path, sc, act = humanoid_walk
    _three_matches(path, sc, act, 30, list(range(0, 30, 3)))  # 10 sampled times


@needs_node
def test_robot_arm_exports_valid_and_equal(tmp_path):
    sc = varteng.load_scene(ROOT / "examples" / "robot" / "robot.xml")
    act = varteng.load_action(ROOT / "examples" / "robot" / "reach.xml", sc)
    path = tmp_path / "robot.glb"
    export(sc, [act], path, fps=24)
    _validate(path)
    n = int(act.length / act.speed * 24)
    # ten times before the end (three.js wraps a repeating clip there)
    _three_matches(path, sc, act, 24, [int(k) for k in np.linspace(0, n - 1, 10)])


@needs_node
def test_evoluta_moves_the_joint_node(tmp_path):
    """A knee whose rotation centre moves (evoluta) gets a translation channel, and three.js puts
    the joint node where varteng puts the pivot at every sample."""
    sc = varteng.humanoid()
    knees = [d for j in sc.joints() for d in j.dofs if d.evoluta is not None]
    assert knees, "the built-in humanoid has moving knee centres"
    act = varteng.walk_action(sc)
    path = tmp_path / "walk.glb"
    export(sc, [act], path, fps=20)
    doc = json.loads(_glb_json(path))
    moved = {doc["nodes"][c["target"]["node"]]["name"] for c in doc["animations"][0]["channels"]
             if c["target"]["path"] == "translation"}
    assert len(moved) >= 2
    _three_matches(path, sc, act, 20, list(range(0, 20, 2)))


def _glb_json(path: Path) -> bytes:
    data = path.read_bytes()
    n = int.from_bytes(data[12:16], "little")
    return data[20:20 + n]


@pytest.fixture(scope="module")
def biped(tmp_path_factory):
    path = gs.biped(tmp_path_factory.mktemp("bp") / "biped.glb")
    sc = varteng.load_scene(path)
    return path, sc, varteng.load_action(path, sc)


@needs_node
def test_imported_character_exports_valid_and_plays_the_same(biped, tmp_path):
    path, sc, act = biped
    out = tmp_path / "again.glb"
    export(sc, [act], out, fps=32)
    _validate(out)
    _three_matches(out, sc, act, 32, list(range(0, 60, 6)))


def test_round_trip_gives_the_same_poses(biped, tmp_path):
    path, sc, act = biped
    out = tmp_path / "again.glb"
    export(sc, [act], out, fps=32)
    sc2 = varteng.load_scene(out)
    act2 = varteng.load_action(out, sc2)
    ticks = list(range(0, 64))
    a = _varteng_positions(sc, act, 32, ticks)
    b = _varteng_positions(sc2, act2, 32, ticks)
    order = [sc2.skeleton.joint_index(n) for n in sc.skeleton.joint_names]
    err = max(float(np.abs(a[k] - b[k][order]).max()) for k in ticks)
    assert err < 1e-5
    # and the skin survives: same triangles, weights, bind-pose vertices
    from varteng.scene import GltfMesh

    m1 = [n.data for n in sc.walk() if isinstance(n, GltfMesh)][0]
    m2 = [n.data for n in sc2.walk() if isinstance(n, GltfMesh)][0]
    np.testing.assert_allclose(m2.pieces[0].positions, m1.pieces[0].positions, atol=1e-6)
    np.testing.assert_array_equal(m2.pieces[0].indices, m1.pieces[0].indices)


def test_parts_and_skinned_modes(tmp_path):
    sc = varteng.humanoid()
    parts = json.loads(_glb_json(_export(sc, tmp_path / "p.glb", "parts")))
    skinned = json.loads(_glb_json(_export(sc, tmp_path / "s.glb", "skinned")))
    assert "skins" not in parts and len(parts["meshes"]) > 1
    assert len(skinned["skins"]) == 1 and len(skinned["skins"][0]["joints"]) == sc.skeleton.n_joints
    with pytest.raises(VartengError, match="fps"):
        export(sc, [], tmp_path / "x.glb", fps=0)


def _export(sc, path, mode):
    export(sc, [varteng.walk_action(sc)], path, mode=mode)
    return path


def test_cli_export_and_convert(tmp_path, biped):
    from varteng.cli import main

    assert main(["export", "-o", str(tmp_path / "h.glb"), "--fps", "25"]) == 0
    assert (tmp_path / "h.glb").stat().st_size > 1000
    path, sc, act = biped
    assert main(["convert", str(path), "-o", str(tmp_path / "walk.xml")]) == 0
    back = varteng.load_action(tmp_path / "walk.xml", sc)
    assert set(back.channels) == set(act.channels)
    assert main(["export", str(path), "-o", str(tmp_path / "b.txt")]) == 1
