"""The limits policy (varteng.limits) and the bounded regular-file reader (varteng.files)."""

from __future__ import annotations

import math
import os
import resource
import threading
import time
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from varteng import limits
from varteng.errors import FileFormatError, VartengError
from varteng.files import read_bytes_bounded, read_text_bounded
from varteng.xmlio import parse_bytes, parse_file

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_lists_every_limit_as_the_module_defines_it():
    assert limits.table_markdown() in README.read_text()
    names = [lim.name for lim in limits.LIMITS]
    assert len(names) == len(set(names))
    for lim in limits.LIMITS:
        assert getattr(limits, lim.name) == lim.value


@pytest.mark.parametrize("value", [1, 2.5, np.float32(0.5), np.int64(3), Fraction(1, 2)])
def test_finite_accepts_real_numbers(value):
    assert limits.finite(value, "x") == float(value)


@pytest.mark.parametrize("value, text", [
    ("1.0", "x must be a number, not '1.0' (a str)"),
    (None, "x must be a number, not None"),
    (True, "x must be a number, not a bool"),
    (np.bool_(True), "x must be a number, not a bool"),
    ([1.0], "x must be a number, not a list"),
    (1j, "x must be a number, not a complex"),
    (math.nan, "x must be a finite number, not nan"),
    (math.inf, "x must be a finite number, not inf"),
    (10**400, "x must be a finite number, not 1000"),
])
def test_finite_refuses_what_is_not_a_finite_number(value, text):
    with pytest.raises(VartengError) as e:
        limits.finite(value, "x")
    assert str(e.value).startswith(text)


def test_finite_names_the_argument_and_the_bounds():
    with pytest.raises(VartengError, match=r"^speed must be between -1000 and 1000, not 1e\+16$"):
        limits.finite(1e16, "speed", -limits.MAX_SPEED, limits.MAX_SPEED)
    with pytest.raises(VartengError, match=r"^rate must be >= 0.01, not 1e-300$"):
        limits.finite(1e-300, "rate", lo=limits.MIN_RATE)
    assert limits.finite(-1000, "speed", -1000, 1000) == -1000.0


def test_integer():
    assert limits.integer(3.0, "n") == 3
    assert limits.integer(np.int32(7), "n", 0, 10) == 7
    for bad in (2.5, "3", None, False, math.inf):
        with pytest.raises(VartengError, match="^n must be a whole number"):
            limits.integer(bad, "n")
    with pytest.raises(VartengError, match="^bodies must be a whole number between 1 and 100000, not 10000000$"):
        limits.integer(10_000_000, "bodies", 1, limits.MAX_BODIES)


def test_finite_array():
    a = limits.finite_array([[0, 1], [0.5, 0.25]], "pose", 0, 1, shape=(-1, 2))
    assert a.dtype == np.float64 and a.shape == (2, 2)
    with pytest.raises(VartengError, match="pose must be finite"):
        limits.finite_array([0.0, math.nan], "pose")
    with pytest.raises(VartengError, match=r"pose must have shape \(n, 3\), not \(5,\)"):
        limits.finite_array(np.zeros(5), "pose", shape=(-1, 3))
    with pytest.raises(VartengError, match="offset must be real numbers, not an array of complex128"):
        limits.finite_array(np.zeros(2, complex), "offset")
    with pytest.raises(VartengError, match="offset must be real numbers"):
        limits.finite_array(["a", "b"], "offset")
    with pytest.raises(VartengError, match="offset must be numbers, not None"):
        limits.finite_array(None, "offset")
    with pytest.raises(VartengError, match=r"offset must be <= 1e\+06"):
        limits.finite_array([0, -1e300, 1e300], "offset", hi=limits.MAX_TIME)


def test_in_file_names_file_and_line():
    assert limits.in_file("0.5", "speed", "a.xml", 3, 0, 1) == 0.5
    with pytest.raises(FileFormatError, match=r"^a.xml:12: speed='1e16' must be between -1000 and 1000$"):
        limits.in_file(" 1e16 ", "speed", "a.xml", 12, -limits.MAX_SPEED, limits.MAX_SPEED)
    with pytest.raises(FileFormatError, match=r"^a.xml:4: min='nan' is not a finite number$"):
        limits.in_file("nan", "min", "a.xml", 4)
    with pytest.raises(FileFormatError, match=r"^a.xml:4: min='x' is not a number$"):
        limits.in_file("x", "min", "a.xml", 4)


