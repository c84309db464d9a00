"""The BVH reader: files written here (several channel orders, 6-channel non-root joints, End
Sites, one frame, CRLF, tabs, angles beyond ±180°) give joint positions equal to an independent
evaluation with scipy's ``Rotation.from_euler``; bad files are errors naming file and line."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import varteng
from varteng import VartengError
from varteng.cli import main
from varteng.limits import snap_time
from varteng.runtime.root import RootTrack

# name, parent, offset, channels (None: an End Site below the parent)
RIG = [
    ("Hips", -1, (1.0, 2.0, 3.0), "Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
    ("Spine", 0, (0.0, 0.5, 0.0), "Yrotation Xrotation Zrotation"),
    ("Neck", 1, (0.0, 0.6, 0.1), "Xrotation Zrotation"),
    (None, 2, (0.0, 0.2, 0.0), None),
    ("LArm", 1, (0.3, 0.4, 0.0), "Xposition Yposition Zposition Xrotation Zrotation Yrotation"),
    ("LFore", 4, (0.5, 0.0, 0.0), "Zrotation Yrotation Xrotation"),
    (None, 5, (0.4, 0.0, 0.05), None),
    ("RLeg", 0, (-0.2, -0.1, 0.0), "Yrotation"),
    ("RShin", 7, (0.0, -0.8, 0.0), "Xrotation Yrotation Zrotation Xrotation"),
    (None, 8, (0.0, -0.7, 0.1), None),
]


def write_bvh(path, rig, motion, frame_time=".0083333", crlf=False, tabs=True, frames=None):
    """A BVH file of ``rig`` (above) and ``motion`` rows (numbers formatted as given)."""
    ind = "\t" if tabs else "  "
    out = ["HIERARCHY"]
    depth = {}

    def close_to(level):
        while open_stack and open_stack[-1] >= level:
            lvl = open_stack.pop()
            out.append(ind * lvl + "}")

    open_stack: list[int] = []
    for i, (name, parent, off, chans) in enumerate(rig):
        level = 0 if parent < 0 else depth[parent] + 1
        close_to(level)
        pad = ind * level
        o = " ".join(f"{x:g}" for x in off)
        if name is None:
            out += [pad + "End Site", pad + "{", pad + ind + f"OFFSET {o} ", pad + "}"]
            continue
        depth[i] = level
        out += [pad + ("ROOT " if parent < 0 else "JOINT ") + name, pad + "{", pad + ind + f"OFFSET {o}",
                pad + ind + f"CHANNELS {len(chans.split())} {chans}   "]
        open_stack.append(level)
    close_to(0)
    out += ["MOTION", f"Frames: {len(motion) if frames is None else frames}", f"Frame Time: {frame_time}"]
    out += [" ".join(row) + " " for row in motion]
    nl = "\r\n" if crlf else "\n"
    with open(path, "w", newline="") as f:
        f.write(nl.join(out) + nl)


def random_motion(rig, n, seed=0):
    """Rows of numbers as text (some written ``.5`` or ``1e-05``) and the same as floats."""
    rng = np.random.default_rng(seed)
    rows, vals = [], []
    for f in range(n):
        row, val = [], []
        for name, _, off, chans in rig:
            if name is None:
                continue
            for k, c in enumerate(chans.split()):
                if c.endswith("position"):
                    v = off["XYZ".index(c[0])] if name != "Hips" else rng.uniform(-2, 2)
                else:
                    v = rng.uniform(-300, 300)  # beyond ±180
                if (f + k) % 7 == 0 and (name == "Hips" or c.endswith("rotation")):
                    v = 1e-05
                text = f"{v:.10g}"
                if (f + k) % 5 == 0 and 0 < abs(v) < 1:
                    text = f"{v:.9f}".replace("0.", ".", 1)
                row.append(text)
                val.append(float(text))
        rows.append(row)
        vals.append(val)
    return rows, np.array(vals)


def reference_points(rig, motion, scale=1.0):
    """World positions of each joint and End Site per frame, by scipy (independent of varteng)."""
    F = motion.shape[0]
    out = np.zeros((F, len(rig), 3))
    for f in range(F):
        world = {}
        col = 0
        for i, (name, parent, off, chans) in enumerate(rig):
            m = np.eye(4)
            t = np.array(off, dtype=float)
            if name is None:
                m[:3, 3] = t * scale
                out[f, i] = (world[parent] @ m)[:3, 3]
                continue
            names = chans.split()
            vals = motion[f, col:col + len(names)]
            col += len(names)
            rot_axes = "".join(c[0] for c in names if c.endswith("rotation"))
            rot_vals = [v for c, v in zip(names, vals, strict=True) if c.endswith("rotation")]
            for c, v in zip(names, vals, strict=True):
                if c.endswith("position"):
                    t["XYZ".index(c[0])] = v
            r = np.eye(3)
            for k in range(0, len(rot_axes), 3):  # scipy takes up to three axes a call
                r = r @ Rotation.from_euler(rot_axes[k:k + 3].upper(), rot_vals[k:k + 3], degrees=True).as_matrix()
            m[:3, :3] = r
            m[:3, 3] = t * scale
            world[i] = m if parent < 0 else world[parent] @ m
            out[f, i] = world[i][:3, 3]
    return out


def played_points(scene, action, times):
    """Joint pivots and End Sites (the far ends of the bones) as the engine samples the action:
    the compiled clip for the DOFs, the root track above the skeleton."""
    sk = scene.skeleton
    pose = np.broadcast_to(sk.rest_pose(), (len(times), sk.n_dofs)).copy()
    clip = action.compile(sk)
    vals, _ = clip.sample(np.asarray(times))
    pose[:, clip.dofs] = vals
    root = RootTrack(action.root, action.length).matrices(np.asarray(times))
    world = root[:, None] @ sk.forward(pose)
    return world, sk.joint_positions(world)


def end_site(world, sk, joint, offset):
    w = world[:, sk.joint_index(joint)]
    return (w @ np.array([*offset, 1.0]))[:, :3]


@pytest.mark.parametrize("crlf", [False, True])
def test_joint_positions_equal_scipy(tmp_path, crlf):
    rows, motion = random_motion(RIG, 12)
    f = tmp_path / "rig.bvh"
    write_bvh(f, RIG, rows, crlf=crlf)
    scene = varteng.load_scene(f)
    act = varteng.load_action(f, scene)
    sk = scene.skeleton
    assert [n for n in sk.joint_names if "." not in n] == [r[0] for r in RIG if r[0]]
    assert sk.joint_of("Spine").type == "poliaxial" and sk.joint_of("Neck").type == "biaxial"
    assert sk.joint_of("RLeg").type == "uniaxial" and sk.has_joint("RShin.2")  # 4 rotations: 3 + 1
    assert [d.description for d in sk.joint_of("LFore").dofs] == ["Zrotation", "Yrotation", "Xrotation"]
    assert np.allclose(np.degrees(sk.lo), -180) and np.allclose(np.degrees(sk.hi), 180)
    # the frames' key times, on the microsecond grid every key time is snapped to (limits.TIME_GRID)
    times = np.array([snap_time(k * 0.0083333) for k in range(12)])
    world, got = played_points(scene, act, times)
    ref = reference_points(RIG, motion)
    for i, (name, parent, off, _) in enumerate(RIG):
        if name is None:
            p = end_site(world, sk, RIG[parent][0] if RIG[parent][0] != "RShin" else "RShin.2", off)
        else:
            p = got[:, sk.joint_index(name)]
        assert np.abs(p - ref[:, i]).max() < 1e-9, name


def test_one_frame_scaled_and_spaced(tmp_path):
    rows, motion = random_motion(RIG, 1, seed=3)
    f = tmp_path / "one.bvh"
    write_bvh(f, RIG, rows, tabs=False, frame_time="1e-02")
    scene = varteng.load_scene(f, scale=0.01)
    act = varteng.load_action(f, scene, scale=0.01)
    assert act.length == 0.0 and len(act.root) == 1
    world, got = played_points(scene, act, [0.0])
    ref = reference_points(RIG, motion, scale=0.01)
    assert np.abs(got[:, scene.skeleton.joint_index("LFore")] - ref[:, 5]).max() < 1e-9


def test_angle_crossing_180_steps_instead_of_sweeping(tmp_path):
    rig = [("Root", -1, (0, 0, 0), "Yrotation"), ("Tip", 0, (1, 0, 0), "Xrotation"), (None, 1, (1, 0, 0), None)]
    f = tmp_path / "turn.bvh"
    write_bvh(f, rig, [["170", "0"], ["190", "0"], ["200", "0"]], frame_time="0.5")
    scene = varteng.load_scene(f)
    act = varteng.load_action(f, scene)
    keys = act.keys("Root", "FLEX")
    assert keys[0].interpolation == "step" and keys[1].interpolation is None
    world, got = played_points(scene, act, [0.25, 0.5, 0.75])
    tip = got[:, scene.skeleton.joint_index("Tip")]
    want = [Rotation.from_euler("Y", a, degrees=True).apply([1, 0, 0]) for a in (170, 190, 195)]
    assert np.abs(tip - want).max() < 1e-9  # 0.25 s holds 170°, never swinging through 0°


def test_load_action_on_another_body_names_the_joint(tmp_path):
    rows, _ = random_motion(RIG, 2)
    f = tmp_path / "rig.bvh"
    write_bvh(f, RIG, rows)
    with pytest.raises(VartengError, match=r"rig\.bvh:2: .*no joint 'Hips'.*retarget"):
        varteng.load_action(f, varteng.humanoid())


def _text(tmp_path, body: str, name="bad.bvh"):
    f = tmp_path / name
    f.write_text(body)
    return f


GOOD_HEAD = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Leg
  {
    OFFSET 0 -1 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -1 0
    }
  }
}
MOTION
"""


