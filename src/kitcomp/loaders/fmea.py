"""Failure modes read from the FMEA ontology (fmea.owl) into the model."""

from __future__ import annotations

from kitcomp.errors import ModelError
from kitcomp.loaders import occurrences as occ
from kitcomp.loaders import vocab as v
from kitcomp.loaders.actions import Negatives, negative_assertions, parameter_table
from kitcomp.loaders.graph import Lit, local_name
from kitcomp.loaders.plan import parse_step
from kitcomp.loaders.schema import Schema
from kitcomp.model import Domain, Literal, PlanStep
from kitcomp.model.fmea import FailureMode
from kitcomp.model.semantics import NotAnInstance, Semantics

FMEA = "https://kitcomp.org/ontologies/fmea#"
FAILURE_MODE = FMEA + "FailureMode"


def _strings(schema: Schema, iri: str, name: str) -> list[str]:
    values = schema.graph.objects(iri, FMEA + f"hasFailureMode_{name}")
    return sorted(" ".join(str(x.value).split()) for x in values if isinstance(x, Lit))


def _one_string(schema: Schema, iri: str, name: str, required: bool = True) -> str:
    values = _strings(schema, iri, name)
    if len(values) > 1 or (required and not values):
        raise ModelError(f"failure mode has {len(values)} hasFailureMode_{name}; one needed",
                         schema.where(iri))
    return values[0] if values else ""


def _rating(schema: Schema, iri: str, name: str) -> int:
    return occ.whole_number(schema.graph, iri, FMEA + f"hasFailureMode_{name}",
                            f"hasFailureMode_{name}", 1, 10)


def _revealing(schema: Schema, iri: str, action: str, phase: str,
               negatives: Negatives) -> tuple[Literal, ...]:
    graph = schema.graph
    node_prop = (v.HAS_PRECONDITION, v.PRE_PREDICATE) if phase == "pre" else (
        v.HAS_EFFECT, v.EFFECT_PREDICATE)
    section = [str(s) for s in graph.objects(action, node_prop[0])]
    positive = {str(o) for s in section for o in graph.objects(s, node_prop[1])}
    negative = {o for s in section for o in negatives.get((s, node_prop[1]), [])}
    table = parameter_table(schema, action)
    role = f"a parameter of action {local_name(action)}"
    found = []
    for o in sorted(str(x) for x in graph.objects(iri, FMEA + "hasFailureMode_RevealedBy")):
        if o not in positive | negative:
            where = "precondition" if phase == "pre" else "effect"
            raise ModelError(f"reveals by <{o}>, which is not in the {where} of "
                             f"{local_name(action)}", schema.where(iri))
        found.append(Literal(occ.atom(schema, graph, o, table, role), o in positive))
    return tuple(found)


def _remedy(text: str, domain: Domain, where: str) -> tuple[PlanStep, ...]:
    """The canned plan `(action ?param ...); ...`, each step over the failed action's
    parameters (any names: the step is checked for its action and arity)."""
    parts = (p.strip() for p in text.split(";"))
    try:
        return Semantics(domain).instances((part, parse_step(part)) for part in parts if part)
    except NotAnInstance as e:
        raise ModelError(f"remedy step {e.where!r}: {e.refusal.text()}", where) from None


def read_failure_modes(schema: Schema, domain: Domain) -> tuple[FailureMode, ...]:
    """Every FailureMode individual, sorted by name."""
    graph = schema.graph
    negatives = negative_assertions(graph)
    modes = []
    for iri in sorted(set(graph.instances(FAILURE_MODE))):
        where = schema.where(iri)
        actions = [str(a) for a in graph.objects(iri, FMEA + "hasFailureMode_Function")]
        if len(actions) != 1 or v.ACTION not in graph.types(actions[0]):
            raise ModelError("failure mode needs exactly one hasFailureMode_Function, an Action",
                             where)
        phase = _one_string(schema, iri, "Phase")
        try:
            modes.append(FailureMode(
                name=local_name(iri), action=local_name(actions[0]), phase=phase,
                description=_one_string(schema, iri, "Description"),
                causes=tuple(_strings(schema, iri, "Cause")),
                effects=tuple(_strings(schema, iri, "Effect")),
                severity=_rating(schema, iri, "Severity"),
                occurrence=_rating(schema, iri, "Occurrence"),
                detection=_rating(schema, iri, "Detection"),
                revealed_by=_revealing(schema, iri, actions[0], phase, negatives),
                remedy=_remedy(_one_string(schema, iri, "Remedy", required=False), domain,
                               where),
            ))
        except ValueError as e:
            raise ModelError(str(e), where) from None
    return tuple(modes)
