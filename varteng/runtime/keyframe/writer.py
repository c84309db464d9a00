"""`KeyframeAction` → keyframe XML (numbers in their shortest exact form)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from lxml import etree

from ...scene.model import DOF_IDS
from ...xmlio import fmt
from .model import KEY_PARAMS, SETTING_PARAMS

if TYPE_CHECKING:
    from .model import Key, KeyframeAction, Settings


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
    """The frames: every distinct key time (root keys included)."""
    # frames: every distinct key time, joints in their first appearance order, DOFs in slot order
    joint_order: dict[str, None] = {}
    for j, _ in act.channels:
        joint_order.setdefault(j, None)
    by_time: dict[float, dict[str, list[tuple[str, Key]]]] = {}
    for (j, d), ch in act.channels.items():
        for k in ch.keys:
            by_time.setdefault(k.time, {}).setdefault(j, []).append((d, k))
    roots = {k.time: k for k in act.root}
    for t in sorted(set(by_time) | set(roots)):
        fr = etree.SubElement(root, "frame", time=fmt(t))
        if t in roots:
            _put_root(fr, roots[t])
        joints = by_time.get(t, {})
        for j in joint_order:
            if j not in joints:
                continue
            jel = etree.SubElement(fr, "joint", joint_name=j)
            for d, k in sorted(joints[j], key=lambda x: DOF_IDS.index(x[0])):
                kel = etree.SubElement(jel, "dof", dofID=d, position=fmt(k.value))
                _put(kel, "interpolation", k.interpolation)
                for n in KEY_PARAMS:
                    _put(kel, n, getattr(k, n))
