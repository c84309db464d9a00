"""Scripted editor runs: recorded mouse and keyboard events fed to the editor as a person's hands
would give them (``varteng edit --replay events.json``), through the real window's input path
(the GLFW callbacks of :mod:`varteng.editor.glfw_input`, under any X server such as Xvfb) or the
headless frame (ImGui's input queue of an EGL offscreen interface).

The events file is JSON: an object ``{"size": [W, H], "events": [...]}`` (``size`` optional: the
window size the coordinates were recorded in, which must then equal the editor's) or the list of
events alone. Each event is an object with a ``type`` and an optional ``t`` (seconds since the
start; non-decreasing; an event without one comes 1/60 s after the one before)::

    {"t": 0.50, "type": "move", "x": 412, "y": 530}          the mouse moves to window pixel x, y
    {"t": 0.55, "type": "press", "button": "left"}           a button goes down (left, right, middle)
    {"t": 0.60, "type": "release", "button": "left"}         ... and up
    {"t": 0.70, "type": "key", "key": "z", "mods": ["ctrl"]} a key typed (down, then up a frame later)
    {"type": "key_down", "key": "shift"}, {"type": "key_up", "key": "shift"}     held keys
    {"type": "wheel", "dy": 1}                               the mouse wheel (dx, dy notches)
    {"type": "text", "text": "walk2.xml"}                    characters typed into a text field
    {"t": 2.0, "type": "wait"}                               nothing: time passes (playback runs)

Coordinates are window pixels from the top-left corner, as a recorder sees them. Keys: ``a``-``z``,
``0``-``9``, ``space``, ``enter``, ``escape``, ``tab``, ``backspace``, ``delete``, ``insert``,
``left``, ``right``, ``up``, ``down``, ``home``, ``end``, ``page_up``, ``page_down``, ``shift``,
``ctrl``, ``alt``; ``mods`` any of ``ctrl``, ``shift``, ``alt``.

Timing: the replay draws one frame before each event, of ``dt`` = the event's time minus the
previous frame's (so a 2 s gap while playing plays 2 s), then feeds the event; after the last event
it draws :data:`SETTLE_FRAMES` frames of 1/60 s so its effect shows. A ``key`` takes two frames
(down, up). The whole file is checked before the first event is fed: an unknown type or key, a
coordinate outside the window, a time that goes back, too many events — a
:class:`~varteng.errors.VartengError` naming the file and the event's index, and the editor is
left untouched.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import dataclass

from ..errors import VartengError

MAX_EVENTS = 100_000          # events of one file
MAX_REPLAY_SECONDS = 3600.0   # the latest event time
MAX_EVENT_BYTES = 16 * 1024 * 1024
SETTLE_FRAMES = 2
FRAME = 1.0 / 60.0

TYPES = ("move", "press", "release", "key", "key_down", "key_up", "wheel", "text", "wait")
BUTTONS = {"left": 0, "right": 1, "middle": 2}
MODS = ("ctrl", "shift", "alt")
NAMED_KEYS = ("space", "enter", "escape", "tab", "backspace", "delete", "insert", "left", "right", "up",
              "down", "home", "end", "page_up", "page_down", "shift", "ctrl", "alt")
KEYS = tuple("abcdefghijklmnopqrstuvwxyz") + tuple("0123456789") + NAMED_KEYS


@dataclass
class Event:
    """One checked event: ``index`` in the file, ``type``, time ``t`` (s) and its fields."""

    index: int
    type: str
    t: float
    x: float = 0.0
    y: float = 0.0
    button: int = 0
    key: str = ""
    mods: tuple[str, ...] = ()
    dx: float = 0.0
    dy: float = 0.0
    text: str = ""


def load_events(path: str | os.PathLike[str], size: tuple[int, int]) -> list[Event]:
    """The events of the JSON file ``path``, checked against a window of ``size`` (W, H) pixels."""
    from ..files import read_text_bounded

    text = read_text_bounded(path, MAX_EVENT_BYTES, errors="strict")
    where = os.fspath(path)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise VartengError(f"not JSON: {e.msg}", where, e.lineno) from None
    return parse_events(data, size, where)


def parse_events(data, size: tuple[int, int], where: str = "events") -> list[Event]:
    """Check the decoded events file ``data`` (see the module doc) for a window of ``size``."""
    if isinstance(data, dict):
        unknown = set(data) - {"size", "events"}
        if unknown:
            raise VartengError(f"unknown top-level field(s) {', '.join(sorted(unknown))} (expected size, events)",
                               where)
        if "size" in data:
            s = data["size"]
            if (not isinstance(s, list) or len(s) != 2
                    or [int(v) if _is_num(v) else None for v in s] != [int(size[0]), int(size[1])]):
                raise VartengError(f"the events were recorded in a {s} window, but the editor's is "
                                   f"{size[0]}x{size[1]} (give --size {_size_text(s)})", where)
        data = data.get("events")
    if not isinstance(data, list):
        raise VartengError("expected a list of events (or an object with 'events')", where)
    if len(data) > MAX_EVENTS:
        raise VartengError(f"{len(data)} events: more than {MAX_EVENTS}", where)
    out: list[Event] = []
    t = 0.0
    for i, raw in enumerate(data):
        ev = _event(i, raw, t, size, where)
        t = ev.t
        out.append(ev)
    return out


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _size_text(s) -> str:
    try:
        return f"{int(s[0])}x{int(s[1])}"
    except (TypeError, ValueError, IndexError):
        return "WxH"


_FIELDS = {"move": {"x", "y"}, "press": {"button"}, "release": {"button"}, "key": {"key", "mods"},
           "key_down": {"key", "mods"}, "key_up": {"key", "mods"}, "wheel": {"dx", "dy"},
           "text": {"text"}, "wait": set()}


def _event(i: int, raw, t_prev: float, size: tuple[int, int], where: str) -> Event:
    def bad(msg: str) -> VartengError:
        kind = raw.get("type") if isinstance(raw, dict) else None
        return VartengError(f"event {i}{f' ({kind})' if isinstance(kind, str) else ''}: {msg}", where)

    if not isinstance(raw, dict):
        raise bad(f"expected an object, got {type(raw).__name__}")
    kind = raw.get("type")
    if kind not in TYPES:
        raise bad(f"unknown event type {kind!r} (known: {', '.join(TYPES)})")
    t = raw.get("t", t_prev + FRAME if i else 0.0)
    if not _is_num(t) or not 0.0 <= t <= MAX_REPLAY_SECONDS:
        raise bad(f"t={t!r} must be a number of seconds in [0, {MAX_REPLAY_SECONDS:g}]")
    if t < t_prev:
        raise bad(f"t={t} s is before the previous event's {t_prev} s (events come in time order)")
    unknown = set(raw) - _FIELDS[kind] - {"type", "t"}
    if unknown:
        raise bad(f"unknown field(s) {', '.join(sorted(unknown))}")
    ev = Event(i, kind, float(t))
    msg = _PARSE[kind](ev, raw, size) if kind in _PARSE else None
    if msg:
        raise bad(msg)
    return ev


def _move(ev: Event, raw: dict, size: tuple[int, int]) -> str | None:
    w, h = size
    for n, hi in (("x", w), ("y", h)):
        v = raw.get(n)
        if not _is_num(v):
            return f"{n}={v!r} must be a number of pixels"
        if not 0 <= v < hi:
            return f"{n}={v:g} is outside the {w}x{h} window (0 <= {n} < {hi})"
    ev.x, ev.y = float(raw["x"]), float(raw["y"])
    return None


def _button(ev: Event, raw: dict, size) -> str | None:
    b = raw.get("button", "left")
    if b not in BUTTONS:
        return f"button {b!r} (expected {', '.join(BUTTONS)})"
    ev.button = BUTTONS[b]
    return None


def _key(ev: Event, raw: dict, size) -> str | None:
    k = raw.get("key")
    if not isinstance(k, str) or k.lower() not in KEYS:
        return f"unknown key {k!r} (keys: a-z, 0-9, {', '.join(NAMED_KEYS)})"
    mods = raw.get("mods", [])
    if not isinstance(mods, list) or any(m not in MODS for m in mods):
        return f"mods {mods!r} must be a list of {', '.join(MODS)}"
    ev.key, ev.mods = k.lower(), tuple(mods)
    return None


def _wheel(ev: Event, raw: dict, size) -> str | None:
    for n in ("dx", "dy"):
        v = raw.get(n, 0.0)
        if not _is_num(v) or abs(v) > 100:
            return f"{n}={v!r} must be a number of notches within ±100"
    ev.dx, ev.dy = float(raw.get("dx", 0.0)), float(raw.get("dy", 0.0))
    return None


def _text(ev: Event, raw: dict, size) -> str | None:
    s = raw.get("text")
    if not isinstance(s, str) or len(s) > 10_000:
        return "text must be a string of at most 10000 characters"
    ev.text = s
    return None


_PARSE = {"move": _move, "press": _button, "release": _button, "key": _key, "key_down": _key, "key_up": _key,
          "wheel": _wheel, "text": _text}


class ImGuiSink:
    """Feeds events to the current ImGui context's input queue (the headless frame)."""

    def __init__(self, imgui):
        self.imgui = imgui
        self.io = imgui.get_io()
        K = imgui.Key
        self._keys = {c: getattr(K, c) for c in "abcdefghijklmnopqrstuvwxyz"}
        self._keys.update({d: getattr(K, f"_{d}") for d in "0123456789"})
        named = {"space": "space", "enter": "enter", "escape": "escape", "tab": "tab", "backspace": "backspace",
                 "delete": "delete", "insert": "insert", "left": "left_arrow", "right": "right_arrow",
                 "up": "up_arrow", "down": "down_arrow", "home": "home", "end": "end", "page_up": "page_up",
                 "page_down": "page_down", "shift": "left_shift", "ctrl": "left_ctrl", "alt": "left_alt"}
        self._keys.update({n: getattr(K, k) for n, k in named.items()})
        self._mods = {"ctrl": K.mod_ctrl, "shift": K.mod_shift, "alt": K.mod_alt}

    def cursor(self, x: float, y: float) -> None:
        self.io.add_mouse_pos_event(x, y)

    def button(self, b: int, down: bool) -> None:
        self.io.add_mouse_button_event(b, down)

    def wheel(self, dx: float, dy: float) -> None:
        self.io.add_mouse_wheel_event(dx, dy)

    def key(self, name: str, down: bool, mods: tuple[str, ...]) -> None:
        held = set(mods) | ({name} if name in self._mods and down else set())
        for m, k in self._mods.items():
            self.io.add_key_event(k, m in held)
        self.io.add_key_event(self._keys[name], down)

    def char(self, c: str) -> None:
        self.io.add_input_character(ord(c))


