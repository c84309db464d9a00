"""What every benchmark section uses: timing (median of repeated runs after a warm-up, with min
and max), the figures a section reports, and the machine header."""

from __future__ import annotations

import datetime as _dt
import gc
import os
import platform
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np


@dataclass
class Stats:
    """Seconds per call over ``runs`` timed runs."""

    median: float
    min: float
    max: float
    runs: int

    def scaled(self, k: float) -> Stats:
        return Stats(self.median * k, self.min * k, self.max * k, self.runs)


def measure(fn: Callable[[], object], runs: int, warmup: int = 2, min_time: float = 0.002) -> Stats:
    """Time ``fn()``: ``warmup`` untimed calls, then ``runs`` timed runs; a run repeats ``fn`` as
    many times as it takes to last ``min_time`` seconds (so that microsecond calls are not
    timer noise) and counts the mean of its calls. Garbage collection is off while timing."""
    for _ in range(warmup):
        fn()
    t0 = time.perf_counter()
    fn()
    once = max(time.perf_counter() - t0, 1e-9)
    number = max(1, int(min_time / once))
    samples = []
    was = gc.isenabled()
    gc.disable()
    try:
        for _ in range(runs):
            t0 = time.perf_counter()
            for _ in range(number):
                fn()
            samples.append((time.perf_counter() - t0) / number)
    finally:
        if was:
            gc.enable()
    a = np.asarray(samples)
    return Stats(float(np.median(a)), float(a.min()), float(a.max()), runs)


def summarise(samples) -> Stats:
    """Stats of samples measured elsewhere (seconds)."""
    a = np.asarray(list(samples), dtype=np.float64)
    return Stats(float(np.median(a)), float(a.min()), float(a.max()), int(a.size))


@dataclass
class Figure:
    """One row of the table. ``target`` is ``"<= 5"`` or ``">= 800"`` in ``unit`` (or None);
    ``status`` is ``ok``, ``not available`` (a part of varteng the suite found missing) or
    ``error``; ``extra`` holds side numbers (draw calls, triangles, ...)."""

    key: str
    label: str
    unit: str
    median: float | None = None
    min: float | None = None
    max: float | None = None
    runs: int = 0
    target: str | None = None
    status: str = "ok"
    note: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def met(self) -> bool | None:
        """Whether the median meets the target (None: no target or no figure)."""
        if self.target is None or self.median is None or self.status != "ok":
            return None
        op, val = self.target.split()
        v = float(val)
        return self.median <= v if op == "<=" else self.median >= v

    def as_dict(self) -> dict:
        d = asdict(self)
        d["met"] = self.met
        return d


class Section:
    """The figures of one section, collected as it runs."""

    def __init__(self, name: str, quick: bool):
        self.name = name
        self.quick = quick
        self.figures: list[Figure] = []
        #: a section's own machine-readable digest, written as ``results[name]`` (e.g. "render")
        self.summary: dict = {}

    def runs(self, full: int, quick: int) -> int:
        return quick if self.quick else full

    def add(self, key: str, label: str, unit: str, stats: Stats | None = None, scale: float = 1.0,
            target: str | None = None, note: str = "", value: float | None = None, **extra) -> Figure:
        """A figure from ``stats`` (seconds, shown × ``scale``) or a single ``value``."""
        if stats is not None:
            s = stats.scaled(scale)
            f = Figure(key, label, unit, s.median, s.min, s.max, s.runs, target, note=note, extra=extra)
        else:
            f = Figure(key, label, unit, value, value, value, 1 if value is not None else 0, target,
                       note=note, extra=extra)
        self.figures.append(f)
        return f

    def missing(self, key: str, label: str, unit: str, reason: str, target: str | None = None) -> Figure:
        f = Figure(key, label, unit, target=target, status="not available", note=reason)
        self.figures.append(f)
        return f

    def failed(self, key: str, label: str, unit: str, error: BaseException,
               target: str | None = None) -> Figure:
        f = Figure(key, label, unit, target=target, status="error", note=f"{type(error).__name__}: {error}")
        self.figures.append(f)
        return f


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _blas() -> str:
    try:
        from threadpoolctl import threadpool_info

        libs = [f"{i.get('internal_api')} {i.get('version')} ({i.get('num_threads')} threads)"
                for i in threadpool_info() if i.get("user_api") == "blas"]
        if libs:
            return ", ".join(libs)
    except ImportError:
        pass
    try:
        cfg = np.show_config(mode="dicts")
        b = cfg["Build Dependencies"]["blas"]
        return f"{b.get('name')} {b.get('version')}"
    except Exception:  # noqa: BLE001 - older numpy: no dict mode
        return "unknown"


def header() -> dict:
    """Date, machine and library versions for the table's header."""
    import varteng
    from varteng.scene import fk

    try:
        import numba

        numba_v = numba.__version__
    except ImportError:
        numba_v = None
    return {
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "blas": _blas(),
        "numba": numba_v,
        "jit": fk.jit_enabled(),
        "fk_threads": fk.threads(),
        "varteng": varteng.__version__,
        "platform": platform.platform(),
        "load_average": _loadavg(),
    }


def _loadavg() -> list[float] | None:
    """The 1, 5 and 15 minute load averages: other work on the machine moves the figures."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None
