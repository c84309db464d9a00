"""OpenGL entry points moderngl does not wrap, from the system's GL library through ctypes.

They dispatch to the context current on the calling thread (moderngl's ``Context.__enter__`` makes
one current). :func:`function` looks an entry point up once; where the library or the entry point
is missing it gives None and the caller does without (:func:`flush` then does nothing).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

_LIBRARIES = {"linux": ("libOpenGL.so.0", "libGL.so.1"),
              "darwin": ("/System/Library/Frameworks/OpenGL.framework/OpenGL",)}
_lib: ctypes.CDLL | None | bool = False  # not looked up yet; None: no GL library found
_found: dict[str, object] = {}


def _library() -> ctypes.CDLL | None:
    global _lib
    if _lib is False:
        _lib = None
        found = ctypes.util.find_library("GL")
        for name in (*_LIBRARIES.get(sys.platform, ()), *([found] if found else [])):
            try:
                _lib = ctypes.CDLL(name)
                break
            except OSError:
                continue
    return _lib or None


def function(name: str, argtypes: list, restype=None):
    """The GL entry point ``name`` with these ctypes argument types, or None where unavailable."""
    if name not in _found:
        lib = _library()
        fn = getattr(lib, name, None) if lib is not None else None
        if fn is not None:
            fn.argtypes, fn.restype = argtypes, restype
        _found[name] = fn
    return _found[name]


def flush() -> None:
    """``glFlush``: hand what was drawn so far to the GPU, or to llvmpipe's rasteriser threads,
    without waiting for it; the calling thread goes on recording the next draws meanwhile."""
    fn = _found.get("glFlush", False)
    if fn is False:
        fn = function("glFlush", [])
    if fn is not None:
        fn()
