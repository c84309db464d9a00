"""The renderer on a real EGL context (Mesa llvmpipe): math at the GL boundary, shader errors,
meshes, reference images, determinism, instancing, selection, overlay, host framebuffers,
lights, size limits, leaks and a missing EGL."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from render_helpers import background_mask, compare_reference, live_gl_objects, rss_bytes

import varteng
from varteng import RenderError, VartengError
from varteng.render import Offscreen, OrbitCamera, Renderer, glmath, grid_placement, parse_size
from varteng.render.meshes import LODS, build_body, unit_box, unit_cylinder, unit_sphere
from varteng.render.programs import load_program
from varteng.scene.reader import from_string

SMALL = (160, 120)


@pytest.fixture(scope="module")
def surf():
    s = Offscreen(SMALL)
    yield s
    s.release()


@pytest.fixture(scope="module")
def human():
    return varteng.humanoid()


def rest_world(scene, n=None):
    sk = scene.skeleton
    pose = sk.rest_pose() if n is None else np.tile(sk.rest_pose(), (n, 1))
    return sk.forward(pose)


def project(vp, pts, size):
    """Pixel (column, row from the top) of world points (N, 3) under ``vp``."""
    h = np.c_[pts, np.ones(len(pts))] @ vp.T
    ndc = h[:, :3] / h[:, 3:]
    w, hh = size
    return np.c_[(ndc[:, 0] + 1) / 2 * w, (1 - ndc[:, 1]) / 2 * hh]


# -- glmath: hand-computed cases -----------------------------------------------------------------
def test_perspective_matches_the_opengl_formula():
    n, f, a = 0.5, 20.0, 1.5
    m = glmath.perspective(60.0, a, n, f)
    t = 1 / math.tan(math.radians(30))
    want = np.array([[t / a, 0, 0, 0], [0, t, 0, 0], [0, 0, (f + n) / (n - f), 2 * f * n / (n - f)],
                     [0, 0, -1, 0]])
    np.testing.assert_allclose(m, want, atol=1e-12)
    near = m @ [0, 0, -n, 1]
    far = m @ [0, 0, -f, 1]
    assert near[2] / near[3] == pytest.approx(-1) and far[2] / far[3] == pytest.approx(1)


def test_look_at_puts_the_eye_at_the_origin_looking_down_minus_z():
    v = glmath.look_at((3, 0, 0), (0, 0, 0))
    np.testing.assert_allclose(v @ [3, 0, 0, 1], [0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(v @ [0, 0, 0, 1], [0, 0, -3, 1], atol=1e-12)
    # seen from +X, world -Z is on the right and +Y up (right-handed)
    np.testing.assert_allclose(v @ [0, 0, -1, 1], [1, 0, -3, 1], atol=1e-12)
    np.testing.assert_allclose(v @ [0, 1, 0, 1], [0, 1, -3, 1], atol=1e-12)
    straight_down = glmath.look_at((0, 5, 0), (0, 0, 0))
    assert np.isfinite(straight_down).all()


def test_the_per_frame_look_at_equals_the_pyrr_one():
    rng = np.random.default_rng(3)
    out = np.empty((4, 4))
    cases = [(rng.normal(size=3) * 5, rng.normal(size=3)) for _ in range(50)]
    cases += [((0.0, 5.0, 0.0), (0.0, 0.0, 0.0)), ((0.0, -3.0, 0.0), (0.0, 1.0, 0.0))]  # along +-Y
    for eye, target in cases:
        np.testing.assert_allclose(glmath.look_at_into(out, np.asarray(eye), np.asarray(target)),
                                   glmath.look_at(eye, target), atol=1e-12)
    with pytest.raises(ValueError):
        glmath.look_at_into(out, np.zeros(3), np.zeros(3))
    m = glmath.perspective(50, 1.3, 0.1, 30) @ glmath.look_at((1, 2, 3), (0, 1, 0))
    np.testing.assert_array_equal(glmath.from_gl(np.frombuffer(glmath.to_gl(m), np.float32)), m.astype(np.float32))


def test_gl_layout_is_column_major_and_rotation_is_right_handed():
    t = glmath.translation((1.0, 2.0, 3.0))
    floats = np.frombuffer(glmath.to_gl(t), np.float32)
    np.testing.assert_array_equal(floats[12:15], [1, 2, 3])  # the 4th column comes last
    np.testing.assert_allclose(glmath.rotation_y(math.pi / 2) @ [1, 0, 0, 1], [0, 0, -1, 1], atol=1e-12)
    m = np.random.default_rng(1).normal(size=(5, 4, 4))
    out = np.empty((5, 4, 4), np.float32)
    glmath.columns_into(out, m)
    np.testing.assert_array_equal(out.ravel(), np.frombuffer(glmath.to_gl(m), np.float32))


# -- shaders ---------------------------------------------------------------------------------------
GOOD_VERT = "#version 330\nin vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n"


def test_shader_compile_errors_name_the_file_and_line(surf, tmp_path):
    (tmp_path / "bad.vert.glsl").write_text(GOOD_VERT)
    bad_frag = "#version 330\nout vec4 c;\n\nvoid main() {\n  c = vec4(1.0)\n}\n"
    (tmp_path / "bad.frag.glsl").write_text(bad_frag)
    with pytest.raises(RenderError) as e:
        load_program(surf.ctx, "bad", tmp_path)
    assert e.value.file.endswith("bad.frag.glsl") and e.value.line in (5, 6), str(e.value)
    (tmp_path / "bad.vert.glsl").write_text("#version 330\nin vec3 p;\n\nvoid main() { gl_Position = q; }\n")
    (tmp_path / "bad.frag.glsl").write_text("#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    with pytest.raises(RenderError) as e:
        load_program(surf.ctx, "bad", tmp_path)
    assert e.value.file.endswith("bad.vert.glsl") and e.value.line == 4 and "q" in str(e.value)
    with pytest.raises(RenderError, match="cannot read shader"):
        load_program(surf.ctx, "missing", tmp_path)


# -- meshes ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("shape", [unit_sphere(12, 8), unit_sphere(4, 3), unit_cylinder(12, True),
                                   unit_cylinder(4, True), unit_box()],
                         ids=["sph", "sph-lo", "cyl", "cyl-lo", "box"])
def test_unit_shapes_are_closed_and_wind_outwards(shape):
    P, T = shape.positions, shape.indices.astype(np.int64)
    a, b, c = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    # signed volume of a closed counter-clockwise-outward surface is positive
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 > 0
    centre = P.mean(0)
    fn = np.cross(b - a, c - a)
    assert (np.einsum("ij,ij->i", fn, (a + b + c) / 3 - centre) > 0).all()
    # closed: every edge of a welded mesh appears once in each direction
    key = np.round(P, 9)
    _, weld = np.unique(key, axis=0, return_inverse=True)
    W = weld.ravel()[T]
    edges = {(int(W[i, k]), int(W[i, (k + 1) % 3])) for i in range(len(W)) for k in range(3)}
    assert all((e[1], e[0]) in edges for e in edges)


def test_cylinder_runs_along_plus_z_from_zero_to_height():
    P = unit_cylinder(12, True).positions
    assert P[:, 2].min() == 0 and P[:, 2].max() == 1
    np.testing.assert_allclose(np.hypot(P[:, 0], P[:, 1]).max(), 1)


def test_humanoid_body_mesh_has_every_shape_and_cheaper_levels(human):
    sk = human.skeleton
    full = build_body(sk, LODS[0])
    assert full.parts == [a.node.description for a in sk.attachments]
    assert full.joints.min() >= 0 and full.joints.max() < sk.n_joints
    counts = [build_body(sk, d).n_triangles for d in LODS]
    assert counts == sorted(counts, reverse=True) and counts[-1] * 8 < counts[0]
    # the pelvis cylinder hangs from hipJoint: its vertices carry joint 0
    k = full.parts.index("pelvis")
    assert (full.joints[: np.flatnonzero(full.joints != 0)[0]] == 0).all() and k == 0


SKELETON_ONLY = """<?xml version="1.0"?>
<scene description="bones only">
  <node><joint description="base" type="uniaxial"><dof description="yaw">
    <position x="0" y="0" z="0"/><axis x="0" y="1" z="0"/><range min="-3.14" max="3.14"/></dof></joint>
    <node><joint description="arm" type="uniaxial"><dof description="lift">
      <position x="0" y="1" z="0"/><axis x="1" y="0" z="0"/><range min="-1.5" max="1.5"/></dof></joint>
      <node><joint description="tip" type="uniaxial"><dof description="bend">
        <position x="0" y="2" z="0"/><axis x="1" y="0" z="0"/><range min="-1.5" max="1.5"/></dof></joint>
      </node>
    </node>
  </node>
