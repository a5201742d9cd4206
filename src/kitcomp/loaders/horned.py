"""OWL functional syntax and OWL/XML to RDF/XML, with py-horned-owl (a complete OWL 2 parser)."""

from __future__ import annotations

import re
from typing import Literal

from kitcomp.errors import LoadError

_HORNED: dict[str, Literal["ofn", "owx"]] = {"ofn": "ofn", "owlxml": "owx"}
_LABEL = {"ofn": "OWL functional syntax", "owlxml": "OWL/XML"}


def to_rdfxml(data: bytes, syntax: str, source: str) -> bytes:
    """The same ontology as RDF/XML text."""
    import pyhornedowl

    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise LoadError(f"not UTF-8 text (byte {e.start})", source) from None
    if syntax == "owlxml":
        _check_prefixes(data, source)
    try:
        onto = pyhornedowl.open_ontology_from_string(text, _HORNED[syntax])
        return onto.save_to_string("owl").encode("utf-8")
    except Exception as e:  # the parser raises ValueError or its own error kinds
        raise LoadError(_message(str(e), data, syntax), source) from None


def _message(text: str, data: bytes, syntax: str) -> str:
    """`line N: not valid ...: reason`, the line found from the parser's byte span."""
    text = " ".join(text.split())
    if syntax == "owlxml" and ("ParserError" in text or "EoF" in text):
        xml = _xml_error(data)
        if xml:
            return xml
    span = re.search(r"ByteSpan\((\d+)\.\.(\d+)\)", text)
    reason = re.search(r'Error\("([^"]*)"', text)
    detail = reason.group(1) if reason else text.removeprefix("Failed to open ontology: ")[:300]
    if span and detail == "undefined prefix":
        name = data[int(span.group(1)):int(span.group(2))].split(b":", 1)[0]
        detail = f"undefined prefix '{name.decode(errors='replace')}:'"
    line = data[: int(span.group(1))].count(b"\n") + 1 if span else 0
    where = f"line {line}: " if line else ""
    return f"{where}not valid {_LABEL[syntax]}: {detail}"


def _xml_error(data: bytes) -> str:
    """`line N: not valid OWL/XML: reason` when `data` is not well-formed XML ('' when it is).

    py-horned-owl's XML errors carry no position; expat (already checked safe: no external
    DTDs or entities, no nested entities) finds the line.
    """
    from xml.parsers import expat

    from kitcomp.loaders.owlready import xml_reason

    try:
        expat.ParserCreate().Parse(data, True)
    except expat.ExpatError as e:
        return f"line {e.lineno}: not valid OWL/XML: {xml_reason(expat.ErrorString(e.code))}"
    return ""


_PREFIX_DECL = re.compile(rb"<(?:owl:)?Prefix\b[^>]*\bname=[\"']([^\"']*)[\"']")
_PREFIX_USES = (
    re.compile(rb"abbreviatedIRI=[\"']([^\"':]*):"),
    re.compile(rb"<(?:owl:)?AbbreviatedIRI>\s*([^\s<:]*):"),
)


def _check_prefixes(data: bytes, source: str) -> None:
    """OWL/XML: every abbreviated IRI must use a declared Prefix (the parser would keep it raw)."""
    declared = set(_PREFIX_DECL.findall(data))
    for pattern in _PREFIX_USES:
        undefined = set(pattern.findall(data)) - declared
        if undefined:
            prefix = min(undefined)
            first = next(m for m in pattern.finditer(data) if m.group(1) == prefix)
            line = data[: first.start()].count(b"\n") + 1
            raise LoadError(
                f"line {line}: not valid OWL/XML: undefined prefix "
                f"'{prefix.decode(errors='replace')}:'",
                source,
            )
