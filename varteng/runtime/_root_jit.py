"""Numba kernels of the root stage and the foot contacts, for large crowds.

- :func:`step_track`: one root channel at full weight moving every body (the common case of a
  walking crowd): per body, the trajectory delta between the last tick's action time and this
  one (:meth:`varteng.runtime.root.TrajectoryTrack.delta`, loops in closed form), applied to the
  body's placement, and the lift and tilt taken at the new time (``RootStage._apply``).
- :func:`sole_contacts`: every foot's heel and toe in world space, and the contact update with
  hysteresis (:meth:`varteng.runtime.contacts.Feet.points_in` then
  :meth:`varteng.runtime.contacts.FootContacts.update`).

Both give what the numpy reference gives (``tests/test_root_motion.py`` checks them equal); the
numpy code stays the reference and serves every other case. Bodies are independent, so both run
in chunks on the FK threads.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True, boundscheck=False)

LOOP_CODES = {"once": 0, "repeat": 1, "ping-pong": 2}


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
def _sample(times, pos, rot, inv_dt, rotates, tau, out, inv_step):
    """Trajectory (x, z, psi), lift and tilt quaternion of the track at tau, into out[0:8]:
    x, z, psi, lift, tx, ty, tz, tw (as TrajectoryTrack.sample: linear position, slerp rotation,
    the heading split off by the swing-twist decomposition about +Y)."""
    K = times.shape[0]
    if K == 1:
        i = 0
        u = 0.0
    else:
        lo, hi = 0, K - 1  # the last key with time <= tau, within 0..K-2
        if inv_step > 0.0:  # evenly spaced keys from time 0: no search
            i = int((tau - times[0]) * inv_step) if tau > times[0] else 0
            if i > K - 2:
                i = K - 2
            # rounding at a key's time: step to the segment the search would find
            if i < K - 2 and times[i + 1] <= tau:
                i += 1
            elif i > 0 and times[i] > tau:
                i -= 1
        elif tau < times[0]:
            i = 0
        else:
            while hi - lo > 1:
                mid = (lo + hi) >> 1
                if times[mid] <= tau:
                    lo = mid
                else:
                    hi = mid
            i = lo
        if i > K - 2:
            i = K - 2
        u = (tau - times[i]) * inv_dt[i]
        if u < 0.0:
            u = 0.0
        elif u > 1.0:
            u = 1.0
    j = i + 1 if K > 1 else 0
    px = pos[i, 0] + u * (pos[j, 0] - pos[i, 0])
    py = pos[i, 1] + u * (pos[j, 1] - pos[i, 1])
    pz = pos[i, 2] + u * (pos[j, 2] - pos[i, 2])
    out[0] = px
    out[1] = pz
    out[3] = py
    if not rotates:
        out[2] = 0.0
        out[4] = 0.0
        out[5] = 0.0
        out[6] = 0.0
        out[7] = 1.0
        return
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
    out[2] = psi
    # tilt = yaw_quat(-psi) * q
    hs, hc = math.sin(-0.5 * psi), math.cos(-0.5 * psi)
    out[4] = hc * qx + hs * qz
    out[5] = hc * qy + hs * qw
    out[6] = hc * qz - hs * qx
    out[7] = hc * qw - hs * qy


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
def step_track(times, pos_keys, rot_keys, inv_dt, inv_step, rotates, loop, T, step3, L, prev_L, prev,
               pos, heading, lift, tilt, b0, b1):
    """Move bodies b0:b1 by one root channel at full weight from action times ``prev_L`` to
    ``L`` (B,); ``prev`` (B, 3) the trajectory sample at ``prev_L`` (updated to ``L``'s),
    ``pos`` (B, 3), ``heading`` (B,), ``lift`` (B,), ``tilt`` (B, 4) updated in place."""
    out = np.empty(8)
    for b in range(b0, b1):
        ka, _ = _split(prev_L[b], T, loop)
        kb, tb = _split(L[b], T, loop)
        _sample(times, pos_keys, rot_keys, inv_dt, rotates, tb, out, inv_step)
        # d = prev^-1 (G^m) cur
        ix, iz, ip = _inverse(prev[b, 0], prev[b, 1], prev[b, 2])
        m = kb - ka
        if m != 0.0:
            gx, gz, gp = _power(step3[0], step3[1], step3[2], m)
            ix, iz, ip = _compose(ix, iz, ip, gx, gz, gp)
        dx, dz, dp = _compose(ix, iz, ip, out[0], out[1], out[2])
        dp = (dp + math.pi) - 2.0 * math.pi * math.floor((dp + math.pi) / (2.0 * math.pi)) - math.pi
        h = heading[b]
        if h == 0.0:
            pos[b, 0] += dx
            pos[b, 2] += dz
        else:
            c, s = math.cos(h), math.sin(h)
            pos[b, 0] += c * dx + s * dz
            pos[b, 2] += c * dz - s * dx
        if dp != 0.0:
            heading[b] = h + dp
        lift[b] = out[3]
        if rotates:
            tilt[b, 0] = out[4]
            tilt[b, 1] = out[5]
            tilt[b, 2] = out[6]
            tilt[b, 3] = out[7]
        prev[b, 0] = out[0]
        prev[b, 1] = out[1]
        prev[b, 2] = out[2]
        prev_L[b] = L[b]


@_jit
def sole_contacts(world, joints, pts, rpos, rhead, rlift, rtilt, has_prev, prev, dt, floor, down_h, up_h,
                  down_v, up_v, down, anchor, slip, height, speed, lowest, change, b0, b1):
    """Sole points of bodies b0:b1 — ``root[b] @ world[b, joints[f]] @ pts[f, k]``, the root
    given as the root stage keeps it: ``rpos`` (B, 3), ``rhead`` (B,), ``rlift`` (B,), ``rtilt``
    (B, 4) or (0, 4) for none (root_matrices) — and the contact update (FootContacts.update):
    ``prev`` (B, F, 2, 3) holds the last points (read, then overwritten), ``change`` (B, F) int8
    gets +1 (came down), -1 (lifted) or 0."""
    F = joints.shape[0]
    q = np.empty((2, 3))
    R = np.empty((3, 4))
    tilted = rtilt.shape[0] > 0
    for b in range(b0, b1):
        # the root matrix: T(x, y + lift, z) Ry(heading) tilt
        h = rhead[b]
        hs, hc = math.sin(0.5 * h), math.cos(0.5 * h)
        if tilted:
            tx, ty, tz, tw = rtilt[b, 0], rtilt[b, 1], rtilt[b, 2], rtilt[b, 3]
            qx, qy, qz, qw = hc * tx + hs * tz, hc * ty + hs * tw, hc * tz - hs * tx, hc * tw - hs * ty
        else:
            qx, qy, qz, qw = 0.0, hs, 0.0, hc
        R[0, 0] = 1 - 2 * (qy * qy + qz * qz)
        R[0, 1] = 2 * (qx * qy - qz * qw)
        R[0, 2] = 2 * (qx * qz + qy * qw)
        R[1, 0] = 2 * (qx * qy + qz * qw)
        R[1, 1] = 1 - 2 * (qx * qx + qz * qz)
        R[1, 2] = 2 * (qy * qz - qx * qw)
        R[2, 0] = 2 * (qx * qz - qy * qw)
        R[2, 1] = 2 * (qy * qz + qx * qw)
        R[2, 2] = 1 - 2 * (qx * qx + qy * qy)
        R[0, 3] = rpos[b, 0]
        R[1, 3] = rpos[b, 1] + rlift[b]
        R[2, 3] = rpos[b, 2]
        for f in range(F):
            W = world[b, joints[f]]
            for k in range(2):
                x, y, z = pts[f, k, 0], pts[f, k, 1], pts[f, k, 2]
                wx = W[0, 0] * x + W[0, 1] * y + W[0, 2] * z + W[0, 3]
                wy = W[1, 0] * x + W[1, 1] * y + W[1, 2] * z + W[1, 3]
                wz = W[2, 0] * x + W[2, 1] * y + W[2, 2] * z + W[2, 3]
                q[k, 0] = R[0, 0] * wx + R[0, 1] * wy + R[0, 2] * wz + R[0, 3]
                q[k, 1] = R[1, 0] * wx + R[1, 1] * wy + R[1, 2] * wz + R[1, 3]
                q[k, 2] = R[2, 0] * wx + R[2, 1] * wy + R[2, 2] * wz + R[2, 3]
            low = 1 if q[1, 1] - floor < q[0, 1] - floor else 0
            h = q[low, 1] - floor
            mx = 0.0
            mz = 0.0
            v = 0.0
            if has_prev and dt > 0.0:
                mx = q[low, 0] - prev[b, f, low, 0]
                mz = q[low, 2] - prev[b, f, low, 2]
                v = math.hypot(mx, mz) / dt
            for k in range(2):
                prev[b, f, k, 0] = q[k, 0]
                prev[b, f, k, 1] = q[k, 1]
                prev[b, f, k, 2] = q[k, 2]
            lowest[b, f, 0] = q[low, 0]
            lowest[b, f, 1] = q[low, 1]
            lowest[b, f, 2] = q[low, 2]
            was = down[b, f]
            if was:
                now = h <= up_h and v <= up_v
            else:
                now = h <= down_h and v <= down_v
            c = 0
            if now and not was:
                c = 1
                anchor[b, f, 0] = q[low, 0]
                anchor[b, f, 1] = q[low, 1]
                anchor[b, f, 2] = q[low, 2]
                slip[b, f, 0] = 0.0
                slip[b, f, 2] = 0.0
            elif was and not now:
                c = -1
            elif now and was:
                slip[b, f, 0] += mx
                slip[b, f, 2] += mz
            change[b, f] = c
            down[b, f] = now
            height[b, f] = h
            speed[b, f] = v
