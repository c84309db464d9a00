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
from ...limits import MAX_KEYS
from ...runtime.keyframe import Channel, KeyframeAction
from ...scene.model import DOF_IDS, Scene
from .rig import Animation, Rig, Sampler, load_rig
from .rotations import angle_between, euler_to_matrix, matrix_to_euler, quat_conj, quat_mul, quat_to_matrix, slerp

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


def sample_batch(times: np.ndarray, values: np.ndarray, interpolation: str, ts: np.ndarray) -> np.ndarray:
    """Values at ``ts`` (n,) of G channels sharing key ``times`` (K,): ``values`` (G, K, w), or
    (G, K, 3, w) (in-tangent, value, out-tangent) for CUBICSPLINE → (G, n, w); w = 4 quaternions
    (normalised; LINEAR is slerp) or 3."""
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
        return slerp(values[:, k], values[:, k + 1], np.broadcast_to(u, (values.shape[0], len(ts))))
    else:
        out = values[:, k] + u[None, :, None] * (values[:, k + 1] - values[:, k])
    if w == 4:
        out = out / np.maximum(np.linalg.norm(out, axis=-1, keepdims=True), 1e-300)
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


class _RotBatch:
    """The rotation channels of G joints that share key times and interpolation, relative to each
    joint's rest rotation, as Euler angles in each joint's order. Arrays are (G, n, ...)."""

    def __init__(self, samplers: list[Sampler], rests: np.ndarray, orders: list[str]):
        s0 = samplers[0]
        self.times = s0.times
        self.interpolation = s0.interpolation
        K = len(s0.times)
        shape = (K, 3, 4) if s0.interpolation == "CUBICSPLINE" else (K, 4)
        self.values = np.stack([s.values.reshape(shape) for s in samplers])
        self.rest_inv = quat_conj(rests)[:, None, :]
        self.orders = orders
        self.groups = {o: np.array([g for g, x in enumerate(orders) if x == o]) for o in sorted(set(orders))}

    def rel(self, ts: np.ndarray) -> np.ndarray:
        q = sample_batch(self.times, self.values, self.interpolation, ts)
        return quat_to_matrix(quat_mul(self.rest_inv, q))

    def euler(self, m: np.ndarray) -> np.ndarray:
        out = np.empty(m.shape[:-1])
        for o, g in self.groups.items():
            out[g] = matrix_to_euler(m[g], o)
        return out

    def to_matrix(self, e: np.ndarray) -> np.ndarray:
        out = np.empty(e.shape + (3,))
        for o, g in self.groups.items():
            out[g] = euler_to_matrix(e[g], o)
        return out

    def angles(self, ts: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
        """Angles (G, n, 3) at ``ts``: unwrapped along n, or each to the 2π-equivalent nearest ``near``."""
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


def rotation_keys(batch: _RotBatch, kind: str):
    """Key times (K,), angles (G, K, 3) and for hermite in/out slopes (G, K, 3) of a batch: the
    file's keys, plus a key in the middle of every segment where some joint's curve strays."""
    t = batch.times.copy()
    e = batch.angles(t)
    if kind == "step" or len(t) < 2:
        return t, e, None, None
    h = 1e-4 * float(np.diff(t).min())
    din = dout = None
    if kind == "hermite":
        din, dout = batch.slopes(t, e, -1.0, h), batch.slopes(t, e, +1.0, h)
    for _ in range(MAX_SPLITS):
        mids = (t[:-1] + t[1:]) / 2
        test = np.concatenate([mids, (t[:-1] + mids) / 2, (mids + t[1:]) / 2])
        approx = batch.to_matrix(_interp_angles(t, e, din, dout, kind, test))
        err = angle_between(approx, batch.rel(test)).reshape(len(e), 3, -1).max(axis=(0, 1))
        bad = err > ROT_TOL
        if not bad.any():
            break
        tn = mids[bad]
        # angles at the new keys: the 2π-equivalent nearest the interpolated curve (no flips)
        en = batch.angles(tn, _interp_angles(t, e, din, dout, kind, tn))
        order = np.argsort(np.concatenate([t, tn]), kind="stable")
        if kind == "hermite":
            assert din is not None and dout is not None
            din = np.concatenate([din, batch.slopes(tn, en, -1.0, h)], axis=1)[:, order]
            dout = np.concatenate([dout, batch.slopes(tn, en, +1.0, h)], axis=1)[:, order]
        t = np.concatenate([t, tn])[order]
        e = np.concatenate([e, en], axis=1)[:, order]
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
        batch = _RotBatch(samplers, np.array([rig.nodes[n].r for n in nodes]), [_order(scene, n) for n in names])
        t, e, din, dout = rotation_keys(batch, kind)
        if len(t) * len(nodes) * 3 > MAX_KEYS:
            raise VartengError(f"/animations/{anim.index}: more than {MAX_KEYS} keys", rig.g.file)
        for g, name in enumerate(names):
            _add_channels(channels, sk, name, t, e[g], None if din is None else din[g],
                          None if dout is None else dout[g], kind, samplers[g].pointer, rig.g.file)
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


def _add_channels(channels: dict, sk, name: str, t: np.ndarray, e: np.ndarray, din, dout, kind: str,
                  pointer: str, file: str) -> None:
    """The three DOF channels of joint ``name`` from angles ``e`` (K, 3) at times ``t``."""
    j = sk.joint_index(name)
    for c in range(3):
        d = int(sk.joint_dofs[j, c])
        lo, span = float(sk.lo[d]), float(sk.hi[d] - sk.lo[d])
        p = (e[:, c] - lo) / span
        if p.min() < -1e-9 or p.max() > 1 + 1e-9:
            raise VartengError(f"{file}: {pointer}: joint '{name}' turns to "
                               f"{math.degrees(float(np.abs(e[:, c]).max())):.0f} deg, outside its DOF range")
        p = np.clip(p, 0.0, 1.0)
        if kind == "hermite":
            ch = Channel.from_arrays(t, p, kind, in_slope=din[:, c] / span, out_slope=dout[:, c] / span)
        else:
            ch = Channel.from_arrays(t, p, kind)
        channels[(name, DOF_IDS[c])] = ch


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
