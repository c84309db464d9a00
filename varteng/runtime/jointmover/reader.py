"""V-ART action XML → :class:`JointMoverAction` (every error names file and line)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from lxml import etree

from ...errors import UnknownNameError
from ...xmlio import Attrs, elements
from .. import interp
from ..keyframe.model import dof_id
from .model import JM_TYPES, DofMovement, JointMovement, JointMoverAction, MoveError, Noise

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton


def _jm_interp(name: str, a: Attrs) -> str:
    c = interp.canonical(name)
    if c not in JM_TYPES:
        raise a.error(f"interpolation '{name}' is not one of V-ART's ({', '.join(JM_TYPES)})")
    return c


def read_joint_mover(root: etree._Element, file: str, skeleton: Skeleton | None) -> JointMoverAction:
    """Build a :class:`JointMoverAction` from a parsed ``<action>`` with ``<joint_movement>``
    children (names checked against ``skeleton`` when given)."""
    from ...schema import schema_errors

    errs = schema_errors(root, "vart-action.xsd", file)
    if errs:
        raise errs[0]
    a = Attrs(root, file)
    act = JointMoverAction(name=a.str("action_name"), speed=a.float("speed"), cycle=a.bool("cycle"),
                           model=a.str("model") if a.has("model") else None, path=Path(file),
                           skeleton=skeleton)
    for el in elements(root):
        if el.tag != "joint_movement":
            continue
        ja = Attrs(el, file)
        jm = JointMovement(ja.str("joint_name"), ja.float("duration"), line=el.sourceline)
        if ja.has("interpolation"):
            jm.interpolation = _jm_interp(ja.str("interpolation"), ja)
            jm.attribute_style = True
        for c in elements(el):
            ca = Attrs(c, file)
            if c.tag == "interpolation":
                jm.interpolation = _jm_interp(ca.str("type"), ca)
                jm.attribute_style = False
                jm.lo = ca.float("min") if ca.has("min") else None
                jm.hi = ca.float("max") if ca.has("max") else None
                for cc in elements(c):
                    if cc.tag in ("overshoot", "offset"):
                        setattr(jm, cc.tag, Attrs(cc, file).float("value"))
            elif c.tag == "dof_movement":
                try:
                    d = dof_id(ca.str("dofID"))
                except UnknownNameError as e:
                    raise ca.error(e.message) from None
                dm = DofMovement(d, ca.float("initialTime"), ca.float("finalTime"), ca.float("finalPosition"),
                                 ca.str("keyframe") if ca.has("keyframe") else None, line=c.sourceline)
                for cc in elements(c):
                    qa = Attrs(cc, file)
                    if cc.tag == "noise":
                        dm.noise = Noise(qa.float("amplitude"), qa.float("length"))
                    elif cc.tag == "error":
                        dm.error = MoveError(qa.float("overshoot", 0.0), qa.float("offset", 0.0),
                                             qa.float("peak_time", 0.9))
                jm.dofs.append(dm)
        act.movements.append(jm)
    act.validate()
    return act
