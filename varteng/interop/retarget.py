"""Retargeting a capture onto a V-ART body with constrained joints (issue 14).

``retarget(source_scene, source_action, target_scene)`` plays the source (a BVH or glTF
skeleton and its keyframe action) at its key times and gives a keyframe action on the target,
a fit within the target's DOF limits, never a copy of angles (DESIGN.md "Outside joints"):

1. **Map** source joints onto target joints (:mod:`varteng.interop.jointmap`).
2. **Rest alignment**: a global rotation ``G`` turns the source's rest frame (up: root to head;
   left: right to left thigh or arm) onto the target's; per mapped joint, the shortest rotation
   ``A`` turns the source bone's rest direction (``G``-turned) onto the target bone's (towards
   the mapped child joints, or a leaf's end point). So a T-pose capture lifts a body modelled
   with its arms down.
3. **Transfer**: per frame, each mapped joint's world rotation change from rest ``ΔW`` becomes
   the target joint's wanted world rotation ``G ΔW Gᵀ Aᵀ R_target_rest``; an unmapped joint keeps
   its rest rotation relative to its parent.
4. **Fit**, parents before children, to each joint's own DOFs within their limits, from the
   rotation left for it under the parent's *achieved* rotation: closed form where the axes allow
   (three perpendicular axes: an Euler decomposition in the axes' frame, the solution of the two
   nearer the limits; one axis: the swing–twist twist about it; two perpendicular axes: the
   decomposition with the missing third axis dropped), clamped to the limits (and coupled limits);
   where the result misses the wanted child positions by more than 0.1 mm (clamped frames, two-
   axis joints, axes that are not perpendicular) scipy's bounded least squares on the positions of
   the joint's children (and two twist points) refines it, warm-started from the better of the
   closed form and the previous frame's solution.
5. **Root**: the source root's path, scaled by the ratio of hip heights (the root's rest height
   above each body's lowest rest point) about the world origin (each capture stands on its floor
   ``y = 0`` once ``G`` turned it upright), and its rotation go on the action's root channel;
   the target's root DOFs stay at rest. The path is then lifted by ``lift``: how far the
   target's soles lie below its lowest rest point less (scaled) how far the source's do (the
   soles as :class:`~varteng.runtime.contacts.Feet` sees them: the bottom of each foot's part),
   so that the target's soles are where the source's were. A V-ART humanoid's soles are 4.5 cm
   below its feet's end points, a BVH body's 8 mm below its toes: without the lift, a capture
   whose feet touch its floor would put the humanoid's soles about 4 cm under it.
6. **Reduce** (:mod:`varteng.interop.reduce`) within ``tolerance`` metres, by default 5 mm.

The report (:class:`Retargeted`) gives per target joint its fitting error — how far its children
(or end point) land from where the wanted rotation would put them — and the frames clamped.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from ..errors import VartengError
from ..runtime.keyframe import KeyframeAction
from .curves import Dense, dense_action, end_points, key_times, sample
from .jointmap import JointMap, check_map, choose_map
from .plant import Planting
from .reduce import Reduction, check_tolerance, reduce_dense

MAX_FRAMES = 200_000
REFINE_ABOVE = 1e-4  # metres of child-position error left by the closed form that call for least squares


@dataclass
class JointFit:
    """Fit of one target joint: ``max_error``/``mean_error`` (m) over the frames of the largest
    distance of its children's pivots (or its end point) from where the wanted rotation puts them,
    relative to the joint — the part of the motion its DOFs and limits could not take; ``clamped``
    frames where a limit bound, ``refined`` frames solved by least squares, ``source`` joint (None:
    not driven)."""

    source: str | None
    max_error: float
    mean_error: float
    clamped: int
    refined: int


@dataclass
class Retargeted:
    """What :func:`retarget_report` gives: the ``action`` on the target, the ``joint_map`` used,
    per-joint ``fits``, the ``frames`` retargeted, the hip-height ``scale`` of the root's
    translation, the ``reduction`` (None when not reduced), ``planting`` (None unless the feet
    were planted: :class:`~varteng.interop.plant.Planting`) and the root's ``lift`` (metres,
    along up: the soles' difference, module doc step 5)."""

    action: KeyframeAction
    joint_map: JointMap
    fits: dict[str, JointFit]
    frames: int
    scale: float
    reduction: Reduction | None = None
    dense: Dense | None = field(default=None, repr=False)
    planting: Planting | None = None
    lift: float = 0.0

    def table(self) -> str:
        """The per-joint report as text."""
        rows = [f"{'joint':<18} {'source':<18} {'max (mm)':>9} {'mean (mm)':>9} {'clamped':>8} {'lsq':>6}"]
        for name, f in self.fits.items():
            rows.append(f"{name:<18} {f.source or '-':<18} {f.max_error * 1e3:9.2f} {f.mean_error * 1e3:9.2f} "
                        f"{f.clamped:8d} {f.refined:6d}")
        return "\n".join(rows)


