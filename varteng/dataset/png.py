"""A small PNG encoder for label images: 8-bit RGB and 16-bit grey, every row with the "Up"
filter (one numpy subtraction) and zlib at a low level.

Pillow's encoder tries every filter on every row, which costs several times more than the frame
takes to render; the labels compress well with "Up" alone. The bytes are a function of the pixels
only (zlib is deterministic), so the same frame gives the same file on any worker. Any PNG
reader opens the result (a dataset's images are read back with Pillow in the tests).
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

LEVEL = 1  # zlib level: 1 is several times faster than 6 and within ~15 % of its size here


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode(image: np.ndarray, level: int = LEVEL) -> bytes:
    """PNG bytes of ``image``: (H, W, 3) uint8 (RGB) or (H, W) uint16 (grey, stored big-endian)."""
    a = np.asarray(image)
    if a.ndim == 3 and a.shape[2] == 3 and a.dtype == np.uint8:
        depth, colour = 8, 2
        rows = a.reshape(a.shape[0], -1)
    elif a.ndim == 2 and a.dtype == np.uint16:
        depth, colour = 16, 0
        rows = a.astype(">u2").view(np.uint8).reshape(a.shape[0], -1)
    else:
        raise ValueError(f"cannot encode an image of shape {a.shape} and type {a.dtype}")
    h, w = a.shape[:2]
    filtered = np.empty((h, rows.shape[1] + 1), np.uint8)
    filtered[:, 0] = 2  # Up: each byte minus the byte above it (the first row: minus 0)
    filtered[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:], dtype=np.uint8)
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(filtered.tobytes(), level))
            + _chunk(b"IEND", b""))


def write(path: str | Path, image: np.ndarray) -> None:
    """Write ``image`` (see :func:`encode`) to ``path``."""
    Path(path).write_bytes(encode(image))


def read(path: str | Path) -> np.ndarray:
    """An image of a dataset as numpy: (H, W, 3) uint8 or (H, W) uint16."""
    from PIL import Image

    with Image.open(path) as im:
        if im.mode in ("I;16", "I;16B", "I"):
            return np.asarray(im, dtype=np.uint16) if im.mode != "I" else np.asarray(im).astype(np.uint16)
        return np.asarray(im.convert("RGB"))
