"""The runtime core's structure: immutable clips compiled with reuse, a live edit as a clip swap,
the tick stages as functions on plain arrays, getters that never tick, hold-at-end, the
crossfade's fade-out fork, and loop/marker events counted in closed form."""

import time

import numpy as np
import pytest

import varteng
from varteng import limits
from varteng.errors import VartengError
from varteng.runtime import KeyframeAction, Settings, stages
from varteng.runtime.events import passed
from varteng.runtime.timing import ActionTime, Envelope


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def ramp(sk, v0=0.2, v1=0.8, T=1.0, loop="once", joint="R_armJoint"):
    a = KeyframeAction(name="ramp", loop=loop, settings=Settings(interpolation="linear"), skeleton=sk)
    a.add_key(joint, "FLEX", 0.0, v0)
    a.add_key(joint, "FLEX", T, v1)
    return a


def test_clip_is_immutable_and_compiles_only_what_changed(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    c1 = w.compile(sk)
    with pytest.raises(AttributeError):
        c1.speed = 2.0
    with pytest.raises(ValueError):
        c1.packed.table[0] = 1.0  # read-only arrays
    t = np.linspace(0, 2, 7)
    before = c1.sample(t)[0].copy()
    w.set_key("L_thighJoint", "FLEX", w.keys("L_thighJoint", "FLEX")[1].time, 0.9)
    c2 = w.compile(sk, reuse=c1)
    assert c2 is not c1 and c2.channel_compiles == c1.channel_compiles + 1
    # the unchanged channels' compiled arrays are shared, the edited one is new
    same = [k for k in c1.codes if c1.codes[k] is c2.codes[k]]
    assert len(same) == len(c1.codes) - 1 and ("L_thighJoint", "FLEX") not in same
    np.testing.assert_array_equal(c1.sample(t)[0], before)  # the old clip did not change
    assert not np.array_equal(c2.sample(t)[0], before)
    # a clip of another action object is not reused, whatever its channels
    c3 = w.copy().compile(sk, reuse=c2)
    assert c3.channel_compiles == c2.channel_compiles + len(c2.codes)


def test_live_edit_swaps_a_new_clip_at_the_boundary(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    a = ramp(sk, 0.0, 1.0, T=10)
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(10)
    old = h.clip
    a.set_key("R_armJoint", "FLEX", 10.0, 0.5)
    assert h.clip is old and p.pose[d] == pytest.approx(0.1)  # nothing until the tick boundary
    p.step(1)
    assert h.clip is not old and p.pose[d] == pytest.approx(0.055)
    a.set_speed(2.0)  # a speed edit: the clip swaps, the time stays continuous
    p.step(1)
    assert h.local_time() == pytest.approx(1.1 + 0.2)


def test_stage_functions_on_plain_arrays_give_the_players_pose(scene):
    sk = scene.skeleton
    w = varteng.walk_action(scene)
    p = varteng.Player(scene, rate=30, bodies=3, jit=False)
    h = p.play(w, offset=[0.0, -0.2, 0.3], weight=0.7)
    g = p.play(ramp(sk), priority=2, weight=0.5)
    p.step(4)
    state = np.tile(sk.rest_pose(), (3, 1))
    anim = state.copy()
    scratch = stages.Scratch()
    for tick in range(1, 5):
        tracks = []
        for handle in (h, g):
            at = handle.action_time
            tracks.append(stages.Track(handle.clip, at.base(tick), at.offsets if at.has_offsets else None,
                                       handle.weight, handle.layer, handle.priority, handle.seq, None))
        samples = [stages.sample(t, 3, anim) for t in tracks]
        assert all(isinstance(s, stages.Sample) for s in samples)
        stages.blend(samples, state, anim, scratch)
    np.testing.assert_allclose(anim, p.pose, rtol=0, atol=1e-12)
    np.testing.assert_allclose(state, p.state, rtol=0, atol=1e-12)
    world = stages.forward(sk, anim, None)
    np.testing.assert_allclose(world, p.world, rtol=0, atol=1e-9)


def test_getters_never_run_a_tick(scene):
    calls = []

    class Count:
        def apply(self, player, pose):
            calls.append(player.tick)

    p = varteng.Player(scene)
    p.constraints.append(Count())
    h = p.play(varteng.walk_action(scene))
    n = len(calls)
    for _ in range(3):
        p.pose, p.world, p.state, p.animated, h.time  # noqa: B018
    assert len(calls) == n
    h.seek(0.5)  # a seek refreshes the state (one evaluation), as play does
    assert len(calls) == n + 1 and h.time == pytest.approx(0.5)


@pytest.mark.parametrize("jit", [None, False])
def test_hold_keeps_the_last_frame(scene, jit):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10, jit=jit)
    h = p.play(ramp(sk, 0.2, 0.8, T=1.0), hold=True)
    other = p.play(ramp(sk, 0.1, 0.1, T=0.5, joint="L_armJoint"))
    p.step(12)
    kinds = [e.kind for e in p.poll_events() if e.handle is h]
    assert kinds == ["finished"] and h.finished and not h.playing
    assert h in p.handles and other not in p.handles
    p.set_pose(np.zeros(sk.n_dofs))  # a held action keeps writing its last frame
    p.step(3)
    assert p.pose[d] == pytest.approx(0.8) and [e.kind for e in p.poll_events()] == []
    h.seek(0.5)  # sought back: it plays again, and finishes again
    assert p.pose[d] == pytest.approx(0.5) and not h.finished
    p.step(6)
    assert [e.kind for e in p.poll_events()] == ["finished"] and p.pose[d] == pytest.approx(0.8)
    h.stop()
    p.step(1)
    assert h not in p.handles


def test_fork_for_fadeout_shares_nothing_mutable(scene):
    sk = scene.skeleton
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, T=5, loop="repeat"), fade=0.3)
    p.step(2)
    g = h.fork_for_fadeout(0.5)
    assert g.ghost and g.clip is h.clip and g.envelope.stopping and not h.envelope.stopping
    h.set_speed(3.0)
    h.stop()
    assert g.action_time.rate == 1.0 and g.envelope.fade_out == 0.5
    assert g.envelope.value(p.tick + 1) == pytest.approx(0.2 / 0.3 * (1 - 0.1 / 0.5))


