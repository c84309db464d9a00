"""Motion as arrays, shared by the BVH reader, retargeting and keyframe reduction.

A *dense* motion is ``times`` (N,) seconds, ``pose`` (N, n_dofs) normalised DOF positions and a
root transform per time (N, 4, 4) (``world = root @ fk_world``, DESIGN.md "Root transform").
This module turns such arrays into a :class:`~varteng.runtime.keyframe.KeyframeAction` without a
Python object per array element more than the keys themselves, samples any keyframe action back
into arrays, and measures a body's *points* — every joint's pivot and the far end of the geometry
of each joint without child joints (a hand's tip, a foot's toe, the top of the head, a BVH End
Site) — in world space, the points whose error bounds reduction and retargeting report.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import VartengError
from ..limits import TIME_GRID
from ..runtime import interp
from ..runtime.keyframe import Channel, Key, KeyframeAction, Settings
from ..runtime.keyframe.model import NO_INTERPOLATION, snap_times
from ..runtime.root import IDENTITY, MAX_POSITION, RootKey, RootTrack, rigid_matrix


def make_key(time: float, value: float, interpolation: str | None = None, **params: float) -> Key:
    """A :class:`Key` from values already checked (finite time >= 0, value in [0, 1], a canonical
    interpolation name), without :meth:`KeyframeAction.add_key`'s checks and sorting."""
    return Key(time, value, interpolation, **params)


STEP = interp.CODES["step"]


def dense_action(name: str, times: np.ndarray, values: np.ndarray, dof_names: list[str],
                 root_position: np.ndarray | None = None, root_rotation: np.ndarray | None = None,
                 wrap: np.ndarray | None = None) -> KeyframeAction:
    """A keyframe action keying every channel at every time, linear between keys, its channels
    array-backed (:meth:`Channel.from_arrays`: no Key object is built).

    ``times`` (N,) s ascending, ``values`` (N, C) normalised positions in [0, 1] for the DOFs
    ``dof_names`` (``"joint.FLEX"``...), ``root_position`` (N, 3) m and ``root_rotation`` (N, 4)
    quaternions x y z w (either may be None), ``wrap`` (N-1, C) bool: segments that cross an
    angle's ±180° seam, made ``step`` so playback never sweeps the long way round."""
    t = np.asarray(times, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    act = KeyframeAction(name=name, loop="once", settings=Settings(interpolation="linear"))
    none = np.full(t.size, NO_INTERPOLATION, np.int8)
    stepping = np.zeros(len(dof_names), dtype=bool) if wrap is None else np.asarray(wrap).any(axis=0)
    plain = np.flatnonzero(~stepping)
    # the channels without a step share their times and codes: made and checked in one call
    made = dict(zip(plain.tolist(), Channel.many_from_arrays(t, v[:, plain].T, none) if plain.size else [],
                    strict=True))
    for c, dn in enumerate(dof_names):
        joint, _, dof = dn.rpartition(".")
        ch = made.get(c)
        if ch is None:
            codes = none.copy()
            codes[:-1][wrap[:, c]] = STEP
            ch = Channel.from_arrays(t, v[:, c], codes)
        act.channels[(joint, dof)] = ch
    if root_position is not None or root_rotation is not None:
        n = t.size
        pos = np.zeros((n, 3)) if root_position is None else np.asarray(root_position, dtype=np.float64)
        rot = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)) if root_rotation is None else np.asarray(root_rotation)
        act.root = root_keys(t, pos, rot)
    return act


