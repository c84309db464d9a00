"""Where the installed package finds its shaders, schemas and built-in data.

A wheel carries ``shaders/`` and ``schemas/`` inside the package (pyproject's force-include); an
editable install or a source checkout has them at the top of the repository, beside the package.
"""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _find(name: str) -> Path:
    for base in (_PKG / name, _PKG.parent / name):
        if base.is_dir():
            return base
    raise FileNotFoundError(f"varteng's {name}/ folder is missing from the installation ({_PKG})")


def shader_dir() -> Path:
    return _find("shaders")


def schema_dir() -> Path:
    return _find("schemas")


def data_dir() -> Path:
    """Built-in bodies and actions (``varteng/data``, always inside the package)."""
    return _PKG / "data"
