"""Watching a file with watchdog and loading it again when it changes (hot reload).

:class:`FileWatcher` watches one file's folder (so an atomic rename over the file, a delete and a
re-create are all seen), waits until the file has been quiet for ``settle`` seconds (an editor's
save is several writes), loads it **in the watcher's thread** with the caller's ``load`` function
and queues the outcome. The owner — the :class:`~varteng.runtime.player.Player`, at a tick
boundary — takes the outcomes with :meth:`FileWatcher.poll`; nothing else crosses threads.
A load that fails (half-written, truncated or invalid file) is queued as an error and never
replaces anything: the caller keeps what it had.
"""

from __future__ import annotations

import hashlib
import os
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from watchdog.events import FileSystemEvent, FileSystemEventHandler
from watchdog.observers import Observer

from ..errors import VartengError


@dataclass
class Reload:
    """One outcome of a change of the watched file: ``value`` (what ``load`` returned) or
    ``error`` (the :class:`VartengError` it raised), ``changed_at`` (monotonic seconds of the
    first file event of this change) and ``loaded_at`` (when loading finished)."""

    path: Path
    value: Any = None
    error: VartengError | None = None
    changed_at: float = 0.0
    loaded_at: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


class _Handler(FileSystemEventHandler):
    """Calls ``touch(kind)`` for each file-system event about the file at absolute path ``target``."""

    def __init__(self, target: str, touch: Callable[[str], None]):
        self.target = target
        self.touch = touch

    def on_any_event(self, event: FileSystemEvent) -> None:
        if event.is_directory or event.event_type in ("opened", "closed_no_write"):
            return
        paths = [event.src_path, getattr(event, "dest_path", "") or ""]
        if any(p and os.path.abspath(os.fsdecode(p)) == self.target for p in paths):
            self.touch(event.event_type)


class FileWatcher:
    """Watch ``path``; after each change that settles, call ``load(path)`` and queue a :class:`Reload`.

    ``settle`` (seconds) is how long the file must be quiet before it is read; ``on_reload``, if
    given, is called in the watcher's thread after each outcome is queued (e.g. to wake a loop).
    Identical content is not loaded twice. Use as a context manager or call :meth:`close`.
    """

    def __init__(self, path: str | os.PathLike[str], load: Callable[[Path], Any], settle: float = 0.01,
                 on_reload: Callable[[Reload], None] | None = None):
        self.path = Path(path)
        self._target = os.path.abspath(self.path)
        self._load = load
        self.settle = float(settle)
        self._on_reload = on_reload
        self._lock = threading.Lock()
        self._wake = threading.Condition(self._lock)
        self._due: float | None = None
        self._first_event: float = 0.0
        self._results: list[Reload] = []
        self._closed = False
        self._digest = self._hash()
        self._observer = Observer()
        self._observer.schedule(_Handler(self._target, self._touch), str(self.path.parent.resolve()), recursive=False)
        self._observer.daemon = True
        self._observer.start()
        self._thread = threading.Thread(target=self._run, name=f"varteng-watch {self.path.name}", daemon=True)
        self._thread.start()

    def _hash(self) -> bytes | None:
        try:
            return hashlib.blake2b(self.path.read_bytes(), digest_size=16).digest()
        except OSError:
            return None

    def _touch(self, kind: str) -> None:
        now = time.monotonic()
        with self._wake:
            if self._due is None:
                self._first_event = now
            self._due = now + self.settle
            self._wake.notify()

    def _run(self) -> None:
        while True:
            with self._wake:
                while not self._closed and (self._due is None or time.monotonic() < self._due):
                    timeout = None if self._due is None else max(0.0, self._due - time.monotonic())
                    self._wake.wait(timeout)
                if self._closed:
                    return
                self._due = None
                changed_at = self._first_event
            try:
                self._reload(changed_at)
            except Exception as e:  # noqa: BLE001 - the watcher never dies: report, wait for the next save
                r = Reload(self.path, error=VartengError(f"reload failed: {type(e).__name__}: {e}", self.path),
                           changed_at=changed_at, loaded_at=time.monotonic())
                with self._lock:
                    self._results.append(r)

    def _reload(self, changed_at: float) -> None:
        if not self.path.exists():
            r = Reload(self.path, error=VartengError("file was deleted; keeping what was loaded", self.path),
                       changed_at=changed_at, loaded_at=time.monotonic())
            self._digest = None
        else:
            digest = self._hash()
            if digest is not None and digest == self._digest:
                return  # touched but unchanged (or a duplicate event): nothing to do
            try:
                value = self._load(self.path)
            except VartengError as e:
                r = Reload(self.path, error=e, changed_at=changed_at, loaded_at=time.monotonic())
            except Exception as e:  # noqa: BLE001 - a loader bug must not kill the watcher thread
                r = Reload(self.path, error=VartengError(f"cannot load: {type(e).__name__}: {e}", self.path),
                           changed_at=changed_at, loaded_at=time.monotonic())
            else:
                self._digest = digest
                r = Reload(self.path, value=value, changed_at=changed_at, loaded_at=time.monotonic())
        with self._lock:
            self._results.append(r)
        if self._on_reload is not None:
            self._on_reload(r)

    def poll(self) -> list[Reload]:
        """Outcomes queued since the last call, oldest first (called by the owner's thread)."""
        with self._lock:
            out, self._results = self._results, []
        return out

    def wait(self, timeout: float = 2.0) -> list[Reload]:
        """Block until at least one outcome is queued or ``timeout`` seconds pass; then :meth:`poll`."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                if self._results:
                    break
            time.sleep(0.001)
        return self.poll()

    def close(self) -> None:
        with self._wake:
            self._closed = True
            self._wake.notify()
        self._observer.stop()
        self._observer.join(timeout=2)
        self._thread.join(timeout=2)

    def __enter__(self) -> FileWatcher:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def watch_handle(player, handle, path: str | os.PathLike[str], crossfade: float = 0.1) -> FileWatcher:
    """Hot reload for one playing action (what ``Player.play(path, watch=True)`` sets up).

    Each valid change of ``path`` is loaded and compiled against the player's scene in the
    watcher's thread, then swapped in at the next tick boundary with a ``crossfade`` (seconds, 0
    allowed) by :meth:`Handle.replace`, and a ``reload`` event is posted. An invalid, truncated or
    deleted file posts ``reload_failed`` (``detail`` is the :class:`VartengError`), logs a
    warning, and leaves the playing action as it was."""
    import logging

    from .action import load_action

    log = logging.getLogger("varteng.reload")
    def load(p: Path):
        return load_action(p, player.scene)

    def on_reload(r: Reload) -> None:
        if r.ok:
            # compiled by replace() here, in the watcher's thread; the event is posted by the
            # swap itself, at the tick boundary: whoever sees it sees the new action in effect
            name = getattr(r.value, "name", None)
            try:
                handle.replace(r.value, crossfade=crossfade,
                               on_swap=lambda p: p.post_event("reload", handle, name, r))
                return
            except VartengError as e:
                r.error, r.value = e, None
            except Exception as e:  # noqa: BLE001 - a compile bug must not end hot reload
                r.error, r.value = VartengError(f"cannot compile: {type(e).__name__}: {e}", r.path), None
        if not r.ok:
            log.warning("hot reload failed, keeping the playing action: %s", r.error)
            player.post_event("reload_failed", handle, None, r.error)

    return FileWatcher(path, load, on_reload=on_reload)
