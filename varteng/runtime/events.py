"""Loop and marker events of one action over one tick, counted in closed form.

An action time interval (lo, hi] may hold any number of loop ends and marker passes (a speed of
1000 on a short cycle, a jump forward): they are counted with floor divisions, never one by
one, and at most ``cap`` of them are listed (the earliest, in action-time order); the rest are
only counted. The work is bounded by ``cap`` and the number of markers, whatever the interval.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Passed:
    """What an action time interval holds: ``listed`` [(action time s, kind ``loop`` or
    ``marker``, marker name or None, pass number)] in time order (a marker at the end of a pass
    before the loop that follows it), ``loops`` loop ends in all, ``unlisted`` events counted
    but not listed (past the cap)."""

    listed: list[tuple[float, str, str | None, int]]
    loops: int
    unlisted: int


@dataclass(frozen=True)
class _Stream:
    """Instants ``first + k × period`` for k in [k0, k1]; ``rank`` orders equal instants."""

    first: float
    period: float
    k0: int
    k1: int
    rank: int
    kind: str
    name: str | None

    @property
    def count(self) -> int:
        return max(self.k1 - self.k0 + 1, 0)

    def items(self) -> Iterator[tuple[float, int, str, str | None, int]]:
        for k in range(self.k0, self.k1 + 1):
            yield (self.first + k * self.period, self.rank, self.kind, self.name, k)


def _floor(x: float) -> int:
    return math.floor(x) if math.isfinite(x) else (-(2 ** 62) if x < 0 else 2 ** 62)


def _passes(first: float, period: float, lo: float, hi: float) -> tuple[int, int]:
    """k range of the instants ``first + k period`` in (lo, hi] (k0 > k1: none)."""
    k0 = _floor((lo - first) / period) + 1
    k1 = _floor((hi - first) / period)
    # rounding at the ends: the instants themselves decide
    if first + (k0 - 1) * period > lo:
        k0 -= 1
    if first + k0 * period <= lo:
        k0 += 1
    if first + (k1 + 1) * period <= hi:
        k1 += 1
    if first + k1 * period > hi:
        k1 -= 1
    return k0, k1


def _marker_streams(name: str, m: float, T: float, loop: str, lo: float, hi: float) -> list[_Stream]:
    if T <= 0:
        return [_Stream(0.0, 1.0, 0, 0, 0, "marker", name)] if lo < 0 <= hi else []
    if loop == "once":
        return [_Stream(m, 1.0, 0, 0, 0, "marker", name)] if lo < m <= hi else []
    period = T if loop == "repeat" else 2 * T
    # ping-pong passes forward at m + 2kT and back at 2T - m + 2kT (an end once per bounce)
    firsts = (m,) if loop == "repeat" or m in (0.0, T) else (m, 2 * T - m)
    out = []
    for first in firsts:
        k0, k1 = _passes(first, period, lo, hi)
        if k1 >= k0:
            out.append(_Stream(first, period, k0, k1, 0, "marker", name))
    return out


def passed(prev: float | None, now: float, length: float, loop: str, markers: Sequence[tuple[str, float]],
           cap: int) -> Passed:
    """Loop ends and marker passes of an action of ``length`` s and loop mode ``loop`` while its
    time went from ``prev`` (None: it has just started, so a marker at 0 counts) to ``now`` (s).
    ``markers``: (name, time s). At most ``cap`` events are listed."""
    T = length
    streams: list[_Stream] = []
    if T > 0 and prev is not None and now > prev and loop != "once":
        k0 = _floor(max(prev, 0.0) / T) + 1
        k1 = _floor(now / T)
        if k1 >= k0:
            streams.append(_Stream(0.0, T, k0, k1, 1, "loop", None))
    if markers and now >= 0:
        lo = -1e-12 if prev is None or prev < 0 else prev
        for name, m in markers:
            streams.extend(_marker_streams(name, m, T, loop, lo, now))
    total = sum(s.count for s in streams)
    loops = sum(s.count for s in streams if s.kind == "loop")
    merged = heapq.merge(*(s.items() for s in streams), key=lambda e: (e[0], e[1]))
    listed = [(at, kind, name, k) for at, _, kind, name, k in itertools.islice(merged, max(cap, 0))]
    return Passed(listed, loops, total - len(listed))
