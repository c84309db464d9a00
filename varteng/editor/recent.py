"""The editor's list of recently opened files, kept in a small JSON file.

The list lives in ``$VARTENG_CONFIG`` if set, else ``$XDG_CONFIG_HOME/varteng/recent.json``, else
``~/.config/varteng/recent.json``; a missing or unreadable list is an empty one (never an error:
it is a convenience), and files that no longer exist are dropped when it is read.
"""

from __future__ import annotations

import json
import os
from pathlib import Path


def default_path() -> Path:
    """Where the recent-files list is kept (see the module doc)."""
    if os.environ.get("VARTENG_CONFIG"):
        return Path(os.environ["VARTENG_CONFIG"]) / "recent.json"
    base = os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config"
    return Path(base) / "varteng" / "recent.json"


class RecentFiles:
    """Most recent first, at most ``limit`` paths (absolute), stored at ``path`` (None: in memory)."""

    def __init__(self, path: Path | str | None = None, limit: int = 10):
        self.path = Path(path) if path is not None else None
        self.limit = int(limit)
        self.items: list[Path] = []
        self._read()

    def _read(self) -> None:
        if self.path is None:
            return
        try:
            data = json.loads(self.path.read_text())
            items = [Path(p) for p in data.get("recent", []) if isinstance(p, str)]
        except (OSError, ValueError, AttributeError):
            items = []
        self.items = [p for p in items if p.is_file()][: self.limit]

    def add(self, path: Path | str) -> None:
        """Put ``path`` first (and save the list; a list that cannot be written stays in memory)."""
        p = Path(path).resolve()
        self.items = [p] + [q for q in self.items if q != p]
        del self.items[self.limit:]
        if self.path is None:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_text(json.dumps({"recent": [str(q) for q in self.items]}, indent=1))
        except OSError:
            pass

    def __iter__(self):
        return iter(list(self.items))

    def __len__(self) -> int:
        return len(self.items)
