"""The baseline: the humanoid and the walk evaluated the way a line-by-line port of V-ART's C++
classes to Python would do it, one body at a time.

V-ART's object model, kept as it is:

- ``Transform``: a scene-graph node holding a 4×4 matrix (here a numpy array, the fastest small
  matrix Python has; V-ART keeps ``double matrix[16]``).
- ``Dof``: one object per degree of freedom with its axis, position, limits, current position,
  optional evoluta and range modifier, and its own local instance matrix ``lim``.
  ``MoveTo(pos)`` clamps the position (to [0, 1] and to the modifier's coupled limits), calls
  ``ComputeLIM()`` (translate the pivot to the origin, rotate about the axis, translate back)
  and then the owner joint's ``MakeLim()``, as V-ART's ``Dof::MoveTo`` does.
- ``Joint``: a Transform whose matrix is the product of its DOFs' ``lim`` (``MakeLim``).
- ``SceneNode`` children, and a recursive depth-first traversal that multiplies matrices down
  the tree (what V-ART's drawing traversal does with the OpenGL matrix stack), recording each
  joint's world matrix.
- The motion: one ``DofMover``-like object per animated DOF (``KeyframeChannel``) holding its
  keys; every tick each one finds its segment (bisection) and evaluates the curve, then moves its
  DOF. Only moved DOFs recompute their matrices (V-ART's own economy).

The numbers it computes are varteng's: ``tests/test_bench.py`` checks its world matrices against
``Skeleton.forward`` and its walk poses against the Player's. Nothing here is slowed on purpose.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from varteng.scene.model import Joint as SceneJoint
from varteng.scene.model import Node as SceneNodeModel
from varteng.scene.model import Scene
from varteng.scene.model import Transform as SceneTransform


def _translation(x: float, y: float, z: float) -> np.ndarray:
    return np.array([[1.0, 0.0, 0.0, x], [0.0, 1.0, 0.0, y], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]])


def _rotation(ax: float, ay: float, az: float, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit axis (Rodrigues), as ``Transform::MakeRotation``."""
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([
        [t * ax * ax + c, t * ax * ay - s * az, t * ax * az + s * ay, 0.0],
        [t * ax * ay + s * az, t * ay * ay + c, t * ay * az - s * ax, 0.0],
        [t * ax * az - s * ay, t * ay * az + s * ax, t * az * az + c, 0.0],
        [0.0, 0.0, 0.0, 1.0]])


def _bezier(coords, t: float) -> tuple[float, ...]:
    """A point of a cubic Bézier at parameter ``t``; ``coords`` holds, per coordinate, the four
    control values ``(c0, c1, c2, c3)``."""
    u = 1.0 - t
    b0, b1, b2, b3 = u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t
    return tuple(b0 * c[0] + b1 * c[1] + b2 * c[2] + b3 * c[3] for c in coords)


class SceneNode:
    """A node of the scene graph with its children."""

    def __init__(self, name: str = ""):
        self.name = name
        self.children: list[SceneNode] = []

    def add_child(self, child: SceneNode) -> None:
        self.children.append(child)


class Transform(SceneNode):
    def __init__(self, name: str = "", matrix: np.ndarray | None = None):
        super().__init__(name)
        self.matrix = np.eye(4) if matrix is None else np.array(matrix, dtype=np.float64)


class Modifier:
    """Coupled limits: two cubic Béziers (x: the other DOF's position, y: min / max angle)."""

    def __init__(self, other: Dof, points):
        self.other = other
        self.lower = points[:4]
        self.upper = points[4:]

    @staticmethod
    def _y_at(curve, x: float) -> float:
        """y of the curve at abscissa ``x`` (x increases along it): bisection on the parameter."""
        x = min(max(x, curve[0][0]), curve[3][0])
        xs = [p[0] for p in curve]
        ys = [p[1] for p in curve]
        a, b = 0.0, 1.0
        for _ in range(40):
            m = 0.5 * (a + b)
            if _bezier((xs,), m)[0] < x:
                a = m
            else:
                b = m
        return _bezier((ys,), 0.5 * (a + b))[0]

    def limits(self) -> tuple[float, float]:
        x = min(max(self.other.current_position, 0.0), 1.0)
        return self._y_at(self.lower, x), self._y_at(self.upper, x)


