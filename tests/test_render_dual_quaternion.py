"""Dual-quaternion skinning (``Renderer(skinning="dual_quaternion")``) on a real EGL context (Mesa
llvmpipe): a cylinder twisted 150° about its axis keeps its cross-section where linear blend
skinning pinches it, the shader's vertices equal the numpy reference (transform feedback of the
same vertex shader), and the sign flip to the first influence's hemisphere takes the short way."""

from __future__ import annotations

import math

import moderngl
import numpy as np
import pytest
from render_helpers import background_mask

from varteng import VartengError
from varteng.render import Offscreen, Renderer, glmath
from varteng.render.programs import read_source, with_defines
from varteng.scene import Dof, GltfMesh, Joint, Scene, Transform
from varteng.scene.dualquat import dual_quaternions, skin_vertices_dq
from varteng.scene.skin import MeshData, MeshPiece, skin_binds, skin_vertices

RADIUS, LENGTH, RINGS, AROUND = 0.25, 1.0, 41, 48
SIZE = (400, 400)


def _ball(name: str) -> Joint:
    return Joint(name, type="poliaxial", dofs=[Dof(f"rot{a}", (0, 0, 0), ax, -math.pi, math.pi) for a, ax in
                                               (("X", (1, 0, 0)), ("Y", (0, 1, 0)), ("Z", (0, 0, 1)))])


def _cylinder() -> Scene:
    """A tube of radius RADIUS along +Y from 0 to LENGTH around two joints, ``base`` at the origin
    and ``top`` at the middle; its vertices go over from base to top with a smooth step between
    y = 0.25 and 0.75 (half and half at the middle ring)."""
    top = _ball("top")
    base = _ball("base")
    base.children.append(Transform("top.at", op="translation", values=(0.0, LENGTH / 2, 0.0), children=[top]))
    scene = Scene("twisted cylinder", roots=[Transform("base.at", op="translation", values=(0.0, 0.0, 0.0),
                                                       children=[base])])
    sk = scene.skeleton
    y = np.linspace(0.0, LENGTH, RINGS)
    th = 2 * np.pi * np.arange(AROUND) / AROUND
    ring = np.stack([np.cos(th), np.zeros_like(th), np.sin(th)], 1)
    pos = (RADIUS * ring[None] + y[:, None, None] * np.array([0.0, 1.0, 0.0])).reshape(-1, 3)
    s = np.clip((y - 0.25) / 0.5, 0.0, 1.0)
    w_top = np.repeat(s * s * (3 - 2 * s), AROUND)
    tris = []
    for r in range(RINGS - 1):
        for i in range(AROUND):
            j = (i + 1) % AROUND
            a, b, c, d = r * AROUND + i, r * AROUND + j, (r + 1) * AROUND + i, (r + 1) * AROUND + j
            tris += [(a, c, b), (b, c, d)]
    V = len(pos)
    piece = MeshPiece(pos.astype(np.float32), np.tile(ring, (RINGS, 1)).astype(np.float32),
                      np.asarray(tris, dtype=np.uint32), color=(0.8, 0.4, 0.3, 1.0),
                      joints=np.tile(np.array([1, 0, 0, 0], np.int32), (V, 1)),
                      weights=np.stack([w_top, 1 - w_top, np.zeros(V), np.zeros(V)], 1).astype(np.float32))
    W = sk.forward(sk.rest_pose())
    names = ["base", "top"]
    node = np.stack([W[sk.joint_index(n)] @ _translation(sk.pivot[sk.joint_index(n)]) for n in names])
    scene.roots.append(GltfMesh("skin", filename="cylinder.glb", mesh=0, skin=0,
                                data=MeshData([piece], names, np.linalg.inv(node))))
    scene.recompile()
    return scene


def _translation(p) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = p
    return m


