"""The limits policy: every number that reaches varteng, from a file or a call, has a bound.

A V-ART body has tens of joints, an action lasts seconds to minutes, a crowd has thousands of
bodies; none of the bounds below is anywhere near real use, and each one keeps the work that a
single number can cause bounded in time and memory (no tick that posts a million events, no
``1e308`` that becomes ``inf`` in a matrix, no noise table of ``1e12`` samples). Past a bound the
answer is a :class:`~varteng.errors.VartengError` — at load (naming the file and line) for a
number from a file, at the call (naming the argument) for a number from the API.

The bounds are plain module constants (``limits.MAX_SPEED``) collected in :data:`LIMITS`, from
which the README's table is generated (``python -m varteng.limits`` prints it; a test keeps the
two equal). The checking helpers:

- :func:`finite` — one API argument: a real number (not a string, ``None`` or a ``bool``),
  finite, within ``[lo, hi]``; returns it as a float;
- :func:`integer` — the same for a whole number;
- :func:`finite_array` — an array argument: numeric, every element finite and within bounds;
- :func:`in_file` — a number read from a file: the same checks, the error naming file and line.

This module imports nothing heavy (numpy only inside :func:`finite_array`), so any layer may use it.
"""

from __future__ import annotations

import math
import numbers
import os
from dataclasses import dataclass
from typing import Any

from .errors import FileFormatError, VartengError

KiB = 1024
MiB = 1024 * KiB


@dataclass(frozen=True)
class Limit:
    """One bound: its constant's ``name``, ``value``, ``unit`` and what it bounds."""

    name: str
    value: float
    unit: str
    what: str


LIMITS: list[Limit] = []


def _limit(name: str, value: Any, unit: str, what: str) -> Any:
    LIMITS.append(Limit(name, value, unit, what))
    return value


# -- time and playback ---------------------------------------------------------------------------
MIN_RATE = _limit("MIN_RATE", 0.01, "Hz", "lowest player tick rate (`Player(rate=)`, `Clock`)")
MAX_RATE = _limit("MAX_RATE", 100_000.0, "Hz", "highest player tick rate")
MAX_SPEED = _limit("MAX_SPEED", 1000.0, "×", "largest playback speed factor, argument (`play(speed=)`, "
                   "`set_speed`) or file (`speed=`), in absolute value; a file's speed is at least "
                   "1 / MAX_SPEED")
MAX_TIME = _limit("MAX_TIME", 1e6, "s", "largest time anywhere: key, marker and movement times in "
                  "files, `seek`, `offset`, `ttl`, `fade`, durations (about 11.6 days)")
MIN_INTERVAL = _limit("MIN_INTERVAL", 1e-6, "s", "shortest non-zero interval between two times "
                      "(a movement's `finalTime - initialTime`, a duration): shorter is an error, "
                      "so no division underflows")
MAX_ADVANCE_TICKS = _limit("MAX_ADVANCE_TICKS", 1_000_000, "ticks",
                           "most ticks one `step(n)` or `advance(seconds)` call may run")
MAX_EVENTS_PER_TICK = _limit("MAX_EVENTS_PER_TICK", 1000, "events",
                             "loop and marker events one action posts in one tick; past it one "
                             "summary event carries the count")
MAX_EVENT_QUEUE = _limit("MAX_EVENT_QUEUE", 100_000, "events",
                         "events kept for `poll_events()`; the oldest are dropped past it")
MAX_WEIGHT = _limit("MAX_WEIGHT", 1000.0, "", "largest blend weight (`play(weight=)`, `Handle.weight`, mask weights)")
MAX_PRIORITY = _limit("MAX_PRIORITY", 1_000_000, "", "largest priority in absolute value")
MAX_SEED = _limit("MAX_SEED", 2**63 - 1, "", "largest random seed (seeds are >= 0)")