</scene>
"""


def test_a_skeleton_without_geometry_is_drawn_as_boxes(surf):
    scene = from_string(SKELETON_ONLY)
    body = build_body(scene.skeleton)
    assert body.n_triangles == 12 * 3  # base→arm, arm→tip, and a stub for the leaf
    r = Renderer(surf.ctx, scene)
    r.draw(rest_world(scene), surf.fbo)
    img = surf.read()
    r.release()
    assert background_mask(img).mean() > 0.005


# -- images ----------------------------------------------------------------------------------------
def test_reference_humanoid(surf, human):
    r = Renderer(surf.ctx, human)
    r.set_view(30, 15)
    r.draw(rest_world(human), surf.fbo)
    compare_reference("humanoid_rest", surf.read())
    r.release()


def test_reference_skeleton_and_selection(surf, human):
    r = Renderer(surf.ctx, human, skeleton=True)
    r.set_view(-20, 10)
    r.selected = "L_forearmJoint"
    r.draw(rest_world(human), surf.fbo)
    compare_reference("humanoid_skeleton_selected", surf.read())
    r.release()


def test_reference_crowd(surf, human):
    r = Renderer(surf.ctx, human)
    r.set_placement(grid_placement(9))
    r.set_view(30, 25)
    r.draw(rest_world(human, 9), surf.fbo)
    assert r.stats.lod[0] + r.stats.lod[1] + r.stats.lod[2] == 9
    compare_reference("crowd9", surf.read())
    r.release()


def test_two_renders_of_the_same_tick_are_identical(surf, human):
    sk = human.skeleton
    pose = sk.rest_pose()
    pose[sk.dof_by_name("L_thighJoint.FLEX")] = 0.7
    world = sk.forward(pose)
    a = Renderer(surf.ctx, human, skeleton=True)
    a.draw(world, surf.fbo)
    first = surf.read()
    a.draw(rest_world(human), surf.fbo)  # something else in between
    a.draw(world, surf.fbo)
    second = surf.read()
    a.release()
    b = Renderer(surf.ctx, human, skeleton=True)
    b.draw(world, surf.fbo)
    third = surf.read()
    b.release()
    np.testing.assert_array_equal(first, second)
    np.testing.assert_array_equal(first, third)
    assert not np.array_equal(first, (surf.read() * 0))


def test_a_pose_changes_the_picture(surf, human):
    sk = human.skeleton
    r = Renderer(surf.ctx, human)
    r.draw(rest_world(human), surf.fbo)
    rest = surf.read()
    pose = sk.rest_pose()
    pose[sk.dof_by_name("R_armJoint.FLEX")] = 0.0
    pose[sk.dof_by_name("R_armJoint.ADDUCT")] = 1.0
    r.draw(sk.forward(pose), surf.fbo)
    moved = surf.read()
    r.release()
    assert (np.abs(rest.astype(int) - moved).max(axis=2) > 30).mean() > 0.002


def test_selection_highlights_only_that_joint(surf, human):
    sk = human.skeleton
    r = Renderer(surf.ctx, human)
    world = rest_world(human)
    r.draw(world, surf.fbo)
    plain = surf.read()
    r.selected = "R_forearmJoint"
    r.draw(world, surf.fbo)
    lit = surf.read()
    changed = np.abs(plain.astype(int) - lit).max(axis=2) > 10
    assert changed.sum() > 10
    ys, xs = np.nonzero(changed)
    body = build_body(sk)
    j = sk.joint_index("R_forearmJoint")
    slots = np.concatenate([world, np.eye(4)[None]])
    pts = body.positions[body.joints == j].astype(np.float64)
    M = slots[j]
    px = project(r.view_proj, pts @ M[:3, :3].T + M[:3, 3], SMALL)
    assert xs.min() >= px[:, 0].min() - 2 and xs.max() <= px[:, 0].max() + 2
    assert ys.min() >= px[:, 1].min() - 2 and ys.max() <= px[:, 1].max() + 2
    assert r.selected == j
    with pytest.raises(VartengError, match="unknown joint"):
        r.selected = "noSuchJoint"
    assert r.selected == j  # a bad name leaves the selection as it was
    r.selected = None
    r.draw(world, surf.fbo)
    np.testing.assert_array_equal(surf.read(), plain)
    r.release()


def test_skeleton_overlay_toggles(surf, human):
    r = Renderer(surf.ctx, human)
    world = rest_world(human)
    r.draw(world, surf.fbo)
    off = surf.read()
    # the floor and the shadows are a call each, unless they came from the cached floor layer
    calls_off = r.stats.draw_calls - (0 if r.stats.floor_cached else 2)
    r.skeleton = True
    r.draw(world, surf.fbo)
    on = surf.read()
    assert r.stats.draw_calls - (0 if r.stats.floor_cached else 2) == calls_off + 2
    # the pivots are drawn in yellow on top of the body
    yellow = (on[..., 0] > 200) & (on[..., 1] > 200) & (on[..., 2] < 90)
    assert yellow.sum() > 20 and not ((off[..., 0] > 200) & (off[..., 1] > 200) & (off[..., 2] < 90)).any()
    r.release()


# -- instancing ------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", [1, 100, 1000])
def test_any_number_of_bodies_takes_at_most_ten_draw_calls(surf, human, n):
    r = Renderer(surf.ctx, human, skeleton=True)
    st = r.draw(rest_world(human, n), surf.fbo)
    assert st.draw_calls <= 10
    assert sum(st.lod) + st.culled == n
    floor = 0 if st.floor_cached else r.floor_triangles + 2 * n  # the disc and a quad a shadow
    want = floor + sum(k * m.n_triangles for k, m in zip(st.lod, r.meshes, strict=True))
    assert st.triangles == want
    r.release()


@pytest.mark.parametrize(("n", "size"), [(100, (320, 240)), (1000, (320, 240)), (100, (640, 480))])
def test_a_big_frame_handed_over_in_pieces_is_the_same_image(human, n, size):
    """Renderer.overlap flushes after the floor and between pieces of about equal triangles (nearer
    bodies first), a draw split by instances where a cut falls inside it: the pixels are those of
    the frame drawn in one piece."""
    with Offscreen(size) as s:
        r = Renderer(s.ctx, human)
        world = human.skeleton.forward(np.tile(human.skeleton.rest_pose(), (n, 1)))
        frames, stats = {}, {}
        for overlap in (False, True, False, True):  # the second pair: the floor from its cached layer
            r.overlap = overlap
            stats[overlap] = r.draw(world, s.fbo)
            frames[overlap] = s.read()
        assert stats[True].floor_cached and stats[False].floor_cached
        assert np.array_equal(frames[True], frames[False])
        assert background_mask(frames[True]).mean() > 0.1  # bodies and floor were drawn
        single = sum(1 for k in stats[True].lod if k) == 1  # one draw: split into 2-4 pieces
        assert stats[True].draw_calls > stats[False].draw_calls if single else \
            stats[True].draw_calls >= stats[False].draw_calls
        if size == (640, 480):  # 100 bodies at two levels, the first draw ~90 % of the triangles: cut inside it
            assert sum(1 for k in stats[True].lod if k) == 2
            assert stats[True].draw_calls > stats[False].draw_calls
        assert stats[True].draw_calls <= 10
        assert stats[True].triangles == stats[False].triangles
        r.release()


def test_crowd_uses_cheaper_meshes_far_away_and_culls_outside_the_view(surf, human):
    r = Renderer(surf.ctx, human)
    st = r.draw(rest_world(human, 400), surf.fbo)
    assert st.lod[-1] > 0 and st.culled == 0
    r.camera = OrbitCamera(target=np.array([0.0, 1.0, 0.0]), azimuth=0, elevation=0, distance=0.5, fovy=20)
    st = r.draw(rest_world(human, 400), surf.fbo)
    assert st.culled > 300
    r.release()


def test_placement_moves_bodies_and_the_grid_is_one_metre_apart(surf, human):
    P = grid_placement(4)
    xs = sorted({round(x, 6) for x in P[:, 0, 3]})
    zs = sorted({round(z, 6) for z in P[:, 2, 3]})
    assert xs == [-0.5, 0.5] and zs == [-0.5, 0.5]
    r = Renderer(surf.ctx, human)
    r.camera = OrbitCamera(target=np.array([0.0, 0.9, 0.0]), azimuth=0, elevation=0, distance=5.0)
    r.draw(rest_world(human), surf.fbo)
    centred = background_mask(surf.read())
    r.set_placement(glmath.translation((1.0, 0, 0))[None])
    r.draw(rest_world(human), surf.fbo)
    moved = background_mask(surf.read())
    # the floor covers the lower half; compare the upper body rows only
    cx0 = np.nonzero(centred[:40])[1].mean()
    cx1 = np.nonzero(moved[:40])[1].mean()
    assert cx1 - cx0 > 10  # +X is on the right seen from the front
    r.release()


# -- host framebuffers -------------------------------------------------------------------------
def test_draws_into_a_host_framebuffer_and_viewport(surf, human):
    ctx = surf.ctx
    tex = ctx.texture((200, 100), 4)
    depth = ctx.depth_renderbuffer((200, 100))
    host = ctx.framebuffer([tex], depth)
    host.clear(1.0, 0.0, 1.0, 1.0)
    r = Renderer(ctx, human)
    r.draw(rest_world(human), host, viewport=(100, 0, 100, 100))
    img = np.frombuffer(tex.read(), np.uint8).reshape(100, 200, 4)[::-1, :, :3]
    left, right = img[:, :100], img[:, 100:]
    assert (left == [255, 0, 255]).all()  # the host's half is untouched
    assert not (right == [255, 0, 255]).all(axis=2).any()
    assert background_mask(right).mean() > 0.05
    r.release()
    for o in (host, depth, tex):
        o.release()



def test_a_labels_renderer_draws_the_same_image_and_each_pixels_body_part_and_depth(surf, human):
    """Renderer(labels=True): one draw into two targets; the image is the plain renderer's, the
    label target names a joint slot and a depth exactly where a body covers the image, and the
    depth is the camera distance of the surface (in depth_unit metres)."""
    ctx, w, h = surf.ctx, *SMALL
    world = rest_world(human)
    plain = Renderer(ctx, human)
    cam = plain.set_view(30.0, 10.0)
    plain.draw(world, surf.fbo)
    want = surf.read()
    plain.floor = False
    plain.shadows = False
    surf.fbo.clear(1.0, 0.0, 1.0, 1.0)
    plain.draw(world, surf.fbo, clear=False)
    bodies = ~(surf.read() == [255, 0, 255]).all(axis=2)  # what the bodies alone cover
    objs = [ctx.renderbuffer(SMALL, 4), ctx.renderbuffer(SMALL, 2, dtype="u2"), ctx.depth_renderbuffer(SMALL)]
    fbo = ctx.framebuffer(objs[:2], objs[2])
    r = Renderer(ctx, human, labels=True)
    r.camera = cam
    r.depth_unit = 0.01
    for _ in range(2):  # the second frame clears what the first left in the label target
        r.draw(world, fbo)
    img = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8).reshape(h, w, 3)[::-1]
    lab = np.frombuffer(fbo.read(components=2, dtype="u2", attachment=1), np.uint16).reshape(h, w, 2)[::-1]
    np.testing.assert_array_equal(img, want)
    ids, depth = lab[..., 0].astype(np.int64), lab[..., 1].astype(np.int64)
    np.testing.assert_array_equal(ids > 0, bodies)
    assert ((depth > 0) == (ids > 0)).all() and (ids == np.round(ids)).all() and (depth == np.round(depth)).all()
    assert set(np.unique(ids[ids > 0]).astype(int)) <= set(range(1, r.slots + 1))
    # the nearest and farthest body pixels are about the body's depth extent around the target
    d = depth[ids > 0] * r.depth_unit
    assert cam.distance - r.body_radius - 0.05 < d.min() < cam.distance < d.max() < cam.distance + r.body_radius
    with pytest.raises(RenderError, match="two colour attachments"):
        r.draw(world, surf.fbo)
    r.release()
    plain.release()
    for o in (fbo, *objs):
        o.release()


def test_a_scaled_placement_is_lit_like_a_unit_one(surf, human):
    """Normals are normalised when a placement scales (the shader skips it for rigid ones): a body
    twice the size seen from twice as far looks the same, shading included."""
    world = rest_world(human)
    imgs = []
    for k in (1.0, 2.0):
        r = Renderer(surf.ctx, human, floor=False, shadows=False)
        r.set_placement(np.diag([k, k, k, 1.0])[None])
        r.camera = OrbitCamera(target=(0.0, 0.9 * k, 0.0), azimuth=30.0, elevation=10.0, distance=3.5 * k)
        r.draw(world, surf.fbo)
        imgs.append(surf.read().astype(int))
        r.release()
    body = background_mask(imgs[0]) & background_mask(imgs[1])
    assert body.mean() > 0.05
    diff = np.abs(imgs[0] - imgs[1])[body]
    assert np.median(diff) <= 1 and diff.mean() < 3

# -- lights ----------------------------------------------------------------------------------------
def test_the_scene_files_lights_replace_the_default_ones(surf, tmp_path, human):
    from varteng.scene import humanoid_path

    text = humanoid_path().read_text()
    red = ('<node><directionallight description="sun"><intensity value="1"/><ambientIntensity value="0"/>'
           '<color red="1" green="0" blue="0" alpha="1"/><enabled value="true"/>'
           '<position x="0.3" y="0.8" z="1"/></directionallight></node>')
    i = text.rindex("</scene>")
    imgs = []
    for scene in (human, from_string(text[:i] + red + text[i:])):
        r = Renderer(surf.ctx, scene)
        r.set_view(0, 10)
        r.draw(rest_world(scene), surf.fbo)
        imgs.append(surf.read().astype(int))
        r.release()
    default, lit = imgs
    body = background_mask(default.astype(np.uint8)) & (np.arange(SMALL[1])[:, None] < 50)
    assert body.sum() > 200
    redness = [(im[body, 0] - im[body, 1] - im[body, 2]).mean() for im in (default, lit)]
    assert redness[1] - redness[0] > 60, redness


def test_a_far_point_light_lights_like_a_directional_one(surf, human):
    """Directional lights take the shader's unrolled variant, point lights the general one: a
    point light far along a directional light's direction gives the same picture."""
    from varteng.scene import humanoid_path

    text = humanoid_path().read_text()
    i = text.rindex("</scene>")
    light = ('<node><{k}light description="l"><intensity value="1"/><ambientIntensity value="0.2"/>'
             '<color red="1" green="0.9" blue="0.8" alpha="1"/><enabled value="true"/>'
             '<position x="{x}" y="{y}" z="{z}"/>{att}</{k}light></node>')
    d = np.array([0.3, 0.8, 1.0])
    far = d / np.linalg.norm(d) * 900
    imgs = []
    for kind, p in (("directional", d), ("point", far)):
        att = '<attenuation x="1" y="0" z="0"/>' if kind == "point" else ""
        scene = from_string(text[:i] + light.format(k=kind, x=p[0], y=p[1], z=p[2], att=att) + text[i:])
        r = Renderer(surf.ctx, scene)
        r.set_view(20, 10)
        r.draw(rest_world(scene), surf.fbo)
        imgs.append(surf.read().astype(int))
        r.release()
    assert (np.abs(imgs[0] - imgs[1]).max(axis=2) > 3).mean() < 0.002
    assert background_mask(imgs[0].astype(np.uint8)).mean() > 0.05


