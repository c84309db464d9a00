"""``varteng convert IN -o OUT [--to keyframe|joint-mover]``: between V-ART's joint-mover files
and the thesis' keyframe files."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("convert", help="convert an action between the joint-mover and keyframe formats")
    p.add_argument("input", help="action file (either format)")
    p.add_argument("-o", "--output", required=True, help="file to write")
    p.add_argument("--to", choices=("keyframe", "joint-mover"), default=None,
                   help="target format (default: the other one)")
    p.add_argument("--scene", default=None, help="scene the action is for (default: the built-in humanoid)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..formats import scene_reader
    from ..runtime import JointMoverAction, KeyframeAction, load_action, to_joint_mover, to_keyframe
    from ..scene import load_scene
    from .inputs import load_scene_arg

    # a capture (BVH) converts on its own skeleton unless --scene names one
    scene = load_scene(args.input) if args.scene is None and scene_reader(args.input) else load_scene_arg(args.scene)
    action = load_action(args.input, scene)
    capture = scene_reader(args.input) is not None  # a capture gives a keyframe action: keep it one
    target = args.to or ("keyframe" if capture or isinstance(action, JointMoverAction) else "joint-mover")
    if target == "keyframe":
        out = action if isinstance(action, KeyframeAction) else to_keyframe(action, scene)
    else:
        out = action if isinstance(action, JointMoverAction) else to_joint_mover(action)
    out.save(args.output)
    print(f"{args.output}: {target} action '{out.name}'")
    return 0
