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

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import VartengError
from ..limits import MAX_COORD, snap_time
from ..scene import fk

IDENTITY = (0.0, 0.0, 0.0, 1.0)

#: the largest magnitude of a root angle in a file or an argument (degrees): a key is a rotation,
#: so 720° would silently mean 0°; a larger value is an error, not a wrapped angle
MAX_ANGLE_DEG = 360.0
#: the largest magnitude of a root position coordinate (metres): the scene's own bound
MAX_POSITION = MAX_COORD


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
        t = snap_time(self.time)  # on the keys' time grid (varteng.limits.TIME_GRID)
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

    def same(self, other: RootKey, tol: float = 1e-9) -> bool:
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
        self.inv_dt = np.zeros(K)
        self.inv_dt[:-1] = np.where(dt > 0, 1.0 / np.where(dt > 0, dt, 1.0), 0.0)
        self._identity_rotation = bool(np.all(np.abs(q[:, :3]) == 0.0))
        # keys evenly spaced from their first time (the kernel then finds a segment without search:
        # its estimate floor((t - t0) / h) is stepped by one to the segment a search would find, so
        # keys off the even grid by far less than a step qualify too: e.g. 1.1 s / 132 snapped to
        # the 1e-6 s grid, 8,333 or 8,334 us apart)
        self.inv_step = 0.0
        if K > 2 and dt.min() > 0:
            h = (self.times[-1] - self.times[0]) / (K - 1)
            even = self.times[0] + np.arange(K) * h
            if np.abs(self.times - even).max() <= 1e-3 * h:
                self.inv_step = 1.0 / h
        self.start = self.sample(np.zeros(1))
        self.end = self.sample(np.full(1, self.length))

    @property
    def rotates(self) -> bool:
        """False when every key's rotation is the identity (the channel only translates)."""
        return not self._identity_rotation

    def kernel_keys(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
        """(times (K,), position (K, 3), rotation (K, 4), inv_dt (K,), inv_step) for the numba
        kernel, which samples between two keys: a one-key channel is given as two equal keys
        (sampled, they give that key's values, as :meth:`sample` does)."""
        if self.times.size > 1:
            return self.times, self.position, self.rotation, self.inv_dt, self.inv_step
        two = np.zeros(2)
        return (self.times[[0, 0]], self.position[[0, 0]], self.rotation[[0, 0]], two, 0.0)

    def sample(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position (N, 3) and rotation (N, 4) at times ``tau`` (N,) inside the action (s)."""
        tau = np.asarray(tau, dtype=np.float64)
        K = self.times.size
        if K == 1:
            n = tau.shape[0]
            return np.tile(self.position[0], (n, 1)), np.tile(self.rotation[0], (n, 1))
        i = np.clip(np.searchsorted(self.times, tau, side="right") - 1, 0, K - 2)
        u = np.clip((tau - self.times[i]) * self.inv_dt[i], 0.0, 1.0)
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


# -- trajectories: the part of the root that accumulates ---------------------------------------------
#
# A root transform (position p, rotation q) splits exactly into a *trajectory* — the ground-plane
# position (p.x, p.z) and the heading psi about +Y — and the rest: the height p.y (the *lift*) and
# the *tilt* (q with its heading taken out). ``T(x, 0, z) Ry(psi)`` followed by ``T(0, y, 0) tilt``
# is the whole transform again (a turn about Y leaves (0, y, 0) where it is). Root motion
# accumulates the trajectory (a looping walk keeps going, a turning one walks a circle); the lift
# and the tilt are taken as they are at the current time (the pelvis bob stays a bob).
# A trajectory is an array (..., 3): x, z (metres) and psi (radians).

def _rot_xz(psi: np.ndarray, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, z) turned by ``psi`` about +Y (Ry(psi) on (x, 0, z))."""
    c, s = np.cos(psi), np.sin(psi)
    return c * x + s * z, c * z - s * x


def traj_compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The trajectory ``a`` followed by ``b`` in ``a``'s frame, (..., 3)."""
    x, z = _rot_xz(a[..., 2], b[..., 0], b[..., 1])
    return np.stack([a[..., 0] + x, a[..., 1] + z, a[..., 2] + b[..., 2]], axis=-1)


def traj_inverse(a: np.ndarray) -> np.ndarray:
    """The inverse trajectory, (..., 3)."""
    x, z = _rot_xz(-a[..., 2], a[..., 0], a[..., 1])
    return np.stack([-x, -z, -a[..., 2]], axis=-1)


def traj_power(e: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``e`` composed with itself ``m`` times (``m`` >= 0 integers, (...,)), in closed form: work
    does not grow with ``m``. Translation: ``sum_{i<m} Ry(i psi) d``, a geometric series."""
    m = np.asarray(m, dtype=np.float64)
    psi = np.broadcast_to(e[..., 2], m.shape)
    d = e[..., 0] + 1j * e[..., 1]  # Ry(psi) is multiplication by exp(-i psi) on x + i z
    small = np.abs(psi) < 1e-9
    r = np.exp(-1j * np.where(small, 1.0, psi))
    series = np.where(small, m + 0j, (1.0 - r ** m) / np.where(small, 1.0, 1.0 - r))
    s = d * series
    return np.stack([s.real, s.imag, m * psi], axis=-1)


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles (radians) wrapped into [-pi, pi)."""
    return np.mod(np.asarray(a) + np.pi, 2.0 * np.pi) - np.pi


def split_root(position: np.ndarray, rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A root transform (positions (N, 3), unit quaternions (N, 4)) as trajectory (N, 3), lift
    (N,) metres and tilt (N, 4) quaternions (see above)."""
    psi = quat_yaw(rotation)
    tilt = quat_mul(yaw_quat(-psi), rotation)
    traj = np.stack([position[:, 0], position[:, 2], psi], axis=-1)
    return traj, position[:, 1].copy(), tilt


def root_matrices(pos: np.ndarray, heading: np.ndarray, lift: np.ndarray, tilt: np.ndarray | None,
                  out: np.ndarray | None = None) -> np.ndarray:
    """Root transforms (B, 4, 4) ``T(x, y + lift, z) Ry(heading) tilt`` of placements ``pos``
    (B, 3) metres, ``heading`` (B,) radians, ``lift`` (B,) metres and ``tilt`` (B, 4) (None: no
    tilt)."""
    B = pos.shape[0]
    if out is None:
        out = np.zeros((B, 4, 4))
        out[:, 3, 3] = 1.0
    r = quat_to_matrix(yaw_quat(heading)) if tilt is None else quat_to_matrix(quat_mul(yaw_quat(heading), tilt))
    out[:, :3, :3] = r
    out[:, 0, 3] = pos[:, 0]
    out[:, 1, 3] = pos[:, 1] + lift
    out[:, 2, 3] = pos[:, 2]
    return out


class TrajectoryTrack:
    """A :class:`RootTrack` split for root motion: ``sample(tau)`` gives trajectory, lift and
    tilt at times inside the action; :meth:`motion` the accumulated trajectory at unbounded action
    times (loops included), :meth:`delta` the trajectory moved between two action times.

    For ``repeat`` the trajectory after ``k`` whole loops and ``tau`` seconds is ``G^k T(tau)``
    with ``G = T(length) T(0)^-1`` (products of rigid motions, applied right to left): each loop
    carries on from where the last one ended, so k loops of a straight walk move the body k times
    one loop's displacement. ``ping-pong`` goes back along its path; ``once`` holds its end.
    """

    def __init__(self, track: RootTrack, loop: str):
        self.track = track
        self.loop = loop
        self.length = track.length
        self.rotates = track.rotates
        t0, _, _ = self.sample(np.zeros(1))
        tT, _, _ = self.sample(np.full(1, self.length))
        self.first = t0[0]
        self.loop_step = traj_compose(tT, traj_inverse(t0))[0]  # E, in the world frame of T(0)

    def sample(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """(trajectory (N, 3), lift (N,), tilt (N, 4) or None when the track does not rotate)."""
        pos, rot = self.track.sample(tau)
        if not self.rotates:
            traj = np.stack([pos[:, 0], pos[:, 2], np.zeros(pos.shape[0])], axis=-1)
            return traj, pos[:, 1].copy(), None
        return split_root(pos, rot)

    def split_time(self, L: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(loops completed (N,) float, time inside the action (N,)) of action times ``L``."""
        from .clip import loop_time

        T = self.length
        L = np.maximum(np.asarray(L, dtype=np.float64), 0.0)
        if self.loop == "repeat" and T > 0:
            k = np.floor(L / T)
            tau = L - k * T
            tau = np.where(tau >= T, 0.0, tau)  # fmod rounding: a full period is the next loop
            k = np.where(L - k * T >= T, k + 1, k)
            return k, tau
        return np.zeros_like(L), loop_time(L, T, self.loop)

    def motion(self, L: np.ndarray) -> np.ndarray:
        """The accumulated trajectory (N, 3) at action times ``L`` (N,): ``G^k T(tau)``."""
        k, tau = self.split_time(L)
        tr, _, _ = self.sample(tau)
        if not np.any(k):
            return tr
        return traj_compose(traj_power(np.broadcast_to(self.loop_step, tr.shape), k), tr)

    def delta(self, La: np.ndarray, Lb: np.ndarray, prev: np.ndarray | None = None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
        """The trajectory moved from action times ``La`` to ``Lb`` (N,) in the frame of the body
        at ``La``, ``T(tau_a)^-1 G^m T(tau_b)`` with ``m`` the loops completed in between, (N, 3);
        the trajectory sample at ``Lb`` (pass it back as ``prev`` next time: the sample at
        ``La``), and the lift (N,) and tilt (N, 4) or None at ``Lb``.

        Only samples inside a loop and whole loops in closed form enter, so the numbers stay
        small however long the action has played."""
        ka, ta = self.split_time(La)
        kb, tb = self.split_time(Lb)
        if prev is None:
            prev, _, _ = self.sample(ta)
        cur, lift, tilt = self.sample(tb)
        m = kb - ka
        d = traj_compose(traj_inverse(prev), cur)
        wrapped = np.flatnonzero(m)
        if wrapped.size:  # the bodies that completed loops since La (few in any tick)
            g = traj_power(np.broadcast_to(self.loop_step, (wrapped.size, 3)), m[wrapped])
            d[wrapped] = traj_compose(traj_compose(traj_inverse(prev[wrapped]), g), cur[wrapped])
        d[..., 2] = wrap_angle(d[..., 2])
        return d, cur, lift, tilt


# -- the player's root stage --------------------------------------------------------------------------

ROOT_MODES = ("apply", "in_place", "extract")
#: from this many bodies the common case runs the numba kernel (when the JIT is on)
JIT_MIN_BODIES = 64


class _HandleRoot:
    """What the root stage keeps of one playing action between ticks."""

    __slots__ = ("key", "track", "prev_L", "prev_k", "prev", "epoch", "lift", "tilt", "latest", "args")

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.track: TrajectoryTrack | None = None
        self.prev_L: np.ndarray | None = None
        self.prev_k: np.ndarray | None = None  # the kernel's loops completed at prev_L (None: not known)
        self.prev: np.ndarray | None = None
        self.epoch = -1
        self.lift: np.ndarray | None = None
        self.tilt: np.ndarray | None = None
        self.latest: tuple | None = None  # (offsets array, its largest value): which body starts last
        self.args: tuple | None = None  # the kernel's arguments as last built (RootStage._jit_args)


def track_of(action) -> TrajectoryTrack | None:
    """The compiled root channel of ``action`` (None: it has none, e.g. a joint-mover action)."""
    get = getattr(action, "root_track", None)
    return get() if get is not None else None


class RootStage:
    """Per-body root transforms of a :class:`~varteng.runtime.Player` and the root stage of its
    tick (after the blend, before the constraints).

    State per body (B bodies): ``pos`` (B, 3) the trajectory's x and z and the placement's height
    y, metres; ``heading`` (B,) radians about +Y; ``lift`` (B,) metres and ``tilt`` (B, 4) (or
    None: no tilt) taken from the root channels at the current time. The root transform is
    ``T(x, y + lift, z) Ry(heading) tilt`` (:func:`root_matrices`).

    Each playing override action whose ``root_motion`` is ``apply`` (or ``extract``) writes the
    root like one more channel, under the DOFs' rule: in blend order (priority, then start) it
    takes ``min(weight × fade, what is left)`` of it per body, and the trajectory moves by the
    weighted sum of the actions' deltas since the last tick (what is left moves nothing, as a DOF
    no action writes holds). Lift and tilt blend by value, what is left coming from their held
    state. The first tick an action runs on a body nothing has moved yet (a new player, or just
    after :meth:`set_root`), the body takes the action's trajectory at its start time, so an
    imported capture plays where it was captured; afterwards it only moves by deltas, so
    restarting or crossfading never snaps the body back.
    """

    def __init__(self, bodies: int):
        B = int(bodies)
        self.bodies = B
        self.pos = np.zeros((B, 3))
        self.heading = np.zeros(B)
        self.lift = np.zeros(B)
        self.lift_state = np.zeros(B)
        self.tilt: np.ndarray | None = None
        self.tilt_state: np.ndarray | None = None
        self.fresh = np.ones(B, dtype=bool)
        self.moving = False          # some body's root is not the identity
        self.version = 0             # bumped whenever a root changes
        self._states: dict[int, _HandleRoot] = {}
        self._matrices: np.ndarray | None = None
        self._matrices_version = -1
        self.extractor = None        # a contacts.Extractor once an action extracts its root motion
        self._anim = None            # () -> the animated pose (B, D), for the extractor
        self._extract_key = None
        self._extract_points: np.ndarray | None = None
        self.evaluations = 0         # bumped by every step: the key of the extractor's cache
        self._trig: np.ndarray | None = None  # the kernel's cache of each heading's cosine and sine
        self._blend: tuple | None = None      # the blend kernel's (deltas, lifts, times) of its writers

    def use_extractor(self, extractor, animated_pose) -> None:
        """Extract root motion with ``extractor`` (:class:`~varteng.runtime.contacts.Extractor`)
        from the poses ``animated_pose()`` returns ((B, n_dofs), this tick's blend)."""
        self.extractor = extractor
        self._anim = animated_pose

    # -- state ----------------------------------------------------------------------------------
    def matrices(self) -> np.ndarray:
        """Root transforms (B, 4, 4), float64 (cached until a root changes)."""
        if self._matrices is None or self._matrices_version != self.version:
            self._matrices = root_matrices(self.pos, self.heading, self.lift, self.tilt, self._matrices)
            self._matrices_version = self.version
        return self._matrices

    def set_root(self, position, yaw: float = 0.0, body=None) -> None:
        """Place bodies: ``position`` (3,) or (n, 3) metres, ``yaw`` degrees about +Y (scalar or
        (n,)), ``body`` None (every body), an index or a sequence of n indices. The bodies count
        as not moved (see the class doc); their lift and tilt carry on."""
        idx = np.arange(self.bodies) if body is None else np.atleast_1d(np.asarray(body))
        if idx.dtype.kind not in "iu" or idx.ndim != 1:
            raise VartengError(f"body must be None, an index or a list of indices, not {body!r}")
        if np.any((idx < 0) | (idx >= self.bodies)):
            raise VartengError(f"body {body!r} is out of range (the player has {self.bodies} bodies)")
        p = np.asarray(position, dtype=np.float64)
        if p.shape not in ((3,), (idx.size, 3)):
            raise VartengError(f"position must be (3,) or ({idx.size}, 3) metres, not shape {p.shape}")
        if not np.all(np.isfinite(p)) or np.any(np.abs(p) > MAX_POSITION):
            raise VartengError(f"position must be finite metres within ±{MAX_POSITION:g}")
        y = np.asarray(yaw, dtype=np.float64)
        if y.shape not in ((), (idx.size,)) or not np.all(np.isfinite(y)):
            raise VartengError(f"yaw must be a finite number of degrees (or one per body), not {yaw!r}")
        self.pos[idx] = p
        self.heading[idx] = np.radians(y)
        self.fresh[idx] = True
        self._changed()

    def _changed(self) -> None:
        self.version += 1
        self.moving = True

    def parts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
        """The roots as kept: (pos (B, 3), heading (B,), lift (B,), tilt (B, 4) or None)."""
        return self.pos, self.heading, self.lift, self.tilt

    def forget(self, handle) -> None:
        self._states.pop(id(handle), None)

    # -- the stage ------------------------------------------------------------------------------
    @staticmethod
    def _writers(handles) -> list:
        """The handles that move the root, in blend order (priority, then start)."""
        writers = [h for h in handles if h.layer == "override" and h.root_motion != "in_place" and h.playing]
        writers.sort(key=lambda h: (-h.priority, h.sequence))
        return writers

    def _begin(self, handles) -> None:
        """Every step's start: forget the actions that left, count the evaluation."""
        live = {id(h) for h in handles}
        for k in [k for k in self._states if k not in live]:
            del self._states[k]
        self.evaluations += 1

    def job(self, handles, tick: int) -> RootJob | None:
        """This tick's root stage (``move=True``) as a :class:`RootJob` to run chunk by chunk on
        the caller's threads (the player's fused pass: bodies are independent), or None when it
        is not the kernel's case (then :meth:`step` runs it). Nothing changes until the job runs."""
        writers = self._writers(handles)
        if not writers:
            return RootJob(self, handles, None)
        if len(writers) > 1:
            return self._blend_job(handles, writers, tick)
        args = self._jit_args(writers[0], tick)
        return None if args is None else RootJob(self, handles, args)

    def _blend_job(self, handles, writers, tick: int) -> BlendJob | None:
        """The kernel's job for several actions applying their root channels (a crossfade): each
        channel's deltas, then their blend (:func:`varteng.runtime._root_jit.blend_roots`); or
        None (then the numpy stage runs) for a small crowd, the JIT off, a tilt (a channel that
        rotates, or a tilt held), extracted root motion, or an action's first tick."""
        if self.bodies < JIT_MIN_BODIES or self.tilt is not None or self.tilt_state is not None:
            return None

        if not fk.jit_enabled():
            return None
        _root_jit = _kernels()

        A, B = len(writers), self.bodies
        calls = []
        for h in writers:
            st = self._states.get(id(h))
            track = track_of(h.action)
            if (h.root_motion != "apply" or st is None or track is None or track.rotates
                    or st.key != (id(track), h.epoch) or st.prev_L is None):
                return None
            calls.append((h, st, track))
        if self._blend is None or self._blend[0].shape[:2] != (A, B):
            self._blend = (np.zeros((A, B, 3)), np.zeros((A, B)), np.zeros((A, B)))
        if self._trig is None:
            self._trig = np.full((B, 3), np.nan)  # no heading's cosine known yet
        d, lifts, L = self._blend
        weights = np.empty(A)
        args = []
        for a, (h, st, track) in enumerate(calls):
            weights[a] = min(h.blend_weight(tick), 1.0)
            at = h.action_time
            L[a] = at.times(tick)  # (blend_roots: which bodies have started it)
            args.append((*track.track.kernel_keys(), False, _root_jit.LOOP_CODES[track.loop], track.length,
                         np.asarray(track.loop_step, dtype=np.float64), *_clock_args(at, tick), st.prev_L,
                         _loops_of(st), st.prev, self.pos, self.heading, lifts[a], self.lift_state, _NO_TILT,
                         _NO_TILT, self.fresh, self._trig, d[a]))
        blend = (weights, L, d, lifts, self.pos, self.heading, self.lift, self.lift_state, self._trig)
        return BlendJob(self, handles, [st for _, st, _ in calls], args, blend)

    def step(self, handles, tick: int, move: bool = True, anim_world=None) -> None:
        """Move every body's root for ``tick`` from the playing ``handles`` (the player's, in
        start order). ``move=False`` (re-evaluating the current tick) only starts new actions."""
        if move:
            job = self.job(handles, tick)
            if job is not None:

                if job.kernel is not None:  # on the FK threads from fk.PARALLEL_MIN bodies
                    fk.run_chunked(self.bodies, job.run)
                job.finish()
                return
        self._begin(handles)
        writers = self._writers(handles)
        if not writers:
            return
        B = self.bodies
        parts = []
        for h in writers:
            st = self._states.get(id(h))
            if st is None:
                st = self._states[id(h)] = _HandleRoot()
            L = h.body_times(tick)
            d, lift, tilt = self._handle_delta(h, st, L, move)  # every writer's time moves on
            parts.append((h.blend_weight(tick), L >= 0.0, d, lift, tilt))
        w0, started0, d, lift, tilt = parts[0]
        if w0 >= 1.0 and started0.all():
            # the common case: the first writer, at full weight, on every body: it takes it all
            self._apply(d, None, lift, tilt)
            return
        acc = np.zeros((B, 3))
        rem = np.ones(B)
        lift_acc = np.zeros(B)
        tilt_acc = None
        base = self.tilt_state if self.tilt_state is not None else _identity_quats(B)
        for w, started, d, lift, tilt in parts:
            take = np.minimum(np.where(started, min(w, 1.0), 0.0), rem)
            if d is not None:
                acc += take[:, None] * d
            if lift is not None:
                lift_acc += take * lift
            else:  # no lift of its own: it holds the state's
                lift_acc += take * self.lift_state
            if tilt is not None or tilt_acc is not None or self.tilt_state is not None:
                tilt_acc = np.zeros((B, 4)) if tilt_acc is None else tilt_acc
                t = base if tilt is None else np.where((np.sum(tilt * base, axis=1) < 0)[:, None], -tilt, tilt)
                tilt_acc += take[:, None] * t
            rem = rem - take
        self._apply(acc, rem, lift_acc, tilt_acc)

    def _jit_args(self, h, tick: int) -> tuple | None:
        """The kernel's arguments for the common case of a crowd — one action applying its root
        channel at full weight on every body, already running (:mod:`varteng.runtime._root_jit`)
        — or None when it does not apply."""
        if self.bodies < JIT_MIN_BODIES or h.root_motion != "apply" or h.blend_weight(tick) < 1.0:
            return None
        st = self._states.get(id(h))
        track = track_of(h.action)
        if st is None or track is None or st.key != (id(track), h.epoch) or st.prev_L is None:
            return None
        if not _all_started(st, h.action_time, tick):
            return None

        if not fk.jit_enabled():
            return None
        _root_jit = _kernels()

        if track.rotates and self.tilt is None:
            self.tilt = _identity_quats(self.bodies)
            self.tilt_state = self.tilt.copy()
        tilt = self.tilt if self.tilt is not None else _NO_TILT
        held = self.tilt_state if self.tilt is not None and self.tilt_state is not None else _NO_TILT
        if self._trig is None:
            self._trig = np.full((self.bodies, 3), np.nan)  # no heading's cosine known yet
        # every body's action time, the held lift and tilt and the fresh flags are the kernel's
        # work too (in the chunks, on the FK threads): little is left to the ticking thread; the
        # arguments are kept while they are the same arrays, only the clock written each tick
        at = h.action_time
        key = (track, at.offsets, at.scales, st.prev_L, st.prev_k, st.prev, tilt, held, self._trig)
        kept = st.args
        if kept is not None and all(a is b for a, b in zip(kept[0], key, strict=True)):
            clock = kept[2]
            clock[0], clock[1], clock[2] = at.clock(tick)
            return st, kept[1]
        clock, offsets, scales = _clock_args(at, tick)
        args = (*track.track.kernel_keys(), track.rotates, _root_jit.LOOP_CODES[track.loop], track.length,
                np.asarray(track.loop_step, dtype=np.float64), clock, offsets, scales, st.prev_L, _loops_of(st),
                st.prev, self.pos, self.heading, self.lift, self.lift_state, tilt, held, self.fresh, self._trig,
                _NO_DELTAS)
        st.args = ((track, at.offsets, at.scales, st.prev_L, st.prev_k, st.prev, tilt, held, self._trig), args, clock)
        return st, args

    def _finish_jit(self, st: _HandleRoot) -> None:
        """What the kernel leaves to do once every chunk has run (it has set the held lift and
        tilt and cleared ``fresh`` itself)."""
        st.lift = st.tilt = None  # the bodies' own lift and tilt are this tick's
        self._changed()

    def _handle_delta(self, h, st: _HandleRoot, L: np.ndarray, move: bool):
        """(trajectory delta (B, 3) or None, lift (B,), tilt (B, 4) or None) of one action."""
        if h.root_motion == "extract":
            return self._extract_delta(h, st, move)
        track = track_of(h.action)
        if track is None:
            return None, None, None
        key = (id(track), h.epoch)
        if st.key != key or st.prev_L is None:
            # a new action, a seek, a swap or an edited root channel: carry on from here
            first = st.key is None or st.key[1] != h.epoch or st.prev_L is None
            st.key = key
            st.track = track
            cur, lift, tilt = track.sample(track.split_time(L)[1])
            if first and self.fresh.any():
                self._absorb(track.motion(L))
            st.prev_L, st.prev, st.lift, st.tilt, st.prev_k = L.copy(), cur, lift, tilt, None
            return None, lift, tilt
        if not move:
            return None, st.lift, st.tilt
        d, cur, lift, tilt = track.delta(st.prev_L, L, st.prev)
        st.prev_L, st.prev, st.lift, st.tilt, st.prev_k = L.copy(), cur, lift, tilt, None
        return d, lift, tilt

    def _extract_delta(self, h, st: _HandleRoot, move: bool):
        """The stance foot's travel (contacts.Extractor) since the last tick, and the lift that
        puts the lowest sole on the floor, from the animated pose."""
        ex = self.extractor
        if ex is None or self._anim is None:
            return None, None, None
        if self._extract_key != self.evaluations:
            W = ex.skeleton.forward(self._anim())
            self._extract_points = ex.feet.points_in(W.reshape(-1, *W.shape[-3:]))
            self._extract_key = self.evaluations
        cur = self._extract_points
        key = ("extract", h.epoch)
        if st.key != key or st.prev is None or not move:
            st.key, st.prev = key, cur
            return None, ex.step(None, cur)[1], None
        d, lift = ex.step(st.prev, cur)
        st.prev = cur
        return d, lift, None

    def _absorb(self, motion: np.ndarray) -> None:
        """Bodies nothing has moved yet take ``motion`` (B, 3) on top of their placement."""
        f = self.fresh
        place = np.stack([self.pos[f, 0], self.pos[f, 2], self.heading[f]], axis=-1)
        t = traj_compose(place, motion[f])
        self.pos[f, 0], self.pos[f, 2], self.heading[f] = t[:, 0], t[:, 1], t[:, 2]
        self.fresh[:] = False
        self._changed()

    def _apply(self, d: np.ndarray | None, rem: np.ndarray | None, lift: np.ndarray | None,
               tilt: np.ndarray | None) -> None:
        """Move by the blended trajectory delta ``d`` (B, 3); lift and tilt blended by value,
        ``rem`` (B,) the share left to the held state (None: nothing left)."""
        if d is not None:
            x, z = _rot_xz(self.heading, d[:, 0], d[:, 1])
            self.pos[:, 0] += x
            self.pos[:, 2] += z
            if np.any(d[:, 2]):
                self.heading += d[:, 2]
            self.fresh[:] = False
        if lift is not None:
            full = rem <= 0.0 if rem is not None else None
            if full is None or rem is None or full.all():
                self.lift[:] = lift
                self.lift_state[:] = lift
            else:
                self.lift[:] = lift + rem * self.lift_state
                self.lift_state[full] = self.lift[full]
        if tilt is not None:
            if rem is None:
                self.tilt = self.tilt_state = tilt
            else:
                base = self.tilt_state if self.tilt_state is not None else _identity_quats(self.bodies)
                q = tilt + rem[:, None] * base
                q /= np.linalg.norm(q, axis=1, keepdims=True)
                self.tilt = q
                self.tilt_state = np.where((rem <= 0.0)[:, None], q, base)
        self._changed()


@functools.cache
def _kernels():
    """The numba kernels' module (:mod:`varteng.runtime._root_jit`), imported at the first
    kernel tick (importing varteng stays fast) and kept: an import statement costs microseconds
    of the ticking thread every tick."""
    from . import _root_jit

    return _root_jit


class RootJob:
    """One tick's root stage in the numba kernel, for bodies in chunks (:meth:`RootStage.job`):
    :meth:`run` ``(b0, b1)`` from any thread (it releases the GIL; chunks must not overlap), then
    :meth:`finish` once, in the player's thread."""

    __slots__ = ("stage", "handles", "st", "args", "kernel")

    def __init__(self, stage: RootStage, handles, jit: tuple | None):
        self.stage = stage
        self.handles = handles
        self.st, self.args = jit if jit is not None else (None, None)
        self.kernel: Any = None
        if jit is not None:
            _root_jit = _kernels()

            self.kernel = _root_jit.step_track

    def run(self, b0: int, b1: int) -> None:
        if self.kernel is not None:
            self.kernel(*self.args, b0, b1)

    def finish(self) -> None:
        self.stage._begin(self.handles)  # noqa: SLF001 - the stage's own job
        if self.st is not None:
            self.stage._finish_jit(self.st)  # noqa: SLF001


#: step_track's delta array when it moves the bodies itself
_NO_DELTAS = np.zeros((0, 3))
#: no tilt (step_track's tilt or held tilt), no per-body speed scales
_NO_TILT = np.zeros((0, 4))
_NO_SCALES = np.zeros(0)


def _clock_args(at, tick: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """step_track's ``clock`` (3,), ``offsets`` (B,) and ``scales`` (B,) or (0,) of the action
    clock ``at`` (:class:`~varteng.runtime.timing.ActionTime`) at ``tick``."""
    scales = _NO_SCALES if at.scales is None else np.ascontiguousarray(at.scales, dtype=np.float64)
    return np.array(at.clock(tick)), np.ascontiguousarray(at.offsets, dtype=np.float64), scales


def _loops_of(st: _HandleRoot) -> np.ndarray:
    """step_track's ``prev_k``: the loops completed at ``st.prev_L`` as the kernel left them, or
    NaN (not known: the kernel splits ``prev_L`` itself) after the numpy stage moved it."""
    if st.prev_k is None:
        assert st.prev_L is not None
        st.prev_k = np.full(st.prev_L.shape, np.nan)
    return st.prev_k


def _all_started(st: _HandleRoot, at, tick: int) -> bool:
    """Whether every body's action time at ``tick`` is >= 0 (``(at.times(tick) >= 0).all()``)
    without computing them all: the body that lags most (its offset the largest, kept per
    offsets array in ``st``) decides, subtraction being monotonic; with per-body speeds that
    suffices when it has started at the anchor (times only grow since), else every time is
    computed."""
    off = at.offsets
    if st.latest is None or st.latest[0] is not off:
        st.latest = (off, float(off.max()) if off.size else -math.inf)
    base, anchor, elapsed = at.clock(tick)
    latest = st.latest[1]
    if at.scales is None:
        return base - latest >= 0.0
    if anchor - latest >= 0.0 and elapsed >= 0.0:
        return True
    return bool((at.times(tick) >= 0.0).all())


def _identity_quats(n: int) -> np.ndarray:
    q = np.zeros((n, 4))
    q[:, 3] = 1.0
    return q


class BlendJob(RootJob):
    """The root stage of several actions applying their root channels (a crossfade) in the numba
    kernels, for bodies in chunks (:meth:`RootStage.job`): per chunk each channel's deltas
    (:func:`~varteng.runtime._root_jit.step_track` given a delta array), then their blend
    (:func:`~varteng.runtime._root_jit.blend_roots`)."""

    __slots__ = ("states", "calls", "blend", "deltas")

    def __init__(self, stage: RootStage, handles, states: list, calls: list, blend: tuple):
        super().__init__(stage, handles, None)
        _root_jit = _kernels()

        self.states = states
        self.calls = calls
        self.blend = blend
        self.deltas: Any = _root_jit.step_track  # with a (B, 3) delta array: the deltas only
        self.kernel = _root_jit.blend_roots

    def run(self, b0: int, b1: int) -> None:
        for args in self.calls:
            self.deltas(*args, b0, b1)
        self.kernel(*self.blend, b0, b1)

    def finish(self) -> None:
        stage = self.stage
        stage._begin(self.handles)  # noqa: SLF001 - the stage's own job
        lifts = self.blend[3]
        for a, st in enumerate(self.states):
            st.lift, st.tilt = lifts[a].copy(), None  # what a re-evaluation of this tick blends
        stage.fresh[:] = False
        stage._changed()  # noqa: SLF001
