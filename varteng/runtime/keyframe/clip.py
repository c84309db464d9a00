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

A clip is immutable (its arrays are read-only) and holds no reference to its action. A live edit
changes the :class:`~varteng.runtime.keyframe.KeyframeAction`; the player then compiles a new clip
with ``compile_keyframe(action, skeleton, reuse=old_clip)``, which recompiles only the channels
whose version changed (the others' compiled arrays are shared with the old clip), and swaps it in
at a tick boundary. ``Clip.channel_compiles`` counts the channel compilations along such a chain
of clips, which is how the tests see that an edit touched one channel only.

Each group's coefficients are stored once, in :attr:`Clip.packed` (:class:`Packed`, the flat
arrays the tick kernel reads); the numpy sampler reads the same memory through per-group views.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from ...errors import FileFormatError, UnknownNameError
from ...limits import MIN_INTERVAL
from .. import interp
from ..interp import bezier as _bezier
from ..looping import loop_time

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .model import KeyArrays, KeyframeAction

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


def _key_param(act: KeyframeAction, j: str, d: str, ka: KeyArrays, name: str) -> np.ndarray:
    """Setting ``name`` per key (K,): the key's own, else the DOF's, joint's or action's, else 0."""
    inherited = act.resolve(j, d, name) or 0.0
    own = ka.param(name)
    if own is None:
        return np.full(len(ka), float(inherited))
    return np.where(np.isnan(own), inherited, own)


def _first_set(*arrays: np.ndarray | None) -> np.ndarray:
    """Per element the first of ``arrays`` that is not NaN (None: all NaN; the last must be set)."""
    out = arrays[-1]
    assert out is not None
    for a in arrays[-2::-1]:
        if a is not None:
            out = np.where(np.isnan(a), out, a)
    return out


def compile_channel(act: KeyframeAction, j: str, d: str, skeleton: Skeleton,
                    length: float | None = None) -> ChannelCode:
    """Compile channel ``(j, d)`` of ``act`` (keys sorted by time) for ``skeleton``; ``length``:
    ``act.length`` when the caller has it already (it scans every channel: a whole action's
    compile reads it once, not once per channel).

    Reads the channel's :class:`~varteng.runtime.keyframe.model.KeyArrays` (an array-backed
    channel builds no Key object) and computes every segment of one interpolation type in one
    numpy call."""
    ka = act.channels[(j, d)].arrays()
    K = len(ka)
    t, v = ka.times, ka.values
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
    T = act.length if length is None else length
    periodic = act.loop != "once" and K > 2 and t[0] == 0.0 and t[-1] == T and v[0] == v[-1]
    inherited = interp.CODES[act.resolve(j, d, "interpolation") or "linear"]
    codes = ka.interpolation[:-1]
    types = np.where(codes < 0, inherited, codes)  # (K-1,) the type of each segment
    present = {interp.TYPES[c] for c in np.unique(types).tolist()}
    dt = np.diff(t)
    # a segment shorter than MIN_INTERVAL jumps (1/dt would overflow)
    np.divide(1.0, dt, out=inv_dt[1:K], where=dt >= MIN_INTERVAL)
    v0, v1 = v[:-1], v[1:]
    cr: Any = None
    if present & set(interp.TANGENT_TYPES):
        cr = interp.catmull_rom.tangents(t, v, periodic)
    for ty in present:
        i = np.flatnonzero(types == interp.CODES[ty])
        s = i + 1
        if ty == "step":
            coef[s] = interp.step.coefficients(v0[i], v1[i])
        elif ty == "linear":
            coef[s] = interp.linear.coefficients(v0[i], v1[i])
        elif ty == "ease-in_ease-out":
            coef[s] = interp.sine.coefficients(v0[i], v1[i])
        elif ty == "range_sine":
            lo = act.resolve(j, d, "min")
            hi = act.resolve(j, d, "max")
            coef[s] = interp.range_sine.coefficients(v0[i], v1[i], 0.0 if lo is None else lo,
                                                     1.0 if hi is None else hi)
        elif ty == "hermite":
            ins, outs = ka.param("in_slope"), ka.param("out_slope")
            m_out = _first_set(outs, ins, cr)  # leaving a key: its out slope, else its in slope
            m_in = _first_set(ins, outs, cr)
            coef[s] = interp.hermite.coefficients(v0[i], v1[i], m_out[i] * dt[i], m_in[i + 1] * dt[i])
        elif ty == "catmull-rom":
            coef[s] = interp.catmull_rom.coefficients(v0[i], v1[i], cr[i] * dt[i], cr[i + 1] * dt[i])
        elif ty == "tcb":
            ten, con, bia = (_key_param(act, j, d, ka, n) for n in ("tension", "continuity", "bias"))
            tcb_in, tcb_out = interp.tcb.tangents(t, v, ten, con, bia, periodic=periodic)
            coef[s] = interp.tcb.coefficients(v0[i], v1[i], tcb_out[i] * dt[i], tcb_in[i + 1] * dt[i])
        elif ty == "bezier":
            bez = np.full((S, 4), np.nan)
            nan = np.full(K, np.nan)
            odt = _first_set(ka.param("out_dt"), nan)[i]
            odv = _first_set(ka.param("out_dv"), nan)[i]
            idt = _first_set(ka.param("in_dt"), nan)[i + 1]
            idv = _first_set(ka.param("in_dv"), nan)[i + 1]
            h = dt[i]
            odt = np.where(np.isnan(odt), h / 3.0, odt)
            idt = np.where(np.isnan(idt), -h / 3.0, idt)
            bez[s] = np.stack([odt / h, v0[i] + np.nan_to_num(odv), 1.0 + idt / h, v1[i] + np.nan_to_num(idv)],
                              axis=1)
            coef[s] = interp.linear.coefficients(v0[i], v1[i])  # unused: the Bézier row replaces it
    a = act.resolve(j, d, "delay") or 0.0
    b = act.resolve(j, d, "advance") or 0.0
    return ChannelCode(skeleton.dof_index(j, d), _frozen(t), _frozen(start), _frozen(t0), _frozen(inv_dt),
                       _frozen(coef), None if bez is None else _frozen(bez), float(a), float(b))


