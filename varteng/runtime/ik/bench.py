"""What the IK benchmarks time, as plain functions: reachable arm targets, one solve, a batch, and
a side-by-side of the methods on the same targets (iterations and milliseconds).

    >>> from varteng.runtime.ik import bench
    >>> bench.compare(n=50, batch=1000)        # doctest: +SKIP
"""

from __future__ import annotations

import time

import numpy as np

from .chain import effector_point
from .solve import METHODS, solve

ARM = ("L_armJoint", "L_forearmJoint")
EFFECTOR = "L_handJoint"


def arm_targets(sk, n: int, seed: int = 0, lo: float = 0.0, hi: float = 1.0) -> np.ndarray:
    """(n, 3) wrist positions (metres) of random left-arm poses (shoulder and elbow DOFs uniform in
    [lo, hi] of their ranges, the rest of the body at rest): reachable targets."""
    rng = np.random.default_rng(seed)
    pose = np.tile(sk.rest_pose(), (n, 1))
    for j in ARM:
        for d in sk.joint_dofs[sk.joint_index(j)]:
            if d >= 0:
                pose[:, d] = rng.uniform(lo, hi, n)
    pose = sk.clamp(pose)
    W = sk.forward(pose)[:, sk.joint_index(EFFECTOR)]
    return (W @ np.append(effector_point(sk, EFFECTOR), 1.0))[:, :3]


def solve_one(sk, target, method: str = "ccd", pose=None, tol: float = 1e-4):
    """One arm solve from ``pose`` (default rest): what "CCD on the arm chain" means."""
    chain = None if method == "two-bone" else list(ARM)
    return solve(sk, sk.rest_pose() if pose is None else pose, EFFECTOR, target, method, chain, tol)


def solve_batch(sk, targets: np.ndarray, method: str = "ccd", tol: float = 1e-4):
    """All of ``targets`` ((B, 3)) in one call, every body from the rest pose."""
    chain = None if method == "two-bone" else list(ARM)
    P = np.tile(sk.rest_pose(), (len(targets), 1))
    return solve(sk, P, EFFECTOR, targets, method, chain, tol)


def compare(sk=None, n: int = 100, batch: int = 1000, seed: int = 0, lo: float = 0.0, hi: float = 1.0) -> dict:
    """Per method on the same targets: reached fraction, iterations (mean, median, max) and
    milliseconds per single solve (mean, median), and the milliseconds of one batched call of
    ``batch`` bodies (0: skipped)."""
    if sk is None:
        from ...scene import humanoid

        sk = humanoid().skeleton
    tg = arm_targets(sk, n, seed, lo, hi)
    out = {}
    for m in METHODS:
        its, ms, ok = [], [], 0
        for t in tg:
            t0 = time.perf_counter()
            r = solve_one(sk, t, m)
            ms.append((time.perf_counter() - t0) * 1e3)
            its.append(r.iterations)
            ok += r.reached
        row = {"reached": ok / n, "iter_mean": float(np.mean(its)), "iter_median": float(np.median(its)),
               "iter_max": int(np.max(its)), "ms_mean": float(np.mean(ms)), "ms_median": float(np.median(ms))}
        if batch:
            tb = arm_targets(sk, batch, seed + 1, lo, hi)
            t0 = time.perf_counter()
            rb = solve_batch(sk, tb, m)
            row["batch_ms"] = (time.perf_counter() - t0) * 1e3
            row["batch_reached"] = float(np.mean(rb.reached))
            row["batch_iter_mean"] = float(np.mean(rb.iterations))
        out[m] = row
    return out


# -- natural poses: the figures of tests/test_ik_natural.py, on a set made the same way --------------
EFFECTORS = ("L_handJoint", "R_handJoint", "L_footJoint", "R_footJoint")


def _limb(sk, effector: str):
    from .capsules import for_chain
    from .chain import default_chain, get_chain, local_point

    j = sk.joint_index(effector)
    ch = get_chain(sk, ((j, local_point(sk, j, None)),), tuple(default_chain(sk, j)))
    return ch, for_chain(ch)


def _point(sk, pose: np.ndarray, joint: str) -> np.ndarray:
    j = sk.joint_index(joint)
    local = np.linalg.solve(sk.rest_world()[j], np.append(effector_point(sk, joint), 1.0))
    return (sk.forward(pose)[..., j, :, :] @ local)[..., :3]


