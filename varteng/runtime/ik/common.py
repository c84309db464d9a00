"""What every IK solver shares: the compiled chain, the lean chain-only forward kinematics, effector
points, limits, the result type and the loop that runs a solver over one body or a batch.

**The DOF model.** As in :mod:`varteng.scene.fk`: a joint's world matrix is
``world[parent] @ offset @ A(dof1) @ A(dof2) @ A(dof3)``, each ``A`` a rotation by
``lo + p * (hi - lo)`` radians about the line through the DOF's centre (plus its evoluta ``B(p)``)
along its axis. A solver moves only the *movable* DOFs: those of the chain's joints whose range is
not empty. Everything else on the way from the root to an effector is folded, once per solve, into
fixed transforms, so an iteration computes only the chain (a few DOFs) and never the whole body.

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
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...errors import UnknownNameError, VartengError

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton

TAU = 2.0 * math.pi
IDENT = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
# a solve stops when an iteration lowers what it minimises (a sum of squared errors) by no more than
# this fraction: the target is unreachable (or reached as well as the limits allow), and more
# iterations would change nothing that matters
STALL = 1e-12
# ... or when the last WINDOW iterations together lowered it by less than PROGRESS (a fraction): a
# local minimum against the limits, or a crawl that would not reach the tolerance in time (a
# restart from elsewhere does better), or the closest pose to an unreachable target, found to well
# under a millimetre
WINDOW, PROGRESS = 4, 1e-3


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


def dof_geoms(sk: Skeleton) -> list[DofGeom]:
    out = []
    for d in range(sk.n_dofs):
        a = sk.axis[d]
        kind, sign = 3, 1.0
        for k in range(3):
            if abs(abs(a[k]) - 1.0) < 1e-15 and np.count_nonzero(a) == 1:
                kind, sign = k, float(np.sign(a[k]))
        evo = tuple(tuple(float(v) for v in row) for row in sk.evoluta[d]) if sk.has_evoluta[d] else None
        out.append(DofGeom(d, kind, sign, tuple(float(v) for v in a), tuple(float(v) for v in sk.centre[d]),
                           evo, float(sk.lo[d]), float(sk.hi[d] - sk.lo[d])))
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


# -- the compiled chain ----------------------------------------------------------------------------
class Chain:
    """Which DOFs an IK solve may move and where its effectors hang, compiled once per skeleton,
    effector set and joint list (see :func:`get_chain`, which caches them).

    ``movable`` (n,) pose indices of the DOFs that may move, ascending (parents first);
    ``geoms[i]`` their :class:`DofGeom`; ``affects[i]`` the effectors DOF ``i`` moves;
    ``effector_joints`` (K,) and ``points`` (K, 3): each effector's joint and its point in that
    joint's local frame (what its world matrix maps); ``reach`` a length scale (metres): the sum
    of the distances between consecutive pivots and effectors at rest.
    """

    def __init__(self, sk: Skeleton, effectors: tuple[tuple[int, tuple[float, float, float]], ...],
                 joints: tuple[int, ...]):
        self.sk = sk
        geoms_all = _skeleton_cache(sk)["geoms"]
        self.effector_joints = tuple(j for j, _ in effectors)
        self.points = tuple(pt for _, pt in effectors)
        ancestors = [set(_path(sk, j)) for j in self.effector_joints]
        path = sorted(set().union(*ancestors))
        on_path = set(path)
        for j in joints:
            if j not in on_path:
                names = ", ".join(f"'{sk.joint_names[e]}'" for e in self.effector_joints)
                raise VartengError(f"joint '{sk.joint_names[j]}' is in the IK chain but does not move the "
                                   f"effector {names} (it is not one of its ancestors)")
        chain_set = set(joints)
        self.joints = tuple(sorted(chain_set))
        movable: list[int] = []
        self.ops: list[tuple[int, int, Any, list[tuple[DofGeom, int]]]] = []
        for j in path:
            dofs = []
            for d in sk.joint_dofs[j]:
                if d < 0:
                    continue
                g = geoms_all[int(d)]
                slot = -1
                if j in chain_set and g.span > 0:
                    slot = len(movable)
                    movable.append(int(d))
                dofs.append((g, slot))
            self.ops.append((j, int(sk.parent[j]), matrix_tuple(sk.offset[j]), dofs))
        if not movable:
            raise VartengError("the IK chain has no DOF that can move (joints "
                               + ", ".join(f"'{sk.joint_names[j]}'" for j in self.joints) + ")")
        for k, j in enumerate(self.effector_joints):
            if not (ancestors[k] & {int(sk.dof_joint[d]) for d in movable}):
                raise VartengError(f"no joint of the IK chain moves effector '{sk.joint_names[j]}'")
        self.movable = np.asarray(movable, dtype=np.int64)
        self.n = len(movable)
        self.K = len(self.effector_joints)
        self.geoms = [geoms_all[d] for d in movable]
        self.lo = [g.lo for g in self.geoms]
        self.span = [g.span for g in self.geoms]
        self.hi = [g.lo + g.span for g in self.geoms]
        self.affects = [tuple(k for k in range(self.K) if int(sk.dof_joint[d]) in ancestors[k])
                        for d in movable]
        self.evoluta = [g.evo is not None for g in self.geoms]
        # coupled limits whose constrained DOF moves: (slot, other slot or -1, other pose index, tables)
        slot_of = {d: i for i, d in enumerate(movable)}
        tables = _skeleton_cache(sk)["modifier_tables"]
        self.coupled: list[tuple[int, int, int, tuple]] = []
        for (d, o, _), tab in zip(sk.modifiers, tables, strict=True):
            if d in slot_of:
                self.coupled.append((slot_of[d], slot_of.get(o, -1), o, tab))
        self.coupled_slot = {c[0]: c for c in self.coupled}
        self.reach = self._reach()

    def _reach(self) -> float:
        sk = self.sk
        rest = sk.rest_world() if sk.n_joints else None
        pts = []
        for d in self.movable:
            j = int(sk.dof_joint[d])
            par = int(sk.parent[j])
            W = rest[par] if par >= 0 else np.eye(4)
            pts.append((W @ sk.offset[j] @ np.append(sk.centre[d], 1.0))[:3])
        total = 0.0
        for k, j in enumerate(self.effector_joints):
            e = (rest[j] @ np.append(self.points[k], 1.0))[:3]
            chain_pts = [pts[i] for i in range(self.n) if k in self.affects[i]] + [e]
            links = zip(chain_pts[:-1], chain_pts[1:], strict=True)
            total = max(total, float(sum(np.linalg.norm(b - a) for a, b in links)))
        return total if total > 0 else 1.0

    # -- per solve ---------------------------------------------------------------------------------
    def setup(self, pose_cols, bk) -> tuple[list, list]:
        """Fold the fixed DOFs of ``pose_cols`` (per pose index a float or a (B,) array, already
        clamped) into transforms: returns ``(steps, q)``, ``steps[i] = (src, G)`` (the frame before
        movable DOF i is ``after[src] @ G``, src -1 for the world; G None for the identity) and
        ``q[k]`` effector k's point in the frame after its last movable DOF."""
        out: dict[int, tuple[int, Any]] = {}
        steps: list = [None] * self.n
        for j, par, off, dofs in self.ops:
            src, G = out[par] if par >= 0 else (-1, None)
            if off is not None:
                G = off if G is None else compose(G, off)
            for g, slot in dofs:
                if slot >= 0:
                    steps[slot] = (src, G)
                    src, G = slot, None
                else:
                    G = apply_dof(IDENT if G is None else G, g, pose_cols[g.index], bk)[0]
            out[j] = (src, G)
        q = []
        for k, j in enumerate(self.effector_joints):
            src, G = out[j]
            x, y, z = self.points[k]
            q.append((src, (x, y, z) if G is None else transform_point(G, x, y, z), G))
        return steps, q

    def fk(self, steps, q, p, bk):
        """Chain forward kinematics at movable positions ``p`` (list of n floats or arrays).

        Returns ``(W, P, E, Fin, Fout)``: per movable DOF its world axis and pivot (3-tuples) and
        the frames before and after it (12-tuples); per effector its world position (list)."""
        n = self.n
        W = [None] * n
        P = [None] * n
        Fin = [None] * n
        Fout = [None] * n
        geoms = self.geoms
        for i in range(n):
            src, G = steps[i]
            if src < 0:
                F = IDENT if G is None else G
            else:
                F = Fout[src] if G is None else compose(Fout[src], G)
            Fin[i] = F
            Fout[i], W[i], P[i] = apply_dof(F, geoms[i], p[i], bk)
        E = [list(transform_point(Fout[src], *pt)) for src, pt, _ in q]
        return W, P, E, Fin, Fout

    def effector_frames(self, q, Fout) -> list:
        """World frames (12-tuples) of the effectors' joints after :meth:`fk`."""
        return [Fout[src] if G is None else compose(Fout[src], G) for src, _, G in q]

    def limits(self, i: int, p, bk, pose_cols):
        """Angle limits (radians) of movable DOF ``i`` given movable positions ``p`` and the
        start pose's columns ``pose_cols`` (coupled limits use the other DOF's current position)."""
        lo, hi = self.lo[i], self.hi[i]
        c = self.coupled_slot.get(i)
        if c is None:
            return lo, hi
        _, o_slot, o_idx, (xs, ylo, yhi) = c
        x = p[o_slot] if o_slot >= 0 else pose_cols[o_idx]
        clo = bk.maximum(lo, bk.interp(x, xs, ylo))
        chi = bk.minimum(hi, bk.interp(x, xs, yhi))
        return clo, bk.maximum(chi, clo)

    def reclamp(self, p, bk, pose_cols) -> None:
        """Clamp the coupled DOFs of ``p`` in place to the limits their partners now allow."""
        for i, *_ in self.coupled:
            lo, hi = self.limits(i, p, bk, pose_cols)
            th = bk.clip(self.lo[i] + p[i] * self.span[i], lo, hi)
            p[i] = bk.clip((th - self.lo[i]) / self.span[i], 0.0, 1.0)