@dataclass(frozen=True, eq=False)
class Packed:
    """A clip's groups as flat read-only arrays: the one stored layout of its coefficients (the
    numpy sampler's per-group arrays are views of these) and what the tick kernel reads.

    Group g owns segments ``soff[g]:soff[g + 1]`` of ``start``/``t0``/``inv_dt`` (s, s, 1/s; the
    first segment of a group starts at -inf), coefficients ``table[toff[g]:toff[g + 1]]`` laid
    out (S, 5, Cg) (the basis ``[1, u, u², u³, E(u)]`` of :func:`varteng.runtime.interp.basis`),
    pose columns ``cols[coff[g]:coff[g + 1]]`` (Cg,); ``delay`` (s), ``factor`` =
    T / (T - delay - advance) and ``timed`` (delay or advance set) per group. Bézier segments:
    ``bez[boff[g]:boff[g + 1]]`` laid out (S, 4, Cg) (inner control points ``x1, y1, x2, y2``,
    x in units of the segment; NaN rows: not Bézier), empty for a group without any;
    ``has_bezier`` is True when any group has some. The tick kernel
    (:mod:`varteng.runtime._tick_jit`) reads these arrays as they are."""

    soff: np.ndarray
    start: np.ndarray
    t0: np.ndarray
    inv_dt: np.ndarray
    toff: np.ndarray
    table: np.ndarray
    coff: np.ndarray
    cols: np.ndarray
    delay: np.ndarray
    factor: np.ndarray
    timed: np.ndarray
    boff: np.ndarray
    bez: np.ndarray
    has_bezier: bool

    @staticmethod
    def concatenate(parts: Sequence[Packed]) -> Packed:
        """The groups of every one of ``parts`` in a row, as one :class:`Packed` (offsets shifted
        into the concatenated arrays): what the tick kernel reads for several clips at once."""

        def cat(xs, dtype=np.float64) -> np.ndarray:
            return np.ascontiguousarray(np.concatenate(xs) if len(xs) else np.zeros(0), dtype=dtype)

        def shifted(offs, sizes) -> np.ndarray:  # per-part offsets (each from 0) over the whole
            out, base = [np.zeros(1, np.int64)], 0
            for o, n in zip(offs, sizes, strict=True):
                out.append(np.asarray(o[1:], np.int64) + base)
                base += n
            return np.concatenate(out)

        ps = list(parts)
        return Packed(shifted([p.soff for p in ps], [p.start.size for p in ps]), cat([p.start for p in ps]),
                      cat([p.t0 for p in ps]), cat([p.inv_dt for p in ps]),
                      shifted([p.toff for p in ps], [p.table.size for p in ps]), cat([p.table for p in ps]),
                      shifted([p.coff for p in ps], [p.cols.size for p in ps]), cat([p.cols for p in ps], np.int64),
                      cat([p.delay for p in ps]), cat([p.factor for p in ps]), cat([p.timed for p in ps], np.bool_),
                      shifted([p.boff for p in ps], [p.bez.size for p in ps]), cat([p.bez for p in ps]),
                      any(p.has_bezier for p in ps))


