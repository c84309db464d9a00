"""The interactive editor: a command layer (:class:`Editor`, every edit undoable and applied live to
the playing action) under a Dear ImGui interface (:mod:`varteng.editor.app`, imported only when a
window or a screenshot is drawn)."""

from .commands import Editor, KeyRef, Prompt
from .history import History
from .recent import RecentFiles

__all__ = ["Editor", "History", "KeyRef", "Prompt", "RecentFiles"]