def root_keys(times: np.ndarray, position: np.ndarray, rotation: np.ndarray | None = None) -> list[RootKey]:
    """Root keys at ``times`` (N,) s of ``position`` (N, 3) m and ``rotation`` (N, 4) quaternions
    x y z w (None: identity), checked as :class:`RootKey` checks one key — finite, time >= 0 (and
    snapped to the time grid),
    positions within MAX_POSITION, rotations of non-zero norm, normalised — but in numpy for all
    at once; the keys are then made without checking each again (a capture has thousands)."""
    t = snap_times(np.asarray(times, dtype=np.float64).reshape(-1))  # on the grid, as RootKey's
    n = t.size
    p = np.asarray(position, dtype=np.float64).reshape(n, 3)
    q = np.broadcast_to(IDENTITY, (n, 4)) if rotation is None else np.asarray(rotation, dtype=np.float64)
    q = q.reshape(n, 4)
    if not (np.isfinite(t).all() and (t >= 0).all()):
        raise VartengError(f"root key time {t[~(np.isfinite(t) & (t >= 0))][0]!r} must be a finite number of "
                           f"seconds >= 0")
    if not (np.isfinite(p).all() and np.isfinite(q).all()):
        raise VartengError("a root key position or rotation is not a finite number")
    if n and np.abs(p).max() > MAX_POSITION:
        raise VartengError(f"a root key position is more than {MAX_POSITION:g} m from the placement")
    norm = np.linalg.norm(q, axis=1)
    if not (norm > 1e-12).all():
        raise VartengError("a root key rotation is not a rotation (its norm is 0)")
    q = np.where((np.abs(norm - 1.0) > 1e-15)[:, None], q / norm[:, None], q)
    new, put = object.__new__, object.__setattr__
    out = []
    for ti, pi, qi in zip(t.tolist(), map(tuple, p.tolist()), map(tuple, q.tolist()), strict=True):
        k = new(RootKey)
        put(k, "time", ti)
        put(k, "position", pi)
        put(k, "rotation", qi)
        put(k, "line", None)
        out.append(k)
    return out


@dataclass
class Dense:
    """An action sampled at ``times`` (N,) s: ``pose`` (N, n_dofs) normalised positions (DOFs the
    action does not key hold their rest position) and ``root`` (N, 4, 4) root transforms."""

    times: np.ndarray
    pose: np.ndarray
    root: np.ndarray


def key_times(act: KeyframeAction) -> np.ndarray:
    """Every distinct key time of the action's DOF channels and root channel, sorted."""
    ts: list[np.ndarray] = []
    for c in act.channels.values():  # a capture's channels share one time array: sort it once
        t = c.times
        if not (ts and t.shape == ts[-1].shape and np.array_equal(t, ts[-1])):
            ts.append(t)
    ts.append(np.array([k.time for k in getattr(act, "root", []) or []], dtype=np.float64))
    return np.unique(np.concatenate(ts))


def _shared_times(act: KeyframeAction) -> np.ndarray | None:
    """The key times when every channel keys exactly the same times (a capture), else None."""
    first = None
    for c in act.channels.values():
        ts = c.times
        if first is None:
            first = ts
        elif not np.array_equal(ts, first):
            return None
    return first


def sample_times(act: KeyframeAction, step: float = 1.0 / 120.0, keys: np.ndarray | None = None) -> np.ndarray:
    """Times to sample an action densely: every key time, and segments longer than ``step`` s
    divided evenly (so a sparse action is checked between its keys too). ``keys``: the action's
    :func:`key_times` when the caller has them already."""
    kt = key_times(act) if keys is None else keys
    if kt.size == 0:
        return np.zeros(1)
    gap = np.diff(kt)
    # samples in each segment (its end too); a gap longer than ``step`` by less than the key-time
    # grid is one step (a 120 fps capture's keys, snapped to the microsecond, lie 8,333 or 8,334 µs
    # apart: each is one frame, not two)
    n = np.maximum(1, np.ceil((gap - TIME_GRID) / step - 1e-9)).astype(np.int64)
    seg = np.repeat(np.arange(gap.size), n)
    k = np.arange(seg.size) - np.repeat(np.cumsum(n) - n, n) + 1  # 1..n within each segment
    return np.concatenate([kt[:1], kt[seg] + gap[seg] * k / n[seg]])


def root_matrices(act: KeyframeAction, times: np.ndarray) -> np.ndarray:
    """The root transform (N, 4, 4) of ``act`` at ``times`` (identity without a root channel)."""
    keys = getattr(act, "root", None) or []
    n = np.asarray(times).shape[0]
    if not keys:
        return np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
    return RootTrack(keys, act.length).matrices(np.asarray(times, dtype=np.float64))


