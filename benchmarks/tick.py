"""The tick: 1 to 10,000 humanoids playing the walk in place at random phases (sample, blend, FK,
each timed apart by the Player, and the total) on one thread, bodies per second, and in the same
run the baseline (:mod:`.baseline`, V-ART's classes ported line by line) with the per-body
speed-up over it (both on one thread). Then, side by side in one loop (so that the machine's
load moves them alike), 10,000 humanoids on one thread doing what crowds do: the walk alone, the
walk crossfading into a second action, the walk with a masked additive wave, four actions at
different weights, with each one's ratio to the walk alone (and, apart from those, the walk and
the crossfade with root motion applied: the root stage's cost); the walk alone on two threads
and the speed-up of the second thread; and the memory a walking crowd takes per body.

Every crowd of the headline and of the ratios walks in place (``root_motion="in_place"``): the
built-in walk travels, and with root motion applied a tick also runs the root stage
(:mod:`varteng.runtime.root`), which is the locomotion section's to measure."""

from __future__ import annotations

import os
import time
import tracemalloc

import numpy as np

from .harness import Section, measure, summarise

NAME = "tick"
TITLE = "Tick (walk at random phases)"
STAGES = ("sample", "blend", "fk", "total")
#: every crowd here walks in place: the tick's sample, blend and FK are what this section
#: measures (the root motion stage and its cost are the locomotion section's), and the mix
#: section's walk alone is then the same crowd as the headline's 10,000 humanoids
IN_PLACE = "in_place"


def _player(varteng, scene, n: int, dtype):
    from varteng.runtime.walk import CYCLE

    p = varteng.Player(scene, rate=60, bodies=n, dtype=dtype)
    phase = np.random.default_rng(n).uniform(0.0, CYCLE, n)
    p.play(varteng.walk_action(scene), offset=-phase if n > 1 else -float(phase[0]), root_motion=IN_PLACE)
    return p


def _ticks(p, warmup: int, runs: int) -> dict[str, list[float]]:
    for _ in range(warmup):
        p.tick_once()
    got: dict[str, list[float]] = {k: [] for k in STAGES}
    prof: dict[str, float] = {}
    for _ in range(runs):
        p.tick_once(prof)
        for k in STAGES:
            got[k].append(prof.get(k, np.nan))
    return got


def run(sec: Section) -> None:
    try:
        import varteng

        varteng.Player, varteng.walk_action  # noqa: B018 - the runtime's API
    except (ImportError, AttributeError) as e:
        for n in (1, 100, 1_000, 10_000):
            sec.missing(f"tick.{n}.total", f"tick, {n:,} humanoids", "ms", f"runtime not available ({e})")
        return
    from varteng.scene import fk

    scene = varteng.humanoid()
    threads = fk.threads()  # the FK module's own setting, restored below
    fk.set_threads(1)
    try:
        _headline(varteng, scene, sec)
        _mixes(varteng, scene, sec)
        _threads_and_memory(varteng, scene, sec, threads)
    finally:
        fk.set_threads(threads)


