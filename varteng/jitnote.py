"""Saying so when numba compiles: the first run in a fresh install spends seconds compiling the
JIT kernels (forward kinematics, the tick, CCD); they are cached on disk afterwards.

:func:`install` registers a listener for numba's ``numba:compile`` event, which numba fires only
on a cache miss: each kernel compiled prints one progress line on stderr, e.g.
``varteng: compiling JIT kernels (first run only, cached afterwards): 3 done, forward...``
(rewritten in place on a terminal), and a last line with the total time. A run whose kernels all
come from the cache prints nothing. ``VARTENG_QUIET_JIT=1`` silences it.
"""

from __future__ import annotations

import os
import sys
import threading
import time

_lock = threading.Lock()
_state = {"installed": False, "depth": 0, "count": 0, "t0": 0.0, "shown": False, "batch": 0}


def _write(text: str, end: str) -> None:
    try:
        sys.stderr.write(text + end)
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed stderr must not break a compile
        pass


def _tty() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def _start(name: str) -> None:
    with _lock:
        if _state["depth"] == 0 and not _state["shown"]:
            _state["t0"] = time.perf_counter()
            _state["shown"] = True
            _state["batch"] = _state["count"]
        _state["depth"] += 1
        n, top = _state["count"], _state["depth"] == 1
    if not (top or _tty()):
        return
    line = f"varteng: compiling JIT kernels (first run only, cached afterwards): {n} done, {name}..."
    _write(("\r" + line + "\033[K") if _tty() else line, "" if _tty() else "\n")


def _end() -> None:
    with _lock:
        _state["depth"] -= 1
        _state["count"] += 1
        if _state["depth"] > 0:
            return
        n, dt = _state["count"] - _state["batch"], time.perf_counter() - _state["t0"]
    prefix = "\r" if _tty() else ""
    _write(f"{prefix}varteng: compiled {n} JIT kernel(s) in {dt:.1f} s (cached for the next runs)"
           + ("\033[K" if _tty() else ""), "\n")
    with _lock:
        _state["shown"] = False


def install() -> None:
    """Report numba compiles on stderr from now on (idempotent; call after importing numba)."""
    if _state["installed"] or os.environ.get("VARTENG_QUIET_JIT"):
        return
    from numba.core import event

    class _Note(event.Listener):
        def on_start(self, ev) -> None:
            disp = (ev.data or {}).get("dispatcher")
            _start(getattr(getattr(disp, "py_func", None), "__name__", "kernel"))

        def on_end(self, ev) -> None:
            _end()

    with _lock:
        if _state["installed"]:
            return
        _state["installed"] = True
    event.register("numba:compile", _Note())
