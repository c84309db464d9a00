"""Label passes for datasets: per pixel, which body and which joint's part covers it and how far it
is from the camera, drawn with the same joint matrices and camera as the RGB frame; and the
camera's intrinsics and extrinsics in the OpenCV convention.

OpenCV convention (what ``K`` and ``world_to_camera`` mean here and in a dataset's labels):
the camera looks down its +z axis, x points right in the image and y down; a camera-space point
(x, y, z) lands at pixel ``u = fx x / z + cx``, ``v = fy y / z + cy`` with (0, 0) the *centre* of
the top-left pixel, so a point at (u, v) is drawn in the pixel of row ``round(v)``, column
``round(u)``. varteng's view matrix is OpenGL's (x right, y up, looking down -z): the two differ
by a flip of y and z, done in :func:`world_to_camera`.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from ..errors import RenderError
from . import glmath
from .camera import OrbitCamera
from .meshes import BodyMesh
from .programs import load_program

TEX_WIDTH = 1024  # the renderer's matrix-texture layout: 4 texels a matrix, 1024 texels a row
GL_TO_CV = np.diag([1.0, -1.0, -1.0, 1.0])


def fovy_for_focal(focal_mm: float, sensor_width_mm: float, size: tuple[int, int]) -> float:
    """Vertical field of view (degrees) of a lens of ``focal_mm`` on a sensor ``sensor_width_mm``
    wide (fitted to the image width) for an image of ``size`` (width, height) pixels."""
    w, h = size
    fx = focal_mm / sensor_width_mm * w
    return math.degrees(2.0 * math.atan(h / 2.0 / fx))


def intrinsics(camera: OrbitCamera, size: tuple[int, int]) -> np.ndarray:
    """The (3, 3) OpenCV intrinsic matrix K of ``camera`` drawn at ``size`` (width, height)
    pixels: square pixels, fx = fy = (height / 2) / tan(fovy / 2), principal point at the image
    centre ((w - 1) / 2, (h - 1) / 2) in pixel-centre coordinates."""
    w, h = size
    f = (h / 2.0) / math.tan(math.radians(camera.fovy) / 2.0)
    return np.array([[f, 0.0, (w - 1) / 2.0], [0.0, f, (h - 1) / 2.0], [0.0, 0.0, 1.0]])


def world_to_camera(camera: OrbitCamera) -> np.ndarray:
    """(4, 4) world (metres, Y up) → OpenCV camera space (x right, y down, z forward) of ``camera``."""
    return GL_TO_CV @ camera.view()


def project(K: np.ndarray, points_camera: np.ndarray) -> np.ndarray:
    """Pixel coordinates (..., 2) of OpenCV camera-space ``points_camera`` (..., 3) through ``K``
    (points behind the camera come out mirrored: check z > 0)."""
    p = np.asarray(points_camera, dtype=np.float64)
    z = p[..., 2:3]
    z = np.where(np.abs(z) < 1e-12, 1e-12, z)
    uv = p[..., :2] / z
    return np.stack([K[0, 0] * uv[..., 0] + K[0, 2], K[1, 1] * uv[..., 1] + K[1, 2]], axis=-1)


class LabelPass:
    """Draws the id + depth image of bodies of one mesh into its own framebuffer of ``ctx``.

    ``mesh`` the body mesh the RGB pass drew (a renderer's ``meshes[0]``, without LOD switching,
    so the two rasterise the same triangles), ``n_joints`` its skeleton's joints. Ids are
    ``body * (n_joints + 1) + slot + 1`` with slot n_joints the body's fixed root frame; 0 is
    the background.
    """

    def __init__(self, ctx: moderngl.Context, mesh: BodyMesh, n_joints: int):
        self.ctx = ctx
        ctx.__enter__()
        self.n_joints = int(n_joints)
        self.slots = self.n_joints + 1
        self.prog = load_program(ctx, "labels")
        self._objs: list = [self.prog]
        v = np.zeros(len(mesh.positions), dtype=[("p", "f4", 3), ("j", "i4")])
        v["p"], v["j"] = mesh.positions, mesh.joints
        self.vbo = self._keep(ctx.buffer(v.tobytes() or b"\0" * 16))
        self.ibo = self._keep(ctx.buffer(mesh.indices.astype(np.uint32).tobytes() or b"\0" * 12))
        self.n_triangles = mesh.n_triangles
        self._n = 0
        self._fbo = None
        self._fbo_objs: list = []
        self._per_body: list = []

    def _keep(self, obj):
        self._objs.append(obj)
        return obj

    def _bodies(self, n: int) -> None:
        if n == self._n:
            return
        for o in self._per_body:
            o.release()
        rows = math.ceil(n * self.slots * 4 / TEX_WIDTH)
        if rows > self.ctx.info.get("GL_MAX_TEXTURE_SIZE", 16384):
            raise RenderError(f"{n} bodies of {self.n_joints} joints do not fit one matrix texture")
        self._staging_flat = np.zeros(rows * TEX_WIDTH * 4, dtype=np.float32)
        self._staging = self._staging_flat[: n * self.slots * 16].reshape(n, self.slots, 4, 4)
        self.tex = self.ctx.texture((TEX_WIDTH, rows), 4, dtype="f4")
        self.tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        inst = self.ctx.buffer(np.arange(n, dtype=np.int32).tobytes())
        self.vao = self.ctx.vertex_array(self.prog, [(self.vbo, "3f 1i", "in_pos", "in_joint"),
                                                     (inst, "1i/i", "in_body")],
                                         index_buffer=self.ibo, index_element_size=4)
        self._per_body = [self.tex, inst, self.vao]
        self._n = n

    def _target(self, size: tuple[int, int]):
        if self._fbo is None or tuple(self._fbo.size) != tuple(size):
            for o in self._fbo_objs:
                o.release()
            color = self.ctx.renderbuffer(size, 2, dtype="f4")
            depth = self.ctx.depth_renderbuffer(size)
            self._fbo = self.ctx.framebuffer([color], depth)
            self._fbo_objs = [self._fbo, color, depth]
        return self._fbo

    def draw(self, placed: np.ndarray, placement: np.ndarray, view: np.ndarray, view_proj: np.ndarray,
             size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """Draw and read back the labels of bodies at ``placed`` (n, J, 4, 4) world matrices with
        fixed root frames ``placement`` (n, 4, 4), seen through ``view`` and ``view_proj`` (4, 4)
        (a renderer's last ``camera.view()`` and ``view_proj``), at ``size`` (width, height).

        Returns ``ids`` (H, W) uint16 (see the class doc; the caller keeps ids below 65536) and
        ``depth`` (H, W) float32 (a read-only view), the camera z in metres of the nearest surface
        (0 where there is none), top row first."""
        ctx = self.ctx
        ctx.__enter__()
        placed = np.asarray(placed, dtype=np.float64)
        n = len(placed)
        self._bodies(n)
        glmath.columns_into(self._staging[:, : self.n_joints], placed)
        glmath.columns_into(self._staging[:, self.n_joints], np.asarray(placement, dtype=np.float64))
        self.tex.write(self._staging_flat)
        fbo = self._target(tuple(int(s) for s in size))
        fbo.use()
        fbo.viewport = (0, 0, *fbo.size)
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        ctx.depth_func = "<"
        self.tex.use(0)
        self.prog["u_mats"].value = 0
        self.prog["u_slots"].value = self.slots
        self.prog["u_viewproj"].write(glmath.to_gl(view_proj))
        self.prog["u_view"].write(glmath.to_gl(view))
        if self.n_triangles:
            self.vao.render(moderngl.TRIANGLES, instances=n)
        w, h = fbo.size
        data = np.frombuffer(fbo.read(components=2, dtype="f4"), dtype=np.float32).reshape(h, w, 2)[::-1]
        return data[..., 0].astype(np.uint16), data[..., 1]

    def release(self) -> None:
        self.ctx.__enter__()
        for o in self._per_body + self._fbo_objs + self._objs:
            o.release()
        self._per_body, self._fbo_objs, self._objs = [], [], []
        self._fbo, self._n = None, 0
