"""Frames out: PNG through Pillow, MP4 and GIF through imageio's ffmpeg, contact sheets.

A frame is a numpy array (H, W, 3) uint8, top row first (:meth:`Surface.read`).
"""

from __future__ import annotations

import os
import queue
import sys
import threading
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from ..errors import VartengError

VIDEO = (".mp4", ".gif")
X264_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow")
IMAGE = (".png",)


def save_image(path: str | os.PathLike[str], frame: np.ndarray) -> Path:
    """Write ``frame`` (H, W, 3) uint8 as a PNG (parent folders are created)."""
    from PIL import Image

    path = Path(path)
    if path.suffix.lower() not in IMAGE:
        raise VartengError(f"cannot write '{path.suffix}' images (use .png)", path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(_check(frame)).save(path)
    return path


def _check(frame: np.ndarray) -> np.ndarray:
    f = np.asarray(frame)
    if f.ndim != 3 or f.shape[2] != 3 or f.dtype != np.uint8:
        raise VartengError(f"a frame must be (H, W, 3) uint8, not {f.shape} {f.dtype}")
    return f


class Progress:
    """A one-line progress bar on stderr (``label 12/120 [###.....]``), drawn only on a terminal
    unless ``force``; cheap enough to update every frame."""

    def __init__(self, total: int, label: str = "rendering", force: bool = False, stream=None):
        self.total, self.label = max(int(total), 1), label
        self.stream = stream or sys.stderr
        self.on = force or (hasattr(self.stream, "isatty") and self.stream.isatty())
        self.n = 0

    def update(self, k: int = 1) -> None:
        self.n += k
        if self.on:
            width = 30
            full = int(width * self.n / self.total)
            self.stream.write(f"\r{self.label} {self.n}/{self.total} [{'#' * full}{'.' * (width - full)}]")
            if self.n >= self.total:
                self.stream.write("\n")
            self.stream.flush()


def write_video(path: str | os.PathLike[str], frames: Iterable[np.ndarray], fps: float,
                total: int | None = None, progress: bool | None = None, threaded: bool = True,
                preset: str = "superfast") -> int:
    """Write ``frames`` to an MP4 (H.264, yuv420p) or GIF at ``fps`` frames per second; returns the
    number of frames written. Frames of odd width or height are padded by one edge pixel (H.264
    needs even sizes). ``progress`` shows a bar on stderr (default: when stderr is a terminal).

    ``threaded`` (default) encodes on a thread of its own, a few frames behind, so drawing the
    next frame overlaps handing this one to the encoder; a failure there is raised here.
    ``preset`` is x264's speed preset for MP4s. Encoding is most of a capture's CPU on a CPU
    renderer: for 4 s of the walk at 640×480 (measured side by side), ``superfast`` (default)
    spent 1.35 s of encoder CPU, ``veryfast`` 2.5 s and x264's own default ``medium`` 4.9 s, at
    the same PSNR (42 dB against the frames, chroma subsampling included: the quality setting,
    CRF 15, is what fixes it), for a file about twice as large (1.0 MB instead of 0.54 MB for
    ``veryfast``, 0.47 MB for ``medium``); pass ``medium`` for the smallest file."""
    import imageio.v2 as iio

    path = Path(path)
    ext = path.suffix.lower()
    if ext not in VIDEO:
        raise VartengError(f"cannot write '{ext}' video (use .mp4 or .gif)", path)
    if not fps > 0:
        raise VartengError(f"frames per second must be > 0 (got {fps})")
    path.parent.mkdir(parents=True, exist_ok=True)
    bar = Progress(total or 0, f"writing {path.name}", force=bool(progress)) if (progress is not False
                                                                                   and total) else None
    if ext == ".mp4":
        if preset not in X264_PRESETS:
            raise VartengError(f"unknown x264 preset '{preset}' (expected one of {', '.join(X264_PRESETS)})")
        writer = iio.get_writer(path, format="FFMPEG", mode="I", fps=fps, codec="libx264", quality=7,
                                pixelformat="yuv420p", macro_block_size=1, ffmpeg_log_level="error",
                                output_params=["-preset", preset])
    else:
        writer = iio.get_writer(path, format="GIF", mode="I", duration=1000.0 / fps, loop=0)

    def append(f: np.ndarray) -> None:
        if ext == ".mp4" and (f.shape[0] % 2 or f.shape[1] % 2):
            f = np.pad(f, ((0, f.shape[0] % 2), (0, f.shape[1] % 2), (0, 0)), mode="edge")
        writer.append_data(np.ascontiguousarray(f))

    n = 0
    enc = _Encoder(append) if threaded else None
    try:
        for f in frames:
            f = _check(f)
            if enc is not None:
                enc.put(f)
            else:
                append(f)
            n += 1
            if bar:
                bar.update()
        if enc is not None:
            enc.finish()
    finally:
        if enc is not None:
            enc.stop()
        writer.close()
    return n


class _Encoder:
    """Calls ``append(frame)`` on a thread of its own, in order, at most ``depth`` frames behind."""

    def __init__(self, append, depth: int = 4):
        self.append = append
        self.q: queue.Queue = queue.Queue(maxsize=depth)
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="varteng-video-writer", daemon=True)
        self.thread.start()

    def _run(self) -> None:
        while True:
            f = self.q.get()
            if f is None:
                return
            if self.error is None:
                try:
                    self.append(f)
                except BaseException as e:  # noqa: BLE001 - handed to the caller's thread
                    self.error = e

    def put(self, f: np.ndarray) -> None:
        if self.error is not None:
            raise self.error
        self.q.put(f)

    def finish(self) -> None:
        """Wait until every frame is written; raise what the thread met."""
        self.q.put(None)
        self.thread.join()
        if self.error is not None:
            raise self.error

    def stop(self) -> None:
        if self.thread.is_alive():
            self.q.put(None)
            self.thread.join()


def contact_sheet(frames: list[np.ndarray], columns: int = 4, gap: int = 4,
                  background: tuple[int, int, int] = (255, 255, 255)) -> np.ndarray:
    """Frames (each (H, W, 3) uint8, the same size) tiled in rows of ``columns``, ``gap`` pixels apart."""
    if not frames:
        raise VartengError("a contact sheet needs at least one frame")
    h, w, _ = _check(frames[0]).shape
    cols = min(columns, len(frames))
    rows = -(-len(frames) // cols)
    sheet = np.empty((rows * h + (rows + 1) * gap, cols * w + (cols + 1) * gap, 3), np.uint8)
    sheet[:] = background
    for i, f in enumerate(frames):
        r, c = divmod(i, cols)
        y, x = gap + r * (h + gap), gap + c * (w + gap)
        sheet[y:y + h, x:x + w] = _check(f)
    return sheet
