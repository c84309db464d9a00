"""Embedding and the renderer's cheaper paths, on a real EGL context: a host's view and projection
matrices, drawing without floor or shadows, the cached floor layer, bodies moved by their root,
the pipelined read-back, the threaded video writer and the benchmark's floor loop."""

from __future__ import annotations

import numpy as np
import pytest
from render_helpers import background_mask

import varteng
from varteng import VartengError
from varteng.render import MatrixCamera, Offscreen, OrbitCamera, Renderer, glmath, write_video
from varteng.render.bench import FloorLoop

SIZE = (160, 120)


@pytest.fixture(scope="module")
def surf():
    s = Offscreen(SIZE)
    yield s
    s.release()


@pytest.fixture(scope="module")
def human():
    return varteng.humanoid()


def rest(scene, n=None):
    sk = scene.skeleton
    return sk.forward(sk.rest_pose() if n is None else np.tile(sk.rest_pose(), (n, 1)))


def shot(r, surf, world, **kw):
    r.draw(world, surf.fbo, **kw)
    return surf.read()


def test_a_hosts_view_and_projection_give_the_orbit_cameras_picture(surf, human):
    r = Renderer(surf.ctx, human)
    cam = OrbitCamera(target=np.array([0.1, 0.9, 0.0]), azimuth=-35, elevation=12, distance=3.2)
    r.camera = cam
    want = shot(r, surf, rest(human))
    view, proj = cam.view(), cam.projection(SIZE[0] / SIZE[1], 1.5)
    r2 = Renderer(surf.ctx, human)
    r2.camera = OrbitCamera(azimuth=150, elevation=60, distance=9)  # ignored while a host camera is given
    got = shot(r2, surf, rest(human), camera=(view, proj))
    # the same picture but for the near/far planes (the host chose them): depth rounding only
    assert (np.abs(got.astype(int) - want).max(axis=2) > 24).mean() < 0.002
    np.testing.assert_allclose(r2.view_proj, proj @ view)
    # 16 numbers in OpenGL's column-major order (what glm::value_ptr gives) are the same camera
    flat = (np.asarray(view).T.ravel(), np.asarray(proj).T.ravel())
    np.testing.assert_array_equal(shot(r2, surf, rest(human), camera=MatrixCamera(*flat)), got)
    # and the renderer's own camera is back for a frame without one
    back = shot(r2, surf, rest(human))
    assert (np.abs(back.astype(int) - got).max(axis=2) > 24).mean() > 0.01
    r.release()
    r2.release()


def test_a_transposed_or_broken_host_matrix_is_a_clear_error(surf, human):
    r = Renderer(surf.ctx, human)
    cam = OrbitCamera()
    view, proj = cam.view(), cam.projection(4 / 3)
    before = shot(r, surf, rest(human))
    with pytest.raises(VartengError, match="transposed"):
        r.draw(rest(human), surf.fbo, camera=(view.T, proj))
    with pytest.raises(VartengError, match="NaN"):
        r.draw(rest(human), surf.fbo, camera=(np.full((4, 4), np.nan), proj))
    with pytest.raises(VartengError, match="shape"):
        r.draw(rest(human), surf.fbo, camera=(np.eye(3), proj))
    with pytest.raises(VartengError, match="camera"):
        r.draw(rest(human), surf.fbo, camera="front")
    np.testing.assert_array_equal(shot(r, surf, rest(human)), before)  # nothing was lost
    r.release()


def test_floor_and_shadows_can_be_left_to_the_host(surf, human):
    r = Renderer(surf.ctx, human)
    full = shot(r, surf, rest(human))
    bare = shot(r, surf, rest(human), floor=False, shadows=False)
    no_shadow = shot(r, surf, rest(human), shadows=False)
    bg = np.array([round(c * 255) for c in (0.80, 0.83, 0.87)])
    body = background_mask(bare)  # True where the picture is not background
    # without the floor, everything that is not the body is the plain background colour
    assert (np.abs(bare[~body].astype(int) - bg).max(axis=1) <= 1).all()
    assert not (np.abs(full[~body].astype(int) - bg).max(axis=1) <= 1).all()  # the floor was there
    # the shadow darkens the floor only under the body's feet; the body itself is the same
    darker = (no_shadow.astype(int) - full).max(axis=2) > 3
    ys = np.nonzero(darker)[0]
    assert darker.sum() > 5 and ys.min() > np.nonzero(body)[0].mean()
    np.testing.assert_array_equal(full[body & ~darker], no_shadow[body & ~darker])
    r.floor = False  # the attribute does the same for every frame
    np.testing.assert_array_equal(shot(r, surf, rest(human), shadows=False), bare)
    r.release()


