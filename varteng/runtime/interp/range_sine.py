"""Range sine (V-ART's RangeSineInterpolator): the sine ease squeezed into the sub-range
``[lo, hi]`` of the movement, ``v0 + (v1 - v0) (lo + (hi - lo) E(u))`` with
``E(u) = (1 - cos πu) / 2``. With the default ``lo = 0, hi = 1`` it is the plain ease; otherwise
the segment starts at ``lo`` and ends at ``hi`` of the way from ``v0`` to ``v1``."""

from __future__ import annotations

import numpy as np


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray, lo: float = 0.0, hi: float = 1.0) -> np.ndarray:
    return v0 + (v1 - v0) * (lo + (hi - lo) * (0.5 - 0.5 * np.cos(np.pi * u)))


def coefficients(v0: np.ndarray, v1: np.ndarray, lo=0.0, hi=1.0) -> np.ndarray:
    """Basis coefficients ``[v0 + (v1 - v0) lo, 0, 0, 0, (v1 - v0)(hi - lo)]``."""
    v0, v1, lo, hi = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (v0, v1, lo, hi)))
    c = np.zeros(v0.shape + (5,))
    d = v1 - v0
    c[..., 0] = v0 + d * lo
    c[..., 4] = d * (hi - lo)
    return c
