"""The `varteng` command on scenes: info, validate, and errors without tracebacks."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

DATA = Path(__file__).parent / "data"


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "varteng", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=120)


def test_help_lists_commands():
    from varteng.commands import SUMMARY

    r = run("--help")
    assert r.returncode == 0
    listed = {ln.split(None, 1)[0]: ln.split(None, 1)[1] for ln in r.stdout.split("commands:")[1].splitlines()
              if ln.startswith("  ")}
    assert listed == SUMMARY  # every command, each with its one-line help
    for name in SUMMARY:  # and each one answers its own --help with its arguments
        sub = run(name, "--help")
        assert sub.returncode == 0 and f"usage: varteng {name}" in sub.stdout, sub.stderr


def test_info_prints_the_tree_with_dofs():
    r = run("info", str(DATA / "allkinds.xml"))
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert any(ln.strip() == "joint 'arm2Joint' biaxial" for ln in lines)
    flex = next(ln for ln in lines if "'bend'" in ln)
    assert "FLEX" in flex and "axis (1, 0, 0)" in flex and "[-85.9°, 85.9°]" in flex and "rest 0.500" in flex
    # tree indentation: the biaxial joint sits deeper than its parent joint
    depth = {ln.strip(): len(ln) - len(ln.lstrip()) for ln in lines}
    assert depth["joint 'arm2Joint' biaxial"] > depth["joint 'arm1Joint' uniaxial"]
    assert "meshobject 'tip' from parts.obj (1 triangles)" in r.stdout


def test_info_defaults_to_the_humanoid():
    r = run("info")
    assert r.returncode == 0 and "hipJoint" in r.stdout and "16 joints, 36 dofs" in r.stdout


def test_validate_ok_and_bad(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<?xml version="1.0"?>\n<scene description="t">\n<node>\n<joint description="j" type="uniaxial">\n'
                   '<dof description="d"><position x="0" y="0" z="0"/><axis x="0" y="0" z="0"/>\n'
                   '<range min="3" max="1"/></dof>\n</joint>\n</node>\n<node>\n</node>\n</scene>\n')
    r = run("validate", str(DATA / "allkinds.xml"), str(bad))
    assert r.returncode == 1
    assert f"{DATA / 'allkinds.xml'}: ok" in r.stdout.splitlines()
    err = r.stderr.splitlines()
    assert any(ln.startswith(f"varteng: error: {bad}:5: ") and "zero axis" in ln for ln in err), err
    assert any(ln.startswith(f"varteng: error: {bad}:9: ") and "no content" in ln for ln in err), err
    assert "Traceback" not in r.stderr
    ok = run("validate", str(DATA / "allkinds.xml"))
    assert ok.returncode == 0


def test_bad_file_prints_message_not_traceback(tmp_path):
    bad = tmp_path / "broken.xml"
    bad.write_text("<scene><node>")
    r = run("info", str(bad))
    assert r.returncode == 1
    assert r.stderr.startswith(f"varteng: error: {bad}:1: malformed XML")
    assert "Traceback" not in r.stderr
    r = run("info", str(tmp_path / "missing.xml"))
    assert r.returncode == 1 and "no such file" in r.stderr and "Traceback" not in r.stderr


def test_demo_runs():
    r = run("demo")
    assert r.returncode == 0, r.stderr


def test_validate_finds_an_actions_scene_by_its_model_attribute(tmp_path):
    root = Path(__file__).resolve().parent.parent / "examples"
    r = run("validate", str(root / "robot" / "reach.xml"), str(root / "actions" / "wave.xml"))
    assert r.returncode == 0, r.stdout + r.stderr  # reach.xml is for robot.xml beside it
    # the same action without the scene beside it is checked against the humanoid, and fails
    lone = tmp_path / "reach.xml"
    lone.write_bytes((root / "robot" / "reach.xml").read_bytes())
    r = run("validate", str(lone))
    assert r.returncode == 1 and f"varteng: error: {lone}:5: unknown joint 'baseJoint'" in r.stderr
