"""The tick: 1 to 10,000 humanoids playing the walk at random phases (sample, blend, FK, each
timed apart by the Player, and the total), bodies per second, and in the same run the baseline
(:mod:`.baseline`, V-ART's classes ported line by line) with the per-body speed-up over it."""

from __future__ import annotations

import time

import numpy as np

from .harness import Section, measure, summarise

NAME = "tick"
TITLE = "Tick (walk at random phases)"
STAGES = ("sample", "blend", "fk", "total")


def _player(varteng, scene, n: int, dtype):
    from varteng.runtime.walk import CYCLE

    p = varteng.Player(scene, rate=60, bodies=n, dtype=dtype)
    phase = np.random.default_rng(n).uniform(0.0, CYCLE, n)
    p.play(varteng.walk_action(scene), offset=-phase if n > 1 else -float(phase[0]), root_motion="in_place")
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
    scene = varteng.humanoid()
    runs = sec.runs(300, 25)
    totals = {}
    players = {}
    for n in (1, 100, 1_000, 10_000):
        players[n] = _player(varteng, scene, n, np.float32)
        got = _ticks(players[n], 10, runs)
        for k in STAGES:
            st = summarise(got[k])
            f = sec.add(f"tick.{n}.{k}", f"tick, {n:,} humanoid{'s' if n > 1 else ''}: {k}", "ms", st, 1e3,
                        target="<= 8" if (n == 10_000 and k == "total") else None)
            if k == "total":
                totals[n] = st
                f.extra["bodies_per_s"] = n / st.median
        sec.add(f"tick.{n}.bodies_per_s", f"tick, {n:,} humanoid{'s' if n > 1 else ''}: bodies per second",
                "bodies/s",
                value=n / totals[n].median)
    got = _ticks(_player(varteng, scene, 10_000, np.float64), 5, sec.runs(30, 10))
    sec.add("tick.10000.total.float64", "tick, 10,000 humanoids: total (float64 pose)", "ms",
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
    f = sec.add("speedup.per_body", "per-body speed-up of the 10,000-body tick over the baseline", "×",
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
