"""The JIT pass of the tick (varteng.runtime._tick_jit) gives what the numpy path gives.

Every test plays the same actions on two players in lockstep: one with the JIT pass on, one
with it switched off (the switch the player reads once, ``VARTENG_NO_JIT``'s, flipped for its
ticks), and compares state, animated pose, pose, world matrices and events after every tick. The
tests also check which ticks the JIT pass served: every mix of keyframe actions (fades, masks,
weights, priorities, layers, several actions, Bézier segments), and not a joint-mover clip,
whose tick takes the numpy path. A hypothesis test draws mixes of all of these with seeks,
stops and weight changes.
"""

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import varteng
from varteng.runtime import KeyframeAction, Settings
from varteng.runtime.walk import CYCLE

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "actions"

pytestmark = pytest.mark.skipif(
    os.environ.get("VARTENG_NO_JIT", "").strip().lower() in ("1", "true", "yes", "on"),
    reason="the JIT is switched off: there is no fast path to compare")


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


class Pair:
    """Two players of the same scene and arguments: ``fast`` (JIT path) and ``ref`` (numpy:
    ``Player(jit=False)``)."""

    def __init__(self, scene, **kw):
        self.fast = varteng.Player(scene, **kw)
        self.ref = varteng.Player(scene, jit=False, **kw)
        self.events = ([], [])
        self.fast.callbacks.append(self.events[0].append)
        self.ref.callbacks.append(self.events[1].append)

    def play(self, *a, **kw):
        """Play on both; returns the two handles."""
        h = self.fast.play(*a, **kw)
        g = self.ref.play(*a, **kw)
        return h, g

    def each(self, fn):
        fn(self.fast)
        fn(self.ref)

    def step(self, n=1, check=True):
        for _ in range(n):
            self.fast.tick_once()
            self.ref.tick_once()
            if check:
                self.check()

    def check(self):
        f, r = self.fast, self.ref
        fpose, fworld = f.pose, f.world  # (after a seek these evaluate the tick again)
        rpose, rworld = r.pose, r.world
        assert r.jit_ticks == 0
        np.testing.assert_allclose(f.state, r.state, rtol=0, atol=1e-12)
        np.testing.assert_allclose(f.animated, r.animated, rtol=0, atol=1e-12)
        tol = 1e-6 if f.dtype == np.float32 else 1e-12
        np.testing.assert_allclose(fpose, rpose, rtol=0, atol=tol)
        np.testing.assert_allclose(fworld, rworld, rtol=0, atol=10 * tol)
        ef = [(e.kind, e.name, e.tick, e.detail) for e in self.events[0]]
        er = [(e.kind, e.name, e.tick, e.detail) for e in self.events[1]]
        assert ef == er


def phases(n, seed=0):
    return np.random.default_rng(seed).uniform(0.0, CYCLE, n)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_walk_crowd_random_phases(scene, dtype):
    # 3000 bodies: above fk.PARALLEL_MIN, so the kernel runs in chunks on both threads
    pr = Pair(scene, rate=60, bodies=3000, dtype=dtype)
    pr.play(varteng.walk_action(scene), offset=-phases(3000))
    pr.step(40)
    assert pr.fast.jit_ticks == 40
    # the walk moves: the state is not the rest pose and differs between bodies
    sk = scene.skeleton
    assert np.ptp(pr.fast.state[:, sk.dof_index("R_thighJoint", "FLEX")]) > 0.1


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_threaded_pass_equals_one_thread_and_numpy(scene, dtype):
    # in place (no root stage in the chunks): on two threads the kernel takes its chunks itself
    # (fk.run_on_threads); a walk, then a crossfade into a second walk under way, 3000 bodies
    from varteng.scene import fk

    n = 3000
    pr = Pair(scene, rate=60, bodies=n, dtype=dtype)
    one = varteng.Player(scene, rate=60, bodies=n, dtype=dtype)
    ph = phases(n, seed=3)
    h, g = pr.play(varteng.walk_action(scene), offset=-ph, root_motion="in_place")
    k = one.play(varteng.walk_action(scene), offset=-ph, root_motion="in_place")
    before = fk.threads()
    try:
        for t in range(30):
            if t == 10:
                for p, a in ((pr.fast, h), (pr.ref, g), (one, k)):
                    p.crossfade(a, varteng.walk_action(scene), seconds=2.0, speed=1.3, offset=-ph[::-1].copy(),
                                root_motion="in_place")
            fk.set_threads(2)
            pr.step()
            fk.set_threads(1)
            one.tick_once()
            np.testing.assert_array_equal(pr.fast.world, one.world)
            np.testing.assert_array_equal(pr.fast.state, one.state)
            np.testing.assert_array_equal(pr.fast.animated, one.animated)
    finally:
        fk.set_threads(before)
    assert pr.fast.jit_ticks == 30


