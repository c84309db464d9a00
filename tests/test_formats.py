"""The suffix registry: another format's reader is found by suffix and imported lazily."""

import sys
import textwrap

import pytest

import varteng
from varteng import formats
from varteng.errors import VartengError


@pytest.fixture
def fake_reader(tmp_path, monkeypatch):
    pkg = tmp_path / "fakefmt.py"
    pkg.write_text(textwrap.dedent("""
        import varteng
        CALLS = []
        def read_scene(path, **options):
            CALLS.append(("scene", str(path), options))
            return varteng.humanoid()
        def read_action(path, scene, **options):
            CALLS.append(("action", str(path), options))
            return varteng.walk_action(scene)
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    formats.register_scene_reader(".fakefmt", "fakefmt:read_scene")
    formats.register_action_reader(".FAKEFMT", "fakefmt:read_action")
    yield tmp_path
    formats.unregister(".fakefmt")
    sys.modules.pop("fakefmt", None)


def test_registered_reader_is_lazy_and_gets_options(fake_reader):
    assert "fakefmt" not in sys.modules
    f = fake_reader / "body.FakeFmt"
    scene = varteng.load_scene(f, scale=0.01)
    assert "fakefmt" in sys.modules
    act = varteng.load_action(f, scene, animation=2)
    calls = sys.modules["fakefmt"].CALLS
    assert calls == [("scene", str(f), {"scale": 0.01}), ("action", str(f), {"animation": 2})]
    assert act.channels
    assert ".fakefmt" in formats.scene_suffixes() and formats.scene_suffixes()[0] == ".xml"


def test_unregister_forgets_a_suffix(fake_reader):
    formats.unregister(".FakeFmt")
    assert ".fakefmt" not in formats.scene_suffixes() and ".fakefmt" not in formats.action_suffixes()
    assert formats.scene_reader(fake_reader / "x.fakefmt") is None


def test_xml_files_take_no_options(tmp_path):
    with pytest.raises(VartengError, match="scale"):
        varteng.load_scene(varteng.scene.humanoid_path(), scale=2.0)


def test_bad_suffix_registration():
    with pytest.raises(ValueError):
        formats.register_scene_reader("glb", "x:y")
