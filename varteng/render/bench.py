"""Rendering speed, for ``varteng bench`` and for the README's figures.

:func:`render_fps` renders humanoids on a square grid one metre apart with the default framing,
offscreen at 640×480, each frame uploading new joint matrices, drawing, and reading the whole
frame back (:meth:`Offscreen.read`).

:func:`floor_fps` is the floor that figure is measured against: a bare instanced moderngl loop
drawing **the same body meshes at the same levels of detail** (each body at the level the
renderer chose for it), with the same camera, the same per-frame matrix upload into a texture and
the same full read-back, but a flat shader (position only: no lighting, no selection) and nothing
else: no floor grid, no shadows, no culling or sorting, no Python camera work. :func:`paired`
measures both in alternating runs of one process, so their ratio holds on a busy machine.

:func:`capture_fps` times a 4 s 640×480 MP4 capture of the walk, the path ``varteng render
-o out.mp4`` takes (ticks, draws, read-back and the video writer).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import moderngl
import numpy as np

from ..scene import humanoid
from .context import Offscreen

FLOOR_VS = """#version 330
in vec3 in_pos;
in int in_joint;
in int in_body;
uniform sampler2D u_mats;
uniform int u_slots;
uniform mat4 u_viewproj;
void main() {
    int t = (in_body * u_slots + in_joint) * 4;
    ivec2 p = ivec2(t & 1023, t >> 10);
    mat4 M = mat4(texelFetch(u_mats, p, 0), texelFetch(u_mats, p + ivec2(1, 0), 0),
                  texelFetch(u_mats, p + ivec2(2, 0), 0), texelFetch(u_mats, p + ivec2(3, 0), 0));
    gl_Position = u_viewproj * (M * vec4(in_pos, 1.0));
}
"""
FLOOR_FS = """#version 330
out vec4 f_color;
void main() { f_color = vec4(0.6, 0.6, 0.7, 1.0); }
"""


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


class FloorLoop:
    """The floor figure's loop for ``renderer`` (a :class:`Renderer` that has drawn a frame): its
    meshes with only position and matrix slot (16 bytes a vertex), one instanced draw per level of
    detail of the bodies the renderer drew there, its camera, a matrix texture like its own."""

    def __init__(self, renderer, surface: Offscreen):
        self.surface = surface
        ctx = self.ctx = surface.ctx
        ctx.__enter__()
        n, slots = renderer.n_bodies, renderer.slots
        self.n_joints, self.placement = renderer.n_joints, renderer.placement
        self.prog = ctx.program(vertex_shader=FLOOR_VS, fragment_shader=FLOOR_FS)
        self.prog["u_slots"].value = slots
        self.prog["u_mats"].value = 0
        self.prog["u_viewproj"].write(np.ascontiguousarray(renderer.view_proj.T, dtype=np.float32))
        rows = -(-n * slots * 4 // 1024)
        self.staging_flat = np.zeros(rows * 1024 * 4, np.float32)
        self.staging = self.staging_flat[: n * slots * 16].reshape(n, slots, 4, 4)
        self.staging[:, renderer.n_joints] = np.swapaxes(self.placement, 1, 2)
        self.tex = ctx.texture((1024, rows), 4, dtype="f4")
        self.tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.objs: list = [self.prog, self.tex]
        self.draws = []
        for mesh, ids in zip(renderer.meshes, renderer.levels, strict=True):
            if len(ids) == 0 or mesh.n_triangles == 0:
                continue
            v = np.zeros(len(mesh.positions), dtype=[("p", "f4", 3), ("j", "i4")])
            v["p"], v["j"] = mesh.positions, mesh.joints
            vbo, ibo = ctx.buffer(v.tobytes()), ctx.buffer(mesh.indices.astype(np.uint32).tobytes())
            inst = ctx.buffer(np.asarray(ids, np.int32).tobytes())
            vao = ctx.vertex_array(self.prog, [(vbo, "3f 1i", "in_pos", "in_joint"), (inst, "1i/i", "in_body")],
                                   index_buffer=ibo, index_element_size=4)
            self.objs += [vbo, ibo, inst, vao]
            self.draws.append((vao, len(ids)))

    @property
    def draw_calls(self) -> int:
        return len(self.draws)

    def frame(self, world: np.ndarray) -> np.ndarray:
        """Upload ``world`` (n, J, 4, 4), draw, read the frame back (H, W, 3) uint8."""
        ctx, fbo = self.ctx, self.surface.fbo
        ctx.__enter__()
        J, st = self.n_joints, self.staging
        np.copyto(st[:, :J], np.swapaxes(world, -1, -2), casting="same_kind")
        st[:, :J, 3, :3] += self.placement[:, None, :3, 3]  # the grid: translations only
        self.tex.write(self.staging_flat)
        fbo.use()
        fbo.clear(0.8, 0.83, 0.87, 1.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.disable(moderngl.BLEND)
        self.tex.use(0)
        for vao, k in self.draws:
            vao.render(moderngl.TRIANGLES, instances=k)
        return self.surface.read()

    def release(self) -> None:
        self.ctx.__enter__()
        for o in self.objs:
            o.release()
        self.objs = []


def _timed(step, worlds, frames: int, cpu: list | None = None) -> float:
    """Frames/s of ``step`` over ``frames`` frames; appends to ``cpu`` the process CPU seconds a
    frame (every thread: llvmpipe's rasteriser threads too)."""
    c0, t0 = time.process_time(), time.perf_counter()
    for k in range(frames):
        step(worlds[k % len(worlds)])
    dt = time.perf_counter() - t0
    if cpu is not None:
        cpu.append((time.process_time() - c0) / frames)
    return frames / dt


def paired(n_bodies: int, size: tuple[int, int] = (640, 480), frames: int = 60, repeats: int = 5,
           lod: bool = True, surface: Offscreen | None = None) -> dict:
    """The renderer and its floor loop for ``n_bodies`` humanoids, timed in ``repeats`` alternating
    runs of ``frames`` frames each (upload + draw + full read-back).

    Returns ``dict(bodies, fps, floor_fps, ratio, draw_calls, floor_draw_calls, triangles, lod,
    culled, fps_runs, floor_runs, ratio_runs, cpu_ms, floor_cpu_ms, cpu_ratio, cpu_ratio_runs)``:
    ``fps`` and ``floor_fps`` medians, ``ratio`` the median of the per-pair ratios renderer ÷
    floor (each pair measured back to back); ``cpu_ms`` and ``floor_cpu_ms`` the median process
    CPU milliseconds a frame (all threads) and ``cpu_ratio`` the median per-pair floor CPU ÷
    renderer CPU: the work a frame costs, which a busy machine moves far less than the time.
    """
    from .renderer import Renderer

    scene = humanoid()
    worlds = _poses(scene.skeleton, n_bodies, max(frames, 1))
    own = surface is None
    surf = surface or Offscreen(size)
    r = floor = None
    try:
        r = Renderer(surf.ctx, scene, lod=lod)
        r.draw(worlds[0], surf.fbo)  # the camera, the levels of detail the floor reuses
        floor = FloorLoop(r, surf)

        def rend(w):
            r.draw(w, surf.fbo)
            surf.read()

        for k in range(3):  # warm up both (and let the renderer cache what stays the same)
            rend(worlds[k % len(worlds)])
            floor.frame(worlds[k % len(worlds)])
        fps, ffps, cpu, fcpu = [], [], [], []
        for _ in range(max(repeats, 1)):
            fps.append(_timed(rend, worlds, frames, cpu))
            ffps.append(_timed(floor.frame, worlds, frames, fcpu))
        st = r.stats
        ratios = [a / b for a, b in zip(fps, ffps, strict=True)]
        cpu_ratios = [b / max(a, 1e-12) for a, b in zip(cpu, fcpu, strict=True)]
        return {"bodies": n_bodies, "fps": float(np.median(fps)), "floor_fps": float(np.median(ffps)),
                "ratio": float(np.median(ratios)), "draw_calls": st.draw_calls,
                "floor_draw_calls": floor.draw_calls, "triangles": st.triangles, "lod": tuple(st.lod),
                "culled": st.culled, "floor_cached": st.floor_cached, "fps_runs": fps, "floor_runs": ffps,
                "ratio_runs": ratios, "cpu_ms": 1e3 * float(np.median(cpu)),
                "floor_cpu_ms": 1e3 * float(np.median(fcpu)), "cpu_ratio": float(np.median(cpu_ratios)),
                "cpu_ratio_runs": cpu_ratios}
    finally:
        if floor is not None:
            floor.release()
        if r is not None:
            r.release()
        if own:
            surf.release()


def render_fps(n_bodies: int, size: tuple[int, int] = (640, 480), frames: int = 60, warmup: int = 3,
               lod: bool = True, skeleton: bool = False, surface: Offscreen | None = None) -> dict:
    """Frames per second drawing ``n_bodies`` humanoids (matrix upload + draw + full read-back).

    Returns ``dict(fps, ms, draw_calls, triangles, lod, culled, bodies, size)``; ``ms`` is the mean
    milliseconds a frame, ``triangles`` those of the last frame, ``lod`` its (full, mid, low) counts.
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


def capture_fps(seconds: float = 4.0, size: tuple[int, int] = (640, 480), fps: float = 30.0,
                out: str | Path | None = None, pipelined: bool = True) -> dict:
    """Frames per second of an MP4 capture of the built-in walk, ``seconds`` long at ``fps``
    (what ``varteng render -o out.mp4`` does after loading: tick, draw, read back, encode), timed
    from the first frame until the file is closed. ``pipelined=False`` reads each frame right
    after drawing it and encodes on the calling thread (the path before pixel buffers and the
    writer thread). Returns ``dict(fps, frames, seconds)``."""
    from ..commands.render import frames as render_frames
    from ..commands.render import make_player, video_ticks
    from ..runtime import walk_action
    from .capture import write_video
    from .renderer import Renderer

    scene = humanoid()
    player = make_player(scene, [walk_action(scene)], 1)
    ticks = video_ticks(seconds, fps, float(player.rate))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(out) if out is not None else Path(tmp) / "capture.mp4"
        with Offscreen(size) as surf:
            r = Renderer(surf.ctx, scene)
            t0 = time.perf_counter()
            n = write_video(path, render_frames(player, r, surf, ticks, pipelined=pipelined), fps,
                            total=len(ticks), progress=False, threaded=pipelined,
                            preset="superfast" if pipelined else "medium")
            dt = time.perf_counter() - t0
            r.release()
    return {"fps": n / dt, "frames": n, "seconds": dt}


def main() -> None:
    """``python -m varteng.render.bench``: the renderer beside its floor at 640×480."""
    print(f"{'bodies':>7} {'fps':>8} {'floor':>8} {'ratio':>6} {'draw calls':>10} {'triangles':>10}  lod")
    for n, frames in ((1, 200), (100, 40), (1000, 20)):
        p = paired(n, frames=frames, repeats=3)
        print(f"{n:>7} {p['fps']:8.1f} {p['floor_fps']:8.1f} {p['ratio']:6.2f} {p['draw_calls']:>10} "
              f"{p['triangles']:>10}  {p['lod']}")
    c, s = capture_fps(), capture_fps(pipelined=False)
    print(f"capture 4 s 640x480 MP4: {c['fps']:.1f} frames/s pipelined, {s['fps']:.1f} without")


if __name__ == "__main__":
    main()
