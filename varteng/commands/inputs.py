"""Reading the SCENE and ACTION arguments of the commands: paths, or the built-ins (the humanoid
and its walk) when they are left out or named ``humanoid`` / ``walk``."""

from __future__ import annotations

from pathlib import Path

from ..errors import VartengError


def add_scene_args(p) -> None:
    p.add_argument("scene", nargs="?", metavar="SCENE",
                   help="V-ART scene file, 'humanoid' (the default) or a capture (a .bvh file: its own "
                        "skeleton playing its motion); an action file here means the humanoid playing it")
    p.add_argument("actions", nargs="*", metavar="ACTION",
                   help="action files to play at once (default: the built-in walk on the humanoid)")


def load_inputs(scene_arg: str | None, action_args: list[str]):
    """(scene, actions) from the command line: ``actions`` are paths, or the built-in walk when
    none is given and the scene has the humanoid's joints."""
    from ..formats import scene_reader
    from ..scene import humanoid, load_scene
    from ..xmlio import parse_file

    actions: list = list(action_args)
    if scene_arg is None or scene_arg == "humanoid":
        scene = humanoid()
    elif scene_reader(scene_arg) is not None:  # another format (glTF, BVH): its own motion by default
        scene = load_scene(scene_arg)
        if not actions:
            actions = _own_motion(scene_arg, scene)
    else:
        root = parse_file(scene_arg)
        if root.tag == "action":
            scene, actions = humanoid(), [scene_arg, *actions]
        else:
            scene = load_scene(scene_arg)
    for a in actions:
        if isinstance(a, (str, Path)) and not Path(a).is_file():
            raise VartengError("action file not found", a)
    if not actions and scene.skeleton.has_joint("L_thighJoint") and scene.skeleton.has_joint("R_legJoint"):
        actions = [walk(scene)]
    return scene, actions


def _own_motion(path, scene) -> list:
    """The first animation of a file of another format that holds motion too, or none."""
    from ..formats import action_reader

    if action_reader(path) is None:
        return []
    from ..runtime import load_action

    try:
        return [load_action(path, scene)]
    except VartengError as e:
        import warnings

        warnings.warn(f"{path}: no motion played ({e.message})", stacklevel=3)
        return []


def walk(scene):
    """The built-in walk for ``scene`` (the humanoid's joint names)."""
    from ..runtime import walk_action

    return walk_action(scene)


def load_scene_arg(name: str | None):
    """A scene from a CLI argument: a path, or None / ``humanoid`` for the built-in humanoid."""
    from ..scene import humanoid, load_scene

    return humanoid() if name in (None, "humanoid") else load_scene(name)


def load_action_arg(name: str | None, scene):
    """An action from a CLI argument: a path, or None / ``walk`` for the built-in walk."""
    from ..runtime import load_action

    return walk(scene) if name in (None, "walk") else load_action(name, scene)
