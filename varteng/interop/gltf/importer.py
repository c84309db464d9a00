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
from .rig import Rig, load_rig
from .rotations import ORDERS, best_order, matrix_to_euler, quat_conj, quat_mul, quat_to_matrix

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


def key_rotations(rig: Rig, node: int) -> np.ndarray:
    """Rotations (n, 3, 3) relative to the rest rotation at every key of every animation of ``node``."""
    rest_inv = quat_conj(rig.nodes[node].r)
    qs = []
    for a in rig.animations:
        s = a.rotation.get(node)
        if s is not None:
            v = s.values.reshape(len(s.times), 3, 4)[:, 1] if s.interpolation == "CUBICSPLINE" else s.values
            qs.append(v)
    if not qs:
        return np.zeros((0, 3, 3))
    return quat_to_matrix(quat_mul(rest_inv[None], np.concatenate(qs)))


def joint_range(rig: Rig, node: int, order: str) -> float:
    """Half-width (radians) of the DOF ranges of ``node``: pi, or a multiple of it when an
    animation's unwrapped curve turns further than ±171 deg from rest."""
    rest_inv = quat_conj(rig.nodes[node].r)
    peak = 0.0
    for a in rig.animations:
        s = a.rotation.get(node)
        if s is None:
            continue
        v = s.values.reshape(len(s.times), 3, 4)[:, 1] if s.interpolation == "CUBICSPLINE" else s.values
        e = np.unwrap(matrix_to_euler(quat_to_matrix(quat_mul(rest_inv[None], v)), order), axis=0)
        peak = max(peak, float(np.abs(e).max()))
    return math.pi if peak < 0.95 * math.pi else math.pi * math.ceil(peak / math.pi + 0.05)


def _values(m: np.ndarray) -> tuple[float, ...]:
    return tuple(float(x) for x in m.T.reshape(16))  # V-ART's column-major m_ij at 4*i + j


def build_scene(rig: Rig, filename: str) -> Scene:
    skinned: list[Node] = []

    def visit(i: int) -> Node:
        n = rig.nodes[i]
        holder: Node
        if i in rig.joints:
            m = np.eye(4)
            m[:3, :3] = quat_to_matrix(n.r)
            m[:3, 3] = n.t
            top = Transform(n.name, op="matrix", values=_values(m))
            rots = key_rotations(rig, i)
            order = best_order(rots) if len(rots) else ORDERS[0]
            half = joint_range(rig, i, order)
            joint = Joint(n.name, type="poliaxial",
                          dofs=[Dof(f"rot{a}", (0.0, 0.0, 0.0), UNIT[a], -half, half) for a in order])
            top.children.append(joint)
            holder = joint
            if not np.allclose(n.s, 1.0, rtol=0, atol=1e-12):
                sc = Transform(f"{n.name} scale", op="scale", values=tuple(float(x) for x in n.s))
                joint.children.append(sc)
                holder = sc
        else:
            top = holder = Transform(n.name, op="matrix", values=_values(n.local))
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
