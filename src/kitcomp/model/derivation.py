"""How a problem is derived from instance files that hold only geometry and data (NIST's): the
facts an instance file states, the rules that derive the non-spatial init facts, numeric values
and goal conditions from them, and where each derived item came from.

A rule body is a conjunction of atoms, each over variables (`?x`) or constants: a domain
predicate (the facts derived so far, the spatial ones from the geometry), a Kitting class (its
individuals), or an instance property by its local name (hasSkuObject_Sku). An atom reads the init
file unless it says `goal:`.
"""

from __future__ import annotations

from dataclasses import dataclass

KINDS = ("fact", "count", "value", "goal")
SOURCES = ("init", "goal")


@dataclass(frozen=True)
class BodyAtom:
    """One condition of a rule: a predicate, class or property over variables or constants."""

    name: str
    args: tuple[str, ...]
    source: str = "init"

    def __post_init__(self) -> None:
        if self.source not in SOURCES:
            raise ValueError(f"an atom reads the init or the goal file, not {self.source!r}")


@dataclass(frozen=True)
class Rule:
    """A derivation rule, as written on line `line` of its file.

    - fact:  `head(args) :- body`, an init fact for every way the body holds;
    - count: `head(args) = count ?v :- body`, the number of values of ?v for each binding of
      the head's arguments (0 when none), over every object of the head's parameter types;
    - value: `head(args) = N` or `head(args) = ?v :- body`, a number given or read;
    - goal:  `goal (= left(args) right(args)) :- body` or `goal head(args) :- body`.
    """

    kind: str
    head: str
    args: tuple[str, ...]
    body: tuple[BodyAtom, ...] = ()
    #: count: the variable counted; value: the number or the variable read.
    value: str = ""
    #: goal comparisons: the comparator and the right side (a function and its arguments).
    comparator: str = ""
    right: str = ""
    right_args: tuple[str, ...] = ()
    line: int = 0
    text: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown rule kind {self.kind!r}")


@dataclass(frozen=True)
class Instances:
    """What an instance file states: its individuals' classes and their property values."""

    source: str
    #: (individual, class) for every class assertion of a named individual.
    classes: tuple[tuple[str, str], ...]
    #: (property local name, subject, object): an individual's name or a literal's text.
    links: tuple[tuple[str, str, str], ...]
    #: (individual, IRI) of every named individual.
    iris: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Origin:
    """Where one derived init fact, value or goal condition came from, said in words."""

    item: str
    source: str