# -- small rotation helpers over arrays ------------------------------------------------------------
def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v)
    return v / n if n > 1e-12 else v * 0.0


def _shortest(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation (3, 3) turning unit ``a`` onto unit ``b`` the least."""
    if not (np.linalg.norm(a) > 0.5 and np.linalg.norm(b) > 0.5):
        return np.eye(3)
    v = np.cross(a, b)
    c = float(a @ b)
    if c < -1.0 + 1e-12:  # opposite: half a turn about any perpendicular
        p = _unit(np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0]))
        return 2.0 * np.outer(p, p) - np.eye(3)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1.0 + c)


def _axis_rot(axis: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Rotations (N, 3, 3) by ``theta`` (N,) about unit ``axis`` (3,)."""
    return Rotation.from_rotvec(np.asarray(theta)[:, None] * axis[None, :]).as_matrix()


def _frame(up: np.ndarray, left: np.ndarray) -> np.ndarray | None:
    y = _unit(up)
    x = left - (left @ y) * y
    if np.linalg.norm(x) < 1e-9 or np.linalg.norm(y) < 0.5:
        return None
    x = _unit(x)
    return np.stack([x, y, np.cross(x, y)], axis=1)


def _into_range(theta: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """``theta`` moved by whole turns to the representative nearest the range [lo, hi]."""
    best = theta
    best_v = np.maximum(lo - theta, 0) + np.maximum(theta - hi, 0)
    for k in (-2.0, -1.0, 1.0, 2.0):
        c = theta + k * 2.0 * math.pi
        v = np.maximum(lo - c, 0) + np.maximum(c - hi, 0)
        take = v < best_v - 1e-12
        best = np.where(take, c, best)
        best_v = np.where(take, v, best_v)
    return best


# -- the body as seen by the transfer -----------------------------------------------------------------
class _Body:
    """Rest geometry of one skeleton: pivots, world rotations, end points, children."""

    def __init__(self, sk, pose: np.ndarray | None = None):
        self.sk = sk
        w = sk.forward(sk.rest_pose() if pose is None else pose)
        self.rot = w[:, :3, :3].copy()
        self.pos = sk.joint_positions(w)
        self.children: list[list[int]] = [[] for _ in range(sk.n_joints)]
        for j in range(sk.n_joints):
            if sk.parent[j] >= 0:
                self.children[int(sk.parent[j])].append(j)
        idx, pts = end_points(sk)
        self.end: dict[int, np.ndarray] = {}
        for j, p in zip(idx.tolist(), pts, strict=True):
            self.end[j] = w[j, :3, :3] @ p + w[j, :3, 3]
        allp = [self.pos] + ([np.array(list(self.end.values()))] if self.end else [])
        self.points = np.concatenate(allp, axis=0)
        self.soles = _rest_soles(sk, w)

    def leaf_ends(self, j: int) -> list[np.ndarray]:
        """Rest end points of the leaves below (or at) joint ``j``."""
        out, stack = [], [j]
        while stack:
            k = stack.pop()
            if k in self.end:
                out.append(self.end[k])
            stack.extend(self.children[k])
        return out

    def mapped_below(self, j: int, mapped: set[int]) -> list[int]:
        """The nearest mapped joints below ``j`` (one per branch)."""
        out, stack = [], list(self.children[j])
        while stack:
            k = stack.pop()
            if k in mapped:
                out.append(k)
            else:
                stack.extend(self.children[k])
        return out

    def height(self, j: int, up: np.ndarray) -> float:
        """Height of joint ``j``'s rest pivot above the body's lowest rest point along ``up``."""
        return float(np.max((self.pos[j] - self.points) @ up))

    def sole_drop(self, up: np.ndarray) -> float:
        """How far (m, >= 0) the body's lowest rest sole lies below its lowest rest point along
        ``up``; 0 for a body without feet."""
        if self.soles is None:
            return 0.0
        return max(0.0, float(np.min(self.points @ up) - np.min(self.soles @ up)))


def _rest_soles(sk, world: np.ndarray) -> np.ndarray | None:
    """Heel and toe points (2F, 3) of the body's feet at rest (world matrices ``world`` (J, 4, 4)),
    as the foot contacts see them, or None for a body without feet."""
    from ..runtime.contacts import Feet  # interop uses runtime

    try:
        feet = Feet(sk)
    except VartengError:
        return None
    return feet.points_in(world[None])[0].reshape(-1, 3)


def _bone_dir(body: _Body, j: int, below: list[int]) -> np.ndarray:
    if below:
        return _unit(np.mean([body.pos[k] - body.pos[j] for k in below], axis=0))
    ends = body.leaf_ends(j)
    if ends:
        return _unit(np.mean(ends, axis=0) - body.pos[j])
    return np.zeros(3)


def _global_alignment(src: _Body, tgt: _Body, pairs: dict[int, int]) -> np.ndarray:
    """G (3, 3): the source's rest frame (up, left) onto the target's, from mapped joints."""
    def find(*names):
        for n in names:
            if tgt.sk.has_joint(n):
                t = tgt.sk.joint_index(n)
                if t in pairs:
                    return t
        return None

    root_t = min(pairs)
    top = [t for t in pairs if t != root_t and not any(pairs.get(c) is not None for c in tgt.children[t])]
    head = find("headJoint", "chestJoint") or (max(top, key=lambda t: tgt.pos[t][1]) if top else None)
    lt, rt = find("L_thighJoint", "L_armJoint"), find("R_thighJoint", "R_armJoint")
    Fs = Ft = None
    if head is not None and lt is not None and rt is not None:
        Fs = _frame(src.pos[pairs[head]] - src.pos[pairs[root_t]], src.pos[pairs[lt]] - src.pos[pairs[rt]])
        Ft = _frame(tgt.pos[head] - tgt.pos[root_t], tgt.pos[lt] - tgt.pos[rt])
    if Fs is None or Ft is None:
        if head is not None:
            return _shortest(_unit(src.pos[pairs[head]] - src.pos[pairs[root_t]]),
                             _unit(tgt.pos[head] - tgt.pos[root_t]))
        return np.eye(3)
    return Ft @ Fs.T


# -- fitting one joint ------------------------------------------------------------------------------
class _JointFitter:
    """Fits the DOFs of target joint ``j`` to wanted local rotations (N, 3, 3)."""

    def __init__(self, sk, j: int, body: _Body):
        self.sk = sk
        self.j = j
        self.dofs = [int(d) for d in sk.joint_dofs[j] if d >= 0]
        self.axes = sk.axis[self.dofs] if self.dofs else np.zeros((0, 3))
        self.lo = sk.lo[self.dofs]
        self.hi = sk.hi[self.dofs]
        # child points in the joint's rest frame: children's pivots and the end point
        Rj = body.rot[j]
        pts = [body.pos[c] - body.pos[j] for c in body.children[j]]
        if j in body.end:
            pts.append(body.end[j] - body.pos[j])
        pts = [p for p in pts if np.linalg.norm(p) > 1e-9]
        if not pts:
            pts = [np.array([0.0, 0.1, 0.0])]
        u = np.array([Rj.T @ p for p in pts])
        ln = float(np.mean(np.linalg.norm(u, axis=1)))
        main = _unit(u.mean(axis=0)) if np.linalg.norm(u.mean(axis=0)) > 1e-9 else np.array([0.0, 1.0, 0.0])
        a = _unit(np.cross(main, [1.0, 0.0, 0.0] if abs(main[0]) < 0.9 else [0.0, 0.0, 1.0]))
        b = np.cross(main, a)
        self.points = u  # (P, 3) real child points (their error is reported)
        self.twist = 0.3 * ln * np.stack([a, b])  # (2, 3) points that see the twist about the bone
        self.all = np.concatenate([self.points, self.twist])
        # the rest rotation of the joint's own DOFs: wanted local rotations are relative to it
        k = len(self.dofs)
        perp = all(abs(float(self.axes[p] @ self.axes[q])) < 1e-6 for p in range(k) for q in range(p + 1, k))
        self.kind = {0: "none", 1: "hinge"}.get(k, "euler" if perp else "lsq")

    def local(self, theta: np.ndarray) -> np.ndarray:
        """Rotation parts (N, 3, 3) of the joint's local matrix for angles (N, k)."""
        n = theta.shape[0]
        m = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
        for i in range(len(self.dofs)):
            m = m @ _axis_rot(self.axes[i], theta[:, i])
        return m

    def closed_form(self, L: np.ndarray) -> np.ndarray:
        """Angles (N, k) from wanted local rotations (N, 3, 3), before clamping."""
        n, k = L.shape[0], len(self.dofs)
        if k == 0:
            return np.zeros((n, 0))
        if self.kind == "hinge":
            q = Rotation.from_matrix(L).as_quat()
            th = 2.0 * np.arctan2(q[:, :3] @ self.axes[0], q[:, 3])
            th = np.mod(th + math.pi, 2 * math.pi) - math.pi
            return _into_range(th, self.lo[0], self.hi[0])[:, None]
        if self.kind == "lsq":
            return np.zeros((n, k))
        a = [self.axes[i] for i in range(k)]
        if k == 2:
            a.append(np.cross(a[0], a[1]))
        sign = 1.0
        B = np.stack(a, axis=1)
        if np.linalg.det(B) < 0:
            B[:, 2] *= -1.0
            sign = -1.0
        M = np.einsum("ji,njk,kl->nil", B, L, B)
        with warnings.catch_warnings():  # gimbal lock: the decomposition picks one of the solutions
            warnings.simplefilter("ignore")
            e1 = Rotation.from_matrix(M).as_euler("XYZ")
        e1[:, 2] *= sign
        e2 = np.stack([e1[:, 0] + math.pi, math.pi - e1[:, 1], e1[:, 2] + math.pi], axis=1)
        e2 = np.mod(e2 + math.pi, 2 * math.pi) - math.pi
        sols = []
        for e in (e1, e2):
            e = e[:, :k].copy()
            for i in range(k):
                e[:, i] = _into_range(e[:, i], self.lo[i], self.hi[i])
            viol = (np.maximum(self.lo - e, 0) + np.maximum(e - self.hi, 0)).sum(axis=1)
            sols.append((e, viol))
        take2 = sols[1][1] < sols[0][1] - 1e-9
        return np.where(take2[:, None], sols[1][0], sols[0][0])

    def residual(self, theta: np.ndarray, L: np.ndarray) -> np.ndarray:
        """Child-point errors (N, P) (m) of angles (N, k) against wanted rotations (N, 3, 3)."""
        d = np.einsum("nij,pj->npi", self.local(theta) - L, self.points)
        return np.linalg.norm(d, axis=2)

    def refine(self, theta: np.ndarray, L: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """Bounded least squares on the child and twist points for the frames ``rows``: scipy's
        ``least_squares`` (trust region reflective) over all those frames at once — independent
        blocks of the joint's DOFs, a block-diagonal Jacobian — started from each frame's
        closed-form angles or the previous frame's solution, whichever fits better."""
        k = len(self.dofs)
        n = rows.size
        lo = np.tile(self.lo, n)
        hi = np.tile(np.maximum(self.hi, self.lo + 1e-9), n)
        target = np.einsum("nij,pj->npi", L[rows], self.all)  # (n, P, 3) wanted point positions

        def res(x: np.ndarray) -> np.ndarray:
            th = x.reshape(n, k)
            got = np.einsum("nij,pj->npi", self.local(th), self.all)
            return (got - target).reshape(n, -1)

        x0 = np.clip(theta[rows], self.lo, hi[:k])
        prev = np.vstack([x0[:1], x0[:-1]])  # the previous refined frame's start (warm start)
        use_prev = (res(prev.ravel()) ** 2).sum(1) < (res(x0.ravel()) ** 2).sum(1)
        x0 = np.where(use_prev[:, None], prev, x0)
        m = 3 * self.all.shape[0]
        from scipy.sparse import block_diag

        sparsity = block_diag([np.ones((m, k))] * n, format="csr")
        fit = least_squares(lambda x: res(x).ravel(), x0.ravel(), bounds=(lo, hi), method="trf",
                            jac_sparsity=sparsity, x_scale=1.0, xtol=1e-10, ftol=1e-12, gtol=1e-12,
                            max_nfev=100)
        out = theta.copy()
        out[rows] = fit.x.reshape(n, k)
        return out


# -- retargeting ------------------------------------------------------------------------------------------
def _pairs(source_sk, target_sk, joint_map) -> JointMap:
    if joint_map is None:
        return choose_map(source_sk, target_sk)
    if isinstance(joint_map, JointMap):
        return joint_map
    if not isinstance(joint_map, dict):
        raise VartengError("joint_map must be a dict {source joint: target joint}")
    return check_map(joint_map, source_sk.joint_names, target_sk.joint_names)


def _source_motion(source_scene, source_action: KeyframeAction) -> tuple[Dense, np.ndarray]:
    ssk = getattr(source_scene, "skeleton", source_scene)
    times = key_times(source_action)
    if times.size == 0:
        raise VartengError("the source action has no keys")
    if times.size > MAX_FRAMES:
        raise VartengError(f"the source action has {times.size} key times, more than the {MAX_FRAMES} "
                           f"retargeting takes")
    d = sample(source_action, ssk, times)
    world = d.root[:, None] @ ssk.forward(d.pose)
    return d, world


def retarget_report(source_scene, source_action: KeyframeAction, target_scene, joint_map=None,
                    tolerance: float | None = 0.005, plant_feet: bool = False) -> Retargeted:
    """Retarget and report (see the module doc). ``joint_map``: ``{source joint: target joint}``, a
    :class:`JointMap`, or None to choose one; ``tolerance`` (m) of the reduction, None for none;
    ``plant_feet``: keep the target's feet planted while the source's are
    (:mod:`varteng.interop.plant`; the report's ``planting`` says how far they slid)."""
    if tolerance is not None:
        tolerance = check_tolerance(tolerance)
    ssk = getattr(source_scene, "skeleton", source_scene)
    tsk = getattr(target_scene, "skeleton", target_scene)
    jm = _pairs(ssk, tsk, joint_map)
    pairs = {tsk.joint_index(t): ssk.joint_index(s) for t, s in jm.pairs.items()}
    roots = [t for t in range(tsk.n_joints) if tsk.parent[t] < 0]
    if roots[0] not in pairs:
        raise VartengError(f"no source joint drives the target's root joint '{tsk.joint_names[roots[0]]}' "
                           f"(the joint map has {', '.join(sorted(jm.pairs)) or 'nothing'})")
    dense_s, Ws = _source_motion(ssk, source_action)
    N = dense_s.times.size
    src, tgt = _Body(ssk), _Body(tsk)
    Rs = Ws[..., :3, :3]
    Ps = ssk.joint_positions(Ws)
    G = _global_alignment(src, tgt, pairs)

    # wanted world rotations of the mapped target joints
    mapped = set(pairs)
    want: dict[int, np.ndarray] = {}
    for t, s in pairs.items():
        d_t = _bone_dir(tgt, t, tgt.mapped_below(t, mapped))
        d_s = _bone_dir(src, s, [pairs[c] for c in tgt.mapped_below(t, mapped)] if tgt.mapped_below(t, mapped)
                        else [])
        A = _shortest(G @ d_s, d_t) if d_s.any() and d_t.any() else np.eye(3)
        dW = Rs[:, s] @ src.rot[s].T  # (N, 3, 3) world change from rest
        want[t] = G @ dW @ G.T @ A.T @ tgt.rot[t]

    # the root: rotation and scaled translation on the root channel, root DOFs at rest
    r, sr = roots[0], pairs[roots[0]]
    up_t = np.array([0.0, 1.0, 0.0])  # varteng's up; the source's is what G turns onto it
    up_s = G.T @ up_t
    hs, ht = src.height(sr, up_s), tgt.height(r, up_t)
    scale = ht / hs if hs > 1e-9 else 1.0
    # both worlds stand on their floor through the origin: the capture's root path scales about
    # it, lifted so that the target's soles are where the source's were (module doc, step 5)
    lift = tgt.sole_drop(up_t) - scale * src.sole_drop(up_s)
    Pt = scale * Ps[:, sr] @ G.T + lift * up_t  # (N, 3) wanted root pivot
    Q = want[r] @ tgt.rot[r].T  # root channel rotation
    root = np.broadcast_to(np.eye(4), (N, 4, 4)).copy()
    root[:, :3, :3] = Q
    root[:, :3, 3] = Pt - Q @ tgt.pos[r]

    pose = np.broadcast_to(tsk.rest_pose(), (N, tsk.n_dofs)).copy()
    achieved = np.empty((N, tsk.n_joints, 3, 3))
    achieved[:, r] = Q @ tgt.rot[r]
    fits_raw: dict[int, tuple[float, float, int, int]] = {}
    offsets = tsk.offset[:, :3, :3]
    for j in range(tsk.n_joints):
        p = int(tsk.parent[j])
        if p < 0:
            if j != r:
                achieved[:, j] = Q @ tgt.rot[j]
            continue
        F = achieved[:, p] @ offsets[j]
        W = want.get(j)
        if W is None:  # not driven: its rest rotation relative to the parent
            W = achieved[:, p] @ (tgt.rot[p].T @ tgt.rot[j])
        L = np.swapaxes(F, 1, 2) @ W
        f = _JointFitter(tsk, j, tgt)
        theta, clamped, refined = _fit(f, L)
        if f.dofs:
            pose[:, f.dofs] = _positions(tsk, f.dofs, theta)
            pose = tsk.clamp(pose)  # coupled limits (a wrist)
            theta = tsk.angles(pose)[:, f.dofs]
        achieved[:, j] = F @ f.local(theta)
        e = f.residual(theta, L).max(axis=1) if f.dofs else np.zeros(N)
        fits_raw[j] = (float(e.max()), float(e.mean()), clamped, refined)

    planting = None
    if plant_feet:
        pose, planting = _plant(ssk, tsk, jm, Ws, dense_s.times, G, scale, pose, root)
    dense_t = Dense(dense_s.times.copy(), pose, root)
    fits = {name: JointFit(jm.pairs.get(name), *fits_raw.get(j, (0.0, 0.0, 0, 0)))
            for j, name in enumerate(tsk.joint_names)}
    cols = np.array([d for j in range(tsk.n_joints) if j != r for d in tsk.joint_dofs[j] if d >= 0],
                    dtype=np.int64)
    name = f"{getattr(source_action, 'name', 'capture')} on {tsk.scene.description or 'body'}".strip()
    red = None
    if tolerance is None:
        names = tsk.dof_names
        act = dense_action(name, dense_t.times, pose[:, cols], [names[c] for c in cols])
        from .curves import root_keys_from_matrices

        act.root = root_keys_from_matrices(dense_t.times, root)
    else:
        red = reduce_dense(tsk, dense_t, cols, tolerance, name=name)
        act = red.action
    act.name = _safe_name(name)
    act.skeleton = tsk
    return Retargeted(act, jm, fits, N, scale, red, dense_t, planting, lift)


def _plant(ssk, tsk, jm: JointMap, Ws: np.ndarray, times: np.ndarray, G: np.ndarray, scale: float,
           pose: np.ndarray, root: np.ndarray):
    """The target's feet planted during the source's stance (:mod:`varteng.interop.plant`)."""
    from ..runtime.contacts import Feet
    from .plant import plant, source_stance

    tfeet = Feet(tsk)
    missing = [n for n in tfeet.names if n not in jm.pairs]
    if missing:
        raise VartengError(f"plant_feet: no source joint drives the target's foot joint(s) {', '.join(missing)}")
    sfeet = Feet(ssk, [jm.pairs[n] for n in tfeet.names])
    stance = source_stance(sfeet, Ws, times, G, scale)
    return plant(tsk, pose, root, stance, times, tfeet)


def _positions(sk, dofs: list[int], theta: np.ndarray) -> np.ndarray:
    lo, hi = sk.lo[dofs], sk.hi[dofs]
    span = np.where(hi > lo, hi - lo, 1.0)
    return np.clip((theta - lo) / span, 0.0, 1.0)


def _fit(f: _JointFitter, L: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Angles (N, k) for wanted local rotations, clamped; (angles, clamped frames, refined frames)."""
    theta = f.closed_form(L)
    if not f.dofs:
        return theta, 0, 0
    clipped = np.clip(theta, f.lo, f.hi)
    was_clamped = np.any(np.abs(clipped - theta) > 1e-9, axis=1)
    theta = clipped
    if f.kind == "hinge":
        return theta, int(was_clamped.sum()), 0
    err = f.residual(theta, L).max(axis=1)
    rows = np.flatnonzero((err > REFINE_ABOVE) | (f.kind == "lsq"))
    if rows.size:
        theta = f.refine(theta, L, rows)
    return theta, int(was_clamped.sum()), int(rows.size)


def _safe_name(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name)[:80] or "retargeted"


def retarget(source_scene, source_action: KeyframeAction, target_scene, joint_map=None,
             tolerance: float | None = 0.005, plant_feet: bool = False) -> KeyframeAction:
    """A keyframe action on ``target_scene`` that moves it as ``source_action`` moves
    ``source_scene`` (see the module doc and :func:`retarget_report`)."""
    return retarget_report(source_scene, source_action, target_scene, joint_map, tolerance, plant_feet).action
