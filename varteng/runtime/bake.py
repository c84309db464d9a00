"""Baking (the thesis' Appendix B): an action played on the fixed clock at ``fps``, one pose per
frame, written as arrays. Frame ``i`` is the pose at action time ``i / fps``, produced by a real
:class:`~varteng.runtime.player.Player` (so joint-mover relative starts, noise and priorities
behave exactly as in playback)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import VartengError


@dataclass
class Baked:
    """``frames`` (n_frames, n_dofs) normalised positions, ``times`` (n_frames,) seconds,
    ``fps``, ``dof_names`` ("<joint>.<FLEX|ADDUCT|TWIST>") and the action's name."""

    frames: np.ndarray
    times: np.ndarray
    fps: float
    dof_names: list[str]
    action: str

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write an ``.npz`` with ``frames``, ``times``, ``fps`` and ``dof_names``."""
        try:
            with open(path, "wb") as f:
                np.savez(f, frames=self.frames, times=self.times, fps=np.float64(self.fps),
                         dof_names=np.array(self.dof_names), action=np.array(self.action))
        except OSError as e:
            raise VartengError(f"cannot write: {e.strerror}", path) from None


def bake(scene, action, fps: float = 30.0, seconds: float | None = None, seed: int = 0,
         start_pose: np.ndarray | None = None, progress: Callable[[int, int], object] | None = None) -> Baked:
    """Bake ``action`` (an action or a path) on ``scene`` at ``fps`` frames per second.

    ``seconds`` (real time) defaults to the action's playing time, ``length / speed``: a
    non-cyclic action's frames include its end (``n = round(T·fps) + 1``), a cyclic one's cover one
    cycle without repeating the first frame (``n = round(T·fps)``). ``start_pose`` (n_dofs,) is the
    pose the body is in when the action starts (default: rest). ``progress(done, total)``, if given,
    is called as frames are done (about 100 times, and once at the end)."""
    from .player import Player

    fps = float(fps)
    if not math.isfinite(fps) or fps <= 0 or fps > 10000:
        raise VartengError(f"fps must be a number in (0, 10000], not {fps!r}")
    player = Player(scene, rate=fps, seed=seed)
    if start_pose is not None:
        player.set_pose(start_pose)
    act = player.as_action(action)
    speed = float(getattr(act, "speed", 1.0)) or 1.0
    playing_time = act.length / speed
    if seconds is None:
        n = max(1, round(playing_time * fps) + (0 if act.cycle else 1))
    else:
        if not math.isfinite(seconds) or seconds < 0:
            raise VartengError(f"seconds must be >= 0, not {seconds!r}")
        n = max(1, round(float(seconds) * fps) + 1)
    # started at tick 0, the action shows its time-0 pose at once; tick i is action time i / fps
    player.play(act)
    frames = np.empty((n, player.skeleton.n_dofs))
    frames[0] = player.pose
    chunk = max(1, n // 100)  # the progress callback is called about 100 times, not every frame
    for i in range(1, n):
        player.step(1)
        frames[i] = player.pose
        if progress is not None and i % chunk == 0:
            progress(i, n)
    if progress is not None:
        progress(n, n)
    times = np.arange(n) / fps
    return Baked(frames, times, fps, list(player.skeleton.dof_names), getattr(act, "name", ""))
