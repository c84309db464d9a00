"""A varteng scene and its actions → a binary glTF 2.0 file (``varteng export``,
``varteng.gltf.export``), written with pygltflib.

- **Nodes**: one per V-ART joint, named as the joint, in the skeleton's hierarchy (under one
  extra root node named after the scene when the skeleton has several roots). A joint node's
  world matrix is the joint's world matrix carried to its pivot, ``world[j] @ T(pivot[j])``, so
  its origin is :meth:`Skeleton.joint_positions` and its axes are the joint's. Rest transforms
  are the rest pose's; the inverse bind matrices agree with them.
- **Meshes**: ``parts`` — every rigid part (sphere, cylinder, OBJ or glTF mesh) as a mesh of a
  child node ``<joint>.mesh`` of its joint node (fixed parts under a node ``fixed``);
  ``skinned`` — the scene's skinned meshes with their skins, and the rigid parts merged into one
  skinned mesh whose vertices follow their joint with weight 1. Skinned meshes are written in both
  modes; the default is ``skinned`` when the scene has one, else ``parts``.
- **Animations**: each action played by a :class:`~varteng.runtime.Player` at ``fps`` for one
  cycle (the action's length over its speed, in seconds), every joint node's rotation and, where
  it changes (the root channel, moving centres of rotation), its translation at each tick, with
  LINEAR interpolation. So at every sampled time each joint node's world origin is exactly
  varteng's joint position.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pygltflib as pg

from ...errors import VartengError
from ...scene.model import Cylinder, GltfMesh, MeshObject, Scene, Sphere
from ...scene.shapes import unit_cylinder, unit_sphere
from ...scene.skin import skin_binds
from .rig import _decompose
from .rotations import matrix_to_quat

DEFAULT_FPS = 30.0
MAX_SAMPLES = 1_000_000  # joint nodes × sampled times of one file
SPHERE = (24, 16)
CYLINDER = 24


class _Doc:
    """A pygltflib document and its one binary buffer, filled accessor by accessor."""

    def __init__(self, generator: str):
        self.g = pg.GLTF2(asset=pg.Asset(version="2.0", generator=generator))
        self.g.scenes = [pg.Scene(nodes=[])]
        self.g.scene = 0
        self.blob = bytearray()

    def view(self, data: bytes, target: int | None = None) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        self.g.bufferViews.append(pg.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data),
                                                target=target))
        self.blob += data
        return len(self.g.bufferViews) - 1

    def accessor(self, arr: np.ndarray, typ: str, component: int = pg.FLOAT, target: int | None = None,
                 minmax: bool = False, normalized: bool = False) -> int:
        dt = {pg.FLOAT: "<f4", pg.UNSIGNED_SHORT: "<u2", pg.UNSIGNED_BYTE: "u1", pg.UNSIGNED_INT: "<u4"}[component]
        a = np.ascontiguousarray(np.asarray(arr).astype(dt))
        count = a.shape[0]
        acc = pg.Accessor(bufferView=self.view(a.tobytes(), target), componentType=component, count=count,
                          type=typ, normalized=normalized or None)
        if minmax:
            flat = a.reshape(count, -1)
            acc.min = [float(x) for x in flat.min(0)]
            acc.max = [float(x) for x in flat.max(0)]
        self.g.accessors.append(acc)
        return len(self.g.accessors) - 1

    def node(self, **kw) -> int:
        self.g.nodes.append(pg.Node(**kw))
        return len(self.g.nodes) - 1

    def material(self, rgba: tuple[float, ...], image: np.ndarray | None = None) -> int:
        pbr = pg.PbrMetallicRoughness(baseColorFactor=[float(c) for c in rgba], metallicFactor=0.0,
                                      roughnessFactor=0.8)
        if image is not None:
            pbr.baseColorTexture = pg.TextureInfo(index=self.texture(image))
        self.g.materials.append(pg.Material(pbrMetallicRoughness=pbr, doubleSided=False))
        return len(self.g.materials) - 1

    def texture(self, image: np.ndarray) -> int:
        import io

        from PIL import Image

        buf = io.BytesIO()
        Image.fromarray(image).save(buf, format="PNG")
        self.g.images.append(pg.Image(bufferView=self.view(buf.getvalue()), mimeType="image/png"))
        if not self.g.samplers:
            self.g.samplers = [pg.Sampler(magFilter=9729, minFilter=9987, wrapS=10497, wrapT=10497)]
        self.g.textures.append(pg.Texture(sampler=0, source=len(self.g.images) - 1))
        return len(self.g.textures) - 1

    def primitive(self, pos, nrm, tris, material: int, uv=None, joints=None, weights=None) -> pg.Primitive:
        nrm = np.asarray(nrm, dtype=np.float64)
        ln = np.linalg.norm(nrm, axis=1, keepdims=True)
        nrm = np.where(ln > 1e-12, nrm / np.where(ln > 1e-12, ln, 1.0), [0.0, 1.0, 0.0])
        at = pg.Attributes(POSITION=self.accessor(pos, "VEC3", target=pg.ARRAY_BUFFER, minmax=True),
                           NORMAL=self.accessor(nrm, "VEC3", target=pg.ARRAY_BUFFER))
        if uv is not None:
            at.TEXCOORD_0 = self.accessor(uv, "VEC2", target=pg.ARRAY_BUFFER)
        if joints is not None:
            jt, w = _canonical_weights(np.asarray(joints), np.asarray(weights, dtype=np.float64))
            at.JOINTS_0 = self.accessor(jt, "VEC4", pg.UNSIGNED_SHORT, target=pg.ARRAY_BUFFER)
            at.WEIGHTS_0 = self.accessor(w, "VEC4", target=pg.ARRAY_BUFFER)
        idx = np.asarray(tris).reshape(-1)
        comp = pg.UNSIGNED_SHORT if len(pos) < 65536 else pg.UNSIGNED_INT
        return pg.Primitive(attributes=at, indices=self.accessor(idx, "SCALAR", comp, target=pg.ELEMENT_ARRAY_BUFFER),
                            material=material, mode=pg.TRIANGLES)

    def save(self, path: Path) -> None:
        self.g.buffers = [pg.Buffer(byteLength=len(self.blob))]
        self.g.set_binary_blob(bytes(self.blob))
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
        try:
            self.g.save_binary(str(tmp))
            os.replace(tmp, path)
        except OSError as e:
            tmp.unlink(missing_ok=True)
            raise VartengError(f"cannot write: {e.strerror or e}", path) from None


def _canonical_weights(joints: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each vertex's joints distinct (weights of a repeated joint summed), the largest weight
    first, unused slots joint 0 with weight 0, and the weights summing to 1 in float32."""
    jt = joints.astype(np.int64).copy()
    w = w.copy()
    for a in range(4):
        for b in range(a + 1, 4):
            same = (jt[:, a] == jt[:, b]) & (w[:, b] > 0)
            w[same, a] += w[same, b]
            w[same, b] = 0.0
    order = np.argsort(-w, axis=1, kind="stable")
    w = np.take_along_axis(w, order, 1)
    jt = np.take_along_axis(jt, order, 1)
    jt[w <= 0] = 0
    w /= w.sum(axis=1, keepdims=True)
    w32 = w.astype(np.float32)
    w32[:, 0] += np.float32(1.0) - w32.sum(axis=1, dtype=np.float32)
    return jt, w32


