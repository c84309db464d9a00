"""``varteng bake SCENE ACTION -o out.npz --fps F``: one pose per frame, as arrays."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("bake", help="bake an action to per-frame poses (.npz)")
    p.add_argument("scene", help="V-ART scene file, or 'humanoid' for the built-in one")
    p.add_argument("action", help="action file (either format), or 'walk' for the built-in walk")
    p.add_argument("-o", "--output", required=True, help="output .npz (frames, times, fps, dof_names)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--seconds", type=float, default=None,
                   help="how long to bake (default: the action's length / speed; one cycle if cyclic)")
    p.add_argument("--seed", type=int, default=0, help="seed of natural-motion noise")
    p.set_defaults(func=run)


def load_scene_arg(name: str | None):
    """A scene from a CLI argument: a path, or None / 'humanoid' for the built-in humanoid."""
    from ..scene import humanoid, load_scene

    return humanoid() if name in (None, "humanoid") else load_scene(name)


def load_action_arg(name: str | None, scene):
    """An action from a CLI argument: a path, or None / 'walk' for the built-in walk."""
    from ..runtime import load_action, walk_action

    return walk_action(scene) if name in (None, "walk") else load_action(name, scene)


def run(args) -> int:
    from ..runtime.bake import bake

    scene = load_scene_arg(args.scene)
    action = load_action_arg(args.action, scene)
    b = bake(scene, action, fps=args.fps, seconds=args.seconds, seed=args.seed)
    b.save(args.output)
    print(f"{args.output}: {b.frames.shape[0]} frames × {b.frames.shape[1]} dofs at {b.fps:g} fps "
          f"({b.times[-1]:.3f} s)")
    return 0
