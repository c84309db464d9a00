"""Locomotion: the tick of 10,000 walking humanoids with root motion applied and foot contacts
tracked against today's tick (the walk in place, no contacts), interleaved in the same run so
the ratio holds under load; foot locking (``FootLock``) for 1,000 bodies; and the foot skate of
the built-in walk per stance, with its root motion alone and with planted feet."""

from __future__ import annotations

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


def run(sec: Section) -> None:
    try:
        import varteng
        from varteng.runtime.ik import FootLock  # noqa: F401 - the feature
    except ImportError as e:
        sec.missing("locomotion.tick", "tick with root motion and contacts", "ms", f"not available ({e})")
        return
    scene = varteng.humanoid()
    n = 10_000
    today = _crowd(varteng, scene, n, "in_place", False)
    loco = _crowd(varteng, scene, n, "apply", True)
    for p in (today, loco):
        p.step(10)
    a: list[float] = []
    b: list[float] = []
    pc = time.perf_counter
    for _ in range(sec.runs(200, 20)):
        t0 = pc()
        today.tick_once()
        t1 = pc()
        loco.tick_once()
        t2 = pc()
        a.append(t1 - t0)
        b.append(t2 - t1)
    sa, sb = summarise(a), summarise(b)
    sec.add("locomotion.tick.today", "tick, 10,000 humanoids walking in place (today's tick)", "ms", sa, 1e3)
    sec.add("locomotion.tick.root", "tick, 10,000 humanoids: root motion applied + foot contacts", "ms", sb, 1e3)
    ratios = np.asarray(b) / np.asarray(a)
    sec.add("locomotion.tick.ratio", "tick with root motion + contacts / today's tick (same run)", "×",
            summarise(ratios), target="<= 1.3")

    lock = _crowd(varteng, scene, 1_000, "apply", True, plant=True)
    lock.step(10)
    fl = next(c for c in lock.constraints if isinstance(c, FootLock))
    times: list[float] = []
    for _ in range(sec.runs(60, 8)):
        prof: dict[str, float] = {}
        lock.tick_once(prof)
        times.append(prof["constraints"])
    sec.add("locomotion.footlock.1000", "foot locking, 1,000 walking bodies (the constraint's time a tick)", "ms",
            summarise(times), 1e3, target="<= 5", locked=float((fl.locked > 0).mean()))

    for plant in (False, True):
        worst, mean, under = skate(varteng, plant)
        what = "planted feet (FootLock)" if plant else "root motion alone"
        sec.add(f"locomotion.skate.{'planted' if plant else 'raw'}",
                f"foot skate of the built-in walk, {what}: largest slide per stance", "mm", value=worst * 1e3,
                target="<= 5" if plant else None, mean_mm=mean * 1e3, under_floor_mm=under * 1e3)
        sec.add(f"locomotion.under.{'planted' if plant else 'raw'}",
                f"deepest sole under the floor, {what}", "mm", value=under * 1e3, target="<= 5")
