"""Undo and redo for the editor: every edit is a list of small operations on the playing
:class:`~varteng.runtime.keyframe.KeyframeAction`, each applied through the action's own edit API.

Applying an operation returns its inverse (computed from the action just before the change), so a
command is undone by applying the inverses in reverse order, and redone by applying the inverses
of those. Nothing keeps a second copy of the action: the history holds only the keys and settings
an operation replaced. A command whose operations fail part-way is rolled back before the error
is raised, so a refused edit leaves the action exactly as it was.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass, replace
from typing import Any

from ..errors import VartengError
from ..runtime.keyframe import KEY_PARAMS, SETTING_PARAMS, Key, KeyframeAction, Settings

# Operations are tuples; the first item names them:
#   ("add", joint, dof, Key, Settings | None)   add a key (and restore the channel's settings)
#   ("del", joint, dof, time)                  delete the key at time
#   ("set", joint, dof, time, Key)             replace value and parameters of the key at time
#   ("move", joint, dof, time, new_time)       move a key in time
#   ("settings", joint | None, dof | None, Settings)   action / joint / DOF settings
#   ("speed", value), ("duration", value | None), ("loop", mode)
Op = tuple


def _key_params(k: Key) -> dict[str, Any]:
    return {n: getattr(k, n) for n in KEY_PARAMS + ("interpolation",)}


def _settings_params(s: Settings) -> dict[str, Any]:
    return {n: getattr(s, n) for n in SETTING_PARAMS}


def _find(act: KeyframeAction, joint: str, dof: str, time: float) -> Key:
    for k in act.keys(joint, dof):
        if k.time == time:
            return k
    raise VartengError(f"{joint}.{dof} has no key at {time} s")


def current_settings(act: KeyframeAction, joint: str | None, dof: str | None) -> Settings:
    """A copy of the settings an operation at this level would replace."""
    if joint is None:
        return replace(act.settings)
    if dof is None:
        return replace(act.joint_settings.get(joint) or Settings())
    ch = act.channels.get((joint, dof))
    if ch is None:
        raise VartengError(f"{joint}.{dof} has no keys in this action")
    return replace(ch.settings)


def apply_op(act: KeyframeAction, op: Op) -> Op:
    """Apply ``op`` to ``act`` through its edit API; returns the operation that undoes it."""
    kind = op[0]
    if kind == "add":
        _, j, d, key, settings = op
        act.add_key(j, d, key.time, key.value, **_key_params(key))
        if settings is not None and not settings.empty():
            act.set_interpolation(settings.interpolation, j, d, **_settings_params(settings))
        return ("del", j, d, key.time)
    if kind == "del":
        _, j, d, t = op
        old = replace(_find(act, j, d, t))
        ch = act.channels[(j, d)]
        settings = replace(ch.settings) if len(ch.keys) == 1 else None
        act.delete_key(j, d, t)
        return ("add", j, d, old, settings)
    if kind == "set":
        _, j, d, t, key = op
        old = replace(_find(act, j, d, t))
        act.set_key(j, d, t, key.value, **_key_params(key))
        return ("set", j, d, t, old)
    if kind == "move":
        _, j, d, t, nt = op
        act.move_key(j, d, t, nt)
        return ("move", j, d, nt, t)
    if kind == "settings":
        _, j, d, s = op
        old = current_settings(act, j, d)
        act.set_interpolation(s.interpolation, j, d, **_settings_params(s))
        return ("settings", j, d, old)
    if kind == "speed":
        old = act.speed
        act.set_speed(op[1])
        return ("speed", old)
    if kind == "duration":
        old = act.duration
        act.set_duration(op[1])
        return ("duration", old)
    if kind == "loop":
        old = act.loop
        act.set_loop(op[1])
        return ("loop", old)
    raise VartengError(f"unknown edit operation {kind!r}")


def apply_all(act: KeyframeAction, ops: list[Op]) -> list[Op]:
    """Apply ``ops`` in order; returns their inverses in the order that undoes them. If one fails,
    the ones already applied are undone and the error is raised."""
    done: list[Op] = []
    try:
        for op in ops:
            done.append(apply_op(act, op))
    except VartengError:
        for inv in reversed(done):
            apply_op(act, inv)
        raise
    done.reverse()
    return done


@dataclass
class Entry:
    """One undoable command: its label, the operations that undo it, a unique serial, and the
    player's pose state before it (DOFs no key drives keep their last value: undo puts it back)."""

    label: str
    undo: list[Op]
    serial: int
    state: Any = None


class History:
    """The undo and redo stacks (``limit`` commands deep, default 500) and the saved point, from
    which :attr:`dirty` follows: undoing back to what was saved makes the action clean again."""

    def __init__(self, limit: int = 500):
        if limit < 1:
            raise VartengError(f"the undo history needs at least one step, not {limit}")
        self.limit = int(limit)
        self._undo: deque[Entry] = deque(maxlen=self.limit)
        self._redo: list[Entry] = []
        self._serials = itertools.count(1)
        self._saved: int | None = 0  # serial at the top of the undo stack when saved (0: empty)
        self._base = 0               # serial meaning "nothing done since the start"

    def _top(self) -> int:
        return self._undo[-1].serial if self._undo else self._base

    @property
    def dirty(self) -> bool:
        return self._top() != self._saved

    def mark_saved(self) -> None:
        self._saved = self._top()

    def mark_changed(self) -> None:
        """Something not undoable changed the action (it can no longer be clean by undoing)."""
        self._saved = None

    def clear(self, saved: bool = True) -> None:
        self._undo.clear()
        self._redo.clear()
        self._base = next(self._serials)
        self._saved = self._base if saved else None

    def push(self, label: str, undo: list[Op], state: Any = None) -> None:
        if len(self._undo) == self._undo.maxlen:
            self._base = self._undo[0].serial  # the oldest step falls off: it is the new start
        self._undo.append(Entry(label, undo, next(self._serials), state))
        self._redo.clear()

    def undo(self, act: KeyframeAction) -> str | None:
        """Undo the last command on ``act``; returns its label (None when there is nothing)."""
        if not self._undo:
            return None
        e = self._undo[-1]
        redo = apply_all(act, e.undo)
        self._undo.pop()
        self._redo.append(Entry(e.label, redo, e.serial, e.state))
        return e.label

    def redo(self, act: KeyframeAction) -> str | None:
        if not self._redo:
            return None
        e = self._redo[-1]
        undo = apply_all(act, e.undo)
        self._redo.pop()
        self._undo.append(Entry(e.label, undo, e.serial, e.state))
        return e.label

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    @property
    def undo_state(self) -> Any:
        """The pose state saved before the command :meth:`undo` would undo (None if none)."""
        return self._undo[-1].state if self._undo else None

    @property
    def undo_label(self) -> str | None:
        return self._undo[-1].label if self._undo else None

    @property
    def redo_label(self) -> str | None:
        return self._redo[-1].label if self._redo else None

    def __len__(self) -> int:
        return len(self._undo)


__all__ = ["Entry", "History", "Op", "apply_all", "apply_op", "current_settings"]
