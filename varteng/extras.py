"""Optional extras (pyproject ``[project.optional-dependencies]``): which command needs which.

A plain ``pip install varteng`` loads, plays, renders (offscreen and in a window), bakes and
converts; ``varteng edit`` and ``varteng plot`` need the ``editor`` extra (Dear ImGui through
imgui-bundle, and matplotlib). Without it they say ``install varteng[editor] for this command``
and exit 1 rather than end in a traceback: :func:`require` checks before a command starts, and
:func:`extra_for` lets the CLI name the extra of any module found missing later.
"""

from __future__ import annotations

import importlib.util

from .errors import VartengError

#: top-level module -> the extra that installs it
EXTRAS: dict[str, str] = {
    "imgui_bundle": "editor",
    "matplotlib": "editor",
}


def message(extra: str, module: str) -> str:
    return (f"install varteng[{extra}] for this command (pip install 'varteng[{extra}]'; "
            f"the module '{module}' is missing)")


def require(extra: str, *modules: str) -> None:
    """Raise :class:`VartengError` naming ``extra`` when one of ``modules`` is not installed."""
    for m in modules:
        try:
            found = importlib.util.find_spec(m) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            raise VartengError(message(extra, m))


def extra_for(e: ModuleNotFoundError) -> str | None:
    """The message for a missing module that an extra installs, or None."""
    top = (e.name or "").split(".")[0]
    extra = EXTRAS.get(top)
    return None if extra is None else message(extra, top)