def _path(sk: Skeleton, j: int) -> list[int]:
    out = []
    while j >= 0:
        out.append(j)
        j = int(sk.parent[j])
    return out[::-1]


_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _skeleton_cache(sk: Skeleton) -> dict:
    c = _CACHE.get(sk)
    if c is None:
        grid = np.linspace(0.0, 1.0, 1025)
        tabs = []
        for (xs, ylo, yhi) in sk._modifier_tables:
            tabs.append((xs.tolist(), ylo.tolist(), yhi.tolist()))
        assert all(np.array_equal(t[0], grid) for t in sk._modifier_tables)
        c = {"geoms": dof_geoms(sk), "modifier_tables": tabs, "chains": {}, "rest": None}
        _CACHE[sk] = c
    return c


def get_chain(sk: Skeleton, effectors, joints) -> Chain:
    """The :class:`Chain` of ``effectors`` ((joint index, local point) pairs) moved by ``joints``
    (indices), cached on the skeleton."""
    key = (tuple(effectors), tuple(sorted(set(joints))))
    cache = _skeleton_cache(sk)["chains"]
    ch = cache.get(key)
    if ch is None:
        ch = Chain(sk, key[0], key[1])
        if len(cache) > 256:
            cache.clear()
        cache[key] = ch
    return ch


