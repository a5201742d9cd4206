"""Turtle to N-Triples, with rdflib; and the check that an N-Triples file is what its grammar
says, line by line, before owlready2's parser (which skips or mangles a malformed line without a
word) reads it."""

from __future__ import annotations

import logging
import re
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.depth import MAX_DEPTH, deepest_line
from kitcomp.loaders.sniff import place

#: Python frames rdflib's Turtle parser takes per level of nesting (8 for `[ :p [ :p ...`,
#: measured), with room to spare: a file the depth scan lets through is read whole.
FRAMES_PER_LEVEL = 12


def to_ntriples(data: bytes, source: str) -> bytes:
    """The same triples as N-Triples text; a literal that is not of its datatype is an error
    naming its subject and property (rdflib would only log it, with a traceback)."""
    import rdflib

    graph = rdflib.Graph()
    quiet = _Quiet()
    term_log = logging.getLogger("rdflib.term")
    term_log.addFilter(quiet)
    try:
        with _room_to_recurse():
            graph.parse(data=data, format="turtle")
    except Exception as e:  # rdflib raises many kinds (BadSyntax, ValueError, ...)
        raise LoadError(_turtle_message(e, data), source) from None
    finally:
        term_log.removeFilter(quiet)
    if quiet.dropped:
        _check_literals(graph, source)
    text = graph.serialize(format="nt", encoding="utf-8")
    return text if isinstance(text, bytes) else text.encode()


@contextmanager
def _room_to_recurse() -> Iterator[None]:
    """Python's recursion limit raised for rdflib's recursive descent parser, so that Turtle
    nested up to MAX_DEPTH levels (what loaders.depth lets through) is read, not refused."""
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(limit + FRAMES_PER_LEVEL * MAX_DEPTH)
    try:
        yield
    finally:
        sys.setrecursionlimit(limit)


class _Quiet(logging.Filter):
    """Drops rdflib's log records of literals it cannot convert, counting them."""

    def __init__(self) -> None:
        super().__init__()
        self.dropped = 0

    def filter(self, record: logging.LogRecord) -> bool:
        self.dropped += 1
        return False


def _check_literals(graph: Any, source: str) -> None:
    """LoadError for the first (in sorted order) literal not of its datatype."""
    from rdflib import Literal

    bad = sorted((str(s), str(p), str(o), str(o.datatype)) for s, p, o in graph
                 if isinstance(o, Literal) and o.ill_typed)
    if bad:
        subject, prop, value, datatype = bad[0]
        name = re.split(r"[#/]", prop)[-1] or prop
        kind = re.split(r"[#/]", datatype)[-1] or datatype
        raise LoadError(f"<{subject}>: {name} value {value!r} is not a valid xsd:{kind}", source)


def _turtle_message(error: Exception, data: bytes) -> str:
    """`line L, column C: not valid Turtle: reason`, placed from the parser's offset."""
    why, offset, text = getattr(error, "_why", None), getattr(error, "_i", None), None
    if isinstance(why, str) and isinstance(offset, int):  # rdflib's BadSyntax
        text = getattr(error, "_str", data)
        text = text if isinstance(text, bytes) else data
        offset = offset if 0 <= offset < len(text) else len(text)
        ends = "" if text[offset:].strip() else " (the file ends here: is it cut short?)"
        return f"{place(text, offset)}: not valid Turtle: {why}{ends}"
    if isinstance(error, RecursionError):  # deeper than the room made for it
        return (f"line {deepest_line(data, 'turtle')}: not valid Turtle: nested too deeply for "
                "rdflib's Turtle parser")
    if isinstance(error, (IndexError, AssertionError)):  # the parser ran past the end
        said = _one_line(error).split(" at ^", 1)[0]
        detail = f"{said[:1].lower()}{said[1:]}; " if isinstance(error, AssertionError) else ""
        return (f"{place(data, len(data.rstrip()))}: not valid Turtle: {detail}the file ends "
                "inside a statement (is it cut short?)")
    message = _one_line(error)
    line = re.search(r"at line (\d+)", message)
    return f"{'line ' + line.group(1) + ': ' if line else ''}not valid Turtle: {message}"