def test_replace_crossfades_through_a_fork_then_drops_it(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, 0.2, 0.2, T=5))
    h.replace(ramp(sk, 0.6, 0.6, T=5), crossfade=0.4)
    p.step(1)
    assert len(p.handles) == 1  # the fading copy is not listed
    p.step(1)
    assert 0.2 < p.pose[d] < 0.6
    p.step(5)
    assert p.pose[d] == pytest.approx(0.6)


def test_reload_of_a_finished_action_restarts_it(scene):
    sk = scene.skeleton
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(ramp(sk, 0.2, 0.8, T=0.5))
    p.step(8)
    assert h.finished and h not in p.handles and p.pose[d] == pytest.approx(0.8)
    h.replace(ramp(sk, 0.1, 0.3, T=0.5), crossfade=0.0)
    p.step(1)
    assert h in p.handles and h.playing
    p.step(9)
    assert h.finished and p.pose[d] == pytest.approx(0.3)
    # a held one shows the new version's end
    q = varteng.Player(scene, rate=10)
    g = q.play(ramp(sk, 0.2, 0.8, T=0.5), hold=True)
    q.step(8)
    g.replace(ramp(sk, 0.1, 0.3, T=0.5), crossfade=0.0)
    q.step(1)
    assert g.finished and q.pose[d] == pytest.approx(0.3)


def test_action_time_and_envelope_values():
    at = ActionTime(10, 1.0, 2.0, 10.0, np.array([0.0, 0.5]))
    assert at.base(15) == pytest.approx(2.0) and at.body0(15) == pytest.approx(2.0)
    np.testing.assert_allclose(at.times(15), [2.0, 1.5])
    p = at.pausing(15)
    assert p.base(100) == pytest.approx(2.0) and p.resuming(100).base(110) == pytest.approx(4.0)
    assert at.reanchored(15, 1.0).base(25) == pytest.approx(3.0)
    e = Envelope.starting(0, 10.0, fade_in=1.0, ttl=2.0)
    assert e.value(5) == pytest.approx(0.5) and e.value(20) == 1.0
    e = e.due(21)
    assert e.stopping and e.stop_tick == 20 and e.value(25) == pytest.approx(0.5)
    assert e.over(30) and not e.over(29)
    with pytest.raises(AttributeError):
        e.fade_in = 3.0  # frozen


def test_events_in_closed_form_are_capped():
    # 10^6 loops and 2·10^6 marker passes in one step: counted, not enumerated
    t0 = time.perf_counter()
    got = passed(0.25, 1e6 + 0.25, 1.0, "repeat", [("a", 0.5), ("b", 0.75)], 100)
    assert time.perf_counter() - t0 < 0.5
    assert got.loops == 10**6 and len(got.listed) == 100 and got.unlisted == 3 * 10**6 - 100
    assert [e[1:3] for e in got.listed[:3]] == [("marker", "a"), ("marker", "b"), ("loop", None)]
    # few events: all listed, markers before the loop at the same instant
    got = passed(0.9, 2.1, 1.0, "repeat", [("end", 1.0)], 100)
    assert [(e[0], e[1]) for e in got.listed] == [(1.0, "marker"), (1.0, "loop"), (2.0, "marker"), (2.0, "loop")]
    got = passed(0.0, 3.5, 1.0, "ping-pong", [("q", 0.25)], 100)
    assert [e[0] for e in got.listed if e[1] == "marker"] == [0.25, 1.75, 2.25] and got.loops == 3
    assert passed(None, 0.0, 1.0, "once", [("start", 0.0)], 10).listed == [(0.0, "marker", "start", 0)]


def test_fast_action_posts_a_bounded_number_of_events(scene):
    sk = scene.skeleton
    a = ramp(sk, T=0.01, loop="repeat")
    a.add_marker("m", 0.005)
    p = varteng.Player(scene, rate=1)
    p.play(a, speed=limits.MAX_SPEED)
    t0 = time.perf_counter()
    p.step(3)
    assert time.perf_counter() - t0 < 2.0
    ev = p.poll_events()
    skipped = [e for e in ev if e.kind == "skipped"]
    assert len(skipped) == 3 and len(ev) <= 3 * (limits.MAX_EVENTS_PER_TICK + 1)
    loops = [e.detail for e in ev if e.kind == "loop"]
    assert loops[-1] > limits.MAX_EVENTS_PER_TICK  # the count includes the loops not listed
    assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()


def test_jit_argument_is_checked(scene):
    with pytest.raises(VartengError, match="jit"):
        varteng.Player(scene, jit="yes")
