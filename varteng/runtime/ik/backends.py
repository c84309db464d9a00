"""The two IK backends and the component kinematics they both run.

**Two backends, one code.** The kernels are written on components (``x, y, z`` as separate
values) with plain arithmetic, so the same function runs on Python floats for one body (no numpy
call overhead: a DOF costs a microsecond or two) and on ``(B,)`` float64 arrays for a batch. Both
backends do the same IEEE operations (``math``'s ``sin``/``cos``/``sqrt`` agree with numpy's;
``atan2`` does not always, so one body calls numpy's), so a batch gives the same numbers as solving
its bodies one by one.

Transforms are 12-tuples ``(r00, r01, r02, r10, r11, r12, r20, r21, r22, tx, ty, tz)`` acting on
column vectors; ``None`` stands for the identity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton

TAU = 2.0 * math.pi
IDENT = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


# -- backends --------------------------------------------------------------------------------------
class _Scalar:
    """Python floats: one body."""

    batched = False
    sqrt = staticmethod(math.sqrt)
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)

    @staticmethod
    def atan2(y: float, x: float) -> float:
        # numpy's arctan2 and libm's differ in the last bit now and then; sin, cos and sqrt agree
        return float(np.arctan2(y, x))

    @staticmethod
    def where(c, a, b):
        return a if c else b

    @staticmethod
    def clip(x, lo, hi):
        return lo if x < lo else (hi if x > hi else x)

    @staticmethod
    def maximum(a, b):
        return a if a > b else b

    @staticmethod
    def minimum(a, b):
        return a if a < b else b

    @staticmethod
    def interp(x: float, xs: list[float], ys: list[float]) -> float:
        """``np.interp`` on a uniform grid over [0, 1] with a power-of-two step, reproduced
        operation for operation (same slope and rounding), for ``x`` in [0, 1]."""
        n = len(xs) - 1
        j = int(x * n)
        if j >= n:
            return ys[n]
        if xs[j] == x:
            return ys[j]
        slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
        return slope * (x - xs[j]) + ys[j]


class _Array:
    """float64 arrays of shape (B,): a batch of bodies."""

    batched = True
    sqrt = staticmethod(np.sqrt)
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    atan2 = staticmethod(np.arctan2)
    where = staticmethod(np.where)
    maximum = staticmethod(np.maximum)
    minimum = staticmethod(np.minimum)

    @staticmethod
    def clip(x, lo, hi):
        return np.minimum(np.maximum(x, lo), hi)

    @staticmethod
    def interp(x, xs, ys):
        return np.interp(x, xs, ys)


SCALAR = _Scalar()
ARRAY = _Array()


# -- transforms on components ----------------------------------------------------------------------
def compose(A, B):
    """``A @ B`` of two 12-tuple transforms."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8, ax, ay, az = A
    b0, b1, b2, b3, b4, b5, b6, b7, b8, bx, by, bz = B
    return (a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8,
            a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8,
            a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8,
            a0 * bx + a1 * by + a2 * bz + ax, a3 * bx + a4 * by + a5 * bz + ay,
            a6 * bx + a7 * by + a8 * bz + az)


