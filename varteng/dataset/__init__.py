"""Labelled datasets of animated bodies: a TOML spec in, shards of RGB, depth, instance/part masks
and keypoint labels out, reproducibly, on one process, local worker processes or a Ray cluster
(DESIGN.md "Datasets"; the format is in the README's "Datasets" section).

    >>> import varteng.dataset as ds
    >>> spec = ds.load_spec("examples/dataset.toml")          # checked before anything renders
    >>> ds.render(spec, "out/ds", frames=8)                   # doctest: +SKIP

Modules: :mod:`.spec` (the TOML spec), :mod:`.draws` (what each frame shows, from the seed and
the frame index), :mod:`.frames` (one labelled frame), :mod:`.shards` (the folder and its shards),
:mod:`.backends` (inline, processes, Ray), :mod:`.coco` (COCO export), :mod:`.preview` (contact
sheet), :mod:`.png` (the label images' encoder).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from ..errors import VartengError
from .spec import Spec, load_spec, parse_spec

__all__ = ["Spec", "load_spec", "parse_spec", "render", "preview"]


def _progress_bar(total: int, initial: int, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="frame", dynamic_ncols=True, file=sys.stderr,
                smoothing=0.1, desc="dataset")


def render(spec: Spec | str | os.PathLike[str], out: str | os.PathLike[str], *, workers: int = 1,
           ray: str | None = None, gpus_per_worker: float = 0.0, resume: bool = False,
           frames: int | None = None, seed: int | None = None, progress: bool = False,
           on_start=None) -> Path:
    """Render the dataset of ``spec`` (a :class:`Spec` or a TOML path) into the folder ``out``.

    ``frames``/``seed`` override the spec's. ``workers``: local processes (1: this process);
    ``ray``: ``"auto"`` or a cluster address to render with that many Ray actors instead;
    ``gpus_per_worker``: GPUs each worker's EGL context takes (GPU machines). ``resume``
    continues an interrupted run of the same spec. ``progress`` shows a bar (frames/s, ETA).
    ``on_start(pids)`` is told the local worker processes' ids. Returns ``out``. Everything the
    spec names is loaded and checked before the first frame is drawn; the output is the same
    bytes whatever the backend and the number of workers.
    """
    from .backends import run_inline, run_processes, run_ray
    from .frames import Library
    from .shards import finish, prepare_folder

    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    changes = {k: v for k, v in (("frames", frames), ("seed", seed)) if v is not None}
    if changes:
        spec = spec.replace(**changes)
    workers = int(workers)
    if not 1 <= workers <= 1024:
        raise VartengError(f"--workers must be 1..1024 (got {workers})")
    if not (0 <= gpus_per_worker <= 64):
        raise VartengError(f"--gpus-per-worker must be 0..64 (got {gpus_per_worker})")
    library = Library(spec)
    out = Path(out)
    todo = prepare_folder(spec, out, resume)
    bar = _progress_bar(spec.frames, spec.frames - sum(len(spec.shard_range(k)) for k in todo), progress)
    step = bar.update if bar is not None else (lambda n: None)
    try:
        if ray is not None:
            run_ray(spec, out, todo, workers, ray, step, gpus_per_worker)
        elif workers == 1 and gpus_per_worker == 0:
            run_inline(spec, out, todo, step, library)
        else:
            run_processes(spec, out, todo, workers, step, gpus_per_worker, on_start)
    finally:
        if bar is not None:
            bar.close()
    finish(spec, out, library)
    return out


def preview(out: str | os.PathLike[str], sheet: str | os.PathLike[str], count: int = 12, columns: int = 4,
            width: int = 320) -> Path:
    """Draw a contact sheet of ``count`` frames of the dataset in ``out`` (keypoints and masks
    over the images) into the PNG ``sheet``; see :mod:`varteng.dataset.preview`."""
    from .preview import contact_sheet

    return contact_sheet(Path(out), Path(sheet), count=count, columns=columns, width=width)
