"""The root transform: a body's placement in the world and an action's root channel.

A body stands where its *root transform* puts it: ``world = root @ fk_world``, with ``fk_world``
the skeleton's forward kinematics (:meth:`~varteng.scene.Skeleton.forward`) and ``root`` a rigid
4×4 matrix, ``placement @ R(t)`` (DESIGN.md "Root transform"). An action may carry a root channel
(:attr:`KeyframeAction.root <varteng.runtime.keyframe.KeyframeAction.root>`): keys
:class:`RootKey` with a time (s), a position (metres) and a rotation (a unit quaternion, ``x y z
w`` as glTF writes it). It is sampled like a DOF channel — position linearly between keys,
rotation along the shortest arc (slerp) — and held before the first key and after the last.

This module holds the maths over arrays (every function takes leading batch dimensions):

- quaternions ``(..., 4)`` in ``x y z w`` order: :func:`quat_mul`, :func:`quat_conj`,
  :func:`quat_rotate`, :func:`quat_to_matrix`, :func:`slerp`, the keyframe file's angles
  (:func:`quat_from_euler`, :func:`euler_from_quat`: degrees, ``Ry(yaw) @ Rx(pitch) @ Rz(roll)``),
  the heading about +Y (:func:`quat_yaw`, :func:`yaw_quat`);
- :class:`RootTrack`: a compiled root channel, :meth:`RootTrack.sample` for many times at once.

Conventions as everywhere in varteng: metres, Y up, a body faces +Z, matrices act on column
vectors. A rotation is the quaternion ``q`` with ``v' = q v q*``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import VartengError

IDENTITY = (0.0, 0.0, 0.0, 1.0)

#: the largest magnitude of a root angle in a file or an argument (degrees): a key is a rotation,
#: so 720° would silently mean 0°; a larger value is an error, not a wrapped angle
MAX_ANGLE_DEG = 360.0
#: the largest magnitude of a root position coordinate (metres)
MAX_POSITION = 1.0e6


def _finite_tuple(value, n: int, name: str) -> tuple[float, ...]:
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise VartengError(f"{name} must be {n} numbers, not {value!r}") from None
    if a.shape != (n,):
        raise VartengError(f"{name} must be {n} numbers, not shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise VartengError(f"{name} {tuple(a.tolist())} has a value that is not a finite number")
    return tuple(float(x) for x in a)


@dataclass(frozen=True)
class RootKey:
    """One key of an action's root channel: ``time`` (s, >= 0), ``position`` (x, y, z metres,
    relative to the body's placement) and ``rotation`` (a unit quaternion x, y, z, w; normalised
    here, so any non-zero quaternion is accepted). Invalid values raise :class:`VartengError`
    naming the argument; ``line`` (not compared) is the file line a reader found the key on."""

    time: float
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: tuple[float, float, float, float] = IDENTITY
    line: int | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        t = float(self.time)
        if not math.isfinite(t) or t < 0:
            raise VartengError(f"root key time {self.time!r} must be a finite number of seconds >= 0")
        p = _finite_tuple(self.position, 3, "root key position")
        if max(abs(x) for x in p) > MAX_POSITION:
            raise VartengError(f"root key position {p} is more than {MAX_POSITION:g} m from the placement")
        q = np.asarray(_finite_tuple(self.rotation, 4, "root key rotation"))
        n = float(np.linalg.norm(q))
        if not n > 1e-12:
            raise VartengError(f"root key rotation {tuple(q.tolist())} is not a rotation (its norm is 0)")
        if abs(n - 1.0) > 1e-15:
            q = q / n
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "rotation", tuple(float(x) for x in q))

    @property
    def euler(self) -> tuple[float, float, float]:
        """(yaw, pitch, roll) in degrees with ``rotation = Ry(yaw) @ Rx(pitch) @ Rz(roll)``."""
        e = euler_from_quat(np.asarray(self.rotation))
        return (float(e[0]), float(e[1]), float(e[2]))

    def same(self, other: RootKey, tol: float = 1e-12) -> bool:
        """True when ``other`` is the same key: equal time and position, and a rotation equal
        within ``tol`` (q and -q are one rotation; a round trip through degrees in a file
        changes the last bits)."""
        if self.time != other.time or self.position != other.position:
            return False
        a, b = np.asarray(self.rotation), np.asarray(other.rotation)
        return bool(min(np.abs(a - b).max(), np.abs(a + b).max()) <= tol)


def root_key(time: float, position=(0.0, 0.0, 0.0), rotation=IDENTITY, *, yaw: float | None = None,
             pitch: float = 0.0, roll: float = 0.0) -> RootKey:
    """A :class:`RootKey`; with ``yaw`` (degrees) the rotation is ``Ry(yaw) Rx(pitch) Rz(roll)``."""
    if yaw is not None:
        for n, v in (("yaw", yaw), ("pitch", pitch), ("roll", roll)):
            check_angle(v, n)
        rotation = tuple(float(x) for x in quat_from_euler(yaw, pitch, roll))
    return RootKey(time, position, rotation)


def check_angle(value: float, name: str) -> float:
    """A root angle in degrees, finite and within ±:data:`MAX_ANGLE_DEG`, or a VartengError."""
    v = float(value)
    if not math.isfinite(v):
        raise VartengError(f"{name} {value!r} is not a finite number of degrees")
    if abs(v) > MAX_ANGLE_DEG:
        raise VartengError(f"{name} {v} is outside ±{MAX_ANGLE_DEG:g} degrees (root angles are degrees)")
    return v


# -- quaternions (x y z w) --------------------------------------------------------------------------

def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a b`` of quaternions (..., 4) (the rotation ``b`` first, then ``a``)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def quat_conj(q: np.ndarray) -> np.ndarray:
    """The conjugate (the inverse of a unit quaternion), (..., 4)."""
    q = np.array(q, dtype=np.float64)
    q[..., :3] *= -1.0
    return q


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors ``v`` (..., 3) rotated by unit quaternions ``q`` (..., 4)."""
    q = np.asarray(q, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    u, w = q[..., :3], q[..., 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4), for column vectors."""
    q = np.asarray(q, dtype=np.float64)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(q.shape[:-1] + (3, 3))
    out[..., 0, 0] = 1 - 2 * (y * y + z * z)
    out[..., 0, 1] = 2 * (x * y - z * w)
    out[..., 0, 2] = 2 * (x * z + y * w)
    out[..., 1, 0] = 2 * (x * y + z * w)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - x * w)
    out[..., 2, 0] = 2 * (x * z - y * w)
    out[..., 2, 1] = 2 * (y * z + x * w)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def _axis_quat(axis: int, deg) -> np.ndarray:
    h = np.radians(np.asarray(deg, dtype=np.float64)) * 0.5
    q = np.zeros(h.shape + (4,))
    q[..., axis] = np.sin(h)
    q[..., 3] = np.cos(h)
    return q


def quat_from_euler(yaw, pitch, roll) -> np.ndarray:
    """Unit quaternions (..., 4) of ``Ry(yaw) @ Rx(pitch) @ Rz(roll)`` (degrees, arrays broadcast):
    the body turns by ``yaw`` about +Y (from +Z towards +X), then ``pitch`` about its +X, then
    ``roll`` about its +Z."""
    return quat_mul(quat_mul(_axis_quat(1, yaw), _axis_quat(0, pitch)), _axis_quat(2, roll))


def euler_from_quat(q: np.ndarray) -> np.ndarray:
    """(..., 3) yaw, pitch, roll in degrees of unit quaternions (..., 4), the inverse of
    :func:`quat_from_euler`: pitch in [-90, 90], yaw and roll in (-180, 180]; at pitch ±90°
    (gimbal lock) the roll is 0 and the yaw carries the whole turn about Y."""
    m = quat_to_matrix(q)
    s = np.clip(-m[..., 1, 2], -1.0, 1.0)
    pitch = np.arcsin(s)
    lock = np.abs(s) > 1.0 - 1e-12
    yaw = np.where(lock, np.arctan2(-m[..., 2, 0], m[..., 0, 0]), np.arctan2(m[..., 0, 2], m[..., 2, 2]))
    roll = np.where(lock, 0.0, np.arctan2(m[..., 1, 0], m[..., 1, 1]))
    return np.degrees(np.stack([yaw, pitch, roll], axis=-1))


def yaw_quat(yaw_rad) -> np.ndarray:
    """Quaternions (..., 4) of a turn by ``yaw_rad`` (radians) about +Y."""
    h = np.asarray(yaw_rad, dtype=np.float64) * 0.5
    q = np.zeros(h.shape + (4,))
    q[..., 1] = np.sin(h)
    q[..., 3] = np.cos(h)
    return q


def quat_yaw(q: np.ndarray) -> np.ndarray:
    """The heading (radians, (...,)) of unit quaternions (..., 4): the angle about +Y of the
    swing-twist decomposition ``q = yaw_quat(heading) * tilt`` with ``tilt`` turning +Y the
    least. The heading of a pure tilt is 0."""
    q = np.asarray(q, dtype=np.float64)
    # twist about Y: (0, y, 0, w) normalised; ``2 atan2(y, w)``
    return 2.0 * np.arctan2(q[..., 1], q[..., 3])


def slerp(q0: np.ndarray, q1: np.ndarray, u) -> np.ndarray:
    """Spherical linear interpolation (..., 4) from unit quaternions ``q0`` to ``q1`` at fractions
    ``u`` (broadcast), along the shortest arc (``q1`` is flipped when ``q0 · q1 < 0``). Nearly
    equal rotations fall back to a normalised linear blend (no division by ~0)."""
    q0 = np.asarray(q0, dtype=np.float64)
    q1 = np.asarray(q1, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)[..., None]
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0.0, -q1, q1)
    d = np.abs(d)
    near = d > 1.0 - 1e-9
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    s = np.sin(theta)
    s_safe = np.where(near, 1.0, s)
    a = np.where(near, 1.0 - u, np.sin((1.0 - u) * theta) / s_safe)
    b = np.where(near, u, np.sin(u * theta) / s_safe)
    q = a * q0 + b * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def rigid_matrix(position: np.ndarray, rotation: np.ndarray, dtype=np.float64) -> np.ndarray:
    """4×4 matrices (..., 4, 4) ``T(position) @ R(rotation)`` of positions (..., 3) and unit
    quaternions (..., 4)."""
    p = np.asarray(position, dtype=np.float64)
    r = quat_to_matrix(rotation)
    shape = np.broadcast_shapes(p.shape[:-1], r.shape[:-2])
    out = np.zeros(shape + (4, 4), dtype=dtype)
    out[..., :3, :3] = r
    out[..., :3, 3] = p
    out[..., 3, 3] = 1.0
    return out


# -- the compiled channel -----------------------------------------------------------------------

class RootTrack:
    """A root channel compiled for sampling: ``times`` (K,) s, ``position`` (K, 3) m and
    ``rotation`` (K, 4) unit quaternions, each key's quaternion on the hemisphere of the one
    before it (so consecutive keys are joined along the shortest arc).

    Sampling is linear in position and slerp in rotation between keys; before the first key and
    after the last the end keys hold. :attr:`start` and :attr:`end` are the transforms at time 0
    and at the action's ``length`` (the span one loop moves the body by).
    """

    def __init__(self, keys: Sequence[RootKey], length: float):
        if not keys:
            raise VartengError("a root track needs at least one key")
        ks = sorted(keys, key=lambda k: k.time)
        self.times = np.array([k.time for k in ks], dtype=np.float64)
        self.position = np.array([k.position for k in ks], dtype=np.float64).reshape(-1, 3)
        q = np.array([k.rotation for k in ks], dtype=np.float64).reshape(-1, 4)
        for i in range(1, q.shape[0]):
            if float(q[i] @ q[i - 1]) < 0.0:
                q[i] = -q[i]
        self.rotation = q
        self.length = float(length)
        K = self.times.size
        dt = np.diff(self.times)
        self._inv_dt = np.zeros(K)
        self._inv_dt[:-1] = np.where(dt > 0, 1.0 / np.where(dt > 0, dt, 1.0), 0.0)
        self._identity_rotation = bool(np.all(np.abs(q[:, :3]) == 0.0))
        self.start = self.sample(np.zeros(1))
        self.end = self.sample(np.full(1, self.length))

    @property
    def rotates(self) -> bool:
        """False when every key's rotation is the identity (the channel only translates)."""
        return not self._identity_rotation

    def sample(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position (N, 3) and rotation (N, 4) at times ``tau`` (N,) inside the action (s)."""
        tau = np.asarray(tau, dtype=np.float64)
        K = self.times.size
        if K == 1:
            n = tau.shape[0]
            return np.tile(self.position[0], (n, 1)), np.tile(self.rotation[0], (n, 1))
        i = np.clip(np.searchsorted(self.times, tau, side="right") - 1, 0, K - 2)
        u = np.clip((tau - self.times[i]) * self._inv_dt[i], 0.0, 1.0)
        p0 = self.position[i]
        pos = p0 + u[:, None] * (self.position[i + 1] - p0)
        if self._identity_rotation:
            rot = np.zeros((tau.shape[0], 4))
            rot[:, 3] = 1.0
        else:
            rot = slerp(self.rotation[i], self.rotation[i + 1], u)
        return pos, rot

    def matrices(self, tau: np.ndarray) -> np.ndarray:
        """The sampled root transforms (N, 4, 4) at times ``tau`` (N,)."""
        pos, rot = self.sample(tau)
        return rigid_matrix(pos, rot)