# -- names, points, chains -------------------------------------------------------------------------
def joint_id(sk: Skeleton, joint: str | int) -> int:
    if isinstance(joint, (int, np.integer)):
        j = int(joint)
        if not 0 <= j < sk.n_joints:
            raise UnknownNameError(f"no joint number {j} (the skeleton has {sk.n_joints})")
        return j
    return sk.joint_index(joint)


def rest_world(sk: Skeleton) -> np.ndarray:
    c = _skeleton_cache(sk)
    if c["rest"] is None:
        c["rest"] = sk.forward(sk.rest_pose())
    return c["rest"]


def effector_point(sk: Skeleton, joint: str | int) -> np.ndarray:
    """The default effector point of ``joint`` in rest coordinates (metres, (3,)): the pivot of
    its first DOF (a hand's wrist, a foot's ankle) where the body stands in its rest pose. A joint
    without DOFs gives its origin."""
    j = joint_id(sk, joint)
    W = rest_world(sk)
    d = int(sk.joint_dofs[j, 0])
    if d < 0:
        return W[j, :3, 3].copy()
    par = int(sk.parent[j])
    base = (W[par] if par >= 0 else np.eye(4)) @ sk.offset[j]
    g = _skeleton_cache(sk)["geoms"][d]
    c = np.array(dof_centre(g, float(sk.rest[d])))
    return (base @ np.append(c, 1.0))[:3]


