"""``varteng bench [--quick] [--json OUT] [--md OUT] [--only SECTION ...]``: run the benchmark
suite in ``benchmarks/`` (beside the package in a source checkout, or ``--dir``), print one table,
write machine-readable results and/or ``RESULTS.md``."""

from __future__ import annotations

import importlib
import importlib.util
import json
import os
import sys
from pathlib import Path
from types import ModuleType

from ..errors import VartengError
from . import SUMMARY

PACKAGE = "varteng_benchmarks"


def register(sub) -> None:
    p = sub.add_parser("bench", help=SUMMARY["bench"])
    p.add_argument("--quick", action="store_true", help="fewer repeats (under 2 minutes)")
    p.add_argument("--json", metavar="OUT", help="write the results as JSON to OUT")
    p.add_argument("--md", metavar="OUT", help="write the results as Markdown (benchmarks/RESULTS.md) to OUT")
    p.add_argument("--only", nargs="+", metavar="SECTION",
                   help="run only these sections (fk load tick render reload ik locomotion gltf capture dataset)")
    p.add_argument("--dir", help="the benchmarks folder (default: benchmarks/ of the source checkout)")
    p.set_defaults(func=run)


def bench_dir(given: str | None = None) -> Path:
    """The benchmarks folder: ``given``, ``$VARTENG_BENCH_DIR``, or the checkout's ``benchmarks/``."""
    d = given or os.environ.get("VARTENG_BENCH_DIR")
    path = Path(d) if d else Path(__file__).resolve().parent.parent.parent / "benchmarks"
    if not (path / "__init__.py").is_file():
        raise VartengError(f"no benchmark suite at {path} (it ships with the source checkout; "
                           "pass --dir or set VARTENG_BENCH_DIR)")
    return path


def load_suite(path: Path) -> ModuleType:
    """Import the suite at ``path`` as the package ``varteng_benchmarks`` (its modules import one
    another relatively; the folder need not be on ``sys.path``)."""
    mod = sys.modules.get(PACKAGE)
    if mod is not None and Path(mod.__file__).resolve().parent == path.resolve():
        return mod
    spec = importlib.util.spec_from_file_location(PACKAGE, path / "__init__.py",
                                                  submodule_search_locations=[str(path)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[PACKAGE] = mod
    spec.loader.exec_module(mod)
    return mod


def run(args) -> int:
    suite = load_suite(bench_dir(args.dir))
    fmt = importlib.import_module(f"{PACKAGE}.format")
    unknown = [s for s in (args.only or []) if s not in suite.SECTIONS]
    if unknown:
        raise VartengError(f"unknown section(s) {', '.join(unknown)} (expected {', '.join(suite.SECTIONS)})")
    res = suite.run_all(quick=args.quick, only=args.only,
                        progress=lambda msg: print(f"varteng bench: {msg}", file=sys.stderr, flush=True))
    print(fmt.table(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1, default=float) + "\n", encoding="utf-8")
    if args.md:
        md = Path(args.md)  # sections not run this time (and hand-written ones) are kept
        text = fmt.merge(md.read_text(encoding="utf-8"), res) if md.is_file() else fmt.markdown(res)
        md.write_text(text, encoding="utf-8")
    return 0
