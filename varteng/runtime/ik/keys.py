"""IK into actions: :func:`key_ik_pose` writes solved DOF values as keys of a keyframe action,
and :func:`pose_action` makes a one-frame action of a whole pose (``varteng ik -o``)."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ...errors import VartengError
from ..keyframe import KeyframeAction
from .chain import joint_id
from .loop import IKResult


def key_ik_pose(action: KeyframeAction, time: float, pose, joints: Iterable[str | int] | str | None = None,
                skeleton=None, **key_params) -> list[tuple[str, str]]:
    """Key the DOF positions of ``joints`` in ``pose`` at ``time`` (seconds) in ``action``.

    ``pose``: (n_dofs,) normalised positions, or an :class:`IKResult` (its pose). ``joints``:
    names or indices (None: every joint of ``skeleton``). ``skeleton``: the body the pose belongs
    to (default: the action's). A DOF that already has a key at ``time`` gets its value changed
    (:meth:`KeyframeAction.set_key`), else a key is added (:meth:`KeyframeAction.add_key`, with
    ``key_params`` such as ``interpolation``). Everything is checked before the first key is
    written, so a bad name or value leaves the action as it was. Returns the (joint, dof) channels
    keyed.
    """
    if isinstance(pose, IKResult):
        pose = pose.pose
    sk = skeleton if skeleton is not None else action.skeleton
    if sk is None:
        raise VartengError("key_ik_pose needs the skeleton of the pose (the action has none attached)")
    sk = getattr(sk, "skeleton", sk)
    p = np.asarray(pose, dtype=np.float64)
    if p.shape != (sk.n_dofs,):
        raise VartengError(f"key_ik_pose takes one body's pose, shape ({sk.n_dofs},), not {p.shape}")
    if isinstance(joints, (str, int, np.integer)):
        joints = [joints]
    ids = range(sk.n_joints) if joints is None else [joint_id(sk, j) for j in joints]
    plan = []
    for j in ids:
        name = sk.joint_names[j]
        for s, d in enumerate(sk.joint_dofs[j]):
            if d >= 0:
                plan.append((name, ("FLEX", "ADDUCT", "TWIST")[s], float(p[d])))

    def write(act: KeyframeAction) -> None:
        for name, dof, v in plan:
            if any(k.time == float(time) for k in act.keys(name, dof)):
                act.set_key(name, dof, time, v)
            else:
                act.add_key(name, dof, time, v, **key_params)

    write(action.copy())  # a rehearsal: the action's own checks raise here, before any change
    write(action)
    return [(n, d) for n, d, _ in plan]


def pose_action(skeleton, pose, name: str = "pose", joints=None) -> KeyframeAction:
    """A one-frame keyframe action (at time 0) holding ``pose`` for ``joints`` (default all)."""
    sk = getattr(skeleton, "skeleton", skeleton)
    act = KeyframeAction(name=name, skeleton=sk)
    key_ik_pose(act, 0.0, pose, joints, sk)
    return act