@dataclass(frozen=True, eq=False)
class Group:
    """Views of :class:`Packed` for one group of channels sharing key times and time control:
    ``cols`` (Cg,) columns of the clip's output, ``dofs`` (Cg,) their pose indices, ``start``/
    ``t0``/``inv_dt`` (S,), ``table`` (S, 5, Cg), ``bez`` (S, 4, Cg) or None, ``bez_cols``
    (Cb,) positions inside the group of the channels with Bézier segments, ``contiguous`` the
    slice of output columns when they are contiguous."""

    cols: np.ndarray
    dofs: np.ndarray
    start: np.ndarray
    t0: np.ndarray
    inv_dt: np.ndarray
    table: np.ndarray
    delay: float
    advance: float
    bez_cols: np.ndarray
    bez: np.ndarray | None
    contiguous: slice | None


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


def _pack(codes: list[ChannelCode], T: float) -> tuple[Packed, list[Group]]:
    """Group ``codes`` (sorted by pose index) and lay their arrays out once."""
    by_key: dict[tuple, list[int]] = {}
    for col, c in enumerate(codes):
        by_key.setdefault((c.times.tobytes(), c.delay, c.advance), []).append(col)
    starts: list[np.ndarray] = []
    t0s: list[np.ndarray] = []
    invs: list[np.ndarray] = []
    tables: list[np.ndarray] = []
    colss: list[np.ndarray] = []
    bezs: list[np.ndarray | None] = []
    delays, advances = [], []
    for cols in by_key.values():
        cs = [codes[i] for i in cols]
        starts.append(cs[0].start)
        t0s.append(cs[0].t0)
        invs.append(cs[0].inv_dt)
        tables.append(np.stack([c.coef for c in cs], axis=2))  # (S, 5, Cg)
        colss.append(np.array(cols, dtype=np.int64))
        if any(c.bez is not None for c in cs):
            S = cs[0].start.size
            bezs.append(np.stack([c.bez if c.bez is not None else np.full((S, 4), np.nan) for c in cs], axis=2))
        else:
            bezs.append(None)
        delays.append(cs[0].delay)
        advances.append(cs[0].advance)

    def offs(sizes) -> np.ndarray:
        return np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)]).astype(np.int64)

    def cat(xs, dtype=np.float64) -> np.ndarray:
        return _frozen(np.concatenate([np.ravel(x) for x in xs]).astype(dtype) if xs else np.zeros(0, dtype))

    dof_of = np.array([c.dof for c in codes], dtype=np.int64)
    timed = np.array([bool(d or a) for d, a in zip(delays, advances, strict=True)], dtype=np.bool_)
    factor = np.array([T / (T - d - a) if t else 1.0 for d, a, t in zip(delays, advances, timed, strict=True)])
    bez_present = [b for b in bezs if b is not None]
    pk = Packed(offs([x.size for x in starts]), cat(starts), cat(t0s), cat(invs), offs([x.size for x in tables]),
                cat(tables), offs([x.size for x in colss]), cat([dof_of[c] for c in colss], np.int64),
                _frozen(np.array(delays, dtype=np.float64)), _frozen(factor), _frozen(timed),
                offs([0 if b is None else b.size for b in bezs]), cat(bez_present), bool(bez_present))
    groups = []
    for g, gcols in enumerate(colss):
        S = starts[g].size
        Cg = gcols.size
        table = pk.table[pk.toff[g]:pk.toff[g + 1]].reshape(S, interp.N_BASIS, Cg)
        bez = None if bezs[g] is None else pk.bez[pk.boff[g]:pk.boff[g + 1]].reshape(S, 4, Cg)
        bcols = (np.flatnonzero(~np.all(np.isnan(bez[:, 0, :]), axis=0)).astype(np.int64) if bez is not None
                 else np.zeros(0, np.int64))
        contiguous = (slice(int(gcols[0]), int(gcols[-1]) + 1)
                      if np.array_equal(gcols, np.arange(gcols[0], gcols[-1] + 1)) else None)
        ss = pk.soff[g]
        groups.append(Group(gcols, pk.cols[pk.coff[g]:pk.coff[g + 1]], pk.start[ss:ss + S],
                            pk.t0[ss:ss + S], pk.inv_dt[ss:ss + S], table, delays[g], advances[g],
                            bcols, bez, contiguous))
    return pk, groups


