"""Motion capture (issue 14): a CMU-size BVH — 3,000 frames at 120 fps on the 31-joint CMU
skeleton, the humanoid's walk in a T-pose capture made by :mod:`varteng.interop.synth` — loaded
(scene + keyframe action), retargeted onto the humanoid (with the default 5 mm reduction), and
reduced on its own skeleton at 1 cm (through the numba search, and through its numpy reference
side by side); with the key counts before and after."""

from __future__ import annotations

import tempfile
from pathlib import Path

from .harness import Section, measure

NAME = "capture"
TITLE = "Motion capture: BVH, retargeting, reduction"


def run(sec: Section) -> None:
    import varteng
    from varteng.interop import bvh, synth
    from varteng.interop.reduce import reduce_action
    from varteng.interop.retarget import retarget_report

    frames = 3000
    runs = sec.runs(7, 3)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cmu_walk.bvh"
        synth.write_cmu_walk(path, seconds=frames / 120.0, fps=120.0)
        scale = synth.CMU_UNIT

        def load():
            bvh.forget()  # every run parses the file
            sc = varteng.load_scene(path, scale=scale)
            return sc, varteng.load_action(path, sc, scale=scale)

        sec.add("capture.parse", f"parse a {frames}-frame 31-joint BVH to arrays", "ms",
                measure(lambda: bvh.parse_bvh(path), runs, warmup=1), 1e3)
        sec.add("capture.load", f"load a {frames}-frame 31-joint BVH (scene + keyframe action)", "ms",
                measure(load, runs, warmup=1), 1e3, target="<= 100")
        scene, act = load()
        hum = varteng.humanoid()
        res = retarget_report(scene, act, hum)
        r = res.reduction
        sec.add("capture.retarget", "retarget it onto the humanoid (fit + 5 mm reduction)", "s",
                measure(lambda: retarget_report(scene, act, hum), runs, warmup=1), 1.0, target="<= 2",
                note=f"keys {r.keys_before} -> {r.keys_after}, max error {r.max_error * 1e3:.2f} mm",
                keys_before=r.keys_before, keys_after=r.keys_after)
        red = reduce_action(scene, act, 0.01)
        sec.add("capture.reduce", "reduce it on its own skeleton at 1 cm", "s",
                measure(lambda: reduce_action(scene, act, 0.01), runs, warmup=1), 1.0, target="<= 1",
                note=f"keys {red.keys_before} -> {red.keys_after}, max error {red.max_error * 1e3:.2f} mm",
                keys_before=red.keys_before, keys_after=red.keys_after)
        # the same through the numpy error check (the JIT's tested reference), side by side
        ref = reduce_action(scene, act, 0.01, jit=False)
        same = "the same keys" if ref.action == red.action else "OTHER keys"
        sec.add("capture.reduce.numpy", "the same, numpy error check (the reference)", "s",
                measure(lambda: reduce_action(scene, act, 0.01, jit=False), sec.runs(3, 1), warmup=0), 1.0,
                note=f"{same}: keys {ref.keys_before} -> {ref.keys_after}, max error {ref.max_error * 1e3:.2f} mm",
                keys_before=ref.keys_before, keys_after=ref.keys_after)
