"""GLFW input fed to Dear ImGui: the window's callbacks (pyGLFW) turned into ImGui IO events.

imgui-bundle's own GLFW backend binds its own copy of the GLFW library; mixing it with pyGLFW's is
fragile, so the editor installs plain pyGLFW callbacks and calls ``io.add_*_event`` itself.
"""

from __future__ import annotations


def _key_map(glfw, Key) -> dict[int, int]:
    m = {getattr(glfw, f"KEY_{c}"): getattr(Key, c.lower()) for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"}
    m.update({getattr(glfw, f"KEY_{d}"): getattr(Key, f"_{d}", None) for d in "0123456789"})
    named = {
        "SPACE": "space", "ENTER": "enter", "ESCAPE": "escape", "BACKSPACE": "backspace", "TAB": "tab",
        "DELETE": "delete", "INSERT": "insert", "LEFT": "left_arrow", "RIGHT": "right_arrow",
        "UP": "up_arrow", "DOWN": "down_arrow", "HOME": "home", "END": "end", "PAGE_UP": "page_up",
        "PAGE_DOWN": "page_down", "LEFT_CONTROL": "left_ctrl", "RIGHT_CONTROL": "right_ctrl",
        "LEFT_SHIFT": "left_shift", "RIGHT_SHIFT": "right_shift", "LEFT_ALT": "left_alt",
        "RIGHT_ALT": "right_alt", "KP_ENTER": "keypad_enter", "PERIOD": "period", "MINUS": "minus",
        "SLASH": "slash",
    }
    for g, k in named.items():
        m[getattr(glfw, f"KEY_{g}")] = getattr(Key, k)
    return {g: k for g, k in m.items() if k is not None}


class ImGuiInput:
    """Installs mouse, wheel, key and character callbacks on ``window`` (a
    :class:`varteng.render.Window`) that feed the current ImGui context."""

    def __init__(self, window, app):
        from imgui_bundle import imgui

        self.imgui = imgui
        self.window, self.app = window, app
        g = self.g = window.glfw
        self.keys = _key_map(g, imgui.Key)
        g.set_cursor_pos_callback(window.handle, self.on_cursor)
        g.set_mouse_button_callback(window.handle, self.on_button)
        g.set_scroll_callback(window.handle, self.on_scroll)
        g.set_key_callback(window.handle, self.on_key)
        g.set_char_callback(window.handle, self.on_char)

    def _scale(self) -> tuple[float, float]:
        w, h = self.g.get_window_size(self.window.handle)
        fw, fh = self.window.size
        return (fw / w if w else 1.0), (fh / h if h else 1.0)

    def on_cursor(self, _win, x: float, y: float) -> None:
        sx, sy = self._scale()
        self.imgui.get_io().add_mouse_pos_event(x * sx, y * sy)

    def on_button(self, _win, button: int, action: int, _mods: int) -> None:
        if 0 <= button < 5:
            self.imgui.get_io().add_mouse_button_event(button, action == self.g.PRESS)

    def on_scroll(self, _win, dx: float, dy: float) -> None:
        self.imgui.get_io().add_mouse_wheel_event(dx, dy)

    def on_key(self, _win, key: int, _scancode: int, action: int, mods: int) -> None:
        io, g, K = self.imgui.get_io(), self.g, self.imgui.Key
        io.add_key_event(K.mod_ctrl, bool(mods & g.MOD_CONTROL))
        io.add_key_event(K.mod_shift, bool(mods & g.MOD_SHIFT))
        io.add_key_event(K.mod_alt, bool(mods & g.MOD_ALT))
        k = self.keys.get(key)
        if k is not None and action in (g.PRESS, g.RELEASE):
            io.add_key_event(k, action == g.PRESS)

    def on_char(self, _win, codepoint: int) -> None:
        self.imgui.get_io().add_input_character(codepoint)

    def new_frame(self) -> None:
        """Nothing to poll: GLFW delivers events in ``swap()``; kept as the per-frame hook."""
