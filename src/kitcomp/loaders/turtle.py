"""Turtle (and other rdflib syntaxes) to N-Triples, with rdflib."""

from __future__ import annotations

import re

from kitcomp.errors import LoadError


def to_ntriples(data: bytes, source: str) -> bytes:
    """The same triples as N-Triples text."""
    import rdflib

    graph = rdflib.Graph()
    try:
        graph.parse(data=data, format="turtle")
    except Exception as e:  # rdflib raises many kinds (BadSyntax, ValueError, ...)
        raise LoadError(_turtle_message(e), source) from None
    text = graph.serialize(format="nt", encoding="utf-8")
    return text if isinstance(text, bytes) else text.encode()


def _turtle_message(error: Exception) -> str:
    text = _one_line(error)
    line = re.search(r"at line (\d+)", text)
    reason = re.search(r"Bad syntax \((.*?)\) at \^", text)
    detail = reason.group(1) if reason else text
    return f"{'line ' + line.group(1) + ': ' if line else ''}not valid Turtle: {detail}"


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
