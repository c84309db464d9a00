"""The player: actions on a fixed-rate clock, mixed into one pose per body (DESIGN.md "Time").

The body's pose is state (as in V-ART): a DOF keeps whatever value it was last given, so when an
action ends its DOFs stay where it left them. One tick (:meth:`Player.tick_once`) runs, in order:

1. **boundary**: commands queued from other threads (:meth:`Player.call_soon`, used by
   :meth:`Handle.replace`), then every playing action's live edits (its clip recompiles the
   touched channels only);
2. **sample**: each playing action evaluates its channels for all bodies at its own time;
3. **blend**: DOF claims are cleared; *override* actions write in priority order (higher
   first; equal priority: the one started first), each taking ``weight × fade × mask`` of what is
   left of every DOF it writes, so an action of priority P writes a DOF only if nothing of higher
   priority took all of it this tick (V-ART's rule: at weight 1 the first writer wins, a higher
   priority always wins), and two actions fading across each other share it. What no action
   covers comes from the pose state, which is updated wherever the override actions covered a DOF
   completely. *Additive* actions then add ``weight × (value − value at the action's start)``.
   Positions are clamped to [0, 1];
4. **constraints**: each item of :attr:`Player.constraints` gets ``item.apply(player, pose)``
   with ``pose`` the (bodies, n_dofs) float array of this tick, to modify in place (IK pins);
   the result is :attr:`Player.pose` but not the animation state (removing a constraint gives the
   animated pose back);
5. **FK**: :attr:`Player.world` ← ``scene.skeleton.forward(pose)``.

Every mix of keyframe actions (any number, both layers, weights, fades, masks, priorities, offsets,
Bézier segments) takes a numba pass when the JIT is on (:mod:`varteng.runtime._tick_jit`):
sampling, blending and the clamps in one pass over the bodies, and with no constraints FK of
each chunk of bodies right after it, on the FK threads. It gives what the numpy path gives
(``tests/test_tick_jit.py``); a tick with a joint-mover clip playing takes the numpy path;
``VARTENG_NO_JIT=1`` turns the pass off with the FK kernel. In that fused pass
:attr:`Player.timings` shares the pass's time out between ``blend`` and ``fk`` in the
proportion of the threads' time in each.

Events (``loop``, ``finished``, ``marker``, ``stopped``, and ``reload``/``reload_failed`` posted by
a file watcher) are collected during the tick and delivered after it: to every callable in
:attr:`Player.callbacks` and to the queue read by :meth:`Player.poll_events`. Loop and marker
events follow body 0's time; ``finished`` comes when every body has finished.

:attr:`Player.timings` holds the seconds each stage took in the last tick (``boundary``,
``sample``, ``blend``, ``constraints``, ``fk``, ``total``).
"""

from __future__ import annotations

import math
import os
import threading
import time as _time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, VartengError
from ..scene import fk as _fk
from ..scene.model import Scene
from .clock import Clock
from .root import ROOT_MODES, RootStage

LAYERS = ("override", "additive")


@dataclass(frozen=True)
class Event:
    """Something that happened during a tick. ``kind``: ``loop``, ``finished``, ``marker``,
    ``stopped``, ``reload`` or ``reload_failed``; ``name``: the marker's name (or the action's);
    ``detail``: the loop count, or the error of a failed reload."""

    kind: str
    handle: Handle | None
    tick: int
    time: float
    name: str | None = None
    detail: Any = field(default=None, compare=False)


