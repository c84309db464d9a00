"""The numba helpers the kernels share: forward kinematics (:mod:`varteng.scene._fk_jit`), the tick
(:mod:`varteng.runtime._tick_jit`) and CCD (:mod:`varteng.runtime.ik._ccd_jit`).

Every helper is ``@njit(inline="always")``: numba inlines it into the caller's IR before LLVM
sees it, so a loop over a block of bodies that calls one is still one straight loop body, which
LLVM vectorises as if the code were written out (a helper compiled apart and called in the loop
would not be). They take and return scalars and tuples of scalars (a 3×4 affine matrix is a
12-tuple, row-major: ``r00 r01 r02 t0 r10 r11 r12 t1 r20 r21 r22 t2``), so the caller chooses
the memory layout; arithmetic stays in the dtype of the arguments (float32 in, float32 out),
except where a docstring says float64.

The numpy code is the reference for each (``fk.forward_numpy``, ``Clip.sample``,
``loop_time``, ``ik.common``); the kernels' tests compare them.

Conventions: a DOF turns by the angle ``θ`` about the line through its pivot ``p`` along the
unit axis ``a``: ``R = aaᵀ + cos θ (I − aaᵀ) + sin θ K`` (K the cross-product matrix of a, rows
of 9 named ``ra``, ``rc``, ``rs``), ``t = p − R p = (1 − cos θ) u − sin θ v`` with
``u = p − a (a·p)`` and ``v = a × p``. An evoluta moves the pivot along the cubic Bézier of
its four control points (metres), by the DOF's normalised position.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

inline = numba.njit(inline="always", nogil=True, boundscheck=False, cache=True)
#: a helper whose rounding matters: a call, so that the caller's ``fastmath`` never applies to it
exact = numba.njit(nogil=True, boundscheck=False, cache=True)

# sin and cos of r in [-π/4, π/4]: Taylor to r^15 and r^16 (truncation below 1e-16)
_S1, _S2, _S3, _S4 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_S5, _S6, _S7 = -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0
_C1, _C2, _C3, _C4 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0
_C5, _C6, _C7, _C8 = -1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0, 1.0 / 20922789888000.0
_TWO_OVER_PI = 0.6366197723675814
_PIO2_HI = 1.5707963267948966          # π/2 in two parts (Cody and Waite)
_PIO2_LO = 6.123233995736766e-17

#: loop modes as the kernels number them
ONCE, REPEAT, PING_PONG = 0, 1, 2


# -- trigonometry ------------------------------------------------------------------------------

@inline
def _reduce(x):
    """``x`` (float64) → (r, quadrant): ``x = r + k π/2``, r in [-π/4, π/4], quadrant = k mod 4."""
    k = math.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    return r, int(k) & 3


@inline
def _quadrant(sr, cr, quad):
    sv = cr if quad & 1 else sr
    cv = sr if quad & 1 else cr
    return (-cv if (quad + 1) & 2 else cv), (-sv if quad & 2 else sv)


@inline
def sincos(x):
    """(cos x, sin x) of a float64 ``x`` without a libm call, branch-free so that a loop over
    bodies vectorises: reduction to [-π/4, π/4] by the nearest multiple of π/2, two Taylor
    polynomials (error below 1e-16 there), the quadrant picking and signing them. The two-part
    reduction adds an error of about 1e-16 · |x|: negligible for joint angles and ease
    parameters (|x| of a few radians)."""
    r, quad = _reduce(x)
    z = r * r
    sr = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * (_S6 + z * _S7))))))
    cr = 1.0 + z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * (_C6 + z * (_C7 + z * _C8)))))))
    return _quadrant(sr, cr, quad)


# the same in float32 (Cody and Waite's three-part π/2, Taylor to r^9 and r^10)
_F32 = np.float32
_F_TWO_OVER_PI, _F_HALF, _F_ONE = _F32(_TWO_OVER_PI), _F32(0.5), _F32(1.0)
_F_P1, _F_P2, _F_P3 = _F32(1.5703125), _F32(4.837512969970703125e-4), _F32(7.549789948768648e-8)
_F_S1, _F_S2, _F_S3, _F_S4 = _F32(_S1), _F32(_S2), _F32(_S3), _F32(_S4)
_F_C1, _F_C2, _F_C3, _F_C4, _F_C5 = _F32(_C1), _F32(_C2), _F32(_C3), _F32(_C4), _F32(_C5)


@inline
def sincos_f32(x):
    """(cos x, sin x) of a float32 ``x`` in float32 arithmetic (twice the lanes of
    :func:`sincos`), for the float32 FK: reduction by the nearest multiple of π/2 in three parts
    (exact products for |x| below 1e4), Taylor to r^9 and r^10 on [-π/4, π/4] (truncation below
    2e-9), the quadrants as :func:`sincos`. Error within a few float32 ulps of the exact values
    of ``x`` for joint angles (|x| of a few radians)."""
    k = np.floor(x * _F_TWO_OVER_PI + _F_HALF)
    r = ((x - k * _F_P1) - k * _F_P2) - k * _F_P3
    z = r * r
    sr = r + r * z * (_F_S1 + z * (_F_S2 + z * (_F_S3 + z * _F_S4)))
    cr = _F_ONE + z * (_F_C1 + z * (_F_C2 + z * (_F_C3 + z * (_F_C4 + z * _F_C5))))
    return _quadrant(sr, cr, int(k) & 3)


@inline
def ease(u):
    """The basis function ``E(u) = (1 − cos πu) / 2`` of the sine interpolants (float64)."""
    c, _ = sincos(np.pi * u)
    return c * -0.5 + 0.5


# -- a DOF about its pivot ---------------------------------------------------------------------

@inline
def bezier3(k, t):
    """(x, y, z) of the cubic Bézier with control points ``k`` (4, 3) at ``t`` in [0, 1]: the
    evoluta's offset of a DOF's pivot at normalised position ``t``."""
    u = 1.0 - t
    b0, b1, b2, b3 = u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t
    return (b0 * k[0, 0] + b1 * k[1, 0] + b2 * k[2, 0] + b3 * k[3, 0],
            b0 * k[0, 1] + b1 * k[1, 1] + b2 * k[2, 1] + b3 * k[3, 1],
            b0 * k[0, 2] + b1 * k[1, 2] + b2 * k[2, 2] + b3 * k[3, 2])


@inline
def pivot_uv(ax, ay, az, px, py, pz):
    """(u0, u1, u2, v0, v1, v2): ``u = p − a (a·p)``, ``v = a × p`` of pivot p about unit axis a."""
    ap = ax * px + ay * py + az * pz
    return px - ax * ap, py - ay * ap, pz - az * ap, ay * pz - az * py, az * px - ax * pz, ax * py - ay * px


@inline
def rodrigues_rows(ax, ay, az):
    """The rows of 9 ``ra`` = aaᵀ, ``rc`` = I − aaᵀ, ``rs`` = K of unit axis a (as FKPlan holds)."""
    ra = (ax * ax, ax * ay, ax * az, ay * ax, ay * ay, ay * az, az * ax, az * ay, az * az)
    rc = (1.0 - ra[0], -ra[1], -ra[2], -ra[3], 1.0 - ra[4], -ra[5], -ra[6], -ra[7], 1.0 - ra[8])
    rs = (0.0 * ax, -az, ay, az, 0.0 * ax, -ax, -ay, ax, 0.0 * ax)
    return ra, rc, rs


@inline
def dof_affine(c, s, ra, rc, rs, u0, u1, u2, v0, v1, v2, one):
    """The DOF's rotation about its pivot as a 12-tuple ``[R | t]``: ``R = ra + c rc + s rs``,
    ``t = (1 − c) u − s v`` (cosine ``c``, sine ``s``; u, v of :func:`pivot_uv`)."""
    t = one - c
    return (ra[0] + c * rc[0] + s * rs[0], ra[1] + c * rc[1] + s * rs[1], ra[2] + c * rc[2] + s * rs[2],
            t * u0 - s * v0,
            ra[3] + c * rc[3] + s * rs[3], ra[4] + c * rc[4] + s * rs[4], ra[5] + c * rc[5] + s * rs[5],
            t * u1 - s * v1,
            ra[6] + c * rc[6] + s * rs[6], ra[7] + c * rc[7] + s * rs[7], ra[8] + c * rc[8] + s * rs[8],
            t * u2 - s * v2)


@inline
def axis_turn(c, s, p1, p2, one):
    """A rotation about a coordinate axis ±e_k with a fixed pivot, as the pair it mixes: the two
    other axes i1, i2 (cyclic after k) turn as ``col_i1' = c col_i1 + s col_i2``,
    ``col_i2' = c col_i2 − s col_i1`` (``s`` signed by the axis' sign), and the translation is
    ``t_i1 = (1 − c) p_i1 + s p_i2``, ``t_i2 = (1 − c) p_i2 − s p_i1`` (t_k = 0). Returns
    (t_i1, t_i2); :func:`turn` applies the pair."""
    t = one - c
    return t * p1 + s * p2, t * p2 - s * p1


@inline
def turn(a1, a2, c, s):
    """The pair (a1, a2) of entries of columns i1, i2 of a matrix after :func:`axis_turn`'s turn."""
    return c * a1 + s * a2, c * a2 - s * a1


