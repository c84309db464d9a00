"""Locomotion: the tick of 10,000 walking humanoids with root motion applied and foot contacts
tracked against today's tick (the walk in place, no contacts), interleaved in the same run so
the ratio holds under load; foot locking (``FootLock``) for 1,000 bodies; and the foot skate of
the built-in walk per stance, with its root motion alone and with planted feet."""

from __future__ import annotations

import os
import time

import numpy as np

from .harness import Section, summarise

NAME = "locomotion"
TITLE = "Locomotion (root motion, foot contacts, planted feet)"


def _crowd(varteng, scene, n: int, root_motion: str, contacts: bool, plant: bool = False):
    from varteng.runtime.walk import CYCLE

    p = varteng.Player(scene, rate=60, bodies=n, dtype=np.float32)
    rng = np.random.default_rng(n)
    if root_motion != "in_place":
        side = int(np.ceil(np.sqrt(n)))
        xy = np.stack(np.divmod(np.arange(n), side), axis=-1).astype(np.float64) * 1.5
        p.set_root(np.column_stack([xy[:, 0], np.zeros(n), xy[:, 1]]), yaw=rng.uniform(-180, 180, n))
    p.play(varteng.walk_action(scene), offset=-rng.uniform(0.0, CYCLE, n), root_motion=root_motion,
           plant_feet=plant)
    if contacts:
        p.track_contacts()
    return p


def skate(varteng, plant: bool, seconds: float = 4.4) -> tuple[float, float, float]:
    """(largest, mean slide per stance in metres, deepest sole under the floor in metres) of the
    built-in walk with its root motion, one body at 60 Hz: per stance, the horizontal path of the
    sole point in contact while the contact detector says the foot is down."""
    scene = varteng.humanoid()
    p = varteng.Player(scene, rate=60)
    p.play(varteng.walk_action(scene), plant_feet=plant)
    c = p.track_contacts()
    pts, down = [], []
    for _ in range(int(round(seconds * 60))):
        p.step()
        pts.append(c.feet.points_in(p.world[None])[0])
        down.append(c.down[0].copy())
    P, D = np.array(pts), np.array(down)
    slides: list[float] = []
    for f in range(P.shape[1]):
        low = P[:, f, :, 1].argmin(axis=1)
        run = None
        for i in range(1, len(P)):
            if D[i, f] and D[i - 1, f]:
                d = P[i, f, low[i]] - P[i - 1, f, low[i]]
                run = (run or 0.0) + float(np.hypot(d[0], d[2]))
            elif run is not None and not D[i, f]:
                slides.append(run)
                run = None
    slides = slides[2:] or slides  # the first stances began before the walk did
    return max(slides), float(np.mean(slides)), float(max(0.0, -P[..., 1].min()))


def _load() -> str:
    return ", ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "?"


class _Timed:
    """A constraint timed in wall and thread CPU time each tick (the FootLock, 1,000 bodies: below
    the FK threads' minimum, so all of it runs in the ticking thread)."""

    def __init__(self, inner):
        self.inner = inner
        self.wall: list[float] = []
        self.cpu: list[float] = []

    def apply(self, player, pose) -> None:
        c0, t0 = time.thread_time(), time.perf_counter()
        self.inner.apply(player, pose)
        self.wall.append(time.perf_counter() - t0)
        self.cpu.append(time.thread_time() - c0)


