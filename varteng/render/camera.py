"""Cameras: an orbit camera (a target point, azimuth, elevation and distance, with a perspective
lens) and a host's own view and projection matrices (:class:`MatrixCamera`).

Azimuth 0 looks at the body's front (the eye on +Z, bodies face +Z); positive azimuth moves the
eye counter-clockwise seen from above, towards +X (the body's left). Elevation is the angle above
the horizon. Angles are degrees, lengths metres.

A following camera is an :class:`OrbitCamera` whose ``target`` is set every frame (e.g. to a body's
root position, :meth:`OrbitCamera.follow`): the renderer's floor grid is fixed in the world and
its visible patch follows the camera, so a body walking away keeps a floor under it.

Both cameras answer :meth:`key`, a tuple that changes exactly when the picture's camera does: the
renderer keeps its matrices, culling and cached floor while it stays the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import VartengError
from . import glmath


@dataclass
class OrbitCamera:
    """``target`` (3,) metres; ``azimuth``/``elevation`` degrees; ``distance`` metres from the
    target; ``fovy`` vertical field of view in degrees."""

    target: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    azimuth: float = 30.0
    elevation: float = 15.0
    distance: float = 4.0
    fovy: float = 40.0

    @property
    def eye(self) -> np.ndarray:
        """The eye position (3,) in metres."""
        az, el = math.radians(self.azimuth), math.radians(self.elevation)
        d = np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
        return np.asarray(self.target, dtype=np.float64) + self.distance * d

    def view(self) -> np.ndarray:
        """(4, 4) world → eye matrix."""
        return glmath.look_at_into(np.empty((4, 4)), self.eye, np.asarray(self.target, dtype=np.float64))

    def key(self) -> tuple:
        """The camera's state as a tuple of floats: equal tuples give equal pictures."""
        t = self.target
        return (float(t[0]), float(t[1]), float(t[2]), float(self.azimuth), float(self.elevation),
                float(self.distance), float(self.fovy))

    def follow(self, point, height: float | None = None) -> None:
        """Aim at ``point`` (3,) metres, keeping angles and distance (call it every frame to follow a
        walking body); ``height`` replaces the point's Y (e.g. chest height above a root on the floor)."""
        p = np.array(point, dtype=np.float64).reshape(3)
        if height is not None:
            p[1] = float(height)
        if not np.isfinite(p).all():
            raise VartengError(f"camera target {p.tolist()} is not finite")
        self.target = p

    def clip_range(self, radius: float) -> tuple[float, float]:
        """Near and far planes enclosing a scene of ``radius`` metres around the target."""
        far = self.distance + max(radius, 1.0) * 4.0
        near = max(far * 1e-4, min(0.05, self.distance * 0.1), (self.distance - radius * 3.0) * 0.5)
        return near, far

    def projection(self, aspect: float, radius: float = 2.0) -> np.ndarray:
        near, far = self.clip_range(radius)
        return glmath.perspective(self.fovy, aspect, near, far)

    # -- interaction ----------------------------------------------------------------------------
    def orbit(self, d_azimuth: float, d_elevation: float) -> None:
        """Turn around the target by degrees; elevation stays within ±89°."""
        self.azimuth = (self.azimuth + d_azimuth) % 360.0
        self.elevation = float(np.clip(self.elevation + d_elevation, -89.0, 89.0))

    def pan(self, dx: float, dy: float) -> None:
        """Move the target in the view plane by fractions of the view height (dx right, dy up)."""
        v = self.view()
        right, up = v[0, :3], v[1, :3]
        h = 2.0 * self.distance * math.tan(math.radians(self.fovy) / 2)
        self.target = np.asarray(self.target, dtype=np.float64) + (dx * right + dy * up) * h

    def zoom(self, factor: float) -> None:
        """Multiply the distance by ``factor`` (< 1 moves closer)."""
        self.distance = float(np.clip(self.distance * factor, 1e-3, 1e6))

    def frame(self, lo, hi, aspect: float = 4 / 3, margin: float = 1.1) -> None:
        """Aim at the centre of the box ``lo``..``hi`` (3,) and set the distance at which all eight
        corners are in view (both fields of view, ``margin`` to spare), keeping the angles."""
        lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
        self.target = (lo + hi) / 2
        self.distance = self.fit_distance(lo, hi, aspect, margin)

    def fit_distance(self, lo, hi, aspect: float = 4 / 3, margin: float = 1.1) -> float:
        """The distance (metres) from the current target, at the current angles, at which all eight
        corners of the box ``lo``..``hi`` (3,) are in view with ``margin`` to spare."""
        lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
        keep = self.distance
        self.distance = 1.0
        v = self.view()
        right, up, back = v[0, :3], v[1, :3], v[2, :3]
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])])
        rel = corners - self.target
        tan_h = math.tan(math.radians(self.fovy) / 2) / margin
        tan_w = tan_h * aspect
        # a corner at (x, y) across the view and z towards the eye fits when |x| <= (d - z) tan_w
        need = np.maximum(np.abs(rel @ right) / tan_w, np.abs(rel @ up) / tan_h) + rel @ back
        r = max(float(np.linalg.norm(hi - lo)) / 2, 1e-3)
        self.distance = keep
        return max(float(need.max()), r * 1.05, 1e-3)

    # -- construction ---------------------------------------------------------------------------
    @classmethod
    def from_look(cls, position, target, fovy: float = 40.0) -> OrbitCamera:
        """The orbit camera seeing from ``position`` to ``target`` (a scene file's camera)."""
        p, t = np.asarray(position, dtype=np.float64), np.asarray(target, dtype=np.float64)
        d = p - t
        dist = float(np.linalg.norm(d))
        if dist < 1e-9:
            raise VartengError("camera position and target coincide")
        el = math.degrees(math.asin(np.clip(d[1] / dist, -1.0, 1.0)))
        az = math.degrees(math.atan2(d[0], d[2]))
        return cls(target=t, azimuth=az, elevation=el, distance=dist, fovy=fovy)

    @classmethod
    def parse(cls, text: str) -> tuple[float, float, float | None]:
        """``"AZ,EL,DIST"`` (degrees, degrees, metres; DIST may be empty or omitted to keep framing)."""
        parts = [s.strip() for s in text.split(",")]
        try:
            if len(parts) not in (2, 3):
                raise ValueError
            az, el = float(parts[0]), float(parts[1])
            dist = float(parts[2]) if len(parts) == 3 and parts[2] else None
        except ValueError:
            raise VartengError(f"bad camera '{text}': expected AZ,EL,DIST in degrees and metres, "
                               "e.g. 30,15,4") from None
        if dist is not None and not dist > 0 or not all(map(math.isfinite, (az, el))):
            raise VartengError(f"bad camera '{text}': distance must be > 0 and angles finite")
        return az, el, dist


