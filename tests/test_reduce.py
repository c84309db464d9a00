"""Keyframe reduction: the error bound holds in world space (measured here with FK on the reduced
action as the engine samples it), a 120 fps capture shrinks tenfold at 1 cm, tolerance 0 keeps
exactly the keys that matter, and the original action is never touched."""

from __future__ import annotations

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.cli import main
from varteng.interop import curves
from varteng.interop.reduce import reduce, reduce_action
from varteng.runtime import KeyframeAction
from varteng.runtime.keyframe import Channel, Key


@pytest.fixture(scope="module")
def hum():
    return varteng.humanoid()


def capture(scene, seconds=2.2, fps=120.0):
    """The built-in walk sampled at ``fps``: every DOF keyed every frame, linear."""
    sk = scene.skeleton
    times = np.arange(round(seconds * fps) + 1) / fps
    d = curves.sample(varteng.walk_action(scene), sk, times)
    return curves.dense_action("walk120", times, d.pose, sk.dof_names), d


def engine_points(scene, act, times):
    """Joint and end points of ``act`` at ``times`` through the compiled clip (the player's sampling)."""
    sk = scene.skeleton
    pose = np.broadcast_to(sk.rest_pose(), (len(times), sk.n_dofs)).copy()
    clip = act.compile(sk)
    vals, _ = clip.sample(np.asarray(times))
    pose[:, clip.dofs] = vals
    root = curves.root_matrices(act, np.asarray(times))
    return curves.world_points(sk, pose, root)


def test_120fps_capture_reduces_tenfold_within_1cm(hum):
    act, d = capture(hum)
    before = act.copy()
    r = reduce_action(hum, act, 0.01)
    assert act == before  # untouched
    n_before = sum(len(c.keys) for c in act.channels.values())
    n_after = sum(len(c.keys) for c in r.action.channels.values())
    assert r.keys_before == n_before and r.keys_after == n_after
    assert n_before >= 10 * n_after
    # measured independently: the reduced action sampled by the engine, at every frame and between
    t = np.linspace(0.0, act.length, 4 * d.times.size)
    err = np.linalg.norm(engine_points(hum, r.action, t) - engine_points(hum, act, t), axis=2)
    assert err.max() <= 0.01 + 1e-9
    assert r.max_error <= 0.01 + 1e-9
    kinds = {k.interpolation for c in r.action.channels.values() for k in c.keys}
    assert "hermite" in kinds  # fitted tangents where they save keys
    r.action.validate()


def test_tolerance_zero_keeps_every_key_that_matters(hum):
    sk = hum.skeleton
    act = KeyframeAction(name="ramps", skeleton=sk)
    t = [i / 10 for i in range(11)]
    # a constant channel, a straight ramp (its inner keys say nothing), a ramp with corners at 0.3, 0.7
    act.channels[("L_armJoint", "FLEX")] = Channel([Key(x, 0.4) for x in t])
    act.channels[("R_armJoint", "FLEX")] = Channel([Key(x, 0.2 + 0.05 * i) for i, x in enumerate(t)])
    bent = [0.10, 0.11, 0.12, 0.13, 0.125, 0.12, 0.115, 0.11, 0.12, 0.13, 0.14]
    act.channels[("L_legJoint", "FLEX")] = Channel([Key(x, v) for x, v in zip(t, bent, strict=True)])
    r = reduce_action(hum, act, 0.0)
    assert r.max_error <= 1e-9
    assert [k.time for k in r.action.keys("L_legJoint", "FLEX")] == [0.0, 0.3, 0.7, 1.0]
    assert len(r.action.keys("L_armJoint", "FLEX")) == 1
    ts = np.linspace(0, 1, 201)
    assert np.abs(engine_points(hum, r.action, ts) - engine_points(hum, act, ts)).max() <= 1e-9
    # and with a tolerance the corners go too, within it
    loose = reduce_action(hum, act, 0.05)
    assert loose.keys_after < r.keys_after and loose.max_error <= 0.05


def test_sparse_spline_action_is_checked_between_its_keys(hum):
    walk = varteng.walk_action(hum, root=False)  # catmull-rom through 9 keys: the error lives between them
    r = reduce_action(hum, walk, 0.002)
    ts = np.linspace(0, walk.length, 500)
    err = np.linalg.norm(engine_points(hum, r.action, ts) - engine_points(hum, walk, ts), axis=2)
    assert err.max() <= 0.002 + 1e-6  # samples finer than the reduction's own 1/120 s grid
    assert r.keys_after <= r.keys_before


def test_root_channel_is_kept_within_the_bound(hum):
    act, d = capture(hum, seconds=1.0)
    n = d.times.size
    pos = np.stack([np.linspace(0, 1.2, n), 0.02 * np.sin(d.times * 12), np.zeros(n)], axis=1)
    yaw = np.radians(40 * d.times)
    rot = np.stack([np.zeros(n), np.sin(yaw / 2), np.zeros(n), np.cos(yaw / 2)], axis=1)
    act = curves.dense_action("moving", d.times, d.pose, hum.skeleton.dof_names, pos, rot)
    r = reduce_action(hum, act, 0.005)
    assert 1 < len(r.action.root) < n
    t = np.linspace(0, act.length, 3 * n)
    err = np.linalg.norm(engine_points(hum, r.action, t) - engine_points(hum, act, t), axis=2)
    assert err.max() <= 0.005 + 1e-9


