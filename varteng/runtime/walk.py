"""The built-in walk: a cyclic keyframe action for the humanoid, 1.1 s a cycle.

Written as joint angles (degrees) at eight phases of the gait cycle, from the usual sagittal
gait curves, and converted to normalised positions with the target skeleton's own ranges, so it
plays on any body with the humanoid's joint names (VART-FORMATS §5). Phase 0 is the right heel
strike; the left leg is the same curve half a cycle later. The humanoid's axes make a positive
angle the anatomical motion named (tools/make_humanoid.py): thigh FLEX swings the leg forward,
knee (leg) FLEX bends it back, foot FLEX lifts the toes, arm FLEX swings the arm forward.

- thighs: +26° at heel strike to -10° at push-off; knees: a small bend on loading, ~58° in swing;
  ankles: plantar flexion at push-off, lifted toes in late stance;
- arms counter-swing (±12°): each arm is forward when the opposite thigh is (so arm FLEX is
  opposite to the same-side thigh's), elbows bent 15–25°;
- the chest twists ±4° with the arms, the belly sways ±2° over the stance leg, and the head
  counter-twists and nods a little, twice a cycle.

Interpolation is periodic Catmull-Rom (the last key closes the cycle), so the motion is smooth
across the loop.
"""

from __future__ import annotations

import math

import numpy as np

from ..scene.model import Scene
from .keyframe import Channel, Key, KeyframeAction, Marker, Settings

CYCLE = 1.1  # seconds
PHASES = 8

_c = [math.cos(2 * math.pi * i / PHASES) for i in range(PHASES)]
_s = [math.sin(2 * math.pi * i / PHASES) for i in range(PHASES)]
_c2 = [math.cos(4 * math.pi * i / PHASES) for i in range(PHASES)]


def _half(v: list[float]) -> list[float]:
    """The same curve half a cycle later (the other side)."""
    h = PHASES // 2
    return v[h:] + v[:h]


# degrees at phases 0, 1/8, ..., 7/8 of the cycle (right side; the left is _half of it)
_THIGH = [8 + 18 * c for c in _c]
_KNEE = [4.0, 15.0, 10.0, 6.0, 30.0, 55.0, 58.0, 25.0]
_FOOT = [0.0, -4.0, 4.0, 9.0, -5.0, -15.0, 0.0, 2.0]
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


def walk_action(scene: Scene | None = None) -> KeyframeAction:
    """A cyclic keyframe walk (``CYCLE`` = 1.1 s) for ``scene`` (default: the built-in humanoid),
    with markers ``right_heel_strike`` (0 s) and ``left_heel_strike`` (0.55 s). Raises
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
    return act
