"""Turtle (and other rdflib syntaxes) to N-Triples, with rdflib."""

from __future__ import annotations

import re

from kitcomp.errors import LoadError
from kitcomp.loaders.sniff import place


def to_ntriples(data: bytes, source: str) -> bytes:
    """The same triples as N-Triples text."""
    import rdflib

    graph = rdflib.Graph()
    try:
        graph.parse(data=data, format="turtle")
    except Exception as e:  # rdflib raises many kinds (BadSyntax, ValueError, ...)
        raise LoadError(_turtle_message(e, data), source) from None
    text = graph.serialize(format="nt", encoding="utf-8")
    return text if isinstance(text, bytes) else text.encode()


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
