"""The Kitting class tree and the SOAP predicate and function kinds, read from the ontologies."""

from __future__ import annotations

from dataclasses import dataclass, field

from kitcomp.errors import ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph, Lit, is_blank, local_name
from kitcomp.model import FunctionDef, KittingClass, PredicateDef
from kitcomp.model.knowledge import Dialect


@dataclass(frozen=True)
class Kind:
    """A predicate or function kind: its model value and the IRIs of its parameter types."""

    iri: str
    name: str
    param_types: tuple[str, ...]
    comment: str


@dataclass
class Schema:
    """What the ontology files declare: classes, their parents, and SOAP kinds."""

    parents: dict[str, str | None]
    comments: dict[str, str]
    kitting: set[str]
    predicates: dict[str, Kind]
    functions: dict[str, Kind]
    graph: Graph
    #: Whose SOAP vocabulary the files use.
    dialect: Dialect = Dialect.KITCOMP
    _ancestors: dict[str, tuple[str, ...]] = field(default_factory=dict, repr=False)
    _ancestor_sets: dict[str, frozenset[str]] = field(default_factory=dict, repr=False)

    def where(self, iri: str) -> str:
        """The file and IRI to name in an error about `iri`."""
        return f"{self.graph.source_of(iri)}: <{iri}>"

    def kitting_class(self, iri: str) -> KittingClass:
        """The model value of Kitting class `iri`."""
        parent = self.parents.get(iri)
        return KittingClass(
            name=local_name(iri),
            iri=iri,
            parent=local_name(parent) if parent else None,
            comment=self.comments.get(iri, ""),
        )

    def is_subclass(self, iri: str, of: str) -> bool:
        """Whether class `iri` is `of` or below it."""
        found = self._ancestor_sets.get(iri)
        if found is None:
            self.ancestors(iri)
            found = self._ancestor_sets[iri]
        return of in found

    def ancestors(self, iri: str) -> tuple[str, ...]:
        """`iri` and its named superclasses, nearest first (computed once per class)."""
        known = self._ancestors.get(iri)
        if known is not None:
            return known
        chain: list[str] = []
        current: str | None = iri
        while current is not None and current not in chain:
            chain.append(current)
            current = self.parents.get(current)
        self._ancestors[iri] = tuple(chain)
        self._ancestor_sets[iri] = frozenset(chain)
        return self._ancestors[iri]

    def predicate_def(self, kind: Kind) -> PredicateDef:
        """The model value of predicate kind `kind`."""
        return PredicateDef(kind.name, _names(kind.param_types), kind.iri, kind.comment)

    def function_def(self, kind: Kind) -> FunctionDef:
        """The model value of function kind `kind`."""
        return FunctionDef(kind.name, _names(kind.param_types), kind.iri, kind.comment)


def _names(iris: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(local_name(i) for i in iris)


def comment_of(graph: Graph, iri: str) -> str:
    """The first rdfs:comment of `iri`, on one line ('' when none)."""
    for c in graph.objects(iri, v.COMMENT):
        if isinstance(c, Lit):
            return " ".join(str(c.value).split())
    return ""


def read_schema(graph: Graph, roots: tuple[str, ...] = v.KITTING_ROOTS,
                dialect: Dialect = Dialect.KITCOMP) -> Schema:
    """Classes, the Kitting tree (under `roots`) and the SOAP kinds of the ontology graph."""
    parents = _parents(graph)
    comments = {c: comment_of(graph, c) for c in parents}
    schema = Schema(parents, comments, set(), {}, {}, graph, dialect)
    for root in roots:
        if root not in parents:
            raise ModelError(f"Kitting root class <{root}> is not declared", graph.source)
    schema.kitting = {
        c for c in parents
        if _reaches(schema, c, roots) and not _reaches(schema, c, v.SOAP_CLASSES)
    }
    for cls in sorted(parents):
        if cls != v.PREDICATE and schema.is_subclass(cls, v.PREDICATE):
            schema.predicates[cls] = _kind(schema, cls, v.PREDICATE_TARGET, v.PREDICATE_REFERENCE)
        elif cls != v.FUNCTION and schema.is_subclass(cls, v.FUNCTION):
            schema.functions[cls] = _kind(schema, cls, v.FUNCTION_TARGET, v.FUNCTION_REFERENCE)
    return schema


def _reaches(schema: Schema, cls: str, roots: tuple[str, ...]) -> bool:
    return any(r in schema.ancestors(cls) for r in roots)


def _parents(graph: Graph) -> dict[str, str | None]:
    """Every named class and its one named parent."""
    classes = {c for c in graph.instances(v.OWL_CLASS) if not is_blank(c)}
    for s in list(graph.iter_subjects()):
        if not is_blank(s) and graph.objects(s, v.SUBCLASS_OF):
            classes.add(s)
    parents: dict[str, str | None] = {}
    for cls in sorted(classes):
        named = sorted({  # a set: the same axiom stated in two files is one parent
            p for p in graph.objects(cls, v.SUBCLASS_OF) if isinstance(p, str) and not is_blank(p)
        })
        if len(named) > 1:
            raise ModelError(
                f"class has {len(named)} named parents ({', '.join(local_name(p) for p in named)});"
                " the Kitting and SOAP trees allow one",
                f"{graph.source_of(cls)}: <{cls}>",
            )
        parents[cls] = named[0] if named else None
    return parents


def _kind(schema: Schema, cls: str, target: str, reference: str) -> Kind:
    """A kind's parameter types, from its allValuesFrom restrictions."""
    graph = schema.graph
    found: dict[str, list[str]] = {target: [], reference: []}
    for restriction in graph.objects(cls, v.SUBCLASS_OF):
        if not isinstance(restriction, str) or not is_blank(restriction):
            continue
        for prop in graph.objects(restriction, v.ON_PROPERTY):
            if prop in found:
                for filler in graph.objects(restriction, v.ALL_VALUES_FROM):
                    found[prop].append(str(filler))
    where = schema.where(cls)
    for prop, fillers in found.items():
        if len(fillers) > 1:
            raise ModelError(f"{len(fillers)} types for {local_name(prop)}; one needed", where)
        for filler in fillers:
            if filler not in schema.kitting:
                raise ModelError(f"parameter type <{filler}> is not a Kitting class", where)
    types = tuple(found[target] + found[reference])
    if found[reference] and not found[target]:
        raise ModelError("has a reference parameter but no target parameter", where)
    if target == v.FUNCTION_TARGET and not types:
        raise ModelError("a function needs at least one parameter type", where)
    return Kind(cls, local_name(cls), types, schema.comments.get(cls, ""))
