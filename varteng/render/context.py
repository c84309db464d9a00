"""Where frames are drawn: an offscreen EGL context with its own framebuffer, or a GLFW window.

Both are a :class:`Surface`: ``ctx`` (a moderngl context), ``fbo`` (the framebuffer to draw into)
and ``size`` (width, height in pixels), so :class:`varteng.render.Renderer` has one drawing path for
both, and for a host application's own context and framebuffer as well.

Failures to get OpenGL are :class:`RenderError` that say what is missing and how to get it.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from typing import TypeVar

import moderngl
import numpy as np

from ..errors import RenderError

MAX_SIZE = 8192
EGL_HELP = ("offscreen rendering needs EGL and Mesa's drivers: apt-get install libegl1 libegl-mesa0 "
            "libgl1-mesa-dri (llvmpipe renders on the CPU, no GPU needed)")
DISPLAY_HELP = ("a window needs a display: run on a desktop, set DISPLAY, or run under a virtual X server "
                "(xvfb-run varteng play …; apt-get install xvfb); `varteng render` works headless")


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) as ints in 1..8192, else RenderError."""
    try:
        w, h = (int(size[0]), int(size[1]))
    except (TypeError, ValueError, IndexError):
        raise RenderError(f"bad image size {size!r}: expected (width, height)") from None
    if not (1 <= w <= MAX_SIZE and 1 <= h <= MAX_SIZE):
        raise RenderError(f"image size {w}x{h} refused: width and height must be 1..{MAX_SIZE} pixels")
    return w, h


def parse_size(text: str) -> tuple[int, int]:
    """``"640x480"`` → (640, 480), checked by :func:`check_size`."""
    parts = text.lower().replace("×", "x").split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise RenderError(f"bad size '{text}': expected WIDTHxHEIGHT, e.g. 640x480") from None
    return check_size((w, h))


class Surface:
    """A moderngl context and the framebuffer frames go to. ``size`` is (width, height) pixels.

    OpenGL calls go to the context current on the calling thread: a program that holds several
    surfaces (a window and offscreen ones) calls :meth:`use` before drawing with each.
    """

    ctx: moderngl.Context
    fbo: moderngl.Framebuffer

    def use(self) -> None:
        """Make this surface's context current on this thread (and leave it current)."""
        self.ctx.__enter__()  # moderngl's context manager entry makes it current; no exit: stay

    @property
    def size(self) -> tuple[int, int]:
        return tuple(self.fbo.size)  # type: ignore[return-value]

    def read(self) -> np.ndarray:
        """The framebuffer's pixels as (H, W, 3) uint8, top row first."""
        return read_pixels(self.ctx, self.fbo)


T = TypeVar("T")


def read_pixels(ctx: moderngl.Context, fbo: moderngl.Framebuffer) -> np.ndarray:
    """(H, W, 3) uint8 of ``fbo``'s first colour attachment, top row first (GL's rows run bottom-up)."""
    ctx.__enter__()  # read from this context, whichever was current (see Renderer.draw)
    w, h = fbo.size
    if fbo.samples:
        raise RenderError("read a resolved framebuffer, not a multisampled one")
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()


def create_egl_context() -> moderngl.Context:
    """A standalone OpenGL 3.3+ context on EGL (no display needed)."""
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
    except Exception as e:  # glcontext raises plain Exceptions: library missing, no device, …
        raise RenderError(f"cannot create an EGL OpenGL context ({str(e).strip() or type(e).__name__}); "
                          f"{EGL_HELP}") from None
    return ctx


