"""The entry points: :func:`solve` (one effector) and :func:`solve_many` (several, with weights),
for one body (pose (n_dofs,)) or a batch (pose (B, n_dofs), targets (3,) or (B, 3))."""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import VartengError
from . import twobone
from .backends import ARRAY, SCALAR
from .capsules import JOINED, for_chain
from .ccd import CCD, jit_applies, objective, solve_jit
from .chain import as_points, as_pose, chain_ids, get_chain, joint_id, local_point, skeleton_cache
from .dls import DLS
from .loop import Body, IKResult, halton, multistart, run
from .natural import Posture, settle

METHODS = ("ccd", "dls", "two-bone")


@dataclass
class Goal:
    """One effector's goal: ``joint`` (name or index), ``target`` world point(s) (3,) or (B, 3),
    ``weight`` (> 0, relative), ``point`` the effector point in rest coordinates (None: the pivot
    of the joint's first DOF, :func:`effector_point`), ``orientation`` a world rotation (3, 3) or
    (B, 3, 3) for the joint's frame (DLS only) or None."""

    joint: str | int
    target: Any
    weight: float = 1.0
    point: Any = None
    orientation: Any = None


def _skeleton(sk):
    s = getattr(sk, "skeleton", None)  # a Scene gives its compiled skeleton
    return s if s is not None and not hasattr(sk, "forward") else sk


def _goals(goals) -> list[Goal]:
    if isinstance(goals, Mapping):
        goals = list(goals.items())
    out = []
    for g in goals:
        if isinstance(g, Goal):
            out.append(g)
        elif isinstance(g, Mapping):
            unknown = set(g) - {"joint", "target", "weight", "point", "orientation"}
            if unknown or "joint" not in g or "target" not in g:
                raise VartengError(f"an IK goal needs 'joint' and 'target' (and may have 'weight', 'point', "
                                   f"'orientation'), not {sorted(g)}")
            out.append(Goal(**g))
        elif isinstance(g, (tuple, list)) and len(g) in (2, 3):
            out.append(Goal(*g))
        else:
            raise VartengError(f"an IK goal is (joint, target), (joint, target, weight) or a dict, not {g!r}")
    if not out:
        raise VartengError("no IK goal given")
    return out


def _local(sk, j: int, point):
    if point is not None:
        return local_point(sk, j, point)
    pts = skeleton_cache(sk).setdefault("points", {})
    if j not in pts:
        pts[j] = local_point(sk, j, None)
    return pts[j]


def _score(body: Body):
    E = body.fk()[2]
    errs = body.errors(E)
    err = errs[0]
    for e in errs[1:]:
        err = body.bk.maximum(err, e)
    return err, errs, None, objective(body, E)


def _check_settings(method: str, tol: float, max_iter: int) -> tuple[float, int]:
    if method not in METHODS:
        raise VartengError(f"unknown IK method '{method}' (use one of {', '.join(METHODS)})")
    tol = float(tol)
    if not (tol > 0 and math.isfinite(tol)):
        raise VartengError(f"IK tolerance must be a positive number of metres, not {tol}")
    if int(max_iter) != max_iter or max_iter < 0:
        raise VartengError(f"max_iter must be a whole number >= 0, not {max_iter}")
    return tol, int(max_iter)


def _goal_weights(sk, joints: list[int], gl: list[Goal]) -> list[float]:
    weights = []
    for j, g in zip(joints, gl, strict=True):
        w = float(g.weight)
        if not (w > 0 and math.isfinite(w)):
            raise VartengError(f"IK goal weight must be > 0, not {g.weight} (joint '{sk.joint_names[j]}')")
        weights.append(w)
    return weights


def _stiffness(sk, stiffness: Mapping) -> dict[int, float]:
    out = {joint_id(sk, k): float(v) for k, v in stiffness.items()}
    bad = [v for v in out.values() if not 0.0 <= v <= 1.0]
    if bad:
        raise VartengError(f"stiffness must be in [0, 1], not {bad[0]}")
    return out


def _pole(pole) -> np.ndarray:
    v = np.asarray(pole, dtype=np.float64)
    if v.shape != (3,) or not np.isfinite(v).all() or not np.linalg.norm(v) > 0:
        raise VartengError(f"the pole must be a world direction x, y, z (not zero), not {pole!r}")
    return v


