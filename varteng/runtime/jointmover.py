"""Joint-mover actions: V-ART's own action files (VART-FORMATS §2) and their meaning.

An action is a list of :class:`JointMovement` (a joint, a duration in seconds, an interpolation
type) each holding :class:`DofMovement` (a DOF id, ``initialTime`` and ``finalTime`` as
fractions of the joint movement's duration, a normalised ``finalPosition``, and optional
``noise`` and ``error``). What V-ART does with them, and varteng too:

- The action's duration is its longest joint movement; its index runs 0 → 1 at
  ``dt · speed / duration`` per tick (the player's action time, divided by the duration); a
  cyclic action wraps at 1, another one finishes.
- A DOF movement is active while ``initialTime < g < finalTime`` with ``g`` the action time over
  the joint movement's duration. When it activates it takes the DOF's **current** position as
  its start (motion continues from wherever the body is) and goes to its target, reaching it at
  ``finalTime``. Unlike V-ART, which measures the span from the tick of activation and can stop
  short at coarse steps, varteng measures it from ``initialTime`` (the curve is the same at any
  tick rate) and writes the exact target on the tick that reaches or passes ``finalTime``, even
  if that tick jumped over the whole movement. ``initialTime == finalTime`` sets the DOF at that
  instant (how a keyframe action's first key or a step converts).
- Several movements may target one DOF and one joint may have several ``joint_movement``
  elements (real files repeat them verbatim). Where several write the same DOF in one tick, the
  one that ends last wins.
- ``error``: ``offset`` is added to the target; ``overshoot`` sends the DOF past the (offset)
  target by ``overshoot × (target − start)`` at ``peak_time`` (fraction of the movement, default
  0.9), then back to the target by the end with the sine ease. ``noise``: sub-goals every
  ``length`` (fraction of the movement), each uniform in ±amplitude/2, joined by the sine ease,
  zero at the start and at the end; drawn per body and per cycle from the player's seeded
  generator, so a replay is identical.
- DOF claims and priorities are the player's (:mod:`varteng.runtime.player`): a movement that is
  not active does not claim its DOF.

Real-file quirks that load (VART-FORMATS §4): a DOCTYPE naming a DTD that is not there (never
read), ``interpolation`` as an attribute of ``joint_movement``, repeated joint movements,
``keyframe="0"`` on ``dof_movement``, numbers like ``3.0000``, ``FLEXION``/``ADDUCTION`` ids, and
VPat's ``<interpolation type><overshoot value/><offset value/></interpolation>`` (the joint
movement's default error). Times outside [0, 1], ``finalTime < initialTime``, positions outside
[0, 1] and unknown names are errors with file and line.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from lxml import etree

from ..errors import FileFormatError, UnknownNameError, VartengError
from ..xmlio import Attrs, elements, fmt, write_tree
from . import interp
from .clip import loop_time
from .keyframe import dof_id

if TYPE_CHECKING:
    from ..scene.skeleton import Skeleton
    from .keyframe import KeyframeAction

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

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, JointMoverAction):
            return NotImplemented
        return ((self.name, self.speed, self.cycle, self.model, self.movements)
                == (other.name, other.speed, other.cycle, other.model, other.movements))

    __hash__ = None  # type: ignore[assignment]

    @property
    def version(self) -> int:
        return self._version

    def touch(self) -> None:
        """Mark the action edited (after changing its movements in place): players recompile
        it at their next tick."""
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
                    raise FileFormatError(f"finalTime {dm.final} is before initialTime {dm.initial}", where,
                                          dm.line)
                if not 0.0 <= dm.target <= 1.0:
                    raise FileFormatError(f"finalPosition {dm.target} is outside [0, 1] (normalised DOF "
                                          "positions)", where, dm.line)
                if dm.noise is not None and not (dm.noise.length > 0 and dm.noise.amplitude >= 0):
                    raise FileFormatError("noise needs length > 0 and amplitude >= 0", where, dm.line)
                if dm.error is not None and not 0.0 < dm.error.peak_time < 1.0:
                    raise FileFormatError(f"error peak_time {dm.error.peak_time} must be inside (0, 1)",
                                          where,
                                          dm.line)

    def compile(self, skeleton: Skeleton) -> JointMoverClip:
        return JointMoverClip(self, skeleton)

    def to_tree(self) -> etree._Element:
        return write_joint_mover_tree(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the action as V-ART XML (atomic; ``load_action(path) == self``)."""
        write_tree(self.to_tree(), path)