class Offscreen(Surface):
    """A headless EGL context with an RGBA8 + depth framebuffer of ``size`` pixels.

    ``samples`` > 0 draws multisampled (smoother edges, slower on llvmpipe) and resolves into the
    read-back framebuffer in :meth:`read`.
    """

    def __init__(self, size: tuple[int, int] = (640, 480), samples: int = 0,
                 ctx: moderngl.Context | None = None):
        w, h = check_size(size)
        if samples not in (0, 2, 4, 8, 16):
            raise RenderError(f"multisampling {samples!r} refused: use 0 (off), 2, 4, 8 or 16 samples")
        self._own_ctx = ctx is None
        self.ctx = create_egl_context() if ctx is None else ctx
        self.ctx.__enter__()  # the framebuffers belong to this context
        self._objs: list = []
        self._second: moderngl.Framebuffer | None = None  # the other framebuffer of stream()
        self._pbos: list[moderngl.Buffer] = []
        self.samples = int(samples)
        try:
            self.resolved = self._framebuffer((w, h), 0)
            self.fbo = self._framebuffer((w, h), self.samples) if self.samples else self.resolved
        except RenderError:
            self.release()
            raise

    def _framebuffer(self, size, samples) -> moderngl.Framebuffer:
        try:
            color = self.ctx.renderbuffer(size, 4, samples=samples)
        except moderngl.Error as e:
            raise RenderError(f"cannot make a {size[0]}x{size[1]} framebuffer with {samples} samples ({e})") from None
        self._objs.append(color)
        depth = self.ctx.depth_renderbuffer(size, samples=samples)
        fbo = self.ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
        self._objs += [fbo, depth]
        return fbo

    def read(self) -> np.ndarray:
        if self.fbo is not self.resolved:
            self.ctx.__enter__()
            self.ctx.copy_framebuffer(self.resolved, self.fbo)
        return read_pixels(self.ctx, self.resolved)

    def stream(self, draw: Callable[[T, moderngl.Framebuffer], object], items: Iterable[T]) -> Iterator[np.ndarray]:
        """The frames (H, W, 3) uint8, top row first, of ``draw(item, fbo)`` for each of ``items``,
        in order, with the read-back off the critical path: frames are drawn alternately into two
        framebuffers and read through two pixel-buffer objects, frame k's read started only after
        frame k + 1 has been drawn and its pixels taken one frame later still. On a GPU the copy
        into a pixel buffer runs while the next frame draws; on llvmpipe, binding the other
        framebuffer hands frame k to the rasteriser threads while this thread ticks and draws frame
        k + 1. The frames yielded are read-only views (copy one to change it).

        A multisampled surface draws and reads each frame in turn (resolving needs its own pass).
        """
        if self.samples:
            for item in items:
                draw(item, self.fbo)
                yield self.read()
            return
        ctx = self.ctx
        ctx.__enter__()
        w, h = self.size
        if self._second is None:
            self._second = self._framebuffer((w, h), 0)
            self._pbos = [ctx.buffer(reserve=w * h * 3) for _ in range(2)]
            self._objs += self._pbos
        fbos, pbos = (self.resolved, self._second), self._pbos
        pending: list[int] = []  # frames drawn whose pixels are not yet yielded (at most two)
        k = 0
        try:
            for item in items:
                draw(item, fbos[k % 2])
                ctx.__enter__()
                if k >= 1:  # frame k - 1 into its pixel buffer, now that frame k is drawn
                    fbos[(k - 1) % 2].read_into(pbos[(k - 1) % 2], components=3, alignment=1)
                    pending.append(k - 1)
                if len(pending) == 2:
                    yield self._take(pbos[pending.pop(0) % 2])
                k += 1
            if k >= 1:
                ctx.__enter__()
                fbos[(k - 1) % 2].read_into(pbos[(k - 1) % 2], components=3, alignment=1)
                pending.append(k - 1)
            while pending:
                yield self._take(pbos[pending.pop(0) % 2])
        finally:
            pending.clear()

    def _take(self, pbo: moderngl.Buffer) -> np.ndarray:
        self.ctx.__enter__()
        w, h = self.size
        return np.frombuffer(pbo.read(), dtype=np.uint8).reshape(h, w, 3)[::-1]

    def release(self) -> None:
        """Free the framebuffers (and the context when this object created it)."""
        if self._objs:
            self.ctx.__enter__()
        for o in self._objs:
            o.release()
        self._objs = []
        self._second, self._pbos = None, []
        if self._own_ctx:
            self.ctx.release()

    def __enter__(self) -> Offscreen:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


