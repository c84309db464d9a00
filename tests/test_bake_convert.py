"""Baking to .npz and converting between the two action formats, through the CLI and the API."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng.runtime import JointMoverAction, KeyframeAction, load_action
from varteng.runtime.bake import bake

ROOT = Path(__file__).resolve().parent.parent
ACTIONS = ROOT / "examples" / "actions"


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "varteng", *args], capture_output=True, text=True, timeout=120
    )


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def test_bake_cli_writes_the_arrays(tmp_path):
    out = tmp_path / "wave.npz"
    r = cli(
        "bake", str(varteng.scene.humanoid_path()), str(ACTIONS / "wave.xml"), "-o", str(out), "--fps", "30"
    )
    assert r.returncode == 0, r.stderr
    z = np.load(out)
    scene = varteng.humanoid()
    act = load_action(ACTIONS / "wave.xml", scene)
    n = round(act.length / act.speed * 30) + 1
    assert z["frames"].shape == (n, scene.skeleton.n_dofs)
    np.testing.assert_array_equal(z["times"], np.arange(n) / 30)
    assert float(z["fps"]) == 30.0
    assert list(z["dof_names"]) == scene.skeleton.dof_names
    assert z["dof_names"][scene.skeleton.dof_index("L_armJoint", "TWIST")] == "L_armJoint.TWIST"


def test_baked_frames_are_the_pose_at_each_frame_time(scene):
    act = load_action(ACTIONS / "wave.xml", scene)
    b = bake(scene, act, fps=30)
    d = scene.skeleton.dof_index("R_armJoint", "ADDUCT")
    # the keys of wave.xml: R_armJoint.ADDUCT 0.85 at t=0 and 0.35 at t=0.6
    assert b.frames[0, d] == pytest.approx(0.85)
    assert b.frames[18, d] == pytest.approx(0.35)
    # the same as a player stepping at 30 Hz: frame i is tick i
    p = varteng.Player(scene, rate=30)
    p.play(act)
    for i in range(len(b.times)):
        np.testing.assert_array_equal(p.pose, b.frames[i])
        p.step(1)


def test_bake_of_a_cycle_covers_one_cycle(scene):
    walk = varteng.walk_action(scene)
    b = bake(scene, walk, fps=60)
    assert len(b.frames) == round(walk.length / walk.speed * 60)
    # the frame after the last is the first again
    p = varteng.Player(scene, rate=60)
    p.play(walk)
    p.step(len(b.frames))
    np.testing.assert_allclose(p.pose, b.frames[0], atol=1e-12)


def test_bake_is_deterministic_with_noise(scene):
    a = load_action(ACTIONS / "arm_raise.xml", scene)
    np.testing.assert_array_equal(
        bake(scene, a, fps=25, seed=3).frames, bake(scene, a, fps=25, seed=3).frames
    )


def test_bake_rejects_bad_fps(scene):
    with pytest.raises(varteng.VartengError, match="fps"):
        bake(scene, varteng.walk_action(scene), fps=0)


def test_convert_joint_mover_to_keyframe_plays_the_same(tmp_path, scene):
    out = tmp_path / "kf.xml"
    r = cli("convert", str(ACTIONS / "arm_raise.xml"), "-o", str(out))
    assert r.returncode == 0, r.stderr
    jm = load_action(ACTIONS / "arm_raise.xml", scene)
    kf = load_action(out, scene)
    assert isinstance(jm, JointMoverAction) and isinstance(kf, KeyframeAction)
    # without noise, both play the same from the rest pose (noise is dropped with a warning)
    for m in jm.movements:
        for d in m.dofs:
            d.noise = None
    a, b = bake(scene, jm, fps=50), bake(scene, kf, fps=50)
    np.testing.assert_allclose(a.frames, b.frames[: len(a.frames)], atol=1e-9)


def test_convert_unrepresentable_keyframe_is_a_clear_error(tmp_path):
    r = cli("convert", str(ACTIONS / "wave.xml"), "-o", str(tmp_path / "jm.xml"), "--to", "joint-mover")
    assert r.returncode == 1
    assert "varteng: error:" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "jm.xml").exists()
