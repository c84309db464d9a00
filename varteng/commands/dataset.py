"""``varteng dataset``: render a labelled dataset from a TOML spec, or draw a contact sheet of one.

    varteng dataset SPEC.toml -o OUT/ [--frames N] [--seed S] [--workers N | --ray auto|ADDRESS]
    varteng dataset preview OUT/ -o sheet.png [--count 12] [--columns 4]
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import VartengError
from . import SUMMARY


def register(sub) -> None:
    p = sub.add_parser("dataset", help=SUMMARY["dataset"],
                       description=__doc__.split("\n\n")[0] + " Format and spec: README, section Datasets.")
    p.add_argument("target", nargs="+", metavar="SPEC.toml | preview OUT",
                   help="the spec to render, or 'preview' and a dataset folder")
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="the dataset folder to write (render) or the sheet's PNG (preview)")
    p.add_argument("--frames", type=int, help="number of frames (overrides the spec)")
    p.add_argument("--seed", type=int, help="random seed (overrides the spec)")
    p.add_argument("--workers", type=int, default=1, metavar="N",
                   help="worker processes, one EGL context each (default 1: this process)")
    p.add_argument("--ray", metavar="auto|ADDRESS",
                   help="render with --workers Ray actors: 'auto' (a running cluster, else a local one) or an "
                        "address (needs pip install 'varteng[ray]')")
    p.add_argument("--gpus-per-worker", type=float, default=0.0, metavar="G",
                   help="GPUs per worker on GPU machines: each worker opens its own EGL device (untested here)")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run of the same spec")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--count", type=int, default=12, help="preview: frames on the sheet (default 12)")
    p.add_argument("--columns", type=int, default=4, help="preview: frames across (default 4)")
    p.set_defaults(func=run)


def run(args) -> int:
    from .. import dataset

    target = args.target
    if target[0] == "preview":
        if len(target) != 2:
            raise VartengError("usage: varteng dataset preview OUT/ -o sheet.png")
        sheet = dataset.preview(target[1], args.output, count=args.count, columns=args.columns)
        print(f"wrote {sheet}")
        return 0
    if len(target) != 1:
        raise VartengError(f"expected one spec file, got {len(target)} arguments: {' '.join(target)}")
    out = dataset.render(target[0], args.output, workers=args.workers, ray=args.ray,
                         gpus_per_worker=args.gpus_per_worker, resume=args.resume, frames=args.frames,
                         seed=args.seed, progress=not args.no_progress and sys.stderr.isatty())
    print(f"wrote {Path(out)} (labels.jsonl per shard, coco.json, dataset.json)")
    return 0
