"""The numba kernel of forward kinematics (the JIT path of :mod:`varteng.scene.fk`).

Imported only when :func:`varteng.scene.fk.forward` first runs with the JIT on, so importing
varteng does not import numba; compiled on first call per dtype and cached on disk
(``cache=True``).

Layout: struct of arrays with bodies last, in blocks of :data:`NB` bodies. Per block: the poses
are clipped and transposed into DOF rows, coupled limits clamp them, a branch-free polynomial
``sincos`` (float64 inside) gives every DOF's cosine and sine; then for each joint (in
topological order) and each of its DOFs one loop over the block's bodies multiplies the DOF's
affine matrix ``[R | t]`` in. The scratch rows are ``NB`` apart with ``NB`` a compile-time
constant, so LLVM can prove them disjoint and vectorises these loops. The arithmetic of a DOF
and of a product of affine matrices comes from :mod:`varteng.scene._jit_helpers`, inlined by
numba before LLVM sees the loop (so the loops vectorise as if written out). A block's world matrices stay
in a (J · 12 · NB) scratch that fits in L2, each joint's composed in place in its own rows
(the parent's rows are another slice of it); the last loop writes them out as (B, J, 4, 4).
``fastmath={"contract"}`` only lets LLVM fuse multiply-adds.

With ``R = aaᵀ + c (I - aaᵀ) + s K`` (K the cross-product matrix of the unit axis a), the
translation of a rotation about the pivot p is ``t = p - R p = (1 - c) u - s v`` with
``u = p - a (a·p)`` and ``v = a × p``; for a fixed pivot u and v are constants of the plan.
"""

from __future__ import annotations

import numba
import numpy as np

from ..jitnote import install as _note_compiles
from ._jit_helpers import (
    affine_mul,
    axis_turn,
    bezier3,
    dof_affine,
    inline,
    pivot_uv,
    sincos,
    sincos_f32,
    transpose_8x8,
    transpose_12x8,
    turn,
)

_note_compiles()  # the first compile in a fresh install says so on stderr

#: bodies per block (a compile-time constant of the kernel)
NB = 128

_jit = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})