def test_bad_tolerance_and_cli(hum, tmp_path, capsys):
    act, _ = capture(hum, seconds=0.5)
    with pytest.raises(VartengError, match="tolerance"):
        reduce(hum, act, -1.0)
    with pytest.raises(VartengError, match="tolerance"):
        reduce(hum, act, float("nan"))
    src = tmp_path / "walk120.xml"
    act.save(src)
    out = tmp_path / "small.xml"
    assert main(["reduce", str(src), "-o", str(out), "--tolerance", "0.005"]) == 0
    assert "keys" in capsys.readouterr().out
    small = varteng.load_action(out, hum)
    assert sum(len(c.keys) for c in small.channels.values()) * 5 < sum(len(c.keys) for c in act.channels.values())
    assert main(["reduce", str(src), "-o", str(out), "--tolerance", "-2"]) == 1


def test_reduce_method_on_the_action(hum):
    act, _ = capture(hum, seconds=1.0)
    small = act.reduce(hum, 0.01)
    assert isinstance(small, KeyframeAction) and small is not act
    assert sum(len(c.keys) for c in small.channels.values()) * 10 <= sum(len(c.keys) for c in act.channels.values())


def moving_capture(scene, seconds=1.0):
    """The 120 fps walk with a root that moves and turns, and a DOF stepping across ±180° twice."""
    act, d = capture(scene, seconds=seconds)
    sk = scene.skeleton
    n = d.times.size
    pos = np.stack([np.linspace(0, 1.2, n), 0.02 * np.sin(d.times * 12), np.zeros(n)], axis=1)
    yaw = np.radians(40 * d.times)
    rot = np.stack([np.zeros(n), np.sin(yaw / 2), np.zeros(n), np.cos(yaw / 2)], axis=1)
    wrap = np.zeros((n - 1, sk.n_dofs), dtype=bool)
    c = sk.dof_index("L_armJoint", "TWIST")
    wrap[[n // 3, 2 * n // 3], c] = True
    return curves.dense_action("moving", d.times, d.pose, sk.dof_names, pos, rot, wrap=wrap), d


def test_jit_and_numpy_checks_find_the_same_keys(hum):
    act, _ = moving_capture(hum)
    for tol in (0.0, 0.005, 0.02):
        fast = reduce_action(hum, act, tol, jit=True)
        ref = reduce_action(hum, act, tol, jit=False)
        assert np.array_equal(fast.times, ref.times)
        assert fast.action == ref.action
        assert fast.keys_after == ref.keys_after and abs(fast.max_error - ref.max_error) <= 1e-12
        assert fast.max_error <= tol + 1e-9


def test_capture_sampled_between_its_keys_as_the_clip_does(hum):
    act, d = moving_capture(hum, seconds=0.5)
    sk = hum.skeleton
    t = np.linspace(-0.01, act.length + 0.01, 7 * d.times.size)  # key times, between them, and outside
    t = np.union1d(t, d.times)
    got = curves.sample(act, sk, t).pose
    clip = act.compile(sk)
    want = np.broadcast_to(sk.rest_pose(), got.shape).copy()
    want[:, clip.dofs] = clip.sample(np.clip(t, 0.0, None))[0]
    assert np.abs(got - want).max() <= 1e-12
    c = sk.dof_index("L_armJoint", "TWIST")
    k = d.times.size // 3
    inside = (t > d.times[k]) & (t < d.times[k + 1])
    assert inside.any() and np.all(got[inside, c] == act.channels[("L_armJoint", "TWIST")].arrays().values[k])


def test_points_kernel_gives_the_numpy_numbers(hum):
    sk = hum.skeleton
    rng = np.random.default_rng(3)
    pose = rng.random((50, sk.n_dofs))
    q = rng.normal(size=(50, 4))
    root = curves.root_matrices(curves.dense_action("r", np.arange(50) / 10, pose, sk.dof_names,
                                                    rng.normal(size=(50, 3)), q), np.arange(50) / 10)
    world = sk.forward(pose)
    layout = curves.point_layout(sk)
    a = curves.points(world, root, layout, jit=True)
    b = curves.points(world, root, layout, jit=False)
    assert a.shape == (50, len(curves.point_names(sk)), 3)
    assert np.abs(a - b).max() <= 1e-12
    pts = curves.world_points(sk, pose, root)
    assert np.abs(pts[:, : sk.n_joints] - (root[:, None, :3, :3] @ sk.joint_positions(world)[..., None])[..., 0]
                  - root[:, None, :3, 3]).max() <= 1e-12


def test_dense_sampling_adds_no_midpoints_between_the_frames_of_a_capture():
    """A 120 fps capture's key times, snapped to the microsecond grid, lie 8,333 or 8,334 µs apart:
    each gap is one frame, sampled at its keys only (it once put a midpoint into every third
    frame); a sparse action's long segments are still divided."""
    from varteng.limits import snap_time

    times = [snap_time(k / 120.0) for k in range(241)]
    dense = KeyframeAction(name="dense", channels={("L_armJoint", "FLEX"): Channel([Key(t, 0.5) for t in times])})
    got = curves.sample_times(dense, step=1.0 / 120.0)
    np.testing.assert_array_equal(got, np.array(times))
    sparse = KeyframeAction(name="sparse", channels={("L_armJoint", "FLEX"): Channel([Key(0.0, 0.2), Key(0.1, 0.8)])})
    got = curves.sample_times(sparse, step=1.0 / 120.0)
    assert got.size == 13 and got[0] == 0.0 and np.allclose(np.diff(got), 0.1 / 12)
