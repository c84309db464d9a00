"""The editable keyframe action: keys, settings, channels, markers and their edit API (the
file format is described in :mod:`varteng.runtime.keyframe`)."""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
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
_CHANNEL_VERSIONS = itertools.count(1)  # a channel version no other channel of the process has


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


NO_INTERPOLATION = -1  # the code of a key whose interpolation is inherited (None)


_GRID_STEPS = round(1.0 / limits.TIME_GRID)


def snap_times(t: np.ndarray) -> np.ndarray:
    """:func:`varteng.limits.snap_time` of every element of ``t`` (seconds; a new array): the
    nearest point of the :data:`~varteng.limits.TIME_GRID`, the same floats as the scalar
    function gives (both round half to even)."""
    t = np.asarray(t, dtype=np.float64)
    return np.where(np.abs(t) < 1e15, np.round(t * _GRID_STEPS) / _GRID_STEPS + 0.0, t)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class KeyArrays:
    """The keys of a channel as read-only arrays (K keys, times strictly increasing): ``times``
    (K,) seconds, ``values`` (K,) normalised positions in [0, 1], ``interpolation`` (K,) int8
    codes into :data:`varteng.runtime.interp.TYPES` (:data:`NO_INTERPOLATION`, -1: inherited,
    a :class:`Key`'s None) and ``params`` the tangent parameters that some key sets
    (:data:`KEY_PARAMS` name → (K,) float64, NaN where a key has none)."""

    times: np.ndarray
    values: np.ndarray
    interpolation: np.ndarray
    params: Mapping[str, np.ndarray]

    def __len__(self) -> int:
        return int(self.times.shape[0])

    def param(self, name: str) -> np.ndarray | None:
        """Parameter ``name`` per key (K,) (NaN: not set), or None when no key sets it."""
        return self.params.get(name)

    def interpolation_names(self) -> list[str | None]:
        """Each key's own interpolation type name (None: inherited)."""
        return [None if c < 0 else interp.TYPES[c] for c in self.interpolation.tolist()]

    def same(self, other: KeyArrays) -> bool:
        """Equal keys (what :class:`Key` equality compares: everything but the line)."""
        if not (np.array_equal(self.times, other.times) and np.array_equal(self.values, other.values)
                and np.array_equal(self.interpolation, other.interpolation)):
            return False
        for n in set(self.params) | set(other.params):
            a, b = self.params.get(n), other.params.get(n)
            if a is None or b is None:  # held only when some key sets it: so some key differs
                return False
            if not np.array_equal(a, b, equal_nan=True):
                return False
        return True

    def to_keys(self) -> list[Key]:
        """The :class:`Key` objects of these arrays."""
        names = self.interpolation_names()
        t, v = self.times.tolist(), self.values.tolist()
        if not self.params:
            return list(map(Key, t, v, names))
        cols = {n: [None if math.isnan(x) else x for x in a.tolist()] for n, a in self.params.items()}
        return [Key(t[i], v[i], names[i], **{n: c[i] for n, c in cols.items() if c[i] is not None})
                for i in range(len(t))]

    @staticmethod
    def from_keys(keys: Sequence[Key]) -> KeyArrays:
        """The arrays of a list of keys (sorted by time, as a channel holds them)."""
        t = np.fromiter((k.time for k in keys), np.float64, len(keys))
        v = np.fromiter((k.value for k in keys), np.float64, len(keys))
        codes = np.fromiter((NO_INTERPOLATION if k.interpolation is None else interp.CODES[k.interpolation]
                             for k in keys), np.int8, len(keys))
        params = {}
        for n in KEY_PARAMS:
            col = [getattr(k, n) for k in keys]
            if any(x is not None for x in col):
                params[n] = _frozen(np.array([math.nan if x is None else x for x in col], dtype=np.float64))
        return KeyArrays(_frozen(t), _frozen(v), _frozen(codes), dict(params))


def _code(name: str) -> int:
    """The interpolation code of a type name (an alias too); unknown: a VartengError."""
    c = _interp_name(name)
    assert c is not None
    return interp.CODES[c]


def _codes(interpolation, n: int) -> np.ndarray:
    """int8 interpolation codes (n,) from None, one type name, names per key (None: inherited)
    or codes."""
    if interpolation is None:
        return np.full(n, NO_INTERPOLATION, np.int8)
    if isinstance(interpolation, str):
        return np.full(n, _code(interpolation), np.int8)
    a = np.asarray(interpolation)
    if a.dtype.kind in "iu":
        if a.shape != (n,) or (a.size and (a.min() < NO_INTERPOLATION or a.max() >= len(interp.TYPES))):
            raise VartengError(f"interpolation codes must be {n} numbers from -1 to {len(interp.TYPES) - 1}")
        return a.astype(np.int8)
    names = list(interpolation)
    if len(names) != n:
        raise VartengError(f"{len(names)} interpolation types for {n} keys")
    cache: dict[str, int] = {}
    out = np.empty(n, np.int8)
    for i, x in enumerate(names):
        if x is None:
            out[i] = NO_INTERPOLATION
            continue
        c = cache.get(x)
        if c is None:
            c = cache[x] = _code(x)
        out[i] = c
    return out


