"""The editor's interface drawn offscreen, as the editor tests drive it."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from varteng.editor import Editor
from varteng.editor.app import App
from varteng.render import Offscreen


@contextmanager
def offscreen_editor(scene, size: tuple[int, int], frames_first: int = 0) -> Iterator[tuple]:
    """(app, surface, editor): the interface over the walk on ``scene``, drawn into an offscreen
    surface of ``size`` pixels (``frames_first`` frames drawn already, so its layout is known)."""
    ed = Editor(scene, recent=None)
    with Offscreen(size) as surf:
        app = App(ed, surf.ctx, size)
        try:
            frames(app, surf, frames_first)
            yield app, surf, ed
        finally:
            app.release()


def frames(app, surf, n: int = 1):
    """Draw ``n`` frames of 1/60 s; the last frame's pixels."""
    for _ in range(n):
        app.frame(1 / 60, surf.fbo)
    return surf.read()
