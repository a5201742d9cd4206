"""Turtle (and other rdflib syntaxes) to N-Triples, with rdflib."""

from __future__ import annotations

import logging
import re
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.sniff import place


def to_ntriples(data: bytes, source: str) -> bytes:
    """The same triples as N-Triples text; a literal that is not of its datatype is an error
    naming its subject and property (rdflib would only log it, with a traceback)."""
    import rdflib

    graph = rdflib.Graph()
    quiet = _Quiet()
    term_log = logging.getLogger("rdflib.term")
    term_log.addFilter(quiet)
    try:
        graph.parse(data=data, format="turtle")
    except Exception as e:  # rdflib raises many kinds (BadSyntax, ValueError, ...)
        raise LoadError(_turtle_message(e, data), source) from None
    finally:
        term_log.removeFilter(quiet)
    if quiet.dropped:
        _check_literals(graph, source)
    text = graph.serialize(format="nt", encoding="utf-8")
    return text if isinstance(text, bytes) else text.encode()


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


def explain_ntriples(data: bytes) -> str:
    """rdflib's account of what is wrong with an N-Triples text ('' if it finds nothing)."""
    import rdflib

    try:
        rdflib.Graph().parse(data=data, format="nt")
    except Exception as e:  # rdflib's parse errors carry the line
        return f"not valid N-Triples: {_one_line(e)}"
    return ""
