"""The timeline: play / pause / step / loop, speed and duration, a scrubber, one track per joint
with its key frames as marks (drag them in time; click to select, Shift+click to add), key /
delete / copy / paste, and under the selected joint one bar per DOF from its start to its end with
handles for the thesis' per-DOF delay and end advance."""

from __future__ import annotations

from ..runtime.keyframe import LOOP_MODES
from .commands import KeyRef, key_time

NAME_W = 118.0
ROW = 17.0
RULER = 20.0
MARK = 5.0
CLICK_PIXELS = 3.0  # a press and release closer than this is a click, not a drag


class Timeline:
    def __init__(self, app):
        self.app = app
        self.ed = app.editor
        self.only_selected = False
        # ("scrub",) | ("keys", grabbed refs, shift) | ("delay"|"advance", joint, dof, v0) | ("box", x, y, shift)
        self._drag: tuple | None = None
        self._press_x = 0.0
        self._speed: float | None = None
        self._scrolled_for: int | None = None  # the selection the track list last scrolled to
        self.geom = (0.0, 0.0, 1.0)      # x of time 0, pixels per second, top y
        self.hits: list[tuple[float, float, tuple]] = []  # (x, y, what) of the marks drawn last frame
        self.box_rect: tuple[float, float, float, float] | None = None  # the box being dragged (pixels)
        self._top = 0.0                   # screen y of the ruler (the visible top of the tracks)
        self._marks: dict[str, list] = {}  # joint -> [(time, keys there)], for the action version below
        self._marks_for: tuple | None = None

    # -- geometry ---------------------------------------------------------------------------------
    def x_of(self, t: float) -> float:
        x0, pps, _ = self.geom
        return x0 + t * pps

    def t_of(self, x: float) -> float:
        x0, pps, _ = self.geom
        return (x - x0) / pps

    def row_y(self, i: int) -> float:
        """Screen y of the middle of track row ``i`` (see :meth:`rows`) in the last frame."""
        return self.geom[2] + RULER + i * ROW + ROW / 2

    def snap(self, t: float) -> float:
        """Times snap to the player's ticks."""
        r = self.ed.player.rate
        return key_time(round(t * r) / r)

    def rows(self) -> list[tuple[str, str | None]]:
        """(joint, None) for each joint track and (joint, dof) for the selected joint's DOF bars."""
        ed = self.ed
        names = ed.skeleton.joint_names
        if self.only_selected and ed.selected is not None:
            names = [ed.selected_name]
        out: list[tuple[str, str | None]] = []
        for n in names:
            out.append((n, None))
            if n == ed.selected_name:
                out += [(n, d) for _, d in ed.joint_dofs(n) if (n, d) in ed.action.channels]
        return out

    # -- drawing ----------------------------------------------------------------------------------
    def draw(self) -> None:
        imgui = self.app.imgui
        self._toolbar(imgui)
        imgui.begin_child("tracks", imgui.ImVec2(0, 0), imgui.ChildFlags_.borders)
        self._tracks(imgui)
        imgui.end_child()

    def _toolbar(self, imgui) -> None:
        ed, app = self.ed, self.app
        if imgui.button("|<"):
            ed.seek(0.0)
        imgui.same_line()
        if imgui.arrow_button("##back", imgui.Dir.left):
            ed.step(-1)
        imgui.same_line()
        if imgui.button("Pause" if ed.playing else "Play", imgui.ImVec2(52, 0)):
            ed.toggle_play()
        imgui.same_line()
        if imgui.arrow_button("##fwd", imgui.Dir.right):
            ed.step(1)
        imgui.same_line()
        imgui.set_next_item_width(92)
        cur = LOOP_MODES.index(ed.action.loop)
        ch, i = imgui.combo("##loop", cur, list(LOOP_MODES))
        if ch and i != cur:
            app.run_safely(ed.set_loop, LOOP_MODES[i])
        imgui.same_line()
        imgui.set_next_item_width(70)
        # the value being dragged is shown live and applied once, on release (one undo step)
        shown = self._speed if self._speed is not None else float(ed.action.speed)
        _, s = imgui.drag_float("speed", shown, 0.01, 0.05, 10.0, "%.2f")
        self._speed = s if imgui.is_item_active() else None
        if imgui.is_item_deactivated_after_edit():
            app.run_safely(ed.set_speed, s)
        imgui.same_line()
        imgui.set_next_item_width(70)
        ch, dur = imgui.input_float("duration", float(ed.length), 0.0, 0.0, "%.3f",
                                    imgui.InputTextFlags_.enter_returns_true)
        if ch:
            app.run_safely(ed.set_duration, dur)
        imgui.same_line()
        imgui.text(f"t = {ed.time:6.3f} s / {ed.length:.3f} s")
        imgui.same_line()
        if imgui.button("Key"):
            app.run_safely(ed.key)
        imgui.same_line()
        if imgui.button("Key body"):
            app.run_safely(ed.key, whole_body=True)
        imgui.same_line()
        if imgui.button("Delete"):
            app.run_safely(ed.delete_keys)
        imgui.same_line()
        if imgui.button("Copy"):
            app.run_safely(ed.copy)
        imgui.same_line()
        if imgui.button("Paste"):
            app.run_safely(ed.paste)
        imgui.same_line()
        _, self.only_selected = imgui.checkbox("selected only", self.only_selected)

    def _tracks(self, imgui) -> None:
        ed = self.ed
        dl = imgui.get_window_draw_list()
        origin = imgui.get_cursor_screen_pos()
        width = max(imgui.get_content_region_avail().x, NAME_W + 50)
        rows = self.rows()
        height = RULER + ROW * len(rows) + 4
        T = max(ed.length, 1e-6)
        self.geom = (origin.x + NAME_W, (width - NAME_W - 12) / T, origin.y)
        if ed.selected != self._scrolled_for:
            # bring a newly selected joint's track (and its DOF bars) into view
            self._scrolled_for = ed.selected
            if ed.selected is not None:
                row = rows.index((ed.selected_name, None))
                top, view_h = imgui.get_scroll_y(), imgui.get_window_height()
                y0, y1 = RULER + row * ROW, RULER + (row + 4) * ROW
                if y0 < top or y1 > top + view_h:
                    imgui.set_scroll_y(max(y1 - view_h, 0.0) if y1 > top + view_h else y0 - RULER)
        imgui.invisible_button("##area", imgui.ImVec2(width, height))
        hovered = imgui.is_item_hovered()
        u32 = imgui.get_color_u32
        V4 = imgui.ImVec4
        V2 = imgui.ImVec2
        c_text, c_dim = u32(V4(0.85, 0.85, 0.85, 1)), u32(V4(0.45, 0.45, 0.48, 1))
        c_mark, c_sel = u32(V4(0.95, 0.8, 0.3, 1)), u32(V4(1.0, 0.45, 0.15, 1))
        c_line, c_head = u32(V4(0.3, 0.3, 0.33, 1)), u32(V4(0.3, 0.75, 1.0, 1))
        x_end = self.x_of(T)
        # tracks
        drag_dt = self._drag_dt(imgui) if self._drag and self._drag[0] == "keys" else 0.0
        sel = ed.selected_keys
        self.hits = []
        # rows scrolled out of the list's window are not drawn (their marks still count for picking
        # and box selection): each primitive costs llvmpipe's rasteriser threads, drawn or clipped
        wy = imgui.get_window_pos().y
        seen_lo, seen_hi = wy - ROW, wy + imgui.get_window_height() + ROW
        for i, (joint, dof) in enumerate(rows):
            y = origin.y + RULER + i * ROW + ROW / 2
            shown = seen_lo <= y <= seen_hi
            if dof is None:
                marks = self._joint_marks(joint)
                if not shown:
                    self.hits += [(self.x_of(t), y, ("mark", joint, t, refs)) for t, refs in marks]
                    continue
                col = c_sel if joint == ed.selected_name else c_text
                dl.add_text(V2(origin.x + 4, y - 7), col, joint)
                dl.add_line(V2(self.x_of(0), y), V2(x_end, y), c_line)
                for t, refs in marks:
                    chosen = bool(sel) and any(r in sel for r in refs)
                    x = self.x_of(t + (drag_dt if chosen else 0.0))
                    _diamond(dl, V2, x, y, MARK + (1 if chosen else 0), c_sel if chosen else c_mark)
                    self.hits.append((self.x_of(t), y, ("mark", joint, t, refs)))
            else:
                a = ed.action.resolve(joint, dof, "delay") or 0.0
                b = ed.action.resolve(joint, dof, "advance") or 0.0
                if self._drag and self._drag[0] in ("delay", "advance") and self._drag[1:3] == (joint, dof):
                    v = self._handle_value(imgui)
                    a, b = (v, b) if self._drag[0] == "delay" else (a, v)
                dl.add_text(V2(origin.x + 16, y - 7), c_dim, dof)
                xa, xb = self.x_of(a), self.x_of(T - b)
                colr = _dof_color(u32, V4, dof)
                dl.add_rect_filled(V2(xa, y - 3), V2(xb, y + 3), colr, 2.0)
                for x, kind in ((xa, "delay"), (xb, "advance")):
                    dl.add_rect_filled(V2(x - 3, y - 6), V2(x + 3, y + 6), c_text)
                    self.hits.append((x, y, (kind, joint, dof)))
        # the ruler (the scrubber): stuck to the top of the visible part of the track list
        top = self._top = max(origin.y, imgui.get_window_pos().y)
        dl.add_rect_filled(V2(origin.x, top), V2(origin.x + width, top + RULER), u32(V4(0.16, 0.16, 0.18, 1)))
        step = _nice_step(T, (width - NAME_W) / 70)
        k = 0
        while k * step <= T + 1e-9:
            x = self.x_of(k * step)
            dl.add_line(V2(x, top + RULER - 6), V2(x, top + RULER), c_dim)
            dl.add_text(V2(x + 2, top + 2), c_dim, f"{k * step:g}")
            k += 1
        # playhead
        xh = self.x_of(ed.time)
        dl.add_line(V2(xh, origin.y), V2(xh, origin.y + height), c_head, 2.0)
        if self.box_rect is not None:
            x0, y0, x1, y1 = self.box_rect
            dl.add_rect(V2(x0, y0), V2(x1, y1), c_text)
        self._mouse(imgui, hovered, origin)

    def _joint_marks(self, joint: str) -> list:
        """(time, keys there) of ``joint``'s track: looked up once per version of the action, not
        every frame (the look-up was most of the editor's Python time a frame)."""
        act = self.ed.action
        version = getattr(act, "version", None)
        key = (id(act), version)
        if version is None or key != self._marks_for:
            self._marks, self._marks_for = {}, key
        got = self._marks.get(joint)
        if got is None:
            got = self._marks[joint] = [(t, self.ed.keys_at(joint, t)) for t in self.ed.key_times(joint)]
        return got

    # -- mouse ------------------------------------------------------------------------------------
    def pending(self) -> list | None:
        """The edit operations a drag of key marks under way would make if released now (for the
        curve editor, which draws them as they would be); None: no such drag."""
        if self._drag is None or self._drag[0] != "keys" or not self.ed.selected_keys:
            return None
        dt = self._drag_dt(self.app.imgui)
        return self.ed.drag_ops(self.ed.selected_keys, dt, 0.0) if dt else None

    def _drag_dt(self, imgui) -> float:
        mx = imgui.get_io().mouse_pos.x
        return self.snap((mx - self._press_x) / self.geom[1])

    def _handle_value(self, imgui) -> float:
        kind, joint, dof, v0 = self._drag
        d = (imgui.get_io().mouse_pos.x - self._press_x) / self.geom[1]
        v = v0 + d if kind == "delay" else v0 - d
        return max(self.snap(v), 0.0)

    def _mouse(self, imgui, hovered: bool, origin) -> None:
        ed, app = self.ed, self.app
        io = imgui.get_io()
        m = io.mouse_pos
        if hovered and imgui.is_mouse_clicked(0):
            self._press(io, m, origin)
        if hovered and imgui.is_mouse_double_clicked(0) and m.x >= self.geom[0] and ed.selected is not None:
            ed.seek(self.snap(max(self.t_of(m.x), 0.0)))
            app.run_safely(ed.key)
        if self._drag is None:
            return
        if self._drag[0] == "scrub" and imgui.is_mouse_down(0):
            ed.seek(self.snap(max(self.t_of(m.x), 0.0)))
        if self._drag[0] == "box":
            x0, y0 = self._drag[1:3]
            self.box_rect = (min(x0, m.x), min(y0, m.y), max(x0, m.x), max(y0, m.y))
        if not imgui.is_mouse_down(0):
            self._release(imgui, origin)

    def _press(self, io, m, origin) -> None:
        """A click at mouse position ``m``: scrub, pick marks or a delay handle, or select a row."""
        ed = self.ed
        self._press_x = m.x
        hit = self._hit(m.x, m.y)
        if m.y < self._top + RULER:
            self._drag = ("scrub",)
        elif hit is not None and hit[0] == "mark":
            # the nearest mark within a few pixels (see _hit): its keys, found by identity
            _, joint, _, refs = hit
            if io.key_shift:
                ed.toggle_keys(refs)      # Shift+click adds the mark's keys, or takes them out
            elif not any(r in ed.selected_keys for r in refs):
                ed.select_keys(refs)
            ed.select(joint)
            # pressed on a selected mark: the drag moves every selected key, at once
            self._drag = ("keys", refs, io.key_shift) if set(refs) <= ed.selected_keys else None
        elif hit is not None:
            kind, joint, dof = hit
            v0 = ed.action.resolve(joint, dof, kind) or 0.0
            self._drag = (kind, joint, dof, v0)
        elif m.x >= self.geom[0]:
            self._drag = ("box", m.x, m.y, io.key_shift)  # a click here, or a box selection
        else:
            self._click_row(m, origin, io.key_shift)

    def _click_row(self, m, origin, shift: bool) -> None:
        """A click (no drag) off the marks: select the row's joint and move the playhead there."""
        ed = self.ed
        if not shift:
            ed.selected_keys.clear()
        row = int((m.y - origin.y - RULER) // ROW)
        rows = self.rows()
        if 0 <= row < len(rows):
            ed.select(rows[row][0])
        if m.x >= self.geom[0]:
            ed.seek(self.snap(max(self.t_of(m.x), 0.0)))

    def _release(self, imgui, origin) -> None:
        """The button went up: finish the drag under way."""
        ed, app = self.ed, self.app
        kind = self._drag[0]
        m = imgui.get_io().mouse_pos
        if kind == "keys":
            dt = self._drag_dt(imgui)
            if dt and ed.selected_keys:
                app.run_safely(ed.move_keys, None, dt)
            elif abs(m.x - self._press_x) < CLICK_PIXELS and not self._drag[2]:
                ed.select_keys(self._drag[1])  # a click on a selected mark: only its keys
        elif kind == "box":
            _, x0, y0, shift = self._drag
            self.box_rect = None
            if abs(m.x - x0) + abs(m.y - y0) < CLICK_PIXELS:
                self._click_row(m, origin, shift)
            else:
                bx0, bx1, by0, by1 = min(x0, m.x), max(x0, m.x), min(y0, m.y), max(y0, m.y)
                refs = [r for hx, hy, what in self.hits if what[0] == "mark"
                        and bx0 <= hx <= bx1 and by0 - MARK <= hy <= by1 + MARK for r in what[3]]
                ed.select_keys(refs, add=shift)
        elif kind in ("delay", "advance"):
            v = self._handle_value(imgui)
            if v != self._drag[3]:
                _, joint, dof, _ = self._drag
                app.run_safely(ed.set_delay, joint, dof, **{kind: v})
        self._drag = None

    def _hit(self, x: float, y: float):
        best = None
        for hx, hy, what in self.hits:
            d = abs(hx - x) + abs(hy - y)
            if d <= MARK + 3 and (best is None or d < best[0]):
                best = (d, what)
        return None if best is None else best[1]


def _nice_step(T: float, n: float) -> float:
    raw = T / max(n, 1.0)
    import math

    p = 10 ** math.floor(math.log10(max(raw, 1e-9)))
    return min((p * k for k in (1, 2, 5, 10) if p * k >= raw), default=p * 10)


def _diamond(dl, V2, x: float, y: float, r: float, col: int) -> None:
    dl.add_quad_filled(V2(x, y - r), V2(x + r, y), V2(x, y + r), V2(x - r, y), col)


def _dof_color(u32, V4, dof: str) -> int:
    from .curves import DOF_COLORS

    c = DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(dof)]
    return u32(V4(*c, 1.0))


__all__ = ["KeyRef", "Timeline"]
