"""``varteng ik [SCENE] --effector JOINT --target X,Y,Z``: solve IK once, print the error and the
iterations, and optionally write the solved pose as a one-frame keyframe action."""

from __future__ import annotations

import math

from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("ik", help=SUMMARY["ik"])
    p.add_argument("scene", nargs="?", help="V-ART scene file (default: the built-in humanoid)")
    p.add_argument("--effector", required=True, metavar="JOINT",
                   help="joint whose point should reach the target")
    p.add_argument("--target", required=True, metavar="X,Y,Z", help="world point in metres")
    p.add_argument("--method", default="ccd", choices=["ccd", "dls", "two-bone"])
    p.add_argument("--chain", metavar="J1,J2", help="joints that may move (default: the effector's limb, "
                   "up to the shoulder or thigh; two-bone: the two joints above the effector)")
    p.add_argument("--extent", default="limb", choices=["limb", "spine", "root"],
                   help="without --chain: the limb only (default), the limb and the spine, or up to the root")
    p.add_argument("--plain", action="store_true",
                   help="the plain solver: no comfort weights, rest pose or body-part avoidance")
    p.add_argument("--point", metavar="X,Y,Z", help="effector point in rest coordinates (default: the "
                   "pivot of the joint's first DOF)")
    p.add_argument("--pole", metavar="X,Y,Z", help="world direction the elbow or knee bends toward")
    p.add_argument("--tol", type=float, default=1e-4, help="metres (default 1e-4)")
    p.add_argument("--max-iter", type=int, default=100)
    p.add_argument("-o", "--output", metavar="POSE.xml",
                   help="write the solved pose as a one-frame keyframe action")
    p.set_defaults(func=run)


def _xyz(text: str, what: str) -> tuple[float, float, float]:
    from ..errors import VartengError

    parts = [s for s in text.replace(" ", ",").split(",") if s]
    try:
        v = tuple(float(s) for s in parts)
    except ValueError:
        v = ()
    if len(v) != 3 or not all(math.isfinite(c) for c in v):
        raise VartengError(f"{what} must be three numbers X,Y,Z, not '{text}'")
    return v  # type: ignore[return-value]


def run(args) -> int:
    from ..runtime import ik
    from .inputs import load_scene_arg

    scene = load_scene_arg(args.scene)
    sk = scene.skeleton
    target = _xyz(args.target, "--target")
    chain = [c.strip() for c in args.chain.split(",") if c.strip()] if args.chain else None
    point = _xyz(args.point, "--point") if args.point else None
    pole = _xyz(args.pole, "--pole") if args.pole else None
    r = ik.solve(sk, sk.rest_pose(), args.effector, target, method=args.method, chain=chain, tol=args.tol,
                 max_iter=args.max_iter, point=point, pole=pole, extent=args.extent, natural=not args.plain)
    state = "reached" if r.reached else "not reached: this is the closest pose found"
    print(f"{args.method}: error {r.error:.3g} m after {r.iterations} iterations ({state})")
    rest = sk.rest_pose()
    deg = [math.degrees(a) for a in sk.angles(r.pose)]
    for d in range(sk.n_dofs):
        if abs(r.pose[d] - rest[d]) > 1e-9:
            print(f"  {sk.dof_names[d]:<22} {r.pose[d]:.6f}  ({deg[d]:+.2f}°)")
    if args.output:
        act = ik.pose_action(sk, r.pose, name=f"ik {args.effector}")
        act.save(args.output)
        print(f"wrote {args.output}")
    return 0
