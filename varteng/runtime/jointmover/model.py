"""The editable joint-mover action (V-ART's format; meaning in :mod:`varteng.runtime.jointmover`)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from lxml import etree

from ...errors import FileFormatError, UnknownNameError
from ...xmlio import write_tree
from ..keyframe.model import new_uid

if TYPE_CHECKING:
    from ...scene.skeleton import Skeleton
    from .clip import JointMoverClip

JM_TYPES = ("linear", "ease-in_ease-out", "range_sine")
_CODE = {"linear": 0, "ease-in_ease-out": 1, "range_sine": 2}


@dataclass
class Noise:
    """Random sub-goals every ``length`` (fraction of the movement), uniform in ±amplitude/2."""

    amplitude: float
    length: float


@dataclass
class MoveError:
    """Natural-motion error: ``offset`` added to the target, ``overshoot`` (fraction of the
    movement's range) reached at ``peak_time`` (fraction of the movement)."""

    overshoot: float = 0.0
    offset: float = 0.0
    peak_time: float = 0.9


@dataclass
class DofMovement:
    """One DOF's movement: ``dof`` (FLEX/ADDUCT/TWIST), ``initial``/``final`` times (fractions of
    the joint movement), ``target`` (normalised position); ``keyframe`` is ActionBuilder's
    attribute, kept as written."""

    dof: str
    initial: float
    final: float
    target: float
    keyframe: str | None = None
    noise: Noise | None = None
    error: MoveError | None = None
    line: int | None = field(default=None, compare=False, repr=False)


@dataclass
class JointMovement:
    """One ``joint_movement``: ``joint``, ``duration`` (s), ``interpolation`` (linear,
    ease-in_ease-out or range_sine; ``lo``/``hi``: range_sine's sub-range), its DOF movements.
    ``attribute_style`` remembers that the file gave the interpolation as an attribute;
    ``overshoot``/``offset``: VPat's joint-level error (children of ``<interpolation>``)."""

    joint: str
    duration: float
    interpolation: str = "ease-in_ease-out"
    dofs: list[DofMovement] = field(default_factory=list)
    lo: float | None = None
    hi: float | None = None
    attribute_style: bool = False
    overshoot: float | None = None
    offset: float | None = None
    line: int | None = field(default=None, compare=False, repr=False)


@dataclass(eq=False)
class JointMoverAction:
    """An editable joint-mover action (see the module doc)."""

    name: str = "action"
    speed: float = 1.0
    cycle: bool = False
    model: str | None = None
    movements: list[JointMovement] = field(default_factory=list)
    path: Path | None = None
    skeleton: Skeleton | None = None

    kind = "joint-mover"

    def __post_init__(self) -> None:
        self._version = 0
        self._uid = new_uid()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, JointMoverAction):
            return NotImplemented
        return ((self.name, self.speed, self.cycle, self.model, self.movements)
                == (other.name, other.speed, other.cycle, other.model, other.movements))

    __hash__ = None  # type: ignore[assignment]

    @property
    def version(self) -> int:
        """Bumped by :meth:`touch`: a clip compiled at another version is out of date."""
        return self._version

    @property
    def uid(self) -> int:
        """A number no other action object of this process has (what a clip records as its source)."""
        return self._uid

    def touch(self) -> None:
        """Mark the action edited (after changing its movements in place): players compile it
        again and swap the new clip in at their next tick."""
        self._version += 1

    @property
    def loop(self) -> str:
        return "repeat" if self.cycle else "once"

    @property
    def length(self) -> float:
        """Seconds: the longest joint movement."""
        return max((m.duration for m in self.movements), default=0.0)

    def validate(self) -> None:
        where = os.fspath(self.path) if self.path else None
        if not self.movements or not any(m.dofs for m in self.movements):
            raise FileFormatError(f"action '{self.name}' has no dof movements (an empty action)", where,
                                  1 if where else None)
        if not math.isfinite(self.speed) or self.speed <= 0:
            raise FileFormatError(f"action speed {self.speed} must be > 0", where, 1 if where else None)
        for jm in self.movements:
            if not jm.duration > 0:
                raise FileFormatError(f"joint movement of '{jm.joint}' has duration {jm.duration}; it must "
                                      "be > 0 seconds", where, jm.line)
            if jm.interpolation not in JM_TYPES:
                raise FileFormatError(f"interpolation '{jm.interpolation}' is not one of V-ART's "
                                      f"({', '.join(JM_TYPES)})", where, jm.line)
            if self.skeleton is not None and not self.skeleton.has_joint(jm.joint):
                raise FileFormatError(f"unknown joint '{jm.joint}'", where, jm.line)
            for dm in jm.dofs:
                self._validate_dof(jm, dm, where)

    def _validate_dof(self, jm: JointMovement, dm: DofMovement, where: str | None) -> None:
        if self.skeleton is not None:
            try:
                self.skeleton.dof_index(jm.joint, dm.dof)
            except UnknownNameError as e:
                raise FileFormatError(e.message, where, dm.line) from None
        for n, v in (("initialTime", dm.initial), ("finalTime", dm.final)):
            if not 0.0 <= v <= 1.0:
                raise FileFormatError(f"{n}={v} is outside [0, 1] (times are fractions of the joint "
                                      "movement's duration)", where, dm.line)
        if dm.final < dm.initial:
            raise FileFormatError(f"finalTime {dm.final} is before initialTime {dm.initial}", where, dm.line)
        if not 0.0 <= dm.target <= 1.0:
            raise FileFormatError(f"finalPosition {dm.target} is outside [0, 1] (normalised DOF "
                                  "positions)", where, dm.line)
        if dm.noise is not None and not (dm.noise.length > 0 and dm.noise.amplitude >= 0):
            raise FileFormatError("noise needs length > 0 and amplitude >= 0", where, dm.line)
        if dm.error is not None and not 0.0 < dm.error.peak_time < 1.0:
            raise FileFormatError(f"error peak_time {dm.error.peak_time} must be inside (0, 1)", where, dm.line)

    def compile(self, skeleton: Skeleton, reuse: JointMoverClip | None = None) -> JointMoverClip:
        """A new immutable :class:`~varteng.runtime.jointmover.clip.JointMoverClip` of this action."""
        from .clip import JointMoverClip

        return JointMoverClip(self, skeleton, reuse)

    def to_tree(self) -> etree._Element:
        from .writer import write_joint_mover_tree

        return write_joint_mover_tree(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the action as V-ART XML (atomic; ``load_action(path) == self``)."""
        write_tree(self.to_tree(), path)
