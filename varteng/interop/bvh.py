"""BVH motion capture files (Biovision hierarchy): the skeleton as a V-ART scene, the motion as
a keyframe action (DESIGN.md "Outside joints on V-ART DOFs").

A BVH file is a ``HIERARCHY`` of joints (``ROOT``/``JOINT`` name, ``OFFSET x y z`` from the
parent, ``CHANNELS n`` names, ``End Site`` leaves) and a ``MOTION`` section (``Frames: N``,
``Frame Time: s``, then one row of numbers a frame, one number a channel in the order the
channels were declared). The reader is this module's own, numpy throughout, and accepts what real
files do: channel orders as written per joint, any number of channels per joint (position
channels on non-root joints too), CRLF line ends, tabs, trailing spaces, numbers written
``.0083333`` or ``1e-05``, angles beyond ±180°.

Meaning, as the common readers take it: a joint's local transform is ``T(v) @ R`` where ``R`` is
the product of its rotation channels in the order written (``Zrotation Xrotation Yrotation`` is
``Rz @ Rx @ Ry``, column vectors), angles in degrees, and ``v`` its ``OFFSET`` with the
components that have a position channel replaced by that channel's value (so ``Xposition`` of the
root is the root's x). Lengths are in the file's unit times ``scale``.

On V-ART's model (VART-FORMATS §1): every BVH joint becomes a joint of the same name under a
``translation`` transform of its offset; its rotation channels become its DOFs in the file's
order (so ``M = R(dof1) R(dof2) R(dof3)`` is exactly the BVH product), each about a unit axis
through the joint's origin, range -180..180° with rest at zero rotation. One rotation channel
gives a ``uniaxial`` joint, two ``biaxial``, three V-ART's ``poliaxial``; a joint with more than
three continues as a child joint ``NAME.2`` (then ``NAME.3``...) at the same place. Each bone is
drawn as a cylinder from a joint to each child or End Site, with a sphere at every joint.

The motion: every DOF keyed at every frame (``i * Frame Time`` s), linear, angles wrapped into
-180..180° (the same rotation); the segment between two frames whose angle crosses ±180° is a
``step`` segment, so playback never sweeps the long way round between frames. The root's
translation goes on the action's root channel (:class:`~varteng.runtime.RootKey`), relative to
the root's offset. Position channels of a non-root joint that do not change over the file are
its offset (as exporters write them); ones that change cannot be said with V-ART's rotational
DOFs: the reader warns and uses the first frame's value.
"""

from __future__ import annotations

import io
import math
import os
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import limits
from ..errors import FileFormatError, VartengError
from ..files import read_bytes_bounded

MAX_BYTES = limits.MAX_BVH_BYTES
MAX_JOINTS = limits.MAX_JOINTS
MAX_DEPTH = 256  # joints deep: a real skeleton is a few dozen
MAX_FRAME_TIME = 60.0  # seconds between frames
MAX_OFFSET = 1e9  # file units (after ``scale`` every length is checked against limits.MAX_COORD)

_AXES = {"x": 0, "y": 1, "z": 2}
_CHANNEL_RE = re.compile(r"^([xyz])(position|rotation)$", re.IGNORECASE)
_MOTION_RE = re.compile(rb"^[ \t]*MOTION[ \t]*\r?$", re.MULTILINE)


@dataclass
class BvhJoint:
    """One joint of the hierarchy: ``parent`` index (-1: the root), ``offset`` (3,) in file units,
    ``channels`` as canonical names (``Xposition`` ... ``Zrotation``) in the file's order,
    ``column`` the first motion column of its channels, ``ends`` the End Site offsets below it
    and ``line`` where it is declared."""

    name: str
    parent: int
    offset: np.ndarray
    channels: tuple[str, ...] = ()
    column: int = 0
    ends: list[np.ndarray] = field(default_factory=list)
    line: int = 0

    @property
    def rotations(self) -> list[tuple[int, int]]:
        """(motion column, axis 0/1/2) of each rotation channel, in the file's order."""
        return [(self.column + i, _AXES[c[0].lower()]) for i, c in enumerate(self.channels)
                if c.endswith("rotation")]

    @property
    def positions(self) -> list[tuple[int, int]]:
        """(motion column, axis 0/1/2) of each position channel."""
        return [(self.column + i, _AXES[c[0].lower()]) for i, c in enumerate(self.channels)
                if c.endswith("position")]


