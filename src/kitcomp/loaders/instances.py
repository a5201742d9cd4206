"""Init and goal instance files read into the problem model (seed section 4.3.2)."""

from __future__ import annotations

from collections.abc import Container

from kitcomp.errors import ModelError
from kitcomp.loaders import occurrences as occ
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import OWL, Graph, is_blank, local_name
from kitcomp.loaders.schema import Schema
from kitcomp.model import (
    Atom,
    Comparison,
    Domain,
    FunctionTerm,
    KittingObject,
    Literal,
    Problem,
)
from kitcomp.model.numbers import Number, number_text
from kitcomp.model.soap import condition_key

_PREDICATE_PROPS = {v.PREDICATE_TARGET, v.PREDICATE_REFERENCE}
_FUNCTION_PROPS = {v.FUNCTION_TARGET, v.FUNCTION_REFERENCE, v.FUNCTION_VALUE}
_INIT_ROLE = "an object of the cell declared in the init file"
OBJECT_PROPERTY = OWL + "ObjectProperty"


def read_problem(schema: Schema, domain: Domain, init: Graph, goal: Graph, name: str) -> Problem:
    """Objects, facts and values from `init`; conditions from `goal`."""
    table = _individuals(schema, init)
    _references(schema, init, table)
    objects = _objects(schema, domain, init, table)
    atoms, values = _init_facts(schema, init, table)
    conditions = _goal(schema, goal, table)
    if not conditions:
        raise ModelError("goal file has no predicate or FunctionBool; nothing to achieve",
                         goal.source)
    return Problem(
        name=name,
        domain_name=domain.name,
        objects=tuple(sorted(objects, key=lambda o: o.name)),
        init=tuple(sorted(set(atoms))),
        values=tuple(sorted(values.items())),
        goal=tuple(sorted(set(conditions), key=condition_key)),
    )


def _most_specific(schema: Schema, graph: Graph, iri: str, classes: list[str]) -> str:
    deepest = max(classes, key=lambda c: len(schema.ancestors(c)))
    for c in classes:
        if not schema.is_subclass(deepest, c):
            shown = ", ".join(sorted(local_name(x) for x in classes))
            raise ModelError(f"belongs to unrelated Kitting classes ({shown}); one class needed",
                             occ.where(graph, iri))
    return deepest


def _individuals(schema: Schema, graph: Graph) -> dict[str, occ.Binding]:
    """Every individual of a Kitting class in `graph`, with its name and class."""
    table: dict[str, occ.Binding] = {}
    names: dict[str, str] = {}
    for iri in graph.iter_subjects():
        if is_blank(iri):
            continue
        classes = [t for t in graph.types(iri) if t in schema.kitting]
        if not classes:
            continue
        name = occ.named(graph, iri)
        if name in names:
            raise ModelError(f"two objects are named {name}: <{names[name]}> and <{iri}>",
                             graph.source)
        names[name] = iri
        table[iri] = occ.Binding(name, _most_specific(schema, graph, iri, classes))
    return table


def _references(schema: Schema, graph: Graph, table: dict[str, occ.Binding]) -> None:
    """Every object property value of the cell's objects (say hasKit_Tray) is an individual that
    the init file or the ontologies describe: a misspelt tray would silently be no tray."""
    object_properties: dict[str, bool] = {}
    for iri in table:
        for prop in sorted(graph.predicates(iri)):
            if prop not in object_properties:
                object_properties[prop] = OBJECT_PROPERTY in schema.graph.types(prop) or (
                    OBJECT_PROPERTY in graph.types(prop))
            if not object_properties[prop]:
                continue
            for target in graph.objects(iri, prop):
                if isinstance(target, str) and not is_blank(target) and not (
                        graph.describes(target) or schema.graph.describes(target)):
                    raise ModelError(
                        f"{local_name(prop)} points at <{target}>, which neither the init file "
                        "nor the ontologies describe (a misspelt or undeclared object?)",
                        occ.where(graph, iri))


def _objects(
    schema: Schema, domain: Domain, graph: Graph, table: dict[str, occ.Binding]
) -> list[KittingObject]:
    """The individuals whose class is a type an action, predicate or function names, or below
    one, typed by the nearest domain type (a stand the parts trays rest on, a BoxyObject, is part
    of the cell's geometry, not of its problem)."""
    domain_types = {t.iri for t in domain.types}
    named = domain.named_types()
    found = []
    for iri, binding in table.items():
        chain = schema.ancestors(binding.type_iri)
        pddl_type = next((a for a in chain if a in domain_types), None)
        if pddl_type is not None and named.intersection(local_name(c) for c in chain):
            found.append(KittingObject(binding.name, local_name(pddl_type), iri))
    return found


def _is_kind(graph: Graph, iri: str, kinds: Container[str], props: set[str]) -> bool:
    return bool(graph.predicates(iri) & props) or any(t in kinds for t in graph.types(iri))


def _init_facts(
    schema: Schema, graph: Graph, table: dict[str, occ.Binding]
) -> tuple[list[Atom], dict[FunctionTerm, Number]]:
    atoms: list[Atom] = []
    values: dict[FunctionTerm, Number] = {}
    for iri in graph.iter_subjects():
        if _is_kind(graph, iri, schema.predicates, _PREDICATE_PROPS):
            atoms.append(occ.atom(schema, graph, iri, table, _INIT_ROLE))
        elif _is_kind(graph, iri, schema.functions, _FUNCTION_PROPS):
            term = occ.term(schema, graph, iri, table, _INIT_ROLE)
            value = occ.number(graph, iri, v.FUNCTION_VALUE, "hasFunction_Value")
            if term in values and values[term] != value:
                raise ModelError(
                    f"two initial values for ({term.function} {' '.join(term.args)}): "
                    f"{number_text(values[term])} and {number_text(value)}",
                    occ.where(graph, iri),
                )
            values[term] = value
    return atoms, values


def _goal(
    schema: Schema, graph: Graph, table: dict[str, occ.Binding]
) -> list[Literal | Comparison]:
    role = "an object declared in the init file"
    found: list[Literal | Comparison] = []
    for iri in graph.iter_subjects():
        if v.FUNCTION_BOOL in graph.types(iri):
            found.append(occ.comparison(schema, graph, iri, table, role))
        elif _is_kind(graph, iri, schema.predicates, _PREDICATE_PROPS):
            found.append(Literal(occ.atom(schema, graph, iri, table, role), True))
    return found
