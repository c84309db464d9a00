"""The joint panel: the selected joint's DOFs — id, description, normalised value and degrees,
range, rest and comfort range — with sliders that move them (by hand, until keyed) and the key
buttons (K: this joint, Shift+K: the whole body, at the current time)."""

from __future__ import annotations

import math

from ..scene.model import DOF_IDS


class JointPanel:
    def __init__(self, app):
        self.app = app
        self.ed = app.editor

    def draw(self) -> None:
        imgui, ed = self.app.imgui, self.ed
        sk = ed.skeleton
        names = sk.joint_names
        cur = -1 if ed.selected is None else ed.selected
        imgui.set_next_item_width(-1)
        changed, idx = imgui.combo("##joint", max(cur, 0) if cur >= 0 else 0,
                                   names if cur >= 0 else ["(no joint selected)"] + names)
        if changed:
            ed.select(idx if cur >= 0 else (idx - 1 if idx > 0 else None))
        if ed.selected is None:
            imgui.text_wrapped("Select a joint: click a body part in the 3D view or choose it above.")
            return
        j = ed.selected
        joint = sk.joints[j]
        parent = sk.parent[j]
        imgui.text(f"{joint.description}  ({joint.type}, {len(joint.dofs)} DOF)")
        imgui.text_disabled(f"parent: {names[parent] if parent >= 0 else '-'}")
        if imgui.button("Key joint (K)"):
            self.app.run_safely(ed.key)
        imgui.same_line()
        if imgui.button("Key body (Shift+K)"):
            self.app.run_safely(ed.key, whole_body=True)
        if ed.pose_edit:
            imgui.same_line()
            imgui.text_colored(imgui.ImVec4(1.0, 0.75, 0.3, 1.0), "moved, not keyed")
        imgui.separator()
        pose = ed.pose
        for s, d in enumerate(sk.joint_dofs[j]):
            if d < 0:
                continue
            d = int(d)
            dof = joint.dofs[s]
            lo, hi = math.degrees(sk.lo[d]), math.degrees(sk.hi[d])
            p = float(pose[d])
            deg = lo + p * (hi - lo)
            imgui.push_id(d)
            imgui.text(f"{DOF_IDS[s]}  {dof.description}")
            imgui.set_next_item_width(-84)
            ch, v = imgui.slider_float("##p", p, 0.0, 1.0, "%.4f")
            if ch:
                ed.set_dof(d, v)
            imgui.same_line()
            imgui.text(f"{deg:7.1f} deg")
            imgui.set_next_item_width(-84)
            ch, a = imgui.slider_float("##deg", deg, lo, hi, "%.1f deg") if hi > lo else (False, deg)
            if ch:
                ed.set_angle(d, a)
            imgui.same_line()
            keyed = (ed.action.channels.get((joint.description, DOF_IDS[s])) is not None)
            imgui.text_disabled("keyed" if keyed else "-")
            rest = float(sk.rest[d])
            clo, chi = math.degrees(sk.comfort_lo[d]), math.degrees(sk.comfort_hi[d])
            imgui.text_disabled(f"range {lo:.0f}..{hi:.0f} deg  rest {rest:.3f} ({lo + rest * (hi - lo):.0f} deg)")
            imgui.text_disabled(f"comfort {clo:.0f}..{chi:.0f} deg")
            imgui.pop_id()
            imgui.separator()
