"""A fast subset of `make fuzz` (tools/fuzz.py): mutated copies of every example and built-in
file, each loaded, validated and played in a worker process with a timeout and its memory read;
none may end in anything but a VartengError or a finite result."""

from __future__ import annotations

import importlib.util
import random
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def fuzz():
    spec = importlib.util.spec_from_file_location("varteng_fuzz", ROOT / "tools" / "fuzz.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # its dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def test_every_seed_file_exists_and_loads_unmutated(fuzz, tmp_path):
    for rel, kind, scene in fuzz.SEEDS:
        assert (ROOT / rel).is_file(), rel
        if kind == "mesh":
            continue
        outcome, detail = fuzz.run_case(ROOT / rel, kind, ROOT / scene if scene else None)
        assert outcome == "ok", (rel, detail)


def test_mutations_change_the_file_reproducibly(fuzz):
    data = (ROOT / "examples/actions/nod.xml").read_bytes()
    for how in fuzz.MUTATIONS:
        a = fuzz.mutate(data, how, random.Random(5))
        assert a == fuzz.mutate(data, how, random.Random(5))
        assert a != data, how


def test_a_fuzz_run_has_no_bad_case(fuzz):
    s = fuzz.run(len(fuzz.SEEDS) * len(fuzz.MUTATIONS), seed=11, workers=1, timeout=20.0)
    assert s.cases == 96
    assert s.bad == 0, s.failures
    assert s.ok > 0 and s.refused > 0
    assert 0 < s.peak_rss_mib < 1024
