"""Every embedding script of examples/ runs as written, headless, for a few frames: the data-set
writer and hot reload on EGL, the host GLFW application under a virtual X server."""

from __future__ import annotations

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


def test_dataset_writes_frames_poses_and_cameras(tmp_path):
    out = tmp_path / "ds.npz"
    p = run("dataset.py", "--frames", "6", "--size", "96x72", "--out", str(out))
    assert p.returncode == 0, p.stderr
    d = np.load(out)
    assert d["images"].shape == (6, 72, 96, 3) and d["images"].dtype == np.uint8
    assert d["poses"].shape == (6, 36) and d["cameras"].shape == (6, 3)
    # the joints' world positions: the hips above the root, which walked forward (+Z)
    assert d["joints"].shape == (6, 16, 3) and d["roots"].shape == (6, 4, 4)
    np.testing.assert_allclose(d["joints"][:, 0, [0, 2]], d["roots"][:, [0, 2], 3], atol=0.05)
    assert d["roots"][-1, 2, 3] > d["roots"][0, 2, 3]
    assert (np.diff(d["times"]) >= 0).all()
    for img in d["images"]:
        assert background_mask(img).mean() > 0.05  # a body and a floor in every frame
    # different cameras and times give different pictures
    assert len({img.tobytes() for img in d["images"]}) == 6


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
    within = float(p.stdout.rsplit("within ", 1)[1].split(" m")[0])
    assert within < 0.5  # the circle walkers keep to their circle