def test_single_body_and_events(scene):
    pr = Pair(scene, rate=60)
    w = varteng.walk_action(scene)
    pr.play(w)
    pr.step(140)  # past two loops: loop and heel-strike marker events on both
    assert pr.fast.jit_ticks == 140
    kinds = {e.kind for e in pr.events[0]}
    assert {"loop", "marker"} <= kinds


def test_positive_offsets_wait_then_start(scene):
    sk = scene.skeleton
    pr = Pair(scene, rate=30, bodies=7)
    offs = np.array([0.0, 0.1, 0.5, -0.2, 1.0, 0.0, 0.3])
    pr.play(varteng.walk_action(scene), offset=offs)
    d = sk.dof_index("R_thighJoint", "FLEX")
    pr.step(2)
    # a body not started yet holds its rest pose
    assert pr.fast.pose[4, d] == pytest.approx(sk.rest[d])
    pr.step(40)
    assert pr.fast.jit_ticks == 42


def test_fade_is_served(scene):
    pr = Pair(scene, rate=20, bodies=5)
    pr.each(lambda p: p.set_pose(np.full(scene.skeleton.n_dofs, 0.3)))
    pr.play(varteng.walk_action(scene), fade=0.5, offset=-phases(5))
    pr.step(15)  # ticks 1-9 fade in, from tick 10 on the weight is 1
    assert pr.fast.jit_ticks == 15


def arm_action(sk):
    arm = KeyframeAction(name="arm", loop="repeat", settings=Settings(interpolation="ease-in_ease-out"),
                         skeleton=sk)
    arm.add_key("R_armJoint", "FLEX", 0.0, 0.1)
    arm.add_key("R_armJoint", "FLEX", 0.4, 0.9)
    arm.add_key("R_armJoint", "FLEX", 0.8, 0.1)
    return arm


