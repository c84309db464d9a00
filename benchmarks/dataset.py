"""Labelled dataset rendering (``varteng.dataset``): 640×480, one humanoid walking, every label
(RGB, id + depth target, keypoints with visibility, three PNGs and the JSON record a frame).

- one worker: frames/s of the whole frame (render + labels + files), in this process (the median of
  three runs), and its CPU time a frame (every thread: the posing thread's and the label + PNG
  writers' included; llvmpipe rasterises in the drawing thread,
  ``varteng.dataset.backends.share_cores``);
- the cost of each pass, one after another in this thread: CPU time (the figure the load moves
  least; rasteriser threads' time, if ``LP_NUM_THREADS`` gives llvmpipe any, has a row of its
  own), wall time in the note;
- local processes: steady frames/s with 1 and 2 workers (the start-up of the workers, a spawn
  and an EGL context each, left out: the rate from a quarter of the frames done to the end) and
  the workers' CPU time a frame (from /proc: Linux);
- Ray: the same with 1 and 2 actors on a local ``ray.init(num_cpus=2)`` (its workers at the
  local workers' niceness), each run right after the local run of the same worker count, as the
  per-frame overhead over it;
- worker scaling, two ways. With the same CPU share a worker: one worker on one core (this
  process's CPU affinity for the run, which the worker inherits; its llvmpipe then rasterises in
  the worker's own thread, as each of two workers' does on 2 cores) against two workers; its
  CPU-time form, 2 × the one-core worker's CPU a frame ÷ the two workers', is what two free
  cores would give. Plainly: two workers against one worker free to use both cores, which
  already keeps ~1.3-1.6 cores busy (the drawing thread, which rasterises, beside the posing and
  the label + PNG threads), so on 2 cores this ratio is about (2 ÷ cores one worker keeps busy)
  × (one worker's CPU a frame ÷ two workers') and cannot reach 1.7.

The machine's load moves every figure here: each throughput row notes the 1-minute load average
at its end; two workers can only beat one by 1.7× when both cores are free.
"""

from __future__ import annotations

import os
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

STAGES = {
    "setup": "frame set-up (draws from the seed)",
    "pose": "pose (players + FK)",
    "draw": "draw calls, image + labels in one draw (2 targets): vertex shading, binning",
    "raster": "rasterising: glFlush + glFinish (llvmpipe in this thread, LP_NUM_THREADS=0)",
    "threads": "  llvmpipe's rasteriser threads during the frame (0 unless LP_NUM_THREADS > 0)",
    "rgb": "image read-back",
    "labels": "labels (ids + depth, 16-bit) read-back",
    "keypoints": "keypoints, visibility, boxes, record",
    "png_rgb": "PNG: RGB",
    "png_depth": "PNG: depth (16-bit)",
    "png_mask": "PNG: mask (8-bit: the ids fit)",
    "json": "JSON record",
}


def _spec(frames: int, shard_frames: int):
    from varteng.dataset import parse_spec

    return parse_spec({**SPEC, "frames": frames, "shard_frames": shard_frames})


def _load() -> str:
    try:
        return f"load {os.getloadavg()[0]:.1f}"
    except OSError:
        return ""


def _proc_cpu(pids: list[int]) -> float:
    """Seconds of CPU time (user + system, every thread) the processes ``pids`` have used so far
    (Linux's /proc; 0 where it is missing)."""
    total = 0.0
    tick = os.sysconf("SC_CLK_TCK")
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += (int(fields[11]) + int(fields[12])) / tick
    return total