def _trs(m: np.ndarray, what: str) -> tuple[list[float], list[float], list[float]]:
    t, r, s = _decompose(m)
    if t is None:
        raise VartengError(f"{what}: its transform shears or mirrors, which a glTF node cannot hold")
    return [float(x) for x in t], [float(x) for x in r], [float(x) for x in s]


def _pivot_frames(sk, world: np.ndarray) -> np.ndarray:
    """World matrices (..., J, 4, 4) of the joint nodes: ``world[j] @ T(pivot[j])``."""
    g = np.array(world, dtype=np.float64, copy=True)
    g[..., :3, 3] = sk.joint_positions(world)
    return g


def _locals(sk, g: np.ndarray) -> np.ndarray:
    """Node-local matrices (..., J, 4, 4) from joint-node world matrices ``g``."""
    out = np.empty_like(g)
    roots = sk.parent < 0
    out[..., roots, :, :] = g[..., roots, :, :]
    kids = np.flatnonzero(~roots)
    if kids.size:
        out[..., kids, :, :] = np.linalg.inv(g[..., sk.parent[kids], :, :]) @ g[..., kids, :, :]
    return out


def _attachment_geometry(a) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, tuple, Any, Any]]:
    """Pieces (positions, normals, triangles, rgba, uv, image) of attachment ``a`` in its joint's
    coordinates (its fixed ``local`` applied)."""
    n = a.node
    out = []
    if isinstance(n, Sphere):
        sh, scale, rgb = unit_sphere(*SPHERE), np.full(3, float(n.radius)), n.material.rgb
        out.append((sh.positions * scale, sh.normals, sh.indices, (*rgb, 1.0), None, None))
    elif isinstance(n, Cylinder):
        sh = unit_cylinder(CYLINDER, True)
        scale = np.array([n.radius, n.radius, n.height], dtype=np.float64)
        out.append((sh.positions * scale, sh.normals / scale, sh.indices, (*n.material.rgb, 1.0), None, None))
    elif isinstance(n, MeshObject) and n.mesh is not None and n.mesh.n_triangles:
        m = n.mesh
        rgb = n.material.rgb if n.material is not None else (m.color or (0.78, 0.78, 0.78))
        out.append((m.positions.astype(np.float64), m.normals.astype(np.float64), m.indices, (*rgb, 1.0), None, None))
    elif isinstance(n, GltfMesh) and n.data is not None:
        for p in n.data.pieces:
            out.append((p.positions.astype(np.float64), p.normals.astype(np.float64), p.indices, p.color,
                        p.uv if p.image is not None else None, p.image))
    L = a.local
    inv = np.linalg.inv(L[:3, :3]).T
    return [(P @ L[:3, :3].T + L[:3, 3], N @ inv.T, T, c, uv, im) for P, N, T, c, uv, im in out]


