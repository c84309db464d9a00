"""``varteng reduce ACTION -o out.xml [--tolerance M] [--scene SCENE]``: fewer keys, every joint and
end point within the tolerance (metres) of the original."""

from __future__ import annotations

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("reduce", help=SUMMARY["reduce"])
    p.add_argument("action", metavar="ACTION", help="keyframe action file (or a .bvh capture)")
    p.add_argument("-o", "--output", required=True, help="the reduced keyframe action file to write")
    p.add_argument("--tolerance", type=float, default=0.005, metavar="M",
                   help="largest distance in metres any joint or end point may move (default 0.005)")
    p.add_argument("--scene", default=None,
                   help="scene the action is for (default: a capture's own skeleton, else the humanoid)")
    p.add_argument("--scale", type=float, default=None, help="BVH units to metres (default 1)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..errors import VartengError
    from ..formats import scene_reader
    from ..interop.reduce import reduce_action
    from ..runtime import KeyframeAction, load_action
    from ..scene import load_scene
    from .inputs import load_scene_arg

    opts = {} if args.scale is None else {"scale": args.scale}
    if args.scene is None and scene_reader(args.action) is not None:
        scene = load_scene(args.action, **opts)
    else:
        scene = load_scene_arg(args.scene)
    action = load_action(args.action, scene, **opts)
    if not isinstance(action, KeyframeAction):
        raise VartengError("only keyframe actions can be reduced (varteng convert it first)", args.action)
    r = reduce_action(scene, action, args.tolerance)
    r.action.save(args.output)
    print(f"{args.output}: keys {r.keys_before} -> {r.keys_after} ({r.ratio:.1f}x), "
          f"{r.times.size} key times, max error {r.max_error:.4g} m (tolerance {args.tolerance:g} m)")
    return 0
