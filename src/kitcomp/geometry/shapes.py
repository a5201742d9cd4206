"""Shapes in their own frame, and their world-frame axis-aligned bounds under a pose.

Frames follow the NIST kitting workstation convention:
- Box(length, width, height): origin in the middle of the bottom face, Z up through the box,
  X along the length, Y along the width. Local extent [-L/2, L/2] x [-W/2, W/2] x [0, H].
- Cylinder(radius, height): origin at the centre of the bottom disc, axis along Z.
  Local extent [-r, r] x [-r, r] x [0, H].
- Mesh(vertices): the vertices as given, in the object's frame.

A box or cylinder may sit higher or lower on its object's Z axis: `base` is the height of its
bottom face in the object's frame (default 0). A tool whose frame is its tool point (a vacuum
cup's face, Z pointing out of the tool) has its body behind the frame: base = -height.

Spatial relations are computed on WORLD-FRAME AXIS-ALIGNED BOUNDS (lo, hi) of each shape. For an
object whose axes are aligned with the world (tables, trays, boxes resting on them; any yaw by a
multiple of 90 degrees) these bounds are exact. For a tilted or arbitrarily yawed object they
over-approximate its extent: the bounds of a box yawed 45 degrees are sqrt(2) times wider than the
box, so a tilted object may be reported in contact (EC) or overlapping (PO) where it is not.
World bounds are used because the published RCC8 relations are per world axis (X-EC, Z-Plus, ...)
and "on top of" needs a common up direction for both objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from kitcomp.geometry.pose import GeometryError, transform_points

Bounds = tuple[NDArray[np.float64], NDArray[np.float64]]


def _finite(kind: str, field: str, value: float) -> None:
    if not math.isfinite(value):
        raise GeometryError(field, f"{kind} {field} {value} is not a finite number")


def _positive(kind: str, field: str, value: float) -> None:
    _finite(kind, field, value)
    if value <= 0.0:
        raise GeometryError(field, f"{kind} {field} must be positive, got {value:g}")


def _check_solid(kind: str, sizes: dict[str, float], base: float) -> None:
    """A box's or cylinder's sizes positive and its base finite; the first that is not is named."""
    for name, value in sizes.items():
        _positive(kind, name, value)
    _finite(kind, "base", base)


@dataclass(frozen=True)
class Box:
    """A box: origin in the middle of the bottom face, X along the length, Z up."""

    length: float
    width: float
    height: float
    base: float = 0.0

    def __post_init__(self) -> None:
        _check_solid("box", {"length": self.length, "width": self.width, "height": self.height},
                     self.base)

    def corners(self) -> NDArray[np.float64]:
        """The 8 corners (8, 3) in the box's own frame."""
        hl, hw = self.length / 2.0, self.width / 2.0
        return np.array(
            [[x, y, z] for x in (-hl, hl) for y in (-hw, hw)
             for z in (self.base, self.base + self.height)],
            dtype=np.float64,
        )

    def world_bounds(self, transform: NDArray[np.float64]) -> Bounds:
        """Axis-aligned bounds (lo[3], hi[3]) of the box under the 4x4 `transform`."""
        return points_bounds(transform_points(transform, self.corners()))


@dataclass(frozen=True)
class Cylinder:
    """A cylinder: origin at the centre of the bottom disc, axis along Z."""

    radius: float
    height: float
    base: float = 0.0

    def __post_init__(self) -> None:
        _check_solid("cylinder", {"radius": self.radius, "height": self.height}, self.base)

    def world_bounds(self, transform: NDArray[np.float64]) -> Bounds:
        """Exact axis-aligned bounds of the cylinder under the 4x4 `transform`.

        The two end discs have centres p0, p1; a disc of radius r with unit normal a spans
        r * sqrt(1 - a_i^2) either side of its centre along world axis i.
        """
        m = np.asarray(transform, dtype=np.float64)
        axis = m[:3, 2] / np.linalg.norm(m[:3, 2])
        p0 = m[:3, 3] + axis * self.base
        p1 = p0 + axis * self.height
        reach = self.radius * np.sqrt(np.clip(1.0 - axis * axis, 0.0, 1.0))
        return np.minimum(p0, p1) - reach, np.maximum(p0, p1) + reach


@dataclass(frozen=True, eq=False)
class Mesh:
    """A mesh given by its vertices (N, 3) in the object's frame; compared by identity."""

    vertices: NDArray[np.float64] = field(repr=False)

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] == 0:
            raise GeometryError(
                "vertices", f"mesh vertices must be a non-empty (N, 3) array, got {v.shape}"
            )
        if not np.isfinite(v).all():
            raise GeometryError("vertices", "mesh has a vertex coordinate that is not finite")
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)

    def world_bounds(self, transform: NDArray[np.float64]) -> Bounds:
        """Axis-aligned bounds of the transformed vertices (exact for the mesh)."""
        return points_bounds(transform_points(transform, self.vertices))


Shape = Box | Cylinder | Mesh


def points_bounds(points: NDArray[np.float64]) -> Bounds:
    """(lo, hi) of points (N, 3)."""
    return points.min(axis=0), points.max(axis=0)


def world_bounds(shape: Shape, transform: NDArray[np.float64]) -> Bounds:
    """World-frame axis-aligned bounds of `shape` placed by the 4x4 `transform`."""
    return shape.world_bounds(transform)
