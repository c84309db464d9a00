"""Rendering one labelled frame: the bodies posed by their actions, the RGB image and the id + depth
labels (one draw into two render targets), keypoints with visibility, and the label record of
``labels.jsonl``.

:class:`Library` loads what a spec names (scenes, actions compiled once per scene) and checks
that it fits together — every action on every scene, the camera never inside a body — naming the
spec key of a problem; :class:`FrameRenderer` owns one EGL context for its life (one per worker)
and turns a :class:`~varteng.dataset.draws.FrameSetup` into a :class:`Frame`.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import VartengError
from .draws import FrameSetup
from .spec import Spec, spec_error

MIN_PART_RADIUS = 0.02  # metres: the radius of a joint without shapes of its own
SLANT = 1.5  # a ray through a pivot leaves a cylinder seen at a slant up to ~this many radii away
LIMB_MARGIN = 1.25  # limbs reach beyond the rest pose's bounding sphere by up to this factor
POSE_AHEAD = 2  # frames posed ahead by FrameRenderer.frames' posing thread


class _Compiled:
    """An action compiled once for one skeleton; the player asks it for its clip."""

    def __init__(self, action, skeleton):
        self.action = action
        self.skeleton = skeleton
        self.clip = action.compile(skeleton)

    def compile(self, skeleton):
        return self.clip if skeleton is self.skeleton else self.action.compile(skeleton)


@dataclass
class SceneInfo:
    """One scene of a spec: ``scene``, its ``actions`` (a :class:`_Compiled` per spec action, None
    for ``rest``), per joint ``part_radius`` (metres: the largest shape of the joint or its
    parent, the depth tolerance of its keypoint), ``pivot_dofs`` (each joint's first DOF or -1)
    and the rest pose's bounding sphere (``centre``, ``radius``, metres)."""

    scene: Any
    actions: list
    part_radius: np.ndarray
    centre: np.ndarray
    radius: float


def _load_scene(spec: Spec, i: int):
    from ..scene import humanoid, load_scene

    src = spec.scenes[i].source
    try:
        return humanoid() if src == "humanoid" else load_scene(src)
    except VartengError as e:
        raise spec_error(spec, f"scenes[{i}].file", str(e)) from None


def _load_action(spec: Spec, k: int, scene):
    from ..runtime import load_action, walk_action

    a = spec.actions[k]
    try:
        if a.name == "rest":
            return None
        action = walk_action(scene) if a.name == "walk" else load_action(a.path, scene)
        return _Compiled(action, scene.skeleton)
    except VartengError as e:
        key = f"actions[{k}].name" if a.name else f"actions[{k}].file"
        raise spec_error(spec, key, str(e)) from None


def part_radius(skeleton) -> np.ndarray:
    """(J,) metres: how deep inside the body each joint's pivot may lie along a viewing ray, the
    depth tolerance of its keypoint: :data:`SLANT` × the largest radius of the spheres and
    cylinders moved by the joint or by its parent (the pivot sits inside one of them)."""
    J = skeleton.n_joints
    own = np.full(J, MIN_PART_RADIUS)
    for a in skeleton.attachments:
        r = getattr(a.node, "radius", None)
        if a.joint >= 0 and r is not None:
            own[a.joint] = max(own[a.joint], float(r))
    par = np.where(skeleton.parent >= 0, skeleton.parent, np.arange(J))
    return SLANT * np.maximum(own, own[par])


def _bounds(skeleton) -> tuple[np.ndarray, float]:
    from ..render.meshes import build_body, world_points

    mesh = build_body(skeleton)
    rest = skeleton.forward(skeleton.rest_pose()) if skeleton.n_joints else np.zeros((0, 4, 4))
    pts = world_points(mesh, np.concatenate([rest, np.eye(4)[None]])) if len(mesh.positions) else np.zeros((1, 3))
    lo, hi = pts.min(0), pts.max(0)
    c = (lo + hi) / 2
    return c, max(float(np.linalg.norm(pts - c, axis=1).max()), 1e-3)


class Library:
    """The scenes and actions of ``spec``, loaded and checked (see the module doc)."""

    def __init__(self, spec: Spec):
        self.spec = spec
        self.scenes: list[SceneInfo] = []
        top = 0  # the largest mask id a frame can hold
        for i in range(len(spec.scenes)):
            scene = _load_scene(spec, i)
            sk = scene.skeleton
            slots = sk.n_joints + 1
            if spec.bodies[1] * slots + 1 > 65535:
                raise spec_error(spec, "bodies.count", f"{spec.bodies[1]} bodies of {sk.n_joints} joints do not "
                                 "fit the 16-bit mask")
            actions = [_load_action(spec, k, scene) for k in range(len(spec.actions))]
            centre, radius = _bounds(sk)
            self.scenes.append(SceneInfo(scene, actions, part_radius(sk), centre, radius))
            top = max(top, spec.bodies[1] * slots)
        #: bits of the dataset's mask PNGs: 8 when every id fits (the humanoid's 17 ids a body: up
        #: to 15 bodies), else 16; fixed by the spec, so every frame of a dataset has the same kind
        self.mask_bits = 8 if top <= 255 else 16
        self._check_camera()

    def _check_camera(self) -> None:
        """The nearest camera must stay outside every body's bounding sphere (with room for limbs)."""
        spec, cam = self.spec, self.spec.camera
        look = np.asarray(cam.look_at)
        reach = 0.0
        for s in self.scenes:
            # a body's sphere centre is at most placement_radius from the origin horizontally
            c = s.centre.copy()
            off = np.array([c[0], 0.0, c[2]])
            horiz = spec.placement_radius + float(np.linalg.norm(off))
            gap = math.hypot(horiz + math.hypot(look[0], look[2]), c[1] - look[1])
            reach = max(reach, gap + s.radius * LIMB_MARGIN + cam.look_at_jitter * math.sqrt(3))
        if cam.distance[0] <= reach:
            raise spec_error(spec, "camera.distance",
                             f"the nearest camera ({cam.distance[0]:g} m from the look-at point) can be inside a "
                             f"body: bodies reach {reach:.2f} m from it (bodies.radius, the body's size and "
                             "camera.look_at_jitter); keep the distance above that")


class Frame:
    """One rendered frame: ``rgb`` (H, W, 3) uint8, ``depth`` (H, W) uint16 (units of
    ``depth_scale`` metres, 0 where no body is), ``mask`` (H, W) uint16 ids, ``label`` the JSON
    record of ``labels.jsonl``, ``mask_bits`` the bits of its mask PNG (8 when the spec's ids
    fit, :attr:`Library.mask_bits`). The images are read-only views of what was read back (top
    row first); copy one to change it.

    ``label`` may be given as a function of no arguments that computes the record: it is then
    called once, by the first to read :attr:`label` (:meth:`FrameRenderer.frames` leaves the
    labels to the threads that write the files)."""

    __slots__ = ("rgb", "depth", "mask", "_label", "mask_bits")

    def __init__(self, rgb: np.ndarray, depth: np.ndarray, mask: np.ndarray,
                 label: dict[str, Any] | Callable[[], dict[str, Any]], mask_bits: int = 16):
        self.rgb, self.depth, self.mask, self.mask_bits = rgb, depth, mask, mask_bits
        self._label = label

    @property
    def label(self) -> dict[str, Any]:
        if callable(self._label):
            self._label = self._label()
        return self._label


def keypoints(K: np.ndarray, joints_camera: np.ndarray, depth: np.ndarray, tolerance: np.ndarray,
              depth_scale: float = 1.0) -> np.ndarray:
    """(n, J, 3) ``[u, v, visibility]``: pixel coordinates (OpenCV, pixel centres at integers) of
    camera-space joints (n, J, 3), visibility 2 where the joint is in the image and no surface of
    ``depth`` (H, W) (units of ``depth_scale`` metres, 0: none) lies more than its ``tolerance``
    (J,) metres in front of it, 1 in the image but hidden, 0 outside the image or behind the
    camera (COCO's convention)."""
    from ..render.labels import project

    h, w = depth.shape
    uv = project(K, joints_camera)
    z = joints_camera[..., 2]
    ui, vi = np.rint(uv[..., 0]), np.rint(uv[..., 1])
    inside = (z > 0) & (ui >= 0) & (ui < w) & (vi >= 0) & (vi < h)
    d = depth[np.where(inside, vi, 0).astype(np.intp), np.where(inside, ui, 0).astype(np.intp)] * depth_scale
    seen = (d == 0) | (d >= z - tolerance)
    vis = np.where(inside, np.where(seen, 2, 1), 0)
    return np.concatenate([uv, vis[..., None].astype(np.float64)], axis=-1)


class FrameRenderer:
    """Renders frames of ``spec`` with one EGL context (made here, kept for the object's life).

    ``device``: the EGL device index (GPU machines; None takes the default, llvmpipe here).
    """

    def __init__(self, spec: Spec, device: int | None = None, library: Library | None = None):
        import moderngl

        from ..render.context import check_size, create_egl_context

        self.spec = spec
        self.library = library or Library(spec)
        self.size = spec.camera.resolution
        if device is None:
            ctx = create_egl_context()
        else:
            try:
                ctx = moderngl.create_context(standalone=True, backend="egl", require=330, device_index=int(device))
            except Exception as e:
                raise VartengError(f"cannot open EGL device {device} ({e})") from None
        self.ctx = ctx
        ctx.__enter__()
        # one framebuffer, two colour targets: the image (RGBA8) and the labels (RG16UI: the mask
        # id and the camera depth in units of depth_scale, the 16-bit values the PNGs hold), filled
        # by one draw of the bodies (Renderer(labels=True))
        size = check_size(self.size)
        self._objs = [ctx.renderbuffer(size, 4), ctx.renderbuffer(size, 2, dtype="u2"), ctx.depth_renderbuffer(size)]
        self.fbo = ctx.framebuffer(self._objs[:2], self._objs[2])
        self._objs.append(self.fbo)
        #: bits of the mask PNGs (:attr:`Library.mask_bits`)
        self.mask_bits = self.library.mask_bits
        self._views: dict[int, tuple] = {}
        self.timings: dict[str, float] = {}
        self.cpu_timings: dict[str, float] = {}
        self._draw_time = (0.0, 0.0, 0.0, 0.0)  # wall, CPU: the draw calls; wall, CPU: the raster wait
        from ..render import glcalls

        self._finish = glcalls.function("glFinish", [])

    def _view(self, i: int):
        got = self._views.get(i)
        if got is None:
            from ..render import Renderer
            from ..scene.model import Light

            scene = self.library.scenes[i].scene
            for n in scene.walk():  # the spec's lighting replaces the scene file's
                if isinstance(n, Light):
                    n.enabled = False
            key, fill = Light(description="dataset key"), Light(description="dataset fill")
            scene.roots += [key, fill]
            r = Renderer(self.ctx, scene, lod=False, labels=True)
            r.depth_unit = self.spec.depth_scale
            got = (r, key, fill)
            self._views[i] = got
        return got

    def _pose(self, setup: FrameSetup, info: SceneInfo) -> tuple[np.ndarray, np.ndarray, list]:
        """Each body's root transform (n, 4, 4: its placement, ``Player.set_root``, times the root
        motion of its actions), its world matrices below the root (n, J, 4, 4), and its action
        records. One fresh player a body, so nothing carries over from another frame."""
        from ..runtime import Player

        spec = self.spec
        sk = info.scene.skeleton
        roots, worlds, records = [], [], []
        for b, body in enumerate(setup.bodies):
            seed = int(np.random.SeedSequence([spec.seed, 3, setup.index, b]).generate_state(1)[0])
            # the runtime's numpy stages (its tested reference): for one body the JIT tick's set-up
            # (its clip mix, rebuilt for every new player) costs more than it saves (pose 1.60 →
            # 1.41 ms of CPU a frame, 4 interleaved rounds of 200 frames, 2026-12-15)
            p = Player(info.scene, rate=spec.rate, seed=seed, jit=False)
            p.set_root((body.position[0], 0.0, body.position[1]), yaw=body.heading)
            rec = []
            played = False
            for k, (a, w) in enumerate(body.actions):
                compiled = info.actions[a]
                speed = spec.actions[a].speed
                entry = {"name": spec.actions[a].label, "weight": w, "time": body.time * speed}
                if compiled is not None:
                    # a second action takes what the first left: weight 1 gives it its share w
                    weight = 1.0 if (k > 0 and played) else w
                    h = p.play(compiled, weight=weight, speed=speed, offset=-body.time)
                    entry["time"] = float(h.time)
                    played = True
                rec.append(entry)
            roots.append(np.array(p.root))
            worlds.append(np.array(p.local_world) if sk.n_joints else np.zeros((0, 4, 4)))
            records.append(rec)
        return np.stack(roots), np.stack(worlds), records

    def render(self, setup: FrameSetup) -> Frame:
        """Draw ``setup`` and compute its labels. :attr:`timings` then holds the seconds of each
        stage of this frame: ``pose`` (players, FK), ``draw`` (the draw calls of the one draw of
        image and labels: vertex shading and binning), ``raster`` (``glFlush`` and ``glFinish``:
        llvmpipe rasterises in this thread with ``LP_NUM_THREADS=0``, else this thread waits for
        its threads), ``rgb`` (the image's read-back), ``labels`` (the id + depth target's
        read-back), ``keypoints`` (projection, visibility, the label record);
        :attr:`cpu_timings` the CPU seconds of this thread in the same stages."""
        pc, tc = time.perf_counter, time.thread_time
        t0, c0 = pc(), tc()
        posed = self._posed(setup)
        t1, c1 = pc(), tc()
        self._draw(posed)
        frame = self._collect(posed, lazy=False)
        self.timings["pose"], self.cpu_timings["pose"] = t1 - t0, c1 - c0
        d = self._draw_time
        self.timings["draw"], self.cpu_timings["draw"] = d[0], d[1]
        self.timings["raster"], self.cpu_timings["raster"] = d[2], d[3]
        return frame

    def frames(self, setups: Iterable[FrameSetup]) -> Iterator[Frame]:
        """The frames of ``setups`` in order, each the same as :meth:`render` gives.

        Three threads share a frame's work. A thread of this generator poses the bodies of the
        next :data:`POSE_AHEAD` frames (players, FK: no GL); this thread draws a frame, hands it
        to llvmpipe (``glFlush``) and waits for the rasteriser with Python's lock released
        (``glFinish`` through ctypes; moderngl's read-back waits holding it), so that the posing
        thread and the caller's threads run meanwhile; and each frame's labels (keypoints,
        boxes, the record) are computed by whoever first reads its :attr:`Frame.label` (the
        file writers of :func:`~varteng.dataset.shards.render_shard`). Nothing a frame computes
        depends on another frame or on which thread computes it."""
        from concurrent.futures import ThreadPoolExecutor

        it = iter(setups)
        pool = ThreadPoolExecutor(1, thread_name_prefix="varteng-pose")
        try:
            ahead: deque = deque(pool.submit(self._posed, s) for s in _take(it, POSE_AHEAD))
            while ahead:
                posed = ahead.popleft().result()
                ahead.extend(pool.submit(self._posed, s) for s in _take(it, 1))
                self._draw(posed)
                yield self._collect(posed)
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def _posed(self, setup: FrameSetup) -> tuple:
        """The CPU half before the draw (no GL): each body's pose, and the camera."""
        from ..render import OrbitCamera
        from ..render.labels import fovy_for_focal

        info = self.library.scenes[setup.scene]
        P, world, records = self._pose(setup, info)
        cam = OrbitCamera(target=np.asarray(setup.target, dtype=np.float64), azimuth=setup.azimuth,
                          elevation=setup.elevation, distance=setup.distance,
                          fovy=fovy_for_focal(setup.focal_length, self.spec.camera.sensor_width, self.size))
        return setup, info, P, world, records, cam

    def _draw(self, posed: tuple) -> None:
        """Draw a posed frame, hand it to the rasteriser (``glFlush``) and wait for it
        (``glFinish``), both through ctypes, which releases the interpreter's lock meanwhile
        (moderngl's read-back would wait holding it)."""
        from ..render import glcalls

        pc, tc = time.perf_counter, time.thread_time
        t, c = pc(), tc()
        setup, _, P, world, _, cam = posed
        r, key, fill = self._view(setup.scene)
        self._light(setup, key, fill)
        r.lights_changed()  # the same two lights, new values
        r.background = setup.background
        r.set_placement(P)
        r.camera = cam
        r.draw(world, self.fbo)
        t1, c1 = pc(), tc()
        glcalls.flush()
        if self._finish is not None:
            self._finish()
        self._draw_time = (t1 - t, c1 - c, pc() - t1, tc() - c1)

    def _collect(self, posed: tuple, lazy: bool = True) -> Frame:
        """Read a drawn frame back (waiting for the rasteriser) and compute its labels (``lazy``:
        when :attr:`Frame.label` is first read; else now, timed in :attr:`timings`)."""
        pc, tc = time.perf_counter, time.thread_time
        t1, c1 = pc(), tc()
        setup, info, P, world, records, cam = posed
        w, h = self.size
        fbo = self.fbo
        # RGB: Mesa's conversion from RGBA costs ~0.5 ms here, where taking 3 of 4 channels in the
        # PNG encoder costs ~2 ms (a copy 3 bytes at a time)
        rgb = np.frombuffer(fbo.read(components=3, alignment=1), np.uint8).reshape(h, w, 3)[::-1]
        t2, c2 = pc(), tc()
        # the ids and depths as the 16-bit values the PNGs hold (no conversion), top row first
        raw = fbo.read(components=2, dtype="u2", attachment=1)
        lab = np.frombuffer(raw, np.uint16).reshape(h, w, 2)[::-1]
        ids, depth = lab[..., 0], lab[..., 1]
        # each pixel's id and depth as one 32-bit word, nonzero exactly where a body is (the body
        # draw writes both, id >= 1; nothing else writes the target, cleared to 0): a contiguous
        # array for the boxes' whole-image passes, where the strided ids cost twice as much
        occupied = np.frombuffer(raw, np.uint32).reshape(h, w)[::-1]
        t3, c3 = pc(), tc()
        make = partial(self._label, setup, info, cam, P, world, ids, depth, records, occupied)
        frame = Frame(rgb, depth, ids, make if lazy else make(), self.mask_bits)
        t4, c4 = pc(), tc()
        self.timings = {"pose": 0.0, "rgb": t2 - t1, "labels": t3 - t2, "keypoints": t4 - t3}
        self.cpu_timings = {"pose": 0.0, "rgb": c2 - c1, "labels": c3 - c2, "keypoints": c4 - c3}
        return frame

    @staticmethod
    def _light(setup: FrameSetup, key, fill) -> None:
        az, el = math.radians(setup.light_azimuth), math.radians(setup.light_elevation)
        d = (math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az))
        key.position = d
        key.intensity = setup.light_intensity
        key.ambient_intensity = setup.ambient
        fill.position = (-d[0], 0.35, -d[2])
        fill.intensity = 0.35 * setup.light_intensity
        fill.ambient_intensity = 0.0

    def _label(self, setup, info, cam, P, world, ids, depth, records, occupied=None) -> dict[str, Any]:
        from ..render.labels import intrinsics, world_to_camera

        sk = info.scene.skeleton
        placed = np.matmul(P[:, None], world)
        K = intrinsics(cam, self.size)
        w2c = world_to_camera(cam)
        jw = sk.joint_positions(placed)
        jc = jw @ w2c[:3, :3].T + w2c[:3, 3]
        kp = keypoints(K, jc, depth, info.part_radius, self.spec.depth_scale)
        slots = sk.n_joints + 1
        n = len(placed)
        names = list(sk.joint_names) + [None]
        mask_ids = {str(b * slots + s + 1): [b, names[s]] for b in range(n) for s in range(slots)}
        return {
            "frame": f"{setup.index:06d}",
            "time": setup.time,
            "size": list(self.size),
            "K": K.tolist(),
            "world_to_camera": w2c.tolist(),
            "joints": list(sk.joint_names),
            "keypoints_2d": kp.tolist(),
            "joints_world": jw.tolist(),
            "joints_camera": jc.tolist(),
            "mask_ids": mask_ids,
            "depth_scale": self.spec.depth_scale,
            "actions": records,
            "bodies": [{"root": root.tolist(), "heading": b.heading, "bbox": bb, "area": area}
                       for b, root, (bb, area) in zip(setup.bodies, P, _boxes(ids, slots, n, occupied), strict=True)],
            "scene": setup.scene,
            "camera": {"azimuth": setup.azimuth, "elevation": setup.elevation, "distance": setup.distance,
                       "focal_length": setup.focal_length, "target": list(setup.target)},
        }

    def release(self) -> None:
        self.ctx.__enter__()
        for r, _, _ in self._views.values():
            r.release()
        self._views = {}
        for o in self._objs:
            o.release()
        self._objs = []
        self.ctx.release()


