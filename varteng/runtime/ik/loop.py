"""The solver loop: the per-solve body state, the iteration with its stopping rules, restarts,
and the result types (:class:`IKResult` for the caller, :class:`Attempt` between the loop and
the solvers)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .chain import Chain

# a solve stops when an iteration lowers what it minimises (a sum of squared errors) by no more than
# this fraction: the target is unreachable (or reached as well as the limits allow), and more
# iterations would change nothing that matters
STALL = 1e-12
# ... or when the last WINDOW iterations together lowered it by less than PROGRESS (a fraction): a
# local minimum against the limits, or a crawl that would not reach the tolerance in time (a
# restart from elsewhere does better), or the closest pose to an unreachable target, found to well
# under a millimetre
WINDOW, PROGRESS = 4, 1e-3


@dataclass
class IKResult:
    """What a solve returns.

    ``pose``: the solved normalised pose, the shape of the start pose ((n_dofs,) or (B, n_dofs));
    only the chain's DOFs differ from the start pose (after clamping it to its limits).
    ``error``: the true distance (metres) from the effector to its target after solving, by FK of
    ``pose`` (with several effectors: the largest); a float, or (B,) for a batch.
    ``errors``: per effector, (K,) or (B, K). ``iterations``: iterations used (int or (B,)).
    ``reached``: ``error <= tol`` (and the orientation within ``rot_tol`` when one was asked).
    ``rot_error``: radians, when an orientation target was given, else None.
    An unreachable target is not an error: ``pose`` is then the closest pose found.
    """

    pose: np.ndarray
    error: Any
    errors: np.ndarray
    iterations: Any
    reached: Any
    method: str
    rot_error: Any = None

    def __repr__(self) -> str:
        if np.ndim(self.error) == 0:
            return (f"<IKResult {self.method} error {float(self.error):.3g} m after {int(self.iterations)} "
                    f"iterations, {'reached' if self.reached else 'not reached'}>")
        worst = float(np.max(self.error, initial=0.0))
        return (f"<IKResult {self.method} {len(self.error)} bodies, max error {worst:.3g} m, "
                f"{int(np.count_nonzero(self.reached))} reached>")


# -- the loop --------------------------------------------------------------------------------------
class Body:
    """The per-solve state of one body (floats) or a batch (arrays of shape (B,)): the chain's
    fixed transforms, effector points, targets, weights and the movable positions ``p``. Solvers
    keep their own extra state in attributes; :meth:`take` keeps the bodies of a mask (batch)."""

    # what solvers keep on a body (DLS: its damping and orientation goals), set through ``extra``
    lam: Any
    orient: Any

    def __init__(self, chain: Chain, bk, pose_cols, targets, weights, **extra):
        self.chain = chain
        self.bk = bk
        # only the columns coupled limits read stay (a batch copies what it keeps)
        self.pose_cols = {c[2]: pose_cols[c[2]] for c in chain.coupled if c[1] < 0}
        self.steps, self.q = chain.setup(pose_cols, bk)
        self.p = [pose_cols[d] for d in chain.movable]
        self.T = targets  # per effector (x, y, z)
        self.w = weights  # per effector, floats
        self.__dict__.update(extra)
        self.fkc = None  # cached FK of p: (W, P, E, Fin, Fout)

    def fk(self):
        if self.fkc is None:
            self.fkc = self.chain.fk(self.steps, self.q, self.p, self.bk)
        return self.fkc

    def errors(self, E) -> list:
        sqrt = self.bk.sqrt
        out = []
        for (ex, ey, ez), (tx, ty, tz) in zip(E, self.T, strict=True):
            dx, dy, dz = ex - tx, ey - ty, ez - tz
            out.append(sqrt(dx * dx + dy * dy + dz * dz))
        return out

    def take(self, m: np.ndarray) -> Body:
        b = object.__new__(Body)
        b.__dict__.update({k: _take(v, m) for k, v in self.__dict__.items()})
        return b


def _take(x, m):
    if isinstance(x, np.ndarray) and x.ndim >= 1:
        return x[m]
    if isinstance(x, tuple):
        return tuple(_take(v, m) for v in x)
    if isinstance(x, list):
        return [_take(v, m) for v in x]
    if isinstance(x, dict):
        return {k: _take(v, m) for k, v in x.items()}
    return x


@dataclass
class Attempt:
    """What :func:`run` and :func:`multistart` return, per body (floats for one body, (B,) arrays
    in the batch's original order): ``p`` the best movable positions seen (list of n), ``err``
    the stopping error (metres), ``errors`` per effector (list of K), ``extra`` what the solver's
    score reports besides (the DLS orientation error, radians) or None, ``iterations`` used and
    ``obj`` the objective minimised (weighted sum of squared errors, m²)."""

    p: list
    err: Any
    errors: list
    extra: Any
    iterations: Any
    obj: Any


def run(body: Body, step, score, tol: float, max_iter):
    """Iterate ``step(body)`` until every body's error is <= ``tol``, stalls, or ``max_iter``.

    ``score(body)`` returns ``(err, errors, extra, obj)`` for the current ``body.p``: ``err`` the
    stopping error (float or (B,); done when <= ``tol``), ``errors`` per effector (list),
    ``extra`` anything else to report (or None) and ``obj`` what the solver minimises (the
    weighted sum of squared errors): the best pose is the one of least ``obj``, and a body
    stalls when an iteration lowers its best ``obj`` by no more than the fraction ``STALL``, or
    ``WINDOW`` iterations by less than ``PROGRESS``.
    ``max_iter`` is an int, or for a batch one per body. Returns per body (floats, or (B,)
    arrays in original order) an :class:`Attempt`: the best positions seen, their error, per
    effector errors, extra, iterations and objective. A batch drops bodies that are done once
    fewer than half of those it carries still run, so a few slow bodies do not make everyone pay.
    """
    if not body.bk.batched:
        return _run_one(body, step, score, tol, max_iter)
    return _run_batch(body, step, score, tol, max_iter)


def _run_one(body: Body, step, score, tol: float, max_iter: int) -> Attempt:
    """:func:`run` for one body (Python floats)."""
    rel = STALL
    best = None
    hist: list[float] = []
    for it in range(max_iter + 1):
        err, errs, extra, obj = score(body)
        stalled = False
        if best is None or obj < best[5]:
            stalled = best is not None and best[5] - obj <= rel * best[5]
            best = (list(body.p), err, errs, extra, it, obj)
        else:
            stalled = True
        hist.append(best[5])
        if it >= WINDOW and best[5] > (1.0 - PROGRESS) * hist[it - WINDOW]:
            stalled = True
        if err <= tol or it == max_iter or stalled:
            break
        step(body)
    assert best is not None
    p, err, errs, extra, _, obj = best
    return Attempt(p, err, errs, extra, it, obj)


def _run_batch(body: Body, step, score, tol: float, max_iter) -> Attempt:
    """:func:`run` for a batch ((B,) arrays)."""
    rel = STALL
    B = len(body.p[0])
    K = body.chain.K
    idx = np.arange(B)
    limit = np.broadcast_to(np.asarray(max_iter, dtype=np.int64), (B,)).copy()
    out_p = [np.array(v, dtype=np.float64) for v in body.p]
    out_err, out_obj = np.zeros(B), np.zeros(B)
    out_errs = [np.zeros(B) for _ in range(K)]
    out_extra = None
    out_it = np.zeros(B, dtype=np.int64)
    live = np.ones(B, dtype=bool)
    best_p = [np.array(v, dtype=np.float64) for v in body.p]
    best_obj = np.full(B, np.inf)
    best_err = np.zeros(B)
    best_errs = [np.zeros(B) for _ in range(K)]
    best_extra = None
    hist = np.full((WINDOW, B), np.inf)  # best obj of the last WINDOW iterations, as a ring
    for it in range(int(limit.max(initial=0)) + 1):
        err, errs, extra, obj = score(body)
        first = np.isinf(best_obj)
        better = obj < best_obj
        stalled = ~better | (~first & (best_obj - obj <= rel * best_obj))
        for i in range(body.chain.n):
            best_p[i] = np.where(better, body.p[i], best_p[i])
        for k in range(K):
            best_errs[k] = np.where(better, errs[k], best_errs[k])
        if extra is not None:
            best_extra = extra if best_extra is None else np.where(better, extra, best_extra)
            if out_extra is None:
                out_extra = np.zeros(B)
        best_err = np.where(better, err, best_err)
        best_obj = np.where(better, obj, best_obj)
        if it >= WINDOW:
            stalled |= best_obj > (1.0 - PROGRESS) * hist[it % WINDOW]
        hist[it % WINDOW] = best_obj
        fin = live & ((err <= tol) | stalled | (it >= limit))
        if fin.any():
            dst = idx[fin]
            for i in range(body.chain.n):
                out_p[i][dst] = best_p[i][fin]
            for k in range(K):
                out_errs[k][dst] = best_errs[k][fin]
            out_err[dst] = best_err[fin]
            out_obj[dst] = best_obj[fin]
            if best_extra is not None and out_extra is not None:
                out_extra[dst] = best_extra[fin]
            out_it[dst] = it
            live &= ~fin
            n_live = int(np.count_nonzero(live))
            if n_live == 0:
                break
            if n_live * 2 < len(live):
                body = body.take(live)
                idx = idx[live]
                best_p = [v[live] for v in best_p]
                best_errs = [v[live] for v in best_errs]
                best_err, best_obj, limit = best_err[live], best_obj[live], limit[live]
                hist = hist[:, live]
                if best_extra is not None:
                    best_extra = best_extra[live]
                live = live[live]
        step(body)
    return Attempt(out_p, out_err, out_errs, out_extra, out_it, out_obj)


def halton(i: int, n: int) -> list[float]:
    """The ``i``-th point (i >= 1) of the Halton sequence in [0, 1]ⁿ (bases: the first n primes)."""
    primes: list[int] = []
    k = 2
    while len(primes) < n:
        if all(k % q for q in primes if q * q <= k):
            primes.append(k)
        k += 1
    out = []
    for b in primes:
        f, r, j = 1.0, 0.0, i
        while j > 0:
            f /= b
            r += f * (j % b)
            j //= b
        out.append(r)
    return out


def multistart(body: Body, make, tol: float, max_iter: int, restarts: int, cap: int | None = None):
    """:func:`run` from the start pose, then — for the bodies still above ``tol`` (stuck in a
    local minimum against the limits, or converging slowly) — again from up to ``restarts`` other
    starts of the chain (points of the Halton sequence over its positions, the same on every
    call, so the solve stays deterministic), keeping each body's best result.

    ``make(body)`` prepares a solver on a body and returns ``(step, score)``. ``max_iter`` bounds
    the iterations of all attempts together, ``cap`` those of one attempt (default: all of them).
    Returns the best :class:`Attempt`, its iterations summed over the attempts."""
    cap = max_iter if cap is None else max(1, min(cap, max_iter))
    ch, bk = body.chain, body.bk
    step, score = make(body)
    best = run(body, step, score, tol, cap)
    for r in range(1, restarts + 1):
        if not bk.batched:
            if best.err <= tol or best.iterations >= max_iter:
                break
            b = _fresh(body, halton(r, ch.n))
            st, sc = make(b)
            other = run(b, st, sc, tol, min(cap, max_iter - best.iterations))
            its = best.iterations + other.iterations
            if other.obj < best.obj:
                best = other
            best.iterations = its
            continue
        m = np.flatnonzero((best.err > tol) & (best.iterations < max_iter))
        if m.size == 0:
            break
        b = body.take(m)
        b.p = [np.full(m.size, s) for s in halton(r, ch.n)]
        ch.reclamp(b.p, bk, b.pose_cols)
        b.fkc = None
        st, sc = make(b)
        other = run(b, st, sc, tol, np.minimum(cap, max_iter - best.iterations[m]))
        best.iterations[m] += other.iterations
        better = other.obj < best.obj[m]
        sel = m[better]
        for i in range(ch.n):
            best.p[i][sel] = other.p[i][better]
        for k in range(ch.K):
            best.errors[k][sel] = other.errors[k][better]
        best.err[sel], best.obj[sel] = other.err[better], other.obj[better]
        if best.extra is not None:
            best.extra[sel] = other.extra[better]
    return best


def _fresh(body: Body, seed: list[float]) -> Body:
    """A copy of one body's state with the chain's positions set to ``seed``."""
    b = object.__new__(Body)
    b.__dict__.update(body.__dict__)
    b.p = list(seed)
    body.chain.reclamp(b.p, body.bk, body.pose_cols)
    b.fkc = None
    return b
