"""Embedding varteng in a host application that owns its window, its OpenGL context and its
framebuffer: the host opens a GLFW window itself, makes a moderngl context on it and an offscreen
framebuffer of its own; varteng's renderer draws the walking humanoid into the left part of that
framebuffer, the host draws its own side panel, then shows the whole frame in its window.

    python examples/host_app.py              # until the window is closed (Esc closes it)
    python examples/host_app.py --frames 60  # 60 frames, then exit (what the tests run, under Xvfb)
"""

from __future__ import annotations

import argparse
import time

import glfw
import moderngl

import varteng
from varteng.render import Renderer


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=0, help="stop after this many frames (0: run until closed)")
    ap.add_argument("--size", type=int, nargs=2, default=(960, 540), metavar=("W", "H"))
    ap.add_argument("--screenshot", metavar="PNG", help="save the last frame the host showed")
    args = ap.parse_args(argv)
    w, h = args.size

    # -- the host's own window, context and framebuffer -------------------------------------
    if not glfw.init():
        raise SystemExit("no display: run under a desktop or xvfb-run")
    glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
    glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
    glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
    glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
    window = glfw.create_window(w, h, "host application with varteng inside", None, None)
    glfw.make_context_current(window)
    ctx = moderngl.create_context()
    w, h = glfw.get_framebuffer_size(window)  # pixels (larger than the window's size on HiDPI screens)
    color = ctx.texture((w, h), 4)
    depth = ctx.depth_renderbuffer((w, h))
    frame = ctx.framebuffer([color], depth)

    # -- varteng: a scene, a player on the fixed clock, a renderer on the host's context --------
    scene = varteng.humanoid()
    player = varteng.Player(scene, rate=60)
    player.play(varteng.walk_action(scene), root_motion="in_place")  # walking on the spot, in view
    renderer = Renderer(ctx, scene)
    view_w = w * 2 // 3
    renderer.set_view(40.0, 12.0, aspect=view_w / h)

    last = time.perf_counter()
    n = 0
    while not glfw.window_should_close(window):
        now = time.perf_counter()
        player.advance(now - last)  # real time → whole ticks of the fixed clock
        last = now
        frame.use()
        frame.clear(0.12, 0.12, 0.14, 1.0, viewport=(view_w, 0, w - view_w, h))  # the host's panel
        renderer.draw(player.world, frame, viewport=(0, 0, view_w, h))
        ctx.copy_framebuffer(ctx.screen, frame)  # the host shows its framebuffer in its window
        glfw.swap_buffers(window)
        glfw.poll_events()
        if glfw.get_key(window, glfw.KEY_ESCAPE) == glfw.PRESS:
            break
        n += 1
        if args.frames and n >= args.frames:
            break

    if args.screenshot:
        from PIL import Image

        Image.frombytes("RGB", (w, h), frame.read(components=3)).transpose(Image.FLIP_TOP_BOTTOM).save(
            args.screenshot)
    renderer.release()
    for o in (frame, depth, color):
        o.release()
    glfw.destroy_window(window)
    glfw.terminate()
    print(f"host drew {n} frames; player at tick {player.tick} ({player.time:.2f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
