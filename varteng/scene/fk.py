"""Batched forward kinematics: normalised poses (..., D) → world matrices (..., J, 4, 4).

The stages:

1. **angles**: positions clamped to [0, 1] and to coupled limits (modifiers), angles
   ``lo + p·span``, their cosines and sines, and the moving rotation centres of evoluta DOFs;
2. **composition**: every DOF's affine matrix ``[R | c - R c]`` (Rodrigues about the pivot
   ``c``), joint locals ``offset · A1 · A2 · A3``, world matrices parent before child;
3. the result written as (..., J, 4, 4) column-vector matrices.

Two implementations give the same numbers (``tests/test_fk.py`` checks it):

- :func:`forward_numpy`: pure numpy. Stage 1 over the whole batch with bodies last (numpy's
  SIMD ``sin``/``cos``); stage 2 on a struct of arrays ``(row, col, joint, body)`` so every call
  is a long contiguous loop, bodies in blocks of :data:`BLOCK` that keep the working set in L2,
  joints reordered internally level by level so that a tree level is one slice.
- the JIT kernel (:mod:`varteng.scene._fk_jit`, numba, compiled lazily on first use and cached
  on disk): all three stages fused per block of 128 bodies in vectorised loops, with a cheaper
  rotation for axes along ±x, ±y, ±z; the only memory traffic is the pose and the result.

:func:`forward` uses the JIT when numba imports and ``VARTENG_NO_JIT`` is not set to a true
value (``1``, ``true``, ``yes``); otherwise numpy. A JIT call of at least :data:`PARALLEL_MIN`
bodies is split across ``VARTENG_FK_THREADS`` threads (default: 2, or 1 on a single core); the
kernel runs without the GIL, so the parts run on both cores. Float32 poses are the fast path.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import VartengError

if TYPE_CHECKING:
    from .skeleton import Skeleton

#: bodies per block in the numpy path: (3, 4, D + 1, BLOCK) float32 DOF matrices are ~0.6 MB
BLOCK = 512
#: a JIT call with at least this many bodies is split across threads (see :func:`threads`)
PARALLEL_MIN = 2048
#: a threaded call is cut into this many chunks per thread, shared out as threads become free.
#: Each chunk costs kernel calls and a hand-over: measured on the 10,000-body walk (two threads,
#: free cores, 2026-12-15, interleaved), 4 chunks a thread took 17 % more CPU than one thread and
#: gave 1.57x, 2 chunks 8 % and 1.68x, 1 chunk 7 % and 1.70x; 2 keeps a thread the OS delays
#: from holding the call up by more than a quarter of it.
CHUNKS_PER_THREAD = 2


class FKPlan:
    """Everything :func:`forward` needs of one skeleton, precomputed once (float64 and float32).

    Per DOF (D): ``axis`` (D, 3), ``centre`` (D, 3) m, ``lo``/``span`` (D,) rad, the Rodrigues
    bases ``K`` and ``aaT`` (D, 3, 3). Per joint (J): ``jdofs`` (J, 3) DOF indices (-1 pad),
    ``ndof`` (J,), ``offset`` (J, 3, 4), ``parent`` (J,). Coupled limits ``mods`` and evoluta
    ``evo`` (indices) with ``evo_ctrl`` (E, 4, 3). For the numpy path the same per-joint data in
    level order: ``order`` (internal → original joint), ``level_slices``, ``iparent``, ``slots``
    (J, n_slots) with padding pointing at an identity DOF at index D.
    """

    def __init__(self, sk: Skeleton):
        D, J = sk.n_dofs, sk.n_joints
        self.n_dofs, self.n_joints = D, J
        a = sk.axis
        self.axis = a.copy()
        K = np.zeros((D, 3, 3))
        K[:, 0, 1], K[:, 0, 2] = -a[:, 2], a[:, 1]
        K[:, 1, 0], K[:, 1, 2] = a[:, 2], -a[:, 0]
        K[:, 2, 0], K[:, 2, 1] = -a[:, 1], a[:, 0]
        self.K = K
        self.aaT = a[:, :, None] * a[:, None, :]
        self.lo = sk.lo.copy()
        self.span = sk.hi - sk.lo
        self.centre = sk.centre.copy()
        self.parent = sk.parent.copy()
        self.jdofs = sk.joint_dofs.copy()
        self.ndof = (sk.joint_dofs >= 0).sum(axis=1).astype(np.int64)
        self.offset = sk.offset[:, :3, :4].copy()
        self.off_identity = bool(np.allclose(sk.offset[:, :3, :3], np.eye(3)))

        # coupled limits: (dof, other dof, grid, lower curve, upper curve), the skeleton's tables
        # (resampled onto an even grid over [0, 1] if the skeleton's is not one)
        grid = np.linspace(0.0, 1.0, 1025)
        self.mods = []
        for (d, o, _), (xs, ylo, yhi) in zip(sk.modifiers, sk.modifier_tables, strict=True):
            if xs.shape != grid.shape or not np.array_equal(xs, grid):
                ylo, yhi = np.interp(grid, xs, ylo), np.interp(grid, xs, yhi)
            self.mods.append((d, o, grid, ylo, yhi))
        self.mod_d = np.asarray([d for d, *_ in self.mods], dtype=np.int64)
        self.mod_rel = np.asarray([o for _, o, *_ in self.mods], dtype=np.int64)
        self.mod_lo = np.asarray([m[3] for m in self.mods], dtype=np.float64).reshape(-1, grid.size)
        self.mod_hi = np.asarray([m[4] for m in self.mods], dtype=np.float64).reshape(-1, grid.size)
        self.evo = np.flatnonzero(sk.has_evoluta)
        self.evo_ctrl = sk.evoluta[self.evo].copy()
        # per DOF: its row in the evoluta centre array, or -1
        self.evo_row = np.full(D, -1, dtype=np.int64)
        self.evo_row[self.evo] = np.arange(self.evo.size)

        # numpy path: joints in level order (depth, then original index)
        order = np.lexsort((np.arange(J), sk.depth)) if J else np.zeros(0, np.int64)
        inv = np.empty(J, dtype=np.int64)
        inv[order] = np.arange(J)
        self.order = order
        self.iparent = np.where(sk.parent[order] >= 0, inv[np.maximum(sk.parent[order], 0)], -1)
        depth = sk.depth[order]
        self.level_slices = [slice(int(np.searchsorted(depth, d)), int(np.searchsorted(depth, d, "right")))
                             for d in range(int(depth.max(initial=-1)) + 1)]
        self.n_slots = int(self.ndof.max(initial=0))
        jd = sk.joint_dofs[order, :max(self.n_slots, 1)]
        self.slots = np.where(jd >= 0, jd, D)
        self.ioffset = np.ascontiguousarray(self.offset[order].transpose(1, 2, 0))  # (3, 4, J)

        # JIT path: R = RA + c RC + s RS (rows of 9), t = (1 - c) U - s V for a fixed pivot
        self.RA = self.aaT.reshape(D, 9)
        self.RC = (np.eye(3) - self.aaT).reshape(D, 9)
        self.RS = K.reshape(D, 9)
        ap = (a * self.centre).sum(axis=1, keepdims=True)
        self.U = self.centre - a * ap
        self.V = np.cross(a, self.centre) if D else np.zeros((0, 3))
        self.offset12 = self.offset.reshape(J, 12)
        # axis along ±x, ±y or ±z (kind 0, 1, 2; 3: any other), its sign; the JIT's cheaper case
        self.akind = np.full(D, 3, dtype=np.int64)
        self.asign = np.ones(D)
        for d in range(D):
            k = int(np.argmax(np.abs(a[d])))
            if abs(a[d, k]) == 1.0 and np.count_nonzero(a[d]) == 1:
                self.akind[d], self.asign[d] = k, a[d, k]
        self.off_rot = ~np.all(np.isclose(sk.offset[:, :3, :3], np.eye(3), rtol=0.0, atol=0.0), axis=(1, 2))
        self._cache: dict[type, dict[str, np.ndarray]] = {}

    def arrays(self, dtype: type) -> dict[str, np.ndarray]:
        """The float arrays of the plan in ``dtype`` (float32 copies are made once)."""
        got = self._cache.get(dtype)
        if got is None:
            names = ("axis", "K", "aaT", "lo", "span", "centre", "ioffset", "evo_ctrl",
                     "RA", "RC", "RS", "U", "V", "offset12", "asign")
            got = {n: np.ascontiguousarray(getattr(self, n), dtype=dtype) for n in names}
            self._cache[dtype] = got
        return got


# -- switch ------------------------------------------------------------------------------------

_jit_state: dict[str, object] = {}


def jit_enabled() -> bool:
    """True when :func:`forward` uses the numba kernel: numba imports and ``VARTENG_NO_JIT`` is
    unset or false. Decided once per process, at the first call (importing varteng stays fast)."""
    if "on" not in _jit_state:
        off = os.environ.get("VARTENG_NO_JIT", "").strip().lower() in ("1", "true", "yes", "on")
        kernel = None
        if not off:
            try:
                from . import _fk_jit

                kernel = _fk_jit.forward
            except ImportError:  # numba not installed: the numpy path serves
                kernel = None
        _jit_state["on"] = kernel is not None
        _jit_state["kernel"] = kernel
    return bool(_jit_state["on"])


# -- entry points ------------------------------------------------------------------------------

def forward(sk: Skeleton, pose: np.ndarray, out: np.ndarray | None = None, rows_set: bool = False) -> np.ndarray:
    """See :meth:`Skeleton.forward`: world matrices (..., J, 4, 4) of ``pose`` (..., D);
    float32 for a float32 pose, float64 otherwise. ``out``, if given, must be a C-contiguous
    array of that shape and dtype; it is filled and returned. ``rows_set=True`` promises that
    ``out``'s last rows already hold ``0 0 0 1`` (an output reused from an earlier call): the JIT
    kernel then leaves them alone."""
    return _forward(sk, pose, out, jit_enabled(), rows_set=rows_set)


def forward_numpy(sk: Skeleton, pose: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """:func:`forward` through the pure numpy path, whatever the switch says."""
    return _forward(sk, pose, out, False)


def forward_jit(sk: Skeleton, pose: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """:func:`forward` through the numba kernel; ImportError if numba is not installed."""
    from . import _fk_jit

    _jit_state.setdefault("kernel", _fk_jit.forward)
    return _forward(sk, pose, out, True, _fk_jit.forward)


def _forward(sk: Skeleton, pose: np.ndarray, out: np.ndarray | None, jit: bool, kernel=None,
             rows_set: bool = False) -> np.ndarray:
    plan: FKPlan = sk.plan
    pose = np.asarray(pose)
    D, J = plan.n_dofs, plan.n_joints
    if pose.shape[-1:] != (D,):
        raise ValueError(f"pose has shape {pose.shape}, expected (..., {D})")
    dtype = np.float32 if pose.dtype == np.float32 else np.float64
    batch = pose.shape[:-1]
    if out is None:
        out = np.empty(batch + (J, 4, 4), dtype)
        rows_set = False
    elif out.shape != batch + (J, 4, 4) or out.dtype != dtype or not out.flags.c_contiguous:
        raise ValueError(f"out must be a C-contiguous {np.dtype(dtype).name} array of shape "
                         f"{batch + (J, 4, 4)}, got {out.dtype.name} {out.shape}")
    B = int(np.prod(batch, dtype=np.int64))
    p = pose.reshape(B, D)  # (not -1: a skeleton without DOFs has D = 0)
    W = out.reshape(B, J, 4, 4)
    if B == 0 or J == 0:
        return out
    A = plan.arrays(dtype)
    if not jit:
        c, s, cen = _angles(plan, A, p, dtype)
        _compose_numpy(plan, A, c, s, cen, W)
        return out
    kernel = kernel or _jit_state["kernel"]
    p = np.ascontiguousarray(p, dtype=dtype)
    run_chunked(B, lambda b0, b1: _run_jit(plan, A, p[b0:b1], W[b0:b1], dtype, kernel, rows_set))
    return out


def jit_chunk(sk: Skeleton, pose: np.ndarray, out: np.ndarray, rows_set: bool = False):
    """For a caller that schedules bodies itself (the tick's fused pass, which samples a chunk
    and then runs its FK while the chunk's poses are in cache): a function ``fn(b0, b1)`` that
    fills ``out[b0:b1]`` (B, J, 4, 4), C-contiguous, the pose's dtype) with the world matrices of
    ``pose[b0:b1]`` (B, D) through the JIT kernel, in the calling thread; None when the JIT is off
    or the arrays do not fit."""
    # the kernel's arguments built once for every chunk (a threaded tick calls it per chunk)
    got = jit_fused(sk, pose, out, rows_set)
    if got is None:
        return None
    args, flat, one, rows_set = got
    kernel: Any = _jit_state["kernel"]
    return lambda b0, b1: kernel(pose[b0:b1], *args, flat[b0:b1], one, rows_set)


def jit_fused(sk: Skeleton, pose: np.ndarray, out: np.ndarray, rows_set: bool = False) -> tuple | None:
    """For a numba kernel that runs the FK itself chunk by chunk (the tick's threaded pass,
    :func:`varteng.runtime._tick_jit.blend_fk`): ``(arguments, flat, one, rows_set)``, the plan's
    23 arrays that :func:`varteng.scene._fk_jit.forward` takes between the pose and the result
    in ``pose``'s dtype, ``out`` as its (B, J · 16) rows, 1 in that dtype and ``rows_set`` (see
    :func:`forward`); the kernel passes ``pose[b0:b1]``, the arrays, ``flat[b0:b1]``, ``one`` and
    ``rows_set``. None when the JIT is off or the arrays do not fit (as :func:`jit_chunk`)."""
    if not jit_enabled():
        return None
    plan: FKPlan = sk.plan
    D, J = plan.n_dofs, plan.n_joints
    dtype = np.float32 if pose.dtype == np.float32 else np.float64
    if (pose.ndim != 2 or pose.shape[1] != D or not pose.flags.c_contiguous or out.dtype != dtype
            or out.shape != (pose.shape[0], J, 4, 4) or not out.flags.c_contiguous or J == 0):
        return None
    return _plan_arguments(plan, plan.arrays(dtype)), out.reshape(out.shape[0], -1), dtype(1.0), rows_set


def run_on_threads(B: int, work: Callable[[bool], bool]) -> None:
    """Run ``work(True)`` in the calling thread and ``work(False)`` on :func:`threads` - 1 pool
    threads at once (one thread below :data:`PARALLEL_MIN` bodies), for a nogil kernel that
    shares ``B`` bodies out among the threads itself (chunks taken from an atomic counter:
    :func:`varteng.runtime._tick_jit.blend_fk`). ``work(True)`` returns True when every thread's
    work is done (it waited for them without the GIL); the pool's tasks are then not waited
    for (they only return: waiting for one would put this thread to sleep until that task has
    the GIL), and an error of theirs is raised by a later call. Else this waits for them."""
    n = threads() if B >= PARALLEL_MIN else 1
    late: list = []
    before: Any = _jit_state.pop("late", ())
    for f in before:  # (a task still returning needs the GIL: not waited for)
        if not f.done():
            late.append(f)
        else:
            f.result()  # its error, if any
    if n <= 1:
        work(True)
    else:
        pool = _pool()
        futs = [pool.submit(work, False) for _ in range(n - 1)]
        if work(True):
            late.extend(futs)
        else:
            for f in futs:
                f.result()
    if late:
        _jit_state["late"] = late


def guided_cuts(B: int, n_threads: int, smallest: int = 256) -> np.ndarray:
    """Chunk boundaries (int64, from 0 to ``B``) for threads that take chunks as they become
    free: each chunk ``1 / (2 · n_threads)`` of the bodies left, at least ``smallest`` (no
    sliver of less than half that at the end). The first chunks are large (few kernel calls),
    the last ones short, so that the threads end within a short chunk of each other even when
    one starts late (a thread woken from idle on a virtual machine: ~0.15-0.2 ms)."""
    cuts = [0]
    left = B
    while left > 0:
        size = min(left, max(smallest, -(-left // (2 * n_threads))))
        if left - size < smallest // 2:
            size = left
        cuts.append(cuts[-1] + size)
        left -= size
    return np.asarray(cuts, dtype=np.int64)


def run_chunked(B: int, fn) -> None:
    """Run ``fn(b0, b1)`` over bodies ``0:B``: at once below :data:`PARALLEL_MIN` bodies, else in
    chunks on :func:`threads` threads (``fn`` must release the GIL: a nogil numba kernel). The
    runtime's tick kernel (:mod:`varteng.runtime._tick_jit`) shares these threads."""
    n_threads = threads() if B >= PARALLEL_MIN else 1
    if n_threads <= 1:
        fn(0, B)
        return
    # the kernel runs without the GIL: the main thread and the pool's workers take chunks of
    # bodies from one counter until none is left, so a thread the OS delays (another
    # process on the core) holds the call up by one chunk at most
    n_chunks = min(CHUNKS_PER_THREAD * n_threads, max(n_threads, B // 512))
    cuts = [B * k // n_chunks for k in range(n_chunks + 1)]
    counter = itertools.count()

    def work() -> None:
        for k in iter(counter.__next__, None):  # next() of a count is atomic under the GIL
            if k >= n_chunks:
                return
            fn(cuts[k], cuts[k + 1])

    futs = [_pool().submit(work) for _ in range(n_threads - 1)]
    work()
    for f in futs:
        f.result()


def _plan_arguments(plan: FKPlan, A: dict[str, np.ndarray]) -> tuple[np.ndarray, ...]:
    return (plan.lo, plan.span, plan.mod_d, plan.mod_rel, plan.mod_lo, plan.mod_hi, plan.evo_row,
            plan.evo_ctrl, plan.centre, plan.axis, A["RA"], A["RC"], A["RS"], A["U"], A["V"], plan.akind,
            A["asign"], A["centre"], plan.jdofs, plan.ndof, A["offset12"], plan.off_rot, plan.parent)


def jit_arguments(sk: Skeleton) -> tuple[np.ndarray, ...]:
    """For a numba kernel that runs FK itself (keyframe reduction's error check): the plan's
    arrays that :func:`varteng.scene._fk_jit.forward` takes between ``pose`` and ``out``, float64,
    in its order (23 arrays; the kernel then passes ``out``, ``1.0`` and ``rows_set``)."""
    plan: FKPlan = sk.plan
    return _plan_arguments(plan, plan.arrays(np.float64))


def _run_jit(plan: FKPlan, A: dict[str, np.ndarray], p: np.ndarray, W: np.ndarray, dtype: type,
             kernel, rows_set: bool = False) -> None:
    kernel(p, *_plan_arguments(plan, A), W.reshape(W.shape[0], -1), dtype(1.0), rows_set)


def threads() -> int:
    """Threads for one large JIT call: ``VARTENG_FK_THREADS`` if set (a whole number from 1 to
    64; anything else, 0 and words included, is a :class:`VartengError` naming the variable), else
    min(2, CPU count)."""
    n = _jit_state.get("threads")
    if n is None:
        env = os.environ.get("VARTENG_FK_THREADS", "").strip()
        if env:
            if not (env.isdigit() and 1 <= int(env) <= 64):
                raise VartengError(f"VARTENG_FK_THREADS={env!r}: expected a whole number of threads from 1 to 64")
            n = int(env)
        else:
            n = min(2, os.cpu_count() or 1)
        _jit_state["threads"] = n
    return int(n)  # type: ignore[call-overload]


def reset_threads() -> None:
    """Forget the thread count: the next :func:`threads` reads ``VARTENG_FK_THREADS`` again."""
    _jit_state.pop("threads", None)


def set_threads(n: int) -> None:
    """Use ``n`` threads (>= 1) for large JIT calls from now on (the benchmark measures 1 and 2)."""
    _jit_state["threads"] = max(1, int(n))


def _pool():
    pool = _jit_state.get("pool")
    want = threads() - 1
    if pool is None or pool._max_workers != want:  # noqa: SLF001
        from concurrent.futures import ThreadPoolExecutor

        pool = ThreadPoolExecutor(max_workers=want, thread_name_prefix="varteng-fk")
        _jit_state["pool"] = pool
    return pool


# -- stage 1: angles ---------------------------------------------------------------------------

def _angles(plan: FKPlan, A: dict[str, np.ndarray], p: np.ndarray, dtype: type):
    """Cosines and sines (D, B) of the clamped angles, evoluta pivots (E, 3, B) in metres.

    Bodies last: one transposed copy of the pose, then every operation is over contiguous rows."""
    q = np.clip(p.T, 0.0, 1.0, dtype=dtype, order="C")
    if plan.mods:
        # every coupled limit reads the positions as clipped, before any is clamped (Skeleton.clamp)
        rel = q[plan.mod_rel].astype(np.float64)
        for i, (d, _, xs, ylo, yhi) in enumerate(plan.mods):
            x = rel[i]
            lo_d, span_d = plan.lo[d], plan.span[d]
            lo = np.maximum(lo_d, _table(x, xs, ylo))
            hi = np.maximum(np.minimum(lo_d + span_d, _table(x, xs, yhi)), lo)
            ang = np.clip(lo_d + q[d] * span_d, lo, hi)
            q[d] = (ang - lo_d) / span_d if span_d > 0 else 0.0
    th = q * A["span"][:, None]
    th += A["lo"][:, None]
    c = np.cos(th)
    s = np.sin(th, out=th)
    E = plan.evo.size
    if E:
        t = q[plan.evo][:, None, :]                       # (E, 1, B)
        u = 1.0 - t
        k = A["evo_ctrl"][:, :, :, None]                  # (E, 4, 3, 1)
        cen = A["centre"][plan.evo][:, :, None] + (u * u * u * k[:, 0] + 3.0 * u * u * t * k[:, 1]
                                                   + 3.0 * u * t * t * k[:, 2] + t * t * t * k[:, 3])
        cen = np.ascontiguousarray(cen, dtype=dtype)
    else:
        cen = np.zeros((0, 3, p.shape[0]), dtype)
    return c, s, cen


def _table(x: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """``np.interp(x, xs, ys)`` for the evenly spaced grid ``xs`` over [0, 1] of the modifier
    tables: the sample index is computed, not searched for (x in [0, 1])."""
    n = xs.size - 1
    f = x * n
    f[~(f >= 0.0)] = 0.0  # NaN (a NaN position): any sample will do, the angle stays NaN
    i = np.minimum(f.astype(np.int64), n - 1)
    f -= i
    y0 = ys[i]
    return y0 + f * (ys[i + 1] - y0)


# -- stage 2, numpy ----------------------------------------------------------------------------

def _affine(A: np.ndarray, B: np.ndarray, out: np.ndarray, tmp: np.ndarray) -> np.ndarray:
    """``out = A ∘ B`` for affine 3×4 matrices stored (3, 4, ...) (implicit last row 0 0 0 1);
    ``tmp`` is scratch of ``out``'s shape. ``out`` must not alias ``A`` or ``B``."""
    np.multiply(A[:, 0:1], B[0:1], out=out)
    np.multiply(A[:, 1:2], B[1:2], out=tmp)
    out += tmp
    np.multiply(A[:, 2:3], B[2:3], out=tmp)
    out += tmp
    out[:, 3] += A[:, 3]
    return out


def _compose_numpy(plan: FKPlan, A: dict[str, np.ndarray], c: np.ndarray, s: np.ndarray,
                   cen: np.ndarray, W: np.ndarray) -> None:
    D, B = c.shape
    J = plan.n_joints
    dtype = c.dtype
    nb = min(B, BLOCK)
    K = A["K"].transpose(1, 2, 0)[:, :, :, None]       # (3, 3, D, 1)
    aaT = A["aaT"].transpose(1, 2, 0)[:, :, :, None]
    centre = A["centre"].T[:, :, None]                  # (3, D, 1)
    off = A["ioffset"][:, :, :, None]                    # (3, 4, J, 1)
    evo = plan.evo
    # scratch, reused by every block
    M = np.empty((3, 4, D + 1, nb), dtype)             # DOF matrices, identity at index D
    M[:, :, D] = 0.0
    for i in range(3):
        M[i, i, D] = 1.0
    L = np.empty((3, 4, J, nb), dtype)
    tmp = np.empty_like(L)
    Wi = np.empty((3, 4, J, nb), dtype)
    W[:, :, 3, :3] = 0.0
    W[:, :, 3, 3] = 1.0
    for b0 in range(0, B, nb):
        b1 = min(b0 + nb, B)
        n = b1 - b0
        if n != nb:  # the last, short block: views of the scratch
            M, L, tmp, Wi = (x[..., :n] for x in (M, L, tmp, Wi))
        cT = c[:, b0:b1]                                  # (D, n)
        sT = s[:, b0:b1]
        R = M[:, :3, :D]
        np.multiply(K, sT, out=R)
        R += aaT * (1.0 - cT)
        for i in range(3):
            R[i, i] += cT
        # translation of a rotation about the pivot: c - R c
        T = M[:, 3, :D]
        np.multiply(R[:, 0], centre[0], out=T)
        T += R[:, 1] * centre[1]
        T += R[:, 2] * centre[2]
        np.subtract(centre, T, out=T)
        if evo.size:
            ce = cen[:, :, b0:b1].transpose(1, 0, 2)      # (3, E, n)
            Re = R[:, :, evo]
            M[:, 3, evo] = ce - (Re[:, 0] * ce[0] + Re[:, 1] * ce[1] + Re[:, 2] * ce[2])
        # joint locals: A1 ∘ A2 ∘ A3, then the fixed offset
        cur = M[:, :, plan.slots[:, 0]]                    # a gathered copy, (3, 4, J, n)
        for k in range(1, plan.n_slots):
            _affine(cur, M[:, :, plan.slots[:, k]], L, tmp)
            cur, L = L, cur
        if plan.off_identity:
            cur[:, 3] += off[:, 3]
        else:
            _affine(off, cur, L, tmp)
            cur, L = L, cur
        # world matrices, level by level (level 0 is every root)
        for li, sl in enumerate(plan.level_slices):
            if li == 0:
                Wi[:, :, sl] = cur[:, :, sl]
            else:
                _affine(Wi[:, :, plan.iparent[sl]], cur[:, :, sl], Wi[:, :, sl], tmp[:, :, sl])
        W[b0:b1, plan.order, :3, :] = Wi.transpose(3, 2, 0, 1)
