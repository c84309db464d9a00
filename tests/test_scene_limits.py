"""Issue 10's scene reproductions: absurd numbers, files outside the scene's folder, non-regular
and oversized files. Each is a VartengError naming the file (and line), in bounded time."""

from __future__ import annotations

import os
import re
import resource
import time
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng.errors import VartengError
from varteng.scene.reader import check_scene

DATA = Path(__file__).parent / "data"
HEAD = '<?xml version="1.0"?>\n<scene description="t">\n'


def dof(pos="0", lo="-1", hi="1") -> str:
    return (f'<dof description="d"><position x="{pos}" y="0" z="0"/><axis x="1" y="0" z="0"/>'
            f'<range min="{lo}" max="{hi}"/></dof>')


def joint(name="j", d=None, inner="") -> str:
    return f'<node>\n<joint description="{name}" type="uniaxial">\n{d or dof()}\n</joint>\n{inner}</node>\n'


def write_scene(folder: Path, body: str, name="s.xml") -> Path:
    p = folder / name
    p.write_text(HEAD + body + "</scene>\n")
    return p


def refused(p: Path, pattern: str, line: int | None = None, **kw) -> VartengError:
    with pytest.raises(VartengError, match=pattern) as ei:
        varteng.load_scene(p, **kw)
    e = ei.value
    assert e.file == str(p), str(e)
    if line is not None:
        assert e.line == line, str(e)
    problems = check_scene(p, **kw)  # validate says the same
    assert any(re.search(pattern, str(x)) for x in problems), problems
    return e


@pytest.mark.parametrize("lo, hi", [("-1e308", "1e308"), ("-1e5", "0"), ("0", "nan"), ("-inf", "0")])
def test_absurd_ranges_are_refused_with_the_line(tmp_path, lo, hi):
    p = write_scene(tmp_path, joint(d=dof(lo=lo, hi=hi)))
    refused(p, r"<range> (min|max)=.* (must be between -10000 and 10000|is not a finite number)", 5)


def test_positions_and_matrix_values_of_1e308_are_refused(tmp_path):
    p = write_scene(tmp_path, joint(d=dof(pos="1e308")))
    refused(p, r"<position> x='1e308' must be between -1e\+06 and 1e\+06", 5)
    m = " ".join(f'm{i}{j}="{1e308 if (i, j) == (3, 0) else float(i == j)}"' for i in range(4) for j in range(4))
    p = write_scene(tmp_path, f'<node>\n<transform><matrix {m}/></transform>\n{joint()}</node>\n')
    refused(p, r"<matrix> m30='1e\+308' must be between -1e\+06 and 1e\+06", 4)


def test_a_non_affine_matrix_is_refused(tmp_path):
    m = " ".join(f'm{i}{j}="{float(i == j or (i, j) == (0, 3))}"' for i in range(4) for j in range(4))
    p = write_scene(tmp_path, f'<node>\n<transform><matrix {m}/></transform>\n{joint()}</node>\n')
    refused(p, r"last row .* must be 0 0 0 1", 4)


def test_nested_scales_that_would_overflow_are_refused_at_load(tmp_path):
    body = joint("leaf")
    for _ in range(60):  # 60 scales of 1e6 each: 1e360, infinity in float64
        body = f'<node>\n<transform><scale x="1e6" y="1e6" z="1e6"/></transform>\n{body}</node>\n'
    p = write_scene(tmp_path, body)
    refused(p, r"joint 'leaf' could reach world values beyond 1e\+12")


def test_a_scene_that_loads_has_finite_world_matrices_at_its_limits(tmp_path):
    body = joint("j2", d=dof(pos="1e6", lo="-1e4", hi="1e4"))
    p = write_scene(tmp_path, joint("j1", d=dof(pos="-1e6", lo="-1e4", hi="1e4"), inner=body))
    sc = varteng.load_scene(p)
    poses = np.random.default_rng(0).uniform(0, 1, (100, sc.skeleton.n_dofs))
    assert np.isfinite(sc.skeleton.forward(poses)).all()


# -- files the scene names -------------------------------------------------------------------------
def mesh(fname: str) -> str:
    return f'<node>\n<meshobject filename="{fname}" type="obj" description="a"/>\n</node>\n'


