"""Fuzzing varteng's readers with mutated real files (``make fuzz``; README "Limits and untrusted files").

Every example and built-in file (scenes, joint-mover and keyframe actions, OBJ and MTL files) is
mutated — bytes flipped, the file cut short, attribute values and numbers swapped for NaN, inf,
1e308, 5e-324, empty or huge text, lines repeated — and each mutant is loaded the way a user
would load it: a scene is loaded, checked (``validate``'s path) and its FK run on random poses;
an action is loaded against its body, checked, and played for a few ticks with a seek; an OBJ or
MTL file is loaded through the scene that names it. A case ends one of three ways:

- ``ok``: it loaded and every pose and world matrix is finite;
- ``refused``: a :class:`~varteng.errors.VartengError` (the expected answer to a bad file);
- ``bad``: any other exception, a non-finite pose or matrix, more than ``--timeout`` seconds
  (a hang) or more than ``--max-rss`` of memory.

Cases run in worker processes (one case at a time each, so a hang or a memory blow-up is
measured and stopped: the worker is killed and replaced); the peak resident memory of every
worker is read from ``/proc``. The run passes when no case is ``bad``::

    python tools/fuzz.py --cases 5000 --workers 2 [--seed 1] [--json out/fuzz.json]

``tests/test_fuzz.py`` runs a small subset of the same cases in the test suite.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import select
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (file, kind, the folder copied beside it, the scene an action plays on / the scene naming a mesh)
SEEDS: list[tuple[str, str, str | None]] = [
    ("varteng/data/humanoid.xml", "scene", None),
    ("examples/robot/robot.xml", "scene", None),
    ("tests/data/allkinds.xml", "scene", None),
    ("examples/robot/robot.obj", "mesh", "examples/robot/robot.xml"),
    ("examples/robot/robot.mtl", "mesh", "examples/robot/robot.xml"),
    ("tests/data/parts.obj", "mesh", "tests/data/allkinds.xml"),
    ("tests/data/parts.mtl", "mesh", "tests/data/allkinds.xml"),
    ("examples/robot/reach.xml", "action", "examples/robot/robot.xml"),
    ("examples/actions/walk.xml", "action", "varteng/data/humanoid.xml"),
    ("examples/actions/wave.xml", "action", "varteng/data/humanoid.xml"),
    ("examples/actions/nod.xml", "action", "varteng/data/humanoid.xml"),
    ("examples/actions/arm_raise.xml", "action", "varteng/data/humanoid.xml"),
]

EXTREMES = ["NaN", "nan", "inf", "-inf", "Infinity", "1e308", "-1e308", "1e309", "5e-324", "-5e-324",
            "1e-320", "1e-8", "1e12", "1e16", "-1e16", "1e300", "-1e300", "", " ", "0", "-0", "-1",
            "9" * 400, "0." + "0" * 300 + "1", "abc", "0x10", "1,5", "1e", "--1", "+"]

_ATTR = re.compile(rb'="([^"]*)"')
_NUMBER = re.compile(rb"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


# -- mutations -------------------------------------------------------------------------------------
def _flip(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        i = rng.randrange(len(b))
        b[i] = rng.randrange(256) if rng.random() < 0.5 else b[i] ^ (1 << rng.randrange(8))
    return bytes(b)


def _truncate(data: bytes, rng: random.Random) -> bytes:
    return data[:rng.randrange(len(data))]


def _swap(data: bytes, rng: random.Random, pattern: re.Pattern[bytes], count: int) -> bytes:
    spans = [m.span(1) if m.groups() else m.span() for m in pattern.finditer(data)]
    if not spans:
        return _flip(data, rng)
    for s, e in sorted(rng.sample(spans, min(count, len(spans))), reverse=True):
        data = data[:s] + rng.choice(EXTREMES).encode() + data[e:]
    return data


def _repeat_line(data: bytes, rng: random.Random) -> bytes:
    lines = data.split(b"\n")
    i = rng.randrange(len(lines))
    n = rng.choice([2, 10, 1000])
    return b"\n".join(lines[:i] + [lines[i]] * n + lines[i + 1:])


def _delete_line(data: bytes, rng: random.Random) -> bytes:
    lines = data.split(b"\n")
    del lines[rng.randrange(len(lines))]
    return b"\n".join(lines)


MUTATIONS = ["flip", "truncate", "attribute", "attributes", "number", "numbers", "repeat", "delete"]


def mutate(data: bytes, how: str, rng: random.Random) -> bytes:
    """``data`` mutated by ``how`` (one of :data:`MUTATIONS`), reproducibly from ``rng``."""
    if not data:
        return data
    if how == "flip":
        return _flip(data, rng)
    if how == "truncate":
        return _truncate(data, rng)
    if how in ("attribute", "attributes"):
        return _swap(data, rng, _ATTR, 1 if how == "attribute" else rng.randint(2, 6))
    if how in ("number", "numbers"):
        return _swap(data, rng, _NUMBER, 1 if how == "number" else rng.randint(2, 6))
    if how == "repeat":
        return _repeat_line(data, rng)
    return _delete_line(data, rng)


@dataclass
class Case:
    """One mutant: ``seed`` (index into :data:`SEEDS`), ``how`` it was mutated, ``number``."""

    number: int
    seed: int
    how: str


def cases(n: int, seed: int) -> list[Case]:
    """``n`` cases spread over every seed file and mutation, reproducibly."""
    rng = random.Random(seed)
    out = []
    for i in range(n):
        out.append(Case(i, i % len(SEEDS), MUTATIONS[(i // len(SEEDS)) % len(MUTATIONS)]))
    rng.shuffle(out)
    return out


def materialise(case: Case, run_seed: int, folder: Path) -> tuple[Path, str, Path | None]:
    """Write ``case``'s mutant into ``folder`` beside copies of the files its seed goes with;
    returns (the file to load, its kind, the scene to use)."""
    rel, kind, scene_rel = SEEDS[case.seed]
    src = ROOT / rel
    for f in src.parent.iterdir():  # the seed's siblings: OBJ, MTL and scene files it names
        if f.is_file() and f.suffix in (".xml", ".obj", ".mtl"):
            shutil.copyfile(f, folder / f.name)
    rng = random.Random(f"{run_seed}:{case.number}")
    (folder / src.name).write_bytes(mutate(src.read_bytes(), case.how, rng))
    scene = None
    if scene_rel is not None:
        s = ROOT / scene_rel
        scene = folder / s.name if s.parent == src.parent else s
    return folder / src.name, kind, scene


# -- the worker: loads one case, says how it ended -----------------------------------------------------
def _finite(*arrays) -> bool:
    import numpy as np

    return all(bool(np.isfinite(np.asarray(a)).all()) for a in arrays)


def run_case(path: Path, kind: str, scene_path: Path | None) -> tuple[str, str]:
    """Load the mutant as a user would; ``("ok"|"refused"|"bad", detail)``."""
    import numpy as np

    import varteng
    from varteng.errors import VartengError
    from varteng.runtime import check_action
    from varteng.scene import check_scene

    try:
        if kind == "action":
            problems = check_action(str(path), str(scene_path))
            assert all(isinstance(p, VartengError) for p in problems), problems
            scene = varteng.load_scene(scene_path)
            act = varteng.load_action(path, scene)
            p = varteng.Player(scene, rate=60, bodies=2)
            h = p.play(act, offset=[0.0, -0.37])
            p.step(15)
            h.seek(0.5)
            p.step(15)
            if not _finite(p.pose, p.world):
                return "bad", "non-finite pose or world matrix"
            return "ok", ""
        target = scene_path if kind == "mesh" else path
        problems = check_scene(target)
        assert all(isinstance(p, VartengError) for p in problems), problems
        sc = varteng.load_scene(target)
        sk = sc.skeleton
        poses = np.random.default_rng(0).uniform(0, 1, (8, sk.n_dofs))
        if not _finite(sk.forward(poses), sk.forward(sk.rest_pose())):
            return "bad", "non-finite world matrix"
        for a in sk.attachments:
            mesh = getattr(a.node, "mesh", None)
            if mesh is not None and not _finite(mesh.positions, mesh.normals):
                return "bad", "non-finite mesh"
        return "ok", ""
    except VartengError as e:
        return "refused", str(e)[:200]
    except Exception as e:  # noqa: BLE001 - exactly what the fuzzer looks for
        return "bad", f"{type(e).__name__}: {str(e)[:200]}"


def _peak_kib(pid: int | str = "self") -> int:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _rss_kib(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def worker() -> None:
    """Read cases (JSON lines) on stdin, answer each with a JSON line on stdout."""
    import warnings

    warnings.simplefilter("ignore")
    out = sys.stdout
    sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - whatever a reader prints stays out of the protocol
    # warm up (imports, JIT kernels) before the clock of the first case starts
    run_case(ROOT / "examples/actions/walk.xml", "action", ROOT / "varteng/data/humanoid.xml")
    run_case(ROOT / "examples/robot/robot.xml", "scene", None)
    out.write(json.dumps({"ready": True}) + "\n")
    out.flush()
    for line in sys.stdin:
        req = json.loads(line)
        scene = Path(req["scene"]) if req["scene"] else None
        outcome, detail = run_case(Path(req["path"]), req["kind"], scene)
        out.write(json.dumps({"outcome": outcome, "detail": detail, "peak_kib": _peak_kib()}) + "\n")
        out.flush()


# -- the parent: workers, timeouts, memory ---------------------------------------------------------------
@dataclass
class Summary:
    cases: int = 0
    ok: int = 0
    refused: int = 0
    bad: int = 0
    hangs: int = 0
    over_memory: int = 0
    peak_rss_mib: float = 0.0
    seconds: float = 0.0
    slowest_s: float = 0.0
    by_seed: dict[str, dict[str, int]] = field(default_factory=dict)
    failures: list[dict] = field(default_factory=list)


class _Worker:
    def __init__(self) -> None:
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), "--worker"],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     env=env, text=True, bufsize=1)
        self.peak_kib = 0
        assert self.proc.stdout
        r, _, _ = select.select([self.proc.stdout], [], [], 300)
        if not r or not json.loads(self.proc.stdout.readline() or "{}").get("ready"):
            raise RuntimeError("a fuzz worker did not start")

    def ask(self, req: dict, timeout: float, max_rss_kib: int) -> tuple[str, str, float]:
        """Send one case; (outcome, detail, seconds). A hang or too much memory kills the worker."""
        assert self.proc.stdin and self.proc.stdout
        t0 = time.perf_counter()
        self.proc.stdin.write(json.dumps(req) + "\n")
        self.proc.stdin.flush()
        while True:
            left = timeout - (time.perf_counter() - t0)
            if left <= 0:
                self.kill()
                return "hang", f"no answer in {timeout:g} s", time.perf_counter() - t0
            r, _, _ = select.select([self.proc.stdout], [], [], min(0.05, left))
            rss = _rss_kib(self.proc.pid)
            self.peak_kib = max(self.peak_kib, rss)
            if rss > max_rss_kib:
                self.kill()
                return "memory", f"resident memory {rss / 1024:.0f} MiB", time.perf_counter() - t0
            if r:
                line = self.proc.stdout.readline()
                if not line:
                    self.kill()
                    return "bad", "the worker died", time.perf_counter() - t0
                ans = json.loads(line)
                self.peak_kib = max(self.peak_kib, int(ans["peak_kib"]))
                return ans["outcome"], ans["detail"], time.perf_counter() - t0

    def kill(self) -> None:
        self.peak_kib = max(self.peak_kib, _peak_kib(self.proc.pid))
        self.proc.kill()
        self.proc.wait()

    def close(self) -> None:
        self.peak_kib = max(self.peak_kib, _peak_kib(self.proc.pid))
        if self.proc.stdin:
            self.proc.stdin.close()
        self.proc.wait(timeout=30)


def run(n: int, seed: int = 1, workers: int = 2, timeout: float = 5.0, max_rss_mib: float = 1024.0,
        progress: bool = False) -> Summary:
    """Run ``n`` cases on ``workers`` processes; the :class:`Summary`."""
    import concurrent.futures as cf

    todo = cases(n, seed)
    summary = Summary()
    t0 = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="varteng-fuzz-"))
    peak = [0]

    def lane(k: int, mine: list[Case]) -> list[tuple[Case, str, str, float]]:
        w = _Worker()
        res = []
        try:
            for c in mine:
                folder = tmp / f"w{k}-{c.number}"
                folder.mkdir()
                path, kind, scene = materialise(c, seed, folder)
                req = {"path": str(path), "kind": kind, "scene": str(scene) if scene else None}
                outcome, detail, dt = w.ask(req, timeout, int(max_rss_mib * 1024))
                if outcome in ("hang", "memory", "bad") and w.proc.poll() is not None:
                    peak[0] = max(peak[0], w.peak_kib)
                    w = _Worker()
                res.append((c, outcome, detail, dt))
                shutil.rmtree(folder, ignore_errors=True)
                if progress and len(res) % 500 == 0:
                    print(f"fuzz: lane {k}: {len(res)}/{len(mine)}", file=sys.stderr, flush=True)
        finally:
            w.close()
            peak[0] = max(peak[0], w.peak_kib)
        return res

    try:
        with cf.ThreadPoolExecutor(workers) as ex:
            lanes = [ex.submit(lane, k, todo[k::workers]) for k in range(workers)]
            results = [r for f in lanes for r in f.result()]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for c, outcome, detail, dt in results:
        summary.cases += 1
        name = SEEDS[c.seed][0]
        per = summary.by_seed.setdefault(name, {"ok": 0, "refused": 0, "bad": 0})
        summary.slowest_s = max(summary.slowest_s, dt)
        if outcome in ("ok", "refused"):
            setattr(summary, outcome, getattr(summary, outcome) + 1)
            per[outcome] += 1
            continue
        summary.bad += 1
        per["bad"] += 1
        summary.hangs += outcome == "hang"
        summary.over_memory += outcome == "memory"
        summary.failures.append({"case": c.number, "file": name, "mutation": c.how, "outcome": outcome,
                                 "detail": detail})
    summary.peak_rss_mib = round(peak[0] / 1024, 1)
    summary.seconds = round(time.perf_counter() - t0, 1)
    summary.slowest_s = round(summary.slowest_s, 2)
    return summary


def reproduce(number: int, seed: int, out: Path) -> Path:
    """Write case ``number`` of run ``seed`` into the folder ``out`` (to look at a failure)."""
    c = next(c for c in cases(number + 1, seed) if c.number == number)
    out.mkdir(parents=True, exist_ok=True)
    return materialise(c, seed, out)[0]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=5.0, help="seconds a case may take (a hang past it)")
    ap.add_argument("--max-rss", type=float, default=1024.0, help="MiB a worker may hold")
    ap.add_argument("--json", help="write the summary here")
    ap.add_argument("--reproduce", type=int, metavar="N", help="write case N into out/fuzz-case and stop")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        worker()
        return 0
    if args.reproduce is not None:
        print(reproduce(args.reproduce, args.seed, ROOT / "out" / "fuzz-case"))
        return 0
    s = run(args.cases, args.seed, args.workers, args.timeout, args.max_rss, progress=True)
    text = json.dumps(asdict(s), indent=2)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(text + "\n")
    for f in s.failures[:30]:
        print(f"BAD case {f['case']} ({f['file']}, {f['mutation']}): {f['outcome']}: {f['detail']}")
    print(f"fuzz: {s.cases} mutated files in {s.seconds} s: {s.ok} loaded (finite), {s.refused} refused "
          f"with VartengError, {s.bad} bad ({s.hangs} hangs over {args.timeout:g} s, {s.over_memory} over "
          f"{args.max_rss:g} MiB); peak worker memory {s.peak_rss_mib} MiB; slowest case {s.slowest_s} s")
    return 1 if s.bad else 0


if __name__ == "__main__":
    sys.exit(main())
