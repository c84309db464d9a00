"""``varteng demo``: the main job on the built-in humanoid. Until the renderer lands it prints
the humanoid's tree and its joints' rest positions."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("demo", help="run the demo on the built-in humanoid")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..scene import humanoid
    from .info import scene_tree

    scene = humanoid()
    print(scene_tree(scene))
    sk = scene.skeleton
    world = sk.forward(sk.rest_pose())
    print("\njoint positions at rest (m):")
    for j, name in enumerate(sk.joint_names):
        d = sk.joint_dofs[j, 0]
        x, y, z = (world[j] @ [*sk.centre[d], 1.0])[:3]
        print(f"  {name:<16} {x:+.3f} {y:+.3f} {z:+.3f}")
    return 0