def _settled(body: Body, p, posture: Posture, tol: float, restarts: int = 0):
    """``p`` settled into the posture's comfort (:func:`.natural.settle`); (p, errors, rot).

    A body still passing through another part after settling (a local minimum: the limb would
    have to pass through it to get out) is solved again from up to ``restarts`` other starts
    (the Halton points of :func:`.loop.multistart`), each settled; a pose that reaches as well
    wins over one that does not, then a clear one, then the least posture cost. A batch does
    this per body, with the same numbers as one body alone."""
    batched = body.bk.batched
    b = body.take(np.ones(len(p[0]), dtype=bool)) if batched else body
    b.p = list(p)
    b.fkc = None
    d = DLS(b, None, tol=tol, posture=posture)
    settle(d, b, posture, tol)
    score = d.score(b)
    caps = posture.capsules
    if caps is not None and restarts > 0 and not (posture.gain < 1.0).any():  # stiff joints stay put
        pa = d.p_array(b)
        clash = caps.depth(pa)[0] > JOINED
        if not batched and clash[0]:
            b.p, score = _unclash(body, b.p, score, posture, tol, restarts)
        elif batched and clash.any():
            errs = [np.array(e, dtype=np.float64) for e in score[1]]
            for i in np.flatnonzero(clash):
                m = np.arange(len(clash)) == i
                one = body.take(m)
                pi = [v[m] for v in b.p]
                pos = copy.copy(posture)
                pos.capsules = caps.at(caps.start[i] if len(caps.start) > 1 else caps.start[0])
                pi, sc = _unclash(one, pi, (score[0][m], [e[m] for e in errs], None, None), pos, tol, restarts)
                for k in range(len(b.p)):
                    b.p[k][i] = pi[k][0]
                for k, e in enumerate(errs):
                    e[i] = sc[1][k][0]
            score = (None, errs, score[2], None)
    _, errs, rot, _ = score
    return b.p, errs, rot


REACH_ITER = 60  # DLS iterations a collision restart may take to reach the target again


def _unclash(one: Body, p, score, posture: Posture, tol: float, restarts: int):
    """The restarts of :func:`_settled` for one body (scalar, or a batch of one); (p, score)."""
    ch, bk = one.chain, one.bk
    caps = posture.capsules
    assert caps is not None

    def key(b: Body, d: DLS, err) -> tuple:
        pa = d.p_array(b)
        P = b.fk()[1]
        h = float(posture.cost(pa, posture.lo + pa * posture.span, P)[0])
        return bool(np.max(err) > tol), bool(caps.depth(pa)[0][0] > JOINED), h

    b0 = copy.copy(one)
    b0.p, b0.fkc = list(p), None
    d0 = DLS(b0, None, tol=tol, posture=posture)
    best = (key(b0, d0, score[0]), list(p), score)
    for r in range(1, restarts + 1):
        if not best[0][1]:
            break
        b2 = copy.copy(one)
        seed = halton(r, ch.n)
        b2.p = [np.full(1, v) for v in seed] if bk.batched else seed
        ch.reclamp(b2.p, bk, one.pose_cols)
        b2.fkc = None
        d2 = DLS(b2, None, tol=tol, posture=posture)
        a2 = run(b2, d2.step, d2.score, tol, REACH_ITER)
        b2.p, b2.fkc = list(a2.p), None
        settle(d2, b2, posture, tol)
        sc2 = d2.score(b2)
        k2 = key(b2, d2, sc2[0])
        k2 = (bool(np.max(sc2[0]) > max(tol, float(np.max(score[0])))), *k2[1:])
        if k2 < best[0]:
            best = (k2, list(b2.p), sc2)
    return best[1], best[2]


def _ccd(body: Body, stiffness, accelerate: bool, posture: Posture, tol: float, max_iter: int,
         restarts: int, cap):
    ch = body.chain
    c = CCD(body, stiffness, accelerate, posture.natural)
    posture.gain = np.asarray(c.gain, dtype=np.float64)
    if jit_applies(ch):
        p, errs, its = solve_jit(body, c.gain, tol, max_iter, restarts, cap, accelerate, c.soft)
    else:
        a = multistart(body, lambda b: (c.step, _score), tol, max_iter, restarts, cap)
        p, errs, its = a.p, a.errors, a.iterations
    if posture.active:  # comfort, rest, contacts and the pole in the null space, as DLS does
        p, errs, _ = _settled(body, p, posture, tol, restarts)
    return p, errs, its


