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

Data: the kernel reads each clip's :class:`~varteng.runtime.keyframe.clip.Packed` arrays, the
one stored layout of its coefficients, built when the clip is compiled; :class:`Mix`
concatenates those of a tick's clips in blend order (override by priority, then additive),
kept while the set of clips stays the same. Per tick the caller gives per action its action
time ``base`` (s, body 0's time plus its offset), a row of ``offsets`` (s, per body; -1: none),
and its column weights ``wcol`` (A, n_dofs): for an override action ``min(weight × fade × mask,
1)``, for an additive one ``weight × fade × mask``, zero outside the clip's columns
(:func:`column_weights`).

The kernel, per block of :data:`NB` bodies: for every action the block's times inside the action
(loop mode, then each group's time control), each group's segment by a branch-free binary search
run one step at a time over the block and its basis ``[1, u, u², u³, E(u)]`` (``E(u)`` only for
a group with a sine ease term), in loops over the block's bodies (those of arithmetic vectorise;
the search's loads of segment starts stay scalar, LLVM emits no gathers here, but the steps of
different bodies overlap). Then per action, by its kind (:func:`is_wide`): a *wide* clip (one
group over more than a quarter of the pose columns, no Bézier segment: the walk) gets its values
per body in one contiguous loop over the pose row (its table spread to the pose columns in the
:class:`Mix`, without the ``E(u)`` row when it has no ease term) and is blended in loops over
the whole block into ``acc``/``rem`` (what the override actions took, what is left); a *narrow*
clip (a masked wave of a few DOFs, any clip of several groups) is valued and blended channel by
channel over the block's bodies, touching only its columns (its cost goes with the channels it
has, not with the pose's width). Every cubic is evaluated by Horner's rule in one order of
operations (a clip's values do not depend on its grouping or kind). The last override action's
loop also settles the state, animated pose and pose (the only one needs no ``acc``/``rem`` at
all); a wide last additive action's loop clamps and writes the pose, after a narrow one the
additive columns are clamped and written: each is written once. When every weight is 0 or 1 and
no action is additive, the animated pose equals the state and is not kept apart (a walking
crowd's memory). Bodies are independent: a large crowd is cut into chunks run on the FK threads
without the GIL. With the FK after each chunk and nothing else (no root stage fused in), each
thread runs :func:`blend_fk` once (:func:`varteng.scene.fk.run_on_threads`) and takes its
chunks, shrinking ones, from an atomic counter: no Python, GIL or hand-over between chunks, so
chunks can be short at the end and a thread woken late (~0.15-0.2 ms on a virtual machine)
costs half that; else the chunks are Python calls shared out by
:func:`varteng.scene.fk.run_chunked`.

``VARTENG_NO_JIT=1`` (or numba missing) turns this path off with the FK kernel
(:func:`varteng.scene.fk.jit_enabled` decides for both).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from ..jitnote import install as _note_compiles
from ..scene._fk_jit import forward
from ..scene._jit_helpers import (
    atomic_add,
    atomic_load,
    ease,
    exact,
    loop_time,
    segment_last,
    segment_step,
    spin_pause,
    unit_clip,
)
from .keyframe.clip import Packed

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
#: rounds of the CPU's spin hint (~0.02-0.05 µs each) that the calling thread of a threaded
#: pass (:func:`blend_fk`) waits at most, without the GIL, for the other threads' last chunks
#: before it sleeps until they return: 0.3-0.7 ms, about the last chunks' length (a longer wait
#: means the other thread was put off its core, and spinning then only keeps the core from
#: whatever delays it)
WAIT_SPINS = 15_000
#: rounds another thread of the pass spins after its last chunk, so that the calling thread,
#: which stops waiting at once, takes the GIL first (~10-25 µs)
LINGER_SPINS = 500


@dataclass(eq=False)
class Mix:
    """The :class:`~varteng.runtime.keyframe.clip.Packed` arrays of one tick's clips concatenated,
    in blend order: ``A`` actions, ``n_over`` of them override actions first (priority order),
    then additive ones. Per action ``a``: its groups ``gofs[a]:gofs[a + 1]``, ``length`` (s),
    ``mode`` (a :data:`LOOP_CODES` code), ``reference`` (A, D) its values at time 0 in pose
    columns (an additive layer's reference), ``wofs[a]`` where its table spread to every pose
    column starts in ``wide`` (-1: none). ``packed``: every action's groups in a row
    (:meth:`Packed.concatenate`).

    ``eased`` (G,) bool: whether a group has a segment with a sine ease term (its ``E(u)``
    coefficients are not all zero); the kernel computes ``E(u)`` only for those.

    ``wide`` is the kernel's working form of a clip of one group that covers more than a
    quarter of the pose columns and has no Bézier segment (:func:`is_wide`; the walk): its table
    (S, 5, Cg) spread to (S, 5, D), zero outside its columns ((S, 4, D) without the ``E(u)`` row
    when the group has no ease term), so that its values for a body are one contiguous loop
    over the pose row, and its blend loops run over the whole block. Every other clip is
    *narrow* (``wofs[a]`` -1): its values and its blend run channel by channel over the
    block's bodies, touching only its columns. ``wide`` lives as long as this mix (the set of
    clips playing), not in the clip. ``add_cols``: the pose columns of the additive actions (the
    columns a narrow last additive action clamps and writes to the pose)."""

    clips: tuple
    n_over: int
    gofs: np.ndarray
    wofs: np.ndarray
    wide: np.ndarray
    length: np.ndarray
    mode: np.ndarray
    reference: np.ndarray
    packed: Packed
    eased: np.ndarray
    add_cols: np.ndarray


def is_wide(packed: Packed, D: int) -> bool:
    """Whether the kernel blends a clip whole-row (:class:`Mix`): one group covering more than a
    quarter of the ``D`` pose columns, without Bézier segments. A narrow clip (a masked wave of
    a few DOFs, a clip of several groups) costs per channel it has; a wide one per pose column,
    in loops over the whole row that vectorise (about four columns for the cost of one channel)."""
    return packed.delay.size == 1 and 4 * packed.cols.size > D and packed.boff[-1] == 0


def _offsets(sizes) -> np.ndarray:
    return np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)]).astype(np.int64)