@pytest.mark.parametrize("body, line, match", [
    (GOOD_HEAD[:120], 6, "file ends"),
    (GOOD_HEAD + "Frames: 3\nFrame Time: 0.1\n" + "0 0 0 0 0 0 0 0 0\n" * 2, 21, "Frames says 3 but the file has 2"),
    (GOOD_HEAD + "Frames: 1\nFrame Time: 0.1\n" + "0 0 0 0 0 0 0 0 0\n" * 2, 20, "extra rows"),
    (GOOD_HEAD + "Frames: 2\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0\n", 20, "8 numbers"),
    (GOOD_HEAD + "Frames: 2\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n", 19, "10 numbers"),
    (GOOD_HEAD + "Frames: 2\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n0 0 0 0 abc 0 0 0 0\n", 20, "'abc'"),
    (GOOD_HEAD + "Frames: 1\nFrame Time: 0.1\n0 0 0 0 nan 0 0 0 0\n", 19, "not finite"),
    (GOOD_HEAD + "Frames: two\nFrame Time: 0.1\n", 17, "whole number"),
    (GOOD_HEAD + "Frames: 999999999\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n", 17, "at most 2000000 keys"),
    (GOOD_HEAD.replace("OFFSET 0 -1 0\n    CH", "OFFSET 0 -1e12 0\n    CH"), 8, "OFFSET y .* not a finite"),
    (GOOD_HEAD + "Frames: 1\nFrame Time: -1\n0 0 0 0 0 0 0 0 0\n", 18, "Frame Time"),
    (GOOD_HEAD.replace("Xrotation Yrotation\n    End", "Xrotation Wobble\n    End"), 9, "unknown channel 'Wobble'"),
    (GOOD_HEAD.replace("JOINT Leg", "JOINT Hips"), 6, "duplicate joint name 'Hips'"),
    (GOOD_HEAD.replace("OFFSET 0 -1 0\n    CH", "OFFSET 0 x 0\n    CH"), 8, "OFFSET y must be a number"),
    (GOOD_HEAD + "Frames: 1\n", 18, "Frame Time"),
    (GOOD_HEAD.replace("MOTION\n", ""), 16, "no MOTION"),
])
def test_bad_files_name_file_and_line(tmp_path, body, line, match):
    f = _text(tmp_path, body)
    with pytest.raises(VartengError, match=match) as e:
        varteng.load_scene(f)
        varteng.load_action(f)
    assert e.value.file == str(f) and e.value.line == line, str(e.value)


