"""The dataset spec: a TOML file (read with the standard library's :mod:`tomllib`) checked in full
before anything is rendered. Every error names the TOML key it is about, and the line where the
file shows it (``ds.toml:14: camera.resolution: width -640 must be 1..8192 pixels``).

A range is a number (fixed) or ``[low, high]`` (drawn uniformly). Units: metres, degrees,
seconds, pixels, millimetres for the lens. Every key is optional except ``actions``::

    seed = 0                  # every random draw comes from (seed, frame index)
    frames = 240              # frames in the dataset (--frames overrides)
    shard_frames = 60         # frames per shard (the unit of work of a worker)
    rate = 60                 # ticks per second of the player (every_tick sampling steps by one)

    [[scenes]]                # the bodies: "humanoid" (built in) or a V-ART scene file
    file = "humanoid"         # paths are relative to the spec file
    weight = 1                # how often a frame uses this scene (when there are several)

    [[actions]]               # what the bodies do: built-ins (walk, rest) or action files
    name = "walk"             # a built-in ...
    weight = 3                # how often a body plays it
    [[actions]]
    file = "actions/wave.xml" # ... or a file (any format varteng.load_action reads)
    speed = 1.0

    [mix]                     # a body blends a second action over its first with this chance
    probability = 0.25
    weight = [0.3, 0.7]       # the second action's share

    [bodies]
    count = [1, 3]            # bodies in a frame
    radius = 1.5              # placed on a disc of this radius around the origin (metres)
    min_separation = 0.8      # between two bodies' roots (metres)
    heading = [0, 360]        # yaw about +Y (degrees; 0 faces +Z)

    [camera]
    resolution = [640, 480]   # pixels
    azimuth = [0, 360]        # orbit around the look-at point (degrees, 0 on +Z)
    elevation = [5, 30]       # above the horizon (degrees)
    distance = [4, 7]         # eye to look-at point (metres)
    focal_length = [28, 50]   # millimetres, on a sensor_width-wide sensor (horizontal)
    sensor_width = 36         # millimetres
    look_at = [0, 0.9, 0]     # metres
    look_at_jitter = 0.15     # metres, drawn per axis in [-j, j]

    [lighting]
    intensity = [0.6, 1.1]    # key light
    azimuth = [0, 360]        # key light direction (degrees)
    elevation = [25, 75]
    ambient = [0.15, 0.35]
    background = [[0.55, 0.6, 0.65], [0.9, 0.92, 0.95]]   # RGB (0-1) range: low, high

    [sampling]
    mode = "random"           # random: each frame its own set-up and time, times never repeat
                              # every_tick: one continuous take, frame i at tick i
    duration = 8.0            # seconds of motion random times are drawn from

    [labels]
    depth_scale = 0.001       # metres per unit of the 16-bit depth PNG
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .. import limits
from ..errors import VartengError

BUILTIN_ACTIONS = ("rest", "walk")
MAX_FRAMES = limits.MAX_FRAMES
MAX_SHARD_FRAMES = 100_000
MAX_BODIES = 64  # bodies in one frame: a crowd this size already hides most keypoints
MAX_RESOLUTION = 8192  # what an offscreen surface takes (varteng.render.context.MAX_SIZE)
MAX_DISTANCE = 50.0  # metres: keeps every body within the 16-bit depth range at 1 mm
MAX_SPEC_BYTES = limits.MAX_TOML_BYTES
MAX_DURATION = limits.MAX_TIME
Range = tuple[float, float]


@dataclass(frozen=True)
class SceneSpec:
    """``source``: ``"humanoid"`` or a resolved scene path; ``weight`` > 0."""

    source: str
    weight: float = 1.0


@dataclass(frozen=True)
class ActionSpec:
    """A built-in (``name``) or a file (``path``, resolved), drawn with ``weight``, played at
    ``speed`` × its own speed. ``label`` is what the labels call it."""

    label: str
    name: str | None = None
    path: str | None = None
    weight: float = 1.0
    speed: float = 1.0


@dataclass(frozen=True)
class CameraSpec:
    resolution: tuple[int, int] = (640, 480)
    azimuth: Range = (0.0, 360.0)
    elevation: Range = (5.0, 30.0)
    distance: Range = (4.0, 7.0)
    focal_length: Range = (35.0, 35.0)
    sensor_width: float = 36.0
    look_at: tuple[float, float, float] = (0.0, 0.9, 0.0)
    look_at_jitter: float = 0.0


@dataclass(frozen=True)
class LightingSpec:
    intensity: Range = (0.8, 0.8)
    azimuth: Range = (-30.0, -30.0)
    elevation: Range = (50.0, 50.0)
    ambient: Range = (0.25, 0.25)
    background: tuple[tuple[float, float, float], tuple[float, float, float]] = ((0.80, 0.83, 0.87),
                                                                              (0.80, 0.83, 0.87))


@dataclass(frozen=True)
class Spec:
    """A checked dataset spec (see the module doc for every field). ``path``: the TOML file, or
    None for a spec given as a dict."""

    actions: tuple[ActionSpec, ...]
    scenes: tuple[SceneSpec, ...] = (SceneSpec("humanoid"),)
    seed: int = 0
    frames: int = 240
    shard_frames: int = 60
    rate: float = 60.0
    mix_probability: float = 0.0
    mix_weight: Range = (0.5, 0.5)
    bodies: tuple[int, int] = (1, 1)
    placement_radius: float = 0.0
    min_separation: float = 0.0
    heading: Range = (0.0, 0.0)
    camera: CameraSpec = field(default_factory=CameraSpec)
    lighting: LightingSpec = field(default_factory=LightingSpec)
    mode: str = "random"
    duration: float = 8.0
    depth_scale: float = 0.001
    path: str | None = None

    @property
    def n_shards(self) -> int:
        return -(-self.frames // self.shard_frames)

    def shard_range(self, shard: int) -> range:
        """Frame indices of ``shard``."""
        lo = shard * self.shard_frames
        return range(lo, min(lo + self.shard_frames, self.frames))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of every field (written beside the dataset; ``--resume`` compares it)."""
        d = asdict(self)
        d.pop("path")
        return d

    def replace(self, **changes) -> Spec:
        """A copy with ``changes`` (e.g. ``frames``, ``seed``), checked again."""
        from dataclasses import replace

        s = replace(self, **changes)
        _check_counts(s, _Where("", None))
        return s


