"""Array-backed keyframe channels: a channel made from arrays (what the BVH and glTF importers,
retargeting and reduction make) behaves as the same keys made as :class:`Key` objects — equal,
compiled to the same clip, written to the same XML, edited the same — and builds no Key object
until one asks for its ``keys``."""

from __future__ import annotations

import math

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.interop import curves, synth
from varteng.interop.retarget import retarget
from varteng.runtime import interp
from varteng.runtime.keyframe import KEY_PARAMS, Channel, Key, KeyframeAction, Settings
from varteng.runtime.root import RootKey


def _mixed_keys(rng: np.random.Generator, n: int = 40) -> list[Key]:
    """Keys with every interpolation type (and inherited ones) and random tangent parameters."""
    times = np.cumsum(rng.uniform(0.05, 0.3, n))
    times[0] = 0.0
    types = [None, *interp.TYPES]
    keys = []
    for i, t in enumerate(times):
        params = {}
        for p in KEY_PARAMS:
            if rng.random() < 0.3:
                params[p] = float(rng.uniform(-0.5, 0.5))
        keys.append(Key(float(t), float(rng.uniform(0.05, 0.95)), types[i % len(types)], **params))
    return keys


def _as_arrays(keys: list[Key], settings: Settings | None = None) -> Channel:
    params = {p: [math.nan if getattr(k, p) is None else getattr(k, p) for k in keys] for p in KEY_PARAMS}
    return Channel.from_arrays([k.time for k in keys], [k.value for k in keys], [k.interpolation for k in keys],
                               settings, **params)


def _actions(hum, loop: str):
    rng = np.random.default_rng(3)
    by_list = KeyframeAction("mixed", loop=loop, settings=Settings(interpolation="catmull-rom", tension=0.2,
                                                                   min=0.1, max=0.8), skeleton=hum.skeleton)
    by_arrays = KeyframeAction("mixed", loop=loop, settings=by_list.settings, skeleton=hum.skeleton)
    for joint, dof in (("L_armJoint", "FLEX"), ("L_armJoint", "TWIST"), ("R_legJoint", "FLEX")):
        keys = _mixed_keys(rng)
        by_list.channels[(joint, dof)] = Channel(keys, Settings(bias=0.3))
        by_arrays.channels[(joint, dof)] = _as_arrays(keys, Settings(bias=0.3))
    return by_list, by_arrays


@pytest.fixture(scope="module")
def hum():
    return varteng.humanoid()


@pytest.mark.parametrize("loop", ["once", "repeat"])
def test_arrays_compile_to_the_same_clip_as_keys(hum, loop):
    by_list, by_arrays = _actions(hum, loop)
    assert by_arrays == by_list
    a, b = by_list.compile(hum.skeleton), by_arrays.compile(hum.skeleton)
    for k, ca in a.codes.items():
        cb = b.codes[k]
        for name in ("times", "start", "t0", "inv_dt", "coef"):
            assert np.array_equal(getattr(ca, name), getattr(cb, name)), (k, name)
        assert np.array_equal(ca.bez, cb.bez, equal_nan=True)
    t = np.linspace(-0.5, by_list.length + 0.5, 997)
    assert np.array_equal(a.sample(t)[0], b.sample(t)[0])
    assert all(c.packed for c in by_arrays.channels.values())  # compiling built no Key


def test_keys_are_built_on_first_access_and_then_are_the_channel(hum):
    by_list, by_arrays = _actions(hum, "once")
    ch = by_arrays.channels[("L_armJoint", "FLEX")]
    assert ch.packed and ch.n_keys == 40
    assert ch.keys == by_list.channels[("L_armJoint", "FLEX")].keys
    assert not ch.packed
    t = ch.keys[5].time
    by_arrays.set_key("L_armJoint", "FLEX", t, 0.25)  # an edit of the list is what counts now
    assert by_arrays.compile(hum.skeleton).sample(np.array([t]))[0][0, 0] == pytest.approx(0.25)
    assert by_arrays != by_list


def test_written_xml_is_the_same_and_reads_back_equal(hum, tmp_path):
    by_list, by_arrays = _actions(hum, "repeat")
    by_list.save(tmp_path / "list.xml")
    by_arrays.save(tmp_path / "arrays.xml")
    assert (tmp_path / "arrays.xml").read_bytes() == (tmp_path / "list.xml").read_bytes()
    assert all(c.packed for c in by_arrays.channels.values())
    back = varteng.load_action(tmp_path / "arrays.xml", hum)
    assert back == by_arrays
    assert by_arrays.numframes == by_list.numframes and by_arrays.length == by_list.length


def test_copy_shares_nothing_editable(hum):
    _, by_arrays = _actions(hum, "once")
    c = by_arrays.copy()
    assert c == by_arrays
    c.delete_key("R_legJoint", "FLEX", c.keys("R_legJoint", "FLEX")[3].time)
    assert c != by_arrays and by_arrays.channels[("R_legJoint", "FLEX")].packed