def mix(clips: tuple, n_over: int, D: int) -> Mix:
    """The :class:`Mix` of keyframe ``clips`` (override actions' first, ``n_over`` of them) for a
    skeleton of ``D`` DOFs."""
    pks = [c.packed for c in clips]
    eased = []
    for p in pks:
        for g in range(p.delay.size):
            S = int(p.soff[g + 1] - p.soff[g])
            eased.append(bool(np.any(p.table[p.toff[g]:p.toff[g + 1]].reshape(S, 5, -1)[:, 4, :] != 0.0)))
    reference = np.zeros((len(clips), D))
    wofs = np.full(len(clips), -1, dtype=np.int64)
    gofs = _offsets([p.delay.size for p in pks])
    wide = []
    at = 0
    for a, (c, p) in enumerate(zip(clips, pks, strict=True)):
        reference[a, c.dofs] = c.reference
        if is_wide(p, D):
            S = int(p.soff[1])
            nb = 5 if eased[gofs[a]] else 4  # (no E(u) row when its coefficients are all zero)
            w = np.zeros((S, nb, D))
            w[:, :, p.cols] = p.table.reshape(S, 5, -1)[:, :nb]
            wofs[a] = at
            wide.append(w.ravel())
            at += w.size
    add_cols = np.unique(np.concatenate([c.dofs for c in clips[n_over:]] + [np.zeros(0, np.int64)]))
    return Mix(clips, n_over, gofs, wofs,
               np.ascontiguousarray(np.concatenate(wide) if wide else np.zeros(0)),
               np.array([c.length for c in clips], dtype=np.float64),
               np.array([LOOP_CODES[c.loop] for c in clips], dtype=np.int64), reference, Packed.concatenate(pks),
               np.array(eased, dtype=np.bool_), add_cols.astype(np.int64))


def column_weights(clip, weight: float, mask: np.ndarray | None, additive: bool, out: np.ndarray) -> None:
    """One action's row of ``wcol`` (D,) into ``out``: ``weight`` (× envelope) times the
    per-DOF ``mask`` (or 1), capped at 1 for an override action, zero outside the clip's columns."""
    if mask is None:
        v = weight if additive else min(weight, 1.0)
        out[:] = 0.0
        out[clip.dof_mask] = v
    else:
        np.multiply(mask, weight, out=out)
        if not additive:
            np.minimum(out, 1.0, out=out)
        out[~clip.dof_mask] = 0.0


