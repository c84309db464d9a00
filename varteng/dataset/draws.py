"""What each frame shows, drawn from the spec's seed and the frame's index alone.

:func:`frame_setup` gives the :class:`FrameSetup` of frame ``i``: its scene, its bodies (actions,
mixes, times, placement, heading), its camera and its light. Every draw comes from a generator
seeded with ``(seed, i)`` (``numpy.random.SeedSequence``), never from a generator shared between
frames, so a frame is the same whichever worker renders it and in whatever order.

Random times never repeat: frame ``i`` of ``random`` sampling is at tick ``perm(i)`` of a
pseudo-random permutation of the ticks in ``[0, duration × rate]`` keyed by the seed (a small
Feistel network with cycle walking), so the times are distinct by construction, each is computed
from ``i`` alone, and the first N frames are the same whatever the number of frames asked for.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from .spec import Spec

_SETUP, _TAKE = 1, 0  # first words of the seed sequences: per-frame set-up, the every_tick take


@dataclass(frozen=True)
class BodyDraw:
    """One body: ``actions`` ((action index, weight), ...) — the first at weight 1 - w of a mix,
    the mixed-in second at w — ``time`` seconds into them, placed at ``position`` (x, z) metres
    with ``heading`` degrees of yaw about +Y."""

    actions: tuple[tuple[int, float], ...]
    time: float
    position: tuple[float, float]
    heading: float


@dataclass(frozen=True)
class FrameSetup:
    """Everything frame ``index`` shows: ``scene`` (index into the spec's scenes), ``bodies``,
    the camera (``azimuth``/``elevation`` degrees, ``distance`` metres, ``focal_length`` mm,
    ``target`` (3,) metres) and the light (key ``light_intensity``, ``light_azimuth``/
    ``light_elevation`` degrees, ``ambient``, ``background`` RGB 0-1)."""

    index: int
    time: float
    scene: int
    bodies: tuple[BodyDraw, ...]
    azimuth: float
    elevation: float
    distance: float
    focal_length: float
    target: tuple[float, float, float]
    light_intensity: float
    light_azimuth: float
    light_elevation: float
    ambient: float
    background: tuple[float, float, float]


def _u(rng: np.random.Generator, r: tuple[float, float]) -> float:
    lo, hi = r
    return float(lo) if lo == hi else float(rng.uniform(lo, hi))


def _weighted(rng: np.random.Generator, weights: np.ndarray) -> int:
    if len(weights) == 1:
        return 0
    c = np.cumsum(weights)
    return int(min(np.searchsorted(c, rng.uniform(0, c[-1]), side="right"), len(weights) - 1))


def _positions(rng: np.random.Generator, n: int, radius: float, sep: float) -> list[tuple[float, float]]:
    """``n`` points in a disc of ``radius`` at least ``sep`` apart where a bounded number of
    draws finds them (the spec check keeps the packing loose); the first body of a frame with
    radius 0 stands at the origin."""
    out: list[tuple[float, float]] = []
    for _ in range(n):
        best, best_d = (0.0, 0.0), -1.0
        for _attempt in range(64):
            r = radius * math.sqrt(rng.uniform(0, 1))
            a = rng.uniform(0, 2 * math.pi)
            p = (r * math.cos(a), r * math.sin(a))
            d = min((math.dist(p, q) for q in out), default=math.inf)
            if d >= sep:
                best = p
                break
            if d > best_d:
                best, best_d = p, d
        out.append(best)
    return out


def _bodies(rng: np.random.Generator, spec: Spec, time: float) -> tuple[BodyDraw, ...]:
    n = int(rng.integers(spec.bodies[0], spec.bodies[1] + 1))
    weights = np.array([a.weight for a in spec.actions])
    pos = _positions(rng, n, spec.placement_radius, spec.min_separation)
    out = []
    for b in range(n):
        first = _weighted(rng, weights)
        acts: tuple[tuple[int, float], ...] = ((first, 1.0),)
        if spec.mix_probability > 0 and rng.uniform(0, 1) < spec.mix_probability:
            w = _u(rng, spec.mix_weight)
            acts = ((first, 1.0 - w), (_weighted(rng, weights), w))
        # body 0 is at the frame's time; the others at a phase of their own
        t = time if b == 0 else time + float(rng.uniform(0, max(spec.duration, 1.0)))
        out.append(BodyDraw(acts, t, pos[b], _u(rng, spec.heading)))
    return tuple(out)


def _setup(rng: np.random.Generator, spec: Spec, index: int, time: float) -> FrameSetup:
    scene = _weighted(rng, np.array([s.weight for s in spec.scenes]))
    bodies = _bodies(rng, spec, time)
    c, li = spec.camera, spec.lighting
    j = c.look_at_jitter
    target = tuple(float(x + (rng.uniform(-j, j) if j else 0.0)) for x in c.look_at)
    lo, hi = np.asarray(li.background[0]), np.asarray(li.background[1])
    bg = tuple(float(x) for x in lo + (hi - lo) * rng.uniform(0, 1, 3))
    return FrameSetup(index=index, time=time, scene=scene, bodies=bodies,
                      azimuth=_u(rng, c.azimuth), elevation=_u(rng, c.elevation), distance=_u(rng, c.distance),
                      focal_length=_u(rng, c.focal_length), target=target,  # type: ignore[arg-type]
                      light_intensity=_u(rng, li.intensity), light_azimuth=_u(rng, li.azimuth),
                      light_elevation=_u(rng, li.elevation), ambient=_u(rng, li.ambient),
                      background=bg)  # type: ignore[arg-type]


def frame_setup(spec: Spec, index: int) -> FrameSetup:
    """The set-up of frame ``index`` (0 ≤ index < spec.frames) of ``spec``: a function of the
    spec, its seed and ``index`` only."""
    if spec.mode == "every_tick":
        time = index / spec.rate
        take = _setup(np.random.default_rng([spec.seed, _TAKE]), spec, 0, 0.0)
        bodies = tuple(BodyDraw(b.actions, b.time + time, b.position, b.heading) for b in take.bodies)
        return FrameSetup(**{**take.__dict__, "index": index, "time": time, "bodies": bodies})
    n_ticks = int(spec.duration * spec.rate) + 1
    time = permute(index, n_ticks, spec.seed) / spec.rate
    return _setup(np.random.default_rng([spec.seed, _SETUP, index]), spec, index, time)


def _round(x: int, half: int, key: bytes, r: int) -> int:
    h = hashlib.blake2b(x.to_bytes(8, "little"), key=key, digest_size=8, person=bytes([r]) * 16)
    return int.from_bytes(h.digest(), "little") & ((1 << half) - 1)


def permute(i: int, n: int, seed: int) -> int:
    """Position of ``i`` in a pseudo-random permutation of ``range(n)`` keyed by ``seed``: a
    bijection (distinct ``i`` give distinct results), computed from ``i`` alone."""
    if not 0 <= i < n:
        raise ValueError(f"index {i} outside 0..{n - 1}")
    if n == 1:
        return 0
    bits = max(2, (n - 1).bit_length())
    bits += bits % 2
    half = bits // 2
    key = seed.to_bytes(8, "little")
    mask = (1 << half) - 1
    x = i
    while True:  # cycle walking: the domain is under 4n, so a few rounds on average
        left, right = x >> half, x & mask
        for r in range(4):
            left, right = right, left ^ _round(right, half, key, r)
        x = (left << half) | right
        if x < n:
            return x
