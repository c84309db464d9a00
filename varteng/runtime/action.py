"""Loading actions of either format, detected by content, and checking action files.

Both formats have the root ``<action>``; ``<frame>`` children make it a keyframe action (the
thesis' format, :mod:`varteng.runtime.keyframe`), ``<joint_movement>`` children a joint-mover
action (V-ART's own, :mod:`varteng.runtime.jointmover`).
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Union

from ..errors import FileFormatError, VartengError
from ..scene.model import Scene
from ..xmlio import elements, parse_bytes, parse_file
from .keyframe import KeyframeAction, read_keyframe

if TYPE_CHECKING:
    from ..scene.skeleton import Skeleton
    from .jointmover import JointMoverAction

Action = Union[KeyframeAction, "JointMoverAction"]


def _skeleton(scene) -> Skeleton | None:
    if scene is None:
        return None
    if isinstance(scene, Scene):
        return scene.skeleton
    if hasattr(scene, "joint_index"):
        return scene
    from ..scene import load_scene

    return load_scene(scene).skeleton


def detect_format(root, file: str) -> str:
    """``keyframe`` or ``joint-mover`` for a parsed action file (an error for anything else)."""
    if root.tag != "action":
        raise FileFormatError(f"not an action file: the root element is <{root.tag}>, expected <action>",
                              file, root.sourceline)
    tags = {c.tag for c in elements(root)}
    if "frame" in tags:
        return "keyframe"
    if "joint_movement" in tags:
        return "joint-mover"
    raise FileFormatError("the action has neither <frame> nor <joint_movement> children (an empty action)",
                          file, root.sourceline)


def read_action(root, file: str, scene=None, require: str | None = None) -> Action:
    """Build an action from a parsed tree (``require``: ``keyframe`` or ``joint-mover``)."""
    kind = detect_format(root, file)
    if require is not None and kind != require:
        raise FileFormatError(f"this is a {kind} action file; a {require} action is required here",
                              file, root.sourceline)
    sk = _skeleton(scene)
    if kind == "keyframe":
        return read_keyframe(root, file, sk)
    from .jointmover import read_joint_mover

    return read_joint_mover(root, file, sk)


def load_action(path: str | os.PathLike[str], scene=None, require: str | None = None, **options) -> Action:
    """Load an action file of either format (detected by content) and check its joint and DOF
    names against ``scene`` (a Scene, a Skeleton or a scene file; None: names are not checked
    until the action is played). ``require``: insist on ``keyframe`` or ``joint-mover``.
    A file of another format (glTF, BVH) goes to the reader registered for its suffix
    (:mod:`varteng.formats`) with ``scene`` and ``options``; it gives a keyframe action.
    Raises :class:`~varteng.errors.VartengError` naming file and line."""
    from ..formats import action_reader, no_options

    reader = action_reader(path)
    if reader is not None:
        if require not in (None, "keyframe"):
            raise FileFormatError(f"a {os.path.splitext(os.fspath(path))[1]} file gives a keyframe action; "
                                  f"a {require} action is required here", os.fspath(path))
        return reader(path, scene, **options)
    no_options(path, options)
    return read_action(parse_file(path), os.fspath(path), scene, require)


def action_from_string(text: str | bytes, scene=None, path: str = "<string>",
                       require: str | None = None) -> Action:
    """Load an action from XML text (``path`` names it in messages)."""
    data = text.encode() if isinstance(text, str) else text
    return read_action(parse_bytes(data, path), path, scene, require)


def check_action(path: str | os.PathLike[str],
                 scene_path: str | os.PathLike[str] | None = None) -> list[VartengError]:
    """Every problem found in the action file at ``path``, read against the scene at
    ``scene_path`` (default: the built-in humanoid); empty when it is valid. Used by
    ``varteng validate``."""
    from ..schema import schema_errors

    try:
        root = parse_file(path)
        kind = detect_format(root, os.fspath(path))
    except VartengError as e:
        return [e]
    xsd = "varteng-keyframe.xsd" if kind == "keyframe" else "vart-action.xsd"
    errs = schema_errors(root, xsd, os.fspath(path))
    if errs:
        return list(errs)
    try:
        if scene_path is None:
            from ..scene import humanoid

            scene = humanoid()
        else:
            from ..scene import load_scene

            scene = load_scene(scene_path)
    except VartengError as e:
        return [e]
    try:
        act = read_action(root, os.fspath(path), scene)
        act.compile(scene.skeleton)
    except VartengError as e:
        return [e]
    return []


__all__ = ["Action", "action_from_string", "check_action", "detect_format", "load_action", "read_action"]
