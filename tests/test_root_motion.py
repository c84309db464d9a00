"""Root motion in the player: accumulation across loops, replay, seek/pause/speed, blends, modes,
placement, and the numba kernels against their numpy reference."""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng.errors import VartengError
from varteng.runtime import root as rt


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


def travelling(scene, speed=1.3, turn=0.0, bob=0.02, keys=23, length=1.1, name="travel"):
    """The built-in walk's DOFs with a root channel going ``speed`` m/s forward, turning ``turn``
    degrees a loop, bobbing ``bob`` m twice a loop."""
    act = varteng.walk_action(scene, root=False)
    act.name = name
    for i in range(keys):
        t = length * i / (keys - 1)
        act.set_root_key(t, (0.0, bob * np.cos(4 * np.pi * t / length), speed * t),
                         rt.quat_from_euler(turn * t / length, 0, 0))
    return act


def still(scene, name="stop"):
    """A standing action with a root channel at identity."""
    act = varteng.walk_action(scene, root=False)
    act.name = name
    act.set_root_key(0.0)
    act.set_root_key(act.length)
    return act


def positions(player, n):
    out = []
    for _ in range(n):
        player.step()
        out.append(player.root[..., :3, 3].copy())
    return np.array(out)


def test_root_motion_accumulates_exactly_across_100_loops(scene):
    p = varteng.Player(scene, rate=60)
    h = p.play(travelling(scene))
    assert h.root_motion == "apply"
    per_loop = 66  # 1.1 s at 60 Hz
    z = [float(p.root[2, 3])]
    for _ in range(100):
        p.step(per_loop)
        z.append(float(p.root[2, 3]))
    z = np.array(z)
    one = z[1] - z[0]
    assert one == pytest.approx(1.3 * 1.1, abs=1e-12)
    np.testing.assert_allclose(z - z[0], one * np.arange(101), rtol=0, atol=1e-9)
    # the bob comes back every loop (it is not accumulated)
    assert p.root[1, 3] == pytest.approx(0.02, abs=1e-12)


def test_a_turning_loop_walks_a_circle(scene):
    p = varteng.Player(scene, rate=60)
    p.play(travelling(scene, turn=36.0))  # ten loops a full turn
    start = p.root.copy()
    p.step(66 * 10)
    np.testing.assert_allclose(p.root, start, atol=1e-9)


def test_replay_is_bit_identical_and_jit_equals_numpy(scene, monkeypatch):
    def run(bodies, no_jit):
        if no_jit:
            monkeypatch.setattr(rt, "JIT_MIN_BODIES", 10**9)
        else:
            monkeypatch.setattr(rt, "JIT_MIN_BODIES", 1)
        p = varteng.Player(scene, rate=60, bodies=bodies)
        p.set_root(np.random.default_rng(1).uniform(-5, 5, (bodies, 3)) * [1, 0, 1],
                   yaw=np.random.default_rng(2).uniform(-180, 180, bodies))
        p.play(travelling(scene, turn=20.0), offset=-np.random.default_rng(3).uniform(0, 1.1, bodies))
        return positions(p, 200), p.root.copy()

    a, ra = run(70, False)
    b, rb = run(70, False)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ra, rb)
    c, rc = run(70, True)
    np.testing.assert_allclose(a, c, atol=1e-9)
    np.testing.assert_allclose(ra, rc, atol=1e-9)


def test_seek_pause_and_speed_keep_the_root_continuous(scene):
    p = varteng.Player(scene, rate=60)
    h = p.play(travelling(scene))
    step = 1.3 / 60
    z = list(positions(p, 30)[:, 2])
    h.seek(0.9)
    z += list(positions(p, 30)[:, 2])
    h.pause()
    z += list(positions(p, 10)[:, 2])
    h.resume()
    h.set_speed(2.0)
    z += list(positions(p, 30)[:, 2])
    h.seek(0.1)
    z += list(positions(p, 30)[:, 2])
    dz = np.diff(z)
    assert dz.min() >= -1e-12                 # never back
    assert dz.max() <= 2 * step + 1e-9        # never more than a tick at the speed it plays
    assert np.sum(np.abs(dz) < 1e-15) >= 9    # paused: still


