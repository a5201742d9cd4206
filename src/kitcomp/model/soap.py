"""SOAP ontology values: predicates, functions and actions of a planning domain."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from fractions import Fraction

from kitcomp.model.classes import ClassTree
from kitcomp.model.kitting import KittingClass
from kitcomp.model.numbers import Number, exact
from kitcomp.model.primitive import Primitive
from kitcomp.model.text import PLAIN, Naming, number, sexp

#: The root type of PDDL, which every type is under.
OBJECT = "object"
COMPARATORS = ("<", "<=", "=", ">=", ">")
UPDATES = ("assign", "decrease", "increase")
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


@dataclass(frozen=True, order=True)
class Atom:
    """A predicate applied to arguments: variable names in an action, objects in a problem."""

    predicate: str
    args: tuple[str, ...] = ()

    def text(self, names: Naming = PLAIN) -> str:
        """`(part-location-partstray part_a_1 parts_tray_a)`, as messages show it."""
        return sexp(names.predicate(self.predicate), map(names.arg, self.args))


@dataclass(frozen=True, order=True)
class Literal:
    """An atom or its negation."""

    atom: Atom
    positive: bool = True

    def text(self, names: Naming = PLAIN) -> str:
        """`(p a b)` or `(not (p a b))`, as messages show it."""
        atom = self.atom.text(names)
        return atom if self.positive else f"(not {atom})"


@dataclass(frozen=True, order=True)
class FunctionTerm:
    """A numeric function applied to arguments."""

    function: str
    args: tuple[str, ...]

    def text(self, names: Naming = PLAIN) -> str:
        """`(quantity-of-parts-in-partstray parts_tray_a)`, as messages show it."""
        return sexp(names.function(self.function), map(names.arg, self.args))

    def equals_text(self, value: Number, names: Naming = PLAIN) -> str:
        """`(= (quantity-kit kit_1 tray_a) 2)`: the term's value, as an init states it."""
        return f"(= {self.text(names)} {number(value)})"


#: A side of a comparison: a function term or a constant (exact: kitcomp.model.numbers).
Numeric = FunctionTerm | Number


def numeric_key(side: Numeric) -> tuple[object, ...]:
    """Sort key of a comparison side: constants first, then terms by name and arguments."""
    if isinstance(side, FunctionTerm):
        return (1, side.function, side.args)
    return (0, side)


def side_text(side: Numeric, names: Naming = PLAIN) -> str:
    """A comparison side as PDDL writes it: a term, or a number exactly."""
    return side.text(names) if isinstance(side, FunctionTerm) else number(side)


def _side(side: object) -> Numeric:
    if isinstance(side, FunctionTerm):
        return side
    if isinstance(side, bool) or not isinstance(side, int | float | Fraction):
        raise ValueError(f"a comparison side must be a function term or a number: {side!r}")
    return exact(side)


@dataclass(frozen=True)
class Comparison:
    """A FunctionBool: two numeric sides compared, each a function term or a constant."""

    comparator: str
    left: Numeric
    right: Numeric

    def __post_init__(self) -> None:
        if self.comparator not in COMPARATORS:
            raise ValueError(f"unknown comparator {self.comparator!r}")
        object.__setattr__(self, "left", _side(self.left))
        object.__setattr__(self, "right", _side(self.right))

    def terms(self) -> tuple[FunctionTerm, ...]:
        """The function terms among its two sides."""
        return tuple(s for s in (self.left, self.right) if isinstance(s, FunctionTerm))

    def text(self, names: Naming = PLAIN) -> str:
        """`(< (quantity-kit kit_1 tray_a) 4)`, as messages show it."""
        return (f"({self.comparator} {side_text(self.left, names)} "
                f"{side_text(self.right, names)})")

    def seen_text(self, value: Callable[[FunctionTerm], Number | None]) -> str:
        """The comparison with the values its terms had: `(< (quantity-kit kit_1 tray_a)
        (capacity-kit kit_1 tray_a)) [(quantity-kit kit_1 tray_a) is 2, (capacity-kit kit_1
        tray_a) is 2]`."""
        seen = []
        for term in self.terms():
            found = value(term)
            seen.append(f"{term.text()} is {'undefined' if found is None else number(found)}")
        return f"{self.text()} [{', '.join(seen)}]"


