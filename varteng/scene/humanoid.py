"""The built-in humanoid: ``varteng/data/humanoid.xml``, a V-ART scene file shipped with the
package (made by ``tools/make_humanoid.py``). Metres, Y up, facing +Z, 1.75 m tall, the joint
names and DOF counts of VART-FORMATS §5; its rest pose stands upright.

Two looks share the same joints: ``style="parts"`` (V-ART's capsules: spheres and cylinders, the
default) and ``style="skinned"`` (``humanoid_skinned.xml``: one smooth skinned body mesh,
``humanoid_skin.glb``, made by ``tools/make_humanoid_skin.py``; needs the ``[gltf]`` extra)."""

from __future__ import annotations

from pathlib import Path

from ..resources import data_dir
from .model import Scene

STYLES = {"parts": "humanoid.xml", "skinned": "humanoid_skinned.xml"}


def humanoid_path(style: str = "parts") -> Path:
    if style not in STYLES:
        from ..errors import VartengError

        raise VartengError(f"style must be one of {', '.join(STYLES)}, not {style!r}")
    return data_dir() / STYLES[style]


def humanoid(style: str = "parts") -> Scene:
    """A fresh copy of the built-in humanoid scene (edit it freely): ``style`` ``"parts"`` (the
    capsules) or ``"skinned"`` (a smooth skinned mesh on the same joints)."""
    from .reader import load_scene

    return load_scene(humanoid_path(style))
