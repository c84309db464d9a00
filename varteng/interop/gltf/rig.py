"""The node hierarchy of a glTF file as varteng sees it: names, rest transforms, which nodes
become V-ART joints, and the animation samplers that drive them.

Rules (the README's glTF section repeats them):

- A node's name is its ``name``, or ``node<index>`` when it has none; control characters become
  ``_``. A name already taken by an earlier node (in index order) gets a suffix ``_2``, ``_3``, …
  (the first free one), so every node, and so every V-ART joint, has a unique name.
- The nodes of the default scene (``scene``, else the first of ``scenes``, else every node that
  is nobody's child) are read; a node may have one parent only and the graph may not loop.
- The V-ART joints are the skins' joints and every node an animation rotates or moves. A skin's
  joints must be distinct nodes of one tree of the default scene.
"""

from __future__ import annotations

import os
import re
import threading
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .container import Gltf, finite_time, parse, unit_quaternions
from .rotations import quat_to_matrix

_NO_MATRIX = np.eye(4)
MAX_DEPTH = 400  # nesting of nodes (the scene graph is walked recursively)
INTERPOLATIONS = ("LINEAR", "STEP", "CUBICSPLINE")
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


@dataclass(eq=False)
class NodeInfo:
    """One node: ``t`` (3,), ``r`` (4,) x y z w, ``s`` (3,) its rest TRS; ``local`` (4, 4)."""

    index: int
    name: str
    parent: int
    children: list[int]
    t: np.ndarray
    r: np.ndarray
    s: np.ndarray
    local: np.ndarray
    mesh: int | None
    skin: int | None


@dataclass(eq=False)
class Sampler:
    """One animation channel: ``times`` (K,) s, ``values`` (K, w) or (3K, w) for CUBICSPLINE
    (in-tangent, value, out-tangent per key), ``interpolation`` and ``pointer`` of its sampler."""

    times: np.ndarray
    values: np.ndarray
    interpolation: str
    pointer: str


@dataclass(eq=False)
class Animation:
    name: str
    index: int
    rotation: dict[int, Sampler] = field(default_factory=dict)
    translation: dict[int, Sampler] = field(default_factory=dict)
    scale: dict[int, Sampler] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        ends = [float(s.times[-1]) for d in (self.rotation, self.translation, self.scale) for s in d.values()]
        return max(ends, default=0.0)


