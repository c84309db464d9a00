"""Rendering speed, for ``varteng bench`` and for the README's figures.

:func:`render_fps` renders humanoids on a square grid one metre apart with the default framing,
offscreen, counting the per-frame matrix upload and the read-back of the pixels. :func:`bare_fps`
is the floor figure: a bare instanced moderngl loop drawing the same triangle count with no
texture fetch, lighting or read-back beyond one pixel, to compare the renderer against.
"""

from __future__ import annotations

import time

import numpy as np

from ..scene import humanoid
from .context import Offscreen


def _poses(sk, n: int, frames: int) -> np.ndarray:
    """World matrices (frames, n, J, 4, 4) float32 of rest poses with a swinging leg and arm, so
    every frame uploads different matrices."""
    rest = sk.rest_pose().astype(np.float32)
    t = np.linspace(0, 2 * np.pi, frames, endpoint=False, dtype=np.float32)
    phase = np.random.default_rng(0).uniform(0, 2 * np.pi, n).astype(np.float32)
    pose = np.broadcast_to(rest, (frames, n, sk.n_dofs)).copy()
    for name, amp in (("L_thighJoint.FLEX", 0.15), ("R_thighJoint.FLEX", -0.15), ("L_armJoint.FLEX", 0.1)):
        if name in sk.dof_names:
            d = sk.dof_by_name(name)
            pose[..., d] = np.clip(rest[d] + amp * np.sin(t[:, None] + phase), 0, 1)
    return sk.forward(pose)


def render_fps(n_bodies: int, size: tuple[int, int] = (640, 480), frames: int = 60, warmup: int = 3,
               lod: bool = True, skeleton: bool = False, surface: Offscreen | None = None) -> dict:
    """Frames per second drawing ``n_bodies`` humanoids (matrix upload + draw + read-back).

    Returns ``dict(fps, ms, draw_calls, triangles, lod, culled, bodies, size)``; ``ms`` is the mean
    milliseconds a frame, ``triangles`` those of the last frame, ``lod`` its (full, low) body counts.
    """
    from .renderer import Renderer

    scene = humanoid()
    worlds = _poses(scene.skeleton, n_bodies, max(frames, 1))
    own = surface is None
    surf = surface or Offscreen(size)
    try:
        r = Renderer(surf.ctx, scene, lod=lod, skeleton=skeleton)
        for k in range(warmup):
            r.draw(worlds[k % len(worlds)], surf.fbo)
            surf.read()
        t0 = time.perf_counter()
        for k in range(frames):
            r.draw(worlds[k % len(worlds)], surf.fbo)
            surf.read()
        dt = time.perf_counter() - t0
        st = r.stats
        r.release()
    finally:
        if own:
            surf.release()
    return {"fps": frames / dt, "ms": 1000 * dt / frames, "draw_calls": st.draw_calls,
            "triangles": st.triangles, "lod": st.lod, "culled": st.culled, "bodies": n_bodies,
            "size": tuple(size)}


BARE_VS = """#version 330
in vec3 in_pos; in vec3 in_off;
uniform mat4 u_vp;
void main() { gl_Position = u_vp * vec4(in_pos * 0.3 + in_off, 1.0); }
"""
BARE_FS = """#version 330
out vec4 f; void main() { f = vec4(0.6, 0.6, 0.7, 1.0); }
"""


def bare_fps(n_instances: int, triangles_each: int = 512, size: tuple[int, int] = (640, 480),
             frames: int = 60) -> dict:
    """The floor figure: a bare instanced moderngl loop, ``n_instances`` copies of a sphere of about
    ``triangles_each`` triangles on the same grid and framing, one draw call, reading back the
    frame. Returns ``dict(fps, ms, triangles)``."""
    from . import glmath
    from .camera import OrbitCamera
    from .meshes import unit_sphere
    from .renderer import grid_placement

    stacks = max(2, int(round(np.sqrt(triangles_each / 4))))
    slices = max(3, int(round(triangles_each / (2 * (stacks - 1)))))
    sh = unit_sphere(slices, stacks)
    surf = Offscreen(size)
    ctx = surf.ctx
    try:
        prog = ctx.program(vertex_shader=BARE_VS, fragment_shader=BARE_FS)
        vbo = ctx.buffer(sh.positions.astype(np.float32).tobytes())
        ibo = ctx.buffer(sh.indices.tobytes())
        P = grid_placement(n_instances)
        off = (P[:, :3, 3] + [0.0, 0.9, 0.0]).astype(np.float32)
        inst = ctx.buffer(off.tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f", "in_pos"), (inst, "3f/i", "in_off")], index_buffer=ibo,
                               index_element_size=4)
        cam = OrbitCamera()
        lo, hi = off.min(0) - 0.9, off.max(0) + 0.9
        cam.frame(lo, hi, size[0] / size[1])
        proj = cam.projection(size[0] / size[1], float(np.linalg.norm(hi - lo)))
        prog["u_vp"].write(glmath.to_gl(proj @ cam.view()))
        ctx.enable(0x0B71 | 0x0B44)  # DEPTH_TEST | CULL_FACE
        surf.fbo.use()

        def frame():
            surf.fbo.clear(0.8, 0.8, 0.8, 1.0, depth=1.0)
            inst.write(off.tobytes())
            vao.render(instances=n_instances)
            surf.read()

        for _ in range(3):
            frame()
        t0 = time.perf_counter()
        for _ in range(frames):
            frame()
        dt = time.perf_counter() - t0
        for o in (vao, inst, ibo, vbo, prog):
            o.release()
    finally:
        surf.release()
    return {"fps": frames / dt, "ms": 1000 * dt / frames, "triangles": int(len(sh.indices)) * n_instances}


def main() -> None:
    """``python -m varteng.render.bench``: the renderer's figures at 640×480 and the floor loop."""
    print(f"{'bodies':>7} {'fps':>8} {'ms':>7} {'draw calls':>10} {'triangles':>10}  lod (full, mid, low)")
    for n, frames in ((1, 300), (100, 60), (1000, 30)):
        r = render_fps(n, frames=frames)
        print(f"{n:>7} {r['fps']:8.1f} {r['ms']:7.2f} {r['draw_calls']:>10} {r['triangles']:>10}  {r['lod']}")
    b = bare_fps(1000, 512, frames=30)
    rate = b["triangles"] / b["ms"] / 1e3
    print(f"bare instanced loop, 1000 × 512 triangles: {b['fps']:.1f} fps ({rate:.1f} M triangles/s)")


if __name__ == "__main__":
    main()
