"""Writes the built-in humanoid's skin: ``varteng/data/humanoid_skin.glb`` (a smooth, closed,
skinned body mesh) and ``varteng/data/humanoid_skinned.xml`` (the humanoid's joints with that
mesh instead of its capsules). Run from the repository's top after ``tools/make_humanoid.py``.

The body is an implicit surface: a signed distance field made of round cones (limbs, tapering),
ellipsoids (torso, head, palms) and capsules (nose, thumbs, feet), joined with a smooth minimum
so there are no seams at the waist, shoulders or knees, with eye sockets carved out by a smooth
subtraction; below the armpit the hanging arms are kept 2 cm clear of the hips and thighs (joined
there, the skin would web wrist to hip). Its zero level set is meshed by naive surface nets on a
13 mm grid (a vertex per cell the surface crosses, a quad per crossed grid edge; the grid is
shifted until no thin gap pinches the surface, so it comes out closed), each vertex
pulled onto the surface by two Newton steps, normals from the field's gradient. Weights are
painted by distance to the bones (the segment from each joint's pivot to its child's), with a
Gaussian falloff from the nearest bone, among the bones of the body region a vertex lies on (a
limb's own chain and the joint it hangs from; the trunk's spine, hips and shoulders), the four
largest kept. Metres, Y up, facing +Z.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

CELL = 0.013
BLEND = 0.025  # smooth-union radius (m)
FALLOFF = 0.035  # weight falloff from the nearest bone (m)
ARMPIT = 1.25  # height (m) below which the hanging arm is kept apart from the trunk and thighs
WAIST = 1.0  # height (m) above which the trunk's skin no longer follows the thighs
CLEAR = 0.02  # m between the hanging arm and the trunk or thighs (more than a grid cell)
REGION = 0.015  # m: a vertex within this of a second body region also takes that region's bones


# -- distance fields (points (N, 3) -> (N,)) -----------------------------------------------------------
def round_cone(p, a, b, ra, rb):
    a, b = np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    t = np.clip(((p - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1) - (ra + t * (rb - ra))


def ellipsoid(p, c, r):
    q = (p - np.asarray(c, float)) / np.asarray(r, float)
    k0 = np.linalg.norm(q, axis=1)
    k1 = np.linalg.norm(q / np.asarray(r, float), axis=1)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-12)


def smin(a, b, k=BLEND):
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b + (a - b) * h - k * h * (1.0 - h)


def smax(a, b, k):
    return -smin(-a, -b, k)


def side(s, p, fn):
    """``fn`` for the left side (+X) mirrored to the right when ``s`` is -1."""
    q = p.copy()
    q[:, 0] *= s
    return fn(q)


def forearm_and_hand(p):
    d = round_cone(p, (0.2, 1.13, 0), (0.2, 0.875, 0), 0.041, 0.031)
    palm = ellipsoid(p, (0.2, 0.80, 0.0), (0.019, 0.065, 0.047))
    mitten = ellipsoid(p, (0.2, 0.725, 0.003), (0.017, 0.05, 0.042))
    hand = smin(palm, mitten, 0.02)
    thumb = round_cone(p, (0.197, 0.835, 0.035), (0.186, 0.775, 0.076), 0.016, 0.013)
    hand = smin(hand, thumb, 0.02)
    return smin(d, hand, 0.02)


def arm(p):
    d = round_cone(p, (0.2, 1.425, 0), (0.2, 1.13, 0), 0.05, 0.042)
    return smin(d, forearm_and_hand(p), 0.02)


def arm_below_armpit(p):
    """The part of the arm that hangs beside the trunk and thighs in the rest pose (what
    :func:`body` keeps ``CLEAR`` away from them, so the skin of a hip never joins a wrist)."""
    d = round_cone(p, (0.2, ARMPIT, 0), (0.2, 1.13, 0), 0.046, 0.042)
    return smin(d, forearm_and_hand(p), 0.02)


def leg(p):
    d = round_cone(p, (0.09, 0.94, 0), (0.09, 0.5, 0), 0.072, 0.053)
    d = smin(d, round_cone(p, (0.09, 0.5, 0), (0.09, 0.09, 0), 0.052, 0.038), 0.03)
    foot = round_cone(p, (0.09, 0.06, -0.045), (0.09, 0.035, 0.16), 0.042, 0.036)
    foot = smax(foot, -(p[:, 1] - 0.0), 0.01)  # flat sole at y = 0
    return smin(d, foot, 0.03)


def torso(p):
    pelvis = ellipsoid(p, (0, 0.95, -0.005), (0.155, 0.11, 0.105))
    belly = ellipsoid(p, (0, 1.12, 0), (0.135, 0.14, 0.095))
    chest = ellipsoid(p, (0, 1.31, -0.005), (0.14, 0.16, 0.105))
    shoulders = round_cone(p, (-0.16, 1.425, -0.01), (0.16, 1.425, -0.01), 0.055, 0.055)
    neck = round_cone(p, (0, 1.43, -0.005), (0, 1.58, 0.0), 0.055, 0.045)
    d = smin(smin(smin(pelvis, belly, 0.06), chest, 0.06), shoulders, 0.05)
    return smin(d, neck, 0.04)


def head(p):
    skull = ellipsoid(p, (0, 1.665, -0.005), (0.083, 0.105, 0.098))
    jaw = ellipsoid(p, (0, 1.605, 0.028), (0.063, 0.058, 0.068))
    d = smin(skull, jaw, 0.03)
    nose = round_cone(p, (0, 1.665, 0.09), (0, 1.632, 0.118), 0.012, 0.015)
    d = smin(d, nose, 0.012)
    for s in (-1.0, 1.0):
        eye = np.linalg.norm(p - np.array([s * 0.034, 1.672, 0.102]), axis=1) - 0.02
        d = smax(d, -eye, 0.008)
    return d


def apart(d: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The field ``d`` (trunk, legs) kept ``CLEAR`` away from both hanging arms."""
    for s in (-1.0, 1.0):
        d = smax(d, CLEAR - side(s, p, arm_below_armpit), 0.01)
    return d


