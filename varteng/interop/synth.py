"""A synthetic CMU-style capture: the built-in humanoid's walk on a 31-joint skeleton with the CMU
database's joint names, channel orders and units, standing in a T-pose, written as BVH.

Made for the benchmark, the README's example and the tests (nothing is downloaded): per frame,
each CMU joint takes the world rotation of the humanoid joint it stands for (a T-pose arm turned
by the rotation that brings it down to the humanoid's rest), and the hips walk forward at
``speed`` m/s, as high above the floor as puts the capture's soles where the humanoid's are (as a
capture stands on its floor). Lengths are the humanoid's in CMU units (1 unit = 0.056444 m, so
``scale=0.056444`` reads the file in metres). Channels: the root ``Xposition Yposition Zposition
Zrotation Yrotation Xrotation``, every other joint ``Zrotation Yrotation Xrotation``.
"""

from __future__ import annotations

import os

import numpy as np

from .bvh import Bvh, BvhJoint, build_scene, write_bvh

CMU_UNIT = 0.056444  # metres per CMU unit (1/0.45 inch)

# name, parent, offset (m, T-pose, facing +Z, left = +X), the humanoid joint it moves with,
# arm side (+1 left, -1 right, 0 not an arm: the T-pose turn)
_RIG: list[tuple[str, str | None, tuple[float, float, float], str, int]] = [
    ("Hips", None, (0.0, 0.95, 0.0), "hipJoint", 0),
    ("LHipJoint", "Hips", (0.0, 0.0, 0.0), "hipJoint", 0),
    ("LeftUpLeg", "LHipJoint", (0.09, -0.03, 0.0), "L_thighJoint", 0),
    ("LeftLeg", "LeftUpLeg", (0.0, -0.42, 0.0), "L_legJoint", 0),
    ("LeftFoot", "LeftLeg", (0.0, -0.42, 0.0), "L_footJoint", 0),
    ("LeftToeBase", "LeftFoot", (0.0, -0.04, 0.12), "L_footJoint", 0),
    ("RHipJoint", "Hips", (0.0, 0.0, 0.0), "hipJoint", 0),
    ("RightUpLeg", "RHipJoint", (-0.09, -0.03, 0.0), "R_thighJoint", 0),
    ("RightLeg", "RightUpLeg", (0.0, -0.42, 0.0), "R_legJoint", 0),
    ("RightFoot", "RightLeg", (0.0, -0.42, 0.0), "R_footJoint", 0),
    ("RightToeBase", "RightFoot", (0.0, -0.04, 0.12), "R_footJoint", 0),
    ("LowerBack", "Hips", (0.0, 0.0, 0.0), "hipJoint", 0),
    ("Spine", "LowerBack", (0.0, 0.10, 0.0), "bellyJoint", 0),
    ("Spine1", "Spine", (0.0, 0.17, 0.0), "chestJoint", 0),
    ("Neck", "Spine1", (0.0, 0.28, 0.0), "headJoint", 0),
    ("Neck1", "Neck", (0.0, 0.06, 0.0), "headJoint", 0),
    ("Head", "Neck1", (0.0, 0.06, 0.0), "headJoint", 0),
    ("LeftShoulder", "Spine1", (0.0, 0.21, 0.0), "chestJoint", 0),
    ("LeftArm", "LeftShoulder", (0.2, 0.0, 0.0), "L_armJoint", 1),
    ("LeftForeArm", "LeftArm", (0.30, 0.0, 0.0), "L_forearmJoint", 1),
    ("LeftHand", "LeftForeArm", (0.26, 0.0, 0.0), "L_handJoint", 1),
    ("LeftFingerBase", "LeftHand", (0.08, 0.0, 0.0), "L_handJoint", 1),
    ("LeftHandIndex1", "LeftFingerBase", (0.03, 0.0, 0.0), "L_handJoint", 1),
    ("LThumb", "LeftHand", (0.11, 0.0, 0.0), "L_handJoint", 1),
    ("RightShoulder", "Spine1", (0.0, 0.21, 0.0), "chestJoint", 0),
    ("RightArm", "RightShoulder", (-0.2, 0.0, 0.0), "R_armJoint", -1),
    ("RightForeArm", "RightArm", (-0.30, 0.0, 0.0), "R_forearmJoint", -1),
    ("RightHand", "RightForeArm", (-0.26, 0.0, 0.0), "R_handJoint", -1),
    ("RightFingerBase", "RightHand", (-0.08, 0.0, 0.0), "R_handJoint", -1),
    ("RightHandIndex1", "RightFingerBase", (-0.03, 0.0, 0.0), "R_handJoint", -1),
    ("RThumb", "RightHand", (-0.11, 0.0, 0.0), "R_handJoint", -1),
]
_ENDS = {"LeftToeBase": (0.0, 0.0, 0.05), "RightToeBase": (0.0, 0.0, 0.05), "Head": (0.0, 0.1, -0.1 * 0.015 / 0.175),
         "LeftHandIndex1": (0.03, 0.0, 0.0), "LThumb": (0.03, 0.0, 0.0),
         "RightHandIndex1": (-0.03, 0.0, 0.0), "RThumb": (-0.03, 0.0, 0.0)}
