"""FileWatcher with real files and real file-system events."""

from __future__ import annotations

import os
import time

import pytest

from varteng.errors import VartengError
from varteng.runtime.watch import FileWatcher
from varteng.xmlio import parse_file


def load_root_attr(path):
    return parse_file(path).get("v")


@pytest.fixture
def target(tmp_path):
    p = tmp_path / "a.xml"
    p.write_text('<a v="0"/>')
    return p


def test_in_place_write_is_loaded(target):
    with FileWatcher(target, load_root_attr) as w:
        target.write_text('<a v="1"/>')
        r = w.wait()
        assert [x.value for x in r] == ["1"] and r[0].ok
        assert r[0].loaded_at >= r[0].changed_at


def test_atomic_rename_is_loaded(target):
    with FileWatcher(target, load_root_attr) as w:
        tmp = target.with_name(".a.xml.tmp")
        tmp.write_text('<a v="2"/>')
        os.replace(tmp, target)
        assert [x.value for x in w.wait()] == ["2"]


def test_truncated_file_reports_error_then_recovers(target):
    with FileWatcher(target, load_root_attr) as w:
        target.write_text('<a v="3"')  # half-written: malformed
        r = w.wait()
        assert len(r) == 1 and not r[0].ok
        assert isinstance(r[0].error, VartengError) and str(target) in str(r[0].error)
        target.write_text('<a v="4"/>')
        assert [x.value for x in w.wait()] == ["4"]


def test_deleted_then_recreated(target):
    with FileWatcher(target, load_root_attr) as w:
        target.unlink()
        r = w.wait()
        assert len(r) == 1 and "deleted" in str(r[0].error)
        target.write_text('<a v="5"/>')
        assert [x.value for x in w.wait()] == ["5"]


def test_unchanged_content_is_not_reloaded_and_other_files_are_ignored(target):
    with FileWatcher(target, load_root_attr) as w:
        target.write_text('<a v="0"/>')  # same bytes as loaded
        (target.parent / "other.xml").write_text('<a v="9"/>')
        time.sleep(0.2)
        assert w.poll() == []


def test_the_watcher_never_dies_of_a_loader_bug(target):
    """A loader that fails with something other than VartengError (a bug, an overflow deep in
    a compile) is reported as a failed reload naming the file and the exception; the thread lives
    on and the next valid save is loaded."""

    def load(path):
        v = load_root_attr(path)
        if v == "overflow":
            raise OverflowError("math range error")
        if v == "bug":
            return {}["missing"]
        return v

    with FileWatcher(target, load) as w:
        for bad, name in (("overflow", "OverflowError"), ("bug", "KeyError")):
            target.write_text(f'<a v="{bad}"/>')
            r = w.wait()
            assert len(r) == 1 and not r[0].ok
            assert isinstance(r[0].error, VartengError)
            assert name in str(r[0].error) and str(target) in str(r[0].error)
        target.write_text('<a v="6"/>')
        assert [x.value for x in w.wait()] == ["6"]


def test_the_watcher_never_dies_of_its_callback(target):
    """An ``on_reload`` callback that raises (the owner's swap failing) does not end watching:
    the failure is queued as an outcome and later saves still arrive."""
    calls = []

    def on_reload(r):
        calls.append(r.value)
        if len(calls) == 1:
            raise RuntimeError("swap failed")

    with FileWatcher(target, load_root_attr, on_reload=on_reload) as w:
        target.write_text('<a v="7"/>')
        seen = []
        deadline = time.monotonic() + 5
        while not any(not x.ok for x in seen) and time.monotonic() < deadline:
            seen += w.wait(0.2)
        failed = [x for x in seen if not x.ok]
        assert failed and "RuntimeError" in str(failed[0].error) and "swap failed" in str(failed[0].error)
        target.write_text('<a v="8"/>')
        deadline = time.monotonic() + 5
        while "8" not in calls and time.monotonic() < deadline:
            w.wait(0.2)
        assert calls[-1] == "8"
