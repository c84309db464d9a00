"""Cyclic coordinate descent (Welman 1993), the method of the thesis (§4.6), on V-ART DOFs.

One iteration visits the chain's movable DOFs from the effector back to the base. For each DOF it
takes the vectors from the DOF's world pivot to the effector (``u``) and to the target (``v``),
projects both on the plane normal to the DOF's world axis ``w``, and turns the DOF by the signed
angle between the projections — the rotation about that axis that brings the effector closest to
the target. With several effectors the angle is ``atan2(Σ w_k w·(u_k × v_k), Σ w_k u_k·v_k)``,
which minimises the weighted sum of squared distances over that one rotation. The new angle is
then brought into the DOF's limits: if it is outside ``[lo, hi]`` the same rotation 2π away is
tried, else the limit nearest (in angle) to it is taken, which is the best angle the limits allow.
So every step lowers the error or keeps it, and an iteration never leaves a DOF out of range.

A per-joint ``stiffness`` s in [0, 1] scales the joint's turns by ``1 - s`` (1 locks it), which
spreads the motion toward the base.

Bookkeeping: one chain FK per iteration gives every DOF's world pivot and axis; visiting from the
effector toward the base, turning DOF i moves only what hangs below it, and the pivots and axes of
the DOFs still to visit (above it) do not change, so the effector is simply rotated about DOF i's
axis (exactly, with the evoluta's moving centre included).

Two additions make plain CCD fit for a 1e-4 m tolerance on limited human joints:

- **Pattern move.** Coordinate descent zig-zags along narrow valleys (a nearly straight limb, two
  DOFs that do almost the same thing), gaining a little per sweep. After each sweep the change it
  made, ``Δ``, is extrapolated: ``p + Δ``, ``p + 3Δ``, ``p + 7Δ``, … (``FACTORS``, clamped to the
  limits), kept while the error keeps falling. On the humanoid's arm from the rest pose, for 300
  targets from random arm poses, plain CCD reaches 1e-4 m for 71% within 100 sweeps (mean 30,
  median 13); with the pattern move 85% (mean 7, median 6), and with the restarts below 100%
  (mean 9). ``accelerate=False`` gives the textbook algorithm.
- **Restarts.** Limits make local minima (the elbow against its stop with the target on the
  forearm's line, a shoulder driven to a limit in the first sweep). A solve that stalls or crawls
  above the tolerance starts again from other poses of the chain (Halton points, the same every
  call) within the same ``max_iter`` budget, keeping the best (:func:`.common.multistart`).

One effector without coupled limits — a hand or a foot — runs in a numba kernel
(:mod:`._ccd_jit`, the same steps); everything else, and every case when numba is missing or
``VARTENG_NO_JIT`` is set, runs the Python code here (:data:`PYTHON_ONLY` forces it).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .backends import TAU, dof_centre, rotate_about
from .chain import Chain
from .loop import Body

MAX_TURN = 3.2
COMFORT_GAIN = 0.5  # natural solves: the share of a turn beyond the comfort range that is taken
FACTORS = tuple(2.0 ** k - 1.0 for k in range(1, 11))  # pattern-move steps: 1, 3, 7, ..., 1023


def sweep(body: Body, gain: list[float], soft: float = 1.0):
    """One CCD iteration on ``body`` (one body or a batch), in place; ``soft`` scales the part
    of a turn that leaves the DOF's comfort range (1: comfort plays no part). Returns the effector
    positions it tracked (exact up to rounding) or None when coupled limits were re-clamped
    afterwards (then only a new FK knows them)."""
    ch: Chain = body.chain
    bk = body.bk
    cos, sin, atan2, where = bk.cos, bk.sin, bk.atan2, bk.where
    W, P, E, Fin, _ = body.fk()
    E = [list(e) for e in E]
    p = body.p
    T, wts = body.T, body.w
    los, spans = ch.lo, ch.span
    for i in range(ch.n - 1, -1, -1):
        aff = ch.affects[i]
        wx, wy, wz = W[i]
        px, py, pz = P[i]
        S = C = 0.0
        for k in aff:
            ex, ey, ez = E[k]
            tx, ty, tz = T[k]
            ux, uy, uz = ex - px, ey - py, ez - pz
            vx, vy, vz = tx - px, ty - py, tz - pz
            du = ux * wx + uy * wy + uz * wz
            dv = vx * wx + vy * wy + vz * wz
            ux, uy, uz = ux - du * wx, uy - du * wy, uz - du * wz
            vx, vy, vz = vx - dv * wx, vy - dv * wy, vz - dv * wz
            uu = ux * ux + uy * uy + uz * uz
            dot = ux * vx + uy * vy + uz * vz
            crs = wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx)
            # an effector on the axis (a forearm's twist and the wrist) gives no direction
            ok = uu > 1e-20 * (du * du + uu)
            wk = wts[k]
            S = S + where(ok, wk * crs, 0.0)
            C = C + where(ok, wk * dot, 0.0)
        lo_s, span = los[i], spans[i]
        th = lo_s + p[i] * span
        g = th + bk.clip(atan2(S, C), -MAX_TURN, MAX_TURN) * gain[i]
        if soft < 1.0:  # beyond the comfort range (or beyond where the DOF is, if already out)
            bh, bl = bk.maximum(th, ch.comfort_hi[i]), bk.minimum(th, ch.comfort_lo[i])
            g = where(g > bh, bh + (g - bh) * soft, where(g < bl, bl + (g - bl) * soft, g))
        lo, hi = ch.limits(i, p, bk, body.pose_cols)
        g1 = where(g > hi, g - TAU, where(g < lo, g + TAU, g))
        inside = (g1 >= lo) & (g1 <= hi)
        nearest = where(cos(lo - g) > cos(hi - g), lo, hi)
        pn = bk.clip((where(inside, g1, nearest) - lo_s) / span, 0.0, 1.0)
        d = (lo_s + pn * span) - th
        cd, sd = cos(d), sin(d)
        if not ch.evoluta[i]:
            for k in aff:
                ex, ey, ez = E[k]
                E[k] = list(rotate_about(ex, ey, ez, W[i], P[i], cd, sd))
        else:
            # the centre moves too: e' = P_n + R(θ_n)(P_o − P_n) + R(Δ)(e − P_o)
            f = Fin[i]
            (ox, oy, oz), (nx, ny, nz) = dof_centre(ch.geoms[i], p[i]), dof_centre(ch.geoms[i], pn)
            mx, my, mz = nx - ox, ny - oy, nz - oz
            Pn = (px + f[0] * mx + f[1] * my + f[2] * mz, py + f[3] * mx + f[4] * my + f[5] * mz,
                  pz + f[6] * mx + f[7] * my + f[8] * mz)
            tn = lo_s + pn * span
            hx, hy, hz = rotate_about(px, py, pz, W[i], Pn, cos(tn), sin(tn))
            for k in aff:
                ex, ey, ez = E[k]
                rx, ry, rz = rotate_about(ex, ey, ez, W[i], P[i], cd, sd)
                E[k] = [rx + hx - px, ry + hy - py, rz + hz - pz]
        p[i] = pn
    body.fkc = None
    if ch.coupled:
        ch.reclamp(p, bk, body.pose_cols)
        return None
    return E


def gains(ch: Chain, stiffness) -> list[float]:
    """Per movable DOF ``1 - stiffness`` of its joint (``stiffness``: {joint index: s} or None)."""
    if not stiffness:
        return [1.0] * ch.n
    sk = ch.sk
    return [1.0 - float(stiffness.get(int(sk.dof_joint[d]), 0.0)) for d in ch.movable]


def objective(body: Body, E) -> Any:
    """Σ w_k |e_k − t_k|² (float or (B,))."""
    f = 0.0
    for (ex, ey, ez), (tx, ty, tz), w in zip(E, body.T, body.w, strict=True):
        dx, dy, dz = ex - tx, ey - ty, ez - tz
        f = f + w * (dx * dx + dy * dy + dz * dz)
    return f


class CCD:
    """CCD iterations with a pattern move (see the module text): ``step(body)`` is one sweep,
    then extrapolation along the sweep's change while it keeps lowering the error."""

    def __init__(self, body: Body, stiffness=None, accelerate: bool = True, natural: bool = True):
        self.gain = gains(body.chain, stiffness)
        self.accelerate = accelerate
        self.soft = COMFORT_GAIN if natural else 1.0

    def step(self, body: Body) -> None:
        ch, bk = body.chain, body.bk
        p0 = list(body.p)
        E1 = sweep(body, self.gain, self.soft)
        if not self.accelerate:
            return
        p1 = body.p
        if E1 is None:
            E1 = body.fk()[2]
        f_best = objective(body, E1)
        d = [a - b for a, b in zip(p1, p0, strict=True)]
        if bk.batched:
            self._ladder_batch(body, p1, d, f_best)
            return
        for factor in FACTORS:
            p_try = [bk.clip(a + factor * b, 0.0, 1.0) for a, b in zip(p1, d, strict=True)]
            ch.reclamp(p_try, bk, body.pose_cols)
            fk_try = ch.fk(body.steps, body.q, p_try, bk)
            f_try = objective(body, fk_try[2])
            if not f_try < f_best:
                break
            body.p, body.fkc, f_best = p_try, fk_try, f_try

    def _ladder_batch(self, body: Body, p1, d, f_best) -> None:
        """The pattern move for a batch: each body stops at its first failed try, as one body
        alone does; the tries go on over the bodies still improving only."""
        ch, bk = body.chain, body.bk
        best_p = [v.copy() for v in p1]
        ids = np.arange(len(f_best))
        sub = body  # the bodies still trying (a compacted copy once few are left)
        p1s, ds, fs = p1, d, f_best
        for factor in FACTORS:
            p_try = [bk.clip(a + factor * b, 0.0, 1.0) for a, b in zip(p1s, ds, strict=True)]
            ch.reclamp(p_try, bk, sub.pose_cols)
            f_try = objective(sub, ch.fk(sub.steps, sub.q, p_try, bk)[2])
            better = f_try < fs
            if not better.any():
                break
            for i in range(ch.n):
                best_p[i][ids[better]] = p_try[i][better]
            if better.all():
                fs = f_try
                continue
            sub = sub.take(better)
            ids, fs = ids[better], f_try[better]
            p1s, ds = [v[better] for v in p1s], [v[better] for v in ds]
        body.p = best_p
        body.fkc = None