def test_walk_to_stop_crossfade_moves_the_root_continuously(scene):
    p = varteng.Player(scene, rate=60)
    walk = p.play(travelling(scene))
    z = list(positions(p, 40)[:, 2])
    p.crossfade(walk, still(scene), 0.5)
    z += list(positions(p, 60)[:, 2])
    dz = np.diff(z)
    assert dz.max() <= 1.3 / 60 + 1e-9 and dz.min() >= -1e-12
    assert dz[-1] == pytest.approx(0.0, abs=1e-12)   # stopped
    # the speed ramps down smoothly over the fade: no step larger than the walk's own changes
    assert np.abs(np.diff(dz[40:70])).max() < 1.3 / 60 / 10


def test_modes_defaults_and_bad_arguments(scene):
    p = varteng.Player(scene)
    assert p.play(varteng.walk_action(scene, root=False)).root_motion == "in_place"
    assert p.play(varteng.walk_action(scene)).root_motion == "apply"  # the built-in walk travels
    assert p.play(travelling(scene)).root_motion == "apply"
    with pytest.raises(VartengError, match="root_motion"):
        p.play(travelling(scene), root_motion="teleport")
    with pytest.raises(VartengError, match="no root channel"):
        p.play(varteng.walk_action(scene, root=False), root_motion="apply")
    with pytest.raises(VartengError, match="contradict"):
        p.play(travelling(scene), root_motion="in_place", plant_feet=True)
    with pytest.raises(VartengError, match="contradict"):
        p.play(varteng.walk_action(scene, root=False), plant_feet=True)


def test_in_place_and_joint_mover_leave_the_root_alone(scene):
    p = varteng.Player(scene)
    p.play(travelling(scene), root_motion="in_place")
    p.play("examples/actions/wave.xml", priority=2)
    p.step(100)
    np.testing.assert_array_equal(p.root, np.eye(4))
    np.testing.assert_array_equal(p.world, p.local_world)


def test_world_is_root_times_local_world_and_joint_positions_follow(scene):
    p = varteng.Player(scene, bodies=3)
    p.set_root([[1.0, 0.0, 2.0], [0.0, 0.5, 0.0], [-3.0, 0.0, 0.0]], yaw=[0.0, 90.0, -45.0])
    p.play(travelling(scene))
    p.step(17)
    R = p.root
    np.testing.assert_allclose(p.world, np.matmul(R[:, None], p.local_world), atol=1e-12)
    jp = p.joint_positions()
    assert jp.shape == (3, scene.skeleton.n_joints, 3)
    np.testing.assert_allclose(jp, scene.skeleton.joint_positions(p.world), atol=1e-12)
    # body 1 faces +X (yaw 90°): its walk went along +X
    assert p.root[1, 0, 3] > 0.3 and abs(p.root[1, 2, 3]) < 1e-9
    with pytest.raises(VartengError, match="out of range"):
        p.set_root((0, 0, 0), body=5)
    with pytest.raises(VartengError, match="position"):
        p.set_root((0, np.nan, 0))


# -- per-body speeds ------------------------------------------------------------------------------

SPEEDS = np.array([0.5, 1.0, 2.0])  # one loop (66 ticks at speed 1) every 132, 66 and 33 ticks


