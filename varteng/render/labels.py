"""Labels for datasets: the camera's intrinsics and extrinsics in the OpenCV convention, and the
projection of camera-space points. (Per pixel, which body and which joint's part covers it and how
far it is from the camera come from the same draw as the image: ``Renderer(labels=True)``.)

OpenCV convention (what ``K`` and ``world_to_camera`` mean here and in a dataset's labels):
the camera looks down its +z axis, x points right in the image and y down; a camera-space point
(x, y, z) lands at pixel ``u = fx x / z + cx``, ``v = fy y / z + cy`` with (0, 0) the *centre* of
the top-left pixel, so a point at (u, v) is drawn in the pixel of row ``round(v)``, column
``round(u)``. varteng's view matrix is OpenGL's (x right, y up, looking down -z): the two differ
by a flip of y and z, done in :func:`world_to_camera`.
"""

from __future__ import annotations

import math

import numpy as np

from .camera import OrbitCamera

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
