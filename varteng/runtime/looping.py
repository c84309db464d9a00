"""Loop modes: action time → time inside the action."""

from __future__ import annotations

import numpy as np


def loop_time(t: np.ndarray, length: float, mode: str) -> np.ndarray:
    """Action time ``t`` (seconds since the action started, >= 0) → time inside the action,
    [0, length], for loop mode ``once`` (clamped at the end), ``repeat`` or ``ping-pong``."""
    t = np.maximum(np.asarray(t, dtype=np.float64), 0.0)
    if length <= 0:
        return np.zeros_like(t)
    if mode == "repeat":
        return np.mod(t, length)
    if mode == "ping-pong":
        r = np.mod(t, 2.0 * length)
        return length - np.abs(r - length)
    return np.minimum(t, length)
