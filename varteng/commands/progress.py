"""Progress bars of the commands that take a while (``render`` of a video, ``bake``): tqdm (a core
dependency already, for ``varteng dataset``: one progress library for the whole command line), on
stderr, shown only once the work has run for a second (tqdm's ``delay``), so quick runs print
nothing; ``--progress`` / ``--no-progress`` force it on or off (default: on a terminal)."""

from __future__ import annotations

import sys
from contextlib import contextmanager

DELAY = 1.0  # seconds of work before a bar appears


class _Off:
    def update(self, n: int = 1) -> None:
        pass

    def done(self, done: int, total: int) -> None:
        pass


def _done(pb):
    def done(n: int, total: int) -> None:
        """``n`` of ``total`` units done (a ``progress(done, total)`` callback)."""
        if pb.total != total:
            pb.total = total
        pb.update(n - pb.n)

    return done


@contextmanager
def bar(label: str, enabled: bool | None = None, total: int | None = None, unit: str = "frame"):
    """A progress bar for ``total`` units: ``update(n)`` as ``n`` more are done, or ``done(n,
    total)`` (a callback for :func:`varteng.runtime.bake.bake`); ``enabled`` None: on a terminal
    only, True/False: always/never."""
    if enabled is False:
        yield _Off()
        return
    from tqdm import tqdm

    pb = tqdm(total=total, desc=label, unit=unit, file=sys.stderr, delay=DELAY, dynamic_ncols=True,
              disable=None if enabled is None else False, leave=True)
    pb.done = _done(pb)
    try:
        yield pb
    finally:
        pb.close()