def blend(mx: Mix, base: np.ndarray, off_row: np.ndarray, offsets: np.ndarray, wcol: np.ndarray,
          state: np.ndarray, anim: np.ndarray, pose: np.ndarray, b0: int, b1: int, split: bool = True) -> None:
    """Bodies ``b0:b1``: sample every action of ``mx`` at its time ``base[a] - offsets[off_row[a], b]``
    (``base[a]`` for every body when ``off_row[a]`` is -1; (A,) float64, (R, B) float64, (A,)
    int64), blend them with the column weights ``wcol`` (A, D) float64 into ``state`` (B, D)
    float64 (the pose state), ``anim`` (B, D) float64 (the animated pose: the state array
    itself when every weight is 0 or 1 and no action is additive, as the two are then equal)
    and ``pose`` (B, D) (float32 or float64); ``split``: False when ``anim`` is ``state`` (a
    loop that writes both through two names of one array would not vectorise). Runs without
    the GIL."""
    pk = mx.packed
    if not split and anim is not state:
        raise ValueError("split=False: anim must be the state array itself")
    _blend(mx.n_over, mx.gofs, mx.wofs, mx.wide, mx.length, mx.mode, mx.reference, pk.soff, pk.start, pk.t0, pk.inv_dt,
           pk.toff, pk.table, pk.coff, pk.cols, pk.delay, pk.factor, pk.timed, mx.eased, pk.boff, pk.bez,
           mx.add_cols, base, off_row, offsets, wcol, state, anim, pose, b0, b1, split)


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
def _times(a, c0, n, gofs, length, mode, soff, start, t0, inv_dt, delay, factor, timed, eased, base, off_row,
           offsets, tau, tg, LO, LIVE, SEG, UU, EE):
    """The block's times inside action ``a``, its groups' segments and bases (SEG, UU, EE rows;
    ``E(u)`` only for a group with an ease term: the others' values never read it). Every loop
    runs over the block's bodies (the segment search one step at a time for all of them: 2.5×
    faster than a search per body, measured on the walk and the wave)."""
    T = length[a]
    md = mode[a]
    r = off_row[a]
    b = base[a]
    if r >= 0:
        orow = offsets[r, c0:c0 + n]
        for i in range(n):
            L = b - orow[i]
            LIVE[a, i] = L >= 0.0
            tau[i] = loop_time(L, T, md)
    else:  # every body at the same time
        tb = loop_time(b, T, md)
        for i in range(n):
            LIVE[a, i] = True
            tau[i] = tb
    for g in range(gofs[a], gofs[a + 1]):
        s0 = soff[g]
        if timed[g]:  # np.clip((tau - delay) * factor, 0, T)
            dl = delay[g]
            fc = factor[g]
            for i in range(n):
                x = (tau[i] - dl) * fc
                x = 0.0 if x < 0.0 else x
                tg[i] = T if x > T else x
        else:
            for i in range(n):
                tg[i] = tau[i]
        for i in range(n):
            LO[i] = s0
        m = soff[g + 1] - s0
        while m > 1:
            half = m >> 1
            for i in range(n):
                LO[i] = segment_step(start, LO[i], half, tg[i])
            m -= half
        for i in range(n):
            lo = segment_last(start, LO[i], tg[i])
            SEG[g, i] = lo - s0
            UU[g, i] = unit_clip((tg[i] - t0[lo]) * inv_dt[lo])
        if eased[g]:
            for i in range(n):
                EE[g, i] = ease(UU[g, i])


@_part
def _values_wide(w0, g, i, wide, SEG, UU, EE, val, D):
    """A one-group clip with an ease term: every pose column in one contiguous loop (zero
    coefficients outside), its table (S, 5, D)."""
    u = UU[g, i]
    k0 = w0 + SEG[g, i] * 5 * D
    w_0 = wide[k0:k0 + D]
    w_1 = wide[k0 + D:k0 + 2 * D]
    w_2 = wide[k0 + 2 * D:k0 + 3 * D]
    w_3 = wide[k0 + 3 * D:k0 + 4 * D]
    w_4 = wide[k0 + 4 * D:k0 + 5 * D]
    e = EE[g, i]
    for d in range(D):
        val[d] = w_0[d] + u * (w_1[d] + u * (w_2[d] + u * w_3[d])) + e * w_4[d]


@_part
def _values_cubic(w0, g, i, wide, SEG, UU, val, D):
    """A one-group clip without an ease term (a walk's: Catmull-Rom, Hermite, linear segments):
    its table (S, 4, D). (Every path evaluates the cubic by Horner's rule, in the same order of
    operations, so that a clip's values do not depend on how its channels are grouped: an edit
    that splits a group leaves the other channels' values bit for bit.)"""
    u = UU[g, i]
    k0 = w0 + SEG[g, i] * 4 * D
    w_0 = wide[k0:k0 + D]
    w_1 = wide[k0 + D:k0 + 2 * D]
    w_2 = wide[k0 + 2 * D:k0 + 3 * D]
    w_3 = wide[k0 + 3 * D:k0 + 4 * D]
    for d in range(D):
        val[d] = w_0[d] + u * (w_1[d] + u * (w_2[d] + u * w_3[d]))


