"""The numba kernel of keyframe reduction's error check (the JIT path of
:meth:`varteng.interop.reduce._Problem.check`; the numpy code there, ``_passes``, is the tested
reference: a reduction gives the same keys through either).

One call checks, from candidate key ``i``, the ends ``je`` in ascending order, each as a
``linear`` and, where that fails, as a ``hermite`` segment: each dense sample row of the segment
gets the interpolated pose (the candidate keys' values, and for ``hermite`` their smoothed
slopes), the interpolated root transform, forward kinematics (:func:`varteng.scene._fk_jit.forward`,
the kernel of ``Skeleton.forward``) and the distance of every point from the original's; a
segment passes when none is beyond the tolerance. The work stops early wherever the answer is
known: rows go through FK in blocks of up to :data:`NB`, every ``stride``-th row first (most
failing segments fail there), a segment at the first block that fails it, hermite is not tried
where linear passes, and no end after the first that fails both is tried (the search moves on
there). Compiled on first call and cached on disk. (numba's cache does not see a change of the
FK kernel these call: after one, touch this file, or clear ``__pycache__``, to rebuild them.)
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..scene._fk_jit import forward

#: rows per FK block
NB = 64
#: segments of more rows than this are checked every ``stride``-th row first (a shorter one in
#: one pass: a second FK call would cost more than the rows it might save)
SPLIT = 16

_jit = numba.njit(cache=True, nogil=True, boundscheck=False)


@_jit
def _slerp_matrix(q0, q1, u, out):
    """``out`` (12,) = [R | ·] rows of the rotation slerped from unit quaternion ``q0`` to ``q1``
    (x y z w) at ``u`` along the shortest arc (as :func:`varteng.runtime.root.slerp`, then
    :func:`~varteng.runtime.root.quat_to_matrix`); the translation slots are left alone."""
    d = q0[0] * q1[0] + q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3]
    sg = 1.0
    if d < 0.0:
        sg = -1.0
        d = -d
    if d > 1.0 - 1e-9:
        a = 1.0 - u
        b = u
    else:
        theta = math.acos(min(max(d, -1.0), 1.0))
        s = math.sin(theta)
        a = math.sin((1.0 - u) * theta) / s
        b = math.sin(u * theta) / s
    b *= sg
    x = a * q0[0] + b * q1[0]
    y = a * q0[1] + b * q1[1]
    z = a * q0[2] + b * q1[2]
    w = a * q0[3] + b * q1[3]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    out[0] = 1 - 2 * (y * y + z * z)
    out[1] = 2 * (x * y - z * w)
    out[2] = 2 * (x * z + y * w)
    out[4] = 2 * (x * y + z * w)
    out[5] = 1 - 2 * (x * x + z * z)
    out[6] = 2 * (y * z - x * w)
    out[8] = 2 * (x * z - y * w)
    out[9] = 2 * (y * z + x * w)
    out[10] = 1 - 2 * (x * x + y * y)


@_jit
def _fails(W, m, R, row, joint, local, ref, tol2):
    """Whether any point of block row ``m`` (world rows ``W[m]``, (J · 16), under root rows
    ``R[m]`` (12,)) is farther than √tol2 from ``ref[row]`` (P, 3) (a NaN distance fails)."""
    for k in range(joint.shape[0]):
        o = joint[k] * 16
        x, y, z = local[k, 0], local[k, 1], local[k, 2]
        p0 = W[m, o] * x + W[m, o + 1] * y + W[m, o + 2] * z + W[m, o + 3]
        p1 = W[m, o + 4] * x + W[m, o + 5] * y + W[m, o + 6] * z + W[m, o + 7]
        p2 = W[m, o + 8] * x + W[m, o + 9] * y + W[m, o + 10] * z + W[m, o + 11]
        d = 0.0
        for r in range(3):
            v = R[m, 4 * r] * p0 + R[m, 4 * r + 1] * p1 + R[m, 4 * r + 2] * p2 + R[m, 4 * r + 3]
            e = v - ref[row, k, r]
            d += e * e
        if not d <= tol2:
            return True
    return False


@_jit
def _block_fails(n, P, W, R, br, joint, local, ref, tol2, fk):
    """FK of the block's ``n`` rows, then whether any of them puts a point beyond the tolerance."""
    (lo, span, mod_d, mod_o, mod_lo, mod_hi, evo_row, evo_ctrl, centre, axis, RA, RC, RS, U, V, akind, asign,
     pivot, jdofs, ndof, offset, off_rot, parent) = fk
    forward(P[:n], lo, span, mod_d, mod_o, mod_lo, mod_hi, evo_row, evo_ctrl, centre, axis, RA, RC, RS, U, V,
            akind, asign, pivot, jdofs, ndof, offset, off_rot, parent, W[:n], 1.0, True)
    for m in range(n):
        if _fails(W, m, R, br[m], joint, local, ref, tol2):
            return True
    return False


