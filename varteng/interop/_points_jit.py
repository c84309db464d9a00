"""The numba kernel of the reduction's error check (the JIT path of
:func:`varteng.interop.curves.point_errors`; the numpy function there is the tested reference).

For each sample the largest squared distance between a body's points — point ``k`` is
``root[n] @ world[n, joint[k]] @ [local[k], 1]`` — and the reference points ``ref[n, k]``. Compiled on first
call and cached on disk.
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
