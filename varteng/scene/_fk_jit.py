"""The numba kernel of forward kinematics (the JIT path of :mod:`varteng.scene.fk`).

Imported only when :func:`varteng.scene.fk.forward` first runs with the JIT on, so importing
varteng does not import numba; compiled on first call per dtype and cached on disk
(``cache=True``).

Layout: struct of arrays with bodies last, in blocks of :data:`NB` bodies. Per block: the poses
are clipped and transposed into DOF rows, coupled limits clamp them, a branch-free polynomial
``sincos`` (float64 inside) gives every DOF's cosine and sine; then for each joint (in
topological order) and each of its DOFs one loop over the block's bodies multiplies the DOF's
affine matrix ``[R | t]`` in. The scratch rows are ``NB`` apart with ``NB`` a compile-time
constant, so LLVM can prove them disjoint and vectorises these loops (a helper called inside a
loop would not be inlined, so the loop bodies are written out). A block's world matrices stay
in a (J · 12 · NB) scratch that fits in L2, each joint's composed in place in its own rows
(the parent's rows are another slice of it); the last loop writes them out as (B, J, 4, 4).
``fastmath={"contract"}`` only lets LLVM fuse multiply-adds.

With ``R = aaᵀ + c (I - aaᵀ) + s K`` (K the cross-product matrix of the unit axis a), the
translation of a rotation about the pivot p is ``t = p - R p = (1 - c) u - s v`` with
``u = p - a (a·p)`` and ``v = a × p``; for a fixed pivot u and v are constants of the plan.
"""

from __future__ import annotations

import math

import numba
import numpy as np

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
    result takes its cosines and sines from shorter polynomials (error below 2e-9).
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
    short = out.itemsize == 4
    for b0 in range(0, B, NB):
        n = min(NB, B - b0)
        _load(Q, pose, b0, n)
        if mod_d.shape[0]:
            _modifiers(Q, X, mod_d, mod_o, mod_lo, mod_hi, lo, span, n)
        for d in range(D):
            if short:
                _sincos32(Q[d * NB:d * NB + n], lo[d], span[d], C[d * NB:d * NB + n], S[d * NB:d * NB + n], n)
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
        # write the block out: out (B, J · 16) holds the rows of the (B, J, 4, 4) result. Joint by
        # joint, each body's 16 values are one cache line and the joint's rows stay in L1.
        zero = one - one
        for j in range(J):
            base = j * 12 * NB
            o = 16 * j
            for i in range(n):
                row = out[b0 + i]
                for k in range(12):
                    row[o + k] = W[base + k * NB + i]
                if rows_set:
                    continue
                row[o + 12] = zero
                row[o + 13] = zero
                row[o + 14] = zero
                row[o + 15] = one


@_jit
def _load(Q, pose, b0, n):
    """The block's positions clipped to [0, 1], transposed into DOF rows of ``Q``."""
    D = pose.shape[1]
    for i in range(n):
        row = pose[b0 + i]
        for d in range(D):
            v = np.float64(row[d])
            Q[d * NB + i] = min(max(v, 0.0), 1.0)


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


# sin and cos of r in [-π/4, π/4]: Taylor to r^15 and r^16 (truncation below 1e-16)
_S1, _S2, _S3, _S4 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_S5, _S6, _S7 = -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0
_C1, _C2, _C3, _C4 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0
_C5, _C6, _C7, _C8 = -1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0, 1.0 / 20922789888000.0
_TWO_OVER_PI = 0.6366197723675814
_PIO2_HI = 1.5707963267948966          # π/2 in two parts (Cody and Waite)
_PIO2_LO = 6.123233995736766e-17


@_jit
def _sincos(q, lo, span, c, s, n):
    """``c``, ``s`` = cos and sin of ``lo + q · span`` (float64 inside), branch-free so that the
    loop vectorises: reduction to [-π/4, π/4] by the nearest multiple of π/2, two polynomials,
    the quadrant picking and signing them."""
    for i in range(n):
        x = lo + q[i] * span
        k = math.floor(x * _TWO_OVER_PI + 0.5)
        r = (x - k * _PIO2_HI) - k * _PIO2_LO
        z = r * r
        sr = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * (_S6 + z * _S7))))))
        cr = 1.0 + z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * (_C6 + z * (_C7 + z * _C8)))))))
        quad = int(k) & 3
        sv = cr if quad & 1 else sr
        cv = sr if quad & 1 else cr
        s[i] = -sv if quad & 2 else sv
        c[i] = -cv if (quad + 1) & 2 else cv


