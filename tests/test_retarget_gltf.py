"""glTF sources of retargeting (``varteng retarget SOURCE.glb --anim N``): a Mixamo-named glTF rig
written here with pygltflib, playing the humanoid's walk as node rotations and the hips'
translation (animation 1; animation 0 is a still pose), retargets onto the humanoid through the
built-in Mixamo map with every joint within 1 cm of the walk it was made from. The rig has no
geometry, so it stands on its lowest points: its hips are lowered by as much as the humanoid's
soles lie below its own lowest points, and the retarget lifts the humanoid back onto its soles."""

from __future__ import annotations

import numpy as np
import pygltflib as pg
import pytest
from scipy.spatial.transform import Rotation

import varteng
from varteng.cli import main
from varteng.interop import curves
from varteng.interop.retarget import retarget_report
from varteng.runtime.contacts import Feet

MIXAMO = {"hipJoint": "Hips", "bellyJoint": "Spine", "chestJoint": "Spine2", "headJoint": "Head",
          "L_armJoint": "LeftArm", "L_forearmJoint": "LeftForeArm", "L_handJoint": "LeftHand",
          "R_armJoint": "RightArm", "R_forearmJoint": "RightForeArm", "R_handJoint": "RightHand",
          "L_thighJoint": "LeftUpLeg", "L_legJoint": "LeftLeg", "L_footJoint": "LeftFoot",
          "R_thighJoint": "RightUpLeg", "R_legJoint": "RightLeg", "R_footJoint": "RightFoot"}
FPS = 30.0


class Doc:
    def __init__(self):
        self.g = pg.GLTF2(asset=pg.Asset(version="2.0", generator="varteng tests"))
        self.blob = bytearray()

    def accessor(self, a: np.ndarray, typ: str, minmax: bool = False) -> int:
        a = np.ascontiguousarray(a, dtype="<f4")
        while len(self.blob) % 4:
            self.blob.append(0)
        self.g.bufferViews.append(pg.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=a.nbytes))
        self.blob += a.tobytes()
        acc = pg.Accessor(bufferView=len(self.g.bufferViews) - 1, componentType=pg.FLOAT, count=a.shape[0], type=typ)
        if minmax:
            acc.min, acc.max = [float(a.min())], [float(a.max())]
        self.g.accessors.append(acc)
        return len(self.g.accessors) - 1


