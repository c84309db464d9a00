"""``varteng play``: a window playing a scene's actions in real time on the fixed-rate clock.

Keys: space pauses, left/right arrows step one tick back/forward (while paused; back replays from
the start, so it is exact), R restarts, K toggles the skeleton overlay, Esc quits. Mouse: left drag
orbits, right drag (or shift + left) pans, the wheel zooms. ``--watch`` hot-reloads action files.
"""

from __future__ import annotations

import time

from . import SUMMARY


def register(sub) -> None:
    from .inputs import add_play_args, add_scene_args

    p = sub.add_parser("play", help=SUMMARY["play"])
    add_scene_args(p)
    add_play_args(p)
    p.add_argument("--watch", action="store_true", help="reload action files when they change")
    p.add_argument("--size", default="960x720", metavar="WxH", help="window size (default 960x720)")
    p.add_argument("--bodies", type=int, default=1, metavar="N", help="a crowd of N bodies")
    p.add_argument("--camera", metavar="AZ,EL,DIST", help="initial camera (degrees, degrees, metres)")
    p.add_argument("--skeleton", action="store_true", help="start with the skeleton overlay on")
    p.add_argument("--frames", type=int, default=0, metavar="N",
                   help="close after N frames (for scripted runs; default: run until closed)")
    p.set_defaults(func=run)


class Session:
    """The player behind the window: pause, step, restart (a new player from tick 0), a playback
    speed, and the result of the last hot reload (for the status line)."""

    def __init__(self, scene, actions, bodies: int, watch: bool, options: list[dict] | None = None):
        self.scene, self.actions, self.bodies, self.watch = scene, actions, bodies, watch
        self.options = options
        self.paused = False
        self.speed = 1.0
        self.last_reload: str | None = None
        self.restart()

    def restart(self) -> None:
        from .render import make_player

        old = getattr(self, "player", None)
        if old is not None and hasattr(old, "close"):
            old.close()
        self.player = make_player(self.scene, self.actions, self.bodies, watch=self.watch, options=self.options)

    def toggle_pause(self) -> None:
        self.paused = not self.paused

    def faster(self, factor: float) -> None:
        """Multiply the playback speed by ``factor`` (kept within 1/64 to 64)."""
        self.speed = min(max(self.speed * factor, 1 / 64), 64.0)

    def step(self, n: int) -> None:
        if n > 0:
            self.player.step(n)
        elif n < 0:  # replay from the start to one tick earlier: the fixed clock makes it exact
            target = max(int(self.player.tick) + n, 0)
            self.restart()
            if target:
                self.player.step(target)
        self._events()

    def advance(self, seconds: float) -> None:
        if self.paused:
            self.player.settle()  # a reload while paused is taken (and reported) without ticking
        else:
            self.player.advance(seconds * self.speed)
        self._events()

    def _events(self) -> None:
        for e in self.player.poll_events():
            if e.kind == "reload":
                self.last_reload = f"reloaded {e.name or 'the action'}"
            elif e.kind == "reload_failed":
                self.last_reload = f"reload failed (kept the action): {e.detail}"

    @property
    def time(self) -> float:
        """Seconds on the player's clock."""
        return int(self.player.tick) / float(self.player.rate)

    def status(self) -> str:
        from ..editor.keys import status_text

        return status_text(self.time, self.paused, self.speed, self.last_reload)


def run(args) -> int:
    from ..render import Renderer, Window, parse_size
    from ..render.viewer import Controls
    from .inputs import load_inputs, play_options
    from .render import apply_camera, draw_player

    size = parse_size(args.size)
    scene, actions = load_inputs(args.scene, [*args.actions, *args.play])
    session = Session(scene, actions, args.bodies, args.watch, play_options(args, actions, scene))
    title = f"varteng play — {scene.description or 'scene'}"
    with Window(size, title=title) as win:
        from ..editor.keys import help_lines
        from ..editor.overlay import make_overlay

        r = Renderer(win.ctx, scene, skeleton=args.skeleton)
        r.set_placement(session.player.root_matrices())
        apply_camera(r, args.camera, size[0] / size[1])
        overlay = make_overlay(win.ctx)
        g = win.glfw
        state = {"help": False, "quit": False}

        def toggle(key: str):
            def f():
                state[key] = not state[key]
            return f

        def toggle_skeleton():
            r.skeleton = not r.skeleton

        def ctrl_q():
            if g.PRESS in (g.get_key(win.handle, g.KEY_LEFT_CONTROL), g.get_key(win.handle, g.KEY_RIGHT_CONTROL)):
                state["quit"] = True

        # the same keys as the editor (varteng.editor.keys); R still restarts, as before
        Controls(win, r, {g.KEY_SPACE: session.toggle_pause, g.KEY_RIGHT: lambda: session.step(1),
                          g.KEY_LEFT: lambda: session.step(-1), g.KEY_HOME: session.restart,
                          g.KEY_R: session.restart, g.KEY_S: toggle_skeleton, g.KEY_H: toggle("help"),
                          g.KEY_Q: ctrl_q, g.KEY_LEFT_BRACKET: lambda: session.faster(0.5),
                          g.KEY_RIGHT_BRACKET: lambda: session.faster(2.0), g.KEY_ESCAPE: lambda: None})
        last = time.perf_counter()
        n = 0
        shown_title = ""
        try:
            while not win.should_close and not state["quit"]:
                now = time.perf_counter()
                dt = min(now - last, 0.25)  # a stall is not replayed as a burst of ticks
                session.advance(dt)
                last = now
                fbo = win.begin()
                draw_player(r, session.player, fbo, viewport=(0, 0, *win.size))
                status = session.status()
                if overlay is not None:
                    overlay.draw(fbo, tuple(win.size), status, help_lines("play") if state["help"] else None, dt)
                if status != shown_title:  # the title carries the status line too (no imgui-bundle)
                    g.set_window_title(win.handle, f"{title} — {status}")
                    shown_title = status
                win.swap()
                n += 1
                if args.frames and n >= args.frames:
                    break
        finally:
            if overlay is not None:
                overlay.release()
            r.release()
    print(f"played {n} frames, {int(session.player.tick)} ticks; {session.status()}")
    return 0
