"""A sensed scene snapshot: named objects of Kitting classes, their world poses and bounds.

Plain values only (tuples of floats, no numpy): `kitcomp.geometry.bounds_arrays(scene)` turns the
bounds into arrays for the vectorised relations.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from kitcomp.model.vocabulary import DECLARED_AS

Vec3 = tuple[float, float, float]
Row4 = tuple[float, float, float, float]
#: A 4x4 homogeneous transform, row by row: object frame -> world frame.
Matrix4 = tuple[Row4, Row4, Row4, Row4]

#: The name of the world frame in `ref`; no object may have it.
WORLD = "world"
#: Default length tolerance of a scene (metres): the sensor uncertainty of poses.
DEFAULT_TOLERANCE = 0.005
#: A scene that sets no tolerance uses at most this share of its thinnest object's smallest
#: dimension, so that no object's two faces fall within one tolerance (a 0.34 mm washer).
TOLERANCE_SHARE = 0.25
#: Relations a file may declare an object to have with another (NIST's PoseLocationIn,
#: PoseLocationOn, RelativeLocationIn, RelativeLocationOn): those the vocabulary interprets.
DECLARED_RELATIONS = tuple(DECLARED_AS)


def _finite(values: tuple[float, ...]) -> bool:
    return all(isinstance(v, float) and math.isfinite(v) for v in values)


@dataclass(frozen=True)
class SceneObject:
    """One object: its name, Kitting class, pose reference, world transform and world bounds.

    `ref` is the object its pose was given relative to ("world" or another object's name). It is
    part of the snapshot's meaning, not only of its arithmetic: the NIST kitting locations say
    what an object is located on or held by through their reference object.
    `lo`, `hi` are the world-frame axis-aligned bounds of its shape (see kitcomp.geometry.shapes).
    `shape` is the kind of its shape ("box", "cylinder", "mesh").
    `declared` is what the file says besides the geometry: (relation, object) pairs, "In" or "On"
    another object (evidence that the checker weighs against the geometry).
    """

    name: str
    cls: str
    ref: str
    transform: Matrix4
    lo: Vec3
    hi: Vec3
    declared: tuple[tuple[str, str], ...] = ()
    #: The kind of its shape: "box", "cylinder" (axis along its Z) or "mesh"; pictures use it.
    shape: str = "box"
    #: The shape in its own frame, for a physics model: a box's (length, width, height), a
    #: cylinder's (diameter, diameter, height), a mesh's extent; None: only the bounds are known.
    size: Vec3 | None = None
    #: The height of a box's or cylinder's bottom face on the object's Z axis.
    base: float = 0.0
    #: A mesh's vertices in the object's frame (empty for a box or cylinder).
    vertices: tuple[Vec3, ...] = field(default=(), compare=False, repr=False)
    #: Whether a box or cylinder is closed at the top (the Kitting ontology's HasTop); False: a
    #: floor and walls, so that things lie in it (an open tray); None: the file does not say.
    has_top: bool | None = None
    #: The mass in kilograms (a stock-keeping unit's weight); None when the file gives none.
    mass: float | None = None

    def __post_init__(self) -> None:
        if not self.name or self.name == WORLD:
            raise ValueError(f"an object needs a name other than {WORLD!r}")
        if not self.cls:
            raise ValueError(f"object {self.name} needs a class")
        if len(self.transform) != 4 or any(len(r) != 4 for r in self.transform):
            raise ValueError(f"object {self.name}: the transform must be 4x4")
        if not _finite(tuple(v for r in self.transform for v in r)):
            raise ValueError(f"object {self.name}: the transform must hold finite floats")
        if len(self.lo) != 3 or len(self.hi) != 3 or not _finite(self.lo + self.hi):
            raise ValueError(f"object {self.name}: bounds must be 3 finite floats each")
        if any(a > b for a, b in zip(self.lo, self.hi, strict=True)):
            raise ValueError(f"object {self.name}: bounds have lo > hi")
        for relation, other in self.declared:
            if relation not in DECLARED_RELATIONS or other in (self.name, WORLD, ""):
                raise ValueError(f"object {self.name}: cannot be declared {relation} {other}")
        self._check_physical()

    def _check_physical(self) -> None:
        if self.size is not None and (len(self.size) != 3 or not _finite(self.size)
                                      or min(self.size) < 0.0):
            raise ValueError(f"object {self.name}: size must be 3 finite floats >= 0")
        if not _finite((self.base,)):
            raise ValueError(f"object {self.name}: base must be a finite float")
        if any(len(v) != 3 or not _finite(v) for v in self.vertices):
            raise ValueError(f"object {self.name}: vertices must be 3 finite floats each")
        if self.mass is not None and not (_finite((self.mass,)) and self.mass > 0.0):
            raise ValueError(f"object {self.name}: mass must be a finite float > 0 (kg)")

    @property
    def point(self) -> Vec3:
        """The origin of the object's frame in the world."""
        t = self.transform
        return (t[0][3], t[1][3], t[2][3])

    @property
    def centre(self) -> Vec3:
        """The centre of the world bounds."""
        return ((self.lo[0] + self.hi[0]) / 2.0, (self.lo[1] + self.hi[1]) / 2.0,
                (self.lo[2] + self.hi[2]) / 2.0)

    @property
    def top(self) -> Vec3:
        """The centre of the top face of the world bounds (where a tool grasps it)."""
        return ((self.lo[0] + self.hi[0]) / 2.0, (self.lo[1] + self.hi[1]) / 2.0, self.hi[2])

    @property
    def bottom(self) -> Vec3:
        """The centre of the bottom face of the world bounds (where it rests)."""
        return ((self.lo[0] + self.hi[0]) / 2.0, (self.lo[1] + self.hi[1]) / 2.0, self.lo[2])


@dataclass(frozen=True)
class Stamp:
    """Which plan a snapshot belongs to (an id, such as a hash of its steps) and the plan step
    it was taken after (0: before the first step)."""

    plan: str
    step: int

    def __post_init__(self) -> None:
        if not self.plan:
            raise ValueError("a stamp names its plan")
        if isinstance(self.step, bool) or not isinstance(self.step, int) or self.step < 0:
            raise ValueError(f"a stamp's step is a whole number >= 0, got {self.step!r}")


def plan_id(step_texts: Sequence[str]) -> str:
    """The id of a plan, for snapshot stamps: `sha256:` and 16 hex digits of its steps' texts."""
    digest = hashlib.sha256("\n".join(step_texts).encode("utf-8")).hexdigest()
    return f"sha256:{digest[:16]}"


@dataclass(frozen=True)
class Scene:
    """A snapshot: objects in file order, the length tolerance (metres), when, from where, and
    (for a snapshot of a run) the plan and step it was taken after."""

    objects: tuple[SceneObject, ...]
    tolerance: float = DEFAULT_TOLERANCE
    timestamp: str | None = None
    source: str = ""
    stamp: Stamp | None = None
    _index: dict[str, int] = field(init=False, repr=False, compare=False)
    _names: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (isinstance(self.tolerance, float) and math.isfinite(self.tolerance)
                and self.tolerance >= 0.0):
            raise ValueError(f"scene tolerance must be a finite float >= 0, got {self.tolerance}")
        seen: set[str] = set()
        for o in self.objects:
            if o.name in seen:
                raise ValueError(f"two objects are named {o.name}")
            seen.add(o.name)
        for o in self.objects:
            if o.ref != WORLD and o.ref not in seen:
                raise ValueError(f"object {o.name} refers to unknown object {o.ref}")
            for _, other in o.declared:
                if other not in seen:
                    raise ValueError(f"object {o.name} is declared in or on unknown object "
                                     f"{other}")
        object.__setattr__(self, "_index", {o.name: i for i, o in enumerate(self.objects)})
        object.__setattr__(self, "_names", tuple(o.name for o in self.objects))

    @property
    def names(self) -> tuple[str, ...]:
        """Object names in order (the row order of `bounds_arrays`)."""
        return self._names

    def index(self, name: str) -> int:
        """The position of object `name`; KeyError if absent."""
        return self._index[name]

    def has(self, name: str) -> bool:
        """Whether the scene has an object called `name`."""
        return name in self._index

    def get(self, name: str) -> SceneObject:
        """Object `name`; KeyError if absent."""
        return self.objects[self.index(name)]

    def of_class(self, cls: str) -> tuple[SceneObject, ...]:
        """The objects whose class is exactly `cls`."""
        return tuple(o for o in self.objects if o.cls == cls)
