"""Kochanek–Bartels (TCB): a Hermite cubic whose tangents at a key depend on its tension ``T``,
continuity ``C`` and bias ``B`` (each in [-1, 1], 0 giving Catmull-Rom):

    out-tangent  d⁺ = (1-T)(1+C)(1+B)/2 (v[k] - v[k-1]) + (1-T)(1-C)(1-B)/2 (v[k+1] - v[k])
    in-tangent   d⁻ = (1-T)(1-C)(1+B)/2 (v[k] - v[k-1]) + (1-T)(1+C)(1-B)/2 (v[k+1] - v[k])

These are per unit of a uniform key spacing; for keys unevenly spaced in time they are scaled
by ``2 Δ_out / (Δ_in + Δ_out)`` (out) and ``2 Δ_in / (Δ_in + Δ_out)`` (in), with ``Δ_in`` and
``Δ_out`` the durations of the segments before and after the key, and then divided by that
segment's duration to give slopes per second. With T = C = B = 0 this is exactly
:mod:`catmull_rom`'s slope. Ends without a neighbour use a reflected neighbour (the one-sided
difference), or wrap when the channel is periodic."""

from __future__ import annotations

import numpy as np

from . import hermite


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray, m0=0.0, m1=0.0) -> np.ndarray:
    """The Hermite cubic with tangents ``m0``, ``m1`` (value per unit ``u``) from :func:`tangents`."""
    return hermite.value(u, v0, v1, m0, m1)


coefficients = hermite.coefficients


def tangents(t: np.ndarray, v: np.ndarray, tension=0.0, continuity=0.0, bias=0.0,
             periodic: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """In- and out-slopes (value per second), each (K,), at keys ``t`` (K,) increasing with values
    ``v`` (K,) and per-key (or scalar) ``tension``, ``continuity``, ``bias``."""
    t = np.asarray(t, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    K = t.size
    s_in, s_out = np.zeros(K), np.zeros(K)
    if K < 2:
        return s_in, s_out
    T, C, B = (np.broadcast_to(np.asarray(x, dtype=np.float64), (K,)) for x in (tension, continuity, bias))
    if periodic and K > 2:
        P = t[-1] - t[0]
        # neighbours across the seam: key 0 (== key K-1) sees key K-2 before it and key 1 after
        tp = np.concatenate(([t[-2] - P], t[:-1]))
        vp = np.concatenate(([v[-2]], v[:-1]))
        tn = np.concatenate((t[1:], [t[1] + P]))
        vn = np.concatenate((v[1:], [v[1]]))
    else:
        # one-sided ends: a reflected neighbour makes both differences the adjacent segment's
        tp = np.concatenate(([2 * t[0] - t[1]], t[:-1]))
        vp = np.concatenate(([2 * v[0] - v[1]], v[:-1]))
        tn = np.concatenate((t[1:], [2 * t[-1] - t[-2]]))
        vn = np.concatenate((v[1:], [2 * v[-1] - v[-2]]))
    a = v - vp          # incoming difference
    b = vn - v          # outgoing difference
    di, do = t - tp, tn - t
    d_out = (1 - T) * (1 + C) * (1 + B) / 2 * a + (1 - T) * (1 - C) * (1 - B) / 2 * b
    d_in = (1 - T) * (1 - C) * (1 + B) / 2 * a + (1 - T) * (1 + C) * (1 - B) / 2 * b
    # per uniform step → per second: scale for uneven spacing, then divide by the segment's length
    s_out = d_out * (2.0 * do / (di + do)) / do
    s_in = d_in * (2.0 * di / (di + do)) / di
    return s_in, s_out
