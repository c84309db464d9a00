"""Live hot reload: an action file is played with ``watch=True``; when the file changes on disk the
player swaps the new version in at a tick boundary, and a broken save keeps the old one playing.

This script plays the built-in walk from a file, edits the file as an animator would (it makes the
walk twice as fast), waits for the reload event, then saves a broken file and shows that the walk
goes on. It renders a frame before and after the edit.

    python examples/hot_reload.py --out hot_reload   # writes before.png and after.png there
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import varteng
from varteng.render import Offscreen, Renderer, save_image


def wait_for(player, kind: str, timeout: float = 10.0):
    """Tick in real time until an event of ``kind`` arrives; returns it."""
    end = time.monotonic() + timeout
    last = time.perf_counter()
    while time.monotonic() < end:
        now = time.perf_counter()
        player.advance(now - last)
        last = now
        for ev in player.poll_events():
            if ev.kind == kind:
                return ev
        time.sleep(0.005)
    raise SystemExit(f"no '{kind}' event within {timeout} s")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="hot_reload", help="folder for before.png and after.png")
    args = ap.parse_args(argv)
    out = Path(args.out)

    scene = varteng.humanoid()
    with tempfile.TemporaryDirectory() as tmp, Offscreen((320, 240)) as surf:
        path = Path(tmp) / "walk.xml"
        varteng.walk_action(scene).save(path)
        player = varteng.Player(scene, rate=60)
        handle = player.play(path, watch=True)
        r = Renderer(surf.ctx, scene)
        player.step(30)
        r.draw(player.world, surf.fbo)
        save_image(out / "before.png", surf.read())

        # the animator saves a faster walk
        text = path.read_text()
        path.write_text(re.sub(r'speed="[^"]*"', 'speed="2"', text, count=1))
        ev = wait_for(player, "reload")
        print(f"reloaded at tick {player.tick}: {ev.name or path.name}, speed now {handle.action.speed:g}")
        pose_after_reload = np.array(player.pose)

        # then saves a broken file: the walk that was playing goes on
        path.write_text(text[: len(text) // 2])
        ev = wait_for(player, "reload_failed")
        print(f"broken save refused, still playing at speed {handle.action.speed:g}: {ev.detail}")
        player.step(1)
        assert np.isfinite(player.pose).all() and pose_after_reload.shape == player.pose.shape
        r.draw(player.world, surf.fbo)
        save_image(out / "after.png", surf.read())
        r.release()
        player.close()
    print(f"wrote {out / 'before.png'} and {out / 'after.png'}")
    return 0


if __name__ == "__main__":
    try:
        raise SystemExit(main())
    except varteng.VartengError as e:  # bad input: say so plainly
        print(f"hot_reload.py: {e}", file=sys.stderr)
        raise SystemExit(1) from None