@_jit
# a numba kernel: one loop nest compiled as a whole (its helpers are inlined), hence its size
def forward(pose: np.ndarray, lo: np.ndarray, span: np.ndarray, mod_d: np.ndarray, mod_o: np.ndarray,  # noqa: C901
            mod_lo: np.ndarray, mod_hi: np.ndarray, evo_row: np.ndarray, evo_ctrl: np.ndarray,
            centre: np.ndarray, axis: np.ndarray, RA: np.ndarray, RC: np.ndarray, RS: np.ndarray,
            U: np.ndarray, V: np.ndarray, akind: np.ndarray, asign: np.ndarray, pivot: np.ndarray,
            jdofs: np.ndarray, ndof: np.ndarray, offset: np.ndarray, off_rot: np.ndarray,
            parent: np.ndarray, out: np.ndarray, one: float, rows_set: bool = False) -> None:
    """Fill ``out`` (B, J · 16), the rows of (B, J, 4, 4), with the world matrices of ``pose``
    (B, D) normalised positions.

    Per DOF: ``lo``, ``span`` (D,) radians (float64); coupled limits ``mod_d``/``mod_o`` (m,) the
    clamped DOF and the one it reads, ``mod_lo``/``mod_hi`` (m, 1025) the limit curves tabulated
    over [0, 1]; ``evo_row`` (D,) a DOF's row in ``evo_ctrl`` (E, 4, 3) or -1; ``centre``,
    ``axis`` (D, 3) float64. In the working dtype, rows of 9 being 3×3 matrices row-major:
    ``RA`` = aaᵀ, ``RC`` = I - aaᵀ, ``RS`` = K; ``U``, ``V`` (D, 3) as above; ``akind`` (D,)
    0, 1, 2 for an axis along ±x, ±y, ±z (the cheaper rotation), 3 otherwise, with ``asign``
    (D,) its sign and ``pivot`` (D, 3) the fixed centres. Per joint:
    ``jdofs`` (J, 3) DOF indices, ``ndof`` (J,) used; ``offset`` (J, 12) the fixed affine
    transform above the joint, ``off_rot`` (J,) whether its rotation is not the identity;
    ``parent`` (J,), ``parent[j] < j``, -1 for a root. ``one`` is 1 in the working dtype.
    ``rows_set``: the constant last rows ``0 0 0 1`` of ``out`` are already there (a reused
    output the kernel wrote before), so only the 12 rows that change are written. A float32
    result takes its cosines and sines in float32 arithmetic from the angles rounded to float32
    (as the numpy path's float32 angles are), twice the lanes of float64 (:func:`.sincos_f32`).
    """
    B, D = pose.shape
    J = jdofs.shape[0]
    dt = out.dtype
    Q = np.empty(D * NB)                     # clamped positions, float64, DOF rows
    C = np.empty(D * NB, dt)                 # cosines and sines, DOF rows
    S = np.empty(D * NB, dt)
    X = np.empty((max(mod_d.shape[0], 1), NB))
    W = np.empty(J * 12 * NB, dt)
    P = np.empty((6, NB), dt)
    T = np.empty(NB, np.float32)              # a DOF's float32 angles
    short = out.itemsize == 4
    TQ = np.empty(D * NB, pose.dtype)       # the block's positions as read, DOF rows
    for b0 in range(0, B, NB):
        n = min(NB, B - b0)
        _load(Q, TQ, pose, b0, n)
        if mod_d.shape[0]:
            _modifiers(Q, X, mod_d, mod_o, mod_lo, mod_hi, lo, span, n)
        for d in range(D):
            if short:
                _sincos32(Q[d * NB:d * NB + n], lo[d], span[d], T, C[d * NB:d * NB + n], S[d * NB:d * NB + n], n)
            else:
                _sincos(Q[d * NB:d * NB + n], lo[d], span[d], C[d * NB:d * NB + n], S[d * NB:d * NB + n], n)
        for j in range(J):
            # the joint's matrices are composed in place in its rows of W (no copy afterwards)
            M = W[j * 12 * NB:(j + 1) * 12 * NB]
            # a joint's first DOF (fixed pivot) writes its matrix; no identity to multiply into
            if ndof[j] == 0 or evo_row[jdofs[j, 0]] >= 0:
                _identity(M, n, one)
            for kk in range(ndof[j]):
                d = jdofs[j, kk]
                e = evo_row[d]
                c = C[d * NB:d * NB + n]
                s = S[d * NB:d * NB + n]
                kind = akind[d]
                first = kk == 0
                if e < 0 and kind == 0:
                    if first:
                        _set_x(M, c, s, asign[d], pivot[d, 1], pivot[d, 2], n, one)
                    else:
                        _dof_x(M, c, s, asign[d], pivot[d, 1], pivot[d, 2], n, one)
                elif e < 0 and kind == 1:
                    if first:
                        _set_y(M, c, s, asign[d], pivot[d, 2], pivot[d, 0], n, one)
                    else:
                        _dof_y(M, c, s, asign[d], pivot[d, 2], pivot[d, 0], n, one)
                elif e < 0 and kind == 2:
                    if first:
                        _set_z(M, c, s, asign[d], pivot[d, 0], pivot[d, 1], n, one)
                    else:
                        _dof_z(M, c, s, asign[d], pivot[d, 0], pivot[d, 1], n, one)
                elif e < 0:
                    if first:
                        _identity(M, n, one)
                    _dof_fixed(M, c, s, RA[d], RC[d], RS[d], U[d], V[d], n, one)
                else:
                    _pivots(P, Q[d * NB:d * NB + n], evo_ctrl[e], centre[d], axis[d], n)
                    _dof_moving(M, c, s, RA[d], RC[d], RS[d], P, n, one)
            if off_rot[j]:
                _offset(M, offset[j], n)
            else:
                o3, o7, o11 = offset[j, 3], offset[j, 7], offset[j, 11]
                for i in range(n):
                    M[3 * NB + i] += o3
                    M[7 * NB + i] += o7
                    M[11 * NB + i] += o11
            p = parent[j]
            if p >= 0:
                _world(W[p * 12 * NB:(p + 1) * 12 * NB], M, n)
        _store(out, W, b0, n, J, one, rows_set)


