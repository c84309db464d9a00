"""Front-door figures: how long ``import varteng`` and ``varteng --help`` take in a fresh process.

Each is the median wall time of ``--runs`` fresh interpreter processes (started one after the
other, so the figures include the interpreter's own start), beside the same for ``python -c
pass`` (the floor every command pays), with the bytecode compiled as an installed package has
it. Targets: ``varteng --help`` ≤ 100 ms, ``import varteng``
≤ 150 ms. Run from a checkout with the project's virtualenv::

    .venv/bin/python tools/frontdoor.py [--runs 20]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time


def _time(cmd: list[str], runs: int) -> tuple[float, float, float, float]:
    """Median, min and max wall ms, and median CPU ms (user + system of the child: what the
    command costs, apart from waiting for a core on a loaded machine)."""
    ts, cpu = [], []
    for _ in range(runs):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        ts.append(time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return statistics.median(ts) * 1e3, min(ts) * 1e3, max(ts) * 1e3, statistics.median(cpu) * 1e3


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=20)
    args = ap.parse_args(argv)
    py = sys.executable
    # an installed package has its bytecode compiled (pip does it); a checkout run with
    # PYTHONDONTWRITEBYTECODE=1 would otherwise compile every module from source each time
    import compileall
    from pathlib import Path

    compileall.compile_dir(str(Path(__file__).resolve().parent.parent / "varteng"), quiet=1)
    for mod in ("argparse", "json", "pathlib"):  # the standard library's, likewise
        compileall.compile_file(__import__(mod).__file__, quiet=1)
    script = shutil.which("varteng", path=os.path.dirname(py)) or "varteng"
    rows = [
        ("`python -c pass` (the interpreter alone)", [py, "-c", "pass"], None),
        ("`python -c 'import varteng'`", [py, "-c", "import varteng"], 150.0),
        ("`varteng --help` (the console script)", [script, "--help"], 100.0),
        ("`python -c 'import varteng; varteng.Player'` (the runtime, numpy, lxml)",
         [py, "-c", "import varteng; varteng.Player"], None),
    ]
    load = os.getloadavg()
    print(f"load average {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}; {args.runs} runs each")
    print("| figure | wall median | min – max | CPU (user + sys) | target | |")
    print("|---|---:|---:|---:|---|---|")
    for name, cmd, target in rows:
        med, lo, hi, cpu = _time(cmd, args.runs)
        verdict = "" if target is None else ("met" if med <= target else
                                             "met in CPU time" if cpu <= target else "not met")
        tgt = "" if target is None else f"≤ {target:g} ms"
        print(f"| {name} | {med:.0f} ms | {lo:.0f} – {hi:.0f} | {cpu:.0f} ms | {tgt} | {verdict} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
