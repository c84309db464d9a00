"""``varteng dataset preview``: a contact sheet of a dataset's frames with their labels drawn over
them — the part mask tinted (one colour per joint, shaded per body), the bones, and the keypoints
(filled green: visible, hollow red: hidden behind a surface; points outside the image are left
out) — to see at a glance that the labels sit on the pixels."""

from __future__ import annotations

import colorsys
from pathlib import Path

import numpy as np

from ..errors import VartengError
from .shards import read_labels


def _palette(n_ids: int, slots: int) -> np.ndarray:
    """(n_ids, 3) uint8: id 0 black; a hue per joint, a lightness per body."""
    pal = np.zeros((max(n_ids, 1), 3), np.uint8)
    for i in range(1, n_ids):
        body, slot = divmod(i - 1, slots)
        h = (slot * 0.61803398875) % 1.0
        r, g, b = colorsys.hls_to_rgb(h, 0.45 + 0.15 * (body % 3), 0.85)
        pal[i] = (int(r * 255), int(g * 255), int(b * 255))
    return pal


def draw_labels(rgb: np.ndarray, mask: np.ndarray, rec: dict, parents: list[int], alpha: float = 0.45):
    """A PIL image of ``rgb`` (H, W, 3) with ``mask`` (H, W) ids and the keypoints of ``rec``."""
    from PIL import Image, ImageDraw

    slots = len(rec["joints"]) + 1
    pal = _palette(int(mask.max()) + 1, slots)
    tint = pal[mask]
    out = np.where((mask > 0)[..., None], (rgb * (1 - alpha) + tint * alpha).astype(np.uint8), rgb)
    im = Image.fromarray(out)
    d = ImageDraw.Draw(im)
    r = max(2, rgb.shape[0] // 120)
    for kp in rec["keypoints_2d"]:
        for j, p in enumerate(parents):
            if p >= 0 and kp[j][2] > 0 and kp[p][2] > 0:
                d.line([tuple(kp[p][:2]), tuple(kp[j][:2])], fill=(255, 255, 255), width=max(1, r // 2))
        for x, y, v in kp:
            if v == 2:
                d.ellipse([x - r, y - r, x + r, y + r], fill=(40, 230, 60), outline=(0, 0, 0))
            elif v == 1:
                d.ellipse([x - r, y - r, x + r, y + r], outline=(240, 40, 40), width=max(1, r // 2))
    return im


def contact_sheet(out: Path, sheet: Path, count: int = 12, columns: int = 4, width: int = 320) -> Path:
    """Write a sheet of ``count`` frames of the dataset in ``out`` spread over it, ``columns``
    across, each ``width`` pixels wide, to the PNG ``sheet``."""
    import json

    from PIL import Image, ImageDraw

    from . import png

    if not (1 <= count <= 1000 and 1 <= columns <= 100 and 16 <= width <= 4096):
        raise VartengError(f"bad preview layout: count {count} (1..1000), columns {columns} (1..100), "
                           f"width {width} (16..4096)")
    if sheet.suffix.lower() != ".png":
        raise VartengError("the contact sheet is a PNG: give -o NAME.png", sheet)
    recs = read_labels(out)
    meta_path = out / "dataset.json"
    scenes = json.loads(meta_path.read_text(encoding="utf-8"))["scenes"] if meta_path.exists() else None
    pick = np.unique(np.linspace(0, len(recs) - 1, min(count, len(recs))).round().astype(int))
    tiles = []
    for i in pick:
        rec = recs[int(i)]
        folder = out / rec["shard"]
        try:
            rgb = png.read(folder / f"{rec['frame']}.png")
            mask = png.read(folder / f"{rec['frame']}.mask.png")
        except OSError as e:
            raise VartengError(f"cannot read frame {rec['frame']} ({e})", folder) from None
        parents = scenes[rec["scene"]]["parents"] if scenes else [-1] * len(rec["joints"])
        im = draw_labels(rgb, mask, rec, parents)
        h = max(1, round(im.height * width / im.width))
        im = im.resize((width, h), Image.Resampling.LANCZOS)
        ImageDraw.Draw(im).text((4, 2), f"{rec['shard']}/{rec['frame']}", fill=(255, 255, 255))
        tiles.append(im)
    cols = min(columns, len(tiles))
    rows = -(-len(tiles) // cols)
    th = max(t.height for t in tiles)
    canvas = Image.new("RGB", (cols * width + (cols + 1) * 4, rows * th + (rows + 1) * 4), (30, 30, 34))
    for n, t in enumerate(tiles):
        r, c = divmod(n, cols)
        canvas.paste(t, (4 + c * (width + 4), 4 + r * (th + 4)))
    sheet.parent.mkdir(parents=True, exist_ok=True)
    canvas.save(sheet)
    return sheet
