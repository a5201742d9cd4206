"""What the robot can do, read as data: the primitive kinds an ontology declares
(soap:PrimitiveKind), the classes that are containers (kit:isContainer), and an action's
primitive (soap:hasAction_Primitive) checked against both. NIST's SOAP has no primitives: a
data file maps its action classes to primitives and names its container classes
(ontologies/nist-kitting.primitives, read by `read_primitive_map`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

from kitcomp.errors import ModelError
from kitcomp.loaders import vocab as v
from kitcomp.loaders.graph import Graph, Lit, local_name
from kitcomp.loaders.sniff import read_text, utf8_text
from kitcomp.model.primitive import Primitive, PrimitiveKind, PrimitiveParameter, Repertoire
from kitcomp.model.soap import Action, Domain, Literal

#: The file that gives NIST's SOAP its primitives and containers.
NIST_PRIMITIVES = "nist-kitting.primitives"


def read_kinds(graph: Graph) -> tuple[PrimitiveKind, ...]:
    """Every soap:PrimitiveKind of the ontology graph, sorted by name."""
    kinds = []
    for iri in sorted(graph.instances(v.PRIMITIVE_KIND)):
        where = f"{graph.source_of(iri)}: <{iri}>"
        operation = _one_text(graph, iri, v.PRIMITIVE_OPERATION, where)
        parameters = sorted((_position(graph, p, where), _parameter(graph, iri, p, where))
                            for p in graph.objects(iri, v.PRIMITIVE_PARAMETER)
                            if isinstance(p, str))
        if [n for n, _ in parameters] != list(range(1, len(parameters) + 1)):
            raise ModelError("the positions of a primitive kind's parameters are 1, 2, ...",
                             where)
        try:
            kinds.append(PrimitiveKind(local_name(iri), operation,
                                       tuple(p for _, p in parameters),
                                       _comment(graph, iri)))
        except ValueError as e:
            raise ModelError(str(e), where) from None
    return tuple(kinds)


def _one_text(graph: Graph, iri: str, prop: str, where: str) -> str:
    values = [" ".join(str(o.value).split()) for o in graph.objects(iri, prop)
              if isinstance(o, Lit)]
    if len(values) != 1:
        raise ModelError(f"{len(values)} {local_name(prop)} values; exactly 1 is needed", where)
    return values[0]


def _position(graph: Graph, iri: str, where: str) -> int:
    text = _one_text(graph, iri, v.PRIMITIVE_PARAMETER_POSITION, where)
    if not text.isdigit():
        raise ModelError(f"a parameter position is a number 1, 2, ..., not {text!r}", where)
    return int(text)


def _parameter(graph: Graph, kind: str, iri: str, where: str) -> PrimitiveParameter:
    name = local_name(iri)
    prefix = local_name(kind) + "."
    if not name.startswith(prefix) or name == prefix:
        raise ModelError(f"a parameter of primitive kind {local_name(kind)} is named "
                         f"{prefix}<name>, not {name}", where)
    try:
        return PrimitiveParameter(name[len(prefix):],
                                  _one_text(graph, iri, v.PRIMITIVE_PARAMETER_KIND, where))
    except ValueError as e:
        raise ModelError(str(e), where) from None


def _comment(graph: Graph, iri: str) -> str:
    for c in graph.objects(iri, v.COMMENT):
        if isinstance(c, Lit):
            return " ".join(str(c.value).split())
    return ""


def read_containers(graph: Graph) -> tuple[str, ...]:
    """The local names of the classes the graph marks kit:isContainer true, sorted."""
    found = set()
    for cls in graph.iter_subjects():
        for mark in graph.objects(cls, v.IS_CONTAINER):
            if isinstance(mark, Lit) and (mark.value is True
                                          or str(mark.value).strip().lower() == "true"):
                found.add(local_name(cls))
    return tuple(sorted(found))


def resolve(text: str, repertoire: Repertoire, parameters: Mapping[str, str],
            where: str) -> Primitive:
    """An action's primitive annotation (`text`) against the declared kinds: the kind, the
    action parameter its object argument names, and its other arguments. `parameters` are
    the action's parameter names (and types)."""
    words = Primitive.words(text)
    if not words:
        return Primitive()
    kind = repertoire.kind(words[0])
    if kind is None:
        declared = ", ".join(k.name for k in repertoire.kinds) or "none"
        raise ModelError(f"primitive {text!r}: no ontology declares the primitive kind "
                         f"{words[0]!r} (soap:PrimitiveKind; declared: {declared})", where)
    args = words[1:]
    if len(args) != len(kind.parameters):
        wanted = " ".join(p.name for p in kind.parameters) or "no arguments"
        raise ModelError(f"primitive {text!r}: {kind.name} takes {wanted}", where)
    parameter, values = "", []
    for arg, declared_param in zip(args, kind.parameters, strict=True):
        if declared_param.kind == "object":
            if arg not in parameters:
                raise ModelError(f"primitive {text!r}: its {declared_param.name}, {arg!r}, is "
                                 "not one of the action's parameters", where)
            parameter = arg
        elif declared_param.kind == "number" and not _is_number(arg):
            raise ModelError(f"primitive {text!r}: its {declared_param.name}, {arg!r}, is not "
                             "a number", where)
        else:
            values.append(arg)
    return Primitive(kind.name, parameter, tuple(values))


