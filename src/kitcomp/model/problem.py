"""A planning problem over a domain, and the pair the compiler produces."""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import pairwise
from typing import Any

from kitcomp.model.kitting import KittingObject
from kitcomp.model.numbers import Number, exact
from kitcomp.model.soap import OBJECT, Atom, Comparison, Domain, FunctionTerm, Literal, uses


@dataclass(frozen=True)
class Problem:
    """Objects, initial facts and values, and the goal; every tuple sorted. Every fact, value
    and goal condition is over the problem's objects; values are exact numbers."""

    name: str
    domain_name: str
    objects: tuple[KittingObject, ...]
    init: tuple[Atom, ...]
    values: tuple[tuple[FunctionTerm, Number], ...]
    goal: tuple[Literal | Comparison, ...]
    _types: dict[str, str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not _increasing([o.name for o in self.objects]):
            raise ValueError("problem objects must be unique and sorted by name")
        if not _increasing([(a.predicate, a.args) for a in self.init]):
            raise ValueError("init facts must be unique and sorted")
        if not _increasing([(t.function, t.args) for t, _ in self.values]):
            raise ValueError("numeric init values must be unique per term and sorted")
        if not self.goal:
            raise ValueError(f"problem {self.name} has an empty goal")
        object.__setattr__(self, "values", tuple((t, exact(v)) for t, v in self.values))
        object.__setattr__(self, "_types", {o.name: o.type for o in self.objects})
        types = self._types
        for atom in self.init:
            if not all(a in types for a in atom.args):
                self._unknown(f"init fact {atom.text()}", atom.args)
        for term, value in self.values:
            if not all(a in types for a in term.args):
                self._unknown(f"init value {term.equals_text(value)}", term.args)
        for g in self.goal:
            for _, _, args in uses(g):
                self._unknown(f"goal condition {g.text()}", args)

    def _unknown(self, where: str, args: tuple[str, ...]) -> None:
        for a in args:
            if a not in self._types:
                raise ValueError(f"{where} names {a}, which is not an object of problem "
                                 f"{self.name}")

    def object_type(self, name: str) -> str:
        """The Kitting class of object `name`; KeyError if there is none."""
        return self._types[name]

    def type_map(self) -> dict[str, str]:
        """Object name -> Kitting class, for every object (a new dict)."""
        return dict(self._types)


@dataclass(frozen=True)
class Compiled:
    """What `load` returns: a domain and a problem that refer to it. The problem's objects are
    of the domain's types, and its facts, values and goal use the domain's predicates and
    functions with their arities."""

    domain: Domain
    problem: Problem

    def __post_init__(self) -> None:
        declared = {t.name for t in self.domain.types} | {OBJECT}
        for o in self.problem.objects:
            if o.type not in declared:
                raise ValueError(f"object {o.name} is of type {o.type}, which domain "
                                 f"{self.domain.name} does not declare")
        misuse = self.domain.misuse
        for atom in self.problem.init:
            wrong = misuse("predicate", atom.predicate, len(atom.args))
            if wrong:
                raise ValueError(f"init fact {atom.text()} uses {wrong}")
        for term, value in self.problem.values:
            wrong = misuse("function", term.function, len(term.args))
            if wrong:
                raise ValueError(f"init value {term.equals_text(value)} uses {wrong}")
        for g in self.problem.goal:
            self.domain.check_use(g, f"goal condition {g.text()}")


def _increasing(keys: list[Any]) -> bool:
    """Whether `keys` are strictly increasing (sorted and unique): one pass, no sort."""
    return all(a < b for a, b in pairwise(keys))