def _dls(body: Body, orient, rot_weight: float, rot_tol: float, posture: Posture, tol: float,
         max_iter: int, restarts: int, cap):

    def make(b):
        d = DLS(b, orient, rot_weight, rot_tol, tol, posture)
        return d.step, d.score

    a = multistart(body, make, tol, max_iter, restarts, cap)
    p, errs, rot = a.p, a.errors, a.extra
    if posture.active and not any(o is not None for o in orient):
        p, errs, rot = _settled(body, p, posture, tol, restarts)
    return p, errs, rot, a.iterations


def solve_many(sk, pose, goals: Iterable | Mapping, method: str = "ccd", chain=None, tol: float = 1e-4,
               max_iter: int = 100, *, stiffness: Mapping | None = None, pole=None, rot_weight: float = 0.1,
               rot_tol: float = 1e-3, accelerate: bool = True, restarts: int = 8,
               cap: int | None = None, extent: str = "limb", natural: bool = True) -> IKResult:
    """Solve IK for several effectors at once.

    ``goals``: :class:`Goal` objects, ``(joint, target)`` or ``(joint, target, weight)`` tuples,
    dicts with those keys (plus ``point``, ``orientation``), or a mapping ``{joint: target}``.
    With weights the solvers minimise ``Σ weight_k · |effector_k − target_k|²``; ``error`` is the
    largest distance and ``errors`` each one (metres). ``chain``: joints that may move (names or
    indices; default: each effector's limb, from its parent up to the limb's root — the shoulder
    for a hand, the thigh for a foot — so the rest of the body holds still; ``extent="spine"``
    takes the spine above it too, ``"root"`` every joint up to the root). ``natural`` (CCD, DLS;
    default True): prefer comfortable poses near the rest pose (:mod:`.natural`: comfort-weighted
    steps, and for DLS the rest pose and comfort ranges in the null space, settled after reaching;
    False gives the plain solvers). ``pole``: a world direction the middle joint of the first
    effector's limb (elbow, knee) turns toward (two-bone: analytic; CCD, DLS: in the null space,
    (3,) only). ``method``:
    ``"ccd"`` or ``"dls"`` (``"two-bone"`` takes one effector). ``stiffness`` {joint: s in [0, 1]}
    (CCD): turns of that joint are scaled by ``1 - s``. ``tol`` metres, ``max_iter`` iterations
    (CCD: sweeps from effector to base; DLS: Jacobian steps). ``rot_weight`` (metres per radian)
    and ``rot_tol`` (radians) apply to orientation goals (DLS). ``restarts``: how many other start
    poses a solve stuck above ``tol`` may try (CCD, DLS and two-bone's finishing DLS; 0 keeps the
    answer near the start pose, as a per-tick constraint wants), ``cap``: iterations per attempt
    (default: all of ``max_iter``, which bounds all attempts together). ``accelerate`` (CCD): the
    pattern move (see :mod:`.ccd`).

    ``sk`` is a :class:`~varteng.Skeleton` (or a Scene); ``pose`` (n_dofs,) or (B, n_dofs)
    normalised positions (None: the rest pose). Returns an :class:`IKResult`; an unreachable
    target gives the closest pose found, never an exception.
    """
    sk = _skeleton(sk)
    tol, max_iter = _check_settings(method, tol, max_iter)
    gl = _goals(goals)
    P0 = as_pose(sk, pose)
    batched = P0.ndim == 2
    B = P0.shape[0] if batched else None
    joints = [joint_id(sk, g.joint) for g in gl]
    if len(set(joints)) != len(joints):
        raise VartengError("two IK goals for the same joint; give one goal a different joint or point")
    weights = _goal_weights(sk, joints, gl)
    if method == "two-bone" and len(gl) != 1:
        raise VartengError("the two-bone solver takes one effector; use 'ccd' or 'dls' for several")
    orient = [g.orientation for g in gl]
    if any(o is not None for o in orient) and method != "dls":
        raise VartengError("orientation goals need method='dls'")
    effectors = tuple((j, _local(sk, j, g.point)) for j, g in zip(joints, gl, strict=True))
    ids = chain_ids(sk, chain, joints, up_to=2 if method == "two-bone" else None, extent=extent)
    ch = get_chain(sk, effectors, ids)
    if pole is not None and method != "two-bone":
        pole = _pole(pole)
    if stiffness:
        stiffness = _stiffness(sk, stiffness)
    tgts = [as_points(g.target, B, f"the IK target of '{sk.joint_names[j]}'")
            for j, g in zip(joints, gl, strict=True)]
    bk: Any
    cols: Any
    T: Any
    if batched:
        bk = ARRAY
        cols = [np.ascontiguousarray(P0[:, d]) for d in range(sk.n_dofs)]
        T = [(t[:, 0].copy(), t[:, 1].copy(), t[:, 2].copy()) for t in tgts]
    else:
        bk = SCALAR
        cols = P0.tolist()
        T = [(float(t[0]), float(t[1]), float(t[2])) for t in tgts]
    if batched and B == 0:
        return IKResult(P0.copy(), np.zeros(0), np.zeros((0, len(gl))), np.zeros(0, dtype=np.int64),
                        np.zeros(0, dtype=bool), method)
    body = Body(ch, bk, cols, T, weights)
    rot = None
    posture = Posture(ch, pole if method != "two-bone" else None, natural,
                      for_chain(ch).at(P0) if natural else None)
    if method == "ccd":
        p, errs, its = _ccd(body, stiffness, accelerate, posture, tol, max_iter, restarts, cap)
    elif method == "dls":
        p, errs, rot, its = _dls(body, orient, rot_weight, rot_tol, posture, tol, max_iter, restarts, cap)
    else:
        p, errs, its = twobone.solve(body, pole, tol, max_iter, restarts)
        if natural and pole is None:  # clear of the body, as comfortable as the limb allows
            p, errs, _ = _settled(body, p, posture, tol, restarts)
    out = P0.copy()
    if batched:
        out[:, ch.movable] = np.stack(p, axis=1)
        errors = np.stack([np.asarray(e, dtype=np.float64) for e in errs], axis=1)
        error = errors.max(axis=1)
        reached = error <= tol
        if rot is not None:
            reached &= rot <= rot_tol
        return IKResult(out, error, errors, np.asarray(its, dtype=np.int64), reached, method, rot)
    out[ch.movable] = p
    errors = np.asarray(errs, dtype=np.float64)
    error = float(errors.max())
    reached = bool(error <= tol and (rot is None or rot <= rot_tol))
    return IKResult(out, error, errors, int(its), reached, method, None if rot is None else float(rot))