class Rig:
    """The parsed hierarchy of one glTF file (see the module doc)."""

    def __init__(self, g: Gltf):
        self.g = g
        self.warned: list[str] = []
        raw = g.array("nodes")
        from ...limits import MAX_NODES

        if len(raw) > MAX_NODES:
            raise g.error("/nodes", f"{len(raw)} nodes, more than the {MAX_NODES} allowed")
        self._times: dict[int, np.ndarray] = {}  # sampler inputs checked, by accessor (often shared)
        self.nodes = [self._node(i) for i in range(len(raw))]
        if self.nodes:
            local = trs_matrices(np.array([n.t for n in self.nodes]), np.array([n.r for n in self.nodes]),
                                 np.array([n.s for n in self.nodes]))
            for n, m in zip(self.nodes, local, strict=True):
                n.local = m
        self._link()
        self.roots = self._scene_roots()
        self.in_scene = self._reachable()
        self.animations = [self._animation(i) for i in range(len(g.array("animations")))]
        self.joints = self._joints()
        self.world = self._rest_world()

    # -- nodes ----------------------------------------------------------------------------------
    def _node(self, i: int) -> NodeInfo:
        g = self.g
        n = g.item("nodes", i, f"/nodes/{i}")
        ptr = f"/nodes/{i}"
        if "matrix" in n:
            m = g.numbers(n, "matrix", ptr, 16, ()).reshape(4, 4).T.copy()
            t, r, s = _decompose(m)
            if t is None:
                raise g.error(f"{ptr}/matrix", "is not a translation, rotation and scale (it shears or projects)")
        else:
            t = g.numbers(n, "translation", ptr, 3, (0.0, 0.0, 0.0))
            q = g.numbers(n, "rotation", ptr, 4, (0.0, 0.0, 0.0, 1.0))
            r = unit_quaternions(g, q[None], f"{ptr}/rotation", self.warned)[0]
            s = g.numbers(n, "scale", ptr, 3, (1.0, 1.0, 1.0))
        if np.any(np.abs(s) < 1e-12):
            raise g.error(f"{ptr}/scale", "a zero scale cannot be inverted")
        kids = n.get("children", [])
        if not isinstance(kids, list):
            raise g.error(f"{ptr}/children", "is not an array")
        for k, c in enumerate(kids):
            g.item("nodes", c, f"{ptr}/children/{k}")
        mesh = n.get("mesh")
        if mesh is not None:
            g.item("meshes", mesh, f"{ptr}/mesh")
        skin = n.get("skin")
        if skin is not None:
            g.item("skins", skin, f"{ptr}/skin")
            if mesh is None:
                raise g.error(f"{ptr}/skin", "a node with a skin needs a mesh")
        return NodeInfo(i, "", -1, list(kids), t, r, s, _NO_MATRIX, mesh, skin)  # local: set by __init__

    def _link(self) -> None:
        for n in self.nodes:
            for c in n.children:
                if self.nodes[c].parent >= 0 or c == n.index:
                    raise self.g.error(f"/nodes/{n.index}/children", f"node {c} has more than one parent")
                self.nodes[c].parent = n.index
        taken: set[str] = set()
        for n in self.nodes:  # names: after every node is known, in index order
            raw = self.g.json["nodes"][n.index].get("name")
            base = _CONTROL.sub("_", raw).strip() if isinstance(raw, str) and raw.strip() else f"node{n.index}"
            name, k = base, 2
            while name in taken:
                name, k = f"{base}_{k}", k + 1
            taken.add(name)
            n.name = name

    def _scene_roots(self) -> list[int]:
        g = self.g
        scenes = g.array("scenes")
        if scenes:
            si = g.json.get("scene", 0)
            sc = g.item("scenes", si, "/scene")
            roots = sc.get("nodes", [])
            if not isinstance(roots, list):
                raise g.error(f"/scenes/{si}/nodes", "is not an array")
            for k, r in enumerate(roots):
                g.item("nodes", r, f"/scenes/{si}/nodes/{k}")
                if self.nodes[r].parent >= 0:
                    raise g.error(f"/scenes/{si}/nodes/{k}", f"node {r} is not a root (it has a parent)")
            return list(roots)
        return [n.index for n in self.nodes if n.parent < 0]

    def _reachable(self) -> set[int]:
        seen: set[int] = set()
        stack = [(r, 0) for r in self.roots]
        while stack:
            i, d = stack.pop()
            if i in seen:
                raise self.g.error(f"/nodes/{i}", "is reached twice (the node graph loops)")
            if d > MAX_DEPTH:
                raise self.g.error(f"/nodes/{i}", f"nodes nest deeper than {MAX_DEPTH}")
            seen.add(i)
            stack.extend((c, d + 1) for c in self.nodes[i].children)
        # a cycle of nodes none of which is a root is never reached: it is refused here
        for n in self.nodes:
            if n.parent >= 0:
                k, steps = n.index, 0
                while k >= 0 and steps <= len(self.nodes):
                    k, steps = self.nodes[k].parent, steps + 1
                if k >= 0:
                    raise self.g.error(f"/nodes/{n.index}", "is part of a loop of parents")
        return seen

    def _rest_world(self) -> np.ndarray:
        W = np.tile(np.eye(4), (len(self.nodes), 1, 1))
        for i in self.topological():
            p = self.nodes[i].parent
            W[i] = (W[p] if p >= 0 else np.eye(4)) @ self.nodes[i].local
        return W

    def topological(self) -> list[int]:
        """Nodes of the default scene, parents before children, depth first in child order."""
        out: list[int] = []
        stack = list(reversed(self.roots))
        while stack:
            i = stack.pop()
            out.append(i)
            stack.extend(reversed(self.nodes[i].children))
        return out

    # -- joints ---------------------------------------------------------------------------------
    def _joints(self) -> set[int]:
        g = self.g
        joints: set[int] = set()
        for si, sk in enumerate(g.array("skins")):
            ptr = f"/skins/{si}"
            js = sk.get("joints") if isinstance(sk, dict) else None
            if not isinstance(js, list) or not js:
                raise g.error(f"{ptr}/joints", "a skin needs a non-empty array of joints")
            if len(set(map(repr, js))) != len(js):
                raise g.error(f"{ptr}/joints", "lists a node twice (a skin's joints are a tree of distinct nodes)")
            tops = set()
            for k, j in enumerate(js):
                g.item("nodes", j, f"{ptr}/joints/{k}")
                if j not in self.in_scene:
                    raise g.error(f"{ptr}/joints/{k}", f"node {j} is not in the default scene")
                tops.add(self.tree_root(j))
            if len(tops) > 1:
                raise g.error(f"{ptr}/joints", "the joints belong to different trees (a skin's joints are one tree)")
            joints.update(js)
        for a in self.animations:
            joints.update(i for i in list(a.rotation) + list(a.translation) if i in self.in_scene)
        from ...limits import MAX_JOINTS

        if len(joints) > MAX_JOINTS:
            raise g.error("/skins", f"{len(joints)} joints, more than the {MAX_JOINTS} allowed")
        return joints

    def tree_root(self, i: int) -> int:
        while self.nodes[i].parent >= 0:
            i = self.nodes[i].parent
        return i

    def joint_parent(self, i: int) -> int:
        """The nearest ancestor of node ``i`` that is a joint, or -1."""
        p = self.nodes[i].parent
        while p >= 0 and p not in self.joints:
            p = self.nodes[p].parent
        return p

    def top_joints(self) -> list[int]:
        """Joints without a joint above them, in scene order."""
        return [i for i in self.topological() if i in self.joints and self.joint_parent(i) < 0]

    def name_of(self, i: int) -> str:
        return self.nodes[i].name

    # -- animations -----------------------------------------------------------------------------
    def _animation(self, ai: int) -> Animation:
        g = self.g
        a = g.item("animations", ai, f"/animations/{ai}")
        ptr = f"/animations/{ai}"
        name = a.get("name") if isinstance(a.get("name"), str) and a.get("name") else f"animation{ai}"
        anim = Animation(_CONTROL.sub("_", name), ai)
        samplers = a.get("samplers", [])
        chans = a.get("channels", [])
        if not isinstance(samplers, list) or not isinstance(chans, list):
            raise g.error(ptr, "'samplers' and 'channels' must be arrays")
        for ci, ch in enumerate(chans):
            cptr = f"{ptr}/channels/{ci}"
            if not isinstance(ch, dict) or not isinstance(ch.get("target"), dict):
                raise g.error(cptr, "a channel needs a target")
            tgt = ch["target"]
            path = tgt.get("path")
            if "node" not in tgt:
                continue  # a target without a node is for an extension: nothing to animate here
            node = tgt["node"]
            g.item("nodes", node, f"{cptr}/target/node")
            si = ch.get("sampler")
            if isinstance(si, bool) or not isinstance(si, int) or not 0 <= si < len(samplers):
                raise g.error(f"{cptr}/sampler", f"index {si!r} is out of range ({len(samplers)} samplers)")
            if path not in ("rotation", "translation", "scale"):
                if path != "weights":
                    raise g.error(f"{cptr}/target/path", f"unknown path {path!r}")
                continue  # morph target weights: not part of a V-ART body
            table = getattr(anim, path)
            if node in table:
                raise g.error(f"{cptr}/target", f"node {node} already has a {path} channel in this animation")
            table[node] = self._sampler(samplers[si], f"{ptr}/samplers/{si}", path)
        return anim

    def _sampler(self, s, ptr: str, path: str) -> Sampler:
        g = self.g
        if not isinstance(s, dict):
            raise g.error(ptr, "is not an object")
        interp = s.get("interpolation", "LINEAR")
        if interp not in INTERPOLATIONS:
            raise g.error(f"{ptr}/interpolation", f"{interp!r} is not LINEAR, STEP or CUBICSPLINE")
        src = s.get("input")
        t = g.accessor(src, f"{ptr}/input", ("SCALAR",))
        times = self._times.get(src) if isinstance(src, int) else None
        if times is None:
            times = finite_time(g, t, f"/accessors/{src}")
            if isinstance(src, int):
                self._times[src] = times
        width = 4 if path == "rotation" else 3
        v = g.accessor(s.get("output"), f"{ptr}/output", ("VEC4",) if width == 4 else ("VEC3",))
        need = len(times) * (3 if interp == "CUBICSPLINE" else 1)
        if len(v) != need:
            raise g.error(f"/accessors/{s.get('output')}/count",
                          f"{len(v)} values for {len(times)} {interp} keys (expected {need})")
        if path == "rotation":
            if interp == "CUBICSPLINE":
                vals = v.reshape(len(times), 3, 4).copy()
                vals[:, 1] = unit_quaternions(g, vals[:, 1], f"/accessors/{s.get('output')}", self.warned)
                v = vals.reshape(-1, 4)
            else:
                v = unit_quaternions(g, v, f"/accessors/{s.get('output')}", self.warned)
        return Sampler(times, v, interp, ptr)

    def animation(self, which: int | str) -> Animation:
        """Animation ``which``: an index or a name."""
        names = [a.name for a in self.animations]
        if isinstance(which, str) and not which.isdigit():
            if which not in names:
                raise self.g.error("/animations", f"no animation named '{which}' (the file has: "
                                   f"{', '.join(names) or 'none'})")
            return self.animations[names.index(which)]
        k = int(which)
        if not 0 <= k < len(self.animations):
            raise self.g.error("/animations", f"no animation {k} (the file has {len(self.animations)})")
        return self.animations[k]