@_part
def _narrow(a, n, add, g0, g1, toff, table, coff, cols, eased, boff, bez, SEG, UU, EE, LIVE, wcol, reference,
            ACC, REM, ab, D):
    """A narrow action ``a`` (groups ``g0:g1``), channel by channel over the block's bodies: each
    channel's value (the polynomial of its group's segment, by Horner's rule in the order of
    the wide path's; a Bézier segment solved instead) blended into its column of the block's
    rows at once: an override action takes ``min(w, what is left)`` into ``ACC``/``REM``, an
    additive one (``add``) adds ``w (v − reference)`` to the animated pose ``ab``. ``w`` is the
    column's weight (0 for a body not started); a channel of weight 0 is skipped."""
    for g in range(g0, g1):
        cb = coff[g]
        Cg = coff[g + 1] - cb
        tb = toff[g]
        st = 5 * Cg
        ez = eased[g]
        z0 = boff[g]
        bz = boff[g + 1] > z0
        for c in range(Cg):
            col = cols[cb + c]
            w = wcol[a, col]
            if w == 0.0:
                continue
            ref = reference[a, col]
            for i in range(n):
                seg = SEG[g, i]
                u = UU[g, i]
                e = EE[g, i] if ez else 0.0  # (EE is not computed for a group without an ease term)
                k = tb + seg * st + c
                v = table[k] + u * (table[k + Cg] + u * (table[k + 2 * Cg] + u * table[k + 3 * Cg])) \
                    + e * table[k + 4 * Cg]
                if bz:
                    z = z0 + seg * 4 * Cg + c
                    x1 = bez[z]
                    if x1 == x1:  # not NaN: this segment of the channel is Bézier
                        c0 = table[k]
                        v = bezier_value(u, c0, c0 + table[k + Cg], x1, bez[z + Cg], bez[z + 2 * Cg], bez[z + 3 * Cg])
                wi = w if LIVE[a, i] else 0.0
                q = i * D + col
                if add:
                    ab[q] = ab[q] + (v - ref) * wi if wi != 0.0 else ab[q]
                else:
                    r = REM[q]
                    take = wi if wi < r else r
                    ACC[q] = ACC[q] + take * v if wi > 0.0 else ACC[q]
                    REM[q] = r - take if wi > 0.0 else r


@_part
def _settle(sb, ab, pb, acc, rem, m, split, to_pose):
    """After a narrow last override action: what the override actions took (``acc``) plus what
    is left (``rem``) of the state, clamped, into the animated pose, the state (where nothing
    is left; every DOF when not ``split``) and, ``to_pose``, the pose (as :func:`_last`)."""
    if not split:
        for k in range(m):
            x = unit_clip(acc[k] + rem[k] * sb[k])
            sb[k] = x
            pb[k] = x
    else:
        for k in range(m):
            r = rem[k]
            s = sb[k]
            x = unit_clip(acc[k] + r * s)
            sb[k] = x if r <= 0.0 else s
            ab[k] = x
            if to_pose:
                pb[k] = x


@_part
def _clamp_cols(ab, pb, add_cols, n, D):
    """After a narrow last additive action: the animated pose clamped to [0, 1] and written to
    the pose in the additive actions' columns (every other column holds the override stage's
    value, in [0, 1] and written to the pose already)."""
    for j in range(add_cols.size):
        col = add_cols[j]
        for i in range(n):
            q = i * D + col
            x = unit_clip(ab[q])
            ab[q] = x
            pb[q] = x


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
def _only(sb, ab, pb, wb, val, m, split, to_pose):
    """The one override action of a tick, taken and settled with the state in one loop: its
    weight of each DOF (``w v`` where ``w > 0``), what is left (``1 − w``) from the state,
    ``x = clip(w v + (1 − w) state)`` into the animated pose, the state (where nothing is left)
    and, ``to_pose``, the pose. Not ``split`` (the animated pose is the state array and no
    additive action follows): the state and the pose get ``x``, each through one name (a store
    through two names of one array would keep the loop from vectorising)."""
    if not split:
        for k in range(m):
            w = wb[k]
            x = unit_clip((w * val[k] if w > 0.0 else 0.0) + (1.0 - w) * sb[k])
            sb[k] = x
            pb[k] = x
    else:
        for k in range(m):
            w = wb[k]
            s = sb[k]
            r = 1.0 - w
            x = unit_clip((w * val[k] if w > 0.0 else 0.0) + r * s)
            sb[k] = x if r <= 0.0 else s
            ab[k] = x
            if to_pose:  # loop-invariant: compiled as two loops (as in _last)
                pb[k] = x