# -- reading ------------------------------------------------------------------------------------

def _jm_interp(name: str, a: Attrs) -> str:
    c = interp.canonical(name)
    if c not in JM_TYPES:
        raise a.error(f"interpolation '{name}' is not one of V-ART's ({', '.join(JM_TYPES)})")
    return c


def read_joint_mover(root: etree._Element, file: str, skeleton: Skeleton | None) -> JointMoverAction:
    """Build a :class:`JointMoverAction` from a parsed ``<action>`` with ``<joint_movement>``
    children (names checked against ``skeleton`` when given)."""
    from ..schema import schema_errors

    errs = schema_errors(root, "vart-action.xsd", file)
    if errs:
        raise errs[0]
    a = Attrs(root, file)
    act = JointMoverAction(name=a.str("action_name"), speed=a.float("speed"), cycle=a.bool("cycle"),
                           model=a.str("model") if a.has("model") else None, path=Path(file),
                           skeleton=skeleton)
    for el in elements(root):
        if el.tag != "joint_movement":
            continue
        ja = Attrs(el, file)
        jm = JointMovement(ja.str("joint_name"), ja.float("duration"), line=el.sourceline)
        if ja.has("interpolation"):
            jm.interpolation = _jm_interp(ja.str("interpolation"), ja)
            jm.attribute_style = True
        for c in elements(el):
            ca = Attrs(c, file)
            if c.tag == "interpolation":
                jm.interpolation = _jm_interp(ca.str("type"), ca)
                jm.attribute_style = False
                jm.lo = ca.float("min") if ca.has("min") else None
                jm.hi = ca.float("max") if ca.has("max") else None
                for cc in elements(c):
                    if cc.tag in ("overshoot", "offset"):
                        setattr(jm, cc.tag, Attrs(cc, file).float("value"))
            elif c.tag == "dof_movement":
                try:
                    d = dof_id(ca.str("dofID"))
                except UnknownNameError as e:
                    raise ca.error(e.message) from None
                dm = DofMovement(d, ca.float("initialTime"), ca.float("finalTime"), ca.float("finalPosition"),
                                 ca.str("keyframe") if ca.has("keyframe") else None, line=c.sourceline)
                for cc in elements(c):
                    qa = Attrs(cc, file)
                    if cc.tag == "noise":
                        dm.noise = Noise(qa.float("amplitude"), qa.float("length"))
                    elif cc.tag == "error":
                        dm.error = MoveError(qa.float("overshoot", 0.0), qa.float("offset", 0.0),
                                             qa.float("peak_time", 0.9))
                jm.dofs.append(dm)
        act.movements.append(jm)
    act.validate()
    return act


# -- writing ------------------------------------------------------------------------------------

def write_joint_mover_tree(act: JointMoverAction) -> etree._Element:
    root = etree.Element("action", action_name=act.name, speed=fmt(act.speed),
                         cycle="true" if act.cycle else "false")
    if act.model is not None:
        root.set("model", act.model)
    for jm in act.movements:
        el = etree.SubElement(root, "joint_movement", joint_name=jm.joint, duration=fmt(jm.duration))
        plain = jm.lo is None and jm.hi is None and jm.overshoot is None and jm.offset is None
        if jm.attribute_style and plain:
            el.set("interpolation", jm.interpolation)
        else:
            ie = etree.SubElement(el, "interpolation", type=jm.interpolation)
            if jm.lo is not None:
                ie.set("min", fmt(jm.lo))
            if jm.hi is not None:
                ie.set("max", fmt(jm.hi))
            if jm.overshoot is not None:
                etree.SubElement(ie, "overshoot", value=fmt(jm.overshoot))
            if jm.offset is not None:
                etree.SubElement(ie, "offset", value=fmt(jm.offset))
        for dm in jm.dofs:
            de = etree.SubElement(el, "dof_movement", dofID=dm.dof, initialTime=fmt(dm.initial),
                                  finalTime=fmt(dm.final), finalPosition=fmt(dm.target))
            if dm.keyframe is not None:
                de.set("keyframe", dm.keyframe)
            if dm.noise is not None:
                etree.SubElement(de, "noise", amplitude=fmt(dm.noise.amplitude), length=fmt(dm.noise.length))
            if dm.error is not None:
                etree.SubElement(de, "error", overshoot=fmt(dm.error.overshoot), offset=fmt(dm.error.offset),
                                 peak_time=fmt(dm.error.peak_time))
    return root