# -- sizes, errors, leaks -------------------------------------------------------------------------
@pytest.mark.parametrize("size", [(0, 10), (10, 0), (8193, 10), (10, 9000), (-1, 5)])
def test_sizes_of_zero_or_over_8192_are_refused(size):
    with pytest.raises(RenderError, match="1..8192"):
        Offscreen(size)


def test_multisampling_is_resolved_and_bad_sample_counts_are_refused(human):
    with Offscreen((64, 48), samples=4) as s:
        r = Renderer(s.ctx, human)
        r.draw(rest_world(human), s.fbo)
        img = s.read()
        r.release()
    assert img.shape == (48, 64, 3) and background_mask(img).mean() > 0.1
    # edges are blended: more distinct colours than the aliased picture
    with Offscreen((64, 48)) as s:
        r = Renderer(s.ctx, human)
        r.draw(rest_world(human), s.fbo)
        plain = s.read()
        r.release()
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > len(np.unique(plain.reshape(-1, 3), axis=0))
    for bad in (3, -1, 64):
        with pytest.raises(RenderError, match="multisampling"):
            Offscreen((8, 8), samples=bad)


def test_size_text():
    assert parse_size("320x240") == (320, 240)
    for bad in ("0x5", "9000x10", "big", "10x"):
        with pytest.raises(RenderError):
            parse_size(bad)


