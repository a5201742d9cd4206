"""What each object of a cell is in a physics model: the robot, a free body, fixed furniture, an
open container, or another name for a body that another object already is (a kit and its tray).

Read from the ontology and the scene, not from lists of class names: an object is a free body when
its class is one a robot primitive moves (what a pick takes, or an end effector),
or when it rests on a free body; the rest (tables, stands, changing stations, holders) is fixed.
A box or cylinder is open (a floor and walls) when the file says so (HasTop false), and, when the
file does not say, when it is a container (`kitcomp.execution.kinematics.is_container`) or holds
another object of the scene; otherwise it is closed.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from kitcomp.execution.kinematics import is_container
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import WORLD, Scene, SceneObject
from kitcomp.model.vocabulary import END_EFFECTOR, ROBOT


@dataclass(frozen=True)
class Roles:
    """The roles of a scene's objects (see the module docstring).

    `body_of` maps every object but the robot to the body it is part of (its own name, or the
    name of the object it is another name for); `lift` is how far each free body starts above
    its pose in the scene, so that it stands on the floor of the open container it rests in.
    """

    robot: str | None
    free: frozenset[str]
    effectors: frozenset[str]
    open_top: frozenset[str]
    body_of: Mapping[str, str]
    lift: Mapping[str, float] = field(default_factory=dict)
    #: The free bodies the robot holds or wears when the scene is taken (posed relative to it).
    carried: frozenset[str] = frozenset()

    def static(self, name: str) -> bool:
        """Whether `name` is part of the fixed furniture."""
        return name != self.robot and self.body_of[name] not in self.free

    def members(self, body: str) -> tuple[str, ...]:
        """The objects that are body `body`, itself first."""
        return (body, *sorted(o for o, b in self.body_of.items() if b == body and o != body))


def moved_classes(knowledge: Knowledge) -> frozenset[str]:
    """The classes a robot primitive moves: what a pick takes (a place's parameter is where it
    puts it), and end effectors."""
    out = {END_EFFECTOR}
    for action in knowledge.domain.actions:
        if action.primitive.kind == "pick":
            out.add(action.parameter_type(action.primitive.parameter))
    return frozenset(out)


def same_body(a: SceneObject, b: SceneObject, tolerance: float) -> bool:
    """Whether two objects have the same bounds (within `tolerance`): one body, two names."""
    return all(abs(x - y) <= tolerance for x, y in zip(a.lo + a.hi, b.lo + b.hi, strict=True))


def _ref_order(scene: Scene) -> Iterator[SceneObject]:
    """The objects so that each comes after the object it is posed relative to."""
    done: set[str] = set()

    def visit(o: SceneObject) -> Iterator[SceneObject]:
        if o.name in done:
            return
        done.add(o.name)
        if o.ref != WORLD:
            yield from visit(scene.get(o.ref))
        yield o

    for o in scene.objects:
        yield from visit(o)


def _holding(scene: Scene, aliases: set[str]) -> set[str]:
    """The objects another object (not another name of a body) stands inside of: its footprint
    within theirs, its bottom between their bottom and top."""
    t = scene.tolerance
    others = [o for o in scene.objects if o.name not in aliases]
    lo = np.array([o.lo for o in others]).reshape(-1, 3)
    hi = np.array([o.hi for o in others]).reshape(-1, 3)
    out = set()
    for k, o in enumerate(others):
        inside = ((lo[:, :2] >= np.array(o.lo[:2]) - t) & (hi[:, :2] <= np.array(o.hi[:2]) + t)
                  ).all(axis=1) & (lo[:, 2] >= o.lo[2] - t) & (lo[:, 2] < o.hi[2] - t)
        inside[k] = False
        if inside.any():
            out.add(o.name)
    return out


def find_roles(scene: Scene, knowledge: Knowledge, floor: float = 0.0) -> Roles:
    """The roles of every object of `scene` (see the module docstring); open containers' floors
    are `floor` thick (the free bodies resting on them start that much higher)."""
    tree, t = knowledge.tree, scene.tolerance
    robots = [o.name for o in scene.objects if tree.is_a(o.cls, ROBOT)]
    robot = robots[0] if robots else None
    moved = moved_classes(knowledge)
    body_of: dict[str, str] = {}
    free: set[str] = set()
    for o in _ref_order(scene):
        if o.name == robot:
            continue
        ref = scene.get(o.ref) if o.ref not in (WORLD, robot) else None
        if ref is not None and same_body(o, ref, t):
            body_of[o.name] = body_of[ref.name]
            continue
        body_of[o.name] = o.name
        rests_on_free = ref is not None and body_of[ref.name] in free
        if any(tree.is_a(o.cls, c) for c in moved) or rests_on_free or o.ref == robot:
            free.add(o.name)
    aliases = {o for o, b in body_of.items() if o != b}
    holding = _holding(scene, aliases)
    open_top = frozenset(
        o.name for o in scene.objects if o.name in body_of and o.name not in aliases
        and o.shape in ("box", "cylinder")
        and (o.has_top is False or (o.has_top is None and (
            is_container(knowledge, o) or o.name in holding))))
    effectors = frozenset(n for n in free if tree.is_a(scene.get(n).cls, END_EFFECTOR))
    carried = frozenset(n for n in free if scene.get(n).ref == robot)
    lift = _lifts(scene, body_of, open_top, floor)
    return Roles(robot, frozenset(free), effectors, open_top, body_of,
                 {n: v for n, v in lift.items() if n in free and v > 0.0}, carried)


def floor_thickness(scene: Scene, wall: float) -> float:
    """The thickness of open containers' floors and walls: `wall`, or less in a scene of finer
    tolerance, so that a thing on a floor still touches its container's bottom face."""
    return min(wall, 0.4 * scene.tolerance) if scene.tolerance > 0.0 else wall


def _lifts(scene: Scene, body_of: Mapping[str, str], open_top: frozenset[str],
           floor: float) -> dict[str, float]:
    """How far each body starts above its pose: a thing resting on an open container's bottom
    face stands on the container's floor, and whatever rests on it rises with it."""
    lift: dict[str, float] = {}
    for o in _ref_order(scene):
        if body_of.get(o.name) != o.name:
            continue
        holder = body_of.get(o.ref)
        base = 0.0
        if holder is not None:
            base = lift.get(holder, 0.0)
            h = scene.get(holder)
            if holder in open_top and abs(o.lo[2] - h.lo[2]) <= scene.tolerance:
                base += floor
        lift[o.name] = base
    return lift
