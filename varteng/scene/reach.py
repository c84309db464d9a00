"""How far a skeleton's world matrices can reach, bounded at compile time (``varteng.limits``).

Every value in a scene file is bounded (``MAX_COORD``, ``MAX_SCALE``, ``MAX_ANGLE``), but a
chain of transforms multiplies: 60 nested scales of 1e6 overflow to ``inf``, and ``inf - inf``
is NaN in a world matrix. The bound below holds for every pose, since a joint's own matrix is
rotations about pivots (orthonormal linear part): with ``s`` bounding the norm of a world
matrix's linear part and ``τ`` its translation,

- through joint ``j`` with fixed offset ``[A b]``: ``s_j = s_parent · ‖A‖`` and
  ``τ_j = τ_parent + s_parent · |b| + s_j · Σ_dofs 2·(|pivot| + max |evoluta point|)``

(a rotation about a pivot ``c`` translates by ``c − R c``, at most ``2|c|``). A scene whose
bound passes ``MAX_WORLD`` is refused at load, so no pose of a loaded scene has a non-finite
world matrix.
"""

from __future__ import annotations

import numpy as np

from ..errors import VartengError
from ..limits import MAX_WORLD


def world_reach(parent: np.ndarray, offset: np.ndarray, joint_dofs: np.ndarray, centre: np.ndarray,
                evoluta: np.ndarray, has_evoluta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per joint (J,) bounds ``(s, τ)``: of the norm of its world matrix's linear part and of its
    translation (metres), over every pose. ``parent`` (J,) with ``parent[j] < j``; ``offset``
    (J, 4, 4); ``joint_dofs`` (J, 3) (-1: none); ``centre`` (D, 3); ``evoluta`` (D, 4, 3)."""
    J = len(parent)
    lin = np.linalg.norm(offset[:, :3, :3], axis=(1, 2))  # Frobenius ≥ spectral norm
    move = np.linalg.norm(offset[:, :3, 3], axis=1)
    pivot = np.linalg.norm(centre, axis=1) if len(centre) else np.zeros(0)
    if len(centre):
        pivot = pivot + np.where(has_evoluta, np.linalg.norm(evoluta, axis=2).max(axis=1), 0.0)
    s = np.zeros(J)
    tau = np.zeros(J)
    with np.errstate(over="ignore", invalid="ignore"):
        for j in range(J):
            p = int(parent[j])
            sp, tp = (1.0, 0.0) if p < 0 else (s[p], tau[p])
            d = joint_dofs[j][joint_dofs[j] >= 0]
            s[j] = sp * lin[j]
            tau[j] = tp + sp * move[j] + s[j] * 2.0 * float(pivot[d].sum())
    return s, tau


def check_reach(skeleton, path=None) -> None:
    """Raise :class:`VartengError` when the world matrices of ``skeleton`` could pass ``MAX_WORLD``
    in some pose (naming the first joint that could)."""
    s, tau = world_reach(skeleton.parent, skeleton.offset, skeleton.joint_dofs, skeleton.centre,
                         skeleton.evoluta, skeleton.has_evoluta)
    for a in skeleton.attachments:  # geometry hangs below its joint through fixed transforms
        sp, tp = (1.0, 0.0) if a.joint < 0 else (s[a.joint], tau[a.joint])
        with np.errstate(over="ignore", invalid="ignore"):
            sa = sp * float(np.linalg.norm(a.local[:3, :3]))
            ta = tp + sp * float(np.linalg.norm(a.local[:3, 3]))
        if not (sa <= MAX_WORLD and ta <= MAX_WORLD):
            raise VartengError(f"the {a.node.kind} '{getattr(a.node, 'description', '')}' could reach world values "
                               f"beyond {MAX_WORLD:g} (its transforms multiply to more than "
                               "varteng.limits.MAX_WORLD)", path, getattr(a.node, "line", None))
    bad = np.flatnonzero(~((s <= MAX_WORLD) & (tau <= MAX_WORLD)))
    if bad.size:
        j = int(bad[0])
        raise VartengError(f"joint '{skeleton.joint_names[j]}' could reach world values beyond "
                           f"{MAX_WORLD:g} (its transforms multiply to more than varteng.limits.MAX_WORLD)",
                           path)
