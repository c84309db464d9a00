"""Feet: their soles, their contacts with the floor, and root motion extracted from them.

- :class:`Feet`: which joints are feet and where their soles are — a heel and a toe point per
  foot in the foot joint's coordinates, found from the geometry hanging from the joint (the
  lowest rear and front points of its spheres and cylinders in the rest model; a foot without
  geometry uses its pivot). :meth:`Feet.points` gives them in world space for a batch of world
  matrices.
- :class:`FootContacts`: contacts detected from the motion, per body and foot, with hysteresis: a
  foot comes down when its lowest sole point is within ``down_height`` of the floor and moves
  slower than ``down_speed`` horizontally; it lifts when it rises above ``up_height`` or moves
  faster than ``up_speed``. Changes are ``foot_down`` / ``foot_up`` events of the player, one
  per foot and tick for all the bodies whose foot changed (``name``: the foot joint,
  ``detail``: a :class:`Contact` with those bodies and where their feet are), so a crowd of
  thousands posts a few events a tick, not thousands. For a crowd the per-tick work runs a
  numba kernel (:mod:`varteng.runtime._root_jit`, the numpy code its tested reference).
- :class:`Extractor`: root motion for ``play(..., root_motion="extract")``: the body moves so that
  its stance foot does not — the horizontal travel of the sole points, weighted towards the
  lowest (a soft minimum over the heights, so double support hands over smoothly), and the body
  is lifted so that its lowest sole point is on the floor.

Heights are world Y above ``floor`` (metres, default 0); speeds are metres per second.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import VartengError
from ..scene import fk
from .root import _kernels, root_matrices

#: from this many bodies the contact update runs the numba kernel (when the JIT is on)
JIT_MIN_BODIES = 64

#: a foot's float64 record (``FootContacts._state``, (B, F, STATE)): where each value starts —
#: the last heel and toe x, z (4), the lowest sole point (3), the slip (3), height, speed
PREV, LOWEST, SLIP, HEIGHT, SPEED, STATE = 0, 4, 7, 10, 11, 12
#: its int8 record (``FootContacts._flags``, (B, F, 4)): down (0/1), change (+1, -1, 0), which
#: sole point is lowest (0 the heel, 1 the toe), one byte unused
DOWN, CHANGE, LOW = 0, 1, 2


def _geometry_box(sk, j: int) -> tuple[np.ndarray, np.ndarray] | None:
    """Bounding box (lo, hi) (3,) in the rest model of the spheres and cylinders of joint j."""
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for a in sk.attachments:
        if a.joint != j:
            continue
        n = a.node
        if n.kind == "sphere":
            c = a.local[:3, 3]
            r = float(n.radius)
            lo, hi = np.minimum(lo, c - r), np.maximum(hi, c + r)
        elif n.kind == "cylinder":
            r, h = float(n.radius), float(n.height)
            for z in (0.0, h):
                for ang in np.linspace(0.0, 2 * math.pi, 16, endpoint=False):
                    p = a.local @ np.array([r * math.cos(ang), r * math.sin(ang), z, 1.0])
                    lo, hi = np.minimum(lo, p[:3]), np.maximum(hi, p[:3])
    if not np.all(np.isfinite(lo)):
        return None
    return lo, hi


class Feet:
    """The feet of a skeleton: ``joints`` (F,) indices, ``points`` (F, 2, 3) heel and toe in each
    foot joint's coordinates (metres; for the rest model, where the body faces +Z).

    ``names``: foot joints (default: every joint whose name contains ``foot``, e.g. the
    humanoid's ``L_footJoint`` and ``R_footJoint``). A skeleton without feet raises
    :class:`VartengError`."""

    def __init__(self, skeleton, names: Sequence[str] | None = None):
        sk = skeleton
        if names is None:
            names = [n for n in sk.joint_names if "foot" in n.lower()]
        if not names:
            raise VartengError("this skeleton has no feet (no joint named '*foot*'; pass the foot joints' names)")
        self.skeleton = sk
        self.names = list(names)
        self.joints = np.array([sk.joint_index(n) for n in self.names], dtype=np.int64)
        zero = sk.forward(sk.zero_pose())
        pts = np.zeros((len(self.names), 2, 3))
        for f, j in enumerate(self.joints):
            box = _geometry_box(sk, int(j))
            pivot_model = (zero[j] @ np.append(sk.pivot[j], 1.0))[:3]
            if box is None:
                model = np.array([pivot_model, pivot_model])
            else:
                lo, hi = box  # in the foot joint's coordinates (where its world matrix applies)
                if not np.allclose(zero[j], np.eye(4), rtol=0.0, atol=1e-12):
                    # a joint whose frame is not the model's at zero pose (BVH, glTF: the joint's
                    # offset is in its matrix): the box's corners into the model's frame
                    c = np.array(np.meshgrid(*zip(lo, hi, strict=True), indexing="ij")).reshape(3, -1)
                    m = zero[j][:3, :3] @ c + zero[j][:3, 3:4]
                    lo, hi = m.min(axis=1), m.max(axis=1)
                model = np.array([[pivot_model[0], lo[1], lo[2]], [pivot_model[0], lo[1], hi[2]]])
            inv = np.linalg.inv(zero[j])
            pts[f] = (inv[:3, :3] @ model.T).T + inv[:3, 3]
        self.points = pts

    @property
    def count(self) -> int:
        return len(self.names)

    def points_in(self, world: np.ndarray, root: np.ndarray | None = None) -> np.ndarray:
        """Sole points (B, F, 2, 3) of world matrices ``world`` (B, J, 4, 4), float64; with
        ``root`` (B, 4, 4) they are moved by it (``world`` then being the local world)."""
        W = np.asarray(world)[:, self.joints].astype(np.float64, copy=False)  # (B, F, 4, 4)
        if root is not None:
            W = np.matmul(root[:, None], W)
        p = np.einsum("bfij,fkj->bfki", W[..., :3, :3], self.points)
        p += W[..., None, :3, 3]
        return p


@dataclass(frozen=True, eq=False)
class Contact:
    """The ``detail`` of a ``foot_down`` / ``foot_up`` event: ``foot`` index in
    :attr:`Feet.names`, ``bodies`` (n,) the indices of the bodies whose foot came down (or
    lifted) this tick, ``positions`` (n, 3) where their lowest sole points are (world, metres)."""

    foot: int
    bodies: np.ndarray
    positions: np.ndarray

    @property
    def body(self) -> int:
        """The first body's index (the body, for a player of one)."""
        return int(self.bodies[0])

    @property
    def position(self) -> tuple[float, float, float]:
        """The first body's sole point."""
        return tuple(float(x) for x in self.positions[0])  # type: ignore[return-value]


class FootContacts:
    """Foot contacts of every body from the motion, with hysteresis (see the module doc).

    ``down`` (B, F) bool: the feet on the floor now; ``anchor`` (B, F, 3): where each foot's
    lowest sole point was when it came down (world metres); ``slip`` (B, F, 3): how far the
    contact has slid horizontally since (world metres; summed tick by tick on the sole point that
    is lowest, so a foot rolling from heel to toe does not count as sliding); ``height`` and
    ``speed`` (B, F): the last tick's values; ``lowest`` (B, F, 3) the lowest sole point now and
    ``low`` (B, F) int8 which one it is (0 the heel, 1 the toe). ``down_height`` < ``up_height``
    (m) and ``down_speed`` < ``up_speed`` (m/s) are the two thresholds of the hysteresis;
    ``floor`` the floor's height (m).
    """

    def __init__(self, skeleton, bodies: int, feet: Sequence[str] | None = None, *, floor: float = 0.0,
                 down_height: float = 0.03, up_height: float = 0.05, down_speed: float = 0.1,
                 up_speed: float = 0.2):
        vals = {"floor": floor, "down_height": down_height, "up_height": up_height,
                "down_speed": down_speed, "up_speed": up_speed}
        for n, v in vals.items():
            if not math.isfinite(float(v)):
                raise VartengError(f"{n}={v!r} must be a finite number")
        if not 0 < down_height < up_height:
            raise VartengError(f"need 0 < down_height ({down_height}) < up_height ({up_height}) metres")
        if not 0 < down_speed < up_speed:
            raise VartengError(f"need 0 < down_speed ({down_speed}) < up_speed ({up_speed}) m/s")
        self.feet = feet if isinstance(feet, Feet) else Feet(skeleton, feet)
        F = self.feet.count
        self.bodies = int(bodies)
        self.floor = float(floor)
        self.down_height, self.up_height = float(down_height), float(up_height)
        self.down_speed, self.up_speed = float(down_speed), float(up_speed)
        # what a tick reads and writes of a foot, side by side in two records per foot (the
        # kernel's loads and stores go to one place per foot, not to eight arrays): ``_state``
        # (B, F, STATE) float64 and ``_flags`` (B, F, 4) int8; the attributes are views of them
        self._state = np.zeros((self.bodies, F, STATE))
        self._flags = np.zeros((self.bodies, F, 4), dtype=np.int8)
        self._prev_points = self._state[..., PREV:PREV + 4].reshape(self.bodies, F, 2, 2)  # last x, z of heel, toe
        self.lowest = self._state[..., LOWEST:LOWEST + 3]
        self.slip = self._state[..., SLIP:SLIP + 3]
        self.height = self._state[..., HEIGHT]
        self.height[:] = np.inf
        self.speed = self._state[..., SPEED]
        self.down = self._flags[..., DOWN].view(np.bool_)
        self.change = self._flags[..., CHANGE]
        self.low = self._flags[..., LOW]  # 0: the heel is lowest, 1: the toe
        self.anchor = np.zeros((self.bodies, F, 3))
        self._trig = np.full((self.bodies, 3), np.nan)  # the kernel's cache of each heading's cosine and sine
        self._scratch: np.ndarray | None = None  # foot_changes' scratch
        self._runs: np.ndarray | None = None  # the kernel's per-chunk lists of changes (chunk_changes)
        self._where: np.ndarray | None = None  # and their sole points
        self._has_prev = False
        self.tick = -1  # the tick of the last update

    def update_world(self, player, world: np.ndarray, roots) -> None:
        """Update for ``player``'s current tick from its local world matrices ``world`` (B, J, 4,
        4) and root transforms ``roots``: the root stage's parts (pos, heading, lift, tilt) (see
        :meth:`varteng.runtime.root.RootStage.parts`); once per tick (a second call in the same
        tick does nothing). Posts the ``foot_down`` / ``foot_up`` events."""
        if player.tick == self.tick:
            return
        job = self.job(player, world, roots)
        if job is not None:
            fk.run_chunked(self.bodies, job.run)  # on the FK threads from fk.PARALLEL_MIN bodies
            job.finish(player)
            return
        w = np.asarray(world).reshape(-1, *np.shape(world)[-3:])
        self.update(self.feet.points_in(w, root_matrices(*roots)), player.dt, player.tick)
        self.post(player)

    def job(self, player, world: np.ndarray, roots) -> ContactJob | None:
        """This tick's update in the numba kernel as a :class:`ContactJob` to run chunk by chunk
        (the player's fused pass runs it right after each chunk's FK), or None when the numpy
        reference serves (fewer than ``JIT_MIN_BODIES`` bodies, the JIT off, already updated this
        tick). ``world`` is read when the job runs: it may still be being computed now."""
        if player.tick == self.tick or self.bodies < JIT_MIN_BODIES or not _jit_on():
            return None
        w = np.asarray(world)
        if w.ndim != 4 or w.shape[0] != self.bodies or not w.flags.c_contiguous:
            return None
        if self._scratch is None:
            self._scratch = np.empty(self.change.size + 1, dtype=np.int64)
        if self._runs is None:
            self._runs = np.zeros((self.bodies, 2), dtype=np.int64)
            self._where = np.zeros((self.change.size, 3))
        pos, heading, lift, tilt = roots
        return ContactJob(self, (
            w, self.feet.joints, self.feet.points, pos, heading, lift,
            np.zeros((0, 4)) if tilt is None else np.ascontiguousarray(tilt), self._has_prev, float(player.dt),
            self.floor, self.down_height, self.up_height, self.down_speed, self.up_speed, self._state, self._flags,
            self.anchor, self._trig, self._scratch, self._where, self._runs))

    def finished(self, player) -> None:
        """After a :class:`ContactJob` has run on every body: post the events (from the lists of
        changes its chunks made: no pass over every foot in the ticking thread)."""
        _root_jit = _kernels()
        self.tick = player.tick
        self._has_prev = True
        self._post_grouped(player, _root_jit.chunk_changes(self._scratch, self._where, self._runs, self.feet.count))

    def _post_grouped(self, player, grouped: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
        found, where, starts = grouped
        cuts = starts.tolist()
        for f in range(self.feet.count):
            for g, kind in ((2 * f, "foot_down"), (2 * f + 1, "foot_up")):
                a, b = cuts[g], cuts[g + 1]
                if b > a:
                    player.post_event(kind, None, self.feet.names[f], Contact(f, found[a:b], where[a:b]))

    def post(self, player) -> None:
        """Post this tick's ``foot_down`` / ``foot_up`` events from :attr:`change`: one per foot
        and kind, for all its bodies at once."""
        if self.bodies >= JIT_MIN_BODIES and _jit_on():  # one pass of a kernel over a crowd's feet
            _root_jit = _kernels()

            if self._scratch is None:
                self._scratch = np.empty(self.change.size + 1, dtype=np.int64)
            self._post_grouped(player, _root_jit.foot_changes(self._flags, self._state, self._scratch))
            return
        flat = np.flatnonzero(self.change.reshape(-1))  # the few (body, foot) that changed
        if not flat.size:
            return
        F = self.feet.count
        body, foot = np.divmod(flat, F)
        code = self.change.reshape(-1)[flat]
        for f in range(F):
            for kind, c in (("foot_down", 1), ("foot_up", -1)):
                bodies = body[(foot == f) & (code == c)]
                if bodies.size:
                    player.post_event(kind, None, self.feet.names[f], Contact(f, bodies, self.lowest[bodies, f]))

    def reset(self) -> None:
        """Forget the previous points (after a jump: the next update measures no speed)."""
        self._has_prev = False

    def update(self, points: np.ndarray, dt: float, tick: int) -> None:
        """Update from sole points (B, F, 2, 3) in world space ``dt`` seconds after the last
        ones (the numpy reference of the kernel): :attr:`change` (B, F) is then +1 where a foot
        came down, -1 where one lifted, 0 elsewhere."""
        self.tick = tick
        h = points[..., 1] - self.floor                              # (B, F, 2)
        low = np.argmin(h, axis=2)                                   # the lower of heel and toe
        height = np.take_along_axis(h, low[..., None], axis=2)[..., 0]
        prev = self._prev_points if self._has_prev else None
        sel = low[..., None, None].repeat(3, axis=3)
        if prev is None or dt <= 0:
            speed = np.zeros_like(height)
            moved = np.zeros(height.shape + (2,))
        else:
            # the same material point's motion (the lowest now), not a jump from heel to toe
            moved = np.take_along_axis(points[..., ::2] - prev, sel[..., :2], axis=2)[:, :, 0]   # (B, F, 2): x, z
            speed = np.hypot(moved[..., 0], moved[..., 1]) / dt
        self._prev_points[...] = points[..., ::2]
        self._has_prev = True
        self.lowest[:] = np.take_along_axis(points, sel, axis=2)[:, :, 0]
        was = self.down
        down_now = np.where(was, (height <= self.up_height) & (speed <= self.up_speed),
                            (height <= self.down_height) & (speed <= self.down_speed))
        came = down_now & ~was
        left = was & ~down_now
        stay = down_now & was
        self.slip[..., 0] += np.where(stay, moved[..., 0], 0.0)
        self.slip[..., 2] += np.where(stay, moved[..., 1], 0.0)
        if came.any():
            self.anchor[came] = self.lowest[came]
            self.slip[came] = 0.0
        self.down[:] = down_now
        self.height[:] = height
        self.speed[:] = speed
        self.change[:] = came.astype(np.int8) - left.astype(np.int8)
        self.low[:] = low


class ContactJob:
    """One tick's contact update in the numba kernel, for bodies in chunks
    (:meth:`FootContacts.job`): :meth:`run` ``(b0, b1)`` from any thread (it releases the GIL;
    chunks must not overlap), then :meth:`finish` once, in the player's thread."""

    __slots__ = ("contacts", "args", "kernel")

    def __init__(self, contacts: FootContacts, args: tuple):
        _root_jit = _kernels()

        self.contacts = contacts
        self.args = args
        self.kernel: Any = _root_jit.sole_contacts

    def run(self, b0: int, b1: int) -> None:
        self.kernel(*self.args, b0, b1)

    def finish(self, player) -> None:
        self.contacts.finished(player)


def _jit_on() -> bool:
    return fk.jit_enabled()


class Extractor:
    """Root motion extracted from the motion (``root_motion="extract"``): see the module doc.

    ``softness`` (m): the soft minimum's scale; a foot ``softness`` higher than the lowest one
    counts e⁻¹ as much."""

    def __init__(self, skeleton, feet: Feet | None = None, softness: float = 0.01):
        self.skeleton = skeleton
        self.feet = feet if feet is not None else Feet(skeleton)
        self.softness = float(softness)

    def weights(self, pts: np.ndarray) -> np.ndarray:
        """Soft-minimum weights (B, F, 2) of the sole points' heights, summing to 1 per body."""
        h = pts[..., 1]
        B = h.shape[0]
        flat = h.reshape(B, -1)
        e = np.exp(-(flat - flat.min(axis=1, keepdims=True)) / self.softness)
        return (e / e.sum(axis=1, keepdims=True)).reshape(h.shape)

    def step(self, prev: np.ndarray | None, cur: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
        """(trajectory delta (B, 3) or None without ``prev``, lift (B,)) from sole points
        ``prev`` and ``cur`` (B, F, 2, 3) in body space."""
        lift = -cur[..., 1].reshape(cur.shape[0], -1).min(axis=1)
        if prev is None:
            return None, lift
        w = self.weights(cur)
        d = cur - prev
        dx = -(w * d[..., 0]).reshape(cur.shape[0], -1).sum(axis=1)
        dz = -(w * d[..., 2]).reshape(cur.shape[0], -1).sum(axis=1)
        return np.stack([dx, dz, np.zeros_like(dx)], axis=-1), lift
