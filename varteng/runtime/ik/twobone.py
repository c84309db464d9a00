"""Analytic two-bone IK for a three-joint limb (arm → forearm → hand, thigh → leg → foot).

The chain is two joints: the *upper* one (shoulder, hip: three DOFs about one pivot ``S``) and the
*middle* one (elbow, knee), whose first DOF bends the limb; the effector hangs below the middle
joint. The solve is, per body and without iterating:

1. **Bend.** The distance from ``S`` to the effector depends only on the bend angle ``φ``:
   ``|e(φ) − S|² = K − 2 (A cos δ + B sin δ)`` for ``δ = φ − φ₀`` (rotation of the effector about
   the bend axis). Solve it for ``|target − S|``: two roots; each is brought into the DOF's range
   (2π away, else the nearest limit) and the one whose distance is closest to the target's wins —
   so a target out of reach gives the straightest (or most bent) limb the limits allow.
2. **Swing.** Rotate the whole limb about ``S`` so the effector points at the target. With a
   ``pole`` (a world direction) the middle joint is turned toward it — the plane of the limb
   contains the pole — else the rotation is the smallest one, keeping the current swivel.
3. **Upper DOFs.** The upper joint's new rotation is split into its three DOF angles about their
   own axes (Davenport angles, needing ``a1 ⊥ a2 ⊥ a3``, true of V-ART's FLEX/ADDUCT/TWIST), the
   branch that fits the limits best is kept, and the angles are clamped.

V-ART's DOFs are fixed axes with limits, and a knee's evoluta moves its centre, so the analytic
pose is not always exactly representable: a clamped angle, a bend whose centre slides, or an upper
joint whose axes do not meet the conditions above. The solve therefore ends with damped least
squares iterations (:mod:`.dls`) on the limb's DOFs from the analytic pose whenever the error is
still above ``tol`` (from elsewhere too if they stall, as :func:`~.common.multistart` does);
``iterations`` counts the analytic step as 1 plus those iterations.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...errors import VartengError
from .backends import TAU
from .chain import Chain
from .dls import DLS
from .loop import Body, multistart

SWIVELS = 24  # swivel angles tried (every 15°) when the smallest swing breaks the limits


def _rot(axis: np.ndarray, ang: np.ndarray) -> np.ndarray:
    """(B, 3, 3) rotations by ``ang`` (B,) about unit ``axis`` (3,) or (B, 3)."""
    a = np.broadcast_to(axis, ang.shape + (3,))
    c, s = np.cos(ang)[:, None, None], np.sin(ang)[:, None, None]
    K = np.zeros(ang.shape + (3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -a[:, 2], a[:, 1], -a[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = a[:, 2], -a[:, 1], a[:, 0]
    return c * np.eye(3) + s * K + (1.0 - c) * a[:, :, None] * a[:, None, :]


def _signed_angle(n: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angle about unit ``n`` (3,) turning ``a`` to ``b`` (B, 3) once both are projected on the
    plane normal to ``n``; and whether the projections are long enough to tell."""
    a = a - (a @ n)[:, None] * n
    b = b - (b @ n)[:, None] * n
    ok = (np.einsum("bi,bi->b", a, a) > 1e-18) & (np.einsum("bi,bi->b", b, b) > 1e-18)
    return np.arctan2(np.cross(a, b) @ n, np.einsum("bi,bi->b", a, b)), ok


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1)
    return v / np.where(n > 0, n, 1.0)[:, None], n


def _into(ang: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``ang`` moved 2π into [lo, hi] if that fits, else the nearest limit; and how far it moved."""
    g = np.where(ang > hi, ang - TAU, np.where(ang < lo, ang + TAU, ang))
    inside = (g >= lo) & (g <= hi)
    near = np.where(np.cos(lo - ang) > np.cos(hi - ang), lo, hi)
    out = np.where(inside, g, near)
    miss = np.where(inside, 0.0, np.abs(np.arctan2(np.sin(out - ang), np.cos(out - ang))))
    return out, miss


class Limb:
    """The slots of a two-joint chain: ``upper`` (three slots about one pivot, or None when the
    analytic swing cannot be used) and ``bend`` (the middle joint's first movable DOF)."""

    def __init__(self, ch: Chain):
        sk = ch.sk
        if len(ch.joints) != 2:
            raise VartengError("the two-bone solver needs a chain of two joints (upper, middle), not "
                               + ", ".join(f"'{sk.joint_names[j]}'" for j in ch.joints))
        u, m = ch.joints
        j = ch.effector_joints[0]
        while j >= 0 and j != m:
            j = int(sk.parent[j])
        k = m
        while k >= 0 and k != u:
            k = int(sk.parent[k])
        if j != m or k != u or ch.effector_joints[0] == m:
            raise VartengError(f"two-bone: '{sk.joint_names[u]}' → '{sk.joint_names[m]}' → "
                               f"'{sk.joint_names[ch.effector_joints[0]]}' is not a limb (each joint "
                               "must be an ancestor of the next)")
        slots_u = [i for i, d in enumerate(ch.movable) if sk.dof_joint[d] == u]
        slots_m = [i for i, d in enumerate(ch.movable) if sk.dof_joint[d] == m]
        if not slots_m:
            raise VartengError(f"two-bone: the middle joint '{sk.joint_names[m]}' has no DOF that can bend")
        self.bend = slots_m[0]
        self.upper: Any = None
        if len(slots_u) == 3:
            g = [ch.geoms[i] for i in slots_u]
            ax = [np.asarray(x.axis) for x in g]
            same_centre = all(np.allclose(x.centre, g[0].centre, atol=1e-12) for x in g)
            if (same_centre and all(x.evo is None for x in g) and abs(ax[0] @ ax[1]) < 1e-9
                    and abs(ax[1] @ ax[2]) < 1e-9):
                self.upper = slots_u
                self.axes = ax


def _arrays(v, B: int) -> np.ndarray:
    """A 3-tuple of floats or (B,) arrays as (B, 3)."""
    return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (B,)) for c in v], axis=1)


