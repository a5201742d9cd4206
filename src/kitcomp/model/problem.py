"""A planning problem over a domain, and the pair the compiler produces."""

from __future__ import annotations

from dataclasses import dataclass, field

from kitcomp.model.kitting import KittingObject
from kitcomp.model.soap import Atom, Comparison, Domain, FunctionTerm, Literal


@dataclass(frozen=True)
class Problem:
    """Objects, initial facts and values, and the goal; every tuple sorted."""

    name: str
    domain_name: str
    objects: tuple[KittingObject, ...]
    init: tuple[Atom, ...]
    values: tuple[tuple[FunctionTerm, float], ...]
    goal: tuple[Literal | Comparison, ...]
    _types: dict[str, str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = [o.name for o in self.objects]
        if names != sorted(set(names)):
            raise ValueError("problem objects must be unique and sorted by name")
        if list(self.init) != sorted(set(self.init)):
            raise ValueError("init facts must be unique and sorted")
        terms = [t for t, _ in self.values]
        if terms != sorted(set(terms)):
            raise ValueError("numeric init values must be unique per term and sorted")
        if not self.goal:
            raise ValueError(f"problem {self.name} has an empty goal")
        object.__setattr__(self, "_types", {o.name: o.type for o in self.objects})

    def object_type(self, name: str) -> str:
        """The Kitting class of object `name`; KeyError if there is none."""
        return self._types[name]

    def type_map(self) -> dict[str, str]:
        """Object name -> Kitting class, for every object (a new dict)."""
        return dict(self._types)


@dataclass(frozen=True)
class Compiled:
    """What `load` returns: a domain and a problem that refer to it."""

    domain: Domain
    problem: Problem
