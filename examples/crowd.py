"""A crowd that goes somewhere: humanoids walking paths — half of them round a circle, half along
a loop of waypoints — turning smoothly, rendered headless to an MP4 with the public render API.

    python examples/crowd.py --bodies 100 --seconds 6 --out crowd.mp4

Every body plays the built-in walk, whose root channel carries it forward (root motion), at its
own phase and its own pace (``play(..., speed=one_per_body)``, factors in 1 ± ``--spread``: a
slower body plays the same steps over a longer time, so it covers proportionally less ground);
each tick the script steers every body by turning its heading towards its path
(``Player.set_root`` with the body's current position and a new yaw), at most ``--turn`` degrees
a second, so corners are rounded, never snapped. The renderer takes the bodies' root transforms
as its placement and ``Player.local_world`` as its matrices, so its culling and floor follow them.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import varteng
from varteng.render import Offscreen, Renderer, parse_size, write_video

RADIUS = 6.0  # m, the circle
WAYPOINTS = np.array([[-4.0, -4.0], [4.0, -4.0], [4.0, 4.0], [-4.0, 4.0]]) * 1.6  # (x, z) m, a loop


def heading_to(dx: np.ndarray, dz: np.ndarray) -> np.ndarray:
    """The yaw (radians about +Y, 0 facing +Z) that faces the direction (dx, dz)."""
    return np.arctan2(dx, dz)


def steer(pos: np.ndarray, circle: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Desired headings (radians) of every body and the waypoint index each one heads for."""
    x, z = pos[:, 0], pos[:, 2]
    want = np.empty(len(pos))
    # the circle: along the tangent (anticlockwise seen from above), pulled back to the radius
    r = np.hypot(x, z) + 1e-9
    tangent = heading_to(z / r, -x / r)
    want[circle] = (tangent + 0.8 * np.tanh(r - RADIUS))[circle]
    # the waypoints: towards the current one, the next when within 1.5 m
    wp = WAYPOINTS[goal]
    near = np.hypot(wp[:, 0] - x, wp[:, 1] - z) < 1.5
    goal = np.where(near & ~circle, (goal + 1) % len(WAYPOINTS), goal)
    wp = WAYPOINTS[goal]
    want[~circle] = heading_to(wp[:, 0] - x, wp[:, 1] - z)[~circle]
    return want, goal


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bodies", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--fps", type=float, default=24.0)
    ap.add_argument("--size", default="640x360")
    ap.add_argument("--turn", type=float, default=90.0, help="largest turn rate, degrees a second")
    ap.add_argument("--out", default="crowd.mp4")
    ap.add_argument("--spread", type=float, default=0.15, help="per-body speed factors in 1 ± spread")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    size = parse_size(args.size)
    rng = np.random.default_rng(args.seed)
    n = args.bodies

    scene = varteng.humanoid()
    player = varteng.Player(scene, rate=60, bodies=n, dtype="float32", seed=args.seed)
    circle = np.arange(n) % 2 == 0
    # start spread along the paths: round the circle, and along the waypoint loop
    ang = rng.uniform(0, 2 * math.pi, n)
    start = np.column_stack([RADIUS * np.cos(ang), np.zeros(n), RADIUS * np.sin(ang)])
    k = rng.integers(0, len(WAYPOINTS), n)
    t = rng.uniform(0, 1, n)[:, None]
    seg = WAYPOINTS[k] * (1 - t) + WAYPOINTS[(k + 1) % len(WAYPOINTS)] * t
    start[~circle] = np.column_stack([seg[:, 0], np.zeros(n), seg[:, 1]])[~circle]
    start[:, [0, 2]] += rng.normal(0, 0.3, (n, 2))
    goal = (k + 1) % len(WAYPOINTS)
    want, goal = steer(start, circle, goal)
    player.set_root(start, yaw=np.degrees(want))
    speeds = rng.uniform(1.0 - args.spread, 1.0 + args.spread, n)
    player.play(varteng.walk_action(scene), offset=-rng.uniform(0, 1.1, n), speed=speeds)

    max_turn = math.radians(args.turn) / player.rate  # radians a tick
    frames_n = max(1, int(round(args.seconds * args.fps)))
    ticks = [int(round(i * player.rate / args.fps)) for i in range(frames_n)]

    def frames():
        nonlocal goal
        with Offscreen(size) as surf:
            r = Renderer(surf.ctx, scene)
            r.set_placement(player.root_matrices())
            cam = r.set_view(30.0, 38.0, aspect=size[0] / size[1])
            cam.target = np.array([0.0, 0.5, 0.0])
            cam.distance = 19.0
            for tick in ticks:
                while player.tick < tick:
                    pos, heading, _, _ = player.root_parts()
                    want, goal = steer(pos, circle, goal)
                    turn = np.clip((want - heading + math.pi) % (2 * math.pi) - math.pi, -max_turn, max_turn)
                    player.set_root(pos.copy(), yaw=np.degrees(heading + turn))
                    player.step()
                r.set_placement(player.root_matrices())
                r.draw(player.local_world, surf.fbo)
                yield surf.read()
            r.release()

    count = write_video(args.out, frames(), args.fps, total=frames_n, progress=False)
    pos = player.root_parts()[0]
    on_circle = np.abs(np.hypot(pos[circle, 0], pos[circle, 2]) - RADIUS)
    print(f"wrote {args.out}: {count} frames of {size[0]}x{size[1]}, {n} bodies at {speeds.min():.2f}-"
          f"{speeds.max():.2f}x speed; circle walkers within {on_circle.max():.2f} m of the circle")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
