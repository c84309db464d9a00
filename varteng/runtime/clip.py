"""Compiled clips (the keyframe one lives in :mod:`varteng.runtime.keyframe.clip`, the
joint-mover one in :mod:`varteng.runtime.jointmover.clip`); :func:`loop_time` maps action time
into an action."""

from .keyframe.clip import ChannelCode, Clip, compile_channel, compile_keyframe
from .looping import loop_time

__all__ = ["ChannelCode", "Clip", "compile_channel", "compile_keyframe", "loop_time"]
