"""Mouse and keyboard of a :class:`~varteng.render.context.Window` driving a renderer's camera.

Left drag orbits, right or middle drag (or shift + left drag) pans, the wheel zooms; keys call the
handlers given by the program (``play`` binds space, arrows, R and K). Knows nothing of actions.
"""

from __future__ import annotations

from collections.abc import Callable

from .context import Window
from .renderer import Renderer


class Controls:
    """Installs GLFW callbacks on ``window`` that move ``renderer.camera``.

    ``keys`` maps GLFW key codes (``glfw.KEY_SPACE``…) to handlers called on press and repeat.
    ``orbit_speed`` is degrees per pixel dragged; ``zoom_step`` the distance factor per wheel notch.
    """

    def __init__(self, window: Window, renderer: Renderer, keys: dict[int, Callable[[], None]] | None = None,
                 orbit_speed: float = 0.4, zoom_step: float = 0.9):
        self.window, self.renderer = window, renderer
        self.keys = dict(keys or {})
        self.orbit_speed, self.zoom_step = orbit_speed, zoom_step
        self._drag: str | None = None
        self._last = (0.0, 0.0)
        g = window.glfw
        self._g = g
        g.set_key_callback(window.handle, self.on_key)
        g.set_mouse_button_callback(window.handle, self.on_button)
        g.set_cursor_pos_callback(window.handle, self.on_cursor)
        g.set_scroll_callback(window.handle, self.on_scroll)

    def on_key(self, _win, key: int, _scancode: int, action: int, _mods: int) -> None:
        if action in (self._g.PRESS, self._g.REPEAT):
            if key == self._g.KEY_ESCAPE and key not in self.keys:  # (a program may bind Esc itself)
                self.window.close()
            handler = self.keys.get(key)
            if handler is not None:
                handler()

    def on_button(self, _win, button: int, action: int, mods: int) -> None:
        g = self._g
        if action == g.PRESS:
            pan = button in (g.MOUSE_BUTTON_RIGHT, g.MOUSE_BUTTON_MIDDLE) or (mods & g.MOD_SHIFT)
            self._drag = "pan" if pan else "orbit"
            self._last = g.get_cursor_pos(self.window.handle)
        elif action == g.RELEASE:
            self._drag = None

    def on_cursor(self, _win, x: float, y: float) -> None:
        if self._drag is None:
            return
        dx, dy = x - self._last[0], y - self._last[1]
        self._last = (x, y)
        cam = self.renderer.camera
        if self._drag == "orbit":
            cam.orbit(-dx * self.orbit_speed, dy * self.orbit_speed)
        else:
            h = max(self.window.size[1], 1)
            cam.pan(-dx / h, dy / h)

    def on_scroll(self, _win, _dx: float, dy: float) -> None:
        self.renderer.camera.zoom(self.zoom_step ** dy)
