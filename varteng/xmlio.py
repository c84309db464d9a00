"""The one hardened XML parser varteng reads every file with, and helpers for typed attributes.

No network, no entity expansion, no DTD loading (real V-ART files name DTDs that are not there:
the ``DOCTYPE`` is kept as text and never resolved), and a bounded size.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from lxml import etree

from .errors import FileFormatError
from .files import read_bytes_bounded
from .limits import MAX_XML_BYTES, MAX_XML_TAGS, range_text

MAX_BYTES = MAX_XML_BYTES  # no body or action file is anywhere near this (varteng.limits)


def _parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
        remove_blank_text=False,
    )


def parse_bytes(data: bytes, file: str | os.PathLike[str]) -> etree._Element:
    """Parse ``data`` (the contents of ``file``) and return the root element.

    Raises :class:`FileFormatError` naming the file and line for malformed XML, an empty file, a
    file over :data:`MAX_BYTES` or with more than ``MAX_XML_TAGS`` ``<`` characters (counted before
    the parser runs, so no tree of millions of elements is ever built), or any entity declaration
    (entity expansion is refused, not just left unexpanded, so that a billion-laughs file is an
    error rather than a silent mess).
    """
    file = os.fspath(file)
    if len(data) > MAX_BYTES:
        raise FileFormatError(f"file is {len(data)} bytes, more than the {MAX_BYTES} allowed", file)
    if not data.strip():
        raise FileFormatError("file is empty", file)
    tags = data.count(b"<")
    if tags > MAX_XML_TAGS:
        raise FileFormatError(f"file has {tags} tags, more than the {MAX_XML_TAGS} allowed "
                              "(varteng.limits.MAX_XML_TAGS)", file)
    try:
        tree = etree.fromstring(data, _parser(), base_url=None).getroottree()
    except etree.XMLSyntaxError as e:
        line = e.lineno if e.lineno else None
        msg = e.msg or str(e)
        # lxml appends "(<string>, line N)": the location is ours to print
        msg = msg.split(" (<string>, line")[0].split(", line ")[0]
        raise FileFormatError(f"malformed XML: {msg}", file, line) from None
    dt = tree.docinfo.internalDTD
    if dt is not None:
        for decl in dt.iterentities():
            raise FileFormatError(
                f"entity declaration '{decl.name}' refused (varteng never expands entities)", file,
                getattr(decl, "sourceline", None) or 1)
    root = tree.getroot()
    for el in root.iter(etree.Entity):  # filtered in C: no Python object per element
        if isinstance(el, etree._Entity):  # noqa: SLF001 - lxml's entity class has no public name
            raise FileFormatError(f"entity reference '&{el.name};' refused", file, el.sourceline)
    return root


def parse_file(path: str | os.PathLike[str]) -> etree._Element:
    """Read (:func:`varteng.files.read_bytes_bounded`: a regular file, at most :data:`MAX_BYTES`)
    and parse the file at ``path``; a missing, unreadable or oversized file, a device or a FIFO
    is a :class:`FileFormatError` naming it."""
    data = read_bytes_bounded(path, MAX_BYTES, what="XML file")
    return parse_bytes(data, path)


def elements(el: etree._Element) -> list[etree._Element]:
    """Element children of ``el`` (comments, processing instructions and text skipped)."""
    return [c for c in el if isinstance(c.tag, str)]


class Attrs:
    """Typed, located access to an element's attributes; every failure names file and line."""

    __slots__ = ("el", "file")

    def __init__(self, el: etree._Element, file: str):
        self.el = el
        self.file = file

    def error(self, message: str) -> FileFormatError:
        return FileFormatError(message, self.file, self.el.sourceline)

    def has(self, name: str) -> bool:
        return self._raw(name) is not None

    def _raw(self, name: str) -> str | None:
        v = self.el.get(name)
        if v is None:
            # real files write `type = "obj"`; lxml already accepts that. Attribute names are
            # matched exactly as V-ART writes them.
            return None
        return v

    def str(self, name: str, default: str | None = None) -> str:
        v = self._raw(name)
        if v is None:
            if default is None:
                raise self.error(f"<{self.el.tag}> needs the attribute '{name}'")
            return default
        return v.strip()

    def float(self, name: str, default: float | None = None, finite: bool = True,
              lo: float | None = None, hi: float | None = None) -> float:
        """The attribute ``name`` as a number: finite (unless ``finite=False``) and within
        ``[lo, hi]`` when given (:mod:`varteng.limits`); any failure names file and line."""
        v = self._raw(name)
        if v is None:
            if default is None:
                raise self.error(f"<{self.el.tag}> needs the attribute '{name}'")
            return default
        try:
            f = float(v.strip())
        except ValueError:
            raise self.error(f"<{self.el.tag}> {name}='{v}' is not a number") from None
        if finite and not math.isfinite(f):
            raise self.error(f"<{self.el.tag}> {name}='{v}' is not a finite number")
        if (lo is not None and f < lo) or (hi is not None and f > hi):
            raise self.error(f"<{self.el.tag}> {name}='{v.strip()}' must be {range_text(lo, hi)}")
        return f

    def bool(self, name: str, default: bool | None = None) -> bool:
        v = self._raw(name)
        if v is None:
            if default is None:
                raise self.error(f"<{self.el.tag}> needs the attribute '{name}'")
            return default
        s = v.strip().lower()
        if s in ("true", "1", "yes"):
            return True
        if s in ("false", "0", "no"):
            return False
        raise self.error(f"<{self.el.tag}> {name}='{v}' is not true or false")

    def xyz(self, names: tuple[str, str, str] = ("x", "y", "z"),
            bound: float | None = None) -> tuple[float, float, float]:
        """Three numbers; ``bound``: each within ``[-bound, bound]``."""
        lo = -bound if bound is not None else None
        return (self.float(names[0], lo=lo, hi=bound), self.float(names[1], lo=lo, hi=bound),
                self.float(names[2], lo=lo, hi=bound))


def fmt(x: float) -> str:
    """Shortest text that reads back to exactly ``x`` (round trips are exact)."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def write_tree(root: etree._Element, path: str | os.PathLike[str]) -> None:
    """Write ``root`` to ``path`` pretty-printed, atomically (a temp file renamed over the target)."""
    path = Path(path)
    etree.indent(root, space="  ")
    data = etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise FileFormatError(f"cannot write: {e.strerror}", path) from None
