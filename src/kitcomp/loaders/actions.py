"""SOAP actions (Action → ParameterList, Precondition, Effect) read into the domain model."""

from __future__ import annotations

from collections import defaultdict

from kitcomp.errors import ModelError
from kitcomp.loaders import occurrences as occ
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph, Lit, local_name
from kitcomp.loaders.primitives import resolve
from kitcomp.loaders.schema import Schema, comment_of
from kitcomp.model import (
    Action,
    Condition,
    Domain,
    EffectItem,
    Literal,
    NumericEffect,
    Parameter,
)
from kitcomp.model.numbers import number_text
from kitcomp.model.primitive import Primitive, Repertoire
from kitcomp.model.soap import UPDATES, condition_key, effect_key

Negatives = dict[tuple[str, str], list[str]]

_PRECONDITION_PROPS = {v.PRE_PREDICATE, v.PRE_FUNCTION_BOOL}
_EFFECT_PROPS = {v.EFFECT_PREDICATE, v.EFFECT_FUNCTION}


def negative_assertions(graph: Graph) -> Negatives:
    """(source, property) → targets of every owl:NegativePropertyAssertion."""
    found: defaultdict[tuple[str, str], list[str]] = defaultdict(list)
    for node in graph.instances(v.NEGATIVE_ASSERTION):
        sources = graph.objects(node, v.NPA_SOURCE)
        props = graph.objects(node, v.NPA_PROPERTY)
        targets = graph.objects(node, v.NPA_TARGET)
        if len(sources) != 1 or len(props) != 1 or len(targets) != 1:
            raise ModelError(
                "a NegativePropertyAssertion needs one sourceIndividual, assertionProperty and "
                "targetIndividual",
                graph.source_of(node),
            )
        found[(str(sources[0]), str(props[0]))].append(str(targets[0]))
    return dict(found)


def read_domain(schema: Schema, name: str, repertoire: Repertoire) -> Domain:
    """The planning domain: every soap:Action, the kinds, and the types they use; each action's
    primitive checked against the primitive kinds of `repertoire`."""
    graph = schema.graph
    negatives = negative_assertions(graph)
    action_iris = sorted(set(graph.instances(v.ACTION)))
    if not action_iris:
        raise ModelError("no individual of soap:Action; nothing to plan with", graph.source)
    actions = [read_action(schema, iri, negatives, repertoire) for iri in action_iris]
    _unique([a.name for a in actions], action_iris, graph, "action")
    used = {t for kind in (*schema.predicates.values(), *schema.functions.values())
            for t in kind.param_types}
    used |= {p_iri for iri in action_iris for p_iri, _ in _parameters(schema, iri)}
    type_iris = {a for t in used for a in schema.ancestors(t)}
    return Domain(
        name=name,
        types=tuple(sorted((schema.kitting_class(t) for t in type_iris), key=lambda c: c.name)),
        predicates=tuple(sorted(
            (schema.predicate_def(k) for k in schema.predicates.values()), key=lambda p: p.name)),
        functions=tuple(sorted(
            (schema.function_def(k) for k in schema.functions.values()), key=lambda f: f.name)),
        actions=tuple(sorted(actions, key=lambda a: a.name)),
    )


def _unique(names: list[str], iris: list[str], graph: Graph, what: str) -> None:
    seen: dict[str, str] = {}
    for name, iri in zip(names, iris, strict=True):
        if name in seen:
            raise ModelError(f"two {what}s are named {name}: <{seen[name]}> and <{iri}>",
                             graph.source)
        seen[name] = iri


def _one(graph: Graph, iri: str, prop: str) -> str:
    found = occ.links(graph, iri, prop)
    if len(found) != 1:
        raise ModelError(
            f"action has {len(found)} {local_name(prop)}; exactly 1 is needed (seed 4.2.1)",
            occ.where(graph, iri),
        )
    return found[0]


def _parameters(schema: Schema, action: str) -> list[tuple[str, str]]:
    """(type IRI, parameter IRI) of each parameter, in position order."""
    graph = schema.graph
    plist = _one(graph, action, v.HAS_PARAMETER_LIST)
    params = occ.links(graph, plist, v.HAS_PARAMETER)
    if not params:
        raise ModelError("ParameterList has no parameter; at least 1 is needed",
                         occ.where(graph, plist))
    placed: dict[int, tuple[str, str]] = {}
    for param in params:
        position = occ.number(graph, param, v.PARAMETER_POSITION, "hasParameter_Position")
        if position != int(position) or position < 1 or int(position) in placed:
            raise ModelError(f"hasParameter_Position {number_text(position)} is not a new whole "
                             "number ≥ 1",
                             occ.where(graph, param))
        placed[int(position)] = (_kitting_type(schema, param), param)
    return [placed[k] for k in sorted(placed)]


def _kitting_type(schema: Schema, individual: str) -> str:
    graph = schema.graph
    types = sorted(t for t in graph.types(individual) if t != v.NAMED_INDIVIDUAL)
    kitting = [t for t in types if t in schema.kitting]
    if not kitting:
        shown = ", ".join(f"<{t}>" for t in types)
        what = f"its class {shown} is not a Kitting class" if types else "it has no class"
        raise ModelError(f"action parameter: {what}; its type must be one Kitting class",
                         occ.where(graph, individual))
    if len(kitting) > 1:
        shown = ", ".join(local_name(t) for t in kitting)
        raise ModelError(f"action parameter has {len(kitting)} Kitting classes ({shown}); "
                         "its type must be one Kitting class", occ.where(graph, individual))
    return kitting[0]


