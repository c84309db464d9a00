"""Body parts as capsules, so that a natural solve keeps a limb out of the rest of the body.

Every cylinder a joint is drawn with (V-ART's ``cylinder``: along local +Z from 0 to ``height``)
stands for a capsule: the segment of its axis and its radius. For one solve, the capsules hanging
from the chain's joints (and below) move; every other part is fixed where the start pose holds it.
Two capsules overlap by ``r_a + r_b − d`` (``d`` the distance between their segments, metres);
the pairs left out are a moving part and the part of the joint it hangs from (an upper arm and
the chest), and pairs already overlapping more than ``JOINED`` in the rest pose (parts that meet
by design, as a thigh and the belly at the hip).

:meth:`Capsules.depth` gives, per body, the deepest overlap of a pose and the pair; the posture
of :mod:`.natural` turns it into a cost and a step that pushes the limb out (the gradient of the
deepest pair by finite differences over the chain's angles, a handful of FKs).
"""

from __future__ import annotations

import copy
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .chain import Chain

JOINED = 0.01  # metres of overlap in the rest pose above which two parts meet by design


def segment_distances(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Shortest distances (...) between segments p0-p1 and q0-q1 ((..., 3) each, metres)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("...i,...i", d1, d1)
    e = np.einsum("...i,...i", d2, d2)
    f = np.einsum("...i,...i", d2, r)
    c = np.einsum("...i,...i", d1, r)
    b = np.einsum("...i,...i", d1, d2)
    den = a * e - b * b
    s = np.where(den > 1e-14 * a * e, np.clip((b * f - c * e) / np.where(den > 0, den, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.where(e > 0, e, 1.0)
    tc = np.clip(t, 0.0, 1.0)
    s = np.where(t != tc, np.clip((b * tc - c) / np.where(a > 0, a, 1.0), 0.0, 1.0), s)
    return np.linalg.norm(p0 + d1 * s[..., None] - (q0 + d2 * tc[..., None]), axis=-1)


def part_capsules(sk: Skeleton) -> list[tuple[int, np.ndarray, float]]:
    """Per cylinder drawn with a joint: (joint, end points (2, 4) homogeneous in its frame, radius)."""
    out = []
    for a in sk.attachments:
        n = a.node
        h, r = float(getattr(n, "height", 0.0)), float(getattr(n, "radius", 0.0))
        if n.kind == "cylinder" and a.joint >= 0 and h > 0:
            ends = (a.local @ np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, h, 1.0]]).T).T
            out.append((int(a.joint), ends, r))
    return out


class Capsules:
    """The capsule pairs one chain can make touch (see the module text); :meth:`at` gives them
    for start poses ((D,) or (B, D) normalised: what holds the other parts where they are).
    :func:`for_chain` builds them once per chain."""

    def __init__(self, sk: Skeleton, ch: Chain):
        self.sk = sk
        self.movable = ch.movable
        self.start = sk.rest_pose()[None, :]
        caps = part_capsules(sk)
        moving = set()
        chain_joints = {int(sk.dof_joint[d]) for d in ch.movable}
        for j in range(sk.n_joints):
            k = j
            while k >= 0 and k not in chain_joints:
                k = int(sk.parent[k])
            if k >= 0:
                moving.add(j)
        pairs = [(a, b) for a, ca in enumerate(caps) if ca[0] in moving
                 for b, cb in enumerate(caps) if cb[0] not in moving and cb[0] != int(sk.parent[ca[0]])]
        self.caps = caps
        self.a = np.array([a for a, _ in pairs], dtype=np.int64)
        self.b = np.array([b for _, b in pairs], dtype=np.int64)
        if pairs:
            self._pack()
            rest = self._depths(sk.rest_pose()[None, :])[0]
            keep = rest <= JOINED
            self.a, self.b = self.a[keep], self.b[keep]
        self.joint = np.array([c[0] for c in caps], dtype=np.int64)
        self.ends = np.array([c[1] for c in caps]).reshape(len(caps), 2, 4)
        self.radius = np.array([c[2] for c in caps])
        self.any = len(self.a) > 0
        self._pack()

    def _pack(self) -> None:
        """The arrays :meth:`_depths` works on, built once: the capsules some pair uses
        (``_used`` (U,) indices into the parts), their joints and end points (U, 2, 4), each pair's
        two capsules as positions in ``_used`` and its radii's sum (P,)."""
        used = np.unique(np.concatenate([self.a, self.b])) if len(self.a) else np.zeros(0, dtype=np.int64)
        where = {int(c): k for k, c in enumerate(used.tolist())}
        self._used_joint = np.array([self.caps[i][0] for i in used.tolist()], dtype=np.int64)
        self._used_ends = np.array([self.caps[i][1] for i in used.tolist()]).reshape(len(used), 2, 4)
        self._ia = np.array([where[i] for i in self.a.tolist()], dtype=np.int64)
        self._ib = np.array([where[i] for i in self.b.tolist()], dtype=np.int64)
        self._rsum = (np.array([self.caps[i][2] for i in self.a.tolist()])
                      + np.array([self.caps[i][2] for i in self.b.tolist()]))

    def at(self, start: np.ndarray) -> Capsules:
        """These capsules with the other parts held by ``start`` ((D,) or (B, D))."""
        c = copy.copy(self)
        c.start = np.atleast_2d(np.asarray(start, dtype=np.float64))
        return c

    def _depths(self, pose: np.ndarray) -> np.ndarray:
        """Overlap (B, pairs) of full poses (B, D): the numba kernel when the JIT is on, else
        :meth:`depths_numpy` (the reference)."""
        kernel = _kernel()
        if kernel is None:
            return self.depths_numpy(pose)
        W = np.ascontiguousarray(self.sk.forward(pose), dtype=np.float64)
        out = np.empty((W.shape[0], len(self._ia)))
        kernel(W, self._used_joint, self._used_ends, self._ia, self._ib, self._rsum, out)
        return out

    def depths_numpy(self, pose: np.ndarray) -> np.ndarray:
        """:meth:`_depths` in numpy: overlap (B, pairs) of full poses (B, D)."""
        W = self.sk.forward(pose)  # (B, J, 4, 4)
        E = np.einsum("buij,ukj->buki", W[:, self._used_joint, :3, :], self._used_ends)  # (B, U, 2, 3)
        A, Bq = E[:, self._ia], E[:, self._ib]  # (B, P, 2, 3)
        d = segment_distances(A[:, :, 0], A[:, :, 1], Bq[:, :, 0], Bq[:, :, 1])
        return self._rsum[None, :] - d

    def full(self, p: np.ndarray) -> np.ndarray:
        """Full poses (B, D) with the chain's positions ``p`` (B, n) over the start poses."""
        out = np.broadcast_to(self.start, (p.shape[0], self.start.shape[1])).copy()
        out[:, self.movable] = p
        return out

    def depth(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(deepest overlap (B,) in metres, < 0 when clear, and its pair index (B,)) at chain
        positions ``p`` (B, n)."""
        if not self.any:
            return np.full(p.shape[0], -np.inf), np.zeros(p.shape[0], dtype=np.int64)
        D = self._depths(self.full(p))
        k = np.argmax(D, axis=1)
        return D[np.arange(len(k)), k], k

    def penetration(self, p: np.ndarray) -> np.ndarray:
        """Σ max(overlap, 0)² (B,) over every pair, m², at chain positions ``p`` (B, n)."""
        if not self.any:
            return np.zeros(p.shape[0])
        D = np.maximum(self._depths(self.full(p)), 0.0)
        return np.einsum("bp,bp->b", D, D)

    def push(self, p: np.ndarray, span: np.ndarray, eps: float = 1e-5) -> np.ndarray:
        """The change of angles (B, n), radians, that removes every overlap to first order (zero
        for a body that is clear): the least-norm solution of ``G Δθ = −depth`` over the pairs
        that overlap, ``G`` their gradients by finite differences."""
        B, n = p.shape
        out = np.zeros((B, n))
        if not self.any:
            return out
        D0 = self._depths(self.full(p))  # (B, P)
        hit = D0 > 0
        if not hit.any():
            return out
        G = np.zeros((B, D0.shape[1], n))
        for i in range(n):
            q = p.copy()
            q[:, i] = q[:, i] + eps / span[i]
            up = q[:, i] <= 1.0
            q[:, i] = np.where(up, q[:, i], p[:, i] - eps / span[i])
            D = self._depths(self.full(q))
            G[:, :, i] = np.where(up[:, None], D - D0, D0 - D) / eps
        G = G * hit[:, :, None]
        A = G @ np.swapaxes(G, 1, 2) + 1e-8 * np.eye(G.shape[1])
        y = np.linalg.solve(A, (-np.where(hit, D0, 0.0))[:, :, None])[:, :, 0]
        return np.einsum("bpn,bp->bn", G, y)


_KERNEL: list = []


def _kernel():
    """The numba kernel of the overlaps, or None when the JIT is off (decided once)."""
    if not _KERNEL:
        from ...scene.fk import jit_enabled

        k = None
        if jit_enabled():
            from ._capsules_jit import depths

            k = depths
        _KERNEL.append(k)
    return _KERNEL[0]


def for_chain(ch: Chain) -> Capsules:
    """The :class:`Capsules` of a chain, built on first use and kept with it."""
    c = ch.solver_data.get("capsules")
    if c is None:
        c = ch.solver_data["capsules"] = Capsules(ch.sk, ch)
    return c
