"""``varteng retarget SOURCE.bvh|.glb [--anim N] [--to SCENE] -o action.xml [--map MAP.json]
[--tolerance M] [--plant-feet]``: a capture's motion on a V-ART body, fitted within its DOF limits
(feet optionally kept planted during the capture's stance) and reduced."""

from __future__ import annotations

import os

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("retarget", help=SUMMARY["retarget"])
    p.add_argument("source", metavar="SOURCE", help="the capture: a .bvh file, or a .glb/.gltf with an animation")
    p.add_argument("--to", nargs="?", const="humanoid", default="humanoid", metavar="SCENE",
                   help="the V-ART scene to put it on (default: the built-in humanoid)")
    p.add_argument("-o", "--output", required=True, help="the keyframe action file to write")
    p.add_argument("--map", metavar="MAP.json", help='joint map {"source joint": "target joint", ...} '
                                                    "(default: a built-in map, or one chosen by name)")
    p.add_argument("--tolerance", type=float, default=0.005, metavar="M",
                   help="keyframe reduction error bound in metres (default 0.005; 0 keeps every key that "
                        "matters)")
    p.add_argument("--no-reduce", action="store_true", help="keep a key at every frame of the capture")
    p.add_argument("--anim", type=int, default=None, metavar="N", help="which animation of a glTF file (default 0)")
    p.add_argument("--scale", type=float, default=None, help="BVH units to metres (default 1)")
    p.add_argument("--plant-feet", action="store_true",
                   help="keep the target's feet planted while the source's are on the floor")
    p.set_defaults(func=run)


def source_options(path: str, scale: float | None, anim: int | None) -> dict:
    """Reader options for a capture file: ``scale`` for BVH, ``animation`` for glTF."""
    from ..errors import VartengError

    ext = os.path.splitext(path)[1].lower()
    opts: dict = {}
    if scale is not None:
        if ext != ".bvh":
            raise VartengError("--scale applies to BVH files", path)
        opts["scale"] = scale
    if anim is not None:
        if ext not in (".glb", ".gltf"):
            raise VartengError("--anim applies to glTF files", path)
        opts["animation"] = anim
    return opts


def run(args) -> int:
    from ..interop.jointmap import read_map
    from ..interop.retarget import retarget_report
    from ..runtime import load_action
    from ..scene import load_scene
    from .inputs import load_scene_arg

    opts = source_options(args.source, args.scale, args.anim)
    # the animation picks the action; the scene is the file's one skeleton (only scale applies)
    src_scene = load_scene(args.source, **{k: v for k, v in opts.items() if k != "animation"})
    src_action = load_action(args.source, src_scene, **opts)
    target = load_scene_arg(args.to)
    jm = read_map(args.map) if args.map else None
    res = retarget_report(src_scene, src_action, target, jm, None if args.no_reduce else args.tolerance,
                          plant_feet=args.plant_feet)
    res.action.save(args.output)
    print(f"joint map: {res.joint_map.source} ({len(res.joint_map.pairs)} joints)")
    print(res.table())
    line = f"{args.output}: {res.frames} frames, root translation x{res.scale:.4g}"
    if res.reduction is not None:
        r = res.reduction
        line += (f"; keys {r.keys_before} -> {r.keys_after} ({r.ratio:.1f}x) within {args.tolerance:g} m "
                 f"(max error {r.max_error:.4g} m)")
    print(line)
    if res.planting is not None:
        pl = res.planting
        print("planted feet: largest slide per stance " + ", ".join(
            f"{n} {a * 1e3:.1f} -> {b * 1e3:.1f} mm" for n, a, b in zip(pl.feet, pl.slide_before, pl.slide_after,
                                                                       strict=True)))
    return 0
