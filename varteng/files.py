"""Reading a file from a user: regular files only, a bounded read, and confinement to a folder.

Every reader of varteng (XML scenes and actions, OBJ meshes and their MTL files, glTF, BVH,
dataset TOML) goes through :func:`read_bytes_bounded`:

- the file is opened with ``O_NONBLOCK`` and checked with ``fstat`` on the open descriptor, so a
  FIFO never blocks, and a device (``/dev/zero``), FIFO, socket or directory is refused before
  a byte is read;
- at most ``limit + 1`` bytes are read (the size ``fstat`` gives is not trusted: a file that
  grows while it is read is still cut at the limit), and a file over ``limit`` is an error
  naming the file and the limit;
- with ``within=FOLDER`` the path, with its symlinks resolved, must lie inside ``FOLDER``
  (itself resolved): a scene's meshes stay in the scene's folder unless the caller opts out
  (``allow_outside=True``). The refusal is the same whether or not the file exists and never
  shows its contents, so an untrusted scene cannot use varteng to probe the file system.

Every failure is a :class:`~varteng.errors.FileFormatError` naming the file.
"""

from __future__ import annotations

import errno
import os
import stat

from .errors import FileFormatError

_CHUNK = 1 << 20
_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0)


def _size_text(n: int) -> str:
    if n >= 1 << 20:
        return f"{n / (1 << 20):.1f} MiB"
    if n >= 1 << 10:
        return f"{n / (1 << 10):.1f} KiB"
    return f"{n} bytes"


def is_within(path: str | os.PathLike[str], folder: str | os.PathLike[str]) -> bool:
    """Whether ``path`` with every symlink resolved lies inside ``folder`` (also resolved)."""
    real = os.path.realpath(os.fspath(path))
    base = os.path.realpath(os.fspath(folder))
    try:
        return os.path.commonpath([real, base]) == base
    except ValueError:  # different drives
        return False


def confine(path: str | os.PathLike[str], folder: str | os.PathLike[str], what: str = "file",
            shown: str | None = None, option: str = "allow_outside=True") -> None:
    """Raise :class:`FileFormatError` unless ``path`` lies inside ``folder`` (symlinks resolved).

    ``shown`` is the path as the user wrote it (the message names it and nothing else: not
    whether it exists, not what it holds); ``option`` names the opt-out."""
    if not is_within(path, folder):
        name = shown if shown is not None else os.fspath(path)
        raise FileFormatError(f"{what} '{name}' is outside the folder {os.fspath(folder) or '.'} "
                              f"(files are read only from there; {option} lifts this)")


def _open_error(e: OSError) -> str:
    if e.errno == errno.ENOENT:
        return "no such file"
    if e.errno == errno.EISDIR:
        return "is a directory, not a file"
    if e.errno == errno.ENAMETOOLONG:
        return "file name too long"
    if e.errno in (errno.EACCES, errno.EPERM):
        return "permission denied"
    if e.errno == errno.ENOTDIR:
        return "a part of the path is not a folder"
    if e.errno == errno.ELOOP:
        return "too many levels of symbolic links"
    return f"cannot open: {e.strerror or e}"


def read_bytes_bounded(path: str | os.PathLike[str], limit: int, *, within: str | os.PathLike[str] | None = None,
                       what: str = "file", shown: str | None = None,
                       option: str = "allow_outside=True") -> bytes:
    """The contents of the regular file ``path``, at most ``limit`` bytes.

    ``within``: a folder ``path`` must lie in (symlinks resolved; see :func:`confine`).
    ``what``/``shown``: how messages name the file (``"mesh file"``, the path as written).
    Raises :class:`FileFormatError` naming the file for a missing file, a directory, a device,
    FIFO or socket, an unreadable file, or one over ``limit`` bytes.
    """
    name = shown if shown is not None else os.fspath(path)
    if within is not None:
        confine(path, within, what, name, option)
    try:
        fd = os.open(os.fspath(path), _FLAGS)
    except OSError as e:
        raise FileFormatError(_open_error(e), name) from None
    except ValueError:  # an embedded NUL
        raise FileFormatError("the file name holds a NUL character", repr(name)) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise FileFormatError("is a directory, not a file", name)
        if not stat.S_ISREG(st.st_mode):
            raise FileFormatError("is not a regular file (a device, FIFO or socket is never read)", name)
        if st.st_size > limit:
            raise FileFormatError(f"file is {_size_text(st.st_size)}, more than the {_size_text(limit)} "
                                  f"allowed for {what}s", name)
        chunks: list[bytes] = []
        total = 0
        while total <= limit:
            try:
                b = os.read(fd, min(_CHUNK, limit + 1 - total))
            except BlockingIOError:  # pragma: no cover - regular files do not block
                continue
            if not b:
                break
            chunks.append(b)
            total += len(b)
        if total > limit:
            raise FileFormatError(f"file is more than the {_size_text(limit)} allowed for {what}s", name)
        return b"".join(chunks)
    except OSError as e:
        raise FileFormatError(f"cannot read: {e.strerror or e}", name) from None
    finally:
        os.close(fd)


def read_text_bounded(path: str | os.PathLike[str], limit: int, *, encoding: str = "utf-8",
                      errors: str = "replace", **kw) -> str:
    """:func:`read_bytes_bounded`, decoded (undecodable bytes replaced unless ``errors='strict'``,
    which makes them a :class:`FileFormatError`)."""
    data = read_bytes_bounded(path, limit, **kw)
    try:
        return data.decode(encoding, errors)
    except UnicodeDecodeError as e:
        shown = kw.get("shown") or os.fspath(path)
        raise FileFormatError(f"not {encoding} text (byte {e.start})", shown) from None

