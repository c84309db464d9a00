"""Keeping numba's disk cache honest while varteng's kernels are edited.

numba's ``cache=True`` checks only the stamp (modification time and size) of the file that
defines a kernel. A kernel that inlines or calls kernels of another file (``scene/_jit_helpers.py``,
``scene/_fk_jit.py``) is not recompiled when only that other file changes: the cached machine
code of the old helper runs on. An installed varteng is not affected (an upgrade replaces every
file), but a working tree is.

:func:`refresh` finds varteng's numba modules and the numba modules each imports (transitively),
and gives every module that is older than one of its dependencies that dependency's modification
time, so numba sees it as changed and recompiles it. ``tests/conftest.py`` runs it before the
tests; ``python tools/jit_stale.py`` runs it by hand and prints what it touched.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

_IMPORT = re.compile(r"^\s*from\s+(\.+)([\w.]*)\s+import\s+", re.MULTILINE)


def _numba_modules(package: Path) -> dict[Path, str]:
    out = {}
    for p in package.rglob("*.py"):
        text = p.read_text(encoding="utf-8")
        if re.search(r"^\s*import numba|^\s*from numba", text, re.MULTILINE):
            out[p.resolve()] = text
    return out


def _resolve(module: Path, dots: str, name: str) -> Path | None:
    """The file a relative import ``from <dots><name> import ...`` in ``module`` refers to."""
    base = module.parent
    for _ in range(len(dots) - 1):
        base = base.parent
    target = base.joinpath(*name.split(".")) if name else base
    for cand in (target.with_suffix(".py"), target / "__init__.py"):
        if cand.is_file():
            return cand.resolve()
    return None


def stale(package: Path) -> dict[Path, float]:
    """``{module: newer mtime}`` for each numba module of ``package`` older than a numba module it
    imports, directly or through other numba modules."""
    mods = _numba_modules(package)
    deps: dict[Path, set[Path]] = {}
    for p, text in mods.items():
        found = {_resolve(p, m.group(1), m.group(2)) for m in _IMPORT.finditer(text)}
        deps[p] = {d for d in found if d in mods and d != p}
    mtime = {p: p.stat().st_mtime for p in mods}
    out = {}
    for p in mods:
        seen, todo = set(), list(deps[p])
        while todo:
            d = todo.pop()
            if d not in seen:
                seen.add(d)
                todo.extend(deps[d])
        newest = max((mtime[d] for d in seen), default=0.0)
        if newest > mtime[p]:
            out[p] = newest
    return out


def refresh(package: Path) -> list[Path]:
    """Touch (see the module doc) the stale numba modules of ``package``; returns them."""
    touched = []
    for p, t in stale(package).items():
        try:
            os.utime(p, (t, t))
            touched.append(p)
        except OSError:  # a read-only tree: nothing to refresh
            pass
    return touched


if __name__ == "__main__":
    root = Path(__file__).resolve().parent.parent / "varteng"
    for p in refresh(root):
        print(f"touched {p.relative_to(root.parent)}")
    sys.exit(0)