def local_point(sk: Skeleton, joint: int, point) -> tuple[float, float, float]:
    """A point given in rest coordinates as coordinates in ``joint``'s local frame."""
    x = effector_point(sk, joint) if point is None else np.asarray(point, dtype=np.float64).reshape(3)
    W = rest_world(sk)[joint]
    R, t = W[:3, :3], W[:3, 3]
    loc = np.linalg.solve(R, x - t)
    return (float(loc[0]), float(loc[1]), float(loc[2]))


def default_chain(sk: Skeleton, joint: int, up_to: int | None = None) -> list[int]:
    """Joints from ``joint``'s parent up to the root (the hip), or only the ``up_to`` nearest."""
    out = _path(sk, joint)[:-1][::-1]
    return out if up_to is None else out[:up_to]


def chain_ids(sk: Skeleton, chain, effector_joints: list[int], up_to: int | None = None) -> list[int]:
    if chain is None:
        ids: set[int] = set()
        for j in effector_joints:
            ids.update(default_chain(sk, j, up_to))
        return sorted(ids)
    if isinstance(chain, (str, int, np.integer)):
        chain = [chain]
    return sorted({joint_id(sk, c) for c in chain})


# -- poses and targets -----------------------------------------------------------------------------
def as_pose(sk: Skeleton, pose) -> np.ndarray:
    """``pose`` as a new float64 (n_dofs,) or (B, n_dofs) array, clamped as FK clamps it."""
    if pose is None:
        pose = sk.rest_pose()
    p = np.asarray(pose, dtype=np.float64)
    if p.ndim not in (1, 2) or p.shape[-1] != sk.n_dofs:
        raise VartengError(f"an IK pose must have shape ({sk.n_dofs},) or (bodies, {sk.n_dofs}), "
                           f"not {p.shape}")
    if not np.isfinite(p).all():
        raise VartengError("the IK start pose has NaN or infinite positions")
    return clamp_pose(sk, p)


def clamp_pose(sk: Skeleton, pose: np.ndarray) -> np.ndarray:
    """A copy of ``pose`` in [0, 1] and within the coupled limits (what :meth:`Skeleton.clamp`
    allows, without touching a DOF that is already inside: its value stays bit for bit)."""
    p = np.minimum(np.maximum(pose, 0.0), 1.0)
    if not sk.modifiers:
        return p
    tables = _skeleton_cache(sk)["modifier_tables"]
    lo_s, hi_s = sk.lo, sk.hi
    if p.ndim == 1:
        x = p.tolist()  # limits from the clipped pose, before any DOF moves (as Skeleton.clamp)
        for (d, o, _), (xs, ylo, yhi) in zip(sk.modifiers, tables, strict=True):
            lo, span = float(lo_s[d]), float(hi_s[d] - lo_s[d])
            clo = max(lo, SCALAR.interp(x[o], xs, ylo))
            chi = max(min(float(hi_s[d]), SCALAR.interp(x[o], xs, yhi)), clo)
            ang = lo + x[d] * span
            if (ang < clo or ang > chi) and span > 0:
                p[d] = SCALAR.clip((SCALAR.clip(ang, clo, chi) - lo) / span, 0.0, 1.0)
        return p
    x = p.copy()
    for (d, o, _), (xs, ylo, yhi) in zip(sk.modifiers, tables, strict=True):
        lo, span = float(lo_s[d]), float(hi_s[d] - lo_s[d])
        clo = np.maximum(lo, np.interp(x[:, o], xs, ylo))
        chi = np.maximum(np.minimum(float(hi_s[d]), np.interp(x[:, o], xs, yhi)), clo)
        ang = lo + x[:, d] * span
        bad = (ang < clo) | (ang > chi)
        if bad.any() and span > 0:
            fixed = ARRAY.clip((ARRAY.clip(ang, clo, chi) - lo) / span, 0.0, 1.0)
            p[:, d] = np.where(bad, fixed, x[:, d])
    return p


