"""A labelled dataset from a spec, in a few lines: the humanoid walking, waving and standing in
random crowds, seen from random cameras, rendered headless (EGL) with RGB, depth, part masks and
keypoints (examples/dataset.toml says what; the README's "Datasets" section gives the format).

    python examples/dataset.py --frames 8 --out out/ds

Then it reads the labels back: the 2D keypoints and the camera of the first frame, with numpy.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import varteng.dataset as ds

HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--out", default="out/ds")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args(argv)

    spec = ds.load_spec(HERE / "dataset.toml")  # every key checked before anything renders
    # resume: running it again continues (or finds complete) the same dataset
    out = ds.render(spec, args.out, frames=args.frames, seed=args.seed, workers=args.workers, resume=True)
    sheet = ds.preview(out, Path(out) / "sheet.png", count=min(args.frames, 8))

    first = json.loads((out / "shard-00000" / "labels.jsonl").read_text().splitlines()[0])
    K = np.array(first["K"])
    kp = np.array(first["keypoints_2d"])  # bodies x joints x [u, v, visibility]
    head = first["joints"].index("headJoint")
    print(f"wrote {args.frames} frames to {out} and {sheet}")
    print(f"frame {first['frame']}: {len(kp)} bodies, fx = {K[0, 0]:.1f} px, "
          f"head of body 0 at ({kp[0, head, 0]:.1f}, {kp[0, head, 1]:.1f}) px, "
          f"{int((kp[..., 2] == 2).sum())} of {kp[..., 2].size} keypoints visible")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
