"""SOAP ontology values: predicates, functions and actions of a planning domain."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import TypeVar

from kitcomp.model.kitting import KittingClass

COMPARATORS = ("<", "<=", "=", ">=", ">")
UPDATES = ("assign", "decrease", "increase")
PRIMITIVES = ("pick", "place", "tool-on", "tool-off", "look", "none")
MAX_PREDICATE_ARITY = 2


@dataclass(frozen=True, order=True)
class PredicateDef:
    """A predicate kind: name, parameter types in order, and its comment."""

    name: str
    params: tuple[str, ...]
    iri: str = field(default="", compare=False)
    comment: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        if len(self.params) > MAX_PREDICATE_ARITY:
            raise ValueError(
                f"predicate {self.name} has {len(self.params)} parameters; at most 2"
            )


@dataclass(frozen=True, order=True)
class FunctionDef:
    """A numeric function kind: name, parameter types in order, and its comment."""

    name: str
    params: tuple[str, ...]
    iri: str = field(default="", compare=False)
    comment: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        if not self.params:
            raise ValueError(f"function {self.name} needs at least one parameter")


@dataclass(frozen=True, order=True)
class Atom:
    """A predicate applied to arguments: variable names in an action, objects in a problem."""

    predicate: str
    args: tuple[str, ...] = ()


@dataclass(frozen=True, order=True)
class Literal:
    """An atom or its negation."""

    atom: Atom
    positive: bool = True


@dataclass(frozen=True, order=True)
class FunctionTerm:
    """A numeric function applied to arguments."""

    function: str
    args: tuple[str, ...]


@dataclass(frozen=True, order=True)
class Comparison:
    """A FunctionBool: two function terms compared."""

    comparator: str
    left: FunctionTerm
    right: FunctionTerm

    def __post_init__(self) -> None:
        if self.comparator not in COMPARATORS:
            raise ValueError(f"unknown comparator {self.comparator!r}")


@dataclass(frozen=True, order=True)
class NumericEffect:
    """An increase, decrease or assign of a function term by a constant."""

    update: str
    term: FunctionTerm
    value: float

    def __post_init__(self) -> None:
        if self.update not in UPDATES:
            raise ValueError(f"unknown numeric update {self.update!r}")


Condition = Literal | Comparison
EffectItem = Literal | NumericEffect


@dataclass(frozen=True)
class Parameter:
    """An action parameter: its variable name (without ?) and Kitting type."""

    name: str
    type: str


@dataclass(frozen=True)
class Action:
    """A PDDL action: parameters in order, precondition and effect as sorted tuples."""

    name: str
    parameters: tuple[Parameter, ...]
    precondition: tuple[Condition, ...]
    effect: tuple[EffectItem, ...]
    iri: str = field(default="", compare=False)
    comment: str = field(default="", compare=False)
    #: The robot primitive and the parameter it acts on, e.g. "pick part" (soap.owl annotation).
    primitive: str = field(default="", compare=False)
    #: Literals of the precondition or effect that are bookkeeping no snapshot can show.
    unobservable: tuple[Literal, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"action {self.name} repeats a parameter name")
        if not self.effect:
            raise ValueError(f"action {self.name} has no effect")
        known = set(names)
        for used in _variables(self.precondition, self.effect):
            if used not in known:
                raise ValueError(f"action {self.name} uses ?{used}, not one of its parameters")

    def parameter_type(self, name: str) -> str:
        """The type of parameter `name`."""
        for p in self.parameters:
            if p.name == name:
                return p.type
        raise KeyError(name)


def _variables(*groups: Iterable[Condition | EffectItem]) -> Iterator[str]:
    for group in groups:
        for item in group:
            if isinstance(item, Literal):
                yield from item.atom.args
            elif isinstance(item, Comparison):
                yield from item.left.args
                yield from item.right.args
            else:
                yield from item.term.args


@dataclass(frozen=True)
class Domain:
    """A planning domain: the type tree, predicates, functions and actions, each sorted by name."""

    name: str
    types: tuple[KittingClass, ...]
    predicates: tuple[PredicateDef, ...]
    functions: tuple[FunctionDef, ...]
    actions: tuple[Action, ...]

    def __post_init__(self) -> None:
        for kind, items in (
            ("type", self.types),
            ("predicate", self.predicates),
            ("function", self.functions),
            ("action", self.actions),
        ):
            names = [i.name for i in items]
            if names != sorted(set(names)):
                raise ValueError(f"domain {kind}s must be unique and sorted by name")

    def predicate(self, name: str) -> PredicateDef:
        """The predicate kind called `name`."""
        return _by_name(self.predicates, name)

    def function(self, name: str) -> FunctionDef:
        """The function kind called `name`."""
        return _by_name(self.functions, name)

    def action(self, name: str) -> Action:
        """The action called `name`."""
        return _by_name(self.actions, name)

    def ancestors(self, type_name: str) -> tuple[str, ...]:
        """`type_name` and its superclasses, nearest first."""
        parents = {t.name: t.parent for t in self.types}
        chain: list[str] = []
        current: str | None = type_name
        while current is not None and current not in chain:
            chain.append(current)
            current = parents.get(current)
        return tuple(chain)

    def is_subtype(self, type_name: str, of: str) -> bool:
        """Whether `type_name` is `of` or one of its subclasses."""
        return of in self.ancestors(type_name)


_Named = TypeVar("_Named", PredicateDef, FunctionDef, Action)


def _by_name(items: tuple[_Named, ...], name: str) -> _Named:
    for item in items:
        if item.name == name:
            return item
    raise KeyError(name)


def condition_key(item: Condition) -> tuple[object, ...]:
    """Sort order of conditions: positive, then negative literals, then comparisons."""
    if isinstance(item, Literal):
        return (0 if item.positive else 1, item.atom.predicate, item.atom.args)
    return (2, item.left.function, item.left.args, item.comparator, item.right.function,
            item.right.args)


def effect_key(item: EffectItem) -> tuple[object, ...]:
    """Sort order of effects: deletions, additions, then numeric updates."""
    if isinstance(item, Literal):
        return (1 if item.positive else 0, item.atom.predicate, item.atom.args)
    return (2, item.term.function, item.term.args, item.update, item.value)
