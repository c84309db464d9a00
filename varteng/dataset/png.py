"""A small PNG encoder for dataset images: 8-bit RGB, 16-bit grey (depth, masks of many ids) and
8-bit grey (masks whose ids fit), one filter for every row, deflated by ISA-L (``isal``).

Pillow's encoder tries every filter on every row, which costs several times more than the frame
takes to render; so does zlib's deflate, even at level 1. ISA-L's deflate (Intel's
Intelligent Storage Acceleration Library, through python-isal: a standard zlib stream, any PNG
reader opens it) costs a fraction of zlib's. Measured side by side on the dataset benchmark's
frames (640×480, one humanoid; CPU time per image, median of 72; 2026-12-15 13:31 UTC, load ~1.8,
the CPU ~3× slower than a quiet day):

=========  =================  ==================  ====================
image      zlib level 1       ISA-L level 2       zlib-ng level 1
=========  =================  ==================  ====================
RGB        8.7 ms, 67.3 KiB   1.35 ms, 69.3 KiB   2.0 ms, 83.3 KiB
depth      4.5 ms, 13.9 KiB   0.43 ms, 14.4 KiB   0.96 ms, 13.9 KiB
mask (8)   1.9 ms,  2.2 KiB   0.15 ms,  2.9 KiB   0.26 ms,  2.2 KiB
=========  =================  ==================  ====================

(zlib with the filters and strategies it did best with: RGB unfiltered, depth and mask "Up" with
run-length matching; ISA-L has no strategies: RGB and the 8-bit mask unfiltered, depth "Up".)
ISA-L's levels 0–2 cost about the same here; level 2 makes the smallest files of them (level 0
gives 83 KiB RGB images, level 3 costs as much as zlib). A rendered image's flat floor and
background repeat byte for byte, which deflate's matches find without a filter; the 16-bit
depth's high bytes change slowly down a column, which "Up" (one numpy subtraction) turns into
runs of zeros. The filtered rows go into a buffer kept per thread, not allocated every frame.

The bytes are a function of the pixels and of the installed ISA-L build only (deflate has no
randomness), so the same frame gives the same file on any worker of one installation; there is
no zlib fallback, which would give other (equally valid) bytes. Any PNG reader opens the result
(a dataset's images are read back with Pillow in the tests).
"""

from __future__ import annotations

import struct
import threading
import zlib
from pathlib import Path

import numpy as np
from isal import isal_zlib

LEVEL = 2  # ISA-L's level (0-3): 0-2 cost the same here, 2 gives the smallest files of those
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


def encode(image: np.ndarray, level: int = LEVEL, bits: int | None = None) -> bytes:
    """PNG bytes of ``image``: (H, W, 3) uint8 (RGB), (H, W) uint16 (grey, stored big-endian) or
    (H, W) uint8 (grey). Any strides: a flipped view, or 3 channels of an RGBA read-back.
    ``bits=8`` writes a (H, W) uint16 image as 8-bit grey (a mask whose ids all fit in a byte:
    the caller's guarantee, larger values would wrap), with no uint8 copy made first."""
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] == 3 and a.dtype == np.uint8:
        depth, colour, row_filter, rows = 8, 2, NONE, a
    elif a.ndim == 2 and a.dtype == np.uint16 and bits != 8:
        depth, colour, row_filter = 16, 0, UP
        rows = np.ascontiguousarray(a, dtype=">u2").view(np.uint8).reshape(a.shape[0], -1)
    elif a.ndim == 2 and a.dtype in (np.uint8, np.uint16):
        depth, colour, row_filter, rows = 8, 0, NONE, a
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
        np.copyto(body, rows, casting="unsafe")  # a uint16 mask of 8-bit ids: cast here
    data = isal_zlib.compress(filtered, level)
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", data) + _chunk(b"IEND", b"")


def write(path: str | Path, image: np.ndarray, bits: int | None = None) -> None:
    """Write ``image`` (see :func:`encode`) to ``path``."""
    Path(path).write_bytes(encode(image, bits=bits))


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