@inline
def affine_mul(a, b):
    """``a ∘ b`` of two 12-tuple affine matrices (implicit last row 0 0 0 1)."""
    return (a[0] * b[0] + a[1] * b[4] + a[2] * b[8],
            a[0] * b[1] + a[1] * b[5] + a[2] * b[9],
            a[0] * b[2] + a[1] * b[6] + a[2] * b[10],
            a[0] * b[3] + a[1] * b[7] + a[2] * b[11] + a[3],
            a[4] * b[0] + a[5] * b[4] + a[6] * b[8],
            a[4] * b[1] + a[5] * b[5] + a[6] * b[9],
            a[4] * b[2] + a[5] * b[6] + a[6] * b[10],
            a[4] * b[3] + a[5] * b[7] + a[6] * b[11] + a[7],
            a[8] * b[0] + a[9] * b[4] + a[10] * b[8],
            a[8] * b[1] + a[9] * b[5] + a[10] * b[9],
            a[8] * b[2] + a[9] * b[6] + a[10] * b[10],
            a[8] * b[3] + a[9] * b[7] + a[10] * b[11] + a[11])


@inline
def transform_point(a, x, y, z):
    """``a · (x, y, z, 1)`` of a 12-tuple affine matrix."""
    return (a[0] * x + a[1] * y + a[2] * z + a[3], a[4] * x + a[5] * y + a[6] * z + a[7],
            a[8] * x + a[9] * y + a[10] * z + a[11])


