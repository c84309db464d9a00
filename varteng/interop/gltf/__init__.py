"""glTF 2.0 import and export (DESIGN.md "Growing the house"; uses scene and runtime, never render).

- :func:`read_scene` (``varteng.load_scene("x.glb")``): nodes, meshes, skins, the default scene;
- :func:`read_action` (``varteng.load_action("x.glb", scene, animation=0)``): an animation as a
  keyframe action;
- :func:`read_mesh`: one mesh, for a V-ART scene's ``<gltfmesh>``;
- :func:`export` (``varteng.gltf.export(scene, actions, "out.glb")``): a scene and its actions as
  a ``.glb``.

Needs the ``[gltf]`` extra (pygltflib, scipy).
"""

from __future__ import annotations

from typing import Any


def read_scene(path, **options):
    from .importer import read_scene as f

    return f(path, **options)


def read_action(path, scene, **options):
    from .animation import read_action as f

    return f(path, scene, **options)


def read_mesh(path, mesh: int, skin: int | None = None):
    from .meshes import read_mesh as f

    return f(path, mesh, skin)


def export(scene, actions: Any = (), path="out.glb", **options):
    from .exporter import export as f

    return f(scene, actions, path, **options)


__all__ = ["export", "read_action", "read_mesh", "read_scene"]
