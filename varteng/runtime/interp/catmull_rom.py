"""Catmull-Rom: a Hermite cubic whose tangent at each key is the slope of the chord between its
neighbours, ``(v[k+1] - v[k-1]) / (t[k+1] - t[k-1])`` (per second; non-uniform spacing is allowed).
At an end without a neighbour the tangent is the slope of the one adjacent segment, unless the
channel is periodic (a cyclic action whose first and last keys are at 0 and the cycle's end), where
the neighbours wrap around."""

from __future__ import annotations

import numpy as np

from . import hermite


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray, m0=0.0, m1=0.0) -> np.ndarray:
    """The Hermite cubic with tangents ``m0``, ``m1`` (value per unit ``u``) from :func:`tangents`."""
    return hermite.value(u, v0, v1, m0, m1)


coefficients = hermite.coefficients


def tangents(t: np.ndarray, v: np.ndarray, periodic: bool = False) -> np.ndarray:
    """Slopes (value per second) at keys ``t`` (K,) increasing, values ``v`` (K,).

    ``periodic``: ``t[0]`` and ``t[-1]`` are the same instant of a loop (the last key closes the
    cycle), so key 0's previous neighbour is key K-2 one period earlier."""
    t = np.asarray(t, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    K = t.size
    m = np.zeros(K)
    if K < 2:
        return m
    if K > 2:
        m[1:-1] = (v[2:] - v[:-2]) / (t[2:] - t[:-2])
    if periodic and K > 2:
        T = t[-1] - t[0]
        m[0] = m[-1] = (v[1] - v[-2]) / (t[1] - (t[-2] - T))
    else:
        m[0] = (v[1] - v[0]) / (t[1] - t[0])
        m[-1] = (v[-1] - v[-2]) / (t[-1] - t[-2])
    return m
