"""Shared test helpers: paths to the test data, writing scratch files."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parent.parent


def _refresh_jit_cache() -> None:
    """Before any kernel is imported: kernels whose helpers changed are recompiled, not taken
    stale from numba's disk cache (``tools/jit_stale.py``)."""
    spec = importlib.util.spec_from_file_location("varteng_jit_stale", ROOT / "tools" / "jit_stale.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.refresh(ROOT / "varteng")


_refresh_jit_cache()


@pytest.fixture
def data_dir() -> Path:
    return DATA


@pytest.fixture
def write(tmp_path):
    """write(name, text) → path of a new file in the test's own folder."""

    def _write(name: str, text: str | bytes) -> Path:
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, bytes):
            p.write_bytes(text)
        else:
            p.write_text(text)
        return p

    return _write