def _inline(sec: Section, frames: int) -> None:
    """Each pass of a frame one after another in this thread: CPU and wall time."""
    from varteng.dataset import png
    from varteng.dataset.draws import frame_setup
    from varteng.dataset.frames import FrameRenderer
    from varteng.dataset.shards import dumps

    spec = _spec(frames, frames)
    r = FrameRenderer(spec)
    cpu: dict[str, list[float]] = {k: [] for k in STAGES}
    wall: dict[str, list[float]] = {k: [] for k in STAGES}
    total, total_cpu = [], []
    with tempfile.TemporaryDirectory() as d:
        folder = Path(d)
        for i in range(-3, frames):  # three warm-up frames
            c0, w0, p0 = time.thread_time(), time.perf_counter(), time.process_time()
            setup = frame_setup(spec, max(i, 0))
            c1, w1, p1 = time.thread_time(), time.perf_counter(), time.process_time()
            f = r.render(setup)
            c2, w2, p2 = time.thread_time(), time.perf_counter(), time.process_time()
            stamps = [(c2, w2)]
            images = ((".png", f.rgb, None), (".depth.png", f.depth, None), (".mask.png", f.mask, f.mask_bits))
            for suffix, image, bits in images:
                (folder / f"a{suffix}").write_bytes(png.encode(image, bits=bits))
                stamps.append((time.thread_time(), time.perf_counter()))
            dumps(f.label)
            stamps.append((time.thread_time(), time.perf_counter()))
            if i < 0:
                continue
            cpu["setup"].append(c1 - c0)
            wall["setup"].append(w1 - w0)
            # the render call's passes (its own timings); the rasteriser threads' CPU time is the
            # process's during the call beyond this thread's (nothing else runs meanwhile)
            for k, v in r.timings.items():
                wall[k].append(v)
                cpu[k].append(r.cpu_timings[k])
            cpu["threads"].append(max(p2 - p1 - (c2 - c1), 0.0))
            wall["threads"].append(0.0)
            steps = zip(stamps, stamps[1:], strict=False)
            for k, (a, b) in zip(("png_rgb", "png_depth", "png_mask", "json"), steps, strict=True):
                cpu[k].append(b[0] - a[0])
                wall[k].append(b[1] - a[1])
            total.append(stamps[-1][1] - w0)
            total_cpu.append(time.process_time() - p0)
    r.release()
    seq = summarise([1.0 / t for t in total])
    f = sec.add("dataset.sequential.fps", "one worker, the passes one after another in one thread: frames/s",
                "fps", value=seq.median, note=_load())
    f.min, f.max, f.runs = seq.min, seq.max, seq.runs
    sec.add("dataset.sequential.cpu", "  their CPU time a frame, all threads", "ms", summarise(total_cpu), scale=1e3)
    for k, label in STAGES.items():
        note = "" if k == "threads" else f"wall {summarise(wall[k]).median * 1e3:.2f} ms"
        sec.add(f"dataset.stage.{k}", f"  CPU a frame: {label}", "ms", summarise(cpu[k]), scale=1e3, note=note)


def _rate(events: list[tuple[float, int, float]], total: int) -> tuple[float, float]:
    """Frames/s from a quarter of ``total`` frames done to the end (start-up left out), and the
    seconds of CPU time a frame over the same frames (each event's third item: this process's,
    or the workers' for local processes)."""
    done, start = 0, None
    t_end, c_end = events[-1][0], events[-1][2]
    for t, n, c in events:
        done += n
        if start is None and done >= total / 4:
            start = (t, done, c)
    t0, d0, c0 = start
    return (total - d0) / max(t_end - t0, 1e-9), (c_end - c0) / max(total - d0, 1)


def _backend(kind: str, workers: int, frames: int, shard_frames: int,
             cores: set[int] | None = None) -> tuple[float, float, str]:
    """(steady frames/s, CPU seconds a frame, the load at the end) of one backend's run. ``cores``:
    run it on those cores only (this process's CPU affinity for the run, which the workers it
    spawns inherit; their llvmpipe threads are sized to it: one core, no rasteriser thread)."""
    from varteng.dataset.backends import run_inline, run_processes, run_ray

    spec = _spec(frames, shard_frames)
    events: list[tuple[float, int, float]] = []
    pids: list[int] = []

    def progress(n: int) -> None:
        events.append((time.perf_counter(), n, _proc_cpu(pids) if kind == "local" else time.process_time()))

    mine = os.sched_getaffinity(0)
    try:
        if cores is not None:
            os.sched_setaffinity(0, cores)
        with tempfile.TemporaryDirectory() as d:
            shards = list(range(spec.n_shards))
            if kind == "ray":
                run_ray(spec, Path(d), shards, workers, "auto", progress)
            elif kind == "inline":
                run_inline(spec, Path(d), shards, progress)
            else:
                run_processes(spec, Path(d), shards, workers, progress, on_start=pids.extend)
    finally:
        os.sched_setaffinity(0, mine)
    fps, cpu = _rate(events, spec.frames)
    return fps, cpu, _load()


def run(sec: Section) -> None:
    try:
        from varteng.dataset.backends import share_cores
        from varteng.render.context import create_egl_context

        share_cores(1)  # llvmpipe as run_inline sizes it (Mesa reads it at this process's first context)
        create_egl_context().release()
    except Exception as e:  # noqa: BLE001 - no EGL or no dataset module: say so
        sec.missing("dataset.inline.fps", "one worker: frames/s", "fps", f"not available ({e})",
                    target=f">= {TARGET_FPS:g}")
        return
    frames, shard = sec.runs(240, 96), sec.runs(24, 12)
    # three runs, one after another (the load moves a single run's frames/s by a third)
    runs = [_backend("inline", 1, frames, shard) for _ in range(sec.runs(3, 1))]
    sec.add("dataset.inline.fps",
            "one worker (this process: a posing thread, 2 label + PNG threads): frames/s, all labels", "fps",
            summarise(r[0] for r in runs), target=f">= {TARGET_FPS:g}", note=", ".join(r[2] for r in runs))
    sec.add("dataset.inline.cpu", "  its CPU time a frame, all threads (2 free cores: up to 2000 / this fps)", "ms",
            summarise(r[1] for r in runs), scale=1e3, note="steadier than frames/s on a busy machine")
    _inline(sec, sec.runs(60, 24))
    _pairs(sec, frames, shard, sec.runs(3, 1))


