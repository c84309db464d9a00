"""`KeyframeAction` → keyframe XML (numbers in their shortest exact form)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from ...scene.model import DOF_IDS
from ...xmlio import fmt
from .model import KEY_PARAMS, SETTING_PARAMS

if TYPE_CHECKING:
    from .model import KeyframeAction, Settings


def _put(el, name: str, v) -> None:
    if v is not None:
        el.set(name, v if isinstance(v, str) else fmt(v))


def _put_settings(el, s: Settings) -> None:
    _put(el, "interpolation", s.interpolation)
    for n in SETTING_PARAMS:
        _put(el, n, getattr(s, n))


def _put_root(frame, k) -> None:
    """``<root x y z yaw pitch roll/>`` of a root key (metres, degrees; zeros left out)."""
    el = etree.SubElement(frame, "root")
    # degrees to 9 decimals (1e-11 rad: far below anything a body shows), so 30° reads "30"
    yaw, pitch, roll = (round(a, 9) + 0.0 for a in k.euler)
    for n, v in zip(("x", "y", "z", "yaw", "pitch", "roll"), (*k.position, yaw, pitch, roll), strict=True):
        if v != 0.0:
            el.set(n, fmt(v))


def write_keyframe_tree(act: KeyframeAction) -> etree._Element:
    """The keyframe XML tree of ``act`` (numbers in their shortest exact form)."""
    root = etree.Element("action", action_name=act.name, speed=fmt(act.speed),
                         cycle="true" if act.cycle else "false", numframes=str(act.numframes))
    if act.model is not None:
        root.set("model", act.model)
    if act.loop == "ping-pong":
        root.set("loop", act.loop)
    _put(root, "duration", act.duration)
    _put_tracks(root, act)
    _put_frames(root, act)
    return root


def _put_tracks(root: etree._Element, act: KeyframeAction) -> None:
    """The action's, joints' and DOFs' settings and the markers."""
    s = act.settings
    if not s.empty():
        el = etree.SubElement(root, "interpolation", type=s.interpolation or "linear")
        for n in SETTING_PARAMS:
            _put(el, n, getattr(s, n))
    for j, js in act.joint_settings.items():
        if not js.empty():
            el = etree.SubElement(root, "track", joint_name=j)
            _put_settings(el, js)
    for (j, d), ch in act.channels.items():
        if not ch.settings.empty():
            el = etree.SubElement(root, "track", joint_name=j, dofID=d)
            _put_settings(el, ch.settings)
    for m in act.markers:
        etree.SubElement(root, "marker", name=m.name, time=fmt(m.time))


def _put_frames(root: etree._Element, act: KeyframeAction) -> None:
    """The frames: every distinct key time (root keys included), joints in their first appearance
    order, DOFs in slot order. Reads each channel's arrays (an array-backed channel builds no Key
    object)."""
    joint_order: dict[str, list[tuple[str, tuple]]] = {}
    chans = []
    for (j, d), ch in act.channels.items():
        ka = ch.arrays()
        if not len(ka):
            continue
        joint_order.setdefault(j, [])
        names = ka.interpolation_names()
        params = [(n, [None if math.isnan(x) else fmt(x) for x in a.tolist()]) for n in KEY_PARAMS
                  if (a := ka.param(n)) is not None]
        chans.append((j, d, ka.times, [fmt(x) for x in ka.values.tolist()], names, params))
    roots = {k.time: k for k in act.root}
    times = np.unique(np.concatenate([c[2] for c in chans] + [np.array(sorted(roots), dtype=np.float64)]))
    # per frame, per joint: (dof, key index in its channel's lists)
    at: list[dict[str, list[tuple[int, int]]]] = [{} for _ in range(times.size)]
    for c, (j, _d, t, *_rest) in enumerate(chans):
        for i, f in enumerate(np.searchsorted(times, t).tolist()):
            at[f].setdefault(j, []).append((c, i))
    for f, t in enumerate(times.tolist()):
        fr = etree.SubElement(root, "frame", time=fmt(t))
        if t in roots:
            _put_root(fr, roots[t])
        joints = at[f]
        for j in joint_order:
            if j not in joints:
                continue
            jel = etree.SubElement(fr, "joint", joint_name=j)
            for c, i in sorted(joints[j], key=lambda x: DOF_IDS.index(chans[x[0]][1])):
                _, d, _, vals, names, params = chans[c]
                kel = etree.SubElement(jel, "dof", dofID=d, position=vals[i])
                if names[i] is not None:
                    kel.set("interpolation", names[i])
                for n, col in params:
                    if col[i] is not None:
                        kel.set(n, col[i])
