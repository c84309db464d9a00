"""Interpolants: small pure functions over arrays, one per file, behind one :func:`evaluate`.

Every interpolant maps a segment between two keys, ``(t0, v0)`` → ``(t1, v1)``, and the local
parameter ``u = (t - t0) / (t1 - t0)`` in [0, 1], to a value. Arrays broadcast (any leading
shape). Each module has ``value(u, v0, v1, ...)``, the formula itself, and all but Bézier have
``coefficients(v0, v1, ...)``: the same curve as five numbers against the shared basis
:func:`basis` ``[1, u, u², u³, E(u)]`` with ``E(u) = (1 - cos πu) / 2``. Compiled clips store those
coefficients, so one matrix product evaluates any mix of step, linear, sine, range_sine, Hermite,
Catmull-Rom and TCB segments; Bézier segments (handles in time as well as value) need a solve for
the curve parameter and go through :func:`bezier.value`.

Types and their names in files: ``step``, ``linear``, ``ease-in_ease-out`` (also ``sine``),
``range_sine``, ``hermite``, ``catmull-rom``, ``tcb``, ``bezier``.
"""

from __future__ import annotations

import numpy as np

from . import bezier, catmull_rom, hermite, linear, range_sine, sine, step, tcb

N_BASIS = 5

# name in files → canonical name
ALIASES = {
    "step": "step", "constant": "step",
    "linear": "linear",
    "ease-in_ease-out": "ease-in_ease-out", "ease_in_ease_out": "ease-in_ease-out",
    "sine": "ease-in_ease-out", "ease": "ease-in_ease-out",
    "range_sine": "range_sine", "range-sine": "range_sine", "ranged": "range_sine",
    "hermite": "hermite",
    "catmull-rom": "catmull-rom", "catmull_rom": "catmull-rom", "catmullrom": "catmull-rom",
    "tcb": "tcb", "kochanek-bartels": "tcb",
    "bezier": "bezier",
}
TYPES = ("step", "linear", "ease-in_ease-out", "range_sine", "hermite", "catmull-rom", "tcb", "bezier")
CODES = {name: i for i, name in enumerate(TYPES)}
# types whose tangents at a key come from the neighbouring keys or key attributes
TANGENT_TYPES = ("hermite", "catmull-rom", "tcb")

MODULES = {
    "step": step, "linear": linear, "ease-in_ease-out": sine, "range_sine": range_sine,
    "hermite": hermite, "catmull-rom": catmull_rom, "tcb": tcb, "bezier": bezier,
}


def canonical(name: str) -> str | None:
    """The canonical type name of ``name`` as a file writes it, or None if it is not one."""
    return ALIASES.get(str(name).strip().lower())


def ease(u: np.ndarray) -> np.ndarray:
    """V-ART's sine ease ``(sin((u + 1.5) π) + 1) / 2``, written ``(1 - cos πu) / 2``."""
    return 0.5 - 0.5 * np.cos(np.pi * np.asarray(u, dtype=np.float64))


def basis(u: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """(..., 5) basis ``[1, u, u², u³, E(u)]`` of ``u`` (...)."""
    u = np.asarray(u, dtype=np.float64)
    if out is None:
        out = np.empty(u.shape + (N_BASIS,))
    out[..., 0] = 1.0
    out[..., 1] = u
    np.multiply(u, u, out=out[..., 2])
    np.multiply(out[..., 2], u, out=out[..., 3])
    np.cos(np.pi * u, out=out[..., 4])
    out[..., 4] *= -0.5
    out[..., 4] += 0.5
    return out


def from_coefficients(coef: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Value of basis coefficients ``coef`` (..., 5) at ``u`` (...)."""
    return np.einsum("...k,...k->...", np.asarray(coef, dtype=np.float64), basis(u))


def evaluate(kind: str, u, v0, v1, **params) -> np.ndarray:
    """Value of interpolant ``kind`` between ``v0`` and ``v1`` at ``u`` in [0, 1] (clipped).

    ``params`` by kind: ``range_sine``: ``lo``, ``hi`` (default 0, 1); ``hermite``,
    ``catmull-rom``, ``tcb``: ``m0``, ``m1``, the out-tangent at the first key and the in-tangent at
    the second, in value per unit of ``u`` (slope × segment duration; for Catmull-Rom and TCB they
    come from :func:`catmull_rom.tangents` / :func:`tcb.tangents`); ``bezier``: ``x1, y1, x2, y2``,
    the two inner control points (x in units of ``u``, y in value units).
    """
    name = canonical(kind)
    if name is None:
        raise ValueError(f"unknown interpolation '{kind}' (known: {', '.join(TYPES)})")
    u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
    v0 = np.asarray(v0, dtype=np.float64)
    v1 = np.asarray(v1, dtype=np.float64)
    return MODULES[name].value(u, v0, v1, **params)


__all__ = ["ALIASES", "CODES", "MODULES", "N_BASIS", "TANGENT_TYPES", "TYPES", "basis", "bezier", "canonical",
           "catmull_rom", "ease", "evaluate", "from_coefficients", "hermite", "linear", "range_sine", "sine",
           "step", "tcb"]
