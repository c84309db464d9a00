"""A joint's DOF curves as the player plays them, for the curve editor and ``varteng plot``.

The values come from the compiled clip itself (:meth:`Clip.sample`), so what is drawn is what plays,
with the interpolation, tangents and per-DOF time control applied.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene.model import DOF_IDS

#: the three DOF colours (RGB 0–1): FLEX red, ADDUCT green, TWIST blue
DOF_COLORS = ((0.90, 0.25, 0.20), (0.20, 0.65, 0.25), (0.20, 0.40, 0.90))


@dataclass
class Curve:
    """One DOF's curve: ``dof`` id, pose index ``index``, ``times`` (N,) s and ``values`` (N,)
    normalised; ``keys`` (K, 2) time and value of its keys; ``start``/``end`` (s): where its time
    control makes it begin and finish (delay and duration minus advance)."""

    dof: str
    index: int
    times: np.ndarray
    values: np.ndarray
    keys: np.ndarray
    start: float
    end: float


def joint_curves(action, clip, skeleton, joint: str, samples: int = 200,
                 span: tuple[float, float] | None = None) -> list[Curve]:
    """The animated DOFs of ``joint`` in ``action`` (its compiled ``clip`` for ``skeleton``),
    sampled at ``samples`` times over ``span`` (default: the action, 0 to its length)."""
    T = float(action.length)
    t0, t1 = span if span is not None else (0.0, T)
    times = np.linspace(t0, max(t1, t0 + 1e-6), samples)
    cols = {int(d): c for c, d in enumerate(clip.dofs)}
    j = skeleton.joint_index(joint)
    out = []
    vals = None
    for s, d in enumerate(skeleton.joint_dofs[j]):
        if d < 0 or int(d) not in cols:
            continue
        if vals is None:
            # clip times are action times; once-mode clamps past the end, so sample inside [0, T]
            vals, _ = clip.sample(np.clip(times, 0.0, T))
        did = DOF_IDS[s]
        ks = action.keys(joint, did)
        keys = np.array([(k.time, k.value) for k in ks], dtype=np.float64).reshape(-1, 2)
        a = action.resolve(joint, did, "delay") or 0.0
        b = action.resolve(joint, did, "advance") or 0.0
        out.append(Curve(did, int(d), times, vals[:, cols[int(d)]].copy(), keys, float(a), T - float(b)))
    return out


def animated_joints(action, skeleton) -> list[str]:
    """Joints of ``skeleton`` with at least one keyed DOF in ``action``, in skeleton order."""
    keyed = {j for (j, _), c in action.channels.items() if c.keys}
    return [n for n in skeleton.joint_names if n in keyed]
