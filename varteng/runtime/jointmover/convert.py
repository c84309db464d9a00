"""Conversions between joint-mover and keyframe actions."""

from __future__ import annotations

import warnings

import numpy as np

from ...errors import VartengError
from ..keyframe.model import Channel, Key, KeyframeAction, Settings
from .model import JM_TYPES, DofMovement, JointMovement, JointMoverAction, MoveError


def to_keyframe(action: JointMoverAction, scene=None, start_pose: np.ndarray | None = None) -> KeyframeAction:
    """The keyframe action that plays like ``action``: each DOF movement's start and end become
    keys, its interpolation the type of the segment between them (range_sine keeps its range), an
    overshoot an extra key at its peak. A relative start is resolved against the pose it would
    start from: ``start_pose`` (n_dofs,), the rest pose by default, then each movement's end.
    Noise is random and cannot be keyed: it is dropped with a warning. A cyclic action converts
    its first cycle."""
    from ..action import _skeleton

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
    by_joint: dict[tuple, JointMovement] = {}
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