def test_per_body_speeds_advance_phase_and_travel_proportionally(scene):
    p = varteng.Player(scene, rate=60, bodies=3)
    h = p.play(travelling(scene), speed=SPEEDS)
    np.testing.assert_array_equal(h.speed, SPEEDS)
    start = p.root[:, 2, 3].copy()
    p.step(132)  # 1, 2 and 4 loops
    np.testing.assert_allclose(h.body_times(), SPEEDS * 132 / 60, rtol=0, atol=1e-12)
    travel = p.root[:, 2, 3] - start
    np.testing.assert_allclose(travel, 1.3 * 1.1 * np.array([1.0, 2.0, 4.0]), rtol=0, atol=1e-9)
    # the pose follows each body's own time: body 1 at 2 loops, body 2 at 4 show the start pose
    q = varteng.Player(scene, rate=60, bodies=3)
    q.play(travelling(scene))
    np.testing.assert_allclose(p.pose[1], q.pose[0], atol=1e-9)
    np.testing.assert_allclose(p.pose[2], q.pose[0], atol=1e-9)


def test_per_body_root_motion_accumulates_exactly_across_100_loops(scene):
    p = varteng.Player(scene, rate=60, bodies=3)
    p.play(travelling(scene), speed=SPEEDS)
    z = [p.root[:, 2, 3].copy()]
    for _ in range(100):
        p.step(132)
        z.append(p.root[:, 2, 3].copy())
    z = np.array(z) - z[0]
    loops = np.arange(101)[:, None] * np.array([1.0, 2.0, 4.0])
    np.testing.assert_allclose(z, 1.3 * 1.1 * loops, rtol=0, atol=1e-9)


def test_per_body_speeds_in_a_crowd_kernel_equal_the_numpy_stages(scene):
    rng = np.random.default_rng(4)
    n = 70  # the root and contact kernels run from 64 bodies
    speeds = rng.uniform(0.6, 1.4, n)
    off = -rng.uniform(0, 1.1, n)
    runs = []
    for jit in (None, False):
        p = varteng.Player(scene, rate=60, bodies=n, jit=jit)
        h = p.play(varteng.walk_action(scene), speed=speeds, offset=off)
        p.track_contacts()
        p.step(50)
        h.set_speed(speeds[::-1].copy())  # a change of per-body speeds keeps each body's time continuous
        before = h.body_times()
        p.step(1)
        np.testing.assert_allclose(h.body_times() - before, speeds[::-1] / 60, rtol=0, atol=1e-12)
        p.step(49)
        runs.append((p.pose.copy(), p.root.copy(), p.contacts.down.copy()))
    (pa, ra, da), (pb, rb, db) = runs
    np.testing.assert_allclose(pa, pb, atol=1e-9)
    np.testing.assert_allclose(ra, rb, atol=1e-9)
    np.testing.assert_array_equal(da, db)


def test_per_body_speeds_seek_pause_and_a_scalar_speed(scene):
    p = varteng.Player(scene, rate=60, bodies=3)
    h = p.play(travelling(scene), speed=SPEEDS, offset=[0.0, -0.2, -0.4])
    p.step(30)
    lag = h.body_times()[0] - h.body_times()
    h.seek(0.3)  # body 0 jumps; the others keep their lag behind it
    np.testing.assert_allclose(h.body_times(), 0.3 - lag, atol=1e-12)
    h.pause()
    t = h.body_times()
    root = p.root.copy()
    p.step(10)
    np.testing.assert_array_equal(h.body_times(), t)
    np.testing.assert_array_equal(p.root, root)
    h.resume()
    h.set_speed(1.0)  # a scalar: every body at one speed again
    assert h.speed == 1.0
    p.step(6)
    np.testing.assert_allclose(h.body_times() - t, 0.1, atol=1e-12)


@pytest.mark.parametrize("bad, message", [
    ([1.0, np.nan, 1.0], "finite"),
    ([1.0, -0.5, 1.0], "between 0 and"),
    ([1.0, 1.0], r"one value per body \(3\)"),
    ([[1.0, 1.0, 1.0]], r"one value per body \(3\)"),
    (["a", "b", "c"], "real numbers"),
    (None, "number"),
    (float("inf"), "speed"),
])
def test_bad_per_body_speeds_name_the_argument(scene, bad, message):
    p = varteng.Player(scene, bodies=3)
    with pytest.raises(VartengError, match="speed") as e:
        p.play(travelling(scene), speed=bad)
    assert e.match(message)
    assert not p.handles  # nothing started
    h = p.play(travelling(scene), speed=SPEEDS)
    with pytest.raises(VartengError, match="speed"):
        h.set_speed(bad)
    np.testing.assert_array_equal(h.speed, SPEEDS)  # unchanged


