"""Wavefront OBJ/MTL reading: one file holds several objects (``o`` lines), each used by its own
``meshobject`` node. Faces are triangulated as fans, vertices are split per (position, normal)
pair, missing normals are computed (area-weighted), and colours come from the ``.mtl`` ``Kd``.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ..files import confine, read_text_bounded
from ..limits import MAX_COORD, MAX_MESH_VERTICES, MAX_MTL_BYTES, MAX_OBJ_BYTES


@dataclass(eq=False)
class Mesh:
    """Triangle geometry ready for the GPU: ``positions`` (V, 3) and ``normals`` (V, 3) float32,
    ``indices`` (T, 3) uint32, ``color`` rgb in 0–1 (the first material's ``Kd``) or None."""

    name: str
    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray
    color: tuple[float, float, float] | None = None

    @property
    def n_triangles(self) -> int:
        return int(self.indices.shape[0])


def read_mtl(path: Path, within: Path | None = None, shown: str | None = None) -> dict[str, tuple[float, float, float]]:
    """Material name → diffuse colour (0–1) from an ``.mtl`` file; a missing file gives {} (with a
    warning). ``within``: the folder the file must lie in (:func:`varteng.files.confine`); a file
    outside it, a device, a FIFO or a file over ``MAX_MTL_BYTES`` is a :class:`FileFormatError`."""
    out: dict[str, tuple[float, float, float]] = {}
    if within is not None:
        confine(path, within, "material file", shown, "allow_outside=True / --allow-outside")
    if not path.exists():
        warnings.warn(f"{path}: material library not found; using default colours", stacklevel=3)
        return out
    text = read_text_bounded(path, MAX_MTL_BYTES, what="material file")
    name = None
    for ln, raw in enumerate(text.splitlines(), 1):
        parts = raw.split()
        if not parts:
            continue
        if parts[0] == "newmtl" and len(parts) > 1:
            name = " ".join(parts[1:])
        elif parts[0] == "Kd" and name is not None:
            try:
                r, g, b = (float(x) for x in parts[1:4])  # ValueError unless three numbers
                if not all(math.isfinite(c) and abs(c) <= MAX_COORD for c in (r, g, b)):
                    raise ValueError
                out[name] = (r, g, b)
            except ValueError:
                raise FileFormatError(f"bad Kd colour '{raw.strip()}'", path, ln) from None
    return out


def _face_index(tok: str, n: int, path: Path, ln: int) -> int:
    i = int(tok)
    i = i - 1 if i > 0 else n + i
    return i


_cache: dict[tuple[str, float, str | None], dict[str, Mesh]] = {}


def _mtllib(path: Path, folder: Path | None, lib: str, ln: int) -> dict[str, tuple[float, float, float]]:
    """The materials of the ``mtllib lib`` on line ``ln`` of the OBJ file ``path``."""
    try:
        return read_mtl(path.parent / lib, folder, lib)
    except FileFormatError as e:
        raise FileFormatError(f"mtllib: {e}", path, ln) from None


def _xyz(parts: list[str]) -> list[float]:
    """x, y, z of a ``v`` or ``vn`` line (ValueError if there are not three numbers)."""
    xyz = [float(x) for x in parts[1:4]]
    if len(xyz) != 3:
        raise ValueError
    return xyz


def _face(tokens: list[str], nv: int, nn: int, path: Path, ln: int) -> list[tuple]:
    """The triangles (a fan) of one ``f`` line of ``tokens``, ``nv`` vertices and ``nn`` normals
    read so far: ((vertex, normal or -1), ...) corners."""
    corners = []
    for tok in tokens:
        fields = tok.split("/")
        vi = _face_index(fields[0], nv, path, ln)
        ni = _face_index(fields[2], nn, path, ln) if len(fields) > 2 and fields[2] else -1
        if not 0 <= vi < nv:
            raise FileFormatError(f"face uses vertex {fields[0]} but only {nv} are defined", path, ln)
        if ni != -1 and not 0 <= ni < nn:
            raise FileFormatError(f"face uses normal {fields[2]} but only {nn} are defined", path, ln)
        corners.append((vi, ni))
    if len(corners) < 3:
        raise FileFormatError("face with fewer than 3 vertices", path, ln)
    return [(corners[0], corners[k], corners[k + 1]) for k in range(1, len(corners) - 1)]


def read_obj(path: str | os.PathLike[str], within: str | os.PathLike[str] | None = None) -> dict[str, Mesh]:
    """All objects of the OBJ file at ``path``, by their ``o`` name (faces before any ``o`` line
    belong to an object named after the file). Cached by path and modification time.

    The file is read with :func:`varteng.files.read_text_bounded` (a regular file of at most
    ``MAX_OBJ_BYTES``); ``within``: the folder it and its ``mtllib`` files must lie in. Faces that
    index missing vertices, and coordinates that are not finite or beyond ``MAX_COORD``, are
    refused (:class:`FileFormatError` with the line).
    """
    path = Path(path)
    try:
        st = path.stat()
    except OSError:
        st = None  # read_text_bounded says what is wrong
    key = (os.path.realpath(path), st.st_mtime if st else 0.0, None if within is None else os.fspath(within))
    if st is not None and key in _cache:
        return _cache[key]
    text = read_text_bounded(path, MAX_OBJ_BYTES, what="OBJ file")
    folder = Path(within) if within is not None else None

    v: list[list[float]] = []
    vn: list[list[float]] = []
    materials: dict[str, tuple[float, float, float]] = {}
    objects: dict[str, dict] = {}
    cur: dict | None = None
    cur_mtl: str | None = None

    def start(name: str) -> dict:
        return objects.setdefault(name, {"faces": [], "mtl": None})

    for ln, raw in enumerate(text.splitlines(), 1):
        parts = raw.split("#", 1)[0].split()
        if not parts:
            continue
        tag = parts[0]
        try:
            if tag in ("v", "vn"):
                (v if tag == "v" else vn).append(_xyz(parts))
            elif tag in ("o", "g") and len(parts) > 1:
                # a group inside an object stays in it; a new object starts its own
                cur = start(" ".join(parts[1:])) if tag == "o" or cur is None else cur
            elif tag == "mtllib" and len(parts) > 1:
                materials.update(_mtllib(path, folder, " ".join(parts[1:]), ln))
            elif tag == "usemtl" and len(parts) > 1:
                cur_mtl = " ".join(parts[1:])
            elif tag == "f":
                if cur is None:
                    cur = start(path.stem)
                if cur["mtl"] is None:  # an object's colour: the material in use at its first face
                    cur["mtl"] = cur_mtl
                cur["faces"].extend(_face(parts[1:], len(v), len(vn), path, ln))
        except ValueError:
            raise FileFormatError(f"cannot read '{raw.strip()}'", path, ln) from None

    P = np.asarray(v, dtype=np.float64).reshape(-1, 3)
    N = np.asarray(vn, dtype=np.float64).reshape(-1, 3)
    _check_coords(P, "v", text, path)
    _check_coords(N, "vn", text, path)
    out: dict[str, Mesh] = {}
    for name, ob in objects.items():
        out[name] = _build(name, ob["faces"], P, N, materials.get(ob["mtl"]) if ob["mtl"] else None, path)
    _cache[key] = out
    return out


def _check_coords(A: np.ndarray, tag: str, text: str, path: Path) -> None:
    """Refuse a non-finite coordinate or one beyond ``MAX_COORD``, naming its line."""
    if len(A) > MAX_MESH_VERTICES:
        raise FileFormatError(f"{len(A)} '{tag}' lines, more than the {MAX_MESH_VERTICES} allowed", path)
    bad = np.flatnonzero(~(np.abs(A) <= MAX_COORD).all(axis=1))
    if not bad.size:
        return
    k = int(bad[0])
    for ln, raw in enumerate(text.splitlines(), 1):
        parts = raw.split("#", 1)[0].split()
        if parts and parts[0] == tag:
            if k == 0:
                raise FileFormatError(f"'{raw.strip()[:80]}': coordinates must be finite and within "
                                      f"{MAX_COORD:g} (varteng.limits.MAX_COORD)", path, ln)
            k -= 1


def _build(name, faces, P, N, color, path) -> Mesh:
    if not faces:
        return Mesh(name, np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32),
                    np.zeros((0, 3), np.uint32), color)
    corners = np.asarray(faces, dtype=np.int64).reshape(-1, 2)  # (3T, 2): position, normal index
    missing = corners[:, 1] < 0
    if missing.any():
        # compute smooth normals on positions: area-weighted sum of face normals
        tri = corners[:, 0].reshape(-1, 3)
        a, b, c = P[tri[:, 0]], P[tri[:, 1]], P[tri[:, 2]]
        fn = np.cross(b - a, c - a)
        acc = np.zeros_like(P)
        for k in range(3):
            np.add.at(acc, tri[:, k], fn)
        ln = np.linalg.norm(acc, axis=1, keepdims=True)
        acc = np.divide(acc, ln, out=np.tile([0.0, 1.0, 0.0], (len(P), 1)), where=ln > 1e-12)
        base = len(N)
        N = np.concatenate([N, acc])
        corners[missing, 1] = corners[missing, 0] + base
        n_bad = int(missing.reshape(-1, 3).any(axis=1).sum())
        warnings.warn(f"{path}: object '{name}' has {n_bad} triangle(s) without normals; "
                      "computed smooth normals for them", stacklevel=4)
    uniq, inv = np.unique(corners, axis=0, return_inverse=True)
    pos = P[uniq[:, 0]].astype(np.float32)
    nor = N[uniq[:, 1]]
    nl = np.linalg.norm(nor, axis=1, keepdims=True)
    nor = np.divide(nor, nl, out=np.tile([0.0, 1.0, 0.0], (len(nor), 1)), where=nl > 1e-12).astype(np.float32)
    idx = inv.reshape(-1, 3).astype(np.uint32)
    return Mesh(name, pos, nor, idx, color)