# -- bodies and noise -----------------------------------------------------------------------------
MAX_BODIES = _limit("MAX_BODIES", 100_000, "bodies", "bodies of one `Player` (and `render --bodies`)")
MAX_BODY_DOFS = _limit("MAX_BODY_DOFS", 20_000_000, "DOFs",
                       "bodies × DOFs of one player (bounds its pose arrays, 160 MB in float64)")
MIN_NOISE_LENGTH = _limit("MIN_NOISE_LENGTH", 1e-3, "", "shortest `<noise length>` of a joint-mover action "
                          "(normalised time: a fraction of the movement, so at most 1000 sub-goals)")
MAX_NOISE_LENGTH = _limit("MAX_NOISE_LENGTH", 1e4, "", "longest `<noise length>` (past 1 it is one sub-goal)")
MAX_NOISE_AMPLITUDE = _limit("MAX_NOISE_AMPLITUDE", 1.0, "", "largest `<noise amplitude>` (positions are in [0, 1])")
MAX_NOISE_SAMPLES = _limit("MAX_NOISE_SAMPLES", 10_000_000, "samples",
                           "noise samples one compiled action may hold (bodies × movements × duration / length)")

MAX_SLOPE = _limit("MAX_SLOPE", 1e6, "1/s", "largest key slope or handle value (`in_slope`, `out_slope`, "
                   "`in_dv`, `out_dv`, range_sine `min`/`max`, joint-mover `overshoot`/`offset`) in absolute value")
MAX_SHAPE = _limit("MAX_SHAPE", 1000.0, "", "largest `tension`, `continuity` or `bias` in absolute value")

# -- geometry -------------------------------------------------------------------------------------
MAX_COORD = _limit("MAX_COORD", 1e6, "m", "largest coordinate in a scene: positions, pivots, "
                   "translations, matrix entries, sphere and cylinder sizes, OBJ vertices (1000 km)")
MAX_SCALE = _limit("MAX_SCALE", 1e6, "", "largest scale factor or matrix entry of a transform's linear part")
MAX_WORLD = _limit("MAX_WORLD", 1e12, "m", "largest bound of a world matrix entry a scene may reach in "
                   "any pose (the product of its transforms, checked at load)")
MAX_ANGLE = _limit("MAX_ANGLE", 1e4, "rad", "largest angle in absolute value: DOF ranges, comfort "
                   "ranges, modifier curves, `rotation` and `yaw`/`pitch`/`roll` values (degrees "
                   "are bounded by the same angle)")

# -- files ----------------------------------------------------------------------------------------
MAX_XML_BYTES = _limit("MAX_XML_BYTES", 64 * MiB, "bytes", "a scene or action XML file")
MAX_XML_TAGS = _limit("MAX_XML_TAGS", 2_000_000, "tags", "`<` characters in one XML file, counted "
                      "before parsing (so 60 MB of `<x/>` is refused before a tree grows)")
MAX_OBJ_BYTES = _limit("MAX_OBJ_BYTES", 32 * MiB, "bytes", "an OBJ mesh file")
MAX_MTL_BYTES = _limit("MAX_MTL_BYTES", 4 * MiB, "bytes", "an MTL material file")
MAX_GLTF_BYTES = _limit("MAX_GLTF_BYTES", 256 * MiB, "bytes",
                        "a glTF (`.gltf` JSON or `.glb`) file or one of its buffers")
MAX_BVH_BYTES = _limit("MAX_BVH_BYTES", 64 * MiB, "bytes", "a BVH motion file")
MAX_TOML_BYTES = _limit("MAX_TOML_BYTES", 1 * MiB, "bytes", "a TOML configuration file (dataset specs)")
MAX_JOINTS = _limit("MAX_JOINTS", 10_000, "joints", "joints of one scene")
MAX_NODES = _limit("MAX_NODES", 100_000, "nodes", "scene-graph nodes of one scene")
MAX_KEYS = _limit("MAX_KEYS", 2_000_000, "keys", "keys (DOF values in frames, DOF movements) of one action")
MAX_MARKERS = _limit("MAX_MARKERS", 100_000, "markers", "markers of one action")
MAX_MESH_VERTICES = _limit("MAX_MESH_VERTICES", 5_000_000, "vertices", "vertices of one scene's meshes together")