def analytic(body: Body, limb: Limb, pole) -> np.ndarray:
    """The analytic limb pose: (B, n) normalised positions of the chain's movable DOFs."""
    ch = body.chain
    bk = body.bk
    B = len(body.p[0]) if bk.batched else 1
    W, P, E, Fin, _ = body.fk()
    p = np.stack(body.p, axis=1) if bk.batched else np.asarray(body.p, dtype=np.float64)[None, :]
    lo_s, span = np.asarray(ch.lo), np.asarray(ch.span)
    th = lo_s + p * span
    lim = [ch.limits(i, body.p, bk, body.pose_cols) for i in range(ch.n)]
    lo = np.stack([np.broadcast_to(np.asarray(a, dtype=np.float64), (B,)) for a, _ in lim], axis=1)
    hi = np.stack([np.broadcast_to(np.asarray(b, dtype=np.float64), (B,)) for _, b in lim], axis=1)
    b = limb.bend
    T = _arrays(body.T[0], B)
    e0 = _arrays(E[0], B)
    Pb, wb = _arrays(P[b], B), _arrays(W[b], B)
    S = _arrays(P[limb.upper[0]], B) if limb.upper else _arrays(P[0], B)

    # 1. bend: |e(δ) − S|² = K − 2 (A cos δ + Bs sin δ)
    v = e0 - Pb
    g = S - Pb
    vpar = np.einsum("bi,bi->b", v, wb)[:, None] * wb
    vperp = v - vpar
    K = np.einsum("bi,bi->b", v, v) + np.einsum("bi,bi->b", g, g) - 2 * np.einsum("bi,bi->b", g, vpar)
    A = np.einsum("bi,bi->b", g, vperp)
    Bs = np.einsum("bi,bi->b", g, np.cross(wb, vperp))
    D = np.linalg.norm(T - S, axis=1)
    rho = np.hypot(A, Bs)
    psi = np.arctan2(Bs, A)
    ratio = np.clip(0.5 * (K - D * D) / np.where(rho > 0, rho, 1.0), -1.0, 1.0)
    best: Any = None
    for sgn in (1.0, -1.0):
        phi, _ = _into(th[:, b] + psi + sgn * np.arccos(ratio), lo[:, b], hi[:, b])
        dl = phi - th[:, b]
        d = np.sqrt(np.maximum(K - 2 * (A * np.cos(dl) + Bs * np.sin(dl)), 0.0))
        cost = np.abs(d - D) + 1e-9 * np.abs(dl)
        cand = (phi, dl, cost)
        if best is None:
            best = cand
        else:
            take = cost < best[2]
            best = tuple(np.where(take, x, y) for x, y in zip(cand, best, strict=True))
    phi, dl, _ = best
    phi = np.where(rho > 0, phi, th[:, b])
    dl = np.where(rho > 0, dl, 0.0)
    th = th.copy()
    th[:, b] = phi
    e1 = Pb + np.einsum("bij,bj->bi", _rot(wb, dl), v)

    if limb.upper is not None:
        # 2. swing about S: effector direction onto the target's, the middle joint toward the pole
        x1, n1 = _unit(e1 - S)
        x2, n2 = _unit(T - S)
        ax = np.cross(x1, x2)
        sn = np.linalg.norm(ax, axis=1)
        ang = np.arctan2(sn, np.einsum("bi,bi->b", x1, x2))
        axu = np.where((sn > 1e-12)[:, None], ax / np.where(sn > 1e-12, sn, 1.0)[:, None], [1.0, 0.0, 0.0])
        Q = _rot(axu, np.where(sn > 1e-12, ang, 0.0))
        if pole is not None:
            pl = np.broadcast_to(np.asarray(pole, dtype=np.float64), (B, 3))
            y1 = (Pb - S) - np.einsum("bi,bi->b", Pb - S, x1)[:, None] * x1
            y1, m1 = _unit(y1)
            y2 = pl - np.einsum("bi,bi->b", pl, x2)[:, None] * x2
            y2, m2 = _unit(y2)
            F1 = np.stack([x1, y1, np.cross(x1, y1)], axis=2)
            F2 = np.stack([x2, y2, np.cross(x2, y2)], axis=2)
            Qp = F2 @ np.swapaxes(F1, 1, 2)
            use = (m1 > 1e-9 * np.maximum(n1, 1e-300)) & (m2 > 1e-9) & (n1 > 0)
            Q = np.where(use[:, None, None], Qp, Q)
        Q = np.where(((n1 > 0) & (n2 > 0))[:, None, None], Q, np.eye(3))
        # 3. the upper joint's local rotation, split into its three DOF angles; without a pole,
        # if the smallest swing leaves the limits, other swivels (turns about S → target) are tried
        u = limb.upper
        f = Fin[u[0]]
        RF = np.empty((B, 3, 3))
        for i in range(9):
            RF[:, i // 3, i % 3] = f[i]
        a1, a2, a3 = limb.axes
        Mu = _rot(a1, th[:, u[0]]) @ _rot(a2, th[:, u[1]]) @ _rot(a3, th[:, u[2]])
        RFt = np.swapaxes(RF, 1, 2)
        angs, miss = _decompose(RFt @ Q @ RF @ Mu, limb, th, lo, hi)
        if pole is None and (miss > 1e-12).any():
            for k in range(1, SWIVELS):
                psi_k = (k + 1) // 2 * (TAU / SWIVELS) * (1 if k % 2 else -1)
                Qk = _rot(x2, np.full(B, psi_k)) @ Q
                a_k, m_k = _decompose(RFt @ Qk @ RF @ Mu, limb, th, lo, hi)
                take = m_k < miss - 1e-12
                angs = [np.where(take, x, y) for x, y in zip(a_k, angs, strict=True)]
                miss = np.where(take, m_k, miss)
                if not (miss > 1e-12).any():
                    break
        for slot, a in zip(u, angs, strict=True):
            th[:, slot] = a
    return np.clip((th - lo_s) / span, 0.0, 1.0)


def _decompose(M: np.ndarray, limb: Limb, th, lo, hi):
    """Angles (list of three (B,)) of the upper joint's DOFs for local rotations ``M`` (B, 3, 3),
    ``M = R(a1, α) R(a2, β) R(a3, γ)``, of the branch that fits the limits best, clamped; and
    how far (radians, summed) the clamping moved them."""
    u = limb.upper
    a1, a2, a3 = limb.axes
    B = M.shape[0]
    mm = np.clip(np.einsum("i,bij,j->b", a1, M, a3), -1.0, 1.0)
    psi = np.arctan2(a1 @ np.cross(a2, a3), a1 @ a3)
    best: Any = None
    for sgn in (1.0, -1.0):
        beta = psi + sgn * np.arccos(mm)
        R2 = _rot(a2, beta)
        gam, ok = _signed_angle(a3, np.einsum("bji,j->bi", M, a1), np.einsum("bji,j->bi", R2, a1))
        gam = np.where(ok, gam, th[:, u[2]])
        X = M @ np.swapaxes(_rot(a3, gam), 1, 2) @ np.swapaxes(R2, 1, 2)
        alp, _ = _signed_angle(a1, np.broadcast_to(a2, (B, 3)), np.einsum("bij,j->bi", X, a2))
        angs: list = []
        miss: Any = 0.0
        for slot, a in zip(u, (alp, beta, gam), strict=True):
            c, ms = _into(a, lo[:, slot], hi[:, slot])
            angs.append(c)
            miss = miss + ms
        move = sum(np.abs(c - th[:, s]) for c, s in zip(angs, u, strict=True))
        if best is None:
            best = (angs, miss, move)
        else:
            take = (miss < best[1] - 1e-12) | ((miss <= best[1] + 1e-12) & (move < best[2]))
            best = ([np.where(take, x, y) for x, y in zip(angs, best[0], strict=True)],
                    np.where(take, miss, best[1]), np.where(take, move, best[2]))
    return best[0], best[1]


def solve(body: Body, pole, tol: float, max_iter: int, restarts: int = 0):
    """Two-bone IK on ``body``; returns (positions list, per-effector errors, iterations). The
    finishing DLS may restart elsewhere (``restarts``, see :func:`multistart`)."""
    ch = body.chain
    limb = ch.solver_data.get("limb")
    if limb is None:
        limb = ch.solver_data["limb"] = Limb(ch)
    if pole is not None:
        pole = np.asarray(pole, dtype=np.float64)
        if pole.shape[-1:] != (3,) or not np.isfinite(pole).all():
            raise VartengError(f"the pole must be a world direction x, y, z, not {pole!r}")
    pa = analytic(body, limb, pole)
    body.p = [pa[:, i].copy() for i in range(ch.n)] if body.bk.batched else pa[0].tolist()
    ch.reclamp(body.p, body.bk, body.pose_cols)
    body.fkc = None

    def make(b):
        d = DLS(b, None, tol=tol)
        return d.step, d.score

    a = multistart(body, make, tol, max_iter, restarts)
    return a.p, a.errors, a.iterations + 1
