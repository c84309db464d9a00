"""The numba kernels of a body's points (the JIT paths of :func:`varteng.interop.curves.points`
and :func:`~varteng.interop.curves.point_errors`; the numpy functions there are the tested
reference and give the same numbers).

Point ``k`` of sample ``n`` is ``root[n] @ world[n, joint[k]] @ [local[k], 1]``, the joint's
point first, then the root. :func:`world_points` writes them; :func:`max_sq_error` gives for
each sample the largest squared distance of its points from the reference points ``ref[n, k]``.
Compiled on first call and cached on disk.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True, boundscheck=False)
def max_sq_error(world: np.ndarray, root: np.ndarray, joint: np.ndarray, local: np.ndarray,
                 ref: np.ndarray) -> np.ndarray:
    n = world.shape[0]
    out = np.empty(n)
    p = np.empty(3)
    for i in range(n):
        worst = 0.0
        for k in range(joint.shape[0]):
            j = joint[k]
            x, y, z = local[k, 0], local[k, 1], local[k, 2]
            for r in range(3):
                p[r] = world[i, j, r, 0] * x + world[i, j, r, 1] * y + world[i, j, r, 2] * z + world[i, j, r, 3]
            d = 0.0
            for r in range(3):
                v = root[i, r, 0] * p[0] + root[i, r, 1] * p[1] + root[i, r, 2] * p[2] + root[i, r, 3]
                e = v - ref[i, k, r]
                d += e * e
            if d > worst:
                worst = d
        out[i] = worst
    return out


@numba.njit(cache=True, nogil=True, boundscheck=False)
def world_points(world: np.ndarray, root: np.ndarray, joint: np.ndarray, local: np.ndarray,
                 out: np.ndarray) -> None:
    """``out`` (N, P, 3) = the points of ``world`` (N, J, 4, 4) under ``root`` (N, 4, 4)."""
    p = np.empty(3)
    for i in range(world.shape[0]):
        for k in range(joint.shape[0]):
            j = joint[k]
            x, y, z = local[k, 0], local[k, 1], local[k, 2]
            for r in range(3):
                p[r] = world[i, j, r, 0] * x + world[i, j, r, 1] * y + world[i, j, r, 2] * z + world[i, j, r, 3]
            for r in range(3):
                out[i, k, r] = root[i, r, 0] * p[0] + root[i, r, 1] * p[1] + root[i, r, 2] * p[2] + root[i, r, 3]