class Handle:
    """One action playing on a :class:`Player` (returned by :meth:`Player.play`).

    Attributes a program may change at any time (they take effect at the next tick): ``weight``
    (0–1), ``priority`` (int), ``layer`` (``override`` or ``additive``). Methods: :meth:`pause`,
    :meth:`resume`, :meth:`stop`, :meth:`seek`, :meth:`set_speed`, :meth:`replace`.
    """

    def __init__(self, player: Player, action, clip, weight: float, speed: float, priority: int,
                 fade: float, offset, layer: str, mask, ttl: float | None, seq: int):
        self.player = player
        self.action = action
        self.clip = clip
        self.weight = float(weight)
        self.priority = int(priority)
        self.layer = layer
        self.path: Path | None = None
        self._seq = seq
        self._speed = float(speed)
        self._clip_speed = clip.speed
        tick = player.clock.tick
        self._anchor_tick = tick
        self._anchor_local = 0.0
        self._paused = False
        self._fade_tick = tick
        self._fade_in = float(fade)
        self._stop_tick: int | None = None
        self._fade_out = 0.0
        self._stop_from = 1.0
        self._ttl_tick = None if ttl is None else tick + int(round(ttl * player.rate))
        self.finished = False
        self.stopped = False
        off = np.asarray(offset, dtype=np.float64)
        if off.ndim not in (0, 1) or (off.ndim == 1 and off.shape[0] != player.bodies):
            raise VartengError(f"offset must be a scalar or one value per body ({player.bodies}), "
                               f"not shape {off.shape}")
        if not np.all(np.isfinite(off)):
            raise VartengError("offset must be finite")
        # seconds of player time → action time at the speed of the start
        self._offsets = np.broadcast_to(off * self._rate(), (player.bodies,)).astype(np.float64)
        self._has_offsets = bool(np.any(self._offsets != 0))
        self._mask_spec = mask
        self._mask_dofs = player._dof_mask(mask)
        self._colmask_for: Any = None
        self._colmask: np.ndarray | None = None
        self._prev_local: float | None = None
        self._loops = 0
        self.state = clip.start(player.bodies, np.random.default_rng([player.seed, seq]))
        self.ghost = False
        self._buf: np.ndarray | None = None  # (bodies, n_dofs) sampling buffer, reused every tick
        self.watcher = None  # a FileWatcher when played with watch=True
        self.root_motion = "in_place"  # apply | in_place | extract (set by Player.play)
        self.epoch = 0  # bumped by a seek or a swap: the root stage carries on from the new time

    # -- time -------------------------------------------------------------------------------------
    def _rate(self) -> float:
        return self._speed * self.clip.speed

    def local_time(self, tick: int | None = None) -> float:
        """Action time (s) of body 0 at ``tick`` (default: the player's), before the loop mode."""
        tick = self.player.clock.tick if tick is None else tick
        if self._paused:
            return self._anchor_local - self._offsets[0]
        run = (tick - self._anchor_tick) / self.player.rate * self._rate()
        return self._anchor_local + run - self._offsets[0]

    @property
    def time(self) -> float:
        """Seconds inside the action for body 0 now (loop mode applied)."""
        return float(self.clip.local_time(np.array([max(self.local_time(), 0.0)]))[0])

    @property
    def speed(self) -> float:
        return self._speed

    @property
    def sequence(self) -> int:
        """The order in which actions were started (the blend's tie-break at equal priority)."""
        return self._seq

    def body_times(self, tick: int | None = None) -> np.ndarray:
        """Action time (s, before the loop mode) of every body at ``tick``, (bodies,)."""
        L0 = self.local_time(tick)
        if self._has_offsets:
            return (L0 + self._offsets[0]) - self._offsets
        return np.full(self.player.bodies, L0)

    def blend_weight(self, tick: int | None = None) -> float:
        """``weight`` × the fade envelope at ``tick``: the share of what is left it takes."""
        return self._envelope(self.player.clock.tick if tick is None else tick) * self.weight

    def _reanchor(self) -> None:
        tick = self.player.clock.tick
        if not self._paused:
            self._anchor_local += (tick - self._anchor_tick) / self.player.rate * self._rate()
        self._anchor_tick = tick

    def set_speed(self, speed: float) -> None:
        """Play at ``speed`` × the action's own speed from now on (time stays continuous)."""
        s = float(speed)
        if not math.isfinite(s) or s < 0:
            raise VartengError(f"speed {speed!r} must be a finite number >= 0")
        self._reanchor()
        self._speed = s

    def pause(self) -> None:
        if not self._paused:
            self._reanchor()
            self._paused = True

    def resume(self) -> None:
        if self._paused:
            self._anchor_tick = self.player.clock.tick
            self._paused = False

    @property
    def paused(self) -> bool:
        return self._paused

    def seek(self, seconds: float) -> None:
        """Jump to ``seconds`` of action time (body 0; other bodies keep their offsets)."""
        s = float(seconds)
        if not math.isfinite(s) or s < 0:
            raise VartengError(f"cannot seek to {seconds!r} s")
        self._anchor_tick = self.player.clock.tick
        self._anchor_local = s + self._offsets[0]
        # the next tick reports markers passed after this point (from 0: including one at 0)
        self._prev_local = s if s > 0 else None
        self.epoch += 1
        if self.clip.stateful:
            rng = np.random.default_rng([self.player.seed, self._seq])
            self.state = self.clip.start(self.player.bodies, rng, at=s)
        self.player._stale = True

    def stop(self, fade: float = 0.0) -> None:
        """Stop: at once (the DOFs stay where they are), or fading out over ``fade`` seconds."""
        if self._stop_tick is not None:
            return
        self._stop_from = self._envelope(self.player.clock.tick)
        self._stop_tick = self.player.clock.tick
        self._fade_out = max(float(fade), 0.0)

    @property
    def playing(self) -> bool:
        return not (self.finished or self.stopped)

    def replace(self, action, crossfade: float = 0.1,
                on_swap: Callable[[Player], None] | None = None) -> None:
        """Swap in ``action`` (an action object or a path) at the next tick boundary, crossfading
        from the old one over ``crossfade`` seconds (0: at once). The action time carries on, so a
        reloaded cycle stays in phase. ``on_swap(player)``, if given, runs right after the swap, at
        that boundary (a watcher posts its ``reload`` event there, so the event and the new
        action arrive in the same tick). Safe to call from another thread (a file watcher)."""
        act = self.player._as_action(action)  # load errors are raised here, nothing changes
        # compiled here, in the caller's thread (a watcher's): the tick only swaps it in
        clip = act.compile(self.player.skeleton)

        def swap(p: Player) -> None:
            self._swap(act, clip, float(crossfade))
            if on_swap is not None:
                on_swap(p)

        self.player.call_soon(swap)

    def _swap(self, action, new_clip, crossfade: float) -> None:
        p = self.player
        if crossfade > 0 and self.playing:
            g = Handle.__new__(Handle)
            g.__dict__.update(self.__dict__)
            g.ghost = True
            g._buf = None
            g._stop_tick = None
            g.stop(crossfade)
            p._handles.append(g)
        self._reanchor()
        self.epoch += 1
        self.action = action
        self.clip = new_clip
        self._clip_speed = new_clip.speed
        self._colmask_for = None
        self.state = new_clip.start(p.bodies, np.random.default_rng([p.seed, self._seq]))
        if crossfade > 0:
            self._fade_tick = p.clock.tick
            self._fade_in = crossfade

    # -- per tick ---------------------------------------------------------------------------------
    def _envelope(self, tick: int) -> float:
        rate = self.player.rate
        w = 1.0
        if self._fade_in > 0:
            w = min(max((tick - self._fade_tick) / rate / self._fade_in, 0.0), 1.0)
        if self._stop_tick is not None:
            if self._fade_out <= 0:
                return 0.0
            w = min(w, self._stop_from * (1.0 - (tick - self._stop_tick) / rate / self._fade_out))
        return max(w, 0.0)

    def _columns_mask(self) -> np.ndarray | None:
        if self._mask_dofs is None:
            return None
        if self._colmask_for is not self.clip.dofs:
            self._colmask = self._mask_dofs[self.clip.dofs]
            self._colmask_for = self.clip.dofs
        return self._colmask

    def __repr__(self) -> str:
        st = ("finished" if self.finished else "stopped" if self.stopped
              else "paused" if self._paused else "playing")
        return f"<Handle '{getattr(self.action, 'name', '?')}' {st} t={self.local_time():.3f}s>"


