"""``varteng convert IN -o OUT [--to keyframe|joint-mover]``: between V-ART's joint-mover files
and the thesis' keyframe files; IN may also be an animation of another format (``walk.glb``,
``--animation`` picks one), on the scene of that same file unless ``--scene`` names another. An
XML action is read against the scene its V-ART ``model`` attribute names when that file is beside
it (else the humanoid). A joint-mover action converted to keyframes has its key values written
rounded to 12 decimals (0.85, not the 0.8500000000000001 the conversion's arithmetic leaves; a
1e-12 of a DOF's range is far below anything a body shows); key times are on the 1e-6 s grid."""

from __future__ import annotations

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("convert", help=SUMMARY["convert"])
    p.add_argument("input", help="action file (either format)")
    p.add_argument("-o", "--output", required=True, help="file to write")
    p.add_argument("--to", choices=("keyframe", "joint-mover"), default=None,
                   help="target format (default: the other one)")
    p.add_argument("--scene", default=None, help="scene the action is for (default: the file the action's "
                                                 "model attribute names, beside it; else the built-in "
                                                 "humanoid; IN itself for a glTF file)")
    p.add_argument("--animation", default=None, help="which animation of a glTF file: index or name (default 0)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..formats import action_reader, scene_reader
    from ..runtime import JointMoverAction, KeyframeAction, load_action, to_joint_mover, to_keyframe
    from ..scene import load_scene
    from .inputs import load_scene_arg, model_scene

    other = action_reader(args.input) is not None
    if args.scene is None and other and scene_reader(args.input) is not None:
        scene = load_scene(args.input)
    elif args.scene is None and not other and model_scene(args.input):
        scene = load_scene(model_scene(args.input))
    else:
        scene = load_scene_arg(args.scene)
    options = {"animation": args.animation} if other and args.animation is not None else {}
    if args.animation is not None and not other:
        from ..errors import VartengError

        raise VartengError("--animation applies to a glTF file only", args.input)
    action = load_action(args.input, scene, **options)
    target = args.to or ("keyframe" if other or isinstance(action, JointMoverAction) else "joint-mover")
    if target == "keyframe":
        out = action if isinstance(action, KeyframeAction) else to_keyframe(action, scene)
    else:
        out = action if isinstance(action, JointMoverAction) else to_joint_mover(action)
    if isinstance(out, KeyframeAction) and isinstance(action, JointMoverAction):
        out = _short(out)  # (a keyframe, BVH or glTF source is written exactly: its round trip is exact)
    out.save(args.output)
    print(f"{args.output}: {target} action '{out.name}'")
    return 0


def _short(act):
    """A copy of keyframe ``act`` with key values and tangents rounded to 12 decimals."""
    from dataclasses import replace

    from ..runtime.keyframe import KEY_PARAMS

    out = act.copy()
    for ch in out.channels.values():
        ch.keys = [replace(k, value=min(max(round(k.value, 12) + 0.0, 0.0), 1.0),
                           **{n: round(getattr(k, n), 12) + 0.0 for n in KEY_PARAMS if getattr(k, n) is not None})
                   for k in ch.keys]
    return out