@dataclass(frozen=True, order=True)
class NumericEffect:
    """An increase, decrease or assign of a function term by a constant."""

    update: str
    term: FunctionTerm
    value: Number

    def __post_init__(self) -> None:
        if self.update not in UPDATES:
            raise ValueError(f"unknown numeric update {self.update!r}")
        object.__setattr__(self, "value", exact(self.value))

    def text(self, names: Naming = PLAIN) -> str:
        """`(increase (quantity-kit kit_1 tray_a) 1)`, as PDDL writes it."""
        return f"({self.update} {self.term.text(names)} {number(self.value)})"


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
    primitive: Primitive = field(default=Primitive(), compare=False)
    #: Literals of the precondition or effect that are bookkeeping no snapshot can show.
    unobservable: tuple[Literal, ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        names = [p.name for p in self.parameters]
        if len(set(names)) != len(names):
            raise ValueError(f"action {self.name} repeats a parameter name")
        if not self.effect:
            raise ValueError(f"action {self.name} has no effect")
        known = set(names)
        if self.primitive.parameter and self.primitive.parameter not in known:
            raise ValueError(f"action {self.name}'s primitive acts on ?{self.primitive.parameter}"
                             ", not one of its parameters")
        for used in _variables(self.precondition, self.effect):
            if used not in known:
                raise ValueError(f"action {self.name} uses ?{used}, not one of its parameters")

    def parameter_type(self, name: str) -> str:
        """The type of parameter `name`."""
        for p in self.parameters:
            if p.name == name:
                return p.type
        raise KeyError(name)


def uses(item: Condition | EffectItem) -> Iterator[tuple[str, str, tuple[str, ...]]]:
    """What a condition or effect names: ("predicate" or "function", name, arguments)."""
    if isinstance(item, Literal):
        yield "predicate", item.atom.predicate, item.atom.args
    elif isinstance(item, Comparison):
        for term in item.terms():
            yield "function", term.function, term.args
    else:
        yield "function", item.term.function, item.term.args


def _variables(*groups: Iterable[Condition | EffectItem]) -> Iterator[str]:
    for group in groups:
        for item in group:
            for _, _, args in uses(item):
                yield from args


@dataclass(frozen=True)
class Domain:
    """A planning domain: the type tree, predicates, functions and actions, each sorted by name."""

    name: str
    types: tuple[KittingClass, ...]
    predicates: tuple[PredicateDef, ...]
    functions: tuple[FunctionDef, ...]
    actions: tuple[Action, ...]
    tree: ClassTree = field(init=False, repr=False, compare=False)
    _predicates: dict[str, PredicateDef] = field(init=False, repr=False, compare=False)
    _functions: dict[str, FunctionDef] = field(init=False, repr=False, compare=False)
    _actions: dict[str, Action] = field(init=False, repr=False, compare=False)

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
        object.__setattr__(self, "tree", ClassTree(self.types))
        object.__setattr__(self, "_predicates", {p.name: p for p in self.predicates})
        object.__setattr__(self, "_functions", {f.name: f for f in self.functions})
        object.__setattr__(self, "_actions", {a.name: a for a in self.actions})
        self._check_types()
        for action in self.actions:
            for item in (*action.precondition, *action.effect):
                self.check_use(item, f"action {action.name}")

    def _check_types(self) -> None:
        """Every parameter of a predicate, function or action is of a declared type."""
        declared = {t.name for t in self.types} | {OBJECT}
        typed: list[tuple[str, tuple[str, ...]]] = [
            (f"predicate {p.name}", p.params) for p in self.predicates]
        typed += [(f"function {f.name}", f.params) for f in self.functions]
        typed += [(f"action {a.name}", tuple(p.type for p in a.parameters)) for a in self.actions]
        for owner, params in typed:
            for t in params:
                if t not in declared:
                    raise ValueError(f"{owner} takes a parameter of type {t}, which the domain "
                                     "does not declare")

    def check_use(self, item: Condition | EffectItem, owner: str) -> None:
        """ValueError unless the predicates and functions `item` names are the domain's, each
        with as many arguments as it takes (`owner` says where `item` is, for the message)."""
        for kind, name, args in uses(item):
            wrong = self.misuse(kind, name, len(args))
            if wrong:
                raise ValueError(f"{owner} uses {wrong}")

    def misuse(self, kind: str, name: str, arity: int) -> str:
        """'' when the domain declares `kind` ("predicate" or "function") `name` with `arity`
        parameters, else what is wrong."""
        found = (self._predicates if kind == "predicate" else self._functions).get(name)
        if found is None:
            return f"{kind} {name}, which the domain does not declare"
        if len(found.params) != arity:
            return f"{kind} {name} with {arity} argument(s); it takes {len(found.params)}"
        return ""

    def predicate(self, name: str) -> PredicateDef:
        """The predicate kind called `name`; KeyError if there is none."""
        return self._predicates[name]

    def function(self, name: str) -> FunctionDef:
        """The function kind called `name`; KeyError if there is none."""
        return self._functions[name]

    def action(self, name: str) -> Action:
        """The action called `name`; KeyError if there is none."""
        return self._actions[name]

    def find_predicate(self, name: str) -> PredicateDef | None:
        """The predicate kind called `name`, or None."""
        return self._predicates.get(name)

    def find_function(self, name: str) -> FunctionDef | None:
        """The function kind called `name`, or None."""
        return self._functions.get(name)

    def find_action(self, name: str) -> Action | None:
        """The action called `name`, or None."""
        return self._actions.get(name)

    def named_types(self) -> frozenset[str]:
        """The types an action parameter, a predicate or a function names: an individual of one
        of them (or of a class below) is an object of a problem, others are not."""
        return frozenset({p.type for a in self.actions for p in a.parameters}
                         | {t for p in self.predicates for t in p.params}
                         | {t for f in self.functions for t in f.params})

    def changed_predicates(self) -> frozenset[str]:
        """The predicates some action's effect makes true or false; the others are static (what
        the init states of them holds throughout)."""
        return frozenset(e.atom.predicate for a in self.actions for e in a.effect
                         if isinstance(e, Literal))

    def ancestors(self, type_name: str) -> tuple[str, ...]:
        """`type_name` and its superclasses, nearest first."""
        return self.tree.ancestors(type_name)

    def is_subtype(self, type_name: str, of: str) -> bool:
        """Whether `type_name` is `of` or one of its subclasses."""
        return self.tree.is_a(type_name, of)


def condition_key(item: Condition) -> tuple[object, ...]:
    """Sort order of conditions: positive, then negative literals, then comparisons."""
    if isinstance(item, Literal):
        return (0 if item.positive else 1, item.atom.predicate, item.atom.args)
    return (2, numeric_key(item.left), item.comparator, numeric_key(item.right))


def effect_key(item: EffectItem) -> tuple[object, ...]:
    """Sort order of effects: deletions, additions, then numeric updates."""
    if isinstance(item, Literal):
        return (1 if item.positive else 0, item.atom.predicate, item.atom.args)
    return (2, item.term.function, item.term.args, item.update, item.value)
