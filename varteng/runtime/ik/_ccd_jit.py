"""The numba kernel of CCD for one effector (the common case: a hand or a foot), used by
:mod:`.ccd` when numba imports and ``VARTENG_NO_JIT`` is not set; the Python code in
:mod:`.ccd` and :mod:`.common` is the reference and serves everything else (several effectors,
coupled limits, no numba).

It is the same algorithm step for step — the chain FK of :meth:`.common.Chain.fk`, the sweep of
:func:`.ccd.sweep`, the pattern move of :class:`.ccd.CCD`, the stopping rules of
:func:`.common.run` and the restarts of :func:`.common.multistart` — over arrays, one body after
another, so a batch gives exactly what its bodies give one by one. (``atan2`` comes from libm
here and from numpy there, which can differ in the last bit: the two paths agree closely, not
bit for bit.)

Arrays: per movable DOF ``i`` (n of them) ``kind`` (0/1/2 axis ±x/±y/±z, 3 any), ``sign``,
``axis`` (n, 3), ``centre`` (n, 3), ``evo`` (n, 4, 3) with ``has_evo``, ``lo``/``span``/``hi``
(radians), ``src`` (the DOF whose frame feeds this one, -1 for the world), ``has_g``; per body
``G`` (B, n, 12) fixed transforms, ``q`` (B, 3) the effector point in the frame after DOF ``qsrc``,
``T`` (B, 3) targets, ``p0`` (B, n) start positions.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ...jitnote import install as _note_compiles
from ...scene._jit_helpers import affine_mul, bezier3, dof_affine, pivot_uv, rodrigues_rows, turn

_note_compiles()  # the first compile in a fresh install says so on stderr

TAU = 2.0 * math.pi


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _compose(A, B, out):
    out[0] = A[0] * B[0] + A[1] * B[3] + A[2] * B[6]
    out[1] = A[0] * B[1] + A[1] * B[4] + A[2] * B[7]
    out[2] = A[0] * B[2] + A[1] * B[5] + A[2] * B[8]
    out[3] = A[3] * B[0] + A[4] * B[3] + A[5] * B[6]
    out[4] = A[3] * B[1] + A[4] * B[4] + A[5] * B[7]
    out[5] = A[3] * B[2] + A[4] * B[5] + A[5] * B[8]
    out[6] = A[6] * B[0] + A[7] * B[3] + A[8] * B[6]
    out[7] = A[6] * B[1] + A[7] * B[4] + A[8] * B[7]
    out[8] = A[6] * B[2] + A[7] * B[5] + A[8] * B[8]
    out[9] = A[0] * B[9] + A[1] * B[10] + A[2] * B[11] + A[9]
    out[10] = A[3] * B[9] + A[4] * B[10] + A[5] * B[11] + A[10]
    out[11] = A[6] * B[9] + A[7] * B[10] + A[8] * B[11] + A[11]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _centre(i, p, centre, evo, has_evo, c):
    c[0], c[1], c[2] = centre[i, 0], centre[i, 1], centre[i, 2]
    if has_evo[i]:
        bx, by, bz = bezier3(evo[i], p)
        c[0], c[1], c[2] = c[0] + bx, c[1] + by, c[2] + bz


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _apply_dof(F, i, p, kind, sign, axis, centre, evo, has_evo, lo, span, out, w, P, c):
    """out ← F @ A_i(p); w, P ← the DOF's world axis and pivot (as common.apply_dof)."""
    _centre(i, p, centre, evo, has_evo, c)
    cx, cy, cz = c[0], c[1], c[2]
    f0, f1, f2, f3, f4, f5, f6, f7, f8 = F[0], F[1], F[2], F[3], F[4], F[5], F[6], F[7], F[8]
    P[0] = f0 * cx + f1 * cy + f2 * cz + F[9]
    P[1] = f3 * cx + f4 * cy + f5 * cz + F[10]
    P[2] = f6 * cx + f7 * cy + f8 * cz + F[11]
    th = lo[i] + p * span[i]
    co = math.cos(th)
    s = math.sin(th)
    k = kind[i]
    if k == 0:
        sg = sign[i]
        s = s * sg
        n0, n3, n6 = f0, f3, f6
        (n1, n2), (n4, n5), (n7, n8) = turn(f1, f2, co, s), turn(f4, f5, co, s), turn(f7, f8, co, s)
        w[0], w[1], w[2] = sg * f0, sg * f3, sg * f6
    elif k == 1:
        sg = sign[i]
        s = s * sg
        n1, n4, n7 = f1, f4, f7
        (n2, n0), (n5, n3), (n8, n6) = turn(f2, f0, co, s), turn(f5, f3, co, s), turn(f8, f6, co, s)
        w[0], w[1], w[2] = sg * f1, sg * f4, sg * f7
    elif k == 2:
        sg = sign[i]
        s = s * sg
        n2, n5, n8 = f2, f5, f8
        (n0, n1), (n3, n4), (n6, n7) = turn(f0, f1, co, s), turn(f3, f4, co, s), turn(f6, f7, co, s)
        w[0], w[1], w[2] = sg * f2, sg * f5, sg * f8
    else:
        ax, ay, az = axis[i, 0], axis[i, 1], axis[i, 2]
        ra, rc, rs = rodrigues_rows(ax, ay, az)
        u0, u1, u2, v0, v1, v2 = pivot_uv(ax, ay, az, cx, cy, cz)
        Fa = (f0, f1, f2, F[9], f3, f4, f5, F[10], f6, f7, f8, F[11])
        m = affine_mul(Fa, dof_affine(co, s, ra, rc, rs, u0, u1, u2, v0, v1, v2, 1.0))
        out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], out[8] = (m[0], m[1], m[2], m[4], m[5],
                                                                                  m[6], m[8], m[9], m[10])
        out[9], out[10], out[11] = m[3], m[7], m[11]
        w[0] = f0 * ax + f1 * ay + f2 * az
        w[1] = f3 * ax + f4 * ay + f5 * az
        w[2] = f6 * ax + f7 * ay + f8 * az
        return
    out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], out[8] = n0, n1, n2, n3, n4, n5, n6, n7, n8
    out[9] = P[0] - (n0 * cx + n1 * cy + n2 * cz)
    out[10] = P[1] - (n3 * cx + n4 * cy + n5 * cz)
    out[11] = P[2] - (n6 * cx + n7 * cy + n8 * cz)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _fk(p, Gb, qb, qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, W, P, Fin, Fout, E, c):
    n = p.shape[0]
    for i in range(n):
        s = src[i]
        if s < 0:
            if has_g[i]:
                Fin[i, :] = Gb[i]
            else:
                Fin[i, :] = 0.0
                Fin[i, 0] = Fin[i, 4] = Fin[i, 8] = 1.0
        elif has_g[i]:
            _compose(Fout[s], Gb[i], Fin[i])
        else:
            Fin[i, :] = Fout[s]
        _apply_dof(Fin[i], i, p[i], kind, sign, axis, centre, evo, has_evo, lo, span, Fout[i], W[i], P[i], c)
    F = Fout[qsrc]
    x, y, z = qb[0], qb[1], qb[2]
    E[0] = F[0] * x + F[1] * y + F[2] * z + F[9]
    E[1] = F[3] * x + F[4] * y + F[5] * z + F[10]
    E[2] = F[6] * x + F[7] * y + F[8] * z + F[11]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _rotate(E, w, P, cd, sd, out):
    ux, uy, uz = E[0] - P[0], E[1] - P[1], E[2] - P[2]
    wx, wy, wz = w[0], w[1], w[2]
    k = (wx * ux + wy * uy + wz * uz) * (1.0 - cd)
    out[0] = P[0] + ux * cd + (wy * uz - wz * uy) * sd + wx * k
    out[1] = P[1] + uy * cd + (wz * ux - wx * uz) * sd + wy * k
    out[2] = P[2] + uz * cd + (wx * uy - wy * ux) * sd + wz * k


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _sweep(p, Tb, W, P, Fin, E, kind, sign, axis, centre, evo, has_evo, lo, span, hi, gain, clo, chi, soft,
           max_turn, c, c2, tmp):
    """One CCD iteration (as ccd.sweep); E is the effector at the start, tracked to the end."""
    tx, ty, tz = Tb[0], Tb[1], Tb[2]
    for i in range(p.shape[0] - 1, -1, -1):
        wx, wy, wz = W[i, 0], W[i, 1], W[i, 2]
        px, py, pz = P[i, 0], P[i, 1], P[i, 2]
        ux, uy, uz = E[0] - px, E[1] - py, E[2] - pz
        vx, vy, vz = tx - px, ty - py, tz - pz
        du = ux * wx + uy * wy + uz * wz
        dv = vx * wx + vy * wy + vz * wz
        ux, uy, uz = ux - du * wx, uy - du * wy, uz - du * wz
        vx, vy, vz = vx - dv * wx, vy - dv * wy, vz - dv * wz
        uu = ux * ux + uy * uy + uz * uz
        dot = ux * vx + uy * vy + uz * vz
        crs = wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx)
        S = 0.0
        C = 0.0
        if uu > 1e-20 * (du * du + uu):
            S = S + 1.0 * crs
            C = C + 1.0 * dot
        lo_s, sp = lo[i], span[i]
        th = lo_s + p[i] * sp
        a = math.atan2(S, C)
        a = -max_turn if a < -max_turn else (max_turn if a > max_turn else a)
        g = th + a * gain[i]
        if soft < 1.0:  # the part of the turn that leaves the comfort range counts less
            bh = th if th > chi[i] else chi[i]
            bl = th if th < clo[i] else clo[i]
            if g > bh:
                g = bh + (g - bh) * soft
            elif g < bl:
                g = bl + (g - bl) * soft
        l, h = lo[i], hi[i]
        g1 = g - TAU if g > h else (g + TAU if g < l else g)
        if (g1 >= l) and (g1 <= h):
            x = (g1 - lo_s) / sp
        else:  # the limit nearest in angle
            x = ((l if math.cos(l - g) > math.cos(h - g) else h) - lo_s) / sp
        pn = 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)
        d = (lo_s + pn * sp) - th
        cd, sd = math.cos(d), math.sin(d)
        if not has_evo[i]:
            _rotate(E, W[i], P[i], cd, sd, tmp)
            E[0], E[1], E[2] = tmp[0], tmp[1], tmp[2]
        else:
            f = Fin[i]
            _centre(i, p[i], centre, evo, has_evo, c)
            _centre(i, pn, centre, evo, has_evo, c2)
            mx, my, mz = c2[0] - c[0], c2[1] - c[1], c2[2] - c[2]
            Pn = np.empty(3)
            Pn[0] = px + f[0] * mx + f[1] * my + f[2] * mz
            Pn[1] = py + f[3] * mx + f[4] * my + f[5] * mz
            Pn[2] = pz + f[6] * mx + f[7] * my + f[8] * mz
            tn = lo_s + pn * sp
            h3 = np.empty(3)
            _rotate(P[i], W[i], Pn, math.cos(tn), math.sin(tn), h3)
            _rotate(E, W[i], P[i], cd, sd, tmp)
            E[0], E[1], E[2] = tmp[0] + h3[0] - px, tmp[1] + h3[1] - py, tmp[2] + h3[2] - pz
        p[i] = pn


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _obj(E, Tb):
    dx, dy, dz = E[0] - Tb[0], E[1] - Tb[1], E[2] - Tb[2]
    return 0.0 + 1.0 * (dx * dx + dy * dy + dz * dz)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _run(p, Gb, qb, Tb, limit, tol, accelerate, factors, stall, window, progress, max_turn,
         qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, hi, gain, clo, chi, soft, best_p,
         S3, Sn3, Sn12, Sn, hist):
    """One attempt (as common.run for one body). Returns (err, iterations, obj); best_p ← pose.
    Scratch: S3 (4, 3), Sn3 (4, n, 3), Sn12 (4, n, 12), Sn (3, n), hist (>= limit + 1)."""
    n = p.shape[0]
    W, P, W2, P2 = Sn3[0], Sn3[1], Sn3[2], Sn3[3]
    Fin, Fout, Fin2, Fout2 = Sn12[0], Sn12[1], Sn12[2], Sn12[3]
    E, E2, c, c2 = S3[0], S3[1], S3[2], S3[3]
    tmp = np.empty(3)
    p0, p1, pt = Sn[0], Sn[1], Sn[2]
    have_fk = False
    best_obj = np.inf
    best_err = np.inf
    it = 0
    for it in range(limit + 1):
        if not have_fk:
            _fk(p, Gb, qb, qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, W, P, Fin, Fout,
                E, c)
        dx, dy, dz = E[0] - Tb[0], E[1] - Tb[1], E[2] - Tb[2]
        err = math.sqrt(dx * dx + dy * dy + dz * dz)
        obj = _obj(E, Tb)
        stalled = False
        if it == 0 or obj < best_obj:
            stalled = it > 0 and best_obj - obj <= stall * best_obj
            best_obj, best_err = obj, err
            best_p[:] = p
        else:
            stalled = True
        hist[it] = best_obj
        if it >= window and best_obj > (1.0 - progress) * hist[it - window]:
            stalled = True
        if err <= tol or it == limit or stalled:
            break
        # one step: sweep, then the pattern move
        p0[:] = p
        _sweep(p, Tb, W, P, Fin, E, kind, sign, axis, centre, evo, has_evo, lo, span, hi, gain, clo, chi, soft,
               max_turn, c, c2,
               tmp)
        have_fk = False
        if accelerate:
            p1[:] = p
            f_best = _obj(E, Tb)
            for factor in factors:
                for i in range(n):
                    x = p1[i] + factor * (p1[i] - p0[i])
                    pt[i] = 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)
                _fk(pt, Gb, qb, qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, W2, P2, Fin2,
                    Fout2, E2, c)
                f_try = _obj(E2, Tb)
                if not f_try < f_best:
                    break
                p[:] = pt
                f_best = f_try
                W[:], P[:], Fin[:], Fout[:], E[:] = W2, P2, Fin2, Fout2, E2
                have_fk = True
    return best_err, it, best_obj


