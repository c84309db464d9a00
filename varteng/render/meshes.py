"""Triangle meshes of a body, built once per shape and per level of detail.

Every shape of a scene (V-ART sphere, cylinder, OBJ object; a box per bone for a skeleton without
geometry) is placed by its attachment's fixed matrix and merged into one :class:`BodyMesh` whose
vertices carry the index of the joint that moves them. One body is then one indexed draw, and a
crowd is the same draw instanced (:mod:`varteng.render.renderer`).

Unit shapes are generated once per level of detail and cached; triangles wind counter-clockwise
seen from outside, so back faces can be culled.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..scene.model import Cylinder, GltfMesh, MeshObject, Sphere
from ..scene.shapes import Shape, unit_box, unit_cylinder, unit_sphere
from ..scene.skeleton import Attachment, Skeleton
from ..scene.skin import skinned_nodes


@dataclass(frozen=True)
class Detail:
    """How finely shapes are tessellated at one level of detail.

    ``sphere`` (slices, stacks), ``cylinder`` slices, ``caps`` whether cylinders are closed,
    ``min_sphere`` spheres of a smaller radius (metres) are left out (joint balls vanish at distance).
    """

    sphere: tuple[int, int] = (12, 8)
    cylinder: int = 12
    caps: bool = True
    min_sphere: float = 0.0


#: full detail, a middle set, and the cheap set used for distant bodies: there, open cylinders
#: (their ends are hidden by the joint spheres kept, or a pixel wide) save a fifth of the triangles
LODS = (Detail((12, 8), 12, True, 0.0), Detail((8, 5), 8, True, 0.04), Detail((4, 3), 4, False, 0.07))


@dataclass
class BodyMesh:
    """All geometry of one body at one level of detail, in the joints' own coordinates.

    ``positions``, ``normals``, ``colors`` (V, 3) float32 (colours 0–1), ``joints`` (V,) int32:
    the matrix slot moving each vertex (0..J-1 a joint, J the body's fixed root frame),
    ``indices`` (T, 3) uint32, ``parts`` the description of each shape merged, in order, and
    ``ranges`` the (first, end) vertex of each (a part's vertices are contiguous).
    """

    positions: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    joints: np.ndarray
    indices: np.ndarray
    parts: list[str]
    ranges: list[tuple[int, int]]

    @property
    def n_triangles(self) -> int:
        return int(self.indices.shape[0])

    def interleaved(self) -> np.ndarray:
        """Vertex buffer contents: per vertex 3f position, 3f normal, 3f colour, 1i joint (40 bytes)."""
        v = np.zeros(len(self.positions), dtype=[("p", "f4", 3), ("n", "f4", 3), ("c", "f4", 3), ("j", "i4")])
        v["p"], v["n"], v["c"], v["j"] = self.positions, self.normals, self.colors, self.joints
        return v


DEFAULT_COLOR = (0.78, 0.78, 0.78)


def _part(shape: Shape, scale: np.ndarray, local: np.ndarray):
    """Positions and normals of a unit shape scaled then carried by ``local`` (4, 4)."""
    p = shape.positions * scale
    n = shape.normals / scale
    p = p @ local[:3, :3].T + local[:3, 3]
    n = n @ np.linalg.inv(local[:3, :3])  # inverse transpose, applied to row vectors
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, ln, out=np.zeros_like(n), where=ln > 1e-12)
    return p, n


def _attachment_part(a: Attachment, detail: Detail):
    node = a.node
    if isinstance(node, Sphere):
        if node.radius < detail.min_sphere:
            return None
        r = float(node.radius)
        geo = _part(unit_sphere(*detail.sphere), np.array([r, r, r]), a.local)
        return geo, node.material.rgb, node.description
    if isinstance(node, Cylinder):
        r = float(node.radius)
        sh = unit_cylinder(detail.cylinder, detail.caps)
        return _part(sh, np.array([r, r, float(node.height)]), a.local), node.material.rgb, node.description
    if isinstance(node, MeshObject):
        m = node.mesh
        if m is None or m.n_triangles == 0:
            warnings.warn(f"meshobject '{node.description}' has no triangles; drawing nothing", stacklevel=4)
            return None
        color = node.material.rgb if node.material is not None else (m.color or DEFAULT_COLOR)
        p = m.positions.astype(np.float64) @ a.local[:3, :3].T + a.local[:3, 3]
        n = m.normals.astype(np.float64) @ np.linalg.inv(a.local[:3, :3])
        ln = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.divide(n, ln, out=np.zeros_like(n), where=ln > 1e-12)
        return (p, n, m.indices), color, node.description
    if isinstance(node, GltfMesh) and node.data is not None:
        pieces = [p for p in node.data.pieces if p.n_triangles]
        if not pieces:
            return None
        off = np.cumsum([0] + [len(p.positions) for p in pieces])
        P = np.concatenate([p.positions for p in pieces]).astype(np.float64)
        N = np.concatenate([p.normals for p in pieces]).astype(np.float64)
        T = np.concatenate([p.indices.astype(np.int64) + o for p, o in zip(pieces, off, strict=False)])
        p = P @ a.local[:3, :3].T + a.local[:3, 3]
        n = N @ np.linalg.inv(a.local[:3, :3])
        ln = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.divide(n, ln, out=np.zeros_like(n), where=ln > 1e-12)
        return (p, n, T), pieces[0].color[:3], node.description
    return None


def bone_boxes(sk: Skeleton) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """For a skeleton without geometry: (joint, local (4, 4), scale (3,)) of a box per bone, from a
    joint's pivot to each child's pivot (a small cube for a leaf), in the joint's own coordinates."""
    W0 = sk.forward(sk.zero_pose())  # geometry is modelled at zero rotation
    piv = np.zeros((sk.n_joints, 3))
    for j in range(sk.n_joints):
        d = sk.joint_dofs[j, 0]
        c = sk.centre[d] if d >= 0 else np.zeros(3)
        # the pivot is given in the parent's coordinates, which the joint shares at zero rotation
        piv[j] = W0[j, :3, :3] @ c + W0[j, :3, 3]
    out = []
    span = float(np.ptp(piv, axis=0).max()) if sk.n_joints > 1 else 1.0
    thick = max(span * 0.02, 1e-3)
    inv = np.linalg.inv(W0)
    for j in range(sk.n_joints):
        kids = np.flatnonzero(sk.parent == j)
        ends = [piv[k] for k in kids] or [piv[j] + np.array([0.0, thick * 2, 0.0])]
        for e in ends:
            a, b = piv[j], e
            d = b - a
            length = float(np.linalg.norm(d))
            if length < 1e-9:
                continue
            z = d / length
            x = np.cross([0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0], z)
            x /= np.linalg.norm(x)
            y = np.cross(z, x)
            frame = np.eye(4)
            frame[:3, 0], frame[:3, 1], frame[:3, 2], frame[:3, 3] = x, y, z, (a + b) / 2
            out.append((j, inv[j] @ frame, np.array([thick, thick, length / 2])))
    return out


def build_body(sk: Skeleton, detail: Detail = LODS[0]) -> BodyMesh:
    """Merge every attachment of ``sk`` (or a box per bone when it has none) at ``detail``."""
    P, N, C, J, T, names, ranges = [], [], [], [], [], [], []
    n = 0

    def add(p, nn, tris, color, joint, name):
        nonlocal n
        P.append(p)
        N.append(nn)
        C.append(np.tile(np.asarray(color, dtype=np.float64), (len(p), 1)))
        J.append(np.full(len(p), joint, dtype=np.int32))
        T.append(np.asarray(tris, dtype=np.int64) + n)
        names.append(name)
        ranges.append((n, n + len(p)))
        n += len(p)

    for a in sk.attachments:
        got = _attachment_part(a, detail)
        if got is None:
            continue
        geo, color, name = got
        slot = a.joint if a.joint >= 0 else sk.n_joints
        if len(geo) == 2:
            shape_idx = (unit_sphere(*detail.sphere) if isinstance(a.node, Sphere)
                         else unit_cylinder(detail.cylinder, detail.caps)).indices
            add(geo[0], geo[1], shape_idx, color, slot, name)
        else:
            add(geo[0], geo[1], geo[2], color, slot, name)
    if not sk.attachments and not skinned_nodes(sk.scene):  # a bare skeleton: a box per bone
        box = unit_box()
        for j, local, scale in bone_boxes(sk):
            p, nn = _part(box, scale, local)
            add(p, nn, box.indices, DEFAULT_COLOR, j, sk.joint_names[j])
    if not P:
        z3 = np.zeros((0, 3), np.float32)
        return BodyMesh(z3, z3, z3, np.zeros(0, np.int32), np.zeros((0, 3), np.uint32), [], [])
    return BodyMesh(np.concatenate(P).astype(np.float32), np.concatenate(N).astype(np.float32),
                    np.concatenate(C).astype(np.float32), np.concatenate(J),
                    np.concatenate(T).astype(np.uint32), names, ranges)


def world_points(mesh: BodyMesh, slots: np.ndarray) -> np.ndarray:
    """The mesh's vertices (V, 3) placed by ``slots`` (J + 1, 4, 4): where they are in that pose."""
    M = slots[mesh.joints]
    return np.einsum("vij,vj->vi", M[:, :3, :3], mesh.positions.astype(np.float64)) + M[:, :3, 3]
