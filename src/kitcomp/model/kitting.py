"""Kitting ontology values: classes of the hierarchy and the individuals of a cell."""

from __future__ import annotations

import re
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


def natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    """Sort key for object names that puts kit_2 before kit_10."""
    return tuple((1, int(t)) if t.isdigit() else (0, t) for t in re.split(r"(\d+)", name) if t)