@pytest.fixture
def layout(tmp_path):
    """scene/ holds the scene; next to it, outside, a real OBJ with an object named 'secret'."""
    (tmp_path / "scene").mkdir()
    (tmp_path / "outside.obj").write_text("o secret\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return tmp_path


@pytest.mark.parametrize("fname", ["../outside.obj", "../missing.obj", "ABS", "LINK", "sub/../../outside.obj"])
def test_meshes_outside_the_scene_folder_are_refused_alike(layout, fname):
    folder = layout / "scene"
    if fname == "ABS":
        fname = str(layout / "outside.obj")
    if fname == "LINK":
        (folder / "link.obj").symlink_to(layout / "outside.obj")
        fname = "link.obj"
    p = write_scene(folder, mesh(fname))
    e = refused(p, "is outside the folder", 4)
    msg = str(e)
    assert "secret" not in msg and "not found" not in msg and "exist" not in msg
    assert "allow_outside=True" in msg


def test_allow_outside_opts_out(layout):
    p = write_scene(layout / "scene", mesh("../outside.obj").replace('"a"', '"secret"'))
    sc = varteng.load_scene(p, allow_outside=True)
    assert sc.roots[0].description == "secret"
    assert check_scene(p, allow_outside=True) == []


def test_missing_mesh_inside_the_folder_is_named(tmp_path):
    p = write_scene(tmp_path, mesh("nope.obj"))
    refused(p, "OBJ file 'nope.obj' not found", 4)


def test_a_300_character_file_name_is_a_vartengerror(tmp_path):
    p = write_scene(tmp_path, mesh("a" * 300 + ".obj"))
    refused(p, "file name too long|not found", 4)
    from varteng.cli import main

    assert main(["validate", str(p)]) == 1


@pytest.mark.parametrize("lib", ["/dev/zero", "../../../../dev/zero"])
def test_mtllib_dev_zero_is_refused_fast(tmp_path, lib):
    (tmp_path / "m.obj").write_text(f"mtllib {lib}\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    p = write_scene(tmp_path, mesh("m.obj"))
    t0 = time.perf_counter()
    refused(p, "outside the folder")
    refused(p, "is not a regular file", allow_outside=True)
    assert time.perf_counter() - t0 < 2


def test_a_mesh_that_is_a_fifo_does_not_block(tmp_path):
    os.mkfifo(tmp_path / "m.obj")
    p = write_scene(tmp_path, mesh("m.obj"))
    refused(p, "is not a regular file", 4)


def test_obj_coordinates_must_be_finite_and_bounded(tmp_path):
    for bad in ("nan 0 0", "0 1e308 0", "0 0 inf"):
        (tmp_path / "m.obj").write_text(f"o a\nv 0 0 0\nv {bad}\nv 0 1 0\nf 1 2 3\n")
        os.utime(tmp_path / "m.obj", (time.time() + hash(bad) % 100, time.time() + hash(bad) % 100))
        p = write_scene(tmp_path, mesh("m.obj"))
        e = refused(p, "coordinates must be finite and within 1e\\+06", 4)
        assert "m.obj:3" in str(e)


def test_an_oversized_obj_is_refused_before_it_is_parsed(tmp_path):
    from varteng.limits import MAX_OBJ_BYTES

    with open(tmp_path / "m.obj", "wb") as f:
        f.write(b"o a\n")
        f.truncate(MAX_OBJ_BYTES + 10)
    p = write_scene(tmp_path, mesh("m.obj"))
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    refused(p, r"file is 32.0 MiB, more than the 32.0 MiB allowed for OBJ files")
    assert time.perf_counter() - t0 < 2
    assert (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) * 1024 < 64 << 20


def test_dev_zero_and_a_fifo_as_scene_or_action(tmp_path):
    with pytest.raises(VartengError, match="^/dev/zero: is not a regular file"):
        varteng.load_scene("/dev/zero")
    sc = varteng.humanoid()
    with pytest.raises(VartengError, match="^/dev/zero: is not a regular file"):
        varteng.load_action("/dev/zero", sc)
    os.mkfifo(tmp_path / "a.xml")
    with pytest.raises(VartengError, match="is not a regular file"):
        varteng.load_action(tmp_path / "a.xml", sc)