# -- output ---------------------------------------------------------------------------------------
MAX_RENDER_SIDE = _limit("MAX_RENDER_SIDE", 16384, "px", "width or height of a rendered image or editor screenshot")
MAX_FPS = _limit("MAX_FPS", 1000.0, "Hz", "frames per second of `render` and `bake`")
MAX_FRAMES = _limit("MAX_FRAMES", 1_000_000, "frames", "frames of one `render` or `bake` run")


# -- the time grid ---------------------------------------------------------------------------------
#: key times (keyframe keys, root keys, markers) are snapped to this grid, in seconds, on load, on
#: every edit and so on save: a key is found by its time, and 0.1 * 3 is 0.30000000000000004, so
#: times carry no float noise (written in shortest form: ``0.4125``, not ``0.41250000000000003``)
TIME_GRID = 1e-6
_GRID_STEPS = 1_000_000  # 1 / TIME_GRID, exact


def snap_time(t: float) -> float:
    """``t`` seconds on the :data:`TIME_GRID` (the nearest microsecond; ``-0.0`` becomes ``0.0``):
    ``round(t * 1e6) / 1e6``, the float whose shortest text has at most six decimals. A value that
    is not finite, or too large to have microseconds (beyond 1e15 s), is returned as it is (the
    range checks reject it elsewhere)."""
    t = float(t)
    if not abs(t) < 1e15:
        return t
    return round(t * _GRID_STEPS) / _GRID_STEPS + 0.0


# -- checking helpers -----------------------------------------------------------------------------
def _kind(value: object) -> str:
    if value is None:
        return "None"
    if isinstance(value, (str, bytes)):
        return f"{value!r} (a {type(value).__name__})"
    return f"a {type(value).__name__}"


def _is_real(value: object) -> bool:
    if isinstance(value, bool) or type(value).__name__ in ("bool", "bool_"):
        return False
    return isinstance(value, numbers.Real)


def range_text(lo: float | None, hi: float | None) -> str:
    """``between lo and hi``, ``>= lo`` or ``<= hi``."""
    if lo is not None and hi is not None:
        return f"between {lo:g} and {hi:g}"
    if lo is not None:
        return f">= {lo:g}"
    return f"<= {hi:g}"


def check_range(x: float, what: str, lo: float | None, hi: float | None) -> str | None:
    """The complaint about ``x`` (already a float) for ``what``, or None when it is finite and in
    ``[lo, hi]``."""
    if not math.isfinite(x):
        return f"{what} must be a finite number, not {x!r}"
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        return f"{what} must be {range_text(lo, hi)}, not {x:g}"
    return None


def finite(value: object, name: str, lo: float | None = None, hi: float | None = None) -> float:
    """``value`` as a float, checked: a real number (not a string, ``None`` or a ``bool``),
    finite, and within ``[lo, hi]`` when those are given.

    Raises :class:`VartengError` naming the argument ``name``:
    ``speed must be between -1000 and 1000, not 1e+16``.
    """
    if not _is_real(value):
        raise VartengError(f"{name} must be a number, not {_kind(value)}")
    try:
        x = float(value)  # type: ignore[arg-type]
    except (OverflowError, ValueError):  # a huge int or Fraction
        raise VartengError(f"{name} must be {range_text(lo, hi) if (lo, hi) != (None, None) else 'a finite number'}, "
                           f"not {value!r:.40}") from None
    bad = check_range(x, name, lo, hi)
    if bad:
        raise VartengError(bad)
    return x