@_part
def _last(sb, ab, pb, acc, rem, wb, val, m, split, to_pose):
    """The last of several override actions: :func:`_take_next`, then what they took
    (``acc``) plus what is left (``rem``) of the state settled as in :func:`_only`, in one loop."""
    if not split:
        for k in range(m):
            w = wb[k]
            r = rem[k]
            take = w if w < r else r
            t = acc[k] + take * val[k] if w > 0.0 else acc[k]
            r = r - take if w > 0.0 else r
            x = unit_clip(t + r * sb[k])
            sb[k] = x
            pb[k] = x
    else:
        for k in range(m):
            w = wb[k]
            r = rem[k]
            take = w if w < r else r
            t = acc[k] + take * val[k] if w > 0.0 else acc[k]
            r = r - take if w > 0.0 else r
            s = sb[k]
            x = unit_clip(t + r * s)
            sb[k] = x if r <= 0.0 else s
            ab[k] = x
            if to_pose:
                pb[k] = x


@_part
def _override(a, n_over, sb, ab, pb, acc, rem, wb, val, m, split, to_pose):
    """Override action ``a`` of ``n_over`` (priority order) takes its weight of what is left of
    each DOF; the last one settles with the state (:func:`_last`)."""
    if n_over == 1:  # the only one: taken and settled with the state at once
        _only(sb, ab, pb, wb, val, m, split, to_pose)
    elif a == 0:
        _take_first(acc, rem, wb, val, m)
    elif a < n_over - 1:
        _take_next(acc, rem, wb, val, m)
    else:
        _last(sb, ab, pb, acc, rem, wb, val, m, split, to_pose)


@_part
def _add(ab, pb, val, rb, wb, m, last):
    """An additive action: ``anim += w (v − reference)`` where its weight is not zero; the
    ``last`` one clamps the animated pose to [0, 1] and writes the pose."""
    if last:
        for k in range(m):
            w = wb[k]
            x = unit_clip(ab[k] + (val[k] - rb[k]) * w if w != 0.0 else ab[k])
            ab[k] = x
            pb[k] = x
    else:
        for k in range(m):
            w = wb[k]
            ab[k] = ab[k] + (val[k] - rb[k]) * w if w != 0.0 else ab[k]