class _GlfwLoader:
    """Gives moderngl the OpenGL functions of the GLFW context current on this thread."""

    def __init__(self, glfw, handle):
        self.glfw, self.handle = glfw, handle

    def load_opengl_function(self, name: str) -> int:
        import ctypes

        p = self.glfw.get_proc_address(name)
        return (ctypes.cast(p, ctypes.c_void_p).value or 0) if p else 0

    def __enter__(self) -> None:
        self.glfw.make_context_current(self.handle)

    def __exit__(self, *exc) -> None:
        pass

    def release(self) -> None:
        pass


class Window(Surface):
    """A GLFW window with an OpenGL 3.3 core context; ``fbo`` is its default framebuffer.

    The context is made through EGL when the platform offers it, so a window and offscreen EGL
    contexts live in one process (Mesa refuses a GLX context once EGL has been used: X's error
    handler would end the process); without EGL it falls back to the native API (GLX).
    Input arrives through GLFW callbacks set on ``handle`` (see :mod:`varteng.render.viewer`).
    """

    def __init__(self, size: tuple[int, int] = (960, 720), title: str = "varteng", visible: bool = True,
                 vsync: bool = False):
        import glfw

        w, h = check_size(size)
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise RenderError(f"no display (DISPLAY is not set); {DISPLAY_HELP}")
        glfw.set_error_callback(None)
        if not glfw.init():
            raise RenderError(f"GLFW cannot open display {os.environ.get('DISPLAY', '')!r}; {DISPLAY_HELP}")
        self.glfw = glfw
        self.handle = None
        handle, egl = None, True
        for api in (glfw.EGL_CONTEXT_API, glfw.NATIVE_CONTEXT_API):
            glfw.default_window_hints()
            glfw.window_hint(glfw.CONTEXT_CREATION_API, api)
            glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
            glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
            glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
            glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
            glfw.window_hint(glfw.VISIBLE, bool(visible))
            try:
                handle = glfw.create_window(w, h, title, None, None)
            except Exception:  # GLFWError: this API is not available here
                handle = None
            if handle:
                egl = api == glfw.EGL_CONTEXT_API
                break
        if not handle:
            glfw.terminate()
            raise RenderError(f"cannot open an OpenGL 3.3 window on display "
                              f"{os.environ.get('DISPLAY', '')!r}; {DISPLAY_HELP}")
        self.handle = handle
        glfw.make_context_current(handle)
        glfw.swap_interval(1 if vsync else 0)
        try:
            if egl:
                moderngl.init_context(loader=_GlfwLoader(glfw, handle))  # also moderngl's default context
                self.ctx = moderngl.get_context()
            else:
                self.ctx = moderngl.create_context(require=330)
        except Exception as e:
            glfw.destroy_window(handle)
            glfw.terminate()
            self.handle = None
            raise RenderError(f"cannot use the window's OpenGL context ({e}); {DISPLAY_HELP}") from None
        if self.ctx.version_code < 330:
            raise RenderError(f"the window's OpenGL is {self.ctx.version_code}, 330 is needed; {DISPLAY_HELP}")
        self.fbo = self.ctx.detect_framebuffer()

    @property
    def size(self) -> tuple[int, int]:
        return tuple(self.glfw.get_framebuffer_size(self.handle))  # type: ignore[return-value]

    def use(self) -> None:
        self.glfw.make_context_current(self.handle)

    def begin(self) -> moderngl.Framebuffer:
        """Make the window's context current and return its framebuffer, the viewport set to the
        window's current size: what to draw into this frame."""
        self.use()
        self.fbo.use()
        self.fbo.viewport = (0, 0, *self.size)
        return self.fbo

    @property
    def should_close(self) -> bool:
        return bool(self.glfw.window_should_close(self.handle))

    def close(self) -> None:
        self.glfw.set_window_should_close(self.handle, True)

    def swap(self) -> None:
        """Show the frame drawn and handle pending input events."""
        self.glfw.swap_buffers(self.handle)
        self.glfw.poll_events()

    def release(self) -> None:
        if self.handle is not None:
            self.ctx.release()
            self.glfw.destroy_window(self.handle)
            self.glfw.terminate()
            self.handle = None

    def __enter__(self) -> Window:
        return self

    def __exit__(self, *exc) -> None:
        self.release()
