""":class:`~varteng.scene.model.Scene` → V-ART scene XML. Numbers are written in their shortest
exact form, so loading the written file gives an equal scene."""

from __future__ import annotations

import os

from lxml import etree

from ..xmlio import fmt, write_tree
from .model import (
    Bezier,
    Camera,
    Cylinder,
    Dof,
    GltfMesh,
    Joint,
    Light,
    Material,
    MeshObject,
    Node,
    Scene,
    Sphere,
    Transform,
)


def _xyz(parent, tag: str, v, names=("x", "y", "z")):
    return etree.SubElement(parent, tag, {n: fmt(c) for n, c in zip(names, v, strict=True)})


def _value(parent, tag: str, v: float):
    etree.SubElement(parent, tag, value=fmt(v))


def _material(parent, m: Material):
    etree.SubElement(parent, "material", r=fmt(m.r), g=fmt(m.g), b=fmt(m.b))


def _dof(parent, d: Dof):
    el = etree.SubElement(parent, "dof", description=d.description)
    _xyz(el, "position", d.position)
    _xyz(el, "axis", d.axis)
    r = {"min": fmt(d.min), "max": fmt(d.max)}
    if d.rest is not None:
        r["rest"] = fmt(d.rest)
    etree.SubElement(el, "range", r)
    if d.comfort is not None:
        c = {"min": fmt(d.comfort[0]), "max": fmt(d.comfort[1])}
        if d.comfort[2] is not None:
            c["rest"] = fmt(d.comfort[2])
        etree.SubElement(el, "comfort_range", c)
    if d.evoluta is not None:
        e = etree.SubElement(el, "evoluta")
        for i, p in enumerate(d.evoluta, 1):
            _xyz(e, f"ponto{i}", p)
    if d.modifier is not None:
        m = etree.SubElement(el, "modifier")
        etree.SubElement(m, "relation", dof=d.modifier.relation)
        for x, y in d.modifier.points:
            etree.SubElement(m, "point", x=fmt(x), y=fmt(y))


def _gltfmesh(parent, n: GltfMesh) -> None:
    attrs = {"filename": n.filename, "mesh": str(n.mesh)}
    if n.skin is not None:
        attrs["skin"] = str(n.skin)
    etree.SubElement(parent, "gltfmesh", attrs, description=n.description)


def _content(parent, n: Node):
    if isinstance(n, Transform):
        el = etree.SubElement(parent, "transform", description=n.description)
        if n.op == "matrix":
            etree.SubElement(el, "matrix", {f"m{i}{j}": fmt(n.values[4 * i + j]) for i in range(4) for j in range(4)})
        elif n.op == "rotation":
            etree.SubElement(el, "rotation", axis=n.axis, radians=fmt(n.values[0]))
        else:
            _xyz(el, n.op, n.values)
    elif isinstance(n, Joint):
        el = etree.SubElement(parent, "joint", description=n.description, type=n.type)
        for d in n.dofs:
            _dof(el, d)
    elif isinstance(n, Sphere):
        el = etree.SubElement(parent, "sphere", description=n.description)
        _value(el, "radius", n.radius)
        _material(el, n.material)
    elif isinstance(n, Cylinder):
        el = etree.SubElement(parent, "cylinder", description=n.description)
        _value(el, "radius", n.radius)
        _value(el, "height", n.height)
        _material(el, n.material)
    elif isinstance(n, MeshObject):
        el = etree.SubElement(parent, "meshobject", filename=n.filename, type=n.type, description=n.description)
        if n.material is not None:
            _material(el, n.material)
    elif isinstance(n, Bezier):
        el = etree.SubElement(parent, "bezier", description=n.description)
        for i, p in enumerate(n.points, 1):
            _xyz(el, f"ponto{i}", p)
    elif isinstance(n, Light):
        el = etree.SubElement(parent, n.light_type, description=n.description)
        _value(el, "intensity", n.intensity)
        _value(el, "ambientIntensity", n.ambient_intensity)
        _xyz(el, "color", n.color, ("red", "green", "blue", "alpha"))
        etree.SubElement(el, "enabled", value="true" if n.enabled else "false")
        _xyz(el, "position", n.position)
        if n.light_type in ("pointlight", "spotlight"):
            _xyz(el, "attenuation", n.attenuation or (1.0, 0.0, 0.0))
        if n.light_type == "spotlight":
            _value(el, "beam_Width", n.beam_width if n.beam_width is not None else 0.5)
            _value(el, "cut_Off_Angle", n.cut_off_angle if n.cut_off_angle is not None else 0.8)
    else:  # pragma: no cover - the model has no other kinds
        raise TypeError(f"cannot write node {n!r}")


def _node(parent, n: Node):
    el = etree.SubElement(parent, "node")
    if isinstance(n, GltfMesh):  # varteng's extension of V-ART scenes
        _gltfmesh(el, n)
    else:
        _content(el, n)
    for c in n.children:
        _node(el, c)


def _camera(parent, c: Camera):
    el = etree.SubElement(parent, "camera", description=c.description, type=c.type)
    _xyz(el, "position", c.position)
    _xyz(el, "target", c.target)
    _xyz(el, "up_vector", c.up)


def scene_to_tree(scene: Scene) -> etree._Element:
    root = etree.Element("scene", description=scene.description)
    for c in scene.cameras:
        _camera(root, c)
    for n in scene.roots:
        _node(root, n)
    return root


def save_scene(scene: Scene, path: str | os.PathLike[str]) -> None:
    """Write ``scene`` as a V-ART scene file at ``path`` (atomically). OBJ file names are written
    as they were loaded: relative to the scene's folder."""
    write_tree(scene_to_tree(scene), path)
