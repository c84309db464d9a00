"""The one exception family of varteng.

Every problem with user input ends as a :class:`VartengError` whose text names the file, the line
and what was wrong (``robot.xml:14: dof 'twistArm' has min 3.1 > max 1.0``); the CLI prints that
text and exits 1.
"""

from __future__ import annotations

import os


class VartengError(Exception):
    """Base of every error varteng raises for bad input or an impossible request.

    ``file`` and ``line`` locate the problem when it comes from a file (line numbers start at 1).
    """

    def __init__(self, message: str, file: str | os.PathLike[str] | None = None, line: int | None = None):
        self.message = message
        self.file = os.fspath(file) if file is not None else None
        self.line = line
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = ""
        if self.file is not None:
            where = f"{self.file}:{self.line}: " if self.line is not None else f"{self.file}: "
        elif self.line is not None:
            where = f"line {self.line}: "
        return f"{where}{self.message}"


class FileFormatError(VartengError):
    """A file is not well-formed XML, breaks its schema, or means something impossible."""


class UnknownNameError(VartengError, KeyError):
    """A joint, DOF id, action or marker name that does not exist."""

    def __str__(self) -> str:  # KeyError would quote the message
        return VartengError.__str__(self)


class RenderError(VartengError):
    """OpenGL is missing or refused something (no EGL, no display, a shader that does not compile)."""
