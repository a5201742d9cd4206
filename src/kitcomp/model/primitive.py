"""Robot primitives: what the robot does to carry out an action (soap:hasAction_Primitive), and
the kinds of primitive the ontology declares.

A primitive kind (soap:PrimitiveKind, e.g. pick) names one of the robot's `OPERATIONS` and its
parameters in order: an object the action names, a number or a word. An action's primitive is a
kind with its arguments ("pick part", "dwell 2.5", "signal press start"). Which kinds exist, and
which classes take what is placed *in* them, is data (soap.owl, kitting.owl; for NIST's SOAP,
ontologies/nist-kitting.primitives); the operations are what kitcomp's kinematic model and CRCL
writer know how to do.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: What the robot can do: grasp an object, release what it holds into or onto one, attach or
#: detach an end effector at a holder, sense an object, wait, signal a machine, or nothing.
OPERATIONS = ("grasp", "release", "attach", "detach", "sense", "wait", "signal", "none")
#: What a primitive's parameter is: one of the action's objects, a number, or a word.
PARAMETER_KINDS = ("object", "number", "text")


@dataclass(frozen=True)
class PrimitiveParameter:
    """A parameter of a primitive kind: its name and what it is."""

    name: str
    kind: str

    def __post_init__(self) -> None:
        if self.kind not in PARAMETER_KINDS:
            raise ValueError(f"a primitive parameter is one of {', '.join(PARAMETER_KINDS)}, "
                             f"not {self.kind!r}")


@dataclass(frozen=True)
class PrimitiveKind:
    """A kind of primitive the ontology declares: its name, operation and parameters."""

    name: str
    operation: str
    parameters: tuple[PrimitiveParameter, ...] = ()
    comment: str = ""

    def __post_init__(self) -> None:
        if self.operation not in OPERATIONS:
            raise ValueError(f"primitive kind {self.name}: the operation is one of "
                             f"{', '.join(OPERATIONS)}, not {self.operation!r}")
        if sum(p.kind == "object" for p in self.parameters) > 1:
            raise ValueError(f"primitive kind {self.name} acts on at most one object")


@dataclass(frozen=True)
class Primitive:
    """An action's primitive: its kind, the action parameter it acts on ("" for none) and its
    other arguments (numbers and words), in the kind's order."""

    kind: str = "none"
    parameter: str = ""
    values: tuple[str, ...] = ()

    @staticmethod
    def words(text: str) -> list[str]:
        """The words of an annotation: the kind, then its arguments."""
        return text.split()

    def text(self) -> str:
        """The annotation's form: kind and arguments."""
        return " ".join([self.kind, *([self.parameter] if self.parameter else []),
                         *self.values])


@dataclass(frozen=True)
class Repertoire:
    """What the robot of a cell can do: the primitive kinds, and the Kitting classes that are
    containers (what is placed on an object of such a class, or of a class below it, goes in)."""

    kinds: tuple[PrimitiveKind, ...] = ()
    containers: tuple[str, ...] = ()
    #: The files the kinds and containers were read from.
    source: str = ""
    _kinds: dict[str, PrimitiveKind] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_kinds", {k.name: k for k in self.kinds})

    def kind(self, name: str) -> PrimitiveKind | None:
        """The declared kind called `name`."""
        return self._kinds.get(name)

    def operation(self, primitive: Primitive) -> str:
        """The operation of `primitive` ("none" for a kind nobody declared: see the loaders,
        which refuse it)."""
        kind = self._kinds.get(primitive.kind)
        return kind.operation if kind is not None else "none"