# -- time --------------------------------------------------------------------------------------

@intrinsic
def fma(typingctx, a, b, c):
    """``a · b + c`` rounded once (LLVM's ``llvm.fma``: the CPU's fused multiply-add, or an exact
    software one), for three floats of one type. A ``fastmath`` flag of the caller cannot
    change it: it is fused already."""
    if not (isinstance(a, types.Float) and a == b and b == c):
        return None

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return a(a, b, c), codegen


@inline
def fmod_pos(t, T):
    """``np.fmod(t, T)`` for t >= 0, T > 0 (float64), exactly as it, without the libm loop and
    without branches (a loop over bodies vectorises): q = floor(t / T), the remainder
    ``t - q T`` rounded once by :func:`fma` is exact (it is a multiple of T's last place below T
    in size, so representable), and a q one too large (t / T rounded up to a whole number) gives
    a negative remainder, corrected by + T, exactly for the same reason."""
    q = np.floor(t / T)  # (a float: math.floor gives an integer)
    r = fma(-q, T, t)
    r = r + T if r < 0.0 else r
    return r - T if r >= T else r


@inline
def loop_time(L, T, mode):
    """Action time ``L`` (s) → time inside an action of length ``T`` for loop mode ``mode``
    (:data:`ONCE` clamped at the end, :data:`REPEAT`, :data:`PING_PONG`), as
    :func:`varteng.runtime.clip.loop_time`: a negative time counts as 0."""
    t = L if L > 0.0 else 0.0
    if T <= 0.0:
        return 0.0
    if mode == REPEAT:
        return fmod_pos(t, T)
    if mode == PING_PONG:
        return T - abs(fmod_pos(t, 2.0 * T) - T)
    return T if t > T else t