def _kernels(monkeypatch, jit: bool) -> None:
    """The root and contact kernels (and FK in many chunks) for any crowd size, or the numpy
    stages only."""
    from varteng.runtime import contacts as ct
    from varteng.scene import fk

    monkeypatch.setattr(fk, "PARALLEL_MIN", 16 if jit else 10**9)  # many chunks
    monkeypatch.setattr(ct, "JIT_MIN_BODIES", 1 if jit else 10**9)
    monkeypatch.setattr(rt, "JIT_MIN_BODIES", 1 if jit else 10**9)


def test_root_and_contacts_in_the_kernels_chunks_equal_the_numpy_reference(scene, monkeypatch):
    """The fused pass (root stage and contact update on each chunk of bodies after its FK, on
    two threads) gives the numpy stages' roots, contacts and foot events, across loops and a
    seek."""
    def crowd(jit):
        _kernels(monkeypatch, jit)
        n = 150
        rng = np.random.default_rng(8)
        p = varteng.Player(scene, rate=60, bodies=n, jit=None if jit else False)
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        h = p.play(varteng.walk_action(scene), offset=-rng.uniform(0, 1.1, n), speed=rng.uniform(0.8, 1.2, n))
        c = p.track_contacts()
        roots, downs, events = [], [], []
        for i in range(80):
            if i == 45:  # a seek: one tick of the numpy stage, then the kernel again (its loop counts anew)
                h.seek(0.7)
            p.step()
            roots.append(p.root.copy())
            downs.append(c.down.copy())
            events += [(e.tick, e.kind, e.name, tuple(e.detail.bodies)) for e in p.poll_events()
                       if e.kind.startswith("foot")]
        return np.array(roots), np.array(downs), events, c, p.jit_ticks

    ra, da, ea, ca, ja = crowd(True)
    rb, db, eb, cb, jb = crowd(False)
    assert ja == 80 and jb == 0
    np.testing.assert_allclose(ra, rb, atol=1e-9)
    np.testing.assert_array_equal(da, db)
    assert ea == eb and len(ea) > 20
    np.testing.assert_allclose(ca.slip, cb.slip, atol=1e-6)
    np.testing.assert_allclose(ca.anchor, cb.anchor, atol=1e-6)
    np.testing.assert_allclose(ca.lowest, cb.lowest, atol=1e-6)


def test_root_and_contact_kernels_give_the_same_bits_on_one_and_two_threads(scene, monkeypatch):
    """Bodies are independent and each chunk's root and contact work runs on the thread of its
    FK: one FK thread and two give the same roots, contacts and foot events, bit for bit (the
    events' bodies in the same order though two threads list their changes chunk by chunk)."""
    from varteng.scene import fk

    def crowd(threads):
        _kernels(monkeypatch, True)
        monkeypatch.setattr(fk, "CHUNKS_PER_THREAD", 3)  # chunks of unequal counts per thread
        fk.set_threads(threads)
        n = 170
        rng = np.random.default_rng(12)
        p = varteng.Player(scene, rate=60, bodies=n)
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        p.play(varteng.walk_action(scene), offset=-rng.uniform(0, 1.1, n), speed=rng.uniform(0.8, 1.2, n))
        c = p.track_contacts()
        out, events = [], []
        for i in range(70):
            if i == 35:
                p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
            p.step()
            out.append(np.concatenate([p.root.reshape(-1), c.lowest.reshape(-1), c.slip.reshape(-1),
                                       c.down.reshape(-1)]))
            events += [(e.tick, e.kind, e.name, tuple(e.detail.bodies), e.detail.positions.tobytes())
                       for e in p.poll_events() if e.kind.startswith("foot")]
        return np.array(out), events, p.jit_ticks

    try:
        a, ea, ja = crowd(1)
        b, eb, jb = crowd(2)
    finally:
        fk.reset_threads()
    assert ja == jb == 70
    np.testing.assert_array_equal(a, b)
    assert ea == eb and len(ea) > 20


