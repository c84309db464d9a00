"""The player: actions on a fixed-rate clock, mixed into one pose per body (DESIGN.md "Time").

The body's pose is state (as in V-ART): a DOF keeps whatever value it was last given, so when an
action ends its DOFs stay where it left them. One tick (:meth:`Player.tick_once`) runs the
**boundary** — commands queued from other threads (:meth:`Player.call_soon`, used by
:meth:`Handle.replace`), then every live edit: an action edited since its clip was compiled is
compiled again (reusing its unchanged channels) and the new immutable clip is swapped in
without a crossfade — then steps the clock and evaluates the new tick
(:meth:`Player.evaluate`, the same function that refreshes the state right after
:meth:`Player.play` and :meth:`Handle.seek`). An evaluation runs four stages, each a function
on plain arrays in :mod:`varteng.runtime.stages`:

1. **sample**: each playing action evaluates its channels for all bodies at its own time;
2. **blend**: DOF claims are cleared; *override* actions write in priority order (higher
   first; equal priority: the one started first), each taking ``weight × fade × mask`` of what is
   left of every DOF it writes, so an action of priority P writes a DOF only if nothing of higher
   priority took all of it this tick (V-ART's rule: at weight 1 the first writer wins, a higher
   priority always wins), and two actions fading across each other share it. What no action
   covers comes from the pose state, which is updated wherever the override actions covered a DOF
   completely. *Additive* actions then add ``weight × (value − value at the action's start)``.
   Positions are clamped to [0, 1];
3. **constraints**: each item of :attr:`Player.constraints` gets ``item.apply(player, pose)``
   with ``pose`` the (bodies, n_dofs) float array of this tick, to modify in place (IK pins);
   the result is :attr:`Player.pose` but not the animation state (removing a constraint gives the
   animated pose back);
4. **FK**: :attr:`Player.world` ← ``scene.skeleton.forward(pose)``.

Property getters (:attr:`Player.pose`, :attr:`Player.world`, :attr:`Handle.time`) never run a
tick: they read what the last evaluation left.

The tick kernel (:mod:`varteng.runtime._tick_jit`) samples and blends by itself the tracks
:func:`varteng.runtime.stages.kernel_serves` accepts (every mix of keyframe clips: weights,
fades, masks, priorities, both layers, Bézier segments; a joint-mover clip playing sends the tick
to the numpy stages), and with no constraints
runs FK of each chunk of bodies right after it, on the FK threads. It gives what the numpy stages
give (``tests/test_tick_jit.py``); ``Player(jit=False)`` or ``VARTENG_NO_JIT=1`` turns it off. In
that fused pass :attr:`Player.timings` shares the pass's time out between ``blend`` and ``fk`` in
the proportion of the threads' time in each.

Events (``loop``, ``finished``, ``marker``, ``stopped``, ``skipped``, and ``reload``/
``reload_failed`` posted by a file watcher) are collected during the tick and delivered after it:
to every callable in :attr:`Player.callbacks` and to the queue read by
:meth:`Player.poll_events`. Loop and marker events follow body 0's time and are counted in closed
form (:mod:`varteng.runtime.events`): at most ``limits.MAX_EVENTS_PER_TICK`` of them per action
and tick are listed, and past that one ``skipped`` event carries how many were not (``detail``;
the loop count of later ``loop`` events still counts them). ``finished`` comes when every body
has finished; an action played with ``hold=True`` then stays, holding its last frame (three.js'
``clampWhenFinished``), until it is stopped or sought back.

:attr:`Player.timings` holds the seconds each stage took in the last tick (``boundary``,
``sample``, ``blend``, ``constraints``, ``fk``, ``events``, ``total``).
"""

from __future__ import annotations

import copy
import math
import os
import threading
import time as _time
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from ..errors import FileFormatError, VartengError
from ..scene import fk as _fk
from ..scene.model import Scene
from . import stages
from .clock import Clock
from .events import passed
from .root import ROOT_MODES, RootStage
from .stages import LAYERS, Sample, Scratch, Track
from .timing import ActionTime, Envelope

DTYPES = (np.dtype(np.float64), np.dtype(np.float32))


@dataclass(frozen=True)
class Event:
    """Something that happened during a tick. ``kind``: ``loop``, ``finished``, ``marker``,
    ``stopped``, ``skipped`` (more loop/marker events than one tick lists), ``reload`` or
    ``reload_failed``; ``name``: the marker's name (or the action's); ``detail``: the loop
    count, the number of events not listed, or the error of a failed reload."""

    kind: str
    handle: Handle | None
    tick: int
    time: float
    name: str | None = None
    detail: Any = field(default=None, compare=False)


def _number(value: Any, name: str, lo: float | None = None, hi: float | None = None) -> float:
    return limits.finite(value, name, lo, hi)


