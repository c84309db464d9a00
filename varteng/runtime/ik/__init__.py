"""Inverse kinematics on V-ART's DOF model (thesis §4.6), also reachable as ``varteng.ik``.

- :func:`solve` / :func:`solve_many`: one effector or several with weights, for one body or a
  batch, by ``"ccd"`` (:mod:`.ccd`), ``"dls"`` (:mod:`.dls`) or ``"two-bone"`` (:mod:`.twobone`).
- :func:`effector_point`: an effector's default point (the pivot of its joint's first DOF).
- :class:`Pin`: a player constraint holding an effector on a world point while actions play.
- :class:`FootLock`: a player constraint keeping feet where they came down (planted feet).
- :func:`key_ik_pose`: solved DOF values as keys of a keyframe action; :func:`pose_action`.
- :mod:`.bench`: the functions the benchmarks time.

    >>> import varteng
    >>> sk = varteng.humanoid().skeleton
    >>> r = varteng.ik.solve(sk, None, "L_handJoint", [0.3, 1.2, 0.35], method="ccd",
    ...                      chain=["L_armJoint", "L_forearmJoint"])
    >>> bool(r.reached), r.error <= 1e-4
    (True, True)

Points are metres in world coordinates (Y up, the body facing +Z); poses are normalised DOF
positions, (n_dofs,) for one body or (B, n_dofs) for a batch.
"""

from .chain import effector_point
from .footlock import FootLock
from .keys import key_ik_pose, pose_action
from .loop import IKResult
from .pin import Pin
from .solve import METHODS, Goal, solve, solve_many

__all__ = ["METHODS", "FootLock", "Goal", "IKResult", "Pin", "effector_point", "key_ik_pose", "pose_action", "solve",
           "solve_many"]
