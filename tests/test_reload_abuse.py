"""Hot reload under abuse: hundreds of valid, truncated, invalid, deleted, renamed and chunked
writes of a watched action, with a real watchdog observer and a player ticking meanwhile. The
player never sees anything but a VartengError or a finite pose, the watcher survives, and the
last valid save is what plays at the end."""

from __future__ import annotations

import os
import random
import time

import numpy as np

import varteng
from varteng.errors import VartengError

ACTION = """<?xml version="1.0"?>
<action action_name="hold" speed="1" cycle="true" numframes="2">
  <interpolation type="linear"/>
  <frame time="0"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
  <frame time="1"><joint joint_name="L_armJoint"><dof dofID="FLEX" position="{v}"/></joint></frame>
</action>
"""
HOSTILE = ["nan", "1e308", "5e-324", "-1", "", "inf"]


def _abuse(path, rng: random.Random, i: int) -> str:
    """One hostile or valid write of ``path``; returns its kind."""
    v = round(rng.uniform(0.05, 0.95), 3)
    text = ACTION.format(v=v).encode()
    kind = rng.choice(["valid", "truncated", "invalid", "deleted", "renamed", "chunked", "number", "speed"])
    if kind == "valid":
        path.write_bytes(text)
    elif kind == "truncated":
        path.write_bytes(text[: rng.randrange(len(text))])
    elif kind == "invalid":
        path.write_bytes(text.replace(b"L_armJoint", b"noSuchJoint"))
    elif kind == "deleted":
        path.unlink(missing_ok=True)
    elif kind == "renamed":
        tmp = path.with_name(f".hold.{i}.tmp")
        tmp.write_bytes(text)
        os.replace(tmp, path)
    elif kind == "chunked":  # an editor writing in pieces, ticks in between
        with open(path, "wb") as f:
            for k in range(0, len(text), 64):
                f.write(text[k:k + 64])
                f.flush()
                time.sleep(0.0005)
    elif kind == "number":
        path.write_bytes(text.replace(f'position="{v}"'.encode(), f'position="{rng.choice(HOSTILE)}"'.encode(), 1))
    else:
        path.write_bytes(text.replace(b'speed="1"', f'speed="{rng.choice(["1e16", "1e-300", "nan"])}"'.encode()))
    return kind


def test_hundreds_of_hostile_writes(tmp_path):
    scene = varteng.humanoid()
    dof = scene.skeleton.dof_index("L_armJoint", "FLEX")
    path = tmp_path / "hold.xml"
    path.write_text(ACTION.format(v=0.5))
    rng = random.Random(10)
    kinds: dict[str, int] = {}
    events = []
    with varteng.Player(scene) as p:
        h = p.play(path, watch=True, reload_fade=0.0)
        for i in range(300):
            k = _abuse(path, rng, i)
            kinds[k] = kinds.get(k, 0) + 1
            p.step(1)
            assert np.isfinite(p.pose).all() and np.isfinite(p.world).all()
            events += p.poll_events()
            time.sleep(rng.choice([0.0, 0.001, 0.003]))
        # a burst of writes may be coalesced into one reload by the watcher, so the two outcomes are
        # also asked for one at a time: a broken save (reported, the playing action kept) ...
        time.sleep(0.3)
        path.write_text(ACTION.format(v=0.5)[:40])
        end = time.monotonic() + 10
        while time.monotonic() < end and not any(e.kind == "reload_failed" for e in events):
            p.step(1)
            events += p.poll_events()
            time.sleep(0.002)
        assert np.isfinite(p.pose).all()
        # ... and the last word: a valid save, which must be reloaded and played
        time.sleep(0.3)
        path.write_text(ACTION.format(v=0.123))
        end = time.monotonic() + 10
        while time.monotonic() < end and abs(p.pose[dof] - 0.123) > 1e-9:
            p.step(1)
            events += p.poll_events()
            time.sleep(0.002)
        assert p.pose[dof] == 0.123, "the last valid save was not reloaded"
        assert h.watcher is not None
    assert min(kinds.values()) >= 20, kinds
    reloads = [e for e in events if e.kind == "reload"]
    failed = [e for e in events if e.kind == "reload_failed"]
    assert reloads and failed, (len(reloads), len(failed))
    assert all(isinstance(e.detail, VartengError) for e in failed)
    # no failure is a wrapped crash of another type: each names the file
    stray = {str(e.detail) for e in failed if e.detail.file != str(path)}
    assert not stray, stray
