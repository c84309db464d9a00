"""Copy a framebuffer's pixels into a rectangle of another framebuffer (``glBlitFramebuffer``).

moderngl's ``Context.copy_framebuffer`` copies from corner (0, 0) to corner (0, 0) only. A host
that shows an offscreen image inside a larger frame (the editor's 3D view in its interface) would
otherwise draw it as a textured, blended quad, which llvmpipe shades pixel by pixel (about a third
of the editor's frame at 1280×800); a blit of the same format and size is a memory copy. The GL
entry points come from the system's GL library through ctypes (:mod:`.glcalls`; they dispatch to
the context current on the calling thread); where they cannot be found :func:`available` is False and the
caller keeps its quad.
"""

from __future__ import annotations

import ctypes

import moderngl

from . import glcalls

_READ_FRAMEBUFFER, _DRAW_FRAMEBUFFER = 0x8CA8, 0x8CA9
_COLOR_BUFFER_BIT, _NEAREST = 0x4000, 0x2600


def _functions() -> tuple | None:
    bind = glcalls.function("glBindFramebuffer", [ctypes.c_uint, ctypes.c_uint])
    blit = glcalls.function("glBlitFramebuffer", [ctypes.c_int] * 8 + [ctypes.c_uint, ctypes.c_uint])
    return (bind, blit) if bind is not None and blit is not None else None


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