@_jit
def _put_row(P, R, m, r, kind, i, jr, u, dt, pose, cols, v, mid, root, move_root, turn_root, rp, rq):
    """Block row ``m``: dense row ``r``'s pose with the segment's interpolated columns, and its root."""
    P[m, :] = pose[r, :]
    if kind == 0:
        for c in range(cols.shape[0]):
            P[m, cols[c]] = v[i, c] + u * (v[jr, c] - v[i, c])
    else:
        u2 = u * u
        u3 = u2 * u
        h00 = 2 * u3 - 3 * u2 + 1
        h10 = u3 - 2 * u2 + u
        h01 = -2 * u3 + 3 * u2
        h11 = u3 - u2
        for c in range(cols.shape[0]):
            P[m, cols[c]] = v[i, c] * h00 + mid[i, c] * dt * h10 + v[jr, c] * h01 + mid[jr, c] * dt * h11
    for a in range(3):
        for b in range(4):
            R[m, 4 * a + b] = root[r, a, b]
    if move_root:
        for a in range(3):
            R[m, 4 * a + 3] = rp[i, a] + u * (rp[jr, a] - rp[i, a])
        if turn_root:
            _slerp_matrix(rq[i], rq[jr], u, R[m])


@_jit
def _segment_passes(kind, i, jr, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq, ref,
                    joint, local, tol2, fk, P, W, R, br):
    """Whether the segment from candidate key ``i`` to ``jr`` passes as ``kind`` (0 linear, 1
    hermite): its rows inside, every ``stride``-th first, then the others, in blocks, stopping at
    the first block that fails. Its two ends are not computed: there both kinds give the keys'
    own values (to a rounding of the pose, ~1e-16, far below the check's 1e-9 m slack), so they
    pass, as the numpy reference finds computing them."""
    a = cand[i]
    b = cand[jr]
    t0 = t[a]
    dt = t[b] - t0
    if b - a <= SPLIT:
        stride = 1
    for phase in range(2 if stride > 1 else 1):
        n = 0
        r = a + stride if phase == 0 else a + 1
        while r < b:
            if phase == 0 or (r - a) % stride != 0:
                _put_row(P, R, n, r, kind, i, jr, (t[r] - t0) / dt, dt, pose, cols, v, mid, root, move_root,
                         turn_root, rp, rq)
                br[n] = r
                n += 1
                if n == NB:
                    if _block_fails(n, P, W, R, br, joint, local, ref, tol2, fk):
                        return False
                    n = 0
            r += stride if phase == 0 else 1
        if n and _block_fails(n, P, W, R, br, joint, local, ref, tol2, fk):
            return False
    return True


@_jit
def check_ends(i, je, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq, ref, joint,
               local, tol2, fk, ok):
    """``ok`` (E, 2) bool, filled for the ends ``je`` (ascending) from candidate key ``i``: column
    0 whether the segment passes as ``linear``, column 1 as ``hermite`` — evaluated only where
    linear fails (True where linear passes: the check's answer there is ``linear``) — up to the
    first end that passes as neither; the ends after it are False (a search stops there).

    ``cand`` (K,) dense rows of the candidate keys, ``t`` (N,) s the dense times, ``v``, ``mid``
    (K, C) the keys' values and smoothed slopes (per second) of the pose columns ``cols`` (C,),
    ``pose`` (N, D) and ``root`` (N, 4, 4) the dense motion; ``move_root``: the root position is
    interpolated between the keys' ``rp`` (K, 3), and with ``turn_root`` its rotation slerped
    between ``rq`` (K, 4); ``ref`` (N, P, 3) the original's points, ``joint`` (P,) and ``local``
    (P, 3) their layout (:func:`varteng.interop.curves.point_layout`), ``tol2`` the squared
    tolerance (m²), ``fk`` :func:`varteng.scene.fk.jit_arguments`; ``stride``: the rows checked
    first."""
    E = je.shape[0]
    D = pose.shape[1]
    J = fk[18].shape[0]
    P = np.empty((NB, D))
    W = np.empty((NB, J * 16))
    R = np.empty((NB, 12))
    br = np.empty(NB, np.int64)
    ok[:, :] = False
    for e in range(E):
        for kind in range(2):
            ok[e, kind] = _segment_passes(kind, i, je[e], stride, cand, t, v, mid, pose, cols, root, move_root,
                                          turn_root, rp, rq, ref, joint, local, tol2, fk, P, W, R, br)
            if ok[e, 0]:
                ok[e, 1] = True
                break
        if not (ok[e, 0] or ok[e, 1]):
            return


