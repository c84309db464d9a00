"""Writes varteng/data/humanoid.xml, the built-in humanoid (run from the repository's top).

Every position is in rest-pose world coordinates (V-ART has no bone offsets: geometry under a
joint is modelled in the rest pose and pivots come from the DOF positions). Metres, Y up, the
body faces +Z, so its left is +X. Each DOF's axis is chosen so that a positive angle is the
anatomical movement its id names (flexion, adduction, internal twist).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from varteng.scene.model import Cylinder, Dof, Joint, Material, Modifier, Node, Scene, Sphere, Transform  # noqa: E402
from varteng.scene.writer import save_scene  # noqa: E402

SKIN = Material(224, 182, 150)
SHIRT = Material(60, 110, 180)
TROUSERS = Material(50, 55, 70)
SHOES = Material(40, 30, 25)
HAIR = Material(70, 45, 30)
r = math.radians


def dof(desc, pos, axis, lo, hi, comfort=None, evoluta=None, modifier=None):
    zero = (0.0 - lo) / (hi - lo)
    return Dof(desc, pos, axis, lo, hi, zero, comfort, evoluta, modifier)


def seg(a, b, radius, mat, name):
    """A cylinder from point a to point b (V-ART cylinders run along +Z from 0 to height)."""
    dx, dy, dz = (b[i] - a[i] for i in range(3))
    h = math.sqrt(dx * dx + dy * dy + dz * dz)
    # direction is (nearly) vertical or horizontal for every segment here: rotate +Z onto it
    t = Transform(name + "_at", op="translation", values=tuple(a))
    if abs(dy) >= max(abs(dx), abs(dz)):
        rot = Transform(name + "_dir", op="rotation", values=(math.pi / 2 if dy < 0 else -math.pi / 2,), axis="x")
    else:
        rot = Transform(name + "_dir", op="rotation", values=(0.0,), axis="x")
    rot.children.append(Cylinder(name, radius=radius, height=h, material=mat))
    t.children.append(rot)
    return t


def ball(c, radius, mat, name):
    t = Transform(name + "_at", op="translation", values=tuple(c))
    t.children.append(Sphere(name, radius=radius, material=mat))
    return t


def joint(name, dofs, *children):
    jtype = {1: "uniaxial", 2: "biaxial", 3: "polyaxial"}[len(dofs)]
    j = Joint(name, type=jtype, dofs=dofs)
    j.children.extend(children)
    return j


def leg(side: str, sx: float) -> Node:
    hip = (0.09 * sx, 0.92, 0.0)
    knee = (0.09 * sx, 0.50, 0.0)
    ankle = (0.09 * sx, 0.08, 0.0)
    toe = (0.09 * sx, 0.04, 0.17)
    knee_evoluta = ((0.0, 0.0, 0.0), (0.0, 0.004, -0.004), (0.0, 0.008, -0.010), (0.0, 0.010, -0.016))
    foot = joint(f"{side}_footJoint", [
        dof("flexion", ankle, (-1, 0, 0), r(-45), r(20)),
        dof("adduction", ankle, (0, 0, 1 * sx), r(-20), r(30)),
    ], ball(ankle, 0.045, SHOES, f"{side}_ankle"),
        seg((ankle[0], 0.04, -0.05), toe, 0.045, SHOES, f"{side}_foot"))
    shin = joint(f"{side}_legJoint", [
        dof("flexion", knee, (1, 0, 0), r(0), r(140), comfort=(r(0), r(90), None), evoluta=knee_evoluta),
    ], ball(knee, 0.06, TROUSERS, f"{side}_knee"), seg(knee, ankle, 0.05, TROUSERS, f"{side}_shin"), foot)
    return joint(f"{side}_thighJoint", [
        dof("flexion", hip, (-1, 0, 0), r(-30), r(120), comfort=(r(-10), r(70), None)),
        dof("adduction", hip, (0, 0, -1 * sx), r(-45), r(30)),
        dof("twist", hip, (0, 1 * sx, 0), r(-40), r(45)),
    ], ball(hip, 0.075, TROUSERS, f"{side}_hip"), seg(hip, knee, 0.07, TROUSERS, f"{side}_thigh"), shin)


def arm(side: str, sx: float) -> Node:
    shoulder = (0.20 * sx, 1.43, 0.0)
    elbow = (0.20 * sx, 1.13, 0.0)
    wrist = (0.20 * sx, 0.87, 0.0)
    fingers = (0.20 * sx, 0.70, 0.0)
    # wrist abduction range narrows as the wrist flexes (coupled limits): min/max of ADDUCT as
    # cubic Béziers over the FLEX position
    wrist_mod = Modifier("FLEX", ((0.0, r(-10)), (0.3, r(-25)), (0.7, r(-25)), (1.0, r(-10)),
                                  (0.0, r(15)), (0.3, r(35)), (0.7, r(35)), (1.0, r(15))))
    hand = joint(f"{side}_handJoint", [
        dof("flexion", wrist, (0, 0, -1 * sx), r(-70), r(80)),
        dof("adduction", wrist, (1, 0, 0), r(-25), r(35), modifier=wrist_mod),
    ], ball(wrist, 0.035, SKIN, f"{side}_wrist"), seg(wrist, fingers, 0.04, SKIN, f"{side}_hand"))
    fore = joint(f"{side}_forearmJoint", [
        dof("flexion", elbow, (-1, 0, 0), r(0), r(145)),
        dof("adduction", elbow, (0, 1 * sx, 0), r(-80), r(80)),
    ], ball(elbow, 0.045, SHIRT, f"{side}_elbow"), seg(elbow, wrist, 0.04, SKIN, f"{side}_forearm"), hand)
    return joint(f"{side}_armJoint", [
        dof("flexion", shoulder, (-1, 0, 0), r(-50), r(170), comfort=(r(-30), r(90), None)),
        dof("adduction", shoulder, (0, 0, -1 * sx), r(-170), r(30)),
        dof("twist", shoulder, (0, 1 * sx, 0), r(-80), r(80)),
    ], ball(shoulder, 0.055, SHIRT, f"{side}_shoulder"), seg(shoulder, elbow, 0.05, SHIRT, f"{side}_upperarm"), fore)


def build() -> Scene:
    hip_c, belly_c, chest_c, neck_c = (0, 0.95, 0), (0, 1.05, 0), (0, 1.22, 0), (0, 1.50, 0)
    head = joint("headJoint", [
        dof("flexion", neck_c, (1, 0, 0), r(-50), r(60)),
        dof("adduction", neck_c, (0, 0, 1), r(-40), r(40)),
        dof("twist", neck_c, (0, 1, 0), r(-70), r(70)),
    ], seg(neck_c, (0, 1.56, 0), 0.045, SKIN, "neck"), ball((0, 1.645, 0.01), 0.105, SKIN, "head"),
        ball((0, 1.675, -0.015), 0.1, HAIR, "hair"))
    chest = joint("chestJoint", [
        dof("flexion", chest_c, (1, 0, 0), r(-20), r(35)),
        dof("adduction", chest_c, (0, 0, 1), r(-25), r(25)),
        dof("twist", chest_c, (0, 1, 0), r(-35), r(35)),
    ], seg(chest_c, (0, 1.47, 0), 0.15, SHIRT, "chest"), ball((0, 1.44, 0), 0.13, SHIRT, "shoulders"),
        head, arm("L", 1.0), arm("R", -1.0))
    belly = joint("bellyJoint", [
        dof("flexion", belly_c, (1, 0, 0), r(-25), r(45)),
        dof("adduction", belly_c, (0, 0, 1), r(-30), r(30)),
        dof("twist", belly_c, (0, 1, 0), r(-30), r(30)),
    ], seg(belly_c, chest_c, 0.13, SHIRT, "belly"), chest)
    hip = joint("hipJoint", [
        dof("flexion", hip_c, (1, 0, 0), r(-30), r(90)),
    ], seg((0, 0.88, 0), belly_c, 0.14, TROUSERS, "pelvis"), belly, leg("L", 1.0), leg("R", -1.0))
    return Scene("varteng built-in humanoid: 1.75 m, Y up, facing +Z", roots=[hip])


if __name__ == "__main__":
    out = Path(__file__).resolve().parent.parent / "varteng" / "data" / "humanoid.xml"
    save_scene(build(), out)
    print(f"wrote {out}")
