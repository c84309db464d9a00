"""glTF animations → :class:`~varteng.runtime.keyframe.KeyframeAction`
(``varteng.load_action("x.glb", scene, animation=0 | "name")``).

- A joint's rotation channel becomes its three DOF curves: the rotation relative to the node's
  rest rotation, as Euler angles in the order of the joint's DOFs (:mod:`.importer`), unwrapped
  along time (no ±180° flips), as normalised positions. LINEAR keys become ``linear`` keys, STEP
  ``step`` keys, CUBICSPLINE ``hermite`` keys whose slopes are the derivative of the angles of the
  file's curve. Where the angle curve between two keys strays from the file's rotation (slerp or
  the normalised cubic) by more than :data:`ROT_TOL`, a key is added in the middle, recursively.
- The translation channel of the top joint becomes the action's root channel
  (:class:`~varteng.runtime.RootKey`): the root's displacement from its rest position, in the
  coordinates of the scene (the nodes above the joint included), with the identity rotation
  (the root's turning stays in its DOFs). Cubic translations get keys added to within
  :data:`POS_TOL` metres.
- Other channels do not map onto V-ART joints, which rotate only: a translation or scale that
  changes is reported in one warning and left out; morph weights are ignored.
"""

from __future__ import annotations

import math
import os
import warnings
from typing import NamedTuple

import numpy as np

from ...errors import VartengError
from ...limits import MAX_KEYS
from ...runtime.keyframe import Channel, KeyframeAction
from ...scene.model import DOF_IDS, Scene
from .rig import Animation, Rig, Sampler, load_rig
from .rotations import euler_to_quat, matrix_to_euler, order_axes, quat_conj, quat_mul, quat_to_matrix

ROT_TOL = 5e-4  # radians between the V-ART curve and the file's rotation, between keys
POS_TOL = 1e-5  # metres, root translation between keys
MAX_SPLITS = 12  # rounds of key insertion (each halves the remaining long segments)


