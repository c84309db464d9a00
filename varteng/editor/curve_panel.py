"""The curve editor (ImPlot): the selected joint's DOF curves over the action's time, one colour per
DOF (FLEX red, ADDUCT green, TWIST blue), as the player plays them; keys as points to drag in time
and value (the selected ones highlighted), tangent handles of a selected hermite or Bézier key,
each DOF's start and end (per-DOF delay and advance) as draggable lines, the playhead to scrub,
the interpolation of the selected keys or of the joint's channels from a menu, zoom (the mouse
wheel, ImPlot's own) and frame-all (F)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..runtime.interp import TYPES
from .commands import KeyRef, key_time
from .curves import DOF_COLORS, joint_curves

INHERIT = "(inherited)"
HIT_PIXELS = 6.0    # a click picks the nearest key within this many pixels
CLICK_PIXELS = 3.0  # a press and release closer than this is a click, not a drag
_WHITE = 0xFFFFFFFF
# ImPlot's drag tools report clicked / hovered / held only when given somewhere to write them
_OUTS = (False, False, False)


class CurvePanel:
    def __init__(self, app):
        self.app = app
        self.ed = app.editor
        self._fit = True
        self._live: dict[int, tuple[float, float]] = {}     # drag id → where the handle is now
        self._held: dict[int, tuple] = {}                   # drag id → what it drags
        self._length = None
        self._seen: tuple | None = None  # (joint, (dof, number of keys)...) drawn last frame
        # a key drag under way: grabbed ref, the refs moving, press (time, value) in plot units,
        # Shift at the press, whether the mouse moved; a box selection: its first corner (pixels)
        self._kdrag: dict | None = None
        self._box: tuple[float, float, bool] | None = None
        #: where each key and tangent handle was drawn in the last frame (screen pixels)
        self.key_pixels: dict[KeyRef, tuple[float, float]] = {}
        self.handle_pixels: dict[tuple[KeyRef, str], tuple[float, float]] = {}
        #: the values (dof id → (N,) array) of the curves drawn in the last frame: during a drag,
        #: the curves of the action as it would be if the drag were released now
        self.drawn: dict[str, np.ndarray] = {}
        self.box_rect: tuple[float, float, float, float] | None = None  # the box being dragged
        #: the plot's view in the last frame: (time min, time max, value min, value max)
        self.view: tuple[float, float, float, float] = (0.0, 1.0, 0.0, 1.0)

    def frame_all(self) -> None:
        self._fit = True

    def snap(self, t: float) -> float:
        r = self.ed.player.rate
        return key_time(round(t * r) / r)

    def draw(self) -> None:
        imgui, implot, ed = self.app.imgui, self.app.implot, self.ed
        self._menus(imgui)
        if ed.selected is None:
            imgui.text_wrapped("Select a joint to see its curves.")
            self.key_pixels, self.handle_pixels, self.drawn = {}, {}, {}
            self._kdrag = self._box = None
            return
        joint = ed.selected_name
        T = ed.length
        if self._length != T:
            self._length, self._fit = T, True
        curves = joint_curves(ed.action, ed.handle.clip, ed.skeleton, joint, 240)
        seen = (joint, tuple((c.dof, len(c.keys)) for c in curves))
        grew = self._seen is not None and self._seen[0] == joint and seen != self._seen
        self._seen = seen
        fit = self._fit
        self._fit = False
        size = imgui.get_content_region_avail()
        if not implot.begin_plot(f"{joint}##curves", imgui.ImVec2(size.x, max(size.y, 60))):
            return
        implot.setup_axes("time (s)", "position", 0, 0)
        # frame all: the whole action in time, every curve and key in value (with a margin)
        lo, hi = 0.0, 1.0
        if curves:
            vals = np.concatenate([np.concatenate([c.values, c.keys[:, 1]]) for c in curves])
            lo, hi = float(vals.min()), float(vals.max())
        pad = max(0.08 * (hi - lo), 0.03)
        cond = implot.Cond_.always if fit else implot.Cond_.once
        implot.setup_axis_limits(implot.ImAxis_.x1, -0.02 * T, T * 1.02 + 1e-3, cond)
        implot.setup_axis_limits(implot.ImAxis_.y1, max(lo - pad, -0.05), min(hi + pad, 1.05), cond)
        V4 = imgui.ImVec4
        if not curves:
            implot.plot_text("not animated by this action: key it (K)", T / 2, 0.5)
        self._follow(implot, imgui)
        self._lines(implot, V4, curves, joint)
        r = implot.get_plot_limits()
        self.view = (r.x.min, r.x.max, r.y.min, r.y.max)
        if grew and not fit and self._outside(implot, curves):
            self._fit = True  # a new key or curve outside the view: frame all at the next frame
        near = self._keys(implot, imgui, curves, joint)
        busy = near is not None or self._kdrag is not None or self._box is not None
        flags = implot.DragToolFlags_.no_inputs if busy else 0
        uid, released, tool_hovered = 0, [], False
        for c in curves:
            col = V4(*DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(c.dof)], 1.0)
            # start and end of this DOF (its time control), draggable
            for kind, x in (("delay", c.start), ("advance", c.end)):
                uid += 1
                what = ("span", joint, c.dof, kind)
                x = self._live.get(uid, (x, 0.0))[0]
                _, x, _, hov, held = implot.drag_line_x(uid, x, V4(col.x, col.y, col.z, 0.6), 1.5, flags, *_OUTS)
                tool_hovered |= bool(hov)
                self._track(uid, held, (x, 0.0), what, released)
            uid, hov = self._tangents(implot, V4, c, joint, uid, released, flags)
            tool_hovered |= hov
        # the playhead: drag it to scrub
        uid += 1
        _, x, _, hov, held = implot.drag_line_x(uid, ed.time, V4(0.3, 0.75, 1.0, 1.0), 2.0, flags, *_OUTS)
        tool_hovered |= bool(hov)
        if held:
            ed.seek(self.snap(max(x, 0.0)))
        self._mouse(implot, imgui, near, tool_hovered or bool(self._held))
        implot.end_plot()
        for what, pos in released:
            self._commit(what, pos)

    # -- drawing ----------------------------------------------------------------------------------
    def _pending(self) -> list | None:
        """The edit operations the drag under way would make if released now (None: none)."""
        d = self._kdrag
        if d is not None and d["moved"]:
            ed = self.ed
            return ed.drag_ops(d["refs"], d["dt"], d["dv"])
        for uid, what in self._held.items():
            if what[0] == "tangent" and uid in self._live:
                return [self._tangent_op(what, self._live[uid])]
        return self.app.timeline.pending()  # key marks dragged in the timeline

    def _lines(self, implot, V4, curves, joint: str) -> None:
        """The curves, from the action as it is or, during a drag, as the drag would leave it."""
        shown = {c.dof: c.values for c in curves}
        ops = self._pending()
        if ops:
            got = self.ed.preview(ops)
            if got is not None:
                act, clip = got
                shown.update({c.dof: c.values for c in joint_curves(act, clip, self.ed.skeleton, joint, 240)})
        self.drawn = {}
        for c in curves:
            col = V4(*DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(c.dof)], 1.0)
            implot.plot_line(c.dof, c.times, shown[c.dof], implot.Spec(line_color=col, line_weight=2.0))
            self.drawn[c.dof] = shown[c.dof]

    def _keys(self, implot, imgui, curves, joint: str):
        """Draw the keys (where the drag under way has them); returns the key nearest the mouse
        within :data:`HIT_PIXELS` (None: none, or a handle is being dragged)."""
        ed, d = self.ed, self._kdrag
        dl = implot.get_plot_draw_list()
        m = imgui.get_io().mouse_pos
        moving = set(d["refs"]) if d is not None and d["moved"] else set()
        self.key_pixels = {}
        best = None
        implot.push_plot_clip_rect()
        for c in curves:
            col = imgui.get_color_u32(imgui.ImVec4(*DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(c.dof)], 1.0))
            for t, v in c.keys:
                ref = KeyRef(joint, c.dof, float(t))
                x, y = float(t), float(v)
                if ref in moving:
                    x, y = key_time(x + d["dt"]), min(max(y + d["dv"], 0.0), 1.0)
                px = implot.plot_to_pixels(x, y)
                self.key_pixels[ref] = (px.x, px.y)
                chosen = ref in ed.selected_keys
                dl.add_circle_filled(px, 7.0 if chosen else 4.5, _WHITE if chosen else col)
                dist = math.hypot(px.x - m.x, px.y - m.y)
                if dist <= HIT_PIXELS and (best is None or dist < best[0]):
                    best = (dist, ref)
        implot.pop_plot_clip_rect()
        if self.box_rect is not None:
            x0, y0, x1, y1 = self.box_rect
            dl.add_rect(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), _WHITE)
        if self._held or best is None or not implot.is_plot_hovered():
            return None
        return best[1]

    def _outside(self, implot, curves) -> bool:
        r = implot.get_plot_limits()
        for c in curves:
            if c.keys.size and (c.keys[:, 0].min() < r.x.min or c.keys[:, 0].max() > r.x.max
                                or c.keys[:, 1].min() < r.y.min or c.keys[:, 1].max() > r.y.max):
                return True
        return False

    # -- the mouse on keys: pick the nearest, drag at once, box selection -------------------------
    def _mouse(self, implot, imgui, near: KeyRef | None, tool: bool) -> None:
        ed = self.ed
        io = imgui.get_io()
        m = io.mouse_pos
        p = implot.pixels_to_plot(m.x, m.y)
        if imgui.is_mouse_clicked(0) and implot.is_plot_hovered() and not tool:
            shift = io.key_shift
            if near is not None:
                if shift:
                    ed.toggle_keys([near])
                elif near not in ed.selected_keys:
                    ed.select_keys([near])
                refs = sorted(ed.selected_keys, key=_order) if near in ed.selected_keys else []
                self._kdrag = {"ref": near, "refs": refs, "t0": p.x, "v0": p.y, "press": (m.x, m.y),
                               "shift": shift, "moved": False, "dt": 0.0, "dv": 0.0}
            else:
                self._box = (m.x, m.y, shift)
        d = self._kdrag
        if d is not None:
            if not imgui.is_mouse_down(0):
                self._kdrag = None
                if d["moved"] and (d["dt"] or d["dv"]):
                    self.app.run_safely(ed.drag_keys, d["refs"], d["dt"], d["dv"], label="drag")
                elif not d["moved"] and not d["shift"]:
                    ed.select_keys([d["ref"]])  # a click (no drag) on a selected key: only it
        if self._box is not None:
            x0, y0, shift = self._box
            self.box_rect = (min(x0, m.x), min(y0, m.y), max(x0, m.x), max(y0, m.y))
            if not imgui.is_mouse_down(0):
                bx0, by0, bx1, by1 = self.box_rect
                self._box = self.box_rect = None
                if abs(bx1 - bx0) + abs(by1 - by0) < CLICK_PIXELS:
                    if not shift:
                        ed.selected_keys.clear()  # a click on nothing clears the selection
                    return
                inside = [r for r, (x, y) in self.key_pixels.items() if bx0 <= x <= bx1 and by0 <= y <= by1]
                ed.select_keys(inside, add=shift)

    def _follow(self, implot, imgui) -> None:
        """The key drag under way follows the mouse of this frame (time moved by whole ticks)."""
        d = self._kdrag
        if d is None:
            return
        m = imgui.get_io().mouse_pos
        if not d["moved"] and math.hypot(m.x - d["press"][0], m.y - d["press"][1]) >= CLICK_PIXELS:
            d["moved"] = bool(d["refs"])
        if d["moved"]:
            p = implot.pixels_to_plot(m.x, m.y)
            d["dt"] = self.snap(p.x - d["t0"])
            d["dv"] = p.y - d["v0"]

    def _track(self, uid: int, held: bool, pos, what, released: list) -> None:
        if held:
            self._live[uid] = pos
            self._held[uid] = what
        elif uid in self._held:
            released.append((self._held.pop(uid), self._live.pop(uid, pos)))

    def _tangents(self, implot, V4, c, joint: str, uid: int, released: list, flags: int) -> tuple[int, bool]:
        """Handles of the selected keys of this DOF whose segments are hermite or Bézier; returns
        the last drag id used and whether one is hovered."""
        ed = self.ed
        act = ed.action
        keys = act.keys(joint, c.dof)
        T = max(ed.length, 1e-6)
        hovered = False
        for i, k in enumerate(keys):
            ref = KeyRef(joint, c.dof, k.time)
            if ref not in ed.selected_keys:
                continue
            for name, hx, hy, h in _handles(act, joint, c, keys, i, T):
                uid += 1
                hx, hy = self._live.get(uid, (hx, hy))
                implot.plot_line(f"##tan{uid}", np.array([k.time, hx]), np.array([k.value, hy]),
                                 implot.Spec(line_color=V4(1, 1, 1, 0.7), line_weight=1.0))
                _, hx, hy, _, hov, held = implot.drag_point(uid, hx, hy, V4(1.0, 1.0, 1.0, 1.0), 4.0, flags, *_OUTS)
                hovered |= bool(hov)
                px = implot.plot_to_pixels(hx, hy)
                self.handle_pixels[(ref, name)] = (px.x, px.y)
                self._track(uid, held, (hx, hy), ("tangent", ref, name, k.value, h), released)
        return uid, hovered

    @staticmethod
    def _tangent_params(what: tuple, pos: tuple[float, float]) -> dict[str, float]:
        """The key parameters a tangent handle dragged to ``pos`` (time, value) sets."""
        _, ref, name, value, h = what
        x, y = pos
        if name in ("out_slope", "in_slope"):
            return {name: float((y - value) / h)}
        return {f"{name}_dt": float(x - ref.time), f"{name}_dv": float(y - value)}

    def _tangent_op(self, what: tuple, pos: tuple[float, float]):
        ref = what[1]
        k = self.ed.key_at(ref)
        return ("set", ref.joint, ref.dof, ref.time, replace(k, **self._tangent_params(what, pos)))

    def _commit(self, what: tuple, pos: tuple[float, float]) -> None:
        ed, run = self.ed, self.app.run_safely
        x, _ = pos
        if what[0] == "span":
            _, joint, dof, kind = what
            v = self.snap(max(x, 0.0)) if kind == "delay" else self.snap(max(ed.length - x, 0.0))
            run(ed.set_delay, joint, dof, **{kind: v})
        elif what[0] == "tangent":
            run(ed.set_tangents, what[1], **self._tangent_params(what, pos))

    def _menus(self, imgui) -> None:
        ed, run = self.ed, self.app.run_safely
        names = [INHERIT, *TYPES]
        sel = sorted(ed.selected_keys, key=lambda r: (r.joint, r.dof, r.time))
        cur = 0
        if sel:
            try:
                k = ed.key_at(sel[0])
                cur = names.index(k.interpolation) if k.interpolation else 0
            except Exception:  # noqa: BLE001 - a key that just went away shows as inherited
                cur = 0
        imgui.align_text_to_frame_padding()
        imgui.text("keys")
        imgui.same_line()
        imgui.set_next_item_width(120)
        ch, i = imgui.combo("##key_interp", cur, names)
        if ch and sel:
            run(ed.set_interpolation, None if i == 0 else names[i], keys=sel)
        imgui.same_line()
        ccur = 0
        if ed.selected is not None:
            j = ed.selected_name
            kinds = {ed.action.channels[(j, d)].settings.interpolation
                     for _, d in ed.joint_dofs(j) if (j, d) in ed.action.channels}
            if len(kinds) == 1 and None not in kinds:
                ccur = names.index(kinds.pop())
        imgui.text("joint")
        imgui.same_line()
        imgui.set_next_item_width(120)
        ch, i = imgui.combo("##joint_interp", ccur, names)
        if ch and ed.selected is not None:
            run(ed.set_channel_interpolation, ed.selected, None if i == 0 else names[i])
        imgui.same_line()
        if imgui.button("Frame all"):
            self.frame_all()


def _order(r: KeyRef) -> tuple:
    return (r.joint, r.dof, r.time)


def _handles(act, joint: str, c, keys, i: int, T: float) -> list[tuple]:
    """(name, time, value, h) of the tangent handles key ``i`` of curve ``c`` shows: hermite slope
    handles (h: their time offset) and Bézier handles (h None)."""
    k = keys[i]
    out_kind = act.resolve(joint, c.dof, "interpolation", k) if i + 1 < len(keys) else None
    in_kind = act.resolve(joint, c.dof, "interpolation", keys[i - 1]) if i > 0 else None
    handles = []
    if "hermite" in (out_kind, in_kind):
        h = 0.06 * T
        # a key without its own slope shows the curve's (the Catmull-Rom estimate)
        a, b = np.interp([k.time - 1e-3, k.time + 1e-3], c.times, c.values)
        slope = float(b - a) / 2e-3
        so = k.out_slope if k.out_slope is not None else slope
        si = k.in_slope if k.in_slope is not None else slope
        if out_kind == "hermite":
            handles.append(("out_slope", k.time + h, k.value + so * h, h))
        if in_kind == "hermite":
            handles.append(("in_slope", k.time - h, k.value - si * h, -h))
    if out_kind == "bezier":
        dt = keys[i + 1].time - k.time
        handles.append(("out", k.time + (k.out_dt if k.out_dt is not None else dt / 3),
                        k.value + (k.out_dv or 0.0), None))
    if in_kind == "bezier":
        dt = k.time - keys[i - 1].time
        handles.append(("in", k.time + (k.in_dt if k.in_dt is not None else -dt / 3),
                        k.value + (k.in_dv or 0.0), None))
    return handles