def transform_point(A, x, y, z):
    """``A @ (x, y, z, 1)`` → (x, y, z)."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8, ax, ay, az = A
    return (a0 * x + a1 * y + a2 * z + ax, a3 * x + a4 * y + a5 * z + ay, a6 * x + a7 * y + a8 * z + az)


def matrix_tuple(m: np.ndarray) -> tuple[float, ...] | None:
    """A (4, 4) matrix as a 12-tuple of floats, or None if it is the identity."""
    m = np.asarray(m, dtype=np.float64)
    if np.array_equal(m, np.eye(4)):
        return None
    return tuple(float(v) for v in m[:3, :3].ravel()) + tuple(float(v) for v in m[:3, 3])


def tuple_matrix(T) -> np.ndarray:
    """A 12-tuple of (B,) arrays or floats as (B, 4, 4) (or (4, 4)) matrices."""
    T = [np.asarray(v, dtype=np.float64) for v in T]
    shape = np.broadcast_shapes(*(v.shape for v in T))
    m = np.zeros(shape + (4, 4))
    for i in range(9):
        m[..., i // 3, i % 3] = T[i]
    for i in range(3):
        m[..., i, 3] = T[9 + i]
    m[..., 3, 3] = 1.0
    return m


@dataclass(frozen=True)
class DofGeom:
    """One DOF as the chain FK needs it: ``kind`` 0/1/2 for an axis along ±x/±y/±z (``sign``),
    3 for any other axis; ``centre`` (metres, parent-offset frame); ``evo`` the four evoluta
    control points or None; angle = ``lo + p * span`` (radians)."""

    index: int
    kind: int
    sign: float
    axis: tuple[float, float, float]
    centre: tuple[float, float, float]
    evo: tuple[tuple[float, float, float], ...] | None
    lo: float
    span: float


def _xyz(v) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def dof_geoms(sk: Skeleton) -> list[DofGeom]:
    out = []
    for d in range(sk.n_dofs):
        a = sk.axis[d]
        kind, sign = 3, 1.0
        for k in range(3):
            if abs(abs(a[k]) - 1.0) < 1e-15 and np.count_nonzero(a) == 1:
                kind, sign = k, float(np.sign(a[k]))
        evo = tuple(_xyz(row) for row in sk.evoluta[d]) if sk.has_evoluta[d] else None
        out.append(DofGeom(d, kind, sign, _xyz(a), _xyz(sk.centre[d]), evo, float(sk.lo[d]),
                           float(sk.hi[d] - sk.lo[d])))
    return out


def dof_centre(g: DofGeom, p):
    """World-free centre of DOF ``g`` at normalised position ``p`` (evoluta included)."""
    cx, cy, cz = g.centre
    if g.evo is None:
        return cx, cy, cz
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = g.evo
    u = 1.0 - p
    b0, b1, b2, b3 = u * u * u, 3.0 * u * u * p, 3.0 * u * p * p, p * p * p
    return (cx + b0 * x0 + b1 * x1 + b2 * x2 + b3 * x3, cy + b0 * y0 + b1 * y1 + b2 * y2 + b3 * y3,
            cz + b0 * z0 + b1 * z1 + b2 * z2 + b3 * z3)


def dof_centre_rate(g: DofGeom, p):
    """d(centre)/d(angle) of an evoluta DOF at position ``p`` (metres per radian)."""
    assert g.evo is not None
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = g.evo
    u = 1.0 - p
    k = 3.0 / g.span
    d0, d1, d2 = k * u * u, k * 2.0 * u * p, k * p * p
    return (d0 * (x1 - x0) + d1 * (x2 - x1) + d2 * (x3 - x2),
            d0 * (y1 - y0) + d1 * (y2 - y1) + d2 * (y3 - y2),
            d0 * (z1 - z0) + d1 * (z2 - z1) + d2 * (z3 - z2))


def apply_dof(F, g: DofGeom, p, bk):
    """``F @ A(p)`` for DOF ``g`` at normalised position ``p`` (already in [0, 1]).

    Returns ``(F @ A, w, P)``: the frame after the DOF, its world axis ``w`` and world pivot ``P``
    (each a 3-tuple)."""
    f0, f1, f2, f3, f4, f5, f6, f7, f8, fx, fy, fz = F
    cx, cy, cz = dof_centre(g, p)
    Px = f0 * cx + f1 * cy + f2 * cz + fx
    Py = f3 * cx + f4 * cy + f5 * cz + fy
    Pz = f6 * cx + f7 * cy + f8 * cz + fz
    th = g.lo + p * g.span
    c = bk.cos(th)
    s = bk.sin(th)
    kind = g.kind
    if kind == 0:  # rotation about ±x: columns 1 and 2 turn
        sg = g.sign
        s = s * sg
        n0, n3, n6 = f0, f3, f6
        n1, n4, n7 = c * f1 + s * f2, c * f4 + s * f5, c * f7 + s * f8
        n2, n5, n8 = c * f2 - s * f1, c * f5 - s * f4, c * f8 - s * f7
        w = (sg * f0, sg * f3, sg * f6)
    elif kind == 1:  # about ±y: columns 0 and 2
        sg = g.sign
        s = s * sg
        n1, n4, n7 = f1, f4, f7
        n0, n3, n6 = c * f0 - s * f2, c * f3 - s * f5, c * f6 - s * f8
        n2, n5, n8 = s * f0 + c * f2, s * f3 + c * f5, s * f6 + c * f8
        w = (sg * f1, sg * f4, sg * f7)
    elif kind == 2:  # about ±z: columns 0 and 1
        sg = g.sign
        s = s * sg
        n2, n5, n8 = f2, f5, f8
        n0, n3, n6 = c * f0 + s * f1, c * f3 + s * f4, c * f6 + s * f7
        n1, n4, n7 = c * f1 - s * f0, c * f4 - s * f3, c * f7 - s * f6
        w = (sg * f2, sg * f5, sg * f8)
    else:  # Rodrigues: R = c I + s K + (1 - c) a aᵀ
        ax, ay, az = g.axis
        o = 1.0 - c
        r0, r1, r2 = c + o * ax * ax, o * ax * ay - s * az, o * ax * az + s * ay
        r3, r4, r5 = o * ax * ay + s * az, c + o * ay * ay, o * ay * az - s * ax
        r6, r7, r8 = o * ax * az - s * ay, o * ay * az + s * ax, c + o * az * az
        n0, n1, n2 = f0 * r0 + f1 * r3 + f2 * r6, f0 * r1 + f1 * r4 + f2 * r7, f0 * r2 + f1 * r5 + f2 * r8
        n3, n4, n5 = f3 * r0 + f4 * r3 + f5 * r6, f3 * r1 + f4 * r4 + f5 * r7, f3 * r2 + f4 * r5 + f5 * r8
        n6, n7, n8 = f6 * r0 + f7 * r3 + f8 * r6, f6 * r1 + f7 * r4 + f8 * r7, f6 * r2 + f7 * r5 + f8 * r8
        w = (f0 * ax + f1 * ay + f2 * az, f3 * ax + f4 * ay + f5 * az, f6 * ax + f7 * ay + f8 * az)
    # the pivot stays put: t = P - R' c
    tx = Px - (n0 * cx + n1 * cy + n2 * cz)
    ty = Py - (n3 * cx + n4 * cy + n5 * cz)
    tz = Pz - (n6 * cx + n7 * cy + n8 * cz)
    return (n0, n1, n2, n3, n4, n5, n6, n7, n8, tx, ty, tz), w, (Px, Py, Pz)


def rotate_about(x, y, z, w, P, c, s):
    """The point (x, y, z) rotated about the line through ``P`` along unit ``w`` by the angle of
    cosine ``c`` and sine ``s`` (Rodrigues)."""
    wx, wy, wz = w
    px, py, pz = P
    ux, uy, uz = x - px, y - py, z - pz
    k = (wx * ux + wy * uy + wz * uz) * (1.0 - c)
    return (px + ux * c + (wy * uz - wz * uy) * s + wx * k,
            py + uy * c + (wz * ux - wx * uz) * s + wy * k,
            pz + uz * c + (wx * uy - wy * ux) * s + wz * k)
