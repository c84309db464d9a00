"""The editor's interface: Dear ImGui (imgui-bundle, ImPlot for curves) on a moderngl context, with
four docked panels — the 3D view, the joint panel, the timeline and the curve editor — a menu bar,
a status line and the file dialogs. Every widget calls the command layer
(:class:`~varteng.editor.commands.Editor`); nothing here edits an action directly.

:class:`App` draws frames into any framebuffer of the context it was given: :func:`run_window` gives
it a GLFW window (input fed to ImGui from GLFW callbacks), :func:`screenshot` an EGL framebuffer
for one frame written to a PNG.

Keys (when no text field has the keyboard): Space play/pause, Left/Right one tick back/forward
(with keys selected: Left/Right nudge them one tick, Up/Down 0.01 in value; Shift: ten times),
Home start, K key the selected joint, Shift+K key the whole body, Delete delete the selected keys,
Ctrl+C/Ctrl+V copy/paste keys, Ctrl+Z undo, Ctrl+Y or Ctrl+Shift+Z redo, Ctrl+S save, Ctrl+O open,
I toggle IK mode, S toggle the skeleton overlay, F frame the curves, Esc clear the key selection.
Mouse in the 3D view: click a body part to select its joint; drag the selected joint to turn its
DOFs (horizontal: FLEX, vertical: ADDUCT, with Shift: TWIST) or, in IK mode, to pull it; drag
elsewhere to orbit, right/middle drag to pan, wheel to zoom. Timeline and curve editor: a click
picks the nearest key (or key column) within a few pixels, and pressing on it drags it (and every
other selected key) at once; Shift+click adds or removes keys; a drag from empty space selects
the keys inside its box; the curves follow a drag as it happens. In the curve editor the middle
button pans, the right one zooms to a box, the wheel zooms.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..errors import RenderError, VartengError
from .commands import Editor

PANELS = ("3D view", "Joint", "Curves", "Timeline")
RED = (0.95, 0.35, 0.3, 1.0)


class App:
    """The interface over ``editor``, drawing with the current GL context ``ctx`` (moderngl) into
    framebuffers of ``size`` (width, height) pixels."""

    def __init__(self, editor: Editor, ctx, size: tuple[int, int]):
        from imgui_bundle import imgui, implot

        from .curve_panel import CurvePanel
        from .joint_panel import JointPanel
        from .timeline import Timeline
        from .view3d import View3D

        self.imgui, self.implot = imgui, implot
        self.editor = editor
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        self._imgui_ctx = imgui.create_context()
        self._implot_ctx = implot.create_context()
        # the left button picks, drags and box-selects keys in the curve editor: ImPlot pans with
        # the middle button (the right one still zooms to a box, the wheel zooms)
        implot.get_input_map().pan = imgui.MouseButton_.middle
        io = imgui.get_io()
        io.set_ini_filename("")  # the layout is built in code: the same every start, and headless
        io.config_flags |= imgui.ConfigFlags_.docking_enable
        io.display_size = imgui.ImVec2(*self.size)
        imgui.style_colors_dark()
        # windows fill the whole interface: clearing with their colour and leaving their backgrounds
        # transparent (ImGui then skips them) saves a full-window textured fill each frame
        style = imgui.get_style()
        bg = style.color_(imgui.Col_.window_bg)
        self._clear = (bg.x, bg.y, bg.z)
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(bg.x, bg.y, bg.z, 0.0))
        if not imgui.backends.opengl3_init("#version 330"):
            implot.destroy_context(self._implot_ctx)
            imgui.destroy_context(self._imgui_ctx)
            raise RenderError("Dear ImGui cannot load the OpenGL functions of this context (is an OpenGL "
                              "3.3 context current?)")
        self._layout_built = False
        self.show_skeleton = False
        self.show_help = False
        self.ik_mode = False
        self.quit = False
        self._open_dialog = False
        self._save_dialog = False
        self._path_text = ""
        self._save_format = 0
        self.shown_popup: str | None = None  # the modal dialog drawn in the last frame
        self.view = View3D(self)
        self.joint_panel = JointPanel(self)
        self.timeline = Timeline(self)
        self.curves = CurvePanel(self)
        self.frames = 0
        #: each panel's window rectangle (x, y, width, height) in pixels, as last drawn
        self.panel_rects: dict[str, tuple[float, float, float, float]] = {}

    # -- frames -----------------------------------------------------------------------------------
    def frame(self, dt: float, fbo) -> None:
        """Advance the editor by ``dt`` real seconds and draw one frame of the interface into
        ``fbo`` (a moderngl framebuffer of :attr:`size`)."""
        imgui = self.imgui
        io = imgui.get_io()
        io.display_size = imgui.ImVec2(*self.size)
        io.delta_time = max(float(dt), 1e-4)
        self.editor.update(dt)
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        self._dockspace()
        self._menu()
        self._shortcuts()
        for name, panel in zip(PANELS, (self.view, self.joint_panel, self.curves, self.timeline), strict=True):
            imgui.begin(name)
            pos, size = imgui.get_window_pos(), imgui.get_window_size()
            self.panel_rects[name] = (pos.x, pos.y, size.x, size.y)
            try:
                panel.draw()
            except VartengError as e:  # a refused edit: say why, change nothing
                self.editor.error = str(e)
            imgui.end()
        self._dialogs()
        self._help()
        imgui.render()
        fbo.use()
        fbo.viewport = (0, 0, *self.size)
        fbo.clear(*self._clear, 1.0)
        self.view.present(fbo)  # the 3D view's image, under the interface (its window is transparent)
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        self.frames += 1

    def run_safely(self, fn, *args, **kw):
        """Call a command; a refused one leaves its message in the status line, and one that
        succeeds clears the message of an earlier failure."""
        ed = self.editor
        before = ed.error
        try:
            out = fn(*args, **kw)
        except VartengError as e:
            ed.error = str(e)
            return None
        if ed.error is before:  # (open and save report a failure in error instead of raising)
            ed.error = None
        return out

    def _dockspace(self) -> None:
        imgui = self.imgui
        internal = imgui.internal
        vp = imgui.get_main_viewport()
        dock = imgui.get_id("varteng-dockspace")
        if not self._layout_built:
            internal.dock_builder_remove_node(dock)
            internal.dock_builder_add_node(dock, internal.DockNodeFlagsPrivate_.dock_space)
            internal.dock_builder_set_node_pos(dock, vp.work_pos)
            internal.dock_builder_set_node_size(dock, vp.work_size)
            _, bottom, top = internal.dock_builder_split_node_py(dock, imgui.Dir.down, 0.36)
            _, left, rest = internal.dock_builder_split_node_py(top, imgui.Dir.left, 0.42)
            _, right, middle = internal.dock_builder_split_node_py(rest, imgui.Dir.right, 0.40)
            internal.dock_builder_dock_window("3D view", left)
            internal.dock_builder_dock_window("Curves", middle)
            internal.dock_builder_dock_window("Joint", right)
            internal.dock_builder_dock_window("Timeline", bottom)
            internal.dock_builder_finish(dock)
            self._layout_built = True
        imgui.dock_space_over_viewport(dock, vp)

    # -- menus, keys, dialogs ---------------------------------------------------------------------
    def _menu(self) -> None:
        imgui, ed = self.imgui, self.editor
        if not imgui.begin_main_menu_bar():
            return
        self._file_menu()
        self._edit_menu()
        self._view_menu()
        # status: the file, its state, then the last error (red) or message
        name = ed.path.name if ed.path else "(unsaved)"
        imgui.text_disabled(f"  {ed.action.name} - {name} [{ed.format}]{' *' if ed.dirty else ''}"
                            f"{'  IK' if self.ik_mode else ''}   {self.status()}   H: help")
        if ed.error:
            imgui.text_colored(imgui.ImVec4(*RED), "  " + ed.error)
        elif ed.messages:
            imgui.text_disabled("  " + ed.messages[-1])
        imgui.end_main_menu_bar()

    def status(self) -> str:
        """The status line: the time, paused or playing, the action's speed, the last reload."""
        from .keys import status_text

        ed = self.editor
        return status_text(ed.time, not ed.playing, float(ed.action.speed), ed.last_reload)

    def _help(self) -> None:
        imgui = self.imgui
        if not self.show_help:
            return
        from .keys import help_lines

        vp = imgui.get_main_viewport()
        imgui.set_next_window_pos(imgui.ImVec2(vp.size.x / 2, vp.size.y / 2), imgui.Cond_.always,
                                  imgui.ImVec2(0.5, 0.5))
        flags = imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_saved_settings
        imgui.set_next_window_bg_alpha(0.96)  # (the docked panels' background is transparent)
        opened, self.show_help = imgui.begin("Keys (H)", True, flags)
        if opened:
            for line in help_lines("edit"):
                imgui.text(line)
        imgui.end()

    def _file_menu(self) -> None:
        imgui, ed = self.imgui, self.editor
        if imgui.begin_menu("File"):
            if imgui.menu_item_simple("New"):
                self.run_safely(ed.new)
            if imgui.menu_item_simple("Open...", "Ctrl+O"):
                self.ask_open()
            if imgui.begin_menu("Open recent", len(ed.recent) > 0):
                for p in ed.recent:
                    if imgui.menu_item_simple(str(p)):
                        ed.open(p)
                imgui.end_menu()
            if imgui.menu_item_simple("Save", "Ctrl+S", False, ed.path is not None):
                ed.save()
            if imgui.menu_item_simple("Save as..."):
                self.ask_save()
            imgui.separator()
            if imgui.menu_item_simple("Quit"):
                self.request_quit()
            imgui.end_menu()

    def _edit_menu(self) -> None:
        imgui, ed = self.imgui, self.editor
        if imgui.begin_menu("Edit"):
            h = ed.history
            if imgui.menu_item_simple(f"Undo {h.undo_label or ''}", "Ctrl+Z", False, h.can_undo):
                self.run_safely(ed.undo)
            if imgui.menu_item_simple(f"Redo {h.redo_label or ''}", "Ctrl+Y", False, h.can_redo):
                self.run_safely(ed.redo)
            imgui.separator()
            if imgui.menu_item_simple("Key joint", "K", False, ed.selected is not None):
                self.run_safely(ed.key)
            if imgui.menu_item_simple("Key whole body", "Shift+K"):
                self.run_safely(ed.key, whole_body=True)
            if imgui.menu_item_simple("Copy keys", "Ctrl+C"):
                self.run_safely(ed.copy)
            if imgui.menu_item_simple("Paste keys", "Ctrl+V", False, bool(ed.clipboard)):
                self.run_safely(ed.paste)
            if imgui.menu_item_simple("Delete keys", "Del", False, bool(ed.selected_keys)):
                self.run_safely(ed.delete_keys)
            imgui.end_menu()

    def _view_menu(self) -> None:
        imgui = self.imgui
        if imgui.begin_menu("View"):
            _, self.show_skeleton = imgui.menu_item("Skeleton overlay", "S", self.show_skeleton)
            _, self.ik_mode = imgui.menu_item("IK mode", "I", self.ik_mode)
            _, self.timeline.only_selected = imgui.menu_item("Timeline: selected joint only", "",
                                                              self.timeline.only_selected)
            imgui.end_menu()

    def _shortcuts(self) -> None:
        imgui = self.imgui
        io = imgui.get_io()
        if io.want_text_input:
            return
        K = imgui.Key
        ctrl, shift = io.key_ctrl, io.key_shift

        def pressed(k, repeat=False):
            return imgui.is_key_pressed(k, repeat)

        if ctrl:
            self._ctrl_shortcut(pressed, K, shift)
            return
        self._plain_shortcut(pressed, K, shift)

    def _ctrl_shortcut(self, pressed, K, shift: bool) -> None:
        ed = self.editor
        if pressed(K.z):
            self.run_safely(ed.redo if shift else ed.undo)
        elif pressed(K.y):
            self.run_safely(ed.redo)
        elif pressed(K.c):
            self.run_safely(ed.copy)
        elif pressed(K.v):
            self.run_safely(ed.paste)
        elif pressed(K.s):
            ed.save() if ed.path is not None else self.ask_save()
        elif pressed(K.o):
            self.ask_open()
        elif pressed(K.q):
            self.request_quit()

    def _plain_shortcut(self, pressed, K, shift: bool) -> None:
        ed, run = self.editor, self.run_safely
        if pressed(K.space):
            run(ed.toggle_play)
        elif self._arrows(pressed, K, shift):
            pass
        elif pressed(K.home):
            run(ed.seek, 0.0)
        elif pressed(K.k):
            self.run_safely(ed.key, whole_body=shift)
        elif pressed(K.delete) and ed.selected_keys:
            self.run_safely(ed.delete_keys)
        elif pressed(K.i):
            self.ik_mode = not self.ik_mode
        elif pressed(K.s):
            self.show_skeleton = not self.show_skeleton
        elif pressed(K.f):
            self.curves.frame_all()
        elif pressed(K.h):
            self.show_help = not self.show_help
        elif pressed(K.escape):
            ed.selected_keys.clear()

    def _arrows(self, pressed, K, shift: bool) -> bool:
        """Arrow keys: with keys selected, nudge them (Left/Right one tick in time, Up/Down 0.01
        in value; Shift: ten times as far); else Left/Right step one tick. True if one was used."""
        ed, run = self.editor, self.run_safely
        n = 10 if shift else 1
        if ed.selected_keys:
            for k, ticks, dv in ((K.right_arrow, n, 0.0), (K.left_arrow, -n, 0.0),
                                 (K.up_arrow, 0, 0.01 * n), (K.down_arrow, 0, -0.01 * n)):
                if pressed(k, True):
                    run(ed.nudge, ticks, dv)
                    return True
            return False
        for k, ticks in ((K.right_arrow, n), (K.left_arrow, -n)):
            if pressed(k, True):
                run(ed.step, ticks)
                return True
        return False

    def ask_open(self) -> None:
        self._open_dialog = True
        self._path_text = str(self.editor.path or "")

    def ask_save(self) -> None:
        self._save_dialog = True
        self._path_text = str(self.editor.path or f"{self.editor.action.name}.xml")
        self._save_format = 0 if self.editor.format == "keyframe" else 1

    def request_quit(self) -> None:
        if self.editor.request_quit():
            self.quit = True

    def _dialogs(self) -> None:
        imgui, ed = self.imgui, self.editor
        if self._open_dialog:
            imgui.open_popup("Open action")
            self._open_dialog = False
        if self._save_dialog:
            imgui.open_popup("Save action")
            self._save_dialog = False
        if ed.prompt is not None and not imgui.is_popup_open("Unsaved changes"):
            imgui.open_popup("Unsaved changes")
        flags = imgui.WindowFlags_.always_auto_resize
        self.shown_popup = None
        self._open_popup(flags)
        self._save_popup(flags)
        self._unsaved_popup(flags)

    def _open_popup(self, flags) -> None:
        imgui, ed = self.imgui, self.editor
        if imgui.begin_popup_modal("Open action", None, flags)[0]:
            self.shown_popup = "Open action"
            imgui.text("Action file (keyframe or joint-mover XML):")
            imgui.set_next_item_width(460)
            enter, self._path_text = imgui.input_text("##open", self._path_text,
                                                      imgui.InputTextFlags_.enter_returns_true)
            for p in list(ed.recent)[:8]:
                if imgui.selectable(str(p), False)[0]:
                    self._path_text = str(p)
            if imgui.button("Open") or enter:
                ed.open(self._path_text)
                imgui.close_current_popup()
            imgui.same_line()
            if imgui.button("Cancel"):
                imgui.close_current_popup()
            imgui.end_popup()

    def _save_popup(self, flags) -> None:
        imgui, ed = self.imgui, self.editor
        if imgui.begin_popup_modal("Save action", None, flags)[0]:
            self.shown_popup = "Save action"
            imgui.set_next_item_width(460)
            enter, self._path_text = imgui.input_text("##save", self._path_text,
                                                      imgui.InputTextFlags_.enter_returns_true)
            _, self._save_format = imgui.combo("format", self._save_format, ["keyframe", "joint-mover"])
            if imgui.button("Save") or enter:
                ed.save(self._path_text, ("keyframe", "joint-mover")[self._save_format])
                imgui.close_current_popup()
            imgui.same_line()
            if imgui.button("Cancel"):
                imgui.close_current_popup()
            imgui.end_popup()

    def _unsaved_popup(self, flags) -> None:
        imgui, ed = self.imgui, self.editor
        if imgui.begin_popup_modal("Unsaved changes", None, flags)[0]:
            self.shown_popup = "Unsaved changes"
            pr = ed.prompt
            imgui.text(pr.message if pr else "")
            choice = None
            if imgui.button("Save"):
                choice = "save"
            imgui.same_line()
            if imgui.button("Discard"):
                choice = "discard"
            imgui.same_line()
            if imgui.button("Cancel"):
                choice = "cancel"
            if pr is None:  # answered elsewhere (a script, a test)
                imgui.close_current_popup()
            elif choice is not None:
                kind = pr.kind
                went_on = ed.answer(choice)
                if went_on and kind == "quit":
                    self.quit = True
                imgui.close_current_popup()
            imgui.end_popup()

    # -- teardown ---------------------------------------------------------------------------------
    def release(self) -> None:
        imgui, implot = self.imgui, self.implot
        self.view.release()
        imgui.backends.opengl3_shutdown()
        implot.destroy_context(self._implot_ctx)
        imgui.destroy_context(self._imgui_ctx)


