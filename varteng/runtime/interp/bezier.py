"""Cubic Bézier with handles in time and value: the curve through ``(0, v0)``, ``(x1, y1)``,
``(x2, y2)``, ``(1, v1)`` in (u, value), where ``x1, x2`` are in units of the segment's
duration (clipped to [0, 1] so the curve is a function of time). The value at ``u`` is ``y(s)``
for the curve parameter ``s`` with ``x(s) = u``, solved by Newton steps safeguarded by bisection
(exact to ~1e-12 in u)."""

from __future__ import annotations

import numpy as np


def _cubic(p0, p1, p2, p3, s):
    r = 1.0 - s
    return r * r * r * p0 + 3.0 * r * r * s * p1 + 3.0 * r * s * s * p2 + s * s * s * p3


def solve(u: np.ndarray, x1: np.ndarray, x2: np.ndarray) -> np.ndarray:
    """Curve parameter ``s`` (same shape as ``u``) with ``x(s) = u`` for x-controls 0, x1, x2, 1."""
    u = np.asarray(u, dtype=np.float64)
    x1 = np.clip(np.asarray(x1, dtype=np.float64), 0.0, 1.0)
    x2 = np.clip(np.asarray(x2, dtype=np.float64), 0.0, 1.0)
    lo = np.zeros(np.broadcast(u, x1, x2).shape)
    hi = np.ones_like(lo)
    s = np.broadcast_to(u, lo.shape).copy()
    for _ in range(12):
        x = _cubic(0.0, x1, x2, 1.0, s) - u
        # x is non-decreasing in s: keep the bracket around the root
        lo = np.where(x < 0, s, lo)
        hi = np.where(x > 0, s, hi)
        dx = 3.0 * ((1 - s) ** 2 * x1 + 2 * (1 - s) * s * (x2 - x1) + s * s * (1.0 - x2))
        with np.errstate(divide="ignore", invalid="ignore"):
            sn = s - x / dx
        bad = ~np.isfinite(sn) | (sn <= lo) | (sn >= hi)
        s = np.where(bad, 0.5 * (lo + hi), sn)
    # finish with bisection steps, which always converge
    for _ in range(30):
        x = _cubic(0.0, x1, x2, 1.0, s) - u
        lo = np.where(x < 0, s, lo)
        hi = np.where(x > 0, s, hi)
        done = np.abs(x) < 1e-13
        if done.all():
            break
        s = np.where(done, s, 0.5 * (lo + hi))
    return s


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray, x1=1.0 / 3.0, y1=None, x2=2.0 / 3.0,
          y2=None) -> np.ndarray:
    """Value at ``u``; ``y1``/``y2`` default to ``v0``/``v1`` (flat handles: ease in and out)."""
    y1 = v0 if y1 is None else y1
    y2 = v1 if y2 is None else y2
    s = solve(u, x1, x2)
    return _cubic(v0, np.asarray(y1, dtype=np.float64), np.asarray(y2, dtype=np.float64), v1, s)
