"""Batched forward kinematics: normalised poses (..., D) → world matrices (..., J, 4, 4).

:class:`FKPlan` holds everything precomputed once per skeleton (rotation bases per DOF, padded
DOF slots per joint, fixed offsets split into rotation and translation, one index pair per tree
level). :func:`forward` is then a fixed sequence of numpy calls over all bodies at once: DOF
rotations (Rodrigues' formula), joint products, and one batched matrix product per tree level.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .skeleton import bezier3

if TYPE_CHECKING:
    from .skeleton import Skeleton


class FKPlan:
    """Precomputed arrays of one skeleton for :func:`forward` (float64 and float32 copies)."""

    def __init__(self, sk: Skeleton):
        D, J = sk.n_dofs, sk.n_joints
        a = sk.axis
        K = np.zeros((D, 3, 3))
        K[:, 0, 1], K[:, 0, 2] = -a[:, 2], a[:, 1]
        K[:, 1, 0], K[:, 1, 2] = a[:, 2], -a[:, 0]
        K[:, 2, 0], K[:, 2, 1] = -a[:, 1], a[:, 0]
        self.K = K
        self.aaT = a[:, :, None] * a[:, None, :]
        self.lo = sk.lo
        self.span = sk.hi - sk.lo
        self.centre = sk.centre
        # DOF slots per joint, padding pointing at an extra identity DOF (index D)
        self.slots = np.where(sk.joint_dofs >= 0, sk.joint_dofs, D)
        self.n_slots = int((sk.joint_dofs >= 0).sum(axis=1).max(initial=0))
        self.off_R = sk.offset[:, :3, :3].copy()
        self.off_t = sk.offset[:, :3, 3].copy()
        self.off_identity = bool(np.allclose(sk.offset[:, :3, :3], np.eye(3)))
        self.levels = []
        for idx in sk.levels:
            par = sk.parent[idx]
            self.levels.append((idx, par if (par >= 0).all() else None))
        self.evo = np.flatnonzero(sk.has_evoluta)
        self.evo_ctrl = sk.evoluta[self.evo]
        self.n_dofs, self.n_joints = D, J
        self._f32: dict[str, np.ndarray] | None = None

    def arrays(self, dtype) -> dict[str, np.ndarray]:
        names = ("K", "aaT", "lo", "span", "centre", "off_R", "off_t", "evo_ctrl")
        if dtype == np.float32:
            if self._f32 is None:
                self._f32 = {n: getattr(self, n).astype(np.float32) for n in names}
            return self._f32
        return {n: getattr(self, n) for n in names}


def forward(sk: Skeleton, pose: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """See :meth:`Skeleton.forward`."""
    plan = sk.plan
    pose = np.asarray(pose)
    dtype = np.float32 if pose.dtype == np.float32 else np.float64
    if pose.shape[-1:] != (plan.n_dofs,):
        raise ValueError(f"pose has shape {pose.shape}, expected (..., {plan.n_dofs})")
    batch = pose.shape[:-1]
    p = pose.reshape(-1, plan.n_dofs).astype(dtype, copy=False)
    if sk.modifiers:
        p = sk.clamp(p).astype(dtype, copy=False)
    else:
        p = np.clip(p, 0.0, 1.0)
    A = plan.arrays(dtype)
    B, D, J = p.shape[0], plan.n_dofs, plan.n_joints

    th = A["lo"] + p * A["span"]
    c = np.cos(th)
    s = np.sin(th)
    # R = c I + s K + (1 - c) a aᵀ, with one extra identity DOF at index D for padding
    R = np.empty((B, D + 1, 3, 3), dtype)
    Rd = R[:, :D]
    np.multiply(A["K"], s[:, :, None, None], out=Rd)
    Rd += A["aaT"] * (1.0 - c)[:, :, None, None]
    for i in range(3):
        Rd[:, :, i, i] += c
    R[:, D] = np.eye(3, dtype=dtype)
    cen = np.broadcast_to(A["centre"], (B, D, 3))
    if plan.evo.size:
        cen = cen.copy()
        cen[:, plan.evo] += bezier3(A["evo_ctrl"], p[:, plan.evo])
    T = np.empty((B, D + 1, 3), dtype)
    T[:, :D] = cen - np.einsum("bdij,bdj->bdi", Rd, cen)
    T[:, D] = 0.0

    # joint local matrices: M = A1 A2 A3 (column vectors)
    sl = plan.slots
    MR = R[:, sl[:, 0]]
    Mt = T[:, sl[:, 0]]
    for k in range(1, plan.n_slots):
        Rk, tk = R[:, sl[:, k]], T[:, sl[:, k]]
        Mt = Mt + np.einsum("bjik,bjk->bji", MR, tk)
        MR = MR @ Rk
    # fixed offsets: L = O M
    if not plan.off_identity:
        Mt = np.einsum("jik,bjk->bji", A["off_R"], Mt) + A["off_t"]
        MR = A["off_R"] @ MR
    else:
        Mt = Mt + A["off_t"]

    if out is None:
        out = np.empty(batch + (J, 4, 4), dtype)
    W = out.reshape(B, J, 4, 4)
    WR = W[:, :, :3, :3]
    Wt = W[:, :, :3, 3]
    for idx, par in plan.levels:
        if par is None:  # roots (and, at level 0, only roots)
            roots = idx[sk.parent[idx] < 0]
            WR[:, roots] = MR[:, roots]
            Wt[:, roots] = Mt[:, roots]
            rest = idx[sk.parent[idx] >= 0]
            if rest.size == 0:
                continue
            idx, par = rest, sk.parent[rest]
        PR = WR[:, par]
        WR[:, idx] = PR @ MR[:, idx]
        Wt[:, idx] = np.einsum("bjik,bjk->bji", PR, Mt[:, idx]) + Wt[:, par]
    W[:, :, 3, :3] = 0.0
    W[:, :, 3, 3] = 1.0
    return out
