"""Spatial formulas read from the ontology: OWL class expressions over RCC8 relation classes."""

from __future__ import annotations

from kitcomp.errors import ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import RDF, Graph, Lit, is_blank, local_name
from kitcomp.loaders.schema import Schema
from kitcomp.model import spatial

_RESTRICTION_FILLER = {
    "converse": v.SOME_VALUES_FROM,
    "someOtherAsFirst": v.SOME_VALUES_FROM,
    "someOtherAsSecond": v.SOME_VALUES_FROM,
    "everyOtherAsFirst": v.ALL_VALUES_FROM,
    "everyOtherAsSecond": v.ALL_VALUES_FROM,
}


def _annotation(graph: Graph, iri: str, prop: str) -> str:
    values = [str(o.value) for o in graph.objects(iri, prop) if isinstance(o, Lit)]
    return values[0] if len(values) == 1 else ""


def _list(graph: Graph, head: str, where: str) -> list[str]:
    items: list[str] = []
    node = head
    while node != RDF + "nil":
        firsts, rests = graph.objects(node, RDF + "first"), graph.objects(node, RDF + "rest")
        if len(firsts) != 1 or len(rests) != 1 or len(items) > 10_000:
            raise ModelError("malformed RDF list in a spatial formula", where)
        items.append(str(firsts[0]))
        node = str(rests[0])
    return items


class _Reader:
    def __init__(self, schema: Schema) -> None:
        self.schema = schema
        self.graph = schema.graph
        self.relations = {
            c for c in schema.parents
            if c != v.INTERMEDIATE_RELATION and schema.is_subclass(c, v.INTERMEDIATE_RELATION)
        }

    def named(self, iri: str, where: str) -> spatial.Formula:
        axis = _annotation(self.graph, iri, v.RCC8_AXIS)
        relation = _annotation(self.graph, iri, v.RCC8_RELATION)
        if axis or relation:
            try:
                return spatial.AxisTest(local_name(iri), axis, relation)
            except ValueError as e:
                raise ModelError(f"RCC8 relation class: {e}", self.schema.where(iri)) from None
        if iri in self.relations:
            return spatial.RelationUse(local_name(iri))
        raise ModelError(
            f"spatial formula uses <{iri}>, which is neither an RCC8_Relation class (with "
            "hasRCC8_Axis and hasRCC8_Relation) nor an Intermediate_State_Relation",
            where,
        )

    def formula(self, node: str, where: str, depth: int = 0) -> spatial.Formula:
        if depth > 64:
            raise ModelError("spatial formula nested too deeply (a cycle?)", where)
        if not is_blank(node):
            return self.named(node, where)
        g = self.graph
        for prop, build in ((v.INTERSECTION_OF, spatial.AllOf), (v.UNION_OF, spatial.AnyOf)):
            heads = g.objects(node, prop)
            if heads:
                members = _list(g, str(heads[0]), where)
                if prop == v.INTERSECTION_OF:  # "a pair of objects and F" is F, for a pair
                    members = [m for m in members if m not in v.PAIR_GUARDS] or members
                items = [self.formula(i, where, depth + 1) for i in members]
                if not items:
                    raise ModelError("empty intersection or union in a spatial formula", where)
                return build(tuple(items)) if len(items) > 1 or prop != v.INTERSECTION_OF \
                    else items[0]
        complement = g.objects(node, v.COMPLEMENT_OF)
        if complement:
            return spatial.Negation(self.formula(str(complement[0]), where, depth + 1))
        return self.shift(node, where, depth)

    def shift(self, node: str, where: str, depth: int) -> spatial.Formula:
        g = self.graph
        props = [str(p) for p in g.objects(node, v.ON_PROPERTY)]
        if len(props) != 1 or not props[0].startswith(v.SOAP):
            raise ModelError("spatial formula has a class expression kitcomp cannot read "
                             "(use intersectionOf, unionOf, complementOf, or a restriction on "
                             "converse / everyOtherAsFirst / ...)", where)
        kind = local_name(props[0])
        filler_prop = _RESTRICTION_FILLER.get(kind)
        fillers = g.objects(node, filler_prop) if filler_prop else []
        if filler_prop is None or len(fillers) != 1:
            expected = "someValuesFrom" if filler_prop == v.SOME_VALUES_FROM else "allValuesFrom"
            raise ModelError(f"restriction on {kind} in a spatial formula needs one "
                             f"{expected if filler_prop else 'known property'}", where)
        return spatial.Shift(kind, self.formula(str(fillers[0]), where, depth + 1))

    def definition(self, iri: str) -> spatial.SpatialDef | None:
        found = [str(o) for o in self.graph.objects(iri, v.EQUIVALENT_CLASS)]
        if not found:
            return None
        where = self.schema.where(iri)
        if len(found) > 1:
            raise ModelError(f"{len(found)} owl:equivalentClass formulas; one needed", where)
        return spatial.SpatialDef(local_name(iri), self.formula(found[0], where),
                                  self.schema.comments.get(iri, ""))


def read_spatial(schema: Schema) -> spatial.SpatialModel:
    """Every intermediate relation and every predicate kind with an owl:equivalentClass formula."""
    reader = _Reader(schema)
    relations = [d for d in map(reader.definition, sorted(reader.relations)) if d is not None]
    predicates = [d for d in map(reader.definition, sorted(schema.predicates)) if d is not None]
    _check_acyclic(relations, schema)
    try:
        return spatial.SpatialModel(
            tuple(sorted(relations, key=lambda d: d.name)),
            tuple(sorted(predicates, key=lambda d: d.name)),
        )
    except ValueError as e:
        raise ModelError(str(e), schema.graph.source) from None


def _check_acyclic(relations: list[spatial.SpatialDef], schema: Schema) -> None:
    graph = {d.name: spatial.uses(d.formula) for d in relations}
    state: dict[str, int] = {}

    def visit(name: str, path: list[str]) -> None:
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            cycle = " → ".join([*path[path.index(name):], name])
            raise ModelError(f"intermediate relations define each other in a cycle: {cycle}",
                             schema.graph.source)
        state[name] = 1
        for used in sorted(graph.get(name, ())):
            visit(used, [*path, name])
        state[name] = 2

    for name in sorted(graph):
        visit(name, [])
