"""``varteng play``: a window playing a scene's actions in real time on the fixed-rate clock.

Keys: space pauses, left/right arrows step one tick back/forward (while paused; back replays from
the start, so it is exact), R restarts, K toggles the skeleton overlay, Esc quits. Mouse: left drag
orbits, right drag (or shift + left) pans, the wheel zooms. ``--watch`` hot-reloads action files.
"""

from __future__ import annotations

import time

from . import SUMMARY


def register(sub) -> None:
    from .inputs import add_scene_args

    p = sub.add_parser("play", help=SUMMARY["play"])
    add_scene_args(p)
    p.add_argument("--watch", action="store_true", help="reload action files when they change")
    p.add_argument("--size", default="960x720", metavar="WxH", help="window size (default 960x720)")
    p.add_argument("--bodies", type=int, default=1, metavar="N", help="a crowd of N bodies")
    p.add_argument("--camera", metavar="AZ,EL,DIST", help="initial camera (degrees, degrees, metres)")
    p.add_argument("--skeleton", action="store_true", help="start with the skeleton overlay on")
    p.add_argument("--frames", type=int, default=0, metavar="N",
                   help="close after N frames (for scripted runs; default: run until closed)")
    p.set_defaults(func=run)


class Session:
    """The player behind the window: pause, step, restart (a new player from tick 0)."""

    def __init__(self, scene, actions, bodies: int, watch: bool):
        self.scene, self.actions, self.bodies, self.watch = scene, actions, bodies, watch
        self.paused = False
        self.restart()

    def restart(self) -> None:
        from .render import make_player

        old = getattr(self, "player", None)
        if old is not None and hasattr(old, "close"):
            old.close()
        self.player = make_player(self.scene, self.actions, self.bodies, watch=self.watch)

    def toggle_pause(self) -> None:
        self.paused = not self.paused

    def step(self, n: int) -> None:
        if n > 0:
            self.player.step(n)
        elif n < 0:  # replay from the start to one tick earlier: the fixed clock makes it exact
            target = max(int(self.player.tick) + n, 0)
            self.restart()
            if target:
                self.player.step(target)

    def advance(self, seconds: float) -> None:
        if not self.paused:
            self.player.advance(seconds)


def run(args) -> int:
    from ..render import Renderer, Window, parse_size
    from ..render.viewer import Controls
    from .inputs import load_inputs
    from .render import apply_camera, draw_player

    size = parse_size(args.size)
    scene, actions = load_inputs(args.scene, args.actions)
    session = Session(scene, actions, args.bodies, args.watch)
    with Window(size, title=f"varteng play — {scene.description or 'scene'}") as win:
        r = Renderer(win.ctx, scene, skeleton=args.skeleton)
        r.set_placement(session.player.root_matrices())
        apply_camera(r, args.camera, size[0] / size[1])
        g = win.glfw

        def toggle_skeleton():
            r.skeleton = not r.skeleton

        Controls(win, r, {g.KEY_SPACE: session.toggle_pause, g.KEY_RIGHT: lambda: session.step(1),
                          g.KEY_LEFT: lambda: session.step(-1), g.KEY_R: session.restart,
                          g.KEY_K: toggle_skeleton})
        last = time.perf_counter()
        n = 0
        while not win.should_close:
            now = time.perf_counter()
            session.advance(min(now - last, 0.25))  # a stall is not replayed as a burst of ticks
            last = now
            fbo = win.begin()
            draw_player(r, session.player, fbo, viewport=(0, 0, *win.size))
            win.swap()
            n += 1
            if args.frames and n >= args.frames:
                break
        r.release()
    print(f"played {n} frames, {int(session.player.tick)} ticks")
    return 0
