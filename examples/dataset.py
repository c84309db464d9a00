"""Offscreen frames to numpy for a data set: the humanoid walking across the floor, seen from
random cameras that follow it, rendered headless (EGL) into arrays, saved with the poses, the
joints' world positions and the cameras that made them.

    python examples/dataset.py --frames 64 --size 128x96 --out walk_dataset.npz

The .npz holds ``images`` (N, H, W, 3) uint8, ``poses`` (N, n_dofs) normalised DOF positions,
``joints`` (N, n_joints, 3) each joint's pivot in world space (metres, ``Player.joint_positions``),
``roots`` (N, 4, 4) the body's root transform, ``times`` (N,) seconds, ``cameras`` (N, 3)
azimuth, elevation (degrees) and distance (metres), and ``dof_names`` and ``joint_names``.
"""

from __future__ import annotations

import argparse

import numpy as np

import varteng
from varteng.render import Offscreen, Renderer, parse_size


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=64)
    ap.add_argument("--size", default="128x96")
    ap.add_argument("--out", default="walk_dataset.npz")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    size = parse_size(args.size)
    rng = np.random.default_rng(args.seed)

    scene = varteng.humanoid()
    player = varteng.Player(scene, rate=60, seed=args.seed)
    player.play(varteng.walk_action(scene))
    # frames at random ticks of the first few seconds, in order (the clock only runs forwards)
    ticks = np.sort(rng.choice(np.arange(1, 60 * 4), size=args.frames, replace=args.frames > 239))
    images = np.empty((args.frames, size[1], size[0], 3), np.uint8)
    poses = np.empty((args.frames, scene.skeleton.n_dofs))
    joints = np.empty((args.frames, scene.skeleton.n_joints, 3))
    roots = np.empty((args.frames, 4, 4))
    cameras = np.empty((args.frames, 3))
    with Offscreen(size) as surf:
        r = Renderer(surf.ctx, scene)
        for i, t in enumerate(ticks):
            player.step(int(t) - player.tick)
            r.set_placement(player.root_matrices())  # the renderer frames the body where it walked to
            cam = r.set_view(rng.uniform(0, 360), rng.uniform(0, 35), aspect=size[0] / size[1])
            r.draw(player.local_world, surf.fbo)
            images[i] = surf.read()
            poses[i] = player.pose
            joints[i] = player.joint_positions()
            roots[i] = player.root
            cameras[i] = (cam.azimuth, cam.elevation, cam.distance)
        r.release()
    np.savez_compressed(args.out, images=images, poses=poses, joints=joints, roots=roots, times=ticks / 60.0,
                        cameras=cameras, dof_names=np.array(scene.skeleton.dof_names),
                        joint_names=np.array(scene.skeleton.joint_names))
    print(f"wrote {args.out}: {args.frames} images of {size[0]}x{size[1]}, poses of {poses.shape[1]} dofs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
