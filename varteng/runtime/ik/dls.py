"""Damped least squares (Levenberg–Marquardt) on the chain's DOF angles.

Each iteration builds the Jacobian ``J`` (m × n) of the effectors' positions — and, if asked,
orientations — with respect to the movable DOFs' angles: a DOF with world axis ``w`` and pivot
``P`` moves effector ``e`` by ``w × (e − P)`` per radian (plus the evoluta's centre velocity
``(R_before − R_after) dc/dθ``) and turns it by ``w``. Rows are scaled by the square roots of the
effector weights. The step is ``Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ r`` for the residual ``r``; DOFs sitting on a
limit whose step points out of range drop out (their column is zeroed and the step recomputed), and
the new angles are clamped to the limits (coupled ones included).

The damping λ adapts per body: a step that lowers the weighted squared error is kept and λ is
divided by 3 (down to ``1e-6 × reach``: Gauss–Newton, quadratic convergence near the answer); a
step that does not is refused and retried with λ × 4, up to 8 times within the iteration. λ starts
at ``0.05 × reach`` (reach: the chain's length in metres).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .backends import dof_centre_rate
from .chain import Chain
from .loop import Body
from .natural import Posture, null_step, weighted_step

LAM0, LAM_MIN, LAM_MAX, TRIES = 0.05, 1e-6, 1e3, 8


def _arr(v, B: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(v, dtype=np.float64), (B,))


def _rotvec(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (…, 3) of rotation matrices (…, 3, 3) (axis × angle, radians)."""
    v = 0.5 * np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                        R[..., 1, 0] - R[..., 0, 1]], -1)
    s = np.linalg.norm(v, axis=-1)
    c = 0.5 * (R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2] - 1.0)
    ang = np.arctan2(s, c)
    k = np.where(s > 1e-12, ang / np.where(s > 1e-12, s, 1.0), 1.0)
    out = v * k[..., None]
    # a half turn: the skew part vanishes, the axis is the largest column of R + I
    flip = (s <= 1e-12) & (c < 0)
    if flip.any():
        M = R[flip] + np.eye(3)
        col = np.argmax(np.linalg.norm(M, axis=-2), axis=-1)
        ax = M[np.arange(len(col)), :, col]
        out[flip] = np.pi * ax / np.linalg.norm(ax, axis=-1, keepdims=True)
    return out


