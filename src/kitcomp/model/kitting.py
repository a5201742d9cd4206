"""Kitting ontology values: classes of the hierarchy and the individuals of a cell."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, order=True)
class KittingClass:
    """A class of the Kitting ontology; `parent` is None only for the roots."""

    name: str
    iri: str
    parent: str | None = None
    comment: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("a Kitting class needs a name")
        if self.parent == self.name:
            raise ValueError(f"class {self.name} cannot be its own parent")


@dataclass(frozen=True, order=True)
class KittingObject:
    """An individual of the cell (robot_1, part_a_1, ...) and its Kitting class."""

    name: str
    type: str
    iri: str

    def __post_init__(self) -> None:
        if not self.name or not self.type:
            raise ValueError("an object needs a name and a class")
