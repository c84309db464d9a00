"""Numba kernels of the root stage and the foot contacts, for large crowds.

- :func:`step_track`: one root channel at full weight moving every body (the common case of a
  walking crowd): per body, the trajectory delta between the last tick's action time and this
  one (:meth:`varteng.runtime.root.TrajectoryTrack.delta`, loops in closed form), applied to the
  body's placement, and the lift and tilt taken at the new time (``RootStage._apply``).
- :func:`sole_contacts`: every foot's heel and toe in world space, and the contact update with
  hysteresis (:meth:`varteng.runtime.contacts.Feet.points_in` then
  :meth:`varteng.runtime.contacts.FootContacts.update`).
- :func:`footlock_tick`: a tick of the planted-feet solver in one pass (the lock weights and
  held corrections of :meth:`varteng.runtime.ik.FootLock.apply`, then one damped least-squares
  step of :meth:`~varteng.runtime.ik.FootLock._solve`, the analytic Jacobian per foot).
- :func:`foot_changes`: the bodies whose feet came down or lifted, grouped per foot and kind
  (the events of :meth:`varteng.runtime.contacts.FootContacts.post`).

They give what the numpy reference gives (``tests/test_root_motion.py`` and
``tests/test_feet.py`` check them equal); the numpy code stays the reference and serves every
other case. Bodies are independent, so the first three run in chunks on the FK threads.

What makes them cheap (measured per body of a 10,000-body walking crowd): the root kernel
samples its key segment in a small helper with no scratch array and no one-key branch (a third
of its time before); a heading that does not turn costs no sine or cosine (:func:`_trig` caches
them per body, exactly the numbers computed afresh); the contact update leaves out the terms of
a turn about +Y that are 0 or 1 times a value, writes an anchor only when a foot comes down, and
writes its heel/toe and up/down choices as selections of computed values. Its loads of the foot
matrices (two of a body's 16, a kilobyte apart from the next body's: a stride the hardware
prefetcher does not follow, and FK wrote the whole crowd's matrices since) waited on memory for
about half of its time; it asks for them :data:`PREFETCH` bodies ahead (``prefetch`` in the
shared helpers), which halves its time on a 10,000-body crowd with bit-identical results.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..scene._jit_helpers import prefetch
from .contacts import CHANGE as _CHANGE
from .contacts import DOWN as _DOWN
from .contacts import HEIGHT as _HEIGHT
from .contacts import LOW as _LOW
from .contacts import LOWEST as _LOWEST
from .contacts import PREV as _PREV
from .contacts import SLIP as _SLIP
from .contacts import SPEED as _SPEED

_jit = numba.njit(cache=True, nogil=True, boundscheck=False)
#: the per-body arithmetic of the root and contact kernels may fuse a multiply and an add (one
#: rounding instead of two: results within an ulp of the numpy reference's, the same from run to
#: run on a machine), about a tenth of their time; loop counts and key segments stay exact
_fjit = numba.njit(cache=True, nogil=True, boundscheck=False, fastmath={"contract"})

LOOP_CODES = {"once": 0, "repeat": 1, "ping-pong": 2}
#: how many bodies ahead the contact kernel asks for the foot matrices
PREFETCH = 12


@_jit
def _split(L, T, loop):
    """(loops completed, time inside the action) of action time L (as TrajectoryTrack.split_time)."""
    if L < 0.0:
        L = 0.0
    if T <= 0.0:
        return 0.0, 0.0
    if loop == 1:
        k = math.floor(L / T)
        tau = L - k * T
        if tau >= T:
            return k + 1.0, 0.0
        return k, tau
    if loop == 2:
        r = L - 2.0 * T * math.floor(L / (2.0 * T))
        return 0.0, T - abs(r - T)
    return 0.0, min(L, T)


@_jit
def _segment(times, inv_dt, inv_step, tau):
    """(i, u): the key segment ``i`` (0..K-2) of time ``tau`` and the fraction ``u`` in [0, 1]
    along it, as np.searchsorted(side="right") - 1 clipped finds it (K >= 2 keys; the stage pads
    a one-key channel to two equal keys)."""
    K = times.shape[0]
    if inv_step > 0.0:  # evenly spaced keys from time 0: no search
        i = int((tau - times[0]) * inv_step) if tau > times[0] else 0
        if i > K - 2:
            i = K - 2
        # rounding at a key's time: step to the segment the search would find
        if i < K - 2 and times[i + 1] <= tau:
            i += 1
        elif i > 0 and times[i] > tau:
            i -= 1
    else:
        lo, hi = 0, K - 1  # the last key with time <= tau, within 0..K-2
        if tau >= times[0]:
            while hi - lo > 1:
                mid = (lo + hi) >> 1
                if times[mid] <= tau:
                    lo = mid
                else:
                    hi = mid
        i = lo
    u = (tau - times[i]) * inv_dt[i]
    if u < 0.0:
        u = 0.0
    elif u > 1.0:
        u = 1.0
    return i, u


@_jit
def _slerp_tilt(rot, i, u):
    """(psi, tilt x, y, z, w) of the slerp between keys i and i+1 of ``rot`` at ``u`` (as
    TrajectoryTrack.sample: the heading split off by the swing-twist decomposition about +Y)."""
    j = i + 1
    ax, ay, az, aw = rot[i, 0], rot[i, 1], rot[i, 2], rot[i, 3]
    bx, by, bz, bw = rot[j, 0], rot[j, 1], rot[j, 2], rot[j, 3]
    d = ax * bx + ay * by + az * bz + aw * bw
    if d < 0.0:
        bx, by, bz, bw = -bx, -by, -bz, -bw
        d = -d
    if d > 1.0 - 1e-9:
        wa, wb = 1.0 - u, u
    else:
        th = math.acos(min(d, 1.0))
        s = math.sin(th)
        wa, wb = math.sin((1.0 - u) * th) / s, math.sin(u * th) / s
    qx, qy, qz, qw = wa * ax + wb * bx, wa * ay + wb * by, wa * az + wb * bz, wa * aw + wb * bw
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    psi = 2.0 * math.atan2(qy, qw)
    # tilt = yaw_quat(-psi) * q
    hs, hc = math.sin(-0.5 * psi), math.cos(-0.5 * psi)
    return psi, hc * qx + hs * qz, hc * qy + hs * qw, hc * qz - hs * qx, hc * qw - hs * qy


@_jit
def _trig(h, trig, b):
    """(cos h, sin h) of body b's heading h through the cache ``trig`` (B, 3): heading, cos, sin,
    recomputed only when the heading is not the cached one (a NaN entry: never computed). The
    same numbers as computing them afresh: a heading that does not turn costs no sine."""
    if h != trig[b, 0]:
        trig[b, 0] = h
        trig[b, 1] = math.cos(h)
        trig[b, 2] = math.sin(h)
    return trig[b, 1], trig[b, 2]


@_jit
def _compose(ax, az, ap, bx, bz, bp):
    if ap == 0.0:
        return ax + bx, az + bz, bp
    c, s = math.cos(ap), math.sin(ap)
    return ax + c * bx + s * bz, az + c * bz - s * bx, ap + bp


@_jit
def _inverse(ax, az, ap):
    if ap == 0.0:
        return -ax, -az, 0.0
    c, s = math.cos(-ap), math.sin(-ap)
    return -(c * ax + s * az), -(c * az - s * ax), -ap


@_jit
def _power(ex, ez, ep, m):
    if abs(ep) < 1e-9:
        return m * ex, m * ez, m * ep
    r = complex(math.cos(ep), -math.sin(ep))
    series = (1.0 - r ** m) / (1.0 - r)
    s = complex(ex, ez) * series
    return s.real, s.imag, m * ep


@_jit
def body_time(clock, offsets, scales, b):
    """Body b's action time (s) as :meth:`ActionTime.times <varteng.runtime.timing.ActionTime.times>`
    computes it, from ``clock`` (3,) = :meth:`ActionTime.clock` (base, anchor, elapsed),
    ``offsets`` (B,) and ``scales`` (B,) or (0,) for none: the same operations in the same
    order, so the same bits without scales; with them, inlined into :func:`step_track` (which
    may fuse the multiply and the add), within an ulp of the larger term."""
    if scales.shape[0] == 0:
        return clock[0] - offsets[b]
    return (clock[1] - offsets[b]) + clock[2] * scales[b]


@_fjit
def step_track(times, pos_keys, rot_keys, inv_dt, inv_step, rotates, loop, T, step3, clock, offsets, scales,
               prev_L, prev_k, prev, pos, heading, lift, lift_state, tilt, tilt_state, fresh, trig, d, b0, b1):
    """Move bodies b0:b1 by one root channel at full weight from action times ``prev_L`` to
    this tick's (B,), each body's computed from the action clock (:func:`body_time`: ``clock``
    (3,), ``offsets`` (B,), ``scales`` (B,) or (0,)) and written to ``prev_L``, the loops it has
    completed to ``prev_k`` (B,) (read back next tick instead of splitting ``prev_L`` again: a
    division saved; NaN: not known, split it); ``prev`` (B, 3)
    the trajectory sample at ``prev_L`` (updated to the new time's), ``pos`` (B, 3),
    ``heading`` (B,), ``lift`` (B,), ``tilt`` (B, 4) updated in place, and what the stage holds
    once the channel has all of the root: ``lift_state`` (B,) ← the lift, ``tilt_state`` (B, 4)
    ← the tilt (or (0, 4): none kept), ``fresh`` (B,) ← False (the body has moved); ``trig``
    (B, 3) the heading's cosine cache (:func:`_trig`). The channel's keys: ``times`` (K,), K >= 2.

    With ``d`` (B, 3) instead of (0, 3), one of several channels blended (:func:`blend_roots`):
    the bodies do not move (``pos``, ``heading``, ``trig``, ``lift_state``, ``tilt_state`` and
    ``fresh`` unused), ``d`` gets each body's trajectory delta (dx, dz, dpsi) in its own frame and
    ``lift`` the channel's lift. (One loop for both: the delta shared through a helper, called or
    inlined, made this kernel four times slower, measured on a 10,000-body crowd.)"""
    deltas = d.shape[0] > 0
    held_tilt = tilt_state.shape[0] > 0 and not deltas
    for b in range(numba.uint64(b0), numba.uint64(b1)):  # unsigned: no negative-index wrap per access
        Lb = body_time(clock, offsets, scales, b)
        ka = prev_k[b]
        if ka != ka:  # NaN: the numpy stage moved prev_L last
            ka, _ = _split(prev_L[b], T, loop)
        kb, tb = _split(Lb, T, loop)
        i, u = _segment(times, inv_dt, inv_step, tb)
        j = i + 1
        sx = pos_keys[i, 0] + u * (pos_keys[j, 0] - pos_keys[i, 0])
        sy = pos_keys[i, 1] + u * (pos_keys[j, 1] - pos_keys[i, 1])
        sz = pos_keys[i, 2] + u * (pos_keys[j, 2] - pos_keys[i, 2])
        if rotates:
            sp, tx, ty, tz, tw = _slerp_tilt(rot_keys, i, u)
            tilt[b, 0] = tx
            tilt[b, 1] = ty
            tilt[b, 2] = tz
            tilt[b, 3] = tw
        else:
            sp = 0.0
        # d = prev^-1 (G^m) cur
        ix, iz, ip = _inverse(prev[b, 0], prev[b, 1], prev[b, 2])
        m = kb - ka
        if m != 0.0:
            gx, gz, gp = _power(step3[0], step3[1], step3[2], m)
            ix, iz, ip = _compose(ix, iz, ip, gx, gz, gp)
        dx, dz, dp = _compose(ix, iz, ip, sx, sz, sp)
        if dp != 0.0:  # into [-pi, pi) (a heading that does not turn: nothing to wrap)
            dp = (dp + math.pi) - 2.0 * math.pi * math.floor((dp + math.pi) / (2.0 * math.pi)) - math.pi
        if deltas:
            d[b, 0] = dx
            d[b, 1] = dz
            d[b, 2] = dp
        else:
            h = heading[b]
            if h == 0.0:
                pos[b, 0] += dx
                pos[b, 2] += dz
            else:
                c, s = _trig(h, trig, b)
                pos[b, 0] += c * dx + s * dz
                pos[b, 2] += c * dz - s * dx
            if dp != 0.0:
                heading[b] = h + dp
            lift_state[b] = sy
            fresh[b] = False
            if held_tilt:
                tilt_state[b, 0] = tilt[b, 0]
                tilt_state[b, 1] = tilt[b, 1]
                tilt_state[b, 2] = tilt[b, 2]
                tilt_state[b, 3] = tilt[b, 3]
        lift[b] = sy
        prev[b, 0] = sx
        prev[b, 1] = sz
        prev[b, 2] = sp
        prev_L[b] = Lb
        prev_k[b] = kb


@_fjit
def blend_roots(weights, L, d, lifts, pos, heading, lift, lift_state, trig, b0, b1):
    """Blend A root channels' deltas (:func:`step_track` with ``d``; RootStage.step with several
    writers, no tilt) and move bodies b0:b1: in blend order each channel ``a`` takes
    ``min(weights[a], what is left)`` of a body that has started it (``L[a, b] >= 0``), the
    trajectory moves by the weighted sum of the deltas ``d`` (A, B, 3) (linear in position and
    in the heading's shortest-arc change), the lift is the weighted sum of ``lifts`` (A, B) plus
    what is left times the held ``lift_state`` (B,), which takes the lift where nothing is left."""
    A = weights.shape[0]
    for b in range(numba.uint64(b0), numba.uint64(b1)):
        rem = 1.0
        dx = 0.0
        dz = 0.0
        dp = 0.0
        la = 0.0
        for a in range(A):
            w = weights[a] if L[a, b] >= 0.0 else 0.0
            take = w if w < rem else rem
            dx += take * d[a, b, 0]
            dz += take * d[a, b, 1]
            dp += take * d[a, b, 2]
            la += take * lifts[a, b]
            rem = rem - take
        # the move of step_track's own branch, written out here too: a shared helper for it (tried
        # twice, as a call and inlined in numba's IR) measured slower in the root crossfade
        h = heading[b]
        if h == 0.0:
            pos[b, 0] += dx
            pos[b, 2] += dz
        else:
            c, s = _trig(h, trig, b)
            pos[b, 0] += c * dx + s * dz
            pos[b, 2] += c * dz - s * dx
        if dp != 0.0:
            heading[b] = h + dp
        if rem <= 0.0:
            lift[b] = la
            lift_state[b] = la
        else:
            lift[b] = la + rem * lift_state[b]


@_fjit
def sole_contacts(world, joints, pts, rpos, rhead, rlift, rtilt, has_prev, dt, floor, down_h, up_h,  # noqa: C901 - a flat numba loop
                  down_v, up_v, state, flags, anchor, trig, found, where, runs, b0, b1):
    """Sole points of bodies b0:b1 — ``root[b] @ world[b, joints[f]] @ pts[f, k]``, the root
    given as the root stage keeps it: ``rpos`` (B, 3), ``rhead`` (B,), ``rlift`` (B,), ``rtilt``
    (B, 4) or (0, 4) for none (root_matrices) — and the contact update (FootContacts.update) of
    each foot's two records (:data:`varteng.runtime.contacts.STATE`): ``state`` (B, F, 12)
    float64 holds the last points' x and z (read, then overwritten), the lowest sole point, the
    slip, height and speed; ``flags`` (B, F, 4) int8 whether the foot is down, its change (+1
    came down, -1 lifted, 0) and which point is lowest (0 heel, 1 toe); ``anchor`` (B, F, 3) is
    written where a foot comes down; ``trig`` (B, 3) the heading's cosine cache (:func:`_trig`).
    The chunk's changes are listed for :func:`chunk_changes`, from index ``b0 F`` on: ``found``
    (B F,) int64 gets the code ``b · 2³² + 2 f + lifted`` of each foot that changed and
    ``where`` (B F, 3) its lowest sole point, and ``runs`` (B, 2) int64 at row ``b0`` how many
    and where the next chunk starts (``b1``): the events are then made without reading the
    crowd's arrays again. Scalars only in the loop (no views, no scratch); which of heel and toe
    is lower and whether the foot is down are selections of values computed both ways. A
    foot's loads and stores go to its two records, not to eight arrays (fewer pointers to keep:
    0.88x the time with one array each, measured on a 10,000-body crowd). ``world`` must be
    C-contiguous (the prefetch of the foot matrices :data:`PREFETCH` bodies ahead indexes it
    flat)."""
    F = joints.shape[0]
    tilted = rtilt.shape[0] > 0
    inv_dt = 1.0 / dt if dt > 0.0 else 0.0
    measure = has_prev and dt > 0.0
    J16 = numba.uint64(world.shape[1] * 16)  # elements from one body's matrices to the next's
    first = numba.int64(b0) * F  # this chunk's part of ``found``
    n_found = 0
    for b in range(numba.uint64(b0), numba.uint64(b1)):  # unsigned: no negative-index wrap per access
        if b + PREFETCH < b1:  # the foot matrices of a body a few ahead (both cache lines of each)
            for f in range(F):
                at = (b + numba.uint64(PREFETCH)) * J16 + numba.uint64(joints[f] * 16)
                prefetch(world, at)
                prefetch(world, at + 11)
        h = rhead[b]
        if tilted:
            hs, hc = math.sin(0.5 * h), math.cos(0.5 * h)
            tx, ty, tz, tw = rtilt[b, 0], rtilt[b, 1], rtilt[b, 2], rtilt[b, 3]
            qx, qy, qz, qw = hc * tx + hs * tz, hc * ty + hs * tw, hc * tz - hs * tx, hc * tw - hs * ty
            r00, r01, r02 = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)
            r10, r11, r12 = 2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)
            r20, r21, r22 = 2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)
        else:
            c, s = _trig(h, trig, b)
            r00, r01, r02 = c, 0.0, s
            r10, r11, r12 = 0.0, 1.0, 0.0
            r20, r21, r22 = -s, 0.0, c
        r03 = rpos[b, 0]
        r13 = rpos[b, 1] + rlift[b]
        r23 = rpos[b, 2]
        for f in range(numba.uint64(F)):
            j = numba.uint64(joints[f])
            w00, w01, w02, w03 = world[b, j, 0, 0], world[b, j, 0, 1], world[b, j, 0, 2], world[b, j, 0, 3]
            w10, w11, w12, w13 = world[b, j, 1, 0], world[b, j, 1, 1], world[b, j, 1, 2], world[b, j, 1, 3]
            w20, w21, w22, w23 = world[b, j, 2, 0], world[b, j, 2, 1], world[b, j, 2, 2], world[b, j, 2, 3]
            # heel (k=0) and toe (k=1)
            x, y, z = pts[f, 0, 0], pts[f, 0, 1], pts[f, 0, 2]
            wx = w00 * x + w01 * y + w02 * z + w03
            wy = w10 * x + w11 * y + w12 * z + w13
            wz = w20 * x + w21 * y + w22 * z + w23
            x, y, z = pts[f, 1, 0], pts[f, 1, 1], pts[f, 1, 2]
            vx = w00 * x + w01 * y + w02 * z + w03
            vy = w10 * x + w11 * y + w12 * z + w13
            vz = w20 * x + w21 * y + w22 * z + w23
            if tilted:
                ax = r00 * wx + r01 * wy + r02 * wz + r03
                ay = r10 * wx + r11 * wy + r12 * wz + r13
                az = r20 * wx + r21 * wy + r22 * wz + r23
                bx = r00 * vx + r01 * vy + r02 * vz + r03
                by = r10 * vx + r11 * vy + r12 * vz + r13
                bz = r20 * vx + r21 * vy + r22 * vz + r23
            else:  # Ry(h): the same sums without the terms that are 0 and 1 times a value
                ax = r00 * wx + r02 * wz + r03
                ay = wy + r13
                az = r20 * wx + r22 * wz + r23
                bx = r00 * vx + r02 * vz + r03
                by = vy + r13
                bz = r20 * vx + r22 * vz + r23
            ha = ay - floor
            hb = by - floor
            toe = hb < ha  # argmin: the heel on a tie
            lx = bx if toe else ax
            ly = by if toe else ay
            lz = bz if toe else az
            hgt = hb if toe else ha
            mx = 0.0
            mz = 0.0
            if measure:
                mx = lx - (state[b, f, _PREV + 2] if toe else state[b, f, _PREV])
                mz = lz - (state[b, f, _PREV + 3] if toe else state[b, f, _PREV + 1])
            v = math.sqrt(mx * mx + mz * mz) * inv_dt
            state[b, f, _PREV] = ax  # the horizontal coordinates only: all a speed needs
            state[b, f, _PREV + 1] = az
            state[b, f, _PREV + 2] = bx
            state[b, f, _PREV + 3] = bz
            state[b, f, _LOWEST] = lx
            state[b, f, _LOWEST + 1] = ly
            state[b, f, _LOWEST + 2] = lz
            was = flags[b, f, _DOWN] != 0
            now = (hgt <= (up_h if was else down_h)) & (v <= (up_v if was else down_v))
            came = now & (not was)
            stay = now & was
            # slip += the motion while the foot stays down (numpy's ``slip += where(stay, moved, 0)``)
            state[b, f, _SLIP] += mx if stay else 0.0
            state[b, f, _SLIP + 2] += mz if stay else 0.0
            flags[b, f, _CHANGE] = (1 if came else 0) - (1 if was & (not now) else 0)
            if now != was:  # a few feet a tick (one branch for all that a change writes)
                at = first + n_found
                found[at] = (numba.int64(b) << 32) | (2 * numba.int64(f) + (1 if was else 0))
                where[at, 0] = lx
                where[at, 1] = ly
                where[at, 2] = lz
                n_found += 1
                if came:  # the other anchors left clean
                    anchor[b, f, 0] = lx
                    anchor[b, f, 1] = ly
                    anchor[b, f, 2] = lz
                    state[b, f, _SLIP] = 0.0
                    state[b, f, _SLIP + 2] = 0.0
            flags[b, f, _LOW] = 1 if toe else 0
            flags[b, f, _DOWN] = 1 if now else 0
            state[b, f, _HEIGHT] = hgt
            state[b, f, _SPEED] = v
    runs[b0, 0] = n_found
    runs[b0, 1] = b1


@_jit
def footlock_tick(W, pose, pts, low, down, slip, lowest, floor, weight, step, locked, offset_out, root, error,  # noqa: C901 - a flat numba loop
                  joints, dofs, dof_joint, dof_slot, joint_dofs, parent, offset, axis, centre, K, aaT, lo, hi,
                  has_evo, evo, lam2, b0, b1):
    """One tick of FootLock.apply for bodies b0:b1 in one pass (its numpy reference: the lock
    weights, the correction of each foot held while it is down, then FootLock._solve's one damped
    least-squares step). Per body and foot: ``locked`` (B, F) ← 1 while ``down``, else ramping
    down by ``step``; while down, ``offset_out`` (B, F, 3) ← the contact's slip back (``-slip``)
    and up out of the floor (``floor - lowest`` y, if positive); the sole point in contact
    (``pts[f, low[b, f]]``, foot coordinates) moves by the weighted offset turned into the body's
    frame (``root`` (B, 4, 4)), through the leg DOFs ``dofs[f]`` (-1 padded) with the analytic
    Jacobian from the world matrices ``W`` (B, J, 4, 4) of ``pose`` (B, D), changed in place
    (clamped to [0, 1]); ``error`` (B, F) gets how far (m) that was."""
    F, n = dofs.shape
    Jm = np.zeros((3, n))
    R = np.empty((3, 3))
    R2 = np.empty((3, 3))
    Re = np.empty((3, 3))
    t = np.empty(3)
    c = np.empty(3)
    v = np.empty(3)
    for b in range(b0, b1):
        for f in range(F):
            if down[b, f]:
                lk = 1.0
                offset_out[b, f, 0] = -slip[b, f, 0]
                under = floor - lowest[b, f, 1]
                offset_out[b, f, 1] = under if under > 0.0 else 0.0
                offset_out[b, f, 2] = -slip[b, f, 2]
            else:
                lk = locked[b, f] - step
                if lk < 0.0:
                    lk = 0.0
            locked[b, f] = lk
            wgt = lk * weight
            if not wgt > 0.0:
                error[b, f] = 0.0
                continue
            sx, sy, sz = offset_out[b, f, 0] * wgt, offset_out[b, f, 1] * wgt, offset_out[b, f, 2] * wgt
            # the world shift in the body's frame: R^T s
            ex = root[b, 0, 0] * sx + root[b, 1, 0] * sy + root[b, 2, 0] * sz
            ey = root[b, 0, 1] * sx + root[b, 1, 1] * sy + root[b, 2, 1] * sz
            ez = root[b, 0, 2] * sx + root[b, 1, 2] * sy + root[b, 2, 2] * sz
            error[b, f] = math.sqrt(ex * ex + ey * ey + ez * ez)
            k_ = low[b, f]
            px, py, pz = pts[f, k_, 0], pts[f, k_, 1], pts[f, k_, 2]
            jf = joints[f]
            Wf = W[b, jf]
            nx = Wf[0, 0] * px + Wf[0, 1] * py + Wf[0, 2] * pz + Wf[0, 3]
            ny = Wf[1, 0] * px + Wf[1, 1] * py + Wf[1, 2] * pz + Wf[1, 3]
            nz = Wf[2, 0] * px + Wf[2, 1] * py + Wf[2, 2] * pz + Wf[2, 3]
            for k in range(n):
                d = dofs[f, k]
                Jm[0, k] = 0.0
                Jm[1, k] = 0.0
                Jm[2, k] = 0.0
                if d < 0:
                    continue
                j = dof_joint[d]
                par = parent[j]
                # base = W[par] @ offset[j] (rows 0..2)
                for r in range(3):
                    for q in range(3):
                        acc = 0.0
                        for m in range(3):
                            pw = W[b, par, r, m] if par >= 0 else (1.0 if r == m else 0.0)
                            acc += pw * offset[j, m, q]
                        R[r, q] = acc
                    acc = offset[j, r, 3] if par < 0 else W[b, par, r, 3]
                    if par >= 0:
                        for m in range(3):
                            acc += W[b, par, r, m] * offset[j, m, 3]
                    t[r] = acc
                for s_ in range(dof_slot[d]):
                    e = joint_dofs[j, s_]
                    a = lo[e] + pose[b, e] * (hi[e] - lo[e])
                    ca, sa = math.cos(a), math.sin(a)
                    for r in range(3):
                        for q in range(3):
                            Re[r, q] = (ca if r == q else 0.0) + sa * K[e, r, q] + (1.0 - ca) * aaT[e, r, q]
                    _dof_centre(e, pose[b, e], centre, has_evo, evo, c)
                    # t += R @ (c - Re c); R = R @ Re
                    for r in range(3):
                        v[r] = c[r] - (Re[r, 0] * c[0] + Re[r, 1] * c[1] + Re[r, 2] * c[2])
                    for r in range(3):
                        t[r] += R[r, 0] * v[0] + R[r, 1] * v[1] + R[r, 2] * v[2]
                    for r in range(3):
                        for q in range(3):
                            R2[r, q] = R[r, 0] * Re[0, q] + R[r, 1] * Re[1, q] + R[r, 2] * Re[2, q]
                    for r in range(3):
                        for q in range(3):
                            R[r, q] = R2[r, q]
                _dof_centre(d, pose[b, d], centre, has_evo, evo, c)
                ax = R[0, 0] * axis[d, 0] + R[0, 1] * axis[d, 1] + R[0, 2] * axis[d, 2]
                ay = R[1, 0] * axis[d, 0] + R[1, 1] * axis[d, 1] + R[1, 2] * axis[d, 2]
                az = R[2, 0] * axis[d, 0] + R[2, 1] * axis[d, 1] + R[2, 2] * axis[d, 2]
                cx = R[0, 0] * c[0] + R[0, 1] * c[1] + R[0, 2] * c[2] + t[0]
                cy = R[1, 0] * c[0] + R[1, 1] * c[1] + R[1, 2] * c[2] + t[1]
                cz = R[2, 0] * c[0] + R[2, 1] * c[1] + R[2, 2] * c[2] + t[2]
                lx, ly, lz = nx - cx, ny - cy, nz - cz
                span = hi[d] - lo[d]
                Jm[0, k] = (ay * lz - az * ly) * span
                Jm[1, k] = (az * lx - ax * lz) * span
                Jm[2, k] = (ax * ly - ay * lx) * span
            # A = J J^T + lam2 I (3x3, symmetric), y = A^-1 e by Cramer's rule, dq = J^T y
            a00 = lam2
            a01 = 0.0
            a02 = 0.0
            a11 = lam2
            a12 = 0.0
            a22 = lam2
            for k in range(n):
                a00 += Jm[0, k] * Jm[0, k]
                a01 += Jm[0, k] * Jm[1, k]
                a02 += Jm[0, k] * Jm[2, k]
                a11 += Jm[1, k] * Jm[1, k]
                a12 += Jm[1, k] * Jm[2, k]
                a22 += Jm[2, k] * Jm[2, k]
            c00 = a11 * a22 - a12 * a12
            c01 = a02 * a12 - a01 * a22
            c02 = a01 * a12 - a02 * a11
            det = a00 * c00 + a01 * c01 + a02 * c02
            if det == 0.0:
                continue
            c11 = a00 * a22 - a02 * a02
            c12 = a01 * a02 - a00 * a12
            c22 = a00 * a11 - a01 * a01
            y0 = (c00 * ex + c01 * ey + c02 * ez) / det
            y1 = (c01 * ex + c11 * ey + c12 * ez) / det
            y2 = (c02 * ex + c12 * ey + c22 * ez) / det
            for k in range(n):
                d = dofs[f, k]
                if d < 0:
                    continue
                nv = pose[b, d] + Jm[0, k] * y0 + Jm[1, k] * y1 + Jm[2, k] * y2
                pose[b, d] = 0.0 if nv < 0.0 else (1.0 if nv > 1.0 else nv)




@_jit
def _dof_centre(d, p, centre, has_evo, evo, out):
    """The rotation centre of DOF d at position p (its evoluta moves it), into out (3,)."""
    out[0] = centre[d, 0]
    out[1] = centre[d, 1]
    out[2] = centre[d, 2]
    if has_evo[d]:
        u = 0.0 if p < 0.0 else (1.0 if p > 1.0 else p)
        w = 1.0 - u
        b0, b1, b2, b3 = w * w * w, 3.0 * w * w * u, 3.0 * w * u * u, u * u * u
        for r in range(3):
            out[r] += b0 * evo[d, 0, r] + b1 * evo[d, 1, r] + b2 * evo[d, 2, r] + b3 * evo[d, 3, r]


@_jit
def _grouped(codes, where, n, F):
    """The feet that changed, ``codes[:n]`` (``b · 2³² + g``, g = 2 f + lifted: no division to
    take them apart; in increasing order) with their lowest sole points ``where[:n]``, grouped
    per foot and kind: (bodies, positions, starts) as :func:`foot_changes` returns them."""
    starts = np.zeros(2 * F + 1, np.int64)
    low = (1 << 32) - 1
    for i in range(n):
        starts[(codes[i] & low) + 1] += 1
    for g in range(2 * F):
        starts[g + 1] += starts[g]
    bodies = np.empty(n, np.int64)
    positions = np.empty((n, 3))
    fill = starts[:2 * F].copy()
    for i in range(n):
        c = codes[i]
        g = c & low
        r = fill[g]
        bodies[r] = c >> 32
        positions[r, 0] = where[i, 0]
        positions[r, 1] = where[i, 1]
        positions[r, 2] = where[i, 2]
        fill[g] = r + 1
    return bodies, positions, starts


@_jit
def foot_changes(flags, state, found):
    """The (body, foot) pairs whose contact changed, grouped: ``bodies`` (n,) int64, their
    ``positions`` (n, 3) (the lowest sole point of ``state``) and ``starts`` (2F + 1,), so that
    ``bodies[starts[2f]:starts[2f + 1]]`` are the bodies whose foot f came down (the change of
    ``flags`` +1) and ``bodies[starts[2f + 1]:starts[2f + 2]]`` those whose foot f lifted (-1),
    each in increasing order (what FootContacts.post finds with numpy); ``flags`` and ``state``
    are a FootContacts' two records per foot (:func:`sole_contacts`). ``found`` (B F + 1,) int64
    is scratch kept by the caller (a new one each tick would be fresh pages of memory each tick)."""
    B, F = flags.shape[0], flags.shape[1]
    n = 0
    for b in range(B):  # the few that changed, without a branch per foot
        for f in range(F):
            found[n] = b * F + f
            n += flags[b, f, _CHANGE] != 0
    where = np.empty((n, 3))
    for i in range(n):
        k = found[i]
        b, f = k // F, k % F
        found[i] = (b << 32) | (2 * f + (1 if flags[b, f, _CHANGE] < 0 else 0))
        where[i, 0] = state[b, f, _LOWEST]
        where[i, 1] = state[b, f, _LOWEST + 1]
        where[i, 2] = state[b, f, _LOWEST + 2]
    return _grouped(found, where, n, F)


@_jit
def chunk_changes(found, where, runs, F):
    """:func:`foot_changes` from the lists :func:`sole_contacts` made chunk by chunk (``found``
    (B F,), ``where`` (B F, 3) and ``runs`` (B, 2), changed in place), without a pass over every
    foot: the chunks are followed from body 0 (each row ``runs[b0]`` names the next chunk's
    first body), their lists moved together in order. Every body must have been in a chunk of
    this tick."""
    B = runs.shape[0]
    n = 0
    b = 0
    while b < B:
        m = runs[b, 0]
        at = b * F
        for i in range(m):  # n <= at: moving down in order overwrites only entries already moved
            found[n + i] = found[at + i]
            where[n + i, 0] = where[at + i, 0]
            where[n + i, 1] = where[at + i, 1]
            where[n + i, 2] = where[at + i, 2]
        n += m
        nxt = runs[b, 1]
        if nxt <= b:
            raise ValueError("chunk_changes: the chunks' lists do not cover every body")
        b = nxt
    return _grouped(found, where, n, F)
