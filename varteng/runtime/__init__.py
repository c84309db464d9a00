"""Time and motion: editable actions in V-ART's joint-mover format and the thesis' keyframe
format, interpolants, compiled clips, the fixed-rate clock, the player/mixer with live edits,
and the built-in walk. Knows nothing of OpenGL.

    >>> import varteng
    >>> scene = varteng.humanoid()
    >>> p = varteng.Player(scene, rate=60)
    >>> h = p.play(varteng.walk_action(scene))
    >>> p.step(60)                  # one second
    >>> p.pose.shape, p.world.shape
    ((36,), (16, 4, 4))
"""

from .action import action_from_string, check_action, detect_format, load_action
from .clip import Clip, loop_time
from .clock import Clock
from .jointmover import (
    DofMovement,
    JointMovement,
    JointMoverAction,
    JointMoverClip,
    MoveError,
    Noise,
    to_joint_mover,
    to_keyframe,
)
from .keyframe import Channel, Key, KeyframeAction, Marker, Settings
from .player import Event, Handle, Player
from .root import RootKey
from .walk import walk_action

__all__ = [
    "Channel", "Clip", "Clock", "DofMovement", "Event", "Handle", "JointMovement", "JointMoverAction",
    "JointMoverClip", "Key", "KeyframeAction", "Marker", "MoveError", "Noise", "Player", "RootKey", "Settings",
    "action_from_string", "check_action", "detect_format", "load_action", "loop_time", "to_joint_mover",
    "to_keyframe", "walk_action",
]
