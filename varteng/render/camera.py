"""An orbit camera: a target point, azimuth, elevation and distance, with a perspective lens.

Azimuth 0 looks at the body's front (the eye on +Z, bodies face +Z); positive azimuth moves the
eye counter-clockwise seen from above, towards +X (the body's left). Elevation is the angle above
the horizon. Angles are degrees, lengths metres.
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
        return glmath.look_at(self.eye, self.target, (0.0, 1.0, 0.0))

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
        self.distance = max(float(need.max()), r * 1.05, 1e-3)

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
