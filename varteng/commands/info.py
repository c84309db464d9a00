"""``varteng info FILE``: the scene graph as a tree."""

from __future__ import annotations

import math

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("info", help=SUMMARY["info"])
    p.add_argument("file", nargs="?", help="V-ART scene file (default: the built-in humanoid)")
    p.set_defaults(func=run)


def scene_tree(scene) -> str:
    """The tree text ``varteng info`` prints."""
    from ..scene.model import DOF_IDS, Joint, Light, MeshObject, Transform

    out = [f"scene '{scene.description}'" + (f" ({len(scene.cameras)} camera)" if scene.cameras else "")]

    def line(n, depth):
        pad = "  " * depth
        name = f" '{n.description}'" if n.description else ""
        extra = ""
        if isinstance(n, Transform):
            extra = f" {n.op}"
        elif isinstance(n, MeshObject):
            extra = f" from {n.filename} ({n.mesh.n_triangles if n.mesh else 0} triangles)"
        elif isinstance(n, Light):
            extra = "" if n.enabled else " (disabled)"
        elif isinstance(n, Joint):
            extra = f" {n.type}"
        out.append(f"{pad}{n.kind}{name}{extra}")
        if isinstance(n, Joint):
            for k, d in enumerate(n.dofs):
                ax = ", ".join(f"{c:g}" for c in d.axis)
                rest = f"{d.rest_position:.3f}"
                s = (f"{pad}    {DOF_IDS[k]:<6} '{d.description}' axis ({ax}) range "
                     f"[{math.degrees(d.min):.1f}°, {math.degrees(d.max):.1f}°] rest {rest}")
                if d.comfort:
                    s += f" comfort [{math.degrees(d.comfort[0]):.1f}°, {math.degrees(d.comfort[1]):.1f}°]"
                if d.evoluta:
                    s += " evoluta"
                if d.modifier:
                    s += f" limits coupled to {d.modifier.relation}"
                out.append(s)
        for c in n.children:
            line(c, depth + 1)

    for r in scene.roots:
        line(r, 1)
    return "\n".join(out)


def run(args) -> int:

    from .inputs import load_scene_arg

    scene = load_scene_arg(args.file)
    print(scene_tree(scene))
    sk = scene.skeleton
    print(f"{sk.n_joints} joints, {sk.n_dofs} dofs, {len(sk.attachments)} shapes")
    return 0
