"""Forward kinematics alone: ``Skeleton.forward`` for 1 to 10,000 humanoids in one call."""

from __future__ import annotations

import numpy as np

from .harness import Section, measure

NAME = "fk"
TITLE = "Forward kinematics"


def run(sec: Section) -> None:
    import varteng
    from varteng.scene import fk

    sk = varteng.humanoid().skeleton
    rng = np.random.default_rng(0)
    runs = sec.runs(60, 10)
    jit = "JIT" if fk.jit_enabled() else "numpy"
    threads = fk.threads()
    for n in (1, 100, 1_000, 10_000):
        pose = rng.random((n, sk.n_dofs)).astype(np.float32)
        out = np.empty((n, sk.n_joints, 4, 4), np.float32)
        st = measure(lambda p=pose, o=out: sk.forward(p, o), runs)
        sec.add(f"fk.{n}", f"FK alone, {n:,} humanoid{'s' if n > 1 else ''} (float32, {jit})", "ms", st, 1e3,
                target="<= 5" if n == 10_000 else None, threads=threads if n >= fk.PARALLEL_MIN else 1)
    pose = rng.random((10_000, sk.n_dofs))
    out64 = np.empty((10_000, sk.n_joints, 4, 4))
    sec.add("fk.10000.float64", f"FK alone, 10,000 humanoids (float64, {jit})", "ms",
            measure(lambda: sk.forward(pose, out64), runs), 1e3)
    p32 = pose.astype(np.float32)
    out = np.empty((10_000, sk.n_joints, 4, 4), np.float32)
    if fk.jit_enabled() and threads > 1:
        try:
            fk.set_threads(1)
            sec.add("fk.10000.one_core", "FK alone, 10,000 humanoids (float32, JIT, one core)", "ms",
                    measure(lambda: sk.forward(p32, out), runs), 1e3)
        finally:
            fk.set_threads(threads)
    sec.add("fk.10000.numpy", "FK alone, 10,000 humanoids (float32, numpy path)", "ms",
            measure(lambda: fk.forward_numpy(sk, p32, out), sec.runs(10, 4), warmup=1), 1e3,
            note="VARTENG_NO_JIT=1 gives this path")