@_jit
def _load(Q, TQ, pose, b0, n):
    """The block's positions clipped to [0, 1], transposed into DOF rows of ``Q`` (float64):
    eight bodies by eight DOFs at a time by :func:`.transpose_8x8` into ``TQ`` (the pose's
    dtype; register shuffles in float32: the FK 0.95x the time of the element-by-element
    transpose), the rest (the last DOFs, the last bodies) element by element, then clipped row
    by row. (Body by body, the D rows written NB apart fall into a few L1 sets and evict each
    other: about 40 % slower.)"""
    D = pose.shape[1]
    d8 = D - D % 8
    i8 = n - n % 8
    for i in range(0, i8, 8):
        for d in range(0, d8, 8):
            transpose_8x8(pose, (b0 + i) * D + d, D, TQ, d * NB + i, NB)
    for d in range(D):
        for i in range(0 if d >= d8 else i8, n):
            TQ[d * NB + i] = pose[b0 + i, d]
    for d in range(D):
        for i in range(n):
            v = np.float64(TQ[d * NB + i])
            Q[d * NB + i] = min(max(v, 0.0), 1.0)


@_jit
def _store(out, W, b0, n, J, one, rows_set):
    """The block's world matrices from the joint rows of ``W`` (J · 12 · NB) into ``out`` (B, J ·
    16), the rows of the (B, J, 4, 4) result. Joint by joint, eight bodies at a time by
    :func:`.transpose_12x8` (12 vector loads, register shuffles, a vector store per body's row
    of 12: measured 0.77x the time of the element-by-element copy, which the last bodies of a
    block, fewer than eight, still take); each body's 16 values are one cache line, and the
    joint's rows stay in L1. The indices of the copy are unsigned: a signed one would be checked
    for wrap-around per element, which cost more than the copy itself. ``rows_set`` False: the
    last rows ``0 0 0 1`` are written too."""
    zero = one - one
    L = out.shape[1]
    for j in range(J):
        i8 = 0
        while i8 + 8 <= n:
            transpose_12x8(W, j * 12 * NB + i8, NB, out, (b0 + i8) * L + 16 * j, L)
            i8 += 8
        base = np.uint64(j * 12 * NB)
        o = np.uint64(16 * j)
        for i in range(i8, n):
            r = np.uint64(b0 + i)
            wi = base + np.uint64(i)
            for k in range(12):
                out[r, o + np.uint64(k)] = W[wi + np.uint64(k * NB)]
        if not rows_set:
            for i in range(n):
                r = np.uint64(b0 + i)
                out[r, o + np.uint64(12)] = zero
                out[r, o + np.uint64(13)] = zero
                out[r, o + np.uint64(14)] = zero
                out[r, o + np.uint64(15)] = one


@_jit
def _modifiers(Q, X, mod_d, mod_o, mod_lo, mod_hi, lo, span, n):
    """Coupled limits: every modifier reads the positions as clipped, then all are clamped
    (as :meth:`Skeleton.clamp`); the curves are linear between their 1025 samples."""
    m_count = mod_d.shape[0]
    last = mod_lo.shape[1] - 1
    for m in range(m_count):
        d, o = mod_d[m], mod_o[m]
        lo_d, span_d = lo[d], span[d]
        tl, th = mod_lo[m], mod_hi[m]
        for i in range(n):
            f = Q[o * NB + i] * last
            if not f >= 0.0:  # NaN: never index with it (the clamped angle stays NaN)
                f = 0.0
            k = min(int(f), last - 1)
            f -= k
            ylo = tl[k] + f * (tl[k + 1] - tl[k])
            yhi = th[k] + f * (th[k + 1] - th[k])
            a = max(lo_d, ylo)
            b = max(min(lo_d + span_d, yhi), a)
            ang = min(max(lo_d + Q[d * NB + i] * span_d, a), b)
            X[m, i] = (ang - lo_d) / span_d if span_d > 0 else 0.0
    for m in range(m_count):
        d = mod_d[m]
        for i in range(n):
            Q[d * NB + i] = X[m, i]