def test_the_cached_floor_is_the_drawn_floor(surf, human):
    r = Renderer(surf.ctx, human)
    sk = human.skeleton
    pose = sk.rest_pose()
    pose[sk.dof_by_name("L_thighJoint.FLEX")] = 0.8
    moved = sk.forward(pose)
    frames = [r.draw(w, surf.fbo) for w in (rest(human), moved)]
    cached = [(st.floor_cached, surf.read()) for st in [r.draw(moved, surf.fbo)]]
    assert [f.floor_cached for f in frames] == [False, True] and cached[0][0]
    r.cache_floor = False
    direct = shot(r, surf, moved)
    assert not r.stats.floor_cached
    np.testing.assert_array_equal(cached[0][1], direct)
    # a camera that moves draws the floor again (never a stale layer)
    r.cache_floor = True
    r.camera.orbit(20, 0)
    st = r.draw(moved, surf.fbo)
    assert not st.floor_cached
    turned = surf.read()
    assert (np.abs(turned.astype(int) - direct).max(axis=2) > 24).mean() > 0.01
    r.release()


@pytest.mark.parametrize("depth", ["texture", "none"])
def test_the_cached_floor_fills_a_hosts_depth_buffer_or_none(surf, human, depth):
    """The layer's copy brings the far plane into a host's depth texture (a body drawn twice in
    the same pose must not fail its own depth test) and leaves a framebuffer without depth alone."""
    ctx = surf.ctx
    color = ctx.renderbuffer(SIZE, 4)
    att = ctx.depth_texture(SIZE) if depth == "texture" else None
    fbo = ctx.framebuffer([color], att)
    sk = human.skeleton
    pose = sk.rest_pose()
    pose[sk.dof_by_name("R_armJoint.FLEX")] = 0.7
    w = sk.forward(pose)
    r = Renderer(ctx, human)
    try:
        direct = []
        for _ in range(3):  # drawn, cached, copied
            st = r.draw(w, fbo)
            direct.append(np.frombuffer(fbo.read(components=3), np.uint8))
        assert st.floor_cached
        r.cache_floor = False
        r.draw(w, fbo)
        drawn = np.frombuffer(fbo.read(components=3), np.uint8)
        assert not r.stats.floor_cached
        for img in direct:
            np.testing.assert_array_equal(img, drawn)
    finally:
        r.release()
        fbo.release()
        color.release()
        if att is not None:
            att.release()


def test_a_body_walking_away_by_its_root_stays_drawn_on_a_floor(surf, human):
    """Root motion moves the world matrices, not the placement: culling, the shadow and the
    floor follow the body, and a following camera keeps it in the picture."""
    r = Renderer(surf.ctx, human)
    home = rest(human)
    away = glmath.translation((40.0, 0.0, -25.0)) @ home  # the whole body 47 m away
    cam = OrbitCamera(azimuth=30, elevation=15)
    cam.frame(*r.tight_bounds, aspect=SIZE[0] / SIZE[1])
    r.camera = cam
    at_home = shot(r, surf, home)
    lod = r.stats.lod
    cam.follow(cam.target + (40.0, 0.0, -25.0))
    st = r.draw(away, surf.fbo)
    there = surf.read()
    assert st.culled == 0 and st.lod == lod
    # the same picture: a world-space grid of 0.5 m cells (40 and 25 are whole cells), a floor and
    # a shadow centred under the body wherever it is
    assert (np.abs(there.astype(int) - at_home).max(axis=2) > 24).mean() < 0.002
    r.release()


def test_stream_gives_the_frames_in_order_equal_to_reading_each(human):
    sk = human.skeleton
    poses = []
    for k in range(5):
        p = sk.rest_pose()
        p[sk.dof_by_name("R_armJoint.ADDUCT")] = k / 4
        poses.append(sk.forward(p))
    with Offscreen(SIZE) as s:
        r = Renderer(s.ctx, human)
        one_by_one = []
        for w in poses:
            r.draw(w, s.fbo)
            one_by_one.append(s.read())
        streamed = [f.copy() for f in s.stream(lambda w, fbo: r.draw(w, fbo), poses)]
        assert len(streamed) == 5
        for a, b in zip(streamed, one_by_one, strict=True):
            np.testing.assert_array_equal(a, b)
        assert len({f.tobytes() for f in streamed}) == 5  # every frame its own
        assert list(s.stream(lambda w, fbo: r.draw(w, fbo), [])) == []
        (single,) = list(s.stream(lambda w, fbo: r.draw(w, fbo), poses[:1]))
        np.testing.assert_array_equal(single, one_by_one[0])
        r.release()


