"""IK during playback: :class:`Pin`, a :class:`~varteng.runtime.Player` constraint.

The player calls ``constraint.apply(player, pose)`` for each item of ``player.constraints`` every
tick, after blending and before FK, with ``pose`` the (bodies, n_dofs) array to change in place.
A pin solves IK from that animated pose (so the animation keeps everything the pin does not need to
change) and blends the result in with its current weight.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...errors import VartengError
from ..timing import Envelope
from .chain import as_points
from .solve import METHODS, solve


class Pin:
    """Hold ``effector``'s point at world point ``target`` while actions play (feet on the floor
    during a walk, a hand on a rail).

    ``target``: (3,) metres, or (bodies, 3) one per body; it can be changed at any time
    (:attr:`target`). ``weight`` in [0, 1]: how much of the IK pose replaces the animated one
    (a linear blend of normalised positions of the chain's DOFs). ``fade``: seconds over which the
    weight ramps up from 0 after the first tick the pin runs; :meth:`release` ramps it down again.
    ``method``, ``chain``, ``point``, ``pole``, ``tol`` (metres), ``max_iter``: as for
    :func:`~varteng.runtime.ik.solve`, except that the default chain is the limb — the two joints
    above the effector (thigh and leg for a foot) — so that a pinned foot does not tilt the body.
    Each tick starts from the animated pose and does not restart elsewhere, so the solution moves
    smoothly with the animation. CCD is the default: one pinned foot costs ~0.1–0.4 ms a tick
    (DLS and two-bone ~1–2 ms for one body; for a crowd all three cost about the same).
    :attr:`last` is the last tick's :class:`IKResult`.
    """

    def __init__(self, effector: str | int, target, weight: float = 1.0, fade: float = 0.0,
                 method: str = "ccd",
                 chain=None, *, point=None, pole=None, tol: float = 1e-4, max_iter: int = 20):
        if method not in METHODS:
            raise VartengError(f"unknown IK method '{method}' (use one of {', '.join(METHODS)})")
        self.effector = effector
        self.target = target
        self.weight = weight
        self.fade = fade
        self.method = method
        self.chain = chain
        self.point = point
        self.pole = pole
        self.tol = float(tol)
        self.max_iter = int(max_iter)
        self.last: Any = None
        self._ids: tuple[Any, int, list[int]] | None = None  # (skeleton, effector index, chain indices)
        # the weight curve over player time in seconds (an Envelope with one "tick" a second),
        # started at the first tick the pin runs; a release() is applied at the next one
        self._env: Envelope | None = None
        self._release_fade: float | None = None

    # -- settings ------------------------------------------------------------------------------
    @property
    def target(self) -> np.ndarray:
        """World point(s), (3,) or (bodies, 3), metres."""
        return self._target

    @target.setter
    def target(self, value) -> None:
        t = np.array(value, dtype=np.float64)
        as_points(t, t.shape[0] if t.ndim == 2 else None, "the pin's target")
        self._target = t

    @property
    def weight(self) -> float:
        return self._weight

    @weight.setter
    def weight(self, w: float) -> None:
        w = float(w)
        if not 0.0 <= w <= 1.0:
            raise VartengError(f"a pin's weight must be in [0, 1], not {w}")
        self._weight = w

    @property
    def fade(self) -> float:
        return self._fade

    @fade.setter
    def fade(self, seconds: float) -> None:
        s = float(seconds)
        if not (s >= 0 and math.isfinite(s)):
            raise VartengError(f"a pin's fade must be >= 0 seconds, not {seconds}")
        self._fade = s

    def release(self, fade: float | None = None) -> None:
        """Fade the pin out over ``fade`` seconds (default: its fade-in time) from the next tick;
        it then does nothing (remove it from ``player.constraints`` when done)."""
        s = self.fade if fade is None else float(fade)
        if not (s >= 0 and math.isfinite(s)):
            raise VartengError(f"a release fade must be >= 0 seconds, not {fade}")
        self._release_fade = s

    def current_weight(self, time: float) -> float:
        """The weight at player time ``time`` (seconds), fades included."""
        if self._env is None:
            self._env = Envelope.starting(time, 1.0, self.fade)  # type: ignore[arg-type]
        if self._release_fade is not None:
            self._env = self._env.stopped_at(time, self._release_fade)  # type: ignore[arg-type]
            self._release_fade = None
        return self.weight * self._env.value(time)  # type: ignore[arg-type]

    # -- the constraint --------------------------------------------------------------------------
    def apply(self, player, pose: np.ndarray) -> None:
        """Pin the effector in ``pose`` ((bodies, n_dofs), changed in place) for ``player``'s
        skeleton at ``player.time``."""
        w = self.current_weight(float(player.time))
        if w <= 0.0:
            return
        sk = player.scene.skeleton
        start = np.asarray(pose, dtype=np.float64)
        if self._ids is None or self._ids[0] is not sk:  # names resolved once per skeleton
            from .chain import chain_ids, default_chain, joint_id

            j = joint_id(sk, self.effector)
            chain = default_chain(sk, j, 2) if self.chain is None else chain_ids(sk, self.chain, [j])
            self._ids = (sk, j, chain)
        _, j, chain = self._ids
        r = solve(sk, start, j, self._target, self.method, chain, self.tol, self.max_iter,
                  point=self.point, pole=self.pole, restarts=0)
        self.last = r
        if w >= 1.0:
            pose[...] = r.pose
        else:
            pose[...] = start + w * (r.pose - start)

    def __repr__(self) -> str:
        return f"<Pin {self.effector} → {np.round(self._target, 4).tolist()} weight {self.weight:g}>"
