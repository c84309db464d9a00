"""``varteng plot``: the curve view of an action as a PNG with matplotlib (Agg, no display)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import varteng
from varteng.cli import main
from varteng.editor.curves import DOF_COLORS, animated_joints, joint_curves
from varteng.runtime import KeyframeAction
from varteng.runtime.keyframe import Channel, Key


def pixels(path, rgb, tol=30) -> int:
    with Image.open(path) as im:
        img = np.asarray(im.convert("RGB")).astype(np.int16)
    want = np.round(np.asarray(rgb) * 255).astype(np.int16)
    return int((np.abs(img - want).max(axis=2) <= tol).sum())


@pytest.fixture
def flex_only(tmp_path):
    """An action keying only L_armJoint.FLEX (0.2 → 0.9 → 0.4), with a delay on it."""
    sk = varteng.humanoid().skeleton
    act = KeyframeAction(name="flex", duration=2.0, skeleton=sk)
    act.channels[("L_armJoint", "FLEX")] = Channel([Key(0.0, 0.2), Key(1.0, 0.9), Key(1.5, 0.4)])
    act.set_delay("L_armJoint", "FLEX", delay=0.25)
    p = tmp_path / "flex.xml"
    act.save(p)
    return p


def test_plot_the_walk_one_panel_per_joint(tmp_path, capsys):
    out = tmp_path / "curves.png"
    assert main(["plot", "-o", str(out)]) == 0
    n = len(animated_joints(varteng.walk_action(), varteng.humanoid().skeleton))
    assert f"({n} panels)" in capsys.readouterr().out
    with Image.open(out) as img:
        assert img.size[0] > 1000 and img.size[1] > 800
    for c in DOF_COLORS:                         # the walk has FLEX, ADDUCT and TWIST curves
        assert pixels(out, c) > 500


def test_plot_one_joint_shows_only_its_keyed_dofs(flex_only, tmp_path, capsys):
    out = tmp_path / "arm.png"
    assert main(["plot", str(flex_only), "-o", str(out), "--joint", "L_armJoint"]) == 0
    assert "(1 panel)" in capsys.readouterr().out
    assert pixels(out, DOF_COLORS[0]) > 300      # FLEX
    assert pixels(out, DOF_COLORS[1]) == 0       # not keyed: not drawn
    assert pixels(out, DOF_COLORS[2]) == 0


def test_plotted_curve_is_what_the_player_plays(flex_only):
    sc = varteng.humanoid()
    act = varteng.load_action(flex_only, sc)
    (c,) = joint_curves(act, act.compile(sc.skeleton), sc.skeleton, "L_armJoint", 81)
    assert c.start == 0.25 and c.end == 2.0
    np.testing.assert_allclose(c.keys, [[0.0, 0.2], [1.0, 0.9], [1.5, 0.4]])
    p = varteng.Player(sc, rate=40)
    p.play(act)
    d = sc.skeleton.dof_index("L_armJoint", "FLEX")
    for k in range(1, 81):          # tick k is at k / 40 s: the k-th sample of the curve
        p.step(1)
        assert abs(p.time - c.times[k]) < 1e-12
        assert p.pose[d] == pytest.approx(c.values[k], abs=1e-12)
    assert c.values[8] == pytest.approx(0.2)          # held through the delay (0.25 s)


def test_plot_errors(flex_only, tmp_path, capsys):
    assert main(["plot", str(flex_only), "-o", str(tmp_path / "x.png"), "--joint", "tailJoint"]) == 1
    assert "tailJoint" in capsys.readouterr().err
    assert main(["plot", "-o", str(tmp_path / "x.svg")]) == 1
    bad = tmp_path / "bad.xml"
    bad.write_text("<action action_name='x' speed='1' cycle='no' numframes='1'>\n<frame time='0'>\n</action>\n")
    assert main(["plot", str(bad), "-o", str(tmp_path / "y.png")]) == 1
    err = capsys.readouterr().err
    assert "bad.xml" in err and "Traceback" not in err
    assert main(["plot", "-o", str(tmp_path / "missing" / "z.png")]) == 1
    assert "cannot write" in capsys.readouterr().err