# -- playing ------------------------------------------------------------------------------------

class _State:
    """Per-body playback state: status (N, M) 0 pending / 1 active / 2 done, start (N, M),
    cycle (N,) index of the cycle each body is in, noise sub-goals (N, Mn, K)."""

    __slots__ = ("status", "start", "cycle", "noise", "rng")


class JointMoverClip:
    """A joint-mover action compiled for one skeleton: all DOF movements as arrays, sorted by
    (DOF, end time). :meth:`sample` runs V-ART's semantics for every body at once."""

    stateful = True
    stateless_full = False

    def __init__(self, action: JointMoverAction, skeleton: Skeleton):
        self.action = action
        self.skeleton = skeleton
        self.channel_compiles = 0
        self._seen = -1
        self.refresh(force=True)

    def refresh(self, force: bool = False) -> bool:
        if not force and self.action.version == self._seen:
            return False
        self._seen = self.action.version
        self._compile()
        return True

    def _compile(self) -> None:
        act, sk = self.action, self.skeleton
        rows = []
        for jm in act.movements:
            for dm in jm.dofs:
                err = dm.error or (MoveError(jm.overshoot or 0.0, jm.offset or 0.0)
                                   if (jm.overshoot or jm.offset) else None)
                try:
                    dof = sk.dof_index(jm.joint, dm.dof)
                except UnknownNameError as e:
                    # an action loaded without a scene meets its skeleton here: keep file and line
                    where = os.fspath(act.path) if act.path else None
                    raise FileFormatError(e.message, where, dm.line or jm.line) from None
                rows.append((dof, dm.initial * jm.duration, dm.final * jm.duration,
                             dm.target, _CODE[jm.interpolation], 0.0 if jm.lo is None else jm.lo,
                             1.0 if jm.hi is None else jm.hi, err, dm.noise))
        rows.sort(key=lambda r: (r[0], r[2], r[1]))
        M = len(rows)
        self.n_moves = M
        self.channel_compiles += M
        self.m_dof = np.array([r[0] for r in rows], dtype=np.int64)
        self.ti = np.array([r[1] for r in rows])
        self.tf = np.array([r[2] for r in rows])
        self.span = self.tf - self.ti
        self.inv_span = np.divide(1.0, self.span, out=np.zeros(M), where=self.span > 0)
        offset = np.array([r[7].offset if r[7] else 0.0 for r in rows])
        self.goal = np.clip(np.array([r[3] for r in rows]) + offset, 0.0, 1.0)
        self.code = np.array([r[4] for r in rows], dtype=np.int64)
        self.lo = np.array([r[5] for r in rows])
        self.hi = np.array([r[6] for r in rows])
        self.overshoot = np.array([r[7].overshoot if r[7] else 0.0 for r in rows])
        self.peak = np.array([r[7].peak_time if r[7] else 0.9 for r in rows])
        self.has_over = self.overshoot != 0
        self.noisy = np.array([i for i, r in enumerate(rows) if r[8] is not None], dtype=np.int64)
        self.noise_amp = np.array([rows[i][8].amplitude for i in self.noisy])
        self.noise_len = np.array([rows[i][8].length for i in self.noisy])
        self.noise_k = int(max((math.ceil(1.0 / x - 1e-12) for x in self.noise_len), default=0))
        # output columns: the distinct DOFs; movements of one DOF are contiguous
        self.dofs, self.group_start = np.unique(self.m_dof, return_index=True)
        self.n_channels = self.dofs.size
        self.length = float(act.length)
        self.loop = act.loop
        self.speed = float(act.speed)
        self.markers: list[tuple[str, float]] = []
        # an additive joint-mover adds its DOFs' angles from zero rotation
        self.reference = sk.zero[self.dofs].copy()
        self._ar = np.arange(M)
        # the movement before each one on the same DOF (movements are sorted by DOF, then end)
        self._prev = np.maximum(self._ar - 1, 0)
        self._has_prev = np.zeros(M, dtype=bool)
        if M > 1:
            self._has_prev[1:] = self.m_dof[1:] == self.m_dof[:-1]

    def _draw_noise(self, st: _State, rows: np.ndarray) -> None:
        """New noise sub-goals for bodies ``rows``: index i sits at u = i·length; index 0 and every
        index from the end of the movement (u = 1) on are zero."""
        if not self.noisy.size:
            return
        k = self.noise_k + 1
        sub = st.rng.uniform(-0.5, 0.5, size=(rows.size, self.noisy.size, k)) * self.noise_amp[None, :, None]
        n_int = np.ceil(1.0 / self.noise_len - 1e-12).astype(np.int64)
        zero = np.arange(k)[None, :] >= n_int[:, None]  # (Mn, k)
        zero[:, 0] = True
        sub[:, zero] = 0.0
        st.noise[rows] = sub

    def start(self, bodies: int, rng: np.random.Generator | None = None, at: float = 0.0) -> _State:
        """Fresh per-body state; ``at`` (s of action time): movements that end by then count as done."""
        st = _State()
        M = self.n_moves
        st.rng = rng if rng is not None else np.random.default_rng(0)
        st.status = np.zeros((bodies, M), dtype=np.int8)
        if at > 0:
            tau = float(loop_time(np.array([at]), self.length, self.loop)[0])
            st.status[:, self.tf <= tau] = 2
        st.start = np.zeros((bodies, M))
        cyc = math.floor(at / self.length) if (self.length > 0 and self.loop == "repeat") else 0
        st.cycle = np.full(bodies, cyc, dtype=np.int64)
        st.noise = np.zeros((bodies, self.noisy.size, self.noise_k + 1))
        self._draw_noise(st, np.arange(bodies))
        return st

    def local_time(self, t: np.ndarray) -> np.ndarray:
        return loop_time(t, self.length, self.loop)

    def _curve(self, u: np.ndarray, start: np.ndarray) -> np.ndarray:
        """Value (N, M) at movement fractions ``u`` (N, M) from ``start`` (N, M)."""
        code = self.code
        f = np.where(code == 0, u, 0.5 - 0.5 * np.cos(np.pi * u))
        if (code == 2).any():
            f = np.where(code == 2, self.lo + (self.hi - self.lo) * f, f)
        goal = self.goal
        if not self.has_over.any():
            return start + (goal - start) * f
        # overshoot: to goal + overshoot·range by peak_time with the movement's curve, then back
        rng = goal - start
        top = goal + self.overshoot * rng
        pk = self.peak
        u1 = np.clip(u / pk, 0.0, 1.0)
        f1 = np.where(code == 0, u1, 0.5 - 0.5 * np.cos(np.pi * u1))
        if (code == 2).any():
            f1 = np.where(code == 2, self.lo + (self.hi - self.lo) * f1, f1)
        u2 = np.clip((u - pk) / (1.0 - pk), 0.0, 1.0)
        first = start + (top - start) * f1
        second = top + (goal - top) * (0.5 - 0.5 * np.cos(np.pi * u2))
        over = np.where(u <= pk, first, second)
        return np.where(self.has_over, over, start + rng * f)

    def _noise(self, st: _State, u: np.ndarray) -> np.ndarray:
        """Noise (N, Mn) at fractions ``u`` (N, Mn) of the noisy movements."""
        L = self.noise_len
        x = u / L
        k = np.minimum(np.floor(x).astype(np.int64), self.noise_k - 1)
        k = np.maximum(k, 0)
        a = np.take_along_axis(st.noise, k[..., None], axis=2)[..., 0]
        b = np.take_along_axis(st.noise, (k + 1)[..., None], axis=2)[..., 0]
        end = np.minimum((k + 1) * L, 1.0)
        w = np.clip((u - k * L) / (end - k * L), 0.0, 1.0)
        return a + (b - a) * (0.5 - 0.5 * np.cos(np.pi * w))

    def sample(self, t: np.ndarray, out=None, state: _State | None = None, base: np.ndarray | None = None):
        """Values (N, C) and written mask (N, C) of the action's DOFs at action times ``t`` (N,);
        ``base`` (N, n_dofs) is the current pose (the relative start), ``state`` from :meth:`start`."""
        st = state
        N = t.shape[0]
        M = self.n_moves
        T = self.length
        t = np.maximum(t, 0.0)
        tau = loop_time(t, T, self.loop)
        if base is not None:
            cur = base[:, self.m_dof]
        else:
            cur = np.broadcast_to(self.skeleton.rest[self.m_dof], (N, M))
        goal = self.goal
        tail = None
        if self.loop == "repeat" and T > 0:
            cyc = np.floor(t / T).astype(np.int64)
            wrapped = cyc != st.cycle
            if wrapped.any():
                # the old cycle's movements not yet finished are passed: they end at their targets
                tail = wrapped[:, None] & (st.status != 2)
                rows = np.flatnonzero(wrapped)
                st.status[rows] = 0
                st.cycle[rows] = cyc[rows]
                self._draw_noise(st, rows)
        status = st.status
        ti, tf = self.ti, self.tf
        tcol = tau[:, None]
        newly = (status == 0) & (tcol > ti)
        ended = (status != 2) & (tcol >= tf)
        if newly.any():
            # a movement starts from the DOF's current position, or from the target of the
            # movement of the same DOF just before it if that one ended within this very tick
            pv = self._prev
            start = np.where(self._has_prev & ended[:, pv], goal[pv], cur)
            st.start = np.where(newly, start, st.start)
        active = (tcol > ti) & (tcol < tf) & (status != 2)
        u = np.clip((tcol - ti) * self.inv_span, 0.0, 1.0)
        vals = self._curve(u, st.start)
        if self.noisy.size:
            nz = self._noise(st, u[:, self.noisy])
            vals[:, self.noisy] += nz
        vals = np.where(ended, goal, vals)
        write = active | ended
        st.status = np.where(ended, 2, np.where(active, 1, status)).astype(np.int8)
        ar = self._ar
        key = np.where(write, M + ar, -1)
        if tail is not None:
            key = np.where(~write & tail, ar, key)
            vals = np.where(~write & tail, goal, vals)
        best = np.maximum.reduceat(key, self.group_start, axis=1) if M else np.zeros((N, 0), np.int64)
        written = best >= 0
        pick = np.where(written, best % M if M else 0, 0)
        out_vals = np.take_along_axis(vals, pick, axis=1)
        return np.clip(out_vals, 0.0, 1.0), written

    def __repr__(self) -> str:
        return f"<JointMoverClip '{self.action.name}' {self.n_moves} movements on {self.n_channels} DOFs>"


