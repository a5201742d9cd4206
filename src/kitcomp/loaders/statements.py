"""What an instance file states besides its geometry, as plain values (kitcomp.model.derivation):
the classes of its named individuals and the values of their properties, all by local name."""

from __future__ import annotations

from kitcomp.loaders.graph import OWL, RDF, RDF_TYPE, RDFS, Graph, Lit, is_blank, local_name
from kitcomp.model.derivation import Instances

_SKIPPED = (RDF, RDFS, OWL)


def read_instances(graph: Graph) -> Instances:
    """The individuals, classes and property values of one instance file's graph."""
    classes: set[tuple[str, str]] = set()
    links: set[tuple[str, str, str]] = set()
    iris: set[tuple[str, str]] = set()
    names: dict[str, str] = {}

    def short(iri: str) -> str:  # the same few thousand IRIs, over and over
        found = names.get(iri)
        if found is None:
            found = names[iri] = local_name(iri)
        return found

    for s, p, o in graph.triples():
        if is_blank(s):
            continue
        if p == RDF_TYPE:
            if isinstance(o, str) and not o.startswith(_SKIPPED):
                classes.add((short(s), short(o)))
                iris.add((short(s), s))
        elif not p.startswith(_SKIPPED):
            value = (o.lexical or str(o.value)) if isinstance(o, Lit) else short(o)
            if isinstance(o, Lit) or not is_blank(o):
                links.add((short(p), short(s), value))
    return Instances(graph.source, tuple(sorted(classes)), tuple(sorted(links)),
                     tuple(sorted(iris)))
