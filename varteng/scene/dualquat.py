"""Dual-quaternion skinning in numpy: the reference the renderer's ``skinning="dual_quaternion"``
shader (``shaders/skinned.vert.glsl`` with ``DUAL_QUATERNION``) is tested against.

Linear blend skinning (:func:`varteng.scene.skin.skin_vertices`) averages the skin matrices of a
vertex's joints, and an average of rotations is not a rotation: a joint twisted by 150° about
its bone pinches the vertices weighted half to each side towards the bone (the "candy wrapper";
their distance from it shrinks by ``cos 75° ≈ 0.26``). Dual-quaternion skinning (Kavan et al.,
"Geometric Skinning with Approximate Dual Quaternion Blending", 2008) writes each rigid skin
matrix as a unit dual quaternion ``q_r + ε q_d`` (rotation ``q_r``, ``q_d = ½ (t, 0) q_r`` for
the translation ``t``), blends those with the weights, flipping each influence's sign to the
hemisphere of the vertex's first influence (``q`` and ``-q`` are one rotation; blending across
them would sweep the long way round), divides by ``|q_r|`` and applies the result, a rigid
motion: the twisted vertices keep their distance from the bone.

Quaternions are x y z w (as glTF). Skin matrices are taken as rigid: the rotation of a matrix
with scaled columns is that of its normalised columns, and the scale itself is not applied.
"""

from __future__ import annotations

import numpy as np

from .skin import MeshPiece


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4) (x, y, z, w; w >= 0) of rotation matrices (..., 3, 3)."""
    m = np.asarray(m, dtype=np.float64)
    tr = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    # the four candidates (4 q_i^2 = ...); take the largest for stability
    cand = np.stack([1 + 2 * m[..., 0, 0] - tr, 1 + 2 * m[..., 1, 1] - tr, 1 + 2 * m[..., 2, 2] - tr, 1 + tr], -1)
    k = np.argmax(cand, axis=-1)
    q = np.empty(m.shape[:-2] + (4,))
    s = np.sqrt(np.maximum(np.take_along_axis(cand, k[..., None], -1)[..., 0], 1e-300)) * 2  # 4 |q_k|
    d = {  # off-diagonal combinations
        "x": m[..., 2, 1] - m[..., 1, 2], "y": m[..., 0, 2] - m[..., 2, 0], "z": m[..., 1, 0] - m[..., 0, 1],
        "xy": m[..., 0, 1] + m[..., 1, 0], "xz": m[..., 0, 2] + m[..., 2, 0], "yz": m[..., 1, 2] + m[..., 2, 1],
    }
    rows = [
        (s / 4, d["xy"] / s, d["xz"] / s, d["x"] / s),
        (d["xy"] / s, s / 4, d["yz"] / s, d["y"] / s),
        (d["xz"] / s, d["yz"] / s, s / 4, d["z"] / s),
        (d["x"] / s, d["y"] / s, d["z"] / s, s / 4),
    ]
    for i, r in enumerate(rows):
        sel = k == i
        if sel.any():
            q[sel] = np.stack([c[sel] if np.ndim(c) else c for c in r], -1)
    q *= np.where(q[..., 3:] < 0, -1.0, 1.0)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def dual_quaternions(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The unit dual quaternions ``(q_r, q_d)`` (..., 4) each of rigid matrices ``m`` (..., 4, 4)
    (column vectors): ``q_r`` the rotation (of the normalised columns), ``q_d = ½ (t, 0) q_r``."""
    m = np.asarray(m, dtype=np.float64)
    lin = m[..., :3, :3] / np.linalg.norm(m[..., :3, :3], axis=-2, keepdims=True)
    r = matrix_to_quat(lin)
    t = m[..., :3, 3]
    v, w = r[..., :3], r[..., 3:]
    d = 0.5 * np.concatenate([w * t + np.cross(t, v), -np.sum(t * v, axis=-1, keepdims=True)], axis=-1)
    return r, d


def skin_vertices_dq(piece: MeshPiece, joint_index: np.ndarray, bind: np.ndarray, world: np.ndarray,
                     normals: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Dual-quaternion skinning of ``piece`` (see the module doc), with the arguments of
    :func:`varteng.scene.skin.skin_vertices`: ``joint_index`` (n,) and ``bind`` (n, 4, 4) from
    :func:`~varteng.scene.skin.skin_binds`, ``world`` (..., n_joints, 4, 4) → vertex positions
    (..., V, 3) metres, and with ``normals`` the rotated unit normals (..., V, 3) too."""
    assert piece.joints is not None and piece.weights is not None
    qr, qd = dual_quaternions(world[..., joint_index, :, :] @ bind)  # (..., n, 4)
    r, d = qr[..., piece.joints, :], qd[..., piece.joints, :]  # (..., V, 4 influences, 4)
    w = piece.weights.astype(np.float64)
    first = np.argmax(w > 0, axis=1)  # each vertex's first influence
    r0 = np.take_along_axis(r, first[:, None, None], -2)
    sign = np.where(np.sum(r * r0, axis=-1) < 0, -1.0, 1.0) * w  # (..., V, 4)
    br, bd = np.einsum("...vk,...vkc->...vc", sign, r), np.einsum("...vk,...vkc->...vc", sign, d)
    n = np.linalg.norm(br, axis=-1, keepdims=True)
    br, bd = br / n, bd / n
    v, s = br[..., :3], br[..., 3:]
    p = piece.positions.astype(np.float64)

    def rotate(x: np.ndarray) -> np.ndarray:
        return x + 2.0 * np.cross(v, np.cross(v, x) + s * x)

    t = 2.0 * (s * bd[..., :3] - bd[..., 3:] * v + np.cross(v, bd[..., :3]))
    out = rotate(p) + t
    if not normals:
        return out
    nr = rotate(piece.normals.astype(np.float64))
    return out, nr / np.linalg.norm(nr, axis=-1, keepdims=True)
