"""Keyframe reduction with a bound on the world-space error (issue 14).

``reduce(scene, action, tolerance)`` gives a new action with as few keys as it finds while the
position of every joint and end point (:func:`varteng.interop.curves.world_points`) stays within
``tolerance`` metres of the original's, measured with forward kinematics over the densely sampled
action (every key time, and long segments subdivided to 1/120 s) — not a per-channel angle guess.

The method, greedy over the original key times (a key can be removed, none is invented):
from a kept key, the next kept key is the farthest one whose segment passes the error check,
found by doubling the span and then bisecting. A segment is tried as ``linear`` and as
``hermite`` with the original's smoothed slopes at its ends (the mean of the one-sided slopes, in
normalised position per second); the first that passes is kept. When not even the next key can
be reached, the segment is kept as the original had it: ``hermite`` with the one-sided slopes
(exact for linear, Hermite, Catmull-Rom and TCB originals) or ``step`` where the original steps
(a BVH angle crossing ±180°). All channels share the kept times; a channel that never changes
keeps one key. The root channel (linear position, slerp rotation) is kept at the same times.
``tolerance`` 0 (numerically 1e-9 m) removes only keys whose removal changes nothing.

When forward kinematics uses its kernel the whole search is one numba call (:mod:`._reduce_jit`:
the same steps, with interpolation, FK and the distances fused and stopping where the answer is
known); the numpy code (``_greedy``, ``_Problem._passes``; ``jit=False``) is its reference and
finds the same keys.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import VartengError
from ..runtime import interp
from ..runtime.keyframe import Channel, KeyframeAction, Settings
from ..runtime.keyframe.model import NO_INTERPOLATION
from ..runtime.root import RootKey, quat_to_matrix, slerp
from .curves import (
    Dense,
    end_points,
    key_times,
    point_errors,
    point_layout,
    root_keys,
    sample,
    sample_times,
    world_points,
)

MAX_TOLERANCE = 10.0  # metres
EPS = 1e-9  # metres: what "no error" means in floating point


@dataclass
class Reduction:
    """The result of :func:`reduce_action`: the new ``action``, key counts (DOF keys plus root
    keys) ``keys_before``/``keys_after``, the kept times ``times`` (s) and ``max_error`` (m), the
    largest distance of any joint or end point from the original's over the dense samples,
    measured on the new action as the player samples it."""

    action: KeyframeAction
    keys_before: int
    keys_after: int
    times: np.ndarray
    max_error: float

    @property
    def ratio(self) -> float:
        return self.keys_before / max(1, self.keys_after)


def check_tolerance(tolerance: float, name: str = "tolerance") -> float:
    try:
        t = float(tolerance)
    except (TypeError, ValueError):
        raise VartengError(f"{name} must be a number of metres, not {tolerance!r}") from None
    if not (math.isfinite(t) and 0.0 <= t <= MAX_TOLERANCE):
        raise VartengError(f"{name} {tolerance!r} must be a distance in [0, {MAX_TOLERANCE:g}] metres")
    return t


class _Problem:
    """The dense motion, the reference points and the candidate keys of one reduction."""

    def __init__(self, sk, dense: Dense, cols: np.ndarray, cand: np.ndarray, left: np.ndarray,
                 right: np.ndarray, steps: np.ndarray, with_root: bool, tol: float, jit: bool):
        self.sk = sk
        self.d = dense
        self.cols = cols            # (C,) pose columns the action keys
        self.cand = cand            # (K,) indices into the dense samples of the candidate keys
        self.t = dense.times
        self.v = dense.pose[cand][:, cols]  # (K, C) values at candidate keys
        self.left, self.right = left, right  # (K, C) one-sided slopes per second
        self.mid = 0.5 * (left + right)
        self.steps = steps          # (K-1, C) the original steps on that segment
        # segments before candidate key k with a step: a span i..j steps iff stepped[j] > stepped[i]
        self.stepped = np.concatenate([[0], np.cumsum(steps.any(axis=1))]) if steps.size else np.zeros(cand.size)
        self.with_root = with_root
        self.rp = dense.root[cand][:, :3, 3]
        from scipy.spatial.transform import Rotation

        rot = dense.root[cand][:, :3, :3]
        if (rot == np.eye(3)).all():  # a root that only moves (a BVH capture's): no rotation to convert
            q = np.tile([0.0, 0.0, 0.0, 1.0], (rot.shape[0], 1))
        else:
            q = Rotation.from_matrix(rot).as_quat()
        # each quaternion on the side of the previous (as flipped): the flips multiply along
        flip = np.cumprod(np.where((q[1:] * q[:-1]).sum(axis=1) < 0, -1.0, 1.0))
        q[1:] *= flip[:, None]
        self.rq = q
        self.root_turns = bool(np.abs(q - q[0]).max() > 0.0)
        self.root_moves = bool(np.abs(self.rp - self.rp[0]).max() > 0.0)
        self.ends = end_points(sk)
        self.ref = world_points(sk, dense.pose, dense.root, self.ends)
        self.layout = point_layout(sk, self.ends)
        self.tol = tol + EPS
        self.jit = jit
        if jit:
            from ..scene.fk import jit_arguments

            self.fk = jit_arguments(sk)
            self.move_root = bool(with_root and (self.root_turns or self.root_moves))
            self.turn_root = bool(with_root and self.root_turns)
            self.vc = np.ascontiguousarray(self.v)
            self.midc = np.ascontiguousarray(self.mid)
            self.pose = np.ascontiguousarray(dense.pose, dtype=np.float64)
            self.root = np.ascontiguousarray(dense.root, dtype=np.float64)

    def segments(self, i: int, js: np.ndarray, kinds: tuple[str, ...], stride: int = 1):
        """Segments i..j for every end j of ``js``, concatenated: the dense sample rows (n,) (every
        ``stride``-th from i, and j), per kind their poses (n, n_dofs), the root transforms
        (n, 4, 4) and where each segment's rows start."""
        a = self.cand[i]
        span = self.cand[js] - a
        lens = span // stride + 1 + (span % stride != 0)
        n = int(lens.sum())
        starts = np.cumsum(lens) - lens
        blk = np.repeat(np.arange(js.size), lens)
        rows = np.minimum(a + (np.arange(n) - starts[blk]) * stride, self.cand[js][blk])
        jr = js[blk]  # the end key of each row
        t0 = self.t[a]
        dt = (self.t[self.cand[jr]] - t0)[:, None]
        uc = (self.t[rows][:, None] - t0) / dt
        v0, v1 = self.v[i], self.v[jr]
        base = self.d.pose[rows]
        poses = []
        for kind in kinds:
            if kind == "linear":
                vals = v0 + uc * (v1 - v0)
            else:
                m0, m1 = (self.mid[i], self.mid[jr]) if kind == "hermite" else (self.right[i], self.left[jr])
                u2 = uc * uc
                u3 = u2 * uc
                vals = (v0 * (2 * u3 - 3 * u2 + 1) + m0 * dt * (u3 - 2 * u2 + uc) + v1 * (-2 * u3 + 3 * u2)
                        + m1 * dt * (u3 - u2))
                if kind == "exact" and self.steps[i].any():
                    st = self.steps[i]
                    vals[:, st] = np.where(uc < 1.0, v0[st], v1[:, st])
            pose = base.copy()
            pose[:, self.cols] = vals
            poses.append(pose)
        root = self.d.root[rows]
        if self.with_root and (self.root_turns or self.root_moves):
            u = uc[:, 0]
            root[:, :3, 3] = self.rp[i] + u[:, None] * (self.rp[jr] - self.rp[i])
            if self.root_turns:
                root[:, :3, :3] = quat_to_matrix(slerp(self.rq[i], self.rq[jr], u))
        return rows, poses, root, starts

    def check(self, i: int, js: list[int]) -> list[str | None]:
        """For each end ``j`` in ``js``: the first of ``linear``, ``hermite`` whose segment i..j keeps
        every point within the tolerance, or None; all in one FK call (the numpy reference of
        :func:`._reduce_jit.check_ends`)."""
        out: list[str | None] = [None] * len(js)
        ok = [n for n, j in enumerate(js) if self.stepped[j] == self.stepped[i]]
        if not ok:
            return out
        je = np.array([js[n] for n in ok], dtype=np.int64)
        lin, her = self._passes(i, je, 4)  # every 4th sample first: most failing spans fail there
        keep = lin | her
        if keep.any():
            lin2, her2 = self._passes(i, je[keep], 1)
            lin[keep] &= lin2
            her[keep] &= her2
        lin &= keep
        her &= keep
        for k, nk in enumerate(ok):
            out[nk] = "linear" if lin[k] else ("hermite" if her[k] else None)
        return out

    def greedy_jit(self) -> list[tuple[int, int, str]]:
        """:func:`_greedy`'s segments, the whole search in one numba call (:mod:`._reduce_jit`)."""
        from ._reduce_jit import greedy

        segs = greedy(self.stepped.astype(np.int64), 8, self.cand.astype(np.int64), self.t, self.vc, self.midc,
                      self.pose, self.cols, self.root, self.move_root, self.turn_root, self.rp, self.rq, self.ref,
                      self.layout[0], self.layout[1], self.tol * self.tol, self.fk)
        kinds = ("exact", "linear", "hermite")
        return [(i, j, kinds[k]) for i, j, k in segs.tolist()]

    def _passes(self, i: int, je: np.ndarray, stride: int) -> tuple[np.ndarray, np.ndarray]:
        rows, (pl, ph), root, starts = self.segments(i, je, ("linear", "hermite"), stride)
        n = rows.size
        world = self.sk.forward(np.concatenate([pl, ph]))
        ref = self.ref[rows]
        d2 = point_errors(world, self.layout, np.concatenate([ref, ref]), np.concatenate([root, root]))
        tol2 = self.tol * self.tol
        return np.maximum.reduceat(d2[:n], starts) <= tol2, np.maximum.reduceat(d2[n:], starts) <= tol2


