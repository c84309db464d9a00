"""The built-in humanoid: ``varteng/data/humanoid.xml``, a V-ART scene file shipped with the
package (made by ``tools/make_humanoid.py``). Metres, Y up, facing +Z, 1.75 m tall, the joint
names and DOF counts of VART-FORMATS §5; its rest pose stands upright."""

from __future__ import annotations

from pathlib import Path

from ..resources import data_dir
from .model import Scene


def humanoid_path() -> Path:
    return data_dir() / "humanoid.xml"


def humanoid() -> Scene:
    """A fresh copy of the built-in humanoid scene (edit it freely)."""
    from .reader import load_scene

    return load_scene(humanoid_path())