class Player:
    """Plays actions on ``bodies`` copies of ``scene``'s skeleton at ``rate`` ticks per second.

    ``seed`` seeds the random generator of natural-motion noise (replays are identical).
    ``dtype``: float64 (default) or float32 for the pose and world arrays (float32 halves the FK
    work of a large crowd). See the module doc for what a tick does.
    """

    def __init__(self, scene: Scene | str | os.PathLike[str], rate: float = 60.0, bodies: int = 1,
                 seed: int = 0, dtype=np.float64):
        if not isinstance(scene, Scene):
            from ..scene import load_scene

            scene = load_scene(scene)
        self.scene = scene
        self.skeleton = scene.skeleton
        self.clock = Clock(rate)
        self.rate = self.clock.rate
        bodies = int(bodies)
        if bodies < 1:
            raise VartengError(f"a player needs at least one body, not {bodies}")
        self.bodies = bodies
        self.seed = int(seed)
        self.dtype = np.dtype(dtype)
        rest = self.skeleton.rest_pose()
        self._state = np.tile(rest, (bodies, 1))          # the pose state (override result)
        self._anim = self._state.copy()                   # last tick's animated pose
        self._pose = self._anim.astype(self.dtype)        # after constraints: what .pose shows
        # the numpy blend's scratch (what the override actions took, what is left), made when it
        # first runs: the JIT pass keeps its own per block of bodies
        self._acc: np.ndarray | None = None
        self._rem: np.ndarray | None = None
        self._world: np.ndarray | None = None
        self._handles: list[Handle] = []
        self._seq = 0
        self.constraints: list = []
        self.callbacks: list[Callable[[Event], None]] = []
        self._mailbox: deque[Event] = deque()
        self._events: list[Event] = []
        self._posted: deque[Event] = deque()
        self._pending: deque[Callable[[Player], None]] = deque()
        self._lock = threading.Lock()
        self.timings: dict[str, float] = {}
        self._watchers: list = []
        self._stale = False  # an action was started or sought since the last tick: see _refresh
        self._pose_fresh = False  # _blend's JIT fast path wrote the pose as well
        self.jit_ticks = 0  # evaluations the JIT fast path served (varteng.runtime._tick_jit)
        self._jit_batch = None  # its kernel's cached arrays
        self._root = RootStage(bodies)  # per-body root transforms (varteng.runtime.root)
        self._placed: tuple | None = None  # (key, world with the roots applied)
        self._world_version = 0  # bumped by every evaluation (the key of _placed)
        self._contacts = None  # a contacts.FootContacts once contacts are tracked

    # -- time -------------------------------------------------------------------------------------
    @property
    def tick(self) -> int:
        return self.clock.tick

    @property
    def time(self) -> float:
        """Seconds: exactly ``tick / rate``."""
        return self.clock.time

    @property
    def dt(self) -> float:
        return self.clock.dt

    # -- state ------------------------------------------------------------------------------------
    @property
    def pose(self) -> np.ndarray:
        """The pose at :attr:`time`: (n_dofs,) for one body, (bodies, n_dofs) for a crowd
        (normalised positions; a read-only view, copy it to keep it)."""
        if self._stale:
            self._refresh()
        v = self._pose[0] if self.bodies == 1 else self._pose
        v = v.view()
        v.flags.writeable = False
        return v

    @property
    def world(self) -> np.ndarray:
        """World matrices of :attr:`pose` in world space: (n_joints, 4, 4) for one body,
        (bodies, n_joints, 4, 4) for a crowd, column vectors: ``root @ local_world`` with
        :attr:`root` each body's root transform. Computed when first read after a tick (a
        renderer can take :attr:`root` as its placement and :attr:`local_world` instead)."""
        local = self._local_world()
        if not self._root.moving:
            w = local
        else:
            key = (self._root.version, self._world_version, id(local))
            if self._placed is None or self._placed[0] != key:
                R = self._root.matrices().astype(local.dtype, copy=False)
                buf = self._placed[1] if self._placed is not None and self._placed[1].shape == local.shape \
                    and self._placed[1].dtype == local.dtype else None
                self._placed = (key, np.matmul(R[:, None], local, out=buf))
            w = self._placed[1]
        w = w[0] if self.bodies == 1 else w
        w = w.view()
        w.flags.writeable = False
        return w

    @property
    def local_world(self) -> np.ndarray:
        """World matrices of :attr:`pose` before the root transform (``skeleton.forward(pose)``),
        shaped as :attr:`world`."""
        w = self._local_world()
        w = w[0] if self.bodies == 1 else w
        w = w.view()
        w.flags.writeable = False
        return w

    def _local_world(self) -> np.ndarray:
        if self._stale:
            self._refresh()
        if self._world is None:
            self._world = self.skeleton.forward(self._pose)
        return self._world

    @property
    def root(self) -> np.ndarray:
        """Each body's root transform, (bodies, 4, 4) (one body: (4, 4)), float64: ``world =
        root @ local_world``. It is the placement (:meth:`set_root`) times the root motion the
        actions played so far (see :mod:`varteng.runtime.root`)."""
        if self._stale:
            self._refresh()
        R = self._root.matrices()
        R = R[0] if self.bodies == 1 else R
        R = R.view()
        R.flags.writeable = False
        return R

    def root_matrices(self) -> np.ndarray:
        """The root transforms of every body, (bodies, 4, 4) float64 (also for one body)."""
        return self._root.matrices()

    def root_parts(self) -> tuple:
        """The root transforms as kept: (position (bodies, 3) m, heading (bodies,) rad, lift
        (bodies,) m, tilt (bodies, 4) or None); see :class:`varteng.runtime.root.RootStage`."""
        return self._root.parts()

    @property
    def contacts(self):
        """Foot contacts (:class:`~varteng.runtime.contacts.FootContacts`) once tracked
        (:meth:`track_contacts`, ``play(..., plant_feet=True)``), else None."""
        return self._contacts

    def track_contacts(self, feet=None, **thresholds):
        """Detect foot contacts every tick from now on (``foot_down`` / ``foot_up`` events, and
        :attr:`contacts`); ``feet`` and ``thresholds`` as for
        :class:`~varteng.runtime.contacts.FootContacts`. Returns the detector (the existing one
        when contacts are tracked already and no argument is given)."""
        from .contacts import FootContacts

        if self._contacts is None or feet is not None or thresholds:
            self._contacts = FootContacts(self.skeleton, self.bodies, feet, **thresholds)
        return self._contacts

    def set_root(self, position, yaw: float = 0.0, body=None) -> None:
        """Place bodies on the floor: ``position`` (3,) or (n, 3) metres, ``yaw`` degrees about +Y
        (0: facing +Z; a scalar or one per body), ``body`` None (all), an index or a list of
        indices. Root motion carries on from there."""
        self._root.set_root(position, yaw, body)
        if self._contacts is not None:
            self._contacts.reset()  # a jump, not a speed

    def joint_positions(self) -> np.ndarray:
        """World positions of every joint's pivot now: (bodies, n_joints, 3), one body
        (n_joints, 3), metres (:meth:`~varteng.scene.Skeleton.joint_positions` of :attr:`world`)."""
        return self.skeleton.joint_positions(self.world)

    def set_pose(self, pose: np.ndarray) -> None:
        """Set the pose state of every body (``(n_dofs,)`` or ``(bodies, n_dofs)``), as if the
        body had been moved there; takes effect at once."""
        p = np.broadcast_to(np.asarray(pose, dtype=np.float64), self._state.shape)
        self._state[:] = np.clip(p, 0.0, 1.0)
        self._anim[:] = self._state
        self._pose[:] = self._state
        self._world = None
        self._world_version += 1

    @property
    def handles(self) -> list[Handle]:
        """Actions playing now (in the order they were started)."""
        return [h for h in self._handles if not h.ghost]

    # -- playing ----------------------------------------------------------------------------------
    def _as_action(self, action):
        if isinstance(action, (str, os.PathLike)):
            from .action import load_action

            return load_action(action, self.scene)
        if not hasattr(action, "compile"):
            raise VartengError(f"cannot play {type(action).__name__}: expected an action or a path")
        return action

    def _dof_mask(self, mask) -> np.ndarray | None:
        """Per-DOF weights (n_dofs,) of a mask: None (all), joint names (those joints), or
        {joint name or "joint.DOF": weight}."""
        if mask is None:
            return None
        sk = self.skeleton
        m = np.zeros(sk.n_dofs)
        items = mask.items() if isinstance(mask, dict) else ((n, 1.0) for n in mask)
        for name, w in items:
            if "." in name and not sk.has_joint(name):
                m[sk.dof_by_name(name)] = float(w)
            else:
                j = sk.joint_index(name)
                d = sk.joint_dofs[j]
                m[d[d >= 0]] = float(w)
        return m

    def play(self, action_or_path, weight: float = 1.0, speed: float = 1.0, priority: int = 1,
             fade: float = 0.0, offset: float | Iterable[float] = 0.0, watch: bool = False,
             layer: str = "override", mask=None, ttl: float | None = None,
             reload_fade: float = 0.1, root_motion: str | None = None, plant_feet: bool = False) -> Handle:
        """Start an action at the player's current time (plus ``offset`` seconds, a scalar or one
        per body; a negative offset starts a body part-way into the action).

        ``weight`` 0–1; ``speed`` multiplies the action's own speed; ``priority``: V-ART's rule
        (see the module doc); ``fade``: seconds of fade-in (and of fade-out when ``ttl`` ends it);
        ``layer``: ``override`` or ``additive``; ``mask``: joints it may move (names, or a dict
        name → weight; "joint.DOF" names a single DOF); ``ttl``: stop after this many seconds
        (V-ART's time-to-live). ``watch=True`` (with a path) hot-reloads the file when it changes:
        each valid version is swapped in at a tick boundary with a ``reload_fade`` crossfade
        (seconds, 0 allowed) and a ``reload`` event; an invalid one keeps the playing action and
        posts ``reload_failed`` (:mod:`varteng.runtime.watch`). :meth:`close` stops the watchers.

        ``root_motion``: ``apply`` (the action's root channel moves the body, accumulated across
        loops), ``in_place`` (the channel is ignored: the body stays on its spot) or ``extract``
        (the root follows the stance foot, for actions without a root channel); default
        ``apply`` for an action with a root channel, ``in_place`` otherwise
        (:mod:`varteng.runtime.root`). ``plant_feet=True`` tracks foot contacts and adds a
        :class:`~varteng.ik.FootLock` to :attr:`constraints` (if it has none), so feet stay
        where they came down; it needs a root that moves (``apply`` or ``extract``)."""
        if watch and not isinstance(action_or_path, (str, os.PathLike)):
            raise VartengError("play(..., watch=True) needs the action's file path, not an action object")
        if layer not in LAYERS:
            raise VartengError(f"unknown layer '{layer}' (expected override or additive)")
        for n, v in (("weight", weight), ("speed", speed), ("fade", fade)):
            if not math.isfinite(float(v)) or float(v) < 0:
                raise VartengError(f"{n} must be a finite number >= 0, not {v!r}")
        if ttl is not None and (not math.isfinite(float(ttl)) or ttl < 0):
            raise VartengError(f"ttl must be a finite number of seconds >= 0, not {ttl!r}")
        path = action_or_path if isinstance(action_or_path, (str, os.PathLike)) else None
        action = self._as_action(action_or_path)
        mode = _root_mode(action, root_motion)
        if getattr(action, "root", None) and self.skeleton.n_joints == 0:
            k = action.root[0]
            raise FileFormatError("root keys need a scene with a root joint (this one has no joints)",
                                  getattr(action, "path", None), k.line)
        if plant_feet and mode == "in_place":
            raise VartengError("plant_feet=True with root_motion='in_place' contradict each other: planted feet "
                               "need a body that moves (root_motion='apply' for an action with a root channel, "
                               "'extract' for one without)")
        clip = action.compile(self.skeleton)
        self._seq += 1
        h = Handle(self, action, clip, weight, speed, priority, fade, offset, layer, mask, ttl, self._seq)
        h.root_motion = mode
        if mode == "extract" and self._root.extractor is None:
            from .contacts import Extractor

            self._root.use_extractor(Extractor(self.skeleton), lambda: self._anim)
        if plant_feet:
            from .ik.footlock import FootLock

            if not any(isinstance(c, FootLock) for c in self.constraints):
                self.constraints.append(FootLock())
        h.path = Path(path) if path is not None else None
        self._handles.append(h)
        self._stale = True
        if watch:
            from .watch import watch_handle

            h.watcher = watch_handle(self, h, h.path, crossfade=float(reload_fade))
            self._watchers.append(h.watcher)
        return h

    def close(self) -> None:
        """Stop every file watcher this player started (hot reload); the player still plays."""
        for w in self._watchers:
            w.close()
        self._watchers.clear()

    def __enter__(self) -> Player:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def crossfade(self, handle: Handle, action_or_path, seconds: float = 0.3, **play_args) -> Handle:
        """Fade ``handle`` out and a new action in over ``seconds``; returns the new handle (same
        priority as the old one unless given)."""
        play_args.setdefault("priority", handle.priority)
        new = self.play(action_or_path, fade=seconds, **play_args)
        handle.stop(fade=seconds)
        return new

    def stop_all(self, fade: float = 0.0) -> None:
        for h in self._handles:
            h.stop(fade)

    # -- threads and events -----------------------------------------------------------------------
    def call_soon(self, fn: Callable[[Player], None]) -> None:
        """Run ``fn(player)`` at the next tick boundary (thread-safe; how a watcher swaps actions)."""
        with self._lock:
            self._pending.append(fn)

    def post_event(self, kind: str, handle: Handle | None = None, name: str | None = None,
                   detail: Any = None) -> None:
        """Queue an event from outside the tick (thread-safe; a watcher's ``reload`` and
        ``reload_failed``); it is delivered after the next tick with that tick's events."""
        with self._lock:
            self._posted.append(Event(kind, handle, -1, math.nan, name, detail))

    def poll_events(self) -> list[Event]:
        """Events delivered since the last call, oldest first."""
        out = list(self._mailbox)
        self._mailbox.clear()
        return out

    # -- ticking ----------------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Run ``n`` ticks."""
        for _ in range(int(n)):
            self.tick_once()

    def advance(self, seconds: float) -> int:
        """Run as many whole ticks as ``seconds`` of real time hold (the remainder is kept);
        returns how many ran."""
        n = self.clock.consume(seconds)
        self.step(n)
        return n

    def tick_once(self, profile: dict[str, float] | None = None) -> None:
        """Run one tick (see the module doc). ``profile``, if given, receives the seconds of each
        stage (as :attr:`timings` does)."""
        pc = _time.perf_counter
        t0 = pc()
        self._boundary()
        self.clock.step(1)
        self._stale = False
        tick = self.clock.tick
        self._events = []
        t1 = pc()
        samples = self._sample(tick)
        t2 = pc()
        # with no constraints the JIT fast path runs FK as well, chunk by chunk (then it returns
        # the share of its threads' time that sampling and blending took)
        share = self._blend(samples, fk=not self.constraints)
        self._root.step(self._handles, tick)
        t3 = pc()
        pose = self._pose
        if self._pose_fresh:  # the JIT fast path wrote it
            self._pose_fresh = False
        elif pose.dtype == np.float64:
            np.copyto(pose, self._anim)
        else:
            pose[:] = self._anim
        for c in self.constraints:
            c.apply(self, pose)
        t4 = pc()
        if share is None:
            self._forward(pose)
        self._world_version += 1
        if self._contacts is not None:  # once a tick (a FootLock may have done it from the motion)
            self._contacts.update_world(self, self._world, self._root.parts())
        t5 = pc()
        self._deliver()
        t6 = pc()
        if share is None:
            blend, fk = t3 - t2, t5 - t4
        else:  # the fused pass's time, shared out between its two stages
            blend, fk = (t3 - t2) * share, (t3 - t2) * (1.0 - share)
        tm = {"boundary": t1 - t0, "sample": t2 - t1, "blend": blend, "constraints": t4 - t3,
              "fk": fk, "events": t6 - t5, "total": t6 - t0}
        self.timings = tm
        if profile is not None:
            profile.update(tm)

    def _forward(self, pose: np.ndarray) -> None:
        """World matrices of ``pose`` into :attr:`_world` (reused: its constant rows stay)."""
        if self._world is None:
            self._world = self.skeleton.forward(pose)
        else:
            _fk.forward(self.skeleton, pose, self._world, rows_set=True)

    def _boundary(self) -> None:
        with self._lock:
            pending = list(self._pending)
            self._pending.clear()
        for fn in pending:
            fn(self)
        tick = self.clock.tick
        for h in self._handles:
            if h.clip.refresh():
                h._colmask_for = None
                if h.clip.stateful:
                    # a joint-mover edit: movements may have come or gone; restart the per-body
                    # state at the current time (DOFs carry on from where they are)
                    rng = np.random.default_rng([self.seed, h._seq, tick])
                    h.state = h.clip.start(self.bodies, rng, at=max(h.local_time(tick), 0.0))
            if h.clip.speed != h._clip_speed:
                # the action's speed was edited: keep its time continuous at this boundary
                s = h.clip.speed
                h.clip.speed = h._clip_speed
                h._reanchor()
                h.clip.speed = h._clip_speed = s
            if h._ttl_tick is not None and tick >= h._ttl_tick and h._stop_tick is None:
                h.stop(h._fade_in)

    def _sample(self, tick: int, events: bool = True) -> list:
        out = []
        base = self._anim
        keep = []
        # the JIT pass (varteng.runtime._tick_jit) serves every mix of keyframe actions: it
        # samples them in _blend, straight into the state
        fast = _tick_jit()
        if fast is not None and not all(fast.pack_cached(h.clip) is not None for h in self._handles
                                        if h._stop_tick is None or h._envelope(tick) > 0.0):
            fast = None
        for h in self._handles:
            env = h._envelope(tick)
            if h._stop_tick is not None and env <= 0.0:
                if not events:
                    keep.append(h)
                    continue
                h.stopped = True
                if not h.ghost:
                    self._events.append(Event("stopped", h, tick, self.time, h.action.name))
                continue
            keep.append(h)
            L0 = h.local_time(tick)
            if fast is not None:
                out.append((h, env * h.weight, fast.pack_cached(h.clip), None, L0, "jit"))
                if events:
                    # of the per-body times the events need only the earliest, for "once"
                    L = np.array([(L0 + h._offsets[0]) - h._offsets.max()
                                  if h._has_offsets and h.clip.loop == "once" else L0])
                    self._handle_events(h, tick, L0, L)
                continue
            L = (L0 + h._offsets[0]) - h._offsets if h._has_offsets else np.full(self.bodies, L0)
            wide = h.clip.stateless_full
            if wide:
                if h._buf is None:
                    h._buf = np.empty(self._state.shape)
                vals, written = h.clip.sample(L, h._buf, h.state, base, full=True)
            else:
                vals, written = h.clip.sample(L, None, h.state, base)
            started = None
            if h._has_offsets:
                started = L >= 0
                if started.all():
                    started = None
            out.append((h, env * h.weight, vals, written, started, wide))
            if events:
                self._handle_events(h, tick, L0, L)
        self._handles = [h for h in keep if not h.finished]
        return out

    def _refresh(self) -> None:
        """Evaluate the current tick again (sample, blend, constraints, FK; no clock step, no
        events), so that :attr:`pose` is the pose at :attr:`time` right after :meth:`play` or
        :meth:`Handle.seek` — an action started at tick k shows its time-0 pose at tick k.
        Keyframe clips are functions of time, and the blend leaves the state unchanged where it
        was already written this tick, so evaluating a tick twice gives what evaluating it once
        would have given with the new action in it."""
        self._stale = False
        samples = self._sample(self.clock.tick, events=False)
        self._blend(samples)
        self._root.step(self._handles, self.clock.tick, move=False)
        pose = self._pose
        if self._pose_fresh:  # the JIT fast path wrote it
            self._pose_fresh = False
        else:
            pose[:] = self._anim
        for c in self.constraints:
            c.apply(self, pose)
        self._forward(pose)
        self._world_version += 1

    def _handle_events(self, h: Handle, tick: int, L0: float, L: np.ndarray) -> None:
        clip = h.clip
        T = clip.length
        prev = h._prev_local
        h._prev_local = L0
        if h.ghost:
            return
        time = self.time
        # loops and markers passed in this tick, in the order of action time (a marker at the
        # end of a pass comes before the loop that follows it)
        found: list[tuple[float, int, str, str, int]] = []
        if T > 0 and prev is not None and L0 > prev and clip.loop != "once":
            for k in range(int(math.floor(max(prev, 0.0) / T)) + 1, int(math.floor(L0 / T)) + 1):
                found.append((k * T, 1, "loop", h.action.name, 0))
        if clip.markers and L0 >= 0:
            lo = -1e-12 if prev is None or prev < 0 else prev
            for name, m in clip.markers:
                for k, at in _occurrences(m, T, clip.loop, lo, L0):
                    found.append((at, 0, "marker", name, k))
        found.sort(key=lambda f: (f[0], f[1]))
        for _, _, kind, name, k in found:
            if kind == "loop":
                h._loops += 1
                k = h._loops
            self._events.append(Event(kind, h, tick, time, name, k))
        if clip.loop == "once" and float(L.min()) >= T:
            h.finished = True
            self._events.append(Event("finished", h, tick, time, h.action.name))

    def _blend(self, samples: list, fk: bool = False) -> float | None:
        """Override actions by priority into the state, then additive ones (see the module doc).

        ``samples``: (handle, weight × envelope, values, written mask or None, started mask or
        None, wide) per playing action; ``wide`` values are (bodies, n_dofs) in pose order (only
        the clip's columns meaningful), others (bodies, C) in the order of ``clip.dofs``.

        ``fk=True`` lets the JIT fast path run FK into :attr:`_world` as well (no constraints to
        run in between); it then returns the share of its time spent sampling and blending,
        otherwise None."""
        if samples and samples[0][5] == "jit":
            return self._blend_jit(samples, fk)
        if self._acc is None:
            self._acc, self._rem = np.zeros(self._state.shape), np.ones(self._state.shape)
        acc, rem, state = self._acc, self._rem, self._state
        D = state.shape[1]
        over = sorted((s for s in samples if s[0].layer == "override"),
                      key=lambda s: (-s[0].priority, s[0]._seq))
        free = np.ones(D, dtype=bool)     # columns no handle has written yet this tick
        full = np.zeros(D, dtype=bool)    # columns fully taken (rem == 0 for every body)
        partial = False
        for h, w, vals, written, started, wide in over:
            if w <= 0:
                continue
            cols = h.clip.dofs
            cm = h._columns_mask()
            simple = (w >= 1.0 and cm is None and written is None and started is None)
            if simple and free[cols].all():
                # the common case: first to write these DOFs, at full weight: straight into the state
                if wide:
                    np.putmask(state, np.broadcast_to(h.clip.dof_mask, state.shape), vals)
                else:
                    state[:, cols] = vals
                full[cols] = True
                free[cols] = False
                continue
            if wide:
                vals = vals[:, cols]
            # general case: take what is left of each DOF, per body
            fresh = cols[free[cols]]
            if fresh.size:
                acc[:, fresh] = 0.0
                rem[:, fresh] = 1.0
            took = cols[full[cols]]
            if took.size:
                # written in full by the fast path above (into the state): nothing is left of them
                acc[:, took] = state[:, took]
                rem[:, took] = 0.0
                full[took] = False
            if cm is None:
                wb = np.full(vals.shape, min(w, 1.0))
            else:
                wb = np.broadcast_to(np.minimum(w * cm, 1.0), vals.shape).copy()
            if written is not None:
                wb *= written
            if started is not None:
                wb *= started[:, None]
            r = rem[:, cols]
            take = np.minimum(wb, r)
            acc[:, cols] += take * vals
            rem[:, cols] = r - take
            free[cols] = False
            partial = True
        anim = self._anim
        if partial:
            touched = np.flatnonzero(~free)
            fullc = touched[full[touched]]
            if fullc.size:
                acc[:, fullc] = state[:, fullc]
                rem[:, fullc] = 0.0
            r = rem[:, touched]
            mixed = np.clip(acc[:, touched] + r * state[:, touched], 0.0, 1.0)
            state[:, touched] = np.where(r <= 0.0, mixed, state[:, touched])
            np.copyto(anim, state)
            anim[:, touched] = mixed
        else:
            # every written DOF was fully covered (and written into the state): the rest hold
            np.clip(state, 0.0, 1.0, out=state)
            np.copyto(anim, state)
        additive = False
        for h, w, vals, written, started, wide in samples:
            if h.layer != "additive" or w <= 0:
                continue
            cols = h.clip.dofs
            if wide:
                vals = vals[:, cols]
            cm = h._columns_mask()
            d = (vals - h.clip.reference) * w
            if cm is not None:
                d *= cm
            if written is not None:
                d *= written
            if started is not None:
                d *= started[:, None]
            anim[:, cols] += d
            additive = True
        if additive:
            np.clip(anim, 0.0, 1.0, out=anim)
        return None

    def _blend_jit(self, samples: list, fk: bool) -> float | None:
        """:meth:`_blend` through the JIT pass (samples of ``_sample``'s "jit" kind)."""
        mod = _TICK_JIT["mod"]
        if self._jit_batch is None:
            self._jit_batch = mod.Batch(self.skeleton.n_dofs)
        items = [mod.Item(pk, h.layer == "additive", h.priority, h._seq, w, h._mask_dofs,
                          L0 + h._offsets[0] if h._has_offsets else L0, h._offsets if h._has_offsets else None)
                 for h, w, pk, _, L0, _ in samples]
        fkc = None
        if fk and self._world is not None:
            fkc = _fk.jit_chunk(self.skeleton, self._pose, self._world, rows_set=True)
        self._pose_fresh = True
        self.jit_ticks += 1
        return self._jit_batch.run(items, self._state, self._anim, self._pose, fkc)

    def _deliver(self) -> None:
        with self._lock:
            posted = list(self._posted)
            self._posted.clear()
        events = self._events
        for e in posted:
            events.append(Event(e.kind, e.handle, self.tick, self.time, e.name, e.detail))
        self._events = []
        for e in events:
            self._mailbox.append(e)
            for cb in list(self.callbacks):
                cb(e)

    def __repr__(self) -> str:
        return (f"<Player {self.bodies} bodies, {len(self.handles)} actions, tick {self.tick} "
                f"({self.time:.3f} s @ {self.rate:g} Hz)>")