class Dof:
    """One degree of freedom (V-ART's ``Dof``)."""

    def __init__(self, description: str, axis, position, min_angle: float, max_angle: float, rest: float,
                 evoluta=None):
        n = math.sqrt(sum(a * a for a in axis))
        self.description = description
        self.axis = tuple(a / n for a in axis)
        self.position = tuple(position)
        self.min_angle = min_angle
        self.max_angle = max_angle
        self.evoluta = None if evoluta is None else tuple(zip(*evoluta, strict=True))  # (xs, ys, zs)
        self.modifier: Modifier | None = None
        self.owner: Joint | None = None
        self.lim = np.eye(4)
        self.current_position = rest
        self.compute_lim()

    def get_current_angle(self) -> float:
        return self.min_angle + self.current_position * (self.max_angle - self.min_angle)

    def move_to(self, pos: float) -> None:
        """Clamp to [0, 1] and to the coupled limits, recompute ``lim`` and the joint's matrix."""
        pos = min(max(pos, 0.0), 1.0)
        if self.modifier is not None:
            lo, hi = self.modifier.limits()
            lo = max(lo, self.min_angle)
            hi = max(min(hi, self.max_angle), lo)
            span = self.max_angle - self.min_angle
            ang = min(max(self.min_angle + pos * span, lo), hi)
            pos = (ang - self.min_angle) / span if span > 0 else 0.0
        self.current_position = pos
        self.compute_lim()
        if self.owner is not None:
            self.owner.make_lim()

    def compute_lim(self) -> None:
        """``lim = T(c) R(axis, angle) T(-c)`` with ``c`` the pivot (moved along the evoluta)."""
        cx, cy, cz = self.position
        if self.evoluta is not None:
            ex, ey, ez = _bezier(self.evoluta, self.current_position)
            cx, cy, cz = cx + ex, cy + ey, cz + ez
        lim = _translation(-cx, -cy, -cz)
        lim = _rotation(*self.axis, self.get_current_angle()) @ lim
        self.lim = _translation(cx, cy, cz) @ lim


class Joint(Transform):
    """A joint (V-ART's ``Joint``): its matrix is the product of its DOFs' matrices."""

    def __init__(self, name: str, dofs: list[Dof]):
        super().__init__(name)
        self.dofs = dofs
        for d in dofs:
            d.owner = self
        self.make_lim()

    def make_lim(self) -> None:
        m = np.eye(4)
        for d in self.dofs:
            m = m @ d.lim
        self.matrix = m


def build(scene: Scene) -> tuple[list[SceneNode], dict[str, Joint]]:
    """The scene's graph as V-ART objects: (roots, joints by name)."""
    joints: dict[str, Joint] = {}

    def node(n: SceneNodeModel) -> SceneNode | None:
        if isinstance(n, SceneJoint):
            dofs = [Dof(d.description, d.axis, d.position, d.min, d.max, d.rest_position, d.evoluta)
                    for d in n.dofs]
            j = Joint(n.description, dofs)
            for src, d in zip(n.dofs, dofs, strict=True):
                if src.modifier is not None:
                    rel = src.modifier.relation
                    ids = {"FLEX": 0, "FLEXION": 0, "ADDUCT": 1, "ADDUCTION": 1, "TWIST": 2}
                    k = ids.get(rel.upper(), [x.description for x in dofs].index(rel)
                                if rel in [x.description for x in dofs] else -1)
                    d.modifier = Modifier(dofs[k], [tuple(p) for p in src.modifier.points])
            for d in dofs:
                d.compute_lim()
            j.make_lim()
            joints[j.name] = j
            out: SceneNode = j
        elif isinstance(n, SceneTransform):
            out = Transform(n.description, n.matrix)
        else:
            return None  # geometry, lights: nothing to compute for the joints' matrices
        for c in n.children:
            k = node(c)
            if k is not None:
                out.add_child(k)
        if not isinstance(out, Joint) and not out.children:
            return None  # a transform that only places geometry: no joint's matrix depends on it
        return out

    roots = [r for r in (node(n) for n in scene.roots) if r is not None]
    return roots, joints


