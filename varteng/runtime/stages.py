"""The stages of a tick as functions on plain arrays: :func:`sample` → :func:`blend` →
:func:`apply_constraints` → :func:`forward` (the player, :mod:`varteng.runtime.player`, runs them
in that order from :meth:`Player.evaluate <varteng.runtime.player.Player.evaluate>`).

A :class:`Track` is what one playing action brings to a tick before sampling: its compiled clip,
its action times (a base time and per-body offsets), its weight (× envelope), layer, priority
and mask. :func:`sample` turns a track into a :class:`Sample` (the clip's values for every body);
:func:`blend` mixes samples into the pose state and the animated pose (V-ART's priority rule,
weights, masks, additive layers: see the player's module doc). The tick kernel
(:mod:`varteng.runtime._tick_jit`) takes tracks, not samples: it samples and blends in one pass,
for the tracks :func:`kernel_serves` accepts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: layers a track plays on
LAYERS = ("override", "additive")


@dataclass(frozen=True, eq=False)
class Track:
    """One playing action at one tick, before sampling.

    ``clip``: the compiled clip (its ``packed`` arrays are what a kernel reads); ``base`` (s):
    action time before the offsets; ``offsets`` (bodies,) s each body lags behind, or None (all
    0): body b plays at action time ``base - offsets[b]`` (a negative time: not started yet);
    ``weight``: the handle's weight × its envelope (> 0); ``layer``: ``override`` or
    ``additive``; ``priority`` and ``order`` (start order): the override rule's sort key;
    ``mask`` (C,) per-column weights in the clip's column order, or None; ``state``: the clip's
    per-body playback state (joint-mover clips), else None."""

    clip: Any
    base: float
    offsets: np.ndarray | None
    weight: float
    layer: str
    priority: int
    order: int
    mask: np.ndarray | None
    state: Any = None

    def times(self, bodies: int) -> np.ndarray:
        """Action time (bodies,) s of every body."""
        if self.offsets is None:
            return np.full(bodies, self.base)
        return self.base - self.offsets


@dataclass(frozen=True, eq=False)
class Sample:
    """A track's clip sampled for every body.

    ``dofs`` (C,) pose indices of the columns; ``values`` (bodies, C) normalised positions;
    ``written`` (bodies, C) bool, the columns the clip wrote this tick (joint-mover clips), or
    None (all); ``started`` (bodies,) bool, bodies whose action time is >= 0, or None (all);
    ``reference`` (C,) the clip's values at time 0 (an additive layer adds ``value - reference``);
    the rest as in :class:`Track`."""

    dofs: np.ndarray
    values: np.ndarray
    written: np.ndarray | None
    started: np.ndarray | None
    reference: np.ndarray
    weight: float
    layer: str
    priority: int
    order: int
    mask: np.ndarray | None


def sample(track: Track, bodies: int, pose: np.ndarray) -> Sample:
    """Stage 1: ``track``'s clip at its action times. ``pose`` (bodies, n_dofs) is the animated
    pose of the last tick (a joint-mover movement starts from it)."""
    t = track.times(bodies)
    clip = track.clip
    values, written = clip.sample(t, None, track.state, pose)
    started = None
    if track.offsets is not None:
        started = t >= 0
        if started.all():
            started = None
    return Sample(clip.dofs, values, written, started, clip.reference, track.weight, track.layer,
                  track.priority, track.order, track.mask)


class Scratch:
    """The blend's per-body scratch arrays (bodies, n_dofs), allocated at the first blend that
    needs them (a crowd playing one action at full weight never does)."""

    def __init__(self) -> None:
        self.acc: np.ndarray | None = None
        self.rem: np.ndarray | None = None

    def arrays(self, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        if self.acc is None or self.acc.shape != shape:
            self.acc = np.zeros(shape)
            self.rem = np.ones(shape)
        assert self.rem is not None
        return self.acc, self.rem


def _override_weights(s: Sample, values: np.ndarray) -> np.ndarray:
    """Per body and column: how much of each DOF ``s`` asks for (weight × mask × written × started)."""
    if s.mask is None:
        wb = np.full(values.shape, min(s.weight, 1.0))
    else:
        wb = np.broadcast_to(np.minimum(s.weight * s.mask, 1.0), values.shape).copy()
    if s.written is not None:
        wb *= s.written
    if s.started is not None:
        wb *= s.started[:, None]
    return wb


def blend(samples: Sequence[Sample], state: np.ndarray, anim: np.ndarray, scratch: Scratch) -> None:
    """Stage 2: override samples by priority into ``state`` (bodies, n_dofs), then the animated
    pose ``anim`` (bodies, n_dofs) ← the state where no override sample took a DOF in full, plus
    the additive samples; positions clamped to [0, 1] (see the player's module doc for the rule)."""
    D = state.shape[1]
    over = sorted((s for s in samples if s.layer == "override" and s.weight > 0),
                  key=lambda s: (-s.priority, s.order))
    free = np.ones(D, dtype=bool)     # columns no sample has written yet this tick
    full = np.zeros(D, dtype=bool)    # columns fully taken (rem == 0 for every body)
    partial = False
    acc = rem = None
    for s in over:
        cols = s.dofs
        simple = s.weight >= 1.0 and s.mask is None and s.written is None and s.started is None
        if simple and free[cols].all():
            # the common case: first to write these DOFs, at full weight: straight into the state
            state[:, cols] = s.values
            full[cols] = True
            free[cols] = False
            continue
        if acc is None:
            acc, rem = scratch.arrays(state.shape)
        assert rem is not None
        # general case: take what is left of each DOF, per body
        fresh = cols[free[cols]]
        if fresh.size:
            acc[:, fresh] = 0.0
            rem[:, fresh] = 1.0
        took = cols[full[cols]]
        if took.size:
            # written in full by the simple case above (into the state): nothing is left of them
            acc[:, took] = state[:, took]
            rem[:, took] = 0.0
            full[took] = False
        r = rem[:, cols]
        take = np.minimum(_override_weights(s, s.values), r)
        acc[:, cols] += take * s.values
        rem[:, cols] = r - take
        free[cols] = False
        partial = True
    if partial:
        assert acc is not None and rem is not None
        touched = np.flatnonzero(~free)
        fullc = touched[full[touched]]
        if fullc.size:
            acc[:, fullc] = state[:, fullc]
            rem[:, fullc] = 0.0
        r = rem[:, touched]
        mixed = np.clip(acc[:, touched] + r * state[:, touched], 0.0, 1.0)
        state[:, touched] = np.where(r <= 0.0, mixed, state[:, touched])
        np.copyto(anim, state)
        anim[:, touched] = mixed
    else:
        # every written DOF was fully covered (and written into the state): the rest hold
        np.clip(state, 0.0, 1.0, out=state)
        np.copyto(anim, state)
    _add(samples, anim)


def _add(samples: Sequence[Sample], anim: np.ndarray) -> None:
    """The additive layer: ``anim += weight × mask × (value - reference)``, then clamped."""
    additive = False
    for s in samples:
        if s.layer != "additive" or s.weight <= 0:
            continue
        d = (s.values - s.reference) * s.weight
        if s.mask is not None:
            d *= s.mask
        if s.written is not None:
            d *= s.written
        if s.started is not None:
            d *= s.started[:, None]
        anim[:, s.dofs] += d
        additive = True
    if additive:
        np.clip(anim, 0.0, 1.0, out=anim)


def apply_constraints(constraints: Sequence[Any], player: Any, pose: np.ndarray) -> None:
    """Stage 3: each constraint's ``apply(player, pose)`` changes ``pose`` (bodies, n_dofs) in place."""
    for c in constraints:
        c.apply(player, pose)


def forward(skeleton: Any, pose: np.ndarray, world: np.ndarray | None) -> np.ndarray:
    """Stage 4: world matrices (bodies, n_joints, 4, 4) of ``pose`` into ``world`` (reused: its
    constant rows stay) or a new array when ``world`` is None."""
    from ..scene import fk

    if world is None:
        return skeleton.forward(pose)
    fk.forward(skeleton, pose, world, rows_set=True)
    return world


def kernel_serves(tracks: Sequence[Track]) -> list[Track] | None:
    """The tracks the tick kernel samples and blends by itself this tick, or None (then the
    numpy stages run): every mix of keyframe clips (any weights, masks, layers, priorities,
    Bézier segments); a joint-mover clip (per-body state) sends the tick to the numpy stages."""
    if not tracks:
        return None
    for t in tracks:
        if getattr(t.clip, "packed", None) is None or t.clip.stateful:
            return None
    return list(tracks)
