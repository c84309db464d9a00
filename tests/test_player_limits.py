"""Issue 10, the player side: every API argument is checked at the call (a VartengError naming
it), work per call is bounded whatever the numbers, and no sequence of calls makes a non-finite
pose or world matrix."""

import math
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import varteng
from varteng import limits
from varteng.errors import VartengError
from varteng.runtime import DofMovement, JointMovement, JointMoverAction, KeyframeAction, Noise, Settings


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def ramp(sk, T=1.0, loop="once"):
    a = KeyframeAction(name="ramp", loop=loop, settings=Settings(interpolation="linear"), skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.2)
    a.add_key("R_armJoint", "FLEX", T, 0.8)
    return a


BAD = [math.nan, math.inf, -math.inf, 1e308, "1", None]


@pytest.mark.parametrize("kw", [dict(rate=1e-300), dict(rate=math.nan), dict(bodies=10_000_000), dict(bodies=0),
                                dict(seed=-1), dict(seed=1.5), dict(dtype="int32"), dict(dtype=np.float16),
                                dict(dtype=object), dict(dtype=complex), dict(rate="60"), dict(bodies=None)])
def test_player_arguments(scene, kw):
    t0 = time.perf_counter()
    with pytest.raises(VartengError, match=next(iter(kw))):
        varteng.Player(scene, **kw)
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("name", ["weight", "speed", "fade", "ttl", "offset", "priority", "reload_fade"])
@pytest.mark.parametrize("value", BAD)
def test_play_arguments(scene, name, value):
    p = varteng.Player(scene)
    if name == "ttl" and value is None:
        return  # no time to live
    with pytest.raises(VartengError, match=name):
        p.play(ramp(scene.skeleton), **{name: value})
    assert p.handles == []


def test_handle_and_player_calls(scene):
    sk = scene.skeleton
    p = varteng.Player(scene)
    h = p.play(ramp(sk, loop="repeat"))
    for value in BAD:
        for call, name in ((h.set_speed, "speed"), (h.seek, "seek"), (h.stop, "fade"), (p.advance, "seconds")):
            with pytest.raises(VartengError, match=name):
                call(value)
        with pytest.raises(VartengError, match="weight"):
            h.weight = value
        with pytest.raises(VartengError, match="priority"):
            h.priority = value
        with pytest.raises(VartengError, match="n"):
            p.step(value)
    with pytest.raises(VartengError, match="mask weight"):
        p.play(ramp(sk), mask={"R_armJoint": math.nan})
    with pytest.raises(VartengError, match="pose"):
        p.set_pose(np.full(sk.n_dofs, np.nan))
    with pytest.raises(VartengError, match="shape"):
        p.set_pose(np.zeros(5))
    t0 = time.perf_counter()
    with pytest.raises(VartengError):
        h.seek(1e308)  # returns at once (it never returned)
    assert time.perf_counter() - t0 < 0.1
    assert h.playing and np.isfinite(p.pose).all()


def test_noise_work_does_not_grow_with_one_over_length(scene):
    sk = scene.skeleton
    poses = []
    for length in (1e-8, 1e12, 1e-320, 0.25):
        jm = JointMoverAction("n", cycle=True, skeleton=sk, movements=[JointMovement(
            "R_armJoint", 1.0, "linear", [DofMovement("FLEX", 0.0, 1.0, 0.7, noise=Noise(0.02, length))])])
        p = varteng.Player(scene, rate=30, bodies=50)
        t0 = time.perf_counter()
        p.play(jm)
        p.step(40)
        assert time.perf_counter() - t0 < 5.0
        assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()
        poses.append(p.pose.copy())
    d = sk.dof_index("R_armJoint", "FLEX")
    assert np.ptp(poses[3][:, d]) > 0  # noise differs per body


