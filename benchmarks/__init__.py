"""varteng's benchmark suite, run by ``varteng bench [--quick] [--json OUT] [--md OUT]``.

Each section is a module with ``NAME``, ``TITLE`` and ``run(section)``; a section whose part of
varteng is missing reports its rows as "not available" and the suite goes on. Results are a dict
(written as JSON by ``--json``) that :mod:`.format` turns into the printed table and
``benchmarks/RESULTS.md``; a section may add its own digest under its name (``"render"``).
"""

from __future__ import annotations

import importlib
import time
import traceback
from collections.abc import Callable

from .harness import Section, header

SECTIONS = ["fk", "load", "tick", "render", "reload", "ik"]


def run_all(quick: bool = False, only: list[str] | None = None,
            progress: Callable[[str], None] | None = None) -> dict:
    """Run the sections (all, or those named in ``only``) and return the results dict."""
    t0 = time.perf_counter()
    out = {"header": header(), "quick": quick, "sections": []}
    for name in SECTIONS:
        if only and name not in only:
            continue
        mod = importlib.import_module(f"{__name__}.{name}")
        sec = Section(name, quick)
        if progress:
            progress(f"{mod.TITLE} ...")
        s0 = time.perf_counter()
        try:
            mod.run(sec)
        except Exception as e:  # noqa: BLE001 - one broken section must not hide the others
            sec.failed(f"{name}.error", f"{mod.TITLE}: the section failed", "", e)
            sec.figures[-1].extra["traceback"] = traceback.format_exc(limit=6)
        out["sections"].append({"name": name, "title": mod.TITLE, "elapsed_s": time.perf_counter() - s0,
                                "figures": [f.as_dict() for f in sec.figures]})
        if sec.summary:
            out[name] = sec.summary
    out["elapsed_s"] = time.perf_counter() - t0
    return out
