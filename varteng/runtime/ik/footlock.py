"""Planted feet: :class:`FootLock`, a player constraint that holds each foot where it came down.

Contacts come from the motion (:class:`varteng.runtime.contacts.FootContacts`, on the animated
pose of this tick with the bodies' roots, before any locking, so a lock never feeds its own
detection). While a foot is down, its lowest sole point should stay at the point where it came
down; the lock moves the leg so that that sole point moves back by the contact's slip since it
came down (:attr:`FootContacts.slip`, measured on the sole point in contact, so a foot rolling
from heel to toe keeps rolling), and up out of the floor if the sole went under it (the foot
keeps the animation's orientation). The correction applies in full from the tick the foot comes
down (where it is still zero) and, after the foot lifts, the last correction fades out over
``ramp`` seconds, so nothing pops at contact edges.

The leg moves by damped least squares on its sagittal and lateral DOFs (the thigh's FLEX and
ADDUCT and the knee's FLEX by default: the DOFs of the two joints above the foot that are not
twists), for every locked foot of every body at once, with the analytic Jacobian of each DOF
(its world axis crossed with the lever to the contact point).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ...errors import VartengError


def leg_dofs(sk, feet: Sequence[int], purpose: str = "to be planted") -> list[list[int]]:
    """Per foot joint of ``feet``: the DOFs (indices) that move it as a leg, those of the two
    joints above it (thigh and shin) that are neither a twist nor fixed. A foot without two
    joints above it is a :class:`VartengError` saying it cannot be used ``purpose``."""
    cols = []
    for j in feet:
        leg = int(sk.parent[j])
        thigh = int(sk.parent[leg]) if leg >= 0 else -1
        if leg < 0 or thigh < 0:
            raise VartengError(f"foot '{sk.joint_names[j]}' needs two joints above it {purpose}")
        cols.append([int(d) for jj in (thigh, leg) for s, d in enumerate(sk.joint_dofs[jj])
                     if d >= 0 and s != 2 and sk.hi[d] > sk.lo[d]])
    return cols


class FootLock:
    """Keep feet planted during stance (see the module doc).

    ``feet``: foot joint names (default: the skeleton's ``*foot*`` joints); ``weight`` in [0, 1]
    the share of the correction applied; ``ramp`` seconds of the blend at contact edges;
    ``iterations`` of the solver (one step leaves a centimetre's error well under a millimetre;
    each more costs a forward kinematics of the locked bodies); ``damping`` the
    least-squares damping (metres). ``contacts``: the thresholds of the detection, as keyword
    arguments of :class:`~varteng.runtime.contacts.FootContacts`; the player's
    :attr:`~varteng.runtime.Player.contacts` is created with them when it has none.

    After each tick :attr:`locked` (bodies, F) is the current lock weight of each foot and
    :attr:`error` (bodies, F) how far (m) the lock moved each foot's contact point this tick.
    """

    def __init__(self, feet: Sequence[str] | None = None, weight: float = 1.0, ramp: float = 0.1,
                 iterations: int = 1, damping: float = 0.01, **contacts):
        w = float(weight)
        if not 0.0 <= w <= 1.0:
            raise VartengError(f"FootLock weight must be in [0, 1], not {weight!r}")
        r = float(ramp)
        if not (r >= 0.0 and math.isfinite(r)):
            raise VartengError(f"FootLock ramp must be >= 0 seconds, not {ramp!r}")
        it = int(iterations)
        if not 1 <= it <= 20:
            raise VartengError(f"FootLock iterations must be 1 to 20, not {iterations!r}")
        dm = float(damping)
        if not (dm >= 0.0 and math.isfinite(dm)):
            raise VartengError(f"FootLock damping must be >= 0, not {damping!r}")
        self.feet = None if feet is None else list(feet)
        self.weight, self.ramp, self.iterations, self.damping = w, r, it, dm
        self.contact_options = contacts
        # set at the first tick the lock runs (per player: bodies × feet)
        self.locked: Any = None
        self.error: Any = None
        self._offset: Any = None
        self._plan: Any = None

    # -- set-up ------------------------------------------------------------------------------------
    def _setup(self, player) -> None:
        sk = player.skeleton
        contacts = player.track_contacts(self.feet, **self.contact_options)
        feet = contacts.feet
        cols = leg_dofs(sk, feet.joints, "to lock")
        n = max(len(c) for c in cols)
        # (F, n) DOF indices, -1 padding
        self._dofs = np.full((feet.count, n), -1, dtype=np.int64)
        for f, c in enumerate(cols):
            self._dofs[f, :len(c)] = c
        self._plan = (sk, contacts)
        B, F = player.bodies, feet.count
        self.locked = np.zeros((B, F))
        self.error = np.zeros((B, F))
        self._offset = np.zeros((B, F, 3))

    # -- the constraint ------------------------------------------------------------------------------
    def apply(self, player, pose: np.ndarray) -> None:
        """Lock the feet in ``pose`` ((bodies, n_dofs), changed in place) for ``player``."""
        if self._plan is None or self._plan[0] is not player.skeleton or self.locked.shape[0] != player.bodies:
            self._setup(player)
        sk, contacts = self._plan
        feet = contacts.feet
        root = player.root_matrices()
        jit = self.iterations == 1 and _jit_on() and isinstance(pose, np.ndarray) and pose.flags.c_contiguous
        # the FK in the pose's own precision (float32 for a float32 crowd: half the work)
        W = sk.forward(pose if jit else np.asarray(pose, dtype=np.float64))
        contacts.update_world(player, W, player.root_parts())
        # lock weights: ramp in while down, out after lifting
        dt = player.dt
        step = 1.0 if self.ramp <= 0 else dt / self.ramp
        if jit:
            self._tick_jit(sk, feet, contacts, pose, W, root, step)
            return
        down = contacts.down
        # full weight from the first tick down (the correction starts at zero there), fading out
        # over ``ramp`` after the foot lifts
        self.locked = np.where(down, 1.0, np.maximum(self.locked - step, 0.0))
        err = -contacts.slip                                         # world, (B, F, 3)
        err[..., 1] = np.maximum(contacts.floor - contacts.lowest[..., 1], 0.0)  # never under the floor
        self._offset = np.where(down[..., None], err, self._offset)
        w = self.locked * self.weight
        active = w > 0
        if not active.any():
            self.error[:] = 0.0
            return
        shift = self._offset * w[..., None]
        # world shifts into each body's frame
        local_shift = np.matmul(shift, root[:, :3, :3])  # R^T s, row by row
        rows = active.any(axis=1)
        every = bool(rows.all())  # a walking crowd: some foot of every body is down
        bodies = slice(None) if every else np.flatnonzero(rows)
        # the effector: the sole point in contact (heel or toe), in its foot's coordinates
        pts = feet.points[np.arange(feet.count)[None, :], contacts.low[bodies]]   # (b, F, 3)
        Wb = W if every else W[bodies]
        now = _points(Wb[:, feet.joints], pts)
        target = now + local_shift[bodies]
        mask = active[bodies]
        p = np.array(pose[bodies], dtype=np.float64)
        p = self._solve(sk, feet.joints, pts, p, target, mask, Wb)
        pose[bodies] = p
        self.error[:] = 0.0
        self.error[bodies] = self._last_error

    def _tick_jit(self, sk, feet, contacts, pose: np.ndarray, W: np.ndarray, root: np.ndarray, step: float) -> None:
        """:meth:`apply` after the contact update (one solver step) in one pass of the numba
        kernel (:func:`varteng.runtime._root_jit.footlock_tick`; the numpy code above is its
        reference), on the FK threads for a large crowd; ``pose`` changed in place."""
        from ...scene import fk
        from .. import _root_jit

        plan = sk.plan
        if not (self.locked.flags.writeable and self.locked.flags.c_contiguous):
            self.locked = np.ascontiguousarray(self.locked, dtype=np.float64)
        if not self._offset.flags.c_contiguous:
            self._offset = np.ascontiguousarray(self._offset, dtype=np.float64)
        args = (W, pose, feet.points, contacts.low, contacts.down, contacts.slip, contacts.lowest,
                contacts.floor, self.weight, step, self.locked, self._offset, root, self.error, feet.joints,
                self._dofs, sk.dof_joint, sk.dof_slot, sk.joint_dofs, sk.parent, sk.offset, sk.axis, sk.centre,
                plan.K, plan.aaT, sk.lo, sk.hi, sk.has_evoluta, sk.evoluta, self.damping ** 2)
        kern = _root_jit.footlock_tick
        fk.run_chunked(pose.shape[0], lambda b0, b1: kern(*args, b0, b1))

    def _jacobian(self, sk, W: np.ndarray, p: np.ndarray, at: np.ndarray) -> np.ndarray:
        """d(point)/d(position) (b, F, 3, n) of the points ``at`` (b, F, 3) for each foot's leg
        DOFs, from the world matrices ``W`` (b, J, 4, 4) of poses ``p`` (b, D): a DOF turns about
        its axis through its centre (``axis × (point - centre)`` per radian, times its span),
        both carried into the world by its joint's parent, offset and earlier DOFs."""
        plan = sk.plan
        dofs = self._dofs
        F, n = dofs.shape
        b = p.shape[0]
        J = np.zeros((b, F, 3, n))
        ang = sk.lo + p * (sk.hi - sk.lo)
        for f in range(F):
            for k in range(n):
                d = int(dofs[f, k])
                if d < 0:
                    continue
                j = int(sk.dof_joint[d])
                par = int(sk.parent[j])
                base = W[:, par] @ sk.offset[j] if par >= 0 else np.broadcast_to(sk.offset[j], (b, 4, 4))
                R, t = base[:, :3, :3], base[:, :3, 3]
                for s_ in range(int(sk.dof_slot[d])):  # the joint's earlier DOFs act after it
                    e = int(sk.joint_dofs[j, s_])
                    c, sn = np.cos(ang[:, e])[:, None, None], np.sin(ang[:, e])[:, None, None]
                    Re = c * np.eye(3) + sn * plan.K[e] + (1.0 - c) * plan.aaT[e]
                    ce = self._centre(sk, e, p)
                    t = t + np.einsum("bij,bj->bi", R, ce - np.einsum("bij,bj->bi", Re, ce))
                    R = R @ Re
                axis = np.einsum("bij,j->bi", R, sk.axis[d])
                centre = np.einsum("bij,bj->bi", R, self._centre(sk, d, p)) + t
                J[:, f, :, k] = np.cross(axis, at[:, f] - centre) * (sk.hi[d] - sk.lo[d])
        return J

    @staticmethod
    def _centre(sk, d: int, p: np.ndarray) -> np.ndarray:
        """The rotation centre (b, 3) of DOF ``d`` in poses ``p`` (its evoluta moves it)."""
        c = np.broadcast_to(sk.centre[d], (p.shape[0], 3))
        if sk.has_evoluta[d]:
            from ...scene.skeleton import bezier3

            c = c + bezier3(sk.evoluta[d], np.clip(p[:, d], 0.0, 1.0))
        return c

    def _solve(self, sk, joints: np.ndarray, pts: np.ndarray, p: np.ndarray, target: np.ndarray,
               mask: np.ndarray, W: np.ndarray) -> np.ndarray:
        """Damped least squares for every (body, foot) of ``mask``: the points ``pts`` (b, F, 3)
        of the foot ``joints`` to ``target`` (b, F, 3) by the feet's leg DOFs in poses ``p``
        (b, D) whose world matrices are ``W``. One Gauss-Newton step per iteration with the
        analytic Jacobian: the errors are millimetres to centimetres, so one step leaves a
        residual of their square over the leg's length (well under a millimetre)."""
        dofs = self._dofs
        F, n = dofs.shape
        lam2 = self.damping ** 2
        b_idx = np.arange(p.shape[0])
        for it in range(self.iterations):
            if it:
                W = sk.forward(p)
            now = _points(W[:, joints], pts)
            e = (target - now) * mask[..., None]
            if it == 0:
                self._last_error = np.linalg.norm(e, axis=-1)
            J = self._jacobian(sk, W, p, now)
            # dq = J^T (J J^T + lam2 I)^-1 e
            A = J @ J.transpose(0, 1, 3, 2) + lam2 * np.eye(3)
            y = np.linalg.solve(A, e[..., None])[..., 0]
            dq = np.einsum("bfkn,bfk->bfn", J, y)
            for k in range(n):
                cols = dofs[:, k]
                at = np.flatnonzero(cols >= 0)
                p[b_idx[:, None], cols[at][None, :]] += dq[:, at, k]
            np.clip(p, 0.0, 1.0, out=p)
        return p


def _points(W: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Points (b, F, 3) of per-foot local points ``pts`` (b, F, 3) under matrices W (b, F, 4, 4)."""
    return np.matmul(W[..., :3, :3], pts[..., None])[..., 0] + W[..., :3, 3]


def _jit_on() -> bool:
    from ...scene import fk

    return fk.jit_enabled()