@_jit_fma
def _blend(n_over, gofs, wofs, wide, length, mode, reference, soff, start, t0, inv_dt, toff, table, coff, cols, delay,  # noqa: C901
           factor, timed, eased, boff, bez, add_cols, base, off_row, offsets, wcol, state, anim, pose, b0, b1, split):
    A = gofs.shape[0] - 1
    G = gofs[A]
    D = state.shape[1]
    tau = np.empty(NB)
    tg = np.empty(NB)
    LO = np.empty(NB, np.int64)
    LIVE = np.empty((max(A, 1), NB), np.bool_)
    SEG = np.empty((max(G, 1), NB), np.int64)
    UU = np.empty((max(G, 1), NB))
    EE = np.empty((max(G, 1), NB))
    # the block's rows (NB · D, body-major): values of one wide action, what the override actions
    # took and what is left; every blend loop of a wide action runs over a whole block (one long
    # loop, not one per body). A column outside a wide action's channels keeps a value of
    # another action, taken with weight 0
    VAL = np.zeros(NB * D)
    ACC = np.empty(NB * D)
    REM = np.empty(NB * D)
    # per wide action its column weights (and an additive one's reference) repeated for every body
    WB = np.empty((max(A, 1), NB * D))
    RB = np.empty((max(A - n_over, 1), NB * D))
    ZERO = np.zeros(NB * D)
    for a in range(A):
        if wofs[a] < 0:
            continue
        for i in range(NB):
            for d in range(D):
                WB[a, i * D + d] = wcol[a, d]
                if a >= n_over:
                    RB[a - n_over, i * D + d] = reference[a, d]
    # the override stage writes the pose unless the last action is a wide additive one (whose
    # loop clamps and writes every column); after a narrow one only its columns are clamped
    to_pose = A == n_over or wofs[A - 1] < 0
    for c0 in range(b0, b1, NB):
        n = min(NB, b1 - c0)
        m = n * D
        for a in range(A):
            _times(a, c0, n, gofs, length, mode, soff, start, t0, inv_dt, delay, factor, timed, eased, base,
                   off_row, offsets, tau, tg, LO, LIVE, SEG, UU, EE)
        sb = state[c0:c0 + n].ravel()
        ab = anim[c0:c0 + n].ravel()
        pb = pose[c0:c0 + n].ravel()
        if n_over == 0 and split:  # additive actions only: they add to the state
            for k in range(m):
                ab[k] = sb[k]
                if to_pose:
                    pb[k] = sb[k]
        elif A == 0:  # no action at all: the pose is the state
            for k in range(m):
                pb[k] = sb[k]
        for a in range(A):
            g0 = gofs[a]
            g1 = gofs[a + 1]
            w0 = wofs[a]
            if w0 < 0:
                # a narrow action: channel by channel, only its columns (the parts are called
                # here, not through a function that calls them: nested inlining kept reference
                # counting of the rows in the loop)
                if a < n_over:
                    if a == 0:  # nothing taken yet, everything left
                        for k in range(m):
                            ACC[k] = 0.0
                            REM[k] = 1.0
                    _narrow(a, n, False, g0, g1, toff, table, coff, cols, eased, boff, bez, SEG, UU, EE, LIVE, wcol,
                            reference, ACC, REM, ab, D)
                    if a == n_over - 1:
                        _settle(sb, ab, pb, ACC, REM, m, split, to_pose)
                else:
                    _narrow(a, n, True, g0, g1, toff, table, coff, cols, eased, boff, bez, SEG, UU, EE, LIVE, wcol,
                            reference, ACC, REM, ab, D)
                    if a == A - 1:
                        _clamp_cols(ab, pb, add_cols, n, D)
                continue
            # a wide action's values for every body of the block
            allive = True
            if eased[g0]:  # (the kind of clip chosen once, not per body)
                for i in range(n):
                    _values_wide(w0, g0, i, wide, SEG, UU, EE, VAL[i * D:(i + 1) * D], D)
                    allive = allive and LIVE[a, i]
            else:
                for i in range(n):
                    _values_cubic(w0, g0, i, wide, SEG, UU, VAL[i * D:(i + 1) * D], D)
                    allive = allive and LIVE[a, i]
            if a < n_over:
                # override actions, in priority order: each takes its weight of what is left;
                # what is left of a DOF then comes from the state, and the state keeps a DOF's
                # new value where they covered it completely (``anim`` may be the state itself,
                # not ``split``: every DOF is taken in full or not at all)
                if allive:
                    _override(a, n_over, sb, ab, pb, ACC, REM, WB[a], VAL, m, split, to_pose)
                else:  # bodies that have not started take nothing
                    for i in range(n):
                        r0, r1 = i * D, (i + 1) * D
                        _override(a, n_over, sb[r0:r1], ab[r0:r1], pb[r0:r1], ACC[r0:r1], REM[r0:r1],
                                  WB[a, r0:r1] if LIVE[a, i] else ZERO[:D], VAL[r0:r1], D, split, to_pose)
            else:
                # additive actions: weight × mask × (value − value at the start), the last one
                # clamping and writing the pose
                rb = RB[a - n_over]
                last = a == A - 1
                if allive:
                    _add(ab, pb, VAL, rb, WB[a], m, last)
                else:
                    for i in range(n):
                        r0, r1 = i * D, (i + 1) * D
                        _add(ab[r0:r1], pb[r0:r1], VAL[r0:r1], rb[r0:r1], WB[a, r0:r1] if LIVE[a, i] else ZERO[:D],
                             D, last)