def reach_set(sk, effector: str, n_reach: int = 40, n_far: int = 10, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(targets (n_reach + n_far, 3), reachable (…,) bool): the effector's point in random limb poses
    inside the comfort ranges whose capsules overlap no other part (:mod:`.capsules`), then points
    1.2–1.8 limb lengths from the limb's root along directions away from the body."""
    from .capsules import JOINED
    from .chain import limb_root

    ch, caps = _limb(sk, effector)
    rng = np.random.default_rng(seed)
    rest = sk.rest_pose()
    dofs = [int(d) for d in ch.movable]
    out: list[np.ndarray] = []
    while len(out) < n_reach:
        p = rest.copy()
        for d in dofs:
            p[d] = (rng.uniform(sk.comfort_lo[d], sk.comfort_hi[d]) - sk.lo[d]) / (sk.hi[d] - sk.lo[d])
        p = sk.clamp(p)
        if caps.depth(p[None, ch.movable])[0][0] <= min(JOINED, 0.0):
            out.append(_point(sk, p, effector))
    root = limb_root(sk, sk.joint_index(effector))
    base = sk.forward(rest)[root] @ np.append(sk.centre[sk.joint_dofs[root, 0]], 1.0)
    length = float(np.linalg.norm(_point(sk, rest, effector) - base[:3]))
    side = float(np.sign(base[0]))
    while len(out) < n_reach + n_far:
        v = rng.normal(size=3)
        v /= np.linalg.norm(v)
        if "hand" in effector.lower():
            ok = side * v[0] + v[2] >= 0.5
        else:
            ok = abs(v[2]) - v[1] >= 0.5 and abs(v[0]) <= 0.15
        if ok:
            out.append(base[:3] + v * length * rng.uniform(1.2, 1.8))
    return np.array(out), np.r_[np.ones(n_reach, bool), np.zeros(n_far, bool)]


def natural_figures(sk=None, method: str = "dls", n_reach: int = 40, n_far: int = 10, **options) -> dict:
    """Per method over :func:`reach_set` of each hand and foot, solved from rest with the
    defaults (``options`` go to :func:`solve`): ``reached`` (share of the reachable targets within
    1e-4 m), ``comfort`` (share of the limb DOFs inside their comfort range at the end),
    ``foot_mm`` (largest motion of either foot or the hips while a hand is solved, mm),
    ``overlaps`` (solves ending with a limb more than 1 cm into another part) and ``ms`` (mean
    milliseconds per solve)."""
    from .capsules import JOINED

    if sk is None:
        from ...scene import humanoid

        sk = humanoid().skeleton
    rest = sk.rest_pose()
    hip = sk.joint_index(sk.joint_names[0])
    still = np.r_[_point(sk, rest, "L_footJoint"), _point(sk, rest, "R_footJoint"), sk.forward(rest)[hip, :3, 3]]
    ok = n = inside = dofs_n = over = 0
    foot = 0.0
    ms = []
    for e_i, eff in enumerate(EFFECTORS):
        T, reachable = reach_set(sk, eff, n_reach, n_far, seed=e_i)
        ch, caps = _limb(sk, eff)
        for t, reach in zip(T, reachable, strict=True):
            t0 = time.perf_counter()
            r = solve(sk, rest, eff, t, method, **options)
            ms.append((time.perf_counter() - t0) * 1e3)
            if reach:
                n += 1
                ok += bool(r.error <= 1e-4)
            ang = sk.angles(r.pose)[ch.movable]
            inside += int(np.count_nonzero((ang >= sk.comfort_lo[ch.movable] - 1e-9)
                                           & (ang <= sk.comfort_hi[ch.movable] + 1e-9)))
            dofs_n += len(ang)
            over += bool(caps.at(rest).depth(r.pose[None, ch.movable])[0][0] > JOINED)
            if "hand" in eff.lower():
                now = np.r_[_point(sk, r.pose, "L_footJoint"), _point(sk, r.pose, "R_footJoint"),
                            sk.forward(r.pose)[hip, :3, 3]]
                foot = max(foot, float(np.abs(now - still).max()) * 1e3)
    return {"reached": ok / max(n, 1), "comfort": inside / max(dofs_n, 1), "foot_mm": foot, "overlaps": over,
            "solves": len(ms), "ms": float(np.mean(ms))}
