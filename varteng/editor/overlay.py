"""Text over a window's 3D picture (Dear ImGui, drawn after the scene): the status line of
``varteng play`` at the bottom and, when asked (H), the help in the middle. Needs imgui-bundle
(the ``editor`` extra); :func:`make_overlay` gives None without it."""

from __future__ import annotations


class TextOverlay:
    """An ImGui context of its own on the current moderngl context, for display only."""

    def __init__(self, ctx):
        from imgui_bundle import imgui

        self.imgui = imgui
        self._ctx = imgui.create_context()
        io = imgui.get_io()
        io.set_ini_filename("")
        imgui.style_colors_dark()
        if not imgui.backends.opengl3_init("#version 330"):
            imgui.destroy_context(self._ctx)
            raise RuntimeError("no OpenGL 3.3 functions for Dear ImGui")
        self.frames = 0
        self.shown: tuple[str, list[str] | None] = ("", None)  # what the last frame drew

    def draw(self, fbo, size: tuple[int, int], status: str, help_lines: list[str] | None, dt: float) -> None:
        imgui = self.imgui
        imgui.set_current_context(self._ctx)
        io = imgui.get_io()
        io.display_size = imgui.ImVec2(*size)
        io.delta_time = max(float(dt), 1e-4)
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
                 | imgui.WindowFlags_.no_inputs | imgui.WindowFlags_.no_saved_settings)
        imgui.set_next_window_pos(imgui.ImVec2(6, size[1] - 6), imgui.Cond_.always, imgui.ImVec2(0, 1))
        imgui.set_next_window_bg_alpha(0.6)
        imgui.begin("##status", None, flags)
        imgui.text(status + "    H: help")
        imgui.end()
        if help_lines:
            imgui.set_next_window_pos(imgui.ImVec2(size[0] / 2, size[1] / 2), imgui.Cond_.always,
                                      imgui.ImVec2(0.5, 0.5))
            imgui.set_next_window_bg_alpha(0.85)
            imgui.begin("##help", None, flags)
            for line in help_lines:
                imgui.text(line)
            imgui.end()
        imgui.render()
        fbo.use()
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        self.frames += 1
        self.shown = (status, help_lines)

    def release(self) -> None:
        imgui = self.imgui
        imgui.set_current_context(self._ctx)
        imgui.backends.opengl3_shutdown()
        imgui.destroy_context(self._ctx)


def make_overlay(ctx) -> TextOverlay | None:
    """A :class:`TextOverlay`, or None when imgui-bundle is not installed (the window title then
    carries the status line alone)."""
    try:
        return TextOverlay(ctx)
    except (ImportError, RuntimeError):
        return None