def screenshot(editor: Editor, out: Path | str, size: tuple[int, int], frames: int = 3) -> np.ndarray:
    """Draw ``frames`` frames of the full interface offscreen (EGL) at ``size`` and write the last
    to ``out`` (PNG); returns the image (H, W, 3) uint8. The editor's time does not move."""
    from ..render import Offscreen, save_image

    with Offscreen(size) as surf:
        app = App(editor, surf.ctx, size)
        try:
            for _ in range(frames):
                app.frame(0.0, surf.fbo)
            img = surf.read()
        finally:
            app.release()
    save_image(Path(out), img)
    return img


def run_window(editor: Editor, size: tuple[int, int] = (1280, 800), frames: int = 0) -> int:
    """Open the editor in a GLFW window until it is closed (``frames`` > 0: close after that many
    frames, for scripted runs). Returns the number of frames drawn."""
    from ..render import Window
    from .glfw_input import ImGuiInput

    with Window(size, title="varteng edit") as win:
        app = App(editor, win.ctx, win.size)
        inp = ImGuiInput(win, app)
        last = time.perf_counter()
        try:
            while True:
                if win.should_close:
                    win.glfw.set_window_should_close(win.handle, False)
                    app.request_quit()
                if app.quit:
                    break
                now = time.perf_counter()
                app.size = tuple(win.size)
                inp.new_frame()
                app.frame(min(now - last, 0.25), win.begin())
                last = now
                win.swap()
                if frames and app.frames >= frames:
                    break
        finally:
            app.release()
    return app.frames


