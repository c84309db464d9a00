"""Inverse kinematics: CCD, DLS and the analytic two-bone solver moving the left arm (shoulder and
elbow) so the wrist reaches a point, from the rest pose, to 1e-4 m; single solves and a batch of
1,000 bodies with their own targets in one call. Targets are wrist positions of random arm
poses, so each is reachable."""

from __future__ import annotations

import numpy as np

from .harness import Section, measure

NAME = "ik"
TITLE = "Inverse kinematics (left arm, to 1e-4 m)"
ARM = ["L_armJoint", "L_forearmJoint"]
EFFECTOR = "L_handJoint"
METHODS = {"ccd": "CCD", "dls": "DLS", "two-bone": "two-bone"}


def targets(sk, ik, n: int, seed: int = 0) -> np.ndarray:
    """(n, 3) wrist positions of random shoulder/elbow poses around the middle of their ranges."""
    rng = np.random.default_rng(seed)
    pose = np.tile(sk.rest_pose(), (n, 1))
    for j in ARM:
        for d in sk.joint_dofs[sk.joint_index(j)]:
            if d >= 0:
                pose[:, d] = rng.uniform(0.3, 0.7, n)
    W = sk.forward(pose)[:, sk.joint_index(EFFECTOR)]
    x = np.append(ik.effector_point(sk, EFFECTOR), 1.0)
    return (W @ x)[:, :3]


def run(sec: Section) -> None:
    try:
        from varteng.runtime import ik
    except ImportError as e:
        for m, label in METHODS.items():
            sec.missing(f"ik.{m}.single", f"IK {label}, one arm", "ms", f"IK not available ({e})",
                        target="<= 0.2" if m == "ccd" else None)
        return
    import varteng

    sk = varteng.humanoid().skeleton
    rest = sk.rest_pose()
    tg = targets(sk, ik, 16)
    B = 1_000
    tb = targets(sk, ik, B, seed=1)
    pb = np.tile(rest, (B, 1))
    for m, label in METHODS.items():
        chain = None if m == "two-bone" else ARM
        try:
            k = {"i": 0, "reached": 0, "n": 0}

            def single(m=m, chain=chain, k=k):
                r = ik.solve(sk, rest, EFFECTOR, tg[k["i"] % len(tg)], method=m, chain=chain, tol=1e-4)
                k["i"] += 1
                k["n"] += 1
                k["reached"] += bool(np.all(r.reached))

            st = measure(single, sec.runs(30, 10), warmup=len(tg), min_time=0.005)
            sec.add(f"ik.{m}.single", f"IK {label}, one arm (shoulder + elbow)", "ms", st, 1e3,
                    target="<= 0.2" if m == "ccd" else None, reached=k["reached"] / max(k["n"], 1))
            res = {}

            def batch(m=m, chain=chain, res=res):
                res["r"] = ik.solve(sk, pb, EFFECTOR, tb, method=m, chain=chain, tol=1e-4)

            st = measure(batch, sec.runs(7, 3), warmup=1, min_time=0.0)
            sec.add(f"ik.{m}.batch1000", f"IK {label}, 1,000 bodies in one call", "ms", st, 1e3,
                    reached=float(np.mean(res["r"].reached)))
        except Exception as e:  # noqa: BLE001 - a failing solver is a row, not the end of the suite
            sec.failed(f"ik.{m}.single", f"IK {label}", "ms", e)