def _pairs(sec: Section, frames: int, shard: int, repeats: int) -> None:
    """Local processes and Ray with 1 and 2 workers, in turn ``repeats`` times, so that each ratio
    compares runs made side by side; the ratios are the medians of each round's. The worker
    scaling is measured twice: with the same CPU share a worker (one worker on one core, its
    llvmpipe rasterising in its own thread as each of two workers' does on 2 cores, against the
    two workers), and plainly (two workers against one worker free to use both cores)."""
    try:
        import ray
    except ImportError:
        ray = None
    cores = sorted(os.sched_getaffinity(0))
    kinds = ("local", "ray") if ray is not None else ("local",)
    # (kind, workers, variant): "" the backend as a user runs it, "core" one worker on one core
    order = [("local", 1, ""), ("ray", 1, ""), ("local", 1, "core"), ("local", 2, ""), ("ray", 2, "")]
    order = [o for o in order if o[0] in kinds and (o[2] == "" or len(cores) >= 2)]
    runs: dict[tuple[str, int, str], list[tuple[float, float, str]]] = {o: [] for o in order}
    started = ray is not None and not ray.is_initialized()
    if started:
        # Ray starts its workers at a niceness above its own (RAY_worker_niceness; nice 19 here under a
        # driver at nice 10): on a machine shared with other work its actors would get less CPU than
        # the local workers they are compared with (2026-12-15, load ~5: Ray 1 actor 31.7 / 38.2 /
        # 53.8 fps, the local worker 48.8 / 45.0 / 57.5). The overhead compares like with like.
        os.environ.setdefault("RAY_worker_niceness", "0")
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        for r in range(repeats):
            for kind, n, variant in order:
                one = {cores[r % len(cores)]} if variant == "core" else None  # alternate the core
                runs[kind, n, variant].append(_backend(kind, n, frames, shard, one))
    finally:
        if started:
            ray.shutdown()
    _report(sec, runs, ray is not None)


def _report(sec: Section, runs: dict, with_ray: bool) -> None:
    def fig(key: str, label: str, unit: str, values: list[float], **kw):
        st = summarise(values)
        f = sec.add(key, label, unit, value=st.median, **kw)
        f.min, f.max, f.runs = st.min, st.max, st.runs
        return f

    def rows(key: str, label: str, got: list, owner: str | None) -> None:
        fig(f"{key}.fps", f"{label}: steady frames/s", "fps", [r[0] for r in got], note=", ".join(r[2] for r in got))
        if owner:  # (Ray's workers are not this process's children: their CPU time is not read)
            fig(f"{key}.cpu", f"  the {owner} CPU time a frame, all threads", "ms", [r[1] * 1e3 for r in got])

    def ratio(a: list, b: list, i: int = 0) -> list[float]:
        return [y[i] / x[i] for x, y in zip(a, b, strict=True)]

    one_core = ("local", 1, "core") in runs
    for n in (1, 2):
        s = "s" if n > 1 else ""
        local = runs["local", n, ""]
        where = " (free to use both cores)" if n == 1 else " (one core's share each)"
        rows(f"dataset.local.{n}", f"local processes, {n} worker{s}{where}", local, "workers'" if n > 1 else "worker's")
        if n == 1 and one_core:
            rows("dataset.local.1.core", "local processes, 1 worker on one core (llvmpipe in its own thread)",
                 runs["local", 1, "core"], "worker's")
        if with_ray:
            rows(f"dataset.ray.{n}", f"Ray, {n} actor{s}, each run right after a local one", runs["ray", n, ""], None)
            fig(f"dataset.ray.{n}.overhead", f"  Ray overhead per frame vs local processes ({n} worker{s})", "%",
                [(a[0] / b[0] - 1.0) * 100.0 for a, b in zip(local, runs["ray", n, ""], strict=True)],
                target="<= 10")
    if one_core:
        one, two = runs["local", 1, "core"], runs["local", 2, ""]
        fig("dataset.local.speedup", "2 workers / 1 worker on one core: the same CPU share a worker", "x",
            ratio(one, two), target=">= 1.7", note="needs both cores free")
        fig("dataset.local.speedup.cpu", "  the same from CPU time a frame: 2 × one-core worker's / 2 workers'", "x",
            [2 * a[1] / b[1] for a, b in zip(one, two, strict=True)],
            note="what two free cores would give")
    fig("dataset.local.speedup.plain", "2 workers / 1 worker free to use both cores", "x",
        ratio(runs["local", 1, ""], runs["local", 2, ""]),
        note="one worker alone already keeps more than one core busy")
    if not with_ray:
        sec.missing("dataset.ray.overhead", "Ray overhead per frame vs local processes", "%",
                    "Ray is not installed (pip install 'varteng[ray]')", target="<= 10")
