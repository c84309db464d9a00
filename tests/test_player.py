"""The player: ticks and time, pose as state, the walk, priorities, weights, fades, layers, masks,
events, crowds, constraints and replays."""

import os

import numpy as np
import pytest

import varteng
from varteng.runtime import Key, KeyframeAction, Settings


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def ramp(sk, joint="R_armJoint", dof="FLEX", v0=0.2, v1=0.8, T=1.0, kind="linear", loop="once", name="ramp"):
    a = KeyframeAction(name=name, loop=loop, settings=Settings(interpolation=kind), skeleton=sk)
    a.add_key(joint, dof, 0.0, v0)
    a.add_key(joint, dof, T, v1)
    return a


def test_ticks_and_time(scene):
    p = varteng.Player(scene, rate=60)
    p.step(7)
    assert p.tick == 7 and p.time == 7 / 60
    assert p.advance(0.5) == 30 and p.tick == 37


def test_pose_shapes(scene):
    sk = scene.skeleton
    p = varteng.Player(scene)
    assert p.pose.shape == (sk.n_dofs,) and p.world.shape == (sk.n_joints, 4, 4)
    np.testing.assert_array_equal(p.pose, sk.rest_pose())
    c = varteng.Player(scene, bodies=5)
    c.play(varteng.walk_action(scene))
    c.step(3)
    assert c.pose.shape == (5, sk.n_dofs) and c.world.shape == (5, sk.n_joints, 4, 4)
    np.testing.assert_allclose(c.world, sk.forward(c.pose))


def test_linear_ramp_sampled_at_tick_times(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=50)
    p.play(ramp(sk))
    for n in (1, 10, 25, 49):
        p.step(n - p.tick)
        assert p.pose[d] == pytest.approx(0.2 + 0.6 * n / 50, abs=1e-12)
    p.step(10)
    assert p.pose[d] == 0.8  # exactly the last key


def test_pose_is_state_after_finish(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene)
    h = p.play(ramp(sk))
    p.step(90)
    assert h.finished and not p.handles
    assert p.pose[d] == 0.8
    # another action on a different DOF leaves it where it is
    p.play(ramp(sk, joint="L_armJoint"))
    p.step(30)
    assert p.pose[d] == 0.8
    kinds = [e.kind for e in p.poll_events()]
    assert kinds.count("finished") == 1