def test_weight_mask_priority_and_layers_are_served(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    pr = Pair(scene, rate=30, bodies=4)
    h, g = pr.play(w, weight=0.6, offset=-phases(4))
    pr.step(5)
    h.weight = g.weight = 1.0
    pr.step(3)
    # a second action of higher priority: the general blend (what is left of each DOF)
    a, b = pr.play(arm_action(sk), priority=2, weight=0.7)
    pr.step(6)
    a.stop()
    b.stop()
    pr.step(4)
    assert pr.fast.jit_ticks == 18
    pr2 = Pair(scene, rate=30, bodies=4)
    pr2.play(w, mask={"R_armJoint": 0.5, "L_thighJoint": 1.0, "headJoint.FLEX": 0.25}, offset=-phases(4))
    pr2.step(6)
    assert pr2.fast.jit_ticks == 6
    pr3 = Pair(scene, rate=30, bodies=4)
    pr3.play(w, offset=-phases(4))
    pr3.play(arm_action(sk), layer="additive", weight=0.5, mask=["R_armJoint"])
    pr3.step(6)
    assert pr3.fast.jit_ticks == 6


def test_animated_pose_splits_from_the_state_and_back(scene):
    # a walk at full weight: the animated pose is the state; an additive wave, a partial weight
    # and a fade make them differ (the wave's arm moves in the animated pose, not in the state);
    # once those end the two agree again, every tick equal to the numpy path
    sk = scene.skeleton
    arm = sk.dof_index("R_armJoint", "FLEX")
    pr = Pair(scene, rate=30, bodies=6)
    w, _ = pr.play(varteng.walk_action(scene), offset=-phases(6))
    pr.step(3)
    assert np.array_equal(pr.fast.animated, pr.fast.state)
    h, g = pr.play(arm_action(sk), layer="additive", weight=0.8)
    pr.step(8)
    assert np.abs(pr.fast.animated[:, arm] - pr.fast.state[:, arm]).max() > 0.05
    h.stop()
    g.stop()
    pr.step(2)
    assert np.array_equal(pr.fast.animated, pr.fast.state)
    pr.each(lambda p: setattr(p.handles[0], "weight", 0.5))
    pr.step(4)  # half of each DOF from the walk, half from the state it leaves as it was
    assert not np.array_equal(pr.fast.animated, pr.fast.state)
    pr.each(lambda p: setattr(p.handles[0], "weight", 1.0))
    pr.step(2)
    assert np.array_equal(pr.fast.animated, pr.fast.state)
    pr.each(lambda p: p.set_pose(np.full(sk.n_dofs, 0.2)))
    pr.step(1)
    assert pr.fast.jit_ticks == 20 and w.playing


def test_joint_mover_clip_takes_the_numpy_path(scene):
    pr = Pair(scene, rate=30, bodies=3)
    pr.play(varteng.walk_action(scene), offset=-phases(3))
    pr.step(2)
    h, g = pr.play(varteng.load_action(EXAMPLES / "nod.xml", scene), weight=0.5)
    pr.step(5)
    assert pr.fast.jit_ticks == 2  # while the joint mover plays, the numpy path serves
    h.stop()
    g.stop()
    pr.step(3)
    assert pr.fast.jit_ticks == 5


def every_kind_action(sk, loop):
    """Channels of every interpolation but Bézier, in several groups (different key times, a
    delayed and advanced channel), values reaching past [0, 1] so the clamp matters."""
    kinds = ["step", "linear", "ease-in_ease-out", "range_sine", "hermite", "catmull-rom", "tcb"]
    a = KeyframeAction(name="all", loop=loop, skeleton=sk)
    rng = np.random.default_rng(5)
    names = list(sk.dof_names)[:len(kinds) * 2]
    for i, name in enumerate(names):
        j, d = name.rsplit(".", 1)
        ts = np.sort(rng.uniform(0.05, 1.9, 4)) if i % 3 == 0 else np.linspace(0, 2, 6)
        for t in ts:
            a.add_key(j, d, float(t), float(rng.uniform(0.0, 1.0)), **({"out_slope": 3.0} if i == 4 else {}))
        a.set_interpolation(kinds[i % len(kinds)], j, d)
    a.set_delay(*names[5].rsplit(".", 1), delay=0.3, advance=0.4)
    return a


@pytest.mark.parametrize("loop", ["once", "repeat", "ping-pong"])
def test_every_interpolation_loop_mode_and_time_control(scene, loop):
    sk = scene.skeleton
    a = every_kind_action(sk, loop)
    assert len(a.compile(sk).groups) > 2
    pr = Pair(scene, rate=25, bodies=9)
    pr.play(a, offset=-np.linspace(0.0, 3.0, 9), speed=1.3)
    pr.step(130)  # several passes (and, for "once", past the end: finished)
    if loop == "once":
        # every tick until the last body finished ran the fast path; then no action plays
        fin = [e.tick for e in pr.events[0] if e.kind == "finished"]
        assert len(fin) == 1 and pr.fast.jit_ticks == fin[0] > 30
    else:
        assert pr.fast.jit_ticks == 130


def bezier_action(sk):
    a = KeyframeAction(name="bz", loop="repeat", skeleton=sk)
    a.add_key("L_armJoint", "FLEX", 0.0, 0.1, interpolation="bezier", out_dt=0.2, out_dv=0.3)
    a.add_key("L_armJoint", "FLEX", 1.0, 0.8, in_dt=-0.4, in_dv=0.1)
    a.add_key("L_armJoint", "ADDUCT", 0.0, 0.4, interpolation="bezier", out_dt=0.5, out_dv=-0.2)
    a.add_key("L_armJoint", "ADDUCT", 1.0, 0.6)
    a.add_key("L_armJoint", "ADDUCT", 1.5, 0.2, interpolation="linear")
    a.add_key("headJoint", "FLEX", 0.0, 0.2)
    a.add_key("headJoint", "FLEX", 1.5, 0.7)
    return a


def test_bezier_is_served(scene):
    sk = scene.skeleton
    pr = Pair(scene, rate=30, bodies=3)
    pr.play(bezier_action(sk), offset=[0.0, -0.3, -0.6])
    pr.step(60)
    assert pr.fast.jit_ticks == 60


def test_live_edit_seek_pause_and_set_pose(scene):
    sk = scene.skeleton
    w1, w2 = varteng.walk_action(scene), varteng.walk_action(scene)
    pr = Pair(scene, rate=60, bodies=6)
    h = pr.fast.play(w1, offset=-phases(6))
    g = pr.ref.play(w2, offset=-phases(6))
    pr.step(5)
    for act in (w1, w2):  # the same edit on both: the kernel must see the recompiled clip
        k = act.keys("R_armJoint", "FLEX")[2]
        act.set_key("R_armJoint", "FLEX", k.time, 0.95)
        act.set_duration(1.3)
    pr.step(30)
    h.seek(0.4)
    g.seek(0.4)
    pr.check()  # the pose right after a seek (evaluated again, no tick)
    h.pause()
    g.pause()
    pr.step(3)
    h.resume()
    g.resume()
    pr.each(lambda p: p.set_pose(sk.rest_pose()))
    pr.step(5)
    assert pr.fast.jit_ticks >= 43


class Lift:
    """A constraint: raises one DOF of every body after the blend (as an IK pin would)."""

    def __init__(self, d):
        self.d = d

    def apply(self, player, pose):
        pose[:, self.d] = np.minimum(pose[:, self.d] + 0.25, 1.0)


def test_constraints_see_the_fast_paths_pose(scene):
    sk = scene.skeleton
    d = sk.dof_index("headJoint", "TWIST")
    pr = Pair(scene, rate=60, bodies=4, dtype=np.float32)
    pr.each(lambda p: p.constraints.append(Lift(d)))
    pr.play(varteng.walk_action(scene), offset=-phases(4))
    pr.step(10)
    assert pr.fast.jit_ticks == 10
    # the constraint changes the pose, not the animation state
    assert np.all(pr.fast.pose[:, d] > pr.fast.animated[:, d])


def test_kernel_fmod_is_numpys():
    from varteng.scene._jit_helpers import fmod_pos as _fmod

    rng = np.random.default_rng(2)
    for T in (1.1, 1.0 / 3.0, 0.7, 2.5, 1e-3, 12.345):
        ts = np.concatenate([rng.uniform(0, 1e4, 2000), np.arange(600) / 60.0, np.arange(200) * T,
                             np.arange(200) * 2 * T])
        got = np.array([_fmod(t, T) for t in ts])
        np.testing.assert_array_equal(got, np.fmod(ts, T))


def test_fk_rows_set_and_chunks(scene):
    from varteng.scene import fk

    sk = scene.skeleton
    pose = np.random.default_rng(3).random((300, sk.n_dofs)).astype(np.float32)
    want = fk.forward_numpy(sk, pose)
    out = fk.forward(sk, pose)
    np.testing.assert_allclose(out, want, rtol=0, atol=1e-5)
    # rows_set: the 12 changing rows are written, the last rows left as they are
    out[:, :, :3] = np.nan
    out[:, :, 3] = 7.0
    fk.forward(sk, pose, out, rows_set=True)
    np.testing.assert_allclose(out[:, :, :3], want[:, :, :3], rtol=0, atol=1e-5)
    assert np.all(out[:, :, 3] == 7.0)
    fk.forward(sk, pose, out)  # without the promise every row is written
    np.testing.assert_array_equal(out[:, :, 3], want[:, :, 3])
    # a chunk runner fills exactly its bodies
    out[:] = np.nan
    run = fk.jit_chunk(sk, pose, out)
    run(10, 120)
    np.testing.assert_allclose(out[10:120], want[10:120], rtol=0, atol=1e-5)
    assert np.isnan(out[:10]).all() and np.isnan(out[120:]).all()
    assert fk.jit_chunk(sk, pose[:, :5], out) is None  # arrays that do not fit


def test_fused_pass_times_its_stages(scene):
    p = varteng.Player(scene, rate=60, bodies=2500, dtype=np.float32)
    p.play(varteng.walk_action(scene), offset=-phases(2500))
    prof = {}
    p.step(3)
    p.tick_once(prof)
    assert p.jit_ticks == 4
    assert prof["blend"] > 0 and prof["fk"] > 0
    assert prof["blend"] + prof["fk"] <= prof["total"]
    np.testing.assert_allclose(p.local_world, scene.skeleton.forward(p.pose), rtol=0, atol=1e-6)


def eased_walk(scene):
    """The walk eased (one group of 16 channels with a sine ease term): a clip the kernel blends
    whole-row with the ``E(u)`` row, as it does the walk without it."""
    w = varteng.walk_action(scene)
    w.set_interpolation("ease-in_ease-out")
    return w


def test_wide_and_narrow_clips_in_every_order(scene):
    # the kernel blends a clip of one group covering many DOFs whole-row (the walk, eased or
    # not) and every other clip channel by channel: mixed in every order of the blend (first,
    # middle, last override action; additive after a wide or a narrow one), with bodies that
    # have not started yet, equal to the numpy path
    from varteng.runtime import _tick_jit

    sk = scene.skeleton
    D = sk.n_dofs
    assert _tick_jit.is_wide(varteng.walk_action(scene).compile(sk).packed, D)
    assert _tick_jit.is_wide(eased_walk(scene).compile(sk).packed, D)
    for narrow in (arm_action(sk), bezier_action(sk), every_kind_action(sk, "repeat"),
                   varteng.load_action(EXAMPLES / "wave.xml", scene)):
        assert not _tick_jit.is_wide(narrow.compile(sk).packed, D)
    mixes = [("walk", "arm", "eased"), ("arm", "walk"), ("wave", "bez", "walk", "arm"), ("eased", "every")]
    for over in mixes:
        for additive in ((), ("wave",), ("walk", "arm"), ("arm", "eased")):
            pr = Pair(scene, rate=30, bodies=5)
            for i, name in enumerate(over + additive):
                for p in (pr.fast, pr.ref):
                    act = {"walk": varteng.walk_action(scene), "eased": eased_walk(scene), "arm": arm_action(sk),
                           "bez": bezier_action(sk), "every": every_kind_action(sk, "repeat"),
                           "wave": varteng.load_action(EXAMPLES / "wave.xml", scene)}[name]
                    p.play(act, weight=(0.45, 0.7, 1.0, 0.3)[i % 4], layer="additive" if i >= len(over) else "override",
                           offset=np.array([0.0, -0.4, 0.2, -1.1, 0.5]) * (i % 3))
            pr.step(12)
            assert pr.fast.jit_ticks == 12


def _pool(scene):
    sk = scene.skeleton
    wave = varteng.load_action(EXAMPLES / "wave.xml", scene)  # several groups, TCB, a delay, once
    return [varteng.walk_action(scene), every_kind_action(sk, "ping-pong"), bezier_action(sk), arm_action(sk),
            wave, every_kind_action(sk, "once"), eased_walk(scene)]


MASKS = [None, ["R_armJoint", "R_forearmJoint"], {"R_armJoint": 0.5, "headJoint.FLEX": 1.0, "L_thighJoint": 2.0},
         {"chestJoint": 0.0}]

_action = st.fixed_dictionaries({
    "clip": st.integers(0, 6),
    "weight": st.sampled_from([0.0, 0.3, 0.5, 1.0, 1.4]),
    "priority": st.integers(0, 3),
    "layer": st.sampled_from(["override", "override", "additive"]),
    "fade": st.sampled_from([0.0, 0.0, 0.2, 0.7]),
    "mask": st.integers(0, len(MASKS) - 1),
    "offset": st.sampled_from(["none", "behind", "mixed"]),
    "speed": st.sampled_from([1.0, 0.5, 1.7]),
    "at": st.integers(0, 6),
})
_event = st.tuples(st.integers(1, 12), st.sampled_from(["seek", "stop", "fadeout", "weight", "pause"]),
                   st.integers(0, 3), st.floats(0.0, 2.5))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(actions=st.lists(_action, min_size=1, max_size=4), events=st.lists(_event, max_size=4),
       dtype=st.sampled_from([np.float32, np.float64]))
def test_random_mixes_equal_the_numpy_path(scene, actions, events, dtype):  # noqa: C901 - one scenario, written out
    """Mixes of 1-4 keyframe actions (weights, priorities, layers, fades, masks, offsets, speeds,
    starts at different ticks) with seeks, stops, fade-outs, weight changes and pauses: the JIT
    pass serves every tick and gives the numpy path's state, pose, world and events."""
    B = 6
    pr = Pair(scene, rate=30, bodies=B, dtype=dtype)
    rng = np.random.default_rng(len(actions) * 7 + len(events))
    offsets = {"none": 0.0, "behind": -rng.uniform(0, 2, B), "mixed": rng.uniform(-1, 0.3, B)}
    handles = []
    for tick in range(14):
        for spec in actions:
            if spec["at"] == tick:
                pool = _pool(scene)  # each player gets its own action objects
                pool2 = _pool(scene)
                kw = dict(weight=spec["weight"], priority=spec["priority"], layer=spec["layer"], fade=spec["fade"],
                          mask=MASKS[spec["mask"]], offset=offsets[spec["offset"]], speed=spec["speed"])
                h = pr.fast.play(pool[spec["clip"]], **kw)
                g = pr.ref.play(pool2[spec["clip"]], **kw)
                handles.append((h, g))
                pr.check()  # the pose right after play (the tick evaluated again)
        for at, kind, which, value in events:
            if at != tick or not handles:
                continue
            h, g = handles[which % len(handles)]
            for x in (h, g):
                if kind == "seek":
                    x.seek(value)
                elif kind == "stop":
                    x.stop()
                elif kind == "fadeout":
                    x.stop(fade=0.3)
                elif kind == "weight":
                    x.weight = value / 2.5
                elif x.paused:
                    x.resume()
                else:
                    x.pause()
            pr.check()
        before = pr.fast.jit_ticks
        pr.step()
        # a tick that sampled an action (still playing after it) is the JIT pass's: the kernel
        # serves every mix of keyframe actions
        assert pr.fast.jit_ticks == before + 1 or not any(h.playing for h, _ in handles)
    assert pr.ref.jit_ticks == 0
