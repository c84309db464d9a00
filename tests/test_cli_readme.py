"""The README's examples run as written: every ```python block, in order and sharing one namespace
(as a reader pasting them into one session would), in a fresh interpreter whose working folder
has the repository's examples/ (so `out/...` lands in a temporary folder); every ```json block is
a valid `varteng edit --replay` events file. (```sh blocks name make targets, servers and other
commands that have tests of their own.)"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def blocks(lang: str) -> list[tuple[int, str]]:
    """(line, text) of every fenced block of ``lang`` in the README."""
    out, text = [], README.read_text()
    for m in re.finditer(rf"^```{lang}\n(.*?)^```", text, re.S | re.M):
        out.append((text[: m.start()].count("\n") + 1, m.group(1)))
    return out


def test_every_python_block_runs(tmp_path):
    code = blocks("python")
    assert len(code) >= 6
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    script = ["import traceback, sys", "ns = {'__name__': '__readme__'}"]
    for line, text in code:
        script += [f"try:\n    exec(compile({text!r}, 'README.md:{line}', 'exec'), ns)",
                   f"except Exception:\n    traceback.print_exc()\n    sys.exit('README.md:{line}: this block failed')",
                   f"print('README.md:{line}: ok')"]
    p = subprocess.run([sys.executable, "-c", "\n".join(script)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    assert p.stdout.count(": ok") == len(code)


def test_the_live_edit_example_is_what_the_api_does():
    """The block documenting add_key / set_key: each call does what its comment says."""
    (line, text), = [b for b in blocks("python") if "add_key" in b[1]]
    ns: dict = {}
    exec(compile(text, f"README.md:{line}", "exec"), ns)
    act = ns["act"]
    times = [k.time for k in act.keys("R_armJoint", "FLEX")]
    assert 0.6 not in times and 0.65 not in times and 0.4125 in times
    assert next(k for k in act.keys("R_armJoint", "FLEX") if k.time == 0.4125).value == 0.3


def test_every_json_block_is_a_valid_events_file():
    from varteng.editor.replay import parse_events

    found = blocks("json")
    assert found
    for line, text in found:
        data = json.loads(text)
        assert parse_events(data, tuple(data["size"]), f"README.md:{line}")


def test_every_varteng_command_line_of_the_readme_parses():
    """Each `varteng ...` line of a ```sh block is a command line the CLI accepts (its arguments
    and options exist); the several-actions example also runs."""
    import shlex

    from varteng.cli import build_parser

    lines = [ln.split("  #")[0].strip() for _, text in blocks("sh") for ln in text.splitlines()]
    lines = [ln for ln in lines if ln.startswith("varteng ")]
    assert len(lines) >= 10
    for ln in lines:
        argv = shlex.split(ln)[1:]
        build_parser(argv).parse_args(argv)   # a UsageError (exit 1) names what is wrong


def test_the_several_actions_example_runs(tmp_path):
    (line,) = [ln for _, text in blocks("sh") for ln in text.splitlines() if "--play" in ln]
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    (tmp_path / "out").mkdir()
    p = subprocess.run([sys.executable, "-m", "varteng", *line.split()[1:]], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "out" / "walk_wave.png").is_file()


def test_every_picture_the_readme_shows_is_in_the_repository():
    pictures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README.read_text())
    assert len(pictures) >= 5
    for rel in pictures:
        path = ROOT / rel
        assert path.is_file() and path.stat().st_size > 10_000, rel  # a real image, not a placeholder
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", rel