def test_a_movement_of_5e_324_seconds_is_instant(scene):
    sk = scene.skeleton
    jm = JointMoverAction("tiny", skeleton=sk, movements=[JointMovement(
        "R_armJoint", 1.0, "linear", [DofMovement("FLEX", 0.0, 5e-324, 0.7)])])
    p = varteng.Player(scene, rate=60)
    p.play(jm)
    for _ in range(20):
        p.step()
        assert np.isfinite(p.pose).all()
    assert p.pose[sk.dof_index("R_armJoint", "FLEX")] == pytest.approx(0.7)


def test_scene_without_joints_plays(tmp_path):
    path = tmp_path / "ball.xml"
    path.write_text('<scene description="ball"><node><sphere description="ball">'
                    '<radius value="0.1"/><material r="200" g="0" b="0"/></sphere></node></scene>')
    p = varteng.Player(varteng.load_scene(path), bodies=3)
    p.step(3)
    assert p.pose.shape == (3, 0) and p.world.shape == (3, 0, 4, 4)


calls = st.one_of(
    st.tuples(st.just("play"), st.sampled_from(["weight", "speed", "fade", "offset", "ttl", "priority"]),
              st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10))),
    st.tuples(st.just("seek"), st.just(None), st.floats(allow_nan=True, allow_infinity=True)),
    st.tuples(st.just("set_speed"), st.just(None), st.floats(allow_nan=True, allow_infinity=True)),
    st.tuples(st.just("weight"), st.just(None), st.floats(allow_nan=True, allow_infinity=True)),
    st.tuples(st.just("stop"), st.just(None), st.floats(allow_nan=True, allow_infinity=True)),
    st.tuples(st.just("step"), st.just(None), st.integers(0, 3)),
    st.tuples(st.just("advance"), st.just(None), st.floats(0, 0.1)),
    st.tuples(st.just("set_pose"), st.just(None), st.floats(allow_nan=True, allow_infinity=True)),
    st.tuples(st.just("pause"), st.just(None), st.just(0.0)),
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(calls, min_size=1, max_size=8))
def test_no_call_sequence_makes_a_non_finite_pose(scene, seq):
    sk = scene.skeleton
    p = varteng.Player(scene, rate=30, bodies=2, jit=False)
    act = ramp(sk, T=0.5, loop="ping-pong")
    act.add_marker("m", 0.25)
    h = p.play(act)
    for what, arg, value in seq:
        try:
            if what == "play":
                h = p.play(act, **{arg: value})
            elif what == "weight":
                h.weight = value
            elif what == "set_pose":
                p.set_pose(np.full(sk.n_dofs, value))
            elif what == "pause":
                h.pause() if not h.paused else h.resume()
            else:
                target = p if what in ("step", "advance") else h
                getattr(target, what)(value)
        except VartengError:
            pass
        assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()
    p.step(2)
    assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()
    assert len(p.poll_events()) <= 12 * (limits.MAX_EVENTS_PER_TICK + 2)


def test_action_edits_are_bounded(scene):
    a = ramp(scene.skeleton, loop="repeat")
    p = varteng.Player(scene)
    p.play(a)
    for call, name in ((a.set_duration, "duration"), (a.set_speed, "speed")):
        for value in (1e308, math.nan, "2"):
            with pytest.raises(VartengError, match=name):
                call(value)
    with pytest.raises(VartengError, match="key time"):
        a.add_key("R_armJoint", "FLEX", 1e308, 0.5)
    p.step(3)
    assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()


def test_subnormal_fades_and_key_spacing_stay_finite(scene):
    sk = scene.skeleton
    a = ramp(sk)
    with pytest.raises(VartengError, match="already has a key at 0.0 s"):
        a.add_key("R_armJoint", "FLEX", 5e-324, 0.5)  # key times snap to the 1e-6 s grid: onto the key at 0
    a.add_key("R_armJoint", "FLEX", 1e-6, 0.5)  # the closest two keys can be: one grid step apart
    p = varteng.Player(scene, rate=60)
    h = p.play(a, fade=5e-324)
    p.step(2)
    h.stop(fade=5e-324)
    p.step(2)
    assert not h.playing and np.isfinite(p.pose).all() and np.isfinite(p.world).all()