class _Where:
    """Turns a key path into ``file:line: key: message`` errors (the line found by scanning the
    TOML text for the key under its table; None when it cannot be told)."""

    def __init__(self, text: str, path: str | None):
        self.lines = text.splitlines()
        self.path = path

    def line(self, key: str) -> int | None:
        m = re.fullmatch(r"([A-Za-z_]+)(?:\[(\d+)\])?(?:\.([A-Za-z_]+))?", key)
        if not m:
            return None
        top, idx, leaf = m.group(1), int(m.group(2) or 0), m.group(3)
        header = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\-]+)\s*\]")
        current, seen, head_line, inline = None, {}, None, None
        for i, ln in enumerate(self.lines, 1):
            h = header.match(ln)
            if h:
                current = h.group(1)
                seen[current] = seen.get(current, -1) + 1
                if current == top and seen[current] == idx:
                    head_line = i
                    if leaf is None:
                        return i
                continue
            if current is None and re.match(rf"^\s*{re.escape(top)}\s*=", ln):
                inline = i
                if leaf is None:
                    return i
            elif leaf and current == top and seen[current] == idx and re.match(rf"^\s*{re.escape(leaf)}\s*=", ln):
                return i
        return head_line or inline

    def error(self, key: str, message: str) -> VartengError:
        return VartengError(f"{key}: {message}", self.path, self.line(key) if self.path else None)


def _num(w: _Where, key: str, v: Any, lo: float | None = None, hi: float | None = None,
         integer: bool = False) -> float:
    """A number of the spec checked by :mod:`varteng.limits` (real, finite, in [lo, hi]); the
    error names the key and its line."""
    try:
        if integer:
            if isinstance(v, float):
                raise VartengError(f"{key} must be a whole number, not {v!r}")
            return float(limits.integer(v, key, None if lo is None else int(lo), None if hi is None else int(hi)))
        return limits.finite(v, key, lo, hi)
    except VartengError as e:
        raise w.error(key, e.message.removeprefix(key).lstrip()) from None


def _range(w: _Where, key: str, v: Any, lo: float | None = None, hi: float | None = None) -> Range:
    if isinstance(v, list):
        if len(v) != 2:
            raise w.error(key, f"a range is a number or [low, high], not a list of {len(v)}")
        a = _num(w, key, v[0], lo, hi)
        b = _num(w, key, v[1], lo, hi)
        if a > b:
            raise w.error(key, f"low {v[0]!r} is above high {v[1]!r}")
        return (a, b)
    x = _num(w, key, v, lo, hi)
    return (x, x)