class MatrixCamera:
    """A host application's camera: its own ``view`` (world → eye) and ``projection`` (eye → clip)
    matrices, passed to :meth:`Renderer.draw(..., camera=...) <varteng.render.Renderer.draw>`.

    Each is a (4, 4) array acting on column vectors (``projection @ view @ [x, y, z, 1]``, the
    translation in the last column: the matrices as OpenGL's documentation writes them), or 16
    numbers in OpenGL's column-major memory order (glm's ``value_ptr``, three.js ``elements``,
    what ``glUniformMatrix4fv`` reads). A (4, 4) view whose translation sits in the last row (pyrr,
    or a column-major buffer reshaped in C order) is refused with a hint to transpose it.
    """

    def __init__(self, view, projection):
        self.view_matrix = _matrix(view, "view")
        self.projection_matrix = _matrix(projection, "projection")
        v = self.view_matrix
        if not np.allclose(v[3], (0.0, 0.0, 0.0, 1.0), atol=1e-6):
            raise VartengError("camera view matrix: the last row must be 0 0 0 1 (column vectors); "
                               "it looks transposed (translation in the last row): pass view.T")
        if abs(np.linalg.det(v[:3, :3])) < 1e-12:
            raise VartengError("camera view matrix is singular")
        self._key = (v.tobytes(), self.projection_matrix.tobytes())
        inv = np.linalg.inv(v)
        self.eye = inv[:3, 3].copy()
        back = v[2, :3]
        #: azimuth (degrees) of the eye around the target, as an OrbitCamera's: turns the default lights
        self.azimuth = math.degrees(math.atan2(back[0], back[2]))
        self.fovy = math.degrees(2 * math.atan(1 / self.projection_matrix[1, 1])) \
            if abs(self.projection_matrix[1, 1]) > 1e-12 else 40.0

    def view(self) -> np.ndarray:
        """The (4, 4) world → eye matrix given."""
        return self.view_matrix

    def projection(self, aspect: float = 4 / 3, radius: float = 2.0) -> np.ndarray:
        """The (4, 4) projection given (``aspect`` and ``radius`` are the host's business)."""
        return self.projection_matrix

    def key(self) -> tuple:
        return self._key


def _matrix(m, name: str) -> np.ndarray:
    try:
        a = np.asarray(m, dtype=np.float64)
    except (TypeError, ValueError):
        raise VartengError(f"camera {name} matrix: expected a (4, 4) array or 16 numbers") from None
    if a.shape == (16,):
        a = glmath.from_gl(a)
    elif a.shape != (4, 4):
        raise VartengError(f"camera {name} matrix has shape {a.shape}: expected (4, 4) or 16 numbers "
                           "in column-major order")
    if not np.isfinite(a).all():
        raise VartengError(f"camera {name} matrix contains NaN or infinity")
    return a.copy()
