"""The built-in walk: a cyclic keyframe action for the humanoid, 1.1 s a cycle.

Written as joint angles (degrees) at eight phases of the gait cycle, from the usual sagittal
gait curves, and converted to normalised positions with the target skeleton's own ranges, so it
plays on any body with the humanoid's joint names (VART-FORMATS §5). Phase 0 is the right heel
strike; the left leg is the same curve half a cycle later. The humanoid's axes make a positive
angle the anatomical motion named (tools/make_humanoid.py): thigh FLEX swings the leg forward,
knee (leg) FLEX bends it back, foot FLEX lifts the toes, arm FLEX swings the arm forward.

- thighs: +17° at heel strike to -9° at push-off; knees: a small bend on loading, 58–62° through
  swing; ankles: plantar flexion at push-off, lifted toes in late stance and in swing. The swing
  foot clears the stance foot by at least 1.7 cm until it comes down (its knee stays bent and its
  toes up through mid-swing), so the root extracted below follows one stance foot at a time and
  never moves back, and each stance is one foot contact;
- arms counter-swing (±12°): each arm is forward when the opposite thigh is (so arm FLEX is
  opposite to the same-side thigh's), elbows bent 15–25°;
- the chest twists ±4° with the arms, the belly sways ±2° over the stance leg, and the head
  counter-twists and nods a little, twice a cycle.

Interpolation is periodic Catmull-Rom (the last key closes the cycle), so the motion is smooth
across the loop.

**Root channel.** The walk travels: its root channel (:attr:`KeyframeAction.root`) is the root
motion extracted from its own legs (:class:`varteng.runtime.contacts.Extractor`, sampled at
480 Hz): forward (+Z) as fast as the stance foot goes back, so the foot on the floor stays put,
and up and down so that the lowest sole point is on the floor — the pelvis bobs. For the built-in
humanoid (1.75 m) that is about 1.28 m/s, 1.41 m a cycle. It is keyed every ``CYCLE /
ROOT_KEYS`` s (linear between keys); the cycle's last key is one stride ahead of its first, so a
looping walk keeps going (:mod:`varteng.runtime.root`). ``walk_action(scene, root=False)`` gives
the walk in place, as it was before it had a root channel.
"""

from __future__ import annotations

import math

import numpy as np

from ..scene.model import Scene
from .keyframe import Channel, Key, KeyframeAction, Marker, Settings
from .root import RootKey

CYCLE = 1.1  # seconds
PHASES = 8
# root keys a cycle (8.3 ms apart; 44 keys, 25 ms apart, let a stance foot slide 16 mm), plus the one
# closing it
ROOT_KEYS = 132
_ROOT_RATE = 480  # Hz at which the root motion is extracted from the legs
_SOFTNESS = 0.003  # m: the extractor's soft minimum over the soles (the hand-over between feet)

_c = [math.cos(2 * math.pi * i / PHASES) for i in range(PHASES)]
_s = [math.sin(2 * math.pi * i / PHASES) for i in range(PHASES)]
_c2 = [math.cos(4 * math.pi * i / PHASES) for i in range(PHASES)]


def _half(v: list[float]) -> list[float]:
    """The same curve half a cycle later (the other side)."""
    h = PHASES // 2
    return v[h:] + v[:h]


# degrees at phases 0, 1/8, ..., 7/8 of the cycle (right side; the left is _half of it)
_THIGH = [4 + 13 * c for c in _c]
_KNEE = [7.0, 15.0, 10.0, 6.0, 30.0, 60.0, 62.0, 58.0]
_FOOT = [0.0, -4.0, 4.0, 9.0, -5.0, -15.0, 10.0, 12.0]
_ARM_R = [-12 * c for c in _c]
_FOREARM_R = [20 + 5 * (-c) for c in _c]

