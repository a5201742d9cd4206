"""What the ontologies know, before any cell: the domain, the spatial formulas, the class tree."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from kitcomp.model.classes import ClassTree
from kitcomp.model.fmea import FailureMode
from kitcomp.model.kitting import KittingClass
from kitcomp.model.primitive import Repertoire
from kitcomp.model.soap import Domain
from kitcomp.model.spatial import SpatialModel


class Dialect(enum.Enum):
    """Whose SOAP vocabulary a set of ontology files uses, told once by their namespaces."""

    #: kitcomp's own (ontologies/soap.owl): init and goal files may state their facts.
    KITCOMP = "kitcomp"
    #: NIST's (soapClasses.owl, soapInstances.owl): the problem is derived from the geometry.
    NIST = "nist"


@dataclass(frozen=True)
class Knowledge:
    """The planning domain, the spatial model, every Kitting class, the failure modes, and what
    the robot can do."""

    domain: Domain
    spatial: SpatialModel
    classes: tuple[KittingClass, ...]
    failure_modes: tuple[FailureMode, ...] = ()
    #: Whose SOAP vocabulary the ontologies use.
    dialect: Dialect = Dialect.KITCOMP
    #: What the robot can do (primitive kinds) and which classes are containers.
    repertoire: Repertoire = field(default_factory=Repertoire)
    tree: ClassTree = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "tree", ClassTree(self.classes))

    def failure_modes_of(self, action: str, phase: str) -> tuple[FailureMode, ...]:
        """The failure modes of `action` that show in `phase` ("pre" or "post")."""
        return tuple(m for m in self.failure_modes if m.action == action and m.phase == phase)

    def is_container(self, cls: str) -> bool:
        """Whether what is placed on an object of class `cls` goes into it (kit:isContainer on
        `cls` or a class above it)."""
        return any(self.tree.is_a(cls, c) for c in self.repertoire.containers)

    def class_names(self) -> set[str]:
        """Names of every Kitting class."""
        return set(self.tree.names)

    def is_subclass(self, name: str, of: str) -> bool:
        """Whether Kitting class `name` is `of` or below it."""
        return self.tree.is_a(name, of)
