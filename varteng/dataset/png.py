"""A small PNG encoder for dataset images: 8-bit RGB, 16-bit grey (depth, masks of many ids) and
8-bit grey (masks whose ids fit), one filter for every row and zlib at level 1.

Pillow's encoder tries every filter on every row, which costs several times more than the frame
takes to render. Measured on the dataset benchmark's frames (640×480, one humanoid; zlib level 1,
CPU time per image, 2026-12-15 under load ~7): the RGB image with no filter ("None") and zlib's
default strategy takes 6.7 ms for 67 KiB, where "Up" took 11.7 ms for 79 KiB (a rendered image's
flat floor and background repeat byte for byte, which deflate's matches find without a filter);
the 16-bit depth and mask with "Up" (one numpy subtraction) and the run-length strategy take
3.4 ms for 14 KiB and 3.0 ms for 3 KiB (Up with the default strategy: 3.8 ms, 16 KiB and
2.6 ms, 6 KiB). An 8-bit mask (Up, run-length) takes 1.4 ms for 2 KiB where the 16-bit one
took 3.1 ms (load ~8). Level 6 would make the RGB file ~15 % smaller for several times the time.
The filtered rows go into a buffer kept per thread, not allocated every frame.

The bytes are a function of the pixels only (zlib is deterministic), so the same frame gives the
same file on any worker. Any PNG reader opens the result (a dataset's images are read back with
Pillow in the tests).
"""

from __future__ import annotations

import struct
import threading
import zlib
from pathlib import Path

import numpy as np

LEVEL = 1  # zlib level: 1 is several times faster than 6 and within ~15 % of its size here
NONE, UP = 0, 2  # PNG row filters
_local = threading.local()  # per thread: the scratch buffer of the filtered rows


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def _scratch(n: int) -> np.ndarray:
    """A byte buffer of at least ``n`` bytes for this thread's encodes (reused, not reallocated
    every frame)."""
    buf = getattr(_local, "buf", None)
    if buf is None or len(buf) < n:
        buf = _local.buf = np.empty(n, np.uint8)
    return buf[:n]


def encode(image: np.ndarray, level: int = LEVEL) -> bytes:
    """PNG bytes of ``image``: (H, W, 3) uint8 (RGB), (H, W) uint16 (grey, stored big-endian) or
    (H, W) uint8 (grey). Any strides: a flipped view, or 3 channels of an RGBA read-back."""
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] == 3 and a.dtype == np.uint8:
        depth, colour, row_filter, strategy = 8, 2, NONE, zlib.Z_DEFAULT_STRATEGY
        rows = a
    elif a.ndim == 2 and a.dtype == np.uint16:
        depth, colour, row_filter, strategy = 16, 0, UP, zlib.Z_RLE
        rows = np.ascontiguousarray(a, dtype=">u2").view(np.uint8).reshape(a.shape[0], -1)
    elif a.ndim == 2 and a.dtype == np.uint8:
        depth, colour, row_filter, strategy = 8, 0, UP, zlib.Z_RLE
        rows = a
    else:
        raise ValueError(f"cannot encode an image of shape {a.shape} and type {a.dtype}")
    h, w = a.shape[:2]
    stride = w * (a.shape[2] if a.ndim == 3 else 1) * (depth // 8) + 1
    filtered = _scratch(h * stride).reshape(h, stride)
    filtered[:, 0] = row_filter
    body = filtered[:, 1:].reshape(rows.shape)  # a view: splits the last axis only
    if row_filter == UP:  # each byte minus the byte above it (the first row: minus 0)
        body[0] = rows[0]
        np.subtract(rows[1:], rows[:-1], out=body[1:], dtype=np.uint8)
    else:
        body[...] = rows
    z = zlib.compressobj(level, zlib.DEFLATED, 15, 8, strategy)
    data = z.compress(filtered) + z.flush()
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", data) + _chunk(b"IEND", b"")


def write(path: str | Path, image: np.ndarray) -> None:
    """Write ``image`` (see :func:`encode`) to ``path``."""
    Path(path).write_bytes(encode(image))


def read(path: str | Path) -> np.ndarray:
    """An image of a dataset as numpy: (H, W, 3) uint8 (RGB), (H, W) uint16 (16-bit grey) or
    (H, W) uint8 (8-bit grey: a mask whose ids fit)."""
    from PIL import Image

    with Image.open(path) as im:
        if im.mode in ("I;16", "I;16B", "I"):
            return np.asarray(im, dtype=np.uint16) if im.mode != "I" else np.asarray(im).astype(np.uint16)
        if im.mode == "L":
            return np.asarray(im)
        return np.asarray(im.convert("RGB"))
