"""V-ART scene XML → :class:`~varteng.scene.model.Scene` (VART-FORMATS §1).

The file is checked against ``schemas/vart-scene.xsd`` and then for meaning (ranges, zero axes,
joint types, duplicate joint names, OBJ files and objects). Every problem is a
:class:`~varteng.errors.FileFormatError` with file and line; :func:`check_scene` returns them all.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from lxml import etree

from ..errors import FileFormatError, VartengError
from ..files import confine
from ..limits import MAX_ANGLE, MAX_COORD, MAX_JOINTS, MAX_NODES, MAX_SCALE
from ..schema import schema_errors
from ..xmlio import Attrs, elements, parse_file
from .model import (
    JOINT_TYPES,
    Bezier,
    Camera,
    Cylinder,
    Dof,
    Joint,
    Light,
    Material,
    MeshObject,
    Modifier,
    Node,
    Scene,
    Sphere,
    Transform,
)
from .obj import read_obj

CONTENT_KINDS = ("transform", "joint", "sphere", "cylinder", "meshobject", "bezier",
                 "directionallight", "pointlight", "spotlight")


class _Reader:
    def __init__(self, path: Path, collect: bool, allow_outside: bool = False):
        self.path = path
        self.file = str(path)
        self.collect = collect
        self.allow_outside = allow_outside
        self.problems: list[VartengError] = []
        self.joint_names: dict[str, int] = {}
        self.n_nodes = 0

    def at(self, el) -> Attrs:
        return Attrs(el, self.file)

    def err(self, el, msg: str) -> FileFormatError:
        return FileFormatError(msg, self.file, el.sourceline if el is not None else None)

    def report(self, e: VartengError) -> None:
        if not self.collect:
            raise e
        self.problems.append(e)

    # -- helpers --------------------------------------------------------------------------------
    def child(self, el, tag: str, required: bool = True):
        for c in elements(el):
            if c.tag == tag:
                return c
        if required:
            raise self.err(el, f"<{el.tag}> needs a <{tag}> child")
        return None

    def xyz(self, el, tag: str, names=("x", "y", "z"), bound: float = MAX_COORD):
        return self.at(self.child(el, tag)).xyz(names, bound)

    def value(self, el, tag: str, bound: float = MAX_COORD) -> float:
        return self.at(self.child(el, tag)).float("value", lo=-bound, hi=bound)

    def _material(self, el) -> Material:
        m = self.material(el)
        assert m is not None  # required: a missing one raised
        return m

    def material(self, el, required: bool = True) -> Material | None:
        m = self.child(el, "material", required)
        if m is None:
            return None
        a = self.at(m)
        return Material(*a.xyz(("r", "g", "b"), MAX_COORD))

    # -- scene ----------------------------------------------------------------------------------
    def scene(self, root) -> Scene:
        if root.tag != "scene":
            raise self.err(root, f"root element is <{root.tag}>, a scene file starts with <scene>")
        sc = Scene(description=root.get("description", ""), path=self.path)
        for el in elements(root):
            try:
                if el.tag == "camera":
                    sc.cameras.append(self.camera(el))
                elif el.tag == "node":
                    sc.roots.append(self.node(el))
                else:
                    raise self.err(el, f"unknown element <{el.tag}> in <scene> (expected camera or node)")
            except VartengError as e:
                self.report(e)
        if not sc.roots and not self.problems:
            self.report(self.err(root, "scene has no node"))
        return sc

    def camera(self, el) -> Camera:
        a = self.at(el)
        return Camera(a.str("description", ""), a.str("type", "perspective"), self.xyz(el, "position"),
                      self.xyz(el, "target"), self.xyz(el, "up_vector"), line=el.sourceline)

    def node(self, el) -> Node:
        kids = elements(el)
        if not kids:
            raise self.err(el, "<node> has no content (its first element must be one of "
                               + ", ".join(CONTENT_KINDS) + ")")
        content, rest = kids[0], kids[1:]
        self.n_nodes += 1
        if self.n_nodes > MAX_NODES:
            raise self.err(el, f"more than {MAX_NODES} nodes (varteng.limits.MAX_NODES)")
        if content.tag == "node":
            raise self.err(content, "<node> starts with another <node>: its first element must be its content")
        fn = getattr(self, "n_" + content.tag, None)
        if fn is None:
            raise self.err(content, f"unknown node kind <{content.tag}> "
                                    f"(expected one of {', '.join(CONTENT_KINDS)})")
        n: Node = fn(content)
        n.line = content.sourceline
        for c in rest:
            try:
                if c.tag != "node":
                    raise self.err(c, f"unexpected <{c.tag}> after the content of a <node> "
                                      "(only <node> children follow)")
                n.children.append(self.node(c))
            except VartengError as e:
                self.report(e)
        return n

    # -- node kinds -----------------------------------------------------------------------------
    def n_transform(self, el) -> Transform:
        kids = elements(el)
        if len(kids) != 1:
            raise self.err(el, "<transform> holds exactly one of matrix, translation, scale, rotation")
        op = kids[0]
        a = self.at(op)
        desc = el.get("description", "")
        if op.tag == "matrix":
            vals = tuple(a.float(f"m{i}{j}", lo=-MAX_SCALE, hi=MAX_SCALE) for i in range(4) for j in range(4))
            if any(abs(vals[4 * i + 3] - (i == 3)) > 1e-9 for i in range(4)):
                raise a.error("a matrix's last row (m03 m13 m23 m33) must be 0 0 0 1: "
                              "scene transforms are affine")
            return Transform(desc, op="matrix", values=vals)
        if op.tag in ("translation", "scale"):
            return Transform(desc, op=op.tag, values=a.xyz(bound=MAX_COORD if op.tag == "translation" else MAX_SCALE))
        if op.tag == "rotation":
            ax = a.str("axis").lower()
            if ax not in ("x", "y", "z"):
                raise a.error(f"rotation axis '{ax}' is not x, y or z")
            return Transform(desc, op="rotation", values=(a.float("radians", lo=-MAX_ANGLE, hi=MAX_ANGLE),), axis=ax)
        raise self.err(op, f"unknown transform <{op.tag}> (expected matrix, translation, scale or rotation)")

    def n_joint(self, el) -> Joint:
        a = self.at(el)
        name = a.str("description")
        jtype = a.str("type")
        n_expected = JOINT_TYPES.get("polyaxial" if jtype == "poliaxial" else jtype)
        if n_expected is None:
            raise a.error(f"joint '{name}' has type '{jtype}' (expected uniaxial, biaxial or polyaxial)")
        if name in self.joint_names:
            raise a.error(f"duplicate joint name '{name}' (first at line {self.joint_names[name]})")
        self.joint_names[name] = el.sourceline
        if len(self.joint_names) > MAX_JOINTS:
            raise a.error(f"more than {MAX_JOINTS} joints (varteng.limits.MAX_JOINTS)")
        dofs = [self.dof(d, name) for d in elements(el) if d.tag == "dof"]
        for c in elements(el):
            if c.tag != "dof":
                raise self.err(c, f"unexpected <{c.tag}> in joint '{name}' (only <dof>)")
        if len(dofs) != n_expected:
            raise a.error(f"joint '{name}' is {jtype} ({n_expected} dof) but has {len(dofs)} <dof>")
        descs = [d.description for d in dofs]
        for d in dofs:
            if d.modifier is not None:
                rel = d.modifier.relation.upper()
                ids = {"FLEX": 0, "FLEXION": 0, "ADDUCT": 1, "ADDUCTION": 1, "TWIST": 2}
                k = ids.get(rel, descs.index(d.modifier.relation) if d.modifier.relation in descs else None)
                if k is None or k >= len(dofs) or dofs[k] is d:
                    raise FileFormatError(f"modifier of dof '{d.description}' relates to '{d.modifier.relation}',"
                                          f" which is not another dof of joint '{name}'", self.file, d.line)
        return Joint(name, type=jtype, dofs=dofs)

    def dof(self, el, joint: str) -> Dof:
        a = self.at(el)
        desc = a.str("description", "")
        pos = self.xyz(el, "position")
        axis = self.xyz(el, "axis")
        norm = math.sqrt(sum(c * c for c in axis))
        if norm < 1e-12:
            raise self.err(self.child(el, "axis"), f"dof '{desc}' of joint '{joint}' has a zero axis")
        r = self.child(el, "range")
        ra = self.at(r)
        lo, hi = ra.float("min", lo=-MAX_ANGLE, hi=MAX_ANGLE), ra.float("max", lo=-MAX_ANGLE, hi=MAX_ANGLE)
        if lo > hi:
            raise ra.error(f"dof '{desc}' of joint '{joint}' has min {lo:g} > max {hi:g}")
        rest = ra.float("rest") if ra.has("rest") else None
        if rest is not None and not 0.0 <= rest <= 1.0:
            raise ra.error(f"dof '{desc}' of joint '{joint}' has rest {rest:g} outside [0, 1] "
                           "(rest is a normalised position)")
        comfort = None
        c = self.child(el, "comfort_range", False)
        if c is not None:
            ca = self.at(c)
            clo, chi = ca.float("min", lo=-MAX_ANGLE, hi=MAX_ANGLE), ca.float("max", lo=-MAX_ANGLE, hi=MAX_ANGLE)
            crest = ca.float("rest") if ca.has("rest") else None
            if not lo <= clo <= chi <= hi:
                raise ca.error(f"dof '{desc}' of joint '{joint}': comfort range [{clo:g}, {chi:g}] is not "
                               f"inside the range [{lo:g}, {hi:g}]")
            comfort = (clo, chi, crest)
        evo = None
        e = self.child(el, "evoluta", False)
        if e is not None:
            evo = tuple(self.xyz(e, f"ponto{i}") for i in range(1, 5))
        mod = None
        m = self.child(el, "modifier", False)
        if m is not None:
            rel = self.at(self.child(m, "relation")).str("dof")
            pts = [(self.at(p).float("x", lo=-MAX_COORD, hi=MAX_COORD),
                    self.at(p).float("y", lo=-MAX_ANGLE, hi=MAX_ANGLE)) for p in elements(m) if p.tag == "point"]
            if len(pts) != 8:
                raise self.err(m, f"modifier of dof '{desc}' needs 8 <point x y> (two cubic Béziers), has {len(pts)}")
            for half in (pts[:4], pts[4:]):
                xs = [p[0] for p in half]
                if any(b < a_ for a_, b in zip(xs, xs[1:], strict=False)):
                    raise self.err(m, f"modifier of dof '{desc}': control points' x must not decrease")
            mod = Modifier(rel, tuple(pts))
        for k in elements(el):
            if k.tag not in ("position", "axis", "range", "comfort_range", "evoluta", "modifier"):
                raise self.err(k, f"unexpected <{k.tag}> in dof '{desc}'")
        return Dof(desc, pos, axis, lo, hi, rest, comfort, evo, mod, line=el.sourceline)

    def n_sphere(self, el) -> Sphere:
        r = self.value(el, "radius")
        if r <= 0:
            raise self.err(el, f"sphere radius {r:g} is not positive")
        return Sphere(el.get("description", ""), radius=r, material=self._material(el))

    def n_cylinder(self, el) -> Cylinder:
        r, h = self.value(el, "radius"), self.value(el, "height")
        if r <= 0 or h <= 0:
            raise self.err(el, f"cylinder radius {r:g} and height {h:g} must be positive")
        return Cylinder(el.get("description", ""), radius=r, height=h, material=self._material(el))

    def n_meshobject(self, el) -> MeshObject:
        a = self.at(el)
        fname, typ, desc = a.str("filename"), a.str("type", "obj"), a.str("description")
        if typ.lower() != "obj":
            raise a.error(f"meshobject type '{typ}' is not supported (only obj)")
        full = (self.path.parent / fname) if not os.path.isabs(fname) else Path(fname)
        within = None if self.allow_outside else self.path.parent
        try:
            if within is not None:
                confine(full, within, "OBJ file", fname, "allow_outside=True / --allow-outside")
        except FileFormatError as e:
            raise a.error(e.message) from None
        if not os.path.lexists(full):
            raise a.error(f"OBJ file '{fname}' not found")
        try:
            objs = read_obj(full, within=within)
        except FileFormatError as e:
            raise a.error(f"in OBJ file '{fname}': {e}") from None
        if desc not in objs:
            names = ", ".join(sorted(objs)) or "none"
            raise a.error(f"OBJ file '{fname}' has no object '{desc}' (it has: {names})")
        return MeshObject(desc, filename=fname, type=typ, material=self.material(el, False), mesh=objs[desc])

    def n_bezier(self, el) -> Bezier:
        return Bezier(el.get("description", ""), points=tuple(self.xyz(el, f"ponto{i}") for i in range(1, 5)))

    def _light(self, el) -> Light:
        col = self.at(self.child(el, "color"))
        en = self.at(self.child(el, "enabled"))
        L = Light(el.get("description", ""), light_type=el.tag,
                  intensity=self.value(el, "intensity"), ambient_intensity=self.value(el, "ambientIntensity"),
                  color=(*col.xyz(("red", "green", "blue"), MAX_COORD),
                         col.float("alpha", lo=-MAX_COORD, hi=MAX_COORD)),
                  enabled=en.bool("value"), position=self.xyz(el, "position"))
        if el.tag in ("pointlight", "spotlight"):
            L.attenuation = self.xyz(el, "attenuation")
        if el.tag == "spotlight":
            L.beam_width = self.value(el, "beam_Width")
            L.cut_off_angle = self.value(el, "cut_Off_Angle")
        return L

    n_directionallight = n_pointlight = n_spotlight = _light


def _read(path: str | os.PathLike[str], collect: bool,
          allow_outside: bool = False) -> tuple[Scene | None, list[VartengError]]:
    # The reader's own checks run first: their messages say what is wrong in V-ART's terms
    # ("dof 'x' has min 3 > max 1"); the schema then catches what the reader tolerates
    # (misplaced or extra elements and attributes of the wrong type).
    path = Path(path)
    root = parse_file(path)
    r = _Reader(path, collect, allow_outside)
    sc = r.scene(root)
    errs = schema_errors(root, "vart-scene.xsd", str(path))
    if collect:
        seen = {e.line for e in r.problems}
        r.problems.extend(e for e in errs if e.line not in seen)
    elif errs:
        raise errs[0]
    return sc, r.problems


def load_scene(path: str | os.PathLike[str], allow_outside: bool = False, **options) -> Scene:
    """Load a scene file: V-ART scene XML, or another format whose reader is registered for the
    file's suffix (:mod:`varteng.formats`; ``options`` go to that reader). Raises
    :class:`~varteng.errors.VartengError` (file:line: what) on malformed files, schema violations
    or meaning errors; nothing is returned half-loaded.

    The files a scene names (OBJ meshes, their MTL materials; a glTF file's buffers) must lie in
    the scene's folder, symlinks resolved, unless ``allow_outside=True`` (for trusted scenes)."""
    from ..formats import no_options, scene_reader

    reader = scene_reader(path)
    if reader is not None:
        if allow_outside:
            options["allow_outside"] = True
        return reader(path, **options)
    no_options(path, options)
    sc, _ = _read(path, collect=False, allow_outside=allow_outside)
    assert sc is not None
    sc.skeleton  # compile now: a skeleton that cannot be built is a load error  # noqa: B018
    return sc


def check_scene(path: str | os.PathLike[str], allow_outside: bool = False) -> list[VartengError]:
    """Every problem found in the scene file at ``path`` (empty when it is valid)."""
    try:
        sc, problems = _read(path, collect=True, allow_outside=allow_outside)
    except VartengError as e:
        return [e]
    if not problems and sc is not None:
        try:
            sc.skeleton  # noqa: B018
        except VartengError as e:
            problems.append(e)
    return problems


def from_string(text: str | bytes, path: str = "<string>", allow_outside: bool = False) -> Scene:
    """Load a scene from XML text (``path`` names it in messages and anchors relative OBJ files,
    which must lie in its folder unless ``allow_outside``)."""
    from ..xmlio import parse_bytes

    data = text.encode() if isinstance(text, str) else text
    root = parse_bytes(data, path)
    sc = _Reader(Path(path), False, allow_outside).scene(root)
    errs = schema_errors(root, "vart-scene.xsd", path)
    if errs:
        raise errs[0]
    sc.skeleton  # noqa: B018
    return sc


__all__ = ["load_scene", "check_scene", "from_string", "etree"]