def test_bad_world_shape_is_a_clear_error(surf, human):
    r = Renderer(surf.ctx, human)
    with pytest.raises(VartengError, match="16 joints"):
        r.draw(np.zeros((3, 4, 4)), surf.fbo)
    r.release()


def test_no_gl_objects_leak_over_500_offscreen_renders(human):
    base = live_gl_objects()
    with Offscreen((64, 48)) as s:
        r = Renderer(s.ctx, human, skeleton=True)
        world = rest_world(human, 3)
        for _ in range(20):
            r.draw(world, s.fbo)
            s.read()
        objs, mem = live_gl_objects(), rss_bytes()
        for k in range(500):
            r.draw(world if k % 2 else world[:2], s.fbo)  # also re-allocates the per-body buffers
            s.read()
        assert live_gl_objects() == objs
        assert rss_bytes() - mem < 16 * 2**20
        r.release()
    assert live_gl_objects() == base


def test_missing_egl_is_a_clear_message_not_a_traceback(tmp_path):
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES=str(tmp_path / "none.json"),
               EGL_PLATFORM="surfaceless")
    code = "from varteng.render import Offscreen\nOffscreen((8, 8))\n"
    p = subprocess.run([sys.executable, "-c", "import varteng.cli as c, sys\n"
                        "sys.argv=['varteng','render','-o',sys.argv[1]]\nsys.exit(c.main())",
                        str(tmp_path / "x.png")], env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, p.stderr
    assert "Traceback" not in p.stderr and "apt-get install libegl1" in p.stderr
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert "RenderError" in p.stderr and "EGL" in p.stderr


def test_no_display_is_a_clear_message(monkeypatch):
    from varteng.render import Window

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RenderError, match="xvfb"):
        Window((64, 64))


