"""``varteng export [SCENE] [ACTION ...] -o out.glb [--fps F] [--skinned | --parts]``: a scene
and its actions as a binary glTF 2.0 file (:mod:`varteng.interop.gltf.exporter`). Defaults: the
built-in humanoid and its walk, as every command."""

from __future__ import annotations

from pathlib import Path

from ..errors import VartengError
from . import SUMMARY
from .inputs import add_scene_args, load_inputs


def register(sub) -> None:
    p = sub.add_parser("export", help=SUMMARY["export"])
    add_scene_args(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT.glb", help="the .glb file to write")
    p.add_argument("--fps", type=float, default=30.0, help="animation samples per second (default 30)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--skinned", dest="mode", action="store_const", const="skinned",
                   help="one skinned mesh (rigid parts follow their joint with weight 1)")
    g.add_argument("--parts", dest="mode", action="store_const", const="parts",
                   help="rigid parts as meshes of child nodes of the joint nodes")
    p.set_defaults(func=run, mode=None)


def run(args) -> int:
    from ..interop.gltf import export
    from ..runtime import load_action

    if Path(args.output).suffix.lower() != ".glb":
        raise VartengError("the output of export is a binary glTF file: name it *.glb", args.output)
    scene, actions = load_inputs(args.scene, args.actions)
    acts = [load_action(a, scene) if isinstance(a, (str, Path)) else a for a in actions]
    info = export(scene, acts, args.output, fps=args.fps, mode=args.mode)
    print(f"{args.output}: {int(info['nodes'])} nodes, {int(info['animations'])} animations, "
          f"{int(info['bytes'])} bytes")
    return 0
