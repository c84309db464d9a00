"""The editor's command layer: everything the interface can do, as methods of :class:`Editor`.

The widgets of :mod:`varteng.editor.app` only call these methods, and the tests drive them the
same way. The editor plays one :class:`~varteng.runtime.keyframe.KeyframeAction` on a
:class:`~varteng.runtime.player.Player`; every edit goes through that action's edit API (via the
undoable operations of :mod:`varteng.editor.history`) on the very object the player's handle is
playing, so the change is heard at the next tick, and the editor runs that tick at once when
paused, so :attr:`Editor.pose` always shows the edited action.

Time: :attr:`Editor.time` is seconds inside the action. Key times are rounded to the microsecond
(a key keyed at the current time of a 60 Hz clock is not 0.36666666666666664 s in the file).
A pose moved by hand (a slider, a drag in the 3D view, IK) is held by a player constraint on top
of the animation until it is keyed (K) or the time changes; :meth:`Editor.key` keys the pose shown.

A joint-mover file opens as the keyframe action that plays like it
(:func:`~varteng.runtime.to_keyframe`) and saves back to joint-mover XML
(:func:`~varteng.runtime.to_joint_mover`) when the action is still representable there.

Errors: editing methods raise :class:`~varteng.errors.VartengError` and change nothing; the file
operations :meth:`Editor.open` and :meth:`Editor.save` instead return False and leave the message
in :attr:`Editor.error` (the interface shows it), keeping the action and its unsaved changes.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import UnknownNameError, VartengError
from ..limits import snap_time
from ..runtime import KeyframeAction, Player, load_action, to_joint_mover, to_keyframe, walk_action
from ..runtime.keyframe import KEY_PARAMS, Key, dof_id
from ..scene.model import DOF_IDS, Scene
from .history import History, Op, apply_all, current_settings
from .recent import RecentFiles

FORMATS = ("keyframe", "joint-mover")
TIME_DIGITS = 6  # key times are on the microsecond grid (varteng.limits.TIME_GRID)


def key_time(t: float) -> float:
    """``t`` seconds on the grid every key time is snapped to (:func:`varteng.limits.snap_time`)."""
    return snap_time(t)


@dataclass(frozen=True)
class KeyRef:
    """One key: ``joint`` name, ``dof`` id (FLEX, ADDUCT, TWIST), ``time`` (s)."""

    joint: str
    dof: str
    time: float


@dataclass
class Prompt:
    """A question waiting for the user: ``kind`` (``open``, ``new``, ``quit``) and its argument; asked
    because the action has unsaved changes. Answer with :meth:`Editor.answer`."""

    kind: str
    path: Path | None = None
    message: str = ""


class PoseEdit:
    """A player constraint holding DOFs moved by hand: ``values`` {dof index: normalised position}
    written over the animated pose every tick until cleared."""

    def __init__(self) -> None:
        self.values: dict[int, float] = {}
        self._idx = np.zeros(0, dtype=np.int64)
        self._val = np.zeros(0)

    def set(self, values: dict[int, float]) -> None:
        self.values.update({int(d): float(v) for d, v in values.items()})
        self._idx = np.fromiter(self.values.keys(), dtype=np.int64, count=len(self.values))
        self._val = np.fromiter(self.values.values(), dtype=np.float64, count=len(self.values))

    def clear(self) -> None:
        self.values.clear()
        self._idx = np.zeros(0, dtype=np.int64)
        self._val = np.zeros(0)

    def apply(self, player, pose: np.ndarray) -> None:
        if self._idx.size:
            pose[..., self._idx] = self._val

    def __bool__(self) -> bool:
        return bool(self.values)


def _channels_of(ops: list[Op]) -> set[tuple[str, str]] | None:
    """The ``(joint, dof)`` channels that key operations ``ops`` change, or None when one of them
    is not a key operation (it may change every channel)."""
    out = set()
    for op in ops:
        if op[0] not in ("add", "del", "set", "move"):
            return None
        out.add((op[1], op[2]))
    return out


class Editor:
    """An editing session: a scene, the action being edited (playing on :attr:`player`), the
    selection, the undo history, the clipboard and the open file.

    ``scene``: a Scene or scene file (default: the built-in humanoid). ``action``: a path, a
    keyframe or joint-mover action, or None for the built-in walk. ``rate``: the player's ticks
    per second. ``recent``: the recent-files list (a path, a :class:`RecentFiles`, or None to keep
    it in memory). ``history``: undo steps kept. ``watch``: reload the open file when another
    program changes it (:meth:`update` takes the reloads).
    """

    def __init__(self, scene: Scene | str | os.PathLike[str] | None = None, action=None, *,
                 rate: float = 60.0, recent: RecentFiles | str | os.PathLike[str] | None = None,
                 history: int = 500, watch: bool = False):
        if scene is None:
            from ..scene import humanoid

            scene = humanoid()
        elif not isinstance(scene, Scene):
            from ..scene import load_scene

            scene = load_scene(scene)
        self.scene = scene
        self.skeleton = scene.skeleton
        self.recent = recent if isinstance(recent, RecentFiles) else RecentFiles(recent)
        self.history = History(history)
        self.path: Path | None = None
        self.format = "keyframe"
        self.error: str | None = None
        self._preview_base = None  # a clip of the action as it is, lent to previews (preview)
        self.messages: list[str] = []
        self.last_reload: str | None = None  # the result of the last hot reload (the status line)
        self.prompt: Prompt | None = None
        self.selected: int | None = None
        self.selected_keys: set[KeyRef] = set()
        self.clipboard: list[tuple[str, str, Key]] = []
        self.pose_edit = PoseEdit()
        self.ik_method = "ccd"
        self.watch = bool(watch)
        self._watcher = None
        self._written: bytes | None = None  # digest of the file this editor last saved
        self.player = Player(scene, rate=rate)
        self.player.constraints.append(self.pose_edit)
        if action is None:
            try:
                act = walk_action(scene)
            except UnknownNameError:  # not a humanoid: start from its rest pose
                act = self._rest_action()
        elif isinstance(action, (str, os.PathLike)):
            act = self._load(Path(action))  # errors here are the caller's (the CLI prints them)
            self.path = Path(action)
        else:
            act = self._as_keyframe(action)
        # hold=True: a once-action that reaches its end stays there (it does not leave the player);
        # in place: an action is edited where the body stands, its root channel kept but not applied
        self.handle = self.player.play(act, hold=True, root_motion="in_place")
        self.handle.pause()
        self._refresh()
        if self.path is not None:
            self.recent.add(self.path)
            self._watch()

    # -- state ------------------------------------------------------------------------------------
    @property
    def action(self) -> KeyframeAction:
        """The action being edited: the object the player's handle plays."""
        return self.handle.action

    @property
    def pose(self) -> np.ndarray:
        """The pose shown (n_dofs,) normalised: the action at :attr:`time` plus hand-moved DOFs."""
        return self.player.pose

    @property
    def world(self) -> np.ndarray:
        """World matrices (n_joints, 4, 4) of :attr:`pose`."""
        return self.player.world

    @property
    def time(self) -> float:
        """Seconds inside the action (loop mode applied)."""
        return self.handle.time

    @property
    def length(self) -> float:
        return float(self.action.length)

    @property
    def playing(self) -> bool:
        return not self.handle.paused

    @property
    def dirty(self) -> bool:
        """True when the action has changes not saved to :attr:`path`."""
        return self.history.dirty

    @property
    def selected_name(self) -> str | None:
        return None if self.selected is None else self.skeleton.joint_names[self.selected]

    def joint_dofs(self, joint: str | int) -> list[tuple[int, str]]:
        """(pose index, DOF id) of each DOF of ``joint``."""
        j = self._joint(joint)
        return [(int(d), DOF_IDS[s]) for s, d in enumerate(self.skeleton.joint_dofs[j]) if d >= 0]

    def _joint(self, joint: str | int) -> int:
        if isinstance(joint, (int, np.integer)):
            j = int(joint)
            if not 0 <= j < self.skeleton.n_joints:
                raise VartengError(f"joint index {j} out of range (the body has {self.skeleton.n_joints})")
            return j
        return self.skeleton.joint_index(joint)

    def _name(self, joint: str | int) -> str:
        return self.skeleton.joint_names[self._joint(joint)]

    def note(self, text: str) -> None:
        """A message for the status bar (the last 50 are kept)."""
        self.messages.append(text)
        del self.messages[:-50]

    # -- time -------------------------------------------------------------------------------------
    def _refresh(self) -> None:
        """Run one tick so that the pose shows the current action at the current time."""
        self.player.tick_once()
        self._hold_at_end()

    def _hold_at_end(self) -> None:
        # the handle holds a once-action's last frame when it finishes; the editor then pauses there
        if self.handle.finished and not self.handle.paused:
            self.handle.pause()

    def _clamp_time(self, t: float) -> float:
        t = float(t)
        if not math.isfinite(t):
            raise VartengError(f"time {t!r} is not a number")
        T = self.length
        if self.action.loop == "once" or t < 0:
            return min(max(t, 0.0), max(T, 0.0))
        return t

    def seek(self, t: float) -> None:
        """Show the action at ``t`` seconds (clamped to the action); drops hand-moved DOFs."""
        self.pose_edit.clear()
        self.handle.seek(self._clamp_time(t))
        self._refresh()

    def play(self) -> None:
        self.pose_edit.clear()
        if self.action.loop == "once" and (self.handle.finished or self.time >= self.length):
            self.handle.seek(0.0)
        self.handle.resume()

    def pause(self) -> None:
        self.handle.pause()

    def toggle_play(self) -> None:
        self.pause() if self.playing else self.play()

    def step(self, ticks: int = 1) -> None:
        """Pause and move ``ticks`` ticks of the player's clock (negative: back)."""
        self.pause()
        t = self.time + ticks / self.player.rate * self.action.speed
        if self.action.loop != "once" and self.length > 0:
            t = t % self.length
        self.seek(t)

    def update(self, seconds: float) -> None:
        """Advance real time by ``seconds`` (plays when playing) and take file reloads."""
        self._take_reloads()
        if self.playing:
            self.player.advance(seconds)
            self._hold_at_end()

    # -- selection --------------------------------------------------------------------------------
    def select(self, joint: str | int | None) -> None:
        """Select a joint (name or index; None: nothing)."""
        self.selected = None if joint is None else self._joint(joint)

    def select_key(self, ref: KeyRef, add: bool = False) -> None:
        self.key_at(ref)  # must exist
        if not add:
            self.selected_keys.clear()
        self.selected_keys.add(ref)

    def select_keys(self, refs: Iterable[KeyRef], add: bool = False) -> None:
        """Select ``refs`` (``add``: to the keys already selected, as Shift does)."""
        refs = list(refs)
        for r in refs:
            self.key_at(r)
        self.selected_keys = (self.selected_keys if add else set()) | set(refs)

    def toggle_keys(self, refs: Iterable[KeyRef]) -> None:
        """Shift+click on keys: select them, or deselect them if all were selected."""
        refs = set(refs)
        for r in refs:
            self.key_at(r)
        if refs and refs <= self.selected_keys:
            self.selected_keys -= refs
        else:
            self.selected_keys |= refs

    def keys_at(self, joint: str | int, time: float) -> list[KeyRef]:
        """The keys of ``joint``'s DOFs at ``time`` (a mark on its timeline track)."""
        name = self._name(joint)
        t = key_time(time)
        return [KeyRef(name, d, k.time) for _, d in self.joint_dofs(name)
                for k in self.action.keys(name, d) if k.time == t]

    def key_times(self, joint: str | int) -> list[float]:
        """Sorted distinct key times of ``joint`` (its timeline track)."""
        name = self._name(joint)
        return sorted({k.time for _, d in self.joint_dofs(name) for k in self.action.keys(name, d)})

    def key_at(self, ref: KeyRef) -> Key:
        """The key ``ref`` names (a :class:`VartengError` if there is none)."""
        for k in self.action.keys(ref.joint, ref.dof):
            if k.time == ref.time:
                return k
        raise VartengError(f"{ref.joint}.{ref.dof} has no key at {ref.time} s")

    def _refs(self, refs: Iterable[KeyRef] | None) -> list[KeyRef]:
        out = list(self.selected_keys if refs is None else refs)
        if not out:
            raise VartengError("no keys selected")
        for r in out:
            self.key_at(r)
        return out

    # -- doing ------------------------------------------------------------------------------------
    def _do(self, label: str, ops: list[Op]) -> None:
        if not ops:
            return
        state = np.array(self.player.state)  # undo restores it: IK-moved DOFs without other keys
        undo = apply_all(self.action, ops)  # raises (after rolling back) if any op is refused
        self.history.push(label, undo, state)
        self.error = None
        self._prune_selection()
        self._refresh()

    def _prune_selection(self) -> None:
        self.selected_keys = {r for r in self.selected_keys
                              if any(k.time == r.time for k in self.action.keys(r.joint, r.dof))}

    def undo(self) -> str | None:
        """Undo the last edit; returns its label (None if there was nothing to undo)."""
        state = self.history.undo_state
        label = self.history.undo(self.action)
        if label is not None:
            self._prune_selection()
            self.pose_edit.clear()
            if state is not None:
                self.player.set_pose(state)  # the pose before the command, keys aside
            self._refresh()
        return label

    def redo(self) -> str | None:
        label = self.history.redo(self.action)
        if label is not None:
            self._prune_selection()
            self._refresh()
        return label

    # -- hand-moved pose --------------------------------------------------------------------------
    def set_dof(self, dof: int | str, value: float, joint: str | int | None = None) -> None:
        """Move one DOF by hand (not keyed): ``dof`` a pose index, or a DOF id of ``joint``
        (default: the selected joint), to ``value`` (normalised; clamped to [0, 1])."""
        if isinstance(dof, str):
            j = self.selected if joint is None else self._joint(joint)
            if j is None:
                raise VartengError("no joint selected")
            d = self.skeleton.dof_index(j, dof)
        else:
            d = int(dof)
            if not 0 <= d < self.skeleton.n_dofs:
                raise VartengError(f"DOF index {d} out of range")
        v = float(value)
        if not math.isfinite(v):
            raise VartengError(f"DOF value {value!r} is not a number")
        self.pause()
        self.pose_edit.set({d: min(max(v, 0.0), 1.0)})
        self._refresh()

    def set_angle(self, dof: int, degrees: float) -> None:
        """Move DOF ``dof`` (pose index) by hand to an angle in degrees (within its range)."""
        sk = self.skeleton
        span = sk.hi[dof] - sk.lo[dof]
        p = 0.0 if span <= 0 else (math.radians(degrees) - sk.lo[dof]) / span
        self.set_dof(dof, p)

    def ik_drag(self, joint: str | int, target, method: str | None = None) -> float:
        """Move ``joint``'s effector point towards the world ``target`` (3,) metres by IK from the
        pose shown (CCD by default); the chain's DOFs become hand-moved. Returns the distance
        left (m)."""
        from ..runtime import ik

        j = self._joint(joint)
        self.pause()
        res = ik.solve(self.skeleton, np.array(self.pose), j, np.asarray(target, dtype=np.float64),
                       method=method or self.ik_method, max_iter=30, restarts=0)
        # restarts=0: a drag follows the pose shown rather than jumping to another solution
        changed = np.flatnonzero(np.abs(res.pose - self.pose) > 0)
        self.pose_edit.set({int(d): float(res.pose[d]) for d in changed})
        self._refresh()
        return float(res.error)

    def effector(self, joint: str | int) -> np.ndarray:
        """World position (3,) of ``joint``'s effector point in the pose shown (metres)."""
        from ..runtime import ik

        j = self._joint(joint)
        p = ik.effector_point(self.skeleton, j)
        rest = self.skeleton.forward(self.skeleton.rest_pose())
        local = np.linalg.solve(rest[j], np.append(p, 1.0))
        return (self.world[j] @ local)[:3]

    # -- keys -------------------------------------------------------------------------------------
    def key(self, joints: str | int | Iterable[str | int] | None = None, time: float | None = None,
            whole_body: bool = False) -> list[KeyRef]:
        """Key the pose shown for ``joints`` (default: the selected joint and every joint moved by
        hand, such as an IK chain; ``whole_body``: every joint) at ``time`` (default: now): a DOF
        with a key there gets the new value, others a new key. One undo step. Returns the keys
        written."""
        if whole_body:
            names = list(self.skeleton.joint_names)
        elif joints is None:
            moved = {int(self.skeleton.dof_joint[d]) for d in self.pose_edit.values}
            if self.selected is None and not moved:
                raise VartengError("no joint selected to key (select one, or key the whole body)")
            chosen = moved | ({self.selected} if self.selected is not None else set())
            names = [self.skeleton.joint_names[j] for j in sorted(chosen)]
        elif isinstance(joints, (str, int, np.integer)):
            names = [self._name(joints)]
        else:
            names = [self._name(j) for j in joints]
        t = key_time(self.time if time is None else time)
        pose = np.array(self.pose)
        ops: list[Op] = []
        refs = []
        for name in names:
            for d, did in self.joint_dofs(name):
                v = float(min(max(pose[d], 0.0), 1.0))
                ops.append(self._put_op(name, did, t, v))
                refs.append(KeyRef(name, did, t))
        self.pose_edit.clear()
        self._do("key " + ("body" if whole_body else ", ".join(names)), ops)
        return refs

    def _put_op(self, joint: str, dof: str, t: float, v: float, params: dict | None = None) -> Op:
        old = next((k for k in self.action.keys(joint, dof) if k.time == t), None)
        if old is None:
            return ("add", joint, dof, Key(t, v, **(params or {})), None)
        new = replace(old, value=v, **(params or {}))
        return ("set", joint, dof, t, new)

    def add_key(self, joint: str | int, dof: str | int, time: float, value: float, **params) -> KeyRef:
        """Add one key (``params``: interpolation and tangent fields of :class:`Key`)."""
        name, d, t = self._name(joint), dof_id(dof), key_time(time)
        self._do(f"add key {name}.{d}", [("add", name, d, Key(t, float(value), **params), None)])
        return KeyRef(name, d, t)

    def set_value(self, ref: KeyRef, value: float) -> None:
        """Set a key's value (normalised position)."""
        k = self.key_at(ref)
        op = ("set", ref.joint, ref.dof, ref.time, replace(k, value=float(value)))
        self._do(f"set {ref.joint}.{ref.dof}", [op])

    def delete_keys(self, refs: Iterable[KeyRef] | None = None) -> int:
        """Delete keys (default: the selected ones); returns how many."""
        rs = self._refs(refs)
        self._do(f"delete {len(rs)} key{'s' * (len(rs) != 1)}", [("del", r.joint, r.dof, r.time) for r in rs])
        return len(rs)

    def move_keys(self, refs: Iterable[KeyRef] | None, delta: float) -> list[KeyRef]:
        """Move keys (default: the selected ones) ``delta`` seconds in time, together; a key may not
        land on another key of its DOF nor before 0 or after the action's duration. The selection
        follows the keys. Returns their new refs."""
        rs = self._refs(refs)
        delta = float(delta)
        if not math.isfinite(delta):
            raise VartengError(f"cannot move keys by {delta!r} s")
        moved = [(r, key_time(r.time + delta)) for r in rs]
        for r, nt in moved:
            if nt < 0:
                raise VartengError(f"{r.joint}.{r.dof}: the key at {r.time} s would move before 0 s")
        # later keys first when moving later (and earlier first when moving earlier): keys of one
        # DOF moved together never land on each other on the way
        moved.sort(key=lambda m: m[0].time, reverse=delta > 0)
        ops = [("move", r.joint, r.dof, r.time, nt) for r, nt in moved if nt != r.time]
        self._do(f"move {len(rs)} key{'s' * (len(rs) != 1)}", ops)
        new = [KeyRef(r.joint, r.dof, nt) for r, nt in moved]
        if refs is None or set(rs) <= self.selected_keys | set(new):
            self.selected_keys = (self.selected_keys - set(rs)) | set(new)
        return new

    def drag_keys(self, refs: Iterable[KeyRef] | None, dt: float = 0.0, dv: float = 0.0,
                  label: str = "move") -> list[KeyRef]:
        """Move keys (default: the selected ones) together by ``dt`` seconds (snapped to the
        grid) and ``dv`` in value (each clamped to [0, 1]): a drag in the curve editor or an arrow
        key. One undo step (``label`` names it); refused as a whole (nothing changes) if a key
        would land on another key of its DOF, before 0 s or after the duration. The selection
        follows."""
        rs = self._refs(refs)
        ops = self.drag_ops(rs, dt, dv)
        was = set(rs) & self.selected_keys
        self._do(f"{label} {len(rs)} key{'s' * (len(rs) != 1)}", ops)
        new = [KeyRef(r.joint, r.dof, key_time(r.time + float(dt))) for r in rs]
        self.selected_keys = (self.selected_keys - set(rs)) | {n for r, n in zip(rs, new, strict=True)
                                                                if r in was or refs is None}
        return new

    def drag_ops(self, refs: Iterable[KeyRef], dt: float, dv: float) -> list[Op]:
        """The edit operations of :meth:`drag_keys` (for a preview; nothing is applied)."""
        rs = list(refs)
        dt, dv = float(dt), float(dv)
        if not (math.isfinite(dt) and math.isfinite(dv)):
            raise VartengError(f"cannot move keys by {dt!r} s and {dv!r}")
        moved = [(r, key_time(r.time + dt)) for r in rs]
        for r, nt in moved:
            if nt < 0:
                raise VartengError(f"{r.joint}.{r.dof}: the key at {r.time} s would move before 0 s")
        moved.sort(key=lambda m: m[0].time, reverse=dt > 0)  # as in move_keys: never onto each other
        ops: list[Op] = [("move", r.joint, r.dof, r.time, nt) for r, nt in moved if nt != r.time]
        if dv:
            for r, nt in moved:
                k = self.key_at(r)
                v = min(max(k.value + dv, 0.0), 1.0)
                if v != k.value:
                    ops.append(("set", r.joint, r.dof, nt, replace(k, time=nt, value=v)))
        return ops

    def nudge(self, ticks: int = 0, dv: float = 0.0) -> list[KeyRef]:
        """The arrow keys on selected keys: move them ``ticks`` ticks of the player's clock in
        time and ``dv`` in value (one undo step)."""
        return self.drag_keys(None, ticks / self.player.rate, dv)

    def preview(self, ops: list[Op]):
        """``(action, clip)``: a copy of the action with ``ops`` applied, compiled (what the
        action would play if the drag under way were released now), or None if the edit would be
        refused. The action itself does not change. For key operations the copy shares the
        channels they do not touch with the action (treat it as read-only) and only the touched
        channels are compiled: a drag frame costs what its channels cost, not the action."""
        keys = _channels_of(ops)
        try:
            if keys is None:  # an edit of the whole action (speed, loop, settings): a full copy
                act, base = self.action.copy(), None
            else:
                base = self._preview_base
                if base is None or base.source != self.action.uid or base.version != self.action.version:
                    base = self._preview_base = self.action.compile(self.skeleton, reuse=base)
                act = self.action.trial_copy(keys)
            apply_all(act, ops)
            return act, act.compile(self.skeleton, reuse=base)
        except VartengError:
            return None

    def move_key(self, ref: KeyRef, time: float | None = None, value: float | None = None) -> KeyRef:
        """Drag one key to ``time`` and/or ``value`` (the curve editor); one undo step."""
        k = self.key_at(ref)
        ops: list[Op] = []
        t = ref.time
        if time is not None and key_time(time) != ref.time:
            t = key_time(time)
            if t < 0:
                raise VartengError(f"key time {t} s is before 0")
            ops.append(("move", ref.joint, ref.dof, ref.time, t))
        if value is not None and float(value) != k.value:
            ops.append(("set", ref.joint, ref.dof, t, replace(k, time=t, value=float(value))))
        self._do(f"drag {ref.joint}.{ref.dof}", ops)
        new = KeyRef(ref.joint, ref.dof, t)
        if ref in self.selected_keys:
            self.selected_keys.discard(ref)
            self.selected_keys.add(new)
        return new

    def copy(self, refs: Iterable[KeyRef] | None = None) -> int:
        """Copy keys (default: the selected ones; with none selected, the selected joint's keys at
        the current time) to the clipboard, times relative to the earliest. Returns how many."""
        if refs is None and not self.selected_keys and self.selected is not None:
            refs = self.keys_at(self.selected, self.time)
        rs = self._refs(refs)
        t0 = min(r.time for r in rs)
        self.clipboard = [(r.joint, r.dof, replace(self.key_at(r), time=key_time(r.time - t0), line=None))
                          for r in rs]
        return len(rs)

    def paste(self, time: float | None = None) -> list[KeyRef]:
        """Paste the clipboard at ``time`` (default: now): keys already there take the pasted
        values and parameters. One undo step; the pasted keys become the selection."""
        if not self.clipboard:
            raise VartengError("the clipboard is empty (copy some keys first)")
        t0 = key_time(self.time if time is None else time)
        ops, refs = [], []
        for j, d, k in self.clipboard:
            t = key_time(t0 + k.time)
            params = {n: getattr(k, n) for n in KEY_PARAMS + ("interpolation",)}
            ops.append(self._put_op(j, d, t, k.value, params))
            refs.append(KeyRef(j, d, t))
        self._do(f"paste {len(ops)} key{'s' * (len(ops) != 1)}", ops)
        self.selected_keys = set(refs)
        return refs

    # -- interpolation and time control -----------------------------------------------------------
    def set_interpolation(self, kind: str | None, joint: str | int | None = None,
                          dof: str | int | None = None, keys: Iterable[KeyRef] | None = None,
                          **params) -> None:
        """Set the interpolation type: of ``keys`` (the segments leaving them), else of one DOF's
        channel, one joint, or the whole action (no joint). ``kind`` None: inherited. ``params``:
        ``tension``/``continuity``/``bias``/``min``/``max`` for a channel."""
        if keys is not None:
            ops: list[Op] = []
            for r in self._refs(keys):
                k = self.key_at(r)
                ops.append(("set", r.joint, r.dof, r.time, replace(k, interpolation=kind)))
            self._do(f"interpolation {kind}", ops)
            return
        name = None if joint is None else self._name(joint)
        d = None if dof is None else dof_id(dof)
        if name is None and d is not None:
            raise VartengError("a DOF's interpolation needs its joint")
        s = replace(current_settings(self.action, name, d), interpolation=kind, **params)
        self._do(f"interpolation {kind}", [("settings", name, d, s)])

    def set_channel_interpolation(self, joint: str | int, kind: str | None) -> None:
        """Set every animated DOF of ``joint`` to ``kind`` (one undo step)."""
        name = self._name(joint)
        ops: list[Op] = []
        for _, d in self.joint_dofs(name):
            if (name, d) in self.action.channels:
                s = replace(current_settings(self.action, name, d), interpolation=kind)
                ops.append(("settings", name, d, s))
        if not ops:
            raise VartengError(f"{name} has no keys in this action")
        self._do(f"interpolation {kind}", ops)

    def set_tangents(self, ref: KeyRef, **params) -> None:
        """Tangent parameters of one key: ``in_slope``/``out_slope`` (per second, hermite),
        ``tension``/``continuity``/``bias`` (tcb), ``in_dt``/``in_dv``/``out_dt``/``out_dv``
        (Bézier handles, seconds and normalised value relative to the key); None clears one."""
        bad = set(params) - set(KEY_PARAMS)
        if bad:
            raise VartengError(f"not tangent parameters: {', '.join(sorted(bad))}")
        k = self.key_at(ref)
        op = ("set", ref.joint, ref.dof, ref.time, replace(k, **params))
        self._do(f"tangents {ref.joint}.{ref.dof}", [op])

    def set_delay(self, joint: str | int, dof: str | int | None = None, delay: float | None = None,
                  advance: float | None = None) -> None:
        """The thesis' time control: ``joint``'s channels (or one DOF's) start ``delay`` s later
        and end ``advance`` s earlier than the action (None: keep; use 0 to clear)."""
        name = self._name(joint)
        d = None if dof is None else dof_id(dof)
        s = current_settings(self.action, name, d)
        if delay is not None:
            s = replace(s, delay=float(delay) or None)
        if advance is not None:
            s = replace(s, advance=float(advance) or None)
        self._do(f"time control {name}" + (f".{d}" if d else ""), [("settings", name, d, s)])

    def set_speed(self, speed: float) -> None:
        self._do("speed", [("speed", float(speed))])

    def set_duration(self, duration: float | None) -> None:
        self._do("duration", [("duration", None if duration is None else float(duration))])

    def set_loop(self, loop: str | bool) -> None:
        self._do("loop", [("loop", loop)])

    # -- files ------------------------------------------------------------------------------------
    def _as_keyframe(self, act):
        if isinstance(act, KeyframeAction):
            if act.skeleton is None:
                act.skeleton = self.skeleton
            act.compile(self.skeleton)  # names and meaning checked against this body
            self.format = "keyframe"
            return act
        if getattr(act, "kind", None) == "joint-mover":
            with warnings.catch_warnings(record=True) as w:
                warnings.simplefilter("always")
                kf = to_keyframe(act, self.scene)
            for x in w:
                self.note(str(x.message))
            kf.path = getattr(act, "path", None)
            self.format = "joint-mover"
            return kf
        raise VartengError(f"cannot edit {type(act).__name__}: expected a keyframe or joint-mover action")

    def _load(self, path: Path) -> KeyframeAction:
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            act = load_action(path, self.scene)
        for x in w:
            self.note(str(x.message))
        return self._as_keyframe(act)

    def open(self, path: str | os.PathLike[str], force: bool = False) -> bool:
        """Open an action file of either format in place of the current action. With unsaved
        changes and not ``force``, asks first (:attr:`prompt`) and returns False. A file that
        cannot be read or is not a valid action for this body leaves the current action as it
        was: the message is in :attr:`error` and the result is False."""
        p = Path(path)
        if self.dirty and not force:
            self.prompt = Prompt("open", p, f"'{self.action.name}' has unsaved changes. Discard them and "
                                 f"open {p.name}?")
            return False
        fmt_before = self.format
        try:
            act = self._load(p)
        except VartengError as e:
            self.format = fmt_before
            self.error = str(e)
            self.note(self.error)
            return False
        self._replace(act)
        self.path = p
        self.recent.add(p)
        self.note(f"opened {p}")
        self._watch()
        return True

    def _replace(self, act: KeyframeAction) -> None:
        self.handle.replace(act, crossfade=0.0)
        self.player.tick_once()  # the swap happens at this tick's boundary
        self.history.clear(saved=True)
        self.selected_keys.clear()
        self.pose_edit.clear()
        self.error = None
        self.seek(0.0)

    def new(self, force: bool = False) -> bool:
        """Start a new action: one key per DOF of the rest pose at 0 s, 1 s long."""
        if self.dirty and not force:
            self.prompt = Prompt("new", None, f"'{self.action.name}' has unsaved changes. Discard them?")
            return False
        act = self._rest_action()
        self.format = "keyframe"
        self._replace(act)
        self.history.mark_changed()
        self.path = None
        self._watch()
        return True

    def _rest_action(self) -> KeyframeAction:
        """A 1 s action keying every DOF at its rest position at 0 s."""
        act = KeyframeAction(name="new", duration=1.0, skeleton=self.skeleton)
        rest = self.skeleton.rest_pose()
        for d, name in enumerate(self.skeleton.dof_names):
            j, did = name.rsplit(".", 1)
            act.add_key(j, did, 0.0, float(rest[d]))
        if not act.channels:
            raise VartengError("the scene has no joints with DOFs: there is nothing to animate")
        return act

    def save(self, path: str | os.PathLike[str] | None = None, format: str | None = None) -> bool:
        """Write the action to ``path`` (default: the open file) as ``format`` (``keyframe`` or
        ``joint-mover``; default: the format it was opened in). On failure (an unwritable path, an
        action joint-mover XML cannot express) returns False with the message in :attr:`error`;
        the action and its unsaved changes stay."""
        fmt_ = format or self.format
        if fmt_ not in FORMATS:
            self.error = f"unknown format '{fmt_}' (expected {' or '.join(FORMATS)})"
            return False
        if path is None and self.path is None:
            self.error = "the action has no file yet: save it with a name"
            return False
        p = Path(path) if path is not None else self.path
        try:
            with warnings.catch_warnings(record=True) as w:
                warnings.simplefilter("always")
                out = self.action if fmt_ == "keyframe" else to_joint_mover(self.action)
            out.save(p)
        except VartengError as e:
            self.error = f"not saved: {e}"
            self.note(self.error)
            return False
        for x in w:
            self.note(str(x.message))
        self.path, self.format = p, fmt_
        self._written = _digest(p)
        self.history.mark_saved()
        self.error = None
        self.recent.add(p)
        self.note(f"saved {p} ({fmt_})")
        self._watch()
        return True

    def answer(self, choice: str) -> bool:
        """Answer the pending :attr:`prompt`: ``discard`` (go on, losing the changes), ``save``
        (save, then go on; a failed save stops), or ``cancel``. Returns True if it went on."""
        pr = self.prompt
        self.prompt = None
        if pr is None or choice == "cancel":
            return False
        if choice == "save" and not self.save():
            return False
        if pr.kind == "open":
            return self.open(pr.path, force=True)
        if pr.kind == "new":
            return self.new(force=True)
        return True  # quit

    def request_quit(self) -> bool:
        """True if the editor may close now; with unsaved changes asks first (:attr:`prompt`)."""
        if self.dirty:
            self.prompt = Prompt("quit", None, f"'{self.action.name}' has unsaved changes. Quit anyway?")
            return False
        return True

    # -- hot reload -------------------------------------------------------------------------------
    def _watch(self) -> None:
        if self._watcher is not None:
            self._watcher.close()
            self._watcher = None
        if self.watch and self.path is not None and self.path.is_file():
            from ..runtime.watch import FileWatcher

            self._watcher = FileWatcher(self.path, lambda p: load_action(p, self.scene), settle=0.05)

    def _take_reloads(self) -> None:
        if self._watcher is None:
            return
        for r in self._watcher.poll():
            if not r.ok:
                self.error = f"reload failed, keeping the action: {r.error}"
                self.last_reload = "reload failed (kept the action)"
                self.note(self.error)
                continue
            try:
                act = self._as_keyframe(r.value)
            except VartengError as e:
                self.error = f"reload failed, keeping the action: {e}"
                self.last_reload = "reload failed (kept the action)"
                continue
            if act == self.action or (self._written is not None and _digest(r.path) == self._written):
                continue  # our own save coming back
            if self.dirty:
                self.note(f"{r.path.name} changed on disk; your unsaved changes are kept (open it to reload)")
                continue
            t = self.time
            self._replace(act)
            self.seek(t)
            self.note(f"reloaded {r.path.name}")
            self.last_reload = f"reloaded {r.path.name}"

    def close(self) -> None:
        """Stop watching the open file."""
        if self._watcher is not None:
            self._watcher.close()
            self._watcher = None


def _digest(path: Path) -> bytes | None:
    import hashlib

    from ..files import read_bytes_bounded
    from ..limits import MAX_XML_BYTES

    try:  # bounded, regular files only (varteng.files)
        return hashlib.blake2b(read_bytes_bounded(path, MAX_XML_BYTES), digest_size=16).digest()
    except (OSError, VartengError):
        return None


__all__ = ["Editor", "KeyRef", "PoseEdit", "Prompt", "key_time"]
