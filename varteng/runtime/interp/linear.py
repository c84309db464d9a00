"""Linear: ``v0 + (v1 - v0) u`` (V-ART's LinearInterpolator)."""

from __future__ import annotations

import numpy as np


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    return v0 + (v1 - v0) * u


def coefficients(v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    """Basis coefficients ``[v0, v1 - v0, 0, 0, 0]``."""
    v0, v1 = np.broadcast_arrays(np.asarray(v0, dtype=np.float64), np.asarray(v1, dtype=np.float64))
    c = np.zeros(v0.shape + (5,))
    c[..., 0] = v0
    c[..., 1] = v1 - v0
    return c