@pytest.mark.parametrize("times, values, kw, match", [
    ([0.0, 0.5, 0.5], [0.1, 0.2, 0.3], {}, "increase"),
    ([0.0, math.nan], [0.1, 0.2], {}, "finite"),
    ([-1.0, 0.5], [0.1, 0.2], {}, "finite"),
    ([0.0, 0.5], [0.1, 1.2], {}, r"outside \[0, 1\]"),
    ([0.0, 0.5], [0.1], {}, "as many values"),
    ([0.0, 0.5], [0.1, 0.2], {"wobble": [1.0, 2.0]}, "unknown key parameter"),
    ([0.0, 0.5], [0.1, 0.2], {"in_slope": [1.0, math.inf]}, "not finite"),
    ([0.0, 0.5], [0.1, 0.2], {"interpolation": "wiggly"}, "unknown interpolation"),
])
def test_bad_arrays_are_refused(times, values, kw, match):
    interpolation = kw.pop("interpolation", None)
    with pytest.raises(VartengError, match=match):
        Channel.from_arrays(times, values, interpolation, **kw)


def test_importers_retarget_and_reduce_build_no_keys(hum, tmp_path):
    path = tmp_path / "walk.bvh"
    synth.write_cmu_walk(path, seconds=1.0, fps=60.0)
    sc = varteng.load_scene(path, scale=synth.CMU_UNIT)
    act = varteng.load_action(path, sc, scale=synth.CMU_UNIT)
    assert act.channels and all(c.packed for c in act.channels.values())
    out = retarget(sc, act, hum)
    assert all(c.packed for c in out.channels.values())
    assert all(c.packed for c in act.reduce(sc, 0.01).channels.values())
    assert all(c.packed for c in act.channels.values())  # retarget and reduce only read it


def test_bulk_root_keys_equal_one_by_one():
    t = np.array([0.0, 0.25, 1.5])
    p = np.array([[0.0, 1.0, 2.0], [3.0, -4.0, 5.0], [1e-3, 0.0, 0.0]])
    q = np.array([[0.0, 0.0, 0.0, 2.0], [0.1, 0.2, 0.3, 0.9], [0.0, 0.0, 0.0, 1.0]])
    ref = [RootKey(float(a), tuple(b), tuple(c)) for a, b, c in zip(t, p, q, strict=True)]
    assert curves.root_keys(t, p, q) == ref
    assert curves.root_keys(t, p) == [RootKey(float(a), tuple(b)) for a, b in zip(t, p, strict=True)]
    with pytest.raises(VartengError, match="norm is 0"):
        curves.root_keys(t, p, np.zeros((3, 4)))
    with pytest.raises(VartengError, match="finite"):
        curves.root_keys(t, np.full((3, 3), math.inf))


def test_array_times_are_snapped_to_the_grid_as_keys_are():
    t = [0.0, 1.0 / 120.0, 0.1 * 3, 2.0000004]
    ch = Channel.from_arrays(t, [0.5] * 4)
    assert ch.times.tolist() == [Key(x, 0.5).time for x in t] == [0.0, 0.008333, 0.3, 2.0]
    assert [k.time for k in curves.root_keys(np.array(t), np.zeros((4, 3)))] == ch.times.tolist()
    with pytest.raises(VartengError, match="increase"):  # two times on one grid point
        Channel.from_arrays([0.0, 1.0, 1.0000004], [0.5] * 3)


def test_array_actions_pickle_and_deepcopy(hum):
    import copy
    import pickle

    by_list, by_arrays = _actions(hum, "repeat")
    for again in (pickle.loads(pickle.dumps(by_arrays)), copy.deepcopy(by_arrays)):  # Ray, undo history
        assert again == by_list and all(c.packed for c in again.channels.values())


def test_channels_sharing_times_equal_one_by_one():
    """``Channel.many_from_arrays`` (an importer's channels of one animation) makes the channels
    ``from_arrays`` makes one at a time, and refuses a bad value in any of them."""
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.05, 0.2, 12)) - 0.05
    v = rng.uniform(0.0, 1.0, (4, 12))
    slope = rng.normal(size=(4, 12))
    slope[2] = math.nan  # channel 2 sets no slope
    many = Channel.many_from_arrays(t, v, "hermite", in_slope=slope, out_slope=-slope)
    one = [Channel.from_arrays(t, v[c], "hermite", in_slope=slope[c], out_slope=-slope[c]) for c in range(4)]
    assert many == one
    assert "in_slope" not in many[2].arrays().params and "in_slope" in many[1].arrays().params
    assert [k.value for k in many[3].keys] == v[3].tolist()
    v[1, 5] = 1.5
    with pytest.raises(VartengError, match=r"1\.5 is outside \[0, 1\]"):
        Channel.many_from_arrays(t, v)
