"""Compiled clips: a keyframe action as per-channel arrays, sampled for every channel of every body
in a few numpy calls (DESIGN.md "Editable vs compiled").

Each channel (one DOF) compiles to its segments: start times, ``1 / duration``, five basis
coefficients (:func:`varteng.runtime.interp.basis`) and, for Bézier segments, the inner control
points. A constant segment before the first key and one after the last hold the end values, so a
channel holds its first value before it starts and reaches its last value exactly at its last key.

Channels with the same key times and the same time control (delay, advance) form a *group*: one
``searchsorted`` over the bodies finds the segment of every body, one basis evaluation gives
``[1, u, u², u³, E(u)]`` per body, and one small matrix product per segment gives every channel of
the group for the bodies in that segment. No Python loop runs over bodies or channels per tick.

A live edit changes the :class:`~varteng.runtime.keyframe.KeyframeAction`; :meth:`Clip.refresh`
(called by the player at each tick boundary) recompiles only the channels whose version changed
and rebuilds the groups from the cached per-channel arrays. ``Clip.channel_compiles`` counts the
channel compilations, which is how the tests see that an edit touched one channel only.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ...errors import FileFormatError, UnknownNameError
from .. import interp
from ..interp import bezier as _bezier
from ..looping import loop_time

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .model import KeyframeAction

# below this many bodies a gather of each body's coefficients is cheaper than a pass per segment
_SMALL_BATCH = 48


@dataclass(eq=False)
class ChannelCode:
    """One compiled channel. S segments (keys + 1): ``start`` (S,) channel time where each begins
    (the first is -inf), ``t0``/``inv_dt`` (S,), ``coef`` (S, 5), ``bez`` (S, 4) inner control
    points ``x1, y1, x2, y2`` (x in units of the segment, NaN rows: not Bézier), ``delay``,
    ``advance`` (s) and ``times`` (K,) the key times."""

    dof: int
    times: np.ndarray
    start: np.ndarray
    t0: np.ndarray
    inv_dt: np.ndarray
    coef: np.ndarray
    bez: np.ndarray | None
    delay: float
    advance: float


def _segment_type(act: KeyframeAction, j: str, d: str, k) -> str:
    return act.resolve(j, d, "interpolation", k) or "linear"


def _first(*values):
    return next(v for v in values if v is not None)


def compile_channel(act: KeyframeAction, j: str, d: str, skeleton: Skeleton) -> ChannelCode:
    """Compile channel ``(j, d)`` of ``act`` (keys sorted by time) for ``skeleton``."""
    ch = act.channels[(j, d)]
    keys = ch.keys
    K = len(keys)
    t = np.array([k.time for k in keys], dtype=np.float64)
    v = np.array([k.value for k in keys], dtype=np.float64)
    S = K + 1
    start = np.empty(S)
    start[0] = -np.inf
    start[1:] = t
    t0 = np.empty(S)
    t0[0] = t[0]
    t0[1:] = t
    inv_dt = np.zeros(S)
    coef = np.zeros((S, interp.N_BASIS))
    coef[0, 0] = v[0]
    coef[-1, 0] = v[-1]
    bez = None
    T = act.length
    periodic = act.loop != "once" and K > 2 and t[0] == 0.0 and t[-1] == T and v[0] == v[-1]
    types = [_segment_type(act, j, d, k) for k in keys[:-1]]
    cr = None
    if any(ty in interp.TANGENT_TYPES for ty in types):
        cr = interp.catmull_rom.tangents(t, v, periodic)
    tcb_in = tcb_out = None
    if "tcb" in types:
        par = [[act.resolve(j, d, n, k) or 0.0 for k in keys] for n in ("tension", "continuity", "bias")]
        tcb_in, tcb_out = interp.tcb.tangents(t, v, *par, periodic=periodic)
    for i, ty in enumerate(types):
        s = i + 1
        dt = t[i + 1] - t[i]
        inv_dt[s] = 1.0 / dt
        v0, v1 = v[i], v[i + 1]
        ka, kb = keys[i], keys[i + 1]
        if ty == "step":
            coef[s] = interp.step.coefficients(v0, v1)
        elif ty == "linear":
            coef[s] = interp.linear.coefficients(v0, v1)
        elif ty == "ease-in_ease-out":
            coef[s] = interp.sine.coefficients(v0, v1)
        elif ty == "range_sine":
            lo = act.resolve(j, d, "min")
            hi = act.resolve(j, d, "max")
            coef[s] = interp.range_sine.coefficients(v0, v1, 0.0 if lo is None else lo,
                                                     1.0 if hi is None else hi)
        elif ty == "hermite":
            m0 = _first(ka.out_slope, ka.in_slope, cr[i])
            m1 = _first(kb.in_slope, kb.out_slope, cr[i + 1])
            coef[s] = interp.hermite.coefficients(v0, v1, m0 * dt, m1 * dt)
        elif ty == "catmull-rom":
            coef[s] = interp.catmull_rom.coefficients(v0, v1, cr[i] * dt, cr[i + 1] * dt)
        elif ty == "tcb":
            coef[s] = interp.tcb.coefficients(v0, v1, tcb_out[i] * dt, tcb_in[i + 1] * dt)
        elif ty == "bezier":
            if bez is None:
                bez = np.full((S, 4), np.nan)
            odt = ka.out_dt if ka.out_dt is not None else dt / 3.0
            odv = ka.out_dv if ka.out_dv is not None else 0.0
            idt = kb.in_dt if kb.in_dt is not None else -dt / 3.0
            idv = kb.in_dv if kb.in_dv is not None else 0.0
            bez[s] = (odt / dt, v0 + odv, 1.0 + idt / dt, v1 + idv)
            coef[s] = interp.linear.coefficients(v0, v1)  # unused: the Bézier row replaces it
    a = act.resolve(j, d, "delay") or 0.0
    b = act.resolve(j, d, "advance") or 0.0
    return ChannelCode(skeleton.dof_index(j, d), t, start, t0, inv_dt, coef, bez, float(a), float(b))


@dataclass(eq=False)
class _Group:
    cols: np.ndarray       # (Cg,) columns of the clip's output
    start: np.ndarray      # (S,) shared segment starts (first is -inf)
    t0: np.ndarray
    inv_dt: np.ndarray
    table: np.ndarray      # (S, 5, Cg)
    gather: np.ndarray     # (S, Cg*5) the same, laid out for the small-batch gather
    delay: float
    advance: float
    bez_cols: np.ndarray   # (Cb,) positions inside the group of channels with Bézier segments
    bez: np.ndarray | None  # (S, 4, Cb)
    contiguous: slice | None
    cols_full: np.ndarray   # (Cg,) pose indices of the group's channels
    table_full: np.ndarray  # (S, 5, n_dofs): table spread to pose columns, zero elsewhere
    gather_full: np.ndarray


class Clip:
    """The compiled form of a :class:`~varteng.runtime.keyframe.KeyframeAction` for one skeleton.

    ``dofs`` (C,) the pose indices written, in output column order; ``length`` (s); ``loop`` mode;
    ``speed`` (the action's); ``markers`` [(name, time)]. :meth:`sample` evaluates all channels
    for a batch of action times.
    """

    stateful = False
    stateless_full = True  # sample(..., full=True) gives pose-wide values (the player's fast path)

    def __init__(self, action: KeyframeAction, skeleton: Skeleton):
        self.action = action
        self.skeleton = skeleton
        self.channel_compiles = 0
        self._codes: dict[tuple[str, str], ChannelCode] = {}
        self._versions: dict[tuple[str, str], int] = {}
        self._seen_version = -1
        self.refresh(force=True)

    # -- compilation ------------------------------------------------------------------------------
    def refresh(self, force: bool = False) -> bool:
        """Bring the clip up to date with its action; recompiles only the channels whose version
        changed. Returns True if anything changed."""
        act = self.action
        if not force and act.version == self._seen_version:
            return False
        live = {k for k, c in act.channels.items() if c.keys}
        changed = False
        for k in list(self._codes):
            if k not in live:
                del self._codes[k]
                self._versions.pop(k, None)
                changed = True
        for k in act.channels:
            if k not in live:
                continue
            ver = act.channel_version(k)
            if force or k not in self._codes or self._versions.get(k) != ver:
                try:
                    self._codes[k] = compile_channel(act, k[0], k[1], self.skeleton)
                except UnknownNameError as e:
                    # an action loaded without a scene meets its skeleton here: keep file and line
                    keys = act.channels[k].keys
                    line = keys[0].line if keys else act.channels[k].settings.line
                    where = os.fspath(act.path) if act.path else None
                    raise FileFormatError(e.message, where, line) from None
                self._versions[k] = ver
                self.channel_compiles += 1
                changed = True
        self._seen_version = act.version
        self.length = float(act.length)
        self.loop = act.loop
        self.speed = float(act.speed)
        self.markers = [(m.name, float(m.time)) for m in act.markers]
        if changed or force:
            self._assemble()
        return True

    def _assemble(self) -> None:
        codes = list(self._codes.values())
        codes.sort(key=lambda c: c.dof)
        self.dofs = np.array([c.dof for c in codes], dtype=np.int64)
        C = len(codes)
        D = self.skeleton.n_dofs
        self.dof_mask = np.zeros(D, dtype=bool)
        self.dof_mask[self.dofs] = True
        groups: dict[tuple, list[int]] = {}
        for col, c in enumerate(codes):
            groups.setdefault((c.times.tobytes(), c.delay, c.advance), []).append(col)
        self.groups: list[_Group] = []
        for cols in groups.values():
            cs = [codes[i] for i in cols]
            c0 = cs[0]
            table = np.stack([c.coef for c in cs], axis=2)  # (S, 5, Cg)
            bcols = np.array([i for i, c in enumerate(cs) if c.bez is not None], dtype=np.int64)
            bez = np.stack([cs[i].bez for i in bcols], axis=2) if bcols.size else None
            cols_a = np.array(cols, dtype=np.int64)
            contiguous = (slice(int(cols_a[0]), int(cols_a[-1]) + 1)
                          if np.array_equal(cols_a, np.arange(cols_a[0], cols_a[-1] + 1)) else None)
            gather = np.ascontiguousarray(table.transpose(0, 2, 1)).reshape(table.shape[0], -1)
            cols_full = np.array([c.dof for c in cs], dtype=np.int64)
            table_full = np.zeros((table.shape[0], interp.N_BASIS, D))
            table_full[:, :, cols_full] = table
            gather_full = np.ascontiguousarray(table_full.transpose(0, 2, 1)).reshape(table.shape[0], -1)
            self.groups.append(_Group(cols_a, c0.start, c0.t0, c0.inv_dt, table, gather,
                                      c0.delay, c0.advance, bcols, bez, contiguous, cols_full, table_full,
                                      gather_full))
        self.n_channels = C
        # values at the action's start: the reference of an additive layer
        self.reference = self.sample(np.zeros(1))[0] if C else np.zeros(0)

    # -- sampling ---------------------------------------------------------------------------------
    def start(self, bodies: int, rng: np.random.Generator | None = None):
        """Per-body playback state (none for keyframe clips)."""
        return None

    def local_time(self, t: np.ndarray) -> np.ndarray:
        """Time inside the action for action times ``t`` (loop mode applied)."""
        return loop_time(t, self.length, self.loop)

    def sample(self, t: np.ndarray, out: np.ndarray | None = None, state=None, base=None, full: bool = False):
        """Values of every channel at action times ``t`` (N,) (seconds since the action started;
        the loop mode maps them into the action). Returns ``(values, None)`` (a keyframe clip
        writes every channel at every time): values (N, C) in the order of :attr:`dofs`, or with
        ``full=True`` (N, n_dofs) in pose order, where only the columns of :attr:`dof_mask` are
        meaningful (the player copies them into the pose with one masked copy)."""
        tau = self.local_time(t)
        N = tau.shape[0]
        width = self.skeleton.n_dofs if full else self.n_channels
        if out is None:
            out = np.empty((N, width))
        T = self.length
        first = True
        for g in self.groups:
            tg = tau
            if g.delay or g.advance:
                tg = np.clip((tau - g.delay) * (T / (T - g.delay - g.advance)), 0.0, T)
            seg = np.searchsorted(g.start, tg, side="right") - 1
            u = (tg - g.t0[seg]) * g.inv_dt[seg]
            np.clip(u, 0.0, 1.0, out=u)
            W = interp.basis(u)  # (N, 5)
            table = g.table_full if full else g.table
            # a lone group fills ``out`` itself; several add up (each is zero outside its columns)
            dst = out if (full and first and len(self.groups) == 1) else None
            if N <= _SMALL_BATCH:
                G = (g.gather_full if full else g.gather)[seg].reshape(N, table.shape[2], interp.N_BASIS)
                vals = np.einsum("nk,nck->nc", W, G)
            else:
                vals = dst if dst is not None else np.empty((N, table.shape[2]))
                for s in range(g.start.size):
                    rows = np.flatnonzero(seg == s)
                    if rows.size:
                        vals[rows] = W[rows] @ table[s]
            if g.bez is not None:
                src = g.cols_full[g.bez_cols] if full else g.bez_cols
                bz = g.bez[seg]  # (N, 4, Cb)
                isb = ~np.isnan(bz[:, 0, :])
                if isb.any():
                    x1 = np.where(isb, bz[:, 0, :], 1.0 / 3.0)
                    x2 = np.where(isb, bz[:, 2, :], 2.0 / 3.0)
                    uu = np.broadcast_to(u[:, None], x1.shape)
                    c0 = g.table[seg, 0, :][:, g.bez_cols]
                    c1 = g.table[seg, 1, :][:, g.bez_cols]
                    bv = _bezier.value(uu, c0, c0 + c1, x1, bz[:, 1, :], x2, bz[:, 3, :])
                    vals[:, src] = np.where(isb, bv, vals[:, src])
            if full:
                if vals is not out:
                    if first:
                        out[:] = vals
                    else:
                        out += vals
            elif g.contiguous is not None:
                out[:, g.contiguous] = vals
            else:
                out[:, g.cols] = vals
            first = False
        return out, None

    def __repr__(self) -> str:
        return (f"<Clip '{self.action.name}' {self.n_channels} channels in {len(self.groups)} groups, "
                f"{self.length:g} s {self.loop}>")


def compile_keyframe(action: KeyframeAction, skeleton: Skeleton) -> Clip:
    """Compile ``action`` for ``skeleton`` (names are resolved once, here)."""
    return Clip(action, skeleton)