class Clip:
    """The compiled, immutable form of a :class:`~varteng.runtime.keyframe.KeyframeAction` for one
    skeleton (see the module doc; build it with :func:`compile_keyframe`).

    ``name``; ``dofs`` (C,) the pose indices written, in output column order; ``dof_mask``
    (n_dofs,) those columns; ``length`` (s); ``loop`` mode; ``speed`` (the action's);
    ``markers`` ((name, time s), ...); ``packed`` the kernel's arrays; ``groups`` views of them;
    ``reference`` (C,) the values at time 0 (an additive layer adds ``value - reference``);
    ``source`` and ``version``: which action, at which edit version, it was compiled from (the
    action's ``uid`` and ``version``). :meth:`sample` evaluates all channels for a batch of
    action times.
    """

    stateful = False
    skeleton: Skeleton
    name: str
    source: int
    version: int
    length: float
    loop: str
    speed: float
    markers: tuple[tuple[str, float], ...]
    codes: Mapping[tuple[str, str], ChannelCode]
    versions: Mapping[tuple[str, str], int]
    channel_compiles: int
    dofs: np.ndarray
    dof_mask: np.ndarray
    n_channels: int
    packed: Packed
    groups: list[Group]
    reference: np.ndarray

    def __init__(self, *, skeleton: Skeleton, name: str, source: int, version: int, length: float, loop: str,
                 speed: float, markers: tuple[tuple[str, float], ...], codes: Mapping[tuple[str, str], ChannelCode],
                 versions: Mapping[tuple[str, str], int], channel_compiles: int):
        s = self.__dict__
        s["skeleton"] = skeleton
        s["name"] = name
        s["source"] = source
        s["version"] = version
        s["length"] = float(length)
        s["loop"] = loop
        s["speed"] = float(speed)
        s["markers"] = markers
        s["codes"] = MappingProxyType(dict(codes))
        s["versions"] = MappingProxyType(dict(versions))
        s["channel_compiles"] = channel_compiles
        ordered = sorted(codes.values(), key=lambda c: c.dof)
        dofs = _frozen(np.array([c.dof for c in ordered], dtype=np.int64))
        mask = np.zeros(skeleton.n_dofs, dtype=bool)
        mask[dofs] = True
        s["dofs"] = dofs
        s["dof_mask"] = _frozen(mask)
        s["n_channels"] = len(ordered)
        s["packed"], s["groups"] = _pack(ordered, self.length)
        ref = self.sample(np.zeros(1))[0][0] if ordered else np.zeros(0)
        s["reference"] = _frozen(ref)

    def __setattr__(self, name: str, value) -> None:
        raise AttributeError(f"a Clip is immutable (compile a new one instead of setting '{name}')")

    def __delattr__(self, name: str) -> None:
        raise AttributeError("a Clip is immutable")

    # -- sampling ---------------------------------------------------------------------------------
    def start(self, bodies: int, rng: np.random.Generator | None = None, at: float = 0.0):
        """Per-body playback state (none for keyframe clips)."""
        return None

    def local_time(self, t: np.ndarray) -> np.ndarray:
        """Time inside the action for action times ``t`` (loop mode applied)."""
        return loop_time(t, self.length, self.loop)

    def sample(self, t: np.ndarray, out: np.ndarray | None = None, state=None, base=None):
        """Values of every channel at action times ``t`` (N,) (seconds since the action started;
        the loop mode maps them into the action). Returns ``(values, None)`` (a keyframe clip
        writes every channel at every time): values (N, C) in the order of :attr:`dofs`."""
        tau = self.local_time(t)
        N = tau.shape[0]
        if out is None:
            out = np.empty((int(N), self.n_channels))
        T = self.length
        for g in self.groups:
            tg = tau
            if g.delay or g.advance:
                tg = np.clip((tau - g.delay) * (T / (T - g.delay - g.advance)), 0.0, T)
            seg = np.searchsorted(g.start, tg, side="right") - 1
            u = (tg - g.t0[seg]) * g.inv_dt[seg]
            np.clip(u, 0.0, 1.0, out=u)
            W = interp.basis(u)  # (N, 5)
            table = g.table
            if N <= _SMALL_BATCH:
                vals = np.einsum("nk,nkc->nc", W, table[seg])
            else:
                vals = np.empty((N, table.shape[2]))
                for s in range(g.start.size):
                    rows = np.flatnonzero(seg == s)
                    if rows.size:
                        vals[rows] = W[rows] @ table[s]
            if g.bez is not None:
                bz = g.bez[seg][:, :, g.bez_cols]  # (N, 4, Cb)
                isb = ~np.isnan(bz[:, 0, :])
                if isb.any():
                    x1 = np.where(isb, bz[:, 0, :], 1.0 / 3.0)
                    x2 = np.where(isb, bz[:, 2, :], 2.0 / 3.0)
                    uu = np.broadcast_to(u[:, None], x1.shape)
                    c0 = table[seg, 0, :][:, g.bez_cols]
                    c1 = table[seg, 1, :][:, g.bez_cols]
                    bv = _bezier.value(uu, c0, c0 + c1, x1, bz[:, 1, :], x2, bz[:, 3, :])
                    vals[:, g.bez_cols] = np.where(isb, bv, vals[:, g.bez_cols])
            if g.contiguous is not None:
                out[:, g.contiguous] = vals
            else:
                out[:, g.cols] = vals
        return out, None

    def __repr__(self) -> str:
        return (f"<Clip '{self.name}' {self.n_channels} channels in {len(self.groups)} groups, "
                f"{self.length:g} s {self.loop}>")