def integer(value: object, name: str, lo: int | None = None, hi: int | None = None) -> int:
    """``value`` as an int, checked: a whole number (an int, or a float with no fraction; not a
    string, ``None`` or a ``bool``) within ``[lo, hi]``. Raises :class:`VartengError` naming ``name``."""
    if not _is_real(value):
        raise VartengError(f"{name} must be a whole number, not {_kind(value)}")
    if isinstance(value, numbers.Integral):
        i = int(value)
    else:
        x = float(value)  # type: ignore[arg-type]
        if not math.isfinite(x) or x != math.floor(x):
            raise VartengError(f"{name} must be a whole number, not {x!r}")
        i = int(x)
    if (lo is not None and i < lo) or (hi is not None and i > hi):
        raise VartengError(f"{name} must be a whole number {range_text(lo, hi)}, not {i}")
    return i


def finite_array(value: object, name: str, lo: float | None = None, hi: float | None = None,
                 shape: tuple[int, ...] | None = None) -> Any:
    """``value`` as a float64 numpy array, checked: numeric (no strings, objects, ``None``),
    every element finite and within ``[lo, hi]``, and of ``shape`` when given (``-1`` matches
    any length). Raises :class:`VartengError` naming ``name``."""
    import numpy as np

    if isinstance(value, (str, bytes)) or value is None:
        raise VartengError(f"{name} must be numbers, not {_kind(value)}")
    try:
        raw = np.asarray(value)
    except (ValueError, TypeError) as e:
        raise VartengError(f"{name} must be an array of numbers ({e})") from None
    if raw.dtype.kind not in "iuf":
        raise VartengError(f"{name} must be real numbers, not an array of {raw.dtype}")
    arr = raw.astype(np.float64)
    if shape is not None and (arr.ndim != len(shape) or any(
            s not in (-1, n) for s, n in zip(shape, arr.shape, strict=True))):
        want = "(" + ", ".join("n" if s == -1 else str(s) for s in shape) + ")"
        raise VartengError(f"{name} must have shape {want}, not {arr.shape}")
    if arr.size:
        if not np.all(np.isfinite(arr)):
            raise VartengError(f"{name} must be finite (it holds NaN or infinity)")
        if lo is not None and float(arr.min()) < lo or hi is not None and float(arr.max()) > hi:
            raise VartengError(f"{name} must be {range_text(lo, hi)} (it holds "
                               f"{float(arr.min()):g} .. {float(arr.max()):g})")
    return arr


def in_file(value: float | str, what: str, file: str | os.PathLike[str] | None, line: int | None,
            lo: float | None = None, hi: float | None = None) -> float:
    """A number read from a file (text or float), checked finite and within ``[lo, hi]``.

    Raises :class:`FileFormatError` naming ``file`` and ``line``:
    ``walk.xml:12: speed='1e16' must be between -1000 and 1000``.
    """
    text = value if isinstance(value, str) else None
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise FileFormatError(f"{what}='{value}' is not a number", file, line) from None
    shown = f"{what}='{text.strip()}'" if text is not None else f"{what}={x:g}"
    if not math.isfinite(x):
        raise FileFormatError(f"{shown} is not a finite number", file, line)
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        raise FileFormatError(f"{shown} must be {range_text(lo, hi)}", file, line)
    return x


def table_markdown() -> str:
    """The README's table of limits (``python -m varteng.limits`` prints it)."""
    rows = ["| limit | bound | what it bounds |", "|---|---|---|"]
    for lim in LIMITS:
        v = lim.value
        if lim.unit == "bytes":
            shown = f"{v // MiB} MiB" if v >= MiB else f"{v // KiB} KiB"
        elif isinstance(v, int):
            shown = f"{v:,}".replace(",", " ") + (f" {lim.unit}" if lim.unit else "")
        else:
            shown = f"{v:g}" + (f" {lim.unit}" if lim.unit else "")
        rows.append(f"| `{lim.name}` | {shown} | {lim.what} |")
    return "\n".join(rows)


if __name__ == "__main__":  # pragma: no cover
    print(table_markdown())