@_jit_fma
def blend_fk(claim, cuts, main, spins, n_over, gofs, wofs, wide, length, mode, reference, soff, start, t0, inv_dt,
             toff, table, coff, cols, delay, factor, timed, eased, boff, bez, add_cols, base, off_row, offsets, wcol,
             state, anim, pose, split, lo, span, mod_d, mod_rel, mod_lo, mod_hi, evo_row, evo_ctrl, centre, axis, RA,
             RC, RS, U, V, akind, asign, pivot, jdofs, ndof, offset, off_rot, parent, flat, one, rows_set):
    """One thread's share of a threaded tick, without the GIL: chunks ``cuts[k]:cuts[k + 1]`` taken
    one at a time from the counter ``claim[0]`` (an atomic add: every thread gets different
    ones, until none is left), each blended (:func:`_blend`) and its FK run
    (:func:`varteng.scene._fk_jit.forward`, the FK plan's arguments, ``flat`` the (B, J · 16)
    world rows) while its poses are in cache; ``claim[1]`` counts the chunks done. The calling
    (``main``) thread then waits, spinning for at most ``spins`` rounds of the CPU's spin hint,
    until every chunk is done, and returns whether they are; another thread spins ``spins``
    rounds after its last chunk, so that the main thread takes the GIL back first (a thread
    that waits for the GIL sleeps, and on a virtual machine a sleeping core takes 0.05-0.2 ms
    to wake)."""
    n_chunks = cuts.shape[0] - 1
    while True:
        k = atomic_add(claim, 0, 1)
        if k >= n_chunks:
            break
        b0 = cuts[k]
        b1 = cuts[k + 1]
        _blend(n_over, gofs, wofs, wide, length, mode, reference, soff, start, t0, inv_dt, toff, table, coff, cols,
               delay, factor, timed, eased, boff, bez, add_cols, base, off_row, offsets, wcol, state, anim, pose, b0,
               b1, split)
        forward(pose[b0:b1], lo, span, mod_d, mod_rel, mod_lo, mod_hi, evo_row, evo_ctrl, centre, axis, RA, RC, RS,
                U, V, akind, asign, pivot, jdofs, ndof, offset, off_rot, parent, flat[b0:b1], one, rows_set)
        atomic_add(claim, 1, 1)
    if main:
        for _ in range(spins):
            if atomic_load(claim, 1) >= n_chunks:
                return True
            spin_pause()
        return atomic_load(claim, 1) >= n_chunks
    for _ in range(spins):
        spin_pause()
    return True


