"""Step: the first key's value holds until the next key (``v0`` for ``u < 1``; the next segment
starts at ``v1``)."""

from __future__ import annotations

import numpy as np


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    """``v0`` where ``u < 1``, ``v1`` at ``u == 1``."""
    return np.where(np.asarray(u) < 1.0, v0, v1) * np.ones_like(np.asarray(u, dtype=np.float64))


def coefficients(v0: np.ndarray, v1: np.ndarray) -> np.ndarray:
    """Basis coefficients ``[v0, 0, 0, 0, 0]`` (the segment never reaches its end; the next one
    starts at ``v1``)."""
    v0, v1 = np.broadcast_arrays(np.asarray(v0, dtype=np.float64), np.asarray(v1, dtype=np.float64))
    c = np.zeros(v0.shape + (5,))
    c[..., 0] = v0
    return c