def test_deep_nesting_is_an_error_not_a_crash(tmp_path):
    depth = 10_000
    parts = ["HIERARCHY", "ROOT J0", "{", "OFFSET 0 0 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    for i in range(1, depth):
        parts += [f"JOINT J{i}", "{", "OFFSET 0 1 0", "CHANNELS 1 Xrotation"]
    parts += ["}"] * depth + ["MOTION", "Frames: 1", "Frame Time: 1"]
    f = _text(tmp_path, "\n".join(parts) + "\n", "deep.bvh")
    with pytest.raises(VartengError, match="nested more than") as e:
        varteng.load_scene(f)
    assert e.value.line is not None and e.value.line < 2000


def test_huge_file_is_refused_before_reading(tmp_path):
    f = tmp_path / "huge.bvh"
    with open(f, "wb") as fh:
        fh.truncate(2 * 1024**3)  # 2 GB, sparse
    with pytest.raises(VartengError, match="more than") as e:
        varteng.load_scene(f)
    assert e.value.file == str(f)
    with pytest.raises(VartengError, match="directory"):
        (tmp_path / "dir.bvh").mkdir()
        varteng.load_scene(tmp_path / "dir.bvh")


def test_cli_info_convert_reduce_render(tmp_path, capsys):
    rows, _ = random_motion(RIG, 6)
    f = tmp_path / "rig.bvh"
    write_bvh(f, RIG, rows)
    assert main(["info", str(f)]) == 0
    out = capsys.readouterr().out
    assert "joint 'LFore' poliaxial" in out and "'Zrotation' axis (0, 0, 1)" in out
    x = tmp_path / "rig.xml"
    assert main(["convert", str(f), "-o", str(x)]) == 0
    scene = varteng.load_scene(f)
    back = varteng.load_action(x, scene)
    orig = varteng.load_action(f, scene)
    assert back == orig and len(back.root) == 6
    assert all(a.same(b, 1e-9) for a, b in zip(back.root, orig.root, strict=True))
    assert main(["validate", str(x)]) == 0  # model="rig.bvh" beside it names the body
    mp4 = tmp_path / "rig.mp4"
    assert main(["render", str(f), "-o", str(mp4), "--seconds", "0.2", "--fps", "10", "--size", "64x48"]) == 0
    assert os.path.getsize(mp4) > 0
    assert main(["info", str(tmp_path / "missing.bvh")]) == 1
    assert "missing.bvh" in capsys.readouterr().err


def test_scale_argument_is_checked(tmp_path):
    rows, _ = random_motion(RIG, 1)
    f = tmp_path / "rig.bvh"
    write_bvh(f, RIG, rows)
    for bad in (0.0, -1.0, math.inf, "x"):
        with pytest.raises(VartengError, match="scale"):
            varteng.load_scene(f, scale=bad)


def test_playing_it_reproduces_the_files_joint_positions(tmp_path):
    rows, motion = random_motion(RIG, 8, seed=5)
    f = tmp_path / "play.bvh"
    write_bvh(f, RIG, rows, frame_time="0.0125")  # 80 frames a second: tick i is frame i
    scene = varteng.load_scene(f)
    player = varteng.Player(scene, rate=80)
    player.play(varteng.load_action(f, scene))
    ref = reference_points(RIG, motion)
    sk = scene.skeleton
    cols = [sk.joint_index(r[0]) for r in RIG if r[0]]
    want = ref[:, [i for i, r in enumerate(RIG) if r[0]]]
    for i in range(7):  # the tick that finishes the action is the player's root-motion business
        assert np.abs(player.joint_positions()[cols] - want[i]).max() < 1e-9, i
        player.step(1)
