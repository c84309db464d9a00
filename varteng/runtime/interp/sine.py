"""Sine ease (``ease-in_ease-out``, V-ART's SineInterpolator and the joint-mover default):
``v0 + (v1 - v0) (sin((u + 1.5) π) + 1) / 2``, which is ``v0 + (v1 - v0) (1 - cos πu) / 2``."""

from __future__ import annotations

import numpy as np


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    return v0 + (v1 - v0) * (0.5 - 0.5 * np.cos(np.pi * u))


def coefficients(v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    """Basis coefficients ``[v0, 0, 0, 0, v1 - v0]``."""
    v0, v1 = np.broadcast_arrays(np.asarray(v0, dtype=np.float64), np.asarray(v1, dtype=np.float64))
    c = np.zeros(v0.shape + (5,))
    c[..., 0] = v0
    c[..., 4] = v1 - v0
    return c
