"""Planted feet: :class:`FootLock`, a player constraint that holds each foot where it came down.

Contacts come from the motion (:class:`varteng.runtime.contacts.FootContacts`, on the animated
pose of this tick with the bodies' roots, before any locking, so a lock never feeds its own
detection). While a foot is down, its lowest sole point should stay at the point where it came
down; the lock moves the leg so that the foot's pivot moves back by the contact's slip since it
came down (:attr:`FootContacts.slip`, measured on the sole point in contact, so a foot rolling
from heel to toe keeps rolling), and up out of the floor if the sole went under it (the foot
keeps the animation's orientation). The correction ramps in over
``ramp`` seconds after the foot comes down and, after it lifts, the last correction fades out over
``ramp`` seconds, so nothing pops at contact edges.

The leg moves by damped least squares on its sagittal and lateral DOFs (the thigh's FLEX and
ADDUCT and the knee's FLEX by default: the DOFs of the two joints above the foot that are not
twists), for every locked foot of every body at once, with a Jacobian from forward kinematics of
perturbed poses (one FK of the locked bodies per DOF slot and iteration: both legs share it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ...errors import VartengError

#: normalised step of the finite-difference Jacobian
_EPS = 1e-4


class FootLock:
    """Keep feet planted during stance (see the module doc).

    ``feet``: foot joint names (default: the skeleton's ``*foot*`` joints); ``weight`` in [0, 1]
    the share of the correction applied; ``ramp`` seconds of the blend at contact edges;
    ``iterations`` of the solver (2 bring a centimetre's error under 0.1 mm); ``damping`` the
    least-squares damping (metres). ``contacts``: the thresholds of the detection, as keyword
    arguments of :class:`~varteng.runtime.contacts.FootContacts`; the player's
    :attr:`~varteng.runtime.Player.contacts` is created with them when it has none.

    After each tick :attr:`locked` (bodies, F) is the current lock weight of each foot and
    :attr:`error` (bodies, F) the remaining distance (m) of each locked foot's pivot from its
    target.
    """

    def __init__(self, feet: Sequence[str] | None = None, weight: float = 1.0, ramp: float = 0.1,
                 iterations: int = 2, damping: float = 0.01, **contacts):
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
        cols = []
        for j in feet.joints:
            leg = int(sk.parent[j])
            thigh = int(sk.parent[leg]) if leg >= 0 else -1
            if leg < 0 or thigh < 0:
                raise VartengError(f"foot '{sk.joint_names[j]}' needs two joints above it to lock")
            dofs = []
            for jj in (thigh, leg):
                for s in range(3):
                    d = int(sk.joint_dofs[jj, s])
                    if d >= 0 and s != 2 and sk.hi[d] > sk.lo[d]:  # not a twist, not fixed
                        dofs.append(d)
            cols.append(dofs)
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
        W = sk.forward(np.asarray(pose, dtype=np.float64))
        contacts.update_world(player, W, player.root_parts())
        # lock weights: ramp in while down, out after lifting
        dt = player.dt
        step = 1.0 if self.ramp <= 0 else dt / self.ramp
        down = contacts.down
        self.locked = np.clip(self.locked + np.where(down, step, -step), 0.0, 1.0)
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
        local_shift = np.einsum("bji,bfj->bfi", root[:, :3, :3], shift)
        bodies = np.flatnonzero(active.any(axis=1))
        ankle_now = sk.joint_positions(W[bodies])[:, feet.joints]   # (b, F, 3)
        target = ankle_now + local_shift[bodies]
        mask = active[bodies]
        p = np.array(pose[bodies], dtype=np.float64)
        p = self._solve(sk, feet.joints, p, target, mask)
        pose[bodies] = p
        self.error[:] = 0.0
        self.error[bodies] = self._last_error

    def _solve(self, sk, joints: np.ndarray, p: np.ndarray, target: np.ndarray, mask: np.ndarray) -> np.ndarray:
        """Damped least squares for every (body, foot) of ``mask``: pivots of ``joints`` to
        ``target`` (b, F, 3) by the feet's leg DOFs in poses ``p`` (b, D)."""
        dofs = self._dofs
        F, n = dofs.shape
        lam2 = self.damping ** 2
        b_idx = np.arange(p.shape[0])
        for _ in range(self.iterations):
            base = sk.joint_positions(sk.forward(p))[:, joints]          # (b, F, 3)
            e = (target - base) * mask[..., None]
            J = np.zeros((p.shape[0], F, 3, n))
            for k in range(n):
                q = p.copy()
                cols = dofs[:, k]
                ok = cols >= 0
                step = np.where(p[:, cols[ok]] > 1.0 - _EPS, -_EPS, _EPS)   # stay inside [0, 1]
                q[:, cols[ok]] += step
                moved = sk.joint_positions(sk.forward(q))[:, joints]
                Jk = J[..., k]  # a view: (b, F, 3)
                Jk[:, ok] = (moved[:, ok] - base[:, ok]) / step[:, :, None]
            # dq = J^T (J J^T + lam2 I)^-1 e
            A = J @ J.transpose(0, 1, 3, 2) + lam2 * np.eye(3)
            y = np.linalg.solve(A, e[..., None])[..., 0]
            dq = np.einsum("bfkn,bfk->bfn", J, y)
            for k in range(n):
                cols = dofs[:, k]
                at = np.flatnonzero(cols >= 0)
                p[b_idx[:, None], cols[at][None, :]] += dq[:, at, k]
            np.clip(p, 0.0, 1.0, out=p)
        final = sk.joint_positions(sk.forward(p))[:, joints]
        self._last_error = np.linalg.norm((target - final) * mask[..., None], axis=-1)
        return p
