"""Predicate and function occurrences: individuals of a kind, pointing at their arguments.

The same reading serves actions (arguments are the action's parameters) and init/goal files
(arguments are the cell's objects); only the table of what an argument may be differs.
"""

from __future__ import annotations

from dataclasses import dataclass

from kitcomp.errors import ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph, Lit, local_name
from kitcomp.loaders.schema import Kind, Schema
from kitcomp.model import MAX_PREDICATE_ARITY, Atom, Comparison, FunctionTerm
from kitcomp.model.numbers import Number, UnplannableNumber, exact, plannable, shown


@dataclass(frozen=True)
class Binding:
    """What an argument IRI may stand for: its name in the model and its class IRI."""

    name: str
    type_iri: str


def where(graph: Graph, iri: str) -> str:
    """`file: <iri>`, for error messages."""
    return f"{graph.source_of(iri)}: <{iri}>"


def named(graph: Graph, iri: str) -> str:
    """The name `iri` gives (its part after `#` or the last `/`); an IRI that ends in `#` or `/`
    names nothing (it would become a name with `#` in it)."""
    if iri.endswith(("#", "/")):
        raise ModelError("the IRI ends in its separator (an empty fragment): it names nothing; "
                         "add the name after it", where(graph, iri))
    return local_name(iri)


def links(graph: Graph, subject: str, prop: str) -> list[str]:
    """The individuals that `subject`'s `prop` points at, each described somewhere."""
    found = [str(o) for o in graph.objects(subject, prop)]
    for target in found:
        described(graph, subject, prop, target)
    return found


def described(graph: Graph, subject: str, prop: str, target: str) -> str:
    """`target`, which `subject`'s `prop` points at; an error when nothing describes it (a
    misspelt IRI would otherwise read as an empty precondition, or a missing part)."""
    if not graph.describes(target):
        raise ModelError(f"{local_name(prop)} points at <{target}>, which nothing describes (no "
                         "class, no property values): a misspelt IRI?", where(graph, subject))
    return target


def _kind_of(graph: Graph, iri: str, kinds: dict[str, Kind], what: str) -> Kind:
    found = sorted({t for t in graph.types(iri) if t in kinds})
    if len(found) == 1:
        return kinds[found[0]]
    if found:
        names = ", ".join(local_name(k) for k in found)
        raise ModelError(f"is an occurrence of {len(found)} {what}s ({names}); one needed",
                         where(graph, iri))
    typed = sorted(t for t in graph.types(iri) if t != v.NAMED_INDIVIDUAL)
    named = ", ".join(f"<{t}>" for t in typed) or "no class"
    raise ModelError(f"is used as a {what} but its class ({named}) is not a declared {what}",
                     where(graph, iri))


def _args(graph: Graph, iri: str, kind: Kind, target: str, reference: str, what: str) -> list[str]:
    targets = [str(t) for t in graph.objects(iri, target)]
    references = [str(r) for r in graph.objects(iri, reference)]
    count = len(targets) + len(references)
    if what == "predicate" and count > MAX_PREDICATE_ARITY:
        raise ModelError(
            f"predicate {kind.name} is given {count} parameters; a SOAP predicate has at most 2",
            where(graph, iri),
        )
    if len(targets) > 1 or len(references) > 1:
        raise ModelError(
            f"{what} {kind.name} is given {len(targets)} target and {len(references)} reference "
            "parameters; at most one of each",
            where(graph, iri),
        )
    args = targets + references
    if len(args) != len(kind.param_types):
        raise ModelError(
            f"{what} {kind.name} takes {len(kind.param_types)} parameter(s), "
            f"this occurrence gives {len(args)}",
            where(graph, iri),
        )
    return args


def _bind(
    schema: Schema, graph: Graph, iri: str, kind: Kind, args: list[str],
    table: dict[str, Binding], role: str,
) -> tuple[str, ...]:
    names = []
    for position, (arg, wanted) in enumerate(zip(args, kind.param_types, strict=True), start=1):
        binding = table.get(arg)
        if binding is None:
            raise ModelError(f"{kind.name} parameter {position} <{arg}> is not {role}",
                             where(graph, iri))
        if not schema.is_subclass(binding.type_iri, wanted):
            raise ModelError(
                f"{kind.name} parameter {position} {binding.name} is of class "
                f"{local_name(binding.type_iri)}, not {local_name(wanted)} (or a subclass of it)",
                where(graph, iri),
            )
        names.append(binding.name)
    return tuple(names)


