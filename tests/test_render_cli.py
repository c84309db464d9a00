"""``varteng render`` and ``varteng demo`` end to end: real files written and read back."""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import imageio.v2 as iio
import imageio_ffmpeg
import numpy as np
from PIL import Image
from render_helpers import background_mask

from varteng.cli import main

ROOT = Path(__file__).resolve().parent.parent


def frames_of(path: Path) -> int:
    """Frames in a video file, counted by ffmpeg decoding it."""
    return imageio_ffmpeg.count_frames_and_secs(str(path))[0]


def video_meta(path: Path) -> dict:
    """fps and size of a video (imageio's ffmpeg reader leaves pipes to the garbage collector)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        with iio.get_reader(path) as r:
            return r.get_meta_data()


def test_mp4_of_one_second_at_30_fps_has_30_frames(tmp_path, capsys):
    out = tmp_path / "walk.mp4"
    assert main(["render", "-o", str(out), "--seconds", "1", "--fps", "30", "--size", "160x120"]) == 0
    assert frames_of(out) == 30
    meta = video_meta(out)
    assert meta["fps"] == 30 and tuple(meta["size"]) == (160, 120)
    assert "30 frames" in capsys.readouterr().out


def test_gif_and_odd_sized_mp4(tmp_path):
    gif = tmp_path / "walk.gif"
    assert main(["render", "-o", str(gif), "--seconds", "0.5", "--fps", "10", "--size", "80x60"]) == 0
    frames = iio.mimread(gif)
    assert len(frames) == 5 and frames[0].shape[:2] == (60, 80)
    assert not np.array_equal(frames[0], frames[4])  # it walks
    mp4 = tmp_path / "odd.mp4"
    assert main(["render", "-o", str(mp4), "--seconds", "0.2", "--fps", "10", "--size", "81x61"]) == 0
    assert frames_of(mp4) == 2


def test_png_is_the_frame_at_the_given_time(tmp_path):
    a, b, c = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"
    for path, t in ((a, "0.5"), (b, "0.5"), (c, "0.8")):
        assert main(["render", "-o", str(path), "--at", t, "--size", "160x120"]) == 0
    ia, ib, ic = (np.asarray(Image.open(p)) for p in (a, b, c))
    assert ia.shape == (120, 160, 3)
    np.testing.assert_array_equal(ia, ib)
    assert not np.array_equal(ia, ic)


def test_crowd_camera_and_skeleton(tmp_path):
    out = tmp_path / "crowd.png"
    args = ["render", "-o", str(out), "--bodies", "9", "--camera", "0,20,9", "--skeleton",
            "--size", "160x120", "--at", "0.3"]
    assert main(args) == 0
    img = np.asarray(Image.open(out))
    assert background_mask(img).mean() > 0.2
    yellow = (img[..., 0] > 200) & (img[..., 1] > 200) & (img[..., 2] < 90)
    assert yellow.sum() > 50  # 9 skeletons' pivots


def test_a_crowd_walks_at_its_own_speeds_not_in_lockstep():
    import varteng
    from varteng.commands.render import CROWD_SPEEDS, make_player

    scene = varteng.humanoid()
    p = make_player(scene, [varteng.walk_action(scene)], bodies=9)
    speeds = p.handles[0].speed
    assert speeds.shape == (9,) and np.unique(speeds).size == 9
    assert CROWD_SPEEDS[0] <= speeds.min() and speeds.max() <= CROWD_SPEEDS[1]
    start = p.root[:, :3, 3].copy()
    p.step(792)  # 12 loops at speed 1: each body covers ground in proportion to its speed
    travel = np.linalg.norm(p.root[:, :3, 3] - start, axis=1)
    np.testing.assert_allclose(travel / speeds, travel.sum() / speeds.sum(), rtol=0.03)
    assert travel.max() - travel.min() > 1.0  # metres: not in lockstep


def test_an_action_file_alone_plays_on_the_humanoid(tmp_path):
    out = tmp_path / "wave.png"
    assert main(["render", str(ROOT / "examples/actions/wave.xml"), "-o", str(out), "--at", "0.6",
                 "--size", "120x90"]) == 0
    assert out.is_file()


def cli(*args):
    return subprocess.run([sys.executable, "-m", "varteng", *args], capture_output=True, text=True,
                          timeout=120)


def test_bad_arguments_are_clear_errors(tmp_path):
    for args, msg in ((["-o", str(tmp_path / "x.png"), "--size", "0x10"], "1..8192"),
                      (["-o", str(tmp_path / "x.png"), "--size", "9000x10"], "1..8192"),
                      (["-o", str(tmp_path / "x.jpg")], ".png, .mp4"),
                      (["-o", str(tmp_path / "x.png"), "--camera", "north"], "AZ,EL,DIST"),
                      (["-o", str(tmp_path / "x.mp4"), "--fps", "0"], "--fps"),
                      (["-o", str(tmp_path / "x.png"), "--bodies", "0"], "at least"),
                      ([str(tmp_path / "nope.xml"), "-o", str(tmp_path / "x.png")], "nope.xml")):
        p = cli("render", *args)
        assert p.returncode == 1, (args, p.stderr)
        assert msg in p.stderr and "Traceback" not in p.stderr, (args, p.stderr)


def test_demo_writes_the_video_and_the_contact_sheet(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--seconds", "1"]) == 0
    out = capsys.readouterr().out
    assert str(tmp_path / "walk.mp4") in out and str(tmp_path / "walk.png") in out
    assert frames_of(tmp_path / "walk.mp4") == 30
    sheet = np.asarray(Image.open(tmp_path / "walk.png"))
    assert sheet.shape == (2 * 240 + 3 * 4, 4 * 320 + 5 * 4, 3)
