"""Cubic Hermite with explicit tangents: ``v0 h00 + m0 h10 + v1 h01 + m1 h11`` where
``h00 = 2u³ - 3u² + 1``, ``h10 = u³ - 2u² + u``, ``h01 = -2u³ + 3u²``, ``h11 = u³ - u²``.

``m0`` is the out-tangent at the first key and ``m1`` the in-tangent at the second, in value per
unit of ``u``: a slope in value per second times the segment's duration. Keyframe files give
slopes per second (``in_slope``/``out_slope`` on a key); Catmull-Rom and TCB are this curve with
tangents computed from the neighbouring keys."""

from __future__ import annotations

import numpy as np


def value(u: np.ndarray, v0: np.ndarray, v1: np.ndarray, m0=0.0, m1=0.0) -> np.ndarray:
    u2 = u * u
    u3 = u2 * u
    return (v0 * (2 * u3 - 3 * u2 + 1) + m0 * (u3 - 2 * u2 + u) + v1 * (-2 * u3 + 3 * u2) + m1 * (u3 - u2))


def coefficients(v0: np.ndarray, v1: np.ndarray, m0=0.0, m1=0.0) -> np.ndarray:
    """Basis coefficients of the Hermite cubic: ``[v0, m0, 3(v1 - v0) - 2m0 - m1,
    2(v0 - v1) + m0 + m1, 0]``."""
    v0, v1, m0, m1 = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (v0, v1, m0, m1)))
    c = np.zeros(v0.shape + (5,))
    c[..., 0] = v0
    c[..., 1] = m0
    c[..., 2] = 3.0 * (v1 - v0) - 2.0 * m0 - m1
    c[..., 3] = 2.0 * (v0 - v1) + m0 + m1
    return c