def _is_number(text: str) -> bool:
    try:
        value = float(text)
    except ValueError:
        return False
    return value == value and abs(value) != float("inf") and value >= 0


@dataclass(frozen=True)
class PrimitiveMap:
    """What NIST's SOAP needs besides its files: each action class's primitive (the annotation
    text, over NIST's parameter names) and the container classes, with the lines they are on."""

    actions: tuple[tuple[str, str, int], ...]
    containers: tuple[str, ...]
    source: str

    def primitive_of(self, action_class: str) -> tuple[str, int] | None:
        """The primitive text and line of `action_class` (a local name), if the file maps it."""
        return next(((t, n) for c, t, n in self.actions if c == action_class), None)


def read_primitive_map(path: Path) -> PrimitiveMap:
    """The primitives file: `ActionClass -> kind args`, `container Class ...`, `#` comments."""
    text = utf8_text(read_text(path, 1 << 20), str(path))
    actions: list[tuple[str, str, int]] = []
    containers: list[str] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("container "):
            containers += line.split()[1:]
            continue
        cls, arrow, primitive = line.partition("->")
        if not arrow or len(cls.split()) != 1 or not primitive.strip():
            raise ModelError("expected 'ActionClass -> kind argument ...' or 'container Class "
                             f"...', got {line!r}", f"{path}: line {number}")
        actions.append((cls.strip(), " ".join(primitive.split()), number))
    return PrimitiveMap(tuple(actions), tuple(sorted(set(containers))), str(path))


def with_primitives(domain: Domain, graph: Graph, mapping: PrimitiveMap,
                    repertoire: Repertoire) -> Domain:
    """`domain` (NIST's) with each action's primitive from `mapping`, by the action's class."""
    actions = []
    for action in domain.actions:
        classes = sorted(local_name(t) for t in graph.types(action.iri))
        found = next((m for c in classes if (m := mapping.primitive_of(c)) is not None), None)
        if found is None:
            raise ModelError(f"action {action.name} (of class {', '.join(classes) or 'none'}) "
                             "has no primitive in this file: add 'Class -> kind argument ...'",
                             mapping.source)
        text, line = found
        params = {p.name: p.type for p in action.parameters}
        primitive = resolve(text, repertoire, params, f"{mapping.source}: line {line}")
        actions.append(replace(action, primitive=primitive,
                               unobservable=_bookkeeping(action, repertoire.operation(primitive))))
    return replace(domain, actions=tuple(actions))


def _bookkeeping(action: Action, operation: str) -> tuple[Literal, ...]:
    """The literals of `action` no snapshot can show: when its primitive moves nothing (NIST's
    CreateKit, mapped to `none`), what its effect makes false (the kit tray stops being on the
    table as a tray when it becomes the kit) still holds in the world, so checks report it
    instead of evaluating it, as kitcomp's soap:isNotObservable does."""
    if operation != "none":
        return action.unobservable
    cleared = (e for e in action.effect if isinstance(e, Literal) and not e.positive)
    return tuple(sorted({*action.unobservable, *cleared}))