def _variable(action: str, param: str) -> str:
    name = local_name(param)
    prefix = local_name(action) + "."
    return name[len(prefix):] if name.startswith(prefix) else name.rsplit(".", 1)[-1]


def parameter_table(schema: Schema, action: str,
                    params: list[tuple[str, str]] | None = None) -> dict[str, occ.Binding]:
    """Parameter IRI → its variable name and class, for the occurrences of `action`
    (`params`: the action's (type, parameter) pairs when already read)."""
    pairs = params if params is not None else _parameters(schema, action)
    return {p: occ.Binding(_variable(action, p), t) for t, p in pairs}


def read_action(schema: Schema, iri: str, negatives: Negatives,
                repertoire: Repertoire) -> Action:
    """One soap:Action as a model Action."""
    graph = schema.graph
    params = _parameters(schema, iri)
    table = parameter_table(schema, iri, params)
    role = f"a parameter of action {local_name(iri)}"
    pre = _one(graph, iri, v.HAS_PRECONDITION)
    eff = _one(graph, iri, v.HAS_EFFECT)
    _only_known(graph, pre, _PRECONDITION_PROPS, "Precondition")
    _only_known(graph, eff, _EFFECT_PROPS, "Effect")
    preconditions: list[Condition] = [
        *_literals(schema, pre, v.PRE_PREDICATE, negatives, table, role),
        *(occ.comparison(schema, graph, b, table, role)
          for b in occ.links(graph, pre, v.PRE_FUNCTION_BOOL)),
    ]
    effects: list[EffectItem] = [
        *_literals(schema, eff, v.EFFECT_PREDICATE, negatives, table, role),
        *(_numeric_effect(schema, f, table, role)
          for f in occ.links(graph, eff, v.EFFECT_FUNCTION)),
    ]
    if not effects:
        raise ModelError("Effect has no predicate or function; at least 1 predicate is needed",
                         occ.where(graph, eff))
    try:
        return Action(
            name=occ.named(graph, iri),
            parameters=tuple(Parameter(table[p].name, local_name(t)) for t, p in params),
            precondition=tuple(sorted(set(preconditions), key=condition_key)),
            effect=tuple(sorted(set(effects), key=effect_key)),
            iri=iri,
            comment=schema.comments.get(iri) or comment_of(graph, iri),
            primitive=_primitive(graph, iri, {table[p].name for _, p in params}, repertoire),
            unobservable=_unobservable(schema, (pre, eff), negatives, table, role),
        )
    except ValueError as e:
        raise ModelError(str(e), occ.where(graph, iri)) from None


def _unobservable(
    schema: Schema, sections: tuple[str, str], negatives: Negatives,
    table: dict[str, occ.Binding], role: str,
) -> tuple[Literal, ...]:
    """The literals whose occurrence is marked isNotObservable."""
    graph = schema.graph
    found = []
    for node, prop in zip(sections, (v.PRE_PREDICATE, v.EFFECT_PREDICATE), strict=True):
        links = [(str(o), True) for o in graph.objects(node, prop)]
        links += [(o, False) for o in negatives.get((node, prop), [])]
        for o, positive in links:
            marks = [m for m in graph.objects(o, v.NOT_OBSERVABLE) if isinstance(m, Lit)]
            if any(m.value is True or str(m.value).lower() == "true" for m in marks):
                found.append(Literal(occ.atom(schema, graph, o, table, role), positive))
    return tuple(sorted(found))


def _primitive(graph: Graph, iri: str, variables: set[str],
               repertoire: Repertoire) -> Primitive:
    values = [" ".join(str(o.value).split()) for o in graph.objects(iri, v.ACTION_PRIMITIVE)
              if isinstance(o, Lit)]
    if len(values) > 1:
        raise ModelError(f"{len(values)} hasAction_Primitive values; at most 1",
                         occ.where(graph, iri))
    if not values:
        return Primitive()
    return resolve(values[0], repertoire, dict.fromkeys(variables, ""), occ.where(graph, iri))


def _only_known(graph: Graph, node: str, allowed: set[str], label: str) -> None:
    for p in sorted(graph.predicates(node)):
        if p.startswith(v.SOAP) and p not in allowed:
            hint = " (a FunctionBool cannot be an effect)" if "FunctionBool" in p else ""
            raise ModelError(f"{label} uses {local_name(p)}, which a {label} cannot have{hint}",
                             occ.where(graph, node))


def _literals(
    schema: Schema, node: str, prop: str, negatives: Negatives,
    table: dict[str, occ.Binding], role: str,
) -> list[Literal]:
    graph = schema.graph
    found = [Literal(occ.atom(schema, graph, o, table, role), True)
             for o in occ.links(graph, node, prop)]
    found += [Literal(occ.atom(schema, graph, occ.described(graph, node, prop, o), table, role),
                      False) for o in negatives.get((node, prop), [])]
    return found


def _numeric_effect(
    schema: Schema, iri: str, table: dict[str, occ.Binding], role: str
) -> NumericEffect:
    graph = schema.graph
    update = str(occ.one_literal(graph, iri, v.FUNCTION_UPDATE, "hasFunction_Update"))
    if update not in UPDATES:
        raise ModelError(f"hasFunction_Update {update!r} is not one of {', '.join(UPDATES)}",
                         occ.where(graph, iri))
    value = occ.number(graph, iri, v.FUNCTION_VALUE, "hasFunction_Value")
    return NumericEffect(update, occ.term(schema, graph, iri, table, role), value)