@inline
def segment_step(start, lo, half, t):
    """One step of :func:`segment`'s search for one time: a caller that searches for many times
    at once runs each step over all of them (a loop over the times that vectorises, gathers of
    ``start``), then :func:`segment_last`."""
    return lo if t < start[lo + half] else lo + half


@inline
def segment_last(start, lo, t):
    """The last step of :func:`segment` (after the steps of ``m = S, m - m // 2, ...`` down to 1)."""
    return lo - 1 if t < start[lo] else lo


@inline
def segment(start, s0, S, t):
    """``searchsorted(start[s0:s0 + S], t, side="right") - 1 + s0``: the segment holding ``t``
    (start[s0] is -inf), without branches on the data (random phases would mispredict them);
    a NaN time gives the last segment, as numpy's search does."""
    lo = s0
    m = S
    while m > 1:
        half = m >> 1
        lo = lo if t < start[lo + half] else lo + half
        m -= half
    return lo - 1 if t < start[lo] else lo


@inline
def unit_clip(x):
    """``x`` clipped to [0, 1] as ``np.clip`` does (NaN stays NaN)."""
    x = 0.0 if x < 0.0 else x
    return 1.0 if x > 1.0 else x


# -- memory -------------------------------------------------------------------------------------

@intrinsic
def prefetch(typingctx, arr, i):
    """Ask the CPU to bring element ``i`` of the contiguous array ``arr`` (flat index) into its
    caches, for reading soon (LLVM's ``prefetch``: no effect on results, never a fault, also past
    the array's end). For a kernel whose loads jump through memory by a stride the hardware does
    not follow (a foot joint's matrix of each body, a kilobyte apart), issued a few bodies ahead."""
    if not isinstance(arr, types.Array) or not isinstance(i, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        ary = context.make_array(signature.args[0])(context, builder, args[0])
        ptr = builder.gep(ary.data, [args[1]])
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [ptr.type, i32, i32, i32]),
                                            "llvm.prefetch.p0")
        builder.call(fn, [ptr, i32(0), i32(3), i32(1)])  # read, keep in every cache level, data
        return context.get_dummy_value()

    return types.void(arr, i), codegen


# the masks of an 8 × 8 transpose of float32 rows (unpack, shuffle, 128-bit halves), each a
# shuffle that x86 does in one instruction
_LO, _HI = (0, 8, 1, 9, 4, 12, 5, 13), (2, 10, 3, 11, 6, 14, 7, 15)
_PAIR_LO, _PAIR_HI = (0, 1, 8, 9, 4, 5, 12, 13), (2, 3, 10, 11, 6, 7, 14, 15)
_HALF_LO, _HALF_HI = (0, 1, 2, 3, 8, 9, 10, 11), (4, 5, 6, 7, 12, 13, 14, 15)


def _transposable(src, s0, stride, dst, d0, dstride) -> bool:
    """Whether the transposes below take these argument types: C-contiguous arrays of one float
    dtype and integer flat indices."""
    return (isinstance(src, types.Array) and isinstance(dst, types.Array) and src.dtype == dst.dtype
            and src.dtype in (types.float32, types.float64) and src.layout == "C" and dst.layout == "C"
            and all(isinstance(x, types.Integer) for x in (s0, stride, d0, dstride)))


def _transpose_operands(context, builder, sig, args):
    """A transpose's ``(src, dst)`` array structures and its four indices as int64 values."""
    sa = context.make_array(sig.args[0])(context, builder, args[0])
    da = context.make_array(sig.args[3])(context, builder, args[3])
    return (sa, da, *(context.cast(builder, args[k], sig.args[k], types.int64) for k in (1, 2, 4, 5)))


