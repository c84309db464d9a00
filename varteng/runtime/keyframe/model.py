"""The editable keyframe action: keys, settings, channels, markers and their edit API (the
file format is described in :mod:`varteng.runtime.keyframe`)."""

from __future__ import annotations

import itertools
import math
import os
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING

from lxml import etree

from ... import limits
from ...errors import FileFormatError, UnknownNameError, VartengError
from ...scene.model import DOF_IDS
from ...scene.skeleton import DOF_ALIASES
from ...xmlio import write_tree
from .. import interp
from ..root import IDENTITY, RootKey, TrajectoryTrack

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .clip import Clip

LOOP_MODES = ("once", "repeat", "ping-pong")
_UIDS = itertools.count(1)


def new_uid() -> int:
    """A number no other action object of this process has (keyframe and joint-mover alike)."""
    return next(_UIDS)

_LOOP_ALIASES = {"once": "once", "repeat": "repeat", "loop": "repeat", "cycle": "repeat",
                 "ping-pong": "ping-pong", "pingpong": "ping-pong", "ping_pong": "ping-pong"}
KEY_PARAMS = ("in_slope", "out_slope", "tension", "continuity", "bias", "in_dt", "in_dv", "out_dt", "out_dv")
SETTING_PARAMS = ("tension", "continuity", "bias", "min", "max", "delay", "advance")


def dof_id(dof: str | int) -> str:
    """Canonical DOF id (FLEX, ADDUCT, TWIST) of ``dof`` (an alias or 0/1/2)."""
    if isinstance(dof, int):
        if not 0 <= dof < 3:
            raise UnknownNameError(f"DOF slot {dof} (expected 0, 1 or 2)")
        return DOF_IDS[dof]
    k = DOF_ALIASES.get(str(dof).strip().upper())
    if k is None:
        raise UnknownNameError(f"unknown DOF id '{dof}' (expected FLEX, ADDUCT or TWIST)")
    return DOF_IDS[k]


def _interp_name(name: str | None, where: str = "") -> str | None:
    if name is None:
        return None
    c = interp.canonical(name)
    if c is None:
        raise VartengError(f"unknown interpolation '{name}'{where} (known: {', '.join(interp.TYPES)})")
    return c


@dataclass
class Key:
    """One key of a channel: ``time`` (s), ``value`` (normalised position, [0, 1]), the type of the
    segment leaving it (None: inherited) and optional tangent parameters (see the module doc)."""

    time: float
    value: float
    interpolation: str | None = None
    in_slope: float | None = None
    out_slope: float | None = None
    tension: float | None = None
    continuity: float | None = None
    bias: float | None = None
    in_dt: float | None = None
    in_dv: float | None = None
    out_dt: float | None = None
    out_dv: float | None = None
    line: int | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        self.time = limits.snap_time(self.time)  # on the time grid (limits.TIME_GRID)


@dataclass
class Settings:
    """Interpolation and timing settings of the action, a joint or a DOF (None: inherited).
    ``min``/``max``: range_sine's sub-range; ``delay``/``advance``: seconds the channel starts
    later / ends earlier than the action (the thesis' per-DOF time control)."""

    interpolation: str | None = None
    tension: float | None = None
    continuity: float | None = None
    bias: float | None = None
    min: float | None = None
    max: float | None = None
    delay: float | None = None
    advance: float | None = None
    line: int | None = field(default=None, compare=False, repr=False)

    def empty(self) -> bool:
        return all(getattr(self, f.name) is None for f in fields(self) if f.name != "line")


@dataclass
class Channel:
    """The keys of one DOF, sorted by time, and that DOF's own settings."""

    keys: list[Key] = field(default_factory=list)
    settings: Settings = field(default_factory=Settings)


@dataclass
class Marker:
    """A named instant (seconds of action time); the player reports it as a ``marker`` event."""

    name: str
    time: float
    line: int | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        self.time = limits.snap_time(self.time)