def as_points(x, batch: int | None, what: str) -> np.ndarray:
    """A (3,) or (B, 3) float64 array of world points, broadcast to ``batch`` bodies if given."""
    a = np.asarray(x, dtype=np.float64)
    if a.shape[-1:] != (3,) or a.ndim > 2:
        raise VartengError(f"{what} must be x, y, z (shape (3,) or (bodies, 3)), not shape {a.shape}")
    if not np.isfinite(a).all():
        raise VartengError(f"{what} has NaN or infinite coordinates")
    if batch is None:
        if a.ndim == 2:
            raise VartengError(f"{what} has {a.shape[0]} rows but the pose is one body")
        return a
    if a.ndim == 2 and a.shape[0] != batch:
        raise VartengError(f"{what} has {a.shape[0]} rows for {batch} bodies")
    return np.broadcast_to(a, (batch, 3))


# -- result ----------------------------------------------------------------------------------------
@dataclass
class IKResult:
    """What a solve returns.

    ``pose``: the solved normalised pose, the shape of the start pose ((n_dofs,) or (B, n_dofs));
    only the chain's DOFs differ from the start pose (after clamping it to its limits).
    ``error``: the true distance (metres) from the effector to its target after solving, by FK of
    ``pose`` (with several effectors: the largest); a float, or (B,) for a batch.
    ``errors``: per effector, (K,) or (B, K). ``iterations``: iterations used (int or (B,)).
    ``reached``: ``error <= tol`` (and the orientation within ``rot_tol`` when one was asked).
    ``rot_error``: radians, when an orientation target was given, else None.
    An unreachable target is not an error: ``pose`` is then the closest pose found.
    """

    pose: np.ndarray
    error: Any
    errors: np.ndarray
    iterations: Any
    reached: Any
    method: str
    rot_error: Any = None

    def __repr__(self) -> str:
        if np.ndim(self.error) == 0:
            return (f"<IKResult {self.method} error {float(self.error):.3g} m after {int(self.iterations)} "
                    f"iterations, {'reached' if self.reached else 'not reached'}>")
        worst = float(np.max(self.error, initial=0.0))
        return (f"<IKResult {self.method} {len(self.error)} bodies, max error {worst:.3g} m, "
                f"{int(np.count_nonzero(self.reached))} reached>")


# -- the loop --------------------------------------------------------------------------------------
class Body:
    """The per-solve state of one body (floats) or a batch (arrays of shape (B,)): the chain's
    fixed transforms, effector points, targets, weights and the movable positions ``p``. Solvers
    keep their own extra state in attributes; :meth:`take` keeps the bodies of a mask (batch)."""

    def __init__(self, chain: Chain, bk, pose_cols, targets, weights, **extra):
        self.chain = chain
        self.bk = bk
        # only the columns coupled limits read stay (a batch copies what it keeps)
        self.pose_cols = {c[2]: pose_cols[c[2]] for c in chain.coupled if c[1] < 0}
        self.steps, self.q = chain.setup(pose_cols, bk)
        self.p = [pose_cols[d] for d in chain.movable]
        self.T = targets  # per effector (x, y, z)
        self.w = weights  # per effector, floats
        self.__dict__.update(extra)
        self.fkc = None  # cached FK of p: (W, P, E, Fin, Fout)

    def fk(self):
        if self.fkc is None:
            self.fkc = self.chain.fk(self.steps, self.q, self.p, self.bk)
        return self.fkc

    def errors(self, E) -> list:
        sqrt = self.bk.sqrt
        out = []
        for (ex, ey, ez), (tx, ty, tz) in zip(E, self.T, strict=True):
            dx, dy, dz = ex - tx, ey - ty, ez - tz
            out.append(sqrt(dx * dx + dy * dy + dz * dz))
        return out

    def take(self, m: np.ndarray) -> Body:
        b = object.__new__(Body)
        b.__dict__.update({k: _take(v, m) for k, v in self.__dict__.items()})
        return b


