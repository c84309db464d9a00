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

import math

import numba
import numpy as np

from .keyframe.clip import Packed as Pack

_jit = numba.njit(cache=True, nogil=True, boundscheck=False)
# the kernel lets LLVM fuse multiply-adds (as the FK kernel does); _fmod must not be fused
_jit_fma = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})

#: loop modes as the kernel numbers them
LOOP_CODES = {"once": 0, "repeat": 1, "ping-pong": 2}


def sample_blend(pk: Pack, base: float, offsets: np.ndarray | None, mode: int, length: float,
                 state: np.ndarray, anim: np.ndarray, pose: np.ndarray, b0: int, b1: int) -> None:
    """Bodies ``b0:b1``: sample ``pk`` at action time ``base - offsets[b]`` (or ``base`` for all,
    offsets None), write the channels into ``state`` (B, D) float64, clamp it, copy it to
    ``anim`` (B, D) float64 and ``pose`` (B, D) (float32 or float64)."""
    off = offsets if offsets is not None else np.zeros(0)
    _sample_blend(pk.soff, pk.start, pk.t0, pk.inv_dt, pk.toff, pk.table, pk.coff, pk.cols, pk.delay,
                  pk.factor, pk.timed, pk.wide, pk.mask, float(base), off, offsets is not None, mode, float(length),
                  state, anim, pose, b0, b1)


# cos(π u) for u in [0, 1] without a libm call, so the loop over a block vectorises: x = π u
# reduced by the nearest multiple of π/2 to r in [-π/4, π/4], Taylor polynomials of sin and cos
# (truncation below 1e-16), the quadrant picking one and its sign
_S1, _S2, _S3, _S4 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_S5, _S6, _S7 = -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0
_C1, _C2, _C3, _C4 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0
_C5, _C6, _C7, _C8 = -1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0, 1.0 / 20922789888000.0
_PIO2_HI = 1.5707963267948966
_PIO2_LO = 6.123233995736766e-17


@_jit
def _fmod(t, T):
    """``np.fmod(t, T)`` for t >= 0, T > 0, exactly as it (a remainder is representable), without
    the libm loop: q = floor(t / T); ``q T`` as an exact sum ``p + e`` (Dekker's product with
    Veltkamp's split), ``t - p`` exact (Sterbenz), so ``(t - p) - e`` is the remainder for q;
    a q off by one is corrected by ± T, exactly for the same reason."""
    q = math.floor(t / T)
    p = q * T
    c = 134217729.0 * q
    qh = c - (c - q)
    ql = q - qh
    c = 134217729.0 * T
    th = c - (c - T)
    tl = T - th
    e = ((qh * th - p) + qh * tl + ql * th) + ql * tl
    r = (t - p) - e
    r = r + T if r < 0.0 else r
    return r - T if r >= T else r


#: bodies per block: the block's times, segments and bases stay in L1
NB = 64


@_jit_fma
# a numba kernel: one loop nest compiled as a whole (its helpers are inlined), hence its size
def _sample_blend(soff, start, t0, inv_dt, toff, table, coff, cols, delay, factor, timed, wide, mask,  # noqa: C901
                  base, offsets, has_off, mode, T, state, anim, pose, b0, b1):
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
            t = L if L > 0.0 else 0.0
            if T <= 0.0:
                t = 0.0
            elif mode == 1:
                t = _fmod(t, T)
            elif mode == 2:
                t = T - abs(_fmod(t, 2.0 * T) - T)
            elif t > T:
                t = T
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
                # searchsorted(start, tg, side="right") - 1 without branches on the data (random
                # phases would mispredict them); a NaN time gives the last segment, as numpy's
                lo = s0
                m = S
                while m > 1:
                    half = m >> 1
                    lo = lo if tg < start[lo + half] else lo + half
                    m -= half
                lo = lo - 1 if tg < start[lo] else lo
                seg[i] = lo - s0
                u = (tg - t0[lo]) * inv_dt[lo]
                u = 0.0 if u < 0.0 else u  # clipped as np.clip does (NaN stays NaN)
                uu[i] = 1.0 if u > 1.0 else u
            # E(u) = (1 - cos πu) / 2 for the block
            for i in range(n):
                x = np.pi * uu[i]
                k = math.floor(x / _PIO2_HI + 0.5)
                r = (x - k * _PIO2_HI) - k * _PIO2_LO
                z = r * r
                sr = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * (_S6 + z * _S7))))))
                cr = 1.0 + z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * (_C6 + z * (_C7 + z * _C8)))))))
                q = int(k) & 3
                cv = sr if q & 1 else cr
                cv = -cv if (q + 1) & 2 else cv
                ee[i] = cv * -0.5 + 0.5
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