class GlfwSink:
    """Feeds events through the window's GLFW callbacks (:class:`~varteng.editor.glfw_input.ImGuiInput`),
    the very functions the window system calls: window coordinates, GLFW key codes and modifiers."""

    def __init__(self, inp):
        self.inp = inp
        g = self.g = inp.g
        self._keys = {c: getattr(g, f"KEY_{c.upper()}") for c in "abcdefghijklmnopqrstuvwxyz0123456789"}
        named = {"space": "SPACE", "enter": "ENTER", "escape": "ESCAPE", "tab": "TAB", "backspace": "BACKSPACE",
                 "delete": "DELETE", "insert": "INSERT", "left": "LEFT", "right": "RIGHT", "up": "UP",
                 "down": "DOWN", "home": "HOME", "end": "END", "page_up": "PAGE_UP", "page_down": "PAGE_DOWN",
                 "shift": "LEFT_SHIFT", "ctrl": "LEFT_CONTROL", "alt": "LEFT_ALT"}
        self._keys.update({n: getattr(g, f"KEY_{k}") for n, k in named.items()})
        self._mods = {"ctrl": g.MOD_CONTROL, "shift": g.MOD_SHIFT, "alt": g.MOD_ALT}

    def cursor(self, x: float, y: float) -> None:
        self.inp.on_cursor(None, x, y)  # window coordinates, as GLFW reports them

    def button(self, b: int, down: bool) -> None:
        self.inp.on_button(None, b, self.g.PRESS if down else self.g.RELEASE, 0)

    def wheel(self, dx: float, dy: float) -> None:
        self.inp.on_scroll(None, dx, dy)

    def key(self, name: str, down: bool, mods: tuple[str, ...]) -> None:
        held = set(mods) | ({name} if name in self._mods and down else set())
        bits = 0
        for m in held:
            bits |= self._mods[m]
        self.inp.on_key(None, self._keys[name], 0, self.g.PRESS if down else self.g.RELEASE, bits)

    def char(self, c: str) -> None:
        self.inp.on_char(None, ord(c))


