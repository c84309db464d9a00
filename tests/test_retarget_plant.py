"""Foot-contact preservation in retargeting (``plant_feet``): a capture whose feet stand still
during stance, on legs of other proportions than the humanoid's (short thighs, long shins), slides
the humanoid's feet by more than a centimetre when retargeted plainly; planted, the retargeted
action as the engine plays it keeps each foot's contact point within 5 mm during every stance of
the capture, and only the legs change."""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.cli import main
from varteng.interop import bvh, curves, synth
from varteng.interop.retarget import retarget_report
from varteng.runtime.contacts import Extractor, Feet

FPS = 60.0


def planted_capture(path, seconds=3.3, thigh=0.30, shin=0.56):
    """The humanoid's walk as a CMU-style BVH (:mod:`varteng.interop.synth`) on legs of ``thigh``
    and ``shin`` metres, its hips moved so that the stance foot does not (the path extracted from
    the feet of the in-place motion, as the built-in walk's root is)."""
    b = synth.cmu_walk(seconds, FPS)
    names = [j.name for j in b.joints]
    for side in ("Left", "Right"):
        b.joints[names.index(f"{side}Leg")].offset = np.array([0.0, -thigh, 0.0]) / synth.CMU_UNIT
        b.joints[names.index(f"{side}Foot")].offset = np.array([0.0, -shin, 0.0]) / synth.CMU_UNIT
    b.motion[:, 0:3] = 0.0
    bvh.write_bvh(path, b)
    bvh.forget()
    sc = varteng.load_scene(path, scale=synth.CMU_UNIT)
    sk = sc.skeleton
    act = varteng.load_action(path, sc, scale=synth.CMU_UNIT)
    d = curves.sample(act, sk, curves.key_times(act))
    ex = Extractor(sk, Feet(sk, ["LeftFoot", "RightFoot"]), softness=0.005)
    pts = ex.feet.points_in(sk.forward(d.pose))
    step, lift = ex.step(pts[:-1], pts[1:])
    b.motion[:, 0] = np.concatenate([[0.0], np.cumsum(step[:, 0])]) / synth.CMU_UNIT
    b.motion[:, 1] = np.concatenate([[-pts[0, ..., 1].min()], lift]) / synth.CMU_UNIT
    b.motion[:, 2] = np.concatenate([[0.0], np.cumsum(step[:, 1])]) / synth.CMU_UNIT
    bvh.write_bvh(path, b)
    bvh.forget()


def slides(scene, act, times, stance):
    """Per foot, the largest horizontal slide within one stance of the contact point (the lower of
    heel and toe, followed frame to frame as the same point), ``act`` played through its clip."""
    sk = scene.skeleton
    pose = np.broadcast_to(sk.rest_pose(), (times.size, sk.n_dofs)).copy()
    clip = act.compile(sk)
    pose[:, clip.dofs] = clip.sample(times)[0]
    world = curves.root_matrices(act, times)[:, None] @ sk.forward(pose)
    pts = Feet(sk).points_in(world)  # (N, F, 2, 3)
    out = []
    for f in range(stance.shape[1]):
        worst, slip = 0.0, None
        for i in range(times.size):
            if not stance[i, f]:
                slip = None
                continue
            if slip is None:
                slip = np.zeros(2)
            else:
                k = int(np.argmin(pts[i, f, :, 1]))
                slip += (pts[i, f, k] - pts[i - 1, f, k])[[0, 2]]
            worst = max(worst, float(np.hypot(*slip)))
        out.append(worst)
    return np.array(out)


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    path = tmp_path_factory.mktemp("plant") / "walk.bvh"
    planted_capture(path)
    sc = varteng.load_scene(path, scale=synth.CMU_UNIT)
    return path, sc, varteng.load_action(path, sc, scale=synth.CMU_UNIT)


