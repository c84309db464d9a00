"""Both action formats: loading (with the real-file quirks), meaning, write-back, compiled clips
against the interpolant formulas, conversion, and bad input naming file and line."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import varteng
from varteng import VartengError
from varteng.runtime import (
    KeyframeAction,
    Settings,
    action_from_string,
    check_action,
    interp,
    load_action,
    to_joint_mover,
    to_keyframe,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "actions"


@pytest.fixture(scope="module")
def scene():
    return varteng.humanoid()


@pytest.fixture(scope="module")
def sk(scene):
    return scene.skeleton


def kf_xml(frames: str, head: str = "", attrs: str = 'speed="1" cycle="false"', n: int | None = None) -> str:
    count = frames.count("<frame") if n is None else n
    return f'<action action_name="t" {attrs} numframes="{count}">{head}{frames}</action>'


def frame(t, *dofs, joint="R_armJoint"):
    body = "".join(f'<dof dofID="{d}" position="{p}" {extra}/>' for d, p, extra in dofs)
    return f'<frame time="{t}"><joint joint_name="{joint}">{body}</joint></frame>'


def write(tmp_path, text, name="a.xml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def play_values(scene, action, dof, times, rate=100):
    """Pose value of ``dof`` at each tick count in ``times`` (a fresh player)."""
    p = varteng.Player(scene, rate=rate)
    p.play(action)
    out = []
    for n in times:
        p.step(n - p.tick)
        out.append(p.pose[dof])
    return np.array(out)


# -- keyframe: files and round trips ----------------------------------------------------------------

def test_example_keyframe_loads_and_round_trips(scene, tmp_path):
    a = load_action(EXAMPLES / "wave.xml", scene)
    assert isinstance(a, KeyframeAction) and a.numframes == 5 and a.length == 2.2
    assert a.joint_settings["R_forearmJoint"].interpolation == "tcb"
    assert a.channels[("R_handJoint", "FLEX")].settings.delay == 0.1
    assert [m.name for m in a.markers] == ["top"]
    out = tmp_path / "w.xml"
    a.save(out)
    b = load_action(out, scene)
    assert b == a
    b.save(tmp_path / "w2.xml")
    assert (tmp_path / "w2.xml").read_bytes() == out.read_bytes()


def test_round_trip_every_extension(scene, tmp_path, sk):
    a = KeyframeAction(name="all", speed=1.25, loop="ping-pong", duration=3.0,
                       settings=Settings(interpolation="tcb", tension=0.1, continuity=-0.2, bias=0.3),
                       skeleton=sk)
    a.add_key("L_armJoint", "FLEX", 0.0, 0.1, interpolation="hermite", out_slope=0.7)
    a.add_key("L_armJoint", "FLEX", 1.0 / 3.0, 0.9, in_slope=-0.2, interpolation="bezier", out_dt=0.2,
              out_dv=0.05)
    a.add_key("L_armJoint", "FLEX", 2.5, 0.4, in_dt=-0.4, in_dv=0.1)
    a.add_key("L_armJoint", "TWIST", 0.0, 0.5)
    a.add_key("L_armJoint", "TWIST", 2.0, 0.123456789012345, tension=0.5)
    a.set_interpolation("range_sine", "L_armJoint", "TWIST", min=0.1, max=0.9)
    a.set_interpolation("step", "L_armJoint")
    a.set_delay("L_armJoint", "TWIST", delay=0.25, advance=0.5)
    a.add_marker("hit", 1.5)
    p = tmp_path / "all.xml"
    a.save(p)
    b = load_action(p, scene)
    assert b == a
    assert b.channels[("L_armJoint", "TWIST")].keys[1].value == 0.123456789012345


def test_format_detected_by_content(scene):
    kf = action_from_string(kf_xml(frame(0, ("FLEX", 0.5, ""))), scene)
    assert kf.kind == "keyframe"
    jm = load_action(EXAMPLES / "arm_raise.xml", scene)
    assert jm.kind == "joint-mover"
    with pytest.raises(VartengError, match="keyframe action is required"):
        load_action(EXAMPLES / "arm_raise.xml", scene, require="keyframe")


def test_dof_absent_from_frame_is_not_keyed(scene, sk):
    xml = kf_xml(frame(0, ("FLEX", 0.2, ""), ("ADDUCT", 0.3, "")) + frame(1, ("ADDUCT", 0.9, ""))
                 + frame(2, ("FLEX", 0.6, ""), ("ADDUCT", 0.3, "")))
    a = action_from_string(xml, scene)
    assert [k.time for k in a.keys("R_armJoint", "FLEX")] == [0.0, 2.0]
    clip = a.compile(sk)
    vals, _ = clip.sample(np.array([1.0]))
    col = list(clip.dofs).index(sk.dof_index("R_armJoint", "FLEX"))
    assert vals[0, col] == pytest.approx(0.4)      # linear from 0.2 at 0 s to 0.6 at 2 s


# -- keyframe: every interpolation through the compiled clip ----------------------------------------

def _clip_curve(sk, a, joint="R_armJoint", dof="FLEX", ts=None):
    clip = a.compile(sk)
    col = list(clip.dofs).index(sk.dof_index(joint, dof))
    vals, _ = clip.sample(np.asarray(ts, dtype=float))
    return vals[:, col]


TS = np.linspace(0.0, 3.0, 61)


def _three_keys(sk, kind, per_key=None):
    per_key = per_key or {}
    a = KeyframeAction(name=kind, settings=Settings(interpolation=kind), skeleton=sk)
    for t, v in ((0.0, 0.2), (1.0, 0.8), (3.0, 0.5)):
        a.add_key("R_armJoint", "FLEX", t, v, **per_key.get(t, {}))
    return a


def _expect(ts, seg_fn):
    out = []
    for t in ts:
        if t < 1.0:
            out.append(seg_fn(0, t / 1.0))
        elif t < 3.0:
            out.append(seg_fn(1, (t - 1.0) / 2.0))
        else:
            out.append(0.5)
    return np.array(out)


KT = np.array([0.0, 1.0, 3.0])
KV = np.array([0.2, 0.8, 0.5])


@pytest.mark.parametrize("kind", ["step", "linear", "ease-in_ease-out"])
def test_simple_types(sk, kind):
    got = _clip_curve(sk, _three_keys(sk, kind), ts=TS)
    want = _expect(TS, lambda i, u: interp.evaluate(kind, u, KV[i], KV[i + 1]))
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_range_sine_with_range(sk):
    a = _three_keys(sk, "range_sine")
    a.set_interpolation("range_sine", min=0.2, max=0.7)
    got = _clip_curve(sk, a, ts=TS)
    def f(u):
        return 0.2 + 0.5 * (1 - math.cos(math.pi * u)) / 2

    want = _expect(TS, lambda i, u: KV[i] + (KV[i + 1] - KV[i]) * f(u))
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_hermite_explicit_slopes(sk):
    a = _three_keys(sk, "hermite", {0.0: {"out_slope": 1.5}, 1.0: {"in_slope": -0.5, "out_slope": 0.25},
                                      3.0: {"in_slope": 0.1}})
    got = _clip_curve(sk, a, ts=TS)
    slopes = [(1.5, -0.5), (0.25, 0.1)]
    dts = [1.0, 2.0]
    want = _expect(TS, lambda i, u: interp.hermite.value(u, KV[i], KV[i + 1], slopes[i][0] * dts[i],
                                                          slopes[i][1] * dts[i]))
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_catmull_rom_non_uniform(sk):
    got = _clip_curve(sk, _three_keys(sk, "catmull-rom"), ts=TS)
    m = [(0.8 - 0.2) / 1.0, (0.5 - 0.2) / 3.0, (0.5 - 0.8) / 2.0]
    dts = [1.0, 2.0]
    want = _expect(TS, lambda i, u: interp.hermite.value(u, KV[i], KV[i + 1], m[i] * dts[i],
                                                          m[i + 1] * dts[i]))
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_tcb_parameters_per_key(sk):
    a = _three_keys(sk, "tcb", {1.0: {"tension": 0.4, "continuity": 0.2, "bias": -0.3}})
    got = _clip_curve(sk, a, ts=TS)
    s_in, s_out = interp.tcb.tangents(KT, KV, [0, 0.4, 0], [0, 0.2, 0], [0, -0.3, 0])
    dts = [1.0, 2.0]
    want = _expect(TS, lambda i, u: interp.hermite.value(u, KV[i], KV[i + 1], s_out[i] * dts[i],
                                                          s_in[i + 1] * dts[i]))
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_bezier_handles_in_time_and_value(sk):
    a = _three_keys(sk, "bezier", {0.0: {"out_dt": 0.1, "out_dv": 0.3}, 1.0: {"in_dt": -0.6, "in_dv": 0.05}})
    got = _clip_curve(sk, a, ts=TS)
    segs = [(0.1, 0.2 + 0.3, 1 - 0.6, 0.8 + 0.05), (1 / 3, 0.8, 2 / 3, 0.5)]
    want = _expect(TS, lambda i, u: interp.bezier.value(u, KV[i], KV[i + 1], *segs[i]))
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_interpolation_resolution_order(sk):
    a = KeyframeAction(settings=Settings(interpolation="linear"), skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.0)
    a.add_key("R_armJoint", "FLEX", 1.0, 1.0)
    a.add_key("R_armJoint", "FLEX", 2.0, 0.0, interpolation="step")
    a.add_key("R_armJoint", "FLEX", 3.0, 1.0)
    a.set_interpolation("ease-in_ease-out", "R_armJoint")            # joint over action
    got = _clip_curve(sk, a, ts=[0.5, 2.5])
    assert got[0] == pytest.approx(0.5) and got[1] == 0.0            # ease at u=.5 is .5; key step holds
    a.set_interpolation("linear", "R_armJoint", "FLEX")              # dof over joint
    assert _clip_curve(sk, a, ts=[0.25])[0] == pytest.approx(0.25)


def test_batch_equals_one_by_one_all_types(sk):
    kinds = ["step", "linear", "ease-in_ease-out", "range_sine", "hermite", "catmull-rom", "tcb", "bezier"]
    a = KeyframeAction(loop="repeat", skeleton=sk)
    rng = np.random.default_rng(1)
    dofs = [n for n in sk.dof_names][:len(kinds) * 2]
    for i, name in enumerate(dofs):
        j, d = name.rsplit(".", 1)
        ts = np.sort(rng.uniform(0, 2, 5)) if i % 2 else np.linspace(0, 2, 5)
        for t in ts:
            a.add_key(j, d, float(t), float(rng.uniform()))
        a.set_interpolation(kinds[i % len(kinds)], j, d)
    a.set_delay(*dofs[3].rsplit(".", 1), delay=0.2, advance=0.3)
    clip = a.compile(sk)
    t = rng.uniform(0, 5, 200)           # above _SMALL_BATCH: the sorted path
    big, _ = clip.sample(t)
    for i in range(0, 200, 17):
        one, _ = clip.sample(t[i:i + 1])  # the gather path
        np.testing.assert_allclose(big[i], one[0], atol=1e-12)


# -- keyframe: time control ------------------------------------------------------------------------

def test_delay_and_advance_remap_the_channel(sk):
    a = KeyframeAction(skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.0)
    a.add_key("R_armJoint", "FLEX", 2.0, 1.0)
    a.set_delay("R_armJoint", "FLEX", delay=0.5, advance=0.5)
    got = _clip_curve(sk, a, ts=[0.25, 0.5, 1.0, 1.5, 1.75])
    np.testing.assert_allclose(got, [0.0, 0.0, 0.5, 1.0, 1.0], atol=1e-12)


def test_duration_and_speed(scene, sk):
    a = KeyframeAction(speed=2.0, duration=2.0, skeleton=sk)
    a.add_key("R_armJoint", "FLEX", 0.0, 0.0)
    a.add_key("R_armJoint", "FLEX", 1.0, 1.0)
    d = sk.dof_index("R_armJoint", "FLEX")
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(3)
    assert p.pose[d] == pytest.approx(0.6)      # speed 2: 0.6 s of action time after 0.3 s
    p.step(6)
    assert h.playing                            # duration 2 s of action time = 1 s at speed 2
    p.step(2)
    assert h.finished


# -- keyframe: bad input ------------------------------------------------------------------------------

@pytest.mark.parametrize("xml,match,line", [
    (kf_xml(frame(0, ("FLEX", 0.5, ""), joint="noSuchJoint")), "unknown joint 'noSuchJoint'", 1),
    (kf_xml(frame(0, ("WIGGLE", 0.5, ""))), "unknown DOF id 'WIGGLE'", 1),
    (kf_xml(frame(0, ("TWIST", 0.5, ""), joint="R_forearmJoint")), "has no DOF 'TWIST'", 1),
    (kf_xml(frame(1, ("FLEX", 0.5, "")) + "\n" + frame(0.5, ("FLEX", 0.5, ""))), "time order", 2),
    (kf_xml(frame(1, ("FLEX", 0.5, "")) + "\n" + frame(1, ("FLEX", 0.6, ""))), "duplicated frame", 2),
    (kf_xml(frame(0, ("FLEX", "NaN", ""))), "not a finite number", 1),
    (kf_xml(frame(0, ("FLEX", 1.5, ""))), r"outside \[0, 1\]", 1),
    (kf_xml(frame(0, ("FLEX", 0.5, 'interpolation="wobbly"'))), "unknown interpolation 'wobbly'", 1),
    (kf_xml(frame(0, ("FLEX", 0.5, ""))).replace('speed="1"', 'speed="fast"'), "schema", 1),
    ('<action action_name="t" speed="1" cycle="false" numframes="0"/>', "empty action", 1),
    (kf_xml(frame(0, ("FLEX", 0.5, ""))).replace("</action>", "<frame"), "malformed XML", 1),
    (kf_xml(frame(2, ("FLEX", 0.5, "")), attrs='speed="1" cycle="false" duration="1"'), "shorter than", 1),
])
def test_keyframe_errors_name_file_and_line(scene, tmp_path, xml, match, line):
    p = write(tmp_path, xml)
    with pytest.raises(VartengError, match=match) as e:
        load_action(p, scene)
    assert e.value.file == str(p) and e.value.line == line
    probs = check_action(p)
    assert probs and probs[0].file == str(p)


def test_numframes_mismatch_warns(scene):
    with pytest.warns(UserWarning, match="numframes"):
        action_from_string(kf_xml(frame(0, ("FLEX", 0.5, "")), n=4), scene)


def test_failed_load_leaves_player_untouched(scene, tmp_path):
    p = varteng.Player(scene)
    h = p.play(varteng.walk_action(scene))
    p.step(5)
    bad = write(tmp_path, kf_xml(frame(0, ("FLEX", 2, ""))))
    with pytest.raises(VartengError):
        p.play(bad)
    with pytest.raises(VartengError):
        h.replace(bad)
    assert p.handles == [h]
    p.step(5)
    assert {e.kind for e in p.poll_events()} <= {"marker"}
    assert h.action.name == "walk" and h.playing


# -- joint-mover -----------------------------------------------------------------------------------

def test_real_file_quirks_load(scene, tmp_path):
    a = load_action(EXAMPLES / "arm_raise.xml", scene)
    assert a.kind == "joint-mover" and not a.cycle and a.length == 2.0
    arm, fore1, fore2, head = a.movements
    assert arm.attribute_style and arm.interpolation == "ease-in_ease-out"
    assert fore1 == fore2 and fore1.interpolation == "linear"
    assert arm.dofs[0].keyframe == "0" and arm.dofs[2].dof == "ADDUCT" and arm.dofs[2].error.peak_time == 0.8
    assert head.dofs[0].noise.amplitude == 0.04
    out = tmp_path / "jm.xml"
    a.save(out)
    assert load_action(out, scene) == a


def jm_xml(moves: str, cycle="false", speed="1") -> str:
    return f'<action action_name="m" speed="{speed}" cycle="{cycle}">{moves}</action>'


def jm(joint, dur, interp_type, *dofs):
    body = "".join(f'<dof_movement dofID="{d}" initialTime="{a}" finalTime="{b}" finalPosition="{p}">{x}'
                   f'</dof_movement>' for d, a, b, p, x in dofs)
    return (f'<joint_movement joint_name="{joint}" duration="{dur}"><interpolation type="{interp_type}"/>'
            f'{body}</joint_movement>')


def test_relative_start_and_ease(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    a = action_from_string(jm_xml(jm("R_armJoint", 1.0, "ease-in_ease-out", ("FLEX", 0, 1, 0.9, ""))), scene)
    p = varteng.Player(scene, rate=10)
    pose = sk.rest_pose()
    pose[d] = 0.3
    p.set_pose(pose)
    p.play(a)
    vals = []
    for _ in range(10):
        p.step()
        vals.append(p.pose[d])
    want = [0.3 + 0.6 * (1 - math.cos(math.pi * k / 10)) / 2 for k in range(1, 11)]
    np.testing.assert_allclose(vals, want, atol=1e-12)
    assert vals[-1] == 0.9


def test_exact_target_at_coarse_steps(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    a = action_from_string(jm_xml(jm("R_armJoint", 1.0, "linear", ("FLEX", 0.1, 0.37, 0.777, ""),
                                     ("FLEX", 0.5, 0.52, 0.1, ""))), scene)
    p = varteng.Player(scene, rate=3)          # ticks at 0.333, 0.667: jumps over the second movement
    p.play(a)
    p.step(1)
    assert p.pose[d] != 0.777
    p.step(1)
    assert p.pose[d] == 0.1                     # both passed: the later one's exact target
    q = varteng.Player(scene, rate=4)
    q.play(a)
    q.step(2)                                   # 0.5 s: the first movement passed 0.37
    assert q.pose[d] == 0.777


def test_several_movements_per_dof_and_hold(scene, sk):
    d = sk.dof_index("R_legJoint", "FLEX")
    a = action_from_string(jm_xml(jm("R_legJoint", 2.0, "linear", ("FLEX", 0, 0.25, 0.5, ""),
                                     ("FLEX", 0.5, 1.0, 0.2, ""))), scene)
    got = play_values(scene, a, d, [25, 50, 75, 100, 150, 200, 250], rate=100)
    start = sk.rest[d]
    np.testing.assert_allclose(got[:3], [start + (0.5 - start) * 0.5, 0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(got[3:], [0.5, 0.5 + (0.2 - 0.5) * 0.5, 0.2, 0.2], atol=1e-12)


def test_speed_and_cycle(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    a = action_from_string(jm_xml(jm("R_armJoint", 2.0, "linear", ("FLEX", 0, 0.5, 0.8, ""),
                                     ("FLEX", 0.5, 1.0, 0.4, "")), cycle="true", speed="2"), scene)
    p = varteng.Player(scene, rate=10)
    h = p.play(a)
    p.step(5)                 # 0.5 s at speed 2: the end of the first movement
    assert p.pose[d] == 0.8
    p.step(5)
    assert p.pose[d] == 0.4
    p.step(3)                 # second cycle: from the current 0.4 towards 0.8
    assert p.pose[d] == pytest.approx(0.4 + 0.4 * 0.6)
    assert h.playing and [e.kind for e in p.poll_events()] == ["loop"]


def test_error_offset_and_overshoot(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    err = '<error overshoot="0.2" offset="0.05" peak_time="0.5"/>'
    a = action_from_string(jm_xml(jm("R_armJoint", 1.0, "linear", ("FLEX", 0, 1, 0.6, err))), scene)
    start = sk.rest[d]
    got = play_values(scene, a, d, [25, 50, 75, 100, 120], rate=100)
    goal = 0.65
    top = goal + 0.2 * (goal - start)
    assert got[0] == pytest.approx(start + (top - start) * 0.5)
    assert got[1] == pytest.approx(top)
    assert got[2] == pytest.approx(top + (goal - top) * 0.5)
    assert got[3] == goal and got[4] == goal


def test_noise_seeded_bounded_and_zero_at_ends(scene, sk):
    d = sk.dof_index("headJoint", "TWIST")
    noise = '<noise amplitude="0.1" length="0.2"/>'
    a = action_from_string(jm_xml(jm("headJoint", 1.0, "linear", ("TWIST", 0, 1, 0.5, noise))), scene)

    def run(seed):
        p = varteng.Player(scene, rate=100, seed=seed)
        p.play(a)
        out = []
        for _ in range(100):
            p.step()
            out.append(p.pose[d])
        return np.array(out)

    a0, a1, b = run(0), run(0), run(1)
    assert a0.tobytes() == a1.tobytes()
    assert not np.allclose(a0, b)
    start = sk.rest[d]
    lin = start + (0.5 - start) * np.arange(1, 101) / 100
    dev = a0 - lin
    assert np.abs(dev).max() <= 0.05 + 1e-12 and np.abs(dev).max() > 0.005
    assert a0[-1] == 0.5 and abs(dev[0]) < 0.01


def test_inactive_movement_does_not_claim(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    hi = action_from_string(jm_xml(jm("R_armJoint", 1.0, "linear", ("FLEX", 0.5, 1.0, 0.9, ""))), scene)
    lo = KeyframeAction(skeleton=sk)
    lo.add_key("R_armJoint", "FLEX", 0.0, 0.2)
    lo.add_key("R_armJoint", "FLEX", 5.0, 0.2)
    p = varteng.Player(scene, rate=10)
    p.play(hi, priority=5)
    p.play(lo, priority=1)
    p.step(3)
    assert p.pose[d] == 0.2                # priority 5 is not active yet: priority 1 writes
    p.step(7)
    assert p.pose[d] == 0.9


@pytest.mark.parametrize("moves,match", [
    (jm("R_armJoint", 1, "linear", ("FLEX", 0.6, 0.4, 0.5, "")), "before initialTime"),
    (jm("R_armJoint", 1, "linear", ("FLEX", 0.0, 1.4, 0.5, "")), r"outside \[0, 1\]"),
    (jm("R_armJoint", 1, "linear", ("FLEX", -0.1, 0.5, 0.5, "")), r"outside \[0, 1\]"),
    (jm("R_armJoint", 1, "linear", ("FLEX", 0.0, 0.5, 1.5, "")), "finalPosition"),
    (jm("R_armJoint", 1, "linear", ("FLEX", 0.0, 0.5, "NaN", "")), "finite"),
    (jm("R_armJoint", 1, "hermite", ("FLEX", 0.0, 0.5, 0.5, "")), "not one of V-ART's"),
    (jm("nobody", 1, "linear", ("FLEX", 0.0, 0.5, 0.5, "")), "unknown joint 'nobody'"),
    (jm("R_legJoint", 1, "linear", ("TWIST", 0.0, 0.5, 0.5, "")), "has no DOF 'TWIST'"),
    (jm("R_armJoint", 0, "linear", ("FLEX", 0.0, 0.5, 0.5, "")), "duration"),
])
def test_joint_mover_errors(scene, tmp_path, moves, match):
    p = write(tmp_path, "<?xml version='1.0'?>\n" + jm_xml("\n" + moves))
    with pytest.raises(VartengError, match=match) as e:
        load_action(p, scene)
    assert e.value.file == str(p) and e.value.line == 3
    assert check_action(p)


def test_check_action_good_files():
    assert check_action(EXAMPLES / "wave.xml") == []
    assert check_action(EXAMPLES / "arm_raise.xml") == []


def test_cli_validate_uses_check_action(tmp_path):
    from varteng.cli import main

    bad = write(tmp_path, kf_xml(frame(0, ("FLEX", 0.5, ""), joint="ghost")))
    assert main(["validate", str(EXAMPLES / "wave.xml")]) == 0
    assert main(["validate", str(bad)]) == 1


# -- conversion ---------------------------------------------------------------------------------------

def test_joint_mover_to_keyframe_plays_the_same(scene, sk):
    a = load_action(EXAMPLES / "arm_raise.xml", scene)
    with pytest.warns(UserWarning, match="noise"):
        kf = to_keyframe(a, scene)
    a.movements = [m for m in a.movements if m.joint != "headJoint"]  # noise is not keyable
    del kf.channels[("headJoint", "TWIST")]
    for rate in (60, 7):
        p1, p2 = varteng.Player(scene, rate=rate), varteng.Player(scene, rate=rate)
        p1.play(a)
        p2.play(kf)
        for _ in range(int(2.3 * rate)):
            p1.step()
            p2.step()
            np.testing.assert_allclose(p1.pose, p2.pose, atol=1e-12)


def test_keyframe_to_joint_mover_plays_the_same(scene, sk, tmp_path):
    a = KeyframeAction(name="kj", loop="repeat", settings=Settings(interpolation="ease-in_ease-out"),
                       skeleton=sk)
    for t, v in ((0, 0.2), (0.4, 0.7), (1.0, 0.3), (1.5, 0.3)):
        a.add_key("L_armJoint", "FLEX", t, v)
    for t, v in ((0, 0.5), (0.8, 0.1), (1.5, 0.5)):
        a.add_key("L_legJoint", "FLEX", t, v, interpolation="linear")
    a.set_key("L_legJoint", "FLEX", 0.8, interpolation="step")
    j = to_joint_mover(a)
    j.save(tmp_path / "j.xml")
    j = load_action(tmp_path / "j.xml", scene)
    p1, p2 = varteng.Player(scene, rate=30), varteng.Player(scene, rate=30)
    p1.play(a)
    p2.play(j)
    for _ in range(100):
        p1.step()
        p2.step()
        np.testing.assert_allclose(p1.pose, p2.pose, atol=1e-12)


def test_keyframe_to_joint_mover_refuses_what_it_cannot_say(sk):
    a = KeyframeAction(settings=Settings(interpolation="catmull-rom"), skeleton=sk)
    a.add_key("L_armJoint", "FLEX", 0, 0.2)
    a.add_key("L_armJoint", "FLEX", 1, 0.4)
    with pytest.raises(VartengError, match="catmull-rom segment"):
        to_joint_mover(a)
    with pytest.raises(VartengError, match="not 0"):
        b = KeyframeAction(skeleton=sk)
        b.add_key("L_armJoint", "FLEX", 0.5, 0.2)
        to_joint_mover(b)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = KeyframeAction(skeleton=sk)
        c.add_key("L_armJoint", "FLEX", 0, 0.2)
        c.add_key("L_armJoint", "FLEX", 1, 0.3)
        assert to_joint_mover(c).length == 1


def test_names_checked_at_play_time_keep_file_and_line(scene, tmp_path):
    p = write(tmp_path, kf_xml("\n" + frame(0, ("FLEX", 0.5, ""), joint="ghostJoint")))
    a = load_action(p)                     # no scene: names are not checked yet
    player = varteng.Player(scene)
    with pytest.raises(VartengError, match="ghostJoint") as e:
        player.play(a)
    assert e.value.file == str(p) and e.value.line == 2 and player.handles == []
    q = write(tmp_path, "<?xml version='1.0'?>\n" + jm_xml("\n" + jm("ghostJoint", 1, "linear",
                                                                    ("FLEX", 0, 1, 0.5, ""))), "jm.xml")
    with pytest.raises(VartengError, match="ghostJoint") as e:
        player.play(load_action(q))
    assert e.value.file == str(q) and e.value.line == 3


def test_joint_mover_edit_while_playing(scene, sk):
    d = sk.dof_index("R_armJoint", "FLEX")
    a = action_from_string(jm_xml(jm("R_armJoint", 2.0, "linear", ("FLEX", 0, 1, 0.9, ""))), scene)
    p = varteng.Player(scene, rate=10)
    p.play(a)
    p.step(10)
    mid = p.pose[d]
    from varteng.runtime import DofMovement
    a.movements[0].dofs.append(DofMovement("ADDUCT", 0.5, 1.0, 0.1))
    a.movements[0].dofs[0].target = 0.3
    a.touch()
    p.step(10)
    assert p.pose[d] == 0.3 and mid != 0.3
    assert p.pose[sk.dof_index("R_armJoint", "ADDUCT")] == 0.1


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.xml")), ids=lambda p: p.name)
def test_every_example_loads_plays_and_round_trips(scene, tmp_path, path):
    a = load_action(path, scene)
    out = tmp_path / path.name
    a.save(out)
    assert load_action(out, scene) == a
    p = varteng.Player(scene, rate=30)
    p.play(a)
    p.step(30)
    assert np.all((p.pose >= 0) & (p.pose <= 1))


def test_walk_example_file_is_the_built_in_walk(scene):
    assert load_action(EXAMPLES / "walk.xml", scene) == varteng.walk_action(scene)


def test_cyclic_vpat_style_joint_mover(scene, sk):
    a = load_action(EXAMPLES / "nod.xml", scene)
    assert a.cycle and a.movements[0].overshoot == 0.15 and a.movements[2].attribute_style
    d = sk.dof_index("headJoint", "FLEX")
    p = varteng.Player(scene, rate=50)
    p.play(a)
    vals = []
    for _ in range(160):
        p.step()
        vals.append(p.pose[d])
    vals = np.array(vals)
    assert vals.max() > 0.65                      # the overshoot passes the target
    assert vals[63] == pytest.approx(0.4545)      # back down at 0.8 × 1.6 s, in both cycles
    assert vals[143] == pytest.approx(0.4545)


def test_round_trip_is_exact_for_random_actions(sk, tmp_path):
    from hypothesis import given, settings
    from hypothesis import strategies as st

    kinds = list(interp.TYPES)
    finite = st.floats(-10, 10, allow_nan=False)
    names = sk.dof_names

    # key times on a 1 ms grid: a file's frames are at least varteng.limits.MIN_INTERVAL apart
    times = st.integers(0, 50_000).map(lambda i: i / 1000)

    @settings(max_examples=40, deadline=None)
    @given(st.lists(st.tuples(st.sampled_from(names), times, st.floats(0, 1),
                              st.sampled_from(kinds + [None]), st.one_of(st.none(), finite)),
                    min_size=1, max_size=30),
           st.sampled_from(["once", "repeat", "ping-pong"]), st.floats(0.01, 100))
    def check(keys, loop, speed):
        a = KeyframeAction(name="h", speed=speed, loop=loop, skeleton=sk)
        for name, t, v, kind, slope in keys:
            j, d = name.rsplit(".", 1)
            if any(k.time == t for k in a.keys(j, d)):
                continue
            a.add_key(j, d, t, v, interpolation=kind, out_slope=slope, tension=slope and slope / 10)
        out = tmp_path / "h.xml"
        a.save(out)
        b = load_action(out, sk)
        assert b == a
        clip_a, clip_b = a.compile(sk), b.compile(sk)
        t = np.linspace(0, 60, 97)
        assert clip_a.sample(t)[0].tobytes() == clip_b.sample(t)[0].tobytes()

    check()
