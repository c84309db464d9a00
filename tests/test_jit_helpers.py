"""The numba helpers shared by the FK, tick and CCD kernels (varteng.scene._jit_helpers) against
their numpy references: sincos, the ease basis, the evoluta's Bézier, a DOF's rotation about its
pivot, affine products, loop-mode time mapping (also as the tick kernel compiles it, inlined in a
loop that fuses multiply-adds) and the segment search (also one step at a time for many times)."""

import numba
import numpy as np
import pytest

from varteng.runtime.clip import loop_time
from varteng.runtime.interp import basis
from varteng.scene import _jit_helpers as H


@numba.njit
def _sincos_all(x, short):
    c = np.empty_like(x)
    s = np.empty_like(x)
    for i in range(x.size):
        c[i], s[i] = H.sincos_f32(x[i]) if short else H.sincos(x[i])
    return c, s


@numba.njit
def _ease_all(u):
    out = np.empty_like(u)
    for i in range(u.size):
        out[i] = H.ease(u[i])
    return out


@numba.njit
def _loop_all(L, T, mode):
    out = np.empty_like(L)
    for i in range(L.size):
        out[i] = H.loop_time(L[i], T, mode)
    return out


@numba.njit(fastmath={"contract"})
def _loop_all_fused(L, T, mode):
    # as the tick kernel compiles it: inlined into a loop that lets LLVM fuse multiply-adds (and
    # vectorise); the remainder must stay numpy's bit for bit
    out = np.empty_like(L)
    for i in range(L.size):
        out[i] = H.loop_time(L[i], T, mode)
    return out


@numba.njit
def _segment_steps(start, t):
    # the tick kernel's search: each step for every time, then the last step
    lo = np.zeros(t.size, np.int64)
    m = start.size
    while m > 1:
        half = m >> 1
        for i in range(t.size):
            lo[i] = H.segment_step(start, lo[i], half, t[i])
        m -= half
    for i in range(t.size):
        lo[i] = H.segment_last(start, lo[i], t[i])
    return lo


@numba.njit
def _segment_all(start, t):
    out = np.empty(t.size, np.int64)
    for i in range(t.size):
        out[i] = H.segment(start, 0, start.size, t[i])
    return out


@numba.njit
def _dof(c, s, a, p, k, t):
    ra, rc, rs = H.rodrigues_rows(a[0], a[1], a[2])
    bx, by, bz = H.bezier3(k, t)
    u0, u1, u2, v0, v1, v2 = H.pivot_uv(a[0], a[1], a[2], p[0] + bx, p[1] + by, p[2] + bz)
    m = H.dof_affine(c, s, ra, rc, rs, u0, u1, u2, v0, v1, v2, 1.0)
    out = np.empty(12)
    for i in range(12):
        out[i] = m[i]
    return out


@numba.njit
def _mul(a, b):
    at = (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11])
    bt = (b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11])
    m = H.affine_mul(at, bt)
    out = np.empty(12)
    for i in range(12):
        out[i] = m[i]
    return out, H.transform_point(at, 0.3, -1.2, 2.0)


def test_sincos_matches_libm():
    x = np.concatenate([np.linspace(-40.0, 40.0, 20001), np.random.default_rng(0).uniform(-1e4, 1e4, 5000)])
    c, s = _sincos_all(x, False)
    # the two-part reduction by π/2 loses about 1e-16 · |x|: negligible for joint angles
    tol = 2e-15 + 2e-16 * np.abs(x)
    assert np.all(np.abs(c - np.cos(x)) <= tol) and np.all(np.abs(s - np.sin(x)) <= tol)
    # float32: within 2 ulps of 1 of the exact values of the float32 angles, joint angles and far
    x32 = np.linspace(-40.0, 40.0, 200001).astype(np.float32)
    c, s = _sincos_all(x32, True)
    assert c.dtype == s.dtype == np.float32
    exact = x32.astype(np.float64)
    np.testing.assert_allclose(c, np.cos(exact), rtol=0, atol=2.4e-7)
    np.testing.assert_allclose(s, np.sin(exact), rtol=0, atol=2.4e-7)


