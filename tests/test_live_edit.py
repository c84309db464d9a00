"""Live edits of a playing keyframe action: applied at the next tick boundary, recompiling only
the touched channels, leaving the pose alone where the edit is far from the current time."""

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.runtime import KeyframeAction, Settings


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def long_action(sk, kind="catmull-rom"):
    """Ten seconds of keys on three DOFs, one key a second."""
    a = KeyframeAction(name="long", settings=Settings(interpolation=kind), skeleton=sk)
    rng = np.random.default_rng(4)
    for joint in ("R_armJoint", "L_armJoint", "R_legJoint"):
        for t in range(11):
            a.add_key(joint, "FLEX", float(t), float(rng.uniform(0.1, 0.9)))
    return a


def twins(scene, action, ticks=60, rate=60):
    """Two players on copies of one action, run to ``ticks``; returns (edited player, its handle,
    reference player)."""
    p, q = varteng.Player(scene, rate=rate), varteng.Player(scene, rate=rate)
    h = p.play(action)
    q.play(action.copy())
    p.step(ticks)
    q.step(ticks)
    return p, h, q


def test_edit_far_from_now_leaves_pose_unchanged(scene):
    sk = scene.skeleton
    a = long_action(sk)
    p, h, q = twins(scene, a)
    a.add_key("R_armJoint", "FLEX", 8.5, 0.99)
    a.set_key("L_armJoint", "FLEX", 9.0, 0.05)
    a.move_key("R_legJoint", "FLEX", 7.0, 7.4)
    a.delete_key("R_legJoint", "FLEX", 9.0)
    for _ in range(30):
        p.step()
        q.step()
        np.testing.assert_array_equal(p.pose, q.pose)


def test_edit_near_now_applies_at_next_tick(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    a = long_action(sk, kind="linear")
    p, h, q = twins(scene, a, ticks=90)        # 1.5 s: between the keys at 1 s and 2 s
    before = p.pose[d]
    a.set_key("R_armJoint", "FLEX", 2.0, 0.95)
    assert p.pose[d] == before                  # nothing happens between ticks
    p.step()
    v1 = a.keys("R_armJoint", "FLEX")[1].value
    assert p.pose[d] == pytest.approx(v1 + (0.95 - v1) * (91 / 60 - 1.0))


def test_only_touched_channels_recompile(scene):
    sk = scene.skeleton
    a = long_action(sk)
    p, h, _ = twins(scene, a, ticks=5)
    n0 = h.clip.channel_compiles
    assert n0 == 3
    a.set_key("L_armJoint", "FLEX", 4.0, 0.5)
    p.step()
    assert h.clip.channel_compiles == n0 + 1
    a.set_tangents("R_armJoint", "FLEX", 3.0, in_slope=0.1)
    a.set_interpolation("tcb", "R_legJoint", "FLEX", tension=0.5)
    p.step()
    assert h.clip.channel_compiles == n0 + 3
    p.step(10)                                  # no edit: no compile
    assert h.clip.channel_compiles == n0 + 3
    a.set_interpolation("linear", "L_armJoint")  # a joint's setting: that joint's channels only
    p.step()
    assert h.clip.channel_compiles == n0 + 4


def test_each_kind_of_edit_changes_the_curve(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    t_probe = 80  # 1.33 s (not mid-segment, where the ease equals linear)

    def value_after(edit):
        a = long_action(sk, kind="linear")
        p = varteng.Player(scene, rate=60)
        p.play(a)
        p.step(t_probe - 1)
        edit(a)
        p.step()
        return p.pose[d]

    base = value_after(lambda a: None)
    edits = {
        "value": lambda a: a.set_key("R_armJoint", "FLEX", 1.0, 0.01),
        "add": lambda a: a.add_key("R_armJoint", "FLEX", 1.6, 0.99),
        "move": lambda a: a.move_key("R_armJoint", "FLEX", 2.0, 1.55),
        "delete": lambda a: a.delete_key("R_armJoint", "FLEX", 2.0),
        "interpolation": lambda a: a.set_interpolation("step", "R_armJoint", "FLEX"),
        "key interpolation": lambda a: a.set_interpolation("ease-in_ease-out", "R_armJoint", "FLEX",
                                                           time=1.0),
        "tangents": lambda a: (a.set_interpolation("hermite", "R_armJoint", "FLEX"),
                               a.set_tangents("R_armJoint", "FLEX", 1.0, out_slope=2.0)),
        "delay": lambda a: a.set_delay("R_armJoint", "FLEX", delay=0.7),
    }
    for name, e in edits.items():
        assert value_after(e) != pytest.approx(base), name


def test_speed_edit_keeps_time_continuous(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    a = KeyframeAction(skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.0)
    a.add_key("R_armJoint", "FLEX", 10.0, 1.0)
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(10)
    assert p.pose[d] == pytest.approx(0.1)
    a.set_speed(3.0)
    p.step(10)
    assert p.pose[d] == pytest.approx(0.4)
    assert h.local_time() == pytest.approx(4.0)


def test_cycle_edit(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    a = KeyframeAction(skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.0)
    a.add_key("R_armJoint", "FLEX", 1.0, 1.0)
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(5)
    a.set_cycle(True)
    p.step(10)
    assert h.playing and p.pose[d] == pytest.approx(0.5)
    a.set_cycle(False)
    p.step(10)
    assert h.finished and p.pose[d] == 1.0


def test_bad_edits_change_nothing(scene):
    sk = scene.skeleton
    a = long_action(sk)
    p, h, q = twins(scene, a, ticks=30)
    v = a.version
    snapshot = a.copy()
    bad = [
        lambda: a.add_key("R_armJoint", "FLEX", 3.0, 0.5),          # a key is already there
        lambda: a.add_key("R_armJoint", "FLEX", 3.5, 1.5),          # outside [0, 1]
        lambda: a.add_key("R_armJoint", "FLEX", float("nan"), 0.5),
        lambda: a.add_key("ghostJoint", "FLEX", 3.5, 0.5),
        lambda: a.add_key("R_legJoint", "TWIST", 3.5, 0.5),
        lambda: a.set_key("R_armJoint", "FLEX", 3.25, 0.5),         # no key there
        lambda: a.move_key("R_armJoint", "FLEX", 3.0, 4.0),         # onto another key
        lambda: a.set_interpolation("wobble", "R_armJoint"),
        lambda: a.set_delay("R_armJoint", "FLEX", delay=-1),
        lambda: a.set_speed(0),
        lambda: a.add_key("R_armJoint", "FLEX", 3.5, 0.5, spin=1),
    ]
    for f in bad:
        with pytest.raises(VartengError):
            f()
    assert a.version == v and a == snapshot
    p.step(10)
    q.step(10)
    np.testing.assert_array_equal(p.pose, q.pose)


def test_live_edit_on_crowd(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    p = varteng.Player(scene, rate=60, bodies=50)
    h = p.play(w, offset=-np.linspace(0, 1.1, 50, endpoint=False))
    p.step(10)
    w.set_key("R_thighJoint", "FLEX", 0.55, 0.6)
    p.step()
    ref = varteng.Player(scene, rate=60, bodies=50)
    ref.play(w.copy(), offset=-np.linspace(0, 1.1, 50, endpoint=False))
    ref.step(11)
    np.testing.assert_allclose(p.pose, ref.pose, atol=1e-12)
    assert h.clip.channel_compiles == len(w.channels) + 1
    assert sk.n_dofs == p.pose.shape[1]