def replay(events: list[Event], sink, draw: Callable[[float], None], stop: Callable[[], bool] | None = None) -> int:
    """Feed ``events`` to ``sink``, calling ``draw(dt)`` (one frame of ``dt`` seconds) before each
    and :data:`SETTLE_FRAMES` times after the last (see the module doc). ``stop()`` true ends the
    run early (the interface was closed). Returns the number of frames drawn."""
    frames = 0
    t = 0.0
    for ev in events:
        draw(max(ev.t - t, 0.0) if frames else FRAME)
        frames += 1
        t = ev.t
        if stop is not None and stop():
            return frames
        _feed(ev, sink, draw)
        if ev.type == "key":
            frames += 1
    for _ in range(SETTLE_FRAMES):
        draw(FRAME)
        frames += 1
    return frames


def _feed(ev: Event, sink, draw: Callable[[float], None]) -> None:
    if ev.type == "move":
        sink.cursor(ev.x, ev.y)
    elif ev.type in ("press", "release"):
        sink.button(ev.button, ev.type == "press")
    elif ev.type == "wheel":
        sink.wheel(ev.dx, ev.dy)
    elif ev.type == "key":
        sink.key(ev.key, True, ev.mods)
        draw(0.0)
        sink.key(ev.key, False, ev.mods)
        for m in ev.mods:  # a typed key's modifiers go up with it
            sink.key(m, False, ())
    elif ev.type in ("key_down", "key_up"):
        sink.key(ev.key, ev.type == "key_down", ev.mods)
    elif ev.type == "text":
        for c in ev.text:
            sink.char(c)


__all__ = ["Event", "GlfwSink", "ImGuiSink", "load_events", "parse_events", "replay"]