# -- conversion ---------------------------------------------------------------------------------

def to_keyframe(action: JointMoverAction, scene=None, start_pose: np.ndarray | None = None) -> KeyframeAction:
    """The keyframe action that plays like ``action``: each DOF movement's start and end become
    keys, its interpolation the type of the segment between them (range_sine keeps its range), an
    overshoot an extra key at its peak. A relative start is resolved against the pose it would
    start from: ``start_pose`` (n_dofs,), the rest pose by default, then each movement's end.
    Noise is random and cannot be keyed: it is dropped with a warning. A cyclic action converts
    its first cycle."""
    from .action import _skeleton
    from .keyframe import Channel, Key, KeyframeAction, Settings

    sk = _skeleton(scene) or action.skeleton
    if sk is None:
        raise VartengError("to_keyframe needs the scene the action is for (to resolve relative starts)")
    pose = sk.rest_pose() if start_pose is None else np.asarray(start_pose, dtype=np.float64)
    moves: dict[tuple[str, str], list] = {}
    noisy = False
    for jm in action.movements:
        for dm in jm.dofs:
            sk.dof_index(jm.joint, dm.dof)
            moves.setdefault((jm.joint, dm.dof), []).append((dm.initial * jm.duration, dm.final * jm.duration,
                                                              jm, dm))
            noisy |= dm.noise is not None
    if noisy:
        warnings.warn(f"action '{action.name}': noise is random and is not written as keys", stacklevel=2)
    kf = KeyframeAction(name=action.name, speed=action.speed, loop=action.loop, model=action.model,
                        duration=action.length, settings=Settings(interpolation="linear"), skeleton=sk)
    for (j, d), ms in moves.items():
        ms.sort(key=lambda m: (m[1], m[0]))
        cur = float(pose[sk.dof_index(j, d)])
        keys: dict[float, Key] = {}

        def put(t: float, v: float, kind: str | None = None, keys=keys, **kw) -> None:
            k = keys.get(t)
            if k is None:
                keys[t] = Key(t, float(np.clip(v, 0.0, 1.0)), kind, **kw)
            else:
                k.value = float(np.clip(v, 0.0, 1.0))
                if kind is not None:
                    k.interpolation = kind
        seen_dup: set = set()
        for ti, tf, jm, dm in ms:
            sig = (ti, tf, dm.target, jm.interpolation)
            if sig in seen_dup:
                continue  # a repeated joint_movement changes nothing
            seen_dup.add(sig)
            err = dm.error or (MoveError(jm.overshoot or 0.0, jm.offset or 0.0)
                               if (jm.overshoot or jm.offset) else None)
            goal = float(np.clip(dm.target + (err.offset if err else 0.0), 0.0, 1.0))
            if tf == ti:
                put(ti, goal, "step")
                cur = goal
                continue
            if ti in keys:
                # the previous movement ended here: this one leaves from that key
                keys[ti].interpolation = jm.interpolation
            else:
                put(ti, cur, jm.interpolation)
            if jm.interpolation == "range_sine" and (jm.lo is not None or jm.hi is not None):
                raise VartengError(f"{j}.{d}: a range_sine with a sub-range cannot be keyed exactly "
                                   "(its ends jump)")
            if err and err.overshoot:
                top = goal + err.overshoot * (goal - cur)
                put(ti + err.peak_time * (tf - ti), top, "ease-in_ease-out")
            put(tf, goal, "linear")
            cur = goal
        kf.channels[(j, d)] = Channel([keys[t] for t in sorted(keys)])
    kf.validate()
    return kf