def _occurrence(schema: Schema, graph: Graph, iri: str, table: dict[str, Binding], role: str,
                what: str) -> tuple[str, tuple[str, ...]]:
    """The kind's name and the arguments (bound to the names in `table`) of the predicate or
    function (`what`) occurrence `iri`."""
    kinds, target, reference = ((schema.predicates, v.PREDICATE_TARGET, v.PREDICATE_REFERENCE)
                                if what == "predicate" else
                                (schema.functions, v.FUNCTION_TARGET, v.FUNCTION_REFERENCE))
    kind = _kind_of(graph, iri, kinds, what)
    args = _args(graph, iri, kind, target, reference, what)
    return kind.name, _bind(schema, graph, iri, kind, args, table, role)


def atom(schema: Schema, graph: Graph, iri: str, table: dict[str, Binding], role: str) -> Atom:
    """The predicate occurrence `iri` as an atom over the names in `table`."""
    return Atom(*_occurrence(schema, graph, iri, table, role, "predicate"))


def term(
    schema: Schema, graph: Graph, iri: str, table: dict[str, Binding], role: str
) -> FunctionTerm:
    """The function occurrence `iri` as a term over the names in `table`."""
    return FunctionTerm(*_occurrence(schema, graph, iri, table, role, "function"))


def comparison(
    schema: Schema, graph: Graph, iri: str, table: dict[str, Binding], role: str
) -> Comparison:
    """The FunctionBool `iri`: a comparator and two function occurrences."""
    comparator = one_literal(graph, iri, v.BOOL_COMPARATOR, "hasFunctionBool_Comparator")
    sides = []
    for prop, label in ((v.BOOL_LEFT, "LeftFunction"), (v.BOOL_RIGHT, "RightFunction")):
        found = links(graph, iri, prop)
        if len(found) != 1:
            raise ModelError(
                f"FunctionBool has {len(found)} hasFunctionBool_{label}; exactly 1 needed "
                "(a FunctionBool compares two Functions)",
                where(graph, iri),
            )
        sides.append(term(schema, graph, found[0], table, role))
    try:
        return Comparison(str(comparator), sides[0], sides[1])
    except ValueError as e:
        raise ModelError(f"{e}; use one of < <= = >= >", where(graph, iri)) from None


def one_literal(graph: Graph, iri: str, prop: str, label: str) -> str | int | float | bool:
    """The single literal value of `prop` on `iri`."""
    return _one(graph, iri, prop, label).value


def _one(graph: Graph, iri: str, prop: str, label: str) -> Lit:
    values = [o for o in graph.objects(iri, prop) if isinstance(o, Lit)]
    if len(values) != 1:
        raise ModelError(f"has {len(values)} {label} values; exactly 1 needed", where(graph, iri))
    return values[0]


def number(graph: Graph, iri: str, prop: str, label: str) -> Number:
    """The single numeric value of `prop` on `iri`, exactly as written; refused when it is no
    finite number or one a planner cannot hold (kitcomp.model.numbers)."""
    return checked_number(_written(graph, iri, prop, label), label, where(graph, iri))


def whole_number(graph: Graph, iri: str, prop: str, label: str, low: int, high: int) -> int:
    """The single value of `prop` on `iri`, a whole number from `low` to `high` (a rating, no
    planner's number: read exactly however many digits it has, then checked)."""
    written = _written(graph, iri, prop, label)
    try:
        value = exact(written)
    except ValueError as e:
        raise ModelError(f"{label} {e}", where(graph, iri)) from None
    if not isinstance(value, int) or not low <= value <= high:
        raise ModelError(f"{label} {shown(str(written))} is not a whole number from {low} to "
                         f"{high}", where(graph, iri))
    return value


def _written(graph: Graph, iri: str, prop: str, label: str) -> str | int | float:
    """The single numeric value of `prop` on `iri` as written (or as read, if no text)."""
    found = _one(graph, iri, prop, label)
    if isinstance(found.value, bool):
        raise ModelError(f"{label} must be a number, not {found.value}", where(graph, iri))
    return found.lexical or found.value


def checked_number(value: str | int | float, label: str, at: str) -> Number:
    """`value` as an exact number a planner holds; ModelError at `at` otherwise, naming the
    number as written: `hasFunction_Value '1e400' is beyond the largest number ...`."""
    try:
        return plannable(value)
    except UnplannableNumber as e:
        raise ModelError(f"{label} {e}", at) from None
