"""Copy a framebuffer's pixels into a rectangle of another framebuffer (``glBlitFramebuffer``).

moderngl's ``Context.copy_framebuffer`` copies from corner (0, 0) to corner (0, 0) only. A host
that shows an offscreen image inside a larger frame (the editor's 3D view in its interface) would
otherwise draw it as a textured, blended quad, which llvmpipe shades pixel by pixel (about a third
of the editor's frame at 1280×800); a blit of the same format and size is a memory copy. The GL
entry points come from the system's GL library through ctypes (they dispatch to the context
current on the calling thread); where they cannot be found :func:`available` is False and the
caller keeps its quad.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

import moderngl

_READ_FRAMEBUFFER, _DRAW_FRAMEBUFFER = 0x8CA8, 0x8CA9
_COLOR_BUFFER_BIT, _NEAREST = 0x4000, 0x2600
_LIBRARIES = {"linux": ("libOpenGL.so.0", "libGL.so.1"),
              "darwin": ("/System/Library/Frameworks/OpenGL.framework/OpenGL",)}
_gl: tuple | None | bool = False  # not looked up yet; None: not available


def _functions() -> tuple | None:
    global _gl
    if _gl is False:
        _gl = None
        names = _LIBRARIES.get(sys.platform, ())
        found = ctypes.util.find_library("GL")
        for name in (*names, *([found] if found else [])):
            try:
                lib = ctypes.CDLL(name)
                bind, blit = lib.glBindFramebuffer, lib.glBlitFramebuffer
            except (OSError, AttributeError):
                continue
            bind.argtypes, bind.restype = [ctypes.c_uint, ctypes.c_uint], None
            blit.argtypes, blit.restype = [ctypes.c_int] * 8 + [ctypes.c_uint, ctypes.c_uint], None
            _gl = (bind, blit)
            break
    return _gl


def available() -> bool:
    """Whether :func:`blit` can run here (the GL library exports ``glBlitFramebuffer``)."""
    return _functions() is not None


def blit(ctx: moderngl.Context, dst: moderngl.Framebuffer, src: moderngl.Framebuffer,
         rect: tuple[int, int, int, int]) -> None:
    """Copy all of ``src``'s first colour attachment into ``dst`` at ``rect`` = (x, y, width,
    height) pixels from ``dst``'s top-left corner (the host interface's coordinates; ``src`` keeps
    GL's bottom-up rows, as drawn), without scaling: ``width`` and ``height`` are ``src``'s size.
    ``dst`` is bound (moderngl's ``use``) afterwards. Needs :func:`available`."""
    gl = _functions()
    if gl is None:
        raise RuntimeError("glBlitFramebuffer is not available from this system's GL library")
    bind, gl_blit = gl
    x, y, w, h = (int(v) for v in rect)
    dh = int(dst.size[1])
    ctx.__enter__()
    bind(_READ_FRAMEBUFFER, src.glo)
    bind(_DRAW_FRAMEBUFFER, dst.glo)
    gl_blit(0, 0, w, h, x, dh - y - h, x + w, dh - y, _COLOR_BUFFER_BIT, _NEAREST)
    dst.use()  # both bindings back to dst, and moderngl's record of the bound framebuffer with them