class Handle:
    """One action playing on a :class:`Player` (returned by :meth:`Player.play`).

    Settings a program may change at any time (they take effect at the next tick): ``weight``
    (0–``MAX_WEIGHT``), ``priority`` (int), ``layer`` (``override`` or ``additive``). Methods:
    :meth:`pause`, :meth:`resume`, :meth:`stop`, :meth:`seek`, :meth:`set_speed`,
    :meth:`replace`. Its clock is :attr:`action_time` (an :class:`ActionTime`), its weight curve
    :attr:`envelope` (an :class:`Envelope`); both are immutable values the handle replaces.
    """

    def __init__(self, player: Player, action, clip, *, weight: float, speed: float | np.ndarray, priority: int,
                 fade: float, offsets: np.ndarray, layer: str, mask: np.ndarray | None, ttl: float | None,
                 seq: int, hold: bool):
        self.player = player
        self.action = action
        self.clip = clip
        self.weight = weight
        self.priority = priority
        self.layer = layer
        self.path: Path | None = None
        self.hold = bool(hold)
        self._seq = seq
        self._speed: float | np.ndarray = speed
        tick = player.clock.tick
        # offsets: seconds of player time → action time at the speed of the start (each body's)
        rate, scales = self._rates(clip)
        per_body = rate if scales is None else rate * scales
        self.action_time = ActionTime(tick, 0.0, rate, player.rate,
                                      np.asarray(offsets * per_body, dtype=np.float64), scales=scales)
        self.envelope = Envelope.starting(tick, player.rate, fade, ttl)
        self.finished = False
        self.stopped = False
        self._mask = mask
        self._colmask: tuple[Any, np.ndarray] | None = None  # (clip it was made for, mask)
        self._prev_local: float | None = None
        self._loops = 0
        self.state = clip.start(player.bodies, np.random.default_rng([player.seed, seq]))
        self.ghost = False
        self.watcher: Any = None  # a FileWatcher when played with watch=True
        self.root_motion = "in_place"  # apply | in_place | extract (set by Player.play)
        self.epoch = 0  # bumped by a seek or a swap: the root stage carries on from the new time

    # -- settings -----------------------------------------------------------------------------------
    @property
    def weight(self) -> float:
        return self._weight

    @weight.setter
    def weight(self, value: float) -> None:
        self._weight = _number(value, "weight", 0.0, limits.MAX_WEIGHT)

    @property
    def priority(self) -> int:
        return self._priority

    @priority.setter
    def priority(self, value: int) -> None:
        self._priority = limits.integer(value, "priority", -limits.MAX_PRIORITY, limits.MAX_PRIORITY)

    @property
    def layer(self) -> str:
        return self._layer

    @layer.setter
    def layer(self, value: str) -> None:
        if value not in LAYERS:
            raise VartengError(f"unknown layer {value!r} (expected override or additive)")
        self._layer = value

    @property
    def seq(self) -> int:
        """Start order on its player (1, 2, ...): equal priorities are decided by it."""
        return self._seq

    sequence = seq

    def body_times(self, tick: int | None = None) -> np.ndarray:
        """Action time (s, before the loop mode) of every body at ``tick``, (bodies,)."""
        return self.action_time.times(self.player.clock.tick if tick is None else tick)

    def blend_weight(self, tick: int | None = None) -> float:
        """``weight`` × the fade envelope at ``tick``: the share of what is left it takes."""
        return self.envelope.value(self.player.clock.tick if tick is None else tick) * self._weight

    # -- time -------------------------------------------------------------------------------------
    def local_time(self, tick: int | None = None) -> float:
        """Action time (s) of body 0 at ``tick`` (default: the player's), before the loop mode."""
        return self.action_time.body0(self.player.clock.tick if tick is None else tick)

    @property
    def time(self) -> float:
        """Seconds inside the action for body 0 now (loop mode applied)."""
        return float(self.clip.local_time(np.array([max(self.local_time(), 0.0)]))[0])

    @property
    def speed(self) -> float | np.ndarray:
        """The playback speed factor as given to :meth:`Player.play` or :meth:`set_speed`: a
        float, or (bodies,) one per body (a read-only array)."""
        return self._speed

    def _rates(self, clip) -> tuple[float, np.ndarray | None]:
        """(rate, per-body scales or None) of the action clock for ``clip`` at this speed."""
        if isinstance(self._speed, np.ndarray):
            return float(clip.speed), self._speed
        return self._speed * clip.speed, None

    def set_speed(self, speed: float | Iterable[float]) -> None:
        """Play at ``speed`` × the action's own speed from now on (time stays continuous for
        every body); ``speed`` in [0, ``MAX_SPEED``], a scalar or one per body
        (:meth:`Player.play`'s ``speed``)."""
        self._speed = self.player.speeds(speed)
        rate, scales = self._rates(self.clip)
        self.action_time = self.action_time.reanchored(self.player.clock.tick, rate, scales)

    def pause(self) -> None:
        self.action_time = self.action_time.pausing(self.player.clock.tick)

    def resume(self) -> None:
        self.action_time = self.action_time.resuming(self.player.clock.tick)

    @property
    def paused(self) -> bool:
        return self.action_time.paused

    def seek(self, seconds: float) -> None:
        """Jump to ``seconds`` of action time (body 0; other bodies keep their offsets), in
        [0, ``MAX_TIME``]; the pose shows it at once. A held action that had finished plays on
        from there."""
        s = _number(seconds, "seek time", 0.0, limits.MAX_TIME)
        p = self.player
        self.action_time = self.action_time.sought(p.clock.tick, s)
        # the next tick reports markers passed after this point (from 0: including one at 0)
        self._prev_local = s if s > 0 else None
        self.epoch += 1
        if self.finished and self.hold:
            self.finished = False
        if self.clip.stateful:
            rng = np.random.default_rng([p.seed, self._seq])
            self.state = self.clip.start(p.bodies, rng, at=s)
        p.refresh()

    def stop(self, fade: float = 0.0) -> None:
        """Stop: at once (the DOFs stay where they are), or fading out over ``fade`` seconds
        (in [0, ``MAX_TIME``])."""
        f = _number(fade, "fade", 0.0, limits.MAX_TIME)
        self.envelope = self.envelope.stopped_at(self.player.clock.tick, f)

    @property
    def edited(self) -> bool:
        """Whether the action changed (a live edit) since its playing clip was compiled."""
        return self.action.version != self.clip.version or self.action.uid != self.clip.source

    @property
    def playing(self) -> bool:
        return not (self.finished or self.stopped)

    def replace(self, action, crossfade: float = 0.1,
                on_swap: Callable[[Player], None] | None = None) -> None:
        """Swap in ``action`` (an action object or a path) at the next tick boundary, crossfading
        from the old one over ``crossfade`` seconds (0: at once). The action time carries on, so a
        reloaded cycle stays in phase; an action that had finished (and left the player) starts
        again from its beginning, a held one shows the new action's end. ``on_swap(player)``, if
        given, runs right after the swap, at that boundary (a watcher posts its ``reload`` event
        there, so the event and the new action arrive in the same tick). Safe to call from another
        thread (a file watcher)."""
        fade = _number(crossfade, "crossfade", 0.0, limits.MAX_TIME)
        p = self.player
        act = p.as_action(action)  # load errors are raised here, nothing changes
        # compiled here, in the caller's thread (a watcher's): the tick only swaps it in
        clip = act.compile(p.skeleton)

        def swap(pl: Player) -> None:
            self.swap_clip(act, clip, fade)
            if on_swap is not None:
                on_swap(pl)

        p.call_soon(swap)

    # -- what the player calls --------------------------------------------------------------------
    def swap_clip(self, action, clip, crossfade: float) -> None:
        """Play ``clip`` (compiled from ``action``) from this tick boundary on, the old clip fading
        out over ``crossfade`` seconds (0: at once; a live edit). Called by the player at a tick
        boundary."""
        p = self.player
        tick = p.clock.tick
        if crossfade > 0 and self.playing:
            p.adopt(self.fork_for_fadeout(crossfade))
        restart = self.finished and not self.hold
        rate, _ = self._rates(clip)
        if rate != self.action_time.rate:
            # the clock stays continuous at this boundary, then runs at the new clip's speed
            self.action_time = self.action_time.reanchored(tick, rate)
        self.epoch += 1
        self.action = action
        self.clip = clip
        if restart:
            # it had finished and left the player: the new version plays from its start
            self.finished = False
            self.action_time = self.action_time.sought(tick, 0.0)
            self._prev_local = None
            p.adopt(self)
        at = max(self.local_time(tick), 0.0)
        self.state = clip.start(p.bodies, np.random.default_rng([p.seed, self._seq, tick]), at=at)
        if crossfade > 0:
            self.envelope = self.envelope.faded_in(tick, crossfade)

    def fork_for_fadeout(self, fade: float) -> Handle:
        """A copy of this handle that plays its current clip on, fading out over ``fade``
        seconds from now and posting no events (the outgoing side of a crossfade)."""
        g = copy.copy(self)  # every field is an immutable value or shared on purpose (the clip state)
        g.envelope = Envelope(self.envelope.start_tick, self.envelope.tick_rate,
                              self.envelope.fade_in).stopped_at(self.player.clock.tick, fade)
        g.stopped = False
        g.ghost = True
        g.watcher = None
        return g

    def track(self, tick: int) -> Track | None:
        """What this handle brings to ``tick`` (None when its envelope is over: it has stopped)."""
        self.envelope = self.envelope.due(tick)
        env = self.envelope.value(tick)
        if self.envelope.stopping and env <= 0.0:
            return None
        at = self.action_time
        return Track(self.clip, at.base(tick), at.track_offsets(tick), env * self._weight,
                     self._layer, self._priority, self._seq, self._column_mask(), self.state)

    def _column_mask(self) -> np.ndarray | None:
        if self._mask is None:
            return None
        if self._colmask is None or self._colmask[0] is not self.clip:
            self._colmask = (self.clip, self._mask[self.clip.dofs])
        return self._colmask[1]

    def events(self, tick: int, time: float) -> list[Event]:
        """Loop, marker and finished events of this handle at ``tick`` (player time ``time``)."""
        clip = self.clip
        at = self.action_time
        L0 = at.body0(tick)
        prev = self._prev_local
        self._prev_local = L0
        if self.ghost:
            return []
        out: list[Event] = []
        name = self.action.name
        if not self.finished:
            got = passed(prev, L0, clip.length, clip.loop, clip.markers, limits.MAX_EVENTS_PER_TICK)
            loops = self._loops
            for _, kind, mname, k in got.listed:
                if kind == "loop":
                    loops += 1
                    out.append(Event("loop", self, tick, time, name, loops))
                else:
                    out.append(Event("marker", self, tick, time, mname, k))
            self._loops += got.loops
            if got.unlisted:
                out.append(Event("skipped", self, tick, time, name, got.unlisted))
            # the last body to finish is the one furthest behind
            if clip.loop == "once" and float(at.times(tick).min()) >= clip.length:
                self.finished = True
                out.append(Event("finished", self, tick, time, name))
        return out

    def __repr__(self) -> str:
        st = ("finished" if self.finished else "stopped" if self.stopped
              else "paused" if self.paused else "playing")
        return f"<Handle '{getattr(self.action, 'name', '?')}' {st} t={self.local_time():.3f}s>"


