"""The Ray backend of varteng.dataset on a real local Ray cluster (``ray.init(num_cpus=2)``):
the same bytes as the inline run, also when an actor is killed part-way through a shard.
Skipped only when Ray (the ``[ray]`` extra, part of ``dev``) is not installed. One module, one
cluster, a handful of frames: Ray's start-up is the slow part."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest
from test_dataset import tree, write_spec

from varteng.dataset import render

ray = pytest.importorskip("ray")

SPEC = """\
seed = 5
frames = 8
shard_frames = 2

[[actions]]
name = "walk"
[[actions]]
file = "wave.xml"

[bodies]
count = [1, 2]
radius = 0.7
min_separation = 0.7

[camera]
resolution = [128, 96]
azimuth = [0, 360]
distance = [3.5, 5.0]
"""


@pytest.fixture(scope="module")
def cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_ray_matches_inline_even_when_an_actor_dies(cluster, tmp_path):
    spec = write_spec(tmp_path / "spec", SPEC)
    ref = render(spec, tmp_path / "inline")
    out = tmp_path / "ray"
    killed: list[int] = []

    def killer():
        # an actor is mid-shard while the shard's temporary folder exists (made at its first
        # frame, renamed when the shard is complete): a 2-frame shard of 128x96 frames may be
        # written within a few ms of its first PNG, so waiting for a PNG missed it under load
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and not killed:
            for tmp in out.glob(".shard-*.tmp-*") if out.exists() else []:
                pid = int(tmp.name.split(".tmp-")[1].split("-")[0])
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.002)

    t = threading.Thread(target=killer)
    t.start()
    render(spec, out, ray="auto", workers=2)
    t.join()
    assert killed, "no actor was caught mid-shard"
    assert tree(out) == tree(ref)
