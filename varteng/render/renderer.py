"""The renderer: draws the bodies of a scene from their joints' world matrices.

It knows nothing of actions: each frame takes ``world`` (..., n_joints, 4, 4) matrices (what
``Skeleton.forward`` or a player gives) and draws every body with a handful of draw calls, in
this order (:meth:`Renderer.draw`):

1. **floor**: the background and a world-space grid on a disc that fades into the background,
   drawn as a polygon under what the camera sees; while the camera and the view size stay the same
   the finished floor is kept in a layer of its own and copied in, with a depth buffer at the
   far plane (one memory copy instead of a shaded pass and a depth clear);
2. **shadows**: a soft blob under every body (instanced), blended over the floor;
3. **bodies**: one instanced draw per level of detail, nearest bodies first; all joint matrices
   of all bodies go up as one RGBA32F texture per frame (with ``labels=True``, the same draw
   writes each pixel's mask id and depth into a second render target);
4. **extra passes** added with :meth:`Renderer.add_pass` (skinned meshes, say), each a
   callable given the :class:`FrameInfo` of the frame;
5. the **skeleton overlay** (bones and pivots) when it is on.

Bodies are placed by ``placement`` (n_bodies, 4, 4) matrices (a crowd on a square grid by default);
bodies outside the view are skipped and bodies that cover few pixels use the cheap mesh set.
Camera matrices, culling, the order of bodies and the light uniforms are recomputed only when the
camera (:meth:`OrbitCamera.key`) or the view size changes. Draw into the renderer's own surface
or a host's moderngl context and framebuffer alike; a host passes its own view and projection
(``draw(..., camera=(view, projection))``) and may turn the floor and the shadows off.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import moderngl
import numpy as np

from ..errors import RenderError, VartengError
from ..scene.model import Light, Scene, Transform
from . import glcalls, glmath
from .camera import MatrixCamera, OrbitCamera
from .meshes import LODS, BodyMesh, build_body, world_points
from .programs import load_program
from .skinned import SkinnedMeshes, skinned_nodes, skinning_mode

TEX_WIDTH = 1024  # texels a row of the matrix texture (4 per matrix: a row never splits a matrix)
BACKGROUND = (0.80, 0.83, 0.87)
FLOOR = (0.66, 0.68, 0.70)
FLOOR_LINE = (0.52, 0.54, 0.57)
SELECT = (1.0, 0.55, 0.1)
# sides of the floor's polygon, drawn around the disc of radius 1 where the floor's fade reaches the
# background (the polygon's corners are background: invisible). Few sides: llvmpipe spends per edge
# crossing its tiles, and 8 sides cost ~1 ms less CPU a 640×480 frame than 48 (the dataset's frames,
# side by side, 2026-12-15); the pixels differ from 48's by at most 1 of 255 on a few rim pixels
FLOOR_SEGMENTS = 8
#: a frame whose bodies make at least this many triangles is handed to the rasteriser in pieces
#: (:attr:`Renderer.overlap`); below it one piece (for one body a flush after the floor measured
#: neutral: ×0.995 frames/s, IQR 0.98-1.03 in 40 pairs). The frame's draws, one level after the
#: other, are cut into pieces of about PIECE_TRIANGLES (2 to MAX_PIECES), nearer bodies first, a cut
#: inside a draw splitting it by instances: 4 pieces for 1,000 bodies at the cheap level gave ~4 %
#: more frames/s than 2 (20 alternating pairs, load 4-5; within the spread). At 100 bodies (58 at
#: the middle level, 74k triangles, then 42 at the cheap one, 9k) cutting between the two draws gave
#: the rasteriser nearly all the work at once and measured no better than no pieces at all (×0.99
#: of it); cut at half the triangles, inside the first draw, 1.01-1.11 × the former (3 interleaved
#: runs of 8 blocks of 5 frames, load 2.6-2.9, 2026-12-15), and into 4 pieces 0.98-0.99 of the time
#: of 2 (3 more runs, load 2.6-3.1)
SPLIT_TRIANGLES = 20_000
PIECE_TRIANGLES = 20_000
MAX_PIECES = 4


@dataclass
class FrameStats:
    """What the last frame cost: ``draw_calls``, ``triangles`` drawn, bodies at each ``lod`` level
    (full detail first), ``culled`` outside the view, and whether the floor came from its cached
    layer (``floor_cached``)."""

    draw_calls: int = 0
    triangles: int = 0
    lod: tuple[int, ...] = ()
    culled: int = 0
    floor_cached: bool = False


@dataclass
class FrameInfo:
    """What a pass added with :meth:`Renderer.add_pass` sees of the frame being drawn.

    ``fbo`` the framebuffer (bound, viewport set), ``viewport`` (x, y, w, h) pixels, ``view``,
    ``projection`` and ``view_proj`` (4, 4) column-vector matrices and ``view_proj_gl`` the latter
    as the bytes of a ``uniform mat4``, ``eye`` (3,) metres, ``world`` (n_bodies, n_joints, 4, 4)
    as given to draw, ``levels`` the body ids (int32) drawn at each level of detail. The joint
    matrices of body b, placed, are in :attr:`Renderer.matrices` at slots ``b * slots + joint``.
    """

    fbo: moderngl.Framebuffer
    viewport: tuple[int, int, int, int]
    view: np.ndarray
    projection: np.ndarray
    view_proj: np.ndarray
    view_proj_gl: bytes
    eye: np.ndarray
    world: np.ndarray
    levels: list[np.ndarray]


#: what :meth:`Renderer.add_pass` takes: called with the frame, returns (draw calls, triangles)
Pass = Callable[[FrameInfo], "tuple[int, int]"]
CameraLike = OrbitCamera | MatrixCamera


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


def as_camera(camera) -> CameraLike:
    """An :class:`OrbitCamera` or :class:`MatrixCamera` as given, or a ``(view, projection)`` pair
    turned into a :class:`MatrixCamera`; anything else is a VartengError naming the argument."""
    if isinstance(camera, (OrbitCamera, MatrixCamera)):
        return camera
    if isinstance(camera, (tuple, list)) and len(camera) == 2:
        return MatrixCamera(*camera)
    raise VartengError(f"camera: expected an OrbitCamera, a MatrixCamera or a (view, projection) pair, "
                       f"not {type(camera).__name__}")


class Renderer:
    """Draws a scene's bodies into any framebuffer of ``ctx``.

    ``ctx`` a moderngl context (3.3 core or later), ``scene`` the scene whose skeleton the world
    matrices belong to. ``lod`` enables the cheaper mesh sets for bodies whose bounding sphere is
    under ``lod_pixels`` (full → middle, middle → low detail) pixels across. Attributes a program
    may set between frames: ``camera`` (an :class:`OrbitCamera`; by default the scene file's camera
    or one framing the bodies), ``skeleton`` (overlay on/off), ``floor`` and ``shadows`` (on/off),
    ``selected`` (a joint index or name to highlight, or None) and ``selected_body`` (-1: all).

    Public GPU resources, for passes of other modules (:meth:`add_pass`): ``meshes`` (a
    :class:`BodyMesh` per level of detail), ``mesh_buffers`` ((vertex buffer, index buffer) per
    level: per vertex 3f position, 3f normal, 3f colour, 1i matrix slot; uint32 indices),
    ``matrices`` (the RGBA32F texture of every body's placed joint matrices, 4 texels a matrix,
    1024 texels a row) and ``slots`` (matrices per body: joints + the fixed root frame).

    ``skinning``: ``"linear"`` (linear blend skinning, the default) or ``"dual_quaternion"``
    (dual-quaternion skinning: a twisted joint keeps its volume; :mod:`.skinned`).

    ``labels=True`` (datasets) draws into a framebuffer with two colour attachments: the image, and
    a two-channel unsigned 16-bit integer target (RG16UI: ``renderbuffer(size, 2, dtype="u2")``)
    that the same draw of the bodies fills with, per pixel, the mask id
    (``body * slots + slot + 1``, slot ``n_joints`` the body's fixed root frame) and the camera
    depth (clip w) in whole units of :attr:`depth_unit` metres (rounded half to even, at most
    65535: a 16-bit depth image's values, read back as they are), 0 and 0 where no body is (the
    floor, the shadows and extra passes leave it alone). One rasterisation gives the pixels and
    their labels: a separate label pass costs a second draw, clear and flush of the frame.
    """

    def __init__(self, ctx: moderngl.Context, scene: Scene, *, lod: bool = True,
                 lod_pixels: tuple[float, float] = (200.0, 70.0), skeleton: bool = False,
                 floor: bool = True, shadows: bool = True, labels: bool = False, skinning: str = "linear"):
        #: ``"linear"`` (blend) or ``"dual_quaternion"`` skinning of the skinned meshes (skinned.py)
        self.skinning = skinning_mode(skinning)  # checked before any GL object is made
        self.ctx = ctx
        ctx.__enter__()  # create every GL object in this context, whichever was current
        self.scene = scene
        sk = scene.skeleton
        self.sk = sk
        self.n_joints = sk.n_joints
        self.slots = sk.n_joints + 1
        self.lod_pixels = tuple(float(p) for p in lod_pixels)
        self.skeleton = bool(skeleton)
        self.floor = bool(floor)
        self.shadows = bool(shadows)
        #: draw the bodies' label target too (see the class doc); fixed for the renderer's life
        self.labels = bool(labels)
        #: metres per unit of the label target's depth (``labels=True``)
        self.depth_unit = 1e-3
        #: keep the finished floor in a layer of its own while the camera stays still (off: draw it
        #: every frame)
        self.cache_floor = True
        #: hand the frame to the rasteriser in pieces (``glFlush`` after the floor and between 2-4
        #: pieces of about equal triangles, a draw split by instances where a cut falls inside it):
        #: llvmpipe's rasteriser threads then shade
        #: the floor and the nearer bodies while this thread runs the vertex shader of the rest
        #: (llvmpipe runs vertex shading, triangle setup and binning on the calling thread and
        #: rasterises only what was flushed). The image is the same; off: one piece.
        self.overlap = True
        self._selected = -1
        self.selected_body = -1
        self.background = BACKGROUND
        self.stats = FrameStats()
        self.passes: list[Pass] = []
        self._objs: list = []
        self._camera: OrbitCamera | None = None
        self._auto_camera = True
        self._scene_camera = scene.cameras[0] if scene.cameras else None
        self.refresh_lights()

        self.meshes: list[BodyMesh] = [build_body(sk, d) for d in (LODS if lod else LODS[:1])]
        if lod and self.meshes[-1].n_triangles >= self.meshes[0].n_triangles:
            self.meshes = self.meshes[:1]  # nothing to gain (e.g. an OBJ-only scene)
        self._mesh_tris = [m.n_triangles for m in self.meshes]
        self._progs = {name: self._keep(load_program(ctx, name)) for name in ("floor", "shadow", "overlay")}
        # the body program's variants, compiled when first drawn: keyed by (rigid, selection), the
        # vertex work a frame does not need left out at compile time (llvmpipe runs both sides of a
        # branch); their vertex arrays over the instance buffers of _allocate, and per variant the
        # view and lights last written into it
        self._body_progs: dict[tuple[bool, bool], moderngl.Program] = {}
        self._body_vaos: dict[tuple[bool, bool], list] = {}
        self._body_seen: dict[tuple[bool, bool], tuple] = {}
        self._body_suns = self._suns()
        self.mesh_buffers: list[tuple[moderngl.Buffer, moderngl.Buffer]] = []
        for m in self.meshes:
            vbo = self._keep(ctx.buffer(m.interleaved().tobytes() or b"\0" * 40))
            ibo = self._keep(ctx.buffer(m.indices.astype(np.uint32).tobytes() or b"\0" * 12))
            self.mesh_buffers.append((vbo, ibo))
        # per level, up to MAX_PIECES indirect draw commands (count, instances, first index, base
        # vertex, base instance): runs of a level's instances, for a split draw (see overlap)
        self._split_cmds = [self._keep(ctx.buffer(reserve=20 * MAX_PIECES)) for _ in self.meshes]
        self._split_seen: list[tuple[int, ...]] = [()] * len(self.meshes)
        self._can_split = ctx.version_code >= 420  # indirect draws with a base instance: GL 4.2
        quad = np.array([-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1], dtype=np.float32)
        self._quad = self._keep(ctx.buffer(quad.tobytes()))
        th = 2 * np.pi * np.arange(FLOOR_SEGMENTS + 1) / FLOOR_SEGMENTS
        rim = 1.0 / math.cos(math.pi / FLOOR_SEGMENTS)  # the polygon holds the unit disc
        disc = np.concatenate([[[0.0, 0.0]], rim * np.stack([np.cos(th), -np.sin(th)], 1)]).astype(np.float32)
        self._disc = self._keep(ctx.buffer(disc.tobytes()))
        self._floor_vao = self._keep(ctx.vertex_array(self._progs["floor"], [(self._disc, "2f", "in_corner")]))
        self.floor_triangles = FLOOR_SEGMENTS

        # the rest pose (placement identity) gives the body's extent, used for framing, culling, LOD
        rest = sk.forward(sk.rest_pose()) if sk.n_joints else np.zeros((0, 4, 4))
        pts = world_points(self.meshes[0], np.concatenate([rest, np.eye(4)[None]]))
        self._skinned = (SkinnedMeshes(ctx, scene, self._keep, skinning) if skinned_nodes(scene)
                         else None)  # skinned.py
        if self._skinned is not None:
            pts = np.concatenate([pts, self._skinned.rest_points()])
            self.add_pass(lambda f: self._skinned.draw(f, self.slots, self.set_light_uniforms))
        if len(pts) == 0:
            pts = np.zeros((1, 3))
        self.body_lo, self.body_hi = pts.min(0), pts.max(0)
        self.body_centre = (self.body_lo + self.body_hi) / 2
        self.body_radius = max(float(np.linalg.norm(pts - self.body_centre, axis=1).max()), 1e-3)
        # the centre in the root joint's frame: culling follows a body its root moves (root motion)
        # joint matrices stay rigid (DOFs rotate about pivots) when the rest pose's are: the body
        # shader then skips normalising normals unless a placement scales or shears
        self._rigid_skeleton = bool(np.allclose(np.einsum("jab,jac->jbc", rest[:, :3, :3], rest[:, :3, :3]),
                                                np.eye(3), atol=1e-6)) if sk.n_joints else True
        self._centre_in_root = (np.linalg.solve(rest[0], np.append(self.body_centre, 1.0))[:3]
                                if sk.n_joints else self.body_centre.copy())
        self.floor_y = float(self.body_lo[1])
        ext = self.body_hi - self.body_lo
        self.shadow_radius = max(float(max(ext[0], ext[2])) * 0.55, 0.25 * float(ext[1]), 1e-3)
        self._cell = _nice_cell(float(ext[1]))
        self._root_pivot = np.zeros(3)
        if sk.n_joints and sk.joint_dofs[0, 0] >= 0:
            self._root_pivot = sk.centre[sk.joint_dofs[0, 0]].copy()
        # (2, 4): the body's centre and its shadow's spot (the root pivot) in the root joint's frame
        self._root_probe = np.array([[*self._centre_in_root, 1.0], [*self._root_pivot, 1.0]], dtype=np.float32)
        d0 = sk.joint_dofs[:, 0] if sk.n_joints else np.zeros(0, int)
        self._pivots = np.where((d0 >= 0)[:, None], sk.centre[np.maximum(d0, 0)] if sk.n_dofs else 0.0, 0.0)
        self._bone_child = np.flatnonzero(sk.parent >= 0)
        self._bone_parent = sk.parent[self._bone_child]
        self.n_bodies = 0
        self.view_proj = np.eye(4)  # the last frame's projection @ view (4, 4)
        self.levels: list[np.ndarray] = []  # the last frame's body ids at each level of detail
        self._view_key: tuple | None = None
        self._vis_key: tuple | None = None
        self._vis: tuple[list[np.ndarray], int] = ([], 0)
        self._light_key: object = None
        self._floor_layer: moderngl.Framebuffer | None = None
        self._floor_layer_rb: moderngl.Renderbuffer | None = None
        self._floor_layer_depth: moderngl.Renderbuffer | None = None
        self._floor_key: tuple | None = None
        self._floor_seen: tuple | None = None
        self._floor_centre: np.ndarray | None = None
        self._floor_u: tuple | None = None  # (root centres' bytes, the floor's uniform) last computed
        # the last two targets (a host drawing into two framebuffers in turn, as the editor and
        # Offscreen.stream do): [framebuffer, viewport, whether the layer fits it, a copy checked]
        self._cache_targets: list[list] = []
        self._centres_key = b""
        self.set_placement(grid_placement(1))
        self._body_variant((self._rigid, False))  # the usual variant now: the first frame compiles nothing

    # -- resources ------------------------------------------------------------------------------
    def _keep(self, obj):
        self._objs.append(obj)
        return obj

    def _drop(self, *objs):
        for o in objs:
            if o is not None:
                o.release()
                self._objs.remove(o)

    @property
    def matrices(self) -> moderngl.Texture:
        """The RGBA32F texture of the placed joint matrices of the last frame (see the class doc)."""
        return self._tex

    def set_placement(self, placement: np.ndarray) -> None:
        """Place ``len(placement)`` bodies by (n, 4, 4) matrices (rigid or uniformly scaled);
        (re)allocates the per-body buffers when the number of bodies changes."""
        P = np.asarray(placement, dtype=np.float64).reshape(-1, 4, 4)
        n = len(P)
        if n < 1:
            raise VartengError("need at least one body to draw")
        if not np.isfinite(P).all():
            raise VartengError("body placement contains NaN or infinity")
        R = P[:, :3, :3]
        # bodies that only moved (root motion: a new placement every frame) keep the rotation part's
        # findings; the translations are what changes
        same_turn = n == self.n_bodies and np.array_equal(R, self.placement[:, :3, :3])
        self.placement = P
        if not same_turn:
            # translations only (a grid): placed matrices are the world ones with a translation added
            self._place_translate = bool(np.allclose(R, np.eye(3)))
            self._radii = self.body_radius * np.cbrt(np.abs(np.linalg.det(R)))
            self._rigid = self._rigid_skeleton and bool(np.allclose(np.einsum("nab,nac->nbc", R, R), np.eye(3),
                                                                    atol=1e-6))
        self._place_identity = n == 1 and self._place_translate and bool(np.abs(P[0, :3, 3]).max() <= 1e-8)
        centres = np.einsum("nij,j->ni", R, self.body_centre) + P[:, :3, 3]
        # the translations added to a grid's world matrices each frame, in the staging's float32
        self._offsets = np.ascontiguousarray(P[:, None, :3, 3], dtype=np.float32)
        if n != self.n_bodies:
            self._allocate(n)
        glmath.columns_into(self._staging[:, self.n_joints], P)  # the fixed root frames: written once
        self._vis_key = None
        lo = centres - self._radii[:, None]
        hi = centres + self._radii[:, None]
        self.bounds = (np.minimum(lo.min(0), [np.inf, self.floor_y, np.inf]), hi.max(0))
        blo = np.einsum("nij,j->ni", P[:, :3, :3], self.body_lo) + P[:, :3, 3]
        bhi = np.einsum("nij,j->ni", P[:, :3, :3], self.body_hi) + P[:, :3, 3]
        self.tight_bounds = (np.minimum(blo, bhi).min(0), np.maximum(blo, bhi).max(0))
        self._radius = float(np.linalg.norm(self.bounds[1] - self.bounds[0])) / 2
        self._floor_half = max(self.bounds[1][0] - self.bounds[0][0],
                               self.bounds[1][2] - self.bounds[0][2]) / 2 + 2.5 * self.body_radius
        self._floor_centre = None
        self._floor_u = None
        self._view_key = None
        if self._auto_camera:
            self._camera = None

    def _allocate(self, n: int) -> None:
        ctx = self.ctx
        old = [getattr(self, a, None) for a in ("_tex", "_shadow_buf", "_shadow_vao", "_ov_buf", "_ov_vao",
                                                  "_pt_buf", "_pt_vao")]
        old += getattr(self, "_inst", [])
        self._drop(*old)
        self._drop_body_vaos()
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
        if len(getattr(self, "placement", ())) == n:
            glmath.columns_into(self._staging[:, self.n_joints], self.placement)
        self._probed = np.zeros((n, 2, 4), dtype=np.float32)  # each body's centre and shadow spot (x, y, z, 1)
        self._shadow_centres = np.zeros((n, 3), dtype=np.float32)
        self._root_centres = np.zeros((n, 3))
        self._inst = [self._keep(ctx.buffer(reserve=4 * n)) for _ in self.mesh_buffers]  # body ids a level
        self._inst_ids: list[bytes | None] = [None] * len(self._inst)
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
        self._floor_layer = self._floor_layer_rb = self._floor_layer_depth = None
        self._cache_targets = []

    def pick(self, x: float, y: float, size: tuple[int, int]) -> int | None:
        """The joint of body 0 under pixel (``x``, ``y``) (from the top-left corner) of the last
        frame drawn at ``size`` (width, height), by an ID pass with the same matrices and camera;
        None for the background or the body's fixed parts."""
        from .picking import Picker

        picker = self.__dict__.get("_picker")
        if picker is None:
            picker = self.__dict__["_picker"] = Picker(self)
        return picker.pick(x, y, size)

    def add_pass(self, fn: Pass) -> None:
        """Draw ``fn(frame: FrameInfo) -> (draw_calls, triangles)`` every frame after the bodies and
        their shadows, before the skeleton overlay (depth test on, back faces culled, the matrix
        texture bound to unit 0). Passes run in the order added."""
        self.passes.append(fn)

    def remove_pass(self, fn: Pass) -> None:
        """Stop drawing a pass added with :meth:`add_pass`."""
        self.passes.remove(fn)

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
        """A camera that sees every body at rest: the scene file's first camera, moved back along its
        line of sight until the bodies fit when they do not, else one framing all bodies."""
        if self._scene_camera is not None:
            c = self._scene_camera
            cam = OrbitCamera.from_look(c.position, c.target)
            cam.distance = max(cam.distance, cam.fit_distance(*self.tight_bounds, aspect=aspect))
            return cam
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

    # -- per-frame state, recomputed only when the camera or the view changes --------------------
    def _view_state(self, cam: CameraLike, w: int, h: int) -> None:
        key = (cam.key(), w, h, self.lod_pixels)
        if key == self._view_key:
            return
        aspect = w / max(h, 1)
        view = cam.view()
        proj = cam.projection(aspect, self._radius)
        vp = proj @ view
        self._view, self._proj, self.view_proj = view, proj, vp
        self._vp_gl = glmath.to_gl(vp)
        self._eye = np.linalg.inv(view)[:3, 3] if isinstance(cam, MatrixCamera) else cam.eye
        self._azimuth = float(cam.azimuth)
        rows = np.array([vp[3] + vp[k // 2] * (1 - 2 * (k % 2)) for k in range(6)])  # Gribb–Hartmann planes
        rows /= np.linalg.norm(rows[:, :3], axis=1, keepdims=True)
        self._planes = rows
        self._focal_px = abs(proj[1, 1]) * h / 2  # pixels per unit of size over clip w
        self._view_key = key
        for prog in ("floor", "shadow", "overlay"):
            self._progs[prog]["u_viewproj"].write(self._vp_gl)

    def _visible(self, centres: np.ndarray) -> tuple[list[np.ndarray], int]:
        """Body ids (int32) per level of detail, nearest first, and the number culled (bounding
        spheres against the frustum; the level from the sphere's projected size in pixels)."""
        key = (self._view_key, self._centres_key)
        if key == self._vis_key:  # bodies animated in place under a still camera: the same answer
            return self._vis
        self._vis = self._visible_now(centres)
        self._vis_key = key
        return self._vis

    def _visible_now(self, centres: np.ndarray) -> tuple[list[np.ndarray], int]:
        dist = centres @ self._planes[:, :3].T + self._planes[:, 3]
        # poses move limbs beyond the rest extent: cull with a margin
        visible = (dist > -1.5 * self._radii[:, None]).all(axis=1)
        vp = self.view_proj
        depth = centres @ vp[3, :3] + vp[3, 3]  # clip w: the distance along the view (perspective)
        ids = np.flatnonzero(visible)
        culled = len(centres) - len(ids)
        if len(ids) > 1:
            ids = ids[np.argsort(depth[ids], kind="stable")]  # front to back: nearer bodies hide farther
        ids = ids.astype(np.int32)
        if len(self.meshes) == 1:
            return [ids], culled
        px = 2 * self._radii[ids] * self._focal_px / np.maximum(depth[ids], 1e-6)
        level = np.searchsorted(-np.asarray(self.lod_pixels[: len(self.meshes) - 1]), -px, side="right")
        return [ids[level == k] for k in range(len(self.meshes))], culled

    def refresh_lights(self) -> None:
        """Read the scene graph's lights again (after an edit); drawing uses what this found."""
        self._scene_lights = scene_lights(self.scene)[:4]
        self._light_key = None
        if hasattr(self, "_body_progs") and self._suns() != self._body_suns:
            # another kind of lights: other variants of the body program (compiled when drawn)
            self._drop_body_vaos()
            self._drop(*self._body_progs.values())
            self._body_progs = {}
            self._body_suns = self._suns()

    def lights_changed(self) -> None:
        """The lights :meth:`refresh_lights` found changed their values (direction, colour,
        intensity), not the scene graph: write their uniforms again at the next frame (cheaper
        than walking the graph again)."""
        self._light_key = None

    def _suns(self) -> int | None:
        """The number of lights when all are directional (the default ones are two), else None."""
        lights = self._scene_lights
        if not lights:
            return 2
        return len(lights) if all(L.light_type == "directionallight" for L, _ in lights) else None

    def _body_variant(self, key: tuple[bool, bool]) -> tuple[moderngl.Program, list]:
        """The body program for ``key`` = (rigid, a joint selected) and its vertex array a level of
        detail, compiled and made on first use."""
        vaos = self._body_vaos.get(key)
        if vaos is not None:
            return self._body_progs[key], vaos
        prog = self._body_progs.get(key)
        if prog is None:
            defines: dict[str, object] = {"N_SUNS": self._body_suns} if self._body_suns else {}
            if key[0]:
                defines["RIGID"] = 1
            if key[1]:
                defines["SELECT"] = 1
            if self.labels:
                defines["LABELS"] = 1
            prog = self._body_progs[key] = self._keep(load_program(self.ctx, "body", defines=defines))
            prog["u_mats"].value = 0
        vaos = []
        for (vbo, ibo), inst in zip(self.mesh_buffers, self._inst, strict=True):
            content = [(vbo, "3f 3f 3f 1i", "in_pos", "in_norm", "in_color", "in_joint"), (inst, "1i/i", "in_body")]
            vaos.append(self._keep(self.ctx.vertex_array(prog, content, index_buffer=ibo, index_element_size=4)))
        self._body_vaos[key] = vaos
        self._body_seen.pop(key, None)
        return prog, vaos

    def _drop_body_vaos(self) -> None:
        for vaos in getattr(self, "_body_vaos", {}).values():
            self._drop(*vaos)
        self._body_vaos = {}
        self._body_seen = {}

    def _light_values(self, azimuth: float) -> tuple:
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
            rot = glmath.rotation_y(math.radians(azimuth))[:3, :3]
            key = rot @ np.array([-0.45, 0.8, 0.75])
            fill = rot @ np.array([0.8, 0.25, 0.45])
            pos[0] = (*(key / np.linalg.norm(key)), 0.0)
            pos[1] = (*(fill / np.linalg.norm(fill)), 0.0)
            col[0], col[1] = (0.78, 0.76, 0.72), (0.30, 0.33, 0.38)
            n = 2
            sky, ground = np.array([0.30, 0.32, 0.36]), np.array([0.14, 0.13, 0.12])
        return pos.tobytes(), col.tobytes(), n, tuple(map(float, sky)), tuple(map(float, ground))

    def set_light_uniforms(self, prog: moderngl.Program, azimuth: float | None = None) -> None:
        """Write the lights of the last frame (or of a camera at ``azimuth`` degrees) into ``prog``'s
        uniforms ``u_light_pos[4]`` (vec4), ``u_light_col[4]`` (vec3), ``u_n_lights``, ``u_sky`` and
        ``u_ground``: what ``shaders/body.vert.glsl`` lights with, for a pass of another module."""
        az = getattr(self, "_azimuth", 0.0) if azimuth is None else float(azimuth)
        pos, col, n, sky, ground = self._light_values(az)
        for name, data, each in (("u_light_pos", pos, 16), ("u_light_col", col, 12)):
            u = prog.get(name, None)
            if u is not None:  # a program using fewer lights has a shorter array
                u.write(data[: u.array_length * each])
        u = prog.get("u_n_lights", None)
        if u is not None:
            u.value = n
        prog["u_sky"].value = sky
        prog["u_ground"].value = ground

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

    # -- drawing --------------------------------------------------------------------------------
    def _upload(self, world: np.ndarray) -> None:
        """Placed joint matrices into the texture, and each body's root centre and shadow centre."""
        J, st = self.n_joints, self._staging
        P = self.placement
        if self._place_identity:
            glmath.columns_into(st[:, :J], world)
        elif self._place_translate:
            glmath.columns_into(st[:, :J], world)
            st[:, :J, 3, :3] += self._offsets  # column 3 is the translation
        else:
            glmath.columns_into(st[:, :J], np.matmul(P[:, None], world, out=self._placed))
        self._tex.write(self._staging_flat)  # (slot J, the fixed root frame, is written by set_placement)
        if J:
            # GL layout: st[:, 0, c] is column c of the placed root matrix M, so [p, 1] @ st[:, 0] is
            # M @ [p, 1]: both points of every body in one call. einsum, not matmul: matmul hands
            # these tiny products to OpenBLAS's gemm, which cost the one-body frame ~0.3 ms of wall
            # time on llvmpipe (10 %; interleaved per-frame timings, 2026-12-15) for ~3 µs of its own
            np.einsum("pk,nkc->npc", self._root_probe, st[:, 0], out=self._probed)
            self._root_centres[:] = self._probed[:, 0, :3]
            # to 0.1 mm: float noise in a still root's matrix must not count as a moved shadow
            np.round(self._probed[:, 1, :3], 4, out=self._shadow_centres)
        else:
            self._root_centres[:] = np.einsum("nij,j->ni", P[:, :3, :3], self.body_centre) + P[:, :3, 3]
            self._shadow_centres[:] = P[:, :3, 3]

    def placed(self, world: np.ndarray) -> np.ndarray:
        """The world matrices (n, J, 4, 4) moved by the bodies' placement, as drawn."""
        w = np.asarray(world, dtype=np.float64).reshape(-1, self.n_joints, 4, 4)
        return w if self._place_identity else np.matmul(self.placement[:, None], w)

    def draw(self, world: np.ndarray, framebuffer: moderngl.Framebuffer | None = None,
             viewport: tuple[int, int, int, int] | None = None, clear: bool = True, *,
             camera: CameraLike | tuple | None = None, floor: bool | None = None,
             shadows: bool | None = None) -> FrameStats:
        """Draw one frame of every body.

        ``world`` (n_joints, 4, 4) for one body or (n_bodies, n_joints, 4, 4), column-vector world
        matrices from forward kinematics (metres). ``framebuffer`` defaults to the context's
        current one; ``viewport`` (x, y, w, h) pixels to the framebuffer's size. A different
        number of bodies than before lays them out again on a grid one metre apart.

        ``camera`` for this frame only: an :class:`OrbitCamera`, a :class:`MatrixCamera` or a host's
        ``(view, projection)`` pair of (4, 4) column-vector matrices (or 16 column-major numbers
        each), instead of :attr:`camera`. ``floor`` and ``shadows`` override the attributes of the
        same names for this frame (a host drawing its own ground passes ``floor=False``).
        """
        world = self._check_world(world)
        ctx = self.ctx
        # GL calls go to whatever context is current on this thread: make ours current first, so
        # a program with several contexts (or a GC'd surface that left another current) cannot
        # draw into the wrong one. moderngl's context entry does it; it stays current after.
        ctx.__enter__()
        fbo = framebuffer if framebuffer is not None else ctx.fbo
        if self.labels:
            self._clear_labels(fbo)
        fbo.use()
        w, h = (viewport[2], viewport[3]) if viewport else fbo.size
        vp_rect = tuple(viewport) if viewport else (0, 0, w, h)
        fbo.viewport = vp_rect
        if camera is not None:
            cam = as_camera(camera)
        else:
            if self._camera is None:
                self._camera = self.default_camera(w / max(h, 1))
            cam = self._camera
        self._view_state(cam, w, h)
        self._upload(world)
        self._centres_key = self._root_centres.tobytes()  # what the culling and the floor's centre follow
        levels, culled = self._visible(self._root_centres)
        self.levels = levels

        ctx.disable(moderngl.BLEND)
        ctx.depth_func = "<"
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        calls = tris = 0
        cached = False
        draw_floor = self.floor if floor is None else bool(floor)
        draw_shadows = self.shadows if shadows is None else bool(shadows)
        if draw_floor:
            cached = self._floor(fbo, vp_rect, clear, draw_shadows)
            if not cached:
                calls, tris = 1, self.floor_triangles
        elif clear:  # only the viewport: a host may draw the rest of its framebuffer itself
            fbo.clear(*self.background, 1.0, depth=1.0, viewport=viewport)
        self._tex.use(0)
        if draw_shadows and not cached:
            calls, tris = calls + 1, tris + self._draw_shadows(draw_floor or clear)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        if self.labels:
            self._mask(fbo, True)
        c, t = self._draw_bodies(levels)
        calls, tris = calls + c, tris + t
        if self.labels:
            self._mask(fbo, False)
        if self.passes:
            info = FrameInfo(fbo, vp_rect, self._view, self._proj, self.view_proj, self._vp_gl,
                             self._eye, world, levels)
            for fn in self.passes:
                self._tex.use(0)
                ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
                c, t = fn(info)
                calls, tris = calls + int(c), tris + int(t)
        if self.skeleton and self.n_joints:
            calls += self._draw_overlay(self.placed(world), h)
        ctx.enable(moderngl.CULL_FACE)
        self.stats = FrameStats(calls, tris, tuple(len(ids) for ids in levels), culled, cached)
        return self.stats

    @staticmethod
    def _mask(fbo, labels: bool) -> None:
        """Let draws write the label target (``labels``) or the image only."""
        on, off = (True,) * 4, (False,) * 4
        fbo.color_mask = (on, on if labels else off)
        fbo.use()  # moderngl applies the colour mask when the framebuffer is bound

    def _clear_labels(self, fbo) -> None:
        """Clear the label target to 0 (no body); the image is cleared by the floor pass."""
        if len(fbo.color_attachments or ()) != 2:
            raise RenderError("a labels renderer draws into a framebuffer with two colour attachments "
                              "(the image and an RG16UI label target)")
        on, off = (True,) * 4, (False,) * 4
        fbo.color_mask = (off, on)
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        self._mask(fbo, False)

    def _check_world(self, world) -> np.ndarray:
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
        return world

    # -- passes -----------------------------------------------------------------------------------
    def _floor_uniforms(self) -> tuple:
        """The floor's centre follows the bodies (root motion included) a cell at a time, so that a
        body walking away keeps a floor under it and a body walking in place keeps the floor still."""
        if self._floor_u is not None and self._floor_u[0] == self._centres_key:
            return self._floor_u[1]
        lo, hi = self._root_centres.min(0), self._root_centres.max(0)
        centre = np.array([(lo[0] + hi[0]) / 2, (lo[2] + hi[2]) / 2])
        if self._floor_centre is None or np.abs(centre - self._floor_centre).max() > self._cell:
            self._floor_centre = centre
        c = self._floor_centre
        u = (float(c[0]), float(self._floor_half), float(c[1]), self.floor_y)
        self._floor_u = (self._centres_key, u)
        return u

    def _floor(self, fbo, vp_rect, clear: bool, shadows: bool) -> bool:
        """Clear and draw the floor; True when it came from the cached layer, shadows included (the
        same camera, view, floor and shadow spots as the frame before: drawn once into the layer,
        then copied). A body animated in place keeps its shadow spot: a V-ART root joint turns
        about its own pivot, so only root motion moves it."""
        u = self._floor_uniforms()
        spots = self._shadow_centres.tobytes() if shadows else b""
        key = (self._view_key, u, tuple(self.background), clear, spots)
        w, h = vp_rect[2], vp_rect[3]
        cacheable = clear and self.cache_floor and self._cacheable(fbo, vp_rect)
        if not cacheable:
            self._floor_seen = None
            self._draw_floor(fbo, vp_rect, u, clear)
            return False
        if key != self._floor_key:
            if key != self._floor_seen:  # a new view: draw it directly, cache it if it stays
                self._floor_seen = key
                self._draw_floor(fbo, vp_rect, u, clear)
                return False
            layer = self._layer((w, h))
            layer.use()
            layer.viewport = (0, 0, w, h)
            self._draw_floor(layer, (0, 0, w, h), u, True)
            if shadows:
                self._draw_shadows(True)
            self._floor_key = key
            fbo.use()
            fbo.viewport = vp_rect
        # colour and depth (the layer's is all at the far plane) in one blit: llvmpipe copies both
        # on this thread, cheaper than its clear of the depth tiles on the rasteriser threads
        # (1 body: ~2 % of the frame, interleaved per-frame timings, 2026-12-15)
        target = self._cache_targets[-1]  # this framebuffer's (_cacheable)
        if not target[3]:
            _ = self.ctx.error  # forget an earlier error: the next one is the copy's
        self.ctx.copy_framebuffer(fbo, self._floor_layer)
        if not target[3]:  # the first copy into this target
            target[3] = True
            if self.ctx.error != "GL_NO_ERROR":  # a depth buffer the blit cannot copy into: no layer
                target[2] = False
                self._floor_seen = None
                self._draw_floor(fbo, vp_rect, u, clear)
                return False
        return True

    def _cacheable(self, fbo, vp_rect) -> bool:
        """Whether the floor layer can be copied into ``fbo`` at ``vp_rect``: all of a single-sampled
        RGBA8 framebuffer with no depth buffer or a single-sampled one of moderngl's (24-bit) depth
        format, the layer's (asked once per framebuffer and viewport; the first copy checks that
        the driver took the depth buffer)."""
        for i, t in enumerate(self._cache_targets):
            if t[0] is fbo and t[1] == vp_rect:
                if i != len(self._cache_targets) - 1:
                    self._cache_targets.append(self._cache_targets.pop(i))  # the latest last
                return t[2]
        atts = fbo.color_attachments or ()
        depth = fbo.depth_attachment
        ok = (vp_rect[:2] == (0, 0) and tuple(fbo.size) == tuple(vp_rect[2:]) and not fbo.samples
              and len(atts) == 1 and getattr(atts[0], "components", 0) == 4 and getattr(atts[0], "dtype", "") == "f1"
              and (depth is None or (getattr(depth, "depth", False) and not getattr(depth, "samples", 1)
                                     and tuple(depth.size) == tuple(fbo.size))))
        self._cache_targets = [*self._cache_targets[-1:], [fbo, vp_rect, ok, False]]
        return ok

    def _layer(self, size) -> moderngl.Framebuffer:
        if self._floor_layer is None or tuple(self._floor_layer.size) != tuple(size):
            self._drop(self._floor_layer, self._floor_layer_rb, self._floor_layer_depth)
            self._floor_layer_rb = self._keep(self.ctx.renderbuffer(size, 4))
            # kept at the far plane: the floor and the shadows do not write depth
            self._floor_layer_depth = self._keep(self.ctx.depth_renderbuffer(size))
            self._floor_layer = self._keep(self.ctx.framebuffer([self._floor_layer_rb], self._floor_layer_depth))
        return self._floor_layer

    def _draw_floor(self, fbo, vp_rect, u, clear: bool) -> None:
        ctx = self.ctx
        if clear:  # only the viewport: a host may draw the rest of its framebuffer itself
            full = vp_rect[:2] == (0, 0) and tuple(fbo.size) == tuple(vp_rect[2:])
            fbo.clear(*self.background, 1.0, depth=1.0, viewport=None if full else vp_rect)
            ctx.disable(moderngl.DEPTH_TEST)  # nothing drawn yet: nothing to test against
        else:
            ctx.enable(moderngl.DEPTH_TEST)
        fl = self._progs["floor"]
        fl["u_floor"].value = u
        fl["u_cell"].value = self._cell
        fl["u_floor_color"].value, fl["u_line_color"].value = FLOOR, FLOOR_LINE
        fl["u_background"].value = self.background
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_mask = not clear  # the floor hides nothing drawn after it
        self._floor_vao.render(moderngl.TRIANGLE_FAN)
        ctx.depth_mask = True

    def _draw_shadows(self, over_floor: bool) -> int:
        """Soft shadows under every body's root pivot, blended over the floor before the bodies
        are drawn (bodies then cover them: no depth test needed). Returns the triangles drawn."""
        ctx = self.ctx
        self._shadow_buf.write(self._shadow_centres)
        sh = self._progs["shadow"]
        sh["u_radius"].value = self.shadow_radius
        sh["u_y"].value = self.floor_y + 1e-3 * self.body_radius
        sh["u_strength"].value = 0.45
        ctx.enable(moderngl.BLEND)
        # the colour darkens, the frame's alpha stays 1: an image shown by a host (the editor's ImGui
        # view) looks the same blended or copied
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ZERO, moderngl.ONE
        ctx.depth_mask = False
        ctx.disable(moderngl.CULL_FACE)
        if over_floor:
            ctx.disable(moderngl.DEPTH_TEST)
        else:
            ctx.enable(moderngl.DEPTH_TEST)
        self._shadow_vao.render(moderngl.TRIANGLES, instances=self.n_bodies)
        ctx.depth_mask = True
        ctx.disable(moderngl.BLEND)
        return 2 * self.n_bodies

    def _draw_bodies(self, levels) -> tuple[int, int]:
        key = (self._rigid, self._selected >= 0)
        if not any(len(ids) and t for t, ids in zip(self._mesh_tris, levels, strict=True)):
            return 0, 0
        prog, vaos = self._body_variant(key)
        if self._light_key is None:  # lights_changed() or refresh_lights(): every variant again
            self._body_seen = {}
            self._light_key = True
        lkey = (self._azimuth, id(self._scene_lights)) if not self._scene_lights else id(self._scene_lights)
        seen = self._body_seen.get(key)
        if seen is None or seen[0] != self._view_key:
            prog["u_viewproj"].write(self._vp_gl)
            prog["u_slots"].value = self.slots
        if seen is None or seen[1] != lkey:
            self.set_light_uniforms(prog, self._azimuth)
        self._body_seen[key] = (self._view_key, lkey)
        if key[1]:
            prog["u_sel_joint"].value = self._selected
            prog["u_sel_body"].value = int(self.selected_body)
            prog["u_sel_color"].value = SELECT
        if self.labels:
            prog["u_depth_unit"].value = float(self.depth_unit)
        draws = [k for k, (n_tris, ids) in enumerate(zip(self._mesh_tris, levels, strict=True))
                 if len(ids) and n_tris]
        total = sum(self._mesh_tris[k] * len(levels[k]) for k in draws)
        overlap = self.overlap and total >= SPLIT_TRIANGLES
        edges = self._piece_edges(draws, levels, total) if overlap else {}
        if overlap:
            glcalls.flush()  # the floor (and shadows) to the rasteriser threads while the bodies are shaded
        calls = 0
        for k in draws:
            ids, vao = levels[k], vaos[k]
            b = ids.tobytes()
            if b != self._inst_ids[k]:
                self._inst[k].write(b)
                self._inst_ids[k] = b
            flush_before, cuts = edges.get(k, (False, (0, len(ids))))
            if flush_before:
                glcalls.flush()  # a piece ends with the draw before
            if len(cuts) > 2 and self._can_split:
                # ids run front to back: the nearer bodies are rasterised while the farther ones go
                # through the vertex shader
                cmds = self._split_cmd(k, cuts)
                for p in range(len(cuts) - 1):
                    if p:
                        glcalls.flush()
                    vao.render_indirect(cmds, moderngl.TRIANGLES, count=1, first=p)
                calls += len(cuts) - 1
            else:
                vao.render(moderngl.TRIANGLES, instances=len(ids))
                calls += 1
        return calls, total

    def _piece_edges(self, draws: list[int], levels, total: int) -> dict[int, tuple[bool, tuple[int, ...]]]:
        """Where the frame's pieces (:attr:`overlap`) begin: per level drawn, whether a piece begins
        with it (a flush before its draw) and its instance edges (0, ..., n). The frame, its levels'
        draws one after the other, is cut into 2 to MAX_PIECES pieces of about equal triangles
        (about PIECE_TRIANGLES each), a cut inside a level's draw splitting it at the nearest
        instance: at 100 bodies (58 at the middle level, 42 at the cheap one, 2026-12-15) the first
        piece is then 16 of the 58 instead of all of them, and the rasteriser threads shade each
        piece while this thread runs the vertex shader of the next."""
        pieces = min(MAX_PIECES, max(2, -(-total // PIECE_TRIANGLES)))
        cuts: set[tuple[int, int]] = set()  # (position in draws, instance): a piece begins there
        start = 0
        for i, k in enumerate(draws):
            n, t = len(levels[k]), self._mesh_tris[k]
            for p in range(1, pieces):
                b = total * p / pieces
                if start <= b < start + n * t:
                    c = min(max(round((b - start) / t), 0), n)
                    cuts.add((i, c) if c < n else (i + 1, 0))
            start += n * t
        out = {}
        for i, k in enumerate(draws):
            inner = sorted(c for j, c in cuts if j == i and 0 < c)
            out[k] = (i > 0 and (i, 0) in cuts, (0, *inner, len(levels[k])))
        return out

    def _split_cmd(self, level: int, edges: tuple[int, ...]) -> moderngl.Buffer:
        """Indirect draw commands (index count, instances, first index, base vertex, base instance)
        of ``level``, one a run of its instances between consecutive ``edges``."""
        buf = self._split_cmds[level]
        if self._split_seen[level] != edges:
            e = np.asarray(edges)
            cmd = np.zeros((len(e) - 1, 5), np.uint32)
            cmd[:, 0], cmd[:, 1], cmd[:, 4] = 3 * self._mesh_tris[level], np.diff(e), e[:-1]
            buf.write(cmd.tobytes())
            self._split_seen[level] = edges
        return buf

    def joint_pivots(self, placed: np.ndarray) -> np.ndarray:
        """World positions (n, J, 3) of every joint's pivot (its first DOF's centre) in ``placed``."""
        return np.einsum("njab,jb->nja", placed[..., :3, :3], self._pivots) + placed[..., :3, 3]

    def _draw_overlay(self, placed, height) -> int:
        ctx = self.ctx
        piv = self.joint_pivots(placed).astype(np.float32)
        n, J = piv.shape[:2]
        calls = 0
        ov = self._progs["overlay"]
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