def _one_line(error: Exception) -> str:
    return " ".join(str(error).split())[:300]


# The N-Triples grammar (W3C RDF 1.1 N-Triples), each repetition unrolled so that the whole
# file is checked by one regular-expression search: about 0.3 s for 23 MB (160,000 triples).
_ESCAPE = rb"\\(?:u[0-9A-Fa-f]{4}|U[0-9A-Fa-f]{8})"
_IRI_CHAR = rb'[^\x00-\x20<>"{}|^`\\]'
_IRI = rb"<" + _IRI_CHAR + rb"*(?:" + _ESCAPE + _IRI_CHAR + rb"*)*>"
_BLANK = rb"_:[A-Za-z0-9_:\x80-\xff](?:[A-Za-z0-9_:.\-\x80-\xff]*[A-Za-z0-9_:\-\x80-\xff])?"
_STRING_CHAR = rb'[^"\\\n\r]'
_STRING = (rb'"' + _STRING_CHAR + rb"*(?:\\(?:[tbnrf\"'\\]|u[0-9A-Fa-f]{4}|U[0-9A-Fa-f]{8})"
           + _STRING_CHAR + rb'*)*"')
_LITERAL = _STRING + rb"(?:\^\^" + _IRI + rb"|@[a-zA-Z]+(?:-[a-zA-Z0-9]+)*)?"
_WS = rb"[ \t]*"
_TRIPLE = (rb"(?:" + _IRI + rb"|" + _BLANK + rb")" + _WS + _IRI + _WS + rb"(?:" + _IRI + rb"|"
           + _BLANK + rb"|" + _LITERAL + rb")" + _WS + rb"\.")
_LINE = _WS + rb"(?:" + _TRIPLE + _WS + rb")?(?:#[^\r\n]*)?\r?"
_NOT_A_LINE = re.compile(rb"(?m)^(?!" + _LINE + rb"$)")
#: The parts of a triple in order: what each may be, and what to say when it is not.
_PARTS = (
    (re.compile(rb"(?:" + _IRI + rb"|" + _BLANK + rb")"), "a subject (an <IRI> or a _:blank node)"),
    (re.compile(_IRI), "a predicate (an <IRI>)"),
    (re.compile(rb"(?:" + _IRI + rb"|" + _BLANK + rb"|" + _LITERAL + rb")"),
     'an object (an <IRI>, a _:blank node or a "literal")'),
    (re.compile(rb"\."), "'.' ending the triple"),
    (re.compile(rb"(?:#[^\r\n]*)?\r?$"), "the end of the line (one triple per line)"),
)


def check_ntriples(data: bytes, source: str) -> None:
    """LoadError naming the line and column of the first line of `data` that is not an
    N-Triples triple, a comment or blank (owlready2's parser would read it as something else)."""
    bad = _NOT_A_LINE.search(data)
    if bad is None:
        return
    start = bad.start()
    end = data.find(b"\n", start)
    line = data[start:end if end >= 0 else len(data)]
    at, expected = 0, "a triple"  # if every part reads, the line differs in another way
    for pattern, part in _PARTS:
        at += len(line[at:]) - len(line[at:].lstrip(b" \t"))
        found = pattern.match(line, at)
        if found is None:
            expected = part
            break
        at = found.end()
    else:
        at = 0
    said = _said(line[at:])
    raise LoadError(f"{place(data, start + at)}: not valid N-Triples: expected {expected}, "
                    f"found {said}", source)


def _said(rest: bytes) -> str:
    """What stands where the grammar wanted something else, for the message."""
    text = rest.decode("utf-8", errors="replace").strip()
    if not text:
        return "the end of the line"
    if text.startswith('"') and '"' not in text[1:]:
        return "a string that is not closed on its line"
    return repr(text[:40] + ("..." if len(text) > 40 else ""))
