"""XML Schema checks with lxml against the files in ``schemas/`` (loaded once each)."""

from __future__ import annotations

from functools import cache

from lxml import etree

from .errors import FileFormatError
from .resources import schema_dir


@cache
def _schema(name: str) -> etree.XMLSchema:
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    doc = etree.parse(str(schema_dir() / name), parser)
    return etree.XMLSchema(doc)


def schema_errors(root: etree._Element, name: str, file: str) -> list[FileFormatError]:
    """Schema violations of the tree under ``root`` as located errors (empty when valid)."""
    sch = _schema(name)
    if sch.validate(root.getroottree()):
        return []
    out = []
    for e in sch.error_log:
        msg = e.message
        # lxml names elements as "Element 'dof'": keep the message, drop the namespace noise
        out.append(FileFormatError(f"schema: {msg}", file, e.line or None))
    return out