# -- camera ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("az,el,aspect", [(30, 15, 4 / 3), (-120, 60, 1.0), (90, 0, 2.0), (0, -20, 0.5)])
def test_framing_keeps_every_corner_in_view_and_is_tight(az, el, aspect):
    lo, hi = np.array([-2.0, 0.0, -1.0]), np.array([3.0, 1.8, 4.0])
    cam = OrbitCamera(azimuth=az, elevation=el)
    cam.frame(lo, hi, aspect=aspect)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    vp = cam.projection(aspect, 5.0) @ cam.view()
    h = np.c_[corners, np.ones(8)] @ vp.T
    ndc = h[:, :2] / h[:, 3:]
    assert (np.abs(ndc) <= 1.0).all() and (h[:, 3] > 0).all()
    assert np.abs(ndc).max() > 0.85  # not needlessly far away


def test_camera_from_a_scene_look_and_interaction():
    cam = OrbitCamera.from_look((2.0, 3.0, 4.0), (0.0, 1.0, 0.0))
    np.testing.assert_allclose(cam.eye, [2, 3, 4], atol=1e-12)
    front = OrbitCamera(azimuth=0, elevation=0, distance=3, target=np.zeros(3))
    np.testing.assert_allclose(front.eye, [0, 0, 3], atol=1e-12)  # azimuth 0: in front of a +Z facer
    left = OrbitCamera(azimuth=90, elevation=0, distance=3, target=np.zeros(3))
    np.testing.assert_allclose(left.eye, [3, 0, 0], atol=1e-12)  # 90: on the body's left (+X)
    front.orbit(0, 200)
    assert front.elevation == 89
    front.zoom(0.5)
    assert front.distance == 1.5
    before = front.target.copy()
    front.pan(0.5, 0)
    assert np.linalg.norm(front.target - before) > 0


