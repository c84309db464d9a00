"""One command line (issue 15, item 3): the same defaults and built-in names in every command,
exit code 1 for every user error (argparse's included), per-action priority / weight / mask in
render, validate listing every problem, convert honouring the model attribute and writing short
numbers, progress bars on long renders and bakes."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import varteng
from varteng.cli import main

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples" / "actions"


def image(path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB")).astype(np.int16)


@pytest.mark.parametrize("argv", [
    ["bake", "--fps", "abc"], ["render"], ["render", "-o", "x.png", "--bogus"], ["no-such-command"],
    ["validate"], ["edit", "--size"],
])
def test_argparse_errors_exit_1_with_the_usage_and_the_varteng_prefix(argv, capsys):
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "usage: varteng" in err and "varteng: error: " in err, err


def test_argparse_errors_exit_1_from_the_shell_too():
    p = subprocess.run([sys.executable, "-m", "varteng", "render", "--fps", "x"], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 1 and "varteng: error: varteng render: argument --fps" in p.stderr


def test_bake_needs_no_arguments(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["bake"]) == 0
    data = np.load(tmp_path / "walk.npz")
    assert data["frames"].shape == (33, varteng.humanoid().skeleton.n_dofs)
    assert main(["bake", "humanoid", "walk", "-o", "b.npz"]) == 0
    np.testing.assert_array_equal(np.load(tmp_path / "b.npz")["frames"], data["frames"])


@pytest.mark.parametrize("argv", [
    ["plot", "humanoid", "-o", "{tmp}/a.png"], ["plot", "humanoid", "walk", "-o", "{tmp}/b.png"],
    ["plot", "walk", "-o", "{tmp}/c.png"], ["info", "humanoid"], ["render", "walk", "-o", "{tmp}/d.png"],
    ["bake", "walk", "-o", "{tmp}/e.npz"], ["ik", "humanoid", "--effector", "L_handJoint", "--target", "0.3,1.2,0.3"],
])
def test_the_built_in_names_work_in_every_command(tmp_path, argv):
    assert main([a.replace("{tmp}", str(tmp_path)) for a in argv]) == 0


def test_a_name_that_is_neither_a_file_nor_built_in_says_so(capsys):
    assert main(["plot", "humanoid", "walkk", "-o", "x.png"]) == 1
    assert "walkk: no such file (built-in actions: walk)" in capsys.readouterr().err
    assert main(["info", "humanoidd"]) == 1
    assert "humanoidd: no such file (built-in scenes: humanoid)" in capsys.readouterr().err


def test_several_actions_priority_and_mask_in_render(tmp_path, capsys):
    walk, wave = str(EX / "walk.xml"), str(EX / "wave.xml")
    common = ["--at", "0.5", "--size", "320x240"]

    def render(name, *actions):
        out = tmp_path / f"{name}.png"
        assert main(["render", *actions, "-o", str(out), *common]) == 0, capsys.readouterr().err
        return image(out)

    alone = render("walk", walk)
    # equal priorities: the first action listed takes each DOF both move at weight 1 (the rule in
    # --help): the wave, masked to a DOF the walk moves too, shows nothing ...
    assert np.array_equal(render("both", walk, "--play", wave, "--mask", "R_armJoint.FLEX"), alone)
    # ... unless it has the higher priority
    assert np.abs(render("flex", walk, "--play", wave, "--mask", "R_armJoint.FLEX", "--priority", "2")
                  - alone).max() > 60
    over = render("over", walk, "--play", wave, "--priority", "2")
    assert np.abs(over - alone).max() > 60
    masked = render("masked", walk, "--play", wave, "--priority", "2", "--mask", "L_legJoint")
    assert np.array_equal(masked, alone)            # the wave does not move the left leg
    arm = render("arm", walk, "--play", wave, "--priority", "2", "--mask", "R_armJoint,R_forearmJoint,R_handJoint")
    assert np.abs(arm - alone).max() > 60
    half = render("half", walk, "--play", wave, "--priority", "2", "--weight", "0.5")
    assert not np.array_equal(half, over) and not np.array_equal(half, alone)
    # options after the positional actions apply to the last of them
    assert np.array_equal(render("last", walk, wave, "--priority", "2"), over)
    help_text = subprocess.run([sys.executable, "-m", "varteng", "render", "--help"], capture_output=True,
                               text=True, timeout=120).stdout
    assert "the action listed first" in help_text and "--mask" in help_text


def test_a_mask_naming_an_unknown_joint_is_an_error(tmp_path, capsys):
    assert main(["render", "walk", "--mask", "L_armJoint,tailJoint", "-o", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert "varteng: error: --mask L_armJoint,tailJoint: the scene has no joint 'tailJoint'" in err
    assert not (tmp_path / "x.png").exists()


def test_validate_lists_every_problem_of_a_file(tmp_path, capsys):
    text = (EX / "wave.xml").read_text()
    n = 0

    def bad(m):
        nonlocal n
        n += 1
        return f'position="{1.5 + n}"' if n <= 15 else m.group(0)

    p = tmp_path / "bad.xml"
    p.write_text(re.sub(r'position="[0-9.]+"', bad, text))
    assert main(["validate", str(p)]) == 1
    err = capsys.readouterr().err
    found = re.findall(rf"varteng: error: {re.escape(str(p))}:(\d+): position (\S+) of ", err)
    assert [float(v) for _, v in found] == [2.5 + k for k in range(15)]
    lines = p.read_text().splitlines()
    for line, v in found:
        assert f'position="{v}"' in lines[int(line) - 1]
    assert "schema" not in err and "warning" not in err
    assert main(["validate", str(p), "--max-problems", "4"]) == 1
    err = capsys.readouterr().err
    assert err.count("varteng: error:") == 4 and "stopped at 4 problems" in err


def test_convert_honours_the_model_attribute_and_writes_short_numbers(tmp_path):
    reach = ROOT / "examples" / "robot" / "reach.xml"       # model="robot.xml": not the humanoid
    out = tmp_path / "reach.xml"
    assert main(["convert", str(reach), "-o", str(out)]) == 0
    robot = varteng.load_scene(ROOT / "examples" / "robot" / "robot.xml")
    act = varteng.load_action(out, robot)
    assert act.model == "robot.xml" and act.keys("baseJoint", "FLEX")
    arm = tmp_path / "arm.xml"
    assert main(["convert", str(EX / "arm_raise.xml"), "-o", str(arm)]) == 0
    numbers = re.findall(r'(?:position|time)="([^"]+)"', arm.read_text())
    assert numbers and max(len(s) for s in numbers) <= 14, max(numbers, key=len)
    assert "0.8500000000000001" not in arm.read_text()


def test_progress_bars_on_a_long_bake_and_render(tmp_path, capsys, monkeypatch):
    from varteng.commands import progress

    # the bar shows once the work has run progress.DELAY (1 s); at 0 s this machine's speed does
    # not decide whether these short runs show it
    monkeypatch.setattr(progress, "DELAY", 0.0)
    assert main(["bake", "--seconds", "120", "--fps", "60", "--progress", "-o", str(tmp_path / "b.npz")]) == 0
    err = capsys.readouterr().err
    assert re.search(r"baking: 100%\|.*\| 7201/7201", err), err[-300:]
    assert main(["render", "walk", "-o", str(tmp_path / "v.gif"), "--seconds", "4", "--fps", "15", "--size",
                 "160x120", "--progress"]) == 0
    err = capsys.readouterr().err
    assert re.search(r"rendering v.gif: 100%\|.*\| 60/60", err), err[-300:]
    assert main(["bake", "-o", str(tmp_path / "c.npz")]) == 0       # quick, and not a terminal: no bar
    assert "baking" not in capsys.readouterr().err
