"""Bounds and the bounded reader, from :mod:`varteng.limits` and :mod:`varteng.files`."""

from __future__ import annotations

from ...files import read_bytes_bounded
from ...limits import MAX_GLTF_BYTES, MAX_JOINTS, MAX_KEYS, MAX_MESH_VERTICES, MAX_NODES, MAX_TIME

__all__ = ["MAX_GLTF_BYTES", "MAX_JOINTS", "MAX_KEYS", "MAX_MESH_VERTICES", "MAX_NODES", "MAX_TIME",
           "read_bytes_bounded"]
