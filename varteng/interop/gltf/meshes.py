"""glTF meshes → :class:`~varteng.scene.skin.MeshData`: triangles, normals, base colour or base
colour texture, and for a skinned mesh JOINTS_0/WEIGHTS_0 with the skin's bind matrices.

Weights that do not sum to 1 are normalised (one warning per file, as three.js does); a vertex
whose weights are all zero is bound to its first listed joint. Primitives other than triangles
are skipped with a warning.
"""

from __future__ import annotations

import io
import os
import warnings

import numpy as np

from ...scene.skin import MeshData, MeshPiece
from .rig import Rig, load_rig

MAX_TEXTURE_PIXELS = 16 * 1024 * 1024


def read_mesh(path: str | os.PathLike[str], mesh: int, skin: int | None = None) -> MeshData:
    """Mesh ``mesh`` of the glTF file at ``path``, skinned by skin ``skin`` (None: rigid)."""
    return mesh_data(load_rig(path), mesh, skin)


def mesh_data(rig: Rig, mesh: int, skin: int | None) -> MeshData:
    g = rig.g
    m = g.item("meshes", mesh, f"/meshes/{mesh}")
    prims = m.get("primitives")
    if not isinstance(prims, list) or not prims:
        raise g.error(f"/meshes/{mesh}/primitives", "a mesh needs a non-empty array of primitives")
    joint_names: list[str] = []
    bind = np.zeros((0, 4, 4))
    if skin is not None:
        joint_names, bind = _skin(rig, skin)
    pieces = []
    for k, p in enumerate(prims):
        piece = _primitive(rig, p, f"/meshes/{mesh}/primitives/{k}", len(joint_names) if skin is not None else None)
        if piece is not None:
            pieces.append(piece)
    return MeshData(pieces, joint_names, bind)


def _skin(rig: Rig, si: int) -> tuple[list[str], np.ndarray]:
    g = rig.g
    sk = g.item("skins", si, f"/skins/{si}")
    js = sk["joints"]
    n = len(js)
    if "inverseBindMatrices" in sk:
        ibm = g.accessor(sk["inverseBindMatrices"], f"/skins/{si}/inverseBindMatrices", ("MAT4",))
        if len(ibm) != n:
            raise g.error(f"/accessors/{sk['inverseBindMatrices']}/count",
                          f"{len(ibm)} inverse bind matrices for {n} joints")
        ibm = ibm.reshape(n, 4, 4).transpose(0, 2, 1)  # column-major in the file
    else:
        ibm = np.tile(np.eye(4), (n, 1, 1))
    # the V-ART joint matrix is the node's world matrix without its own scale (that is a fixed
    # transform below the joint): fold the scale into the bind matrix
    scale = np.array([np.diag(np.r_[rig.nodes[j].s, 1.0]) for j in js])
    return [rig.name_of(j) for j in js], scale @ ibm


def _primitive(rig: Rig, p, ptr: str, n_joints: int | None) -> MeshPiece | None:
    g = rig.g
    if not isinstance(p, dict) or not isinstance(p.get("attributes"), dict):
        raise g.error(ptr, "a primitive needs attributes")
    mode = p.get("mode", 4)
    if mode != 4:
        if "mode" not in rig.warned:
            rig.warned.append("mode")
            warnings.warn(f"{g.file}: {ptr}/mode: only triangle primitives are drawn (mode {mode} skipped)",
                          stacklevel=5)
        return None
    at = p["attributes"]
    if "POSITION" not in at:
        raise g.error(f"{ptr}/attributes", "POSITION is required")
    pos = g.accessor(at["POSITION"], f"{ptr}/attributes/POSITION", ("VEC3",))
    V = len(pos)
    if "indices" in p:
        idx = g.accessor(p["indices"], f"{ptr}/indices", ("SCALAR",), floats=False)[:, 0]
        if len(idx) % 3:
            raise g.error(f"/accessors/{p['indices']}/count", f"{len(idx)} indices is not a whole number of triangles")
        if idx.size and (idx.max() >= V):
            raise g.error(f"/accessors/{p['indices']}", f"index {int(idx.max())} is past the {V} vertices")
    else:
        if V % 3:
            raise g.error(f"/accessors/{at['POSITION']}/count", f"{V} vertices is not a whole number of triangles")
        idx = np.arange(V)
    tris = idx.reshape(-1, 3).astype(np.uint32)

    def attr(name: str, types: tuple[str, ...], floats: bool = True) -> np.ndarray | None:
        if name not in at:
            return None
        a = g.accessor(at[name], f"{ptr}/attributes/{name}", types, floats)
        if len(a) != V:
            raise g.error(f"/accessors/{at[name]}/count", f"{name} has {len(a)} elements for {V} vertices")
        return a

    nrm = attr("NORMAL", ("VEC3",))
    nrm = vertex_normals(pos, tris) if nrm is None else _unit(nrm)
    uv = attr("TEXCOORD_0", ("VEC2",))
    color, image = _material(rig, p, ptr)
    joints = weights = None
    if n_joints is not None:
        joints = attr("JOINTS_0", ("VEC4",), floats=False)
        weights = attr("WEIGHTS_0", ("VEC4",))
        if joints is None or weights is None:
            raise g.error(f"{ptr}/attributes", "a skinned primitive needs JOINTS_0 and WEIGHTS_0")
        if joints.min() < 0 or joints.max() >= n_joints:
            raise g.error(f"/accessors/{at['JOINTS_0']}", f"joint index {int(joints.max())} is past the skin's "
                                                          f"{n_joints} joints")
        joints, weights = _normalise_weights(rig, joints, weights, f"/accessors/{at['WEIGHTS_0']}")
    return MeshPiece(pos.astype(np.float32), nrm.astype(np.float32), tris,
                     None if uv is None else uv.astype(np.float32), color, image,
                     None if joints is None else joints.astype(np.int32),
                     None if weights is None else weights.astype(np.float32))