def _table(w: _Where, key: str, v: Any, allowed: set[str]) -> dict:
    if not isinstance(v, dict):
        raise w.error(key, f"expected a table, not {type(v).__name__}")
    for k in v:
        if k not in allowed:
            raise w.error(f"{key}.{k}" if key else k, f"unknown key (expected one of {', '.join(sorted(allowed))})")
    return v


def _vec3(w: _Where, key: str, v: Any, lo: float | None = None, hi: float | None = None) -> tuple[float, ...]:
    if not isinstance(v, list) or len(v) != 3:
        raise w.error(key, f"expected [x, y, z], not {v!r}")
    return tuple(_num(w, key, x, lo, hi) for x in v)


TOP_KEYS = {"seed", "frames", "shard_frames", "rate", "scenes", "actions", "mix", "bodies", "camera",
            "lighting", "sampling", "labels"}


def load_spec(path: str | Path) -> Spec:
    """Read and check the spec in the TOML file ``path``; relative file names in it are relative
    to its folder. Raises :class:`VartengError` naming the key (and line) of the first problem."""
    from ..files import read_bytes_bounded

    p = Path(path)
    raw = read_bytes_bounded(p, MAX_SPEC_BYTES, what="dataset spec")
    try:
        text = raw.decode("utf-8")
        data = tomllib.loads(text)
    except UnicodeDecodeError:
        raise VartengError("the spec is not UTF-8 text", p) from None
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"line (\d+)", str(e))
        raise VartengError(f"not valid TOML ({e})", p, int(m.group(1)) if m else None) from None
    return parse_spec(data, base=p.parent, text=text, path=str(p))


def parse_spec(data: dict, base: str | Path = ".", text: str = "", path: str | None = None) -> Spec:
    """Check a spec given as a dict (what :func:`tomllib.load` returns); ``base`` is the folder
    relative file names are resolved against."""
    w = _Where(text, path)
    _table(w, "", data, TOP_KEYS)
    base = Path(base)
    kw: dict[str, Any] = {"path": path}
    if "seed" in data:
        kw["seed"] = int(_num(w, "seed", data["seed"], 0, limits.MAX_SEED, integer=True))
    if "frames" in data:
        kw["frames"] = int(_num(w, "frames", data["frames"], 1, MAX_FRAMES, integer=True))
    if "shard_frames" in data:
        kw["shard_frames"] = int(_num(w, "shard_frames", data["shard_frames"], 1, MAX_SHARD_FRAMES, integer=True))
    if "rate" in data:
        kw["rate"] = _num(w, "rate", data["rate"], 1, limits.MAX_FPS)
    kw["scenes"] = _scenes(w, data.get("scenes", [{"file": "humanoid"}]), base)
    if "actions" not in data:
        raise w.error("actions", "the spec names no actions (add an [[actions]] table, e.g. name = \"walk\")")
    kw["actions"] = _actions(w, data["actions"], base)
    mix = _table(w, "mix", data.get("mix", {}), {"probability", "weight"})
    if "probability" in mix:
        kw["mix_probability"] = _num(w, "mix.probability", mix["probability"], 0, 1)
    if "weight" in mix:
        kw["mix_weight"] = _range(w, "mix.weight", mix["weight"], 0, 1)
    kw.update(_bodies(w, data.get("bodies", {})))
    kw["camera"] = _camera(w, data.get("camera", {}))
    kw["lighting"] = _lighting(w, data.get("lighting", {}))
    samp = _table(w, "sampling", data.get("sampling", {}), {"mode", "duration"})
    if "mode" in samp:
        if samp["mode"] not in ("random", "every_tick"):
            raise w.error("sampling.mode", f"unknown mode {samp['mode']!r} (expected \"random\" or \"every_tick\")")
        kw["mode"] = samp["mode"]
    if "duration" in samp:
        kw["duration"] = _num(w, "sampling.duration", samp["duration"], 0, MAX_DURATION)
    labels = _table(w, "labels", data.get("labels", {}), {"depth_scale"})
    if "depth_scale" in labels:
        kw["depth_scale"] = _num(w, "labels.depth_scale", labels["depth_scale"], 1e-5, 1.0)
    spec = Spec(**kw)
    _check_counts(spec, w)
    return spec


