"""Skinned meshes on the GPU: linear blend skinning in the vertex shader
(``shaders/skinned.*.glsl``), every body of a crowd in one instanced draw per mesh piece.

The joint matrices come from the renderer's matrix texture (all bodies, uploaded once a frame);
the bind matrices of every skin go up once, into a second texture of the same layout. A vertex
names four (joint slot, bind row) pairs and their weights. The renderer runs :meth:`draw` as a pass after
its rigid bodies, with the same visible body ids, so rigid V-ART parts and skinned meshes share a
scene. The numpy reference of the same skinning is :func:`varteng.scene.skin.skin_vertices`.

``skinning="dual_quaternion"`` compiles the same shader with ``DUAL_QUATERNION`` defined: each
skin matrix (joint matrix times bind matrix, from the same two textures) becomes a dual
quaternion in the vertex shader, blended with the sign of each influence flipped to the first
one's hemisphere (numpy reference: :func:`varteng.scene.dualquat.skin_vertices_dq`). The linear
program is compiled from the same source without the define, unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import moderngl
import numpy as np

from ..errors import VartengError
from ..scene.model import Scene
from ..scene.skeleton import Skeleton
from ..scene.skin import skin_binds, skin_vertices, skinned_nodes
from . import glmath
from .programs import load_program

TEX_WIDTH = 1024
SKINNING = ("linear", "dual_quaternion")  # Renderer(skinning=...)


def skinning_mode(value: str) -> str:
    """``value`` if it is one of :data:`SKINNING`, else a VartengError naming the argument."""
    if value not in SKINNING:
        raise VartengError(f"skinning={value!r}: expected one of {', '.join(map(repr, SKINNING))}")
    return value


@dataclass(eq=False)
class _Piece:
    vao: moderngl.VertexArray
    n_triangles: int
    color: tuple[float, float, float, float]
    texture: moderngl.Texture | None


class SkinnedMeshes:
    """GPU resources of a scene's skinned meshes. ``keep`` registers each GL object with the
    owner (the renderer), which releases them."""

    def __init__(self, ctx: moderngl.Context, scene: Scene, keep: Callable, skinning: str = "linear"):
        sk: Skeleton = scene.skeleton
        self.ctx = ctx
        self.skinning = skinning_mode(skinning)
        dq = {"DUAL_QUATERNION": 1} if skinning == "dual_quaternion" else None
        self.prog = keep(load_program(ctx, "skinned", defines=dq))
        self._ids = keep(ctx.buffer(reserve=4 * 64))
        instance_buffer = self._ids
        nodes = skinned_nodes(scene)
        binds, self._rest = [], []
        rows = 0
        self.pieces: list[_Piece] = []
        rest_world = sk.forward(sk.rest_pose()) if sk.n_joints else np.zeros((0, 4, 4))
        for gm in nodes:
            data = gm.data
            assert data is not None
            try:
                slots, bind = skin_binds(data, sk)
            except VartengError as e:
                raise VartengError(f"skinned mesh '{gm.description}': {e.message}") from None
            binds.append(bind)
            for p in data.pieces:
                if p.joints is None or p.weights is None or p.n_triangles == 0:
                    continue
                v = np.zeros(len(p.positions), dtype=[("p", "f4", 3), ("n", "f4", 3), ("uv", "f4", 2),
                                                       ("j", "i4", 4), ("b", "i4", 4), ("w", "f4", 4)])
                v["p"], v["n"] = p.positions, p.normals
                if p.uv is not None:
                    v["uv"] = p.uv
                v["j"] = slots.astype(np.int32)[p.joints]
                v["b"] = p.joints + rows
                v["w"] = p.weights
                vbo = keep(ctx.buffer(v.tobytes()))
                ibo = keep(ctx.buffer(p.indices.astype(np.uint32).tobytes()))
                content = [(vbo, "3f 3f 2f 4i 4i 4f", "in_pos", "in_norm", "in_uv", "in_joints", "in_binds",
                            "in_weights"), (instance_buffer, "1i/i", "in_body")]
                vao = keep(ctx.vertex_array(self.prog, content, index_buffer=ibo, index_element_size=4))
                tex = None
                if p.image is not None:
                    img = np.ascontiguousarray(p.image[::-1])  # GL's rows start at the bottom
                    tex = keep(ctx.texture((img.shape[1], img.shape[0]), 4, img.tobytes()))
                    tex.build_mipmaps()
                    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
                self.pieces.append(_Piece(vao, p.n_triangles, p.color, tex))
                self._rest.append(skin_vertices(p, slots, bind, rest_world))
            rows += len(bind)
        bind = np.concatenate(binds) if binds else np.zeros((1, 4, 4))
        trows = max(1, math.ceil(len(bind) * 4 / TEX_WIDTH))
        staging = np.zeros((trows * TEX_WIDTH * 4,), dtype=np.float32)
        glmath.columns_into(staging[: len(bind) * 16].reshape(len(bind), 4, 4), bind)
        self.bind_tex = keep(ctx.texture((TEX_WIDTH, trows), 4, staging.tobytes(), dtype="f4"))
        self.bind_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.n_triangles = sum(p.n_triangles for p in self.pieces)

    def rest_points(self) -> np.ndarray:
        """Vertices (V, 3) of every skinned piece in the rest pose (for framing and culling)."""
        return np.concatenate(self._rest) if self._rest else np.zeros((0, 3))

    def draw(self, frame, slots: int, set_lights: Callable) -> tuple[int, int]:
        """A render pass (:meth:`Renderer.add_pass`): every piece for the bodies the renderer drew
        this frame (``frame.levels``; its matrix texture on unit 0, ``slots`` matrices a body),
        lit by ``set_lights(program)``. Returns (draw calls, triangles)."""
        ids = np.concatenate(frame.levels) if frame.levels else np.zeros(0, np.int32)
        n_ids = len(ids)
        if n_ids == 0 or not self.pieces:
            return 0, 0
        data = np.ascontiguousarray(ids, dtype=np.int32).tobytes()
        if len(data) > self._ids.size:
            self._ids.orphan(len(data))  # same buffer object: the vertex arrays keep pointing at it
        self._ids.write(data)
        prog = self.prog
        prog["u_mats"].value = 0
        prog["u_binds"].value = 1
        prog["u_tex"].value = 2
        prog["u_slots"].value = slots
        prog["u_viewproj"].write(frame.view_proj_gl)
        set_lights(prog)
        self.bind_tex.use(1)
        calls = tris = 0
        for p in self.pieces:
            prog["u_color"].value = tuple(float(c) for c in p.color)
            prog["u_has_tex"].value = int(p.texture is not None)
            if p.texture is not None:
                p.texture.use(2)
            p.vao.render(moderngl.TRIANGLES, instances=n_ids)
            calls, tris = calls + 1, tris + p.n_triangles * n_ids
        return calls, tris
