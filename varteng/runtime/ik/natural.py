"""Natural poses: what makes a solve prefer how a person would reach, on top of reaching.

A limb has more DOFs than a point target needs (a human arm: 3 at the shoulder, 2 at the elbow
for 3 coordinates), so many poses reach the same point; the solvers choose among them with:

- **comfort weights** (V-ART's ``comfort_range`` of a DOF: the part of its range a body holds
  without strain). DLS solves the *weighted* least-norm step ``Δθ = S J̃ᵀ (J̃ J̃ᵀ + λ² I)⁻¹ r`` with
  ``J̃ = J S``, ``S = diag(1/√c_i)``: a DOF inside its comfort range costs ``c_i = 1`` per radian²,
  one outside it ``1 + (e_i / COMFORT_SCALE)²`` (``e_i`` radians outside), so the motion goes to
  the DOFs that are still comfortable. CCD scales the part of a turn that leaves the comfort
  range by ``COMFORT_GAIN`` (:mod:`.ccd`).
- **the null space** (DLS): every step adds ``(I − J⁺ J) z``, a motion that leaves the effector
  where it is (to first order) and lowers the *posture cost*
  ``h(θ) = ½ REST_G Σ (θ_i − rest_i)² + ½ COMFORT_G Σ e_i² − POLE_G (pole · P_mid)/reach``:
  near the rest pose, inside the comfort ranges, and with the middle joint (elbow, knee: the
  effector joint's parent) toward the ``pole`` direction when one is given; ``z = −∇h``.
- **settling** (:func:`settle`): the solver loop stops when the target is within ``tol``; then
  up to ``SETTLE_ITER`` further null-space steps (each with a Gauss–Newton correction back onto
  the target) lower ``h`` while the error stays within ``tol`` (or no worse, for a target out of
  reach), so the pose found is the comfortable one, not the first one that touched the target.

Everything here works on (B, n) arrays (one body is B = 1), the representation of :mod:`.dls`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .capsules import Capsules
from .chain import Chain
from .loop import Body

COMFORT_SCALE = 0.15  # radians outside the comfort range at which a DOF costs twice as much
REST_G, COMFORT_G, POLE_G = 0.1, 0.5, 0.3
COLLIDE_G, PUSH = 1e4, 1.2  # cost per m² of overlap; share of an overlap one push removes
SETTLE_ITER, SETTLE_STEP, SETTLE_TOL, CORRECT = 24, 1.0, 1e-6, 3


class Posture:
    """The posture cost of one solve (see the module text): ``pole`` a world direction (3,) or
    (B, 3), or None; ``natural`` False keeps only the pole term (no comfort, no rest)."""

    def __init__(self, ch: Chain, pole=None, natural: bool = True, capsules: Capsules | None = None):
        self.ch = ch
        self.natural = bool(natural)
        self.capsules = capsules if capsules is not None and capsules.any else None
        self.lo = np.asarray(ch.lo)
        self.span = np.asarray(ch.span)
        self.clo = np.asarray(ch.comfort_lo)
        self.chi = np.asarray(ch.comfort_hi)
        self.rest = np.asarray(ch.rest_angle)
        self.pole = None
        if pole is not None and ch.middle is not None:
            v = np.asarray(pole, dtype=np.float64)
            self.pole = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-300)
        self.active = self.natural or self.pole is not None
        # per DOF 1 − stiffness (CCD's stiffness option): a stiff joint's DOFs do not settle either
        self.gain = np.ones(ch.n)

    def outside(self, th: np.ndarray) -> np.ndarray:
        """Radians each angle of ``th`` (B, n) lies outside its comfort range (0 inside)."""
        return np.maximum(self.clo - th, 0.0) + np.maximum(th - self.chi, 0.0)

    def column_scale(self, th: np.ndarray) -> np.ndarray:
        """``1/√c_i`` (B, n): the comfort weights' column scaling of the Jacobian."""
        if not self.natural:
            return np.broadcast_to(self.gain, th.shape).copy()
        e = self.outside(th) / COMFORT_SCALE
        return self.gain / np.sqrt(1.0 + e * e)

    def cost(self, p: np.ndarray, th: np.ndarray, P) -> np.ndarray:
        """h (B,) at positions ``p`` and angles ``th`` (B, n); ``P`` the DOFs' world pivots of the
        same FK."""
        B = th.shape[0]
        h = np.zeros(B)
        if self.capsules is not None:
            h += 0.5 * COLLIDE_G * self.capsules.penetration(p)
        if self.natural:
            dr = th - self.rest
            ec = self.outside(th)
            h += 0.5 * (REST_G * np.einsum("bn,bn->b", dr, dr) + COMFORT_G * np.einsum("bn,bn->b", ec, ec))
        if self.pole is not None:
            mid = self._pivot(P, self.ch.middle[0], B)  # type: ignore[index]
            h -= POLE_G * np.einsum("bi,bi->b", np.broadcast_to(self.pole, (B, 3)), mid) / self.ch.reach
        return h

    @staticmethod
    def _pivot(P, i: int, B: int) -> np.ndarray:
        return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (B,)) for c in P[i]], axis=1)

    def descent(self, p: np.ndarray, th: np.ndarray, W, P, contacts: bool = True) -> np.ndarray:
        """``z`` (B, n), radians: the posture's wanted change of the angles: ``−∇h`` of the comfort,
        rest and pole terms, plus (``contacts``) the step out of the overlaps."""
        B, n = th.shape
        z = np.zeros((B, n))
        if contacts and self.capsules is not None:
            z += PUSH * self.capsules.push(p, self.span)
        if self.natural:
            sgn = np.where(th > self.chi, 1.0, np.where(th < self.clo, -1.0, 0.0))
            z -= REST_G * (th - self.rest) + COMFORT_G * self.outside(th) * sgn
        if self.pole is not None:
            m, movers = self.ch.middle  # type: ignore[misc]
            mid = self._pivot(P, m, B)
            pole = np.broadcast_to(self.pole, (B, 3))
            for i in movers:
                u = mid - self._pivot(P, i, B)
                z[:, i] += POLE_G * np.einsum("bi,bi->b", pole, np.cross(self._pivot(W, i, B), u)) / self.ch.reach
        return z * self.gain