def _headline(varteng, scene, sec: Section) -> None:
    runs = sec.runs(300, 25)
    totals = {}
    players = {}
    for n in (1, 100, 1_000, 10_000):
        players[n] = _player(varteng, scene, n, np.float32)
        got = _ticks(players[n], 10, runs)
        for k in STAGES:
            st = summarise(got[k])
            f = sec.add(f"tick.{n}.{k}", f"tick, {n:,} humanoid{'s' if n > 1 else ''}: {k} (one thread)", "ms",
                        st, 1e3, target="<= 2.5" if (n == 10_000 and k == "total") else None)
            if k == "total":
                totals[n] = st
                f.extra["bodies_per_s"] = n / st.median
        sec.add(f"tick.{n}.bodies_per_s", f"tick, {n:,} humanoid{'s' if n > 1 else ''}: bodies per second",
                "bodies/s",
                value=n / totals[n].median)
    # the same crowd's tick in CPU time of the ticking thread (what the machine's load moves least;
    # one thread: all of the tick's work), beside the wall time above
    cpu = []
    for _ in range(runs):
        c0 = time.thread_time()
        players[10_000].tick_once()
        cpu.append(time.thread_time() - c0)
    sec.add("tick.10000.total.cpu", "tick, 10,000 humanoids: total, CPU time of the ticking thread (one thread)",
            "ms", summarise(cpu), 1e3,
            note="time the OS gives other processes does not count; the machine's pace in the same run: a numpy "
                 f"axpy of 1e6 float64 took {_axpy_ms():.2f} ms of CPU (about 1 ms on the quiet machine of 2026-12-13)")
    got = _ticks(_player(varteng, scene, 10_000, np.float64), 5, sec.runs(30, 10))
    sec.add("tick.10000.total.float64", "tick, 10,000 humanoids: total (float64 pose, one thread)", "ms",
            summarise(got["total"]), 1e3)

    # the baseline, one body at a time, in the same run
    from . import baseline

    walk = varteng.walk_action(scene)
    rng = np.random.default_rng(7)
    bodies = [baseline.Body(scene, walk, phase=float(ph)) for ph in rng.uniform(0.0, walk.length, 8)]
    clock = {"k": 0}

    def one_body_tick():
        k = clock["k"]
        clock["k"] = k + 1
        bodies[k % len(bodies)].update(k / 60.0)

    base = measure(one_body_tick, sec.runs(60, 10), warmup=20, min_time=0.01)
    sec.add("baseline.per_body", "baseline (V-ART objects, one body at a time): per body per tick", "µs",
            base, 1e6)
    t = totals[10_000]
    f = sec.add("speedup.per_body", "per-body speed-up of the 10,000-body tick over the baseline, one thread each",
                "×",
                value=base.median / (t.median / 10_000), target=">= 800",
                note="medians of the steady tick and of the baseline")
    f.min, f.max = base.min / (t.max / 10_000), base.max / (t.min / 10_000)
    # the same from paired runs: 3 real ticks of 10,000 bodies, then baseline body-ticks taking
    # about as long, so both halves of a pair see the same machine; the baseline's Python work
    # between the ticks evicts their data from the caches, as a renderer between ticks would
    p = players[10_000]
    n_base = max(4, int(round(3 * t.median / base.median)))
    ratios = []
    for _ in range(sec.runs(40, 10)):
        t0 = time.perf_counter()
        for _ in range(3):
            p.tick_once()
        t1 = time.perf_counter()
        for _ in range(n_base):
            one_body_tick()
        t2 = time.perf_counter()
        ratios.append(((t2 - t1) / n_base) / ((t1 - t0) / (3 * 10_000)))
    sec.add("speedup.paired", "the same, tick and baseline interleaved (caches cold for the tick)", "×",
            summarise(ratios), note=f"median of {len(ratios)} pairs: 3 ticks vs {n_base} baseline body-ticks")


def _axpy_ms() -> float:
    """CPU ms of ``y = 2 x + y`` over 1e6 float64 (median of 20): how fast the machine is right now."""
    x = np.random.default_rng(0).random(1_000_000)
    y = np.zeros_like(x)
    got = []
    for _ in range(20):
        c0 = time.thread_time()
        np.add(x * 2.0, y, out=y)
        got.append(time.thread_time() - c0)
    return float(np.median(got)) * 1e3


def _wave(varteng, scene):
    from pathlib import Path

    a = varteng.load_action(Path(__file__).resolve().parent.parent / "examples" / "actions" / "wave.xml", scene)
    a.loop = "repeat"  # it keeps waving for the whole run
    return a


