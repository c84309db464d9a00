"""Bad glTF input: every problem is a VartengError naming the file and the JSON pointer, found
before anything large is allocated, and nothing is returned half-loaded."""

from __future__ import annotations

import base64
import json
import struct
import tracemalloc

import numpy as np
import pytest

pytest.importorskip("pygltflib")

import gltf_synth as gs  # noqa: E402

import varteng  # noqa: E402
from varteng.errors import VartengError  # noqa: E402


def _split(path):
    data = path.read_bytes()
    n = struct.unpack_from("<I", data, 12)[0]
    return json.loads(data[20:20 + n]), data[20 + n + 8:]


def _glb(doc: dict, binary: bytes, path):
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(binary))
    out += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(binary), 0x004E4942) + binary
    path.write_bytes(out)
    return path


@pytest.fixture
def biped_parts(tmp_path):
    doc, binary = _split(gs.biped(tmp_path / "good.glb"))
    return doc, binary


def _expect(path, pointer: str, scene_only: bool = False):
    with pytest.raises(VartengError) as e:
        sc = varteng.load_scene(path)
        if not scene_only:
            varteng.load_action(path, sc)
    msg = str(e.value)
    assert str(path) in msg and pointer in msg, msg
    return msg


def _mutate(doc, fn):
    d = json.loads(json.dumps(doc))
    fn(d)
    return d


CASES = {
    "accessor index out of range": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].__setitem__("POSITION", 99),
                                    "/meshes/0/primitives/0/attributes/POSITION"),
    "accessor count past its view": (lambda d: d["accessors"][0].__setitem__("count", 10_000),
                                     "/accessors/0/count"),
    "zero quaternion": (lambda d: d["nodes"][3].__setitem__("rotation", [0, 0, 0, 0]), "/nodes/3/rotation"),
    "skin joint listed twice": (lambda d: d["skins"][0]["joints"].append(d["skins"][0]["joints"][0]),
                                "/skins/0/joints"),
    "child with two parents": (lambda d: d["nodes"][0]["children"].append(5), "node 5 has more than one parent"),
    "loop of children": (lambda d: d["nodes"][5].setdefault("children", []).append(4), "/nodes/"),
    "buffer declares 2 GB": (lambda d: d["buffers"][0].__setitem__("byteLength", 2 * 1024**3),
                             "/buffers/0/byteLength"),
    "view past its buffer": (lambda d: d["bufferViews"][1].__setitem__("byteOffset", 10**9),
                             "/bufferViews/1/byteLength"),
    "missing buffer uri file": (lambda d: d["buffers"][0].__setitem__("uri", "missing.bin"), "/buffers/0/uri"),
    "uri leaving the folder": (lambda d: d["buffers"][0].__setitem__("uri", "../good.bin"), "/buffers/0/uri"),
    "absolute uri": (lambda d: d["buffers"][0].__setitem__("uri", "/etc/passwd"), "/buffers/0/uri"),
    "http uri": (lambda d: d["buffers"][0].__setitem__("uri", "http://example.com/x.bin"), "/buffers/0/uri"),
    "data uri not base64": (lambda d: d["buffers"][0].__setitem__("uri", "data:application/octet-stream;base64,@@@"),
                            "/buffers/0/uri"),
    "sampler times decrease": (lambda d: d["animations"][0]["samplers"][0].__setitem__("input", 1),
                               "/accessors/1"),
    "unknown interpolation": (lambda d: d["animations"][0]["samplers"][0].__setitem__("interpolation", "BOUNCY"),
                              "/animations/0/samplers/0/interpolation"),
    "weights of the wrong type": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].__setitem__("WEIGHTS_0", 0),
                                  "/accessors/0/type"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_json_is_an_error_with_its_pointer(biped_parts, tmp_path, case):
    doc, binary = biped_parts
    fn, pointer = CASES[case]
    d = _mutate(doc, fn)
    if case == "sampler times decrease":  # point the input at an accessor of non-increasing values
        d["accessors"][1] = {"bufferView": d["accessors"][1]["bufferView"], "componentType": 5126,
                             "count": 3, "type": "SCALAR"}
        d["bufferViews"][d["accessors"][1]["bufferView"]]["byteLength"] = 12
        off = d["bufferViews"][d["accessors"][1]["bufferView"]].get("byteOffset", 0)
        binary = binary[:off] + np.array([0.0, 1.0, 1.0], "<f4").tobytes() + binary[off + 12:]
    (tmp_path / "sub").mkdir()
    (tmp_path / "good.bin").write_bytes(binary)
    _expect(_glb(d, binary, tmp_path / "sub" / "bad.glb"), pointer)


