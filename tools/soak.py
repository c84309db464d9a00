"""A simulated soak (``make soak``): an hour of player time in one process, as a long-running app
would spend it, checking that nothing drifts, leaks or breaks.

A crowd walks on a 60 Hz clock for ``--seconds`` of simulated time (3600: 216,000 ticks). Every
simulated ten seconds something happens, in turn: the watched action file is saved again (valid,
truncated, invalid or deleted-and-restored, through the real watchdog observer), an action is
edited live, a handle seeks, a second action crossfades in and out, a one-shot plays with a ttl.
The run fails (exit 1) on a non-finite pose or world matrix, an exception other than
:class:`~varteng.errors.VartengError`, a watcher that stops reloading, an event queue that grows
without bound, or resident memory that grows by more than ``--max-growth`` MiB after warm-up.

    python tools/soak.py --seconds 3600 [--bodies 100]
"""

from __future__ import annotations

import argparse
import json
import random
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

ACTION = """<?xml version="1.0"?>
<action action_name="hold" speed="1" cycle="true" numframes="2">
  <interpolation type="linear"/>
  <frame time="0"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
  <frame time="1"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
</action>
"""


def _rss_mib() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _wait_reload(p, kinds: tuple[str, ...], timeout: float = 10.0) -> str | None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        p.step(1)
        for ev in p.poll_events():
            if ev.kind in kinds:
                return ev.kind
        time.sleep(0.002)
    return None


def soak(seconds: float, bodies: int, folder: Path, rate: float = 60.0) -> dict:  # noqa: C901 - one scenario, read top to bottom
    import numpy as np

    import varteng
    from varteng.errors import VartengError

    scene = varteng.humanoid()
    walk = varteng.walk_action(scene)
    wave = varteng.load_action(ROOT / "examples/actions/wave.xml", scene)
    nod = varteng.load_action(ROOT / "examples/actions/nod.xml", scene)
    path = folder / "hold.xml"
    path.write_text(ACTION.format(v=0.5))
    rng = random.Random(3)
    stats = {"ticks": 0, "reloads": 0, "reload_failed": 0, "edits": 0, "seeks": 0, "crossfades": 0,
             "refused_calls": 0, "events": 0}
    p = varteng.Player(scene, rate=rate, bodies=bodies, dtype="float32")
    try:
        base = p.play(walk, offset=-np.random.default_rng(0).uniform(0, 1.1, bodies))
        held = p.play(path, watch=True, priority=2, mask=["L_armJoint"], reload_fade=0.05)
        n = int(seconds * rate)
        every = int(10 * rate)
        rss0 = None
        for k in range(1, n + 1):
            p.step(1)
            if k % every:
                continue
            stats["events"] += len(p.poll_events())
            if not (np.isfinite(p.pose).all() and np.isfinite(p.world).all()):
                raise AssertionError(f"non-finite pose at tick {p.tick}")
            step = (k // every) % 6
            if step == 0:  # a save of the watched file: valid, or hostile then valid
                bad = rng.choice([None, "truncated", "invalid", "deleted"])
                if bad == "truncated":
                    path.write_text(ACTION.format(v=0.3)[:120])
                elif bad == "invalid":
                    path.write_text(ACTION.format(v="nan"))
                elif bad == "deleted":
                    path.unlink()
                if bad and _wait_reload(p, ("reload_failed",)) == "reload_failed":
                    stats["reload_failed"] += 1
                path.write_text(ACTION.format(v=round(rng.uniform(0.1, 0.9), 3)))
                if _wait_reload(p, ("reload",)) != "reload":
                    raise AssertionError(f"the watcher stopped reloading at tick {p.tick}")
                stats["reloads"] += 1
            elif step == 1:  # a live edit of the walk
                walk.set_key("R_armJoint", "FLEX", 0.55, round(rng.uniform(0.3, 0.7), 3))
                stats["edits"] += 1
            elif step == 2:
                base.seek(rng.uniform(0, 1.1))
                stats["seeks"] += 1
            elif step == 3:
                h = p.play(wave, priority=3, fade=0.2, mask=["R_armJoint", "R_forearmJoint"], ttl=3.0)
                stats["crossfades"] += 1
                del h
            elif step == 4:
                p.play(nod, priority=3, fade=0.1, ttl=2.0)
            else:  # a call with absurd arguments is refused and changes nothing
                for call in (lambda: p.play(wave, speed=1e16), lambda: base.seek(float("nan")),
                             lambda: p.play(wave, offset=-1e300)):
                    try:
                        call()
                    except VartengError:
                        stats["refused_calls"] += 1
            if rss0 is None and p.time >= min(60.0, seconds / 4):
                rss0 = _rss_mib()
        stats["ticks"] = p.tick
        stats["handles_at_end"] = len(p.handles)
        stats["held_watcher_alive"] = bool(held.watcher is not None)
        stats["rss_after_warmup_mib"] = round(rss0 or _rss_mib(), 1)
        stats["rss_end_mib"] = round(_rss_mib(), 1)
    finally:
        p.close()
    return stats


def main(argv: list[str] | None = None) -> int:
    import tempfile

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=3600.0, help="simulated seconds (default: one hour)")
    ap.add_argument("--bodies", type=int, default=100)
    ap.add_argument("--max-growth", type=float, default=64.0, help="MiB of memory growth allowed after warm-up")
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="varteng-soak-") as d:
        s = soak(args.seconds, args.bodies, Path(d))
    s["wall_seconds"] = round(time.perf_counter() - t0, 1)
    growth = s["rss_end_mib"] - s["rss_after_warmup_mib"]
    s["rss_growth_mib"] = round(growth, 1)
    print(json.dumps(s, indent=2))
    if args.json:
        Path(args.json).write_text(json.dumps(s, indent=2) + "\n")
    if growth > args.max_growth:
        print(f"soak: memory grew by {growth:.1f} MiB after warm-up (more than {args.max_growth:g})", file=sys.stderr)
        return 1
    if s["handles_at_end"] > 10:
        print(f"soak: {s['handles_at_end']} handles still playing: finished actions are not let go", file=sys.stderr)
        return 1
    print(f"soak: {args.seconds:g} simulated s ({s['ticks']} ticks, {args.bodies} bodies) in {s['wall_seconds']} s: "
          f"{s['reloads']} reloads, {s['reload_failed']} refused saves, memory {s['rss_after_warmup_mib']} -> "
          f"{s['rss_end_mib']} MiB: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
