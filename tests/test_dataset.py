"""Datasets (varteng.dataset): labels agree with the pixels, output is the same bytes on any number
of workers, after a killed worker and after an interrupted run, and bad specs fail before
rendering naming the TOML key. Real EGL (llvmpipe), real worker processes, real files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from varteng.cli import main
from varteng.dataset import load_spec, parse_spec, render
from varteng.dataset.draws import frame_setup, permute
from varteng.dataset.png import encode, read
from varteng.errors import VartengError

SPEC = """\
seed = 3
frames = 12
shard_frames = 4

[[actions]]
name = "walk"
weight = 2
[[actions]]
file = "wave.xml"
[[actions]]
name = "rest"
weight = 0.5

[mix]
probability = 0.4
weight = [0.2, 0.8]

[bodies]
count = [1, 2]
radius = 0.8
min_separation = 0.7
heading = [0, 360]

[camera]
resolution = [160, 120]
azimuth = [0, 360]
elevation = [0, 35]
distance = [3.8, 5.5]
focal_length = [30, 50]
look_at_jitter = 0.1

[lighting]
intensity = [0.5, 1.2]
azimuth = [0, 360]
background = [[0.4, 0.4, 0.4], [0.9, 0.9, 0.9]]

[sampling]
duration = 5.0
"""

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def write_spec(folder: Path, text: str = SPEC) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "wave.xml").write_bytes((EXAMPLES / "actions" / "wave.xml").read_bytes())
    p = folder / "ds.toml"
    p.write_text(text)
    return p


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` by relative path (the dataset, byte for byte)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[Path, Path]:
    """The small spec rendered in this process: (spec path, dataset folder)."""
    base = tmp_path_factory.mktemp("ds")
    spec = write_spec(base / "spec")
    out = render(spec, base / "inline")
    return spec, out


def records(out: Path) -> list[dict]:
    recs = []
    for shard in sorted(out.glob("shard-*")):
        for line in (shard / "labels.jsonl").read_text().splitlines():
            rec = json.loads(line)
            rec["dir"] = shard
            recs.append(rec)
    return recs


# -- the PNG encoder ---------------------------------------------------------------------------------
def test_png_encoder_round_trips_through_pillow(tmp_path):
    """Both kinds of image, flat runs and noise, odd sizes, and the flipped read-only views a frame
    holds come back from Pillow as written; the bytes depend on the pixels only."""
    rng = np.random.default_rng(5)
    rgb = rng.integers(0, 256, (37, 51, 3), dtype=np.uint8)
    rgb[:20] = (200, 210, 220)  # a flat background
    grey = rng.integers(0, 65536, (29, 13), dtype=np.uint16)
    grey[5:] = 0
    grey8 = (grey >> 8).astype(np.uint8)  # an 8-bit mask
    flipped = np.frombuffer(rgb.tobytes(), np.uint8).reshape(rgb.shape)[::-1]
    for k, image in enumerate((rgb, grey, flipped, grey[::-1], grey.T, grey8, grey8[::-1].T)):
        path = tmp_path / f"{k}.png"
        path.write_bytes(encode(image))
        np.testing.assert_array_equal(read(path), image)
        assert encode(np.ascontiguousarray(image)) == path.read_bytes()
    # a 16-bit mask read back from GL whose ids fit a byte, written as 8-bit grey with no copy first
    wide = grey8.astype(np.uint16)[::-1]
    (tmp_path / "w.png").write_bytes(encode(wide, bits=8))
    back = read(tmp_path / "w.png")
    assert back.dtype == np.uint8
    np.testing.assert_array_equal(back, wide)
    assert encode(wide, bits=8) == encode(grey8[::-1])
    with pytest.raises(ValueError):
        encode(np.zeros((4, 4), np.float32))


def test_masks_are_8_bit_when_every_id_fits_else_16_bit(reference, tmp_path):
    """A spec of at most 15 humanoids a frame (17 ids each) writes 8-bit masks, one that can hold
    more writes 16-bit ones; dataset.json says which, and the ids read back the same either way."""
    _, out = reference
    assert json.loads((out / "dataset.json").read_text())["mask_bits"] == 8
    rec = records(out)[0]
    small = read(rec["dir"] / f"{rec['frame']}.mask.png")
    assert small.dtype == np.uint8 and small.max() > 0
    crowd = SPEC.replace("frames = 12", "frames = 1").replace("count = [1, 2]", "count = 16") \
        .replace("radius = 0.8", "radius = 3.0").replace("distance = [3.8, 5.5]", "distance = [9, 10]")
    big = render(write_spec(tmp_path, crowd), tmp_path / "crowd")
    assert json.loads((big / "dataset.json").read_text())["mask_bits"] == 16
    rec = records(big)[0]
    mask = read(rec["dir"] / f"{rec['frame']}.mask.png")
    assert mask.dtype == np.uint16 and mask.max() > 255  # bodies past the 15th have ids above 255
    assert set(np.unique(mask)) - {0} <= {int(k) for k in rec["mask_ids"]}


# -- labels against pixels --------------------------------------------------------------------------
def test_labels_agree_with_pixels(tmp_path):
    spec = write_spec(tmp_path, SPEC.replace("frames = 12", "frames = 100").replace("shard_frames = 4",
                                                                                      "shard_frames = 50"))
    out = render(spec, tmp_path / "out")
    meta = json.loads((out / "dataset.json").read_text())
    parents = meta["scenes"][0]["parents"]
    radius = np.array(meta["scenes"][0]["part_radius"])
    recs = records(out)
    assert len(recs) == 100 and len({r["time"] for r in recs}) == 100  # random times never repeat
    hits = total = 0
    depth_checked = 0
    for rec in recs:
        d = rec["dir"]
        rgb = read(d / f"{rec['frame']}.png")
        mask = read(d / f"{rec['frame']}.mask.png").astype(int)
        depth = read(d / f"{rec['frame']}.depth.png") * rec["depth_scale"]
        assert rgb.shape == (120, 160, 3) and mask.shape == depth.shape == (120, 160)
        K = np.array(rec["K"])
        w2c = np.array(rec["world_to_camera"])
        jw, jc, kp = (np.array(rec[k]) for k in ("joints_world", "joints_camera", "keypoints_2d"))
        np.testing.assert_allclose(jw @ w2c[:3, :3].T + w2c[:3, 3], jc, atol=1e-9)
        proj = jc @ K.T
        np.testing.assert_allclose(proj[..., :2] / proj[..., 2:], kp[..., :2], atol=1e-3)
        # every mask value is named, the background is 0, and masks cover pixels unlike the background
        ids = {int(k): v for k, v in rec["mask_ids"].items()}
        assert set(np.unique(mask)) - {0} <= set(ids)
        assert ((mask > 0) == (depth > 0)).all()
        # each body's box and area are those of its pixels in the mask
        owner_of = np.full(max(ids) + 1, -1)
        for k, (b, _) in ids.items():
            owner_of[k] = b
        for b, body in enumerate(rec["bodies"]):
            ys, xs = np.nonzero(owner_of[mask] == b)
            want = [int(xs.min()), int(ys.min()), int(np.ptp(xs)) + 1, int(np.ptp(ys)) + 1] if len(xs) else [0, 0, 0, 0]
            assert body["bbox"] == want and body["area"] == len(xs), (rec["frame"], b)
        for b in range(len(kp)):
            for j, (u, v, vis) in enumerate(kp[b]):
                if vis != 2:
                    continue
                x, y = int(round(u)), int(round(v))
                total += 1
                owner = ids.get(int(mask[y, x]))
                if owner is not None and owner[0] == b and owner[1] in (rec["joints"][j], rec["joints"][parents[j]]
                                                                        if parents[j] >= 0 else None):
                    hits += 1
                if depth[y, x] > 0:
                    depth_checked += 1
                    assert abs(depth[y, x] - jc[b, j, 2]) <= radius[j] + rec["depth_scale"], (rec["frame"], b, j)
    assert total > 1000
    assert hits / total >= 0.95, f"{hits}/{total} visible keypoints on their own or their parent's part"
    assert depth_checked > 0.9 * total


def test_frames_depend_on_seed_and_index_only(reference):
    spec_path, _ = reference
    spec = load_spec(spec_path)
    forward = [frame_setup(spec, i) for i in range(spec.frames)]
    backward = [frame_setup(spec, i) for i in reversed(range(spec.frames))][::-1]
    assert forward == backward
    longer = spec.replace(frames=20)
    assert [frame_setup(longer, i) for i in range(spec.frames)] == forward  # --frames keeps the prefix
    assert frame_setup(spec.replace(seed=4), 0) != forward[0]


def test_a_frame_alone_is_the_frame_of_the_shard(reference):
    """The shards' frames (drawn in turn, the next one posed while the last is rasterised) are the
    frames FrameRenderer.render gives one at a time, in any order: nothing carries over."""
    from varteng.dataset.frames import FrameRenderer
    from varteng.dataset.shards import dumps

    spec_path, out = reference
    spec = load_spec(spec_path)
    recs = {r["frame"]: r for r in records(out)}
    r = FrameRenderer(spec)
    try:
        for i in reversed(range(spec.frames)):
            f = r.render(frame_setup(spec, i))
            rec = recs[f.label["frame"]]
            np.testing.assert_array_equal(f.rgb, read(rec["dir"] / f"{rec['frame']}.png"))
            np.testing.assert_array_equal(f.depth, read(rec["dir"] / f"{rec['frame']}.depth.png"))
            np.testing.assert_array_equal(f.mask, read(rec["dir"] / f"{rec['frame']}.mask.png"))
            assert json.loads(dumps(f.label)) == {k: v for k, v in rec.items() if k != "dir"}
    finally:
        r.release()


@pytest.mark.parametrize("n", [1, 2, 7, 64, 1000, 4097])
def test_permute_is_a_bijection(n):
    got = [permute(i, n, 11) for i in range(n)]
    assert sorted(got) == list(range(n))


# -- determinism across workers ---------------------------------------------------------------------
def test_two_workers_match_one_even_when_one_is_killed(reference, tmp_path):
    """Two worker processes give the bytes of the inline run, and a worker killed part-way
    through a shard is replaced and its shard rendered again (finished ones are not)."""
    spec, ref = reference
    out = tmp_path / "killed"
    killed: list[int] = []

    def killer():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            # a worker is part-way through a shard while its temporary folder exists (made at
            # its first frame, renamed once complete; waiting for a PNG in it could miss a
            # shard written within a few ms)
            for tmp in out.glob(".shard-*.tmp-*") if out.exists() else []:
                pid = int(tmp.name.split(".tmp-")[1].split("-")[0])
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.002)

    t = threading.Thread(target=killer)
    t.start()
    render(spec, out, workers=2)
    t.join()
    assert killed, "no worker was caught mid-shard"
    assert tree(out) == tree(ref)
    assert not list(out.glob(".shard-*"))


def test_local_workers_report_their_process_ids(reference, tmp_path):
    """run_processes hands its workers' process ids to on_start (the benchmark reads their CPU
    time through them) and renders every shard."""
    from varteng.dataset.backends import run_processes

    spec = load_spec(reference[0])
    pids: list[int] = []
    run_processes(spec, tmp_path, list(range(spec.n_shards)), 2, on_start=pids.extend)
    assert len(pids) == 2 and len(set(pids)) == 2 and all(p > 0 for p in pids)
    assert len(list(tmp_path.glob("shard-*"))) == spec.n_shards


@pytest.mark.skipif(not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2,
                    reason="needs CPU affinity and 2 cores")
def test_a_worker_sizes_llvmpipe_to_the_cores_it_may_use():
    """llvmpipe's threads follow the cores a worker may run on (its CPU affinity, e.g. taskset),
    not the machine's: up to two cores are 0 threads (rasterise in the worker's drawing thread,
    its other threads use the second core), and a user's own LP_NUM_THREADS wins."""
    code = ("import os, sys; from varteng.dataset.backends import share_cores; "
            "os.sched_setaffinity(0, set(sorted(os.sched_getaffinity(0))[:int(sys.argv[1])])); "
            "share_cores(int(sys.argv[2])); print(os.environ['LP_NUM_THREADS'])")
    env = {k: v for k, v in os.environ.items() if k != "LP_NUM_THREADS"}

    def threads(cores: int, workers: int, **extra) -> str:
        got = subprocess.run([sys.executable, "-c", code, str(cores), str(workers)], env={**env, **extra},
                             capture_output=True, text=True, timeout=60, check=True)
        return got.stdout.strip()

    assert threads(1, 1) == "0"
    assert threads(2, 1) == "0"
    assert threads(2, 2) == "0"
    if len(os.sched_getaffinity(0)) >= 6:
        assert threads(6, 2) == "3"
    assert threads(1, 1, LP_NUM_THREADS="3") == "3"