def test_nan_in_animation_output(biped_parts, tmp_path):
    doc, binary = biped_parts
    s = doc["animations"][0]["samplers"][0]
    acc = doc["accessors"][s["output"]]
    view = doc["bufferViews"][acc["bufferView"]]
    off = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    b = bytearray(binary)
    b[off + 16: off + 20] = np.array([np.nan], "<f4").tobytes()
    _expect(_glb(doc, bytes(b), tmp_path / "nan.glb"), f"/accessors/{s['output']}")


def test_bad_glb_header_and_chunks(biped_parts, tmp_path):
    doc, binary = biped_parts
    good = _glb(doc, binary, tmp_path / "g.glb").read_bytes()
    (tmp_path / "v1.glb").write_bytes(good[:4] + struct.pack("<I", 1) + good[8:])
    assert "version 1" in _expect(tmp_path / "v1.glb", "/: ")
    (tmp_path / "len.glb").write_bytes(good[:8] + struct.pack("<I", len(good) + 100) + good[12:])
    assert "declares" in _expect(tmp_path / "len.glb", "/: ")
    n = struct.unpack_from("<I", good, 12)[0]
    bad_chunk = bytearray(good)
    struct.pack_into("<I", bad_chunk, 20 + n, 10**8)
    (tmp_path / "chunk.glb").write_bytes(bytes(bad_chunk))
    assert "chunk 1" in _expect(tmp_path / "chunk.glb", "/: ")
    (tmp_path / "cut.glb").write_bytes(good[:40])
    _expect(tmp_path / "cut.glb", "/: ")
    (tmp_path / "notglb.glb").write_bytes(b"hello world, not a glb file at all")
    _expect(tmp_path / "notglb.glb", "/: ")


def test_data_uri_gltf_loads_and_external_buffer_in_the_folder(tmp_path):
    path = gs.arm(tmp_path / "arm.gltf")
    sc = varteng.load_scene(path)
    doc = json.loads(path.read_text())
    raw = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    (tmp_path / "bin").mkdir()
    (tmp_path / "bin" / "arm data.bin").write_bytes(raw)
    doc["buffers"][0]["uri"] = "bin/arm%20data.bin"
    ext = tmp_path / "ext.gltf"
    ext.write_text(json.dumps(doc))
    sc2 = varteng.load_scene(ext)
    assert sc2.roots == sc.roots
    assert varteng.load_action(ext, sc2) == varteng.load_action(path, sc)


def test_declared_2gb_buffer_allocates_nothing_large(biped_parts, tmp_path):
    doc, binary = biped_parts
    d = _mutate(doc, lambda d: (d["buffers"][0].__setitem__("byteLength", 2 * 1024**3),
                                d["accessors"][0].__setitem__("count", 2 * 1024**3 // 12)))
    path = _glb(d, binary, tmp_path / "huge.glb")
    tracemalloc.start()
    with pytest.raises(VartengError):
        varteng.load_scene(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 64 * 1024 * 1024


def test_a_failed_load_leaves_the_loaded_scene_alone(biped_parts, tmp_path):
    doc, binary = biped_parts
    good = _glb(doc, binary, tmp_path / "good2.glb")
    sc = varteng.load_scene(good)
    act = varteng.load_action(good, sc)
    before = sc.skeleton.forward(sc.skeleton.rest_pose()).copy()
    _glb(_mutate(doc, lambda d: d["nodes"][3].__setitem__("rotation", [0, 0, 0, 0])), binary, good)
    with pytest.raises(VartengError):
        varteng.load_scene(good)
    with pytest.raises(VartengError):
        varteng.load_action(good, sc)  # the changed file is read again, not the cached good one
    np.testing.assert_array_equal(sc.skeleton.forward(sc.skeleton.rest_pose()), before)
    assert act.channels


def test_animation_by_name_and_unknown_animation(tmp_path):
    path = gs.arm(tmp_path / "arm.glb")
    sc = varteng.load_scene(path)
    assert varteng.load_action(path, sc, animation="swing") == varteng.load_action(path, sc, animation=0)
    with pytest.raises(VartengError, match="no animation named 'jump'.*swing"):
        varteng.load_action(path, sc, animation="jump")
    with pytest.raises(VartengError, match="/animations: no animation 3"):
        varteng.load_action(path, sc, animation=3)
