"""Reading the SCENE and ACTION arguments of the commands: paths, or the built-ins (the humanoid
and its walk) when they are left out or named ``humanoid`` / ``walk``. Every command takes the
same names and the same defaults: a SCENE left out is the humanoid, an ACTION left out is the walk
(on a scene with the humanoid's joints), and a name that is neither a file nor a built-in is an
error naming it."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import VartengError

#: the built-in scene and action names every command accepts in place of a file
BUILTIN_SCENES = ("humanoid",)
BUILTIN_ACTIONS = ("walk",)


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
    if scene_arg in BUILTIN_ACTIONS:  # `render walk`: the humanoid playing it
        scene_arg, actions = None, [scene_arg, *actions]
    if scene_arg is None or scene_arg in BUILTIN_SCENES:
        scene = humanoid()
    elif scene_reader(scene_arg) is not None:  # another format (glTF, BVH): its own motion by default
        scene = load_scene(scene_arg)
        if not actions:
            actions = _own_motion(scene_arg, scene)
    else:
        _exists(scene_arg, "scene")
        root = parse_file(scene_arg)
        if root.tag == "action":
            scene, actions = humanoid(), [scene_arg, *actions]
        else:
            scene = load_scene(scene_arg)
    for i, a in enumerate(actions):
        if a in BUILTIN_ACTIONS:
            actions[i] = walk(scene)
        elif isinstance(a, (str, Path)):
            _exists(a, "action")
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


def _exists(name, what: str) -> None:
    """A name that is no file and no built-in: say so, with the built-in names (a path that is
    there but not a regular file is left to the reader's own message)."""
    if not Path(name).exists():
        builtin = BUILTIN_SCENES if what == "scene" else BUILTIN_ACTIONS
        raise VartengError(f"no such file (built-in {what}s: {', '.join(builtin)})", name)


def model_scene(action_path) -> str | None:
    """The scene file an action file's V-ART ``model`` attribute names, if it is beside the action
    (else None: the caller's default, the humanoid)."""
    from ..xmlio import parse_file

    try:
        root = parse_file(action_path)
    except VartengError:
        return None  # the caller's reading of the action reports it
    model = (root.get("model") or "").strip() if root.tag == "action" else ""
    if model and (Path(action_path).parent / model).is_file():
        return str(Path(action_path).parent / model)
    return None


def load_scene_arg(name: str | None):
    """A scene from a CLI argument: a path, or None / ``humanoid`` for the built-in humanoid."""
    from ..scene import humanoid, load_scene

    if name is None or name in BUILTIN_SCENES:
        return humanoid()
    _exists(name, "scene")
    return load_scene(name)


def load_action_arg(name: str | None, scene):
    """An action from a CLI argument: a path, or None / ``walk`` for the built-in walk."""
    from ..runtime import load_action

    if name is None or name in BUILTIN_ACTIONS:
        return walk(scene)
    _exists(name, "action")
    return load_action(name, scene)


# -- several actions: per-action priority, weight and mask -----------------------------------------
PLAY_RULE = """\
Several actions play at once, each from time 0 on one clock. Where two move the same DOF the
higher --priority wins it (default 1 each); at equal priority the action listed first takes
--weight (default 1) of the DOF and the next what is left, so at weight 1 the first listed wins
(V-ART's rule). --priority, --weight and --mask apply to the action named just before them (a
positional ACTION, or one given with --play ACTION; before any action: the first one), and may be
repeated for each action: walk.xml --play wave.xml --priority 2 --mask R_armJoint,R_forearmJoint
puts the wave's right arm over the walk."""


class _PerAction(argparse.Action):
    """--priority / --weight / --mask: recorded with the number of actions named before them."""

    def __call__(self, parser, namespace, values, option_string=None):
        opts = list(getattr(namespace, "action_opts", None) or [])
        n_pos = len(getattr(namespace, "actions", None) or [])
        n_play = len(getattr(namespace, "play", None) or [])
        opts.append((n_pos, n_play, self.dest, values, option_string))
        namespace.action_opts = opts


def add_play_args(p) -> None:
    """--play/--priority/--weight/--mask of ``render`` and ``play`` (see :data:`PLAY_RULE`)."""
    g = p.add_argument_group("several actions", PLAY_RULE)
    g.add_argument("--play", action="append", default=[], metavar="ACTION",
                   help="one more action to play (a file or 'walk'); the options after it are its own")
    g.add_argument("--priority", action=_PerAction, type=int, metavar="P",
                   help="priority of the action named before (an integer, default 1)")
    g.add_argument("--weight", action=_PerAction, type=float, metavar="W",
                   help="blend weight of the action named before (0 to 1000, default 1)")
    g.add_argument("--mask", action=_PerAction, metavar="JOINTS",
                   help="the joints (comma-separated; 'joint.DOF' for one DOF) the action named before "
                        "may move (default: all)")
    p.set_defaults(action_opts=[])


def play_options(args, actions: list, scene) -> list[dict]:
    """The keyword arguments of ``Player.play`` for each of ``actions`` (the scene argument's
    action first if it was one, then the positional actions, then the --play ones), from the
    per-action options of ``args``; a mask naming an unknown joint is an error naming it."""
    n_pos, n_play = len(args.actions), len(args.play)
    base = len(actions) - n_pos - n_play  # the scene argument's action, or the default walk
    out: list[dict] = [{} for _ in actions]
    for pos, play, dest, value, opt in args.action_opts:
        i = base + n_pos + play - 1 if play else (base + pos - 1 if pos else 0)
        if not 0 <= i < len(actions):
            raise VartengError(f"{opt} {value}: there is no action for it to apply to")
        if dest == "mask":
            names = [n.strip() for n in str(value).split(",") if n.strip()]
            if not names:
                raise VartengError(f"{opt} '{value}': expected joint names separated by commas")
            sk = scene.skeleton
            for n in names:
                if not (sk.has_joint(n) or ("." in n and n in sk.dof_names)):
                    raise VartengError(f"{opt} {value}: the scene has no joint '{n}' "
                                       f"(joints: {', '.join(sk.joint_names)})")
            value = names
        out[i][dest] = value
    return out