def _root_mode(action, root_motion: str | None) -> str:
    """The root motion mode of playing ``action`` (see :meth:`Player.play`), or a VartengError."""
    has_root = bool(getattr(action, "root", None))
    if root_motion is None:
        return "apply" if has_root else "in_place"
    if root_motion not in ROOT_MODES:
        raise VartengError(f"root_motion={root_motion!r}: expected one of {', '.join(ROOT_MODES)}")
    if root_motion == "apply" and not has_root:
        raise VartengError(f"root_motion='apply' but action '{getattr(action, 'name', '?')}' has no root "
                           "channel (use 'extract' to move the body by its stance foot, or 'in_place')")
    return root_motion


_TICK_JIT: dict[str, Any] = {}


def _tick_jit():
    """The JIT tick module (varteng.runtime._tick_jit) when the JIT is on (the FK switch:
    numba imports, ``VARTENG_NO_JIT`` unset), else None. Imported at the first tick."""
    if "mod" not in _TICK_JIT:
        from ..scene import fk

        mod = None
        if fk.jit_enabled():
            try:
                from . import _tick_jit as mod
            except ImportError:
                mod = None
        _TICK_JIT["mod"] = mod
    return _TICK_JIT["mod"]


def _occurrences(m: float, T: float, loop: str, lo: float, hi: float) -> list[tuple[int, float]]:
    """(pass number, action time) of each time marker ``m`` is passed in action time (lo, hi]."""
    if T <= 0:
        return [(0, 0.0)] if lo < 0 <= hi else []
    if loop == "once":
        return [(0, m)] if lo < m <= hi else []
    period = T if loop == "repeat" else 2 * T
    # ping-pong passes forward at m + 2kT and back at 2T - m + 2kT (an end once per bounce)
    firsts = (m,) if loop == "repeat" or m in (0.0, T) else (m, 2 * T - m)
    out = []
    for first in firsts:
        k = math.floor((lo - first) / period) + 1
        while first + k * period <= hi:
            at = first + k * period
            if at > lo:
                out.append((k, at))
            k += 1
    return out