# -- the bounded reader ----------------------------------------------------------------------------
def test_reads_a_regular_file_and_refuses_past_the_limit(tmp_path):
    f = tmp_path / "a.xml"
    f.write_bytes(b"x" * 100)
    assert read_bytes_bounded(f, 100) == b"x" * 100
    with pytest.raises(FileFormatError, match=r"a.xml: file is 100 bytes, more than the 99 bytes allowed for files"):
        read_bytes_bounded(f, 99)
    assert read_text_bounded(f, 100) == "x" * 100


def test_dev_zero_is_refused_at_once():
    t0 = time.perf_counter()
    with pytest.raises(FileFormatError, match="^/dev/zero: is not a regular file"):
        read_bytes_bounded("/dev/zero", limits.MAX_XML_BYTES)
    with pytest.raises(FileFormatError, match="^/dev/zero: is not a regular file"):
        parse_file("/dev/zero")
    assert time.perf_counter() - t0 < 1.0


def test_a_fifo_never_blocks(tmp_path):
    fifo = tmp_path / "pipe.xml"
    os.mkfifo(fifo)
    out: list[BaseException] = []

    def run():
        try:
            parse_file(fifo)
        except BaseException as e:  # noqa: BLE001 - handed to the main thread
            out.append(e)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(5)
    assert not t.is_alive(), "opening a FIFO blocked"
    assert isinstance(out[0], FileFormatError) and "is not a regular file" in str(out[0])


def test_missing_directory_long_name_and_unreadable(tmp_path):
    with pytest.raises(FileFormatError, match="nope.xml: no such file"):
        read_bytes_bounded(tmp_path / "nope.xml", 10)
    with pytest.raises(FileFormatError, match="is a directory"):
        read_bytes_bounded(tmp_path, 10)
    with pytest.raises(FileFormatError, match="file name too long"):
        read_bytes_bounded(tmp_path / ("a" * 300 + ".obj"), 10)
    with pytest.raises(FileFormatError, match="NUL"):
        read_bytes_bounded("a\0b", 10)


def test_confinement_resolves_symlinks_and_says_nothing_about_the_file(tmp_path):
    inside = tmp_path / "scene"
    inside.mkdir()
    secret = tmp_path / "secret.obj"
    secret.write_text("o hidden_name\n")
    (inside / "ok.obj").write_text("o fine\n")
    (inside / "link.obj").symlink_to(secret)
    assert read_bytes_bounded(inside / "ok.obj", 100, within=inside) == b"o fine\n"
    messages = []
    for shown in ("../secret.obj", "../missing.obj", "link.obj", str(secret)):
        with pytest.raises(FileFormatError) as e:
            read_bytes_bounded(inside / shown, 100, within=inside, what="mesh file", shown=shown)
        messages.append(str(e.value).replace(shown, "NAME"))
        assert "hidden_name" not in str(e.value)
    assert len(set(messages)) == 1, messages  # existing or not: the same words
    assert "outside the folder" in messages[0]


# -- XML bounded before the tree grows ---------------------------------------------------------------
def test_sixty_megabytes_of_empty_elements_are_refused_fast_and_small(tmp_path):
    f = tmp_path / "big.xml"
    f.write_bytes(b"<a>" + b"<x/>" * 15_000_000 + b"</a>")
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    with pytest.raises(FileFormatError, match=r"big.xml: file has 15000002 tags, more than the 2000000 allowed"):
        parse_file(f)
    assert time.perf_counter() - t0 < 2.0
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) * 1024
    assert grown < 200 * 1024 * 1024  # the 60 MB read and nothing more


def test_oversized_and_empty_xml_name_the_file(tmp_path):
    f = tmp_path / "huge.xml"
    with open(f, "wb") as fh:
        fh.truncate(limits.MAX_XML_BYTES + 1)
    with pytest.raises(FileFormatError, match=r"huge.xml: file is 64.0 MiB, more than the 64.0 MiB allowed"):
        parse_file(f)
    e = tmp_path / "empty.xml"
    e.write_bytes(b"")
    with pytest.raises(FileFormatError, match=r"empty.xml: file is empty"):
        parse_file(e)
    with pytest.raises(FileFormatError, match="entity"):
        parse_bytes(b'<!DOCTYPE a [<!ENTITY e "x">]><a>&e;</a>', "e.xml")
