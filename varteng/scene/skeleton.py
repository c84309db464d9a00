"""The compiled skeleton: the scene graph's joints and DOFs as arrays (DESIGN.md "Data first").

Joints are in topological order (depth first, so ``parent[j] < j``); transforms between joints
fold into a fixed ``offset[j]``; geometry hangs from its nearest joint as an :class:`Attachment`.
Names map to indices through dicts, used when a program or a file names something; the per-tick
kernels (:mod:`varteng.scene.fk`) work on the arrays only.

A DOF's angle is ``lo + p * (hi - lo)`` for its normalised position ``p``; its matrix rotates by
that angle about the line through ``centre`` (plus the evoluta offset ``B(p)``) along ``axis``;
a joint's local matrix is ``R(dof1) @ R(dof2) @ R(dof3)``; its world matrix is
``world[parent] @ offset @ local``.

A joint's *pivot* (:attr:`Skeleton.pivot`) is the centre of its first DOF, a point of the rest
model in the joint's own coordinates: ``world[j] @ [pivot[j], 1]`` is where the joint is. The
translation column ``world[j][:3, 3]`` is not (a V-ART joint matrix rotates about its pivot, so
that column is zero at rest); :meth:`Skeleton.joint_positions` does the product for every joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import UnknownNameError, VartengError
from .model import DOF_IDS, Joint, Node, Scene, Transform

DOF_ALIASES = {"FLEX": 0, "FLEXION": 0, "ADDUCT": 1, "ADDUCTION": 1, "TWIST": 2}


def dof_slot(dof_id: str | int) -> int:
    """Position of a DOF within its joint from an id (FLEX/FLEXION, ADDUCT/ADDUCTION, TWIST) or int."""
    if isinstance(dof_id, (int, np.integer)):
        return int(dof_id)
    k = DOF_ALIASES.get(str(dof_id).strip().upper())
    if k is None:
        raise UnknownNameError(f"unknown DOF id '{dof_id}' (expected FLEX, ADDUCT or TWIST)")
    return k


@dataclass(eq=False)
class Attachment:
    """A piece of geometry (``node``: Sphere, Cylinder or MeshObject) drawn with joint ``joint``'s
    world matrix (-1: the scene's root, fixed) times the fixed ``local`` (4, 4) matrix."""

    joint: int
    local: np.ndarray
    node: Node


def bezier3(ctrl: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Cubic Bézier: ``ctrl`` (..., 4, k) control points, ``t`` (...) → points (..., k)."""
    t = t[..., None]
    u = 1.0 - t
    return (u * u * u * ctrl[..., 0, :] + 3 * u * u * t * ctrl[..., 1, :]
            + 3 * u * t * t * ctrl[..., 2, :] + t * t * t * ctrl[..., 3, :])


class Skeleton:
    """Arrays of a scene's joints and DOFs. Shapes: J joints, D DOFs.

    ``parent`` (J,) int, -1 for a root; ``offset`` (J, 4, 4); ``joint_dofs`` (J, 3) DOF indices,
    -1 where a joint has fewer than three; per DOF ``dof_joint`` (D,), ``axis`` (D, 3) unit,
    ``centre`` (D, 3) metres, ``lo``/``hi`` (D,) radians, ``rest`` and ``zero`` (D,) normalised,
    ``comfort_lo``/``comfort_hi`` (D,) radians, ``evoluta`` (D, 4, 3) with ``has_evoluta`` (D,).
    """

    def __init__(self, scene: Scene):
        self.scene = scene
        names: list[str] = []
        parent: list[int] = []
        offsets: list[np.ndarray] = []
        joints: list[Joint] = []
        self.attachments: list[Attachment] = []

        def visit(n: Node, par: int, acc: np.ndarray) -> None:
            if isinstance(n, Joint):
                j = len(names)
                names.append(n.description)
                parent.append(par)
                offsets.append(acc)
                joints.append(n)
                par, acc = j, np.eye(4)
            elif isinstance(n, Transform):
                acc = acc @ n.matrix
            elif n.kind in ("sphere", "cylinder", "meshobject"):
                self.attachments.append(Attachment(par, acc.copy(), n))
            for c in n.children:
                visit(c, par, acc)

        for r in scene.roots:
            visit(r, -1, np.eye(4))

        self.joint_names: list[str] = names
        self._joint_index = {n: i for i, n in enumerate(names)}
        if len(self._joint_index) != len(names):
            dup = next(n for n in names if names.count(n) > 1)
            raise VartengError(f"duplicate joint name '{dup}'", scene.path)
        self.parent = np.asarray(parent, dtype=np.int64)
        self.offset = np.asarray(offsets, dtype=np.float64).reshape(-1, 4, 4)
        J = len(names)
        depth = np.zeros(J, dtype=np.int64)
        for j in range(J):
            depth[j] = 0 if parent[j] < 0 else depth[parent[j]] + 1
        self.depth = depth
        self.levels: list[np.ndarray] = [np.flatnonzero(depth == d) for d in range(int(depth.max(initial=-1)) + 1)]

        dofs = [d for jn in joints for d in jn.dofs]
        D = len(dofs)
        self.n_joints, self.n_dofs = J, D
        self.joint_dofs = np.full((J, 3), -1, dtype=np.int64)
        self.dof_joint = np.zeros(D, dtype=np.int64)
        self.dof_slot = np.zeros(D, dtype=np.int64)
        k = 0
        for j, jn in enumerate(joints):
            for s, _ in enumerate(jn.dofs):
                self.joint_dofs[j, s] = k
                self.dof_joint[k] = j
                self.dof_slot[k] = s
                k += 1
        ax = np.asarray([d.axis for d in dofs], dtype=np.float64).reshape(D, 3)
        self.axis = ax / np.linalg.norm(ax, axis=1, keepdims=True) if D else ax
        self.centre = np.asarray([d.position for d in dofs], dtype=np.float64).reshape(D, 3)
        self.lo = np.asarray([d.min for d in dofs], dtype=np.float64)
        self.hi = np.asarray([d.max for d in dofs], dtype=np.float64)
        self.rest = np.asarray([d.rest_position for d in dofs], dtype=np.float64)
        self.zero = np.asarray([d.zero for d in dofs], dtype=np.float64)
        self.comfort_lo = np.asarray([d.comfort[0] if d.comfort else d.min for d in dofs], dtype=np.float64)
        self.comfort_hi = np.asarray([d.comfort[1] if d.comfort else d.max for d in dofs], dtype=np.float64)
        self.has_evoluta = np.asarray([d.evoluta is not None for d in dofs], dtype=bool)
        self.evoluta = np.zeros((D, 4, 3))
        for i, d in enumerate(dofs):
            if d.evoluta is not None:
                self.evoluta[i] = d.evoluta
        # coupled limits: (this dof, the other dof, (8, 2) control points)
        self.modifiers = self._coupled_limits(scene, joints)
        # the curves tabulated once (1025 samples; linear between them is within 1e-6 rad of the
        # Bézier for any sensible control polygon), so clamping is one np.interp per curve
        grid = np.linspace(0.0, 1.0, 1025)
        self.modifier_tables = [(grid, _bezier_fn(c[:4], grid), _bezier_fn(c[4:], grid)) for _, _, c in self.modifiers]
        # each joint's pivot: its first DOF's centre (a joint without DOFs: its frame's origin)
        self.pivot = np.zeros((J, 3))
        has = self.joint_dofs[:, 0] >= 0
        self.pivot[has] = self.centre[self.joint_dofs[has, 0]]
        self.dof_names = [f"{names[self.dof_joint[d]]}.{DOF_IDS[self.dof_slot[d]]}" for d in range(D)]
        self._dof_index = {n: i for i, n in enumerate(self.dof_names)}
        self.joints = joints
        from .reach import check_reach

        check_reach(self, scene.path)
        from .fk import FKPlan

        self.plan = FKPlan(self)

    def _coupled_limits(self, scene: Scene, joints: list[Joint]) -> list[tuple[int, int, np.ndarray]]:
        """(this dof, the other dof, (8, 2) control points) of every modifier of ``joints``."""
        out: list[tuple[int, int, np.ndarray]] = []
        for j, jn in enumerate(joints):
            descs = [d.description for d in jn.dofs]
            for s, d in enumerate(jn.dofs):
                if d.modifier is None:
                    continue
                rel = d.modifier.relation
                o = DOF_ALIASES.get(rel.upper(), descs.index(rel) if rel in descs else -1)
                if not 0 <= o < len(jn.dofs) or o == s:
                    raise VartengError(f"modifier of dof '{d.description}' relates to '{rel}', which is not "
                                       f"another dof of joint '{jn.description}'", scene.path, d.line)
                out.append((int(self.joint_dofs[j, s]), int(self.joint_dofs[j, o]),
                                       np.asarray(d.modifier.points, dtype=np.float64)))
        return out

    @classmethod
    def from_scene(cls, scene: Scene) -> Skeleton:
        return cls(scene)

    # -- names ----------------------------------------------------------------------------------
    def joint_index(self, name: str) -> int:
        """Index of the joint called ``name``; :class:`UnknownNameError` if there is none."""
        try:
            return self._joint_index[name]
        except KeyError:
            raise UnknownNameError(f"unknown joint '{name}'") from None

    def has_joint(self, name: str) -> bool:
        return name in self._joint_index

    def dof_index(self, joint: str | int, dof: str | int) -> int:
        """Index into the pose of DOF ``dof`` (FLEX/FLEXION, ADDUCT/ADDUCTION, TWIST or 0/1/2) of ``joint``."""
        j = self.joint_index(joint) if isinstance(joint, str) else int(joint)
        s = dof_slot(dof)
        if not 0 <= s < 3 or self.joint_dofs[j, s] < 0:
            n = int((self.joint_dofs[j] >= 0).sum())
            raise UnknownNameError(f"joint '{self.joint_names[j]}' has no DOF '{dof}' (it has {n})")
        return int(self.joint_dofs[j, s])

    def dof_by_name(self, name: str) -> int:
        """Index of ``"<joint>.<FLEX|ADDUCT|TWIST>"``."""
        if name in self._dof_index:
            return self._dof_index[name]
        joint, _, dof = name.rpartition(".")
        return self.dof_index(joint, dof)

    def joint_of(self, joint: str | int) -> Joint:
        return self.joints[self.joint_index(joint) if isinstance(joint, str) else joint]

    # -- poses ----------------------------------------------------------------------------------
    def zero_pose(self) -> np.ndarray:
        """(n_dofs,) float64: every DOF at zero rotation."""
        return self.zero.copy()

    def rest_pose(self) -> np.ndarray:
        """(n_dofs,) float64: every DOF at its rest position."""
        return self.rest.copy()

    def angles(self, pose: np.ndarray) -> np.ndarray:
        """Radians (..., n_dofs) of normalised positions ``pose`` (..., n_dofs)."""
        return self.lo + np.asarray(pose) * (self.hi - self.lo)

    def positions(self, angles: np.ndarray) -> np.ndarray:
        """Normalised positions of angles in radians (a fixed DOF maps to 0)."""
        span = self.hi - self.lo
        return np.divide(np.asarray(angles) - self.lo, span, out=np.zeros(np.broadcast(angles, span).shape),
                         where=span > 0)

    def limits(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Current angle limits (radians, (..., n_dofs) each): the static range intersected with
        the coupled limits of any modifier, which depend on the other DOF's position in ``pose``."""
        pose = np.asarray(pose, dtype=np.float64)
        lo = np.broadcast_to(self.lo, pose.shape).copy()
        hi = np.broadcast_to(self.hi, pose.shape).copy()
        for (d, o, _), (xs, ylo, yhi) in zip(self.modifiers, self.modifier_tables, strict=True):
            x = np.clip(pose[..., o], 0.0, 1.0)
            lo[..., d] = np.maximum(lo[..., d], np.interp(x, xs, ylo))
            hi[..., d] = np.minimum(hi[..., d], np.interp(x, xs, yhi))
        return lo, hi

    def clamp(self, pose: np.ndarray) -> np.ndarray:
        """A new float64 copy of ``pose`` (..., n_dofs) clamped to [0, 1] and to the coupled limits
        (V-ART clamps every move). Every coupled limit reads the positions as clipped to [0, 1],
        before any DOF is clamped; a DOF already inside its limits keeps its value bit for bit.
        The one definition of the clamp: the IK start pose uses it, and the FK stage (numpy and
        kernel) computes the same rule on its bodies-last layout."""
        p = np.minimum(np.maximum(np.asarray(pose, dtype=np.float64), 0.0), 1.0)
        if not self.modifiers:
            return p
        x = p.copy()
        for (d, o, _), (xs, ylo, yhi) in zip(self.modifiers, self.modifier_tables, strict=True):
            lo, hi = float(self.lo[d]), float(self.hi[d])
            span = hi - lo
            if not span > 0:
                continue
            clo = np.maximum(lo, np.interp(x[..., o], xs, ylo))
            chi = np.maximum(np.minimum(hi, np.interp(x[..., o], xs, yhi)), clo)
            ang = lo + x[..., d] * span
            bad = (ang < clo) | (ang > chi)
            if np.any(bad):
                fixed = np.minimum(np.maximum((np.minimum(np.maximum(ang, clo), chi) - lo) / span, 0.0), 1.0)
                p[..., d] = np.where(bad, fixed, x[..., d])
        return p

    def forward(self, pose: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """World matrices (..., n_joints, 4, 4) of ``pose`` (..., n_dofs), for column vectors.

        Positions are clamped to [0, 1] and to coupled limits; evoluta centres move with their
        DOF. The result is float32 when ``pose`` is float32, float64 otherwise."""
        from .fk import forward

        return forward(self, pose, out)

    def joint_positions(self, world: np.ndarray) -> np.ndarray:
        """World positions (..., n_joints, 3) of each joint's pivot, from world matrices
        ``world`` (..., n_joints, 4, 4) of this skeleton (any leading batch shape, column
        vectors): ``world[..., j, :3, :3] @ pivot[j] + world[..., j, :3, 3]``. Metres; the dtype
        of ``world`` (float32 stays float32)."""
        w = np.asarray(world)
        if w.shape[-3:] != (self.n_joints, 4, 4):
            raise VartengError(f"world must have shape (..., {self.n_joints}, 4, 4), not {w.shape}")
        piv = self.pivot.astype(w.dtype) if w.dtype == np.float32 else self.pivot
        out = np.einsum("...jik,jk->...ji", w[..., :3, :3], piv)
        out += w[..., :3, 3]
        return out

    def rest_world(self) -> np.ndarray:
        return self.forward(self.rest_pose())

    def __repr__(self) -> str:
        return f"<Skeleton {self.n_joints} joints, {self.n_dofs} dofs>"


def _bezier_fn(ctrl: np.ndarray, x: np.ndarray) -> np.ndarray:
    """y of the cubic Bézier ``ctrl`` (4, 2) at abscissa ``x`` (x non-decreasing along the curve),
    by bisection on the curve parameter (40 halvings: exact to float64)."""
    x = np.clip(x, ctrl[0, 0], ctrl[3, 0])
    a = np.zeros_like(x)
    b = np.ones_like(x)
    cx = ctrl[:, :1]
    for _ in range(40):
        m = 0.5 * (a + b)
        xm = bezier3(cx, m)[..., 0]
        left = xm < x
        a = np.where(left, m, a)
        b = np.where(left, b, m)
    return bezier3(ctrl[:, 1:], 0.5 * (a + b))[..., 0]
