"""Offscreen rendering at 640×480: 1, 100 and 1,000 instanced humanoids on a grid (matrix upload,
draw, full read-back) beside the honest floor (``varteng.render.bench.FloorLoop``: the same meshes,
levels of detail, camera, upload and read-back with a flat shader and nothing else), measured in
alternating runs so the ratio holds on a busy machine; a 4 s MP4 capture, pipelined and not; the
editor's frame at 1280×800.

Besides its rows, the section writes ``results["render"]``: ``{"bodies": [1, 100, 1000], "fps":
[...], "floor_fps": [...], "ratio": [...], "draw_calls": [...], ...}``.
"""

from __future__ import annotations

import time

from .harness import Section, summarise

NAME = "render"
TITLE = "Offscreen rendering 640×480"
TARGET_FPS = {1: 200, 100: 20, 1_000: 15}
RATIO_TARGET = 0.9
EDITOR_SIZE = (1280, 800)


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
    summary: dict = {"bodies": [], "fps": [], "floor_fps": [], "ratio": [], "draw_calls": [],
                     "floor_draw_calls": [], "triangles": [], "lod": [], "cpu_ratio": []}
    try:
        for n, fps_target in TARGET_FPS.items():
            frames = sec.runs({1: 120, 100: 40, 1_000: 20}[n], {1: 40, 100: 12, 1_000: 6}[n])
            p = bench.paired(n, frames=frames, repeats=repeats, surface=surf)
            for k in summary:
                summary[k].append(list(p[k]) if k == "lod" else p[k])
            label = f"render {n:,} humanoid{'s' if n > 1 else ''} (draw + upload + read-back)"
            fps, floor, ratio = summarise(p["fps_runs"]), summarise(p["floor_runs"]), summarise(p["ratio_runs"])
            f = sec.add(f"render.{n}.fps", label, "fps", value=fps.median, target=f">= {fps_target}",
                        draw_calls=p["draw_calls"], triangles=p["triangles"], lod=list(p["lod"]))
            f.min, f.max, f.runs = fps.min, fps.max, fps.runs
            f = sec.add(f"render.{n}.floor_fps", f"floor: bare instanced loop, same meshes and levels, flat "
                        f"shader ({n:,})", "fps", value=floor.median, draw_calls=p["floor_draw_calls"],
                        triangles=p["triangles"] - _extra_triangles(p, n))
            f.min, f.max, f.runs = floor.min, floor.max, floor.runs
            f = sec.add(f"render.{n}.ratio", f"renderer ÷ floor, {n:,} (pairs run back to back)", "×",
                        value=ratio.median, target=f">= {RATIO_TARGET}",
                        note="floor cached" if p["floor_cached"] else "")
            f.min, f.max, f.runs = ratio.min, ratio.max, ratio.runs
            c = summarise(p["cpu_ratio_runs"])
            f = sec.add(f"render.{n}.cpu_ratio", f"  the same by CPU time a frame, all threads: floor ÷ renderer "
                        f"({p['floor_cpu_ms']:.1f} / {p['cpu_ms']:.1f} ms)", "×", value=c.median,
                        note="steadier than frames/s on a busy machine")
            f.min, f.max, f.runs = c.min, c.max, c.runs
            sec.add(f"render.{n}.draw_calls", f"render {n:,}: draw calls per frame", "calls",
                    value=float(p["draw_calls"]), target="<= 10")
    finally:
        surf.release()
    sec.summary = summary
    _capture(sec, bench)
    _editor(sec)


def _extra_triangles(p: dict, n: int) -> int:
    """The renderer's triangles beyond the bodies' (the floor disc and two a shadow, unless they
    came from the cached floor layer)."""
    return 0 if p["floor_cached"] else 48 + 2 * n


def _capture(sec: Section, bench) -> None:
    runs, seconds = sec.runs(3, 1), sec.runs(4, 1)
    try:
        piped, plain = [], []
        for _ in range(runs):  # alternating, so the two see the same load
            piped.append(bench.capture_fps(seconds, pipelined=True)["fps"])
            plain.append(bench.capture_fps(seconds, pipelined=False)["fps"])
    except Exception as e:  # noqa: BLE001 - no ffmpeg: say so, keep going
        sec.failed("render.capture.fps", "capture 4 s 640×480 MP4 of the walk", "fps", e)
        return
    a, b = summarise(piped), summarise(plain)
    f = sec.add("render.capture.fps", f"capture {seconds} s 640×480 MP4 of the walk (pipelined read-back, "
                "writer thread, x264 superfast)", "fps", value=a.median)
    f.min, f.max, f.runs = a.min, a.max, a.runs
    f = sec.add("render.capture.sync_fps", "the same capture as before: read after each draw, encoded on "
                "the calling thread, x264 medium", "fps", value=b.median)
    f.min, f.max, f.runs = b.min, b.max, b.runs
    f = sec.add("render.capture.speedup", "capture speed-up over the path before", "×", value=a.median / b.median)
    sec.summary["capture_fps"], sec.summary["capture_sync_fps"] = a.median, b.median


def _editor(sec: Section) -> None:
    """The editor's frames per second at 1280×800 (its full interface, the walk playing), drawn
    offscreen (EGL): what a window under Xvfb shows is in RESULTS.md."""
    try:
        import varteng
        from varteng.editor.app import App
        from varteng.editor.commands import Editor
        from varteng.render import Offscreen
    except ImportError as e:
        sec.missing("render.editor.fps", "editor 1280×800", "fps", f"editor not available ({e})", target=">= 30")
        return
    frames = sec.runs(120, 40)
    try:
        ed = Editor(varteng.humanoid())
        with Offscreen(EDITOR_SIZE) as surf:
            app = App(ed, surf.ctx, EDITOR_SIZE)
            try:
                for _ in range(5):
                    app.frame(1 / 60, surf.fbo)
                ed.play()
                rates, cpu = [], []
                for _ in range(sec.runs(3, 1)):
                    c0, t0 = time.process_time(), time.perf_counter()
                    for _ in range(frames):
                        app.frame(1 / 60, surf.fbo)
                    surf.ctx.finish()
                    rates.append(frames / (time.perf_counter() - t0))
                    cpu.append(1e3 * (time.process_time() - c0) / frames)
            finally:
                app.release()
    except Exception as e:  # noqa: BLE001 - report, keep going
        sec.failed("render.editor.fps", "editor 1280×800", "fps", e, target=">= 30")
        return
    s = summarise(rates)
    f = sec.add("render.editor.fps", "editor 1280×800, walk playing (offscreen, full interface)", "fps",
                value=s.median, target=">= 30")
    f.min, f.max, f.runs = s.min, s.max, s.runs
    c = summarise(cpu)
    f = sec.add("render.editor.cpu_ms", "  the same: CPU time a frame, all threads (llvmpipe's rasteriser threads too)",
                "ms", value=c.median, note="steadier than frames/s on a busy machine")
    f.min, f.max, f.runs = c.min, c.max, c.runs
    sec.summary["editor_fps"], sec.summary["editor_cpu_ms"] = s.median, c.median