@_jit
def _sincos(q, lo, span, c, s, n):
    """``c``, ``s`` = cos and sin of ``lo + q · span`` (float64 inside; :func:`.sincos`)."""
    for i in range(n):
        c[i], s[i] = sincos(lo + q[i] * span)


@_jit
def _sincos32(q, lo, span, T, c, s, n):
    """:func:`_sincos` for a float32 result: the angles rounded to float32 into ``T``, then
    :func:`.sincos_f32` in a loop of float32 alone (a float64 value in it would halve the lanes)."""
    for i in range(n):
        T[i] = np.float32(lo + q[i] * span)
    for i in range(n):
        c[i], s[i] = sincos_f32(T[i])


@_jit
def _identity(M, n, one):
    zero = one - one
    for k in range(12):
        v = one if k == 0 or k == 5 or k == 10 else zero
        for i in range(n):
            M[k * NB + i] = v


@inline
def _get(M, i):
    """Body ``i``'s 12-tuple affine matrix from the block rows ``M`` (12 · NB)."""
    return (M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i], M[4 * NB + i], M[5 * NB + i], M[6 * NB + i],
            M[7 * NB + i], M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i])


@inline
def _put(M, i, m):
    M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i] = m[0], m[1], m[2], m[3]
    M[4 * NB + i], M[5 * NB + i], M[6 * NB + i], M[7 * NB + i] = m[4], m[5], m[6], m[7]
    M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i] = m[8], m[9], m[10], m[11]


@inline
def _row9(r):
    return (r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8])


@_jit
def _pivots(P, q, k, centre, a, n):
    """Rows u (0..2) and v (3..5) of each body's moving pivot ``centre + B(q)`` into ``P``, with
    ``k`` (4, 3) the evoluta's control points and ``a`` the unit axis (:func:`.pivot_uv`)."""
    ax, ay, az = a[0], a[1], a[2]
    cx, cy, cz = centre[0], centre[1], centre[2]
    for i in range(n):
        bx, by, bz = bezier3(k, q[i])
        P[0, i], P[1, i], P[2, i], P[3, i], P[4, i], P[5, i] = pivot_uv(ax, ay, az, cx + bx, cy + by, cz + bz)


@_jit
def _dof_fixed(M, c, s, ra, rc, rs, u, v, n, one):
    """``M = M [R | t]`` for every body of the block, a DOF with a fixed pivot."""
    ra9, rc9, rs9 = _row9(ra), _row9(rc), _row9(rs)
    u0, u1, u2, v0, v1, v2 = u[0], u[1], u[2], v[0], v[1], v[2]
    for i in range(n):
        _put(M, i, affine_mul(_get(M, i), dof_affine(c[i], s[i], ra9, rc9, rs9, u0, u1, u2, v0, v1, v2, one)))


@_jit
def _dof_moving(M, c, s, ra, rc, rs, P, n, one):
    """``M = M [R | t]`` for every body of the block, a DOF whose pivot moves (evoluta)."""
    ra9, rc9, rs9 = _row9(ra), _row9(rc), _row9(rs)
    for i in range(n):
        r = dof_affine(c[i], s[i], ra9, rc9, rs9, P[0, i], P[1, i], P[2, i], P[3, i], P[4, i], P[5, i], one)
        _put(M, i, affine_mul(_get(M, i), r))