def _mix_players(varteng, scene, n: int) -> dict:
    """The crowds of the comparison, 10,000 float32 humanoids each at random phases."""
    from varteng.runtime.walk import CYCLE

    ph = np.random.default_rng(n).uniform(0.0, CYCLE, n)
    out = {}

    def crowd():
        return varteng.Player(scene, rate=60, bodies=n, dtype=np.float32)

    p = crowd()
    p.play(varteng.walk_action(scene), offset=-ph, root_motion=IN_PLACE)
    out["walk"] = p
    p = crowd()
    h = p.play(varteng.walk_action(scene), offset=-ph, root_motion=IN_PLACE)
    # a crossfade that stays under way for the whole run: both actions sampled and shared out
    p.crossfade(h, varteng.walk_action(scene), seconds=1e4, speed=1.4, offset=-ph[::-1].copy(),
                root_motion=IN_PLACE)
    out["crossfade"] = p
    p = crowd()
    p.play(varteng.walk_action(scene), offset=-ph, root_motion=IN_PLACE)
    p.play(_wave(varteng, scene), layer="additive", mask=["R_armJoint", "R_forearmJoint", "R_handJoint"],
           offset=-ph)
    out["additive"] = p
    p = crowd()
    for w, spd, act in ((0.4, 1.0, varteng.walk_action(scene)), (0.5, 1.4, varteng.walk_action(scene)),
                        (0.6, 1.0, _wave(varteng, scene)), (0.7, 0.8, varteng.walk_action(scene))):
        p.play(act, weight=w, speed=spd, offset=-ph, root_motion=IN_PLACE)
    out["four"] = p
    # the same walk and crossfade with root motion applied (the walk travels): the root stage's
    # share, measured here beside the others but not part of the ratios' targets
    p = crowd()
    p.play(varteng.walk_action(scene), offset=-ph)
    out["walk.root"] = p
    p = crowd()
    h = p.play(varteng.walk_action(scene), offset=-ph)
    p.crossfade(h, varteng.walk_action(scene), seconds=1e4, speed=1.4, offset=-ph[::-1].copy())
    out["crossfade.root"] = p
    return out


MIXES = {"walk": "the walk alone", "crossfade": "the walk crossfading into a second action",
         "additive": "the walk + a masked additive wave", "four": "four actions at weights 0.4-0.7",
         "walk.root": "the walk alone, root motion applied",
         "crossfade.root": "the walk crossfading into a second action, root motion applied"}
RATIO_TARGETS = {"crossfade": "<= 1.3", "additive": "<= 1.3", "four": "<= 1.6"}
#: what each ratio divides by: the walk alone (in place), or with root motion for the root rows
RATIO_BASE = {"walk.root": "walk", "crossfade.root": "walk.root"}


def _mixes(varteng, scene, sec: Section) -> None:
    players = _mix_players(varteng, scene, 10_000)
    for p in players.values():
        for _ in range(5):
            p.tick_once()
    times: dict[str, list[float]] = {k: [] for k in players}
    ratios: dict[str, list[float]] = {k: [] for k in players if k != "walk"}
    base = {k: RATIO_BASE.get(k, "walk") for k in ratios}
    pc = time.perf_counter
    cpu = time.thread_time
    for _ in range(sec.runs(60, 8)):
        got = {}
        for k, p in players.items():  # one tick of each in turn: they share the machine's moment
            c0 = cpu()
            t0 = pc()
            p.tick_once()
            times[k].append(pc() - t0)
            got[k] = cpu() - c0
        for k in ratios:
            ratios[k].append(got[k] / got[base[k]])
    for k, label in MIXES.items():
        sec.add(f"tick.mix.{k}", f"tick, 10,000 humanoids, one thread: {label}", "ms", summarise(times[k]), 1e3,
                target="<= 2.5" if k == "walk" else None,
                note="the headline's crowd and code path, but ticked in turn with the others: its arrays are "
                     "out of the caches (the headline ticks one crowd over and over)" if k == "walk" else "")
    for k, r in ratios.items():
        sec.add(f"tick.mix.{k}.ratio", f"  the same ÷ {MIXES[base[k]]}: {MIXES[k]}", "×", summarise(r),
                target=RATIO_TARGETS.get(k),
                note="median of per-round ratios of the ticking thread's CPU time (one thread: all of the "
                     "tick's work; time the OS gives other processes does not count); each round ticks every "
                     "crowd once"
                + ("" if k in RATIO_TARGETS else "; the root stage (locomotion), no target here"))