@dataclass(eq=False)
class KeyframeAction:
    """An editable keyframe action (see the module doc for the file format and the rules).

    ``channels`` maps ``(joint_name, dof_id)`` to a :class:`Channel`; ``duration`` (s) is None
    when the file gives none (then it is the time of the last key: :attr:`length`). ``root``: the
    root channel, :class:`~varteng.runtime.root.RootKey` sorted by time (empty: the action has
    none); edit it with :meth:`set_root_key` and :meth:`delete_root_key`.
    """

    name: str = "action"
    speed: float = 1.0
    loop: str = "once"
    model: str | None = None
    duration: float | None = None
    settings: Settings = field(default_factory=Settings)
    joint_settings: dict[str, Settings] = field(default_factory=dict)
    channels: dict[tuple[str, str], Channel] = field(default_factory=dict)
    markers: list[Marker] = field(default_factory=list)
    path: Path | None = None
    skeleton: Skeleton | None = None
    root: list[RootKey] = field(default_factory=list)

    kind = "keyframe"

    def __post_init__(self) -> None:
        self._uid = new_uid()
        self._chan_version: dict[tuple[str, str], int] = {}
        self._version = 0  # bumped by any edit (timing, markers, channels)
        self._timing_version = 0
        self._root_version = 0  # bumped by any edit of the root channel
        self._root_track: tuple | None = None  # (key, TrajectoryTrack) compiled on demand

    # -- equality: content only ------------------------------------------------------------------
    def _content(self):
        return (self.name, self.speed, self.loop, self.model, self.duration, self.settings,
                {j: s for j, s in self.joint_settings.items() if not s.empty()},
                self.channels, self.markers)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, KeyframeAction):
            return NotImplemented
        # root keys compare as rotations (a round trip through a file's degrees moves the last bits)
        return (self._content() == other._content() and len(self.root) == len(other.root)
                and all(a.same(b) for a, b in zip(self.root, other.root, strict=True)))

    __hash__ = None  # type: ignore[assignment]

    # -- derived ----------------------------------------------------------------------------------
    @property
    def cycle(self) -> bool:
        """True when the action loops (``repeat`` or ``ping-pong``)."""
        return self.loop != "once"

    @property
    def length(self) -> float:
        """Duration in seconds of action time: ``duration`` if set, else the last key's time
        (root keys included)."""
        if self.duration is not None:
            return self.duration
        return self._last_key_time()

    def _last_key_time(self) -> float:
        last = max((c.keys[-1].time for c in self.channels.values() if c.keys), default=0.0)
        return max(last, self.root[-1].time) if self.root else last

    @property
    def numframes(self) -> int:
        """Number of distinct key times (the frames the file is written as)."""
        return len({k.time for c in self.channels.values() for k in c.keys} | {k.time for k in self.root})

    @property
    def version(self) -> int:
        """Bumped by every edit: a clip compiled at another version is out of date."""
        return self._version

    @property
    def uid(self) -> int:
        """A number no other action object of this process has (what a clip records as its source)."""
        return self._uid

    @property
    def root_version(self) -> int:
        """Bumped by every edit of the root channel (and of the timing that samples it)."""
        return self._root_version

    # -- the root channel -------------------------------------------------------------------------
    def root_track(self) -> TrajectoryTrack | None:
        """The compiled root channel (None: the action has none), compiled once per version."""
        if not self.root:
            return None
        key = (self._root_version, self.loop, float(self.length))
        if self._root_track is None or self._root_track[0] != key:
            from ..root import RootTrack

            self._root_track = (key, TrajectoryTrack(RootTrack(self.root, float(self.length)), self.loop))
        return self._root_track[1]

    def set_root_key(self, time: float, position=(0.0, 0.0, 0.0), rotation=IDENTITY) -> RootKey:
        """Key the root transform at ``time`` (s): ``position`` (x, y, z metres, relative to the
        body's placement) and ``rotation`` (a quaternion x, y, z, w; normalised). Replaces a key
        already at that time. Takes effect at the player's next tick."""
        k = RootKey(self._check_time(time), position, rotation)
        if self.skeleton is not None and self.skeleton.n_joints == 0:
            raise VartengError("root keys need a scene with a root joint (this one has no joints)")
        if self.duration is not None and k.time > self.duration:
            raise VartengError(f"root key time {k.time} s is after the action's duration {self.duration} s")
        keys = [x for x in self.root if x.time != k.time]
        keys.append(k)
        keys.sort(key=lambda x: x.time)
        self.root = keys
        self._touch_root()
        return k

    def delete_root_key(self, time: float) -> None:
        """Remove the root key at ``time`` (s, snapped to the time grid); the last key of the whole
        action cannot go."""
        t = limits.snap_time(time)
        keys = [x for x in self.root if x.time != t]
        if len(keys) == len(self.root):
            raise VartengError(f"the root channel has no key at {time} s")
        if not keys and not any(c.keys for c in self.channels.values()):
            raise VartengError("cannot delete the action's last key (an action needs at least one)")
        self.root = keys
        self._touch_root()

    def _touch_root(self) -> None:
        self._root_version += 1
        self._version += 1

    def channel_version(self, key: tuple[str, str]) -> int:
        return self._chan_version.get(key, 0)

    def resolve(self, joint: str, dof: str, name: str, key: Key | None = None):
        """The value of setting ``name`` for DOF ``dof`` of ``joint``: key → DOF → joint → action."""
        if key is not None and name in KEY_PARAMS + ("interpolation",):
            v = getattr(key, name, None)
            if v is not None:
                return v
        ch = self.channels.get((joint, dof))
        for s in (ch.settings if ch else None, self.joint_settings.get(joint), self.settings):
            if s is not None:
                v = getattr(s, name, None)
                if v is not None:
                    return v
        return None

    def compile(self, skeleton: Skeleton, reuse: Clip | None = None) -> Clip:
        """A new immutable :class:`~varteng.runtime.keyframe.clip.Clip` of this action for
        ``skeleton``; ``reuse``: an earlier clip of this action, whose unchanged channels are
        shared instead of compiled again."""
        from .clip import compile_keyframe

        return compile_keyframe(self, skeleton, reuse)

    # -- checks -----------------------------------------------------------------------------------
    def _check_target(self, joint: str, dof: str | int) -> tuple[str, str]:
        d = dof_id(dof)
        if self.skeleton is not None:
            self.skeleton.dof_index(joint, d)  # UnknownNameError naming what is missing
        return joint, d

    @staticmethod
    def _check_value(value: float, what: str = "position") -> float:
        v = float(value)
        if not math.isfinite(v):
            raise VartengError(f"{what} {value!r} is not a finite number")
        if not 0.0 <= v <= 1.0:
            raise VartengError(f"{what} {v} is outside [0, 1] (normalised DOF positions)")
        return v

    @staticmethod
    def _check_time(time: float) -> float:
        """A key time argument: finite, in [0, MAX_TIME] s, snapped to the time grid."""
        return limits.snap_time(limits.finite(time, "key time in seconds", 0.0, limits.MAX_TIME))

    def validate(self) -> None:
        """Meaning checks of the whole action (raises :class:`VartengError` on the first problem)."""
        where = os.fspath(self.path) if self.path else None
        if not any(c.keys for c in self.channels.values()) and not self.root:
            raise FileFormatError(f"action '{self.name}' has no keys", where, 1 if where else None)
        if not math.isfinite(self.speed) or self.speed <= 0:
            raise FileFormatError(f"action speed {self.speed} must be > 0", where, 1 if where else None)
        if self.root and self.skeleton is not None and self.skeleton.n_joints == 0:
            raise FileFormatError("root keys need a scene with a root joint (this one has no joints)", where,
                                  self.root[0].line or (1 if where else None))
        last = self._last_key_time()
        if self.duration is not None and self.duration < last:
            raise FileFormatError(f"duration {self.duration} s is shorter than the last key at {last} s",
                                  where, 1 if where else None)
        T = self.length
        for (j, d), ch in self.channels.items():
            a = self.resolve(j, d, "delay") or 0.0
            b = self.resolve(j, d, "advance") or 0.0
            if a < 0 or b < 0 or (T > 0 and a + b >= T):
                line = ch.settings.line or (self.joint_settings[j].line if j in self.joint_settings else None)
                raise FileFormatError(f"{j}.{d}: delay {a} s and advance {b} s must be >= 0 and leave "
                                      f"some of the {T} s action", where, line)
        for m in self.markers:
            if not 0.0 <= m.time <= T:
                raise FileFormatError(f"marker '{m.name}' at {m.time} s is outside the action (0 to {T} s)",
                                      where, m.line)

    # -- edits (each applies at the player's next tick) ------------------------------------------
    def _touch(self, *keys: tuple[str, str]) -> None:
        for k in keys:
            self._chan_version[k] = self._chan_version.get(k, 0) + 1
        self._version += 1

    def _touch_timing(self) -> None:
        self._timing_version += 1
        self._root_version += 1
        self._version += 1
        # periodic tangents depend on the loop mode and the length: recompile channels using them
        self._touch(*[k for k, c in self.channels.items() if c.keys])

    def _find(self, joint: str, dof: str | int, time: float) -> tuple[Channel, int]:
        key = self._check_target(joint, dof)
        ch = self.channels.get(key)
        time = limits.snap_time(time)  # key times are on the grid: a key is found by its grid time
        if ch is not None:
            for i, k in enumerate(ch.keys):
                if k.time == time:
                    return ch, i
        raise VartengError(f"{joint}.{key[1]} has no key at {time} s")

    def keys(self, joint: str, dof: str | int) -> list[Key]:
        """The keys of one DOF (a copy of the list)."""
        ch = self.channels.get((joint, dof_id(dof)))
        return list(ch.keys) if ch else []

    def add_key(self, joint: str, dof: str | int, time: float, value: float, **params) -> Key:
        """Key ``value`` at ``time`` (s) on DOF ``dof`` of ``joint``; ``params``: the :class:`Key`
        fields (interpolation, slopes, TCB, Bézier handles). A key already at that time is an error
        (use :meth:`set_key`)."""
        key = self._check_target(joint, dof)
        k = self._make_key(time, value, params)
        ch = self.channels.get(key)
        if ch is not None and any(x.time == k.time for x in ch.keys):
            raise VartengError(f"{joint}.{key[1]} already has a key at {k.time} s")
        if ch is None:
            ch = self.channels[key] = Channel()
        ch.keys.append(k)
        ch.keys.sort(key=lambda x: x.time)
        self._touch(key)
        return k

    def _make_key(self, time, value, params) -> Key:
        bad = set(params) - set(KEY_PARAMS) - {"interpolation"}
        if bad:
            raise VartengError(f"unknown key parameter(s): {', '.join(sorted(bad))}")
        p = dict(params)
        if p.get("interpolation") is not None:
            p["interpolation"] = _interp_name(p["interpolation"])
        for n in KEY_PARAMS:
            if p.get(n) is not None:
                p[n] = float(p[n])
                if not math.isfinite(p[n]):
                    raise VartengError(f"key parameter {n}={params[n]!r} is not finite")
        return Key(self._check_time(time), self._check_value(value), **p)

    def set_key(self, joint: str, dof: str | int, time: float, value: float | None = None, **params) -> Key:
        """Change the value and/or parameters of the key at ``time`` (a parameter set to None is
        cleared, back to inherited)."""
        ch, i = self._find(joint, dof, float(time))
        old = ch.keys[i]
        merged = {n: getattr(old, n) for n in KEY_PARAMS + ("interpolation",)}
        merged.update(params)
        k = self._make_key(old.time, old.value if value is None else value, merged)
        k.line = old.line
        ch.keys[i] = k
        self._touch((joint, dof_id(dof)))
        return k

    def set_tangents(self, joint: str, dof: str | int, time: float, **params) -> Key:
        """Set tangent parameters (in_slope, out_slope, tension, continuity, bias, in_dt, in_dv,
        out_dt, out_dv) of the key at ``time``."""
        bad = set(params) - set(KEY_PARAMS)
        if bad:
            raise VartengError(f"not tangent parameters: {', '.join(sorted(bad))}")
        return self.set_key(joint, dof, time, None, **params)

    def move_key(self, joint: str, dof: str | int, time: float, new_time: float) -> Key:
        """Move the key at ``time`` to ``new_time`` (s); another key there is an error."""
        ch, i = self._find(joint, dof, float(time))
        nt = self._check_time(new_time)
        if any(k.time == nt for j, k in enumerate(ch.keys) if j != i):
            raise VartengError(f"{joint}.{dof_id(dof)} already has a key at {nt} s")
        if self.duration is not None and nt > self.duration:
            raise VartengError(f"key time {nt} s is after the action's duration {self.duration} s")
        ch.keys[i] = replace(ch.keys[i], time=nt)
        ch.keys.sort(key=lambda x: x.time)
        self._touch((joint, dof_id(dof)))
        return ch.keys[[k.time for k in ch.keys].index(nt)]

    def delete_key(self, joint: str, dof: str | int, time: float) -> None:
        """Remove the key at ``time``; a channel left without keys is removed (the DOF is then
        not animated by this action). The last key of the whole action cannot be removed."""
        ch, i = self._find(joint, dof, float(time))
        key = (joint, dof_id(dof))
        if len(ch.keys) == 1 and sum(len(c.keys) for c in self.channels.values()) == 1:
            raise VartengError("cannot delete the action's last key (an action needs at least one)")
        del ch.keys[i]
        if not ch.keys:
            del self.channels[key]
        self._touch(key)

    def set_interpolation(self, kind: str | None, joint: str | None = None, dof: str | int | None = None,
                          time: float | None = None, **params) -> None:
        """Set the interpolation type (and optional ``tension``/``continuity``/``bias``/``min``/``max``)
        of the whole action (no joint), one joint, one DOF, or one key (``time`` given)."""
        kind = _interp_name(kind) if kind is not None else None
        if time is not None:
            if joint is None or dof is None:
                raise VartengError("a key's interpolation needs joint, dof and time")
            kp = {n: v for n, v in params.items() if n in KEY_PARAMS}
            self.set_key(joint, dof, time, None, interpolation=kind, **kp)
            return
        bad = set(params) - set(SETTING_PARAMS)
        if bad:
            raise VartengError(f"unknown interpolation parameter(s): {', '.join(sorted(bad))}")
        self._set_settings(joint, dof, interpolation=kind, **params)

    def set_delay(self, joint: str, dof: str | int | None = None, delay: float | None = None,
                  advance: float | None = None) -> None:
        """The thesis' per-DOF time control: ``joint``'s (or one DOF's) channel starts ``delay``
        seconds later and ends ``advance`` seconds earlier than the action."""
        p = {}
        if delay is not None:
            p["delay"] = float(delay)
        if advance is not None:
            p["advance"] = float(advance)
        self._set_settings(joint, dof, **p)

    def _set_settings(self, joint: str | None, dof, **values) -> None:
        for n, v in values.items():
            if n != "interpolation" and v is not None and not math.isfinite(float(v)):
                raise VartengError(f"{n}={v!r} is not finite")
        if joint is None:
            target = self.settings
            touched = [k for k, c in self.channels.items() if c.keys]
        elif dof is None:
            if self.skeleton is not None:
                self.skeleton.joint_index(joint)
            target = self.joint_settings.get(joint) or Settings()
            touched = [k for k in self.channels if k[0] == joint]
        else:
            key = self._check_target(joint, dof)
            ch = self.channels.get(key)
            if ch is None:
                raise VartengError(f"{joint}.{key[1]} has no keys in this action")
            target = ch.settings
            touched = [key]
        new = replace(target, **values)
        self._check_settings(new, touched)
        if joint is None:
            self.settings = new
        elif dof is None:
            self.joint_settings[joint] = new
        else:
            self.channels[touched[0]].settings = new
        self._touch(*touched)

    def _check_settings(self, s: Settings, touched) -> None:
        T = self.length
        for n in ("delay", "advance"):
            v = getattr(s, n)
            if v is not None and (v < 0 or (T > 0 and v >= T)):
                raise VartengError(f"{n} {v} s must be >= 0 and shorter than the action ({T} s)")

    def set_speed(self, speed: float) -> None:
        s = limits.finite(speed, "speed", 0.0, limits.MAX_SPEED)
        if s <= 0:
            raise VartengError(f"speed {speed!r} must be > 0")
        self.speed = s
        self._version += 1
        self._timing_version += 1

    def set_loop(self, loop: str | bool) -> None:
        """``once``, ``repeat``, ``ping-pong``, or a bool (the file's ``cycle``)."""
        self.loop = parse_loop(loop)
        self._touch_timing()

    set_cycle = set_loop

    def set_duration(self, duration: float | None) -> None:
        if duration is not None:
            d = limits.finite(duration, "duration", 0.0, limits.MAX_TIME)
            last = self._last_key_time()
            if d < last:
                raise VartengError(f"duration {duration!r} s must be finite and >= the last key ({last} s)")
            duration = d
        self.duration = duration
        self._touch_timing()

    def add_marker(self, name: str, time: float) -> Marker:
        t = self._check_time(time)
        if t > self.length:
            raise VartengError(f"marker time {t} s is after the action's end ({self.length} s)")
        m = Marker(str(name), t)
        self.markers.append(m)
        self.markers.sort(key=lambda x: x.time)
        self._version += 1
        return m

    def remove_marker(self, name: str) -> None:
        n = len(self.markers)
        self.markers = [m for m in self.markers if m.name != name]
        if len(self.markers) == n:
            raise UnknownNameError(f"no marker '{name}'")
        self._version += 1

    def copy(self) -> KeyframeAction:
        """A deep copy (same content, fresh versions)."""
        a = KeyframeAction(
            self.name, self.speed, self.loop, self.model, self.duration, replace(self.settings),
            {j: replace(s) for j, s in self.joint_settings.items()},
            {k: Channel([replace(x) for x in c.keys], replace(c.settings)) for k, c in self.channels.items()},
            [replace(m) for m in self.markers], self.path, self.skeleton, list(self.root))
        return a

    def reduce(self, scene, tolerance: float = 0.005) -> KeyframeAction:
        """A new action with fewer keys, every joint and end point of ``scene`` (a Scene or its
        Skeleton) within ``tolerance`` metres of where this one puts them (measured with FK over
        the densely sampled action); this action is untouched. See :mod:`varteng.interop.reduce`."""
        from ...interop.reduce import reduce  # interop uses runtime, not the other way: imported here

        return reduce(scene, self, tolerance)

    # -- files ------------------------------------------------------------------------------------
    def to_tree(self) -> etree._Element:
        from .writer import write_keyframe_tree

        return write_keyframe_tree(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the action as keyframe XML (atomic; ``load_action(path) == self``)."""
        write_tree(self.to_tree(), path)


def parse_loop(loop: str | bool) -> str:
    if isinstance(loop, bool):
        return "repeat" if loop else "once"
    m = _LOOP_ALIASES.get(str(loop).strip().lower())
    if m is None:
        if str(loop).strip().lower() in ("true", "1", "yes"):
            return "repeat"
        if str(loop).strip().lower() in ("false", "0", "no"):
            return "once"
        raise VartengError(f"unknown loop mode '{loop}' (expected {', '.join(LOOP_MODES)})")
    return m