@_jit
def _offset(M, o, n):
    """``M = O M`` for every body, ``o`` (12,) the fixed affine O row-major."""
    q = (o[0], o[1], o[2], o[3], o[4], o[5], o[6], o[7], o[8], o[9], o[10], o[11])
    for i in range(n):
        _put(M, i, affine_mul(q, _get(M, i)))


@_jit
def _world(Q, M, n):
    """``M = Q M`` for every body of the block, ``Q`` the parent's world rows (12 · NB): in place
    on ``M`` so that reads and writes fall in two arrays (LLVM then vectorises the loop)."""
    for i in range(n):
        _put(M, i, affine_mul(_get(Q, i), _get(M, i)))


# A rotation about ±e_k turns columns i1, i2 of M (the two other axes, cyclic after k) and adds
# M t (:func:`.axis_turn`). One function per axis so that the rows are compile-time offsets
# (LLVM then vectorises).


@_jit
def _dof_x(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±x with a fixed pivot (p_y, p_z = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        a1, a2 = M[NB + i], M[2 * NB + i]
        M[NB + i], M[2 * NB + i] = turn(a1, a2, cc, ss)
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[5 * NB + i], M[6 * NB + i]
        M[5 * NB + i], M[6 * NB + i] = turn(a1, a2, cc, ss)
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[9 * NB + i], M[10 * NB + i]
        M[9 * NB + i], M[10 * NB + i] = turn(a1, a2, cc, ss)
        M[11 * NB + i] += a1 * t1 + a2 * t2


@_jit
def _dof_y(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±y with a fixed pivot (p_z, p_x = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        a1, a2 = M[2 * NB + i], M[i]
        M[2 * NB + i], M[i] = turn(a1, a2, cc, ss)
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[6 * NB + i], M[4 * NB + i]
        M[6 * NB + i], M[4 * NB + i] = turn(a1, a2, cc, ss)
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[10 * NB + i], M[8 * NB + i]
        M[10 * NB + i], M[8 * NB + i] = turn(a1, a2, cc, ss)
        M[11 * NB + i] += a1 * t1 + a2 * t2


@_jit
def _dof_z(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±z with a fixed pivot (p_x, p_y = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        a1, a2 = M[i], M[NB + i]
        M[i], M[NB + i] = turn(a1, a2, cc, ss)
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[4 * NB + i], M[5 * NB + i]
        M[4 * NB + i], M[5 * NB + i] = turn(a1, a2, cc, ss)
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[8 * NB + i], M[9 * NB + i]
        M[8 * NB + i], M[9 * NB + i] = turn(a1, a2, cc, ss)
        M[11 * NB + i] += a1 * t1 + a2 * t2


# The same three applied to the identity (a joint's first DOF): the rotation and translation
# written straight into M, its 12 rows stored once instead of an identity read back and rewritten.


@_jit
def _set_x(M, c, s, sg, p1, p2, n, one):
    """``M = [R | t]`` for a DOF about ±x with a fixed pivot (what :func:`_dof_x` makes of I)."""
    zero = one - one
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        _put(M, i, (one, zero, zero, zero, zero, cc, -ss, t1, zero, ss, cc, t2))


@_jit
def _set_y(M, c, s, sg, p1, p2, n, one):
    """``M = [R | t]`` for a DOF about ±y with a fixed pivot (what :func:`_dof_y` makes of I)."""
    zero = one - one
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        _put(M, i, (cc, zero, ss, t2, zero, one, zero, zero, -ss, zero, cc, t1))


@_jit
def _set_z(M, c, s, sg, p1, p2, n, one):
    """``M = [R | t]`` for a DOF about ±z with a fixed pivot (what :func:`_dof_z` makes of I)."""
    zero = one - one
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t1, t2 = axis_turn(cc, ss, p1, p2, one)
        _put(M, i, (cc, -ss, zero, t1, ss, cc, zero, t2, zero, zero, one, zero))