class Player:
    """Plays actions on ``bodies`` copies of ``scene``'s skeleton at ``rate`` ticks per second.

    ``rate`` in [``MIN_RATE``, ``MAX_RATE``] Hz; ``bodies`` in [1, ``MAX_BODIES``]; ``seed``
    (an int >= 0) seeds the random generator of natural-motion noise (replays are identical).
    ``dtype``: float64 (default) or float32 for the pose and world arrays (float32 halves the FK
    work of a large crowd). ``jit``: False plays with the numpy stages only (the tick kernel off;
    the FK follows ``VARTENG_NO_JIT``), None (default) uses the kernel when numba is on. A scene
    without joints plays: its pose has no DOFs and its world no matrices. See the module doc for
    what a tick does. The ``MAX_*`` bounds are :mod:`varteng.limits`'.
    """

    def __init__(self, scene: Scene | str | os.PathLike[str], rate: float = 60.0, bodies: int = 1,
                 seed: int = 0, dtype: Any = np.float64, jit: bool | None = None):
        rate = _number(rate, "rate", limits.MIN_RATE, limits.MAX_RATE)
        bodies = limits.integer(bodies, "bodies", 1, limits.MAX_BODIES)
        seed = limits.integer(seed, "seed", 0, limits.MAX_SEED)
        try:
            dt = np.dtype(dtype)
        except TypeError:
            raise VartengError(f"dtype must be float64 or float32, not {dtype!r}") from None
        if dt not in DTYPES:
            raise VartengError(f"dtype must be float64 or float32, not {dt}")
        if jit not in (None, True, False):
            raise VartengError(f"jit must be True, False or None, not {jit!r}")
        if not isinstance(scene, Scene):
            from ..scene import load_scene

            scene = load_scene(scene)
        self.scene = scene
        self.skeleton = scene.skeleton
        D = self.skeleton.n_dofs
        if bodies * max(D, 1) > limits.MAX_BODY_DOFS:
            raise VartengError(f"bodies must be at most {limits.MAX_BODY_DOFS // max(D, 1)} for this "
                               f"{D}-DOF skeleton (bodies × DOFs <= {limits.MAX_BODY_DOFS}), not {bodies}")
        self.clock = Clock(rate)
        self.rate = self.clock.rate
        self.bodies = bodies
        self.seed = seed
        self.dtype = dt
        self.jit = jit
        rest = self.skeleton.rest_pose()
        self._state = np.tile(rest, (bodies, 1))          # the pose state (override result)
        # the animated pose of the last tick: the state itself unless a blend shared a DOF out or
        # an additive action added to it (then its own array, allocated at the first such tick)
        self._anim: np.ndarray | None = None
        self._anim_is_state = True
        self._pose = self._state.astype(self.dtype)       # after constraints: what .pose shows
        self._scratch = Scratch()
        self._world: np.ndarray = self.skeleton.forward(self._pose)
        self._handles: list[Handle] = []
        self._seq = 0
        self.constraints: list = []
        self.callbacks: list[Callable[[Event], None]] = []
        self._mailbox: deque[Event] = deque(maxlen=limits.MAX_EVENT_QUEUE)
        self._events: list[Event] = []
        self._posted: deque[Event] = deque(maxlen=limits.MAX_EVENT_QUEUE)
        self._pending: deque[Callable[[Player], None]] = deque()
        self._lock = threading.Lock()
        self.timings: dict[str, float] = {}
        self._watchers: list = []
        self.jit_ticks = 0  # ticks the tick kernel served (varteng.runtime._tick_jit)
        self._kernel_batch: Any = None  # the kernel's arrays kept between ticks (_tick_jit.Batch)
        self._fk_calls: tuple = ()  # (pose, world, FK plan, chunk function, fused FK arguments) for those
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
    @staticmethod
    def _view(a: np.ndarray, one: bool) -> np.ndarray:
        v = (a[0] if one else a).view()
        v.flags.writeable = False
        return v

    @property
    def pose(self) -> np.ndarray:
        """The pose at :attr:`time`: (n_dofs,) for one body, (bodies, n_dofs) for a crowd
        (normalised positions, after constraints; a read-only view, copy it to keep it)."""
        return self._view(self._pose, self.bodies == 1)

    @property
    def animated(self) -> np.ndarray:
        """The animated pose of this tick before constraints, float64, shaped as :attr:`pose`."""
        return self._view(self._animated(), self.bodies == 1)

    def _animated(self) -> np.ndarray:
        """The animated pose of the last evaluation (bodies, n_dofs) float64."""
        return self._state if self._anim_is_state or self._anim is None else self._anim

    def _anim_array(self) -> np.ndarray:
        """The animated pose's own array (bodies, n_dofs) float64, allocated when first needed."""
        if self._anim is None:
            self._anim = np.empty_like(self._state)
        return self._anim

    @property
    def state(self) -> np.ndarray:
        """The pose state (what each DOF was last given by an override action or
        :meth:`set_pose`), float64, shaped as :attr:`pose`."""
        return self._view(self._state, self.bodies == 1)

    @property
    def world(self) -> np.ndarray:
        """World matrices of :attr:`pose` in world space: (n_joints, 4, 4) for one body,
        (bodies, n_joints, 4, 4) for a crowd, column vectors: ``root @ local_world`` with
        :attr:`root` each body's root transform. Composed when first read after an evaluation
        (a renderer can take :attr:`root` as its placement and :attr:`local_world` instead)."""
        local = self._world
        if not self._root.moving:
            w = local
        else:
            key = (self._root.version, self._world_version, id(local))
            if self._placed is None or self._placed[0] != key:
                R = self._root.matrices().astype(local.dtype, copy=False)
                old = self._placed[1] if self._placed is not None else None
                buf = old if old is not None and old.shape == local.shape and old.dtype == local.dtype else None
                self._placed = (key, np.matmul(R[:, None], local, out=buf))
            w = self._placed[1]
        return self._view(w, self.bodies == 1)

    @property
    def local_world(self) -> np.ndarray:
        """World matrices of :attr:`pose` before the root transform (``skeleton.forward(pose)``),
        shaped as :attr:`world`."""
        return self._view(self._world, self.bodies == 1)

    @property
    def root(self) -> np.ndarray:
        """Each body's root transform, (bodies, 4, 4) (one body: (4, 4)), float64: ``world =
        root @ local_world``. It is the placement (:meth:`set_root`) times the root motion the
        actions played so far (see :mod:`varteng.runtime.root`)."""
        return self._view(self._root.matrices(), self.bodies == 1)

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
        """Set the pose state of every body (``(n_dofs,)`` or ``(bodies, n_dofs)``, finite;
        clamped to [0, 1]), as if the body had been moved there; takes effect at once."""
        p = limits.finite_array(pose, "pose")
        D = self.skeleton.n_dofs
        if p.shape not in ((D,), (self.bodies, D)):
            raise VartengError(f"pose must have shape ({D},) or ({self.bodies}, {D}), not {p.shape}")
        self._state[:] = np.clip(p, 0.0, 1.0)
        self._anim_is_state = True
        self._pose[:] = self._state
        self._world = stages.forward(self.skeleton, self._pose, self._world)
        self._world_version += 1

    @property
    def handles(self) -> list[Handle]:
        """Actions playing now (in the order they were started; held ones included)."""
        return [h for h in self._handles if not h.ghost]

    # -- playing ----------------------------------------------------------------------------------
    def as_action(self, action):
        """``action`` itself, or the action loaded from a path against this player's scene."""
        if isinstance(action, (str, os.PathLike)):
            from .action import load_action

            return load_action(action, self.scene)
        if not hasattr(action, "compile"):
            raise VartengError(f"cannot play {type(action).__name__}: expected an action or a path")
        return action

    def _dof_mask(self, mask) -> np.ndarray | None:
        """Per-DOF weights (n_dofs,) of a mask: None (all), joint names (those joints), or
        {joint name or "joint.DOF": weight in [0, MAX_WEIGHT]}."""
        if mask is None:
            return None
        sk = self.skeleton
        m = np.zeros(sk.n_dofs)
        if isinstance(mask, str):
            mask = [mask]
        if isinstance(mask, Mapping):
            items = list(mask.items())
        elif isinstance(mask, Iterable):
            items = [(n, 1.0) for n in mask]
        else:
            raise VartengError(f"mask must be joint names or a dict name → weight, not {type(mask).__name__}")
        for name, w in items:
            if not isinstance(name, str):
                raise VartengError(f"mask names must be strings, not {name!r}")
            v = _number(w, f"mask weight of {name!r}", 0.0, limits.MAX_WEIGHT)
            if "." in name and not sk.has_joint(name):
                m[sk.dof_by_name(name)] = v
            else:
                d = sk.joint_dofs[sk.joint_index(name)]
                m[d[d >= 0]] = v
        return m

    def _offsets(self, offset) -> np.ndarray:
        if isinstance(offset, (str, bytes)) or offset is None:
            raise VartengError(f"offset must be a number or one number per body, not {offset!r}")
        off = limits.finite_array(offset, "offset", -limits.MAX_TIME, limits.MAX_TIME)
        if off.ndim not in (0, 1) or (off.ndim == 1 and off.shape[0] != self.bodies):
            raise VartengError(f"offset must be a scalar or one value per body ({self.bodies}), "
                               f"not shape {off.shape}")
        return np.broadcast_to(off, (self.bodies,)).astype(np.float64)

    def speeds(self, speed) -> float | np.ndarray:
        """``speed`` checked: a float in [0, ``MAX_SPEED``], or one per body, (bodies,) (a
        read-only float64 array); a VartengError naming ``speed`` otherwise."""
        if isinstance(speed, (str, bytes)) or speed is None:
            raise VartengError(f"speed must be a number or one number per body, not {speed!r}")
        if np.ndim(speed) == 0:
            return _number(speed, "speed", 0.0, limits.MAX_SPEED)
        s = limits.finite_array(speed, "speed", 0.0, limits.MAX_SPEED)
        if s.ndim != 1 or s.shape[0] != self.bodies:
            raise VartengError(f"speed must be a scalar or one value per body ({self.bodies}), "
                               f"not shape {s.shape}")
        s.flags.writeable = False
        return s

    def play(self, action_or_path, weight: float = 1.0, speed: float | Iterable[float] = 1.0, priority: int = 1,
             fade: float = 0.0, offset: float | Iterable[float] = 0.0, watch: bool = False,
             layer: str = "override", mask=None, ttl: float | None = None,
             reload_fade: float = 0.1, hold: bool = False, root_motion: str | None = None,
             plant_feet: bool = False) -> Handle:
        """Start an action at the player's current time (plus ``offset`` seconds, a scalar or one
        per body; a negative offset starts a body part-way into the action). The pose shows the
        action's start at once.

        ``weight`` in [0, ``MAX_WEIGHT``]; ``speed`` in [0, ``MAX_SPEED``] multiplies the action's
        own speed, a scalar or one per body ((bodies,): a crowd whose bodies walk at their own
        pace; each body's root motion scales with it, the distance per loop staying the same);
        ``priority``: V-ART's rule (see the module doc); ``fade``: seconds of fade-in
        (and of fade-out when ``ttl`` ends it); ``layer``: ``override`` or ``additive``; ``mask``:
        joints it may move (names, or a dict name → weight; "joint.DOF" names a single DOF);
        ``ttl``: stop after this many seconds (V-ART's time-to-live); ``hold``: a once-action
        stays at its last frame when it finishes (instead of leaving the player). Times are in
        [0, ``MAX_TIME``] s. ``watch=True`` (with a path) hot-reloads the file when it changes:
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
            raise VartengError(f"unknown layer {layer!r} (expected override or additive)")
        weight = _number(weight, "weight", 0.0, limits.MAX_WEIGHT)
        speeds = self.speeds(speed)
        fade = _number(fade, "fade", 0.0, limits.MAX_TIME)
        reload_fade = _number(reload_fade, "reload_fade", 0.0, limits.MAX_TIME)
        priority = limits.integer(priority, "priority", -limits.MAX_PRIORITY, limits.MAX_PRIORITY)
        if ttl is not None:
            ttl = _number(ttl, "ttl", 0.0, limits.MAX_TIME)
        offsets = self._offsets(offset)
        dof_mask = self._dof_mask(mask)
        path = action_or_path if isinstance(action_or_path, (str, os.PathLike)) else None
        action = self.as_action(action_or_path)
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
        h = Handle(self, action, clip, weight=weight, speed=speeds, priority=priority, fade=fade, offsets=offsets,
                   layer=layer, mask=dof_mask, ttl=ttl, seq=self._seq, hold=hold)
        h.root_motion = mode
        if mode == "extract" and self._root.extractor is None:
            from .contacts import Extractor

            self._root.use_extractor(Extractor(self.skeleton), self._animated)
        if plant_feet:
            from .ik.footlock import FootLock

            if not any(isinstance(c, FootLock) for c in self.constraints):
                self.constraints.append(FootLock())
            if self._contacts is None:
                self.track_contacts()
        h.path = Path(path) if path is not None else None
        self._handles.append(h)
        self.refresh()
        if watch:
            from .watch import watch_handle

            h.watcher = watch_handle(self, h, Path(os.fspath(action_or_path)), crossfade=reload_fade)
            self._watchers.append(h.watcher)
        return h

    def adopt(self, handle: Handle) -> None:
        """Play ``handle`` (again) on this player: a crossfade's outgoing copy, or a finished
        action a reload restarts. Called by :class:`Handle` at a tick boundary."""
        if handle.player is not self:
            raise VartengError("a handle plays on the player that started it")
        if handle not in self._handles:
            self._handles.append(handle)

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
        """Events delivered since the last call, oldest first (at most ``MAX_EVENT_QUEUE``: the
        oldest are dropped past it)."""
        out = list(self._mailbox)
        self._mailbox.clear()
        return out

    # -- ticking ----------------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Run ``n`` ticks (0 to ``MAX_ADVANCE_TICKS``)."""
        for _ in range(limits.integer(n, "n", 0, limits.MAX_ADVANCE_TICKS)):
            self.tick_once()

    def advance(self, seconds: float) -> int:
        """Run as many whole ticks as ``seconds`` of real time hold (the remainder is kept; at most
        ``MAX_ADVANCE_TICKS`` per call); returns how many ran."""
        s = _number(seconds, "seconds", 0.0, limits.MAX_ADVANCE_TICKS / self.rate)
        n = self.clock.consume(s)
        self.step(n)
        return n

    def tick_once(self, profile: dict[str, float] | None = None) -> None:
        """Run one tick (see the module doc). ``profile``, if given, receives the seconds of each
        stage (as :attr:`timings` does)."""
        pc = _time.perf_counter
        t0 = pc()
        self._boundary()
        self.clock.step(1)
        tm = self._evaluate(self.clock.tick, events=True)
        t5 = pc()
        self._deliver()
        tm["boundary"] = tm.pop("start") - t0
        tm["events"] += pc() - t5
        tm["total"] = pc() - t0
        self.timings = tm
        if profile is not None:
            profile.update(tm)

    def refresh(self) -> None:
        """Evaluate the current tick again (sample, blend, constraints, FK; no clock step, no
        events), so that :attr:`pose` is the pose at :attr:`time` right after :meth:`play` or
        :meth:`Handle.seek` — an action started at tick k shows its time-0 pose at tick k.
        Keyframe clips are functions of time, and the blend leaves the state unchanged where it
        was already written this tick, so evaluating a tick twice gives what evaluating it once
        would have given with the new action in it."""
        self._evaluate(self.clock.tick, events=False)

    def evaluate(self) -> None:
        """The same as :meth:`refresh` (kept as the name of the stage pipeline)."""
        self.refresh()

    def settle(self) -> bool:
        """Take the tick boundary's work now without advancing the clock: calls queued from other
        threads (a watcher's reload swap) and live edits take effect, posted events (``reload``,
        ``reload_failed``) are delivered, and the current tick is evaluated again. What a paused
        viewer calls each frame, so a hot reload shows while paused; a reload's crossfade runs on
        player time, so a paused view shows the new version at once only for a 0 s fade (the fade
        starts when the clock moves on). Returns whether anything was taken."""
        with self._lock:
            busy = bool(self._pending or self._posted)
        edited = any(h.edited for h in self._handles)
        if not (busy or edited):
            return False
        self._boundary()
        self.refresh()
        self._deliver()
        return True

    def _tracks(self, tick: int, events: bool) -> list[Track]:
        """The live handles' tracks; stopped handles leave (with a ``stopped`` event)."""
        tracks = []
        keep = []
        for h in self._handles:
            t = h.track(tick)
            if t is None:
                if not events:
                    keep.append(h)
                    continue
                h.stopped = True
                if not h.ghost:
                    self._events.append(Event("stopped", h, tick, self.time, h.action.name))
                continue
            keep.append(h)
            tracks.append(t)
        self._handles = keep
        return tracks

    def _evaluate(self, tick: int, events: bool) -> dict[str, float]:
        """Evaluate ``tick``: sample → blend → constraints → FK (the module doc); with
        ``events``, collect its events and drop the handles that finished. Returns the stage
        times (s)."""
        pc = _time.perf_counter
        t1 = pc()
        if events:
            self._events = []
        tracks = self._tracks(tick, events)
        if events:
            # loops, markers and finishing follow the action times alone (no pose needed); an
            # action finishing now is still blended at this tick, then leaves (unless held)
            for h in list(self._handles):
                self._events.extend(h.events(tick, self.time))
            self._handles = [h for h in self._handles if not h.finished or h.hold]
        fk_done = None
        kern = _tick_kernel() if self.jit is not False else None
        served = stages.kernel_serves(tracks) if kern is not None else None
        loco = None  # the root stage and the contacts, fused into the kernel's chunks after their FK
        if served is not None:
            t2 = pc()
            if events and not self.constraints:
                loco = self._locomotion_jobs(tick)
            fk_done = self._kernel_pass(kern, served, fk=not self.constraints,
                                        after=loco[0] if loco is not None else None)
            if fk_done is None:
                loco = None  # the FK did not run in the kernel's chunks: neither did they
            self.jit_ticks += events
        else:
            samples: list[Sample] = [stages.sample(t, self.bodies, self._animated()) for t in tracks]
            t2 = pc()
            anim = self._anim_array()
            stages.blend(samples, self._state, anim, self._scratch)
            self._anim_is_state = False
            if self._pose.dtype == np.float64:
                np.copyto(self._pose, anim)
            else:
                self._pose[:] = anim
        # the root stage: each body's root transform from the actions' root channels (root.py)
        if loco is None:
            self._root.step(self._handles, tick, move=events)
        else:
            loco[1].finish()
        t3 = pc()
        stages.apply_constraints(self.constraints, self, self._pose)
        t4 = pc()
        if fk_done is None:
            self._world = stages.forward(self.skeleton, self._pose, self._world)
        self._world_version += 1
        if events and self._contacts is not None:  # once a tick (a FootLock may have done it from the motion)
            if loco is not None and loco[2] is not None:
                loco[2].finish(self)
            else:
                self._contacts.update_world(self, self._world, self._root.parts())
        t5 = pc()
        t6 = pc()
        if fk_done is None:
            blend, fk = t3 - t2, t5 - t4
        else:  # the fused pass's time, shared out between its two stages
            blend, fk = (t3 - t2) * fk_done, (t3 - t2) * (1.0 - fk_done)
        return {"start": t1, "sample": t2 - t1, "blend": blend, "constraints": t4 - t3, "fk": fk,
                "events": t6 - t5}

    def _kernel_pass(self, kern, tracks: list[Track], fk: bool, after: Callable[[int, int], None] | None = None
                     ) -> float | None:
        """The tick kernel samples and blends ``tracks`` into the state, animated pose and pose;
        with ``fk``, it runs FK too, chunk by chunk (then ``after(b0, b1)`` on the chunk, its
        share of the time counted as FK's; on several threads ``after`` runs in a second threaded
        pass once every chunk's FK is done), and returns the share of its time spent sampling and
        blending (else None: neither FK nor ``after`` ran)."""
        if self._kernel_batch is None:
            self._kernel_batch = kern.Batch(self.skeleton.n_dofs)
        fkc = fused = None
        if fk:  # (built once for the pose and world arrays: part of the tick's serial work)
            got = self._fk_calls
            sk = self.skeleton
            if not got or got[0] is not self._pose or got[1] is not self._world or got[2] is not sk.plan:
                got = self._fk_calls = (self._pose, self._world, sk.plan,
                                        _fk.jit_chunk(sk, self._pose, self._world, rows_set=True),
                                        _fk.jit_fused(sk, self._pose, self._world, rows_set=True))
            fkc = got[3]
        n = self._state.shape[0]
        threaded = fkc is not None and self._fk_calls[4] is not None and n >= _fk.PARALLEL_MIN and _fk.threads() > 1
        if fkc is not None and after is not None and not threaded:
            fk_chunk = fkc

            def fkc(b0: int, b1: int) -> None:
                fk_chunk(b0, b1)
                after(b0, b1)
        elif threaded:  # on several threads the kernel takes its chunks itself
            fused = self._fk_calls[4]
        share, split = self._kernel_batch.run(tracks, self._state, self._pose, self._anim_array, fkc, fused)
        if threaded and after is not None:
            # the root and contact kernels in a second threaded pass over the bodies, not inside
            # blend_fk's chunks (that would give it their ~30 arguments too): they are bound by
            # their instructions, not memory (a chunk's matrices out of cache cost them little),
            # and the fused pass has no Python or GIL between its chunks (the old per-chunk
            # callbacks made a two-thread tick with root motion 1.32-1.43x the plain one)
            _fk.run_chunked(n, after)
        self._anim_is_state = not split
        return share

    def _locomotion_jobs(self, tick: int) -> tuple | None:
        """(chunk function, root job, contact job or None): this tick's root stage and contact
        update (:meth:`RootStage.job <varteng.runtime.root.RootStage.job>`,
        :meth:`FootContacts.job <varteng.runtime.contacts.FootContacts.job>`) to run on each
        chunk of bodies after its FK (bodies are independent; on one thread right after the
        chunk's FK, its matrices in cache; on several in a pass of their own after the fused
        blend and FK), or None when the root stage is not the kernel's case."""
        root = self._root.job(self._handles, tick)
        if root is None or (root.kernel is None and self._contacts is None):
            return None
        cont = self._contacts.job(self, self._world, self._root.parts()) if self._contacts is not None else None
        if cont is None:
            return root.run, root, None
        run_root, run_cont = root.run, cont.run

        def chunk(b0: int, b1: int) -> None:
            run_root(b0, b1)
            run_cont(b0, b1)
        return chunk, root, cont

    def _boundary(self) -> None:
        with self._lock:
            pending = list(self._pending)
            self._pending.clear()
        for fn in pending:
            fn(self)
        for h in list(self._handles):
            if h.edited:
                # a live edit: the new clip shares the unchanged channels, and swaps in at once
                h.swap_clip(h.action, h.action.compile(self.skeleton, reuse=h.clip), 0.0)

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


_KERNEL: dict[str, Any] = {}


def _tick_kernel():
    """The tick kernel module (varteng.runtime._tick_jit) when the JIT is on (the FK switch:
    numba imports, ``VARTENG_NO_JIT`` unset), else None. Imported at the first tick."""
    if "mod" not in _KERNEL:
        mod = None
        if _fk.jit_enabled():
            try:
                from . import _tick_jit as mod
            except ImportError:
                mod = None
        _KERNEL["mod"] = mod
    return _KERNEL["mod"]
