"""GLSL programs from the top-level ``shaders/`` folder (:func:`varteng.resources.shader_dir`).

A program ``name`` is ``shaders/<name>.vert.glsl`` plus ``shaders/<name>.frag.glsl``. A compile or
link failure becomes a :class:`RenderError` naming the shader file and the line the driver
reported, e.g. ``shaders/body.vert.glsl:12: error: `q' undeclared``.
"""

from __future__ import annotations

import re
from pathlib import Path

import moderngl

from ..errors import RenderError
from ..resources import shader_dir

# driver log lines: Mesa "0:12(3): error", NVIDIA "0(12) : error", AMD/Intel "ERROR: 0:12:"
_LINE = [re.compile(r"^\s*\d+:(\d+)\(\d+\):\s*(.*)$"), re.compile(r"^\s*\d+\((\d+)\)\s*:\s*(.*)$"),
         re.compile(r"^\s*ERROR:\s*\d+:(\d+):\s*(.*)$")]
_STAGES = {"vertex_shader": "vert", "fragment_shader": "frag", "geometry_shader": "geom"}


def read_source(name: str, stage: str, folder: Path | None = None) -> tuple[Path, str]:
    """Path and text of ``<name>.<stage>.glsl``; a missing file is a RenderError."""
    path = (folder or shader_dir()) / f"{name}.{stage}.glsl"
    try:
        return path, path.read_text()
    except OSError as e:
        raise RenderError(f"cannot read shader: {e.strerror}", path) from None


def compile_error(message: str, sources: dict[str, Path]) -> RenderError:
    """Turn moderngl's compiler log into a RenderError at the first failing file and line."""
    stage = None
    for raw in message.splitlines():
        key = raw.strip()
        if key in _STAGES:
            stage = _STAGES[key]
            continue
        for rx in _LINE:
            m = rx.match(raw)
            if m:
                path = sources.get(stage or "vert") or next(iter(sources.values()))
                return RenderError(m.group(2).strip(), path, int(m.group(1)))
    first = next(iter(sources.values()))
    text = " ".join(s.strip() for s in message.splitlines() if s.strip() and not set(s.strip()) <= {"="})
    return RenderError(f"shader program failed: {text}", first)


def with_defines(src: str, defines: dict[str, object] | None) -> str:
    """``src`` with ``#define NAME VALUE`` lines after its ``#version`` line, and a ``#line`` so the
    driver's line numbers still match the file's."""
    if not defines:
        return src
    first, _, rest = src.partition("\n")
    lines = "".join(f"#define {k} {v}\n" for k, v in defines.items())
    return f"{first}\n{lines}#line 2\n{rest}"


def load_program(ctx: moderngl.Context, name: str, folder: Path | None = None,
                 defines: dict[str, object] | None = None) -> moderngl.Program:
    """Compile and link ``<name>.vert.glsl`` + ``<name>.frag.glsl`` in ``ctx``, with ``defines``
    (``#define`` names and values, e.g. ``{"N_SUNS": 2}``) in both stages."""
    vpath, vsrc = read_source(name, "vert", folder)
    fpath, fsrc = read_source(name, "frag", folder)
    vsrc, fsrc = with_defines(vsrc, defines), with_defines(fsrc, defines)
    try:
        return ctx.program(vertex_shader=vsrc, fragment_shader=fsrc)
    except moderngl.Error as e:
        raise compile_error(str(e), {"vert": vpath, "frag": fpath}) from None