@_jit
def _sincos32(q, lo, span, c, s, n):
    """:func:`_sincos` for a float32 result: Taylor to r^9 and r^10 (truncation below 2e-9 on
    [-π/4, π/4], far below float32's rounding), the same reduction and quadrants."""
    for i in range(n):
        x = lo + q[i] * span
        k = math.floor(x * _TWO_OVER_PI + 0.5)
        r = (x - k * _PIO2_HI) - k * _PIO2_LO
        z = r * r
        sr = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * _S4)))
        cr = 1.0 + z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * _C5))))
        quad = int(k) & 3
        sv = cr if quad & 1 else sr
        cv = sr if quad & 1 else cr
        s[i] = -sv if quad & 2 else sv
        c[i] = -cv if (quad + 1) & 2 else cv


@_jit
def _identity(M, n, one):
    zero = one - one
    for k in range(12):
        v = one if k == 0 or k == 5 or k == 10 else zero
        for i in range(n):
            M[k * NB + i] = v


@_jit
def _pivots(P, q, k, centre, a, n):
    """Rows u (0..2) and v (3..5) of each body's moving pivot ``centre + B(q)`` into ``P``, with
    ``k`` (4, 3) the evoluta's control points and ``a`` the unit axis."""
    ax, ay, az = a[0], a[1], a[2]
    for i in range(n):
        t = q[i]
        u = 1.0 - t
        b0, b1, b2, b3 = u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t
        px = centre[0] + b0 * k[0, 0] + b1 * k[1, 0] + b2 * k[2, 0] + b3 * k[3, 0]
        py = centre[1] + b0 * k[0, 1] + b1 * k[1, 1] + b2 * k[2, 1] + b3 * k[3, 1]
        pz = centre[2] + b0 * k[0, 2] + b1 * k[1, 2] + b2 * k[2, 2] + b3 * k[3, 2]
        ap = ax * px + ay * py + az * pz
        P[0, i] = px - ax * ap
        P[1, i] = py - ay * ap
        P[2, i] = pz - az * ap
        P[3, i] = ay * pz - az * py
        P[4, i] = az * px - ax * pz
        P[5, i] = ax * py - ay * px


