"""Skinned rendering on a real EGL context (Mesa llvmpipe): linear blend skinning in the vertex
shader agrees with numpy's, moves with the pose, matches reference images, and a crowd of
skinned characters stays within ten draw calls."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pygltflib")

import gltf_synth as gs  # noqa: E402
from render_helpers import background_mask, compare_reference  # noqa: E402

import varteng  # noqa: E402
from varteng.render import Offscreen, Renderer  # noqa: E402
from varteng.scene import GltfMesh  # noqa: E402
from varteng.scene.skin import skin_binds, skin_vertices  # noqa: E402

SIZE = (200, 150)


@pytest.fixture(scope="module")
def surf():
    s = Offscreen(SIZE)
    yield s
    s.release()


@pytest.fixture(scope="module")
def biped(tmp_path_factory):
    path = gs.biped(tmp_path_factory.mktemp("rs") / "biped.glb")
    sc = varteng.load_scene(path)
    return sc, varteng.load_action(path, sc)


def _world_at(sc, act, t):
    sk = sc.skeleton
    clip = act.compile(sk)
    vals, _ = clip.sample(np.array([t]))
    pose = sk.rest_pose()
    pose[clip.dofs] = vals[0]
    return sk.forward(pose)


def _project(vp, pts, size):
    h = np.c_[pts, np.ones(len(pts))] @ vp.T
    ndc = h[:, :3] / h[:, 3:]
    return np.c_[(ndc[:, 0] + 1) / 2 * size[0], (1 - ndc[:, 1]) / 2 * size[1]]


def _draw(surf, sc, world, azimuth=20):
    r = Renderer(surf.ctx, sc)
    r.set_view(azimuth, 10)
    stats = r.draw(world, surf.fbo)
    img = surf.read()
    vp = r.view_proj.copy()
    r.release()
    return img, vp, stats


def test_gpu_skinning_agrees_with_numpy(surf, biped):
    sc, act = biped
    data = [n for n in sc.walk() if isinstance(n, GltfMesh)][0].data
    sk = sc.skeleton
    idx, bind = skin_binds(data, sk)
    for t in (0.0, 1.1):
        world = _world_at(sc, act, t)
        img, vp, _ = _draw(surf, sc, world)
        verts = skin_vertices(data.pieces[0], idx, bind, world)
        px = np.round(_project(vp, verts, SIZE)).astype(int)
        inside = (px[:, 0] >= 1) & (px[:, 0] < SIZE[0] - 1) & (px[:, 1] >= 1) & (px[:, 1] < SIZE[1] - 1)
        assert inside.mean() > 0.9
        # the skinned body covers the pixels the numpy-skinned vertices project to (boxes: body colour)
        body = np.abs(img.astype(int) - (np.array([0.8, 0.4, 0.3]) * 255)).max(axis=2) < 90
        near = np.zeros_like(body)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                near |= np.roll(np.roll(body, dy, 0), dx, 1)
        hit = near[px[inside, 1], px[inside, 0]]
        assert hit.mean() > 0.9, hit.mean()


def test_skinned_character_at_two_times(surf, biped):
    sc, act = biped
    a, _, _ = _draw(surf, sc, _world_at(sc, act, 0.25))
    b, _, _ = _draw(surf, sc, _world_at(sc, act, 1.25))
    moved = np.abs(a.astype(int) - b.astype(int)).max(axis=2) > 40
    assert moved.mean() > 0.005
    compare_reference("skinned_biped_t025", a)
    compare_reference("skinned_biped_t125", b)


def test_a_crowd_of_skinned_characters_in_ten_draw_calls(surf, biped):
    sc, act = biped
    world = np.tile(_world_at(sc, act, 0.5), (100, 1, 1, 1))
    img, _, stats = _draw(surf, sc, world)
    assert stats.draw_calls <= 10
    assert background_mask(img).mean() > 0.05


def test_rigid_parts_and_skinned_meshes_in_one_scene(surf, biped, tmp_path):
    """The skinned biped with a rigid box (a glTF mesh without skin) under its head joint."""
    b = gs.Builder()
    pos = b.accessor(np.array([[-.1, 0, 0], [.1, 0, 0], [0, .2, 0]], float), "VEC3", minmax=True)
    b.doc.materials = [gs.pg.Material(pbrMetallicRoughness=gs.pg.PbrMetallicRoughness(
        baseColorFactor=[0.1, 0.9, 0.1, 1]))]
    b.doc.meshes = [gs.pg.Mesh(primitives=[gs.pg.Primitive(attributes=gs.pg.Attributes(POSITION=pos), material=0)])]
    hat = b.node("hat", mesh=0)
    head = b.node("hat_joint", t=(0, 1.6, 0), children=[hat])
    b.doc.scenes = [gs.pg.Scene(nodes=[head])]
    b.animation("nod", [(head, "rotation", np.array([0.0, 1.0]),
                         np.array([[0, 0, 0, 1], gs.axis_angle((1, 0, 0), 0.5)]), "LINEAR")])
    sc2 = varteng.load_scene(b.save(tmp_path / "hat.glb"))
    assert len(sc2.skeleton.attachments) == 1
    sc, act = biped
    merged = varteng.Scene("both", roots=sc.roots + sc2.roots)
    world = _world_at(sc, act, 0.0)
    hat_world = sc2.skeleton.forward(sc2.skeleton.rest_pose())
    img, _, stats = _draw(surf, merged, np.concatenate([world, hat_world]))
    green = (img[..., 1].astype(int) - img[..., 0] > 60) & (img[..., 1].astype(int) - img[..., 2] > 60)
    orange = (img[..., 0].astype(int) - img[..., 2] > 60)
    assert green.sum() > 5 and orange.sum() > 50
