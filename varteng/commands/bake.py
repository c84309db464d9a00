"""``varteng bake SCENE ACTION -o out.npz --fps F``: one pose per frame, as arrays."""

from __future__ import annotations

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("bake", help=SUMMARY["bake"])
    p.add_argument("scene", help="V-ART scene file, or 'humanoid' for the built-in one")
    p.add_argument("action", help="action file (either format), or 'walk' for the built-in walk")
    p.add_argument("-o", "--output", required=True, help="output .npz (frames, times, fps, dof_names)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--seconds", type=float, default=None,
                   help="how long to bake (default: the action's length / speed; one cycle if cyclic)")
    p.add_argument("--seed", type=int, default=0, help="seed of natural-motion noise")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..runtime.bake import bake
    from .inputs import load_action_arg, load_scene_arg

    scene = load_scene_arg(args.scene)
    action = load_action_arg(args.action, scene)
    b = bake(scene, action, fps=args.fps, seconds=args.seconds, seed=args.seed)
    b.save(args.output)
    print(f"{args.output}: {b.frames.shape[0]} frames × {b.frames.shape[1]} dofs at {b.fps:g} fps "
          f"({b.times[-1]:.3f} s)")
    return 0