def weighted_step(J: np.ndarray, r: np.ndarray, lam: np.ndarray, s: np.ndarray):
    """The weighted damped least-squares step and its pseudo-inverse.

    ``J`` (B, m, n), ``r`` (B, m), ``lam`` (B,), ``s`` (B, n) column scales. Returns
    ``(dθ (B, n), J⁺ (B, n, m))`` with ``J⁺ = S J̃ᵀ (J̃ J̃ᵀ + λ² I)⁻¹``."""
    Js = J * s[:, None, :]
    A = Js @ np.swapaxes(Js, 1, 2) + (lam * lam)[:, None, None] * np.eye(J.shape[1])
    Jp = s[:, :, None] * np.swapaxes(np.linalg.solve(A, Js), 1, 2)
    return np.einsum("bnm,bm->bn", Jp, r), Jp


def null_step(J: np.ndarray, Jp: np.ndarray, z: np.ndarray) -> np.ndarray:
    """``(I − J⁺ J) z`` (B, n): ``z`` with what it would do to the effectors taken out."""
    return z - np.einsum("bnm,bm->bn", Jp, np.einsum("bmn,bn->bm", J, z))


def settle(dls: Any, body: Body, posture: Posture, tol: float, iters: int = SETTLE_ITER) -> None:
    """Lower the posture cost of ``body``'s pose (in place) while its error stays within ``tol``
    (or, above it, does not grow): each iteration a null-space step, then up to ``CORRECT``
    Gauss–Newton steps back onto the target from where it landed; a refused try is retried four
    times shorter, per body of a batch. ``dls``: the :class:`~.dls.DLS` of the solve (its
    Jacobian, residual and limits)."""
    if not posture.active or iters <= 0 or dls.orient is not None:
        return
    p = dls.p_array(body)
    B = p.shape[0]
    step = np.full(B, SETTLE_STEP)
    live = np.ones(B, dtype=bool)
    lam = np.full(B, 1e-4 * body.chain.reach)
    fkc = _fk(dls, body, p)
    for _ in range(iters):
        W, P = fkc[0], fkc[1]
        r = dls.measure(body, fkc)[0] * dls.row_w
        err = _errors(dls, r)
        th = posture.lo + p * posture.span
        h = posture.cost(p, th, P)
        J = dls.jacobian(body, fkc)
        dq, Jp = weighted_step(J, r, lam, posture.column_scale(th))
        p_try = _moved(dls, body, posture, p, dq + null_step(J, Jp, posture.descent(p, th, W, P) * step[:, None]))
        for _ in range(CORRECT):
            fk_try = _fk(dls, body, p_try)
            r_try = dls.measure(body, fk_try)[0] * dls.row_w
            need = _errors(dls, r_try) > np.minimum(0.5 * tol, err)  # per body, as one alone
            if not need.any():
                break
            th_try = posture.lo + p_try * posture.span
            dq, _ = weighted_step(dls.jacobian(body, fk_try), r_try, lam, posture.column_scale(th_try))
            p_try = np.where(need[:, None], _moved(dls, body, posture, p_try, dq), p_try)
        fk_try = _fk(dls, body, p_try)
        err_try = _errors(dls, dls.measure(body, fk_try)[0] * dls.row_w)
        h_try = posture.cost(p_try, posture.lo + p_try * posture.span, fk_try[1])
        ok = live & (err_try <= np.maximum(tol, err)) & (h_try < h - 1e-12 * np.abs(h))
        if ok.any():
            p = np.where(ok[:, None], p_try, p)
            fkc = fk_try if ok.all() else _fk(dls, body, p)
        step = np.where(ok, np.minimum(step * 1.5, 4 * SETTLE_STEP), step * 0.25)
        live &= (step > 1e-3 * SETTLE_STEP) & ~(ok & (h - h_try < SETTLE_TOL))
        if not live.any():
            break
    body.p = dls.p_list(body, p)
    body.fkc = None


def _fk(dls: Any, body: Body, p: np.ndarray):
    return body.chain.fk(body.steps, body.q, dls.p_list(body, p), body.bk)


def _moved(dls: Any, body: Body, posture: Posture, p: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Positions ``p`` (B, n) turned by ``d`` radians, within the limits (coupled ones included)."""
    th = posture.lo + p * posture.span
    lo, hi = dls.limits_of(body, dls.p_list(body, p))
    p_new = np.clip((np.minimum(np.maximum(th + d, lo), hi) - posture.lo) / posture.span, 0.0, 1.0)
    p_list = dls.p_list(body, p_new)
    body.chain.reclamp(p_list, body.bk, body.pose_cols)
    return dls.p_array_from(p_list)


def _errors(dls: Any, r: np.ndarray) -> np.ndarray:
    """The largest effector distance (B,) of a weighted residual (positions only)."""
    K = dls.ch.K
    sw = dls.row_w[:3 * K].reshape(K, 3)[:, 0]
    pos = r[:, :3 * K].reshape(r.shape[0], K, 3) / sw[None, :, None]
    return np.linalg.norm(pos, axis=-1).max(axis=1)
