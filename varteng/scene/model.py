"""The scene graph as V-ART's scene files describe it (VART-FORMATS §1).

Plain dataclasses: what the author wrote, editable, written back by :mod:`varteng.scene.writer`.
Equality compares content only (not the source line), so ``load(save(s)) == s`` is the round trip.
The compiled, array form used per tick is :class:`varteng.scene.skeleton.Skeleton`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .obj import Mesh
    from .skeleton import Skeleton
    from .skin import MeshData

Vec3 = tuple[float, float, float]

DOF_IDS = ("FLEX", "ADDUCT", "TWIST")
JOINT_TYPES = {"uniaxial": 1, "biaxial": 2, "polyaxial": 3}


@dataclass
class Material:
    """A colour, each channel in 0–255 as V-ART writes it."""

    r: float = 200.0
    g: float = 200.0
    b: float = 200.0

    @property
    def rgb(self) -> tuple[float, float, float]:
        """Colour in 0–1."""
        return (self.r / 255.0, self.g / 255.0, self.b / 255.0)


@dataclass
class Node:
    """A scene-graph node: its content (the subclass) and its children."""

    description: str = ""
    children: list[Node] = field(default_factory=list)
    line: int | None = field(default=None, compare=False, repr=False)

    kind = "node"

    def walk(self):
        """This node and all below it, depth first, parents before children."""
        yield self
        for c in self.children:
            yield from c.walk()


@dataclass
class Transform(Node):
    """A fixed transform. ``op`` is how the file wrote it: ``matrix`` (16 values in V-ART's
    column-major order, ``values[4*i + j]`` is ``mij``), ``translation``/``scale`` (x y z) or
    ``rotation`` (``axis`` x|y|z and ``values == (radians,)``)."""

    op: str = "matrix"
    values: tuple[float, ...] = (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
    axis: str = ""

    kind = "transform"

    @property
    def matrix(self) -> np.ndarray:
        """The 4×4 matrix acting on column vectors (float64)."""
        m = np.eye(4)
        v = self.values
        if self.op == "matrix":
            # mij is stored at 4*i + j, column-major: i is the column, j the row
            m = np.array(v, dtype=np.float64).reshape(4, 4).T.copy()
        elif self.op == "translation":
            m[:3, 3] = v
        elif self.op == "scale":
            m[0, 0], m[1, 1], m[2, 2] = v
        elif self.op == "rotation":
            c, s = math.cos(v[0]), math.sin(v[0])
            i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[self.axis]
            m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        return m


@dataclass
class Modifier:
    """Limits of a DOF coupled to another DOF of the same joint (VPat's ``modifier``).

    ``relation`` names the other DOF (its id FLEX/ADDUCT/TWIST or its description). ``points``
    is (8, 2): two cubic Béziers of 4 control points each, the first giving this DOF's minimum
    angle, the second its maximum (radians, y), as functions of the other DOF's normalised
    position (x, increasing along each curve)."""

    relation: str = ""
    points: tuple[tuple[float, float], ...] = ()


@dataclass
class Dof:
    """One rotational degree of freedom: axis through ``position``, angle limits in radians.

    ``rest`` is a normalised position, or None where the file omits it (then rest is the
    zero-angle position). ``comfort`` is (min, max, rest) or None; ``evoluta`` is 4 control
    points (x y z) of a Bézier the rotation centre moves along, or None."""

    description: str = ""
    position: Vec3 = (0.0, 0.0, 0.0)
    axis: Vec3 = (1.0, 0.0, 0.0)
    min: float = -math.pi
    max: float = math.pi
    rest: float | None = None
    comfort: tuple[float, float, float | None] | None = None
    evoluta: tuple[Vec3, Vec3, Vec3, Vec3] | None = None
    modifier: Modifier | None = None
    line: int | None = field(default=None, compare=False, repr=False)

    @property
    def zero(self) -> float:
        """Normalised position of zero rotation, ``(0 - min) / (max - min)`` (0 for a fixed DOF)."""
        span = self.max - self.min
        return (0.0 - self.min) / span if span > 0 else 0.0

    @property
    def rest_position(self) -> float:
        return self.zero if self.rest is None else self.rest


@dataclass
class Joint(Node):
    """A joint: ``type`` as written (uniaxial, biaxial, polyaxial or V-ART's ``poliaxial``),
    its DOFs in order (FLEX, ADDUCT, TWIST)."""

    type: str = "uniaxial"
    dofs: list[Dof] = field(default_factory=list)

    kind = "joint"


@dataclass
class Sphere(Node):
    radius: float = 1.0
    material: Material = field(default_factory=Material)

    kind = "sphere"


@dataclass
class Cylinder(Node):
    """A cylinder along +Z from z = 0 to z = height, as V-ART's (GLU's) cylinder."""

    radius: float = 1.0
    height: float = 1.0
    material: Material = field(default_factory=Material)

    kind = "cylinder"


@dataclass
class MeshObject(Node):
    """An object named ``description`` (an ``o`` line) of the OBJ file ``filename``, relative to
    the scene file's folder. ``mesh`` is the loaded geometry (not part of equality)."""

    filename: str = ""
    type: str = "obj"
    material: Material | None = None
    mesh: Mesh | None = field(default=None, compare=False, repr=False)

    kind = "meshobject"


@dataclass
class GltfMesh(Node):
    """Mesh ``mesh`` (an index) of the glTF file ``filename`` (relative to the scene file's
    folder, inside it), skinned by the file's skin ``skin`` (an index) or, with ``skin`` None, a
    rigid part moved by its nearest joint like a ``meshobject``. A skinned mesh is drawn by the
    joints its skin names, wherever the node sits in the graph. ``data`` is the loaded geometry
    (:class:`~varteng.scene.skin.MeshData`; not part of equality). Element ``<gltfmesh>``
    (``schemas/vart-scene.xsd``), varteng's extension of V-ART scenes."""

    filename: str = ""
    mesh: int = 0
    skin: int | None = None
    data: MeshData | None = field(default=None, compare=False, repr=False)

    kind = "gltfmesh"


@dataclass
class Bezier(Node):
    points: tuple[Vec3, Vec3, Vec3, Vec3] = ((0, 0, 0), (0, 0, 0), (0, 0, 0), (0, 0, 0))

    kind = "bezier"


@dataclass
class Light(Node):
    """``directionallight``, ``pointlight`` or ``spotlight`` (``light_type``); colour channels 0–1."""

    light_type: str = "directionallight"
    intensity: float = 1.0
    ambient_intensity: float = 0.0
    color: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    enabled: bool = True
    position: Vec3 = (0.0, 1.0, 0.0)
    attenuation: Vec3 | None = None
    beam_width: float | None = None
    cut_off_angle: float | None = None

    @property
    def kind(self) -> str:  # type: ignore[override]
        return self.light_type


@dataclass
class Camera:
    description: str = ""
    type: str = "perspective"
    position: Vec3 = (0.0, 1.0, 5.0)
    target: Vec3 = (0.0, 1.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    line: int | None = field(default=None, compare=False, repr=False)


@dataclass
class Scene:
    """A loaded scene: cameras and root nodes. ``path`` is the file it came from (or None)."""

    description: str = ""
    cameras: list[Camera] = field(default_factory=list)
    roots: list[Node] = field(default_factory=list)
    path: Path | None = field(default=None, compare=False, repr=False)

    def walk(self):
        for r in self.roots:
            yield from r.walk()

    def joints(self) -> list[Joint]:
        return [n for n in self.walk() if isinstance(n, Joint)]

    @cached_property
    def skeleton(self) -> Skeleton:
        """The compiled skeleton (built once; call :meth:`recompile` after editing the graph)."""
        from .skeleton import Skeleton

        return Skeleton.from_scene(self)

    def recompile(self) -> Skeleton:
        self.__dict__.pop("skeleton", None)
        return self.skeleton

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scene):
            return NotImplemented
        return (self.description, self.cameras, self.roots) == (other.description, other.cameras, other.roots)

    __hash__ = None  # type: ignore[assignment]