def walk_rig(path, hum, seconds: float = 2.2):
    """The humanoid's rest pose as a node tree named as Mixamo names its joints (each node at its
    joint's pivot, turned as the joint is at rest; leaf nodes ``<name>_end`` at the humanoid's end
    points, keyed at rest), animation 0 'still' and animation 1 'walk': the walk at ``FPS``, LINEAR."""
    sk = hum.skeleton
    times = np.arange(round(seconds * FPS) + 1) / FPS
    walk = varteng.walk_action(hum)
    d = curves.sample(walk, sk, times)
    world = d.root[:, None] @ sk.forward(d.pose)
    rest = sk.forward(sk.rest_pose())
    R, Rr = world[..., :3, :3], rest[:, :3, :3]
    P, Pr = sk.joint_positions(world), sk.joint_positions(rest)
    doc = Doc()
    node_of = {}
    for j, name in enumerate(sk.joint_names):
        p = int(sk.parent[j])
        local = Rr[j] if p < 0 else Rr[p].T @ Rr[j]
        t = Pr[j] if p < 0 else Rr[p].T @ (Pr[j] - Pr[p])
        doc.g.nodes.append(pg.Node(name=MIXAMO[name], translation=t.tolist(),
                                   rotation=Rotation.from_matrix(local).as_quat().tolist(), children=[]))
        node_of[j] = len(doc.g.nodes) - 1
        if p >= 0:
            doc.g.nodes[node_of[p]].children.append(node_of[j])
    idx, pts = curves.end_points(sk)
    ends = []
    for j, pt in zip(idx.tolist(), pts, strict=True):  # the end points, in the joint's rest frame
        end = rest[j] @ np.append(pt, 1.0)
        doc.g.nodes.append(pg.Node(name=MIXAMO[sk.joint_names[j]] + "_end",
                                   translation=(Rr[j].T @ (end[:3] - Pr[j])).tolist()))
        ends.append(len(doc.g.nodes) - 1)
        doc.g.nodes[node_of[j]].children.append(ends[-1])
    # the rig has no geometry: it stands on its lowest points, which the humanoid's soles are
    # below by ``drop``; so that the rig stands on its floor, its hips walk that much lower
    soles = Feet(sk).points_in(rest[None])[0]
    end_heights = [(rest[j] @ np.append(pt, 1.0))[1] for j, pt in zip(idx.tolist(), pts, strict=True)]
    drop = min(Pr[:, 1].min(), *end_heights) - soles[..., 1].min()
    doc.g.scenes = [pg.Scene(nodes=[node_of[0]])]
    doc.g.scene = 0
    for name, ts, frames in (("still", times[:2], slice(0, 1)), ("walk", times, slice(None))):
        an = pg.Animation(name=name, samplers=[], channels=[])

        def channel(node, path, values, ts=ts, an=an):
            ti = doc.accessor(ts[:, None], "SCALAR", minmax=True)
            vi = doc.accessor(values, "VEC4" if path == "rotation" else "VEC3")
            an.samplers.append(pg.AnimationSampler(input=ti, output=vi, interpolation="LINEAR"))
            an.channels.append(pg.AnimationChannel(sampler=len(an.samplers) - 1,
                                                   target=pg.AnimationChannelTarget(node=node, path=path)))

        for j in range(sk.n_joints):
            p = int(sk.parent[j])
            local = R[frames, j] if p < 0 else np.swapaxes(R[frames, p], 1, 2) @ R[frames, j]
            q = Rotation.from_matrix(local).as_quat()
            channel(node_of[j], "rotation", np.broadcast_to(q, (ts.size, 4)) if q.shape[0] == 1 else q)
        for e in ends:  # keyed at rest, as an exporter keys a rig's end bones: so they are joints
            channel(e, "rotation", np.tile([0.0, 0.0, 0.0, 1.0], (ts.size, 1)))
        hips = P[frames, 0] - [0.0, drop, 0.0]
        channel(node_of[0], "translation", np.broadcast_to(hips, (ts.size, 3)) if hips.shape[0] == 1 else hips)
        doc.g.animations.append(an)
    doc.g.buffers = [pg.Buffer(byteLength=len(doc.blob))]
    doc.g.set_binary_blob(bytes(doc.blob))
    doc.g.save_binary(str(path))
    return times, curves.world_points(sk, d.pose, d.root)


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    hum = varteng.humanoid()
    path = tmp_path_factory.mktemp("gltf") / "mixamo_walk.glb"
    times, ref = walk_rig(path, hum)
    return hum, path, times, ref


def test_glb_source_retargets_within_1cm(rig):
    hum, path, times, ref = rig
    sc = varteng.load_scene(path)
    act = varteng.load_action(path, sc, animation=1)
    res = retarget_report(sc, act, hum)
    assert res.joint_map.source == "built-in mixamo"
    assert res.joint_map.pairs["L_legJoint"] == "LeftLeg" and len(res.joint_map.pairs) == 16
    d = curves.sample(res.action, hum.skeleton, times)
    got = curves.world_points(hum.skeleton, d.pose, d.root)
    err = np.linalg.norm(got - ref, axis=2)
    assert err.max() < 0.01, (err.max(), curves.point_names(hum.skeleton)[int(err.max(axis=0).argmax())])


def test_cli_retarget_glb_anim(rig, tmp_path, capsys):
    hum, path, times, ref = rig
    out = tmp_path / "walk.xml"
    assert main(["retarget", str(path), "--anim", "1", "-o", str(out)]) == 0
    assert "joint map:" in capsys.readouterr().out
    act = varteng.load_action(out, hum)
    assert act.length == pytest.approx(times[-1], abs=1e-6)
    still = tmp_path / "still.xml"
    assert main(["retarget", str(path), "--anim", "0", "-o", str(still), "--tolerance", "0.001"]) == 0
    a0 = varteng.load_action(still, hum)
    assert a0.length < act.length and sum(c.n_keys for c in a0.channels.values()) < 40
    assert main(["retarget", str(path), "--anim", "7", "-o", str(tmp_path / "x.xml")]) != 0
