"""Geometry: poses, shapes, world-frame bounds, and per-axis RCC8 relations (numpy only).

Nothing here imports the rest of kitcomp: `bounds_arrays` takes anything with an `objects`
sequence whose items have `lo` and `hi` (a `kitcomp.model.scene.Scene` does).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from kitcomp.geometry.pose import (
    AXIS_TOLERANCE,
    IDENTITY,
    GeometryError,
    Matrix4,
    Pose,
    Vec3,
    compose,
    matrix_from_tuple,
    matrix_to_tuple,
    transform_points,
)
from kitcomp.geometry.rcc8 import (
    CONVERSE,
    CONVERSE_CODES,
    RCC8,
    Axis,
    Direction,
    converse_codes,
    describe,
    direction_1d,
    directions,
    directions_between,
    gap_1d,
    gaps,
    gaps_between,
    relation_1d,
    relations,
    relations_between,
)
from kitcomp.geometry.shapes import Box, Cylinder, Mesh, Shape, world_bounds

__all__ = [
    "AXIS_TOLERANCE",
    "CONVERSE",
    "CONVERSE_CODES",
    "IDENTITY",
    "RCC8",
    "Axis",
    "Box",
    "Cylinder",
    "Direction",
    "GeometryError",
    "HasBounds",
    "HasObjects",
    "Matrix4",
    "Mesh",
    "Pose",
    "Shape",
    "Vec3",
    "bounds_arrays",
    "compose",
    "converse_codes",
    "describe",
    "direction_1d",
    "directions",
    "directions_between",
    "gap_1d",
    "gaps",
    "gaps_between",
    "matrix_from_tuple",
    "matrix_to_tuple",
    "relation_1d",
    "relations",
    "relations_between",
    "transform_points",
    "world_bounds",
]


class HasBounds(Protocol):
    """An object with world-frame axis-aligned bounds."""

    @property
    def lo(self) -> Vec3: ...

    @property
    def hi(self) -> Vec3: ...


class HasObjects(Protocol):
    """A scene: a sequence of bounded objects."""

    @property
    def objects(self) -> Sequence[HasBounds]: ...


def bounds_arrays(scene: HasObjects) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(lo, hi), each (N, 3), of the scene's objects in order, for the vectorised relations."""
    n = len(scene.objects)
    lo = np.array([o.lo for o in scene.objects], dtype=np.float64).reshape(n, 3)
    hi = np.array([o.hi for o in scene.objects], dtype=np.float64).reshape(n, 3)
    return lo, hi
