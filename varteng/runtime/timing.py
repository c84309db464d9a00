"""Two small values a playing action owns: its clock (:class:`ActionTime`) and its weight curve
over player time (:class:`Envelope`, also used by :class:`varteng.runtime.ik.Pin`).

Both are immutable: a change (a new speed, a pause, a seek, a stop) makes a new value, so a
fade-out copy of a handle shares nothing mutable with the handle it was forked from.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

_SHORTEST = 1e-9  # s


@dataclass(frozen=True)
class ActionTime:
    """Action time as a function of the player's tick.

    ``anchor_tick`` (tick) and ``anchor`` (s of action time at that tick, before the per-body
    offsets), ``rate`` (s of action time per s of player time: the handle's speed × the action's
    own), ``paused``, ``offsets`` (bodies,) s of action time each body lags behind (a negative
    offset: ahead), ``scales`` (bodies,) each body's factor on ``rate`` (per-body speeds), or
    None (all 1). Body ``b``'s action time at tick ``k`` is
    ``anchor + (k - anchor_tick) / tick_rate × rate × scales[b] - offsets[b]`` (frozen at
    ``anchor - offsets[b]`` while paused); :meth:`base` is that time for a scale of 1 and no
    offset."""

    anchor_tick: int
    anchor: float
    rate: float
    tick_rate: float
    offsets: np.ndarray
    paused: bool = False
    scales: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.offsets.flags.writeable = False
        if self.scales is not None:
            self.scales.flags.writeable = False

    @cached_property
    def has_offsets(self) -> bool:
        """Whether any body lags or leads the base time (worked out once: the value is immutable,
        and a tick asks it for every track)."""
        return bool(np.any(self.offsets != 0.0))

    def base(self, tick: int) -> float:
        """Action time (s) at ``tick`` before the offsets (what every body's time is taken from)."""
        if self.paused:
            return self.anchor
        return self.anchor + (tick - self.anchor_tick) / self.tick_rate * self.rate

    def _elapsed(self, tick: int) -> float:
        """Seconds of action time at a scale of 1 since the anchor (0 while paused)."""
        return 0.0 if self.paused else (tick - self.anchor_tick) / self.tick_rate * self.rate

    def clock(self, tick: int) -> tuple[float, float, float]:
        """(:meth:`base`, ``anchor``, the action time elapsed at a scale of 1 since the anchor) at
        ``tick``, s: what a kernel needs to compute every body's :meth:`times` itself, as
        ``base - offsets[b]`` (no scales) or ``(anchor - offsets[b]) + elapsed × scales[b]``."""
        return self.base(tick), self.anchor, self._elapsed(tick)

    def body0(self, tick: int) -> float:
        """Body 0's action time (s) at ``tick``."""
        if self.scales is None:
            return self.base(tick) - float(self.offsets[0])
        return self.anchor + self._elapsed(tick) * float(self.scales[0]) - float(self.offsets[0])

    def times(self, tick: int) -> np.ndarray:
        """Every body's action time (bodies,) in seconds at ``tick``."""
        if self.scales is None:
            return self.base(tick) - self.offsets
        return (self.anchor - self.offsets) + self._elapsed(tick) * self.scales

    def track_offsets(self, tick: int) -> np.ndarray | None:
        """What each body's time at ``tick`` lags behind :meth:`base` (bodies,) s, or None when
        every body plays at the base time (the :class:`~varteng.runtime.stages.Track` offsets)."""
        if self.scales is None:
            return self.offsets if self.has_offsets else None
        return self.base(tick) - self.times(tick)

    def reanchored(self, tick: int, rate: float | None = None, scales: np.ndarray | None | bool = False) -> ActionTime:
        """The same clock anchored at ``tick`` (continuous there for every body), running at
        ``rate`` from then, with per-body ``scales`` (an array, None for all 1; False keeps them)."""
        offsets = self.offsets
        if self.scales is not None:  # the bodies' drift from the base time so far joins their offsets
            offsets = np.asarray(self.offsets - self._elapsed(tick) * (self.scales - 1.0))
        new_scales = self.scales if scales is False else scales
        return replace(self, anchor_tick=tick, anchor=self.base(tick), rate=self.rate if rate is None else rate,
                       offsets=offsets, scales=new_scales)  # type: ignore[arg-type]

    def pausing(self, tick: int) -> ActionTime:
        return self if self.paused else replace(self.reanchored(tick), paused=True)

    def resuming(self, tick: int) -> ActionTime:
        return replace(self, anchor_tick=tick, paused=False) if self.paused else self

    def sought(self, tick: int, seconds: float) -> ActionTime:
        """Body 0 at ``seconds`` of action time at ``tick`` (the others keep their lag behind it)."""
        at = self.reanchored(tick)
        return replace(at, anchor=seconds + float(at.offsets[0]))


@dataclass(frozen=True)
class Envelope:
    """A weight factor in [0, 1] over player ticks: a linear fade-in of ``fade_in`` seconds from
    ``start_tick``, a stop at ``stop_tick`` fading linearly from ``stop_from`` to 0 over
    ``fade_out`` seconds (0: at once), and a time to live: at ``ttl_tick`` the envelope stops
    itself with a fade-out as long as its fade-in (V-ART's time-to-live): the tick after
    ``ttl_tick`` is the first one it weighs less."""

    start_tick: int
    tick_rate: float
    fade_in: float = 0.0
    stop_tick: int | None = None
    fade_out: float = 0.0
    stop_from: float = 1.0
    ttl_tick: int | None = None

    @classmethod
    def starting(cls, tick: int, tick_rate: float, fade_in: float = 0.0, ttl: float | None = None) -> Envelope:
        """An envelope fading in from ``tick``; ``ttl`` seconds (None: forever) until it stops."""
        ttl_tick = None if ttl is None else tick + int(round(ttl * tick_rate))
        return cls(tick, tick_rate, float(fade_in), ttl_tick=ttl_tick)

    @property
    def stopping(self) -> bool:
        """True once a stop was asked (by :meth:`stopped_at` or the time to live)."""
        return self.stop_tick is not None

    def due(self, tick: int) -> Envelope:
        """This envelope with its time to live applied at ``tick`` (a stop once it has run out)."""
        if self.ttl_tick is not None and self.stop_tick is None and tick > self.ttl_tick:
            return self.stopped_at(self.ttl_tick, self.fade_in)
        return self

    def value(self, tick: int) -> float:
        """The weight factor at ``tick``."""
        w = 1.0
        # a fade shorter than _SHORTEST is none (dividing by 5e-324 s would overflow)
        if self.fade_in > _SHORTEST:
            w = min(max((tick - self.start_tick) / self.tick_rate / self.fade_in, 0.0), 1.0)
        if self.stop_tick is not None:
            if self.fade_out <= _SHORTEST:
                return 0.0
            w = min(w, self.stop_from * (1.0 - (tick - self.stop_tick) / self.tick_rate / self.fade_out))
        return max(w, 0.0)

    def stopped_at(self, tick: int, fade: float = 0.0) -> Envelope:
        """Stopping from ``tick``, fading out over ``fade`` seconds from the value there. A second
        stop changes nothing."""
        if self.stop_tick is not None:
            return self
        return replace(self, stop_tick=tick, fade_out=max(float(fade), 0.0), stop_from=self.value(tick))

    def faded_in(self, tick: int, fade_in: float) -> Envelope:
        """A new fade-in of ``fade_in`` seconds from ``tick`` (a crossfade's incoming side)."""
        return replace(self, start_tick=tick, fade_in=float(fade_in))

    def over(self, tick: int) -> bool:
        """True when the envelope has stopped and faded to 0 at ``tick``."""
        return self.stop_tick is not None and self.value(tick) <= 0.0
