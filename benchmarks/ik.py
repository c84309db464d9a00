"""Inverse kinematics: CCD, DLS and the analytic two-bone solver moving the left arm (shoulder and
elbow) so the wrist reaches a point, from the rest pose, to 1e-4 m; single solves and a batch of
1,000 bodies with their own targets in one call, for the plain solvers (``natural=False``) and
the natural ones (the default: comfort weights, rest pose and body-part capsules in the null
space). Targets are wrist positions of random arm poses, so each is reachable.

Then the natural figures of each method over 50 targets per hand and foot (40 reachable, 10 out
of reach: :func:`varteng.runtime.ik.bench.reach_set`, made as ``tests/test_ik_natural.py`` makes
its own): success at the reachable ones, the share of limb DOFs ending inside their comfort
ranges, the largest foot (or hip) motion while a hand is solved, how many solves end with a limb
more than 1 cm into another part, and the mean time per solve."""

from __future__ import annotations

import numpy as np

from .harness import Section, measure

NAME = "ik"
TITLE = "Inverse kinematics (left arm, to 1e-4 m)"
ARM = ["L_armJoint", "L_forearmJoint"]
EFFECTOR = "L_handJoint"
METHODS = {"ccd": "CCD", "dls": "DLS", "two-bone": "two-bone"}
NATURAL_BATCH = 100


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
        for natural in (False, True):
            kind = "natural" if natural else "plain"
            key = f"ik.{m}" if not natural else f"ik.{m}.natural"
            try:
                _speed(sec, ik, sk, rest, tg, pb, tb, m, label, chain, natural, key, kind)
            except Exception as e:  # noqa: BLE001 - a failing solver is a row, not the end of the suite
                sec.failed(f"{key}.single", f"IK {label} ({kind})", "ms", e)
    from varteng.runtime.ik import bench as ikb

    for m, label in METHODS.items():
        try:
            f = ikb.natural_figures(sk, m)
        except Exception as e:  # noqa: BLE001
            sec.failed(f"ik.{m}.natural50", f"IK {label} natural, 50 targets a limb", "ms", e)
            continue
        note = (f"reached {f['reached']:.0%} of the reachable; comfort {f['comfort']:.1%} of limb DOFs; "
                f"feet/hips moved {f['foot_mm']:.3f} mm while a hand was solved; "
                f"{f['overlaps']} of {f['solves']} solves > 1 cm into another part")
        sec.add(f"ik.{m}.natural50", f"IK {label} natural: 4 limbs × 50 targets, per solve", "ms",
                value=f["ms"], note=note, reached=f["reached"], comfort=f["comfort"], foot_mm=f["foot_mm"],
                overlaps=f["overlaps"])


def _speed(sec: Section, ik, sk, rest, tg, pb, tb, m: str, label: str, chain, natural: bool, key: str,
           kind: str) -> None:
    k = {"i": 0, "reached": 0, "n": 0}

    def single():
        r = ik.solve(sk, rest, EFFECTOR, tg[k["i"] % len(tg)], method=m, chain=chain, tol=1e-4, natural=natural)
        k["i"] += 1
        k["n"] += 1
        k["reached"] += bool(np.all(r.reached))

    st = measure(single, sec.runs(30, 10) if not natural else sec.runs(10, 4), warmup=len(tg) if not natural else 2,
                 min_time=0.005)
    target = "<= 0.2" if m == "ccd" and not natural else None
    sec.add(f"{key}.single", f"IK {label} ({kind}), one arm (shoulder + elbow)", "ms", st, 1e3,
            target=target, reached=k["reached"] / max(k["n"], 1))
    res = {}
    nb = len(pb) if not natural else NATURAL_BATCH  # the natural batch settles (and restarts) per body

    def batch():
        res["r"] = ik.solve(sk, pb[:nb], EFFECTOR, tb[:nb], method=m, chain=chain, tol=1e-4, natural=natural)

    st = measure(batch, sec.runs(7, 3) if not natural else sec.runs(2, 1), warmup=1 if not natural else 0,
                 min_time=0.0)
    sec.add(f"{key}.batch{nb}", f"IK {label} ({kind}), {nb:,} bodies in one call", "ms", st, 1e3,
            reached=float(np.mean(res["r"].reached)))