def test_walk_looks_like_walking(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    assert w.cycle and w.length == pytest.approx(1.1)
    p = varteng.Player(scene, rate=100)
    p.play(w)
    ang = []
    for _ in range(110):
        p.step()
        ang.append(sk.angles(p.pose))
    ang = np.degrees(np.array(ang))

    def col(j, d="FLEX"):
        return ang[:, sk.dof_index(j, d)]

    for side in "LR":
        thigh, arm, knee = col(f"{side}_thighJoint"), col(f"{side}_armJoint"), col(f"{side}_legJoint")
        assert thigh.max() - thigh.min() > 25          # the legs swing
        assert knee.max() > 45 and knee.min() >= 0     # knees bend back in swing
        assert np.corrcoef(thigh, arm)[0, 1] < -0.9    # arms counter-swing
    lt, rt = col("L_thighJoint"), col("R_thighJoint")
    assert np.corrcoef(lt, rt)[0, 1] < -0.9            # legs alternate
    assert np.ptp(col("chestJoint", "TWIST")) > 3 and np.ptp(col("headJoint", "FLEX")) > 1
    # cyclic: after a whole number of cycles the pose repeats
    p2 = varteng.Player(scene, rate=100)
    p2.play(w)
    p2.step(110 * 3)
    p3 = varteng.Player(scene, rate=100)
    p3.play(w)
    p3.step(110)
    np.testing.assert_allclose(p2.pose, p3.pose, atol=1e-12)


def test_walk_feet_stay_below_hips(scene):
    sk = scene.skeleton
    p = varteng.Player(scene, rate=30)
    p.play(varteng.walk_action(scene))
    foot = sk.joint_index("L_footJoint")
    c = sk.centre[sk.dof_index("L_footJoint", "FLEX")]
    ys = []
    for _ in range(33):
        p.step()
        ys.append((p.world[foot] @ [*c, 1.0])[1])
    assert min(ys) > 0.0 and max(ys) < 0.4


def test_priority_higher_wins_equal_first_wins(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene)
    p.play(ramp(sk, v0=0.3, v1=0.3), priority=1)
    p.play(ramp(sk, v0=0.6, v1=0.6), priority=1)
    p.step()
    assert p.pose[d] == 0.3          # equal priority: the first writer wins
    p.play(ramp(sk, v0=0.9, v1=0.9), priority=2)
    p.step()
    assert p.pose[d] == 0.9          # higher priority wins


def test_weight_blends_over_state(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene)
    base = p.pose[d]
    p.play(ramp(sk, v0=0.9, v1=0.9), weight=0.25)
    p.step(5)
    assert p.pose[d] == pytest.approx(0.25 * 0.9 + 0.75 * base)


def test_fade_in_is_linear_in_time(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    base = p.pose[d]
    p.play(ramp(sk, v0=0.9, v1=0.9, T=5), fade=1.0)
    for n in range(1, 12):
        p.step()
        w = min(n / 10, 1.0)
        assert p.pose[d] == pytest.approx(w * 0.9 + (1 - w) * base, abs=1e-12)


def test_crossfade_sums_to_one(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    a = p.play(ramp(sk, v0=0.2, v1=0.2, T=10))
    p.step(3)
    p.crossfade(a, ramp(sk, v0=0.7, v1=0.7, T=10), seconds=1.0)
    for n in range(1, 13):
        p.step()
        s = min(n / 10, 1.0)
        assert p.pose[d] == pytest.approx((1 - s) * 0.2 + s * 0.7, abs=1e-12)
    assert len(p.handles) == 1


def test_additive_layer_adds_change_from_start(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    p.play(ramp(sk, v0=0.4, v1=0.4, T=10))
    p.play(ramp(sk, v0=0.5, v1=0.6, T=1.0), layer="additive", weight=0.5)
    p.step(5)
    assert p.pose[d] == pytest.approx(0.4 + 0.5 * 0.1 * 0.5)


@pytest.mark.parametrize("jit", [None, False])
def test_additive_layer_waits_for_bodies_not_started(scene, jit):
    # body 1 starts the additive action 1 s late (a positive offset): until then it adds nothing.
    # A joint-mover movement that sets its DOF at time 0 writes (on the evaluation right after
    # play) a value other than its reference (zero rotation) even at body 1's clamped negative
    # time, so a missing "started" mask would show in body 1's pose.
    from varteng.runtime import DofMovement, JointMovement, JointMoverAction

    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    lift = JointMoverAction("lift", movements=[JointMovement("R_armJoint", 2.0, "linear",
                                                             [DofMovement("FLEX", 0.0, 0.0, 0.9)])],
                            skeleton=sk)
    p = varteng.Player(scene, rate=10, bodies=2, jit=jit)
    p.play(ramp(sk, v0=0.4, v1=0.4, T=10))
    p.play(lift, layer="additive", weight=0.5, offset=[0.0, 1.0])
    assert p.pose[0, d] == pytest.approx(0.4 + 0.5 * (0.9 - sk.zero[d]))
    assert p.pose[1, d] == pytest.approx(0.4)
    p.step(12)  # an additive joint-mover adds only while it writes: both bodies are back on the base
    np.testing.assert_allclose(p.pose[:, d], 0.4)


def test_mask_limits_joints(scene):
    sk = scene.skeleton
    p = varteng.Player(scene, rate=30)
    p.play(varteng.walk_action(scene), mask=["L_thighJoint"])
    p.step(10)
    moved = np.flatnonzero(p.pose != sk.rest_pose())
    assert set(moved) == {sk.dof_index("L_thighJoint", "FLEX")}


def test_pause_resume_seek_stop(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, v0=0.0, v1=1.0, T=10))
    p.step(10)
    h.pause()
    p.step(10)
    assert p.pose[d] == pytest.approx(0.1)
    h.resume()
    p.step(10)
    assert p.pose[d] == pytest.approx(0.2)
    h.seek(5.0)
    p.step(1)
    assert p.pose[d] == pytest.approx(0.51)
    h.stop()
    p.step(5)
    assert p.pose[d] == pytest.approx(0.51) and not p.handles
    assert [e.kind for e in p.poll_events()] == ["stopped"]


def test_ttl_stops(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, v0=0.0, v1=1.0, T=10), ttl=0.5)
    p.step(5)  # ticks 1..5: 0.5 s of life, every tick at full weight
    assert h.playing and p.pose[d] == pytest.approx(0.05)
    p.step(1)  # the next tick: an instant stop (no fade-in, so no fade-out), the DOF stays
    assert not h.playing and h.stopped and h not in p.handles
    assert [e.kind for e in p.poll_events()] == ["stopped"]
    assert p.pose[d] == pytest.approx(0.05)
    p.step(5)
    assert p.pose[d] == pytest.approx(0.05)
    # with a fade-in, the time to live ends with a fade-out as long
    q = varteng.Player(scene, rate=10)
    q.set_pose(np.zeros(sk.n_dofs))
    g = q.play(ramp(sk, v0=1.0, v1=1.0, T=10), ttl=0.5, fade=0.2)
    q.step(5)
    assert q.pose[d] == pytest.approx(1.0)
    q.step(1)  # the state kept 1.0 where the action covered the DOF in full
    assert g.playing and q.pose[d] == pytest.approx(1.0)


def test_speed(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, v0=0.0, v1=1.0, T=10), speed=2.0)
    p.step(10)
    assert p.pose[d] == pytest.approx(0.2)
    h.set_speed(0.5)
    p.step(10)
    assert p.pose[d] == pytest.approx(0.25)


def test_loop_and_marker_events(scene):
    sk = scene.skeleton
    a = ramp(sk, T=1.0, loop="repeat")
    a.add_marker("mid", 0.5)
    p = varteng.Player(scene, rate=10)
    seen = []
    p.callbacks.append(seen.append)
    p.play(a)
    p.step(25)
    kinds = [(e.kind, e.name, e.tick) for e in seen]
    assert kinds == [("marker", "mid", 5), ("loop", "ramp", 10), ("marker", "mid", 15), ("loop", "ramp", 20),
                     ("marker", "mid", 25)]
    assert [e.kind for e in p.poll_events()] == [k for k, *_ in kinds]


def test_ping_pong(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    p.play(ramp(sk, v0=0.0, v1=1.0, T=1.0, loop="ping-pong"))
    p.step(13)
    assert p.pose[d] == pytest.approx(0.7)


def test_crowd_offsets_are_phases(scene):
    w = varteng.walk_action(scene)
    offs = np.array([0.0, -0.25, -0.5])
    crowd = varteng.Player(scene, rate=20, bodies=3)
    crowd.play(w, offset=offs)
    crowd.step(7)
    for b, o in enumerate(offs):
        one = varteng.Player(scene, rate=20)
        h = one.play(w)
        h.seek(-o)
        one.step(7)
        np.testing.assert_allclose(crowd.pose[b], one.pose, atol=1e-12)


def test_positive_offset_waits(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10, bodies=2)
    p.play(ramp(sk, v0=0.9, v1=0.9), offset=[0.0, 0.5])
    p.step(3)
    assert p.pose[0, d] == 0.9 and p.pose[1, d] == sk.rest[d]
    p.step(3)
    assert p.pose[1, d] == 0.9


def test_constraints_run_after_blend_before_fk(scene):
    sk = scene.skeleton
    d = sk.dof_index("headJoint", "TWIST")
    calls = []

    class Hold:
        def apply(self, player, pose):
            calls.append(pose.shape)
            pose[:, d] = 1.0

    p = varteng.Player(scene, bodies=2)
    p.constraints.append(Hold())
    p.play(varteng.walk_action(scene))
    # once per evaluation: play's refresh (the pose shows the action at once), then each tick
    assert calls == [(2, sk.n_dofs)]
    assert np.all(p.pose[:, d] == 1.0)
    p.step(2)
    assert calls == [(2, sk.n_dofs)] * 3
    assert np.all(p.pose[:, d] == 1.0)
    np.testing.assert_allclose(p.world, sk.forward(p.pose))


def test_replays_bit_identical(scene):
    def run():
        p = varteng.Player(scene, rate=60, bodies=4, seed=3)
        p.play(varteng.walk_action(scene), offset=[0, -0.1, -0.2, -0.3])
        p.play("examples/actions/wave.xml", priority=2, fade=0.2)
        out = []
        for _ in range(50):
            p.advance(0.013)
            out.append(p.pose.copy())
        return np.array(out)

    a, b = run(), run()
    assert a.tobytes() == b.tobytes()


def test_timings_by_stage(scene):
    p = varteng.Player(scene, bodies=3)
    p.play(varteng.walk_action(scene))
    prof = {}
    p.tick_once(profile=prof)
    assert {"sample", "blend", "constraints", "fk", "total"} <= set(prof) and prof == p.timings
    assert all(v >= 0 for v in prof.values())


def test_watch_needs_a_path(scene):
    p = varteng.Player(scene)
    with pytest.raises(varteng.VartengError, match="file path"):
        p.play(varteng.walk_action(scene), watch=True)
    assert p.handles == []


def test_replace_swaps_at_next_tick_with_crossfade(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, v0=0.2, v1=0.2, T=10))
    p.step(2)
    h.replace(ramp(sk, v0=0.6, v1=0.6, T=10), crossfade=0.5)
    assert p.pose[d] == pytest.approx(0.2)       # nothing changes before the tick
    p.post_event("reload", h, "ramp")
    p.step()
    assert p.pose[d] == pytest.approx(0.8 * 0.2 + 0.2 * 0.6)
    assert [e.kind for e in p.poll_events()] == ["reload"]
    p.step(5)
    assert p.pose[d] == pytest.approx(0.6) and p.handles == [h]
    h.replace(ramp(sk, v0=0.4, v1=0.4, T=10), crossfade=0)
    p.step()
    assert p.pose[d] == pytest.approx(0.4)


def test_bad_play_arguments(scene):
    p = varteng.Player(scene, bodies=2)
    w = varteng.walk_action(scene)
    with pytest.raises(varteng.VartengError):
        p.play(w, offset=[0, 1, 2])
    with pytest.raises(varteng.VartengError):
        p.play(w, layer="multiply")
    with pytest.raises(varteng.VartengError):
        p.play(w, weight=float("nan"))
    assert p.handles == []


def test_key_class_roundtrip_fields():
    k = Key(0.5, 0.25, "hermite", in_slope=1.0)
    assert k.interpolation == "hermite" and k.out_slope is None


def test_seek_reports_only_markers_passed_after_it(scene):
    sk = scene.skeleton
    a = ramp(sk, T=2.0, loop="repeat")
    a.add_marker("early", 0.2)
    a.add_marker("late", 1.5)
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(1)
    h.seek(1.0)
    p.step(6)
    assert [(e.name, e.tick) for e in p.poll_events() if e.kind == "marker"] == [("late", 6)]


def test_ping_pong_markers_and_loops(scene):
    sk = scene.skeleton
    a = ramp(sk, T=1.0, loop="ping-pong")
    a.add_marker("end", 1.0)
    a.add_marker("q", 0.25)
    p = varteng.Player(scene, rate=4)
    p.play(a)
    p.step(12)          # 3 s: forward, back, forward
    got = [(e.kind, e.name, e.tick) for e in p.poll_events()]
    assert got == [("marker", "q", 1), ("marker", "end", 4), ("loop", "ramp", 4), ("marker", "q", 7),
                   ("loop", "ramp", 8), ("marker", "q", 9), ("marker", "end", 12), ("loop", "ramp", 12)]


def test_pose_right_after_play_is_the_actions_pose_at_its_start():
    """An action started at tick k shows its time-0 pose at tick k (before any step), and a seek
    shows the sought pose at once, without a tick or an event."""
    scene = varteng.humanoid()
    sk = scene.skeleton
    act = varteng.load_action(os.path.join(os.path.dirname(__file__), "..", "examples", "actions", "wave.xml"), scene)
    p = varteng.Player(scene, rate=60)
    p.step(5)
    h = p.play(act)
    d = sk.dof_index("R_armJoint", "ADDUCT")
    assert p.tick == 5
    assert p.pose[d] == pytest.approx(0.85)  # its key at t = 0
    w = p.world  # the world matrices follow the same pose
    np.testing.assert_allclose(w, sk.forward(np.array(p.pose)))
    h.seek(0.6)
    assert p.pose[d] == pytest.approx(0.35)  # its key at t = 0.6
    assert p.tick == 5 and p.poll_events() == []
    p.step(1)
    assert p.tick == 6 and h.time == pytest.approx(0.6 + 1 / 60)
