"""numba's disk cache checks only the file that defines a kernel: ``tools/jit_stale.py`` touches
a kernel module whose numba dependencies (direct or through other kernel modules) are newer, so
that an edit of a shared helper recompiles its callers. Real files and modification times."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def load():
    spec = importlib.util.spec_from_file_location("jit_stale_under_test", ROOT / "tools" / "jit_stale.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def write(path: Path, text: str, mtime: float) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    os.utime(path, (mtime, mtime))
    return path


def test_callers_of_a_changed_helper_are_touched_and_nothing_else(tmp_path):
    js = load()
    pkg = tmp_path / "pkg"
    write(pkg / "__init__.py", "", 1000.0)
    helpers = write(pkg / "_helpers.py", "import numba\n", 3000.0)  # just edited
    kernel = write(pkg / "_kernel.py", "import numba\nfrom ._helpers import f\n", 2000.0)
    user = write(pkg / "sub" / "_user.py", "import numba\nfrom .._kernel import g\n", 2500.0)  # through _kernel
    plain = write(pkg / "plain.py", "from ._helpers import f\n", 1500.0)  # no numba: no cache
    alone = write(pkg / "_alone.py", "import numba\n", 1200.0)
    assert {p.name for p in js.stale(pkg)} == {"_kernel.py", "_user.py"}
    touched = js.refresh(pkg)
    assert {p.name for p in touched} == {"_kernel.py", "_user.py"}
    assert kernel.stat().st_mtime == helpers.stat().st_mtime == user.stat().st_mtime
    assert plain.stat().st_mtime == 1500.0 and alone.stat().st_mtime == 1200.0
    assert js.refresh(pkg) == []  # up to date now
    os.utime(kernel, (4000.0, 4000.0))  # the middle one edited: only its caller is stale
    assert [p.name for p in js.refresh(pkg)] == ["_user.py"]


def test_varteng_itself_is_up_to_date_after_the_test_session_started():
    js = load()
    assert js.stale(ROOT / "varteng") == {}  # conftest refreshed it before any kernel was imported