def test_the_root_kernel_takes_each_body_s_time_from_the_action_clock_bit_for_bit():
    """step_track computes every body's action time itself from the clock (the ticking thread no
    longer does): the same bits as ActionTime.times (with per-body speeds within an ulp of the
    larger term: the kernel may fuse their multiply and add); and it keeps the held lift and
    clears ``fresh`` as the stage did after it."""
    from varteng.runtime import _root_jit
    from varteng.runtime.timing import ActionTime

    rng = np.random.default_rng(5)
    B = 300
    track = rt.TrajectoryTrack(rt.RootTrack([rt.RootKey(0.0, (0.0, 0.01, 0.0)), rt.RootKey(1.1, (0.0, 0.03, 1.4))],
                                            1.1), "repeat")
    for scales in (None, rng.uniform(0.0, 3.0, B)):
        at = ActionTime(7, 0.37, 1.3, 60.0, rng.uniform(-2.0, 0.5, B), scales=scales)
        for tick in (7, 8, 311, 10**6 + 3):
            pos, heading, lift, lift_state = np.zeros((B, 3)), np.zeros(B), np.zeros(B), np.full(B, 9.0)
            fresh = np.ones(B, dtype=bool)
            prev_L = np.zeros(B)
            clock = (np.array(at.clock(tick)), at.offsets, np.zeros(0) if scales is None else scales)
            _root_jit.step_track(*track.track.kernel_keys(), False, 1, track.length, track.loop_step, *clock,
                                 prev_L, np.full(B, np.nan), np.zeros((B, 3)), pos, heading, lift, lift_state,
                                 np.zeros((0, 4)), np.zeros((0, 4)), fresh, np.full((B, 3), np.nan), np.zeros((0, 3)),
                                 0, B)
            if scales is None:
                np.testing.assert_array_equal(prev_L, at.times(tick))
            else:  # one rounding fewer: at most an ulp of the larger term apart
                base, anchor, elapsed = at.clock(tick)
                terms = np.abs(anchor - at.offsets) + np.abs(elapsed * scales)
                assert np.all(np.abs(prev_L - at.times(tick)) <= np.spacing(terms))
            np.testing.assert_array_equal(lift_state, lift)
            assert not fresh.any()


def _tilting(scene, turn=40.0, length=1.1, keys=23):
    """A walk whose root channel travels, turns ``turn`` degrees a loop and rocks its pitch and
    roll (a root that tilts)."""
    act = varteng.walk_action(scene, root=False)
    act.name = "tilting"
    for i in range(keys):
        t = length * i / (keys - 1)
        w = 2 * np.pi * t / length
        act.set_root_key(t, (0.05 * np.sin(w), 0.02 * np.cos(2 * w), 1.2 * t),
                         rt.quat_from_euler(turn * t / length, 4.0 * np.sin(w), 3.0 * np.cos(w)))
    return act


