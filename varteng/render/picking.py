"""ID-buffer picking: which joint's geometry is under a pixel of the 3D view.

After the renderer has drawn a frame, :meth:`Picker.pick` draws the body mesh once more into a
one-channel float framebuffer, each fragment writing its joint slot + 1, with the same matrices
(the renderer's matrix texture) and the same camera (``renderer.view_proj``), and reads the pixel.

It belongs to the renderer (it reads its full-detail mesh buffers and matrix texture) and is
reached through :meth:`Renderer.pick` or a :class:`Picker` of one's own; the shaders are
``shaders/pick.*.glsl``.
"""

from __future__ import annotations

import moderngl
import numpy as np

from .glmath import to_gl
from .programs import load_program


class Picker:
    """Picks joints of body 0 drawn by ``renderer`` (a :class:`varteng.render.Renderer`)."""

    def __init__(self, renderer):
        self.r = renderer
        ctx = renderer.ctx
        self.ctx = ctx
        ctx.__enter__()
        self.prog = load_program(ctx, "pick")
        vbo, ibo = renderer.mesh_buffers[0]
        # the body's vertex layout: 3f position, 3f normal, 3f colour, 1i joint (40 bytes)
        self.vao = ctx.vertex_array(self.prog, [(vbo, "3f 24x 1i", "in_pos", "in_joint")], index_buffer=ibo,
                                    index_element_size=4)
        self._fbo = None
        self._objs: list = []

    def _target(self, size: tuple[int, int]):
        if self._fbo is None or tuple(self._fbo.size) != tuple(size):
            for o in self._objs:
                o.release()
            color = self.ctx.renderbuffer(size, 1, dtype="f4")
            depth = self.ctx.depth_renderbuffer(size)
            self._fbo = self.ctx.framebuffer([color], depth)
            self._objs = [self._fbo, color, depth]
        return self._fbo

    def id_image(self, size: tuple[int, int]) -> np.ndarray:
        """(H, W) int array of joint index + 1 per pixel (0: nothing), top row first, for a view of
        ``size`` (width, height) pixels drawn with the renderer's last camera."""
        fbo = self._draw(size)
        w, h = size
        data = np.frombuffer(fbo.read(components=1, dtype="f4"), dtype=np.float32).reshape(h, w)
        return np.rint(data[::-1]).astype(np.int64)

    def _draw(self, size):
        self.ctx.__enter__()  # our context, whichever was current (see Renderer.draw)
        fbo = self._target(tuple(int(s) for s in size))
        prev = self.ctx.fbo
        fbo.use()
        fbo.viewport = (0, 0, *fbo.size)
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        self.r.matrices.use(0)
        self.prog["u_mats"].value = 0
        self.prog["u_slots"].value = self.r.slots
        self.prog["u_body"].value = 0
        self.prog["u_viewproj"].write(to_gl(self.r.view_proj))
        self.vao.render(moderngl.TRIANGLES)
        if prev is not None:
            prev.use()
        return fbo

    def pick(self, x: float, y: float, size: tuple[int, int]) -> int | None:
        """The joint index under pixel (``x``, ``y``) (from the view's top-left corner) of a view of
        ``size`` pixels, or None for the background or the body's fixed parts."""
        w, h = (int(s) for s in size)
        xi, yi = int(x), int(y)
        if not (0 <= xi < w and 0 <= yi < h):
            return None
        fbo = self._draw((w, h))
        v = np.frombuffer(fbo.read(viewport=(xi, h - 1 - yi, 1, 1), components=1, dtype="f4"), np.float32)
        j = int(round(float(v[0]))) - 1
        return j if 0 <= j < self.r.n_joints else None

    def release(self) -> None:
        self.ctx.__enter__()
        for o in self._objs + [self.vao, self.prog]:
            o.release()
        self._objs = []
        self._fbo = None


def project(view_proj: np.ndarray, points: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Pixel positions (..., 2) from the top-left corner of world ``points`` (..., 3) in a view of
    ``size`` pixels with the (4, 4) ``view_proj`` matrix (column vectors)."""
    p = np.asarray(points, dtype=np.float64)
    h = np.concatenate([p, np.ones(p.shape[:-1] + (1,))], axis=-1) @ np.asarray(view_proj).T
    ndc = h[..., :2] / h[..., 3:4]
    w, ht = size
    return np.stack([(ndc[..., 0] + 1) / 2 * w, (1 - ndc[..., 1]) / 2 * ht], axis=-1)


def unproject(view_proj: np.ndarray, x: float, y: float, depth_point: np.ndarray,
              size: tuple[int, int]) -> np.ndarray:
    """The world point under pixel (``x``, ``y``) at the depth of ``depth_point`` (3,): where a
    dragged point moves in the plane facing the camera."""
    vp = np.asarray(view_proj, dtype=np.float64)
    w, h = size
    c = vp @ np.append(np.asarray(depth_point, dtype=np.float64), 1.0)
    z = c[2] / c[3]
    ndc = np.array([2 * x / w - 1, 1 - 2 * y / h, z, 1.0])
    p = np.linalg.solve(vp, ndc)
    return p[:3] / p[3]
