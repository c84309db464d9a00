"""``varteng render``: a scene playing its actions, drawn headless to a PNG (one frame), an MP4 or
a GIF. Also the helpers ``play`` and ``demo`` share for driving a player tick by tick; reading the
SCENE / ACTION arguments is :mod:`varteng.commands.inputs`."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..errors import VartengError
from . import SUMMARY
from .inputs import add_play_args, add_scene_args, load_inputs, play_options


def register(sub) -> None:
    p = sub.add_parser("render", help=SUMMARY["render"])
    add_scene_args(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="OUT.png (the frame at --at), OUT.mp4 or OUT.gif (--seconds at --fps)")
    p.add_argument("--seconds", type=float, default=4.0, help="length of a video in seconds (default 4)")
    p.add_argument("--fps", type=float, default=30.0, help="video frames per second (default 30)")
    p.add_argument("--at", type=float, default=0.0, metavar="T",
                   help="time of a PNG's frame in seconds (default 0)")
    p.add_argument("--size", default="640x480", metavar="WxH", help="image size in pixels (default 640x480)")
    p.add_argument("--bodies", type=int, default=1, metavar="N",
                   help="a crowd of N bodies starting on a grid one metre apart, at random phases, "
                        "headings and speeds (0.85-1.15x; default 1)")
    p.add_argument("--camera", metavar="AZ,EL,DIST",
                   help="azimuth and elevation in degrees, distance in metres (default: frame the bodies)")
    p.add_argument("--skeleton", action="store_true", help="draw the skeleton overlay (pivots and bones)")
    p.add_argument("--samples", type=int, default=0, help="multisampling for smoother edges (0, 2, 4)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="a progress bar on stderr for a render longer than a second (default: on a terminal)")
    add_play_args(p)
    p.set_defaults(func=run)


#: the range of a crowd's per-body speed factors (``--bodies N``)
CROWD_SPEEDS = (0.85, 1.15)


def make_player(scene, actions, bodies: int = 1, rate: float = 60.0, watch: bool = False, seed: int = 0,
                options: list[dict] | None = None):
    """A player with every action playing from time 0 (``options``: the keyword arguments of
    ``Player.play`` for each, such as ``priority``, ``weight``, ``mask``); a crowd starts on a grid
    one metre apart (:func:`varteng.render.grid_placement`), each body at its own phase, heading
    and speed (:data:`CROWD_SPEEDS` × the action's)."""
    import numpy as np

    from ..render import grid_placement
    from ..runtime import Player

    if bodies < 1:
        raise VartengError(f"--bodies must be at least 1 (got {bodies})")
    p = Player(scene, rate=rate, bodies=bodies, seed=seed)
    offsets: float | np.ndarray = 0.0
    speeds: float | np.ndarray = 1.0
    if bodies > 1:  # a crowd walking in step looks mechanical: start each part-way in, up to 1 s
        rng = np.random.default_rng(seed)
        offsets = -rng.uniform(0.0, 1.0, bodies)
        p.set_root(grid_placement(bodies)[:, :3, 3], yaw=rng.uniform(-180.0, 180.0, bodies))
        speeds = rng.uniform(*CROWD_SPEEDS, bodies)  # and at its own pace (its root motion with it)
    if watch and not any(isinstance(a, (str, Path)) for a in actions):
        import warnings

        warnings.warn("--watch: no action file to watch (the built-in walk is not a file)", stacklevel=2)
    for i, a in enumerate(actions):
        opts = options[i] if options else {}
        if watch and isinstance(a, (str, Path)):
            p.play(a, offset=offsets, speed=speeds, watch=True, **opts)
        else:
            p.play(a, offset=offsets, speed=speeds, **opts)
    return p


def advance_to(player, tick: int) -> None:
    """Step ``player`` forward to ``tick`` (never backwards)."""
    n = int(tick) - int(player.tick)
    if n > 0:
        player.step(n)


def apply_camera(renderer, text: str | None, aspect: float) -> None:
    from ..render.camera import OrbitCamera

    if text:
        az, el, dist = OrbitCamera.parse(text)
        renderer.set_view(az, el, dist, aspect)


def draw_player(renderer, player, framebuffer=None, viewport=None):
    """Draw every body of ``player`` where its root transform puts it: the roots are the
    renderer's placement (so its culling, floor and framing follow the bodies as they walk) and
    ``player.local_world`` its world matrices."""
    renderer.set_placement(player.root_matrices())
    return renderer.draw(player.local_world, framebuffer, viewport=viewport)


def frames(player, renderer, surface, ticks, each=None, pipelined: bool = True):
    """Rendered frames (H, W, 3) uint8 at each tick of ``ticks`` (ascending); ``each(player,
    renderer)``, if given, runs before each frame is drawn (a camera that follows);
    ``pipelined`` reads each back while the next is drawn (:meth:`Offscreen.stream`; the frames
    are read-only)."""
    if pipelined and hasattr(surface, "stream"):
        def draw(t, fbo):
            advance_to(player, t)
            if each is not None:
                each(player, renderer)
            draw_player(renderer, player, fbo)

        yield from surface.stream(draw, ticks)
        return
    for t in ticks:
        advance_to(player, t)
        if each is not None:
            each(player, renderer)
        draw_player(renderer, player, surface.fbo)
        yield surface.read()


def video_ticks(seconds: float, fps: float, rate: float) -> list[int]:
    """Player ticks of the frames of a video of ``seconds`` at ``fps``: frame k at time k / fps."""
    if not (seconds > 0 and math.isfinite(seconds)):
        raise VartengError(f"--seconds must be > 0 (got {seconds})")
    if not (fps > 0 and math.isfinite(fps)):
        raise VartengError(f"--fps must be > 0 (got {fps})")
    n = int(round(seconds * fps))
    return [int(round(k * rate / fps)) for k in range(max(n, 1))]


def run(args) -> int:
    from ..render import Offscreen, Renderer, parse_size, save_image, write_video

    out = Path(args.output)
    ext = out.suffix.lower()
    if ext not in (".png", ".mp4", ".gif"):
        raise VartengError(f"cannot write '{out.suffix or out.name}': the output must end in .png, .mp4 "
                           "or .gif")
    size = parse_size(args.size)
    if args.at < 0 or not math.isfinite(args.at):
        raise VartengError(f"--at must be a time >= 0 in seconds (got {args.at})")
    scene, actions = load_inputs(args.scene, [*args.actions, *args.play])
    player = make_player(scene, actions, args.bodies, options=play_options(args, actions, scene))
    rate = float(player.rate)
    with Offscreen(size, samples=args.samples) as surf:
        r = Renderer(surf.ctx, scene, skeleton=args.skeleton)
        r.set_placement(player.root_matrices())
        apply_camera(r, args.camera, size[0] / size[1])
        if ext == ".png":
            (img,) = frames(player, r, surf, [int(round(args.at * rate))])
            save_image(out, img)
            print(f"wrote {out} ({size[0]}x{size[1]}, t = {args.at:g} s)")
        else:
            from .progress import bar

            ticks = video_ticks(args.seconds, args.fps, rate)
            with bar(f"rendering {out.name}", args.progress, total=len(ticks)) as pb:
                def counted():
                    for img in frames(player, r, surf, ticks):
                        yield img
                        pb.update(1)

                n = write_video(out, counted(), args.fps, total=len(ticks), progress=False)
            print(f"wrote {out} ({n} frames, {size[0]}x{size[1]} at {args.fps:g} fps)")
        r.release()
    sys.stdout.flush()
    return 0