@intrinsic
def transpose_12x8(typingctx, src, s0, stride, dst, d0, dstride):
    """Eight bodies' 12 values from rows to bodies: ``dst.flat[d0 + b·dstride + k] =
    src.flat[s0 + k·stride + b]`` for k < 12, b < 8 (``src`` and ``dst`` C-contiguous arrays of
    one float dtype, flat indices). The FK's store of a block's 3×4 matrices (12 rows of bodies)
    into the (B, J, 4, 4) result. In float32: 12 vector loads, an 8 × 8 and a 4 × 8 transpose in
    register shuffles (LLVM's ``shufflevector``, one x86 instruction each), 16 vector stores,
    where a loop moves element by element (LLVM does not vectorise a store of 12 of every 16);
    in float64 element by element. The caller keeps the indices in bounds (no checks)."""
    if not _transposable(src, s0, stride, dst, d0, dstride):
        return None

    def codegen(context, builder, sig, args):
        i64 = ir.IntType(64)
        sa, da, s0_, st_, d0_, dst_ = _transpose_operands(context, builder, sig, args)
        if sig.args[0].dtype != types.float32:  # float64: element by element
            for k in range(12):
                for b in range(8):
                    at = builder.add(s0_, builder.add(builder.mul(st_, i64(k)), i64(b)))
                    x = builder.load(builder.gep(sa.data, [at]))
                    at = builder.add(builder.add(d0_, builder.mul(dst_, i64(b))), i64(k))
                    builder.store(x, builder.gep(da.data, [at]))
            return context.get_dummy_value()
        f32 = ir.FloatType()
        v8, v4 = ir.VectorType(f32, 8), ir.VectorType(f32, 4)

        def mask(m):
            return ir.Constant(ir.VectorType(ir.IntType(32), len(m)), [ir.Constant(ir.IntType(32), x) for x in m])

        def shuf(a, b, m):
            return builder.shuffle_vector(a, b, mask(m))

        rows = []
        for k in range(12):
            at = builder.add(s0_, builder.mul(st_, i64(k)))
            ptr = builder.bitcast(builder.gep(sa.data, [at]), v8.as_pointer())
            rows.append(builder.load(ptr, align=4))
        r = rows
        t = [shuf(r[2 * i], r[2 * i + 1], m) for i in range(4) for m in (_LO, _HI)]     # t0..t7
        tt = [shuf(t[a], t[a + 2], m) for a in (0, 1, 4, 5) for m in (_PAIR_LO, _PAIR_HI)]
        # tt: (t0,t2) lo, hi, (t1,t3) lo, hi, (t4,t6) lo, hi, (t5,t7) lo, hi → body b in 0..3 low
        # halves, b + 4 high halves
        cols = [None] * 8
        for b in range(4):
            lo, hi = tt[b], tt[4 + b]
            cols[b] = shuf(lo, hi, _HALF_LO)
            cols[b + 4] = shuf(lo, hi, _HALF_HI)
        u = [shuf(r[8], r[9], _LO), shuf(r[8], r[9], _HI), shuf(r[10], r[11], _LO), shuf(r[10], r[11], _HI)]
        uu = [shuf(u[0], u[2], _PAIR_LO), shuf(u[0], u[2], _PAIR_HI), shuf(u[1], u[3], _PAIR_LO),
              shuf(u[1], u[3], _PAIR_HI)]
        undef = ir.Constant(v8, ir.Undefined)
        for b in range(8):
            q = uu[b % 4]
            tail = shuf(q, undef, (0, 1, 2, 3) if b < 4 else (4, 5, 6, 7))
            at = builder.add(d0_, builder.mul(dst_, i64(b)))
            p0 = builder.gep(da.data, [at])
            builder.store(cols[b], builder.bitcast(p0, v8.as_pointer()), align=4)
            p1 = builder.gep(da.data, [builder.add(at, i64(8))])
            builder.store(tail, builder.bitcast(p1, v4.as_pointer()), align=4)
        return context.get_dummy_value()

    return types.void(src, s0, stride, dst, d0, dstride), codegen


# -- threads ------------------------------------------------------------------------------------

