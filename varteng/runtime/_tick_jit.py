"""The numba pass of a crowd tick: every playing keyframe action sampled and blended into the
player's state, animated pose and pose arrays in one pass over the bodies, chunk by chunk, with
the FK of each chunk right after it (:meth:`varteng.runtime.player.Player._blend`).

It serves every blend the player's numpy path does (``tests/test_tick_jit.py`` checks them in
lockstep): any number of *override* actions in priority order, each taking ``weight × fade ×
mask`` of what is left of each DOF (V-ART's rule, see :mod:`varteng.runtime.player`), the pose
state updated where they covered a DOF completely, then *additive* actions adding
``weight × mask × (value − value at the start)``, positions clamped to [0, 1]; bodies whose
action time is still negative (a positive offset) left out of that action; every interpolation
including Bézier segments; delay and advance; the three loop modes. Joint-mover clips (per-body
state and noise) are not keyframe clips: a tick with one of them takes the numpy path.

Data: :func:`pack` turns a clip into flat arrays once (:class:`Pack`); :class:`Mix` concatenates
the packs of a tick's actions in blend order (override by priority, then additive), cached while
the set of clips stays the same; per tick the caller gives per action its action time ``base``
(s, body 0's time plus its offset), a row of ``offsets`` (s, per body; -1: none), and its column
weights ``wcol`` (A, n_dofs): for an override action ``min(weight × fade × mask, 1)``, for an
additive one ``weight × fade × mask``, zero outside the clip's columns (:func:`column_weights`).

The kernel, per block of :data:`NB` bodies: for every action the block's times inside the
action (loop mode, then each group's time control), each group's segment by a branch-free
binary search and its basis ``[1, u, u², u³, E(u)]``, all vectorised across the block; then
per body, per action, the channel values of the whole pose row (one contiguous loop when the
clip is a single group: its coefficients are spread to every pose column, zero elsewhere),
blended into that body's row of ``acc``/``rem`` (what the override actions took, what is left),
the state, animated pose and pose written once. Bodies are independent: a large crowd is cut
into chunks run on the FK threads (:func:`varteng.scene.fk.run_chunked`) without the GIL.

``VARTENG_NO_JIT=1`` (or numba missing) turns this path off with the FK kernel
(:func:`varteng.scene.fk.jit_enabled` decides for both).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numba
import numpy as np

from ..jitnote import install as _note_compiles
from ..scene._jit_helpers import ease, exact, loop_time, segment, unit_clip

_note_compiles()  # the first compile in a fresh install says so on stderr

# the kernel lets LLVM fuse multiply-adds (as the FK kernel does); fmod and the Bézier solve are
# calls compiled without it
_jit_fma = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})
# the kernel's parts, inlined into it (a call with array arguments costs reference counting per
# array per call: far more than a body's work)
_part = numba.njit(inline="always", cache=True, nogil=True, boundscheck=False)

#: loop modes as the kernel numbers them
LOOP_CODES = {"once": 0, "repeat": 1, "ping-pong": 2}
#: layers as the kernel numbers them
LAYER_CODES = {"override": 0, "additive": 1}

#: bodies per block: the block's times, segments and bases stay in L1
NB = 64


@dataclass(eq=False)
class Pack:
    """A keyframe clip's groups as flat arrays for the kernel. Group g owns segments
    ``soff[g]:soff[g + 1]`` of ``start``/``t0``/``inv_dt`` (s, s, 1/s), coefficients
    ``table[toff[g]:toff[g + 1]]`` laid out (S, 5, Cg), pose columns ``cols[coff[g]:coff[g + 1]]``;
    ``delay`` (s), ``factor`` = T / (T - delay - advance) and ``timed`` (delay or advance set).
    Bézier channels of group g: their positions in the group ``bcol[boff[g]:boff[g + 1]]`` and
    their inner control points ``bez[zoff[g]:zoff[g + 1]]`` laid out (S, 4, Cb) (x1, y1, x2, y2;
    a NaN x1: that segment is not Bézier). A clip of one group also has ``wide``, its
    coefficients spread to every pose column (S, 5, D), zero outside the clip's (empty for
    several groups). ``mask`` (D,) the clip's columns, ``reference`` (D,) its values at time 0
    (an additive layer's reference) in pose order, ``length`` (s), ``loop`` a :data:`LOOP_CODES`
    code."""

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
    bcol: np.ndarray
    zoff: np.ndarray
    bez: np.ndarray
    wide: np.ndarray
    mask: np.ndarray
    reference: np.ndarray
    length: float
    loop: int


def _offsets(sizes) -> np.ndarray:
    return np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)]).astype(np.int64)


def _cat(xs, dtype=np.float64) -> np.ndarray:
    return np.ascontiguousarray(np.concatenate(xs) if len(xs) else np.zeros(0), dtype=dtype)


def pack(clip, n_dofs: int) -> Pack | None:
    """The kernel's arrays for ``clip`` (a skeleton of ``n_dofs`` DOFs), or None when it is not a
    keyframe clip (no ``packed`` arrays: a joint-mover clip, with per-body state). Built from the
    clip's :class:`~varteng.runtime.keyframe.clip.Packed` layout, adding the one-group clip's
    coefficients spread to every pose column and the Bézier channels' positions."""
    pk = getattr(clip, "packed", None)
    if pk is None or clip.stateful:
        return None
    D = int(n_dofs)
    G = pk.delay.size
    Cg = np.diff(pk.coff)
    # Packed keeps a group's Bézier points (S, 4, Cg) for all its channels (NaN rows: not
    # Bézier): every channel of such a group is a Bézier candidate
    has_bz = np.diff(pk.boff) > 0
    bsizes = np.where(has_bz, Cg, 0)
    bcol = [np.arange(int(c), dtype=np.int64) for c, h in zip(Cg, has_bz, strict=True) if h]
    wide = np.zeros(0)
    if G == 1:
        S = int(pk.soff[1] - pk.soff[0])
        table = np.asarray(pk.table).reshape(S, 5, int(Cg[0]))
        w = np.zeros((S, 5, D))
        w[:, :, pk.cols] = table
        wide = np.ascontiguousarray(w.ravel())
    mask = np.zeros(D, dtype=np.bool_)
    mask[pk.cols] = True
    reference = np.zeros(D)
    reference[clip.dofs] = clip.reference
    return Pack(np.asarray(pk.soff, np.int64), np.asarray(pk.start, np.float64), np.asarray(pk.t0, np.float64),
                np.asarray(pk.inv_dt, np.float64), np.asarray(pk.toff, np.int64), np.asarray(pk.table, np.float64),
                np.asarray(pk.coff, np.int64), np.asarray(pk.cols, np.int64), np.asarray(pk.delay, np.float64),
                np.asarray(pk.factor, np.float64), np.asarray(pk.timed, np.bool_), _offsets(bsizes),
                _cat(bcol, np.int64), np.asarray(pk.boff, np.int64), np.asarray(pk.bez, np.float64).ravel(),
                wide, mask, reference, float(clip.length), LOOP_CODES[clip.loop])


@dataclass(eq=False)
class Mix:
    """The packs of one tick's actions concatenated, in blend order: ``A`` actions, ``n_over`` of
    them override actions first (priority order), then additive ones. Per action ``a``: its
    groups ``gofs[a]:gofs[a + 1]``, its wide table at ``wofs[a]`` of ``wide`` (-1: none),
    ``length``, ``mode``, ``reference`` (A, D). Per group (all actions' groups in a row): the
    :class:`Pack` offsets, shifted into the concatenated arrays."""

    packs: tuple
    n_over: int
    gofs: np.ndarray
    wofs: np.ndarray
    length: np.ndarray
    mode: np.ndarray
    reference: np.ndarray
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
    bcol: np.ndarray
    zoff: np.ndarray
    bez: np.ndarray
    wide: np.ndarray


def _shifted(offs: list[np.ndarray], sizes: list[int]) -> np.ndarray:
    """Concatenate per-pack offset arrays (each starting at 0) into one over the concatenation."""
    out = [np.zeros(1, np.int64)]
    base = 0
    for o, n in zip(offs, sizes, strict=True):
        out.append(o[1:] + base)
        base += n
    return np.concatenate(out)


def mix(packs: tuple, n_over: int, D: int) -> Mix:
    """The :class:`Mix` of ``packs`` (override actions' first, ``n_over`` of them) for a skeleton
    of ``D`` DOFs."""
    G = [p.delay.size for p in packs]
    wofs = []
    w = 0
    for p in packs:
        wofs.append(w if p.wide.size else -1)
        w += p.wide.size
    return Mix(packs, n_over, _offsets(G), np.array(wofs, dtype=np.int64),
               np.array([p.length for p in packs], dtype=np.float64),
               np.array([p.loop for p in packs], dtype=np.int64),
               np.ascontiguousarray(np.stack([p.reference for p in packs]) if packs else np.zeros((0, D))),
               _shifted([p.soff for p in packs], [p.start.size for p in packs]),
               _cat([p.start for p in packs]), _cat([p.t0 for p in packs]), _cat([p.inv_dt for p in packs]),
               _shifted([p.toff for p in packs], [p.table.size for p in packs]), _cat([p.table for p in packs]),
               _shifted([p.coff for p in packs], [p.cols.size for p in packs]), _cat([p.cols for p in packs], np.int64),
               _cat([p.delay for p in packs]), _cat([p.factor for p in packs]),
               _cat([p.timed for p in packs], np.bool_),
               _shifted([p.boff for p in packs], [p.bcol.size for p in packs]), _cat([p.bcol for p in packs], np.int64),
               _shifted([p.zoff for p in packs], [p.bez.size for p in packs]), _cat([p.bez for p in packs]),
               _cat([p.wide for p in packs]))


def column_weights(pk: Pack, weight: float, mask: np.ndarray | None, additive: bool,
                   out: np.ndarray) -> None:
    """One action's row of ``wcol`` (D,) into ``out``: ``weight`` (× envelope) times the
    per-DOF ``mask`` (or 1), capped at 1 for an override action, zero outside the clip's columns."""
    if mask is None:
        v = weight if additive else min(weight, 1.0)
        out[:] = 0.0
        out[pk.mask] = v
    else:
        np.multiply(mask, weight, out=out)
        if not additive:
            np.minimum(out, 1.0, out=out)
        out[~pk.mask] = 0.0


def blend(mx: Mix, base: np.ndarray, off_row: np.ndarray, offsets: np.ndarray, wcol: np.ndarray,
          state: np.ndarray, anim: np.ndarray, pose: np.ndarray, b0: int, b1: int) -> None:
    """Bodies ``b0:b1``: sample every action of ``mx`` at its time ``base[a] - offsets[off_row[a], b]``
    (``base[a]`` for every body when ``off_row[a]`` is -1; (A,) float64, (R, B) float64, (A,)
    int64), blend them with the column weights ``wcol`` (A, D) float64 into ``state`` (B, D)
    float64 (the pose state), ``anim`` (B, D) float64 (the animated pose) and ``pose`` (B, D)
    (float32 or float64). Runs without the GIL."""
    _blend(mx.n_over, mx.gofs, mx.wofs, mx.length, mx.mode, mx.reference, mx.soff, mx.start, mx.t0, mx.inv_dt,
           mx.toff, mx.table, mx.coff, mx.cols, mx.delay, mx.factor, mx.timed, mx.boff, mx.bcol, mx.zoff, mx.bez,
           mx.wide, base, off_row, offsets, wcol, state, anim, pose, b0, b1)


@exact
def _cubic(p0, p1, p2, p3, s):
    r = 1.0 - s
    return r * r * r * p0 + 3.0 * r * r * s * p1 + 3.0 * r * s * s * p2 + s * s * s * p3


@exact
def bezier_value(u, v0, v1, x1, y1, x2, y2):
    """:func:`varteng.runtime.interp.bezier.value` for one segment parameter ``u`` (the same
    Newton steps, bisection and stopping rule, in the same order of operations)."""
    x1 = 0.0 if x1 < 0.0 else (1.0 if x1 > 1.0 else x1)
    x2 = 0.0 if x2 < 0.0 else (1.0 if x2 > 1.0 else x2)
    lo = 0.0
    hi = 1.0
    s = u
    for _ in range(12):
        x = _cubic(0.0, x1, x2, 1.0, s) - u
        lo = s if x < 0 else lo
        hi = s if x > 0 else hi
        dx = 3.0 * ((1 - s) ** 2 * x1 + 2 * (1 - s) * s * (x2 - x1) + s * s * (1.0 - x2))
        sn = s - x / dx if dx != 0.0 else (np.inf if x != 0.0 else np.nan)
        bad = not np.isfinite(sn) or sn <= lo or sn >= hi
        s = 0.5 * (lo + hi) if bad else sn
    for _ in range(30):
        x = _cubic(0.0, x1, x2, 1.0, s) - u
        lo = s if x < 0 else lo
        hi = s if x > 0 else hi
        if abs(x) < 1e-13:
            break
        s = 0.5 * (lo + hi)
    return _cubic(v0, y1, y2, v1, s)


@_part
def _values_wide(w0, g, i, wide, SEG, UU, EE, val, D):
    """A one-group clip: every pose column in one contiguous loop (zero coefficients outside)."""
    u = UU[g, i]
    u2 = u * u
    u3 = u2 * u
    e = EE[g, i]
    k0 = w0 + SEG[g, i] * 5 * D
    # slices first: an index computed in the loop would be checked for wrap-around per element
    # (and the loop would not vectorise); a range index is known non-negative
    w_0 = wide[k0:k0 + D]
    w_1 = wide[k0 + D:k0 + 2 * D]
    w_2 = wide[k0 + 2 * D:k0 + 3 * D]
    w_3 = wide[k0 + 3 * D:k0 + 4 * D]
    w_4 = wide[k0 + 4 * D:k0 + 5 * D]
    for d in range(D):
        val[d] = w_0[d] + u * w_1[d] + u2 * w_2[d] + u3 * w_3[d] + e * w_4[d]


@_part
def _values_group(g, i, toff, table, coff, cols, SEG, UU, EE, val):
    """Group ``g``'s channels, scattered to their pose columns."""
    cb = coff[g]
    Cg = coff[g + 1] - cb
    u = UU[g, i]
    u2 = u * u
    u3 = u2 * u
    e = EE[g, i]
    k0 = toff[g] + SEG[g, i] * 5 * Cg
    t_0 = table[k0:k0 + Cg]
    t_1 = table[k0 + Cg:k0 + 2 * Cg]
    t_2 = table[k0 + 2 * Cg:k0 + 3 * Cg]
    t_3 = table[k0 + 3 * Cg:k0 + 4 * Cg]
    t_4 = table[k0 + 4 * Cg:k0 + 5 * Cg]
    cc = cols[cb:cb + Cg]
    for c in range(Cg):
        val[cc[c]] = t_0[c] + u * t_1[c] + u2 * t_2[c] + u3 * t_3[c] + e * t_4[c]


@_part
def _values_bezier(g0, g1, i, toff, table, coff, cols, boff, bcol, zoff, bez, SEG, UU, val):
    """The Bézier segments of groups ``g0:g1`` replace their channels' values."""
    for g in range(g0, g1):
        nb = boff[g + 1] - boff[g]
        if nb == 0:
            continue
        cb = coff[g]
        Cg = coff[g + 1] - cb
        seg = SEG[g, i]
        u = UU[g, i]
        z0 = zoff[g] + seg * 4 * nb
        for j in range(nb):
            x1 = bez[z0 + j]
            if x1 != x1:  # NaN: this segment of the channel is not Bézier
                continue
            c = bcol[boff[g] + j]
            k = toff[g] + seg * 5 * Cg + c
            c0 = table[k]
            val[cols[cb + c]] = bezier_value(u, c0, c0 + table[k + Cg], x1, bez[z0 + nb + j],
                                             bez[z0 + 2 * nb + j], bez[z0 + 3 * nb + j])


@_part
def _times(a, c0, n, gofs, length, mode, soff, start, t0, inv_dt, delay, factor, timed, base, off_row,
           offsets, tau, LIVE, SEG, UU, EE):
    """The block's times inside action ``a``, its groups' segments and bases (SEG, UU, EE rows)."""
    T = length[a]
    md = mode[a]
    r = off_row[a]
    b = base[a]
    for i in range(n):
        L = b - offsets[r, c0 + i] if r >= 0 else b
        LIVE[a, i] = L >= 0.0 or r < 0
        tau[i] = loop_time(L, T, md)
    for g in range(gofs[a], gofs[a + 1]):
        s0 = soff[g]
        S = soff[g + 1] - s0
        dl = delay[g]
        fc = factor[g]
        tm = timed[g]
        for i in range(n):
            tg = tau[i]
            if tm:  # np.clip((tau - delay) * factor, 0, T)
                tg = (tg - dl) * fc
                tg = 0.0 if tg < 0.0 else tg
                tg = T if tg > T else tg
            lo = segment(start, s0, S, tg)
            SEG[g, i] = lo - s0
            UU[g, i] = unit_clip((tg - t0[lo]) * inv_dt[lo])
        for i in range(n):
            EE[g, i] = ease(UU[g, i])


@_part
def _take_first(acc, rem, wb, val, m):
    """The first override action: ``acc = w v``, ``rem = 1 − w`` (w = 0 outside its columns)."""
    for k in range(m):
        w = wb[k]
        acc[k] = w * val[k] if w > 0.0 else 0.0
        rem[k] = 1.0 - w


@_part
def _take_next(acc, rem, wb, val, m):
    """A later override action takes ``min(w, what is left)``."""
    for k in range(m):
        w = wb[k]
        r = rem[k]
        take = w if w < r else r
        acc[k] = acc[k] + take * val[k] if w > 0.0 else acc[k]
        rem[k] = r - take if w > 0.0 else r


@_part
def _add(ab, val, rb, wb, m):
    """An additive action: ``anim += w (v − reference)`` where its weight is not zero."""
    for k in range(m):
        w = wb[k]
        ab[k] = ab[k] + (val[k] - rb[k]) * w if w != 0.0 else ab[k]


@_jit_fma
def _blend(n_over, gofs, wofs, length, mode, reference, soff, start, t0, inv_dt, toff, table, coff, cols, delay,  # noqa: C901
           factor, timed, boff, bcol, zoff, bez, wide, base, off_row, offsets, wcol, state, anim, pose, b0, b1):
    A = gofs.shape[0] - 1
    G = gofs[A]
    D = state.shape[1]
    tau = np.empty(NB)
    LIVE = np.empty((max(A, 1), NB), np.bool_)
    SEG = np.empty((max(G, 1), NB), np.int64)
    UU = np.empty((max(G, 1), NB))
    EE = np.empty((max(G, 1), NB))
    # the block's rows (NB · D, body-major): values of one action, what the override actions took
    # and what is left; every blend loop runs over a whole block (one long loop, not one per body)
    VAL = np.zeros(NB * D)
    ACC = np.empty(NB * D)
    REM = np.empty(NB * D)
    # per action its column weights (and an additive one's reference) repeated for every body
    WB = np.empty((max(A, 1), NB * D))
    RB = np.empty((max(A - n_over, 1), NB * D))
    ZERO = np.zeros(NB * D)
    for a in range(A):
        for i in range(NB):
            for d in range(D):
                WB[a, i * D + d] = wcol[a, d]
                if a >= n_over:
                    RB[a - n_over, i * D + d] = reference[a, d]
    for c0 in range(b0, b1, NB):
        n = min(NB, b1 - c0)
        m = n * D
        for a in range(A):
            _times(a, c0, n, gofs, length, mode, soff, start, t0, inv_dt, delay, factor, timed, base, off_row,
                   offsets, tau, LIVE, SEG, UU, EE)
        sb = state[c0:c0 + n].ravel()
        ab = anim[c0:c0 + n].ravel()
        pb = pose[c0:c0 + n].ravel()
        for a in range(A + 1):
            if a == n_over:
                # what is left of a DOF comes from the state; the state keeps a DOF's new value
                # where the override actions covered it completely
                if n_over:
                    for k in range(m):
                        s = sb[k]
                        r = REM[k]
                        x = unit_clip(ACC[k] + r * s)
                        sb[k] = x if r <= 0.0 else s
                        ab[k] = x
                else:
                    for k in range(m):
                        ab[k] = sb[k]
            if a == A:
                break
            # the action's values for every body of the block (the parts are called here, not
            # through a function that calls them: nested inlining kept reference counting of
            # the rows in the loop)
            allive = True
            w0 = wofs[a]
            g0 = gofs[a]
            g1 = gofs[a + 1]
            bz = boff[g1] > boff[g0]
            for i in range(n):
                vrow = VAL[i * D:(i + 1) * D]
                if w0 >= 0:
                    _values_wide(w0, g0, i, wide, SEG, UU, EE, vrow, D)
                else:
                    for g in range(g0, g1):
                        _values_group(g, i, toff, table, coff, cols, SEG, UU, EE, vrow)
                if bz:
                    _values_bezier(g0, g1, i, toff, table, coff, cols, boff, bcol, zoff, bez, SEG, UU, vrow)
                allive = allive and LIVE[a, i]
            if a < n_over:
                # override actions, in priority order: each takes its weight of what is left
                if allive:
                    if a == 0:
                        _take_first(ACC, REM, WB[a], VAL, m)
                    else:
                        _take_next(ACC, REM, WB[a], VAL, m)
                else:  # bodies that have not started take nothing
                    for i in range(n):
                        wb = WB[a, i * D:(i + 1) * D] if LIVE[a, i] else ZERO[:D]
                        ar = ACC[i * D:(i + 1) * D]
                        rr = REM[i * D:(i + 1) * D]
                        if a == 0:
                            _take_first(ar, rr, wb, VAL[i * D:(i + 1) * D], D)
                        else:
                            _take_next(ar, rr, wb, VAL[i * D:(i + 1) * D], D)
            else:
                # additive actions: weight × mask × (value − value at the start)
                rb = RB[a - n_over]
                if allive:
                    _add(ab, VAL, rb, WB[a], m)
                else:
                    for i in range(n):
                        if LIVE[a, i]:
                            _add(ab[i * D:(i + 1) * D], VAL[i * D:(i + 1) * D], rb[i * D:(i + 1) * D],
                                 WB[a, i * D:(i + 1) * D], D)
        if A > n_over:
            for k in range(m):
                x = unit_clip(ab[k])
                ab[k] = x
                pb[k] = x
        else:
            for k in range(m):
                pb[k] = ab[k]


class Batch:
    """A player's tick through the kernel: orders its actions (override by priority, then the
    order of starts; additive after them in the order of starts), keeps the :class:`Mix` and the
    stacked offsets while the clips and offsets stay the same, and runs :func:`blend` chunk by
    chunk on the FK threads, each chunk's FK right after it when ``fk_chunk`` is given."""

    def __init__(self, n_dofs: int):
        self.D = n_dofs
        self._packs: dict[int, tuple] = {}  # id(clip) -> (clip, its Pack): clips are immutable
        self._mix: Mix | None = None
        self._offs: tuple = ()
        self._offsets = np.zeros((1, 1))

    def _mix_for(self, packs: tuple, n_over: int) -> Mix:
        mx = self._mix
        if mx is None or mx.n_over != n_over or len(mx.packs) != len(packs) or any(
                a is not b for a, b in zip(mx.packs, packs, strict=True)):
            mx = self._mix = mix(packs, n_over, self.D)
        return mx

    def _rows(self, offs: list) -> np.ndarray:
        if len(offs) != len(self._offs) or any(a is not b for a, b in zip(offs, self._offs, strict=True)):
            self._offs = tuple(offs)
            self._offsets = np.ascontiguousarray(np.stack(offs)) if offs else np.zeros((1, 1))
        return self._offsets

    def pack(self, clip) -> Pack | None:
        """:func:`pack` of ``clip``, kept while the clip plays (a few dozen clips at most)."""
        got = self._packs.get(id(clip))
        if got is not None and got[0] is clip:
            return got[1]
        if len(self._packs) > 64:
            self._packs.clear()
        pk = pack(clip, self.D)
        self._packs[id(clip)] = (clip, pk)
        return pk

    def run(self, tracks: list, state: np.ndarray, anim: np.ndarray, pose: np.ndarray,
            fk_chunk=None) -> float | None:
        """Blend ``tracks`` (:class:`varteng.runtime.stages.Track`, keyframe clips) into
        ``state``/``anim``/``pose`` (B, D) for every body; with ``fk_chunk(b0, b1)``
        (:func:`varteng.scene.fk.jit_chunk`) each chunk's FK runs after it, and the share of the
        threads' time spent blending is returned (else None)."""
        from ..scene import fk as _fk

        live = [t for t in tracks if t.weight > 0.0]
        over = sorted((t for t in live if t.layer != "additive"), key=lambda t: (-t.priority, t.order))
        order = over + [t for t in live if t.layer == "additive"]
        A = len(order)
        packs: list[Pack] = [self.pack(t.clip) for t in order]  # type: ignore[misc]  # keyframe clips (kernel_serves)
        mx = self._mix_for(tuple(packs), len(over))
        offs = [t.offsets for t in order if t.offsets is not None]
        offsets = self._rows(offs)
        off_row = np.full(A, -1, dtype=np.int64)
        base = np.empty(A)
        wcol = np.empty((A, self.D))
        r = 0
        for a, t in enumerate(order):
            base[a] = t.base
            if t.offsets is not None:
                off_row[a] = r
                r += 1
            mask = None
            if t.mask is not None:  # the clip's column order → pose columns
                mask = np.zeros(self.D)
                mask[t.clip.dofs] = t.mask
            column_weights(packs[a], t.weight, mask, t.layer == "additive", wcol[a])
        n = state.shape[0]
        if fk_chunk is None:
            _fk.run_chunked(n, lambda b0, b1: blend(mx, base, off_row, offsets, wcol, state, anim, pose, b0, b1))
            return None
        ks: list[float] = []
        fs: list[float] = []
        pc = time.perf_counter

        def chunk(b0: int, b1: int) -> None:
            t0 = pc()
            blend(mx, base, off_row, offsets, wcol, state, anim, pose, b0, b1)
            t1 = pc()
            fk_chunk(b0, b1)
            ks.append(t1 - t0)  # list.append is atomic under the GIL (the threads share them)
            fs.append(pc() - t1)

        _fk.run_chunked(n, chunk)
        k, f = sum(ks), sum(fs)
        return k / (k + f) if k + f > 0 else 0.5
