"""The renderer: draws the bodies of a scene from their joints' world matrices.

It knows nothing of actions: each frame takes ``world`` (..., n_joints, 4, 4) matrices (what
``Skeleton.forward`` or a player gives) and draws every body with a handful of draw calls:

1. the floor grid, 2. bodies at full detail, 3. distant bodies at low detail (both instanced:
one instance per body), 4. soft blob shadows (instanced), 5–6. the skeleton overlay (bones and
pivots) when it is on. All joint matrices of all bodies go up as one RGBA32F texture per frame.

Bodies are placed by ``placement`` (n_bodies, 4, 4) matrices (a crowd on a square grid by default);
bodies outside the view are skipped and bodies that cover few pixels use the cheap mesh set.
Draw into the renderer's own surface or a host's moderngl context and framebuffer alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import moderngl
import numpy as np

from ..errors import RenderError, VartengError
from ..scene.model import Light, Scene, Transform
from . import glmath
from .camera import OrbitCamera
from .meshes import LODS, BodyMesh, build_body, world_points
from .programs import load_program
from .skinned import SkinnedMeshes, skinned_nodes

TEX_WIDTH = 1024  # texels a row of the matrix texture (4 per matrix: a row never splits a matrix)
BACKGROUND = (0.80, 0.83, 0.87)
FLOOR = (0.66, 0.68, 0.70)
FLOOR_LINE = (0.52, 0.54, 0.57)
SELECT = (1.0, 0.55, 0.1)


@dataclass
class FrameStats:
    """What the last frame cost: ``draw_calls``, ``triangles`` drawn, bodies at each ``lod`` level
    (full detail first) and ``culled`` outside the view."""

    draw_calls: int = 0
    triangles: int = 0
    lod: tuple[int, ...] = ()
    culled: int = 0


def grid_placement(n: int, spacing: float = 1.0) -> np.ndarray:
    """(n, 4, 4) translations of ``n`` bodies on a square grid ``spacing`` metres apart in X and Z,
    centred on the origin (one body stays at the origin)."""
    if n < 1:
        raise VartengError(f"need at least one body (got {n})")
    side = math.ceil(math.sqrt(n))
    k = np.arange(n)
    x = (k % side - (side - 1) / 2) * spacing
    z = (k // side - (math.ceil(n / side) - 1) / 2) * spacing
    m = np.tile(np.eye(4), (n, 1, 1))
    m[:, 0, 3], m[:, 2, 3] = x, z
    return m


def scene_lights(scene: Scene) -> list[tuple[Light, np.ndarray]]:
    """Enabled lights of ``scene`` with the fixed transform above each (4, 4)."""
    out = []

    def visit(n, acc):
        if isinstance(n, Transform):
            acc = acc @ n.matrix
        elif isinstance(n, Light) and n.enabled:
            out.append((n, acc))
        for c in n.children:
            visit(c, acc)

    for r in scene.roots:
        visit(r, np.eye(4))
    return out


class Renderer:
    """Draws a scene's bodies into any framebuffer of ``ctx``.

    ``ctx`` a moderngl context (3.3 core or later), ``scene`` the scene whose skeleton the world
    matrices belong to. ``lod`` enables the cheaper mesh sets for bodies whose bounding sphere is
    under ``lod_pixels`` (full → middle, middle → low detail) pixels across. Attributes a program
    may set between frames: ``camera`` (an :class:`OrbitCamera`; by default the scene file's camera
    or one framing the bodies), ``skeleton`` (overlay on/off), ``selected`` (a joint index or name
    to highlight, or None) and ``selected_body`` (-1: all).
    """

    def __init__(self, ctx: moderngl.Context, scene: Scene, *, lod: bool = True,
                 lod_pixels: tuple[float, float] = (200.0, 70.0), skeleton: bool = False):
        self.ctx = ctx
        ctx.__enter__()  # create every GL object in this context, whichever was current
        self.scene = scene
        sk = scene.skeleton
        self.sk = sk
        self.n_joints = sk.n_joints
        self.slots = sk.n_joints + 1
        self.lod_pixels = tuple(float(p) for p in lod_pixels)
        self.skeleton = bool(skeleton)
        self._selected = -1
        self.selected_body = -1
        self.refresh_lights()
        self.background = BACKGROUND
        self.stats = FrameStats()
        self._objs: list = []
        self._camera: OrbitCamera | None = None
        self._auto_camera = True
        self._scene_camera = scene.cameras[0] if scene.cameras else None

        self.meshes: list[BodyMesh] = [build_body(sk, d) for d in (LODS if lod else LODS[:1])]
        if lod and self.meshes[-1].n_triangles >= self.meshes[0].n_triangles:
            self.meshes = self.meshes[:1]  # nothing to gain (e.g. an OBJ-only scene)
        self._progs = {name: self._keep(load_program(ctx, name))
                       for name in ("body", "floor", "shadow", "overlay")}
        self._vbos = []
        for m in self.meshes:
            vbo = self._keep(ctx.buffer(m.interleaved().tobytes() or b"\0" * 40))
            ibo = self._keep(ctx.buffer(m.indices.astype(np.uint32).tobytes() or b"\0" * 12))
            self._vbos.append((vbo, ibo))
        quad = np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], dtype=np.float32)
        self._quad = self._keep(ctx.buffer(quad.tobytes()))
        self._floor_vao = self._keep(ctx.vertex_array(self._progs["floor"],
                                                      [(self._quad, "2f", "in_corner")]))

        self._skinned = SkinnedMeshes(ctx, scene, self._keep) if skinned_nodes(scene) else None  # skinned.py

        # the rest pose (placement identity) gives the body's extent, used for framing, culling, LOD
        rest = sk.forward(sk.rest_pose()) if sk.n_joints else np.zeros((0, 4, 4))
        pts = world_points(self.meshes[0], np.concatenate([rest, np.eye(4)[None]]))
        if self._skinned is not None:
            pts = np.concatenate([pts, self._skinned.rest_points()])
        if len(pts) == 0:
            pts = np.zeros((1, 3))
        self.body_lo, self.body_hi = pts.min(0), pts.max(0)
        self.body_centre = (self.body_lo + self.body_hi) / 2
        self.body_radius = max(float(np.linalg.norm(pts - self.body_centre, axis=1).max()), 1e-3)
        self.floor_y = float(self.body_lo[1])
        ext = self.body_hi - self.body_lo
        self.shadow_radius = max(float(max(ext[0], ext[2])) * 0.55, 0.25 * float(ext[1]), 1e-3)
        self._root_pivot = np.zeros(3)
        if sk.n_joints and sk.joint_dofs[0, 0] >= 0:
            self._root_pivot = sk.centre[sk.joint_dofs[0, 0]].copy()
        d0 = sk.joint_dofs[:, 0] if sk.n_joints else np.zeros(0, int)
        self._pivots = np.where((d0 >= 0)[:, None], sk.centre[np.maximum(d0, 0)] if sk.n_dofs else 0.0, 0.0)
        self._bone_child = np.flatnonzero(sk.parent >= 0)
        self._bone_parent = sk.parent[self._bone_child]
        self.n_bodies = 0
        self.view_proj = np.eye(4)  # the last frame's projection @ view (4, 4)
        self.set_placement(grid_placement(1))

    # -- resources ------------------------------------------------------------------------------
    def _keep(self, obj):
        self._objs.append(obj)
        return obj

    def _drop(self, *objs):
        for o in objs:
            if o is not None:
                o.release()
                self._objs.remove(o)

    def set_placement(self, placement: np.ndarray) -> None:
        """Place ``len(placement)`` bodies by (n, 4, 4) matrices (rigid or uniformly scaled);
        (re)allocates the per-body buffers when the number of bodies changes."""
        P = np.asarray(placement, dtype=np.float64).reshape(-1, 4, 4)
        n = len(P)
        if n < 1:
            raise VartengError("need at least one body to draw")
        if not np.isfinite(P).all():
            raise VartengError("body placement contains NaN or infinity")
        self.placement = P
        self._place_identity = n == 1 and np.allclose(P[0], np.eye(4))
        scale = np.cbrt(np.abs(np.linalg.det(P[:, :3, :3])))
        self._centres = np.einsum("nij,j->ni", P[:, :3, :3], self.body_centre) + P[:, :3, 3]
        self._radii = self.body_radius * scale
        if n != self.n_bodies:
            self._allocate(n)
        lo = self._centres - self._radii[:, None]
        hi = self._centres + self._radii[:, None]
        self.bounds = (np.minimum(lo.min(0), [np.inf, self.floor_y, np.inf]), hi.max(0))
        blo = np.einsum("nij,j->ni", P[:, :3, :3], self.body_lo) + P[:, :3, 3]
        bhi = np.einsum("nij,j->ni", P[:, :3, :3], self.body_hi) + P[:, :3, 3]
        self.tight_bounds = (np.minimum(blo, bhi).min(0), np.maximum(blo, bhi).max(0))
        if self._auto_camera:
            self._camera = None

    def _allocate(self, n: int) -> None:
        ctx = self.ctx
        old = [getattr(self, a, None) for a in ("_tex", "_shadow_buf", "_shadow_vao", "_ov_buf", "_ov_vao",
                                                  "_pt_buf", "_pt_vao")]
        old += [o for pair in getattr(self, "_inst", []) for o in pair]
        self._drop(*old)
        self.n_bodies = n
        rows = math.ceil(n * self.slots * 4 / TEX_WIDTH)
        if rows > ctx.info.get("GL_MAX_TEXTURE_SIZE", 16384):
            raise RenderError(f"{n} bodies of {self.n_joints} joints do not fit one matrix texture")
        self._staging_flat = np.zeros(rows * TEX_WIDTH * 4, dtype=np.float32)
        self._staging = self._staging_flat[: n * self.slots * 16].reshape(n, self.slots, 4, 4)
        self._tex = self._keep(ctx.texture((TEX_WIDTH, rows), 4, dtype="f4"))
        self._tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self._tex.repeat_x = self._tex.repeat_y = False
        self._placed = np.zeros((n, self.n_joints, 4, 4), dtype=np.float64)
        body = self._progs["body"]
        self._inst = []
        for vbo, ibo in self._vbos:
            inst = self._keep(ctx.buffer(reserve=4 * n))
            content = [(vbo, "3f 3f 3f 1i", "in_pos", "in_norm", "in_color", "in_joint"),
                       (inst, "1i/i", "in_body")]
            vao = self._keep(ctx.vertex_array(body, content, index_buffer=ibo, index_element_size=4))
            self._inst.append((inst, vao))
        self._shadow_buf = self._keep(ctx.buffer(reserve=12 * n))
        content = [(self._quad, "2f", "in_corner"), (self._shadow_buf, "3f/i", "in_centre")]
        self._shadow_vao = self._keep(ctx.vertex_array(self._progs["shadow"], content))
        nb = max(len(self._bone_child), 1)
        self._ov_buf = self._keep(ctx.buffer(reserve=n * nb * 2 * 24))
        self._ov_vao = self._keep(ctx.vertex_array(self._progs["overlay"],
                                                   [(self._ov_buf, "3f 3f", "in_pos", "in_color")]))
        self._pt_buf = self._keep(ctx.buffer(reserve=n * max(self.n_joints, 1) * 24))
        self._pt_vao = self._keep(ctx.vertex_array(self._progs["overlay"],
                                                   [(self._pt_buf, "3f 3f", "in_pos", "in_color")]))
        self._all_ids = np.arange(n, dtype=np.int32)

    def release(self) -> None:
        """Free every GL object the renderer made (the context stays the caller's)."""
        self.ctx.__enter__()
        picker = self.__dict__.pop("_picker", None)
        if picker is not None:
            picker.release()
        for o in self._objs:
            o.release()
        self._objs = []
        self._inst = []

    def pick(self, x: float, y: float, size: tuple[int, int]) -> int | None:
        """The joint of body 0 under pixel (``x``, ``y``) (from the top-left corner) of the last
        frame drawn at ``size`` (width, height), by an ID pass with the same matrices and camera;
        None for the background or the body's fixed parts."""
        from .picking import Picker

        picker = self.__dict__.get("_picker")
        if picker is None:
            picker = self.__dict__["_picker"] = Picker(self)
        return picker.pick(x, y, size)

    # -- camera ---------------------------------------------------------------------------------
    @property
    def camera(self) -> OrbitCamera:
        if self._camera is None:
            self._camera = self.default_camera()
        return self._camera

    @camera.setter
    def camera(self, cam: OrbitCamera | None) -> None:
        self._auto_camera = cam is None
        self._camera = cam

    def default_camera(self, aspect: float = 4 / 3) -> OrbitCamera:
        """The scene file's first camera when it has one, else one framing all bodies."""
        if self._scene_camera is not None:
            c = self._scene_camera
            return OrbitCamera.from_look(c.position, c.target)
        cam = OrbitCamera()
        cam.frame(*self.tight_bounds, aspect=aspect)
        return cam

    def set_view(self, azimuth: float, elevation: float, distance: float | None = None,
                 aspect: float = 4 / 3) -> OrbitCamera:
        """A camera at these angles (degrees) framing the bodies, at ``distance`` metres if given."""
        cam = OrbitCamera(azimuth=azimuth, elevation=elevation)
        cam.frame(*self.tight_bounds, aspect=aspect)
        if distance is not None:
            cam.distance = float(distance)
        self.camera = cam
        return cam

    # -- drawing --------------------------------------------------------------------------------
    def _upload(self, world: np.ndarray) -> np.ndarray:
        """Joint matrices into the texture; returns the placed world matrices (n, J, 4, 4)."""
        J = self.n_joints
        if self._place_identity:
            placed = world
        else:
            placed = np.matmul(self.placement[:, None], world, out=self._placed)
        glmath.columns_into(self._staging[:, :J], placed)
        glmath.columns_into(self._staging[:, J], self.placement)
        self._tex.write(self._staging_flat)
        return placed

    def _visible(self, vp: np.ndarray, eye: np.ndarray, height_px: float, fovy: float):
        """Body ids (int32) per level of detail, and the number culled (bounding spheres vs frustum)."""
        c = self._centres
        rows = np.array([vp[3] + vp[k // 2] * (1 - 2 * (k % 2)) for k in range(6)])  # Gribb–Hartmann planes
        rows /= np.linalg.norm(rows[:, :3], axis=1, keepdims=True)
        dist = c @ rows[:, :3].T + rows[:, 3]
        # poses move limbs beyond the rest extent: cull with a margin
        visible = (dist > -1.5 * self._radii[:, None]).all(axis=1)
        culled = int(len(c) - visible.sum())
        if len(self.meshes) == 1:
            return [np.flatnonzero(visible).astype(np.int32)], culled
        d = np.linalg.norm(c - eye, axis=1)
        px = 2 * self._radii / np.maximum(d, 1e-6) / (2 * math.tan(math.radians(fovy) / 2)) * height_px
        level = np.searchsorted(-np.asarray(self.lod_pixels[: len(self.meshes) - 1]), -px, side="right")
        return [np.flatnonzero(visible & (level == k)).astype(np.int32)
                for k in range(len(self.meshes))], culled

    def refresh_lights(self) -> None:
        """Read the scene graph's lights again (after an edit); drawing uses what this found."""
        self._scene_lights = scene_lights(self.scene)[:4]

    def _lights(self, prog, cam: OrbitCamera) -> None:
        lights = self._scene_lights
        pos = np.zeros((4, 4), np.float32)
        col = np.zeros((4, 3), np.float32)
        if lights:
            amb = np.zeros(3)
            for i, (L, acc) in enumerate(lights):
                rgb = np.asarray(L.color[:3]) * L.intensity
                amb += np.asarray(L.color[:3]) * L.ambient_intensity
                if L.light_type == "directionallight":
                    d = acc[:3, :3] @ np.asarray(L.position, dtype=np.float64)
                    pos[i] = (*(d / max(np.linalg.norm(d), 1e-12)), 0.0)
                else:  # point and spot lights light all around (no cone, no attenuation)
                    pos[i] = (*glmath.transform_points(acc, np.asarray(L.position)), 1.0)
                col[i] = rgb
            n = len(lights)
            sky, ground = amb + 0.08, amb * 0.6 + 0.04
        else:
            # a key light above the camera's left, a fill from its right, turning with the camera
            rot = glmath.rotation_y(math.radians(cam.azimuth))[:3, :3]
            key = rot @ np.array([-0.45, 0.8, 0.75])
            fill = rot @ np.array([0.8, 0.25, 0.45])
            pos[0] = (*(key / np.linalg.norm(key)), 0.0)
            pos[1] = (*(fill / np.linalg.norm(fill)), 0.0)
            col[0], col[1] = (0.78, 0.76, 0.72), (0.30, 0.33, 0.38)
            n = 2
            sky, ground = np.array([0.30, 0.32, 0.36]), np.array([0.14, 0.13, 0.12])
        prog["u_light_pos"].write(pos.tobytes())
        prog["u_light_col"].write(col.tobytes())
        prog["u_n_lights"].value = n
        prog["u_sky"].value = tuple(map(float, sky))
        prog["u_ground"].value = tuple(map(float, ground))

    @property
    def selected(self) -> int | None:
        """Index of the highlighted joint, or None. Set it to an index, a joint name or None
        (an unknown name raises :class:`UnknownNameError` at once)."""
        return None if self._selected < 0 else self._selected

    @selected.setter
    def selected(self, joint: int | str | None) -> None:
        if joint is None:
            self._selected = -1
            return
        j = self.sk.joint_index(joint) if isinstance(joint, str) else int(joint)
        if not 0 <= j < self.n_joints:
            raise VartengError(f"selected joint {j} out of range (the scene has {self.n_joints})")
        self._selected = j

    def selected_slot(self) -> int:
        return self._selected

    def draw(self, world: np.ndarray, framebuffer: moderngl.Framebuffer | None = None,
             viewport: tuple[int, int, int, int] | None = None, clear: bool = True) -> FrameStats:
        """Draw one frame of every body.

        ``world`` (n_joints, 4, 4) for one body or (n_bodies, n_joints, 4, 4), column-vector world
        matrices from forward kinematics (metres). ``framebuffer`` defaults to the context's
        current one; ``viewport`` (x, y, w, h) pixels to the framebuffer's size. A different
        number of bodies than before lays them out again on a grid one metre apart.
        """
        world = np.asarray(world)
        J = self.n_joints
        if world.shape[-2:] != (4, 4) or (world.shape[-3] if world.ndim >= 3 else -1) != J:
            raise VartengError(f"world matrices of shape {world.shape} do not fit this scene's {J} joints "
                               f"(expected (..., {J}, 4, 4))")
        if J == 0:  # a scene without joints: only fixed geometry, one body per placement
            world = np.zeros((self.n_bodies, 0, 4, 4))
        else:
            world = world.reshape(-1, J, 4, 4)
        if len(world) != self.n_bodies:
            self.set_placement(grid_placement(len(world)))
        ctx = self.ctx
        # GL calls go to whatever context is current on this thread: make ours current first, so
        # a program with several contexts (or a GC'd surface that left another current) cannot
        # draw into the wrong one. moderngl's context entry does it; it stays current after.
        ctx.__enter__()
        fbo = framebuffer if framebuffer is not None else ctx.fbo
        fbo.use()
        w, h = (viewport[2], viewport[3]) if viewport else fbo.size
        fbo.viewport = viewport or (0, 0, w, h)
        aspect = w / max(h, 1)
        if self._camera is None:
            self._camera = self.default_camera(aspect)
        cam = self._camera
        placed = self._upload(world)
        vp = cam.projection(aspect, float(np.linalg.norm(self.bounds[1] - self.bounds[0])) / 2) @ cam.view()
        self.view_proj = vp
        vp_gl = glmath.to_gl(vp)
        calls = tris = 0

        if clear:  # only the viewport: a host may draw the rest of its framebuffer itself
            fbo.clear(*self.background, 1.0, depth=1.0, viewport=viewport)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.disable(moderngl.BLEND)
        ctx.depth_func = "<"
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        self._tex.use(0)

        # floor
        lo, hi = self.bounds
        half = max(hi[0] - lo[0], hi[2] - lo[2]) / 2 + 2.5 * self.body_radius
        fl = self._progs["floor"]
        fl["u_viewproj"].write(vp_gl)
        fl["u_floor"].value = ((lo[0] + hi[0]) / 2, half, (lo[2] + hi[2]) / 2, self.floor_y)
        fl["u_cell"].value = _nice_cell(self.body_hi[1] - self.body_lo[1])
        fl["u_floor_color"].value, fl["u_line_color"].value = FLOOR, FLOOR_LINE
        fl["u_background"].value = self.background
        ctx.disable(moderngl.CULL_FACE)
        self._floor_vao.render(moderngl.TRIANGLES)
        ctx.enable(moderngl.CULL_FACE)
        calls, tris = calls + 1, tris + 2

        # bodies
        levels, culled = self._visible(vp, cam.eye, h, cam.fovy)
        prog = self._progs["body"]
        prog["u_mats"].value = 0
        prog["u_slots"].value = self.slots
        prog["u_viewproj"].write(vp_gl)
        self._lights(prog, cam)
        prog["u_sel_joint"].value = self.selected_slot()
        prog["u_sel_body"].value = int(self.selected_body)
        prog["u_sel_color"].value = SELECT
        for (inst, vao), mesh, ids in zip(self._inst, self.meshes, levels, strict=True):
            if len(ids) == 0 or mesh.n_triangles == 0:
                continue
            inst.write(ids.tobytes())
            vao.render(moderngl.TRIANGLES, instances=len(ids))
            calls, tris = calls + 1, tris + mesh.n_triangles * len(ids)

        if self._skinned is not None:  # skinned meshes of every visible body (render/skinned.py)
            c, t = self._skinned.draw(np.concatenate(levels), self.slots, vp_gl, lambda p: self._lights(p, cam))
            calls, tris = calls + c, tris + t

        # shadows under every body's root pivot
        if J:
            centre = np.einsum("nij,j->ni", placed[:, 0, :3, :3], self._root_pivot) + placed[:, 0, :3, 3]
        else:
            centre = self.placement[:, :3, 3]
        self._shadow_buf.write(centre.astype(np.float32).tobytes())
        sh = self._progs["shadow"]
        sh["u_viewproj"].write(vp_gl)
        sh["u_radius"].value = self.shadow_radius
        sh["u_y"].value = self.floor_y + 1e-3 * self.body_radius
        sh["u_strength"].value = 0.45
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.depth_mask = False
        ctx.disable(moderngl.CULL_FACE)
        self._shadow_vao.render(moderngl.TRIANGLES, instances=self.n_bodies)
        calls, tris = calls + 1, tris + 2 * self.n_bodies
        ctx.depth_mask = True
        ctx.disable(moderngl.BLEND)

        if self.skeleton and J:
            calls += self._draw_overlay(placed, vp_gl, h)
        ctx.enable(moderngl.CULL_FACE)
        self.stats = FrameStats(calls, tris, tuple(len(ids) for ids in levels), culled)
        return self.stats

    def joint_pivots(self, placed: np.ndarray) -> np.ndarray:
        """World positions (n, J, 3) of every joint's pivot (its first DOF's centre) in ``placed``."""
        return np.einsum("njab,jb->nja", placed[..., :3, :3], self._pivots) + placed[..., :3, 3]

    def _draw_overlay(self, placed, vp_gl, height) -> int:
        ctx = self.ctx
        piv = self.joint_pivots(placed).astype(np.float32)
        n, J = piv.shape[:2]
        calls = 0
        ov = self._progs["overlay"]
        ov["u_viewproj"].write(vp_gl)
        # pivots shrink in a crowd so they do not bury the bodies
        ov["u_point_size"].value = max(2.0, height / 90 * min(1.0, 3.0 / math.sqrt(n)))
        ctx.disable(moderngl.DEPTH_TEST)
        if len(self._bone_child):
            seg = np.empty((n, len(self._bone_child), 2, 6), np.float32)
            seg[:, :, 0, :3] = piv[:, self._bone_parent]
            seg[:, :, 1, :3] = piv[:, self._bone_child]
            seg[..., 3:] = (0.1, 0.85, 0.95)
            self._ov_buf.write(seg.tobytes())
            ov["u_points"].value = False
            self._ov_vao.render(moderngl.LINES, vertices=seg.shape[0] * seg.shape[1] * 2)
            calls += 1
        pts = np.empty((n, J, 6), np.float32)
        pts[..., :3] = piv
        pts[..., 3:] = (1.0, 0.95, 0.2)
        s = self.selected_slot()
        if 0 <= s < J:
            if self.selected_body < 0:
                pts[:, s, 3:] = (1.0, 0.2, 0.1)
            elif self.selected_body < n:
                pts[self.selected_body, s, 3:] = (1.0, 0.2, 0.1)
        self._pt_buf.write(pts.tobytes())
        ctx.enable(moderngl.PROGRAM_POINT_SIZE)
        ov["u_points"].value = True
        self._pt_vao.render(moderngl.POINTS, vertices=n * J)
        ctx.enable(moderngl.DEPTH_TEST)
        return calls + 1


def _nice_cell(height: float) -> float:
    """Grid spacing near a quarter of a body's height, rounded to 1, 2 or 5 times a power of ten."""
    target = max(height, 1e-6) / 4
    p = 10 ** math.floor(math.log10(target))
    return float(min((p * k for k in (1, 2, 5, 10)), key=lambda c: abs(math.log(c / target))))