def to_joint_mover(action: KeyframeAction) -> JointMoverAction:
    """The joint-mover action that plays like keyframe ``action``, where that is representable:
    segments of type linear, ease-in_ease-out, range_sine (its full range) or step, no per-DOF
    delay or advance, loop once or repeat, and every channel's first key at time 0 (a joint-mover
    DOF starts from the current pose, a keyframe channel holds its first value). Each segment
    becomes a DOF movement with times over the action's length; a key at 0 and a step become
    instant movements (``initialTime == finalTime``). Markers are dropped with a warning.
    Anything else is a :class:`VartengError` naming the channel."""
    T = action.length
    if T <= 0:
        raise VartengError(f"action '{action.name}' lasts 0 s: a joint-mover action needs a duration")
    if action.loop == "ping-pong":
        raise VartengError("ping-pong loops have no joint-mover equivalent")
    if action.markers:
        warnings.warn(f"action '{action.name}': markers have no joint-mover equivalent and are dropped",
                      stacklevel=2)
    by_joint: dict[tuple[str, str], JointMovement] = {}
    order: list[JointMovement] = []
    for (j, d), ch in action.channels.items():
        if action.resolve(j, d, "delay") or action.resolve(j, d, "advance"):
            raise VartengError(f"{j}.{d}: per-DOF delay/advance has no joint-mover equivalent")
        keys = ch.keys
        if keys[0].time != 0.0:
            raise VartengError(f"{j}.{d}: its first key is at {keys[0].time} s, not 0 (a joint-mover DOF "
                               "would start from the current pose instead of holding that value)")

        def jm_for(kind: str, lo=None, hi=None, _j=j) -> JointMovement:
            k = (_j, kind, lo, hi)
            jm = by_joint.get(k)
            if jm is None:
                jm = JointMovement(_j, T, kind, lo=lo, hi=hi)
                by_joint[k] = jm
                order.append(jm)
            return jm
        jm_for("linear").dofs.append(DofMovement(d, 0.0, 0.0, keys[0].value))
        for a, b in zip(keys, keys[1:], strict=False):
            kind = action.resolve(j, d, "interpolation", a) or "linear"
            ta, tb = a.time / T, b.time / T
            if kind == "step":
                jm_for("linear").dofs.append(DofMovement(d, tb, tb, b.value))
            elif kind in ("linear", "ease-in_ease-out"):
                jm_for(kind).dofs.append(DofMovement(d, ta, tb, b.value))
            elif kind == "range_sine":
                lo, hi = action.resolve(j, d, "min"), action.resolve(j, d, "max")
                if (lo or 0.0) != 0.0 or (1.0 if hi is None else hi) != 1.0:
                    raise VartengError(f"{j}.{d}: range_sine with a sub-range at {a.time} s is not "
                                       "representable")
                jm_for("range_sine").dofs.append(DofMovement(d, ta, tb, b.value))
            else:
                raise VartengError(f"{j}.{d}: the {kind} segment at {a.time} s has no joint-mover equivalent "
                                   f"(V-ART interpolates with {', '.join(JM_TYPES)})")
    jma = JointMoverAction(action.name, action.speed, action.cycle, action.model, order, None,
                           action.skeleton)
    jma.validate()
    return jma