@dataclass
class Bvh:
    """A parsed BVH file: ``joints`` in file order (parents first), ``frame_time`` (s) and
    ``motion`` (frames, channels) float64 as written (file units, degrees)."""

    path: str
    joints: list[BvhJoint]
    frame_time: float
    motion: np.ndarray
    motion_line: int  # line of the first frame row

    @property
    def frames(self) -> int:
        return int(self.motion.shape[0])

    def translations(self, scale: float = 1.0) -> np.ndarray:
        """Each joint's local translation per frame, (frames, joints, 3), file units × ``scale``:
        the offset with the position channels' values in place."""
        F, J = self.frames, len(self.joints)
        out = np.empty((F, J, 3))
        for j, jt in enumerate(self.joints):
            out[:, j, :] = jt.offset
            for col, ax in jt.positions:
                out[:, j, ax] = self.motion[:, col]
        out *= scale
        return out


# -- reading ----------------------------------------------------------------------------------------
def read_bytes(path: str | os.PathLike[str], limit: int = MAX_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, through varteng's bounded reader
    (:mod:`varteng.files`: a device, FIFO, directory or larger file is an error before a byte
    is read)."""
    return read_bytes_bounded(path, limit, what="BVH file")


class _Tokens:
    """Whitespace-separated tokens of the hierarchy with their line numbers."""

    def __init__(self, text: str, file: str):
        self.file = file
        self.lines = text.split("\n")
        self.i = 0  # line index
        self.toks: list[str] = []
        self.k = 0
        self.line = 0

    def next(self, what: str) -> str:
        while self.k >= len(self.toks):
            if self.i >= len(self.lines):
                raise FileFormatError(f"file ends where {what} was expected (truncated hierarchy?)",
                                      self.file, max(1, self.line))
            self.toks = self.lines[self.i].split()
            self.k = 0
            self.i += 1
            self.line = self.i
        t = self.toks[self.k]
        self.k += 1
        return t

    def expect(self, word: str) -> None:
        t = self.next(f"'{word}'")
        if t.lower() != word.lower():
            raise self.error(f"expected '{word}', found '{t}'")

    def number(self, what: str) -> float:
        t = self.next(what)
        try:
            v = float(t)
        except ValueError:
            raise self.error(f"{what} must be a number, not '{t}'") from None
        if not math.isfinite(v) or abs(v) > MAX_OFFSET:
            raise self.error(f"{what} {t} is not a finite number within ±{MAX_OFFSET:g}")
        return v

    def rest_of_line(self) -> list[str]:
        """The tokens left on the current line (consumed)."""
        rest = self.toks[self.k:]
        self.k = len(self.toks)
        return rest

    def more(self) -> bool:
        while self.k >= len(self.toks):
            if self.i >= len(self.lines):
                return False
            self.toks = self.lines[self.i].split()
            self.k = 0
            self.i += 1
            self.line = self.i
        return True

    def error(self, message: str) -> FileFormatError:
        return FileFormatError(message, self.file, self.line)


def _channel(name: str, tk: _Tokens) -> str:
    m = _CHANNEL_RE.match(name)
    if not m:
        raise tk.error(f"unknown channel '{name}' (expected Xposition, Yposition, Zposition, Xrotation, "
                       f"Yrotation or Zrotation)")
    return m.group(1).upper() + m.group(2).lower()


def _joint_head(tk: _Tokens, joints: list[BvhJoint], seen: dict[str, int], parent: int, column: int) -> BvhJoint:
    line = tk.line
    words = tk.rest_of_line()  # a name may hold spaces ("Bip01 L Thigh")
    brace = bool(words) and words[-1] == "{"
    if brace:
        words = words[:-1]
    name = " ".join(words)
    if not name:
        raise tk.error("a joint needs a name on its ROOT/JOINT line")
    if name in seen:
        raise tk.error(f"duplicate joint name '{name}' (first declared at line {seen[name]})")
    if len(joints) >= MAX_JOINTS:
        raise tk.error(f"more than {MAX_JOINTS} joints")
    seen[name] = line
    if not brace:
        tk.expect("{")
    tk.expect("OFFSET")
    off = np.array([tk.number("OFFSET x"), tk.number("OFFSET y"), tk.number("OFFSET z")])
    tk.expect("CHANNELS")
    n_text = tk.next("the channel count")
    if not n_text.isdigit() or int(n_text) > 64:
        raise tk.error(f"CHANNELS needs a count from 0 to 64, not '{n_text}'")
    chans = tuple(_channel(tk.next("a channel name"), tk) for _ in range(int(n_text)))
    pos = [c for c in chans if c.endswith("position")]
    if len(set(pos)) != len(pos):  # rotations may repeat (Z X Z); a position cannot
        raise tk.error(f"joint '{name}' lists a position channel twice: {' '.join(chans)}")
    return BvhJoint(name, parent, off, chans, column, [], line)


def _hierarchy(tk: _Tokens) -> list[BvhJoint]:
    """The joints, parsed without recursion (a file nested 10,000 deep is an error at the line
    where it passes :data:`MAX_DEPTH`, not a Python stack overflow)."""
    tk.expect("HIERARCHY")
    tk.expect("ROOT")
    joints: list[BvhJoint] = []
    seen: dict[str, int] = {}
    root = _joint_head(tk, joints, seen, -1, 0)
    joints.append(root)
    column = len(root.channels)
    stack = [0]
    while stack:
        t = tk.next("'JOINT', 'End Site' or '}'")
        low = t.lower()
        if low == "joint":
            if len(stack) >= MAX_DEPTH:
                raise tk.error(f"the hierarchy is nested more than {MAX_DEPTH} joints deep")
            jt = _joint_head(tk, joints, seen, stack[-1], column)
            column += len(jt.channels)
            joints.append(jt)
            stack.append(len(joints) - 1)
        elif low == "end":
            tk.expect("Site")
            tk.expect("{")
            tk.expect("OFFSET")
            joints[stack[-1]].ends.append(np.array([tk.number("OFFSET x"), tk.number("OFFSET y"),
                                                    tk.number("OFFSET z")]))
            tk.expect("}")
        elif t == "}":
            stack.pop()
        elif low == "root":
            raise tk.error("a second ROOT inside a joint (close the first with '}')")
        else:
            raise tk.error(f"expected 'JOINT', 'End Site' or '}}', found '{t}'")
    if tk.more():
        t = tk.next("")
        msg = "a second ROOT (varteng reads one skeleton a file)" if t.lower() == "root" else \
            f"unexpected '{t}' after the hierarchy (expected MOTION)"
        raise tk.error(msg)
    return joints


def _header_value(line: str, words: tuple[str, ...], file: str, lineno: int) -> str:
    """The value after ``Frames:`` / ``Frame Time:`` (spaces around the colon allowed)."""
    parts = line.replace(":", " : ").split()
    n = len(words)
    if len(parts) != n + 2 or [p.lower() for p in parts[:n]] != [w.lower() for w in words] or parts[n] != ":":
        raise FileFormatError(f"expected '{' '.join(words)}: <number>', found '{line.strip()}'", file, lineno)
    return parts[-1]


def _motion(text: str, first_line: int, n_channels: int, file: str) -> tuple[float, np.ndarray, int]:
    """(frame time, motion (frames, channels), line of the first row) from the text after MOTION."""
    lines = text.split("\n", 2)
    while len(lines) < 3:
        lines.append("")
    if not lines[0].strip():
        raise FileFormatError("file ends after MOTION (expected 'Frames: N')", file, first_line)
    f_text = _header_value(lines[0], ("Frames",), file, first_line)
    if not f_text.isdigit():
        raise FileFormatError(f"Frames must be a whole number, not '{f_text}'", file, first_line)
    n = int(f_text)
    most = max(1, limits.MAX_KEYS // max(1, n_channels))
    if not 1 <= n <= most:
        raise FileFormatError(f"Frames is {n}; this skeleton's {n_channels} channels allow 1 to {most} frames "
                              f"(an action holds at most {limits.MAX_KEYS} keys)", file, first_line)
    if not lines[1].strip():
        raise FileFormatError("expected 'Frame Time: seconds' after Frames", file, first_line + 1)
    dt_text = _header_value(lines[1], ("Frame", "Time"), file, first_line + 1)
    try:
        dt = float(dt_text)
    except ValueError:
        raise FileFormatError(f"Frame Time must be a number, not '{dt_text}'", file, first_line + 1) from None
    if not (math.isfinite(dt) and limits.MIN_INTERVAL <= dt <= MAX_FRAME_TIME) or dt * n > limits.MAX_TIME:
        raise FileFormatError(f"Frame Time {dt_text} must be in [{limits.MIN_INTERVAL:g}, {MAX_FRAME_TIME:g}] "
                              f"seconds, {n} frames at most {limits.MAX_TIME:g} s", file, first_line + 1)
    row0 = first_line + 2
    body = lines[2]
    motion = _rows(body, n, n_channels, file, row0)
    return dt, motion, row0


def _rows(body: str, n: int, c: int, file: str, row0: int) -> np.ndarray:
    """The frame rows as (n, c) float64; every problem names its line."""
    stripped = body.rstrip()
    if c == 0:
        if stripped:
            raise FileFormatError("the skeleton has no channels, yet frame rows follow", file, row0)
        return np.zeros((n, 0))
    if not stripped:
        raise FileFormatError(f"Frames says {n} but no frame rows follow (truncated?)", file, row0)
    n_rows = stripped.count("\n") + 1
    if n_rows != n:
        _check_rows(stripped, c, file, row0)  # a bad row before the end is the better message
        what = "truncated?" if n_rows < n else "extra rows"
        raise FileFormatError(f"Frames says {n} but the file has {n_rows} frame rows ({what})", file,
                              row0 + min(n_rows, n))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            m = np.loadtxt(io.StringIO(stripped), dtype=np.float64, ndmin=2, comments=None)
    except ValueError:
        _check_rows(stripped, c, file, row0)
        raise FileFormatError("frame rows are not numbers", file, row0) from None
    if m.shape != (n, c):
        _check_rows(stripped, c, file, row0)
        raise FileFormatError(f"frame rows have {m.shape[1]} numbers, the hierarchy declares {c} channels",
                              file, row0)
    bad = ~np.isfinite(m)
    if bad.any():
        r, k = np.argwhere(bad)[0]
        raise FileFormatError(f"frame value {m[r, k]} (channel {k + 1}) is not finite", file, row0 + int(r))
    return m


def _check_rows(body: str, c: int, file: str, row0: int) -> None:
    """The slow scan that names the first bad row (only run when the fast parse failed)."""
    for i, row in enumerate(body.split("\n")):
        toks = row.split()
        if len(toks) != c:
            what = "empty" if not toks else f"{len(toks)} numbers"
            raise FileFormatError(f"frame row is {what}; the hierarchy declares {c} channels", file, row0 + i)
        for k, t in enumerate(toks):
            try:
                float(t)
            except ValueError:
                raise FileFormatError(f"frame value '{t}' (channel {k + 1}) is not a number", file,
                                      row0 + i) from None


def parse_bvh(path: str | os.PathLike[str]) -> Bvh:
    """Parse a BVH file. Raises :class:`~varteng.errors.VartengError` naming file and line for
    anything malformed; memory and time are bounded by :data:`MAX_BYTES` and the limits above."""
    file = os.fspath(path)
    data = read_bytes(file)
    if not data.strip():
        raise FileFormatError("file is empty", file)
    m = _MOTION_RE.search(data)
    hier = data[: m.start()] if m else data
    try:
        text = hier.decode("utf-8")
    except UnicodeDecodeError:
        text = hier.decode("latin-1")
    tk = _Tokens(text, file)
    joints = _hierarchy(tk)
    if m is None:
        raise FileFormatError("no MOTION section after the hierarchy (truncated?)", file, max(1, tk.line))
    motion_line = data.count(b"\n", 0, m.start()) + 1
    rest = data[m.end():]
    if rest.startswith(b"\r"):
        rest = rest[1:]
    rest = rest[1:] if rest.startswith(b"\n") else rest
    n_channels = sum(len(j.channels) for j in joints)
    dt, motion, row0 = _motion(rest.decode("latin-1").replace("\r", ""), motion_line + 1, n_channels, file)
    return Bvh(file, joints, dt, motion, row0)


# -- one parse serves the scene and the action ------------------------------------------------------
_cache: dict[str, tuple[tuple, Bvh]] = {}


def load_bvh(path: str | os.PathLike[str]) -> Bvh:
    """:func:`parse_bvh`, remembered for the last file (``load_scene`` then ``load_action`` of
    the same unchanged file parse it once)."""
    p = os.fspath(path)
    try:
        st = os.stat(p)
        stamp = (os.path.realpath(p), st.st_mtime_ns, st.st_size, st.st_ino)
    except OSError:
        stamp = None
    hit = _cache.get("last")
    if stamp is not None and hit is not None and hit[0] == stamp:
        return hit[1]
    b = parse_bvh(p)
    _cache.clear()
    if stamp is not None:
        _cache["last"] = (stamp, b)
    return b


def forget() -> None:
    """Forget the remembered parse (:func:`load_bvh`): the next load reads the file again."""
    _cache.clear()


def _check_scale(scale: float, file: str) -> float:
    try:
        s = limits.finite(scale, "scale", 1e-9, limits.MAX_SCALE)
    except VartengError as e:
        raise VartengError(e.message, file) from None
    return s


def _check_lengths(b: Bvh, scale: float) -> None:
    """Every offset and position value times ``scale`` within limits.MAX_COORD metres."""
    for jt in b.joints:
        big = max([float(np.abs(jt.offset).max())] + [float(np.abs(e).max()) for e in jt.ends]) * scale
        if big > limits.MAX_COORD:
            raise FileFormatError(f"joint '{jt.name}': an offset of {big:g} m (scale {scale:g}) is beyond "
                                  f"{limits.MAX_COORD:g} m", b.path, jt.line)
        for col, _ in jt.positions:
            v = float(np.abs(b.motion[:, col]).max()) * scale
            if v > limits.MAX_COORD:
                row = int(np.abs(b.motion[:, col]).argmax())
                raise FileFormatError(f"joint '{jt.name}': a position of {v:g} m (scale {scale:g}) is beyond "
                                      f"{limits.MAX_COORD:g} m", b.path, b.motion_line + row)


def joint_offsets(b: Bvh, scale: float = 1.0) -> np.ndarray:
    """Each joint's rest offset (joints, 3) in metres: the root's ``OFFSET``; a non-root joint's
    translation at the first frame (its offset, with position channels in place)."""
    off = np.array([jt.offset for jt in b.joints], dtype=np.float64).reshape(-1, 3)
    moving = [(j, jt, jt.positions) for j, jt in enumerate(b.joints) if j and jt.positions]
    for j, _, pos in moving:  # the first frame's translation: position channels in place
        for col, ax in pos:
            off[j, ax] = b.motion[0, col]
    off *= scale
    for j, jt, pos in moving:
        spread = np.abs(b.motion[:, [c for c, _ in pos]] * scale - off[j, [a for _, a in pos]]).max()
        if spread > 1e-9 * max(1.0, float(np.abs(off[j]).max())):
            warnings.warn(f"{b.path}:{jt.line}: the position channels of joint '{jt.name}' change over "
                          f"the file (by up to {spread:g}); V-ART's joints only rotate, so the first "
                          f"frame's offset is used", stacklevel=3)
    return off


# -- the scene ------------------------------------------------------------------------------------
_AXIS_VEC = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
_BONE = (190.0, 190.0, 200.0)
_BALL = (230.0, 170.0, 90.0)


def _rot_z_to(v: tuple[float, float, float], h: float) -> tuple[float, ...]:
    """V-ART ``matrix`` values (column-major) of a rotation taking +Z onto the direction ``v`` of
    length ``h`` > 0 (plain floats: a skeleton has dozens of bones, numpy's per-call cost is most
    of a small vector's work)."""
    z0, z1, z2 = v[0] / h, v[1] / h, v[2] / h
    if abs(z0) < 0.9:  # x = (1, 0, 0) × z
        x0, x1, x2 = 0.0, -z2, z1
    else:  # x = (0, 1, 0) × z
        x0, x1, x2 = z2, 0.0, -z0
    n = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    x0, x1, x2 = x0 / n, x1 / n, x2 / n
    y0, y1, y2 = z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0
    return (x0, x1, x2, 0.0, y0, y1, y2, 0.0, z0, z1, z2, 0.0, 0.0, 0.0, 0.0, 1.0)


def dof_joints(jt: BvhJoint) -> list[tuple[str, list[int]]]:
    """How a BVH joint becomes V-ART joints: (name, rotation axes) — one joint of up to three
    DOFs, continued by ``NAME.2``, ``NAME.3``... when it has more rotation channels."""
    axes = [ax for _, ax in jt.rotations]
    if len(axes) <= 3:
        return [(jt.name, axes)]
    return [(jt.name if i == 0 else f"{jt.name}.{i // 3 + 1}", axes[i:i + 3]) for i in range(0, len(axes), 3)]


def build_scene(b: Bvh, scale: float = 1.0):
    """The V-ART scene of a parsed BVH file's skeleton (see the module doc)."""
    from ..scene.model import Cylinder, Dof, Joint, Material, Scene, Sphere, Transform

    off = joint_offsets(b, scale)
    children: list[list[int]] = [[] for _ in b.joints]
    for j, jt in enumerate(b.joints):
        if jt.parent >= 0:
            children[jt.parent].append(j)
    ends = [e for jt in b.joints for e in jt.ends]
    lengths = np.linalg.norm(off[1:], axis=1).tolist()
    lengths += (np.linalg.norm(np.reshape(ends, (-1, 3)), axis=1) * scale).tolist()
    typical = float(np.median([x for x in lengths if x > 0])) if any(x > 0 for x in lengths) else scale
    names = {n for jt in b.joints for n, _ in dof_joints(jt)}
    if len(names) != sum(len(dof_joints(jt)) for jt in b.joints):
        raise FileFormatError("a joint's continuation name NAME.2 is taken by another joint", b.path)

    def bone(v: np.ndarray) -> list:
        x, y, z = v.tolist()
        h = math.sqrt(x * x + y * y + z * z)
        if h <= 1e-12:
            return []
        r = min(0.08 * typical, 0.15 * h)
        cyl = Cylinder(description="bone", radius=r, height=h, material=Material(*_BONE))
        return [Transform(description="bone", op="matrix", values=_rot_z_to((x, y, z), h), children=[cyl])]

    nodes: list = [None] * len(b.joints)
    for j in range(len(b.joints) - 1, -1, -1):  # children first: each node is built once, no recursion
        jt = b.joints[j]
        parts = dof_joints(jt)
        made = []
        for name, axes in parts:
            dofs = [Dof(description=f"{'XYZ'[a]}rotation", position=(0.0, 0.0, 0.0), axis=_AXIS_VEC[a],
                        min=-math.pi, max=math.pi) for a in axes]
            kind = {0: "uniaxial", 1: "uniaxial", 2: "biaxial"}.get(len(dofs), "poliaxial")
            made.append(Joint(description=name, type=kind, dofs=dofs))
        inner = made[-1]
        inner.children.append(Sphere(description="joint", radius=0.1 * typical, material=Material(*_BALL)))
        for c in children[j]:
            inner.children.extend(bone(off[c]))
        for e in jt.ends:
            inner.children.extend(bone(e * scale))
        inner.children.extend(nodes[c] for c in children[j])
        for outer, nxt in zip(made[-2::-1], made[:0:-1], strict=True):
            outer.children.append(nxt)
        nodes[j] = Transform(description=f"{jt.name} offset", op="translation",
                             values=tuple(float(x) for x in off[j]), children=[made[0]])
    scene = Scene(description=os.path.basename(b.path), roots=[nodes[0]])
    scene.path = None
    return scene


def read_scene(path: str | os.PathLike[str], scale: float = 1.0):
    """``varteng.load_scene("x.bvh", scale=...)``: the BVH's own skeleton as a V-ART scene."""
    file = os.fspath(path)
    s = _check_scale(scale, file)
    b = load_bvh(file)
    _check_lengths(b, s)
    scene = build_scene(b, s)
    scene.skeleton  # noqa: B018  (compiled now: a skeleton that cannot be built is a load error)
    return scene


# -- the action ---------------------------------------------------------------------------------
def motion_angles(b: Bvh) -> np.ndarray:
    """Rotation channels in radians, (frames, rotation channels) in pose order (joint by joint,
    each in the file's order), wrapped into [-pi, pi)."""
    cols = [col for jt in b.joints for col, _ in jt.rotations]
    deg = b.motion[:, cols]
    wrapped = np.mod(deg + 180.0, 360.0) - 180.0
    return np.radians(wrapped)


def root_motion(b: Bvh, scale: float = 1.0) -> np.ndarray:
    """The root's translation per frame relative to its offset, (frames, 3) metres."""
    root = b.joints[0]
    out = np.empty((b.frames, 3))
    out[:] = root.offset
    for col, ax in root.positions:
        out[:, ax] = b.motion[:, col]
    out *= scale
    return out - root.offset * scale


def _check_scene(b: Bvh, scene) -> None:
    sk = scene.skeleton
    for jt in b.joints:
        for name, axes in dof_joints(jt):
            if not sk.has_joint(name):
                raise VartengError(f"the scene has no joint '{name}' of this BVH file (load the file's own "
                                   f"scene, or retarget the capture onto this body with varteng.retarget)",
                                   b.path, jt.line)
            n = int((sk.joint_dofs[sk.joint_index(name)] >= 0).sum())
            if n != len(axes):
                raise VartengError(f"joint '{name}' has {n} DOFs in the scene but {len(axes)} rotation "
                                   f"channels in the file", b.path, jt.line)


def read_action(path: str | os.PathLike[str], scene=None, scale: float = 1.0):
    """``varteng.load_action("x.bvh", scene)``: the motion as a :class:`KeyframeAction` on the
    BVH's own skeleton (``scene``: that skeleton, from :func:`read_scene`, or None to build it)."""
    file = os.fspath(path)
    s = _check_scale(scale, file)
    b = load_bvh(file)
    _check_lengths(b, s)
    if scene is None:
        scene = build_scene(b, s)
    _check_scene(b, scene)
    sk = scene.skeleton
    ang = motion_angles(b)
    names = []
    for jt in b.joints:
        for name, axes in dof_joints(jt):
            names += [(name, k) for k in range(len(axes))]
    dof_idx = np.array([sk.dof_index(n, k) for n, k in names], dtype=np.int64)
    # the file's own scene has -180..180 ranges; a scene with other ranges maps (and clamps) too
    lo, hi = sk.lo[dof_idx], sk.hi[dof_idx]
    pos = np.clip((ang - lo) / np.where(hi > lo, hi - lo, 1.0), 0.0, 1.0)
    # frame i at i / rate, the tick times of a player running at the file's rate, then snapped to
    # the 1e-6 s grid of every key time (limits.TIME_GRID; the channel does it)
    times = np.arange(b.frames) / (1.0 / b.frame_time)
    from .curves import dense_action

    act = dense_action(os.path.splitext(os.path.basename(file))[0], times, pos, [sk.dof_names[i] for i in dof_idx],
                       root_position=root_motion(b, s), wrap=np.abs(np.diff(ang, axis=0)) > math.pi)
    act.path = None
    act.model = os.path.basename(file)  # the body it is for: the capture's own skeleton
    act.skeleton = sk
    return act


# -- writing ----------------------------------------------------------------------------------------
def _fmt(x: float) -> str:
    return f"{x:.9g}"


def format_bvh(b: Bvh) -> str:
    """BVH text of ``b``: the hierarchy depth first (children in list order), tab-indented, the
    motion rows in that order, numbers with 9 significant digits."""
    children: list[list[int]] = [[] for _ in b.joints]
    for j, jt in enumerate(b.joints):
        if jt.parent >= 0:
            children[jt.parent].append(j)
    out = ["HIERARCHY"]
    order: list[int] = []
    stack: list[tuple[int, int, bool]] = [(0, 0, False)]  # (joint, depth, closing)
    while stack:
        j, depth, closing = stack.pop()
        pad = "\t" * depth
        if closing:
            out.append(pad + "}")
            continue
        jt = b.joints[j]
        order.append(j)
        out += [pad + ("ROOT " if jt.parent < 0 else "JOINT ") + jt.name, pad + "{",
                pad + "\tOFFSET " + " ".join(_fmt(x) for x in jt.offset),
                pad + f"\tCHANNELS {len(jt.channels)} " + " ".join(jt.channels)]
        for e in jt.ends:
            out += [pad + "\tEnd Site", pad + "\t{", pad + "\t\tOFFSET " + " ".join(_fmt(x) for x in e), pad + "\t}"]
        stack.append((j, depth, True))
        for c in reversed(children[j]):
            stack.append((c, depth + 1, False))
    cols = [b.joints[j].column + k for j in order for k in range(len(b.joints[j].channels))]
    m = b.motion[:, cols]
    out += ["MOTION", f"Frames: {m.shape[0]}", f"Frame Time: {_fmt(b.frame_time)}"]
    out += [" ".join(_fmt(x) for x in row) for row in m.tolist()]
    return "\n".join(out) + "\n"


def write_bvh(path: str | os.PathLike[str], b: Bvh) -> None:
    """Write ``b`` as a BVH file (:func:`format_bvh`)."""
    p = os.fspath(path)
    try:
        with open(p, "w", encoding="utf-8", newline="\n") as f:
            f.write(format_bvh(b))
    except OSError as e:
        raise VartengError(f"cannot write: {e.strerror}", p) from None