class Channel:
    """The keys of one DOF, sorted by time, and that DOF's own ``settings``.

    A channel holds its keys one of two ways. Built from :class:`Key` objects (``Channel(keys)``,
    a file, an edit), :attr:`keys` is that list. Built from arrays (:meth:`from_arrays`: what the
    BVH and glTF importers, retargeting and reduction make, so a 3,000-frame capture builds no
    Key object), it holds a :class:`KeyArrays`; the first access of :attr:`keys` builds the Key
    list from them, and from then on the list is the channel's content (the arrays are dropped,
    so an edit of the list is never shadowed by stale arrays). :meth:`arrays`, :attr:`times`,
    :attr:`n_keys` and equality read either without building Key objects: compiling, writing,
    sampling and reducing an array-backed action never makes them.
    """

    __slots__ = ("_arrays", "_keys", "settings")
    __hash__ = None  # type: ignore[assignment]

    def __init__(self, keys: list[Key] | None = None, settings: Settings | None = None):
        self._keys: list[Key] | None = [] if keys is None else keys
        self._arrays: KeyArrays | None = None
        self.settings = Settings() if settings is None else settings

    @classmethod
    def from_arrays(cls, times, values, interpolation=None, settings: Settings | None = None,
                    **params) -> Channel:
        """A channel of ``times`` (K,) seconds (snapped to the time grid, as :class:`Key` snaps its
        time), strictly increasing in [0, MAX_TIME], and
        ``values`` (K,) normalised positions in [0, 1]; ``interpolation``: None (every key
        inherits), one type name for all keys, a name (or None) per key, or int8 codes
        (:class:`KeyArrays`); ``params``: tangent parameters (:data:`KEY_PARAMS`) per key, (K,)
        arrays with NaN where a key sets none. Checked in numpy (a VartengError names the first
        bad key); the arrays are copied."""
        v = np.asarray(values, dtype=np.float64).reshape(1, -1)
        ps = {n: None if a is None else np.asarray(a, dtype=np.float64).reshape(1, -1) for n, a in params.items()}
        ch = cls.many_from_arrays(times, v, interpolation, **ps)[0]
        if settings is not None:
            ch.settings = settings
        return ch

    @classmethod
    def many_from_arrays(cls, times, values, interpolation=None, **params) -> list[Channel]:
        """C channels sharing key ``times`` (K,): ``values`` (C, K), ``params`` (C, K) arrays;
        each as :meth:`from_arrays` makes it (default settings), checked in numpy for all at once
        (an importer's channels of one animation share their times)."""
        t = snap_times(np.asarray(times, dtype=np.float64).reshape(-1))  # on the time grid, as a Key's
        v = np.array(values, dtype=np.float64, ndmin=2)
        K = t.shape[0]
        if K == 0 or v.ndim != 2 or v.shape[1] != K:
            raise VartengError(f"a channel needs as many values as times, at least one (got {K} times, "
                               f"{v.shape[-1]} values)")
        bad = ~(np.isfinite(t) & (t >= 0.0) & (t <= limits.MAX_TIME))
        if bad.any():
            raise VartengError(f"key time {float(t[bad][0])!r} s must be finite, in [0, {limits.MAX_TIME:g}]")
        if K > 1 and not (np.diff(t) > 0).all():
            i = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise VartengError(f"key times must increase: {float(t[i + 1])!r} s follows {float(t[i])!r} s")
        bad = ~(np.isfinite(v) & (v >= 0.0) & (v <= 1.0))
        if bad.any():
            raise VartengError(f"position {float(v[bad][0])!r} is outside [0, 1] (normalised DOF positions)")
        unknown = set(params) - set(KEY_PARAMS)
        if unknown:
            raise VartengError(f"unknown key parameter(s): {', '.join(sorted(unknown))}")
        ps: dict[str, tuple[np.ndarray, list[bool]]] = {}
        for n in KEY_PARAMS:
            if params.get(n) is None:
                continue
            a = np.array(params[n], dtype=np.float64, ndmin=2)
            if a.shape != v.shape:
                raise VartengError(f"key parameter {n}: {a.shape[-1]} values for {K} keys")
            if np.isinf(a).any():
                raise VartengError(f"key parameter {n} is not finite")
            some = np.asarray((~np.isnan(a)).any(axis=1))  # the channels that set some
            ps[n] = (a, some.tolist())
        tf, codes = _frozen(t), _frozen(_codes(interpolation, K))
        out = []
        for c in range(v.shape[0]):
            ch = cls(None)
            ch._keys = None
            ch._arrays = KeyArrays(tf, _frozen(v[c]), codes, {n: _frozen(a[c]) for n, (a, some) in ps.items()
                                                              if some[c]})
            out.append(ch)
        return out

    @property
    def keys(self) -> list[Key]:
        """The keys, a list of :class:`Key` (built from the arrays on first access; see the class doc)."""
        if self._keys is None:
            assert self._arrays is not None
            self._keys = self._arrays.to_keys()
            self._arrays = None
        return self._keys

    @keys.setter
    def keys(self, keys: list[Key]) -> None:
        self._keys = keys if isinstance(keys, list) else list(keys)
        self._arrays = None

    @property
    def packed(self) -> bool:
        """True while the keys are held as arrays (no Key object built)."""
        return self._arrays is not None

    def arrays(self) -> KeyArrays:
        """The keys as :class:`KeyArrays` (the held arrays, or made from the Key list at each call)."""
        if self._arrays is not None:
            return self._arrays
        assert self._keys is not None
        return KeyArrays.from_keys(self._keys)

    @property
    def n_keys(self) -> int:
        """How many keys."""
        return len(self._arrays) if self._arrays is not None else len(self._keys or ())

    @property
    def times(self) -> np.ndarray:
        """Key times (K,) s, a read-only array."""
        if self._arrays is not None:
            return self._arrays.times
        return _frozen(np.fromiter((k.time for k in self._keys or ()), np.float64))

    @property
    def first_line(self) -> int | None:
        """The file line of the first key (None: not from a file)."""
        return self._keys[0].line if self._keys else None

    def last_time(self) -> float:
        """Time (s) of the last key (the channel has one)."""
        if self._arrays is not None:
            return float(self._arrays.times[-1])
        assert self._keys
        return self._keys[-1].time

    def copy(self) -> Channel:
        """A copy (its own keys and settings)."""
        ch = Channel(None if self._keys is None else [replace(k) for k in self._keys], replace(self.settings))
        if self._arrays is not None:
            ch._keys, ch._arrays = None, self._arrays  # read-only: shared
        return ch

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Channel):
            return NotImplemented
        if self.settings != other.settings:
            return False
        if self._keys is not None and other._keys is not None:
            return self._keys == other._keys
        return self.n_keys == other.n_keys and self.arrays().same(other.arrays())

    def __repr__(self) -> str:
        if self._arrays is not None:
            return f"Channel(<{len(self._arrays)} keys as arrays>, settings={self.settings!r})"
        return f"Channel(keys={self._keys!r}, settings={self.settings!r})"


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
        self._based_on: int | None = None  # a trial copy's original (see trial_copy)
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
        last = max((c.last_time() for c in self.channels.values() if c.n_keys), default=0.0)
        return max(last, self.root[-1].time) if self.root else last

    @property
    def numframes(self) -> int:
        """Number of distinct key times (the frames the file is written as)."""
        ts = [c.times for c in self.channels.values()] + [np.array([k.time for k in self.root])]
        return int(np.unique(np.concatenate(ts)).size)

    @property
    def version(self) -> int:
        """Bumped by every edit: a clip compiled at another version is out of date."""
        return self._version

    @property
    def uid(self) -> int:
        """A number no other action object of this process has (what a clip records as its source)."""
        return self._uid

    @property
    def based_on(self) -> int | None:
        """For a :meth:`trial_copy`, the ``uid`` of the action it was made from (whose clips may
        lend it their unchanged channels); None otherwise."""
        return self._based_on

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
        if not keys and not any(c.n_keys for c in self.channels.values()):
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
        if not any(c.n_keys for c in self.channels.values()) and not self.root:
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
            self._chan_version[k] = next(_CHANNEL_VERSIONS)
        self._version += 1

    def _touch_timing(self) -> None:
        self._timing_version += 1
        self._root_version += 1
        self._version += 1
        # periodic tangents depend on the loop mode and the length: recompile channels using them
        self._touch(*[k for k, c in self.channels.items() if c.n_keys])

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
        if ch.n_keys == 1 and sum(c.n_keys for c in self.channels.values()) == 1:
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
            touched = [k for k, c in self.channels.items() if c.n_keys]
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
            {k: c.copy() for k, c in self.channels.items()},
            [replace(m) for m in self.markers], self.path, self.skeleton, list(self.root))
        return a

    def trial_copy(self, keys: Iterable[tuple[str, str]]) -> KeyframeAction:
        """A copy for trying out an edit of the channels ``keys`` (``(joint, dof)``) without
        touching this action (the editor's preview of a drag under way): those channels are
        copied, every other one is *shared* with this action (the copy must not edit them). The
        copy keeps the channel versions and records this action as :attr:`based_on`, so
        ``copy.compile(skeleton, reuse=clip)`` with a clip of this action compiles only the
        channels the trial changes. (Channel versions are unique in the process, so a shared
        channel is reused only while neither action has edited it.)"""
        wanted = set(keys)
        a = KeyframeAction(
            self.name, self.speed, self.loop, self.model, self.duration, replace(self.settings),
            {j: replace(s) for j, s in self.joint_settings.items()},
            {k: c.copy() if k in wanted else c for k, c in self.channels.items()},
            [replace(m) for m in self.markers], self.path, self.skeleton, list(self.root))
        a._based_on = self._uid
        a._chan_version = dict(self._chan_version)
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
