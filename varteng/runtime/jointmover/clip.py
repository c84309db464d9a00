"""The compiled joint-mover action: every DOF movement as arrays, V-ART's semantics for all
bodies at once."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np

from ...errors import FileFormatError, UnknownNameError
from ...limits import MIN_INTERVAL
from ..looping import loop_time
from .model import _CODE, MoveError

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .model import JointMoverAction


class _State:
    """Per-body playback state: status (N, M) 0 pending / 1 active / 2 done, start (N, M),
    cycle (N,) index of the cycle each body is in, key (N,) uint64 each body's noise key."""

    __slots__ = ("status", "start", "cycle", "key")
    status: np.ndarray
    start: np.ndarray
    cycle: np.ndarray
    key: np.ndarray


_M1, _M2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
_G = np.uint64(0x9E3779B97F4A7C15)


def _mix(z: np.ndarray) -> np.ndarray:
    """SplitMix64's finaliser on uint64 arrays (wrapping arithmetic)."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def _uniform(key: np.ndarray, move: np.ndarray, cycle: np.ndarray, index: np.ndarray) -> np.ndarray:
    """A uniform number in [-0.5, 0.5) for each (body key, noisy movement, cycle, sub-goal index),
    broadcast together: a counter-based generator, so a sub-goal is computed where it is needed
    and nothing is stored per sub-goal (the work does not grow with 1 / length)."""
    with np.errstate(over="ignore"):
        z = _mix(key.astype(np.uint64) + _G * move.astype(np.uint64))
        z = _mix(z ^ (cycle.astype(np.int64).astype(np.uint64) * _M1))
        z = _mix(z + index.astype(np.int64).astype(np.uint64) * _G)
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0) - 0.5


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
        self.channel_compiles: int = reuse.channel_compiles if reuse is not None else 0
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
        # a movement shorter than MIN_INTERVAL is an instant one (1 / span would overflow)
        self.span = np.where(self.tf - self.ti >= MIN_INTERVAL, self.tf - self.ti, 0.0)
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
        # the sub-goal spacing (fraction of the movement) and the number of segments it makes,
        # at least 1 and at most 2^52 (a length of 1e-300 is as good as that many)
        self.noise_len = np.array([max(float(rows[i][8].length), 2.0 ** -52) for i in self.noisy])
        self.noise_seg = np.maximum(np.ceil(1.0 / self.noise_len - 1e-12), 1.0)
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

    def start(self, bodies: int, rng: np.random.Generator | None = None, at: float = 0.0) -> _State:
        """Fresh per-body state; ``at`` (s of action time): movements that end by then count as done."""
        st = _State()
        M = self.n_moves
        rng = rng if rng is not None else np.random.default_rng(0)
        st.key = rng.integers(0, 2**63, size=bodies, dtype=np.int64).astype(np.uint64)
        st.status = np.zeros((bodies, M), dtype=np.int8)
        if at > 0:
            tau = float(loop_time(np.array([at]), self.length, self.loop)[0])
            st.status[:, self.tf <= tau] = 2
        st.start = np.zeros((bodies, M))
        cyc = math.floor(at / self.length) if (self.length > 0 and self.loop == "repeat") else 0
        st.cycle = np.full(bodies, cyc, dtype=np.int64)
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

    def _subgoal(self, st: _State, i: np.ndarray) -> np.ndarray:
        """Sub-goals (N, Mn) at indices ``i`` (N, Mn): index i sits at u = i·length, uniform in
        ±amplitude/2, drawn per body and per cycle; index 0 and every index from the end of the
        movement (u = 1) on are zero."""
        v = _uniform(st.key[:, None], self.noisy[None, :], st.cycle[:, None], i) * self.noise_amp[None, :]
        return np.where((i <= 0) | (i >= self.noise_seg[None, :]), 0.0, v)

    def _noise(self, st: _State, u: np.ndarray) -> np.ndarray:
        """Noise (N, Mn) at fractions ``u`` (N, Mn) of the noisy movements: the sub-goals either
        side of ``u`` joined by the sine ease."""
        L = self.noise_len
        k = np.clip(np.floor(u / L), 0.0, self.noise_seg - 1.0)
        a = self._subgoal(st, k)
        b = self._subgoal(st, k + 1.0)
        lo = k * L
        span = np.minimum(lo + L, 1.0) - lo
        w = np.divide(u - lo, span, out=np.ones_like(u), where=span > 0)
        w = np.clip(w, 0.0, 1.0)
        return a + (b - a) * (0.5 - 0.5 * np.cos(np.pi * w))

    def sample(self, t: np.ndarray, out=None, state: _State | None = None, base: np.ndarray | None = None):
        """Values (N, C) and written mask (N, C) of the action's DOFs at action times ``t`` (N,);
        ``base`` (N, n_dofs) is the current pose (the relative start), ``state`` from :meth:`start`."""
        st = state
        assert st is not None, "a joint-mover clip samples with the state start() made"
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
                st.cycle[rows] = cyc[rows]  # new noise with the new cycle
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
