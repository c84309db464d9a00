"""The numba kernel of forward kinematics (stage 2 of :mod:`varteng.scene.fk`).

Imported only when :func:`varteng.scene.fk.forward` first runs with the JIT on, so importing
varteng does not import numba; compiled on first call per dtype and cached on disk
(``cache=True``).

Layout: struct of arrays with bodies last, in blocks of :data:`NB` bodies. For each joint (in
topological order) and each of its DOFs, one loop over the block's bodies builds the DOF's
affine matrix ``[R | t]`` from its cosine and sine and multiplies it in. The scratch rows are
``NB`` apart with ``NB`` a compile-time constant, so LLVM can prove the rows disjoint and
vectorises these branch-free loops (checked: the float32 kernel runs in AVX registers). A
block's world matrices stay in a (J · 12 · NB) scratch that fits in L2; the last loop writes
them out as (B, J, 4, 4). ``fastmath={"contract"}`` only lets LLVM fuse multiply-adds.

With ``R = aaᵀ + c (I - aaᵀ) + s K`` (K the cross-product matrix of the unit axis a), the
translation of a rotation about the pivot p is ``t = p - R p = (1 - c) u - s v`` with
``u = p - a (a·p)`` and ``v = a × p``; for a fixed pivot u and v are constants of the plan.
"""

from __future__ import annotations

import numba
import numpy as np

#: bodies per block (a compile-time constant of the kernel)
NB = 128

_jit = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})


@_jit
def compose(cT: np.ndarray, sT: np.ndarray, cen: np.ndarray, evo_row: np.ndarray, RA: np.ndarray,
            RC: np.ndarray, RS: np.ndarray, U: np.ndarray, V: np.ndarray, axis: np.ndarray,
            jdofs: np.ndarray, ndof: np.ndarray, offset: np.ndarray, off_rot: np.ndarray,
            parent: np.ndarray, out: np.ndarray, one: float) -> None:
    """Fill ``out`` (B, J · 16), the rows of (B, J, 4, 4), with world matrices.

    ``cT``, ``sT`` (D, B): cosine and sine of every DOF's angle; ``cen`` (E, 3, B) the moving
    pivots of evoluta DOFs, ``evo_row`` (D,) a DOF's row in it or -1. Per DOF (rows of 9 are a
    3×3 matrix row-major): ``RA`` = aaᵀ, ``RC`` = I - aaᵀ, ``RS`` = K; ``U``, ``V`` (D, 3) as
    above; ``axis`` (D, 3). Per joint: ``jdofs`` (J, 3) DOF indices, ``ndof`` (J,) used;
    ``offset`` (J, 12) the fixed affine transform above the joint, ``off_rot`` (J,) whether its
    rotation part is not the identity; ``parent`` (J,), ``parent[j] < j``, -1 for a root.
    ``one`` is 1 in the working dtype (so float32 stays float32).
    """
    D, B = cT.shape
    J = jdofs.shape[0]
    W = np.empty(J * 12 * NB, cT.dtype)
    M = np.empty(12 * NB, cT.dtype)
    P = np.empty((6, NB), cT.dtype)
    for b0 in range(0, B, NB):
        n = min(NB, B - b0)
        for j in range(J):
            _identity(M, n, one)
            for kk in range(ndof[j]):
                d = jdofs[j, kk]
                e = evo_row[d]
                if e < 0:
                    _dof_fixed(M, cT[d, b0:b0 + n], sT[d, b0:b0 + n], RA[d], RC[d], RS[d], U[d], V[d], n, one)
                else:
                    _pivots(P, cen[e, :, b0:b0 + n], axis[d], n)
                    _dof_moving(M, cT[d, b0:b0 + n], sT[d, b0:b0 + n], RA[d], RC[d], RS[d], P, n, one)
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
            W[j * 12 * NB:(j + 1) * 12 * NB] = M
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
                row[o + 12] = zero
                row[o + 13] = zero
                row[o + 14] = zero
                row[o + 15] = one


@_jit
def _identity(M, n, one):
    zero = one - one
    for k in range(12):
        v = one if k == 0 or k == 5 or k == 10 else zero
        for i in range(n):
            M[k * NB + i] = v


@_jit
def _pivots(P, cen, a, n):
    """Rows u (0..2) and v (3..5) of each body's moving pivot ``cen`` (3, n) into ``P`` (6, NB)."""
    ax, ay, az = a[0], a[1], a[2]
    for i in range(n):
        px, py, pz = cen[0, i], cen[1, i], cen[2, i]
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
