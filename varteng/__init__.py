"""varteng: articulated bodies in the V-ART tradition.

Load bodies (:func:`load_scene`, :func:`humanoid`) and actions, play them on a fixed-rate clock,
edit them live, solve IK and render with moderngl. See the README for a tour.
"""

from .errors import FileFormatError, RenderError, UnknownNameError, VartengError
from .runtime import Clock, Player, RootKey, ik, load_action, walk_action
from .scene import Scene, Skeleton, humanoid, load_scene, save_scene

__version__ = "0.1.0"

__all__ = [
    "FileFormatError", "RenderError", "Scene", "Skeleton", "UnknownNameError", "VartengError",
    "humanoid", "load_scene", "save_scene",
    "Clock", "Player", "RootKey", "load_action", "walk_action", "ik",
]
