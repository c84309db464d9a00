"""Keyframe XML → :class:`KeyframeAction` (every error names file and line)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

from lxml import etree

from ...errors import FileFormatError, UnknownNameError, VartengError
from ...limits import MAX_MARKERS, MAX_SHAPE, MAX_SLOPE, MAX_SPEED, MAX_TIME, MIN_INTERVAL, TIME_GRID, snap_time
from ...xmlio import Attrs, elements
from .. import interp
from ..root import MAX_ANGLE_DEG, MAX_POSITION, RootKey, quat_from_euler
from .model import KEY_PARAMS, SETTING_PARAMS, Channel, Key, KeyframeAction, Marker, Settings, dof_id, parse_loop

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton


# the bound of each optional number (varteng.limits): (lo, hi)
_BOUNDS = {
    "tension": (-MAX_SHAPE, MAX_SHAPE), "continuity": (-MAX_SHAPE, MAX_SHAPE), "bias": (-MAX_SHAPE, MAX_SHAPE),
    "min": (-MAX_SLOPE, MAX_SLOPE), "max": (-MAX_SLOPE, MAX_SLOPE),
    "delay": (-MAX_TIME, MAX_TIME), "advance": (-MAX_TIME, MAX_TIME),
    "in_slope": (-MAX_SLOPE, MAX_SLOPE), "out_slope": (-MAX_SLOPE, MAX_SLOPE),
    "in_dv": (-MAX_SLOPE, MAX_SLOPE), "out_dv": (-MAX_SLOPE, MAX_SLOPE),
    "in_dt": (-MAX_TIME, MAX_TIME), "out_dt": (-MAX_TIME, MAX_TIME),
    "duration": (MIN_INTERVAL, MAX_TIME),
}


def _opt(a: Attrs, name: str) -> float | None:
    lo, hi = _BOUNDS.get(name, (None, None))
    return a.float(name, lo=lo, hi=hi) if a.has(name) else None


def _settings(a: Attrs, el) -> Settings:
    s = Settings(line=el.sourceline)
    if a.has("interpolation") or a.has("type"):
        name = a.str("interpolation") if a.has("interpolation") else a.str("type")
        c = interp.canonical(name)
        if c is None:
            raise a.error(f"unknown interpolation '{name}' (known: {', '.join(interp.TYPES)})")
        s.interpolation = c
    for n in SETTING_PARAMS:
        setattr(s, n, _opt(a, n))
    return s


def read_keyframe(root: etree._Element, file: str, skeleton: Skeleton | None) -> KeyframeAction:
    """Build a :class:`KeyframeAction` from a parsed ``<action>`` with ``<frame>`` children.
    Names are checked against ``skeleton`` (when given); every error names file and line."""
    from ...schema import schema_errors

    errs = schema_errors(root, "varteng-keyframe.xsd", file)
    if errs:
        raise errs[0]
    a = Attrs(root, file)
    loop = "repeat" if a.bool("cycle") else "once"
    if a.has("loop"):
        try:
            loop = parse_loop(a.str("loop"))
        except VartengError as e:
            raise a.error(e.message) from None
    act = KeyframeAction(name=a.str("action_name"), speed=a.float("speed", lo=1.0 / MAX_SPEED, hi=MAX_SPEED), loop=loop,
                         model=a.str("model") if a.has("model") else None,
                         duration=_opt(a, "duration"), path=Path(file), skeleton=skeleton)
    if act.speed <= 0:
        raise a.error(f"speed {act.speed} must be > 0")
    r = _Reader(act, file, skeleton)
    frames = r.settings_and_markers(root)
    last_t = -math.inf
    for fr in frames:
        last_t = r.frame(fr, last_t)
    if a.has("numframes"):
        n = a.float("numframes")
        if n != len(frames):
            warnings.warn(f"{file}:{root.sourceline}: numframes=\"{a.str('numframes')}\" but the file has "
                          f"{len(frames)} frames (the frames are used)", stacklevel=3)
    for (j, d), ch in act.channels.items():
        if not ch.keys:
            raise FileFormatError(f"track {j}.{d} has settings but no keys", file, ch.settings.line)
        for k0, k1 in zip(ch.keys, ch.keys[1:], strict=False):
            # an interpolant divides by this gap; times are on the grid, so neighbours one grid
            # step apart (whose float difference may be a hair under it) are accepted
            if k1.time - k0.time < 0.5 * MIN_INTERVAL:
                raise FileFormatError(f"the key of {j}.{d} at {k1.time!r} s is only {k1.time - k0.time:.3g} s "
                                      f"after its key at {k0.time!r} s (a DOF's keys are at least "
                                      f"{MIN_INTERVAL:g} s apart: varteng.limits.MIN_INTERVAL)", file, k1.line)
    act.validate()
    return act


class _Reader:
    """The parts of a keyframe file, read into ``act``."""

    def __init__(self, act: KeyframeAction, file: str, skeleton: Skeleton | None):
        self.act = act
        self.file = file
        self.skeleton = skeleton

    def check_joint(self, name: str, el) -> None:
        if self.skeleton is not None and not self.skeleton.has_joint(name):
            raise FileFormatError(f"unknown joint '{name}'", self.file, el.sourceline)

    def check_dof(self, joint: str, dof: str, el) -> str:
        try:
            d = dof_id(dof)
            if self.skeleton is not None:
                self.skeleton.dof_index(joint, d)
        except UnknownNameError as e:
            raise FileFormatError(e.message, self.file, el.sourceline) from None
        return d

    def settings_and_markers(self, root: etree._Element) -> list:
        """Read the action's settings, tracks and markers; returns the ``<frame>`` elements."""
        act, file = self.act, self.file
        frames = []
        for el in elements(root):
            ea = Attrs(el, file)
            if el.tag == "interpolation":
                act.settings = _settings(ea, el)
            elif el.tag == "track":
                j = ea.str("joint_name")
                self.check_joint(j, el)
                s = _settings(ea, el)
                if ea.has("dofID"):
                    d = self.check_dof(j, ea.str("dofID"), el)
                    ch = act.channels.setdefault((j, d), Channel())
                    ch.settings = s
                else:
                    act.joint_settings[j] = s
            elif el.tag == "marker":
                if len(act.markers) >= MAX_MARKERS:
                    raise ea.error(f"more than {MAX_MARKERS} markers (varteng.limits.MAX_MARKERS)")
                act.markers.append(Marker(ea.str("name"), ea.float("time", lo=0.0, hi=MAX_TIME), el.sourceline))
            elif el.tag == "frame":
                frames.append(el)
        return frames

    def frame(self, fr, last_t: float) -> float:
        """Read one ``<frame>`` (after one at ``last_t`` s); returns its time."""
        file, skeleton = self.file, self.skeleton
        fa = Attrs(fr, file)
        t = snap_time(fa.float("time", hi=MAX_TIME))  # on the time grid (limits.TIME_GRID)
        if t < 0:
            raise fa.error(f"frame time {t} s is negative")
        if t == last_t:
            raise fa.error(f"duplicated frame at time {t} s (frame times are snapped to "
                           f"{TIME_GRID:g} s: varteng.limits.TIME_GRID)")
        if t < last_t:
            raise fa.error(f"frame at {t} s comes after the frame at {last_t} s "
                           "(frames must be in time order)")
        roots = [el for el in elements(fr) if el.tag == "root"]
        if len(roots) > 1:
            raise FileFormatError(f"the frame at {t} s has {len(roots)} <root> elements (one at most)", file,
                                  roots[1].sourceline)
        if roots:
            if skeleton is not None and skeleton.n_joints == 0:
                raise FileFormatError("root keys need a scene with a root joint (this one has no joints)", file,
                                      roots[0].sourceline)
            self.act.root.append(read_root(roots[0], file, t))
        for jel in elements(fr):
            if jel.tag == "joint":
                self.joint(jel, t)
        return t

    def joint(self, jel, t: float) -> None:
        """Read one ``<joint>`` of the frame at ``t`` s: its DOF keys."""
        file = self.file
        jn = Attrs(jel, file).str("joint_name")
        self.check_joint(jn, jel)
        joint_interp = None
        for del_ in elements(jel):
            if del_.tag == "interpolation":
                joint_interp = _settings(Attrs(del_, file), del_).interpolation
        seen: set[str] = set()
        for del_ in elements(jel):
            if del_.tag != "dof":
                continue
            da = Attrs(del_, file)
            d = self.check_dof(jn, da.str("dofID"), del_)
            if d in seen:
                raise da.error(f"DOF {jn}.{d} appears twice in the frame at {t} s")
            seen.add(d)
            self.act.channels.setdefault((jn, d), Channel()).keys.append(self.key(del_, da, jn, d, t, joint_interp))

    def key(self, del_, da: Attrs, jn: str, d: str, t: float, joint_interp: str | None) -> Key:
        pos = da.float("position")
        if not 0.0 <= pos <= 1.0:
            raise da.error(f"position {pos} of {jn}.{d} is outside [0, 1] (normalised DOF positions)")
        k = Key(t, pos, line=del_.sourceline)
        ki = joint_interp
        for c in elements(del_):
            if c.tag == "interpolation":
                ki = _settings(Attrs(c, self.file), c).interpolation
        if da.has("interpolation"):
            ki = _settings(da, del_).interpolation
        k.interpolation = ki
        for n in KEY_PARAMS:
            setattr(k, n, _opt(da, n))
        return k