def run_replay(editor: Editor, events: list, size: tuple[int, int], window: bool = False,
               screenshot: Path | str | None = None) -> int:
    """Feed recorded ``events`` (:func:`varteng.editor.replay.load_events`) to the editor's
    interface of ``size`` pixels, in a real GLFW window (``window``: through its input callbacks;
    needs an X server, e.g. Xvfb) or the headless EGL frame, then write the last frame to
    ``screenshot`` (PNG) if given. Returns the number of frames drawn."""
    from ..render import save_image
    from .replay import GlfwSink, ImGuiSink, replay

    if window:
        from ..render import Window
        from ..render.context import read_pixels
        from .glfw_input import ImGuiInput

        with Window(size, title="varteng edit (replay)") as win:
            app = App(editor, win.ctx, win.size)
            shot: list = []
            try:
                inp = ImGuiInput(win, app)

                def draw(dt: float) -> None:
                    app.size = tuple(win.size)
                    app.frame(dt, win.begin())
                    if screenshot is not None:
                        shot[:] = [read_pixels(win.ctx, win.fbo)]
                    win.swap()

                n = replay(events, GlfwSink(inp), draw, lambda: app.quit)
            finally:
                app.release()
        if screenshot is not None and shot:
            save_image(Path(screenshot), shot[0])
        return n
    from ..render import Offscreen

    with Offscreen(size) as surf:
        app = App(editor, surf.ctx, size)
        try:
            n = replay(events, ImGuiSink(app.imgui), lambda dt: app.frame(dt, surf.fbo), lambda: app.quit)
            img = surf.read()
        finally:
            app.release()
    if screenshot is not None:
        save_image(Path(screenshot), img)
    return n
