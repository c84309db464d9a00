"""Synthetic glTF rigs for the tests, written with pygltflib, and an independent numpy evaluation
of a glTF file's node hierarchy (the reference the importer is compared with).

Nothing here uses varteng: the evaluator reads the JSON and the buffers itself and follows the
glTF 2.0 specification (TRS, slerp, the cubic Hermite spline with tangents scaled by the key
interval, linear blend skinning).
"""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np
import pygltflib as pg


def qmat(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def axis_angle(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.r_[a * np.sin(angle / 2), np.cos(angle / 2)]


def random_quat(rng, spread=1.0):
    return axis_angle(rng.normal(size=3), rng.uniform(-spread, spread))


class Builder:
    """Accumulates a glTF document and one binary buffer."""

    def __init__(self):
        self.doc = pg.GLTF2(asset=pg.Asset(version="2.0", generator="varteng tests"))
        self.blob = bytearray()

    def accessor(self, arr, typ: str, component=pg.FLOAT, minmax: bool = False) -> int:
        dt = {pg.FLOAT: "<f4", pg.UNSIGNED_SHORT: "<u2", pg.UNSIGNED_BYTE: "u1", pg.UNSIGNED_INT: "<u4"}[component]
        a = np.ascontiguousarray(np.asarray(arr).astype(dt))
        while len(self.blob) % 4:
            self.blob.append(0)
        off = len(self.blob)
        self.blob += a.tobytes()
        self.doc.bufferViews.append(pg.BufferView(buffer=0, byteOffset=off, byteLength=a.nbytes))
        count = a.shape[0] if typ != "MAT4" else a.shape[0]
        acc = pg.Accessor(bufferView=len(self.doc.bufferViews) - 1, componentType=component, count=count, type=typ)
        if minmax:
            flat = a.reshape(count, -1)
            acc.min = [float(x) for x in flat.min(0)]
            acc.max = [float(x) for x in flat.max(0)]
        self.doc.accessors.append(acc)
        return len(self.doc.accessors) - 1

    def node(self, name=None, t=None, r=None, s=None, children=(), **kw) -> int:
        n = pg.Node(name=name, translation=None if t is None else [float(x) for x in t],
                    rotation=None if r is None else [float(x) for x in r],
                    scale=None if s is None else [float(x) for x in s], children=list(children), **kw)
        self.doc.nodes.append(n)
        return len(self.doc.nodes) - 1

    def animation(self, name: str, channels: list[tuple[int, str, np.ndarray, np.ndarray, str]]) -> None:
        """channels: (node, path, times (K,), values, interpolation)."""
        an = pg.Animation(name=name, samplers=[], channels=[])
        for node, path, times, values, interp in channels:
            ti = self.accessor(np.asarray(times)[:, None], "SCALAR", minmax=True)
            vi = self.accessor(values, "VEC4" if path == "rotation" else "VEC3")
            an.samplers.append(pg.AnimationSampler(input=ti, output=vi, interpolation=interp))
            an.channels.append(pg.AnimationChannel(sampler=len(an.samplers) - 1,
                                                   target=pg.AnimationChannelTarget(node=node, path=path)))
        self.doc.animations.append(an)

    def save(self, path: Path) -> Path:
        self.doc.buffers = [pg.Buffer(byteLength=len(self.blob))]
        self.doc.set_binary_blob(bytes(self.blob))
        if path.suffix == ".glb":
            self.doc.save_binary(str(path))
        else:
            self.doc.convert_buffers(pg.BufferFormat.DATAURI)
            self.doc.save_json(str(path))
        return path


# -- rigs ------------------------------------------------------------------------------------------
def arm(path: Path, interp: str = "LINEAR") -> Path:
    """A 2-joint arm: shoulder (rest turned 30 deg about Z) and elbow 0.5 m along its X, a 0.3 m
    hand node; one animation 'swing' of 5 keys over 2 s."""
    b = Builder()
    hand = b.node("hand", t=(0.3, 0, 0))
    elbow = b.node("elbow", t=(0.5, 0, 0), r=axis_angle((0, 1, 0), 0.2), children=[hand])
    shoulder = b.node("shoulder", t=(0.1, 1.2, 0), r=axis_angle((0, 0, 1), np.pi / 6), children=[elbow])
    b.doc.scenes = [pg.Scene(nodes=[shoulder])]
    b.doc.scene = 0
    times = np.linspace(0, 2, 5)
    q_sh = np.array([axis_angle((0, 0, 1), np.pi / 6 + 0.8 * np.sin(k)) for k in range(5)])
    q_el = np.array([axis_angle((0.3, 1, 0.2), 0.2 + 1.1 * k / 4) for k in range(5)])
    b.animation("swing", [(shoulder, "rotation", times, q_sh, "LINEAR"), (elbow, "rotation", times, q_el, "LINEAR")])
    return b.save(path)


BIPED = [  # name, parent, rest offset (m)
    ("hips", None, (0, 1.0, 0)), ("spine", "hips", (0, 0.1, 0)), ("spine2", "spine", (0, 0.12, 0)),
    ("chest", "spine2", (0, 0.15, 0)), ("neck", "chest", (0, 0.2, 0)), ("head", "neck", (0, 0.1, 0.02)),
    ("L_clav", "chest", (0.05, 0.15, 0)), ("L_upper", "L_clav", (0.15, 0, 0)), ("L_fore", "L_upper", (0.28, 0, 0)),
    ("L_hand", "L_fore", (0.25, 0, 0)), ("R_clav", "chest", (-0.05, 0.15, 0)), ("R_upper", "R_clav", (-0.15, 0, 0)),
    ("R_fore", "R_upper", (-0.28, 0, 0)), ("R_hand", "R_fore", (-0.25, 0, 0)), ("L_thigh", "hips", (0.1, -0.05, 0)),
    ("L_shin", "L_thigh", (0, -0.45, 0)), ("L_foot", "L_shin", (0, -0.42, 0)), ("R_thigh", "hips", (-0.1, -0.05, 0)),
    ("R_shin", "R_thigh", (0, -0.45, 0)), ("R_foot", "R_shin", (0, -0.42, 0)),
]


def biped(path: Path, seed: int = 1, keys: int = 9, duration: float = 2.0, interp: str = "CUBICSPLINE",
          armature_scale: float = 0.5) -> Path:
    """A 20-joint biped under an 'Armature' node (turned and scaled by ``armature_scale``), with
    random rest rotations, a skinned box mesh (two joints a vertex) and one animation 'walk':
    rotations of every joint and the hips' translation, ``interp`` samplers."""
    rng = np.random.default_rng(seed)
    b = Builder()
    idx: dict[str, int] = {}
    rest_q = {}
    for name, parent, off in BIPED:
        q = random_quat(rng, 0.6)
        rest_q[name] = q
        idx[name] = b.node(name, t=np.asarray(off) / armature_scale, r=q)
        if parent is not None:
            b.doc.nodes[idx[parent]].children.append(idx[name])
    names = [n for n, _, _ in BIPED]
    joints = [idx[n] for n in names]
    # rest world of each joint (needed for the inverse bind matrices and the mesh)
    arm_q = axis_angle((0, 1, 0), 0.4)
    arm_m = np.eye(4)
    arm_m[:3, :3] = qmat(arm_q) * armature_scale
    arm_m[:3, 3] = (0.2, 0, -0.1)
    world = {}
    for name, parent, _ in BIPED:
        n = b.doc.nodes[idx[name]]
        m = np.eye(4)
        m[:3, :3] = qmat(n.rotation)
        m[:3, 3] = n.translation
        world[name] = (world[parent] if parent else arm_m) @ m
    W = np.array([world[n] for n in names])
    ibm = np.linalg.inv(W)
    # a box of 8 vertices around each joint, weighted to it and to its parent
    cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * 0.04
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    P, J, Wt, T = [], [], [], []
    for k, (_name, parent, _) in enumerate(BIPED):
        P.append(cube + W[k, :3, 3])
        pk = names.index(parent) if parent else k
        J.append(np.tile([k, pk, 0, 0], (8, 1)))
        w0 = rng.uniform(0.5, 0.9, size=8)
        Wt.append(np.stack([w0, 1 - w0, np.zeros(8), np.zeros(8)], 1))
        T.append(faces + 8 * k)
    pos = b.accessor(np.concatenate(P), "VEC3", minmax=True)
    jts = b.accessor(np.concatenate(J), "VEC4", pg.UNSIGNED_SHORT)
    wts = b.accessor(np.concatenate(Wt), "VEC4")
    ind = b.accessor(np.concatenate(T).reshape(-1), "SCALAR", pg.UNSIGNED_SHORT)
    b.doc.materials = [pg.Material(pbrMetallicRoughness=pg.PbrMetallicRoughness(baseColorFactor=[0.8, 0.4, 0.3, 1]))]
    b.doc.meshes = [pg.Mesh(name="body", primitives=[pg.Primitive(
        attributes=pg.Attributes(POSITION=pos, JOINTS_0=jts, WEIGHTS_0=wts), indices=ind, material=0)])]
    ib = b.accessor(ibm.transpose(0, 2, 1).reshape(-1, 16), "MAT4")
    b.doc.skins = [pg.Skin(joints=joints, inverseBindMatrices=ib, skeleton=idx["hips"])]
    mesh_node = b.node("body", mesh=0, skin=0)
    armature = b.node("Armature", t=(0.2, 0, -0.1), r=arm_q, s=(armature_scale,) * 3, children=[idx["hips"]])
    b.doc.scenes = [pg.Scene(nodes=[armature, mesh_node])]
    b.doc.scene = 0
    times = np.linspace(0, duration, keys)
    chans = []
    for name in names:
        q = np.array([quat_mul(rest_q[name], random_quat(rng, 0.9)) for _ in times])
        chans.append((idx[name], "rotation", times, _with_tangents(q, rng, interp), interp))
    tr = np.array([np.asarray(BIPED[0][2]) / armature_scale + rng.normal(scale=0.1, size=3) for _ in times])
    chans.append((idx["hips"], "translation", times, _with_tangents(tr, rng, interp), interp))
    b.animation("walk", chans)
    return b.save(path)


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])


