"""The fixed-rate clock (DESIGN.md "Time").

Time is an integer count of ticks; tick ``k`` is at exactly ``k / rate`` seconds, computed from the
integer each time (never a running float sum), so a replay is bit-identical and a run of any length
does not drift. :meth:`Clock.advance` turns real (wall-clock) seconds into whole ticks with an
accumulator that keeps the remainder for the next call.
"""

from __future__ import annotations

import math

from ..errors import VartengError

# real seconds that are a whole number of ticks up to rounding (1/60 s added 60 times, say) must
# count as that whole number: the accumulator tolerates this much of a tick of rounding error
_TICK_EPS = 1e-9


class Clock:
    """A fixed-rate tick counter.

    ``rate``: ticks per second (Hz, > 0). ``tick``: ticks run so far (int). ``time``: seconds,
    exactly ``tick / rate``. ``dt``: seconds per tick.
    """

    __slots__ = ("rate", "dt", "tick", "_acc")

    def __init__(self, rate: float = 60.0):
        rate = float(rate)
        if not math.isfinite(rate) or rate <= 0:
            raise VartengError(f"clock rate must be a positive number of ticks per second, not {rate}")
        self.rate = rate
        self.dt = 1.0 / rate
        self.tick = 0
        self._acc = 0.0  # leftover real time, in ticks, always in [0, 1)

    @property
    def time(self) -> float:
        """Seconds since tick 0: ``tick / rate`` (exact division of the integer count)."""
        return self.tick / self.rate

    def time_of(self, tick: int) -> float:
        """Seconds of tick number ``tick``."""
        return tick / self.rate

    def ticks_in(self, seconds: float) -> int:
        """How many whole ticks :meth:`advance` would run for ``seconds`` now (does not advance)."""
        return self._split(seconds)[0]

    def _split(self, seconds: float) -> tuple[int, float]:
        seconds = float(seconds)
        if not math.isfinite(seconds) or seconds < 0:
            raise VartengError(f"cannot advance the clock by {seconds} s (needs a finite number >= 0)")
        acc = self._acc + seconds * self.rate
        n = math.floor(acc + _TICK_EPS)
        rest = acc - n
        return n, (rest if rest > 0.0 else 0.0)

    def consume(self, seconds: float) -> int:
        r"""Add ``seconds`` of real time to the accumulator and take out the whole ticks in it;
        returns their number without counting them (the caller runs and :meth:`step`\s them one
        by one, as the player does)."""
        n, self._acc = self._split(seconds)
        return n

    def advance(self, seconds: float) -> int:
        """Add ``seconds`` of real time; returns the number of whole ticks that elapsed (and counts
        them). The fraction of a tick left over is kept for the next call."""
        n = self.consume(seconds)
        self.tick += n
        return n

    def step(self, n: int = 1) -> int:
        """Count ``n`` ticks (the accumulator is untouched)."""
        n = int(n)
        if n < 0:
            raise VartengError(f"cannot step the clock by {n} ticks")
        self.tick += n
        return n

    def reset(self, tick: int = 0) -> None:
        self.tick = int(tick)
        self._acc = 0.0

    def __repr__(self) -> str:
        return f"<Clock {self.rate:g} Hz tick {self.tick} ({self.time:.4f} s)>"
