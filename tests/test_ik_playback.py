"""IK in playback (Pin constraints in a real Player with the built-in walk), IK keyed into keyframe
actions, and the ``varteng ik`` command."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import varteng
from varteng import VartengError, ik
from varteng.runtime import KeyframeAction, load_action


def point_of(player, joint: str, body: int | None = None) -> np.ndarray:
    sk = player.scene.skeleton
    j = sk.joint_index(joint)
    local = np.linalg.solve(sk.rest_world()[j], np.append(ik.effector_point(sk, joint), 1.0))
    W = player.world if body is None else player.world[body]
    return (W[j] @ local)[:3]


@pytest.mark.parametrize("method", ["ccd", "dls", "two-bone"])
def test_planted_foot_stays_on_its_target_through_a_walk_cycle(method):
    scene = varteng.humanoid()
    p = varteng.Player(scene, rate=60)
    walk = varteng.walk_action(scene)
    p.play(walk, root_motion="in_place")  # the pin holds a point of the standing body
    p.step(1)
    target = point_of(p, "L_footJoint")  # where the left foot is now, on the ground at heel strike
    free = []
    pin = ik.Pin("L_footJoint", target, method=method)
    p.constraints.append(pin)
    ticks = int(np.ceil(walk.length * 60)) + 1
    for _ in range(ticks):
        p.step(1)
        assert np.linalg.norm(point_of(p, "L_footJoint") - target) <= 1e-3
        assert pin.last.reached.all()
        free.append(point_of(p, "R_footJoint"))
    # the other foot still walks, and taking the pin away gives the animated pose back
    assert np.ptp(np.array(free), axis=0).max() > 0.1
    p.constraints.remove(pin)
    p.step(1)
    assert np.linalg.norm(point_of(p, "L_footJoint") - target) > 1e-3


def test_pins_on_a_crowd_with_a_target_per_body():
    scene = varteng.humanoid()
    p = varteng.Player(scene, rate=60, bodies=3)
    p.play(varteng.walk_action(scene), root_motion="in_place")
    p.step(1)
    targets = np.array([point_of(p, "R_footJoint", b) for b in range(3)]) + [[0, 0, 0], [0, 0.05, 0], [0.02, 0.1, 0.05]]
    p.constraints.append(ik.Pin("R_footJoint", targets, method="two-bone"))
    for _ in range(30):
        p.step(1)
        for b in range(3):
            assert np.linalg.norm(point_of(p, "R_footJoint", b) - targets[b]) <= 1e-3


def test_weight_fade_and_release():
    scene = varteng.humanoid()
    p, twin = varteng.Player(scene, rate=10), varteng.Player(scene, rate=10)  # the twin: no pins
    for q in (p, twin):
        q.play(varteng.walk_action(scene), root_motion="in_place")

    def step():
        p.step(1)
        twin.step(1)
        return twin.pose

    target = [0.2, 1.2, 0.35]
    half = ik.Pin("L_handJoint", target, weight=0.5, method="dls")
    p.constraints.append(half)
    anim = step()
    full = ik.solve(scene.skeleton, anim, "L_handJoint", target, "dls",
                    ["L_forearmJoint", "L_armJoint"], max_iter=20, restarts=0)
    assert full.reached
    np.testing.assert_allclose(p.pose, anim + 0.5 * (full.pose - anim), atol=1e-12)
    p.constraints.clear()

    pin = ik.Pin("L_handJoint", target, fade=1.0)
    assert [pin.current_weight(t) for t in (2.0, 2.5, 3.0, 4.0)] == [0.0, 0.5, 1.0, 1.0]
    pin.release(fade=0.5)
    assert [pin.current_weight(t) for t in (5.0, 5.25, 5.5, 9.0)] == [1.0, 0.5, 0.0, 0.0]

    pin = ik.Pin("L_handJoint", target, fade=0.5)
    p.constraints.append(pin)
    d = []
    for _ in range(8):
        step()
        d.append(np.linalg.norm(point_of(p, "L_handJoint") - target))
    assert d[0] > 0.05 and d[-1] <= 1e-3 and d[3] < d[1] < d[0]  # fading in over 5 ticks
    pin.release()
    for _ in range(6):
        anim = step()
    np.testing.assert_array_equal(p.pose, anim)  # released: the animation alone


def test_pin_rejects_bad_settings():
    with pytest.raises(VartengError, match="weight"):
        ik.Pin("L_footJoint", [0, 0, 0], weight=1.5)
    with pytest.raises(VartengError, match="fade"):
        ik.Pin("L_footJoint", [0, 0, 0], fade=-1)
    with pytest.raises(VartengError, match="x, y, z"):
        ik.Pin("L_footJoint", [0, 0])
    with pytest.raises(VartengError, match="unknown IK method"):
        ik.Pin("L_footJoint", [0, 0, 0], method="jacobian")


# -- into actions -----------------------------------------------------------------------------------
def test_key_ik_pose_writes_the_solved_dofs_and_plays_back(tmp_path):
    scene = varteng.humanoid()
    sk = scene.skeleton
    target = [0.3, 1.2, 0.35]
    r = ik.solve(sk, None, "L_handJoint", target, method="two-bone")
    act = KeyframeAction(name="reach", skeleton=sk)
    keyed = ik.key_ik_pose(act, 0.5, r, ["L_armJoint", "L_forearmJoint"])
    assert keyed == [("L_armJoint", "FLEX"), ("L_armJoint", "ADDUCT"), ("L_armJoint", "TWIST"),
                     ("L_forearmJoint", "FLEX"), ("L_forearmJoint", "ADDUCT")]
    for joint, dof in keyed:
        (k,) = act.keys(joint, dof)
        assert k.time == 0.5 and k.value == r.pose[sk.dof_index(joint, dof)]
    # a second solve at the same time changes those keys instead of adding new ones
    r2 = ik.solve(sk, None, "L_handJoint", [0.25, 1.0, 0.3], method="two-bone")
    ik.key_ik_pose(act, 0.5, r2.pose, ["L_armJoint", "L_forearmJoint"])
    assert [k.value for k in act.keys("L_armJoint", "FLEX")] == [r2.pose[sk.dof_index("L_armJoint", 0)]]
    ik.key_ik_pose(act, 0.0, sk.rest_pose(), ["L_armJoint", "L_forearmJoint"])
    ik.key_ik_pose(act, 0.5, r, ["L_armJoint", "L_forearmJoint"])
    path = tmp_path / "reach.xml"
    act.save(path)
    back = load_action(path)
    assert back == act
    # played: at 0.5 s the hand is on the target
    p = varteng.Player(scene, rate=10)
    p.play(back)
    p.step(5)
    assert np.linalg.norm(point_of(p, "L_handJoint") - target) <= 1e-4


def test_key_ik_pose_checks_everything_before_writing():
    sk = varteng.humanoid().skeleton
    act = KeyframeAction(name="a", skeleton=sk)
    ik.key_ik_pose(act, 0.0, sk.rest_pose(), ["L_armJoint"])
    before = act.copy()
    bad = sk.rest_pose()
    bad[sk.dof_index("L_forearmJoint", 0)] = 1.5  # the forearm's value is bad, the arm's fine
    with pytest.raises(VartengError, match=r"outside \[0, 1\]"):
        ik.key_ik_pose(act, 1.0, bad, ["L_armJoint", "L_forearmJoint"])
    with pytest.raises(VartengError, match="L_arm'"):
        ik.key_ik_pose(act, 1.0, sk.rest_pose(), ["L_arm"])
    with pytest.raises(VartengError, match="seconds"):
        ik.key_ik_pose(act, -1.0, sk.rest_pose(), ["L_armJoint"])
    assert act == before


# -- the command ----------------------------------------------------------------------------------
def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "varteng", "ik", *args], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("method", ["ccd", "dls", "two-bone"])
def test_cli_solves_prints_and_writes_a_one_frame_action(tmp_path, method):
    out = tmp_path / "pose.xml"
    r = run("--effector", "L_handJoint", "--target", "0.3,1.2,0.35", "--method", method, "-o", str(out))
    assert r.returncode == 0, r.stderr
    first = r.stdout.splitlines()[0]
    assert first.startswith(f"{method}: error ") and "iterations (reached)" in first
    act = load_action(out)
    assert act.numframes == 1
    scene = varteng.humanoid()
    p = varteng.Player(scene)
    p.play(act)
    p.step(1)
    assert np.linalg.norm(point_of(p, "L_handJoint") - [0.3, 1.2, 0.35]) <= 1e-4


def test_cli_unreachable_and_bad_input(data_dir):
    r = run("--effector", "L_handJoint", "--target", "3,1.2,0.35", "--chain", "L_armJoint,L_forearmJoint")
    assert r.returncode == 0 and "not reached" in r.stdout
    r = run(str(data_dir / "allkinds.xml"), "--effector", "wristJoint", "--target", "2,7,-1")
    assert r.returncode == 0 and "error" in r.stdout
    for args, msg in ((["--effector", "L_hand", "--target", "0,1,0"], "unknown joint 'L_hand'"),
                      (["--effector", "L_handJoint", "--target", "0,1"], "three numbers"),
                      (["--effector", "L_handJoint", "--target", "0,1,0", "--chain", "R_armJoint"],
                       "does not move")):
        r = run(*args)
        assert r.returncode == 1 and msg in r.stderr and "Traceback" not in r.stderr, r.stderr
