"""Feet: the walk's root channel, extracted root motion, foot contacts and planted feet."""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng.errors import VartengError
from varteng.runtime import contacts as ct
from varteng.runtime import root as rt
from varteng.runtime.ik import footlock as fl


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def run(player, ticks):
    """(sole points (ticks, bodies, F, 2, 3) in world space, down (ticks, bodies, F), roots)."""
    c = player.contacts
    pts, down, roots = [], [], []
    for _ in range(ticks):
        player.step()
        w = player.world.reshape(-1, *player.world.shape[-3:])
        pts.append(c.feet.points_in(w))
        down.append(c.down.copy())
        roots.append(player.root_matrices().copy())
    return np.array(pts), np.array(down), np.array(roots)


def slides(P, D, body=0):
    """Per stance of each foot of ``body``: the horizontal path (m) of the sole point in contact."""
    out = []
    for f in range(P.shape[2]):
        low = P[:, body, f, :, 1].argmin(axis=1)
        run_ = None
        for i in range(1, len(P)):
            if D[i, body, f] and D[i - 1, body, f]:
                d = P[i, body, f, low[i]] - P[i - 1, body, f, low[i]]
                run_ = (run_ or 0.0) + float(np.hypot(d[0], d[2]))
            elif run_ is not None and not D[i, body, f]:
                out.append(run_)
                run_ = None
    return out


def test_the_built_in_walk_travels_at_a_walking_speed_with_its_pelvis_bobbing(scene):
    walk = varteng.walk_action(scene)
    assert walk.root and walk.root[-1].time == walk.length
    p = varteng.Player(scene, rate=60)
    p.play(walk)
    z0 = p.root[2, 3]
    ys = []
    for _ in range(66 * 3):
        p.step()
        ys.append(p.root[1, 3])
    speed = (p.root[2, 3] - z0) / (3 * walk.length)
    assert 1.2 <= speed <= 1.4
    assert abs(p.root[0, 3]) < 1e-9            # straight ahead (+Z)
    assert 0.02 < np.ptp(ys) < 0.1             # the pelvis bobs, a few centimetres
    assert varteng.walk_action(scene, root=False).root == []


def test_the_built_in_walk_never_moves_back_and_each_stance_is_one_contact(scene):
    """The swing foot clears the stance foot, so the root extracted from the legs follows one
    stance foot at a time: it goes forward at every tick, and each foot comes down once a cycle
    (a swing foot grazing the floor made the body lurch back and split each stance in two)."""
    p = varteng.Player(scene, rate=60)
    p.play(varteng.walk_action(scene))
    p.track_contacts()
    p.step(66)                                  # past the first cycle's start
    p.poll_events()
    z = []
    for _ in range(66 * 3):
        p.step()
        z.append(p.root[2, 3])
    assert np.diff(z).min() > 0.0
    ev = [e for e in p.poll_events() if e.kind == "foot_down"]
    for name in ("L_footJoint", "R_footJoint"):
        assert sum(e.name == name for e in ev) == 3


def test_root_motion_alone_keeps_the_stance_foot_within_5_mm(scene):
    """The walk's root channel is the motion extracted from its legs, keyed densely enough that a
    stance foot slides under 5 mm without planting (it slid 16 mm with a key every 25 ms)."""
    p = varteng.Player(scene, rate=60)
    p.play(varteng.walk_action(scene))
    p.track_contacts()
    P, D, _ = run(p, 66 * 4)
    s = slides(P, D)[2:]
    assert len(s) >= 5 and max(s) <= 0.005
    assert P[..., 1].min() >= -0.005


def test_planted_feet_do_not_skate_and_stay_out_of_the_floor(scene):
    p = varteng.Player(scene, rate=60)
    p.play(varteng.walk_action(scene), plant_feet=True)
    assert any(isinstance(c, varteng.ik.FootLock) for c in p.constraints)
    P, D, _ = run(p, 66 * 4)
    s = slides(P, D)[2:]
    assert len(s) >= 5
    assert max(s) <= 0.005                      # ≤ 5 mm per stance (measured: under 1 mm)
    assert P[..., 1].min() >= -0.005            # no sole more than 5 mm under the floor
    # both feet alternate on the floor, each down a good part of the cycle
    assert 0.3 < D[:, 0, 0].mean() < 0.7 and 0.3 < D[:, 0, 1].mean() < 0.7


def test_contact_events_alternate_per_foot(scene):
    p = varteng.Player(scene, rate=60)
    p.play(varteng.walk_action(scene))
    c = p.track_contacts()
    assert c.feet.names == ["L_footJoint", "R_footJoint"]
    p.step(66 * 3)
    ev = [e for e in p.poll_events() if e.kind in ("foot_down", "foot_up")]
    for name in c.feet.names:
        kinds = [e.kind for e in ev if e.name == name]
        assert len(kinds) >= 5
        assert all(a != b for a, b in zip(kinds, kinds[1:], strict=False))  # down, up, down, ...
    down = next(e for e in ev if e.kind == "foot_down")
    assert down.detail.body == 0 and abs(down.detail.position[1]) < 0.03


