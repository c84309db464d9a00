"""Mesh data of a glTF mesh a scene refers to (``<gltfmesh>``, :class:`~varteng.scene.model.GltfMesh`):
triangles with base colour or texture, and for a skinned mesh the skin's joints and bind matrices.

Plain arrays, no GL and no glTF: the reader of another format fills them (:mod:`varteng.formats`
``mesh_reader``), the renderer draws them (``varteng/render/skinned.py``). A skinned vertex goes to
``sum_i w_i * world[joint(i)] @ T(pivot[joint(i)]) @ bind[i] @ v`` (linear blend skinning), where
``world`` are the skeleton's joint matrices (:meth:`Skeleton.forward`), ``pivot`` their pivots
(:attr:`Skeleton.pivot`: the glTF joint node sits at the V-ART joint's pivot) and ``bind[i]`` takes
the bind-pose vertex into the i-th skin joint's node frame (the file's inverse bind matrix, after
the node's own scale). :func:`skin_binds` folds the pivot in once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .model import GltfMesh, Scene
    from .skeleton import Skeleton


@dataclass(eq=False)
class MeshPiece:
    """One primitive: ``positions``/``normals`` (V, 3) float32 (metres, in the bind pose for a
    skinned piece, in the owning node's coordinates for a rigid one), ``indices`` (T, 3) uint32,
    ``uv`` (V, 2) float32 or None, ``color`` RGBA 0–1 (the material's base colour factor),
    ``image`` (H, W, 4) uint8 base colour texture or None, ``joints`` (V, 4) int32 indices into
    :attr:`MeshData.joint_names` and ``weights`` (V, 4) float32 summing to 1 (None: rigid)."""

    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray
    uv: np.ndarray | None = None
    color: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    image: np.ndarray | None = None
    joints: np.ndarray | None = None
    weights: np.ndarray | None = None

    @property
    def n_triangles(self) -> int:
        return int(self.indices.shape[0])


@dataclass(eq=False)
class MeshData:
    """The pieces of one mesh; for a skinned mesh the V-ART joint each skin joint drives
    (``joint_names``) and ``bind`` (n, 4, 4): bind-pose vertex → that joint node's coordinates."""

    pieces: list[MeshPiece] = field(default_factory=list)
    joint_names: list[str] = field(default_factory=list)
    bind: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 4)))

    @property
    def skinned(self) -> bool:
        return bool(self.joint_names)

    @property
    def n_triangles(self) -> int:
        return sum(p.n_triangles for p in self.pieces)


def skin_binds(data: MeshData, skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(joint index (n,), bind (n, 4, 4)) of ``data``'s skin joints in ``skeleton``, the bind
    matrices carrying vertices into the joint matrices' own coordinates (``T(pivot) @ bind``).
    A joint name the skeleton lacks is an :class:`~varteng.errors.UnknownNameError`."""
    idx = np.array([skeleton.joint_index(n) for n in data.joint_names], dtype=np.int64)
    shift = np.tile(np.eye(4), (len(idx), 1, 1))
    shift[:, :3, 3] = skeleton.pivot[idx]
    return idx, shift @ data.bind


def skin_vertices(piece: MeshPiece, joint_index: np.ndarray, bind: np.ndarray, world: np.ndarray) -> np.ndarray:
    """Linear blend skinning in numpy (the reference the shader is tested against).

    ``joint_index`` (n,) skeleton joint of each skin joint and ``bind`` (n, 4, 4) as
    :func:`skin_binds` gives them, ``world`` (..., n_joints, 4, 4) joint matrices → vertex
    positions (..., V, 3)."""
    assert piece.joints is not None and piece.weights is not None
    skin = world[..., joint_index, :, :] @ bind  # (..., n, 4, 4)
    m = np.einsum("vk,...vkab->...vab", piece.weights.astype(np.float64), skin[..., piece.joints, :, :])
    p = piece.positions.astype(np.float64)
    return np.einsum("...vab,vb->...va", m[..., :3, :3], p) + m[..., :3, 3]


def skinned_nodes(scene: Scene) -> list[GltfMesh]:
    """The scene's skinned meshes (``<gltfmesh>`` with a skin) that have geometry."""
    from .model import GltfMesh

    return [n for n in scene.walk() if isinstance(n, GltfMesh) and n.skin is not None and n.data is not None
            and n.data.pieces]
