"""Bad scene input: each problem is a VartengError naming the file and the line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import varteng
from varteng.errors import VartengError

DATA = Path(__file__).parent / "data"

DOF = """<dof description="d"><position x="0" y="0" z="0"/><axis x="{ax}" y="0" z="0"/>
<range min="{lo}" max="{hi}"/></dof>"""


def scene(body: str) -> str:
    return f'<?xml version="1.0"?>\n<scene description="t">\n{body}\n</scene>\n'


def joint(name="j", dof=None, type_="uniaxial") -> str:
    dof = dof or DOF.format(ax=1, lo=-1, hi=1)
    return f'<node>\n<joint description="{name}" type="{type_}">\n{dof}\n</joint>\n</node>'


def fails(write, text: str, pattern: str, line: int | None):
    p = write("bad.xml", text)
    with pytest.raises(VartengError) as ei:
        varteng.load_scene(p)
    e = ei.value
    assert e.file == str(p)
    assert re.search(pattern, str(e)), str(e)
    if line is not None:
        assert e.line == line, str(e)
    assert str(e).startswith(f"{p}:")
    return e


def test_malformed_xml(write):
    fails(write, scene('<node><sphere description="s">\n<radius value="1"/></node>'), "malformed XML", 4)


def test_empty_file(write):
    fails(write, "", "empty", None)


def test_missing_dtd_is_never_fetched_and_the_file_loads(write):
    text = ('<?xml version="1.0"?>\n<!DOCTYPE scene SYSTEM "http://127.0.0.1:9/vpatScene.dtd">\n'
            '<scene description="t">' + joint() + "</scene>")
    sc = varteng.load_scene(write("ok.xml", text))
    assert sc.skeleton.joint_names == ["j"]


def test_entity_expansion_is_refused(write):
    lol = ('<?xml version="1.0"?>\n<!DOCTYPE scene [\n <!ENTITY a "aaaaaaaaaa">\n'
           ' <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">\n]>\n<scene description="&b;">' + joint() + "</scene>")
    fails(write, lol, "entity", None)


def test_external_entity_is_refused(write, tmp_path):
    (tmp_path / "secret.txt").write_text("secret")
    xxe = ('<?xml version="1.0"?>\n<!DOCTYPE scene [ <!ENTITY x SYSTEM "secret.txt"> ]>\n'
           '<scene description="&x;">' + joint() + "</scene>")
    fails(write, xxe, "entity", None)


def test_unknown_element(write):
    fails(write, scene('<node>\n<teapot description="t"/>\n</node>'), "teapot", 4)


def test_unknown_root(write):
    fails(write, '<?xml version="1.0"?>\n<action action_name="a" speed="1" cycle="false"/>', "scene", 2)


def test_dof_min_greater_than_max(write):
    e = fails(write, scene(joint(dof=DOF.format(ax=1, lo=3.1, hi=1.0))), r"min 3.1 > max 1", 6)
    assert "dof 'd'" in str(e)


def test_dof_nan(write):
    fails(write, scene(joint(dof=DOF.format(ax=1, lo="NaN", hi=1.0))), "not a finite number", 6)


def test_zero_axis(write):
    fails(write, scene(joint(dof=DOF.format(ax=0, lo=-1, hi=1))), "zero axis", 5)


def test_node_without_content(write):
    fails(write, scene("<node>\n</node>"), "no content", 3)


def test_joint_type_and_dof_count_disagree(write):
    fails(write, scene(joint(type_="biaxial")), "biaxial", 4)


def test_missing_obj_file(write):
    fails(write, scene('<node>\n<meshobject filename="nope.obj" type="obj" description="x"/>\n</node>'),
          "OBJ file 'nope.obj' not found", 4)


def test_missing_obj_object(write, tmp_path):
    for f in ("parts.obj", "parts.mtl"):
        (tmp_path / f).write_bytes((DATA / f).read_bytes())
    e = fails(write, scene('<node>\n<meshobject filename="parts.obj" type="obj" description="wheel"/>\n</node>'),
              "no object 'wheel'", 4)
    assert "arm" in str(e) and "base" in str(e)  # says what there is


def test_obj_face_with_missing_vertex(write, tmp_path):
    (tmp_path / "broken.obj").write_text("o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    e = fails(write, scene('<node>\n<meshobject filename="broken.obj" type="obj" description="a"/>\n</node>'),
              "vertex 7", 4)
    assert "broken.obj:5" in str(e)


def test_duplicate_joint_names(write):
    e = fails(write, scene(joint("twin") + "\n" + joint("twin")), "duplicate joint name 'twin'", 10)
    assert "first at line 4" in str(e)


def test_rest_outside_unit_range(write):
    dof = DOF.format(ax=1, lo=-1, hi=1).replace('max="1"', 'max="1" rest="1.5"')
    fails(write, scene(joint(dof=dof)), "rest 1.5 outside", 6)


def test_bad_number(write):
    fails(write, scene(joint(dof=DOF.format(ax="one", lo=-1, hi=1))), "one", 5)


def test_check_scene_reports_every_problem(write):
    from varteng.scene import check_scene

    p = write("many.xml", scene(joint("a", DOF.format(ax=0, lo=-1, hi=1)) + "\n" + joint("b", DOF.format(
        ax=1, lo=2, hi=1)) + "\n<node>\n</node>"))
    problems = check_scene(p)
    text = "\n".join(map(str, problems))
    assert "zero axis" in text and "min 2 > max 1" in text and "no content" in text
    assert all(e.file == str(p) and e.line for e in problems)


def test_oversized_file_is_refused(write, monkeypatch):
    import varteng.xmlio as xmlio

    monkeypatch.setattr(xmlio, "MAX_BYTES", 100)
    fails(write, scene(joint()), "more than the 100 bytes allowed for XML files", None)