def test_ease_is_the_basis_function():
    u = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(_ease_all(u), basis(u)[:, 4], rtol=0, atol=1e-15)


@pytest.mark.parametrize("mode", ["once", "repeat", "ping-pong"])
@pytest.mark.parametrize("T", [1.1, 0.7, 1.0 / 3.0, 0.0])
def test_loop_time_matches_numpy(mode, T):
    L = np.concatenate([np.arange(-30, 2000) / 60.0, np.random.default_rng(1).uniform(0, 1e4, 3000)])
    code = {"once": H.ONCE, "repeat": H.REPEAT, "ping-pong": H.PING_PONG}[mode]
    np.testing.assert_array_equal(_loop_all(L, T, code), loop_time(L, T, mode))
    np.testing.assert_array_equal(_loop_all_fused(L, T, code), loop_time(L, T, mode))


def test_fmod_is_numpys_where_the_quotient_rounds_up():
    # times just below a whole number of periods: t / T rounds up to that number, the remainder
    # of the rounded quotient is negative and fmod_pos corrects it by one period (exactly)
    rng = np.random.default_rng(5)
    for T in (1.1, 1.0 / 3.0, 0.7, 1e-3, 12.345):
        k = rng.integers(1, 10**6, 3000).astype(np.float64)
        t = np.nextafter(k * T, 0.0)
        np.testing.assert_array_equal(_loop_all_fused(t, T, H.REPEAT), np.fmod(t, T))


def test_segment_is_searchsorted():
    rng = np.random.default_rng(2)
    for S in (1, 2, 3, 7, 10, 33):
        start = np.concatenate([[-np.inf], np.sort(rng.uniform(0, 2, S - 1))])
        t = np.concatenate([rng.uniform(-0.5, 2.5, 500), start[1:], [np.nan]])
        np.testing.assert_array_equal(_segment_all(start, t), np.searchsorted(start, t, side="right") - 1)
        np.testing.assert_array_equal(_segment_steps(start, t), np.searchsorted(start, t, side="right") - 1)


def test_dof_rotation_about_a_moving_pivot():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        p = rng.normal(size=3)
        k = rng.normal(size=(4, 3)) * 0.1
        t = rng.uniform()
        th = rng.uniform(-3, 3)
        m = _dof(np.cos(th), np.sin(th), a, p, k, t).reshape(3, 4)
        # Rodrigues' rotation about the axis through the pivot (centre + Bézier offset)
        K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        R = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
        u = 1 - t
        piv = p + u ** 3 * k[0] + 3 * u * u * t * k[1] + 3 * u * t * t * k[2] + t ** 3 * k[3]
        np.testing.assert_allclose(m[:, :3], R, atol=1e-14)
        np.testing.assert_allclose(m[:, 3], piv - R @ piv, atol=1e-14)
        # the pivot stays where it is
        np.testing.assert_allclose(m[:, :3] @ piv + m[:, 3], piv, atol=1e-14)


def test_affine_product_and_point():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=12), rng.normal(size=12)
    A, B = np.eye(4), np.eye(4)
    A[:3], B[:3] = a.reshape(3, 4), b.reshape(3, 4)
    m, pt = _mul(a, b)
    np.testing.assert_allclose(m, (A @ B)[:3].ravel(), atol=1e-14)
    np.testing.assert_allclose(pt, (A @ [0.3, -1.2, 2.0, 1.0])[:3], atol=1e-14)


def test_prefetch_changes_no_result_even_past_the_array_end():
    prefetch = H.prefetch

    @numba.njit
    def total(a, ahead):
        s = 0.0
        for i in range(a.size):
            prefetch(a, i + ahead)  # past the end near the loop's end: a hint, never a fault
            s += a[i]
        return s

    a = np.random.default_rng(3).normal(size=10_000)
    plain = 0.0
    for x in a:
        plain += x
    assert total(a, 0) == total(a, 64) == total(a, 1 << 20) == plain