@_jit
def _dof_fixed(M, c, s, ra, rc, rs, u, v, n, one):
    """``M = M [R | t]`` for every body of the block, a DOF with a fixed pivot."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = ra[0], ra[1], ra[2], ra[3], ra[4], ra[5], ra[6], ra[7], ra[8]
    c0, c1, c2, c3, c4, c5, c6, c7, c8 = rc[0], rc[1], rc[2], rc[3], rc[4], rc[5], rc[6], rc[7], rc[8]
    s0, s1, s2, s3, s4, s5, s6, s7, s8 = rs[0], rs[1], rs[2], rs[3], rs[4], rs[5], rs[6], rs[7], rs[8]
    u0, u1, u2, v0, v1, v2 = u[0], u[1], u[2], v[0], v[1], v[2]
    for i in range(n):
        cc = c[i]
        ss = s[i]
        t = one - cc
        t0 = t * u0 - ss * v0
        t1 = t * u1 - ss * v1
        t2 = t * u2 - ss * v2
        m00, m01, m02, m03 = M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i]
        m10, m11, m12, m13 = M[4 * NB + i], M[5 * NB + i], M[6 * NB + i], M[7 * NB + i]
        m20, m21, m22, m23 = M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i]
        r00 = a0 + cc * c0 + ss * s0
        r01 = a1 + cc * c1 + ss * s1
        r02 = a2 + cc * c2 + ss * s2
        r10 = a3 + cc * c3 + ss * s3
        r11 = a4 + cc * c4 + ss * s4
        r12 = a5 + cc * c5 + ss * s5
        r20 = a6 + cc * c6 + ss * s6
        r21 = a7 + cc * c7 + ss * s7
        r22 = a8 + cc * c8 + ss * s8
        M[i] = m00 * r00 + m01 * r10 + m02 * r20
        M[NB + i] = m00 * r01 + m01 * r11 + m02 * r21
        M[2 * NB + i] = m00 * r02 + m01 * r12 + m02 * r22
        M[3 * NB + i] = m00 * t0 + m01 * t1 + m02 * t2 + m03
        M[4 * NB + i] = m10 * r00 + m11 * r10 + m12 * r20
        M[5 * NB + i] = m10 * r01 + m11 * r11 + m12 * r21
        M[6 * NB + i] = m10 * r02 + m11 * r12 + m12 * r22
        M[7 * NB + i] = m10 * t0 + m11 * t1 + m12 * t2 + m13
        M[8 * NB + i] = m20 * r00 + m21 * r10 + m22 * r20
        M[9 * NB + i] = m20 * r01 + m21 * r11 + m22 * r21
        M[10 * NB + i] = m20 * r02 + m21 * r12 + m22 * r22
        M[11 * NB + i] = m20 * t0 + m21 * t1 + m22 * t2 + m23


@_jit
def _dof_moving(M, c, s, ra, rc, rs, P, n, one):
    """``M = M [R | t]`` for every body of the block, a DOF whose pivot moves (evoluta)."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = ra[0], ra[1], ra[2], ra[3], ra[4], ra[5], ra[6], ra[7], ra[8]
    c0, c1, c2, c3, c4, c5, c6, c7, c8 = rc[0], rc[1], rc[2], rc[3], rc[4], rc[5], rc[6], rc[7], rc[8]
    s0, s1, s2, s3, s4, s5, s6, s7, s8 = rs[0], rs[1], rs[2], rs[3], rs[4], rs[5], rs[6], rs[7], rs[8]
    for i in range(n):
        cc = c[i]
        ss = s[i]
        t = one - cc
        t0 = t * P[0, i] - ss * P[3, i]
        t1 = t * P[1, i] - ss * P[4, i]
        t2 = t * P[2, i] - ss * P[5, i]
        m00, m01, m02, m03 = M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i]
        m10, m11, m12, m13 = M[4 * NB + i], M[5 * NB + i], M[6 * NB + i], M[7 * NB + i]
        m20, m21, m22, m23 = M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i]
        r00 = a0 + cc * c0 + ss * s0
        r01 = a1 + cc * c1 + ss * s1
        r02 = a2 + cc * c2 + ss * s2
        r10 = a3 + cc * c3 + ss * s3
        r11 = a4 + cc * c4 + ss * s4
        r12 = a5 + cc * c5 + ss * s5
        r20 = a6 + cc * c6 + ss * s6
        r21 = a7 + cc * c7 + ss * s7
        r22 = a8 + cc * c8 + ss * s8
        M[i] = m00 * r00 + m01 * r10 + m02 * r20
        M[NB + i] = m00 * r01 + m01 * r11 + m02 * r21
        M[2 * NB + i] = m00 * r02 + m01 * r12 + m02 * r22
        M[3 * NB + i] = m00 * t0 + m01 * t1 + m02 * t2 + m03
        M[4 * NB + i] = m10 * r00 + m11 * r10 + m12 * r20
        M[5 * NB + i] = m10 * r01 + m11 * r11 + m12 * r21
        M[6 * NB + i] = m10 * r02 + m11 * r12 + m12 * r22
        M[7 * NB + i] = m10 * t0 + m11 * t1 + m12 * t2 + m13
        M[8 * NB + i] = m20 * r00 + m21 * r10 + m22 * r20
        M[9 * NB + i] = m20 * r01 + m21 * r11 + m22 * r21
        M[10 * NB + i] = m20 * r02 + m21 * r12 + m22 * r22
        M[11 * NB + i] = m20 * t0 + m21 * t1 + m22 * t2 + m23


