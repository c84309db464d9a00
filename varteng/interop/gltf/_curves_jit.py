"""The numba kernel of the glTF importer's curve check (the JIT path of
:func:`varteng.interop.gltf.animation.segment_errors` for a file's LINEAR rotations; the numpy
function there is the tested reference and gives the same numbers to rounding).

For each segment ``seg[s]`` of the V-ART keys ``t`` and each joint g, at 1/2, 1/4 and 3/4 of the
segment: the V-ART angles (linear between the keys ``e``: what LINEAR rotations become) as a
quaternion in the joint's Euler order, against the file's rotation there (slerp along ``arcs`` of the file's
keys ``src``); the largest angle between the two over the joints and the three points. One pass
over the points, no temporaries (the numpy version makes some forty arrays of them).
Compiled on first call and cached on disk.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ...scene._jit_helpers import sincos


@numba.njit(cache=True, nogil=True, boundscheck=False)
def segment_errors(t: np.ndarray, e: np.ndarray, seg: np.ndarray, src: np.ndarray, q0: np.ndarray,
                   q1: np.ndarray, theta: np.ndarray, sin: np.ndarray, near: np.ndarray, axes: np.ndarray,
                   parity: np.ndarray) -> np.ndarray:
    """Largest angle (radians, (S,)) per segment; arrays as the module doc names them: ``e``
    (G, K', 3), ``q0``, ``q1`` (G, K-1, 4), ``theta``, ``sin``, ``near`` (G, K-1) (the slerp
    arcs, :class:`~varteng.interop.gltf.animation.Arcs`), ``axes`` (G, 3) int, ``parity`` (G,)
    ±1 (even or odd order)."""
    S, G, K = seg.shape[0], e.shape[0], src.shape[0]
    out = np.empty(S)
    q = np.empty(4)
    for s in range(S):
        i = seg[s]
        a, b = t[i], t[i + 1]
        mid = (a + b) / 2
        worst = 1.0  # the smallest |cos(angle / 2)|
        for f in range(3):
            ts = mid if f == 0 else ((a + mid) / 2 if f == 1 else (mid + b) / 2)
            # the file's segment and fraction (as _segment: searchsorted right, clipped)
            k = np.searchsorted(src, ts, side="right") - 1
            k = min(max(k, 0), K - 2)
            u = min(max((ts - src[k]) / (src[k + 1] - src[k]), 0.0), 1.0)
            v = min(max((ts - a) / (b - a), 0.0), 1.0)
            for g in range(G):
                # the file's rotation: slerp
                th, sn = theta[g, k], sin[g, k]
                if near[g, k]:
                    wa, wb = 1.0 - u, u
                else:
                    wa, wb = math.sin((1.0 - u) * th) / sn, math.sin(u * th) / sn
                n2 = 0.0
                for c in range(4):
                    q[c] = wa * q0[g, k, c] + wb * q1[g, k, c]
                    n2 += q[c] * q[c]
                # the V-ART angles, half of each, their sines and cosines
                cs0, sn0 = sincos(0.5 * (e[g, i, 0] + v * (e[g, i + 1, 0] - e[g, i, 0])))
                cs1, sn1 = sincos(0.5 * (e[g, i, 1] + v * (e[g, i + 1, 1] - e[g, i, 1])))
                cs2, sn2 = sincos(0.5 * (e[g, i, 2] + v * (e[g, i + 1, 2] - e[g, i, 2])))
                p = parity[g]
                # q_a q_b q_c (rotations.euler_to_quat)
                ca_ = cs1 * cs2
                comp0 = sn0 * ca_ + p * cs0 * sn1 * sn2
                comp1 = cs0 * sn1 * cs2 - p * sn0 * cs1 * sn2
                comp2 = cs0 * cs1 * sn2 + p * sn0 * sn1 * cs2
                w = cs0 * ca_ - p * sn0 * sn1 * sn2
                d = (comp0 * q[axes[g, 0]] + comp1 * q[axes[g, 1]] + comp2 * q[axes[g, 2]] + w * q[3])
                d = abs(d) / math.sqrt(n2)
                if d < worst:
                    worst = d
        out[s] = 2.0 * math.acos(min(worst, 1.0))
    return out