class Batch:
    """A player's tick through the kernel: orders its actions (override by priority, then the
    order of starts; additive after them in the order of starts), keeps the :class:`Mix` and the
    stacked offsets while the clips and offsets stay the same, and runs :func:`blend` chunk by
    chunk on the FK threads, each chunk's FK right after it when ``fk_chunk`` is given. The
    column weights, their offsets rows and whether the animated pose splits from the state are
    kept too while the mix, weights and masks stay the same (a walk at full weight computes them
    once): the tick's serial part is what a second thread cannot share."""

    def __init__(self, n_dofs: int):
        self.D = n_dofs
        self._mix: Mix | None = None
        self._offs: tuple = ()
        self._offsets = np.zeros((1, 1))
        self._wkey: tuple | None = None
        self._weights: tuple = ()  # (off_row, wcol, split) for _wkey
        self._share = 0.2  # of the threads' time spent blending, last measured (a walk's: ~0.2)
        self._cuts: dict[tuple[int, int], np.ndarray] = {}

    def _mix_for(self, clips: tuple, n_over: int) -> Mix:
        mx = self._mix
        if mx is None or mx.n_over != n_over or len(mx.clips) != len(clips) or any(
                a is not b for a, b in zip(mx.clips, clips, strict=True)):
            mx = self._mix = mix(clips, n_over, self.D)  # clips are immutable: same clips, same Mix
        return mx

    def _rows(self, offs: list) -> np.ndarray:
        """The offsets (R, B) of the actions that have some: the one array itself as a row (no
        copy), several stacked (kept while they are the same arrays)."""
        if len(offs) != len(self._offs) or any(a is not b for a, b in zip(offs, self._offs, strict=True)):
            self._offs = tuple(offs)
            if len(offs) == 1 and offs[0].flags.c_contiguous and offs[0].dtype == np.float64:
                self._offsets = offs[0][None, :]
            else:
                self._offsets = np.ascontiguousarray(np.stack(offs)) if offs else np.zeros((1, 1))
        return self._offsets

    def _column_weights(self, order: list, n_over: int) -> tuple[np.ndarray, np.ndarray, bool]:
        """(off_row (A,), wcol (A, D), split) of the ordered tracks (:func:`blend`'s arguments)."""
        A = len(order)
        off_row = np.full(A, -1, dtype=np.int64)
        wcol = np.empty((A, self.D))
        r = 0
        for a, t in enumerate(order):
            if t.offsets is not None:
                off_row[a] = r
                r += 1
            mask = None
            if t.mask is not None:  # the clip's column order → pose columns
                mask = np.zeros(self.D)
                mask[t.clip.dofs] = t.mask
            column_weights(t.clip, t.weight, mask, t.layer == "additive", wcol[a])
        # the animated pose is the state unless some DOF is shared out (a weight strictly
        # between 0 and 1: what is left comes from the state, which keeps its old value) or an
        # additive action adds to it (state values are always in [0, 1])
        split = A > n_over or not bool(((wcol == 0.0) | (wcol == 1.0)).all())
        return off_row, wcol, split

    def run(self, tracks: list, state: np.ndarray, pose: np.ndarray, anim: Callable[[], np.ndarray],
            fk_chunk=None, fk_fused: tuple | None = None) -> tuple[float | None, bool]:
        """Blend ``tracks`` (:class:`varteng.runtime.stages.Track`, keyframe clips) into
        ``state``/``pose`` (B, D) for every body, and into the animated pose ``anim()`` (B, D)
        float64 when it differs from the state (an additive action, or a weight or mask that
        takes part of a DOF); with ``fk_chunk(b0, b1)`` (:func:`varteng.scene.fk.jit_chunk`)
        each chunk's FK runs after it. With ``fk_fused`` too (:func:`varteng.scene.fk.jit_fused`,
        the same FK) a call on several threads runs as :func:`blend_fk` on each, which takes its
        chunks itself (shrinking ones, :func:`varteng.scene.fk.guided_cuts`): no Python and no GIL
        between the chunks. Returns the share of the threads' time spent blending (None without
        ``fk_chunk``; on several threads the share last measured on one) and whether the animated
        pose was written (else it equals the state)."""
        from ..scene import fk as _fk

        live = [t for t in tracks if t.weight > 0.0]
        over = sorted((t for t in live if t.layer != "additive"), key=lambda t: (-t.priority, t.order))
        order = over + [t for t in live if t.layer == "additive"]
        mx = self._mix_for(tuple(t.clip for t in order), len(over))
        offsets = self._rows([t.offsets for t in order if t.offsets is not None])
        # what the column weights depend on besides the mix (a mask array is the handle's, kept
        # per clip: the same array while it is the same mask)
        now = [(t.weight, t.mask, t.offsets is None) for t in order]
        old = self._wkey
        if old is None or old[0] is not mx or any(
                x[0] != y[0] or x[1] is not y[1] or x[2] != y[2] for x, y in zip(now, old[1], strict=True)):
            self._weights = self._column_weights(order, len(over))
            self._wkey = (mx, now)
        off_row, wcol, split = self._weights
        base = np.array([t.base for t in order], dtype=np.float64)
        an = anim() if split else state
        n = state.shape[0]
        if fk_chunk is None:
            _fk.run_chunked(n, lambda b0, b1: blend(mx, base, off_row, offsets, wcol, state, an, pose, b0, b1, split))
            return None, split
        threads = _fk.threads() if n >= _fk.PARALLEL_MIN else 1
        if fk_fused is not None and threads > 1:
            self._fused(mx, base, off_row, offsets, wcol, state, an, pose, split, fk_fused, n, threads)
            return self._share, split
        ks: list[float] = []
        fs: list[float] = []
        pc = time.perf_counter

        def chunk(b0: int, b1: int) -> None:
            t0 = pc()
            blend(mx, base, off_row, offsets, wcol, state, an, pose, b0, b1, split)
            t1 = pc()
            fk_chunk(b0, b1)
            ks.append(t1 - t0)  # list.append is atomic under the GIL (the threads share them)
            fs.append(pc() - t1)

        _fk.run_chunked(n, chunk)
        k, f = sum(ks), sum(fs)
        self._share = k / (k + f) if k + f > 0 else 0.5
        return self._share, split

    def _fused(self, mx: Mix, base, off_row, offsets, wcol, state, anim, pose, split: bool, fk_fused: tuple,
               n: int, threads: int) -> None:
        """The threaded pass: :func:`blend_fk` on every FK thread (:func:`varteng.scene.fk.run_on_threads`)."""
        from ..scene import fk as _fk

        cuts = self._cuts.get((n, threads))
        if cuts is None:
            cuts = self._cuts[(n, threads)] = _fk.guided_cuts(n, threads)
        claim = np.zeros(2, dtype=np.int64)
        pk = mx.packed
        fargs, flat, one, rows_set = fk_fused
        args = (mx.n_over, mx.gofs, mx.wofs, mx.wide, mx.length, mx.mode, mx.reference, pk.soff, pk.start, pk.t0,
                pk.inv_dt, pk.toff, pk.table, pk.coff, pk.cols, pk.delay, pk.factor, pk.timed, mx.eased, pk.boff,
                pk.bez, mx.add_cols, base, off_row, offsets, wcol, state, anim, pose, split, *fargs, flat, one,
                rows_set)

        def work(main: bool) -> bool:
            return blend_fk(claim, cuts, main, WAIT_SPINS if main else LINGER_SPINS, *args)

        _fk.run_on_threads(n, work)
