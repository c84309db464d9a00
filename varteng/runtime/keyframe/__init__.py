"""Keyframe actions: the thesis' format (VART-FORMATS §3) as an editable model.

A :class:`KeyframeAction` holds what the author wrote: per DOF channel a sorted list of
:class:`Key` (time in seconds from the action's start, normalised position), interpolation
settings at action, joint, DOF and key level, the thesis' time control (action ``speed`` and
``duration``, per-DOF start ``delay`` and end ``advance``), a loop mode and named markers. Every
edit method validates first and changes nothing when it raises; it bumps the version of the
channels it touched, so the clip the player compiles from the edited action at the next tick
(``action.compile(skeleton, reuse=old_clip)``, a new immutable :class:`Clip`) recompiles only
those.

XML (``schemas/varteng-keyframe.xsd``; the thesis' DTD plus varteng's extensions, all optional)::

    <action action_name="wave" speed="1" cycle="true" numframes="3"
            [model=".."] [loop="once|repeat|ping-pong"] [duration="seconds"]>
      <interpolation type="catmull-rom" [min max tension continuity bias]/>   action default
      <track joint_name="L_armJoint" [dofID="FLEX"] [interpolation=".."]
             [tension continuity bias min max] [delay="s"] [advance="s"]/>    joint / DOF settings
      <marker name="contact" time="0.5"/>
      <frame time="0">
        [<root x="0" y="0" z="0" yaw="0" pitch="0" roll="0"/>]   the root transform (below)
        <joint joint_name="L_armJoint">
          [<interpolation type=".."/>]                   this joint's keys in this frame
          <dof dofID="FLEX" position="0.3" [interpolation=".."]
               [in_slope out_slope] [tension continuity bias]
               [in_dt in_dv out_dt out_dv]/>             one key (and its tangents)
        </joint>
      </frame> ...
    </action>

A key's ``interpolation`` is the type of the segment that leaves it. Resolution of every setting:
key → DOF track → joint track → action → default (``linear``; the sine ease is the default of
joint-mover files only, as V-ART's). Tangent parameters: ``hermite`` takes slopes per second
(``in_slope``, ``out_slope``; a missing one is the key's other slope, and with neither the
Catmull-Rom slope at that key, so hermite without slopes is a smooth spline); ``tcb`` takes
``tension``, ``continuity``, ``bias`` (default 0);
``bezier`` takes handles relative to the key in seconds and value (``out_dt``/``out_dv`` for the
segment after the key, ``in_dt``/``in_dv`` for the one before; defaults ±1/3 of the segment and
0: flat handles); ``range_sine`` takes ``min``/``max``, the sub-range of the ease (default 0, 1).
``numframes`` is written for the thesis' readers and checked on load (a mismatch is a warning:
the frames themselves are the truth).

**The root channel** (varteng's extension; :mod:`varteng.runtime.root`). A frame may key the
body's root transform with one ``<root>``: ``x y z`` in metres and ``yaw pitch roll`` in
**degrees** (never radians: ``"1.57rad"`` is refused, and so is anything beyond ±360°, since a key
is a rotation and 720° would silently mean 0°), the rotation being ``Ry(yaw) @ Rx(pitch) @
Rz(roll)`` — turn about +Y (from +Z towards +X), then tilt about the body's +X, then about its
+Z; every attribute defaults to 0. In V-ART terms it is a ``transform`` node placed above the
scene's root joint whose matrix the action animates: the sampled transform ``R(t)`` (position
linear between keys, rotation along the shortest arc) gives ``world = placement @ R(t) @
fk_world``, with ``fk_world`` the joints' world matrices as VART-FORMATS §1 defines them. Keys
at identity leave the body standing where it is. The keys are :class:`RootKey` (time, position,
quaternion ``x y z w``) in :attr:`KeyframeAction.root`. NaN, infinity, unknown units and root
keys on a scene without joints are errors naming file and line.

Positions outside [0, 1] are an error, not clamped: V-ART clamps every DOF move to [0, 1], so such a
file cannot mean what it says (it is most often radians written where a normalised position
belongs); naming the line is more useful than a silently flattened curve.
"""

from .clip import ChannelCode, Clip, Group, Packed, compile_channel, compile_keyframe
from .model import (
    KEY_PARAMS,
    LOOP_MODES,
    SETTING_PARAMS,
    Channel,
    Key,
    KeyframeAction,
    Marker,
    Settings,
    dof_id,
    parse_loop,
)
from .reader import read_keyframe
from .writer import write_keyframe_tree

__all__ = ["KEY_PARAMS", "LOOP_MODES", "SETTING_PARAMS", "Channel", "ChannelCode", "Clip", "Group", "Key",
           "KeyframeAction", "Marker", "Packed", "Settings", "compile_channel", "compile_keyframe", "dof_id",
           "parse_loop", "read_keyframe", "write_keyframe_tree"]