def _angle(a: Attrs, name: str) -> float:
    """A root angle in degrees: a number, optionally with the unit ``deg``; radians are refused
    (the format's angles are degrees), as is anything beyond ±360°."""
    if not a.has(name):
        return 0.0
    raw = a.str(name)
    text = raw.strip().lower()
    for unit in ("deg", "°"):
        if text.endswith(unit):
            text = text[: -len(unit)].strip()
            break
    else:
        if text.endswith("rad") or text.endswith("radians"):
            raise a.error(f"<root> {name}='{raw}': root angles are degrees, not radians "
                          f"(write {name}=\"90\" for a quarter turn)")
    try:
        v = float(text)
    except ValueError:
        raise a.error(f"<root> {name}='{raw}' is not a number of degrees") from None
    if not math.isfinite(v):
        raise a.error(f"<root> {name}='{raw}' is not a finite number")
    if abs(v) > MAX_ANGLE_DEG:
        raise a.error(f"<root> {name}={v:g} is outside ±{MAX_ANGLE_DEG:g} degrees (root angles are degrees; "
                      "a key is a rotation, not a number of turns)")
    return v


def read_root(el, file: str, time: float) -> RootKey:
    """The :class:`RootKey` of a frame's ``<root x y z yaw pitch roll/>`` (metres; degrees,
    rotation ``Ry(yaw) @ Rx(pitch) @ Rz(roll)``; every attribute defaults to 0)."""
    a = Attrs(el, file)
    p = []
    for n in ("x", "y", "z"):
        v = a.float(n, 0.0)
        if abs(v) > MAX_POSITION:
            raise a.error(f"<root> {n}={v:g} is more than {MAX_POSITION:g} m away")
        p.append(v)
    yaw, pitch, roll = (_angle(a, n) for n in ("yaw", "pitch", "roll"))
    q = quat_from_euler(yaw, pitch, roll)
    try:
        quat = (float(q[0]), float(q[1]), float(q[2]), float(q[3]))
        return RootKey(time, (p[0], p[1], p[2]), quat, line=el.sourceline)
    except VartengError as e:
        raise a.error(e.message) from None
