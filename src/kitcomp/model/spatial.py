"""Spatial formulas (seed 4.2.2): RCC8 tests per axis, intermediate relations, predicates.

A formula is evaluated on an ordered pair of scene objects (a, b). `Shift` moves to another pair:
`converse` to (b, a); `everyOtherAsFirst` / `someOtherAsFirst` to (s, a) for every / some other
object s; `everyOtherAsSecond` / `someOtherAsSecond` to (a, s). "Other" means any object but a and
b; a quantifier with `of` set counts only the other objects of that Kitting class (and its
subclasses). A two-parameter predicate P(x, y) is its formula on (x, y). A one-parameter predicate
P(x) whose formula starts with a quantifier (or is a conjunction or disjunction of quantifiers) is
that formula on (x, x); otherwise it holds when its formula holds on (x, y) for some other object y
(the seed: "tested with every object in the environment in lieu of the second parameter").
"""

from __future__ import annotations

from dataclasses import dataclass

AXES = ("x", "y", "z")
RCC8_NAMES = ("DC", "EC", "PO", "EQ", "TPP", "NTPP", "TPPi", "NTPPi")
DIRECTION_NAMES = ("Plus", "Minus")
SHIFTS = ("converse", "everyOtherAsFirst", "everyOtherAsSecond", "someOtherAsFirst",
          "someOtherAsSecond")
QUANTIFIERS = SHIFTS[1:]


@dataclass(frozen=True)
class AxisTest:
    """An RCC8_Relation class: one relation (or direction) along one axis, e.g. Z-EC."""

    name: str
    axis: str
    relation: str

    def __post_init__(self) -> None:
        if self.axis not in AXES:
            raise ValueError(f"axis {self.axis!r} is not one of x, y, z")
        if self.relation not in RCC8_NAMES + DIRECTION_NAMES:
            raise ValueError(f"relation {self.relation!r} is not an RCC8 relation or Plus/Minus")


@dataclass(frozen=True)
class RelationUse:
    """A named intermediate relation used inside another formula."""

    name: str


@dataclass(frozen=True)
class AllOf:
    """Conjunction (owl:intersectionOf)."""

    items: tuple[Formula, ...]


@dataclass(frozen=True)
class AnyOf:
    """Disjunction (owl:unionOf)."""

    items: tuple[Formula, ...]


@dataclass(frozen=True)
class Negation:
    """Negation (owl:complementOf)."""

    item: Formula


@dataclass(frozen=True)
class Shift:
    """The body evaluated on another pair, or quantified over the other objects (of class `of`,
    when given: NIST's groups name the class the quantified object must have)."""

    kind: str
    body: Formula
    of: str = ""

    def __post_init__(self) -> None:
        if self.kind not in SHIFTS:
            raise ValueError(f"unknown shift {self.kind!r}")
        if self.of and self.kind == "converse":
            raise ValueError("a converse shift quantifies over nothing; it takes no class")


Formula = AxisTest | RelationUse | AllOf | AnyOf | Negation | Shift


@dataclass(frozen=True)
class SpatialDef:
    """A named formula: an intermediate relation or the meaning of a spatial predicate."""

    name: str
    formula: Formula
    comment: str = ""


@dataclass(frozen=True)
class SpatialModel:
    """The intermediate relations and spatial predicates of the ontologies, sorted by name."""

    relations: tuple[SpatialDef, ...]
    predicates: tuple[SpatialDef, ...]

    def __post_init__(self) -> None:
        names = {r.name for r in self.relations}
        for group in (self.relations, self.predicates):
            if [d.name for d in group] != sorted({d.name for d in group}):
                raise ValueError("spatial definitions must be unique and sorted by name")
            for d in group:
                for used in uses(d.formula):
                    if used not in names:
                        raise ValueError(f"{d.name} uses {used}, which is not a defined relation")

    def relation(self, name: str) -> SpatialDef:
        """The intermediate relation called `name`."""
        return next(r for r in self.relations if r.name == name)

    def predicate(self, name: str) -> SpatialDef | None:
        """The spatial meaning of predicate `name`, or None if it is not spatial."""
        return next((p for p in self.predicates if p.name == name), None)


def uses(formula: Formula) -> set[str]:
    """Names of the intermediate relations `formula` refers to directly."""
    if isinstance(formula, RelationUse):
        return {formula.name}
    if isinstance(formula, AllOf | AnyOf):
        return set().union(*(uses(i) for i in formula.items))
    if isinstance(formula, Negation):
        return uses(formula.item)
    if isinstance(formula, Shift):
        return uses(formula.body)
    return set()


def starts_with_quantifier(formula: Formula) -> bool:
    """Whether `formula` is a quantifier over the other objects at its top, or a conjunction or
    disjunction of such quantifiers (robot-empty: every other object does not hang from it, and
    some other object is mounted on it)."""
    if isinstance(formula, AllOf | AnyOf):
        return bool(formula.items) and all(starts_with_quantifier(i) for i in formula.items)
    return isinstance(formula, Shift) and formula.kind in QUANTIFIERS
