"""Chain compilation: which DOFs an IK solve may move, the fixed transforms folded around them,
effector points, names, start poses and targets.

**The DOF model.** As in :mod:`varteng.scene.fk`: a joint's world matrix is
``world[parent] @ offset @ A(dof1) @ A(dof2) @ A(dof3)``, each ``A`` a rotation by
``lo + p * (hi - lo)`` radians about the line through the DOF's centre (plus its evoluta ``B(p)``)
along its axis. A solver moves only the *movable* DOFs: those of the chain's joints whose range is
not empty. Everything else on the way from the root to an effector is folded, once per solve, into
fixed transforms, so an iteration computes only the chain (a few DOFs) and never the whole body.
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING, Any

import numpy as np

from ...errors import UnknownNameError, VartengError
from .backends import IDENT, DofGeom, apply_dof, compose, dof_centre, dof_geoms, matrix_tuple, transform_point

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton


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
        geoms_all = skeleton_cache(sk)["geoms"]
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
        tables = skeleton_cache(sk)["modifier_tables"]
        self.coupled: list[tuple[int, int, int, tuple]] = []
        for (d, o, _), tab in zip(sk.modifiers, tables, strict=True):
            if d in slot_of:
                self.coupled.append((slot_of[d], slot_of.get(o, -1), o, tab))
        self.coupled_slot = {c[0]: c for c in self.coupled}
        # comfort ranges and rest angles (radians) of the movable DOFs, for the natural solves
        self.comfort_lo = [float(sk.comfort_lo[d]) for d in movable]
        self.comfort_hi = [float(sk.comfort_hi[d]) for d in movable]
        self.rest_angle = [float(sk.lo[d] + sk.rest[d] * (sk.hi[d] - sk.lo[d])) for d in movable]
        # the middle joint of the first effector's limb (an elbow, a knee: the effector joint's
        # parent) as (slot of its first movable DOF, slots that move its pivot), for a pole
        self.middle = self._middle()
        self.reach = self._reach()
        # what a solver derives from the chain once and keeps with it (two-bone: its Limb)
        self.solver_data: dict[str, Any] = {}

    def _middle(self) -> tuple[int, tuple[int, ...]] | None:
        sk = self.sk
        mid = int(sk.parent[self.effector_joints[0]])
        slots = [i for i, d in enumerate(self.movable) if int(sk.dof_joint[d]) == mid]
        if mid < 0 or not slots:
            return None
        above = set(_path(sk, mid)[:-1])
        movers = tuple(i for i, d in enumerate(self.movable) if int(sk.dof_joint[d]) in above)
        return (slots[0], movers) if movers else None

    def _reach(self) -> float:
        sk = self.sk
        rest = sk.rest_world() if sk.n_joints else np.zeros((0, 4, 4))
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


def skeleton_cache(sk: Skeleton) -> dict:
    c = _CACHE.get(sk)
    if c is None:
        grid = np.linspace(0.0, 1.0, 1025)
        tabs = []
        for (xs, ylo, yhi) in sk.modifier_tables:
            tabs.append((xs.tolist(), ylo.tolist(), yhi.tolist()))
        assert all(np.array_equal(t[0], grid) for t in sk.modifier_tables)
        c = {"geoms": dof_geoms(sk), "modifier_tables": tabs, "chains": {}, "rest": None}
        _CACHE[sk] = c
    return c


def get_chain(sk: Skeleton, effectors, joints) -> Chain:
    """The :class:`Chain` of ``effectors`` ((joint index, local point) pairs) moved by ``joints``
    (indices), cached on the skeleton."""
    key = (tuple(effectors), tuple(sorted(set(joints))))
    cache = skeleton_cache(sk)["chains"]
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
    c = skeleton_cache(sk)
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
    g = skeleton_cache(sk)["geoms"][d]
    c = np.array(dof_centre(g, float(sk.rest[d])))
    return (base @ np.append(c, 1.0))[:3]


def local_point(sk: Skeleton, joint: int, point) -> tuple[float, float, float]:
    """A point given in rest coordinates as coordinates in ``joint``'s local frame."""
    x = effector_point(sk, joint) if point is None else np.asarray(point, dtype=np.float64).reshape(3)
    W = rest_world(sk)[joint]
    R, t = W[:3, :3], W[:3, 3]
    loc = np.linalg.solve(R, x - t)
    return (float(loc[0]), float(loc[1]), float(loc[2]))


EXTENTS = ("limb", "spine", "root")


def limb_root(sk: Skeleton, joint: int) -> int:
    """The joint where ``joint``'s limb starts: going up from its parent, the first joint whose
    parent branches (has several children) — the shoulder for a hand, the hip joint of the thigh
    for a foot — or the root when nothing branches. ``joint`` itself when it is the root."""
    c = skeleton_cache(sk)
    kids = c.get("children")
    if kids is None:  # children per joint, counted once per skeleton
        kids = c["children"] = np.bincount(sk.parent[sk.parent >= 0], minlength=sk.n_joints).tolist()
    j = int(sk.parent[joint])
    if j < 0:
        return joint
    while int(sk.parent[j]) >= 0 and kids[int(sk.parent[j])] < 2:
        j = int(sk.parent[j])
    return j


def default_chain(sk: Skeleton, joint: int, up_to: int | None = None, extent: str = "limb") -> list[int]:
    """Joints from ``joint``'s parent upward, nearest first: ``extent`` ``"limb"`` stops at the
    limb's root (:func:`limb_root`: the shoulder for a hand, the thigh for a foot) so the rest of
    the body holds still; ``"spine"`` goes on up to the root's child (the spine, not the hip: the
    feet stay where they are); ``"root"`` takes everything up to the root. ``up_to``: only the
    ``up_to`` nearest."""
    if extent not in EXTENTS:
        raise VartengError(f"unknown IK chain extent '{extent}' (use one of {', '.join(EXTENTS)})")
    out = _path(sk, joint)[:-1][::-1]
    if extent == "limb" and out:
        top = limb_root(sk, joint)
        out = out[:out.index(top) + 1] if top in out else out
    elif extent == "spine" and len(out) > 1:
        out = out[:-1]
    return out if up_to is None else out[:up_to]


def chain_ids(sk: Skeleton, chain, effector_joints: list[int], up_to: int | None = None,
              extent: str = "limb") -> list[int]:
    if chain is None:
        ids: set[int] = set()
        for j in effector_joints:
            ids.update(default_chain(sk, j, up_to, extent))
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
    """A copy of ``pose`` in [0, 1] and within the coupled limits: :meth:`Skeleton.clamp`."""
    return sk.clamp(pose)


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