def test_interrupted_run_resumes_to_the_same_output(reference, tmp_path):
    spec, ref = reference
    out = tmp_path / "resumed"
    cmd = [sys.executable, "-m", "varteng", "dataset", str(spec), "-o", str(out), "--no-progress"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while not (out / "shard-00000").is_dir() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    shards = sorted(p.name for p in out.glob("shard-*"))
    assert 1 <= len(shards) < 3, shards
    first = (out / "shard-00000" / "labels.jsonl").stat().st_mtime_ns
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 1 and "--resume" in again.stderr
    done = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert tree(out) == tree(ref)
    assert (out / "shard-00000" / "labels.jsonl").stat().st_mtime_ns == first  # never rendered twice


def test_an_error_mid_run_keeps_finished_shards_and_leaves_no_partial_one(reference, tmp_path):
    """One worker renders its shards as one stream (the next shard starts while the last one's
    files are written): an error part-way through the second shard keeps the first, whole, and
    removes the second's temporary folder; a resumed run then gives the reference bytes."""
    from varteng.dataset.backends import run_inline
    from varteng.dataset.shards import prepare_folder

    spec_path, ref = reference
    spec = load_spec(spec_path)
    out = tmp_path / "broken"
    todo = prepare_folder(spec, out, resume=False)
    seen = []

    def progress(n: int) -> None:
        seen.append(n)
        if len(seen) == spec.shard_frames + 2:
            raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        run_inline(spec, out, todo, progress)
    assert sorted(p.name for p in out.iterdir() if p.name.startswith(("shard-", ".shard-"))) == ["shard-00000"]
    assert render(spec_path, out, resume=True) == out
    assert tree(out) == tree(ref)


# -- bad specs ------------------------------------------------------------------------------------
@pytest.mark.parametrize("change, key", [
    (('name = "rest"', 'name = "run"'), "actions[2].name"),
    (("resolution = [160, 120]", "resolution = [-160, 120]"), "camera.resolution"),
    (("distance = [3.8, 5.5]", "distance = [0.3, 5.5]"), "camera.distance"),  # a camera inside a body
    (("probability = 0.4", "probabilty = 0.4"), "mix.probabilty"),
    (('file = "wave.xml"', 'file = "missing.xml"'), "actions[1].file"),
    (("duration = 5.0", "duration = 0.1"), "sampling.duration"),
])
def test_bad_spec_fails_before_rendering(tmp_path, capsys, change, key):
    text = SPEC.replace(*change)
    line = text.splitlines().index(change[1]) + 1
    spec = write_spec(tmp_path, text)
    out = tmp_path / "out"
    assert main(["dataset", str(spec), "-o", str(out), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert f"ds.toml:{line}: {key}:" in err, err
    assert not out.exists()  # nothing rendered, not even the folder


def test_bad_action_file_names_its_key(tmp_path):
    spec = write_spec(tmp_path)
    (tmp_path / "wave.xml").write_text("<not an action/>")
    with pytest.raises(VartengError, match=r"actions\[1\]\.file: .*wave\.xml"):
        render(spec, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_parse_spec_checks_types():
    with pytest.raises(VartengError, match="bodies.count"):
        parse_spec({"actions": [{"name": "walk"}], "bodies": {"count": [3, 1]}})
    with pytest.raises(VartengError, match="actions: the spec names no actions"):
        parse_spec({})
    s = parse_spec({"actions": [{"name": "walk"}], "frames": 5})
    assert s.frames == 5 and s.n_shards == 1


# -- exports --------------------------------------------------------------------------------------
def test_coco_export_and_preview(reference, tmp_path):
    _, out = reference
    coco = json.loads((out / "coco.json").read_text())
    recs = records(out)
    assert len(coco["images"]) == len(recs)
    assert len(coco["annotations"]) == sum(len(r["keypoints_2d"]) for r in recs)
    cat = coco["categories"][0]
    J = len(cat["keypoints"])
    for a in coco["annotations"]:
        assert len(a["keypoints"]) == 3 * J and a["num_keypoints"] == sum(1 for v in a["keypoints"][2::3] if v)
        x, y, w, h = a["bbox"]
        assert w * h >= a["area"] >= 0
    assert (out / coco["images"][0]["file_name"]).is_file()
    sheet = tmp_path / "sheet.png"
    assert main(["dataset", "preview", str(out), "-o", str(sheet), "--count", "4", "--columns", "2"]) == 0
    img = read(sheet)
    assert img.shape[1] == 2 * 320 + 3 * 4 and img.std() > 10


def test_every_tick_is_one_continuous_take(reference):
    spec_path, _ = reference
    spec = load_spec(spec_path).replace(mode="every_tick")
    a, b = frame_setup(spec, 0), frame_setup(spec, 30)
    assert (a.time, b.time) == (0.0, 0.5)
    assert [x.position for x in a.bodies] == [x.position for x in b.bodies]
    assert (a.azimuth, a.focal_length) == (b.azimuth, b.focal_length)
    assert [x.time + 0.5 for x in a.bodies] == [x.time for x in b.bodies]
