"""The dataset folder and its shards.

A shard is the unit of work: frames ``[k × shard_frames, (k + 1) × shard_frames)`` rendered into a
temporary folder ``OUT/.shard-NNNNN.tmp-…`` and renamed to ``OUT/shard-NNNNN`` when complete, so
a folder named ``shard-NNNNN`` is always whole: a killed worker leaves only a temporary folder
(removed by the next run), and a finished shard is never rendered again.

``OUT/spec.json`` records the checked spec (after ``--frames``/``--seed``) when a run starts;
``--resume`` continues only a run of the same spec. When every shard is there, ``OUT/dataset.json``
(what the dataset holds) and ``OUT/coco.json`` (the COCO-keypoints export) are written from the
shards' labels, so they too are the same whatever rendered the shards.
"""

from __future__ import annotations

import json
import os
import shutil
import uuid
from collections import deque
from pathlib import Path

from ..errors import VartengError
from .spec import Spec

SPEC_FILE = "spec.json"
WRITERS = 2  # threads encoding and writing a shard's PNGs
IN_FLIGHT = 4  # frames rendered but not yet written, at most
FORMAT = "varteng-dataset/1"


def shard_name(k: int) -> str:
    return f"shard-{k:05d}"


def dumps(obj) -> str:
    """Compact JSON, the same bytes for the same values (floats as Python's shortest repr)."""
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def render_shard(spec: Spec, k: int, out: Path, renderer, on_frame=None) -> int:
    """Render shard ``k`` of ``spec`` into ``out`` with ``renderer`` (a
    :class:`~varteng.dataset.frames.FrameRenderer`); returns the frames rendered (0 when the shard
    is already complete). ``on_frame()`` is called after each frame (progress). One shard of
    :func:`render_shards`."""
    done: list[int] = []
    render_shards(spec, [k], out, renderer, on_frame, lambda _k, n: done.append(n))
    return done[0] if done else 0


def render_shards(spec: Spec, shards, out: Path, renderer, on_frame=None, on_shard=None) -> None:
    """Render ``shards`` of ``spec`` (in order) into ``out`` with ``renderer`` (a
    :class:`~varteng.dataset.frames.FrameRenderer`) as one stream of frames: the next shard's
    first frames render while the last one's files are still being written, instead of every
    shard waiting for its own files (with 24-frame shards ~5-30 % of one worker's time).
    ``on_frame()`` is called after each frame is written (progress), ``on_shard(k, n)`` when
    shard ``k`` is complete (renamed into place) with the frames rendered for it (0: it was
    complete already, or another worker completed it meanwhile).

    :data:`WRITERS` threads compute each frame's labels and JSON line and encode and write its
    PNGs while the next frames render (ISA-L's deflate lets go of the GIL), at most
    :data:`IN_FLIGHT` frames behind; the lines are kept in frame order. A shard is written to a
    temporary folder and renamed when whole; on an error every unfinished shard's temporary
    folder is removed."""
    from concurrent.futures import ThreadPoolExecutor

    from .draws import frame_setup
    from .frames import write_frame

    todo = []
    for k in shards:
        if not (out / shard_name(k)).is_dir():
            todo.append(k)
        elif on_shard is not None:
            on_shard(k, 0)
    if not todo:
        return
    book = _Shards(spec, out, todo, on_frame, on_shard)

    def write(where: Path, frame) -> str:
        line = dumps(frame.label) + "\n"  # the labels are computed here (Frame.label)
        write_frame(where, frame)
        return line

    owner = [k for k in todo for _ in spec.shard_range(k)]
    setups = (frame_setup(spec, i) for k in todo for i in spec.shard_range(k))
    try:
        with ThreadPoolExecutor(WRITERS, thread_name_prefix="varteng-png") as pool:
            pending: deque = deque()
            for k, frame in zip(owner, renderer.frames(setups), strict=True):
                pending.append((k, pool.submit(write, book.folder(k), frame)))
                while len(pending) > IN_FLIGHT or (pending and pending[0][1].done()):
                    book.written(*pending.popleft())
            while pending:
                book.written(*pending.popleft())
    except BaseException:
        book.discard()
        raise


class _Shards:
    """The shards of a :func:`render_shards` run in progress: each one's temporary folder (made
    at its first frame), its JSON lines so far and its frames still to write."""

    def __init__(self, spec: Spec, out: Path, todo: list[int], on_frame, on_shard):
        self.out, self.on_frame, self.on_shard = out, on_frame, on_shard
        self.tmps: dict[int, Path] = {}
        self.lines: dict[int, list[str]] = {}
        self.left = {k: len(spec.shard_range(k)) for k in todo}

    def folder(self, k: int) -> Path:
        if k not in self.tmps:
            self.tmps[k] = self.out / f".{shard_name(k)}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}"
            self.tmps[k].mkdir(parents=True)
            self.lines[k] = []
        return self.tmps[k]

    def written(self, k: int, future) -> None:
        """A frame of shard ``k`` is written (``future``: its writer's, giving its JSON line)."""
        self.lines[k].append(future.result())
        self.left[k] -= 1
        if self.on_frame is not None:
            self.on_frame()
        if self.left[k] == 0:
            n = _finish_shard(self.out, k, self.tmps.pop(k), self.lines.pop(k))
            if self.on_shard is not None:
                self.on_shard(k, n)

    def discard(self) -> None:
        for tmp in self.tmps.values():
            shutil.rmtree(tmp, ignore_errors=True)


