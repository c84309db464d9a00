"""Hot reload: the median latency of 20 real writes of an action file, from the write to the
moment the change takes effect. With the Player's own watching (``play(path, watch=True)``) that
is the tick whose events report the reload; without it, the file watcher's reload (loaded in its
thread, queued for the next tick boundary)."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from .harness import Section, summarise

NAME = "reload"
TITLE = "Hot reload"
WRITES = 20
LABEL = "hot reload write → effect"


def _write(path: Path, act, k: int) -> None:
    # a real edit: one key of one channel moves a little each time
    ch = next(iter(act.channels.values()))
    key = ch.keys[1]
    key.value = min(1.0, max(0.0, key.value + (0.01 if k % 2 else -0.01)))
    act.save(path)


def _with_player(varteng, scene, path: Path, act, writes: int) -> list[float] | None:
    p = varteng.Player(scene)
    try:
        h = p.play(path, watch=True)
    except varteng.VartengError:
        return None
    lat = []
    try:
        for _ in range(5):
            p.tick_once()
        for k in range(writes):
            time.sleep(0.05)
            p.poll_events()
            t0 = time.monotonic()
            _write(path, act, k)
            deadline = t0 + 2.0
            while time.monotonic() < deadline:
                p.tick_once()
                if any(e.kind in ("reload", "reload_failed") for e in p.poll_events()):
                    lat.append(time.monotonic() - t0)
                    break
                time.sleep(0.001)
    finally:
        h.stop()
        close = getattr(p, "close", None)
        if close is not None:
            close()
    return lat


def _with_watcher(varteng, path: Path, act, writes: int) -> list[float]:
    from varteng.runtime.watch import FileWatcher

    lat = []
    with FileWatcher(path, varteng.load_action) as w:
        time.sleep(0.1)
        for k in range(writes):
            time.sleep(0.05)
            w.poll()
            t0 = time.monotonic()
            _write(path, act, k)
            got = w.wait(timeout=2.0)
            if got and got[-1].ok:
                lat.append(got[-1].loaded_at - t0)
    return lat


def run(sec: Section) -> None:
    import varteng

    writes = sec.runs(WRITES, 10)
    scene = varteng.humanoid()
    act = varteng.walk_action(scene)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "walk.xml"
        act.save(path)
        lat = _with_player(varteng, scene, path, act, writes)
        how = "Player.play(watch=True): write → reload event at a tick"
        if lat is None:
            try:
                lat = _with_watcher(varteng, path, act, writes)
            except ImportError as e:
                sec.missing("reload.latency", LABEL, "ms", f"no file watcher ({e})", target="<= 50")
                return
            how = "FileWatcher: write → loaded, queued for the next tick (Player watch not available)"
    if not lat:
        sec.missing("reload.latency", LABEL, "ms", "no reload seen within 2 s", target="<= 50")
        return
    f = sec.add("reload.latency", f"hot reload write → effect (median of {len(lat)} writes)", "ms",
                summarise(lat), 1e3, target="<= 50", note=how)
    if len(lat) < writes:
        f.note += f"; {writes - len(lat)} writes not seen"