# -- the file's own curves ------------------------------------------------------------------------
def _segment(times: np.ndarray, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment index k (key k to k+1), its parameter u in [0, 1] and duration for times ``ts``."""
    K = len(times)
    if K == 1:
        z = np.zeros(len(ts), dtype=np.int64)
        return z, np.zeros(len(ts)), np.ones(len(ts))
    k = np.clip(np.searchsorted(times, ts, side="right") - 1, 0, K - 2)
    dt = times[k + 1] - times[k]
    u = np.clip((ts - times[k]) / dt, 0.0, 1.0)
    return k, u, dt


def sample(s: Sampler, ts: np.ndarray) -> np.ndarray:
    """The sampler's value at times ``ts`` (n,) as glTF defines it: (n, 4) unit quaternions or (n, 3)."""
    K, w = len(s.times), s.values.shape[1]
    v = s.values.reshape(K, 3, w) if s.interpolation == "CUBICSPLINE" else s.values
    return sample_batch(s.times, v[None], s.interpolation, ts)[0]


def sample_batch(times: np.ndarray, values: np.ndarray, interpolation: str, ts: np.ndarray,
                 arcs: Arcs | None = None) -> np.ndarray:
    """Values at ``ts`` (n,) of G channels sharing key ``times`` (K,): ``values`` (G, K, w), or
    (G, K, 3, w) (in-tangent, value, out-tangent) for CUBICSPLINE → (G, n, w); w = 4 quaternions
    (normalised; LINEAR is slerp, through ``arcs``, :func:`arcs` of ``values`` made once when
    the same keys are sampled many times) or 3."""
    ts = np.asarray(ts, dtype=np.float64)
    K = len(times)
    w = values.shape[-1]
    k, u, dt = _segment(times, ts)
    if interpolation == "CUBICSPLINE":
        if K == 1:
            out = np.repeat(values[:, :1, 1], len(ts), 1)
        else:
            u2, u3 = u * u, u * u * u
            h = [2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * dt, -2 * u3 + 3 * u2, (u3 - u2) * dt]
            out = (h[0][:, None] * values[:, k, 1] + h[1][:, None] * values[:, k, 2]
                   + h[2][:, None] * values[:, k + 1, 1] + h[3][:, None] * values[:, k + 1, 0])
    elif K == 1:
        out = np.repeat(values[:, :1], len(ts), 1)
    elif interpolation == "STEP":
        out = np.where((ts >= times[-1])[None, :, None], values[:, -1:], values[:, k])
    elif w == 4:
        return slerp_at(arcs if arcs is not None else make_arcs(values), k, u)
    else:
        out = values[:, k] + u[None, :, None] * (values[:, k + 1] - values[:, k])
    if w == 4:
        out = out / np.maximum(np.sqrt(np.einsum("...i,...i->...", out, out))[..., None], 1e-300)
    return out


class Arcs(NamedTuple):
    """The K - 1 great arcs of G quaternion channels of K keys, for slerp: ``q0``, ``q1`` (G, K-1, 4)
    the arc's ends (``q1`` on ``q0``'s side: the shortest arc), ``theta`` (G, K-1) its angle,
    ``sin`` (G, K-1) ``sin theta`` (1 where the ends nearly agree: ``near``, a linear blend)."""

    q0: np.ndarray
    q1: np.ndarray
    theta: np.ndarray
    sin: np.ndarray
    near: np.ndarray


def make_arcs(q: np.ndarray) -> Arcs:
    """:class:`Arcs` between consecutive keys of unit quaternions ``q`` (G, K, 4), K >= 2."""
    q0, q1 = q[:, :-1], q[:, 1:]
    d = np.einsum("...i,...i->...", q0, q1)
    q1 = np.where((d < 0.0)[..., None], -q1, q1)
    d = np.abs(d)
    near = d > 1.0 - 1e-9
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    return Arcs(q0, q1, theta, np.where(near, 1.0, np.sin(theta)), near)


def slerp_at(arcs: Arcs, k: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Unit quaternions (G, n, 4) at fractions ``u`` (n,) along arcs ``k`` (n,) of ``arcs`` (the
    slerp of :func:`varteng.runtime.root.slerp`, with the arcs' angles computed once)."""
    th, s, near = np.take(arcs.theta, k, 1), np.take(arcs.sin, k, 1), np.take(arcs.near, k, 1)
    a = np.where(near, 1.0 - u, np.sin((1.0 - u) * th) / s)
    b = np.where(near, u, np.sin(u * th) / s)
    q = a[..., None] * np.take(arcs.q0, k, 1) + b[..., None] * np.take(arcs.q1, k, 1)
    return q / np.sqrt((q * q).sum(axis=-1))[..., None]


# -- rotation → DOF curves --------------------------------------------------------------------------
def joint_orders(scene: Scene, names: list[str]) -> list[str]:
    """The Euler order (``"XYZ"``...) of the DOFs of each joint of ``names``: each must be a ball
    joint of three DOFs about X, Y and Z through its origin (what :mod:`.importer` makes)."""
    sk = scene.skeleton
    d = sk.joint_dofs[[sk.joint_index(n) for n in names]]  # (G, 3), -1 where a joint has fewer
    ax = np.abs(sk.axis[d])  # (G, 3 DOFs, 3)
    k = np.argmax(ax, axis=-1)
    ball = (d >= 0).all(axis=1) & (np.take_along_axis(ax, k[..., None], -1)[..., 0] >= 1 - 1e-9).all(axis=1) \
        & (sk.centre[d] == 0).all(axis=(1, 2))
    out = ["".join("XYZ"[i] for i in row) for row in k.tolist()]
    for g in np.flatnonzero(~ball | (np.sort(k, axis=1) != [0, 1, 2]).any(axis=1)).tolist()[:1]:
        if not ball[g]:
            raise VartengError(f"joint '{names[g]}' of the scene is not a ball joint of three DOFs about X, Y and Z "
                               f"through its origin (load the scene from the glTF file itself)")
        raise VartengError(f"joint '{names[g]}' of the scene has DOF axes {out[g]}, not X, Y and Z")
    return out


class RotationBatch:
    """The rotation channels of G joints that share key times and interpolation, relative to each
    joint's rest rotation, as Euler angles in each joint's order. Arrays are (G, n, ...).

    ``samplers`` (G) of one animation, ``rests`` (G, 4) the joints' rest rotations (x y z w),
    ``orders`` (G) their Euler orders (:func:`joint_orders`)."""

    def __init__(self, samplers: list[Sampler], rests: np.ndarray, orders: list[str]):
        s0 = samplers[0]
        self.times = s0.times
        self.interpolation = s0.interpolation
        K = len(s0.times)
        shape = (K, 3, 4) if s0.interpolation == "CUBICSPLINE" else (K, 4)
        rest_inv = quat_conj(rests)[:, None, None, :] if len(shape) == 3 else quat_conj(rests)[:, None, :]
        # relative to the rest rotation once, at the keys: every curve of glTF's (slerp, the
        # normalised cubic, steps) commutes with a fixed rotation's product on the left
        self.values = quat_mul(rest_inv, np.stack([s.values.reshape(shape) for s in samplers]))
        self.arcs = make_arcs(self.values) if s0.interpolation == "LINEAR" and K > 1 else None
        self.orders = orders
        self.axes_rows = order_axes(orders)  # (G, 3) axis indices of each joint's order
        self.axes = self.axes_rows[:, None, :]  # (G, 1, 3): broadcast over times
        self.parity = np.where((self.axes_rows[:, 1] - self.axes_rows[:, 0]) % 3 == 1, 1.0, -1.0)
        self.groups = {o: np.array([g for g, x in enumerate(orders) if x == o]) for o in sorted(set(orders))}

    def rel_quat(self, ts: np.ndarray | None) -> np.ndarray:
        """The file's rotations at ``ts`` (None: at its keys) relative to the rest rotations, unit
        quaternions (G, n, 4)."""
        if ts is None:
            if self.interpolation != "CUBICSPLINE":
                return self.values
            v = self.values[:, :, 1]
            return v / np.sqrt((v * v).sum(axis=-1))[..., None]
        return sample_batch(self.times, self.values, self.interpolation, ts, self.arcs)

    def rel(self, ts: np.ndarray | None) -> np.ndarray:
        return quat_to_matrix(self.rel_quat(ts))

    def euler(self, m: np.ndarray) -> np.ndarray:
        out = np.empty(m.shape[:-1])
        for o, g in self.groups.items():
            out[g] = matrix_to_euler(m[g], o)
        return out

    def to_quat(self, e: np.ndarray) -> np.ndarray:
        """Quaternions (G, n, 4) of angles ``e`` (G, n, 3) in each joint's order."""
        return euler_to_quat(e, self.axes)

    def angles(self, ts: np.ndarray | None, near: np.ndarray | None = None) -> np.ndarray:
        """Angles (G, n, 3) at ``ts`` (None: the file's keys): unwrapped along n, or each to the
        2π-equivalent nearest ``near``."""
        e = self.euler(self.rel(ts))
        if near is None:
            return np.unwrap(e, axis=1)
        return e + 2 * np.pi * np.round((near - e) / (2 * np.pi))

    def slopes(self, ts: np.ndarray, e: np.ndarray, side: float, h: float) -> np.ndarray:
        """One-sided derivative (rad/s, (G, n, 3)) of the angles at ``ts`` on ``side`` (+1 after)."""
        n = len(ts)
        both = self.angles(np.concatenate([ts + side * h, ts + side * 2 * h]), np.concatenate([e, e], axis=1))
        e1, e2 = both[:, :n], both[:, n:]
        return side * (-3 * e + 4 * e1 - e2) / (2 * h)


def _interp_angles(t: np.ndarray, e: np.ndarray, din: np.ndarray | None, dout: np.ndarray | None,
                   kind: str, ts: np.ndarray) -> np.ndarray:
    """The V-ART curves through keys ``(t, e (G, K, 3))`` at ``ts``: linear, step or Hermite."""
    if len(t) == 1:
        return np.repeat(e[:, :1], len(ts), 1)
    k, u, dt = _segment(t, ts)
    if kind == "step":
        return np.where((ts >= t[-1])[None, :, None], e[:, -1:], e[:, k])
    if kind == "linear" or din is None or dout is None:
        return e[:, k] + u[None, :, None] * (e[:, k + 1] - e[:, k])
    u2, u3 = u * u, u * u * u
    h = [(2 * u3 - 3 * u2 + 1)[:, None], ((u3 - 2 * u2 + u) * dt)[:, None], (-2 * u3 + 3 * u2)[:, None],
         ((u3 - u2) * dt)[:, None]]
    return h[0] * e[:, k] + h[1] * dout[:, k] + h[2] * e[:, k + 1] + h[3] * din[:, k + 1]


def segment_errors(batch: RotationBatch, t: np.ndarray, e: np.ndarray, din: np.ndarray | None,
                   dout: np.ndarray | None, kind: str, seg: np.ndarray, jit: bool | None = None) -> np.ndarray:
    """The largest angle (radians, (len(seg),)) over the batch's joints between the V-ART curve
    through keys ``(t, e)`` and the file's rotation, at 1/4, 1/2 and 3/4 of segments ``seg``
    (indices of their first keys in ``t``). For a file's LINEAR rotations (linear V-ART keys),
    the numba kernel of :mod:`._curves_jit` when FK uses one (``jit`` None); this numpy code is
    its reference."""
    if jit is None:
        from ...scene.fk import jit_enabled

        jit = jit_enabled()
    if jit and batch.arcs is not None and kind == "linear":
        from ._curves_jit import segment_errors as kernel

        ar = batch.arcs
        return kernel(t, e, seg, batch.times, ar.q0, ar.q1, ar.theta, ar.sin, ar.near, batch.axes_rows,
                      batch.parity)
    a, b = t[seg], t[seg + 1]
    mids = (a + b) / 2
    test = np.concatenate([mids, (a + mids) / 2, (mids + b) / 2])
    approx = batch.to_quat(_interp_angles(t, e, din, dout, kind, test))
    cos = np.abs((approx * batch.rel_quat(test)).sum(axis=-1)).reshape(len(e), 3, -1).min(axis=(0, 1))
    return 2.0 * np.arccos(np.minimum(cos, 1.0))  # |q0 . q1| = cos(angle / 2) of unit quaternions


def rotation_keys(batch: RotationBatch, kind: str, jit: bool | None = None):
    """Key times (K,), angles (G, K, 3) and for hermite in/out slopes (G, K, 3) of a batch: the
    file's keys, plus a key in the middle of every segment where some joint's curve strays.

    A segment's curve depends on its two keys only (their angles, and slopes for hermite), so
    after the first round only the halves of the segments just split are tested again: each
    round's work is proportional to the keys it adds."""
    t = batch.times.copy()
    e = batch.angles(None)
    if kind == "step" or len(t) < 2:
        return t, e, None, None
    h = 1e-4 * float(np.diff(t).min())
    din = dout = None
    if kind == "hermite":
        din, dout = batch.slopes(t, e, -1.0, h), batch.slopes(t, e, +1.0, h)
    seg = np.arange(len(t) - 1)
    for _ in range(MAX_SPLITS):
        bad = seg[segment_errors(batch, t, e, din, dout, kind, seg, jit) > ROT_TOL]
        if not bad.size:
            break
        tn = (t[bad] + t[bad + 1]) / 2
        # angles at the new keys: the 2π-equivalent nearest the interpolated curve (no flips)
        en = batch.angles(tn, _interp_angles(t, e, din, dout, kind, tn))
        order = np.argsort(np.concatenate([t, tn]), kind="stable")
        if kind == "hermite":
            assert din is not None and dout is not None
            din = np.concatenate([din, batch.slopes(tn, en, -1.0, h)], axis=1)[:, order]
            dout = np.concatenate([dout, batch.slopes(tn, en, +1.0, h)], axis=1)[:, order]
        t = np.concatenate([t, tn])[order]
        e = np.concatenate([e, en], axis=1)[:, order]
        new = np.searchsorted(t, tn)  # where the new keys went: test the two halves of each split
        seg = np.concatenate([new - 1, new])
        seg.sort()
    return t, e, din, dout


# -- root translation -----------------------------------------------------------------------------
def translation_keys(s: Sampler) -> tuple[np.ndarray, np.ndarray]:
    """Times (K,) and positions (K, 3) whose linear interpolation follows the file's translation."""
    t = s.times.copy()
    if s.interpolation == "STEP" and len(t) > 1:
        eps = np.minimum(1e-4, np.diff(t) / 4)
        t = np.sort(np.concatenate([t, t[1:] - eps]))
        v = sample(s, t)
        v[1::2] = v[0:-1:2]  # just before each key: the previous value
        return t, v
    v = sample(s, t)
    if s.interpolation == "CUBICSPLINE" and len(t) > 1:
        for _ in range(MAX_SPLITS):
            mids = (t[:-1] + t[1:]) / 2
            lin = (v[:-1] + v[1:]) / 2
            bad = np.linalg.norm(lin - sample(s, mids), axis=1) > POS_TOL
            if not bad.any():
                break
            t = np.sort(np.concatenate([t, mids[bad]]))
            v = sample(s, t)
    return t, v


# -- the action -----------------------------------------------------------------------------------
def read_action(path: str | os.PathLike[str], scene: Scene, animation: int | str = 0, **options) -> KeyframeAction:
    """Animation ``animation`` (index or name) of the glTF file at ``path`` as a keyframe action
    for ``scene`` (normally the scene loaded from the same file; see the module doc)."""
    if options:
        raise VartengError(f"options {', '.join(sorted(options))} do not apply to a glTF animation "
                           "(it takes animation=)", path)
    if scene is None:
        raise VartengError("a glTF animation needs the scene it is for (load_scene of the same file)", path)
    rig = load_rig(path)
    anim = rig.animation(animation)
    try:
        return build_action(rig, anim, scene)
    except VartengError as e:
        if e.file is None:
            raise VartengError(e.message, path) from None
        raise


def build_action(rig: Rig, anim: Animation, scene: Scene) -> KeyframeAction:
    sk = scene.skeleton
    channels: dict[tuple[str, str], Channel] = {}
    skipped: list[str] = []
    kinds = {"LINEAR": "linear", "STEP": "step", "CUBICSPLINE": "hermite"}
    batches: dict[tuple, list[int]] = {}
    for node, smp in anim.rotation.items():
        name = rig.name_of(node)
        if not sk.has_joint(name):
            skipped.append(name)
            continue
        batches.setdefault((smp.times.tobytes(), smp.interpolation), []).append(node)
    for nodes in batches.values():
        samplers = [anim.rotation[n] for n in nodes]
        names = [rig.name_of(n) for n in nodes]
        kind = kinds[samplers[0].interpolation]
        batch = RotationBatch(samplers, np.array([rig.nodes[n].r for n in nodes]), joint_orders(scene, names))
        t, e, din, dout = rotation_keys(batch, kind)
        if len(t) * len(nodes) * 3 > MAX_KEYS:
            raise VartengError(f"/animations/{anim.index}: more than {MAX_KEYS} keys", rig.g.file)
        _add_channels(channels, sk, names, t, e, din, dout, kind, [s.pointer for s in samplers], rig.g.file)
    root = _root_keys(rig, anim, sk)
    _warn_unmapped(rig, anim, skipped)
    duration = anim.duration
    act = KeyframeAction(name=anim.name, loop="repeat", duration=duration if duration > 0 else None,
                         channels=channels, path=rig.g.path, skeleton=sk)
    if root is not None:
        from ..curves import root_keys

        act.root = root_keys(*root)
    if not channels and root is None:
        raise VartengError(f"/animations/{anim.index}: animation '{anim.name}' moves none of the scene's joints",
                           rig.g.file)
    return act


def _add_channels(channels: dict, sk, names: list[str], t: np.ndarray, e: np.ndarray, din, dout, kind: str,
                  pointers: list[str], file: str) -> None:
    """The three DOF channels of each joint of ``names`` from angles ``e`` (G, K, 3) (and hermite
    slopes ``din``, ``dout``, rad/s) at times ``t`` (K,): normalised positions of all at once."""
    d = sk.joint_dofs[[sk.joint_index(n) for n in names]]  # (G, 3) DOF indices
    lo, span = sk.lo[d][:, None, :], (sk.hi[d] - sk.lo[d])[:, None, :]
    p = (e - lo) / span
    out = (p < -1e-9) | (p > 1 + 1e-9)
    if out.any():
        g, _, c = (int(x[0]) for x in np.nonzero(out))
        raise VartengError(f"{file}: {pointers[g]}: joint '{names[g]}' turns to "
                           f"{math.degrees(float(np.abs(e[g, :, c]).max())):.0f} deg, outside its DOF range")

    def rows(a: np.ndarray) -> np.ndarray:  # (G, K, 3) → (3G, K): joint-major, then the DOFs
        return np.swapaxes(a, 1, 2).reshape(-1, len(t))

    slopes = {}
    if kind == "hermite":
        slopes = {"in_slope": rows(din / span), "out_slope": rows(dout / span)}
    made = Channel.many_from_arrays(t, rows(np.clip(p, 0.0, 1.0)), kind, **slopes)
    for k, ch in enumerate(made):
        channels[(names[k // 3], DOF_IDS[k % 3])] = ch


def _root_keys(rig: Rig, anim: Animation, sk) -> tuple[np.ndarray, np.ndarray] | None:
    tops = [i for i in rig.top_joints() if i in anim.translation and sk.has_joint(rig.name_of(i))]
    if not tops:
        return None
    i = tops[0]
    t, v = translation_keys(anim.translation[i])
    p = rig.nodes[i].parent
    lin = rig.world[p][:3, :3] if p >= 0 else np.eye(3)
    return t, (v - rig.nodes[i].t) @ lin.T


def _warn_unmapped(rig: Rig, anim: Animation, skipped: list[str]) -> None:
    tops = set(rig.top_joints()[:1])
    moved = []
    for table, rest_attr in ((anim.translation, "t"), (anim.scale, "s")):
        for node, s in table.items():
            if table is anim.translation and node in tops:
                continue
            v = s.values.reshape(len(s.times), 3, 3)[:, 1] if s.interpolation == "CUBICSPLINE" else s.values
            if np.abs(v - getattr(rig.nodes[node], rest_attr)).max() > 1e-6:
                moved.append(f"{rig.name_of(node)} ({'translation' if rest_attr == 't' else 'scale'})")
    if moved:
        warnings.warn(f"{rig.g.file}: animation '{anim.name}': V-ART joints only rotate; left out: "
                      + ", ".join(moved[:8]) + (" ..." if len(moved) > 8 else ""), stacklevel=4)
    if skipped:
        warnings.warn(f"{rig.g.file}: animation '{anim.name}': nodes that are not joints of the scene are "
                      f"left out: {', '.join(skipped[:8])}", stacklevel=4)
