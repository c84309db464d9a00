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

import numpy as np

from ...errors import VartengError
from ...runtime.keyframe import Channel, Key, KeyframeAction
from ...scene.model import DOF_IDS, Scene
from .rig import Animation, Rig, Sampler, load_rig
from .rotations import angle_between, euler_to_matrix, matrix_to_euler, quat_conj, quat_mul, quat_to_matrix, slerp

ROT_TOL = 5e-5  # radians between the V-ART curve and the file's rotation, between keys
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
    ts = np.asarray(ts, dtype=np.float64)
    K = len(s.times)
    w = s.values.shape[1]
    k, u, dt = _segment(s.times, ts)
    if s.interpolation == "CUBICSPLINE":
        v = s.values.reshape(K, 3, w)
        if K == 1:
            out = np.repeat(v[:1, 1], len(ts), 0)
        else:
            u2, u3 = u * u, u * u * u
            h = [2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * dt, -2 * u3 + 3 * u2, (u3 - u2) * dt]
            out = (h[0][:, None] * v[k, 1] + h[1][:, None] * v[k, 2] + h[2][:, None] * v[k + 1, 1]
                   + h[3][:, None] * v[k + 1, 0])
    else:
        v = s.values
        if K == 1:
            out = np.repeat(v[:1], len(ts), 0)
        elif s.interpolation == "STEP":
            out = np.where((ts >= s.times[-1])[:, None], v[-1], v[k])
        elif w == 4:
            return slerp(v[k], v[k + 1], u)
        else:
            out = v[k] + u[:, None] * (v[k + 1] - v[k])
    if w == 4:
        out = out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-300)
    return out


# -- rotation → DOF curves --------------------------------------------------------------------------
def _order(scene: Scene, joint: str) -> str:
    jn = scene.skeleton.joint_of(joint)
    order = ""
    for d in jn.dofs:
        a = np.abs(np.asarray(d.axis, dtype=np.float64))
        k = int(np.argmax(a))
        if len(jn.dofs) != 3 or a[k] < 1 - 1e-9 or any(c != 0 for c in d.position):
            raise VartengError(f"joint '{joint}' of the scene is not a ball joint of three DOFs about X, Y and Z "
                               f"through its origin (load the scene from the glTF file itself)")
        order += "XYZ"[k]
    if sorted(order) != ["X", "Y", "Z"]:
        raise VartengError(f"joint '{joint}' of the scene has DOF axes {order}, not X, Y and Z")
    return order


def _angles(rel: np.ndarray, order: str, near: np.ndarray | None = None) -> np.ndarray:
    """Euler angles (n, 3) of rotation matrices ``rel``; unwrapped along n, or each row to the
    2π-equivalent nearest to ``near`` (n, 3) when given."""
    e = matrix_to_euler(rel, order)
    if near is None:
        return np.unwrap(e, axis=0)
    return e + 2 * np.pi * np.round((near - e) / (2 * np.pi))


