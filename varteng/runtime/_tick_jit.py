"""The numba fast path of a crowd tick: one keyframe clip sampled and blended straight into the
player's state, animated pose and pose arrays (:meth:`varteng.runtime.player.Player._blend`).

It serves the common case only — one override action at full weight (no fade under way), no
mask, a stateless keyframe clip without Bézier segments — and gives what the numpy path gives
there (``tests/test_tick_jit.py`` checks it): every channel of every body sampled
(:meth:`varteng.runtime.clip.Clip.sample`), written into the pose state, the state clamped to
[0, 1], copied to the animated pose and to the pose in the player's dtype. A body whose action
time is still negative (a positive offset: not started yet) holds its state, as the blend does.

Per body and group of channels sharing key times: the loop mode and the group's time control
are applied once, the segment is found by a binary search, the basis ``[1, u, u², u³, E(u)]``
is evaluated once, then one dot of five terms gives each channel. Bodies are independent, so a
large crowd is cut into chunks run on the FK threads (:func:`varteng.scene.fk.run_chunked`); the
kernel runs without the GIL.

``VARTENG_NO_JIT=1`` (or numba missing) turns this path off: the player then takes its numpy
path, which :func:`varteng.scene.fk.jit_enabled` decides for both.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from ..scene._jit_helpers import ease, loop_time, segment, unit_clip

_jit = numba.njit(cache=True, nogil=True, boundscheck=False)
# the kernel lets LLVM fuse multiply-adds (as the FK kernel does); _fmod must not be fused
_jit_fma = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})

#: loop modes as the kernel numbers them
LOOP_CODES = {"once": 0, "repeat": 1, "ping-pong": 2}


@dataclass(eq=False)
class Pack:
    """A clip's groups as flat arrays for the kernel. Group g owns segments
    ``soff[g]:soff[g + 1]`` of ``start``/``t0``/``inv_dt`` (s, s, 1/s), coefficients
    ``table[toff[g]:toff[g + 1]]`` laid out (S, 5, Cg), pose columns ``cols[coff[g]:coff[g + 1]]``;
    ``delay`` (s), ``factor`` = T / (T - delay - advance) and ``timed`` (delay or advance set).
    A clip of one group also has ``wide``, its coefficients spread to every pose column (S, 5, D)
    (zero outside the clip's), and ``mask`` (D,) its columns: one contiguous loop over a body's
    row then samples, writes, clamps and copies (empty arrays for several groups)."""

    soff: np.ndarray
    start: np.ndarray
    t0: np.ndarray
    inv_dt: np.ndarray
    toff: np.ndarray
    table: np.ndarray
    coff: np.ndarray
    cols: np.ndarray
    delay: np.ndarray
    factor: np.ndarray
    timed: np.ndarray
    wide: np.ndarray
    mask: np.ndarray


def pack(clip) -> Pack | None:
    """The kernel's arrays for ``clip``, or None when the clip is not one the kernel samples (not
    a keyframe clip, or Bézier segments). Cached on the clip until a live edit rebuilds its
    groups or changes its length."""
    groups = getattr(clip, "groups", None)
    got = getattr(clip, "_tick_pack", None)
    if got is not None and got[0] is groups and got[1] == clip.length:
        return got[2]
    res = None
    if groups is not None and not clip.stateful and all(g.bez is None for g in groups):
        T = clip.length
        sizes = [g.start.size for g in groups]
        tsz = [g.table.size for g in groups]
        csz = [g.cols_full.size for g in groups]

        def offs(n):
            return np.concatenate([[0], np.cumsum(n)]).astype(np.int64)

        def cat(xs, dtype=np.float64):
            return np.ascontiguousarray(np.concatenate(xs) if xs else np.zeros(0), dtype=dtype)

        timed = np.array([bool(g.delay or g.advance) for g in groups], dtype=np.bool_)
        factor = np.array([T / (T - g.delay - g.advance) if t else 1.0 for g, t in zip(groups, timed, strict=True)])
        res = Pack(offs(sizes), cat([g.start for g in groups]), cat([g.t0 for g in groups]),
                   cat([g.inv_dt for g in groups]), offs(tsz), cat([g.table.ravel() for g in groups]),
                   offs(csz), cat([g.cols_full for g in groups], np.int64),
                   np.array([g.delay for g in groups], dtype=np.float64), factor, timed,
                   np.ascontiguousarray(groups[0].table_full.ravel()) if len(groups) == 1 else np.zeros(0),
                   clip.dof_mask.copy() if len(groups) == 1 else np.zeros(0, np.bool_))
    clip._tick_pack = (groups, clip.length, res)
    return res


def sample_blend(pk: Pack, base: float, offsets: np.ndarray | None, mode: int, length: float,
                 state: np.ndarray, anim: np.ndarray, pose: np.ndarray, b0: int, b1: int) -> None:
    """Bodies ``b0:b1``: sample ``pk`` at action time ``base - offsets[b]`` (or ``base`` for all,
    offsets None), write the channels into ``state`` (B, D) float64, clamp it, copy it to
    ``anim`` (B, D) float64 and ``pose`` (B, D) (float32 or float64)."""
    off = offsets if offsets is not None else np.zeros(0)
    _sample_blend(pk.soff, pk.start, pk.t0, pk.inv_dt, pk.toff, pk.table, pk.coff, pk.cols, pk.delay,
                  pk.factor, pk.timed, pk.wide, pk.mask, float(base), off, offsets is not None, mode, float(length),
                  state, anim, pose, b0, b1)


#: bodies per block: the block's times, segments and bases stay in L1
NB = 64


@_jit_fma
def _sample_blend(soff, start, t0, inv_dt, toff, table, coff, cols, delay, factor, timed, wide, mask, base, offsets,
                  has_off, mode, T, state, anim, pose, b0, b1):
    G = soff.shape[0] - 1
    D = state.shape[1]
    tau = np.empty(NB)
    live = np.empty(NB, np.bool_)
    seg = np.empty(NB, np.int64)
    uu = np.empty(NB)
    ee = np.empty(NB)
    cmax = 1
    for g in range(G):
        cmax = max(cmax, coff[g + 1] - coff[g])
    val = np.empty(max(cmax, D))
    for c0 in range(b0, b1, NB):
        n = min(NB, b1 - c0)
        # action times → times inside the action (loop_time); a body with a negative action
        # time (a positive offset) has not started: it holds its state
        for i in range(n):
            L = base - offsets[c0 + i] if has_off else base
            live[i] = L >= 0.0 or not has_off
            t = loop_time(L, T, mode)
            tau[i] = t
        for g in range(G):
            s0 = soff[g]
            S = soff[g + 1] - s0
            dl = delay[g]
            fc = factor[g]
            tm = timed[g]
            for i in range(n):
                tg = tau[i]
                if tm:  # np.clip((tau - delay) * factor, 0, T)
                    tg = (tg - dl) * fc
                    tg = 0.0 if tg < 0.0 else tg
                    tg = T if tg > T else tg
                lo = segment(start, s0, S, tg)
                seg[i] = lo - s0
                u = (tg - t0[lo]) * inv_dt[lo]
                uu[i] = unit_clip(u)
            # E(u) = (1 - cos πu) / 2 for the block
            for i in range(n):
                ee[i] = ease(uu[i])
            if G == 1 and wide.size:
                break  # one contiguous loop per body, below
            cb = coff[g]
            Cg = coff[g + 1] - cb
            for i in range(n):
                if not live[i]:
                    continue
                u = uu[i]
                u2 = u * u
                u3 = u2 * u
                e = ee[i]
                k0 = toff[g] + seg[i] * 5 * Cg
                for c in range(Cg):
                    k = k0 + c
                    val[c] = (table[k] + u * table[k + Cg] + u2 * table[k + 2 * Cg] + u3 * table[k + 3 * Cg]
                              + e * table[k + 4 * Cg])
                srow = state[c0 + i]
                for c in range(Cg):
                    srow[cols[cb + c]] = val[c]
        if G == 1 and wide.size:
            # sample every column (zero coefficients outside the clip's), keep the state's
            # outside, clamp, copy: contiguous rows, so the loop over columns vectorises
            for i in range(n):
                if not live[i]:
                    continue
                srow = state[c0 + i]
                k0 = seg[i] * 5 * D
                u = uu[i]
                u2 = u * u
                u3 = u2 * u
                e = ee[i]
                w0 = wide[k0:k0 + D]
                w1 = wide[k0 + D:k0 + 2 * D]
                w2 = wide[k0 + 2 * D:k0 + 3 * D]
                w3 = wide[k0 + 3 * D:k0 + 4 * D]
                w4 = wide[k0 + 4 * D:k0 + 5 * D]
                for d in range(D):
                    v = w0[d] + u * w1[d] + u2 * w2[d] + u3 * w3[d] + e * w4[d]
                    srow[d] = v if mask[d] else srow[d]
        # the block's state clamped to [0, 1] (NaN stays NaN, as np.clip), copied to anim and
        # pose: the rows of a block are contiguous, one long loop
        sb = state[c0:c0 + n].ravel()
        ab = anim[c0:c0 + n].ravel()
        pb = pose[c0:c0 + n].ravel()
        for k in range(n * D):
            x = sb[k]
            x = 0.0 if x < 0.0 else x
            x = 1.0 if x > 1.0 else x
            sb[k] = x
            ab[k] = x
            pb[k] = x
