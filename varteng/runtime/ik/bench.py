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
