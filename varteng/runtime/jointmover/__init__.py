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

from .clip import JointMoverClip
from .convert import to_joint_mover, to_keyframe
from .model import JM_TYPES, DofMovement, JointMovement, JointMoverAction, MoveError, Noise
from .reader import read_joint_mover
from .writer import write_joint_mover_tree

__all__ = ["JM_TYPES", "DofMovement", "JointMovement", "JointMoverAction", "JointMoverClip", "MoveError",
           "Noise", "read_joint_mover", "to_joint_mover", "to_keyframe", "write_joint_mover_tree"]
