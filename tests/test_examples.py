"""Every embedding script of examples/ runs as written, headless, for a few frames: the data-set
writer and hot reload on EGL, the host GLFW application under a virtual X server."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image
from render_helpers import Xvfb, background_mask

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(script: str, *args: str, env: dict | None = None, cwd: Path | None = None):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True,
                          timeout=180, env=env, cwd=cwd)


def test_every_example_script_is_covered():
    scripts = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert scripts == ["crowd.py", "dataset.py", "host_app.py", "hot_reload.py"]


def test_dataset_writes_a_labelled_dataset(tmp_path):
    out = tmp_path / "ds"
    p = run("dataset.py", "--frames", "4", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert "keypoints visible" in p.stdout
    labels = [json.loads(line) for s in sorted(out.glob("shard-*")) for line in (s / "labels.jsonl").open()]
    assert [r["frame"] for r in labels] == ["000000", "000001", "000002", "000003"]
    for r in labels:
        img = np.asarray(Image.open(out / "shard-00000" / f"{r['frame']}.png"))
        assert img.shape == (240, 320, 3)
        assert background_mask(img).mean() > 0.05  # bodies and a floor in every frame
    assert (out / "coco.json").is_file() and (out / "sheet.png").is_file()


def test_host_app_draws_into_its_own_context_and_framebuffer(tmp_path):
    shot = tmp_path / "host.png"
    with Xvfb() as display:
        p = run("host_app.py", "--frames", "8", "--size", "300", "150", "--screenshot", str(shot),
                env=dict(os.environ, DISPLAY=display))
    assert p.returncode == 0, p.stderr
    assert "host drew 8 frames" in p.stdout
    img = np.asarray(Image.open(shot).convert("RGB"))
    panel = img[:, 200:]
    assert (np.abs(panel.astype(int) - [31, 31, 36]) <= 1).all()  # the host's own panel is intact
    assert background_mask(img[:, :200]).mean() > 0.1  # varteng drew the humanoid and floor


def test_hot_reload_example(tmp_path):
    p = run("hot_reload.py", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "speed now 2" in p.stdout and "still playing at speed 2" in p.stdout
    before = np.asarray(Image.open(tmp_path / "before.png"))
    after = np.asarray(Image.open(tmp_path / "after.png"))
    assert before.shape == after.shape == (240, 320, 3)


def test_crowd_walks_its_paths_to_an_mp4(tmp_path):
    out = tmp_path / "crowd.mp4"
    p = run("crowd.py", "--bodies", "24", "--seconds", "1.5", "--fps", "12", "--size", "160x96", "--out", str(out))
    assert p.returncode == 0, p.stderr
    import imageio_ffmpeg

    gen = imageio_ffmpeg.read_frames(str(out))
    meta = next(gen)
    w, h = meta["size"]
    frames = [np.frombuffer(b, np.uint8).reshape(h, w, 3) for b in gen]
    assert len(frames) == 18 and frames[0].shape == (96, 160, 3)
    assert background_mask(frames[-1]).mean() > 0.05
    assert not np.array_equal(frames[0], frames[-1])  # they walked
    lo, hi = (float(x) for x in p.stdout.split(" bodies at ", 1)[1].split("x speed")[0].split("-"))
    assert 0.8 <= lo < hi <= 1.2  # each body at its own pace
    within = float(p.stdout.rsplit("within ", 1)[1].split(" m")[0])
    assert within < 0.5  # the circle walkers keep to their circle