def _check_counts(spec: Spec, w: _Where) -> None:
    """Checks that tie several keys together (also run after --frames / --seed overrides)."""
    if spec.mode == "random" and spec.frames > int(spec.duration * spec.rate) + 1:
        raise w.error("sampling.duration", f"{spec.frames} frames at distinct times need at least "
                      f"{(spec.frames - 1) / spec.rate:g} s of motion at rate {spec.rate:g} "
                      f"(got {spec.duration:g} s)")
    if not 1 <= spec.frames <= MAX_FRAMES:
        raise w.error("frames", f"{spec.frames} is out of range 1..{MAX_FRAMES}")
    if not 0 <= spec.seed <= limits.MAX_SEED:
        raise w.error("seed", f"{spec.seed} is out of range 0..{limits.MAX_SEED}")


def _scenes(w: _Where, v: Any, base: Path) -> tuple[SceneSpec, ...]:
    if not isinstance(v, list) or not v:
        raise w.error("scenes", "expected a non-empty array of [[scenes]] tables")
    out = []
    for i, s in enumerate(v):
        key = f"scenes[{i}]"
        if isinstance(s, str):
            s = {"file": s}
        _table(w, key, s, {"file", "weight"})
        if "file" not in s or not isinstance(s["file"], str):
            raise w.error(f"{key}.file", "expected \"humanoid\" or a scene file name")
        src = s["file"]
        if src != "humanoid":
            fp = (base / src).resolve()
            if not fp.is_file():
                raise w.error(f"{key}.file", f"no scene file '{src}' (relative to the spec's folder)")
            src = str(fp)
        weight = _num(w, f"{key}.weight", s.get("weight", 1.0), 0)
        if weight <= 0:
            raise w.error(f"{key}.weight", "must be > 0")
        out.append(SceneSpec(src, weight))
    return tuple(out)


def _actions(w: _Where, v: Any, base: Path) -> tuple[ActionSpec, ...]:
    if not isinstance(v, list) or not v:
        raise w.error("actions", "expected a non-empty array of [[actions]] tables")
    out = []
    for i, a in enumerate(v):
        key = f"actions[{i}]"
        _table(w, key, a, {"name", "file", "weight", "speed"})
        if ("name" in a) == ("file" in a):
            raise w.error(key, "give either name = (a built-in: " + ", ".join(BUILTIN_ACTIONS) + ") or file =")
        weight = _num(w, f"{key}.weight", a.get("weight", 1.0), 0)
        if weight <= 0:
            raise w.error(f"{key}.weight", "must be > 0")
        speed = _num(w, f"{key}.speed", a.get("speed", 1.0), 0, limits.MAX_SPEED)
        if "name" in a:
            name = a["name"]
            if name not in BUILTIN_ACTIONS:
                raise w.error(f"{key}.name", f"unknown action {name!r} (built-ins: {', '.join(BUILTIN_ACTIONS)}; "
                              "use file = for an action file)")
            out.append(ActionSpec(label=name, name=name, weight=weight, speed=speed))
        else:
            f = a["file"]
            if not isinstance(f, str):
                raise w.error(f"{key}.file", f"expected a file name, not {f!r}")
            fp = (base / f).resolve()
            if not fp.is_file():
                raise w.error(f"{key}.file", f"no action file '{f}' (relative to the spec's folder)")
            out.append(ActionSpec(label=Path(f).stem, path=str(fp), weight=weight, speed=speed))
    return tuple(out)


def _bodies(w: _Where, v: Any) -> dict[str, Any]:
    b = _table(w, "bodies", v, {"count", "radius", "min_separation", "heading"})
    kw: dict[str, Any] = {}
    if "count" in b:
        lo, hi = _range(w, "bodies.count", b["count"], 1, MAX_BODIES)
        if lo != int(lo) or hi != int(hi):
            raise w.error("bodies.count", "counts are whole numbers")
        kw["bodies"] = (int(lo), int(hi))
    if "radius" in b:
        kw["placement_radius"] = _num(w, "bodies.radius", b["radius"], 0, 100)
    if "min_separation" in b:
        kw["min_separation"] = _num(w, "bodies.min_separation", b["min_separation"], 0, 100)
    if "heading" in b:
        kw["heading"] = _range(w, "bodies.heading", b["heading"], -3600, 3600)
    n = kw.get("bodies", (1, 1))[1]
    r, sep = kw.get("placement_radius", 0.0), kw.get("min_separation", 0.0)
    if n > 1 and sep > 0 and (r + sep / 2) ** 2 < n * (sep / 2) ** 2 * 1.3:
        # discs of diameter sep packed in a disc of radius r + sep/2 (with room to spare for a draw)
        raise w.error("bodies.min_separation", f"{n} bodies {sep:g} m apart do not fit a disc of radius {r:g} m")
    return kw