class KeyframeChannel:
    """One animated DOF of a keyframe action (a ``DofMover``): its keys and Catmull-Rom slopes."""

    def __init__(self, dof: Dof, times: list[float], values: list[float], interpolation: str, periodic: bool):
        self.dof = dof
        self.times = times
        self.values = values
        self.interpolation = interpolation
        K = len(times)
        m = [0.0] * K
        for k in range(1, K - 1):
            m[k] = (values[k + 1] - values[k - 1]) / (times[k + 1] - times[k - 1])
        if K >= 2:
            if periodic and K > 2:
                T = times[-1] - times[0]
                m[0] = m[-1] = (values[1] - values[-2]) / (times[1] - (times[-2] - T))
            else:
                m[0] = (values[1] - values[0]) / (times[1] - times[0])
                m[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
        self.slopes = m

    def value(self, t: float) -> float:
        ts, vs = self.times, self.values
        if t <= ts[0]:
            return vs[0]
        if t >= ts[-1]:
            return vs[-1]
        i = bisect.bisect_right(ts, t) - 1
        dt = ts[i + 1] - ts[i]
        u = (t - ts[i]) / dt
        v0, v1 = vs[i], vs[i + 1]
        if self.interpolation == "linear":
            return v0 + (v1 - v0) * u
        m0, m1 = self.slopes[i] * dt, self.slopes[i + 1] * dt
        u2 = u * u
        u3 = u2 * u
        return v0 * (2 * u3 - 3 * u2 + 1) + m0 * (u3 - 2 * u2 + u) + v1 * (-2 * u3 + 3 * u2) + m1 * (u3 - u2)


class Body:
    """One humanoid: its V-ART objects and the channels of the action it plays."""

    def __init__(self, scene: Scene, action=None, phase: float = 0.0):
        self.roots, self.joints = build(scene)
        self.order = list(scene.skeleton.joint_names)
        self.world: dict[str, np.ndarray] = {}
        self.phase = phase
        self.channels: list[KeyframeChannel] = []
        self.length = 0.0
        if action is not None:
            self.length = action.length
            for (jn, dn), ch in action.channels.items():
                ids = {"FLEX": 0, "ADDUCT": 1, "TWIST": 2}
                dof = self.joints[jn].dofs[ids[dn]]
                keys = sorted(ch.keys, key=lambda k: k.time)
                times = [k.time for k in keys]
                values = [k.value for k in keys]
                interp = action.resolve(jn, dn, "interpolation", keys[0]) or "linear"
                periodic = (action.loop != "once" and len(keys) > 2 and times[0] == 0.0
                            and times[-1] == action.length and values[0] == values[-1])
                self.channels.append(KeyframeChannel(dof, times, values, interp, periodic))

    def set_pose(self, pose) -> None:
        """Move every DOF to ``pose`` (n_dofs,), joints in skeleton order, DOFs in joint order."""
        k = 0
        for name in self.order:
            for d in self.joints[name].dofs:
                d.move_to(float(pose[k]))
                k += 1

    def update(self, t: float) -> None:
        """Play the action at time ``t`` (seconds, looping) and recompute the world matrices."""
        lt = math.fmod(t + self.phase, self.length) if self.length > 0 else 0.0
        if lt < 0:
            lt += self.length
        for ch in self.channels:
            ch.dof.move_to(ch.value(lt))
        self.traverse()

    def traverse(self) -> None:
        for r in self.roots:
            self._visit(r, np.eye(4))

    def _visit(self, node: SceneNode, parent: np.ndarray) -> None:
        m = parent @ node.matrix if isinstance(node, Transform) else parent
        if isinstance(node, Joint):
            self.world[node.name] = m
        for c in node.children:
            self._visit(c, m)

    def world_matrices(self) -> np.ndarray:
        """(J, 4, 4) in the skeleton's joint order."""
        return np.stack([self.world[n] for n in self.order])