def compile_keyframe(action: KeyframeAction, skeleton: Skeleton, reuse: Clip | None = None) -> Clip:
    """Compile ``action`` for ``skeleton`` (names are resolved once, here) into a new :class:`Clip`.

    ``reuse``: a clip compiled earlier from the same action (same ``uid``, or the action a
    :meth:`~varteng.runtime.keyframe.model.KeyframeAction.trial_copy` was made from) for the same
    skeleton; its channels whose version has not changed since are shared, not compiled again."""
    ok = (reuse is not None and reuse.source in (action.uid, action.based_on)
          and reuse.skeleton is skeleton)
    old_codes: Mapping[tuple[str, str], ChannelCode] = reuse.codes if ok and reuse is not None else {}
    old_versions: Mapping[tuple[str, str], int] = reuse.versions if ok and reuse is not None else {}
    compiles = reuse.channel_compiles if reuse is not None else 0
    codes: dict[tuple[str, str], ChannelCode] = {}
    versions: dict[tuple[str, str], int] = {}
    length = float(action.length)
    for k, ch in action.channels.items():
        if not ch.n_keys:
            continue
        ver = action.channel_version(k)
        code = old_codes.get(k)
        if code is None or old_versions.get(k) != ver:
            try:
                code = compile_channel(action, k[0], k[1], skeleton, length)
            except UnknownNameError as e:
                # an action loaded without a scene meets its skeleton here: keep file and line
                line = ch.first_line
                where = os.fspath(action.path) if action.path else None
                raise FileFormatError(e.message, where, line) from None
            compiles += 1
        codes[k] = code
        versions[k] = ver
    return Clip(skeleton=skeleton, name=action.name, source=action.uid, version=action.version,
                length=length, loop=action.loop, speed=float(action.speed),
                markers=tuple((m.name, float(m.time)) for m in action.markers), codes=codes, versions=versions,
                channel_compiles=compiles)