def _twisted(scene: Scene, base_deg: float, top_deg: float) -> np.ndarray:
    """Joint matrices with ``base`` and ``top`` turned about +Y by the given angles."""
    sk = scene.skeleton
    pose = sk.rest_pose()
    for name, deg in (("base", base_deg), ("top", top_deg)):
        d = int(sk.joint_dofs[sk.joint_index(name), 1])
        assert np.allclose(sk.axis[d], (0, 1, 0))
        pose[d] = (math.radians(deg) - sk.lo[d]) / (sk.hi[d] - sk.lo[d])
    return sk.forward(pose)


def _ry(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


@pytest.fixture(scope="module")
def cylinder():
    return _cylinder()


@pytest.fixture(scope="module")
def surf():
    s = Offscreen(SIZE)
    yield s
    s.release()


def _mid(verts: np.ndarray) -> np.ndarray:
    return verts[(RINGS // 2) * AROUND:(RINGS // 2 + 1) * AROUND]  # the ring at y = LENGTH / 2


def test_numpy_dual_quaternions_keep_the_twisted_ring_round(cylinder):
    sc = cylinder
    piece = sc.roots[-1].data.pieces[0]
    idx, bind = skin_binds(sc.roots[-1].data, sc.skeleton)
    rest = skin_vertices_dq(piece, idx, bind, sc.skeleton.forward(sc.skeleton.rest_pose()))
    np.testing.assert_allclose(rest, piece.positions, atol=1e-6)
    world = _twisted(sc, 0.0, 150.0)
    dq, lbs = skin_vertices_dq(piece, idx, bind, world), skin_vertices(piece, idx, bind, world)
    radius = lambda v: np.linalg.norm(_mid(v)[:, [0, 2]], axis=1)  # noqa: E731
    np.testing.assert_allclose(radius(dq), RADIUS, rtol=1e-6)  # a rigid turn of the ring (float32 mesh)
    np.testing.assert_allclose(_mid(dq), _mid(piece.positions) @ _ry(75.0).T, atol=1e-6)  # half the twist
    np.testing.assert_allclose(radius(lbs), RADIUS * math.cos(math.radians(75.0)), rtol=1e-6)  # pinched
    # one influence: DQS is that joint's rigid motion, as LBS
    ends = np.r_[0:AROUND, (RINGS - 1) * AROUND:RINGS * AROUND]
    np.testing.assert_allclose(dq[ends], lbs[ends], atol=1e-6)
    # antipodes: world top at 200° has w < 0 against base at 100°; flipped, the middle is at 150°
    far = skin_vertices_dq(piece, idx, bind, _twisted(sc, 100.0, 100.0))
    np.testing.assert_allclose(_mid(far), _mid(piece.positions) @ _ry(150.0).T, atol=1e-6)
    r, _ = dual_quaternions(_twisted(sc, 100.0, 100.0)[idx] @ bind)
    assert np.dot(r[0], r[1]) < 0  # the case the flip is for


def _gpu_vertices(surf, scene: Scene, world: np.ndarray, defines) -> np.ndarray:
    """Vertex positions (V, 3) of the skinned shader (shaders/skinned.vert.glsl) captured by
    transform feedback, with joint and bind matrices in the texture layout the renderer uses."""
    ctx = surf.ctx
    ctx.__enter__()
    surf.fbo.use()  # no pixels are drawn, but Mesa wants a complete framebuffer bound
    sk = scene.skeleton
    data = scene.roots[-1].data
    piece = data.pieces[0]
    slots, bind = skin_binds(data, sk)
    _, src = read_source("skinned", "vert")
    prog = ctx.program(vertex_shader=with_defines(src, defines), varyings=["gl_Position"])
    v = np.zeros(len(piece.positions), dtype=[("p", "f4", 3), ("n", "f4", 3), ("uv", "f4", 2), ("j", "i4", 4),
                                              ("b", "i4", 4), ("w", "f4", 4)])
    v["p"], v["n"], v["j"], v["b"], v["w"] = (piece.positions, piece.normals, slots[piece.joints], piece.joints,
                                              piece.weights)
    vbo, inst = ctx.buffer(v.tobytes()), ctx.buffer(np.zeros(1, np.int32).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f 2f 4i 4i 4f", "in_pos", "in_norm", "in_uv", "in_joints",
                                   "in_binds", "in_weights"), (inst, "1i/i", "in_body")], skip_errors=True)
    textures = []
    for unit, mats in enumerate((world, bind)):
        staging = np.zeros((1024 * 4,), np.float32)
        glmath.columns_into(staging[: len(mats) * 16].reshape(-1, 4, 4), mats)
        tex = ctx.texture((1024, 1), 4, staging.tobytes(), dtype="f4")
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        tex.use(unit)
        textures.append(tex)
    prog["u_mats"].value, prog["u_binds"].value, prog["u_slots"].value = 0, 1, sk.n_joints
    prog["u_viewproj"].write(np.eye(4, dtype=np.float32).tobytes())
    out = ctx.buffer(reserve=len(v) * 16)
    vao.transform(out, moderngl.POINTS, vertices=len(v))
    got = np.frombuffer(out.read(), np.float32).reshape(-1, 4)
    for o in (vao, vbo, inst, out, prog, *textures):
        o.release()
    return got[:, :3].astype(np.float64)


@pytest.mark.parametrize("base_deg, top_deg", [(0.0, 150.0), (100.0, 100.0), (-30.0, 170.0)])
def test_shader_vertices_equal_the_numpy_reference(surf, cylinder, base_deg, top_deg):
    sc = cylinder
    piece = sc.roots[-1].data.pieces[0]
    idx, bind = skin_binds(sc.roots[-1].data, sc.skeleton)
    world = _twisted(sc, base_deg, top_deg)
    got = _gpu_vertices(surf, sc, world, {"DUAL_QUATERNION": 1})
    np.testing.assert_allclose(got, skin_vertices_dq(piece, idx, bind, world), atol=1e-4)
    lin = _gpu_vertices(surf, sc, world, None)  # the same source without the define: LBS
    np.testing.assert_allclose(lin, skin_vertices(piece, idx, bind, world), atol=1e-4)


def _silhouette_width(surf, scene, world, skinning) -> tuple[int, np.ndarray]:
    """Pixels of the body on the image row through the middle of the tube, side view."""
    r = Renderer(surf.ctx, scene, floor=False, shadows=False, skinning=skinning)
    r.set_view(0, 0)
    r.draw(world, surf.fbo)
    img = surf.read()
    h = r.view_proj @ np.array([0.0, LENGTH / 2, 0.0, 1.0])
    row = int(round((1 - h[1] / h[3]) / 2 * SIZE[1]))
    r.release()
    return int(background_mask(img)[row].sum()), img


def test_twisted_joint_keeps_its_volume_on_screen(surf, cylinder):
    sc = cylinder
    rest_pose = sc.skeleton.forward(sc.skeleton.rest_pose())
    rest, img_lin = _silhouette_width(surf, sc, rest_pose, "linear")
    rest_dq, img_dq = _silhouette_width(surf, sc, rest_pose, "dual_quaternion")
    assert rest > 60 and abs(rest_dq - rest) <= 1
    assert np.abs(img_lin.astype(int) - img_dq.astype(int)).max() <= 2  # at rest both are the bind pose
    twist = _twisted(sc, 0.0, 150.0)
    dq, _ = _silhouette_width(surf, sc, twist, "dual_quaternion")
    lbs, _ = _silhouette_width(surf, sc, twist, "linear")
    assert abs(dq - rest) <= 0.02 * rest  # the cross-section keeps its radius
    assert lbs < 0.4 * rest  # linear blend pinches it (radius x cos 75° = 0.26)


def test_default_is_linear_and_a_bad_mode_is_refused(surf, cylinder):
    r = Renderer(surf.ctx, cylinder)
    assert r.skinning == "linear"
    r.release()
    with pytest.raises(VartengError, match="skinning='spherical'"):
        Renderer(surf.ctx, cylinder, skinning="spherical")
