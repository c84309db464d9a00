"""``varteng bake SCENE ACTION -o out.npz --fps F``: one pose per frame, as arrays."""

from __future__ import annotations

import argparse

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("bake", help=SUMMARY["bake"])
    p.add_argument("scene", nargs="?", metavar="SCENE",
                   help="V-ART scene file, or 'humanoid' (the default); an action file or 'walk' here "
                        "means the humanoid playing it")
    p.add_argument("action", nargs="?", metavar="ACTION",
                   help="action file (either format), or 'walk' (the default: the built-in walk)")
    p.add_argument("-o", "--output", help="output .npz (frames, times, fps, dof_names); default: "
                                          "ACTION_NAME.npz in the current folder")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="a progress bar on stderr for a bake longer than a second (default: on a terminal)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--seconds", type=float, default=None,
                   help="how long to bake (default: the action's length / speed; one cycle if cyclic)")
    p.add_argument("--seed", type=int, default=0, help="seed of natural-motion noise")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..runtime.bake import bake
    from .inputs import load_inputs
    from .progress import bar

    scene, actions = load_inputs(args.scene, [args.action] if args.action else [])
    if not actions:
        from ..errors import VartengError

        raise VartengError("no action to bake (give an action file: the scene has not the humanoid's joints)")
    action = actions[0]
    with bar("baking", args.progress, unit="frame") as pb:
        b = bake(scene, action, fps=args.fps, seconds=args.seconds, seed=args.seed, progress=pb.done)
    out = args.output or f"{_file_name(b.action)}.npz"
    b.save(out)
    print(f"{out}: {b.frames.shape[0]} frames × {b.frames.shape[1]} dofs at {b.fps:g} fps "
          f"({b.times[-1]:.3f} s)")
    return 0


def _file_name(name: str) -> str:
    """The action's name as a file name in the current folder (only letters, digits, - and _)."""
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in name).strip("_")
    return safe or "action"
