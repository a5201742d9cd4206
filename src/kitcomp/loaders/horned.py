"""OWL functional syntax and OWL/XML to RDF/XML, with py-horned-owl (a complete OWL 2 parser)."""

from __future__ import annotations

import re
from typing import Literal

from kitcomp.errors import LoadError, warn
from kitcomp.loaders.sniff import expand_entities, place, utf8_text

_HORNED: dict[str, Literal["ofn", "owx"]] = {"ofn": "ofn", "owlxml": "owx"}
_LABEL = {"ofn": "OWL functional syntax", "owlxml": "OWL/XML"}


def to_rdfxml(data: bytes, syntax: str, source: str) -> bytes:
    """The same ontology as RDF/XML text."""
    import pyhornedowl

    if syntax == "owlxml":
        data = expand_entities(data)  # py-horned-owl reads no DTD
    text = utf8_text(data, source)
    if syntax == "owlxml":
        malformed = _xml_error(data)  # py-horned-owl can loop forever on XML cut short
        if malformed:
            raise LoadError(malformed, source)
        _check_prefixes(data, source)
        _check_curies(data, source)
    else:
        text = tolerate_ofn_quirks(text, source)
    try:
        onto = pyhornedowl.open_ontology_from_string(text, _HORNED[syntax])
        return onto.save_to_string("owl").encode("utf-8")
    except Exception as e:  # the parser raises ValueError or its own error kinds
        raise LoadError(_message(str(e), data, syntax), source) from None
    except BaseException as e:  # a panic of the Rust reader (pyo3's PanicException)
        if type(e).__name__ != "PanicException":
            raise
        raise LoadError(f"not valid {_LABEL[syntax]}: py-horned-owl's reader failed on it",
                        source) from None


#: An IRI attribute whose part before the first ':' holds a non-ASCII character: py-horned-owl
#: takes it for a prefix and panics cutting it inside the character (no IRI scheme has one).
_ODD_CURIE = re.compile(rb'IRI="([^":]*[\x80-\xff][^":]*):')


def _check_curies(data: bytes, source: str) -> None:
    odd = _ODD_CURIE.search(data)
    if odd is not None:
        prefix = odd.group(1).decode("utf-8", errors="replace")
        raise LoadError(f"{place(data, odd.start(1))}: not valid OWL/XML: the IRI prefix "
                        f"{prefix!r} holds a character that is not ASCII (py-horned-owl "
                        "cannot read it)", source)


def _message(text: str, data: bytes, syntax: str) -> str:
    """`line N, column C: not valid ...: reason`, the place found from the parser's position."""
    text = " ".join(text.split())
    if syntax == "owlxml" and ("ParserError" in text or "EoF" in text):
        xml = _xml_error(data)
        if xml:
            return xml
    grammar = _grammar_error(text, data)
    if grammar:
        return f"{grammar[0]}: not valid {_LABEL[syntax]}: {grammar[1]}"
    span = re.search(r"Byte(?:Span\((\d+)\.\.(\d+)|Position\((\d+))\)", text)
    reason = re.search(r'Error\("([^"]*)"', text)
    detail = reason.group(1) if reason else "the parser stopped here"
    start = int(span.group(1) or span.group(3)) if span else -1
    if span and span.group(2) and detail == "undefined prefix":
        name = data[start:int(span.group(2))].split(b":", 1)[0]
        detail = f"undefined prefix '{name.decode(errors='replace')}:'"
    where = f"{place(data, start)}: " if span else ""
    return f"{where}not valid {_LABEL[syntax]}: {detail[:1].lower()}{detail[1:300]}"


#: The OWL functional syntax grammar's rule names, as a modeller would say them.
_RULES = {"OntologyDocument": "'Prefix(' or 'Ontology('", "OntologyAxiom": "an axiom",
          "EOI": "the end of the file", "IRI": "an IRI", "PrefixDeclaration": "'Prefix('",
          "Import": "'Import('"}


def _grammar_error(text: str, data: bytes) -> tuple[str, str] | None:
    """(place, reason) of an OWL functional syntax grammar error, or None when not one."""
    found = re.search(r"positives: \[([^\]]*)\].*?location: Pos\((\d+)\)", text)
    if not found:
        return None
    offset = int(found.group(2))
    rules = [r.strip() for r in found.group(1).split(",") if r.strip()]
    words = " or ".join(_RULES.get(r, _article(re.sub(r"(?<!^)(?=[A-Z])", " ", r).lower()))
                        for r in rules) or "something else"
    rest = data[offset:].split(b"\n", 1)[0].strip()
    if offset >= len(data.rstrip()):
        return place(data, offset), f"expected {words}, but the file ends (is it cut short?)"
    shown = rest[:24].decode("utf-8", errors="replace")
    return place(data, offset), f"expected {words}, found '{shown}'"


def _article(words: str) -> str:
    return ("an " if words[:1] in "aeiou" else "a ") + words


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


_OFN_PREFIX = re.compile(r"Prefix\(\s*([^\s:()]*):=\s*<([^>]*)>\s*\)")


def tolerate_ofn_quirks(text: str, source: str) -> str:
    """OWL functional syntax as NIST's tools write it, made valid, with one warning line.

    Lines that start with `//` (outside a string literal) are comments in those files, which the
    OWL 2 grammar does not allow; a prefix declared more than once means its last declaration
    (as the OWL API reads it). Both are blanked to spaces of the same length, so the parser's
    byte positions, and the lines errors name, stay those of the file.
    """
    lines = text.splitlines(keepends=True)
    skipped = 0
    in_string = False
    for i, line in enumerate(lines):
        if not in_string and line.lstrip().startswith("//"):
            lines[i] = _blank(line)
            skipped += 1
            continue
        in_string = _ends_in_string(line, in_string)
    text = "".join(lines)
    declared = list(_OFN_PREFIX.finditer(text))
    last = {m.group(1): m for m in declared}
    repeated = sorted({m.group(1) for m in declared if last[m.group(1)] is not m})
    for m in reversed(declared):
        if last[m.group(1)] is not m:
            text = text[:m.start()] + _blank(m.group(0)) + text[m.end():]
    notes = []
    if skipped:
        notes.append(f"{skipped} '//' comment lines skipped (OWL functional syntax has no '//' "
                     "comments)")
    if repeated:
        shown = ", ".join(f"'{p}:' (the last, <{last[p].group(2)}>, is used)" for p in repeated)
        notes.append(f"prefix declared more than once: {shown}")
    if notes:
        warn("; ".join(notes), source)
    return text


def _blank(text: str) -> str:
    """Spaces of the same UTF-8 length as `text`, its line ends kept."""
    return "".join(c if c in "\r\n" else " " * len(c.encode("utf-8")) for c in text)


def _ends_in_string(line: str, in_string: bool) -> bool:
    """Whether a string literal is still open at the end of `line` (OFN: "...", IRIs <...>,
    `#` comments to the end of the line)."""
    i, n, in_iri = 0, len(line), False
    while i < n:
        c = line[i]
        if in_string:
            if c == "\\":
                i += 1
            elif c == '"':
                in_string = False
        elif in_iri:
            in_iri = c != ">"
        elif c == '"':
            in_string = True
        elif c == "<":
            in_iri = True
        elif c == "#":
            break
        i += 1
    return in_string
