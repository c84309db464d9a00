"""glTF 2.0 → :class:`~varteng.scene.model.Scene` (``varteng.load_scene("x.glb")``).

Each joint node (see :mod:`.rig`) becomes, in V-ART terms::

    transform  T @ R_rest           the node's rest translation and rotation, fixed
      joint    poliaxial, 3 DOFs    about the rest pose's local axes, in the Euler order chosen
                                    for the joint (its DOFs' order), pivot at the node's origin,
                                    ranges -180..180 deg (wider when an animation turns further),
                                    zero = rest = the node's rest rotation
        transform  S                the node's scale, when it is not 1
          ...children, rigid meshes (gltfmesh) of the node

so ``skeleton.forward(rest_pose)`` puts every joint where the file's rest pose does and the
joint's pivot (``joint_positions``) is the node's world origin. Other nodes become fixed
transforms. A skinned mesh becomes a ``gltfmesh`` with its skin at the scene's top level (glTF
ignores the transform of a skinned mesh's node).

The Euler order of each joint is the one of the six whose middle angle stays farthest from ±90°
over every key of every animation of the file, measured from the rest rotation.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ...scene.model import Dof, GltfMesh, Joint, Node, Scene, Transform
from .meshes import mesh_data
from .rig import Rig, load_rig, trs_matrices
from .rotations import ORDERS, lock_measure, matrix_to_euler, quat_conj, quat_mul, quat_to_matrix

UNIT = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def read_scene(path: str | os.PathLike[str], **options) -> Scene:
    """The default scene of the glTF file at ``path`` as a varteng :class:`Scene` (module doc).

    No options are taken. Raises :class:`~varteng.errors.VartengError` naming the file and the
    JSON pointer of the first problem; nothing is returned half-loaded."""
    if options:
        from ...errors import VartengError

        raise VartengError(f"options {', '.join(sorted(options))} do not apply to a glTF scene", path)
    rig = load_rig(path)
    return build_scene(rig, Path(path).name)


def joint_layouts(rig: Rig) -> dict[int, tuple[str, float]]:
    """The Euler order and the DOF half-range (radians) of every joint node, all joints at once.

    The order is the one of :data:`ORDERS` whose middle angle stays farthest from ±90° over the
    rotations (relative to the rest rotation) at every key of every animation of the node (ties
    go to the earlier order, so a joint without motion gets ``"XYZ"``). The half-range is pi, or a
    multiple of it when a channel's unwrapped curve in that order turns further than ±171° from
    rest."""
    out = {i: (ORDERS[0], math.pi) for i in rig.joints}
    vals, owner, lengths = [], [], []
    for i in sorted(rig.joints):  # node-major: a joint's keys, and a channel's, are contiguous
        for a in rig.animations:
            s = a.rotation.get(i)
            if s is not None:
                v = s.values.reshape(len(s.times), 3, 4)[:, 1] if s.interpolation == "CUBICSPLINE" else s.values
                vals.append(v)
                owner.append(i)
                lengths.append(len(v))
    if not vals:
        return out
    n = np.asarray(lengths)
    own = np.repeat(np.asarray(owner), n)
    rest_inv = quat_conj(np.array([rig.nodes[i].r for i in range(len(rig.nodes))]))
    m = quat_to_matrix(quat_mul(rest_inv[own], np.concatenate(vals)))
    nodes, first = np.unique(own, return_index=True)
    slot = np.searchsorted(nodes, own)
    worst = np.stack([np.maximum.reduceat(lock_measure(m, o), first) for o in ORDERS], axis=1)
    pick = np.argmax(worst <= worst.min(axis=1, keepdims=True) + 1e-9, axis=1)  # the first of the best
    e = np.empty(m.shape[:-1])
    for k in np.unique(pick):
        sel = pick[slot] == k
        e[sel] = matrix_to_euler(m[sel], ORDERS[k])
    peak = np.maximum.reduceat(np.abs(unwrap_runs(e, n)).max(axis=1), first)
    for i, k, p in zip(nodes.tolist(), pick.tolist(), peak.tolist(), strict=True):
        out[i] = ORDERS[k], (math.pi if p < 0.95 * math.pi else math.pi * math.ceil(p / math.pi + 0.05))
    return out


def unwrap_runs(e: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``np.unwrap(..., axis=0)`` of each run of rows of ``e`` (N, ...), runs of ``lengths``
    (summing to N) one after the other, in one pass: no correction carries over between runs."""
    dd = np.diff(e, axis=0)
    mod = np.mod(dd + np.pi, 2 * np.pi) - np.pi
    mod[(mod == -np.pi) & (dd > 0)] = np.pi
    fix = mod - dd
    fix[np.abs(dd) < np.pi] = 0.0
    acc = np.concatenate([np.zeros((1,) + e.shape[1:]), np.cumsum(fix, axis=0)])
    starts = np.repeat(np.cumsum(lengths) - lengths, lengths)
    return e + acc - acc[starts]


def _values(m: np.ndarray) -> list[tuple[float, ...]]:
    """V-ART's column-major values (m_ij at 4*i + j) of matrices ``m`` (N, 4, 4)."""
    return [tuple(v) for v in np.swapaxes(m, 1, 2).reshape(-1, 16).tolist()]


def build_scene(rig: Rig, filename: str) -> Scene:
    skinned: list[Node] = []
    layouts = joint_layouts(rig)
    nodes = rig.nodes
    # above a joint: its rest translation and rotation (the scale goes below it); other nodes: local
    rest = _values(trs_matrices(np.array([n.t for n in nodes]), np.array([n.r for n in nodes]),
                                np.ones((len(nodes), 3)))) if nodes else []
    local = _values(np.array([n.local for n in nodes])) if nodes else []

    def visit(i: int) -> Node:
        n = rig.nodes[i]
        holder: Node
        if i in rig.joints:
            top = Transform(n.name, op="matrix", values=rest[i])
            order, half = layouts[i]
            joint = Joint(n.name, type="poliaxial",
                          dofs=[Dof(f"rot{a}", (0.0, 0.0, 0.0), UNIT[a], -half, half) for a in order])
            top.children.append(joint)
            holder = joint
            if np.abs(n.s - 1.0).max() > 1e-12:
                sc = Transform(f"{n.name} scale", op="scale", values=tuple(float(x) for x in n.s))
                joint.children.append(sc)
                holder = sc
        else:
            top = holder = Transform(n.name, op="matrix", values=local[i])
        if n.mesh is not None:
            mesh_name = rig.g.json["meshes"][n.mesh].get("name") or f"mesh{n.mesh}"
            gm = GltfMesh(str(mesh_name), filename=filename, mesh=n.mesh, skin=n.skin,
                          data=mesh_data(rig, n.mesh, n.skin))
            (skinned if n.skin is not None else holder.children).append(gm)
        for c in n.children:
            holder.children.append(visit(c))
        return top

    roots = [visit(r) for r in rig.roots]
    name = rig.g.json.get("asset", {}).get("generator", "")
    sc = Scene(description=f"{filename} (glTF{', ' + name if isinstance(name, str) and name else ''})",
               roots=roots + skinned)
    sc.path = rig.g.path
    sc.skeleton  # compile now: a skeleton that cannot be built is a load error  # noqa: B018
    return sc