def sample(act: KeyframeAction, skeleton, times: np.ndarray | None = None) -> Dense:
    """``act`` sampled at ``times`` (default :func:`sample_times`) for ``skeleton``. An action
    whose channels all key the same times, linear, sampled at those times is read straight from
    its keys; any other goes through the compiled clip."""
    if times is None:
        times = sample_times(act)
    times = np.asarray(times, dtype=np.float64)
    pose = np.broadcast_to(skeleton.rest_pose(), (times.size, skeleton.n_dofs)).copy()
    shared = _shared_times(act)
    if shared is not None and shared.shape == times.shape and np.array_equal(shared, times):
        for (j, d), c in act.channels.items():
            pose[:, skeleton.dof_index(j, d)] = c.arrays().values
    elif shared is not None and shared.size > 1 and _linear_or_step(act):
        _sample_linear(act, skeleton, shared, times, pose)
    elif act.channels:
        clip = act.compile(skeleton)
        vals, _ = clip.sample(np.clip(times, 0.0, None))
        pose[:, clip.dofs] = vals
    return Dense(times, pose, root_matrices(act, times))


_LINEAR = interp.CODES["linear"]


def _linear_or_step(act: KeyframeAction) -> bool:
    """Every segment of every channel ``linear`` or ``step`` (its own type, else the channel's),
    and no channel delayed or advanced: what :func:`_sample_linear` samples."""
    for (j, d), c in act.channels.items():
        if act.resolve(j, d, "delay") or act.resolve(j, d, "advance"):
            return False
        own = c.arrays().interpolation[:-1]
        inherited = interp.CODES[act.resolve(j, d, "interpolation") or "linear"]
        codes = np.where(own < 0, inherited, own)
        if not ((codes == _LINEAR) | (codes == STEP)).all():
            return False
    return True


def _sample_linear(act: KeyframeAction, skeleton, kt: np.ndarray, times: np.ndarray, pose: np.ndarray) -> None:
    """Channels that all key the times ``kt`` (K > 1), linear or step between keys, sampled at
    ``times`` into ``pose`` (N, n_dofs) in place, for all channels at once (what the compiled
    clip gives: a key time its key's value, a step segment its start's value until its end,
    before the first key the first value, after the last the last)."""
    seg = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, kt.size - 2)
    u = np.clip((times - kt[seg]) / (kt[seg + 1] - kt[seg]), 0.0, 1.0)
    cols = np.array([skeleton.dof_index(j, d) for j, d in act.channels], dtype=np.int64)
    vals = np.stack([c.arrays().values for c in act.channels.values()], axis=1)  # (K, C)
    v0, v1 = vals[seg], vals[seg + 1]
    out = v0 + u[:, None] * (v1 - v0)
    for c, ((j, d), ch) in enumerate(act.channels.items()):
        own = ch.arrays().interpolation[:-1]
        inherited = interp.CODES[act.resolve(j, d, "interpolation") or "linear"]
        steps = np.where(own < 0, inherited, own) == STEP
        if steps.any():
            held = steps[seg] & (u < 1.0)
            out[held, c] = v0[held, c]
    pose[:, cols] = out


# -- points -------------------------------------------------------------------------------------
def end_points(skeleton) -> tuple[np.ndarray, np.ndarray]:
    """The far end of each leaf joint's geometry: (joint indices (E,), points (E, 3) in that
    joint's coordinates, where its world matrix applies). A cylinder's far end or a sphere's
    centre, whichever is farthest from the joint's pivot; a leaf without geometry has none."""
    J = skeleton.n_joints
    has_child = np.zeros(J, dtype=bool)
    has_child[skeleton.parent[skeleton.parent >= 0]] = True
    best: dict[int, tuple[float, np.ndarray]] = {}
    for a in skeleton.attachments:
        if a.joint < 0 or has_child[a.joint]:
            continue
        kind = a.node.kind
        if kind == "cylinder":
            p = a.local @ np.array([0.0, 0.0, float(a.node.height), 1.0])
        elif kind == "sphere":
            p = a.local @ np.array([0.0, 0.0, 0.0, 1.0])
        else:
            continue
        d = float(np.linalg.norm(p[:3] - skeleton.pivot[a.joint]))
        if d > best.get(a.joint, (1e-9, None))[0]:
            best[a.joint] = (d, p[:3])
    idx = np.array(sorted(best), dtype=np.int64)
    pts = np.array([best[j][1] for j in idx]).reshape(-1, 3)
    return idx, pts


def point_names(skeleton) -> list[str]:
    """Names of :func:`world_points`' points: the joints, then ``"<joint> end"``."""
    idx, _ = end_points(skeleton)
    return list(skeleton.joint_names) + [f"{skeleton.joint_names[j]} end" for j in idx]


