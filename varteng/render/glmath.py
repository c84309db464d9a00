"""The few matrix builders the renderer needs, in varteng's convention: numpy ``(4, 4)`` float64
arrays acting on column vectors (``m @ [x, y, z, 1]``), translation in the last column.

pyrr builds its ``matrix44`` in the row-vector layout (translation in the last row), so every
pyrr result is transposed here, and :func:`to_gl` is the one place where a column-vector matrix
becomes the column-major float32 bytes OpenGL reads. Nothing else in ``render/`` touches pyrr.
"""

from __future__ import annotations

import math

import numpy as np
from pyrr import matrix44


def perspective(fovy_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL perspective projection (clip z in [-w, w]); ``fovy_deg`` is the vertical field of view
    in degrees, ``aspect`` width / height, ``near``/``far`` distances in metres (> 0)."""
    if not (near > 0 and far > near and aspect > 0 and 0 < fovy_deg < 180):
        raise ValueError(f"bad perspective: fovy={fovy_deg} aspect={aspect} near={near} far={far}")
    m = matrix44.create_perspective_projection(fovy_deg, aspect, near, far, dtype=np.float64)
    return np.asarray(m, dtype=np.float64).T.copy()


def look_at(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """View matrix: world → eye coordinates, the eye at the origin looking down -Z with ``up``
    towards +Y. ``eye``, ``target``, ``up`` are 3-vectors in metres."""
    eye = np.asarray(eye, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64)
    f = target - eye
    if np.linalg.norm(f) < 1e-12:
        raise ValueError("look_at: eye and target coincide")
    if np.linalg.norm(np.cross(f, up)) < 1e-9 * np.linalg.norm(f) * max(np.linalg.norm(up), 1e-300):
        # looking straight along up: pick another up so the view stays defined
        up = np.array([0.0, 0.0, -1.0]) if abs(f[1]) > abs(f[2]) else np.array([0.0, 1.0, 0.0])
    m = matrix44.create_look_at(eye, target, up, dtype=np.float64)
    return np.asarray(m, dtype=np.float64).T.copy()


def look_at_into(out: np.ndarray, eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """:func:`look_at` with ``up`` = +Y, written into ``out`` (4, 4) float64 without temporaries
    beyond a few scalars: the per-frame camera matrix. ``eye`` and ``target`` (3,) metres; looking
    straight up or down picks -Z (or +Y) as up exactly as :func:`look_at` does."""
    fx, fy, fz = float(target[0] - eye[0]), float(target[1] - eye[1]), float(target[2] - eye[2])
    fl = math.sqrt(fx * fx + fy * fy + fz * fz)
    if fl < 1e-12:
        raise ValueError("look_at: eye and target coincide")
    fx, fy, fz = fx / fl, fy / fl, fz / fl
    ux, uy, uz = 0.0, 1.0, 0.0
    if math.hypot(fx, fz) < 1e-9:  # looking along +-Y: the same fallback as look_at
        ux, uy, uz = (0.0, 0.0, -1.0) if abs(fy) > abs(fz) else (0.0, 1.0, 0.0)
    # s = f x up, normalised; u = s x f
    sx, sy, sz = fy * uz - fz * uy, fz * ux - fx * uz, fx * uy - fy * ux
    sl = math.sqrt(sx * sx + sy * sy + sz * sz)
    sx, sy, sz = sx / sl, sy / sl, sz / sl
    vx, vy, vz = sy * fz - sz * fy, sz * fx - sx * fz, sx * fy - sy * fx
    ex, ey, ez = float(eye[0]), float(eye[1]), float(eye[2])
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = sx, sy, sz, -(sx * ex + sy * ey + sz * ez)
    out[1, 0], out[1, 1], out[1, 2], out[1, 3] = vx, vy, vz, -(vx * ex + vy * ey + vz * ez)
    out[2, 0], out[2, 1], out[2, 2], out[2, 3] = -fx, -fy, -fz, fx * ex + fy * ey + fz * ez
    out[3, 0], out[3, 1], out[3, 2], out[3, 3] = 0.0, 0.0, 0.0, 1.0
    return out


def translation(v) -> np.ndarray:
    """(4, 4) translation by ``v`` (metres)."""
    m = np.eye(4)
    m[:3, 3] = v
    return m


def rotation_y(radians: float) -> np.ndarray:
    """(4, 4) right-handed rotation about +Y (counter-clockwise seen from above)."""
    c, s = math.cos(radians), math.sin(radians)
    m = np.eye(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, s, -s, c
    return m


def inverse(m: np.ndarray) -> np.ndarray:
    """Inverse of a (..., 4, 4) matrix."""
    return np.linalg.inv(m)


def normal_matrix(m: np.ndarray) -> np.ndarray:
    """(3, 3) matrix that carries normals under the (4, 4) ``m``: the inverse transpose of its 3×3."""
    return np.linalg.inv(np.asarray(m, dtype=np.float64)[:3, :3]).T


def transform_points(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Points (..., 3) carried by (4, 4) ``m`` (w = 1)."""
    p = np.asarray(p, dtype=np.float64)
    return p @ m[:3, :3].T + m[:3, 3]


def to_gl(m: np.ndarray) -> bytes:
    """Column-major float32 bytes of a column-vector (..., 4, 4) matrix: what ``uniform mat4`` and a
    texel-per-column matrix texture expect (OpenGL's layout; the one conversion point)."""
    return np.ascontiguousarray(np.swapaxes(np.asarray(m, dtype=np.float32), -1, -2)).tobytes()


def from_gl(values) -> np.ndarray:
    """A (4, 4) column-vector float64 matrix from 16 numbers in OpenGL's column-major order (what
    ``glUniformMatrix4fv`` takes, glm's ``value_ptr``, a three.js ``Matrix4.elements``): the inverse
    of :func:`to_gl`."""
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    if a.size != 16:
        raise ValueError(f"a column-major matrix has 16 numbers, not {a.size}")
    return a.reshape(4, 4).T.copy()


def columns_into(out: np.ndarray, m: np.ndarray) -> None:
    """Write column-vector matrices ``m`` (..., 4, 4) into ``out`` (..., 4, 4) float32 in the GL
    layout (``out[..., c, :]`` is column c), without a temporary: the per-frame matrix upload."""
    np.copyto(out, np.swapaxes(m, -1, -2), casting="same_kind")