def body(p: np.ndarray) -> np.ndarray:
    d = smin(torso(p), head(p), 0.03)
    for s in (-1.0, 1.0):
        d = smin(d, side(s, p, leg), 0.04)
    # the arms hang 1-2 cm from the hips and thighs: a smooth union would web wrist to hip (and
    # the web would stretch with every arm swing), so the trunk and legs keep CLEAR away from
    # the arm below the armpit, and the arm joins them smoothly only at the shoulder
    d = apart(d, p)
    k = np.where(p[:, 1] > ARMPIT + 0.03, 0.035, 0.006)
    for s in (-1.0, 1.0):
        d = smin(d, side(s, p, arm), k)
    return d


def gradient(p: np.ndarray, h: float = 1e-4) -> np.ndarray:
    g = np.empty_like(p)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        g[:, k] = (body(p + e) - body(p - e)) / (2 * h)
    return g


# -- surface nets ----------------------------------------------------------------------------------------
def surface_nets(lo: np.ndarray, hi: np.ndarray, cell: float):
    """Vertices (V, 3) and triangles (T, 3) of the zero level set of :func:`body` in the box."""
    axes = [np.arange(lo[k], hi[k] + cell, cell) for k in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    F = body(np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)).reshape(X.shape)
    inside = F < 0
    n = np.array(F.shape)
    # a vertex per cell with a sign change: the mean of its edges' crossings
    corners = [(i, j, k) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    cs = np.stack([inside[i:n[0] - 1 + i, j:n[1] - 1 + j, k:n[2] - 1 + k] for i, j, k in corners])
    active = cs.any(0) & ~cs.all(0)
    cell_id = -np.ones(active.shape, dtype=np.int64)
    idx = np.argwhere(active)
    cell_id[tuple(idx.T)] = np.arange(len(idx))
    acc = np.zeros((len(idx), 3))
    cnt = np.zeros(len(idx))
    for a, b in [(c0, c1) for c0 in corners for c1 in corners
                 if sum(abs(x - y) for x, y in zip(c0, c1, strict=True)) == 1 and c0 < c1]:
        fa = F[tuple(idx[:, k] + a[k] for k in range(3))]
        fb = F[tuple(idx[:, k] + b[k] for k in range(3))]
        cross = (fa < 0) != (fb < 0)
        t = np.where(cross, fa / np.where(cross, fa - fb, 1.0), 0.0)
        pa = idx + np.array(a)
        pb = idx + np.array(b)
        pos = pa + t[:, None] * (pb - pa)
        acc[cross] += pos[cross]
        cnt[cross] += 1
    verts = lo + acc / cnt[:, None] * cell
    # a quad per grid edge with a sign change, joining the four cells around it
    quads = []
    for ax in range(3):
        u, v = [k for k in range(3) if k != ax]
        sl0 = [slice(1, n[k] - 1) for k in range(3)]
        sl0[ax] = slice(0, n[ax] - 1)
        sl1 = list(sl0)
        sl1[ax] = slice(1, n[ax])
        e0, e1 = inside[tuple(sl0)], inside[tuple(sl1)]
        edges = np.argwhere(e0 != e1)
        if not len(edges):
            continue
        edges[:, u] += 1
        edges[:, v] += 1
        flip = inside[tuple(edges.T)]  # inside at the low end: the outward normal points down the axis
        q = np.stack([_cells(cell_id, edges, u, v, du, dv) for du, dv in ((1, 1), (0, 1), (0, 0), (1, 0))], 1)
        if (ax == 1):  # (u, v) = (z, x) is the right-handed order around y
            q = q[:, ::-1]
        q[flip] = q[flip][:, ::-1]
        quads.append(q)
    Q = np.concatenate(quads)
    assert (Q >= 0).all()
    tris = np.concatenate([Q[:, [0, 1, 2]], Q[:, [0, 2, 3]]])
    return verts, tris


def _cells(cell_id: np.ndarray, edges: np.ndarray, u: int, v: int, du: int, dv: int) -> np.ndarray:
    """Ids of the cells beside grid edges ``edges``, offset by (-du, -dv) along axes (u, v)."""
    c = edges.copy()
    c[:, u] -= du
    c[:, v] -= dv
    return cell_id[tuple(c.T)]


def project(v: np.ndarray, steps: int = 2) -> np.ndarray:
    for _ in range(steps):
        g = gradient(v)
        v = v - (body(v) / np.maximum((g * g).sum(1), 1e-12))[:, None] * g
    return v


def orient(v: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Triangles wound counter-clockwise seen from outside (their normal along the gradient)."""
    a, b, c = v[tris[:, 0]], v[tris[:, 1]], v[tris[:, 2]]
    fn = np.cross(b - a, c - a)
    out = (fn * gradient((a + b + c) / 3)).sum(1) > 0
    tris = tris.copy()
    tris[~out] = tris[~out][:, [0, 2, 1]]
    return tris


# -- weights -------------------------------------------------------------------------------------------
def bones(sk) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """(joint, start, end) segments in rest world coordinates: pivot to each child's pivot; a
    leaf runs along its body part (head up, hands down, feet forward)."""
    W = sk.forward(sk.rest_pose())
    P = sk.joint_positions(W)
    out = []
    ends = {"headJoint": (0, 0.25, 0), "L_handJoint": (0, -0.18, 0), "R_handJoint": (0, -0.18, 0),
            "L_footJoint": (0, -0.05, 0.17), "R_footJoint": (0, -0.05, 0.17)}
    for j, name in enumerate(sk.joint_names):
        kids = [int(k) for k in np.flatnonzero(sk.parent == j)]
        if name == "hipJoint":  # the pelvis: down to the hips, not to the knees
            out.append((j, P[j] + (0, -0.05, 0), P[j] + (0, 0.06, 0)))
            continue
        if name == "chestJoint":
            kids = [sk.joint_index("headJoint")]
            out.append((j, P[j] + (-0.15, 0.2, 0), P[j] + (0.15, 0.2, 0)))
        for k in kids:
            out.append((j, P[j], P[k]))
        if name in ends:
            out.append((j, P[j], P[j] + np.asarray(ends[name])))
    return out


def ramp(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """0 below ``lo``, 1 above ``hi``, smooth (smoothstep) between."""
    t = np.clip((x - lo) / (hi - lo), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def regions(sk) -> dict[str, tuple]:
    """Each body region's distance field and the joints whose bones may weigh its skin: a limb
    takes only its own chain and the joint it hangs from (so the inside of one thigh never
    follows the other), the trunk its spine and the limbs' first joints (hips and shoulders)."""
    j = sk.joint_index
    trunk = ("hipJoint", "bellyJoint", "chestJoint", "headJoint", "L_armJoint", "R_armJoint", "L_thighJoint",
             "R_thighJoint")
    out = {"torso": (lambda p: apart(torso(p), p), [j(n) for n in trunk]),
           "head": (head, [j("headJoint"), j("chestJoint")])}
    for s, x in ((1.0, "L"), (-1.0, "R")):
        out[f"{x}_arm"] = (lambda p, s=s: side(s, p, arm),
                           [j(f"{x}_armJoint"), j(f"{x}_forearmJoint"), j(f"{x}_handJoint"), j("chestJoint")])
        out[f"{x}_leg"] = (lambda p, s=s: apart(side(s, p, leg), p),
                           [j(f"{x}_thighJoint"), j(f"{x}_legJoint"), j(f"{x}_footJoint"), j("hipJoint")])
    return out


def weights(v: np.ndarray, sk) -> tuple[np.ndarray, np.ndarray]:
    """Each vertex's four joints and weights: a Gaussian falloff with the distance to each bone
    (``FALLOFF`` beyond the nearest), among the bones of the body regions the vertex lies on
    (the nearest region, and any other within ``REGION``: the blends at hips, shoulders, neck)."""
    segs = bones(sk)
    J = sk.n_joints
    d = np.full((len(v), J), np.inf)
    for j, a, b in segs:
        ab = b - a
        t = np.clip(((v - a) @ ab) / max(ab @ ab, 1e-12), 0.0, 1.0)
        dj = np.linalg.norm(v - (a + t[:, None] * ab), axis=1)
        d[:, j] = np.minimum(d[:, j], dj)
    reg = regions(sk)
    names = list(reg)
    rd = np.stack([fn(v) for fn, _ in reg.values()], 1)
    near = np.clip(1.0 - (rd - rd.min(1, keepdims=True)) / REGION, 0.0, 1.0)  # 1 on the nearest region
    factor = np.zeros((len(v), J))
    for r, (_, joints) in enumerate(reg.values()):
        f = near[:, r:r + 1]
        if names[r] == "torso":  # the trunk follows a shoulder only above the armpit, a hip below the waist
            f = np.broadcast_to(f, (len(v), len(joints))).copy()
            y = v[:, 1]
            for c, j in enumerate(joints):
                if sk.joint_names[j].endswith("armJoint"):
                    f[:, c] *= ramp(y, ARMPIT, ARMPIT + 0.1)
                elif sk.joint_names[j].endswith("thighJoint"):
                    f[:, c] *= 1.0 - ramp(y, WAIST - 0.08, WAIST + 0.06)
        factor[:, joints] = np.maximum(factor[:, joints], f)
    dmin = np.where(factor > 0, d, np.inf).min(1, keepdims=True)
    w = factor * np.exp(-(((d - dmin) / FALLOFF) ** 2))
    top = np.argsort(-w, axis=1)[:, :4]
    wt = np.take_along_axis(w, top, 1)
    wt[wt < 1e-3] = 0.0
    wt /= wt.sum(1, keepdims=True)
    return top, wt


def main() -> None:
    from varteng.interop.gltf import export
    from varteng.scene import GltfMesh, Joint, Node, Scene, Transform, humanoid
    from varteng.scene.skin import MeshData, MeshPiece
    from varteng.scene.writer import save_scene

    base = humanoid()
    sk = base.skeleton
    for shift in np.linspace(0.0, 0.9, 10):  # a grid offset where no thin gap pinches the surface
        lo = np.array([-0.32, -0.02, -0.16]) + shift * CELL
        v, tris = surface_nets(lo, np.array([0.32, 1.82, 0.24]), CELL)
        if closed(tris):
            break
    else:
        raise SystemExit("no grid offset gives a closed surface: change CELL")
    v = project(v)
    tris = orient(v, tris)
    g = gradient(v)
    nrm = g / np.linalg.norm(g, axis=1, keepdims=True)
    joints, wts = weights(v, sk)
    W = sk.forward(sk.rest_pose())
    shift = np.tile(np.eye(4), (sk.n_joints, 1, 1))
    shift[:, :3, 3] = -sk.pivot
    bind = shift @ np.linalg.inv(W)  # world rest vertex -> each joint node's frame
    piece = MeshPiece(v.astype(np.float32), nrm.astype(np.float32), tris.astype(np.uint32),
                      color=(0.86, 0.70, 0.58, 1.0), joints=joints.astype(np.int32), weights=wts.astype(np.float32))
    data = MeshData([piece], list(sk.joint_names), bind)

    def strip(n: Node) -> Node | None:  # the joints and transforms, without the capsules
        if not isinstance(n, (Joint, Transform)):
            return None
        n.children = [c for c in (strip(c) for c in n.children) if c is not None]
        return None if isinstance(n, Transform) and not n.children else n

    roots = [r for r in (strip(r) for r in base.roots) if r is not None]
    skin = GltfMesh("body", filename="humanoid_skin.glb", mesh=0, skin=0, data=data)
    sc = Scene(base.description.replace("1.75 m", "skinned, 1.75 m"), base.cameras, roots + [skin])
    data_dir = ROOT / "varteng" / "data"
    export(sc, [], data_dir / "humanoid_skin.glb", mode="skinned")
    save_scene(sc, data_dir / "humanoid_skinned.xml")
    print(f"humanoid skin: {len(v)} vertices, {len(tris)} triangles, closed: {closed(tris)}")


def closed(tris: np.ndarray) -> bool:
    """Every edge is shared by exactly two triangles."""
    edges = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return bool((counts == 2).all())


if __name__ == "__main__":
    main()