@numba.njit(cache=True, nogil=True, error_model="numpy")
def solve(G, q, T, p0, tol, max_iter, cap, accelerate, factors, seeds, stall, window, progress, max_turn,
          qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, hi, gain, clo, chi, soft, out_p, out_err,
          out_it):
    """CCD with restarts (as common.multistart) for each body b: out_p[b], out_err[b], out_it[b]."""
    B, n = p0.shape
    p = np.empty(n)
    bp = np.empty(n)
    bp2 = np.empty(n)
    S3 = np.empty((4, 3))
    Sn3 = np.empty((4, n, 3))
    Sn12 = np.empty((4, n, 12))
    Sn = np.empty((3, n))
    hist = np.empty(max_iter + 2)
    for b in range(B):
        p[:] = p0[b]
        err, its, obj = _run(p, G[b], q[b], T[b], cap, tol, accelerate, factors, stall, window, progress,
                             max_turn, qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, hi,
                             gain, clo, chi, soft, bp, S3, Sn3, Sn12, Sn, hist)
        for r in range(seeds.shape[0]):
            if err <= tol or its >= max_iter:
                break
            p[:] = seeds[r]
            budget = min(cap, max_iter - its)
            err2, its2, obj2 = _run(p, G[b], q[b], T[b], budget, tol, accelerate, factors, stall, window,
                                    progress, max_turn, qsrc, src, has_g, kind, sign, axis, centre, evo, has_evo,
                                    lo, span, hi, gain, clo, chi, soft, bp2, S3, Sn3, Sn12, Sn, hist)
            its += its2
            if obj2 < obj:
                err, obj = err2, obj2
                bp[:] = bp2
        out_p[b] = bp
        out_err[b] = err
        out_it[b] = its