def _ratio(varteng, scene, sec: Section) -> None:
    """Today's tick (the walk in place, no contacts) and the tick with root motion applied and
    foot contacts, 10,000 bodies each, in interleaved rounds (one tick of each a round, the order
    alternating): wall time and the ticking thread's CPU time of the same ticks, on one FK thread
    (so that thread does all of a tick's work), then wall and process CPU time on the default
    threads."""
    from varteng.scene import fk

    n = 10_000
    today = _crowd(varteng, scene, n, "in_place", False)
    loco = _crowd(varteng, scene, n, "apply", True)
    default = fk.threads()
    pc, tt, pt = time.perf_counter, time.thread_time, time.process_time
    try:
        for threads, cpu, what in ((1, tt, "one FK thread"), (default, pt, f"{default} FK threads")):
            fk.set_threads(threads)
            for p in (today, loco):
                p.step(10)
            wall: dict[str, list[float]] = {"today": [], "loco": []}
            used: dict[str, list[float]] = {"today": [], "loco": []}
            load0 = _load()
            for r in range(sec.runs(200, 20)):
                for k in (("today", "loco") if r % 2 == 0 else ("loco", "today")):
                    p = today if k == "today" else loco
                    c0, t0 = cpu(), pc()
                    p.tick_once()
                    wall[k].append(pc() - t0)
                    used[k].append(cpu() - c0)
            load = f"load average {load0} before, {_load()} after"
            key = "" if threads == 1 else ".threads"
            a, b = np.asarray(wall["today"]), np.asarray(wall["loco"])
            ca, cb = np.asarray(used["today"]), np.asarray(used["loco"])
            sec.add(f"locomotion.tick{key}.today", f"tick, 10,000 humanoids walking in place (today's tick), {what}",
                    "ms", summarise(a), 1e3, note=f"CPU {np.median(ca) * 1e3:.2f} ms")
            sec.add(f"locomotion.tick{key}.root",
                    f"tick, 10,000 humanoids: root motion applied + foot contacts, {what}", "ms", summarise(b), 1e3,
                    note=f"CPU {np.median(cb) * 1e3:.2f} ms")
            sec.add(f"locomotion.tick{key}.ratio", f"  ratio in wall time ({what}, same rounds)", "×",
                    summarise(b / a), target="<= 1.3",
                    note=f"median of per-round ratios; ratio of sums {b.sum() / a.sum():.3f}; {load}")
            cpu_what = "the ticking thread's CPU time" if threads == 1 else "process CPU time (every thread)"
            sec.add(f"locomotion.tick{key}.ratio.cpu", f"  ratio in {cpu_what} ({what}, same ticks)", "×",
                    summarise(cb / ca), target="<= 1.3",
                    note=f"median of per-round ratios; ratio of sums {cb.sum() / ca.sum():.3f}")
    finally:
        fk.set_threads(default)


def run(sec: Section) -> None:
    try:
        import varteng
        from varteng.runtime.ik import FootLock  # noqa: F401 - the feature
    except ImportError as e:
        sec.missing("locomotion.tick", "tick with root motion and contacts", "ms", f"not available ({e})")
        return
    scene = varteng.humanoid()
    _ratio(varteng, scene, sec)
    lock = _crowd(varteng, scene, 1_000, "apply", True, plant=True)
    lock.step(10)
    fl = next(c for c in lock.constraints if isinstance(c, FootLock))
    timed = _Timed(fl)
    lock.constraints[lock.constraints.index(fl)] = timed
    for _ in range(sec.runs(60, 8)):
        lock.tick_once()
    load = _load()
    sec.add("locomotion.footlock.1000", "foot locking, 1,000 walking bodies (the constraint's time a tick)", "ms",
            summarise(timed.wall), 1e3, target="<= 5", locked=float((fl.locked > 0).mean()),
            note=f"wall time; load average {load}")
    sec.add("locomotion.footlock.1000.cpu", "  the same in CPU time of the ticking thread", "ms",
            summarise(timed.cpu), 1e3, target="<= 5", note="what the constraint itself costs, whatever the load")

    for plant in (False, True):
        worst, mean, under = skate(varteng, plant)
        what = "planted feet (FootLock)" if plant else "root motion alone"
        sec.add(f"locomotion.skate.{'planted' if plant else 'raw'}",
                f"foot skate of the built-in walk, {what}: largest slide per stance", "mm", value=worst * 1e3,
                target="<= 5", mean_mm=mean * 1e3, under_floor_mm=under * 1e3)
        sec.add(f"locomotion.under.{'planted' if plant else 'raw'}",
                f"deepest sole under the floor, {what}", "mm", value=under * 1e3, target="<= 5")