def _finish_shard(out: Path, k: int, tmp: Path, lines: list[str]) -> int:
    """Write a whole shard's ``labels.jsonl`` and rename its folder into place; the frames it
    holds, or 0 when another worker completed the shard meanwhile (``tmp`` is then removed)."""
    (tmp / "labels.jsonl").write_text("".join(lines), encoding="utf-8")
    final = out / shard_name(k)
    try:
        os.rename(tmp, final)
    except OSError:
        if not final.is_dir():
            raise
        shutil.rmtree(tmp, ignore_errors=True)  # finished by another worker meanwhile
        return 0
    return len(lines)


def prepare_folder(spec: Spec, out: Path, resume: bool) -> list[int]:
    """Set ``out`` up for ``spec``: refuse to mix datasets, record the spec, clear what killed
    workers left. Returns the shards still to render."""
    out.mkdir(parents=True, exist_ok=True)
    record = out / SPEC_FILE
    want = dumps(spec.to_dict())
    done = [k for k in range(spec.n_shards) if (out / shard_name(k)).is_dir()]
    if record.exists():
        have = record.read_text(encoding="utf-8")
        if have != want:
            raise VartengError(f"{out} holds a dataset of another spec (or other --frames/--seed); "
                               "render into a new folder", out / SPEC_FILE)
        if done and not resume:
            raise VartengError(f"{out} already holds {len(done)} of {spec.n_shards} shards of this spec: "
                               "pass --resume to continue it, or render into a new folder")
    elif any(p.name.startswith("shard-") for p in out.iterdir()):
        raise VartengError(f"{out} holds shards but no {SPEC_FILE}: not a dataset of this spec")
    for p in out.iterdir():
        if p.name.startswith(".shard-") and ".tmp-" in p.name:
            shutil.rmtree(p, ignore_errors=True)
    tmp = out / (SPEC_FILE + ".tmp")
    tmp.write_text(want, encoding="utf-8")
    os.replace(tmp, record)
    return [k for k in range(spec.n_shards) if k not in set(done)]


def read_labels(out: Path) -> list[dict]:
    """Every frame's label record of the dataset in ``out``, in frame order (with ``shard``, the
    folder of its images, added)."""
    out = Path(out)
    shards = sorted(p for p in out.glob("shard-*") if p.is_dir())
    if not shards:
        raise VartengError(f"no shards in {out}: not a varteng dataset (varteng dataset SPEC -o {out})")
    recs = []
    for s in shards:
        f = s / "labels.jsonl"
        try:
            text = f.read_text(encoding="utf-8")
        except OSError as e:
            raise VartengError(f"cannot read labels ({e.strerror})", f) from None
        for n, line in enumerate(text.splitlines(), 1):
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as e:
                raise VartengError(f"not a JSON record ({e.msg})", f, n) from None
            rec["shard"] = s.name
            recs.append(rec)
    return recs


def finish(spec: Spec, out: Path, library) -> None:
    """Write ``dataset.json`` and ``coco.json`` once every shard of ``spec`` is in ``out``."""
    from .coco import coco_export

    missing = [k for k in range(spec.n_shards) if not (out / shard_name(k)).is_dir()]
    if missing:
        raise VartengError(f"{len(missing)} shards of {out} are missing (first: {shard_name(missing[0])})")
    scenes = []
    for s in library.scenes:
        sk = s.scene.skeleton
        scenes.append({"joints": list(sk.joint_names), "parents": [int(p) for p in sk.parent],
                       "part_radius": [float(x) for x in s.part_radius]})
    meta = {"format": FORMAT, "frames": spec.frames, "shards": spec.n_shards, "shard_frames": spec.shard_frames,
            "resolution": list(spec.camera.resolution), "depth_scale": spec.depth_scale,
            "mask_bits": library.mask_bits, "scenes": scenes,
            "convention": "OpenCV camera: x right, y down, z forward; pixel centres at integer coordinates",
            "files": {"rgb": "NNNNNN.png", "depth": "NNNNNN.depth.png", "mask": "NNNNNN.mask.png",
                      "labels": "labels.jsonl"}}
    (out / "dataset.json").write_text(dumps(meta) + "\n", encoding="utf-8")
    coco = coco_export(read_labels(out), library)
    (out / "coco.json").write_text(dumps(coco) + "\n", encoding="utf-8")