class DLS:
    """The DLS iteration of one solve (see the module text). ``orient``: per effector a target
    rotation ((3, 3) or (B, 3, 3) world) or None; ``rot_weight``: metres an error of one radian
    counts as; ``rot_tol``: radians."""

    def __init__(self, body: Body, orient=None, rot_weight: float = 0.1, rot_tol: float = 1e-3,
                 tol: float = 1e-4, posture: Posture | None = None):
        ch: Chain = body.chain
        self.ch = ch
        self.posture = posture if posture is not None and posture.active else None
        B = len(body.p[0]) if body.bk.batched else 1
        self.orient = orient if orient and any(o is not None for o in orient) else None
        # the targets live on the body, so that a batch that drops finished bodies drops theirs
        body.orient = None if self.orient is None else [
            None if o is None else np.broadcast_to(np.asarray(o, dtype=np.float64), (B, 3, 3)).copy()
            for o in self.orient]
        self.rot_weight = float(rot_weight)
        self.ratio = tol / rot_tol
        sw = np.sqrt(np.asarray(body.w, dtype=np.float64))
        rows = [np.repeat(sw, 3)]
        self.rot_rows = []
        if self.orient is not None:
            self.rot_rows = [k for k, o in enumerate(self.orient) if o is not None]
            rows.append(np.repeat(sw[self.rot_rows] * self.rot_weight, 3))
        self.row_w = np.concatenate(rows)
        self.m = len(self.row_w)
        body.lam = np.full(B, LAM0 * ch.reach)
        self.static = np.array([i not in ch.coupled_slot for i in range(ch.n)])

    # -- evaluation ----------------------------------------------------------------------------------
    def measure(self, body: Body, fkc):
        """(pos errors per effector (list), rot errors (K', B) or None, residual (B, m)) of an FK."""
        W, P, E, Fin, Fout = fkc
        B = len(body.lam)
        r = np.empty((B, self.m))
        for k, ((ex, ey, ez), (tx, ty, tz)) in enumerate(zip(E, body.T, strict=True)):
            r[:, 3 * k] = tx - ex
            r[:, 3 * k + 1] = ty - ey
            r[:, 3 * k + 2] = tz - ez
        rot: Any = None
        if self.orient is not None:
            frames = self.ch.effector_frames(body.q, Fout)
            rot = []
            base = 3 * self.ch.K
            for n, k in enumerate(self.rot_rows):
                f = frames[k]
                Re = np.empty((B, 3, 3))
                for i in range(9):
                    Re[:, i // 3, i % 3] = f[i]
                om = _rotvec(body.orient[k] @ np.swapaxes(Re, -1, -2))
                r[:, base + 3 * n:base + 3 * n + 3] = om
                rot.append(np.linalg.norm(om, axis=-1))
            rot = np.array(rot)
        return r, rot

    def score(self, body: Body):
        fkc = body.fk()
        errs = body.errors(fkc[2])
        err = errs[0]
        for e in errs[1:]:
            err = body.bk.maximum(err, e)
        r, rot = self.measure(body, fkc)
        r = r * self.row_w
        obj = np.einsum("bm,bm->b", r, r)
        if not body.bk.batched:
            obj = float(obj[0])
        if self.orient is None:
            return err, errs, None, obj
        rmax = rot.max(axis=0)
        if not body.bk.batched:
            rmax = float(rmax[0])
        return body.bk.maximum(err, rmax * self.ratio), errs, rmax, obj

    # -- one iteration -------------------------------------------------------------------------------
    def jacobian(self, body: Body, fkc) -> np.ndarray:
        ch = self.ch
        W, P, E, Fin, Fout = fkc
        B, K = len(body.lam), ch.K
        J = np.zeros((B, self.m, ch.n))
        for i in range(ch.n):
            wx, wy, wz = W[i]
            px, py, pz = P[i]
            vx = vy = vz = 0.0
            if ch.evoluta[i]:  # the centre's own velocity: (R_before − R_after) dc/dθ
                dx, dy, dz = dof_centre_rate(ch.geoms[i], body.p[i])
                a, b = Fin[i], Fout[i]
                vx = (a[0] - b[0]) * dx + (a[1] - b[1]) * dy + (a[2] - b[2]) * dz
                vy = (a[3] - b[3]) * dx + (a[4] - b[4]) * dy + (a[5] - b[5]) * dz
                vz = (a[6] - b[6]) * dx + (a[7] - b[7]) * dy + (a[8] - b[8]) * dz
            for k in ch.affects[i]:
                ex, ey, ez = E[k]
                ux, uy, uz = ex - px, ey - py, ez - pz
                J[:, 3 * k, i] = wy * uz - wz * uy + vx
                J[:, 3 * k + 1, i] = wz * ux - wx * uz + vy
                J[:, 3 * k + 2, i] = wx * uy - wy * ux + vz
            for n, k in enumerate(self.rot_rows):
                if k in ch.affects[i]:
                    base = 3 * K + 3 * n
                    J[:, base, i] = wx
                    J[:, base + 1, i] = wy
                    J[:, base + 2, i] = wz
        return J * self.row_w[:, None]

    def limits_of(self, body: Body, p):
        """(lo, hi) (B, n) angle limits of the movable DOFs at positions ``p`` (list)."""
        return self._limits(body, p)

    def p_array(self, body: Body) -> np.ndarray:
        """``body.p`` as a (B, n) array."""
        return self._p_array(body)

    def p_list(self, body: Body, arr: np.ndarray) -> list:
        """A (B, n) array as the positions list of ``body``'s backend."""
        return self._p_list(body, arr)

    @staticmethod
    def p_array_from(p_list) -> np.ndarray:
        """A positions list (floats or (B,) arrays) as a (B, n) array."""
        return DLS._p_array_from(p_list)

    def _limits(self, body: Body, p):
        ch, bk, B = self.ch, body.bk, len(body.lam)
        lo = np.empty((B, ch.n))
        hi = np.empty((B, ch.n))
        for i in range(ch.n):
            a, b = ch.limits(i, p, bk, body.pose_cols)
            lo[:, i] = a
            hi[:, i] = b
        return lo, hi

    def _p_array(self, body: Body) -> np.ndarray:
        if body.bk.batched:
            return np.stack(body.p, axis=1)
        return np.asarray(body.p, dtype=np.float64)[None, :]

    def _p_list(self, body: Body, arr: np.ndarray) -> list:
        if body.bk.batched:
            return [arr[:, i].copy() for i in range(arr.shape[1])]
        return arr[0].tolist()

    def step(self, body: Body) -> None:
        ch, bk = self.ch, body.bk
        fkc = body.fk()
        r, _ = self.measure(body, fkc)
        r = r * self.row_w
        f0 = np.einsum("bm,bm->b", r, r)
        J = self.jacobian(body, fkc)
        p = self._p_array(body)
        span = np.asarray(ch.span)
        lo_s = np.asarray(ch.lo)
        th = lo_s + p * span
        lo, hi = self._limits(body, body.p)
        # a DOF on a coupled limit stays in the step (that limit moves with its partner, and the
        # step is projected back by the clamp); one on a fixed limit pushing outward drops out
        at_lo = (th <= lo + 1e-12) & self.static
        at_hi = (th >= hi - 1e-12) & self.static
        B = len(body.lam)
        s_col = np.ones_like(th)
        z = None
        if self.posture is not None:  # comfort weights and the null-space posture motion
            s_col = self.posture.column_scale(th)
            z = self.posture.descent(p, th, fkc[0], fkc[1], contacts=False)
        new_p = p.copy()
        lam = body.lam.copy()
        keep_fk = None
        eye = np.eye(self.m)
        ids = np.arange(B)  # the bodies still trying; a batch retries only those
        sub = body
        moved = np.zeros(B, dtype=bool)
        for attempt in range(TRIES):
            lam_s = lam[ids]
            Jm = J
            zi = z if attempt == 0 else None  # a refused step retries as plain DLS
            for _ in range(2):  # drop DOFs pushing against a limit, recompute
                if self.posture is None:
                    A = Jm @ np.swapaxes(Jm, 1, 2) + (lam_s * lam_s)[:, None, None] * eye
                    y = np.linalg.solve(A, r[:, :, None])[:, :, 0]
                    d = np.einsum("bmn,bm->bn", Jm, y)
                else:
                    d, Jp = weighted_step(Jm, r, lam_s, s_col)
                    if zi is not None:
                        d = d + null_step(Jm, Jp, zi)
                blocked = (at_lo & (d < 0)) | (at_hi & (d > 0))
                if not blocked.any():
                    break
                Jm = Jm * ~blocked[:, None, :]
                if zi is not None:
                    zi = zi * ~blocked
            th_new = np.minimum(np.maximum(th + d, lo), hi)
            p_try = np.clip((th_new - lo_s) / span, 0.0, 1.0)
            p_list = self._p_list(sub, p_try)
            ch.reclamp(p_list, bk, sub.pose_cols)
            fk_try = ch.fk(sub.steps, sub.q, p_list, bk)
            r_try, _ = self.measure(sub, fk_try)
            r_try = r_try * self.row_w
            ok = np.einsum("bm,bm->b", r_try, r_try) < f0
            if ok.any():
                new_p[ids[ok]] = self._p_array_from(p_list)[ok]
                moved[ids[ok]] = True
                if attempt == 0 and ok.all():
                    keep_fk = fk_try  # everyone took the first step: its FK is the new state's
            lam[ids] = np.where(ok, np.maximum(lam_s / 3.0, LAM_MIN * ch.reach),
                                np.minimum(lam_s * 4.0, LAM_MAX * ch.reach))
            if ok.all():
                break
            if ok.any():  # go on with the bodies whose step was refused
                keep = ~ok
                ids = ids[keep]
                saved, sub.fkc = sub.fkc, None
                nxt = sub.take(keep)
                sub.fkc = saved
                sub = nxt
                J, r, f0, th, lo, hi = J[keep], r[keep], f0[keep], th[keep], lo[keep], hi[keep]
                s_col = s_col[keep]
                at_lo, at_hi = at_lo[keep], at_hi[keep]
        body.lam = lam
        if not moved.any():
            return  # nothing improved: the run loop sees the stall
        body.p = self._p_list(body, new_p)
        body.fkc = keep_fk

    @staticmethod
    def _p_array_from(p_list) -> np.ndarray:
        if isinstance(p_list[0], np.ndarray):
            return np.stack(p_list, axis=1)
        return np.asarray(p_list, dtype=np.float64)[None, :]