@_jit
def _offset(M, o, n):
    """``M = O M`` for every body, ``o`` (12,) the fixed affine O row-major."""
    q00, q01, q02, q03 = o[0], o[1], o[2], o[3]
    q10, q11, q12, q13 = o[4], o[5], o[6], o[7]
    q20, q21, q22, q23 = o[8], o[9], o[10], o[11]
    for i in range(n):
        m00, m01, m02, m03 = M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i]
        m10, m11, m12, m13 = M[4 * NB + i], M[5 * NB + i], M[6 * NB + i], M[7 * NB + i]
        m20, m21, m22, m23 = M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i]
        M[i] = q00 * m00 + q01 * m10 + q02 * m20
        M[NB + i] = q00 * m01 + q01 * m11 + q02 * m21
        M[2 * NB + i] = q00 * m02 + q01 * m12 + q02 * m22
        M[3 * NB + i] = q00 * m03 + q01 * m13 + q02 * m23 + q03
        M[4 * NB + i] = q10 * m00 + q11 * m10 + q12 * m20
        M[5 * NB + i] = q10 * m01 + q11 * m11 + q12 * m21
        M[6 * NB + i] = q10 * m02 + q11 * m12 + q12 * m22
        M[7 * NB + i] = q10 * m03 + q11 * m13 + q12 * m23 + q13
        M[8 * NB + i] = q20 * m00 + q21 * m10 + q22 * m20
        M[9 * NB + i] = q20 * m01 + q21 * m11 + q22 * m21
        M[10 * NB + i] = q20 * m02 + q21 * m12 + q22 * m22
        M[11 * NB + i] = q20 * m03 + q21 * m13 + q22 * m23 + q23


@_jit
def _world(Q, M, n):
    """``M = Q M`` for every body of the block, ``Q`` the parent's world rows (12 · NB): in place
    on ``M`` so that reads and writes fall in two arrays (LLVM then vectorises the loop)."""
    for i in range(n):
        q00, q01, q02, q03 = Q[i], Q[NB + i], Q[2 * NB + i], Q[3 * NB + i]
        q10, q11, q12, q13 = Q[4 * NB + i], Q[5 * NB + i], Q[6 * NB + i], Q[7 * NB + i]
        q20, q21, q22, q23 = Q[8 * NB + i], Q[9 * NB + i], Q[10 * NB + i], Q[11 * NB + i]
        m00, m01, m02, m03 = M[i], M[NB + i], M[2 * NB + i], M[3 * NB + i]
        m10, m11, m12, m13 = M[4 * NB + i], M[5 * NB + i], M[6 * NB + i], M[7 * NB + i]
        m20, m21, m22, m23 = M[8 * NB + i], M[9 * NB + i], M[10 * NB + i], M[11 * NB + i]
        M[i] = q00 * m00 + q01 * m10 + q02 * m20
        M[NB + i] = q00 * m01 + q01 * m11 + q02 * m21
        M[2 * NB + i] = q00 * m02 + q01 * m12 + q02 * m22
        M[3 * NB + i] = q00 * m03 + q01 * m13 + q02 * m23 + q03
        M[4 * NB + i] = q10 * m00 + q11 * m10 + q12 * m20
        M[5 * NB + i] = q10 * m01 + q11 * m11 + q12 * m21
        M[6 * NB + i] = q10 * m02 + q11 * m12 + q12 * m22
        M[7 * NB + i] = q10 * m03 + q11 * m13 + q12 * m23 + q13
        M[8 * NB + i] = q20 * m00 + q21 * m10 + q22 * m20
        M[9 * NB + i] = q20 * m01 + q21 * m11 + q22 * m21
        M[10 * NB + i] = q20 * m02 + q21 * m12 + q22 * m22
        M[11 * NB + i] = q20 * m03 + q21 * m13 + q22 * m23 + q23


# A rotation about ±e_k turns columns i1, i2 of M (the two other axes, cyclic after k):
# col_i1' = c col_i1 + s' col_i2, col_i2' = c col_i2 - s' col_i1 with s' = ±s, and adds M t with
# t_i1 = (1 - c) p_i1 + s' p_i2, t_i2 = (1 - c) p_i2 - s' p_i1 (t_k = 0). One function per axis
# so that the rows are compile-time offsets (LLVM then vectorises).