def _advance(res: list[str | None], js: list[int], lo: int, lo_kind: str,
             hi: int | None) -> tuple[int, str, int | None]:
    """The ends ``js`` (ascending) checked as ``res``: ``lo``, ``lo_kind`` moved to the last end
    that passes before the first that fails, and ``hi`` to that failing end (kept when all pass)."""
    for j, kind in zip(js, res, strict=True):
        if kind is None:
            return lo, lo_kind, j
        lo, lo_kind = j, kind
    return lo, lo_kind, hi


def _next(pb: _Problem, i: int, reach: int) -> tuple[int, str]:
    """The farthest end j > i (and its kind) the check passes for, searching first up to about
    ``reach`` keys ahead: doubling, then narrowing the gap between a pass and a fail."""
    K = pb.cand.size
    lo, lo_kind, hi = i, "", None
    step = 1
    while hi is None and lo < K - 1:  # doubling, a batch at a time
        js = []
        while i + step < K - 1 and step <= reach:
            js.append(i + step)
            step *= 2
        if not js or (js[-1] < K - 1 and step > reach):
            js.append(min(i + step, K - 1))
            step *= 2
        lo, lo_kind, hi = _advance(pb.check(i, js), js, lo, lo_kind, hi)
        reach *= 4
    while hi is not None and hi - lo > 1:  # quartiles of the gap, one batch each
        js = sorted({lo + max(1, (hi - lo) * q // 4) for q in (1, 2, 3)} - {hi})
        lo, lo_kind, hi = _advance(pb.check(i, js), js, lo, lo_kind, hi)
    return lo, lo_kind


def _greedy(pb: _Problem) -> list[tuple[int, int, str]]:
    """Segments (i, j, kind) over the candidate keys, from the first to the last; kind ``exact``
    where not even the next key passes (the original's own segment, kept)."""
    if pb.jit:
        return pb.greedy_jit()
    K = pb.cand.size
    segs: list[tuple[int, int, str]] = []
    i, reach = 0, 8
    while i < K - 1:
        j, kind = _next(pb, i, reach)
        if j == i:
            segs.append((i, i + 1, "exact"))
            i += 1
            continue
        segs.append((i, j, kind))
        reach = max(8, 2 * (j - i))
        i = j
    return segs


def _slopes(act: KeyframeAction | None, sk, dense: Dense, cols: np.ndarray, cand: np.ndarray):
    """One-sided slopes (left, right), (K, C) per second, at the candidate keys."""
    tk = dense.times[cand]
    vk = dense.pose[cand][:, cols]
    K = tk.size
    left = np.zeros_like(vk)
    right = np.zeros_like(vk)
    shared = act is None or _all_linear(act)
    if shared or K < 2:
        if K >= 2:
            sl = np.diff(vk, axis=0) / np.diff(tk)[:, None]
            right[:-1] = sl
            left[1:] = sl
            right[-1] = sl[-1]
            left[0] = sl[0]
        return left, right
    clip = act.compile(sk)
    h = 1e-6
    pos = {int(d): c for c, d in enumerate(clip.dofs)}
    take = np.array([pos.get(int(d), -1) for d in cols])

    def at(t):
        vals, _ = clip.sample(np.clip(t, 0.0, None))
        out = dense.pose[cand][:, cols].copy()
        ok = take >= 0
        out[:, ok] = vals[:, take[ok]]
        return out

    left = (vk - at(tk - h)) / h
    right = (at(tk + h) - vk) / h
    left[0] = right[0]
    right[-1] = left[-1]
    return left, right


def _segment_types(act: KeyframeAction, j: str, d: str) -> np.ndarray:
    """The interpolation code (:data:`varteng.runtime.interp.CODES`) of each segment of channel
    (j, d), (K-1,): a key's own, else the channel's."""
    inherited = interp.CODES[act.resolve(j, d, "interpolation") or "linear"]
    codes = act.channels[(j, d)].arrays().interpolation[:-1]
    return np.where(codes < 0, inherited, codes)


_LINEAR_OR_STEP = (interp.CODES["linear"], interp.CODES["step"])


def _all_linear(act: KeyframeAction) -> bool:
    lin, step = _LINEAR_OR_STEP
    return all(((c == lin) | (c == step)).all() for c in (_segment_types(act, j, d) for j, d in act.channels))


def _steps(act: KeyframeAction | None, sk, cols: np.ndarray, tk: np.ndarray) -> np.ndarray:
    """(K-1, C): the original action steps on the segment after candidate key k."""
    K, C = tk.size, cols.size
    out = np.zeros((max(K - 1, 0), C), dtype=bool)
    if act is None:
        return out
    col_of = {int(d): c for c, d in enumerate(cols)}
    for (j, d), ch in act.channels.items():
        c = col_of[sk.dof_index(j, d)]
        st = _segment_types(act, j, d) == interp.CODES["step"]
        if st.any():
            i = np.searchsorted(tk, ch.times[:-1][st])
            out[i[i < K - 1], c] = True
    return out


def _build(act_meta: KeyframeAction | None, sk, pb: _Problem, segs, names: list[tuple[str, str]],
           root: bool, name: str) -> KeyframeAction:
    kept = [segs[0][0]] + [j for _, j, _ in segs]
    times = pb.t[pb.cand[kept]]
    out_kind = {i: kind for i, _, kind in segs}
    in_kind = {j: kind for _, j, kind in segs}
    if act_meta is not None:
        new = KeyframeAction(act_meta.name, act_meta.speed, act_meta.loop, act_meta.model, act_meta.duration,
                             Settings(interpolation="linear"), {}, {}, [replace(m) for m in act_meta.markers])
    else:
        new = KeyframeAction(name=name, loop="once", settings=Settings(interpolation="linear"))
    ref = pb.d.pose[:, pb.cols]
    flat = (ref.max(axis=0) - ref.min(axis=0)) <= 1e-12
    kept_a = np.asarray(kept, dtype=np.int64)
    n_kept = kept_a.size
    outk = np.array([out_kind.get(k, "") for k in kept], dtype=object)
    ink = np.array([in_kind.get(k, "") for k in kept], dtype=object)
    o_her, o_exact = outk == "hermite", outk == "exact"
    i_her, i_exact = ink == "hermite", ink == "exact"
    steps_out = pb.steps[np.minimum(kept_a, pb.steps.shape[0] - 1)] if pb.steps.size else \
        np.zeros((n_kept, len(names)), dtype=bool)
    steps_in = np.zeros_like(steps_out)
    steps_in[1:] = steps_out[:-1]  # the step flag of the segment arriving at each kept key
    HERMITE, STEP = interp.CODES["hermite"], interp.CODES["step"]
    for c, (jn, dn) in enumerate(names):
        if flat[c]:
            new.channels[(jn, dn)] = Channel.from_arrays(times[:1], pb.v[kept[:1], c])
            continue
        codes = np.full(n_kept, NO_INTERPOLATION, np.int8)
        out_slope = np.full(n_kept, np.nan)
        in_slope = np.full(n_kept, np.nan)
        st = o_exact & steps_out[:, c]
        ex = o_exact & ~steps_out[:, c]
        codes[o_her | ex] = HERMITE
        codes[st] = STEP
        out_slope[o_her] = pb.mid[kept_a[o_her], c]
        out_slope[ex] = pb.right[kept_a[ex], c]
        in_slope[i_her] = pb.mid[kept_a[i_her], c]
        ie = i_exact & ~steps_in[:, c]
        ie[0] = False
        in_slope[ie] = pb.left[kept_a[ie], c]
        new.channels[(jn, dn)] = Channel.from_arrays(times, pb.v[kept_a, c], codes, in_slope=in_slope,
                                                     out_slope=out_slope)
    if root:
        rp, rq = pb.rp[kept], pb.rq[kept]
        if np.abs(rp - rp[0]).max() <= 1e-12 and np.abs(rq - rq[0]).max() <= 1e-12:
            new.root = [RootKey(float(times[0]), tuple(rp[0].tolist()), tuple(rq[0].tolist()))]
        else:
            new.root = root_keys(times, rp, rq)
    new.skeleton = sk
    return new


def reduce_dense(sk, dense: Dense, cols: np.ndarray, tolerance: float, *, act: KeyframeAction | None = None,
                 cand: np.ndarray | None = None, root: bool = True, name: str = "action",
                 jit: bool | None = None) -> Reduction:
    """Reduce a dense motion (every sample a candidate key unless ``cand`` says which are) whose
    animated pose columns are ``cols``; ``act`` is the original action when there is one (its
    settings, markers and interpolation types). See :func:`reduce_action`."""
    tol = check_tolerance(tolerance)
    if jit is None:
        from ..scene.fk import jit_enabled

        jit = jit_enabled()
    cols = np.asarray(cols, dtype=np.int64)
    if cand is None:
        cand = np.arange(dense.times.size)
    left, right = _slopes(act, sk, dense, cols, cand)
    steps = _steps(act, sk, cols, dense.times[cand])
    pb = _Problem(sk, dense, cols, cand, left, right, steps, root, tol, bool(jit))
    segs = _greedy(pb) if cand.size > 1 else []
    if not segs:
        segs = []
    names = [(sk.joint_names[sk.dof_joint[d]], ("FLEX", "ADDUCT", "TWIST")[sk.dof_slot[d]]) for d in cols]
    if cand.size == 1:
        new = _build_single(act, sk, pb, names, root, name)
        times = dense.times[cand]
    else:
        new = _build(act, sk, pb, segs, names, root, name)
        times = pb.t[pb.cand[[segs[0][0]] + [j for _, j, _ in segs]]]
    check = sample(new, sk, dense.times)
    err = math.sqrt(float(point_errors(sk.forward(check.pose), pb.layout, pb.ref, check.root).max()))
    before = int(cand.size * cols.size + (cand.size if root else 0))
    if act is not None:
        before = sum(c.n_keys for c in act.channels.values()) + len(getattr(act, "root", []) or [])
    after = sum(c.n_keys for c in new.channels.values()) + len(getattr(new, "root", []) or [])
    return Reduction(new, before, after, times, err)


def _build_single(act, sk, pb, names, root, name) -> KeyframeAction:
    new = act.copy() if act is not None else KeyframeAction(name=name, loop="once")
    if act is None:
        for c, (jn, dn) in enumerate(names):
            new.channels[(jn, dn)] = Channel.from_arrays(pb.t[pb.cand[:1]], pb.v[:1, c])
        if root:
            new.root = [RootKey(float(pb.t[pb.cand[0]]), tuple(pb.rp[0].tolist()), tuple(pb.rq[0].tolist()))]
    new.skeleton = sk
    return new


def reduce_action(scene, action: KeyframeAction, tolerance: float = 0.005, *, jit: bool | None = None) -> Reduction:
    """Reduce ``action`` (a :class:`KeyframeAction`, left untouched) on ``scene`` (a Scene or its
    Skeleton) within ``tolerance`` metres; see the module doc. Returns a :class:`Reduction`.
    ``jit``: the error check through its numba kernel (True) or numpy (False; the same keys);
    None follows forward kinematics' switch (:func:`varteng.scene.fk.jit_enabled`)."""
    if not isinstance(action, KeyframeAction):
        raise VartengError("only keyframe actions can be reduced (convert a joint-mover action first)")
    tol = check_tolerance(tolerance)
    sk = getattr(scene, "skeleton", scene)
    for j, d in action.channels:
        sk.dof_index(j, d)
        if action.resolve(j, d, "delay") or action.resolve(j, d, "advance"):
            raise VartengError(f"{j}.{d} has a delay or advance; reduce the action before timing its channels")
    kt = key_times(action)
    times = sample_times(action, keys=kt)
    dense = sample(action, sk, times)
    cand = np.searchsorted(times, kt)
    cols = np.array(sorted({sk.dof_index(j, d) for (j, d), c in action.channels.items() if c.n_keys}),
                    dtype=np.int64)
    return reduce_dense(sk, dense, cols, tol, act=action, cand=cand, root=bool(getattr(action, "root", None)),
                        jit=jit)


def reduce(scene, action: KeyframeAction, tolerance: float = 0.005) -> KeyframeAction:
    """The reduced copy of ``action`` (see :func:`reduce_action`)."""
    return reduce_action(scene, action, tolerance).action
