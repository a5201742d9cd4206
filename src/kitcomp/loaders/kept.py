"""Triples kept from an earlier read of the same file text (kitcomp.kept), so that reading it
again (the shipped ontologies on every run, a cell planned again) costs a look-up instead of a
conversion and a parse, and imports neither py-horned-owl nor owlready2.

Kept in marshal's format (strings, numbers, tuples: nothing that runs), for the syntaxes whose
readers never warn (a warning is said on every read), under the file's bytes, its syntax and
the blank-node prefix.
"""

from __future__ import annotations

import marshal

from kitcomp import kept as store
from kitcomp.loaders.graph import Lit, Triple

#: The syntaxes whose triples are kept (as detected in the file, before any conversion).
KEPT_SYNTAXES = frozenset({"rdfxml", "owlxml", "ntriples"})
_FORMAT = "triples-1"
#: kitcomp's modules and the libraries whose code decides a file's triples, and the checks the
#: text passed before it was parsed (a kept text is not checked again).
_CODE = (("kept.py", "loaders/kept.py", "loaders/registry.py", "loaders/owlready.py",
          "loaders/horned.py", "loaders/graph.py", "loaders/sniff.py", "loaders/depth.py",
          "loaders/turtle.py"),
         ("owlready2", "owlready2_optimized", "pyhornedowl"))


def _key(data: bytes, syntax: str, blank_prefix: str) -> str | None:
    if syntax not in KEPT_SYNTAXES:
        return None
    return store.key_of(store.code_of(*_CODE), _FORMAT, syntax, blank_prefix, data)


def kept(data: bytes, syntax: str, blank_prefix: str) -> list[Triple] | None:
    """The triples an earlier read of `data` kept, or None."""
    key = _key(data, syntax, blank_prefix)
    found = store.kept("triples", key) if key is not None else None
    if found is None:
        return None
    try:
        return [(s, p, o if isinstance(o, str) else Lit(*o)) for s, p, o in marshal.loads(found)]
    except (EOFError, ValueError, TypeError):  # damaged: the file is read
        return None


def keep(data: bytes, syntax: str, blank_prefix: str, triples: list[Triple]) -> None:
    """Keep the triples read from `data`."""
    key = _key(data, syntax, blank_prefix)
    if key is None or len(data) > store.MAX_TEXT:
        return
    try:
        encoded = marshal.dumps([(s, p, o if isinstance(o, str) else
                                  (o.value, o.datatype, o.lexical)) for s, p, o in triples])
    except ValueError:  # a value marshal does not write: the file is read every time
        return
    store.keep("triples", key, encoded)