def _threads_and_memory(varteng, scene, sec: Section, threads: int) -> None:
    from varteng.scene import fk

    p = _player(varteng, scene, 10_000, np.float32)
    for n in (2, 1):  # the pool's worker thread exists from here on
        fk.set_threads(n)
        for _ in range(5):
            p.tick_once()
    got: dict[int, list[tuple[float, float, float, float]]] = {1: [], 2: []}
    # Each round ticks once on one thread, then once on two: the two ticks of a round see the
    # same moment of the machine, and the pool's worker has slept for a tick before it is woken,
    # as between the ticks of a 60 Hz loop. 200 rounds (60 until 2026-12-15): a round's ratio
    # spreads widely (another process taking the second core for a moment ruins it), and the
    # median of 60 moved by ±0.1-0.2 between runs of one code (a bootstrap of one run's 200
    # rounds at load 3.6-5: standard deviation of the median 0.09 with 60 rounds, 0.05 with
    # 200). The figure is still the median of the per-round ratios; the time is ~3 s.
    for _ in range(sec.runs(200, 8)):
        for n in (1, 2):
            fk.set_threads(n)
            got[n].append(_threaded_tick(fk, p))
    one = np.array(got[1])  # per round: wall, CPU of every thread, CPU inside the chunks, worker's delay
    two = np.array(got[2])
    sec.add("tick.10000.total.2threads", "tick, 10,000 humanoids walking: total on two threads", "ms",
            summarise(two[:, 0]), 1e3)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    speedup = one[:, 0] / two[:, 0]
    q1, q3 = np.percentile(speedup, [25, 75])
    woke = two[np.isfinite(two[:, 3]), 3]
    delay = float(np.median(woke)) * 1e3 if woke.size else float("nan")
    sec.add("tick.threads_speedup", "  speed-up of the second thread (one-thread tick ÷ two-thread tick)", "×",
            summarise(speedup), target=">= 1.6",
            note=f"wall time, median of {len(speedup)} rounds each ticking once on one thread, then once on two "
                 f"(quartiles {q1:.2f}–{q3:.2f}); the pool thread starts on the pass "
                 f"{delay:.2f} ms after the call (waking it); needs the second core free; "
                 f"{os.cpu_count()} cores, load average {load:.1f} (default threads: {threads})")
    # the same from CPU times, which the machine's load moves far less: the one-thread tick's CPU
    # over what the two-thread tick would take with a core per thread, its serial part (outside
    # the chunks) plus half the CPU its chunks took on both threads
    serial = two[:, 1] - two[:, 2]
    sec.add("tick.threads_speedup.cpu", "  the same from CPU times: one-thread tick ÷ (serial part + half the "
            "chunks) of the two-thread tick", "×", summarise(one[:, 1] / (serial + two[:, 2] / 2)),
            note="what two free cores would give if the chunks shared out evenly and memory bandwidth did not "
                 f"limit; serial part {np.median(serial) * 1e3:.2f} ms of CPU, "
                 f"{np.median(serial / two[:, 1]) * 100:.0f} % of the two-thread tick's")
    sec.add("tick.threads_cpu_ratio", "  CPU time of the two-thread tick (both threads) ÷ the one-thread tick's",
            "×", summarise(two[:, 1] / one[:, 1]),
            note="the cost of threading itself (chunks, the hand-over, the calling thread's wait for the other's "
                 "last chunk, spun without the GIL; 1 is none)")
    ceiling = _core_ceiling(fk, scene, sec.runs(50, 6))
    if ceiling.size:
        sec.add("tick.threads_ceiling", "  the machine in the same run: two FK kernels on two threads at once ÷ one "
                "after the other", "×", summarise(ceiling),
                note="two 512-body batches (in L2), ten calls each, one thread then a thread each: what the second "
                     "core gives work with no GIL, hand-over or serial part (2: a free core); a second-thread "
                     "figure near this one is the machine's, not the tick's")
    # memory of a walking crowd per body: what the player allocates for it, traced by numpy
    n = 10_000
    used = _crowd_memory(varteng, scene, n, IN_PLACE)
    sec.add("tick.memory_per_body", "memory of a walking crowd per body (10,000 humanoids, float32 pose)", "KB",
            value=used / n / 1024, target="<= 1.5",
            note="numpy arrays the player keeps, traced by tracemalloc; walking in place")
    used = _crowd_memory(varteng, scene, n, "apply")
    sec.add("tick.memory_per_body.root", "the same with root motion applied (the walk travels)", "KB",
            value=used / n / 1024,
            note="adds each body's root transform and the world matrices composed with it (Player.world)")


