"""Offscreen rendering at 640×480: 1, 100 and 1,000 instanced humanoids on a grid (matrix upload,
draw, read-back), with draw calls and triangles per frame, beside the bare instanced moderngl
loop drawing the same triangles (``varteng.render.bench``)."""

from __future__ import annotations

from .harness import Section, summarise

NAME = "render"
TITLE = "Offscreen rendering 640×480"
TARGET_FPS = {1: 200, 100: 20, 1_000: 15}


def run(sec: Section) -> None:
    try:
        from varteng.render import bench
        from varteng.render.context import Offscreen
    except ImportError as e:
        for n in TARGET_FPS:
            sec.missing(f"render.{n}.fps", f"render {n:,} humanoids", "fps", f"renderer not available ({e})",
                        target=f">= {TARGET_FPS[n]}")
        return
    try:
        surf = Offscreen((640, 480))
    except Exception as e:  # noqa: BLE001 - no EGL on this machine: say so, keep going
        for n in TARGET_FPS:
            sec.missing(f"render.{n}.fps", f"render {n:,} humanoids", "fps", f"no offscreen GL context ({e})",
                        target=f">= {TARGET_FPS[n]}")
        return
    repeats = sec.runs(7, 3)
    frames = sec.runs(60, 20)
    try:
        for n, fps_target in TARGET_FPS.items():
            res = [bench.render_fps(n, frames=frames, surface=surf) for _ in range(repeats)]
            fps = summarise([r["fps"] for r in res])
            last = res[-1]
            label = f"render {n:,} humanoid{'s' if n > 1 else ''} (draw + upload + read-back)"
            lod = list(last["lod"]) if last.get("lod") is not None else None
            sec.add(f"render.{n}.fps", label, "fps", value=fps.median, target=f">= {fps_target}",
                    draw_calls=last["draw_calls"], triangles=last["triangles"], lod=lod)
            f = sec.figures[-1]
            f.min, f.max, f.runs = fps.min, fps.max, fps.runs
            sec.add(f"render.{n}.draw_calls", f"render {n:,}: draw calls per frame", "calls",
                    value=float(last["draw_calls"]), target="<= 10")
            sec.add(f"render.{n}.triangles", f"render {n:,}: triangles per frame", "triangles",
                    value=float(last["triangles"]))
            each = max(1, int(last["triangles"]) // n)
            bare = summarise([bench.bare_fps(n, triangles_each=each, frames=frames)["fps"]
                              for _ in range(repeats)])
            sec.add(f"render.bare.{n}.fps", f"bare instanced moderngl loop, same {int(last['triangles']):,} "
                    "triangles", "fps", value=bare.median)
            f = sec.figures[-1]
            f.min, f.max, f.runs = bare.min, bare.max, bare.runs
    finally:
        surf.release()
