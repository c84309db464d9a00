"""The numba kernel of :meth:`.capsules.Capsules._depths` (the capsule overlaps of a natural
solve, evaluated a few hundred times per solve): per body, the used capsules' end points from the
world matrices, then for each pair the distance between the two segments, as
:func:`.capsules.segment_distances` computes it (the numpy code there is the reference; the two
agree to rounding). Used when numba imports and ``VARTENG_NO_JIT`` is not set.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ...jitnote import install as _note_compiles

_note_compiles()


@numba.njit(cache=True, nogil=True, error_model="numpy")
def depths(W, joint, ends, ia, ib, rsum, out):  # pragma: no cover - compiled
    """``out`` (B, P) = ``rsum`` − segment distance of each pair, from world matrices ``W``
    (B, J, 4, 4), the used capsules' joints (U,) and end points (U, 2, 4) homogeneous in their
    joint's frame, and each pair's capsules ``ia``, ``ib`` (P,) as positions among them."""
    B = W.shape[0]
    U = joint.shape[0]
    P = ia.shape[0]
    E = np.empty((U, 2, 3))
    for b in range(B):
        for u in range(U):
            j = joint[u]
            for k in range(2):
                for i in range(3):
                    E[u, k, i] = (W[b, j, i, 0] * ends[u, k, 0] + W[b, j, i, 1] * ends[u, k, 1]
                                  + W[b, j, i, 2] * ends[u, k, 2] + W[b, j, i, 3] * ends[u, k, 3])
        for q in range(P):
            a, c = ia[q], ib[q]
            d1x, d1y, d1z = E[a, 1, 0] - E[a, 0, 0], E[a, 1, 1] - E[a, 0, 1], E[a, 1, 2] - E[a, 0, 2]
            d2x, d2y, d2z = E[c, 1, 0] - E[c, 0, 0], E[c, 1, 1] - E[c, 0, 1], E[c, 1, 2] - E[c, 0, 2]
            rx, ry, rz = E[a, 0, 0] - E[c, 0, 0], E[a, 0, 1] - E[c, 0, 1], E[a, 0, 2] - E[c, 0, 2]
            aa = d1x * d1x + d1y * d1y + d1z * d1z
            e = d2x * d2x + d2y * d2y + d2z * d2z
            f = d2x * rx + d2y * ry + d2z * rz
            cc = d1x * rx + d1y * ry + d1z * rz
            bb = d1x * d2x + d1y * d2y + d1z * d2z
            den = aa * e - bb * bb
            s = 0.0
            if den > 1e-14 * aa * e:
                s = min(max((bb * f - cc * e) / (den if den > 0 else 1.0), 0.0), 1.0)
            t = (bb * s + f) / (e if e > 0 else 1.0)
            tc = min(max(t, 0.0), 1.0)
            if t != tc:
                s = min(max((bb * tc - cc) / (aa if aa > 0 else 1.0), 0.0), 1.0)
            x = rx + d1x * s - d2x * tc
            y = ry + d1y * s - d2y * tc
            z = rz + d1z * s - d2z * tc
            out[b, q] = rsum[q] - math.sqrt(x * x + y * y + z * z)
