"""Inverse kinematics on V-ART's DOF model (thesis §4.6), also reachable as ``varteng.ik``.

- :func:`solve` / :func:`solve_many`: one effector or several with weights, for one body or a
  batch, by ``"ccd"`` (:mod:`.ccd`), ``"dls"`` (:mod:`.dls`) or ``"two-bone"`` (:mod:`.twobone`).
- :func:`effector_point`: an effector's default point (the pivot of its joint's first DOF).
"""

from .common import IKResult, effector_point
from .solve import METHODS, Goal, solve, solve_many

__all__ = ["METHODS", "Goal", "IKResult", "effector_point", "solve", "solve_many"]
