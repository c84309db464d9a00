"""Other formats: glTF 2.0, BVH, retargeting and keyframe reduction (DESIGN.md "Growing the house").

Uses ``scene`` and ``runtime``, never ``render``. Importing this package is cheap: it only
registers each reader under its file suffix (:mod:`varteng.formats`); a reader module is imported
when a file of its suffix is first opened.
"""

from ..formats import register_action_reader, register_mesh_reader, register_scene_reader

# Each reader adds its lines here (a lazy "module:function" reference per suffix).
for _suffix in (".glb", ".gltf"):
    register_scene_reader(_suffix, "varteng.interop.gltf:read_scene")
    register_action_reader(_suffix, "varteng.interop.gltf:read_action")
    register_mesh_reader(_suffix, "varteng.interop.gltf:read_mesh")
register_scene_reader(".bvh", "varteng.interop.bvh:read_scene")
register_action_reader(".bvh", "varteng.interop.bvh:read_action")

__all__ = ["register_action_reader", "register_mesh_reader", "register_scene_reader"]