CAMERA_KEYS = {"resolution", "azimuth", "elevation", "distance", "focal_length", "sensor_width", "look_at",
               "look_at_jitter"}


def _camera(w: _Where, v: Any) -> CameraSpec:
    c = _table(w, "camera", v, CAMERA_KEYS)
    kw: dict[str, Any] = {}
    if "resolution" in c:
        r = c["resolution"]
        if not isinstance(r, list) or len(r) != 2:
            raise w.error("camera.resolution", f"expected [width, height], not {r!r}")
        for name, x in zip(("width", "height"), r, strict=True):
            if isinstance(x, bool) or not isinstance(x, int) or not 1 <= x <= MAX_RESOLUTION:
                raise w.error("camera.resolution", f"{name} {x!r} must be a whole number of pixels in "
                              f"1..{MAX_RESOLUTION}")
        kw["resolution"] = (int(r[0]), int(r[1]))
    if "azimuth" in c:
        kw["azimuth"] = _range(w, "camera.azimuth", c["azimuth"], -3600, 3600)
    if "elevation" in c:
        kw["elevation"] = _range(w, "camera.elevation", c["elevation"], -89, 89)
    if "distance" in c:
        kw["distance"] = _range(w, "camera.distance", c["distance"], 0, MAX_DISTANCE)
        if kw["distance"][0] <= 0:
            raise w.error("camera.distance", "must be > 0 metres")
    if "focal_length" in c:
        kw["focal_length"] = _range(w, "camera.focal_length", c["focal_length"], 1, 2000)
    if "sensor_width" in c:
        kw["sensor_width"] = _num(w, "camera.sensor_width", c["sensor_width"], 1, 200)
    if "look_at" in c:
        kw["look_at"] = _vec3(w, "camera.look_at", c["look_at"], -100, 100)
    if "look_at_jitter" in c:
        kw["look_at_jitter"] = _num(w, "camera.look_at_jitter", c["look_at_jitter"], 0, 10)
    return CameraSpec(**kw)


def _lighting(w: _Where, v: Any) -> LightingSpec:
    c = _table(w, "lighting", v, {"intensity", "azimuth", "elevation", "ambient", "background"})
    kw: dict[str, Any] = {}
    if "intensity" in c:
        kw["intensity"] = _range(w, "lighting.intensity", c["intensity"], 0, 10)
    if "azimuth" in c:
        kw["azimuth"] = _range(w, "lighting.azimuth", c["azimuth"], -3600, 3600)
    if "elevation" in c:
        kw["elevation"] = _range(w, "lighting.elevation", c["elevation"], -90, 90)
    if "ambient" in c:
        kw["ambient"] = _range(w, "lighting.ambient", c["ambient"], 0, 10)
    if "background" in c:
        bg = c["background"]
        if isinstance(bg, list) and len(bg) == 3 and not isinstance(bg[0], list):
            bg = [bg, bg]
        if not isinstance(bg, list) or len(bg) != 2:
            raise w.error("lighting.background", "expected an RGB colour [r, g, b] or a range [[r, g, b], [r, g, b]]")
        lo = _vec3(w, "lighting.background", bg[0], 0, 1)
        hi = _vec3(w, "lighting.background", bg[1], 0, 1)
        if any(a > b for a, b in zip(lo, hi, strict=True)):
            raise w.error("lighting.background", "the low colour is above the high one")
        kw["background"] = (lo, hi)
    return LightingSpec(**kw)


def spec_error(spec: Spec, key: str, message: str) -> VartengError:
    """A :class:`VartengError` about ``key`` of ``spec`` (with the line of its TOML file)."""
    text = ""
    if spec.path:
        try:
            text = Path(spec.path).read_text(encoding="utf-8", errors="replace")
        except OSError:
            text = ""
    return _Where(text, spec.path).error(key, message)
