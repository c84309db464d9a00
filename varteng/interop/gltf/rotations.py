"""Rotation matrices, Euler angles and quaternions (x y z w, as glTF) in numpy; the quaternion
product, conjugate, matrix and slerp are :mod:`varteng.runtime.root`'s, the quaternion of a
matrix :mod:`varteng.scene.dualquat`'s.

An Euler *order* is a string of three distinct axes, ``"XYZ"``: the rotation is
``R_X(a) @ R_Y(b) @ R_Z(c)`` for column vectors (intrinsic: the first axis is the outermost), the
same product V-ART forms of a joint's DOFs (``R(dof1) @ R(dof2) @ R(dof3)``). The middle angle is
the one that locks: at ``|b| = 90°`` the first and third axes line up.
"""

from __future__ import annotations

import itertools

import numpy as np

from ...runtime.root import quat_conj, quat_mul, quat_to_matrix, slerp
from ...scene.dualquat import matrix_to_quat

__all__ = ["ORDERS", "angle_between", "axis_matrix", "euler_to_matrix", "euler_to_quat", "lock_measure",
           "matrix_to_euler", "matrix_to_quat", "order_axes", "quat_conj", "quat_mul", "quat_to_matrix", "slerp"]

ORDERS = tuple("".join(p) for p in itertools.permutations("XYZ"))  # "XYZ" first: the default
AXES = {"X": 0, "Y": 1, "Z": 2}


def axis_matrix(axis: int, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) by ``angle`` (...) radians about axis 0, 1 or 2 (right hand)."""
    c, s = np.cos(angle), np.sin(angle)
    m = np.zeros(np.shape(angle) + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[..., axis, axis] = 1.0
    m[..., i, i], m[..., i, j], m[..., j, i], m[..., j, j] = c, -s, s, c
    return m


def euler_to_matrix(angles: np.ndarray, order: str) -> np.ndarray:
    """``R_a(angles[..., 0]) @ R_b(angles[..., 1]) @ R_c(angles[..., 2])`` for ``order`` "abc"."""
    a = np.asarray(angles, dtype=np.float64)
    m = axis_matrix(AXES[order[0]], a[..., 0])
    m = m @ axis_matrix(AXES[order[1]], a[..., 1])
    return m @ axis_matrix(AXES[order[2]], a[..., 2])


def order_axes(orders: list[str] | tuple[str, ...]) -> np.ndarray:
    """Axis indices (len(orders), 3) (0 = X, 1 = Y, 2 = Z) of Euler orders ``["XYZ", ...]``."""
    return np.array([[AXES[c] for c in o] for o in orders], dtype=np.int64).reshape(len(orders), 3)


def euler_to_quat(angles: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Unit quaternions (..., 4) of ``R_a(angles[..., 0]) @ R_b(angles[..., 1]) @ R_c(angles[..., 2])``,
    the rotation :func:`euler_to_matrix` gives, for axis indices ``axes`` (..., 3) ("abc", from
    :func:`order_axes`) broadcast against the leading dimensions of ``angles`` (..., 3) radians:
    one call covers joints of different orders.

    With half-angle cosines and sines ``c``, ``s`` and ``p = +1`` for an even order (XYZ, YZX,
    ZXY), -1 for an odd one, the product ``q_a q_b q_c`` is ``w = c_a c_b c_c - p s_a s_b s_c`` and
    on axes a, b, c: ``s_a c_b c_c + p c_a s_b s_c``, ``c_a s_b c_c - p s_a c_b s_c``,
    ``c_a c_b s_c + p s_a s_b c_c``."""
    h = 0.5 * np.asarray(angles, dtype=np.float64)
    s, c = np.sin(h), np.cos(h)
    sa, sb, sc = s[..., 0], s[..., 1], s[..., 2]
    ca, cb, cc = c[..., 0], c[..., 1], c[..., 2]
    ax = np.asarray(axes)
    p = np.where((ax[..., 1] - ax[..., 0]) % 3 == 1, 1.0, -1.0)
    cbcc, sbsc, sbcc, cbsc = cb * cc, sb * sc, sb * cc, cb * sc
    comp = (sa * cbcc + p * ca * sbsc, ca * sbcc - p * sa * cbsc, ca * cbsc + p * sa * sbcc)  # on a, b, c
    a0, a1 = ax[..., 0], ax[..., 1]
    xyz = [np.where(a0 == i, comp[0], np.where(a1 == i, comp[1], comp[2])) for i in range(3)]
    return np.stack(xyz + [ca * cbcc - p * sa * sbsc], axis=-1)


def _parity(order: str) -> float:
    i, j, k = (AXES[c] for c in order)
    return 1.0 if (j - i) % 3 == 1 else -1.0  # XYZ, YZX, ZXY are even


def matrix_to_euler(m: np.ndarray, order: str) -> np.ndarray:
    """Angles (..., 3) of rotation matrices (..., 3, 3) in ``order``, middle angle in [-90°, 90°]."""
    i, j, k = (AXES[c] for c in order)
    s = _parity(order)
    sb = np.clip(s * m[..., i, k], -1.0, 1.0)
    b = np.arcsin(sb)
    a = np.arctan2(-s * m[..., j, k], m[..., k, k])
    c = np.arctan2(-s * m[..., i, j], m[..., i, i])
    lock = np.abs(sb) > 1 - 1e-12
    if lock.any():  # gimbal lock: the third angle is 0, the whole turn goes to the first
        c = np.where(lock, 0.0, c)
        n = m @ np.swapaxes(axis_matrix(j, b), -1, -2)  # = R_i(a)
        i1, i2 = [(1, 2), (2, 0), (0, 1)][i]
        a = np.where(lock, np.arctan2(n[..., i2, i1], n[..., i1, i1]), a)
    return np.stack([a, b, c], -1)


def lock_measure(m: np.ndarray, order: str) -> np.ndarray:
    """``|sin b|`` of the middle angle of rotations ``m`` (..., 3, 3) in ``order``: 1 is gimbal lock."""
    i, k = AXES[order[0]], AXES[order[2]]
    return np.abs(m[..., i, k])


def angle_between(r0: np.ndarray, r1: np.ndarray) -> np.ndarray:
    """Angle (radians, ...) of the rotation taking matrices ``r0`` to ``r1`` (..., 3, 3)."""
    tr = np.einsum("...ij,...ij->...", r0, r1)
    return np.arccos(np.clip((tr - 1.0) / 2.0, -1.0, 1.0))
