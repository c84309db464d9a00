"""The glTF 2.0 container: a ``.glb`` or ``.gltf`` file, its JSON and its buffers, and typed
accessor reads, each checked before anything is allocated.

Every problem is a :class:`~varteng.errors.VartengError` naming the file and the JSON pointer of
what is wrong (``model.glb: /accessors/7/count: ...``). Memory stays bounded by the file: a
buffer that declares more bytes than its data holds, an accessor that reaches past its buffer
view, or a count over :data:`MAX_ELEMENTS` is refused before any array is made. External buffer
and image URIs must name a file inside the glTF file's own folder (no ``..``, no absolute path,
no scheme such as ``http:``); ``data:`` URIs must be base64.

The JSON is read as plain dicts here (to name exact pointers); pygltflib builds and writes files
in :mod:`.exporter`.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import os
import struct
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import numpy as np

from ...errors import VartengError
from ...files import read_bytes_bounded
from ...limits import MAX_GLTF_BYTES, MAX_MESH_VERTICES, MAX_TIME

GLB_MAGIC = 0x46546C67  # "glTF"
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
MAX_ELEMENTS = MAX_MESH_VERTICES  # elements of one accessor

COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_NORM = {np.int8: 127.0, np.uint8: 255.0, np.int16: 32767.0, np.uint16: 65535.0}


class GltfError(VartengError):
    """Bad glTF input; the message starts with the JSON pointer of what is wrong."""


class Gltf:
    """A parsed glTF file: ``json`` (dict), ``path``, and buffers loaded on first use."""

    def __init__(self, path: Path, doc: dict[str, Any], bin_chunk: bytes | None):
        self.path = path
        self.file = os.fspath(path)
        self.json = doc
        self._bin = bin_chunk
        self._buffers: dict[int, bytes] = {}
        self._cache: dict[tuple[Any, str], np.ndarray] = {}

    # -- JSON access ----------------------------------------------------------------------------
    def error(self, pointer: str, msg: str) -> GltfError:
        return GltfError(f"{pointer}: {msg}", self.file)

    def array(self, name: str) -> list[Any]:
        v = self.json.get(name, [])
        if not isinstance(v, list):
            raise self.error(f"/{name}", "is not an array")
        return v

    def item(self, name: str, index: Any, ref: str) -> dict[str, Any]:
        """``json[name][index]``, checked: ``ref`` is the pointer of the reference to it."""
        arr = self.array(name)
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(arr):
            raise self.error(ref, f"index {index!r} is out of range (the file has {len(arr)} {name})")
        it = arr[index]
        if not isinstance(it, dict):
            raise self.error(f"/{name}/{index}", "is not an object")
        return it

    def integer(self, obj: dict, key: str, pointer: str, default: int | None = None, lo: int = 0,
                hi: int | None = None) -> int:
        v = obj.get(key, default)
        if v is None:
            raise self.error(pointer, f"'{key}' is required")
        if isinstance(v, bool) or not isinstance(v, int) or v < lo or (hi is not None and v > hi):
            bound = f" and <= {hi}" if hi is not None else ""
            raise self.error(f"{pointer}/{key}", f"{v!r} is not an integer >= {lo}{bound}")
        return v

    def numbers(self, obj: dict, key: str, pointer: str, n: int, default: tuple[float, ...]) -> np.ndarray:
        v = obj.get(key)
        if v is None:
            return np.array(default, dtype=np.float64)
        if not isinstance(v, list) or len(v) != n or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise self.error(f"{pointer}/{key}", f"must be an array of {n} numbers")
        a = np.array(v, dtype=np.float64)
        if not np.isfinite(a).all():
            raise self.error(f"{pointer}/{key}", "holds a number that is not finite")
        return a

    # -- buffers --------------------------------------------------------------------------------
    def buffer(self, index: int, ref: str) -> bytes:
        if index in self._buffers:
            return self._buffers[index]
        b = self.item("buffers", index, ref)
        ptr = f"/buffers/{index}"
        length = self.integer(b, "byteLength", ptr, lo=1)
        uri = b.get("uri")
        if uri is None:
            if index != 0 or self._bin is None:
                raise self.error(ptr, "has no uri and the file has no binary chunk for it")
            data = self._bin
        else:
            if not isinstance(uri, str):
                raise self.error(f"{ptr}/uri", "is not a string")
            data = self.resolve_uri(uri, f"{ptr}/uri", length)
        if len(data) < length:
            raise self.error(f"{ptr}/byteLength", f"declares {length} bytes but its data has {len(data)}")
        self._buffers[index] = data
        return data

    def resolve_uri(self, uri: str, pointer: str, expected: int | None = None) -> bytes:
        """The bytes of a ``data:`` URI or of a file beside the glTF file (confined to its folder)."""
        if uri.startswith("data:"):
            head, sep, payload = uri.partition(",")
            if not sep or not head.endswith(";base64"):
                raise self.error(pointer, "a data URI must be base64 ('data:...;base64,...')")
            try:
                return base64.b64decode(payload, validate=True)
            except (binascii.Error, ValueError):
                raise self.error(pointer, "the data URI is not valid base64") from None
        name = unquote(uri)
        if ":" in name.split("/")[0] or name.startswith(("/", "\\")) or os.path.isabs(name):
            raise self.error(pointer, f"URI '{uri}' is not a relative path inside the file's folder")
        parts = name.replace("\\", "/").split("/")
        if any(p == ".." for p in parts) or "\0" in name:
            raise self.error(pointer, f"URI '{uri}' leaves the file's folder")
        full = self.path.parent.joinpath(*parts)
        try:
            return read_bytes_bounded(full, MAX_GLTF_BYTES, within=self.path.parent, what="glTF buffer",
                                      shown=uri)
        except VartengError as e:
            raise self.error(pointer, e.message) from None

    # -- accessors ------------------------------------------------------------------------------
    def accessor(self, index: Any, ref: str, types: tuple[str, ...], floats: bool = True) -> np.ndarray:
        """Accessor ``index`` as an array (count, width) (float64 when ``floats``, normalised
        integers mapped to [0, 1] / [-1, 1]; else int64). ``types`` are the accepted types."""
        key = (index, f"{types}{floats}")
        if isinstance(index, int) and not isinstance(index, bool) and key in self._cache:
            return self._cache[key]
        a = self.item("accessors", index, ref)
        ptr = f"/accessors/{index}"
        typ = a.get("type")
        if typ not in types:
            raise self.error(f"{ptr}/type", f"is {typ!r}, expected {' or '.join(types)}")
        ct = self.integer(a, "componentType", ptr)
        if ct not in COMPONENTS:
            raise self.error(f"{ptr}/componentType", f"{ct} is not a glTF component type")
        count = self.integer(a, "count", ptr, lo=1, hi=MAX_ELEMENTS)
        if "sparse" in a:
            raise self.error(f"{ptr}/sparse", "sparse accessors are not supported")
        dt = np.dtype(COMPONENTS[ct]).newbyteorder("<")
        width = WIDTH[typ]
        if "bufferView" not in a:
            out = np.zeros((count, width))
        else:
            out = self._view_data(a, ptr, dt, count, width)
        if floats:
            res = out.astype(np.float64)
            if ct != 5126 and a.get("normalized", False):
                res /= _NORM[COMPONENTS[ct]]
                if dt.kind == "i":
                    np.maximum(res, -1.0, out=res)
            if not np.isfinite(res).all():
                bad = int(np.flatnonzero(~np.isfinite(res).all(axis=1))[0])
                raise self.error(ptr, f"element {bad} is not finite")
        else:
            if ct == 5126:
                raise self.error(f"{ptr}/componentType", "must be an integer type here")
            res = out.astype(np.int64)
        self._cache[key] = res
        return res

    def _view_data(self, a: dict, ptr: str, dt: np.dtype, count: int, width: int) -> np.ndarray:
        vi = a["bufferView"]
        view = self.item("bufferViews", vi, f"{ptr}/bufferView")
        vptr = f"/bufferViews/{vi}"
        buf = self.buffer(self.integer(view, "buffer", vptr), f"{vptr}/buffer")
        blen = self.integer(view, "byteLength", vptr, lo=1)
        boff = self.integer(view, "byteOffset", vptr, default=0)
        if boff + blen > len(buf):
            raise self.error(f"{vptr}/byteLength", f"offset {boff} + length {blen} is past the end of its "
                                                   f"buffer ({len(buf)} bytes)")
        elem = dt.itemsize * width
        stride = elem if "byteStride" not in view else self.integer(view, "byteStride", vptr, lo=4, hi=252)
        if stride < elem:
            raise self.error(f"{vptr}/byteStride", f"{stride} is less than the element size {elem}")
        aoff = self.integer(a, "byteOffset", ptr, default=0)
        if aoff % dt.itemsize:
            raise self.error(f"{ptr}/byteOffset", f"{aoff} is not a multiple of the component size")
        need = aoff + (count - 1) * stride + elem
        if need > blen:
            raise self.error(f"{ptr}/count", f"{count} elements need {need} bytes but buffer view {vi} "
                                             f"has {blen}")
        start = boff + aoff
        if stride == elem:
            flat = np.frombuffer(buf, dtype=dt, count=count * width, offset=start)
            return flat.reshape(count, width)
        raw = np.frombuffer(buf, dtype=np.uint8, count=(count - 1) * stride + elem, offset=start)
        rows = np.lib.stride_tricks.as_strided(raw, shape=(count, elem), strides=(stride, 1))
        return np.ascontiguousarray(rows).view(dt).reshape(count, width)


def parse(path: str | os.PathLike[str]) -> Gltf:
    """Read and check the container of the glTF file at ``path`` (``.glb`` or ``.gltf``)."""
    p = Path(path)
    data = read_bytes_bounded(p, MAX_GLTF_BYTES, what="glTF file")
    file = os.fspath(p)
    if data[:4] == b"glTF":
        doc, binary = _split_glb(data, file)
    else:
        if p.suffix.lower() == ".glb":
            raise GltfError("/: not a binary glTF (the header does not start with 'glTF')", file)
        doc, binary = _json(data, file), None
    asset = doc.get("asset")
    if not isinstance(asset, dict) or not isinstance(asset.get("version"), str):
        raise GltfError("/asset/version: is required", file)
    major = asset["version"].split(".")[0]
    if major != "2":
        raise GltfError(f"/asset/version: glTF {asset['version']} is not supported (only 2.x)", file)
    for ext in doc.get("extensionsRequired", []) or []:
        raise GltfError(f"/extensionsRequired: extension '{ext}' is required by the file and not supported", file)
    return Gltf(p, doc, binary)


def _json(data: bytes, file: str) -> dict[str, Any]:
    try:
        doc = json.loads(data.decode("utf-8"), parse_constant=_no_constant)
    except (UnicodeDecodeError, ValueError) as e:
        raise GltfError(f"/: the JSON is not valid ({e})", file) from None
    if not isinstance(doc, dict):
        raise GltfError("/: the JSON is not an object", file)
    return doc


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def _split_glb(data: bytes, file: str) -> tuple[dict[str, Any], bytes | None]:
    if len(data) < 20:
        raise GltfError("/: a .glb needs a 12-byte header and a JSON chunk", file)
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC or version != 2:
        raise GltfError(f"/: the GLB header says version {version}, only 2 is supported", file)
    if length != len(data):
        raise GltfError(f"/: the GLB header declares {length} bytes but the file has {len(data)}", file)
    off = 12
    doc = None
    binary = None
    k = 0
    while off < len(data):
        if off + 8 > len(data):
            raise GltfError(f"/: chunk {k} header is cut off at byte {off}", file)
        clen, ctype = struct.unpack_from("<II", data, off)
        if clen % 4 or off + 8 + clen > len(data):
            raise GltfError(f"/: chunk {k} declares {clen} bytes at byte {off}, past the end of the file "
                            f"or not a multiple of 4", file)
        body = data[off + 8: off + 8 + clen]
        if k == 0:
            if ctype != CHUNK_JSON:
                raise GltfError("/: the first GLB chunk is not JSON", file)
            doc = _json(body.rstrip(b" \0"), file)
        elif ctype == CHUNK_BIN and binary is None:
            binary = body
        off += 8 + clen
        k += 1
    if doc is None:
        raise GltfError("/: the GLB has no JSON chunk", file)
    return doc, binary


def unit_quaternions(g: Gltf, q: np.ndarray, pointer: str, warned: list[str]) -> np.ndarray:
    """Quaternions (n, 4) normalised; a zero or non-finite one is an error, slightly non-unit
    ones are normalised with one warning per file (three.js normalises them too)."""
    n = np.linalg.norm(q, axis=1)
    bad = ~np.isfinite(n) | (n < 1e-8)
    if bad.any():
        raise g.error(pointer, f"element {int(np.flatnonzero(bad)[0])} is a zero or non-finite quaternion")
    off = np.abs(n - 1.0) > 1e-5
    if off.any() and "quaternion" not in warned:
        warned.append("quaternion")
        worst = float(np.abs(n - 1.0).max())
        import warnings

        warnings.warn(f"{g.file}: {pointer}: non-unit quaternions (|q| off by up to {worst:.3g}) normalised",
                      stacklevel=4)
    return q / n[:, None]


def finite_time(g: Gltf, t: np.ndarray, pointer: str) -> np.ndarray:
    """Sampler input times (n,): finite, >= 0, strictly increasing, at most ``MAX_TIME``."""
    t = t[:, 0]
    if (t < 0).any() or t.max() > MAX_TIME:
        raise g.error(pointer, f"times must lie in 0..{MAX_TIME:g} s")
    if t.size > 1 and not (np.diff(t) > 0).all():
        bad = int(np.flatnonzero(np.diff(t) <= 0)[0]) + 1
        raise g.error(pointer, f"times must increase (element {bad})")
    return t


def finite_number(g: Gltf, v: float, pointer: str) -> float:
    if not math.isfinite(v):
        raise g.error(pointer, "is not finite")
    return v