def _take(x, m):
    if isinstance(x, np.ndarray) and x.ndim >= 1:
        return x[m]
    if isinstance(x, tuple):
        return tuple(_take(v, m) for v in x)
    if isinstance(x, list):
        return [_take(v, m) for v in x]
    if isinstance(x, dict):
        return {k: _take(v, m) for k, v in x.items()}
    return x


def run(body: Body, step, score, tol: float, max_iter):
    """Iterate ``step(body)`` until every body's error is <= ``tol``, stalls, or ``max_iter``.

    ``score(body)`` returns ``(err, errors, extra, obj)`` for the current ``body.p``: ``err`` the
    stopping error (float or (B,); done when <= ``tol``), ``errors`` per effector (list),
    ``extra`` anything else to report (or None) and ``obj`` what the solver minimises (the
    weighted sum of squared errors): the best pose is the one of least ``obj``, and a body
    stalls when an iteration lowers its best ``obj`` by no more than the fraction ``STALL``, or
    ``WINDOW`` iterations by less than ``PROGRESS``.
    ``max_iter`` is an int, or for a batch one per body. Returns per body (floats, or (B,)
    arrays in original order): the best positions seen (list of n), err, errors, extra,
    iterations and obj. A batch drops bodies that are done once fewer than half of those it
    carries still run, so a few slow bodies do not make everyone pay.
    """
    bk = body.bk
    rel = STALL
    if not bk.batched:
        best = None
        hist: list[float] = []
        for it in range(max_iter + 1):
            err, errs, extra, obj = score(body)
            stalled = False
            if best is None or obj < best[5]:
                stalled = best is not None and best[5] - obj <= rel * best[5]
                best = (list(body.p), err, errs, extra, it, obj)
            else:
                stalled = True
            hist.append(best[5])
            if it >= WINDOW and best[5] > (1.0 - PROGRESS) * hist[it - WINDOW]:
                stalled = True
            if err <= tol or it == max_iter or stalled:
                break
            step(body)
        p, err, errs, extra, _, obj = best
        return p, err, errs, extra, it, obj

    B = len(body.p[0])
    K = body.chain.K
    idx = np.arange(B)
    limit = np.broadcast_to(np.asarray(max_iter, dtype=np.int64), (B,)).copy()
    out_p = [np.array(v, dtype=np.float64) for v in body.p]
    out_err, out_obj = np.zeros(B), np.zeros(B)
    out_errs = [np.zeros(B) for _ in range(K)]
    out_extra = None
    out_it = np.zeros(B, dtype=np.int64)
    live = np.ones(B, dtype=bool)
    best_p = [np.array(v, dtype=np.float64) for v in body.p]
    best_obj = np.full(B, np.inf)
    best_err = np.zeros(B)
    best_errs = [np.zeros(B) for _ in range(K)]
    best_extra = None
    hist = np.full((WINDOW, B), np.inf)  # best obj of the last WINDOW iterations, as a ring
    for it in range(int(limit.max(initial=0)) + 1):
        err, errs, extra, obj = score(body)
        first = np.isinf(best_obj)
        better = obj < best_obj
        stalled = ~better | (~first & (best_obj - obj <= rel * best_obj))
        for i in range(body.chain.n):
            best_p[i] = np.where(better, body.p[i], best_p[i])
        for k in range(K):
            best_errs[k] = np.where(better, errs[k], best_errs[k])
        if extra is not None:
            best_extra = extra if best_extra is None else np.where(better, extra, best_extra)
            if out_extra is None:
                out_extra = np.zeros(B)
        best_err = np.where(better, err, best_err)
        best_obj = np.where(better, obj, best_obj)
        if it >= WINDOW:
            stalled |= best_obj > (1.0 - PROGRESS) * hist[it % WINDOW]
        hist[it % WINDOW] = best_obj
        fin = live & ((err <= tol) | stalled | (it >= limit))
        if fin.any():
            dst = idx[fin]
            for i in range(body.chain.n):
                out_p[i][dst] = best_p[i][fin]
            for k in range(K):
                out_errs[k][dst] = best_errs[k][fin]
            out_err[dst] = best_err[fin]
            out_obj[dst] = best_obj[fin]
            if best_extra is not None:
                out_extra[dst] = best_extra[fin]
            out_it[dst] = it
            live &= ~fin
            n_live = int(np.count_nonzero(live))
            if n_live == 0:
                break
            if n_live * 2 < len(live):
                body = body.take(live)
                idx = idx[live]
                best_p = [v[live] for v in best_p]
                best_errs = [v[live] for v in best_errs]
                best_err, best_obj, limit = best_err[live], best_obj[live], limit[live]
                hist = hist[:, live]
                if best_extra is not None:
                    best_extra = best_extra[live]
                live = live[live]
        step(body)
    return out_p, out_err, out_errs, out_extra, out_it, out_obj