# -- the search (the JIT path of reduce._greedy / _next / _advance: the same steps) -------------

#: segment kinds as :func:`greedy` numbers them
EXACT, LINEAR, HERMITE = 0, 1, 2


@_jit
def _advance(ok, js, m, lo, lo_kind, hi):
    """The ends ``js[:m]`` checked as ``ok``: ``lo``, ``lo_kind`` moved to the last end that passes
    before the first that fails, and ``hi`` to that failing end (kept when all pass; -1: none)."""
    for n in range(m):
        kind = LINEAR if ok[n, 0] else (HERMITE if ok[n, 1] else EXACT)
        if kind == EXACT:
            return lo, lo_kind, js[n]
        lo, lo_kind = js[n], kind
    return lo, lo_kind, hi


@_jit
def _check(i, js, m, stepped, ok, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq, ref,
           joint, local, tol2, fk):
    """:func:`check_ends` of the ends ``js[:m]`` that span no step of the original (a prefix: the
    step counts ``stepped`` only grow); the others fail."""
    k = 0
    while k < m and stepped[js[k]] == stepped[i]:
        k += 1
    ok[:m, :] = False
    if k:
        check_ends(i, js[:k], stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq, ref, joint,
                   local, tol2, fk, ok[:k])


@_jit
def greedy(stepped, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq, ref, joint, local,
           tol2, fk):
    """The segments (S, 3) ``i, j, kind`` over the candidate keys, first to last, as
    :func:`varteng.interop.reduce._greedy` finds them (doubling from the next key up to about
    twice the last segment's length, then quartiles of the gap between a pass and a fail); kind
    :data:`EXACT` where not even the next key passes. ``stepped`` (K,): the original's stepping
    segments before each candidate key; the rest as :func:`check_ends` takes them."""
    K = cand.shape[0]
    segs = np.empty((max(K - 1, 0), 3), np.int64)
    js = np.empty(66, np.int64)
    ok = np.empty((66, 2), np.bool_)
    s = 0
    i = 0
    reach = 8
    while i < K - 1:
        lo, lo_kind, hi = i, EXACT, -1
        step = 1
        wide = reach
        while hi < 0 and lo < K - 1:  # doubling, a batch at a time
            m = 0
            while i + step < K - 1 and step <= wide:
                js[m] = i + step
                m += 1
                step *= 2
            if m == 0 or (js[m - 1] < K - 1 and step > wide):
                js[m] = min(i + step, K - 1)
                m += 1
                step *= 2
            _check(i, js, m, stepped, ok, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq,
                   ref, joint, local, tol2, fk)
            lo, lo_kind, hi = _advance(ok, js, m, lo, lo_kind, hi)
            wide *= 4
        while hi >= 0 and hi - lo > 1:  # quartiles of the gap, one batch each
            m = 0
            for q in range(1, 4):
                j = lo + max(1, (hi - lo) * q // 4)
                if j != hi and (m == 0 or j != js[m - 1]):
                    js[m] = j
                    m += 1
            _check(i, js, m, stepped, ok, stride, cand, t, v, mid, pose, cols, root, move_root, turn_root, rp, rq,
                   ref, joint, local, tol2, fk)
            lo, lo_kind, hi = _advance(ok, js, m, lo, lo_kind, hi)
        if lo == i:
            segs[s, 0], segs[s, 1], segs[s, 2] = i, i + 1, EXACT
            i += 1
        else:
            segs[s, 0], segs[s, 1], segs[s, 2] = i, lo, lo_kind
            reach = max(8, 2 * (lo - i))
            i = lo
        s += 1
    return segs[:s]
