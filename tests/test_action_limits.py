"""Issue 10's action-file reproductions: every absurd number is refused at load with file:line,
and `validate` says the same with the `varteng: error:` prefix (exit 1)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng.cli import main
from varteng.errors import VartengError

EX = Path(__file__).resolve().parent.parent / "examples" / "actions"
NOD = (EX / "nod.xml").read_text(encoding="latin-1")
WAVE = (EX / "wave.xml").read_text()


def line_of(text: str, needle: str) -> int:
    return text[: text.index(needle)].count("\n") + 1


def refused(tmp_path, text: str, needle: str, pattern: str, capsys) -> None:
    p = tmp_path / "a.xml"
    p.write_bytes(text.encode("latin-1"))
    sc = varteng.humanoid()
    with pytest.raises(VartengError) as ei:
        varteng.load_action(p, sc)
    e = ei.value
    assert e.file == str(p) and e.line == line_of(text, needle), str(e)
    assert re.search(pattern, str(e)), str(e)
    capsys.readouterr()
    assert main(["validate", str(p)]) == 1
    err = capsys.readouterr().err
    assert f"varteng: error: {p}:{e.line}: " in err, err


# -- joint-mover files ---------------------------------------------------------------------------------
@pytest.mark.parametrize("old, new, pattern", [
    ('speed="1.0000"', 'speed="1e16"', r"speed='1e16' must be between 0.001 and 1000"),
    ('speed="1.0000"', 'speed="1e-300"', r"speed='1e-300' must be between"),
    ('length="0.5000"', 'length="1e-8"', r"length='1e-8' must be between 0.001 and 10000"),
    ('length="0.5000"', 'length="1e12"', r"length='1e12' must be between"),
    ('length="0.5000"', 'length="1e-320"', r"length='1e-320' must be between"),
    ('amplitude="0.0200"', 'amplitude="1e308"', r"amplitude='1e308' must be between 0 and 1"),
    ('duration="0.8000"', 'duration="1e308"', r"duration='1e308' must be between 1e-06 and 1e\+06"),
    ('duration="0.8000"', 'duration="5e-324"', r"duration='5e-324' must be between"),
    ('<overshoot value="0.1500"/>', '<overshoot value="1e308"/>', r"value='1e308' must be between"),
])
def test_joint_mover_numbers(tmp_path, capsys, old, new, pattern):
    refused(tmp_path, NOD.replace(old, new, 1), new, pattern, capsys)


def test_a_movement_of_5e_324_seconds_is_refused(tmp_path, capsys):
    old = 'initialTime="0.0000" finalTime="0.4000"'
    new = 'initialTime="0" finalTime="5e-324"'
    refused(tmp_path, NOD.replace(old, new, 1), new, r"5e-324 are 8e-324 s apart|are .* s apart", capsys)


def test_an_instant_movement_still_loads_and_plays_finite(tmp_path):
    p = tmp_path / "a.xml"
    p.write_bytes(NOD.replace('initialTime="0.0000" finalTime="0.4000"', 'initialTime="0.4" finalTime="0.4"', 1)
                  .encode("latin-1"))
    sc = varteng.humanoid()
    pl = varteng.Player(sc)
    pl.play(varteng.load_action(p, sc))
    for _ in range(120):
        pl.step()
        assert np.isfinite(pl.pose).all() and np.isfinite(pl.world).all()


# -- keyframe files -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("old, new, pattern", [
    ('speed="1"', 'speed="1e16"', r"speed='1e16' must be between 0.001 and 1000"),
    ('<frame time="0">', '<frame time="1e308">', r"time='1e308' must be <= 1e\+06"),
    ('<marker name="top" time="0.6"/>', '<marker name="top" time="1e308"/>', r"time='1e308' must be between 0"),
    ('tension="0.3"', 'tension="1e308"', r"tension='1e308' must be between -1000 and 1000"),
    ('delay="0.1"', 'delay="-1e300"', r"delay='-1e300' must be between"),
    ('numframes="5">', 'numframes="5" duration="5e-324">', r"duration='5e-324' must be between 1e-06"),
    ('numframes="5">', 'numframes="5" duration="1e308">', r"duration='1e308' must be between"),
])
def test_keyframe_numbers(tmp_path, capsys, old, new, pattern):
    assert old in WAVE
    refused(tmp_path, WAVE.replace(old, new, 1), new, pattern, capsys)


def test_keys_5e_324_apart_are_refused(tmp_path, capsys):
    text = WAVE.replace('<frame time="0">', '<frame time="0"><joint joint_name="R_armJoint">'
                        '<dof dofID="FLEX" position="0.5"/></joint></frame>\n  <frame time="5e-324">', 1)
    # frame times are snapped to the microsecond grid (limits.TIME_GRID): 5e-324 s is 0 s, the
    # time of the frame before
    needle = '<frame time="5e-324">'
    refused(tmp_path, text, needle, r"duplicated frame at time 0.0 s \(frame times are snapped", capsys)