def test_camera_text():
    assert OrbitCamera.parse("30,15,4") == (30, 15, 4)
    assert OrbitCamera.parse(" -45 , 10 ") == (-45, 10, None)
    for bad in ("north", "1,2,3,4", "1,2,-3", "nan,1,2", "1"):
        with pytest.raises(VartengError, match="camera"):
            OrbitCamera.parse(bad)


# -- capture ---------------------------------------------------------------------------------------
def test_contact_sheet_tiles_frames_in_order():
    from varteng.render import contact_sheet

    frames = [np.full((10, 20, 3), k * 30, np.uint8) for k in range(6)]
    sheet = contact_sheet(frames, columns=4, gap=2)
    assert sheet.shape == (2 * 10 + 3 * 2, 4 * 20 + 5 * 2, 3)
    assert (sheet[2:12, 2:22] == 0).all() and (sheet[14:24, 24:44] == 150).all()
    assert (sheet[0, :] == 255).all()
    with pytest.raises(VartengError):
        contact_sheet([])


def test_capture_refuses_what_it_cannot_write(tmp_path):
    from varteng.render import save_image, write_video

    img = np.zeros((4, 4, 3), np.uint8)
    with pytest.raises(VartengError, match=".png"):
        save_image(tmp_path / "a.jpg", img)
    with pytest.raises(VartengError, match="uint8"):
        save_image(tmp_path / "a.png", img.astype(np.float32))
    with pytest.raises(VartengError, match=".mp4 or .gif"):
        write_video(tmp_path / "a.avi", [img], 30)
    with pytest.raises(VartengError, match="> 0"):
        write_video(tmp_path / "a.mp4", [img], 0)
    save_image(tmp_path / "sub" / "a.png", img)
    assert (tmp_path / "sub" / "a.png").is_file()