def _with_tangents(v, rng, interp):
    if interp != "CUBICSPLINE":
        return v
    a = rng.normal(scale=0.3, size=v.shape)
    c = rng.normal(scale=0.3, size=v.shape)
    return np.stack([a, v, c], 1).reshape(-1, v.shape[1])


# -- the independent evaluation -----------------------------------------------------------------------
class Reference:
    """A glTF file evaluated straight from its JSON and buffers (the spec's formulas)."""

    def __init__(self, path: Path):
        data = Path(path).read_bytes()
        if data[:4] == b"glTF":
            n = struct.unpack_from("<I", data, 12)[0]
            self.doc = json.loads(data[20:20 + n])
            self.bin = data[20 + n + 8:]
        else:
            import base64

            self.doc = json.loads(data)
            uri = self.doc["buffers"][0]["uri"]
            self.bin = base64.b64decode(uri.split(",", 1)[1])
        self.nodes = self.doc["nodes"]
        self.parent = {c: i for i, n in enumerate(self.nodes) for c in n.get("children", [])}

    def acc(self, i):
        a = self.doc["accessors"][i]
        v = self.doc["bufferViews"][a["bufferView"]]
        dt = {5126: "<f4", 5123: "<u2", 5121: "u1", 5125: "<u4"}[a["componentType"]]
        w = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[a["type"]]
        off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        return np.frombuffer(self.bin, dt, a["count"] * w, off).reshape(a["count"], w).astype(float)

    def channel(self, anim: int, node: int, path: str, t: float):
        an = self.doc["animations"][anim]
        for ch in an["channels"]:
            if ch["target"]["node"] == node and ch["target"]["path"] == path:
                s = an["samplers"][ch["sampler"]]
                ts = self.acc(s["input"])[:, 0]
                vs = self.acc(s["output"])
                interp = s.get("interpolation", "LINEAR")
                if interp == "CUBICSPLINE":
                    vs = vs.reshape(len(ts), 3, -1)
                if t <= ts[0]:
                    v = vs[0, 1] if interp == "CUBICSPLINE" else vs[0]
                elif t >= ts[-1]:
                    v = vs[-1, 1] if interp == "CUBICSPLINE" else vs[-1]
                else:
                    k = int(np.searchsorted(ts, t, side="right") - 1)
                    dt = ts[k + 1] - ts[k]
                    u = (t - ts[k]) / dt
                    if interp == "STEP":
                        v = vs[k]
                    elif interp == "LINEAR":
                        if path == "rotation":
                            a, b = vs[k], vs[k + 1]
                            if a @ b < 0:
                                b = -b
                            th = np.arccos(min(1.0, a @ b))
                            v = a if th < 1e-12 else (np.sin((1 - u) * th) * a + np.sin(u * th) * b) / np.sin(th)
                        else:
                            v = (1 - u) * vs[k] + u * vs[k + 1]
                    else:
                        v = ((2 * u**3 - 3 * u**2 + 1) * vs[k, 1] + (u**3 - 2 * u**2 + u) * dt * vs[k, 2]
                             + (-2 * u**3 + 3 * u**2) * vs[k + 1, 1] + (u**3 - u**2) * dt * vs[k + 1, 0])
                return v / np.linalg.norm(v) if path == "rotation" else v
        return None

    def local(self, i, anim=None, t=0.0):
        n = self.nodes[i]
        if "matrix" in n:
            return np.array(n["matrix"], float).reshape(4, 4).T
        tr = np.array(n.get("translation", [0, 0, 0]), float)
        q = np.array(n.get("rotation", [0, 0, 0, 1]), float)
        s = np.array(n.get("scale", [1, 1, 1]), float)
        if anim is not None:
            tr = self.channel(anim, i, "translation", t) if self.channel(anim, i, "translation", t) is not None else tr
            q = self.channel(anim, i, "rotation", t) if self.channel(anim, i, "rotation", t) is not None else q
            s = self.channel(anim, i, "scale", t) if self.channel(anim, i, "scale", t) is not None else s
        m = np.eye(4)
        m[:3, :3] = qmat(q / np.linalg.norm(q)) * s
        m[:3, 3] = tr
        return m

    def world(self, i, anim=None, t=0.0):
        m = self.local(i, anim, t)
        while i in self.parent:
            i = self.parent[i]
            m = self.local(i, anim, t) @ m
        return m

    def index(self, name):
        return next(k for k, n in enumerate(self.nodes) if n.get("name") == name)

    def skinned(self, mesh_node: int, anim=None, t=0.0):
        n = self.nodes[mesh_node]
        sk = self.doc["skins"][n["skin"]]
        ibm = self.acc(sk["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)
        prim = self.doc["meshes"][n["mesh"]]["primitives"][0]["attributes"]
        p = self.acc(prim["POSITION"])
        jt = self.acc(prim["JOINTS_0"]).astype(int)
        wt = self.acc(prim["WEIGHTS_0"])
        mats = np.array([self.world(j, anim, t) @ ibm[k] for k, j in enumerate(sk["joints"])])
        out = np.zeros_like(p)
        for c in range(4):
            m = mats[jt[:, c]]
            out += wt[:, c:c + 1] * (np.einsum("vij,vj->vi", m[:, :3, :3], p) + m[:, :3, 3])
        return out