def _normalise_weights(rig: Rig, joints: np.ndarray, w: np.ndarray, ptr: str):
    g = rig.g
    if (w < 0).any():
        raise g.error(ptr, f"element {int(np.flatnonzero((w < 0).any(1))[0])} has a negative weight")
    s = w.sum(axis=1)
    zero = s <= 1e-12
    off = np.abs(s - 1.0) > 2e-3
    if off.any() and "weights" not in rig.warned:
        rig.warned.append("weights")
        warnings.warn(f"{g.file}: {ptr}: {int(off.sum())} vertices' weights do not sum to 1 (normalised"
                      + (f"; {int(zero.sum())} with no weight bound to their first joint" if zero.any() else "")
                      + ")", stacklevel=6)
    w = w.copy()
    w[zero] = (1.0, 0.0, 0.0, 0.0)
    w /= w.sum(axis=1, keepdims=True)
    return joints, w


def _material(rig: Rig, p, ptr: str):
    g = rig.g
    if "material" not in p:
        return (0.8, 0.8, 0.8, 1.0), None
    mi = p["material"]
    mat = g.item("materials", mi, f"{ptr}/material")
    pbr = mat.get("pbrMetallicRoughness", {})
    if not isinstance(pbr, dict):
        raise g.error(f"/materials/{mi}/pbrMetallicRoughness", "is not an object")
    c = g.numbers(pbr, "baseColorFactor", f"/materials/{mi}/pbrMetallicRoughness", 4, (1.0, 1.0, 1.0, 1.0))
    color = tuple(float(x) for x in np.clip(c, 0.0, 1.0))
    tex = pbr.get("baseColorTexture")
    image = None
    if isinstance(tex, dict) and "index" in tex:
        t = g.item("textures", tex["index"], f"/materials/{mi}/pbrMetallicRoughness/baseColorTexture/index")
        if "source" in t:
            image = _image(rig, t["source"], f"/textures/{tex['index']}/source")
    return color, image


def _image(rig: Rig, ii: int, ref: str) -> np.ndarray:
    from PIL import Image

    g = rig.g
    im = g.item("images", ii, ref)
    ptr = f"/images/{ii}"
    if "bufferView" in im:
        vi = im["bufferView"]
        view = g.item("bufferViews", vi, f"{ptr}/bufferView")
        buf = g.buffer(g.integer(view, "buffer", f"/bufferViews/{vi}"), f"/bufferViews/{vi}/buffer")
        off = g.integer(view, "byteOffset", f"/bufferViews/{vi}", default=0)
        n = g.integer(view, "byteLength", f"/bufferViews/{vi}", lo=1)
        if off + n > len(buf):
            raise g.error(f"/bufferViews/{vi}/byteLength", "is past the end of its buffer")
        data = buf[off: off + n]
    elif isinstance(im.get("uri"), str):
        data = g.resolve_uri(im["uri"], f"{ptr}/uri")
    else:
        raise g.error(ptr, "an image needs a uri or a bufferView")
    try:
        with Image.open(io.BytesIO(data)) as pic:
            if pic.width * pic.height > MAX_TEXTURE_PIXELS:
                raise g.error(ptr, f"{pic.width}x{pic.height} pixels, more than the {MAX_TEXTURE_PIXELS} allowed")
            return np.asarray(pic.convert("RGBA"), dtype=np.uint8).copy()
    except (OSError, ValueError, Image.DecompressionBombError) as e:
        raise g.error(ptr, f"the image cannot be decoded ({e})") from None


def vertex_normals(pos: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (V, 3) of triangles ``tris`` (T, 3) over ``pos`` (V, 3)."""
    p = pos.astype(np.float64)
    a, b, c = p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]]
    fn = np.cross(b - a, c - a)
    n = np.zeros_like(p)
    for k in range(3):
        np.add.at(n, tris[:, k], fn)
    return _unit(n)


def _unit(n: np.ndarray) -> np.ndarray:
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, ln, out=np.tile([0.0, 1.0, 0.0], (len(n), 1)), where=ln > 1e-12)