def _merge(pieces: list) -> list:
    """Pieces of one joint with the same colour and no texture merged into one (fewer primitives)."""
    groups: dict[tuple, list] = {}
    out = []
    for pc in pieces:
        if pc[5] is not None:
            out.append(pc)
        else:
            groups.setdefault(tuple(round(float(c), 6) for c in pc[3]), []).append(pc)
    for rgba, grp in groups.items():
        offs = np.cumsum([0] + [len(g[0]) for g in grp])
        out.append((np.concatenate([g[0] for g in grp]), np.concatenate([g[1] for g in grp]),
                    np.concatenate([np.asarray(g[2], dtype=np.int64) + o for g, o in zip(grp, offs, strict=False)]),
                    rgba, None, None))
    return out


def _skinned_meshes(scene: Scene) -> list[GltfMesh]:
    return [n for n in scene.walk() if isinstance(n, GltfMesh) and n.skin is not None and n.data is not None]


class _Exporter:
    def __init__(self, scene: Scene, fps: float, mode: str):
        self.scene = scene
        self.sk = scene.skeleton
        self.fps = fps
        self.mode = mode
        from ... import __version__

        self.doc = _Doc(f"varteng {__version__}")
        self.materials: dict[tuple, int] = {}

    def material(self, rgba, image=None) -> int:
        if image is not None:
            return self.doc.material(rgba, image)
        key = tuple(round(float(c), 6) for c in rgba)
        if key not in self.materials:
            self.materials[key] = self.doc.material(key)
        return self.materials[key]

    def build(self, actions: Sequence[Any]) -> None:
        sk = self.sk
        doc = self.doc
        rest_world = sk.forward(sk.rest_pose()) if sk.n_joints else np.zeros((0, 4, 4))
        self.rest_g = _pivot_frames(sk, rest_world) if sk.n_joints else rest_world
        local = _locals(sk, self.rest_g) if sk.n_joints else rest_world
        self.joint_nodes = []
        for j in range(sk.n_joints):
            t, r, s = _trs(local[j], f"joint '{sk.joint_names[j]}'")
            self.joint_nodes.append(doc.node(name=sk.joint_names[j], translation=t, rotation=r,
                                             scale=None if np.allclose(s, 1.0) else s, children=[]))
        for j in range(sk.n_joints):
            p = int(sk.parent[j])
            if p >= 0:
                doc.g.nodes[self.joint_nodes[p]].children.append(self.joint_nodes[j])
        tops = [self.joint_nodes[j] for j in np.flatnonzero(sk.parent < 0)]
        if len(tops) > 1:
            holder = doc.node(name=self.scene.description or "scene", children=tops)
            doc.g.scenes[0].nodes.append(holder)
        else:
            doc.g.scenes[0].nodes.extend(tops)
        self._meshes(rest_world)
        for a in actions:
            self._animation(a)

    # -- meshes ---------------------------------------------------------------------------------
    def _meshes(self, rest_world: np.ndarray) -> None:
        sk, doc = self.sk, self.doc
        by_joint: dict[int, list] = {}
        for a in sk.attachments:
            for piece in _attachment_geometry(a):
                by_joint.setdefault(int(a.joint), []).append(piece)
        by_joint = {j: _merge(pieces) for j, pieces in by_joint.items()}
        skin_rigid = self.mode == "skinned" and any(j >= 0 for j in by_joint)
        if skin_rigid:
            self._rigid_skin({j: v for j, v in by_joint.items() if j >= 0}, rest_world)
        for j, pieces in by_joint.items():
            if j >= 0 and skin_rigid:
                continue
            prims = []
            for P, N, T, c, uv, im in pieces:
                if j >= 0:
                    P = P - sk.pivot[j]  # the joint node sits at the pivot
                prims.append(doc.primitive(P, N, T, self.material(c, im), uv))
            doc.g.meshes.append(pg.Mesh(name=f"{sk.joint_names[j] if j >= 0 else 'fixed'}.mesh", primitives=prims))
            node = doc.node(name=f"{sk.joint_names[j]}.mesh" if j >= 0 else "fixed", mesh=len(doc.g.meshes) - 1)
            if j >= 0:
                doc.g.nodes[self.joint_nodes[j]].children.append(node)
            else:
                doc.g.scenes[0].nodes.append(node)
        for gm in _skinned_meshes(self.scene):
            self._skinned(gm)

    def _add_skin(self, joints: list[int], ibm: np.ndarray, name: str, prims: list) -> None:
        doc = self.doc
        ib = doc.accessor(ibm.transpose(0, 2, 1).reshape(-1, 16), "MAT4")
        doc.g.skins.append(pg.Skin(name=name, joints=[self.joint_nodes[j] for j in joints], inverseBindMatrices=ib))
        doc.g.meshes.append(pg.Mesh(name=name, primitives=prims))
        node = doc.node(name=name, mesh=len(doc.g.meshes) - 1, skin=len(doc.g.skins) - 1)
        doc.g.scenes[0].nodes.append(node)

    def _rigid_skin(self, by_joint: dict[int, list], rest_world: np.ndarray) -> None:
        joints = sorted(by_joint)
        prims = []
        for k, j in enumerate(joints):
            W = rest_world[j]
            for P, N, T, c, uv, im in by_joint[j]:
                Pw = P @ W[:3, :3].T + W[:3, 3]
                Nw = N @ W[:3, :3].T
                jt = np.zeros((len(P), 4), dtype=np.int64)
                jt[:, 0] = k
                wt = np.zeros((len(P), 4))
                wt[:, 0] = 1.0
                prims.append(self.doc.primitive(Pw, Nw, T, self.material(c, im), uv, jt, wt))
        ibm = np.linalg.inv(self.rest_g[joints])
        self._add_skin(joints, ibm, "body", prims)

    def _skinned(self, gm: GltfMesh) -> None:
        sk = self.sk
        data = gm.data
        assert data is not None
        try:
            idx, bind = skin_binds(data, sk)
        except VartengError as e:
            raise VartengError(f"skinned mesh '{gm.description}': {e.message}") from None
        joints = [int(j) for j in idx]
        # glTF: joint node world @ ibm; varteng: world[j] @ bind with the joint node = world[j] @ T(pivot)
        shift = np.tile(np.eye(4), (len(joints), 1, 1))
        shift[:, :3, 3] = -sk.pivot[joints]
        ibm = shift @ bind
        prims = [self.doc.primitive(p.positions, p.normals, p.indices, self.material(p.color, p.image),
                                    p.uv if p.image is not None else None, p.joints, p.weights)
                 for p in data.pieces]
        self._add_skin(joints, ibm, gm.description or "skin", prims)

    # -- animations -----------------------------------------------------------------------------
    def _animation(self, action) -> None:
        from ...runtime import Player

        sk, doc = self.sk, self.doc
        length = float(action.length) / float(action.speed)
        n = int(math.floor(length * self.fps + 1e-9)) + 1
        if n * max(sk.n_joints, 1) > MAX_SAMPLES:
            raise VartengError(f"action '{action.name}': {n} samples of {sk.n_joints} joints is more than "
                               f"{MAX_SAMPLES}; lower --fps")
        player = Player(self.scene, rate=self.fps)
        player.play(action)
        world = np.empty((n, sk.n_joints, 4, 4))
        for k in range(n):
            if k:
                player.step(1)
            world[k] = player.world
        player.close()
        times = np.arange(n) / self.fps
        g = _pivot_frames(sk, world)
        local = _locals(sk, g)
        lin = local[..., :3, :3]
        rot = lin / np.linalg.norm(lin, axis=-2, keepdims=True)
        q = matrix_to_quat(rot)  # (n, J, 4)
        dots = np.sum(q[1:] * q[:-1], axis=-1)
        sign = np.cumprod(np.concatenate([np.ones((1, sk.n_joints)), np.where(dots < 0, -1.0, 1.0)]), axis=0)
        q *= sign[..., None]
        tr = local[..., :3, 3]
        an = pg.Animation(name=action.name, samplers=[], channels=[])
        t_acc = doc.accessor(times[:, None], "SCALAR", minmax=True)
        for j in range(sk.n_joints):
            chans = [("rotation", q[:, j], "VEC4")]
            if np.abs(tr[:, j] - tr[:1, j]).max() > 1e-9:
                chans.append(("translation", tr[:, j], "VEC3"))
            for path, vals, typ in chans:
                an.samplers.append(pg.AnimationSampler(input=t_acc, output=doc.accessor(vals, typ),
                                                       interpolation="LINEAR"))
                an.channels.append(pg.AnimationChannel(sampler=len(an.samplers) - 1,
                                                       target=pg.AnimationChannelTarget(node=self.joint_nodes[j],
                                                                                        path=path)))
        if an.channels:
            doc.g.animations.append(an)