# -- the compiled kernel -----------------------------------------------------------------------------
_jit: dict[Any, Any] = {}
_FACTORS = np.array(FACTORS)
PARALLEL_MIN = 64  # a batch of at least this many bodies is solved on two threads (two cores or more)


def _threads() -> int:
    import os

    return min(2, os.cpu_count() or 1)


def _pool():
    if "pool" not in _jit:
        from concurrent.futures import ThreadPoolExecutor

        _jit["pool"] = ThreadPoolExecutor(1, thread_name_prefix="varteng-ik")
    return _jit["pool"]
PYTHON_ONLY = False  # True: always the Python reference code (tests compare the two)


def jit_kernel():
    """The numba CCD kernel (:mod:`._ccd_jit`), or None when numba does not import or
    ``VARTENG_NO_JIT`` is set (the switch of :mod:`varteng.scene.fk`). Decided once."""
    if "kernel" not in _jit:
        import os

        off = os.environ.get("VARTENG_NO_JIT", "").strip().lower() in ("1", "true", "yes", "on")
        kernel = None
        if not off:
            try:
                from . import _ccd_jit

                kernel = _ccd_jit.solve
            except ImportError:
                kernel = None
        _jit["kernel"] = kernel
    return _jit["kernel"]


def jit_applies(ch: Chain) -> bool:
    """The kernel covers one effector without coupled limits on the chain."""
    return not PYTHON_ONLY and ch.K == 1 and not ch.coupled and jit_kernel() is not None


