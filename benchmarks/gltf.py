"""glTF: importing a 30k-triangle, 65-joint skinned character with a 10 s animation (scene and
action, file read each time), exporting the humanoid walk, and skinned rendering of 100
characters of 10k triangles beside a bare instanced moderngl loop drawing the same skinned
triangles with the same shader (the floor: varteng at >= 0.8x the bare loop's frame rate)."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from .harness import Section, measure, summarise

NAME = "gltf"
TITLE = "glTF import, export, skinned rendering"


def character(n_joints: int = 65, triangles: int = 30_000, seconds: float = 10.0, fps: float = 30.0, seed: int = 7):
    """A varteng scene of ``n_joints`` ball joints in a random tree with one skinned mesh of about
    ``triangles`` triangles (a tube around each bone, weighted to the bone and its parent) and a
    smooth keyframe action of every DOF, one key per frame."""
    from varteng.runtime import Channel, Key, KeyframeAction
    from varteng.scene import Dof, GltfMesh, Joint, Scene, Transform
    from varteng.scene.skin import MeshData, MeshPiece

    rng = np.random.default_rng(seed)
    parent = [-1] + [int(rng.integers(max(0, k - 6), k)) for k in range(1, n_joints)]
    offset = [np.zeros(3)] + [rng.normal(size=3) * 0.05 + (0, 0.12, 0) for _ in range(1, n_joints)]
    nodes = []
    for k in range(n_joints):
        j = Joint(f"j{k}", type="poliaxial",
                  dofs=[Dof(f"rot{a}", (0, 0, 0), ax, -np.pi, np.pi) for a, ax in
                        (("X", (1, 0, 0)), ("Y", (0, 1, 0)), ("Z", (0, 0, 1)))])
        t = Transform(f"j{k}.at", op="translation", values=tuple(float(x) for x in offset[k]), children=[j])
        nodes.append((t, j))
        if parent[k] >= 0:
            nodes[parent[k]][1].children.append(t)
    scene = Scene("benchmark character", roots=[nodes[0][0]])
    sk = scene.skeleton
    W = sk.forward(sk.rest_pose())
    P = W[:, :3, 3]
    per = max(8, triangles // max(n_joints - 1, 1))
    ring = max(3, per // 2 // 4)
    pos, nrm, tris, jts, wts = [], [], [], [], []
    base = 0
    for k in range(1, n_joints):
        a, b = P[parent[k]], P[k]
        d = b - a
        z = d / max(np.linalg.norm(d), 1e-9)
        x = np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0])
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        th = 2 * np.pi * np.arange(ring) / ring
        circle = np.cos(th)[:, None] * x + np.sin(th)[:, None] * y
        for s in range(5):
            pos.append(a + d * s / 4 + 0.02 * circle)
            nrm.append(circle)
            w = s / 4
            jts.append(np.tile([k, parent[k], 0, 0], (ring, 1)))
            wts.append(np.tile([w, 1 - w, 0, 0], (ring, 1)))
        for s in range(4):
            for i in range(ring):
                i1 = (i + 1) % ring
                p0, p1 = base + s * ring, base + (s + 1) * ring
                tris += [(p0 + i, p0 + i1, p1 + i), (p0 + i1, p1 + i1, p1 + i)]
        base += 5 * ring
    piece = MeshPiece(np.concatenate(pos).astype(np.float32), np.concatenate(nrm).astype(np.float32),
                      np.asarray(tris, dtype=np.uint32), joints=np.concatenate(jts).astype(np.int32),
                      weights=np.concatenate(wts).astype(np.float32))
    bind = np.linalg.inv(W)
    scene.roots.append(GltfMesh("skin", filename="character.glb", mesh=0, skin=0,
                                data=MeshData([piece], list(sk.joint_names), bind)))
    scene.recompile()
    times = np.arange(int(seconds * fps) + 1) / fps
    channels = {}
    for k in range(n_joints):
        for c, dof in enumerate(("FLEX", "ADDUCT", "TWIST")):
            amp, f, ph = rng.uniform(0.02, 0.08), rng.uniform(0.2, 1.0), rng.uniform(0, 6.28)
            v = 0.5 + amp * np.sin(2 * np.pi * f * times + ph) * (0.5 if c else 1.0)
            keys = [Key(float(t), float(x), "linear") for t, x in zip(times, v, strict=True)]
            channels[(f"j{k}", dof)] = Channel(keys)
    act = KeyframeAction("motion", loop="repeat", channels=channels, skeleton=scene.skeleton)
    return scene, act


def run(sec: Section) -> None:
    try:
        import varteng
        from varteng.interop.gltf import export
        from varteng.interop.gltf.rig import clear_cache
    except ImportError as e:
        for key, label, target in (("gltf.import", "import 30k-tri 65-joint character + 10 s animation", "<= 300"),
                                   ("gltf.export", "export humanoid walk", "<= 100")):
            sec.missing(key, label, "ms", f"glTF not available ({e}; the [gltf] extra)", target=target)
        return
    runs = sec.runs(15, 5)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "character.glb"
        scene, act = character()
        export(scene, [act], path, fps=30)

        def load():
            clear_cache()
            sc = varteng.load_scene(path)
            return varteng.load_action(path, sc)

        got = load()
        tris = sum(p.n_triangles for n in varteng.load_scene(path).walk() if getattr(n, "data", None) is not None
                   and n.kind == "gltfmesh" for p in n.data.pieces)
        sec.add("gltf.import", f"import {tris:,}-triangle {scene.skeleton.n_joints}-joint character + "
                f"{got.length:g} s animation (scene + action, file read)", "ms", measure(load, runs, warmup=1), 1e3,
                target="<= 300")
        hum = varteng.humanoid()
        walk = varteng.walk_action(hum)
        out = Path(tmp) / "walk.glb"
        sec.add("gltf.export", "export the humanoid walk to .glb (30 fps)", "ms",
                measure(lambda: export(hum, [walk], out), runs, warmup=1), 1e3, target="<= 100")
    _render(sec)


def _render(sec: Section) -> None:
    try:
        from varteng.render.context import Offscreen
        surf = Offscreen((640, 480))
    except Exception as e:  # noqa: BLE001 - no EGL here: say so and go on
        sec.missing("gltf.render.ratio", "skinned rendering vs bare loop", "×", f"no offscreen GL ({e})",
                    target=">= 0.8")
        return
    try:
        scene, act = character(n_joints=65, triangles=10_000, seconds=1.0)
        repeats, frames = sec.runs(5, 3), sec.runs(40, 15)
        vp = _camera(surf, scene, 100)
        ours, bare = [], []
        for _ in range(repeats):  # interleaved: the load of a shared machine moves both alike
            ours.append(_varteng_fps(surf, scene, 100, frames))
            bare.append(_bare_fps(surf, scene, 100, frames, vp))
        ours, bare = summarise(ours), summarise(bare)
        tris = sum(p.n_triangles for p in scene.roots[-1].data.pieces)
        sec.add("gltf.render.fps", f"render 100 skinned characters of {tris:,} triangles (varteng renderer)",
                "fps", value=ours.median)
        f = sec.figures[-1]
        f.min, f.max, f.runs = ours.min, ours.max, ours.runs
        sec.add("gltf.render.bare", "bare instanced moderngl loop, same skinned triangles and shader", "fps",
                value=bare.median)
        f = sec.figures[-1]
        f.min, f.max, f.runs = bare.min, bare.max, bare.runs
        sec.add("gltf.render.ratio", "skinned rendering: varteng / bare loop frame rate", "×",
                value=ours.median / bare.median, target=">= 0.8")
    finally:
        surf.release()


def _poses(scene, n):
    sk = scene.skeleton
    rng = np.random.default_rng(0)
    return sk.forward(rng.uniform(0.45, 0.55, (n, sk.n_dofs)).astype(np.float32))


def _camera(surf, scene, n) -> np.ndarray:
    """The view-projection (4, 4) the renderer frames ``n`` bodies of ``scene`` with: the bare
    loop draws through it too, so both rasterise the same pixels."""
    from varteng.render import Renderer

    r = Renderer(surf.ctx, scene)
    r.draw(_poses(scene, n), surf.fbo)
    vp = np.array(r.view_proj, dtype=np.float64)
    r.release()
    return vp


def _varteng_fps(surf, scene, n, frames) -> float:
    from varteng.render import Renderer

    r = Renderer(surf.ctx, scene)
    world = _poses(scene, n)
    r.draw(world, surf.fbo)
    surf.ctx.finish()
    t0 = time.perf_counter()
    for _ in range(frames):
        r.draw(world, surf.fbo)
    surf.ctx.finish()
    dt = time.perf_counter() - t0
    r.release()
    return frames / dt


def _bare_fps(surf, scene, n, frames, view_proj: np.ndarray) -> float:
    """The same skinned triangles with the same shader through the renderer's camera
    ``view_proj``: one matrix-texture upload and one instanced draw a frame, nothing else (no
    floor, shadows, culling or levels of detail)."""
    import math

    import moderngl

    from varteng.render import glmath
    from varteng.render.programs import load_program
    from varteng.scene.skin import skin_binds

    ctx = surf.ctx
    ctx.__enter__()
    sk = scene.skeleton
    data = scene.roots[-1].data
    piece = data.pieces[0]
    slots, bind = skin_binds(data, sk)
    prog = load_program(ctx, "skinned")
    v = np.zeros(len(piece.positions), dtype=[("p", "f4", 3), ("n", "f4", 3), ("uv", "f4", 2), ("j", "i4", 4),
                                              ("b", "i4", 4), ("w", "f4", 4)])
    v["p"], v["n"], v["j"], v["b"], v["w"] = (piece.positions, piece.normals, slots[piece.joints], piece.joints,
                                              piece.weights)
    vbo, ibo = ctx.buffer(v.tobytes()), ctx.buffer(piece.indices.astype(np.uint32).tobytes())
    inst = ctx.buffer(np.arange(n, dtype=np.int32).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f 2f 4i 4i 4f", "in_pos", "in_norm", "in_uv", "in_joints", "in_binds",
                                   "in_weights"), (inst, "1i/i", "in_body")], index_buffer=ibo, index_element_size=4)
    J = sk.n_joints + 1
    world = _poses(scene, n)
    rows = math.ceil(n * J * 4 / 1024)
    staging = np.zeros((rows * 1024 * 4,), np.float32)
    mats = staging[: n * J * 16].reshape(n, J, 4, 4)
    tex = ctx.texture((1024, rows), 4, dtype="f4")
    brows = math.ceil(len(bind) * 4 / 1024)
    bst = np.zeros((brows * 1024 * 4,), np.float32)
    glmath.columns_into(bst[: len(bind) * 16].reshape(-1, 4, 4), bind)
    btex = ctx.texture((1024, brows), 4, bst.tobytes(), dtype="f4")
    for t in (tex, btex):
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
    prog["u_mats"].value, prog["u_binds"].value, prog["u_slots"].value = 0, 1, J
    prog["u_viewproj"].write(glmath.to_gl(view_proj))
    prog["u_n_lights"].value = 0
    prog["u_color"].value = (0.8, 0.7, 0.6, 1.0)
    prog["u_has_tex"].value = 0
    ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)

    def frame():
        glmath.columns_into(mats[:, : J - 1], world)
        tex.write(staging)
        surf.fbo.use()
        surf.fbo.clear(0.8, 0.8, 0.8, 1.0)
        tex.use(0)
        btex.use(1)
        vao.render(moderngl.TRIANGLES, instances=n)

    frame()
    ctx.finish()
    t0 = time.perf_counter()
    for _ in range(frames):
        frame()
    ctx.finish()
    dt = time.perf_counter() - t0
    for o in (vao, vbo, ibo, inst, tex, btex, prog):
        o.release()
    return frames / dt