def halton(i: int, n: int) -> list[float]:
    """The ``i``-th point (i >= 1) of the Halton sequence in [0, 1]ⁿ (bases: the first n primes)."""
    primes: list[int] = []
    k = 2
    while len(primes) < n:
        if all(k % q for q in primes if q * q <= k):
            primes.append(k)
        k += 1
    out = []
    for b in primes:
        f, r, j = 1.0, 0.0, i
        while j > 0:
            f /= b
            r += f * (j % b)
            j //= b
        out.append(r)
    return out


def multistart(body: Body, make, tol: float, max_iter: int, restarts: int, cap: int | None = None):
    """:func:`run` from the start pose, then — for the bodies still above ``tol`` (stuck in a
    local minimum against the limits, or converging slowly) — again from up to ``restarts`` other
    starts of the chain (points of the Halton sequence over its positions, the same on every
    call, so the solve stays deterministic), keeping each body's best result.

    ``make(body)`` prepares a solver on a body and returns ``(step, score)``. ``max_iter`` bounds
    the iterations of all attempts together, ``cap`` those of one attempt (default: all of them).
    Returns what :func:`run` does, iterations summed over the attempts."""
    cap = max_iter if cap is None else max(1, min(cap, max_iter))
    ch, bk = body.chain, body.bk
    step, score = make(body)
    p, err, errs, extra, its, obj = run(body, step, score, tol, cap)
    for r in range(1, restarts + 1):
        if not bk.batched:
            if err <= tol or its >= max_iter:
                break
            b = _fresh(body, halton(r, ch.n))
            st, sc = make(b)
            p2, err2, errs2, extra2, its2, obj2 = run(b, st, sc, tol, min(cap, max_iter - its))
            its += its2
            if obj2 < obj:
                p, err, errs, extra, obj = p2, err2, errs2, extra2, obj2
            continue
        m = np.flatnonzero((err > tol) & (its < max_iter))
        if m.size == 0:
            break
        b = body.take(m)
        b.p = [np.full(m.size, s) for s in halton(r, ch.n)]
        ch.reclamp(b.p, bk, b.pose_cols)
        b.fkc = None
        st, sc = make(b)
        p2, err2, errs2, extra2, its2, obj2 = run(b, st, sc, tol, np.minimum(cap, max_iter - its[m]))
        its[m] += its2
        better = obj2 < obj[m]
        sel = m[better]
        for i in range(ch.n):
            p[i][sel] = p2[i][better]
        for k in range(ch.K):
            errs[k][sel] = errs2[k][better]
        err[sel], obj[sel] = err2[better], obj2[better]
        if extra is not None:
            extra[sel] = extra2[better]
    return p, err, errs, extra, its


def _fresh(body: Body, seed: list[float]) -> Body:
    """A copy of one body's state with the chain's positions set to ``seed``."""
    b = object.__new__(Body)
    b.__dict__.update(body.__dict__)
    b.p = list(seed)
    body.chain.reclamp(b.p, body.bk, body.pose_cols)
    b.fkc = None
    return b