@_jit
def _dof_x(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±x with a fixed pivot (p_y, p_z = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t = one - cc
        t1 = t * p1 + ss * p2
        t2 = t * p2 - ss * p1
        a1, a2 = M[NB + i], M[2 * NB + i]
        M[NB + i] = cc * a1 + ss * a2
        M[2 * NB + i] = cc * a2 - ss * a1
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[5 * NB + i], M[6 * NB + i]
        M[5 * NB + i] = cc * a1 + ss * a2
        M[6 * NB + i] = cc * a2 - ss * a1
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[9 * NB + i], M[10 * NB + i]
        M[9 * NB + i] = cc * a1 + ss * a2
        M[10 * NB + i] = cc * a2 - ss * a1
        M[11 * NB + i] += a1 * t1 + a2 * t2


@_jit
def _dof_y(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±y with a fixed pivot (p_z, p_x = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t = one - cc
        t1 = t * p1 + ss * p2
        t2 = t * p2 - ss * p1
        a1, a2 = M[2 * NB + i], M[i]
        M[2 * NB + i] = cc * a1 + ss * a2
        M[i] = cc * a2 - ss * a1
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[6 * NB + i], M[4 * NB + i]
        M[6 * NB + i] = cc * a1 + ss * a2
        M[4 * NB + i] = cc * a2 - ss * a1
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[10 * NB + i], M[8 * NB + i]
        M[10 * NB + i] = cc * a1 + ss * a2
        M[8 * NB + i] = cc * a2 - ss * a1
        M[11 * NB + i] += a1 * t1 + a2 * t2


@_jit
def _dof_z(M, c, s, sg, p1, p2, n, one):
    """``M = M [R | t]`` for a DOF about ±z with a fixed pivot (p_x, p_y = p1, p2)."""
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t = one - cc
        t1 = t * p1 + ss * p2
        t2 = t * p2 - ss * p1
        a1, a2 = M[i], M[NB + i]
        M[i] = cc * a1 + ss * a2
        M[NB + i] = cc * a2 - ss * a1
        M[3 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[4 * NB + i], M[5 * NB + i]
        M[4 * NB + i] = cc * a1 + ss * a2
        M[5 * NB + i] = cc * a2 - ss * a1
        M[7 * NB + i] += a1 * t1 + a2 * t2
        a1, a2 = M[8 * NB + i], M[9 * NB + i]
        M[8 * NB + i] = cc * a1 + ss * a2
        M[9 * NB + i] = cc * a2 - ss * a1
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
        t = one - cc
        M[i] = one
        M[NB + i] = zero
        M[2 * NB + i] = zero
        M[3 * NB + i] = zero
        M[4 * NB + i] = zero
        M[5 * NB + i] = cc
        M[6 * NB + i] = -ss
        M[7 * NB + i] = t * p1 + ss * p2
        M[8 * NB + i] = zero
        M[9 * NB + i] = ss
        M[10 * NB + i] = cc
        M[11 * NB + i] = t * p2 - ss * p1


@_jit
def _set_y(M, c, s, sg, p1, p2, n, one):
    """``M = [R | t]`` for a DOF about ±y with a fixed pivot (what :func:`_dof_y` makes of I)."""
    zero = one - one
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t = one - cc
        M[i] = cc
        M[NB + i] = zero
        M[2 * NB + i] = ss
        M[3 * NB + i] = t * p2 - ss * p1
        M[4 * NB + i] = zero
        M[5 * NB + i] = one
        M[6 * NB + i] = zero
        M[7 * NB + i] = zero
        M[8 * NB + i] = -ss
        M[9 * NB + i] = zero
        M[10 * NB + i] = cc
        M[11 * NB + i] = t * p1 + ss * p2


@_jit
def _set_z(M, c, s, sg, p1, p2, n, one):
    """``M = [R | t]`` for a DOF about ±z with a fixed pivot (what :func:`_dof_z` makes of I)."""
    zero = one - one
    for i in range(n):
        cc = c[i]
        ss = sg * s[i]
        t = one - cc
        M[i] = cc
        M[NB + i] = -ss
        M[2 * NB + i] = zero
        M[3 * NB + i] = t * p1 + ss * p2
        M[4 * NB + i] = ss
        M[5 * NB + i] = cc
        M[6 * NB + i] = zero
        M[7 * NB + i] = t * p2 - ss * p1
        M[8 * NB + i] = zero
        M[9 * NB + i] = zero
        M[10 * NB + i] = one
        M[11 * NB + i] = zero