def export(scene: Scene, actions: Iterable[Any] | Any = (), path: str | os.PathLike[str] = "out.glb", *,
           fps: float = DEFAULT_FPS, mode: str | None = None) -> dict[str, float]:
    """Write ``scene`` and ``actions`` (keyframe or joint-mover actions, or one) to the binary
    glTF file ``path``. ``fps`` (Hz) samples the animations; ``mode`` is ``"skinned"`` or
    ``"parts"`` (default: skinned when the scene has a skinned mesh). Returns a summary:
    ``nodes``, ``animations``, ``bytes`` and ``seconds`` spent."""
    t0 = time.perf_counter()
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 1.0 <= fps <= 1000.0):
        raise VartengError(f"fps must be between 1 and 1000, not {fps!r}")
    if mode is None:
        mode = "skinned" if _skinned_meshes(scene) else "parts"
    if mode not in ("skinned", "parts"):
        raise VartengError(f"mode must be 'skinned' or 'parts', not {mode!r}")
    acts = [actions] if hasattr(actions, "compile") else list(actions)
    ex = _Exporter(scene, float(fps), mode)
    ex.build(acts)
    p = Path(path)
    ex.doc.save(p)
    return {"nodes": len(ex.doc.g.nodes), "animations": len(ex.doc.g.animations), "bytes": p.stat().st_size,
            "seconds": time.perf_counter() - t0}