def test_progress_bar_counts_frames():
    import io

    from varteng.render.capture import Progress

    out = io.StringIO()
    bar = Progress(3, "writing x.mp4", force=True, stream=out)
    for _ in range(3):
        bar.update()
    text = out.getvalue()
    assert "writing x.mp4 1/3" in text and "3/3 [" + "#" * 30 + "]" in text and text.endswith("\n")
    quiet = io.StringIO()
    Progress(3, stream=quiet).update()  # not a terminal: silent
    assert quiet.getvalue() == ""


BALL = """<?xml version="1.0"?>
<scene description="a ball, no joints">
  <node><sphere description="ball"><radius value="0.5"/><material r="200" g="50" b="50"/></sphere></node>
</scene>
"""


def test_a_scene_without_joints_draws_its_fixed_geometry(surf):
    scene = from_string(BALL)
    r = Renderer(surf.ctx, scene, skeleton=True)
    st = r.draw(np.zeros((0, 4, 4)), surf.fbo)
    img = surf.read().astype(int)
    r.release()
    assert sum(st.lod) == 1
    red = (img[..., 0] > 120) & (img[..., 1] < 80) & (img[..., 2] < 80)
    assert red.mean() > 0.05


def test_a_failing_reference_comparison_writes_the_actual_image(tmp_path, monkeypatch):
    import render_helpers
    from PIL import Image

    monkeypatch.setattr(render_helpers, "REFERENCE", tmp_path)
    ref = np.zeros((20, 30, 3), np.uint8)
    Image.fromarray(ref).save(tmp_path / "thing.png")
    near = ref.copy()
    near[0, 0] = 200  # one pixel in 600: within the tolerance
    render_helpers.compare_reference("thing", near)
    assert not (tmp_path / "thing.actual.png").exists()
    far = ref.copy()
    far[:5] = 255
    with pytest.raises(AssertionError, match="thing.actual.png"):
        render_helpers.compare_reference("thing", far)
    np.testing.assert_array_equal(np.asarray(Image.open(tmp_path / "thing.actual.png")), far)