def trs_matrices(t: np.ndarray, r: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``T @ R @ S`` (N, 4, 4) of translations (N, 3), quaternions (N, 4) x y z w and scales (N, 3)."""
    m = np.zeros((len(t), 4, 4))
    m[:, :3, :3] = quat_to_matrix(r) * s[:, None, :]
    m[:, :3, 3] = t
    m[:, 3, 3] = 1.0
    return m


def _decompose(m: np.ndarray):
    from .rotations import matrix_to_quat

    if not np.allclose(m[3], [0, 0, 0, 1], atol=1e-9):
        return None, None, None
    lin = m[:3, :3]
    s = np.linalg.norm(lin, axis=0)
    if np.any(s < 1e-12):
        return None, None, None
    rot = lin / s
    if np.linalg.det(rot) < 0:
        s[0] = -s[0]
        rot[:, 0] = -rot[:, 0]
    if not np.allclose(rot.T @ rot, np.eye(3), atol=1e-5):
        return None, None, None
    return m[:3, 3].copy(), matrix_to_quat(rot), s


_CACHE: dict[tuple, Rig] = {}
_LOCK = threading.Lock()


def load_rig(path: str | os.PathLike[str]) -> Rig:
    """The :class:`Rig` of the file at ``path`` (the last one is kept, so loading a scene and then
    its action reads the file once; a changed file is read again)."""
    p = Path(path)
    try:
        st = p.stat()
        key = (os.path.realpath(p), st.st_mtime_ns, st.st_size)
    except OSError:
        key = None
    with _LOCK:
        if key is not None and key in _CACHE:
            return _CACHE[key]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rig = Rig(parse(p))
    for w in caught:  # re-issued so the caller's filters apply (once per file, not per cached use)
        warnings.warn(w.message, w.category, stacklevel=2)
    with _LOCK:
        _CACHE.clear()
        if key is not None:
            _CACHE[key] = rig
    return rig


def clear_cache() -> None:
    """Forget the kept :class:`Rig` (the next load reads the file again)."""
    with _LOCK:
        _CACHE.clear()