def solve(sk, pose, effector: str | int, target, method: str = "ccd", chain=None, tol: float = 1e-4,
          max_iter: int = 100, *, point=None, orientation=None, stiffness: Mapping | None = None, pole=None,
          rot_weight: float = 0.1, rot_tol: float = 1e-3, accelerate: bool = True, restarts: int = 8,
          cap: int | None = None, extent: str = "limb", natural: bool = True) -> IKResult:
    """Move the joints of ``chain`` so that ``effector``'s point reaches ``target``.

    ``sk``: a :class:`~varteng.Skeleton` (or Scene). ``pose``: (n_dofs,) normalised start pose
    or (B, n_dofs) for a batch (None: rest). ``effector``: joint name or index; ``point``: its
    point in rest coordinates (default :func:`effector_point`: the pivot of its first DOF).
    ``target``: world point (3,) metres, or (B, 3). ``method``: ``"ccd"`` (cyclic coordinate
    descent), ``"dls"`` (damped least squares; takes ``orientation``, a world (3, 3) rotation
    for the effector joint's frame) or ``"two-bone"`` (analytic limb; ``pole``: world direction
    the middle joint bends toward). ``chain``: joints that may move (default: from the
    effector's parent to the root; for two-bone the two joints above the effector).

    Returns an :class:`IKResult`: ``pose``, ``error`` (true distance after solving, metres),
    ``iterations``, ``reached`` (``error <= tol``). An unreachable target gives the closest pose
    the solver finds, not an exception. See :func:`solve_many` for the other options.
    """
    goal = Goal(effector, target, 1.0, point, orientation)
    return solve_many(sk, pose, [goal], method, chain, tol, max_iter, stiffness=stiffness, pole=pole,
                      rot_weight=rot_weight, rot_tol=rot_tol, accelerate=accelerate, restarts=restarts,
                      cap=cap, extent=extent, natural=natural)
