"""Every interpolant against its formula, written out here independently, and the compiled
basis form (what clips evaluate) against the direct formula."""

import math

import numpy as np
import pytest

from varteng.runtime import interp

U = np.linspace(0.0, 1.0, 101)
V0, V1 = 0.2, 0.9


def test_step():
    got = interp.evaluate("step", U, V0, V1)
    assert np.all(got[:-1] == V0) and got[-1] == V1


def test_linear():
    np.testing.assert_allclose(interp.evaluate("linear", U, V0, V1), V0 + (V1 - V0) * U, rtol=0, atol=1e-15)


def test_sine_is_vart_ease():
    # V-ART: (sin((t + 1.5) pi) + 1) / 2
    want = [V0 + (V1 - V0) * (math.sin((u + 1.5) * math.pi) + 1) / 2 for u in U]
    np.testing.assert_allclose(interp.evaluate("ease-in_ease-out", U, V0, V1), want, atol=1e-15)
    assert interp.canonical("sine") == "ease-in_ease-out"


def test_range_sine():
    lo, hi = 0.25, 0.75
    want = [V0 + (V1 - V0) * (((math.sin((u + 1.5) * math.pi) + 1) / 2) * (hi - lo) + lo) for u in U]
    np.testing.assert_allclose(interp.evaluate("range_sine", U, V0, V1, lo=lo, hi=hi), want, atol=1e-15)
    np.testing.assert_allclose(interp.evaluate("range_sine", U, V0, V1), interp.evaluate("sine", U, V0, V1))


def test_hermite_basis_functions():
    m0, m1 = 0.7, -0.4
    want = [(2 * u**3 - 3 * u**2 + 1) * V0 + (u**3 - 2 * u**2 + u) * m0 + (-2 * u**3 + 3 * u**2) * V1
            + (u**3 - u**2) * m1 for u in U]
    np.testing.assert_allclose(interp.evaluate("hermite", U, V0, V1, m0=m0, m1=m1), want, atol=1e-14)
    # end tangents: numerical derivative at the ends matches m0, m1
    h = 1e-6
    d0 = (interp.hermite.value(h, V0, V1, m0, m1) - V0) / h
    d1 = (V1 - interp.hermite.value(1 - h, V0, V1, m0, m1)) / h
    assert abs(d0 - m0) < 1e-5 and abs(d1 - m1) < 1e-5


def test_catmull_rom_tangents_non_uniform():
    t = np.array([0.0, 0.5, 1.5, 2.0])
    v = np.array([0.1, 0.4, 0.3, 0.8])
    m = interp.catmull_rom.tangents(t, v)
    assert m[1] == pytest.approx((0.3 - 0.1) / (1.5 - 0.0))
    assert m[2] == pytest.approx((0.8 - 0.4) / (2.0 - 0.5))
    assert m[0] == pytest.approx((0.4 - 0.1) / 0.5)      # one-sided ends
    assert m[3] == pytest.approx((0.8 - 0.3) / 0.5)


def test_catmull_rom_uniform_is_the_classic_matrix_form():
    p = np.array([0.1, 0.4, 0.3, 0.8])
    t = np.arange(4.0)
    m = interp.catmull_rom.tangents(t, p)
    got = interp.evaluate("catmull-rom", U, p[1], p[2], m0=m[1], m1=m[2])
    # 0.5 * [1 u u^2 u^3] M [p0 p1 p2 p3]
    M = np.array([[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]], dtype=float)
    want = 0.5 * np.stack([np.ones_like(U), U, U**2, U**3], axis=1) @ M @ p
    np.testing.assert_allclose(got, want, atol=1e-14)


def test_catmull_rom_periodic_wraps():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    v = np.array([0.5, 0.8, 0.5, 0.2, 0.5])
    m = interp.catmull_rom.tangents(t, v, periodic=True)
    assert m[0] == pytest.approx((0.8 - 0.2) / 2.0) and m[-1] == m[0]


def test_tcb_formula_and_reduction_to_catmull_rom():
    t = np.array([0.0, 1.0, 3.0, 4.0])
    v = np.array([0.1, 0.5, 0.2, 0.6])
    T, C, B = 0.3, -0.2, 0.4
    s_in, s_out = interp.tcb.tangents(t, v, T, C, B)
    k = 1
    a, b = v[k] - v[k - 1], v[k + 1] - v[k]
    di, do = t[k] - t[k - 1], t[k + 1] - t[k]
    d_out = (1 - T) * (1 + C) * (1 + B) / 2 * a + (1 - T) * (1 - C) * (1 - B) / 2 * b
    d_in = (1 - T) * (1 - C) * (1 + B) / 2 * a + (1 - T) * (1 + C) * (1 - B) / 2 * b
    assert s_out[k] == pytest.approx(d_out * 2 * do / (di + do) / do)
    assert s_in[k] == pytest.approx(d_in * 2 * di / (di + do) / di)
    z_in, z_out = interp.tcb.tangents(t, v)
    cr = interp.catmull_rom.tangents(t, v)
    np.testing.assert_allclose(z_in, cr, atol=1e-15)
    np.testing.assert_allclose(z_out, cr, atol=1e-15)


def test_tcb_tension_one_flattens():
    t = np.arange(4.0)
    v = np.array([0.1, 0.5, 0.2, 0.6])
    s_in, s_out = interp.tcb.tangents(t, v, tension=1.0)
    assert np.all(s_in == 0) and np.all(s_out == 0)


def test_bezier_against_parametric_curve():
    x1, y1, x2, y2 = 0.1, 0.95, 0.6, 0.1
    s = np.linspace(0, 1, 57)
    bx = 3 * (1 - s) ** 2 * s * x1 + 3 * (1 - s) * s**2 * x2 + s**3
    by = (1 - s) ** 3 * V0 + 3 * (1 - s) ** 2 * s * y1 + 3 * (1 - s) * s**2 * y2 + s**3 * V1
    got = interp.evaluate("bezier", bx, V0, V1, x1=x1, y1=y1, x2=x2, y2=y2)
    np.testing.assert_allclose(got, by, atol=1e-10)


def test_bezier_third_handles_on_the_chord_is_linear():
    d = V1 - V0
    got = interp.evaluate("bezier", U, V0, V1, x1=1 / 3, y1=V0 + d / 3, x2=2 / 3, y2=V0 + 2 * d / 3)
    np.testing.assert_allclose(got, V0 + (V1 - V0) * U, atol=1e-10)


@pytest.mark.parametrize("kind,kw", [
    ("step", {}), ("linear", {}), ("sine", {}), ("range_sine", {"lo": 0.1, "hi": 0.8}),
    ("hermite", {"m0": 0.3, "m1": -1.2}), ("catmull-rom", {"m0": 0.5, "m1": 0.1}),
    ("tcb", {"m0": -0.2, "m1": 0.9}),
])
def test_basis_coefficients_match_formula(kind, kw):
    name = interp.canonical(kind)
    mod = interp.MODULES[name]
    c = mod.coefficients(V0, V1, *kw.values())
    got = interp.from_coefficients(c, U[:-1])
    want = interp.evaluate(kind, U[:-1], V0, V1, **kw)
    np.testing.assert_allclose(got, want, atol=1e-14)


def test_unknown_kind():
    with pytest.raises(ValueError):
        interp.evaluate("cubic-wobble", U, 0, 1)