@intrinsic
def atomic_load(typingctx, arr, i):
    """Element ``i`` of the contiguous int64 array ``arr``, read as one atomic (sequentially
    consistent) load: a loop that waits for another thread's store sees it (a plain load could be
    hoisted out of the loop)."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.int64 and isinstance(i, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        ary = context.make_array(sig.args[0])(context, builder, args[0])
        ptr = builder.gep(ary.data, [args[1]])
        return builder.load_atomic(ptr, "seq_cst", 8)

    return types.int64(arr, i), codegen


@intrinsic
def spin_pause(typingctx):
    """A hint to the CPU that this is a spin-wait loop (x86 ``pause``: the core backs off,
    leaving resources to a sibling thread); nothing on other architectures."""
    def codegen(context, builder, sig, args):
        import platform

        if platform.machine().lower() in ("x86_64", "amd64", "i386", "i686"):
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), []),
                                                "llvm.x86.sse2.pause")
            builder.call(fn, [])
        return context.get_dummy_value()

    return types.void(), codegen


@intrinsic
def atomic_add(typingctx, arr, i, v):
    """``arr[i] += v`` as one atomic (sequentially consistent) read-modify-write of the int64
    array ``arr``; returns the value before. Threads that take chunks of work by
    ``atomic_add(counter, 0, 1)`` each get a different chunk."""
    if not (isinstance(arr, types.Array) and arr.dtype == types.int64 and isinstance(i, types.Integer)
            and isinstance(v, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        ary = context.make_array(sig.args[0])(context, builder, args[0])
        ptr = builder.gep(ary.data, [args[1]])
        val = context.cast(builder, args[2], sig.args[2], types.int64)
        return builder.atomic_rmw("add", ptr, val, "seq_cst")

    return types.int64(arr, i, v), codegen


@intrinsic
def transpose_8x8(typingctx, src, s0, stride, dst, d0, dstride):
    """``dst.flat[d0 + k·dstride + b] = src.flat[s0 + b·stride + k]`` for k, b < 8: eight bodies'
    rows of eight values (a pose's DOFs) to eight rows of bodies (``src`` and ``dst``
    C-contiguous arrays of one float dtype, flat indices). In float32: 8 vector loads, an 8 × 8
    transpose in register shuffles, 8 vector stores; in float64 element by element. The caller
    keeps the indices in bounds (no checks)."""
    if not _transposable(src, s0, stride, dst, d0, dstride):
        return None

    def codegen(context, builder, sig, args):
        i64 = ir.IntType(64)
        sa, da, s0_, st_, d0_, dst_ = _transpose_operands(context, builder, sig, args)
        if sig.args[0].dtype != types.float32:
            for b in range(8):
                for k in range(8):
                    x = builder.load(builder.gep(sa.data, [builder.add(builder.add(s0_, builder.mul(st_, i64(b))),
                                                                       i64(k))]))
                    builder.store(x, builder.gep(da.data, [builder.add(builder.add(d0_, builder.mul(dst_, i64(k))),
                                                                       i64(b))]))
            return context.get_dummy_value()
        v8 = ir.VectorType(ir.FloatType(), 8)

        def mask(m):
            return ir.Constant(ir.VectorType(ir.IntType(32), len(m)), [ir.Constant(ir.IntType(32), x) for x in m])

        def shuf(a, b, m):
            return builder.shuffle_vector(a, b, mask(m))

        r = []
        for b in range(8):
            ptr = builder.gep(sa.data, [builder.add(s0_, builder.mul(st_, i64(b)))])
            r.append(builder.load(builder.bitcast(ptr, v8.as_pointer()), align=4))
        t = [shuf(r[2 * i], r[2 * i + 1], m) for i in range(4) for m in (_LO, _HI)]
        tt = [shuf(t[a], t[a + 2], m) for a in (0, 1, 4, 5) for m in (_PAIR_LO, _PAIR_HI)]
        for k in range(4):
            lo, hi = tt[k], tt[4 + k]
            for kk, m in ((k, _HALF_LO), (k + 4, _HALF_HI)):
                ptr = builder.gep(da.data, [builder.add(d0_, builder.mul(dst_, i64(kk)))])
                builder.store(shuf(lo, hi, m), builder.bitcast(ptr, v8.as_pointer()), align=4)
        return context.get_dummy_value()

    return types.void(src, s0, stride, dst, d0, dstride), codegen