def test_extracted_root_motion_follows_the_stance_foot(scene):
    p = varteng.Player(scene, rate=60)
    h = p.play(varteng.walk_action(scene, root=False), root_motion="extract")
    assert h.root_motion == "extract"
    p.track_contacts()
    P, D, R = run(p, 66 * 3)
    speed = (R[-1, 0, 2, 3] - R[-67, 0, 2, 3]) / 1.1
    keyed = varteng.walk_action(scene).root[-1].position[2] / 1.1  # extracted at 3 mm softness
    # the extractor's default soft minimum (1 cm) shares double support between the feet, so it
    # goes a little slower than the keyed root (measured 0.85x), never faster
    assert 0.8 * keyed <= speed <= 1.02 * keyed and speed > 1.0
    lowest = P[..., 1].reshape(len(P), -1).min(axis=1)
    np.testing.assert_allclose(lowest, 0.0, atol=1e-9)  # the lowest sole is on the floor
    assert max(slides(P, D)[2:]) < 0.02


def test_crowd_kernels_equal_the_numpy_reference(scene, monkeypatch):
    def crowd(jit):
        monkeypatch.setattr(ct, "JIT_MIN_BODIES", 1 if jit else 10**9)
        monkeypatch.setattr(rt, "JIT_MIN_BODIES", 1 if jit else 10**9)
        monkeypatch.setattr(fl, "_jit_on", (lambda: True) if jit else (lambda: False))
        n = 40
        rng = np.random.default_rng(5)
        p = varteng.Player(scene, rate=60, bodies=n)
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        p.play(varteng.walk_action(scene), offset=-rng.uniform(0, 1.1, n), plant_feet=True)
        out = run(p, 90)
        return out, p.contacts

    (Pa, Da, Ra), ca = crowd(True)
    (Pb, Db, Rb), cb = crowd(False)
    np.testing.assert_array_equal(Da, Db)
    np.testing.assert_allclose(Ra, Rb, atol=1e-9)
    np.testing.assert_allclose(Pa, Pb, atol=1e-9)
    np.testing.assert_allclose(ca.slip, cb.slip, atol=1e-9)
    np.testing.assert_allclose(ca.anchor, cb.anchor, atol=1e-9)


def test_planted_feet_of_a_float32_crowd_on_two_threads(scene, monkeypatch):
    """The one-pass kernel on a float32 crowd in chunks on two threads gives the numpy reference's
    poses (to float32 precision) and keeps every body's feet planted."""
    from varteng.scene import fk

    def crowd(jit):
        monkeypatch.setattr(fk, "PARALLEL_MIN", 16)  # chunks on the FK threads
        monkeypatch.setattr(fl, "_jit_on", (lambda: True) if jit else (lambda: False))
        n = 90
        rng = np.random.default_rng(9)
        p = varteng.Player(scene, rate=60, bodies=n, dtype="float32")
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        p.play(varteng.walk_action(scene), offset=-rng.uniform(0, 1.1, n), speed=rng.uniform(0.9, 1.1, n),
               plant_feet=True)
        P, D, _ = run(p, 100)
        lock = next(c for c in p.constraints if isinstance(c, varteng.ik.FootLock))
        return P, D, p.pose.copy(), lock.locked.copy()

    Pa, Da, pa, la = crowd(True)
    Pb, Db, pb, lb = crowd(False)
    np.testing.assert_array_equal(Da, Db)
    np.testing.assert_allclose(la, lb, atol=1e-12)
    np.testing.assert_allclose(pa, pb, atol=2e-5)
    worst = max(max(slides(Pa[30:], Da[30:], b)[1:] or [0.0]) for b in range(Pa.shape[1]))
    assert worst < 0.005  # metres per stance, every body


def test_a_pin_holds_a_world_point_on_a_body_that_moves(scene):
    p = varteng.Player(scene, rate=60)
    p.set_root((2.0, 0.0, -1.0), yaw=90.0)
    p.play(varteng.walk_action(scene))
    p.step(20)
    j = scene.skeleton.joint_index("L_handJoint")
    target = p.joint_positions()[j] + [0.0, 0.05, 0.0]
    p.constraints.append(varteng.ik.Pin("L_handJoint", target, chain=["L_armJoint", "L_forearmJoint"]))
    p.step(1)
    assert np.linalg.norm(p.joint_positions()[j] - target) < 0.01  # held while the body walks on


def test_footlock_arguments(scene):
    for kw in ({"weight": 2.0}, {"ramp": -1.0}, {"iterations": 0}, {"damping": float("nan")}):
        with pytest.raises(VartengError):
            varteng.ik.FootLock(**kw)
    with pytest.raises(VartengError, match="down_height"):
        varteng.Player(scene).track_contacts(down_height=0.1, up_height=0.05)
    with pytest.raises(VartengError, match="no feet"):
        varteng.load_scene("examples/robot/robot.xml") and varteng.Player("examples/robot/robot.xml").track_contacts()