def _core_ceiling(fk, scene, rounds: int) -> np.ndarray:
    """Per round: the wall time of two FK batches (512 float32 bodies each, in L2, ten kernel
    calls each) run one after the other on this thread ÷ the same two run at once, one on a new
    thread (empty without the JIT)."""
    import threading

    sk = scene.skeleton
    rng = np.random.default_rng(5)
    fns = []
    for _ in range(2):
        pose = rng.random((512, sk.n_dofs)).astype(np.float32)
        fns.append(fk.jit_chunk(sk, pose, np.zeros((512, sk.n_joints, 4, 4), np.float32)))
    if fns[0] is None or fns[1] is None:
        return np.zeros(0)

    def calls(fn) -> None:
        for _ in range(10):
            fn(0, 512)

    calls(fns[0])
    calls(fns[1])
    got = []
    pc = time.perf_counter
    for _ in range(rounds):
        t0 = pc()
        calls(fns[0])
        calls(fns[1])
        t1 = pc()
        th = threading.Thread(target=calls, args=(fns[1],))
        t2 = pc()
        th.start()
        calls(fns[0])
        th.join()
        got.append((t1 - t0) / (pc() - t2))
    return np.array(got)


def _threaded_tick(fk, p) -> tuple[float, float, float, float]:
    """One tick of ``p``: (wall s, CPU s of all the FK threads and the calling one, CPU s spent inside
    the chunks of the fused pass on all of them, s from the threaded call to the moment a pool
    thread starts on it (NaN: none)). The threaded pass runs through
    :func:`varteng.scene.fk.run_on_threads` (each thread takes its chunks in the kernel) or, with
    a root stage fused into its chunks, :func:`varteng.scene.fk.run_chunked`: the function it
    hands each thread, or each chunk, is timed by wrapping the call for this tick (each thread's
    ``time.thread_time``); the pool's threads' CPU clocks are read around the tick, after the
    pool's task has returned."""
    import threading

    clock_of = getattr(time, "pthread_getcpuclockid", None)  # POSIX; elsewhere the pool's CPU is not counted
    clocks = [clock_of(t.ident) for t in threading.enumerate()
              if clock_of is not None and t.name.startswith("varteng-fk") and t.ident is not None]
    inside: list[float] = []
    woke: list[float] = []
    started = [0]
    run, run_threads = fk.run_chunked, fk.run_on_threads
    caller = threading.get_ident()

    def timed(B, fn):
        t_call = time.perf_counter()

        def chunk(b0, b1):
            if threading.get_ident() != caller:
                woke.append(time.perf_counter() - t_call)
            c = time.thread_time()
            fn(b0, b1)
            inside.append(time.thread_time() - c)  # list.append is atomic under the GIL
        run(B, chunk)

    def timed_threads(B, work):
        t_call = time.perf_counter()

        def each(main):
            if threading.get_ident() != caller:
                woke.append(time.perf_counter() - t_call)
            started[0] += 1
            c = time.thread_time()
            r = work(main)
            inside.append(time.thread_time() - c)
            return r
        run_threads(B, each)

    fk.run_chunked, fk.run_on_threads = timed, timed_threads
    try:
        k0 = [time.clock_gettime(c) for c in clocks]
        c0 = time.thread_time()
        t0 = time.perf_counter()
        p.tick_once()
        wall = time.perf_counter() - t0
        c1 = time.thread_time()
        for _ in range(1000):  # a pool thread may still be returning (run_on_threads does not wait)
            if len(inside) >= started[0]:
                break
            time.sleep(0.0005)
        cpu = c1 - c0 + sum(time.clock_gettime(c) - k for c, k in zip(clocks, k0, strict=True))
    finally:
        fk.run_chunked, fk.run_on_threads = run, run_threads
    return wall, cpu, sum(inside), min(woke) if woke else float("nan")


def _crowd_memory(varteng, scene, n: int, root_motion: str) -> int:
    """Bytes a walking crowd of ``n`` float32 humanoids keeps after a few ticks and a read of
    its world matrices (tracemalloc)."""
    from varteng.runtime.walk import CYCLE

    walk = varteng.walk_action(scene)
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        w = varteng.Player(scene, rate=60, bodies=n, dtype=np.float32)
        w.play(walk, offset=-np.random.default_rng(1).uniform(0.0, CYCLE, n), root_motion=root_motion)
        for _ in range(3):
            w.tick_once()
        w.world  # noqa: B018 - the world matrices are part of what a crowd keeps
        return tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
