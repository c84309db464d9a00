"""The compiled joint-mover action: every DOF movement as arrays, V-ART's semantics for all
bodies at once."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np

from ...errors import FileFormatError, UnknownNameError
from ..looping import loop_time
from .model import _CODE, MoveError

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .model import JointMoverAction


class _State:
    """Per-body playback state: status (N, M) 0 pending / 1 active / 2 done, start (N, M),
    cycle (N,) index of the cycle each body is in, noise sub-goals (N, Mn, K)."""

    __slots__ = ("status", "start", "cycle", "noise", "rng")


class JointMoverClip:
    """A joint-mover action compiled for one skeleton: all DOF movements as arrays, sorted by
    (DOF, end time). :meth:`sample` runs V-ART's semantics for every body at once."""

    stateful = True

    def __init__(self, action: JointMoverAction, skeleton: Skeleton, reuse: JointMoverClip | None = None):
        self.skeleton = skeleton
        self.name = action.name
        self.source = action.uid
        self.version = action.version
        # a joint-mover action compiles as a whole (its movements share the DOF columns)
        self.channel_compiles = reuse.channel_compiles if reuse is not None else 0
        self._compile(action)
        self._sealed = True

    def __setattr__(self, name: str, value) -> None:
        if self.__dict__.get("_sealed"):
            raise AttributeError(f"a JointMoverClip is immutable (compile a new one instead of setting '{name}')")
        super().__setattr__(name, value)

    def _compile(self, act: JointMoverAction) -> None:
        sk = self.skeleton
        rows = []
        for jm in act.movements:
            for dm in jm.dofs:
                err = dm.error or (MoveError(jm.overshoot or 0.0, jm.offset or 0.0)
                                   if (jm.overshoot or jm.offset) else None)
                try:
                    dof = sk.dof_index(jm.joint, dm.dof)
                except UnknownNameError as e:
                    # an action loaded without a scene meets its skeleton here: keep file and line
                    where = os.fspath(act.path) if act.path else None
                    raise FileFormatError(e.message, where, dm.line or jm.line) from None
                rows.append((dof, dm.initial * jm.duration, dm.final * jm.duration,
                             dm.target, _CODE[jm.interpolation], 0.0 if jm.lo is None else jm.lo,
                             1.0 if jm.hi is None else jm.hi, err, dm.noise))
        rows.sort(key=lambda r: (r[0], r[2], r[1]))
        M = len(rows)
        self.n_moves = M
        self.channel_compiles += M
        self.m_dof = np.array([r[0] for r in rows], dtype=np.int64)
        self.ti = np.array([r[1] for r in rows])
        self.tf = np.array([r[2] for r in rows])
        self.span = self.tf - self.ti
        self.inv_span = np.divide(1.0, self.span, out=np.zeros(M), where=self.span > 0)
        offset = np.array([r[7].offset if r[7] else 0.0 for r in rows])
        self.goal = np.clip(np.array([r[3] for r in rows]) + offset, 0.0, 1.0)
        self.code = np.array([r[4] for r in rows], dtype=np.int64)
        self.lo = np.array([r[5] for r in rows])
        self.hi = np.array([r[6] for r in rows])
        self.overshoot = np.array([r[7].overshoot if r[7] else 0.0 for r in rows])
        self.peak = np.array([r[7].peak_time if r[7] else 0.9 for r in rows])
        self.has_over = self.overshoot != 0
        self.noisy = np.array([i for i, r in enumerate(rows) if r[8] is not None], dtype=np.int64)
        self.noise_amp = np.array([rows[i][8].amplitude for i in self.noisy])
        self.noise_len = np.array([rows[i][8].length for i in self.noisy])
        self.noise_k = int(max((math.ceil(1.0 / x - 1e-12) for x in self.noise_len), default=0))
        # output columns: the distinct DOFs; movements of one DOF are contiguous
        self.dofs, self.group_start = np.unique(self.m_dof, return_index=True)
        self.n_channels = self.dofs.size
        self.length = float(act.length)
        self.loop = act.loop
        self.speed = float(act.speed)
        self.markers: list[tuple[str, float]] = []
        # an additive joint-mover adds its DOFs' angles from zero rotation
        self.reference = sk.zero[self.dofs].copy()
        self._ar = np.arange(M)
        # the movement before each one on the same DOF (movements are sorted by DOF, then end)
        self._prev = np.maximum(self._ar - 1, 0)
        self._has_prev = np.zeros(M, dtype=bool)
        if M > 1:
            self._has_prev[1:] = self.m_dof[1:] == self.m_dof[:-1]

    def _draw_noise(self, st: _State, rows: np.ndarray) -> None:
        """New noise sub-goals for bodies ``rows``: index i sits at u = i·length; index 0 and every
        index from the end of the movement (u = 1) on are zero."""
        if not self.noisy.size:
            return
        k = self.noise_k + 1
        sub = st.rng.uniform(-0.5, 0.5, size=(rows.size, self.noisy.size, k)) * self.noise_amp[None, :, None]
        n_int = np.ceil(1.0 / self.noise_len - 1e-12).astype(np.int64)
        zero = np.arange(k)[None, :] >= n_int[:, None]  # (Mn, k)
        zero[:, 0] = True
        sub[:, zero] = 0.0
        st.noise[rows] = sub

    def start(self, bodies: int, rng: np.random.Generator | None = None, at: float = 0.0) -> _State:
        """Fresh per-body state; ``at`` (s of action time): movements that end by then count as done."""
        st = _State()
        M = self.n_moves
        st.rng = rng if rng is not None else np.random.default_rng(0)
        st.status = np.zeros((bodies, M), dtype=np.int8)
        if at > 0:
            tau = float(loop_time(np.array([at]), self.length, self.loop)[0])
            st.status[:, self.tf <= tau] = 2
        st.start = np.zeros((bodies, M))
        cyc = math.floor(at / self.length) if (self.length > 0 and self.loop == "repeat") else 0
        st.cycle = np.full(bodies, cyc, dtype=np.int64)
        st.noise = np.zeros((bodies, self.noisy.size, self.noise_k + 1))
        self._draw_noise(st, np.arange(bodies))
        return st

    def local_time(self, t: np.ndarray) -> np.ndarray:
        return loop_time(t, self.length, self.loop)

    def _curve(self, u: np.ndarray, start: np.ndarray) -> np.ndarray:
        """Value (N, M) at movement fractions ``u`` (N, M) from ``start`` (N, M)."""
        code = self.code
        f = np.where(code == 0, u, 0.5 - 0.5 * np.cos(np.pi * u))
        if (code == 2).any():
            f = np.where(code == 2, self.lo + (self.hi - self.lo) * f, f)
        goal = self.goal
        if not self.has_over.any():
            return start + (goal - start) * f
        # overshoot: to goal + overshoot·range by peak_time with the movement's curve, then back
        rng = goal - start
        top = goal + self.overshoot * rng
        pk = self.peak
        u1 = np.clip(u / pk, 0.0, 1.0)
        f1 = np.where(code == 0, u1, 0.5 - 0.5 * np.cos(np.pi * u1))
        if (code == 2).any():
            f1 = np.where(code == 2, self.lo + (self.hi - self.lo) * f1, f1)
        u2 = np.clip((u - pk) / (1.0 - pk), 0.0, 1.0)
        first = start + (top - start) * f1
        second = top + (goal - top) * (0.5 - 0.5 * np.cos(np.pi * u2))
        over = np.where(u <= pk, first, second)
        return np.where(self.has_over, over, start + rng * f)

    def _noise(self, st: _State, u: np.ndarray) -> np.ndarray:
        """Noise (N, Mn) at fractions ``u`` (N, Mn) of the noisy movements."""
        L = self.noise_len
        x = u / L
        k = np.minimum(np.floor(x).astype(np.int64), self.noise_k - 1)
        k = np.maximum(k, 0)
        a = np.take_along_axis(st.noise, k[..., None], axis=2)[..., 0]
        b = np.take_along_axis(st.noise, (k + 1)[..., None], axis=2)[..., 0]
        end = np.minimum((k + 1) * L, 1.0)
        w = np.clip((u - k * L) / (end - k * L), 0.0, 1.0)
        return a + (b - a) * (0.5 - 0.5 * np.cos(np.pi * w))

    def sample(self, t: np.ndarray, out=None, state: _State | None = None, base: np.ndarray | None = None):
        """Values (N, C) and written mask (N, C) of the action's DOFs at action times ``t`` (N,);
        ``base`` (N, n_dofs) is the current pose (the relative start), ``state`` from :meth:`start`."""
        st = state
        N = t.shape[0]
        M = self.n_moves
        T = self.length
        t = np.maximum(t, 0.0)
        tau = loop_time(t, T, self.loop)
        if base is not None:
            cur = base[:, self.m_dof]
        else:
            cur = np.broadcast_to(self.skeleton.rest[self.m_dof], (N, M))
        goal = self.goal
        tail = None
        if self.loop == "repeat" and T > 0:
            cyc = np.floor(t / T).astype(np.int64)
            wrapped = cyc != st.cycle
            if wrapped.any():
                # the old cycle's movements not yet finished are passed: they end at their targets
                tail = wrapped[:, None] & (st.status != 2)
                rows = np.flatnonzero(wrapped)
                st.status[rows] = 0
                st.cycle[rows] = cyc[rows]
                self._draw_noise(st, rows)
        status = st.status
        ti, tf = self.ti, self.tf
        tcol = tau[:, None]
        newly = (status == 0) & (tcol > ti)
        ended = (status != 2) & (tcol >= tf)
        if newly.any():
            # a movement starts from the DOF's current position, or from the target of the
            # movement of the same DOF just before it if that one ended within this very tick
            pv = self._prev
            start = np.where(self._has_prev & ended[:, pv], goal[pv], cur)
            st.start = np.where(newly, start, st.start)
        active = (tcol > ti) & (tcol < tf) & (status != 2)
        u = np.clip((tcol - ti) * self.inv_span, 0.0, 1.0)
        vals = self._curve(u, st.start)
        if self.noisy.size:
            nz = self._noise(st, u[:, self.noisy])
            vals[:, self.noisy] += nz
        vals = np.where(ended, goal, vals)
        write = active | ended
        st.status = np.where(ended, 2, np.where(active, 1, status)).astype(np.int8)
        ar = self._ar
        key = np.where(write, M + ar, -1)
        if tail is not None:
            key = np.where(~write & tail, ar, key)
            vals = np.where(~write & tail, goal, vals)
        best = np.maximum.reduceat(key, self.group_start, axis=1) if M else np.zeros((N, 0), np.int64)
        written = best >= 0
        pick = np.where(written, best % M if M else 0, 0)
        out_vals = np.take_along_axis(vals, pick, axis=1)
        return np.clip(out_vals, 0.0, 1.0), written

    def __repr__(self) -> str:
        return f"<JointMoverClip '{self.name}' {self.n_moves} movements on {self.n_channels} DOFs>"