def solve_jit(body: Body, gain: list[float], tol: float, max_iter: int, restarts: int, cap, accelerate: bool,
              soft: float = 1.0):
    """CCD with restarts through the kernel; returns (positions list, per-effector errors, its)."""
    from .loop import PROGRESS, STALL, WINDOW, halton

    ch, bk = body.chain, body.bk
    n = ch.n
    qsrc, pt, _ = body.q[0]
    if bk.batched:
        B = len(body.p[0])

        def cols(v):
            return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (B,)) for c in v], axis=1)

        G = np.zeros((B, n, 12))
        for i, (_, g) in enumerate(body.steps):
            if g is not None:
                G[:, i, :] = cols(g)
        q, T, p0 = cols(pt), cols(body.T[0]), cols(body.p)
    else:
        B = 1
        G = np.array([[(0.0,) * 12 if g is None else g for _, g in body.steps]], dtype=np.float64)
        q = np.array([pt], dtype=np.float64)
        T = np.array([body.T[0]], dtype=np.float64)
        p0 = np.array([body.p], dtype=np.float64)
    consts: Any = _jit.get(id(ch))
    if consts is None or consts[0] is not ch:
        geo = ch.geoms
        consts = (ch, np.array([s for s, _ in body.steps], dtype=np.int64),
                  np.array([g is not None for _, g in body.steps], dtype=np.bool_),
                  np.array([g.kind for g in geo], dtype=np.int64), np.array([g.sign for g in geo]),
                  np.array([g.axis for g in geo]).reshape(n, 3), np.array([g.centre for g in geo]).reshape(n, 3),
                  np.array([g.evo if g.evo is not None else ((0.0,) * 3,) * 4 for g in geo]).reshape(n, 4, 3),
                  np.array([g.evo is not None for g in geo], dtype=np.bool_), np.array(ch.lo), np.array(ch.span),
                  np.array(ch.hi), {}, np.array(ch.comfort_lo), np.array(ch.comfort_hi))
        if len(_jit) > 256:  # a bounded cache, like the chains' own
            for k in [k for k in _jit if isinstance(k, int)]:
                del _jit[k]
        _jit[id(ch)] = consts
    _, src, has_g, kind, sign, axis, centre, evo, has_evo, lo, span, hi, seeds_by, clo, chi = consts
    cap = max_iter if cap is None else max(1, min(int(cap), max_iter))
    seeds = seeds_by.get(restarts)
    if seeds is None:
        seeds = seeds_by[restarts] = np.array([halton(r, n) for r in range(1, restarts + 1)]).reshape(
            max(restarts, 0), n)
    gain_a = np.array(gain, dtype=np.float64)
    out_p = np.empty((B, n))
    out_err = np.empty(B)
    out_it = np.empty(B, dtype=np.int64)
    kernel = jit_kernel()

    def part(a: int, b: int) -> None:
        kernel(G[a:b], q[a:b], T[a:b], p0[a:b], float(tol), int(max_iter), int(cap), bool(accelerate), _FACTORS,
               seeds, STALL, WINDOW, PROGRESS, MAX_TURN, int(qsrc), src, has_g, kind, sign, axis, centre, evo,
               has_evo, lo, span, hi, gain_a, clo, chi, float(soft), out_p[a:b], out_err[a:b], out_it[a:b])

    if B >= PARALLEL_MIN and _threads() > 1:
        # the kernel releases the GIL: the second half of the bodies runs in another thread
        half = B // 2
        fut = _pool().submit(part, half, B)
        part(0, half)
        fut.result()
    else:
        part(0, B)
    if bk.batched:
        return [out_p[:, i].copy() for i in range(n)], [out_err], out_it
    return out_p[0].tolist(), [float(out_err[0])], int(out_it[0])
