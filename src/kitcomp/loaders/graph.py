"""A plain-Python RDF graph: the form every parser's output takes inside the loaders.

Terms are strings: an IRI as it is, a blank node as `_:<file>.<n>`; literals are `Lit` values.
Nothing from a parsing library crosses out of its module; this graph is what they hand over.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

RDF = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
RDFS = "http://www.w3.org/2000/01/rdf-schema#"
OWL = "http://www.w3.org/2002/07/owl#"
XSD = "http://www.w3.org/2001/XMLSchema#"
RDF_TYPE = RDF + "type"


@dataclass(frozen=True)
class Lit:
    """A literal: its value (str, int, float or bool) and datatype IRI or language tag.

    `lexical` is the literal as written, where a number's value (a float) may not say it
    exactly: numeric fluents read it (kitcomp.model.numbers.exact), geometry reads `value`.
    """

    value: str | int | float | bool
    datatype: str = ""
    lexical: str = field(default="", compare=False)


Term = str | Lit
Triple = tuple[str, str, Term]


def is_blank(term: Term) -> bool:
    """Whether `term` is a blank node."""
    return isinstance(term, str) and term.startswith("_:")


def local_name(iri: str) -> str:
    """The part of an IRI after its last `#` or `/`."""
    for sep in ("#", "/"):
        if sep in iri:
            tail = iri.rsplit(sep, 1)[1]
            if tail:
                return tail
    return iri


class Graph:
    """Triples of one or more files, indexed by subject-predicate and predicate-object."""

    def __init__(
        self, triples: Iterable[Triple], source: str, origins: dict[str, str] | None = None
    ) -> None:
        self.source = source
        self._origins = origins or {}
        self._sp: defaultdict[tuple[str, str], list[Term]] = defaultdict(list)
        self._po: defaultdict[tuple[str, Term], list[str]] = defaultdict(list)
        self._subjects: dict[str, set[str]] = {}
        self._count = 0
        for s, p, o in triples:
            self._sp[(s, p)].append(o)
            self._po[(p, o)].append(s)
            self._subjects.setdefault(s, set()).add(p)
            self._count += 1

    def __len__(self) -> int:
        return self._count

    def objects(self, subject: str, predicate: str) -> list[Term]:
        """Every object of (subject, predicate, ?)."""
        return self._sp.get((subject, predicate), [])

    def subjects(self, predicate: str, obj: Term) -> list[str]:
        """Every subject of (?, predicate, obj)."""
        return self._po.get((predicate, obj), [])

    def types(self, subject: str) -> list[str]:
        """The rdf:type IRIs of `subject`."""
        return [t for t in self.objects(subject, RDF_TYPE) if isinstance(t, str)]

    def instances(self, cls: str) -> list[str]:
        """Subjects typed `cls`."""
        return self.subjects(RDF_TYPE, cls)

    def has_subject(self, term: str) -> bool:
        """Whether any triple has `term` as its subject."""
        return term in self._subjects

    def describes(self, term: str) -> bool:
        """Whether some triple says something about `term`: a class other than
        owl:NamedIndividual, or any property value."""
        props = self._subjects.get(term)
        if not props:
            return False
        return props != {RDF_TYPE} or any(t != OWL + "NamedIndividual" for t in self.types(term))

    def predicates(self, subject: str) -> set[str]:
        """The properties `subject` has values for."""
        return self._subjects.get(subject, set())

    def triples(self) -> Iterator[Triple]:
        """Every triple."""
        for (s, p), objs in self._sp.items():
            for o in objs:
                yield s, p, o

    def iter_subjects(self) -> Iterator[str]:
        """Every subject, in the order first seen."""
        return iter(self._subjects)

    def source_of(self, term: str) -> str:
        """The file (or files) with triples about `term`: the place to name in an error."""
        return self._origins.get(term, self.source)


def merge(graphs: Iterable[Graph], source: str) -> Graph:
    """One graph with the triples of all; each subject remembers the files it came from."""
    graphs = list(graphs)
    origins: dict[str, str] = {}
    for g in graphs:
        for s in g.iter_subjects():
            known = origins.get(s)
            if known is None:
                origins[s] = g.source
            elif g.source not in known.split(", "):
                origins[s] = f"{known}, {g.source}"
    return Graph((t for g in graphs for t in g.triples()), source, origins)