def world_points(skeleton, pose: np.ndarray, root: np.ndarray | None = None,
                 ends: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """World positions (N, P, 3) of every joint pivot and end point (:func:`point_names`) for poses
    (N, n_dofs) and root transforms (N, 4, 4); ``ends``: :func:`end_points` of the skeleton when
    the caller has them already."""
    world = skeleton.forward(np.asarray(pose, dtype=np.float64))
    joint, local = point_layout(skeleton, ends)
    n = world.shape[0]
    rt = np.broadcast_to(np.eye(4), (n, 4, 4)) if root is None else np.asarray(root, dtype=np.float64)
    return points(world, rt, (joint, local))


def points(world: np.ndarray, root: np.ndarray, layout: tuple[np.ndarray, np.ndarray],
           jit: bool | None = None) -> np.ndarray:
    """World positions (N, P, 3) of the points ``layout`` (:func:`point_layout`) of FK world
    matrices ``world`` (N, J, 4, 4) under root transforms ``root`` (N, 4, 4): point k is
    ``root @ world[joint[k]] @ [local[k], 1]``, the joint's point first, then the root applied
    (the order :func:`point_errors` uses). The numba kernel when FK uses one (``jit`` None),
    this numpy code otherwise; both give the same numbers."""
    from ..scene.fk import jit_enabled

    joint, local = layout
    if jit is None:
        jit = jit_enabled()
    if jit:
        from ._points_jit import world_points as kernel

        out = np.empty((world.shape[0], joint.size, 3))
        kernel(np.ascontiguousarray(world, dtype=np.float64), np.ascontiguousarray(root, dtype=np.float64),
               joint, local, out)
        return out
    w = world[:, joint]
    p = (w[..., :3, 0] * local[:, None, 0] + w[..., :3, 1] * local[:, None, 1]
         + w[..., :3, 2] * local[:, None, 2] + w[..., :3, 3])
    r = root[:, None]
    return r[..., :3, 0] * p[..., None, 0] + r[..., :3, 1] * p[..., None, 1] + r[..., :3, 2] * p[..., None, 2] \
        + r[..., :3, 3]


def point_layout(skeleton, ends: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(joint (P,), local (P, 3)): point k of :func:`world_points` is ``world[joint[k]] @ [local[k], 1]``."""
    idx, pts = end_points(skeleton) if ends is None else ends
    return (np.concatenate([np.arange(skeleton.n_joints), idx]).astype(np.int64),
            np.ascontiguousarray(np.concatenate([skeleton.pivot, pts]), dtype=np.float64))


def point_errors(world: np.ndarray, layout: tuple[np.ndarray, np.ndarray], ref: np.ndarray,
                 root: np.ndarray, jit: bool | None = None) -> np.ndarray:
    """Per sample, the largest squared distance (N,) (m²) of the points of FK world matrices
    ``world`` (N, J, 4, 4) under root transforms ``root`` (N, 4, 4) (``layout`` from
    :func:`point_layout`) from ``ref`` (N, P, 3). The numba kernel when FK uses one (``jit``
    None), this numpy code otherwise; both give the same numbers."""
    from ..scene.fk import jit_enabled

    joint, local = layout
    if jit is None:
        jit = jit_enabled()
    if jit:
        from ._points_jit import max_sq_error

        return max_sq_error(np.ascontiguousarray(world, dtype=np.float64),
                            np.ascontiguousarray(root, dtype=np.float64), joint, local,
                            np.ascontiguousarray(ref, dtype=np.float64))
    return ((points(world, root, layout, jit=False) - ref) ** 2).sum(-1).max(-1)


def root_keys_from_matrices(times: np.ndarray, root: np.ndarray) -> list[RootKey]:
    """Root keys at ``times`` from rigid transforms (N, 4, 4)."""
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(root[:, :3, :3]).as_quat()  # x y z w
    return root_keys(times, root[:, :3, 3], q)


__all__ = ["Dense", "dense_action", "end_points", "key_times", "make_key", "point_names", "rigid_matrix",
           "points", "root_keys", "root_keys_from_matrices", "root_matrices", "sample", "sample_times",
           "world_points"]