def test_planted_feet_do_not_slide_during_the_captures_stance(capture):
    path, sc, act = capture
    hum = varteng.humanoid()
    plain = retarget_report(sc, act, hum)
    res = retarget_report(sc, act, hum, plant_feet=True)
    pl = res.planting
    assert plain.planting is None and pl is not None and pl.feet == ["L_footJoint", "R_footJoint"]
    stance = pl.stance
    duty = stance.mean(axis=0)
    assert ((duty > 0.25) & (duty < 0.75)).all()  # each foot stands a good part of the walk, not all of it
    times = res.dense.times
    # the capture's own feet stand still then (the source is planted by construction)
    src = Feet(sc.skeleton, ["LeftFoot", "RightFoot"])
    d = curves.sample(act, sc.skeleton, times)
    from varteng.interop.plant import stance_slide

    assert stance_slide(src, d.root[:, None] @ sc.skeleton.forward(d.pose), stance).max() < 0.005
    before = slides(hum, plain.action, times, stance)
    after = slides(hum, res.action, times, stance)
    assert before.min() > 0.01  # the other proportions make the plain retarget slide
    assert after.max() <= 0.005  # planted: within the reduction's tolerance
    assert np.allclose(pl.slide_before, before, atol=0.006) and (pl.slide_after <= 0.001).all()
    # only the legs moved: every other DOF of the dense fit is the plain one's
    sk = hum.skeleton
    legs = {sk.dof_index(j, d) for j in ("L_thighJoint", "R_thighJoint") for d in ("FLEX", "ADDUCT")}
    legs |= {sk.dof_index(j, "FLEX") for j in ("L_legJoint", "R_legJoint")}
    other = [c for c in range(sk.n_dofs) if c not in legs]
    assert np.array_equal(res.dense.pose[:, other], plain.dense.pose[:, other])
    assert np.array_equal(res.dense.root, plain.dense.root)


def test_cli_plant_feet(capture, tmp_path, capsys):
    path, _, _ = capture
    out = tmp_path / "planted.xml"
    assert main(["retarget", str(path), "--scale", str(synth.CMU_UNIT), "--plant-feet", "-o", str(out)]) == 0
    assert "planted feet: largest slide per stance L_footJoint" in capsys.readouterr().out
    assert varteng.load_action(out, varteng.humanoid()).channels


def test_plant_feet_needs_mapped_feet(capture):
    _, sc, act = capture
    hum = varteng.humanoid()
    jm = {"Hips": "hipJoint", "LeftUpLeg": "L_thighJoint", "RightUpLeg": "R_thighJoint"}
    with pytest.raises(VartengError, match="no source joint drives the target's foot"):
        retarget_report(sc, act, hum, jm, plant_feet=True)


def test_a_capture_standing_on_its_floor_puts_the_humanoid_on_its_soles(tmp_path):
    """The capture's soles touch its floor in every frame; the humanoid's soles lie 4.5 cm below
    its feet's end points and the capture's 8 mm below its toes, so placing the root by hip height
    alone (to the lowest joints and end points) sank the humanoid's soles ~4 cm into the floor.
    With the retarget's lift they stand on it, within what the two feet's other shapes give."""
    path = tmp_path / "walk.bvh"
    planted_capture(path, thigh=0.42, shin=0.42)  # the humanoid's own leg lengths
    sc = varteng.load_scene(path, scale=synth.CMU_UNIT)
    act = varteng.load_action(path, sc, scale=synth.CMU_UNIT)
    hum = varteng.humanoid()
    res = retarget_report(sc, act, hum, tolerance=None)
    times = res.dense.times
    d = curves.sample(act, sc.skeleton, times)
    src = Feet(sc.skeleton, ["LeftFoot", "RightFoot"]).points_in(d.root[:, None] @ sc.skeleton.forward(d.pose))
    assert np.abs(src[..., 1].min(axis=(1, 2))).max() < 1e-6  # the capture on its floor, frame by frame
    t = curves.sample(res.action, hum.skeleton, times)
    low = Feet(hum.skeleton).points_in(t.root[:, None] @ hum.skeleton.forward(t.pose))[..., 1].min(axis=(1, 2))
    assert abs(low.mean()) < 0.015 and low.min() > -0.03 and low.max() < 0.01, (low.mean(), low.min(), low.max())