@pytest.mark.parametrize("kind", ["one key", "turning and tilting", "straight"])
def test_root_and_contact_kernels_equal_numpy_for_one_key_and_tilting_channels(scene, monkeypatch, kind):
    """The kernels' cases beside the straight walk of the test above: a root channel of one key
    (sampled as two equal keys), a root that turns and tilts (the contacts' tilted branch), and
    in each, the straight walk too, bodies placed again mid-walk (every heading changes from
    outside the kernels: their cached cosines follow). Roots, contacts and foot events equal
    the numpy stages'."""

    def action():
        if kind == "straight":
            return varteng.walk_action(scene)
        if kind == "one key":
            act = varteng.walk_action(scene, root=False)
            act.set_root_key(0.0, (0.0, 0.02, 0.0), rt.quat_from_euler(15.0, 4.0, -2.0))
            return act
        return _tilting(scene)

    def crowd(jit):
        _kernels(monkeypatch, jit)
        n = 40
        rng = np.random.default_rng(11)
        p = varteng.Player(scene, rate=60, bodies=n, jit=None if jit else False)
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        p.play(action(), offset=-rng.uniform(0, 1.1, n), root_motion="apply")
        c = p.track_contacts()
        roots, downs, lows, events = [], [], [], []
        for i in range(90):
            if i == 45:
                p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
            p.step()
            roots.append(p.root.copy())
            downs.append(c.down.copy())
            lows.append(c.lowest.copy())
            events += [(e.tick, e.kind, e.name, tuple(e.detail.bodies)) for e in p.poll_events()
                       if e.kind.startswith("foot")]
        return np.array(roots), np.array(downs), np.array(lows), events

    ra, da, la, ea = crowd(True)
    rb, db, lb, eb = crowd(False)
    np.testing.assert_allclose(ra, rb, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(da, db)
    np.testing.assert_allclose(la, lb, rtol=0, atol=1e-6)
    assert ea == eb and len(ea) >= 4
    if kind == "one key":  # one key: the body keeps its placement, lifted and tilted by the key
        np.testing.assert_allclose(ra[-1][:, 1, 3], ra[-1][:, 1, 3].mean(), atol=1e-12)


@pytest.mark.parametrize("into", ["a faster walk", "a stop"])
def test_crossfades_with_root_motion_in_the_blend_kernel_equal_the_numpy_reference(scene, monkeypatch, into):
    """Two actions applying their root channels at once (a crossfade, partial weights, bodies
    that have not started the second action yet: negative offsets) go through the blend kernel
    in the fused pass's chunks and give the numpy stage's roots, contacts and foot events; the
    root moves continuously (no jump beyond a tick's travel at the faster walk's speed)."""
    from varteng.runtime import _root_jit

    calls = []
    blend = _root_jit.blend_roots

    def counted(*args):
        calls.append(args[-1] - args[-2])  # the chunk's bodies
        blend(*args)

    def crowd(jit):
        _kernels(monkeypatch, jit)
        monkeypatch.setattr(_root_jit, "blend_roots", counted)
        n = 120
        rng = np.random.default_rng(21)
        p = varteng.Player(scene, rate=60, bodies=n, jit=None if jit else False)
        p.set_root(rng.uniform(-3, 3, (n, 3)) * [1, 0, 1], yaw=rng.uniform(-180, 180, n))
        h = p.play(travelling(scene), offset=-rng.uniform(0, 1.1, n), speed=rng.uniform(0.8, 1.2, n))
        c = p.track_contacts()
        roots, downs, events = [], [], []
        for i in range(100):
            if i == 20:
                second = travelling(scene, speed=1.6, name="faster") if into == "a faster walk" else still(scene)
                p.crossfade(h, second, 1.0, offset=-rng.uniform(0, 0.3, n))
            p.step()
            roots.append(p.root.copy())
            downs.append(c.down.copy())
            events += [(e.tick, e.kind, e.name, tuple(e.detail.bodies)) for e in p.poll_events()
                       if e.kind.startswith("foot")]
        return np.array(roots), np.array(downs), events

    ra, da, ea = crowd(True)
    assert sum(calls) >= 55 * 120  # the blend kernel moved every body on the crossfade's ticks
    n_kernel = len(calls)
    rb, db, eb = crowd(False)
    assert len(calls) == n_kernel   # and the numpy stage alone the second time
    np.testing.assert_allclose(ra, rb, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(da, db)
    assert ea == eb and len(ea) > 20
    step = np.linalg.norm(np.diff(ra[:, :, :3, 3], axis=0)[..., [0, 2]], axis=-1)
    assert step.max() <= 1.6 * 1.2 / 60 + 1e-9
