"""Which reader loads a file of another format, chosen by its suffix (DESIGN.md "Growing the house").

``scene/`` and ``runtime/`` never import ``interop/``: a reader registers itself here under its
suffix as a lazy reference ``"module:function"``, and :func:`varteng.load_scene` /
:func:`varteng.load_action` import it only when a file of that suffix is opened, so
``import varteng`` stays cheap. The built-in registrations live in :mod:`varteng.interop`.

A scene reader is called as ``reader(path, **options) -> Scene``; an action reader as
``reader(path, scene, **options) -> KeyframeAction``. Options are the keyword arguments the
caller gave ``load_scene``/``load_action`` beyond the path (``scale=`` for BVH, ``animation=``
for glTF); a V-ART XML file takes none.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from typing import Any

from .errors import VartengError

_SCENE_READERS: dict[str, str] = {}
_ACTION_READERS: dict[str, str] = {}
_MESH_READERS: dict[str, str] = {}


def _suffix(suffix: str) -> str:
    s = suffix.lower()
    if not s.startswith(".") or len(s) < 2:
        raise ValueError(f"a suffix starts with a dot: {suffix!r}")
    return s


def register_scene_reader(suffix: str, ref: str) -> None:
    """Load scenes of ``suffix`` (``".glb"``) with ``ref`` (``"package.module:function"``)."""
    _SCENE_READERS[_suffix(suffix)] = ref


def register_action_reader(suffix: str, ref: str) -> None:
    """Load actions of ``suffix`` with ``ref`` (``"package.module:function"``)."""
    _ACTION_READERS[_suffix(suffix)] = ref


def register_mesh_reader(suffix: str, ref: str) -> None:
    """Read the meshes a scene's ``<gltfmesh>`` names in files of ``suffix`` with ``ref``, called as
    ``reader(path, mesh, skin) -> varteng.scene.skin.MeshData``."""
    _MESH_READERS[_suffix(suffix)] = ref


def unregister(suffix: str) -> None:
    """Forget the scene and action readers registered for ``suffix`` (a no-op when there are none)."""
    s = _suffix(suffix)
    _SCENE_READERS.pop(s, None)
    _ACTION_READERS.pop(s, None)


def _resolve(ref: str) -> Callable[..., Any]:
    module, _, name = ref.partition(":")
    return getattr(importlib.import_module(module), name)


def _lookup(table: dict[str, str], path: str | os.PathLike[str]) -> Callable[..., Any] | None:
    _register_builtin()
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    ref = table.get(suffix)
    return None if ref is None else _resolve(ref)


def scene_reader(path: str | os.PathLike[str]) -> Callable[..., Any] | None:
    """The registered scene reader for ``path``'s suffix, or None (a V-ART XML scene)."""
    return _lookup(_SCENE_READERS, path)


def action_reader(path: str | os.PathLike[str]) -> Callable[..., Any] | None:
    """The registered action reader for ``path``'s suffix, or None (a V-ART XML action)."""
    return _lookup(_ACTION_READERS, path)


def mesh_reader(path: str | os.PathLike[str]) -> Callable[..., Any] | None:
    """The registered mesh reader for ``path``'s suffix, or None."""
    return _lookup(_MESH_READERS, path)


def scene_suffixes() -> list[str]:
    """Every suffix a scene can be loaded from, ``.xml`` first."""
    _register_builtin()
    return [".xml", *sorted(_SCENE_READERS)]


def action_suffixes() -> list[str]:
    """Every suffix an action can be loaded from, ``.xml`` first."""
    _register_builtin()
    return [".xml", *sorted(_ACTION_READERS)]


def no_options(path: str | os.PathLike[str], options: dict[str, Any]) -> None:
    """A V-ART XML file takes no reader options: name the ones given."""
    if options:
        names = ", ".join(sorted(options))
        raise VartengError(f"options {names} do not apply to a V-ART XML file", path)


_builtin_done = False


def _register_builtin() -> None:
    global _builtin_done
    if not _builtin_done:
        _builtin_done = True
        importlib.import_module("varteng.interop")  # registers its readers; imports no reader yet