ROOT_CHANNELS = ("Xposition", "Yposition", "Zposition", "Zrotation", "Yrotation", "Xrotation")
CHANNELS = ("Zrotation", "Yrotation", "Xrotation")


def _rz(deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def cmu_walk(seconds: float = 25.0, fps: float = 120.0, speed: float = 1.2, scene=None) -> Bvh:
    """The humanoid's walk as a CMU-style capture (see the module doc), ``seconds`` at ``fps``."""
    from scipy.spatial.transform import Rotation

    from ..runtime import walk_action
    from ..scene import humanoid
    from .curves import sample

    scene = scene or humanoid()
    sk = scene.skeleton
    n = max(1, round(seconds * fps))
    times = np.arange(n) / fps
    d = sample(walk_action(scene, root=False), sk, times)  # its DOFs; the capture walks by its own root
    W = sk.forward(d.pose)[..., :3, :3]  # (n, J, 3, 3) world rotations of the humanoid's joints
    turn = {1: _rz(-90.0), -1: _rz(90.0), 0: np.eye(3)}  # T-pose arm (±X) onto the rest arm (-Y)
    names = [r[0] for r in _RIG]
    index = {nm: i for i, nm in enumerate(names)}
    world = np.stack([W[:, sk.joint_index(r[3])] @ turn[r[4]] for r in _RIG], axis=1)  # (n, 31, 3, 3)
    joints, cols = [], []
    column = 0
    for i, (name, parent, off, _, _) in enumerate(_RIG):
        p = -1 if parent is None else index[parent]
        local = world[:, i] if p < 0 else np.swapaxes(world[:, p], 1, 2) @ world[:, i]
        zyx = Rotation.from_matrix(local).as_euler("ZYX", degrees=True)
        chans = ROOT_CHANNELS if p < 0 else CHANNELS
        ends = [np.array(_ENDS[name]) / CMU_UNIT] if name in _ENDS else []
        joints.append(BvhJoint(name, p, np.array(off) / CMU_UNIT if p >= 0 else np.zeros(3), chans, column, ends))
        column += len(chans)
        if p < 0:
            hip = sk.joint_positions(sk.forward(d.pose))[:, sk.joint_index("hipJoint")]
            hip = hip + np.outer(times * speed, [0.0, 0.0, 1.0])
            cols.append(hip / CMU_UNIT)
        cols.append(zyx)
    motion = np.concatenate(cols, axis=1)
    # the capture stands on its floor: its soles where the humanoid's are (the hips lowered by the
    # difference of the two bodies' hip heights above their soles)
    rig = Bvh("cmu_walk.bvh", joints, 1.0 / fps, motion[:1].copy(), 0)
    motion[:, 1] -= (_hip_above_soles(sk) - _hip_above_soles(build_scene(rig, CMU_UNIT).skeleton)) / CMU_UNIT
    return Bvh("cmu_walk.bvh", joints, 1.0 / fps, motion, 0)


def _hip_above_soles(sk) -> float:
    """Height (m) of the root joint's rest pivot above the body's lowest rest sole (the
    :class:`~varteng.runtime.contacts.Feet` points)."""
    from ..runtime.contacts import Feet

    w = sk.forward(sk.rest_pose()[None])
    soles = Feet(sk).points_in(w)[0]
    return float(sk.joint_positions(w)[0, 0, 1] - soles[..., 1].min())


def write_cmu_walk(path: str | os.PathLike[str], seconds: float = 25.0, fps: float = 120.0,
                   speed: float = 1.2) -> str:
    """Write :func:`cmu_walk` to ``path`` (folders made as needed); returns the path."""
    p = os.fspath(path)
    folder = os.path.dirname(p)
    if folder:
        os.makedirs(folder, exist_ok=True)
    write_bvh(p, cmu_walk(seconds, fps, speed))
    return p