def _take(it: Iterator, n: int) -> list:
    """Up to ``n`` next items of ``it``."""
    out = []
    for _ in range(n):
        item = next(it, None)
        if item is None:
            break
        out.append(item)
    return out


def _boxes(ids: np.ndarray, slots: int, n: int, occupied: np.ndarray | None = None) -> list[tuple[list[int], int]]:
    """Per body: its visible pixels' box [x, y, width, height] (COCO's) and pixel count.
    ``occupied`` (H, W), optional: any array nonzero exactly where ``ids`` is (a contiguous one is
    cheaper to scan than strided ids). One whole-image pass (a row maximum) finds the rows any
    body covers; the rest looks only at that band, then at the box of all bodies."""
    occ = ids if occupied is None else occupied
    empty = ([0, 0, 0, 0], 0)
    ys = np.flatnonzero(occ.max(1))
    if len(ys) == 0:
        return [empty] * n
    band = occ[ys[0]:ys[-1] + 1]
    xs = np.flatnonzero(band.max(0))
    x0, y0 = int(xs[0]), int(ys[0])
    crop = band[:, x0:int(xs[-1]) + 1]
    if n == 1:
        return [([x0, y0, crop.shape[1], crop.shape[0]], int(np.count_nonzero(crop)))]
    lut = np.full(n * slots + 1, -1, np.int16)
    lut[1:] = np.repeat(np.arange(n, dtype=np.int16), slots)
    body = lut[ids[y0:y0 + crop.shape[0], x0:x0 + crop.shape[1]]]
    out = []
    for b in range(n):
        m = body == b
        ys, xs = np.flatnonzero(m.any(1)), np.flatnonzero(m.any(0))
        if len(ys) == 0:
            out.append(empty)
            continue
        out.append(([x0 + int(xs[0]), y0 + int(ys[0]), int(xs[-1] - xs[0] + 1), int(ys[-1] - ys[0] + 1)],
                    int(np.count_nonzero(m[ys[0]:ys[-1] + 1, xs[0]:xs[-1] + 1]))))
    return out


def write_frame(folder: Path, frame: Frame) -> None:
    """The three images of ``frame`` into ``folder`` (``NNNNNN.png``, ``.depth.png``, ``.mask.png``)."""
    from . import png

    stem = frame.label["frame"]
    png.write(folder / f"{stem}.png", frame.rgb)
    png.write(folder / f"{stem}.depth.png", frame.depth)
    png.write(folder / f"{stem}.mask.png", frame.mask, bits=frame.mask_bits)
