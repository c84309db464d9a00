"""The editor's 3D view: the renderer's image of the pose shown, in an ImGui image, with the
selected joint highlighted; click to pick a joint (ID buffer), drag to orbit / pan / zoom, drag the
selected joint to turn its DOFs, or in IK mode to pull it to a target.

The view is drawn again only when what it shows changed (the pose, the camera, the size, the
selection, the overlay): a paused editor costs no 3D drawing. It alternates between two target
textures, so drawing frame k + 1 never waits for the interface of frame k to finish reading the
image of frame k (on llvmpipe that wait was most of the editor's frame). The image is copied into
the interface's framebuffer by a blit (:mod:`varteng.render.blit`: a memory copy) before ImGui
draws over it, rather than drawn by ImGui as a textured, blended quad that llvmpipe shades pixel by
pixel (a third of the editor's frame at 1280×800); where the blit is not available it is an ImGui
image as before."""

from __future__ import annotations

import moderngl
import numpy as np

from ..render import blit
from ..render.picking import Picker, project, unproject

CLICK_PIXELS = 3.0       # a press and release closer than this is a click, not a drag
DOF_PER_PIXEL = 1 / 300  # normalised DOF change per pixel dragged


class View3D:
    def __init__(self, app):
        from ..render import Renderer

        self.app = app
        self.ed = app.editor
        self.ctx = app.ctx
        self.renderer = Renderer(self.ctx, self.ed.scene)
        self.picker = Picker(self.renderer)
        self.size = (0, 0)
        self._targets: list[tuple] = []  # (framebuffer, texture, depth) x 2, drawn alternately
        self._front = 0  # the target holding the image shown
        self._shown: tuple | None = None  # what the image shown was drawn from
        self._shown_world: np.ndarray | None = None
        self.redraws = 0  # 3D frames drawn (a paused editor draws none)
        self._drag: str | None = None
        self._press = (0.0, 0.0)
        self._press_joint: int | None = None
        self._drag_start_pose: np.ndarray | None = None
        self._ik_depth: np.ndarray | None = None
        self.ik_target: np.ndarray | None = None
        self.origin = (0.0, 0.0)
        #: copy the image into the interface's framebuffer (:meth:`present`) instead of an ImGui image
        self.use_blit = blit.available()
        self._present: tuple[int, int, int, int] | None = None  # where this frame shows the image

    def _target(self, w: int, h: int) -> None:
        if (w, h) == self.size and self._targets:
            return
        self._free_targets()
        for _ in range(2):
            tex = self.ctx.texture((w, h), 4)
            # shown pixel for pixel: nearest sampling is the same picture, and llvmpipe's fast path
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            depth = self.ctx.depth_renderbuffer((w, h))
            self._targets.append((self.ctx.framebuffer([tex], depth), tex, depth))
        self.size = (w, h)
        self._shown = None

    def _free_targets(self) -> None:
        for trio in self._targets:
            for o in trio:
                o.release()
        self._targets = []

    @property
    def texture(self):
        """The texture holding the image shown (moderngl.Texture, RGBA8 of :attr:`size`)."""
        return self._targets[self._front][1]

    def present(self, fbo) -> bool:
        """Copy the image shown into ``fbo`` (the interface's framebuffer, cleared, before ImGui
        draws into it) where this frame's layout put the view; False when there is nothing to copy
        (the view was not laid out this frame, or it is drawn as an ImGui image)."""
        rect, self._present = self._present, None
        if rect is None or not self._targets:
            return False
        blit.blit(self.ctx, fbo, self._targets[self._front][0], rect)
        return True

    def render(self, force: bool = False) -> bool:
        """Draw the pose shown into the view's next texture, unless nothing it shows changed since
        the last drawing (``force``: draw anyway). Returns whether it drew."""
        r, ed, app = self.renderer, self.ed, self.app
        world = ed.world
        state = (r.camera.key(), self.size, ed.selected, bool(app.show_skeleton or app.ik_mode),
                 tuple(r.background))
        if (not force and state == self._shown and self._shown_world is not None
                and np.array_equal(world, self._shown_world)):
            return False
        r.selected = ed.selected
        r.skeleton = state[3]
        back = 1 - self._front
        r.draw(world, self._targets[back][0], viewport=(0, 0, *self.size))
        self._front = back
        self._shown = state
        self._shown_world = np.array(world, copy=True)
        self.redraws += 1
        return True

    def draw(self) -> None:
        imgui = self.app.imgui
        avail = imgui.get_content_region_avail()
        w, h = max(int(avail.x), 16), max(int(avail.y), 16)
        self._target(w, h)
        self.render()
        pos = imgui.get_cursor_screen_pos()
        self.origin = (pos.x, pos.y)
        if self.use_blit:  # space for the image, which present() copies in under the interface
            imgui.dummy(imgui.ImVec2(w, h))
            self._present = (round(pos.x), round(pos.y), w, h)
        else:
            imgui.image(imgui.ImTextureRef(self.texture.glo), imgui.ImVec2(w, h), imgui.ImVec2(0, 1),
                        imgui.ImVec2(1, 0))
        hovered = imgui.is_item_hovered()
        self._overlay(imgui)
        self._mouse(imgui, hovered)

    def _overlay(self, imgui) -> None:
        ed, dl = self.ed, imgui.get_window_draw_list()
        ox, oy = self.origin
        label = ed.selected_name or "click a body part to select its joint"
        if self.app.ik_mode:
            label = "IK: drag a joint to pull it  |  " + label
        dl.add_text(imgui.ImVec2(ox + 6, oy + 4), imgui.get_color_u32(imgui.ImVec4(0.1, 0.1, 0.12, 1.0)), label)
        if self.app.ik_mode and self.ik_target is not None:
            x, y = project(self.renderer.view_proj, self.ik_target, self.size)
            col = imgui.get_color_u32(imgui.ImVec4(0.9, 0.1, 0.6, 1.0))
            dl.add_circle(imgui.ImVec2(ox + x, oy + y), 7.0, col, 0, 2.0)

    # -- mouse ------------------------------------------------------------------------------------
    def local_mouse(self, imgui) -> tuple[float, float]:
        m = imgui.get_io().mouse_pos
        return m.x - self.origin[0], m.y - self.origin[1]

    def pick(self, x: float, y: float) -> int | None:
        """The joint under view pixel (``x``, ``y``) of the last frame."""
        return self.picker.pick(x, y, self.size)

    def _mouse(self, imgui, hovered: bool) -> None:
        io = imgui.get_io()
        ed, cam = self.ed, self.renderer.camera
        x, y = self.local_mouse(imgui)
        if hovered and imgui.is_mouse_clicked(0):
            self._press = (x, y)
            j = self.pick(x, y)
            self._press_joint = j
            if j is not None and self.app.ik_mode:
                ed.select(j)
                self._drag = "ik"
                self._ik_depth = ed.effector(j)
                self.ik_target = self._ik_depth.copy()
            elif j is not None and j == ed.selected:
                self._drag = "dof"
                self._drag_start_pose = np.array(ed.pose)
            else:
                self._drag = "orbit"
        elif hovered and (imgui.is_mouse_clicked(1) or imgui.is_mouse_clicked(2)):
            self._drag = "pan"
        if self._drag is not None:
            d = io.mouse_delta
            dx, dy = d.x, d.y
            if self._drag == "orbit" and imgui.is_mouse_down(0) and (dx or dy):
                cam.orbit(-dx * 0.4, dy * 0.4)
            elif self._drag == "pan" and (imgui.is_mouse_down(1) or imgui.is_mouse_down(2)) and (dx or dy):
                cam.pan(-dx / max(self.size[1], 1), dy / max(self.size[1], 1))
            elif self._drag == "dof" and imgui.is_mouse_down(0):
                tx, ty = x - self._press[0], y - self._press[1]
                if abs(tx) + abs(ty) > 0:
                    self._turn_dofs(tx, ty, io.key_shift)
            elif self._drag == "ik" and imgui.is_mouse_down(0) and (dx or dy):
                self.ik_target = unproject(self.renderer.view_proj, x, y, self._ik_depth, self.size)
                self.app.run_safely(ed.ik_drag, self._press_joint, self.ik_target)
            if not (imgui.is_mouse_down(0) or imgui.is_mouse_down(1) or imgui.is_mouse_down(2)):
                moved = abs(x - self._press[0]) + abs(y - self._press[1])
                if self._drag in ("orbit", "dof") and moved < CLICK_PIXELS:
                    ed.select(self._press_joint)
                self._drag = None
        if hovered and io.mouse_wheel:
            cam.zoom(0.9 ** io.mouse_wheel)

    def _turn_dofs(self, tx: float, ty: float, shift: bool) -> None:
        ed = self.ed
        dofs = ed.joint_dofs(ed.selected)
        if not dofs:
            return
        start = self._drag_start_pose
        moves = {}
        if shift and len(dofs) > 2:
            moves[dofs[2][0]] = start[dofs[2][0]] + tx * DOF_PER_PIXEL
        else:
            moves[dofs[0][0]] = start[dofs[0][0]] + tx * DOF_PER_PIXEL
            if len(dofs) > 1:
                moves[dofs[1][0]] = start[dofs[1][0]] - ty * DOF_PER_PIXEL
        for d, v in moves.items():
            ed.set_dof(d, v)

    def release(self) -> None:
        self.picker.release()
        self.renderer.release()
        self._free_targets()
