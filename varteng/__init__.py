"""varteng: articulated bodies in the V-ART tradition.

Load bodies (:func:`load_scene`, :func:`humanoid`) and actions, play them on a fixed-rate clock,
edit them live, solve IK and render with moderngl. See the README for a tour.

``import varteng`` is cheap: the names below come from their modules on first use (module
``__getattr__``), so numpy, lxml, numba and the runtime load only when a program touches them
and ``varteng --help`` starts fast.
"""

from __future__ import annotations

import importlib

from .errors import FileFormatError, RenderError, UnknownNameError, VartengError

__version__ = "0.1.0"

# public name -> the module that defines it (imported on first access)
_LAZY = {
    "Scene": "varteng.scene", "Skeleton": "varteng.scene", "humanoid": "varteng.scene",
    "load_scene": "varteng.scene", "save_scene": "varteng.scene",
    "Clock": "varteng.runtime", "Player": "varteng.runtime", "RootKey": "varteng.runtime",
    "load_action": "varteng.runtime", "walk_action": "varteng.runtime",
    "ik": "varteng.runtime.ik",
    "gltf": "varteng.interop.gltf",  # glTF 2.0 import and export (the [gltf] extra)
}

__all__ = [
    "FileFormatError", "RenderError", "Scene", "Skeleton", "UnknownNameError", "VartengError",
    "humanoid", "load_scene", "save_scene",
    "Clock", "Player", "RootKey", "load_action", "walk_action", "ik",
]

TYPE_CHECKING = False  # not typing's: importing typing alone costs a third of the budget
if TYPE_CHECKING:  # for type checkers and editors: the same names, eagerly
    from .runtime import Clock, Player, RootKey, ik, load_action, walk_action
    from .scene import Scene, Skeleton, humanoid, load_scene, save_scene


def __getattr__(name: str) -> object:
    mod = _LAZY.get(name)
    if mod is None:
        raise AttributeError(f"module 'varteng' has no attribute '{name}'")
    module = importlib.import_module(mod)
    value = module if mod.endswith("." + name) else getattr(module, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
