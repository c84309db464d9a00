"""Foot-contact preservation for retargeting (``retarget(..., plant_feet=True)``, issue 14).

A capture's feet stand still while they carry the body; on a body of other proportions, fitted
joint by joint within its limits, they slide. This module keeps them planted:

1. **Source stance**: the source's sole points (:class:`~varteng.runtime.contacts.Feet` of the
   source joints mapped onto the target's feet) are carried into the target's world (the
   retarget's rest alignment ``G`` and hip-height ``scale``) and run through
   :class:`~varteng.runtime.contacts.FootContacts` frame by frame (its hysteresis and
   thresholds; the floor is the capture's own, the 2nd percentile of its lowest sole heights).
2. **Slip**: on the target, per foot, the horizontal motion of the sole point in contact (the
   lower of heel and toe, followed as the same material point from frame to frame, so a foot
   rolling from heel to toe is not a slide), summed from the frame the source foot came down.
3. **Plant**: every stance frame, the leg moves that sole point back by its horizontal slip (its
   height stays the fitted one: lifting a body that a capture placed low would bend its knees);
   after the foot lifts the last correction fades out over ``ramp`` seconds. The leg's DOFs are
   those of the two joints above the foot that are not twists (the humanoid's thigh FLEX and
   ADDUCT, knee FLEX), solved for all frames at once by damped least squares (a forward-difference
   Jacobian: one forward kinematics per DOF), a few Gauss-Newton steps, within the DOF limits.

:func:`stance_slide` measures what the test and the report give: per foot the largest horizontal
slide of the contact point within one source stance, in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import VartengError
from ..runtime.contacts import Feet, FootContacts
from ..runtime.ik.footlock import leg_dofs

RAMP = 0.1  # seconds over which a correction fades out after the foot lifts
ITERATIONS = 4
DAMPING = 0.005  # metres: the least-squares damping
STEP = 1e-5  # normalised position: the finite difference of the Jacobian


@dataclass
class Planting:
    """What planting did: ``feet`` (the target's foot joints), ``stance`` (N, F) bool the source's
    contacts per frame, ``slide_before``/``slide_after`` (F,) metres: the largest horizontal slide
    of each target foot's contact point within one source stance, before and after."""

    feet: list[str]
    stance: np.ndarray
    slide_before: np.ndarray
    slide_after: np.ndarray


def source_stance(source_feet: Feet, world: np.ndarray, times: np.ndarray, G: np.ndarray,
                  scale: float) -> np.ndarray:
    """(N, F) bool: the source's feet on its floor, from its world matrices ``world`` (N, J, 4,
    4) (root applied) at ``times`` (N,) s, seen in the target's world (rotation ``G`` (3, 3),
    lengths times ``scale``)."""
    pts = source_feet.points_in(world) @ G.T * scale  # (N, F, 2, 3)
    low = pts[..., 1].min(axis=2)  # (N, F)
    floor = float(np.percentile(low.min(axis=1), 2.0))
    fc = FootContacts(source_feet.skeleton, 1, source_feet, floor=floor)
    N = times.size
    out = np.zeros((N, source_feet.count), dtype=bool)
    dts = np.diff(times, prepend=times[0])
    for i in range(N):
        fc.update(pts[i:i + 1], float(dts[i]), i)
        out[i] = fc.down[0]
    return out


def _intervals(col: np.ndarray) -> list[tuple[int, int]]:
    """[(first, last)] frames of the runs of True in ``col`` (N,)."""
    d = np.diff(np.concatenate([[0], col.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), (np.flatnonzero(d == -1) - 1).tolist(), strict=True))


def _contact(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(low (N, F): 0 heel / 1 toe, the lower; slip steps (N, F, 3): each frame's motion of the
    point that is lowest now, from the frame before (zero at frame 0))."""
    low = np.argmin(pts[..., 1], axis=2)
    sel = low[..., None, None].repeat(3, axis=3)
    moved = np.zeros(pts.shape[:2] + (3,))
    moved[1:] = np.take_along_axis(pts[1:] - pts[:-1], sel[1:], axis=2)[:, :, 0]
    return low, moved


def stance_slide(feet: Feet, world: np.ndarray, stance: np.ndarray) -> np.ndarray:
    """(F,) metres: per foot, the largest horizontal distance its contact point slides within one
    stance (``stance`` (N, F) bool), from world matrices ``world`` (N, J, 4, 4) (root applied)."""
    _, moved = _contact(feet.points_in(world))
    out = np.zeros(feet.count)
    for f in range(feet.count):
        for a, b in _intervals(stance[:, f]):
            s = np.cumsum(moved[a + 1:b + 1, f][:, [0, 2]], axis=0)
            if s.size:
                out[f] = max(out[f], float(np.linalg.norm(s, axis=1).max()))
    return out


def _corrections(pts: np.ndarray, stance: np.ndarray, times: np.ndarray,
                 ramp: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(low (N, F), correction (N, F, 3) world metres, weight (N, F) > 0 where a foot is moved)."""
    low, moved = _contact(pts)
    N, F = stance.shape
    corr = np.zeros((N, F, 3))
    active = np.zeros((N, F), dtype=bool)
    for f in range(F):
        for a, b in _intervals(stance[:, f]):
            slip = np.zeros((b - a + 1, 3))
            slip[1:, [0, 2]] = np.cumsum(moved[a + 1:b + 1, f][:, [0, 2]], axis=0)
            c = -slip
            corr[a:b + 1, f] = c
            active[a:b + 1, f] = True
            if ramp > 0:  # fade the last correction out after the lift
                k = b + 1
                while k < N and times[k] - times[b] < ramp and not stance[k, f]:
                    w = 1.0 - (times[k] - times[b]) / ramp
                    corr[k, f] = c[-1] * w
                    active[k, f] = True
                    k += 1
    return low, corr, active


def plant(sk, pose: np.ndarray, root: np.ndarray, stance: np.ndarray, times: np.ndarray,
          feet: Feet | None = None, ramp: float = RAMP,
          iterations: int = ITERATIONS) -> tuple[np.ndarray, Planting]:
    """Planted copy of ``pose`` (N, n_dofs) on skeleton ``sk`` with root transforms ``root`` (N, 4,
    4) at ``times`` (N,) s: during ``stance`` (N, F) each foot of ``feet`` (default
    ``Feet(sk)``) keeps its contact point where it came down (see the module doc)."""
    feet = feet if feet is not None else Feet(sk)
    if stance.shape != (pose.shape[0], feet.count):
        raise VartengError(f"stance has shape {stance.shape}, expected {(pose.shape[0], feet.count)}")
    W = root[:, None] @ sk.forward(pose)
    pts = feet.points_in(W)
    before = stance_slide(feet, W, stance)
    low, corr, active = _corrections(pts, stance, times, ramp)
    dofs = leg_dofs(sk, feet.joints)
    rows = np.flatnonzero(active.any(axis=1))
    p = np.array(pose, dtype=np.float64)
    if rows.size:
        local = feet.points[np.arange(feet.count)[None, :], low[rows]]  # (M, F, 3) effector in foot coords
        target = np.take_along_axis(pts[rows], low[rows][..., None, None].repeat(3, axis=3), axis=2)[:, :, 0]
        target = target + corr[rows]
        mask = active[rows]
        p[rows] = _solve(sk, feet, dofs, p[rows], root[rows], local, target, mask, iterations)
    after = stance_slide(feet, root[:, None] @ sk.forward(p), stance)
    return p, Planting(list(feet.names), stance, before, after)


def _effectors(sk, feet: Feet, p: np.ndarray, root: np.ndarray, local: np.ndarray) -> np.ndarray:
    W = root[:, None] @ sk.forward(p)[:, feet.joints]  # (M, F, 4, 4)
    return np.matmul(W[..., :3, :3], local[..., None])[..., 0] + W[..., :3, 3]


def _solve(sk, feet: Feet, dofs: list[list[int]], p: np.ndarray, root: np.ndarray, local: np.ndarray,
           target: np.ndarray, mask: np.ndarray, iterations: int) -> np.ndarray:
    """Damped least squares on each foot's leg DOFs ``dofs`` for poses ``p`` (M, D): the effector
    points ``local`` (M, F, 3) of the feet to ``target`` (M, F, 3) where ``mask`` (M, F). A step
    that does not bring a foot nearer (a straight knee at its limit) is halved, up to twice, and
    otherwise not taken."""
    M, F = mask.shape
    n = max(len(c) for c in dofs)
    lam2 = DAMPING ** 2
    p = p.copy()
    now = _effectors(sk, feet, p, root, local)
    err = np.linalg.norm((target - now) * mask[..., None], axis=-1)  # (M, F)
    for _ in range(iterations):
        if err.max() < 1e-6:
            break
        e = (target - now) * mask[..., None]
        J = np.zeros((M, F, 3, n))
        for k in range(n):
            q = p.copy()
            q[:, [c[k] for c in dofs if k < len(c)]] += STEP
            moved = _effectors(sk, feet, q, root, local)
            for f, c in enumerate(dofs):
                if k < len(c):
                    J[:, f, :, k] = (moved[:, f] - now[:, f]) / STEP
        A = J @ np.swapaxes(J, 2, 3) + lam2 * np.eye(3)
        dq = np.einsum("mfkn,mfk->mfn", J, np.linalg.solve(A, e[..., None])[..., 0])
        todo = err > 1e-6
        for step in (1.0, 0.5, 0.25):
            q = p.copy()
            for f, c in enumerate(dofs):
                q[:, c] += np.where(todo[:, f, None], step * dq[:, f, :len(c)], 0.0)
            q = sk.clamp(np.clip(q, 0.0, 1.0))
            got = _effectors(sk, feet, q, root, local)
            new_err = np.linalg.norm((target - got) * mask[..., None], axis=-1)
            better = todo & (new_err < err)
            for f, c in enumerate(dofs):
                rows = better[:, f]
                p[np.ix_(rows, c)] = q[np.ix_(rows, c)]
                now[rows, f] = got[rows, f]
                err[rows, f] = new_err[rows, f]
            todo &= ~better
            if not todo.any():
                break
    return p