def test_threaded_writer_writes_every_frame_and_reports_its_failure(tmp_path):
    import imageio_ffmpeg

    frames = [np.full((48, 64, 3), 20 * k, np.uint8) for k in range(12)]
    out = tmp_path / "a.mp4"
    assert write_video(out, iter(frames), 12.0) == 12
    gen = imageio_ffmpeg.read_frames(str(out))
    meta = next(gen)
    got = [np.frombuffer(b, np.uint8) for b in gen]
    assert tuple(meta["size"]) == (64, 48) and len(got) == 12
    assert [int(g.mean() + 10) // 20 for g in got] == list(range(12))  # in order
    # a frame the encoder cannot take (another size) fails in the writer's thread: raised here
    bad = frames[:3] + [np.zeros((32, 32, 3), np.uint8)] + frames[:40]
    with pytest.raises(Exception):  # noqa: B017 - imageio's own error type, whatever it is
        write_video(tmp_path / "b.mp4", iter(bad), 12.0)
    with pytest.raises(VartengError, match="preset"):
        write_video(tmp_path / "c.mp4", iter(frames), 12.0, preset="warp")


def test_the_benchmark_floor_draws_the_renderers_bodies(surf, human):
    """The floor loop of ``varteng bench`` draws the same bodies with the same camera and levels
    of detail: its silhouettes are the renderer's."""
    r = Renderer(surf.ctx, human)
    world = rest(human, 9)
    mask = background_mask(shot(r, surf, world, floor=False, shadows=False))
    loop = FloorLoop(r, surf)
    img = loop.frame(world)
    flat = np.abs(img.astype(int) - np.array([153, 153, 178])).max(axis=2) <= 2
    assert loop.draw_calls == sum(1 for ids in r.levels if len(ids))
    inter, union = (flat & mask).sum(), (flat | mask).sum()
    assert mask.sum() > 300 and inter / union > 0.97
    loop.release()
    r.release()


def test_a_pass_of_another_module_draws_after_the_bodies(surf, human):
    """``add_pass``: called every frame with the frame's matrices and levels; what it draws is in
    the picture, its draw calls are counted, and removing it restores the picture."""
    ctx = surf.ctx
    prog = ctx.program(vertex_shader="""#version 330
        in vec3 in_pos; uniform mat4 u_viewproj;
        void main() { gl_Position = u_viewproj * vec4(in_pos, 1.0); }""",
                       fragment_shader="#version 330\nout vec4 f; void main() { f = vec4(1, 0, 0, 1); }")
    # a red square 2 m in front of the body, facing the camera at azimuth 0
    quad = np.array([[-0.3, 0.6, 0.5], [0.3, 0.6, 0.5], [0.3, 1.2, 0.5], [-0.3, 0.6, 0.5], [0.3, 1.2, 0.5],
                     [-0.3, 1.2, 0.5]], np.float32)
    buf = ctx.buffer(quad.tobytes())
    vao = ctx.vertex_array(prog, [(buf, "3f", "in_pos")])
    seen = []

    def red_square(frame):
        seen.append((frame.viewport, [len(ids) for ids in frame.levels], frame.world.shape))
        prog["u_viewproj"].write(frame.view_proj_gl)
        vao.render()
        return 1, 2

    r = Renderer(surf.ctx, human)
    r.set_view(0, 0)
    plain = shot(r, surf, rest(human))
    bodies = r.stats.draw_calls - (0 if r.stats.floor_cached else 2)  # floor and shadows: 2 unless cached
    r.add_pass(red_square)
    red = shot(r, surf, rest(human))
    assert seen == [((0, 0, *SIZE), list(r.stats.lod), (1, human.skeleton.n_joints, 4, 4))]
    is_red = (red[..., 0] > 200) & (red[..., 1] < 40) & (red[..., 2] < 40)
    assert is_red.sum() > 100 and not ((plain[..., 0] > 200) & (plain[..., 1] < 40)).any()
    assert r.stats.draw_calls - (0 if r.stats.floor_cached else 2) == bodies + 1
    r.remove_pass(red_square)
    np.testing.assert_array_equal(shot(r, surf, rest(human)), plain)
    assert len(seen) == 1
    r.release()
    for o in (vao, buf, prog):
        o.release()
