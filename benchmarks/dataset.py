"""Labelled dataset rendering (``varteng.dataset``): 640×480, one humanoid walking, every label
(RGB, id + depth pass, keypoints with visibility, three PNGs and the JSON record a frame).

- one worker: frames/s of the whole frame (render + labels + files), in this process, and the
  cost of each stage (pose, the one draw of image and labels + the image's read-back, the
  labels' read-back, keypoints and record, PNG encoding and writing);
- local processes: steady frames/s with 1 and 2 workers (the start-up of the workers, a spawn
  and an EGL context each, left out: the rate from a quarter of the frames done to the end);
- Ray: the same with 2 actors on a local ``ray.init(num_cpus=2)``, as the per-frame overhead
  over the local processes at the same worker count.

The machine's load moves every figure here (the header's load average); two workers can only
beat one by 1.7× when both cores are free.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from .harness import Section, summarise

NAME = "dataset"
TITLE = "Labelled datasets 640×480"
TARGET_FPS = 60.0

SPEC = {
    "seed": 1,
    "actions": [{"name": "walk"}],
    "camera": {"resolution": [640, 480], "azimuth": [0, 360], "elevation": [5, 25], "distance": [3.0, 4.0]},
    "lighting": {"intensity": [0.6, 1.1], "azimuth": [0, 360]},
    "sampling": {"duration": 60.0},
}


def _spec(frames: int, shard_frames: int):
    from varteng.dataset import parse_spec

    return parse_spec({**SPEC, "frames": frames, "shard_frames": shard_frames})


def _inline(sec: Section, frames: int) -> None:
    from varteng.dataset import png
    from varteng.dataset.draws import frame_setup
    from varteng.dataset.frames import FrameRenderer
    from varteng.dataset.shards import dumps

    spec = _spec(frames, frames)
    r = FrameRenderer(spec)
    stages: dict[str, list[float]] = {k: [] for k in ("pose", "rgb", "labels", "keypoints", "png_rgb", "png_depth",
                                                       "png_mask", "json")}
    total = []
    with tempfile.TemporaryDirectory() as d:
        folder = Path(d)
        for i in range(-3, frames):  # three warm-up frames
            t0 = time.perf_counter()
            f = r.render(frame_setup(spec, max(i, 0)))
            t1 = time.perf_counter()
            (folder / "a.png").write_bytes(png.encode(f.rgb))
            t2 = time.perf_counter()
            (folder / "a.depth.png").write_bytes(png.encode(f.depth))
            t3 = time.perf_counter()
            (folder / "a.mask.png").write_bytes(png.encode(f.mask))
            t4 = time.perf_counter()
            dumps(f.label)
            t5 = time.perf_counter()
            if i < 0:
                continue
            for k, v in r.timings.items():
                stages[k].append(v)
            stages["png_rgb"].append(t2 - t1)
            stages["png_depth"].append(t3 - t2)
            stages["png_mask"].append(t4 - t3)
            stages["json"].append(t5 - t4)
            total.append(t5 - t0)
    r.release()
    seq = summarise([1.0 / t for t in total])
    f = sec.add("dataset.sequential.fps", "one worker, stages one after another: frames/s", "fps", value=seq.median)
    f.min, f.max, f.runs = seq.min, seq.max, seq.runs
    labels = {"pose": "pose (players + FK)", "rgb": "one draw, image + labels (2 targets); image read-back",
              "labels": "labels (ids + depth) read-back", "keypoints": "keypoints, visibility, record",
              "png_rgb": "PNG: RGB", "png_depth": "PNG: depth (16-bit)", "png_mask": "PNG: mask (16-bit)",
              "json": "JSON record"}
    for k, v in stages.items():
        sec.add(f"dataset.stage.{k}", f"  per frame: {labels[k]}", "ms", summarise(v), scale=1e3)


def _rate(events: list[tuple[float, int, float]], total: int) -> tuple[float, float]:
    """Frames/s from a quarter of ``total`` frames done to the end (start-up left out), and the
    seconds of this process's CPU time (all its threads) a frame over the same frames."""
    done, start = 0, None
    t_end, c_end = events[-1][0], events[-1][2]
    for t, n, c in events:
        done += n
        if start is None and done >= total / 4:
            start = (t, done, c)
    t0, d0, c0 = start
    return (total - d0) / max(t_end - t0, 1e-9), (c_end - c0) / max(total - d0, 1)


def _backend(kind: str, workers: int, frames: int, shard_frames: int) -> tuple[float, float]:
    from varteng.dataset.backends import run_inline, run_processes, run_ray

    spec = _spec(frames, shard_frames)
    events: list[tuple[float, int, float]] = []

    def progress(n: int) -> None:
        events.append((time.perf_counter(), n, time.process_time()))

    with tempfile.TemporaryDirectory() as d:
        shards = list(range(spec.n_shards))
        if kind == "ray":
            run_ray(spec, Path(d), shards, workers, "auto", progress)
        elif kind == "inline":
            run_inline(spec, Path(d), shards, progress)
        else:
            run_processes(spec, Path(d), shards, workers, progress)
    return _rate(events, spec.frames)


def run(sec: Section) -> None:
    try:
        import varteng.dataset  # noqa: F401
        from varteng.render.context import create_egl_context

        create_egl_context().release()
    except Exception as e:  # noqa: BLE001 - no EGL or no dataset module: say so
        sec.missing("dataset.inline.fps", "one worker: frames/s", "fps", f"not available ({e})",
                    target=f">= {TARGET_FPS:g}")
        return
    frames, shard = sec.runs(240, 96), sec.runs(24, 12)
    inline, cpu = _backend("inline", 1, frames, shard)
    sec.add("dataset.inline.fps", "one worker (this process, PNGs written by 2 threads): frames/s, all labels",
            "fps", value=inline, target=f">= {TARGET_FPS:g}")
    sec.add("dataset.inline.cpu", "  its CPU time a frame, all threads (2 free cores: up to 2000 / this fps)", "ms",
            value=cpu * 1e3, note="steadier than frames/s on a busy machine")
    _inline(sec, sec.runs(60, 24))
    one = _backend("local", 1, frames, shard)[0]
    two = _backend("local", 2, frames, shard)[0]
    sec.add("dataset.local.1.fps", "local processes, 1 worker: steady frames/s", "fps", value=one)
    sec.add("dataset.local.2.fps", "local processes, 2 workers: steady frames/s", "fps", value=two)
    sec.add("dataset.local.speedup", "2 workers / 1 worker (needs both cores free)", "x", value=two / one,
            target=">= 1.7")
    try:
        import ray
    except ImportError:
        sec.missing("dataset.ray.overhead", "Ray overhead per frame vs local processes (2 workers)", "%",
                    "Ray is not installed (pip install 'varteng[ray]')", target="<= 10")
        return
    started = not ray.is_initialized()
    if started:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        r2 = _backend("ray", 2, frames, shard)[0]
    finally:
        if started:
            ray.shutdown()
    sec.add("dataset.ray.2.fps", "Ray, 2 actors: steady frames/s", "fps", value=r2)
    sec.add("dataset.ray.overhead", "Ray overhead per frame vs local processes (2 workers)", "%",
            value=(two / r2 - 1.0) * 100.0, target="<= 10")