CURVES: dict[tuple[str, str], list[float]] = {
    ("R_thighJoint", "FLEX"): _THIGH,
    ("L_thighJoint", "FLEX"): _half(_THIGH),
    ("R_legJoint", "FLEX"): _KNEE,
    ("L_legJoint", "FLEX"): _half(_KNEE),
    ("R_footJoint", "FLEX"): _FOOT,
    ("L_footJoint", "FLEX"): _half(_FOOT),
    ("R_armJoint", "FLEX"): _ARM_R,
    ("L_armJoint", "FLEX"): _half(_ARM_R),
    ("R_armJoint", "ADDUCT"): [-5.0] * PHASES,
    ("L_armJoint", "ADDUCT"): [-5.0] * PHASES,
    ("R_forearmJoint", "FLEX"): _FOREARM_R,
    ("L_forearmJoint", "FLEX"): _half(_FOREARM_R),
    ("chestJoint", "TWIST"): [-4 * c for c in _c],
    ("bellyJoint", "ADDUCT"): [2 * s for s in _s],
    ("headJoint", "TWIST"): [3 * c for c in _c],
    ("headJoint", "FLEX"): [3 + 1.5 * c for c in _c2],
}


def walk_action(scene: Scene | None = None, root: bool = True) -> KeyframeAction:
    """A cyclic keyframe walk (``CYCLE`` = 1.1 s) for ``scene`` (default: the built-in humanoid),
    with markers ``right_heel_strike`` (0 s) and ``left_heel_strike`` (0.55 s), and a root
    channel that moves the body forward (``root=False``: none, the walk stays in place). Raises
    :class:`~varteng.errors.UnknownNameError` if the scene lacks one of the humanoid's joints."""
    if scene is None:
        from ..scene import humanoid

        scene = humanoid()
    sk = scene.skeleton if isinstance(scene, Scene) else scene
    times = [CYCLE * i / PHASES for i in range(PHASES)] + [CYCLE]
    act = KeyframeAction(name="walk", speed=1.0, loop="repeat", duration=CYCLE,
                         settings=Settings(interpolation="catmull-rom"), skeleton=sk)
    for (joint, dof), deg in CURVES.items():
        d = sk.dof_index(joint, dof)


        ang = np.radians(np.asarray(deg + deg[:1], dtype=np.float64))
        span = sk.hi[d] - sk.lo[d]
        p = np.clip((ang - sk.lo[d]) / span, 0.0, 1.0) if span > 0 else np.zeros_like(ang)
        act.channels[(joint, dof)] = Channel([Key(t, float(v)) for t, v in zip(times, p, strict=True)])
    act.markers = [Marker("right_heel_strike", 0.0), Marker("left_heel_strike", CYCLE / 2)]
    if root:
        act.root = root_keys(act, sk)
    return act


def root_keys(act: KeyframeAction, sk) -> list[RootKey]:
    """The root channel of the in-place cycle ``act`` on skeleton ``sk``: the motion extracted
    from its feet (see the module doc), ``ROOT_KEYS`` + 1 keys over the cycle."""
    from .contacts import Extractor, Feet

    clip = act.compile(sk)
    n = int(round(CYCLE * _ROOT_RATE))
    t = np.arange(n + 1) * (CYCLE / n)
    vals, _ = clip.sample(t)  # (N, C) in the order of clip.dofs
    pose = np.tile(sk.rest_pose(), (t.size, 1))
    pose[:, clip.dofs] = vals
    ex = Extractor(sk, Feet(sk), softness=_SOFTNESS)
    pts = ex.feet.points_in(sk.forward(pose))
    d, lift = ex.step(pts[:-1], pts[1:])
    assert d is not None  # a previous point was given
    x = np.concatenate([[0.0], np.cumsum(d[:, 0])])
    z = np.concatenate([[0.0], np.cumsum(d[:, 1])])
    lift = np.concatenate([[-pts[0, ..., 1].min()], lift])
    kt = np.arange(ROOT_KEYS + 1) * (CYCLE / ROOT_KEYS)
    kt[-1] = CYCLE  # exactly the cycle's end
    # rounded to 1e-9 m: the extraction runs FK, whose last bits differ between the numpy path and
    # the kernel (fused multiply-adds), and the walk must be the same action on both
    xs, ys, zs = (np.round(np.interp(kt, t, v), 9) + 0.0 for v in (x, lift, z))
    return [RootKey(float(tk), (float(a), float(b), float(c))) for tk, a, b, c in zip(kt, xs, ys, zs, strict=True)]
