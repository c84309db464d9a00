"""The curve editor (ImPlot): the selected joint's DOF curves over the action's time, one colour per
DOF (FLEX red, ADDUCT green, TWIST blue), as the player plays them; keys as points to drag in time
and value (the selected ones highlighted), tangent handles of a selected hermite or Bézier key,
each DOF's start and end (per-DOF delay and advance) as draggable lines, the playhead to scrub,
the interpolation of the selected keys or of the joint's channels from a menu, zoom (the mouse
wheel, ImPlot's own) and frame-all (F)."""

from __future__ import annotations

import numpy as np

from ..runtime.interp import TYPES
from .commands import KeyRef, key_time
from .curves import DOF_COLORS, joint_curves

INHERIT = "(inherited)"
# ImPlot's drag tools report clicked / hovered / held only when given somewhere to write them
_OUTS = (False, False, False)


class CurvePanel:
    def __init__(self, app):
        self.app = app
        self.ed = app.editor
        self._fit = True
        self._live: dict[int, tuple[float, float]] = {}     # drag id → where the point is now
        self._held: dict[int, tuple] = {}                   # drag id → what it drags
        self._length = None
        #: where each key and tangent handle was drawn in the last frame (screen pixels)
        self.key_pixels: dict[KeyRef, tuple[float, float]] = {}
        self.handle_pixels: dict[tuple[KeyRef, str], tuple[float, float]] = {}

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
            return
        joint = ed.selected_name
        T = ed.length
        if self._length != T:
            self._length, self._fit = T, True
        curves = joint_curves(ed.action, ed.handle.clip, ed.skeleton, joint, 240)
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
        uid = 0
        released: list[tuple] = []
        self.key_pixels, self.handle_pixels = {}, {}
        for c in curves:
            col = V4(*DOF_COLORS[("FLEX", "ADDUCT", "TWIST").index(c.dof)], 1.0)
            implot.plot_line(c.dof, c.times, c.values, implot.Spec(line_color=col, line_weight=2.0))
            # start and end of this DOF (its time control), draggable
            for kind, x in (("delay", c.start), ("advance", c.end)):
                uid += 1
                what = ("span", joint, c.dof, kind)
                x = self._live.get(uid, (x, 0.0))[0]
                _, x, _, _, held = implot.drag_line_x(uid, x, V4(col.x, col.y, col.z, 0.6), 1.5, 0, *_OUTS)
                self._track(uid, held, (x, 0.0), what, released)
            for t, v in c.keys:
                uid += 1
                ref = KeyRef(joint, c.dof, float(t))
                chosen = ref in ed.selected_keys
                x, y = self._live.get(uid, (float(t), float(v)))
                mark = V4(1.0, 1.0, 1.0, 1.0) if chosen else col
                _, x, y, clicked, _, held = implot.drag_point(uid, x, y, mark, 7.0 if chosen else 4.5, 0, *_OUTS)
                px = implot.plot_to_pixels(x, y)
                self.key_pixels[ref] = (px.x, px.y)
                if clicked:
                    if not imgui.get_io().key_shift:
                        ed.selected_keys.clear()
                    ed.selected_keys.add(ref)
                self._track(uid, held, (x, y), ("key", ref), released)
            uid = self._tangents(implot, V4, c, joint, uid, released)
        # the playhead: drag it to scrub
        uid += 1
        _, x, _, _, held = implot.drag_line_x(uid, ed.time, V4(0.3, 0.75, 1.0, 1.0), 2.0, 0, *_OUTS)
        if held:
            ed.seek(self.snap(max(x, 0.0)))
        implot.end_plot()
        for what, pos in released:
            self._commit(what, pos)

    def _track(self, uid: int, held: bool, pos, what, released: list) -> None:
        if held:
            self._live[uid] = pos
            self._held[uid] = what
        elif uid in self._held:
            released.append((self._held.pop(uid), self._live.pop(uid, pos)))

    def _tangents(self, implot, V4, c, joint: str, uid: int, released: list) -> int:
        """Handles of the selected keys of this DOF whose segments are hermite or Bézier."""
        ed = self.ed
        act = ed.action
        keys = act.keys(joint, c.dof)
        T = max(ed.length, 1e-6)
        for i, k in enumerate(keys):
            ref = KeyRef(joint, c.dof, k.time)
            if ref not in ed.selected_keys:
                continue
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
            for name, hx, hy, h in handles:
                uid += 1
                hx, hy = self._live.get(uid, (hx, hy))
                implot.plot_line(f"##tan{uid}", np.array([k.time, hx]), np.array([k.value, hy]),
                                 implot.Spec(line_color=V4(1, 1, 1, 0.7), line_weight=1.0))
                _, hx, hy, _, _, held = implot.drag_point(uid, hx, hy, V4(1.0, 1.0, 1.0, 1.0), 4.0, 0, *_OUTS)
                px = implot.plot_to_pixels(hx, hy)
                self.handle_pixels[(ref, name)] = (px.x, px.y)
                self._track(uid, held, (hx, hy), ("tangent", ref, name, k.value, h), released)
        return uid

    def _commit(self, what: tuple, pos: tuple[float, float]) -> None:
        ed, run = self.ed, self.app.run_safely
        x, y = pos
        if what[0] == "key":
            ref = what[1]
            new = run(ed.move_key, ref, time=self.snap(max(x, 0.0)), value=float(np.clip(y, 0.0, 1.0)))
            if new is not None:
                ed.selected_keys.discard(ref)
                ed.selected_keys.add(new)
        elif what[0] == "span":
            _, joint, dof, kind = what
            v = self.snap(max(x, 0.0)) if kind == "delay" else self.snap(max(ed.length - x, 0.0))
            run(ed.set_delay, joint, dof, **{kind: v})
        elif what[0] == "tangent":
            _, ref, name, value, h = what
            if name in ("out_slope", "in_slope"):
                slope = (y - value) / h
                run(ed.set_tangents, ref, **{name: float(slope)})
            else:
                run(ed.set_tangents, ref, **{f"{name}_dt": float(x - ref.time), f"{name}_dv": float(y - value)})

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
