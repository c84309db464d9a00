"""Unit shapes (sphere, cylinder, box) as triangle meshes, generated once per tessellation and
cached; triangles wind counter-clockwise seen from outside. Used by the renderer
(:mod:`varteng.render.meshes`) and by exporters (a V-ART sphere or cylinder has no triangles of
its own)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np


@dataclass
class Shape:
    """Unit geometry: ``positions``/``normals`` (V, 3) float64, ``indices`` (T, 3) uint32."""

    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray


@lru_cache(maxsize=32)
def unit_sphere(slices: int, stacks: int) -> Shape:
    """Sphere of radius 1 at the origin: a UV sphere with single poles (slices ≥ 3, stacks ≥ 2)."""
    rings = []
    for i in range(1, stacks):
        phi = math.pi * i / stacks
        for k in range(slices):
            th = 2 * math.pi * k / slices
            rings.append((math.sin(phi) * math.cos(th), math.cos(phi), -math.sin(phi) * math.sin(th)))
    P = np.array([(0.0, 1.0, 0.0), *rings, (0.0, -1.0, 0.0)])
    top, bottom = 0, len(P) - 1
    tris = []

    def ring(i, k):  # vertex of ring i (0-based) at slice k
        return 1 + i * slices + (k % slices)

    for k in range(slices):
        tris.append((top, ring(0, k), ring(0, k + 1)))
        tris.append((bottom, ring(stacks - 2, k + 1), ring(stacks - 2, k)))
    for i in range(stacks - 2):
        for k in range(slices):
            a, b, c, d = ring(i, k), ring(i, k + 1), ring(i + 1, k), ring(i + 1, k + 1)
            tris += [(a, c, b), (b, c, d)]
    return Shape(P, P.copy(), np.asarray(tris, dtype=np.uint32))


@lru_cache(maxsize=32)
def unit_cylinder(slices: int, caps: bool) -> Shape:
    """Cylinder of radius 1 along +Z from z = 0 to z = 1 (V-ART's, i.e. GLU's, cylinder), with
    flat-shaded caps when ``caps``."""
    th = 2 * np.pi * np.arange(slices) / slices
    x, y = np.cos(th), np.sin(th)
    side_n = np.stack([x, y, np.zeros(slices)], 1)
    P = [np.stack([x, y, np.zeros(slices)], 1), np.stack([x, y, np.ones(slices)], 1)]
    N = [side_n, side_n]
    k = np.arange(slices)
    k1 = (k + 1) % slices
    tris = [np.stack([k, k1, slices + k], 1), np.stack([k1, slices + k1, slices + k], 1)]
    n = 2 * slices
    if caps:
        for z, sign in ((0.0, -1.0), (1.0, 1.0)):
            P.append(np.stack([x, y, np.full(slices, z)], 1))
            N.append(np.tile([0.0, 0.0, sign], (slices, 1)))
            fan = np.stack([np.zeros(slices - 2, int), np.arange(1, slices - 1), np.arange(2, slices)], 1) + n
            tris.append(fan if sign > 0 else fan[:, ::-1])
            n += slices
    return Shape(np.concatenate(P), np.concatenate(N), np.concatenate(tris).astype(np.uint32))


@lru_cache(maxsize=4)
def unit_box() -> Shape:
    """Cube from -1 to 1 on each axis, flat-shaded (24 vertices, 12 triangles)."""
    P: list[np.ndarray] = []
    N: list[np.ndarray] = []
    T: list[tuple[int, int, int]] = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(n, u)
            base = len(P)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                P.append(n + a * u + b * v)
                N.append(n)
            T += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return Shape(np.array(P), np.array(N), np.array(T, dtype=np.uint32))
