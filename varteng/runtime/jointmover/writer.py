"""`JointMoverAction` → V-ART action XML."""

from __future__ import annotations

from typing import TYPE_CHECKING

from lxml import etree

from ...xmlio import fmt

if TYPE_CHECKING:
    from .model import JointMoverAction


def write_joint_mover_tree(act: JointMoverAction) -> etree._Element:
    root = etree.Element("action", action_name=act.name, speed=fmt(act.speed),
                         cycle="true" if act.cycle else "false")
    if act.model is not None:
        root.set("model", act.model)
    for jm in act.movements:
        el = etree.SubElement(root, "joint_movement", joint_name=jm.joint, duration=fmt(jm.duration))
        plain = jm.lo is None and jm.hi is None and jm.overshoot is None and jm.offset is None
        if jm.attribute_style and plain:
            el.set("interpolation", jm.interpolation)
        else:
            ie = etree.SubElement(el, "interpolation", type=jm.interpolation)
            if jm.lo is not None:
                ie.set("min", fmt(jm.lo))
            if jm.hi is not None:
                ie.set("max", fmt(jm.hi))
            if jm.overshoot is not None:
                etree.SubElement(ie, "overshoot", value=fmt(jm.overshoot))
            if jm.offset is not None:
                etree.SubElement(ie, "offset", value=fmt(jm.offset))
        for dm in jm.dofs:
            de = etree.SubElement(el, "dof_movement", dofID=dm.dof, initialTime=fmt(dm.initial),
                                  finalTime=fmt(dm.final), finalPosition=fmt(dm.target))
            if dm.keyframe is not None:
                de.set("keyframe", dm.keyframe)
            if dm.noise is not None:
                etree.SubElement(de, "noise", amplitude=fmt(dm.noise.amplitude), length=fmt(dm.noise.length))
            if dm.error is not None:
                etree.SubElement(de, "error", overshoot=fmt(dm.error.overshoot), offset=fmt(dm.error.offset),
                                 peak_time=fmt(dm.error.peak_time))
    return root
