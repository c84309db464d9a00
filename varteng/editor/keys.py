"""The keys of ``varteng play`` and ``varteng edit``: one table, so that a key does the same thing
in both windows (H shows it in either, :data:`KEYS`)."""

from __future__ import annotations

#: (key, what it does, where: "both", "edit" or "play")
KEYS: list[tuple[str, str, str]] = [
    ("Space", "play / pause", "both"),
    ("Left / Right", "one tick back / forward", "both"),
    ("Home", "go to the start", "both"),
    ("S", "skeleton overlay", "both"),
    ("H", "show / hide this help", "both"),
    ("Ctrl+Q", "quit (edit: asks first when there are unsaved changes)", "both"),
    ("[ / ]", "play slower / faster (halves / doubles the speed)", "play"),
    ("K / Shift+K", "key the selected joint / the whole body", "edit"),
    ("Delete", "delete the selected keys", "edit"),
    ("arrows (keys selected)", "nudge them a tick / 0.01 (Shift: x10)", "edit"),
    ("Ctrl+Z / Ctrl+Y", "undo / redo", "edit"),
    ("Ctrl+C / Ctrl+V", "copy / paste keys", "edit"),
    ("Ctrl+S / Ctrl+O", "save / open", "edit"),
    ("I", "IK mode", "edit"),
    ("F", "frame all curves", "edit"),
    ("Esc", "clear the key selection", "edit"),
]


def help_lines(where: str) -> list[str]:
    """The lines of the help of ``where`` (``play`` or ``edit``)."""
    rows = [(k, v) for k, v, w in KEYS if w in ("both", where)]
    width = max(len(k) for k, _ in rows)
    return [f"{k:<{width}}  {v}" for k, v in rows]


def status_text(time: float, paused: bool, speed: float, reload: str | None) -> str:
    """The status line: time (s), playing or paused, speed, the last reload's result."""
    parts = [f"t {time:7.3f} s", "paused" if paused else "playing", f"speed {speed:g}x"]
    if reload:
        parts.append(reload)
    return "   ".join(parts)