class _RotCurve:
    """One joint's rotation channel, relative to the rest rotation, as Euler angles."""

    def __init__(self, s: Sampler, rest: np.ndarray, order: str):
        self.s = s
        self.rest_inv = quat_conj(rest)
        self.order = order

    def rel(self, ts: np.ndarray) -> np.ndarray:
        return quat_to_matrix(quat_mul(self.rest_inv[None], sample(self.s, ts)))

    def angles(self, ts: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
        return _angles(self.rel(ts), self.order, near)

    def slopes(self, ts: np.ndarray, e: np.ndarray, side: float, dt: np.ndarray) -> np.ndarray:
        """One-sided derivative (rad/s) of the angles at ``ts`` (inside the segment on ``side``)."""
        h = 1e-4 * dt
        e1 = self.angles(ts + side * h, e)
        e2 = self.angles(ts + side * 2 * h, e)
        return side * (-3 * e + 4 * e1 - e2) / (2 * h[:, None])


def _interp_angles(t: np.ndarray, e: np.ndarray, din: np.ndarray | None, dout: np.ndarray | None,
                   kind: str, ts: np.ndarray) -> np.ndarray:
    """The V-ART curve through keys ``(t, e)`` at ``ts``: linear, step or Hermite with slopes."""
    k, u, dt = _segment(t, ts)
    if len(t) == 1:
        return np.repeat(e[:1], len(ts), 0)
    if kind == "step":
        return np.where((ts >= t[-1])[:, None], e[-1], e[k])
    if kind == "linear" or din is None or dout is None:
        return e[k] + u[:, None] * (e[k + 1] - e[k])
    u2, u3 = u * u, u * u * u
    h = [2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * dt, -2 * u3 + 3 * u2, (u3 - u2) * dt]
    return h[0][:, None] * e[k] + h[1][:, None] * dout[k] + h[2][:, None] * e[k + 1] + h[3][:, None] * din[k + 1]


def rotation_keys(curve: _RotCurve, kind: str):
    """Key times (K,), angles (K, 3) and for hermite in/out slopes (K, 3) of one joint."""
    s = curve.s
    t = s.times.copy()
    e = curve.angles(t)
    if kind == "step" or len(t) < 2:
        return t, e, None, None
    din = dout = None
    if kind == "hermite":
        din, dout = _hermite_slopes(curve, t, e, t, e)
    for _ in range(MAX_SPLITS):
        mids = (t[:-1] + t[1:]) / 2
        test = np.concatenate([mids, (t[:-1] + mids) / 2, (mids + t[1:]) / 2])
        approx = euler_to_matrix(_interp_angles(t, e, din, dout, kind, test), curve.order)
        err = angle_between(approx, curve.rel(test)).reshape(3, -1).max(axis=0)
        bad = err > ROT_TOL
        if not bad.any():
            break
        tn = mids[bad]
        # angles at the new keys: the 2π-equivalent nearest the interpolated curve (no flips)
        near = _interp_angles(t, e, din, dout, kind, tn)
        en = curve.angles(tn, near)
        order = np.argsort(np.concatenate([t, tn]), kind="stable")
        if kind == "hermite":
            assert din is not None and dout is not None
            a, b = _hermite_slopes(curve, t, e, tn, en)
            din = np.concatenate([din, a])[order]
            dout = np.concatenate([dout, b])[order]
        t = np.concatenate([t, tn])[order]
        e = np.concatenate([e, en])[order]
    return t, e, din, dout


def _hermite_slopes(curve: _RotCurve, t: np.ndarray, e: np.ndarray, tk: np.ndarray, ek: np.ndarray):
    """In and out slopes (rad/s) at keys ``tk`` (angles ``ek``) among the keys ``t`` (angles ``e``)."""
    del e
    T = curve.s.times
    span = T[-1] - T[0]
    gap = np.maximum(np.diff(t).min() if len(t) > 1 else span, 1e-9)
    step = np.full(len(tk), gap)
    return curve.slopes(tk, ek, -1.0, step), curve.slopes(tk, ek, +1.0, step)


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
    for node, s in anim.rotation.items():
        name = rig.name_of(node)
        if not sk.has_joint(name):
            skipped.append(name)
            continue
        order = _order(scene, name)
        kind = kinds[s.interpolation]
        t, e, din, dout = rotation_keys(_RotCurve(s, rig.nodes[node].r, order), kind)
        j = sk.joint_index(name)
        for c in range(3):
            d = int(sk.joint_dofs[j, c])
            lo, span = float(sk.lo[d]), float(sk.hi[d] - sk.lo[d])
            p = (e[:, c] - lo) / span
            if p.min() < -1e-9 or p.max() > 1 + 1e-9:
                raise VartengError(f"{rig.g.file}: {s.pointer}: joint '{name}' turns to "
                                   f"{math.degrees(float(np.abs(e[:, c]).max())):.0f} deg, outside its DOF range")
            p = np.clip(p, 0.0, 1.0)
            if kind == "hermite":
                assert din is not None and dout is not None
                keys = [Key(float(tt), float(pp), "hermite", in_slope=float(a / span), out_slope=float(b / span))
                        for tt, pp, a, b in zip(t, p, din[:, c], dout[:, c], strict=True)]
            else:
                keys = [Key(float(tt), float(pp), kind) for tt, pp in zip(t, p, strict=True)]
            channels[(name, DOF_IDS[c])] = Channel(keys=keys)
    root = _root_keys(rig, anim, sk)
    _warn_unmapped(rig, anim, skipped)
    duration = anim.duration
    act = KeyframeAction(name=anim.name, loop="repeat", duration=duration if duration > 0 else None,
                         channels=channels, path=rig.g.path, skeleton=sk)
    if root is not None:
        try:
            from ...runtime import RootKey
        except ImportError:  # until "Root:" lands
            act._root_arrays = root  # type: ignore[attr-defined]
        else:
            act.root = [RootKey(float(tt), tuple(float(x) for x in pos)) for tt, pos in zip(*root, strict=True)]
    if not channels and root is None:
        raise VartengError(f"/animations/{anim.index}: animation '{anim.name}' moves none of the scene's joints",
                           rig.g.file)
    return act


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
