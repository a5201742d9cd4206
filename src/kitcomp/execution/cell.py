"""One kinematic model of the cell: what each robot primitive does, as motions and as moved objects.

Each action's robot primitive comes from the ontology (soap:hasAction_Primitive: "pick part",
"place kit", "tool-on endeffectorholder", ...); the poses come from a scene snapshot. A step
gives the robot commands that carry it out (seed 2.4) and leaves the scene as they would:

* pick: above the object, straight down to its top, grasp, straight up; the object hangs under
  the robot's tool point from then on;
* place: above the destination's next free place (a container takes things in, on a 3 x 3
  grid; anything else takes them on top), down, release, up; the object rests there, posed
  relative to the destination;
* tool-on / tool-off: down to the holder, close / open the tool changer, up; the end effector
  rides in the tool volume, or rests in its holder again;
* look: the tool point goes above the object, to sense it.

A vacuum end effector grasps with SetEndEffector 1 (powered) and releases with 0; a gripper
closes (0) to grasp and opens (1) to release (CRCL's convention for two-state end effectors).
Whatever hangs from the robot, or is posed relative to a moved object (a kit on its tray), moves
with it. A failure can be injected: "drop" lands the held object beside its destination.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from kitcomp.errors import ModelError
from kitcomp.model.commands import Command, ToolPose
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene, SceneObject
from kitcomp.model.semantics import ground_step
from kitcomp.model.vocabulary import CONTAINERS, END_EFFECTOR, ROBOT, VACUUM_EFFECTOR

Vec = tuple[float, float, float]
APPROACH = 0.10  # metres above a grasp or place point
LOOK_HEIGHT = 0.30  # metres above a tray to sense its parts
SLOT = (0.07, 0.05)  # spacing of places in a container, x and y (no kit design poses yet)
DROP_ASIDE = 0.05  # metres beside its destination that a dropped object lands


def add(a: Sequence[float], b: Sequence[float]) -> Vec:
    """a + b."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Sequence[float], b: Sequence[float]) -> Vec:
    """a - b."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _shift(o: SceneObject, d: Vec) -> SceneObject:
    (r0, r1, r2, r3) = o.transform
    rows = ((r0[0], r0[1], r0[2], r0[3] + d[0]), (r1[0], r1[1], r1[2], r1[3] + d[1]),
            (r2[0], r2[1], r2[2], r2[3] + d[2]), r3)
    return replace(o, lo=add(o.lo, d), hi=add(o.hi, d), transform=rows)


def _down_and_up(at: Vec, step: int, middle: list[Command],
                 height: float = APPROACH) -> list[Command]:
    above = ToolPose((at[0], at[1], at[2] + height))
    return [Command("MoveTo", step, above), Command("MoveTo", step, ToolPose(at), straight=True),
            *middle, Command("MoveTo", step, above, straight=True)]


def is_container(knowledge: Knowledge, o: SceneObject) -> bool:
    """Whether things are put into `o` (a kit, a box, a tray) rather than onto it."""
    return any(knowledge.tree.is_a(o.cls, c) for c in CONTAINERS)


def place_point(knowledge: Knowledge, dest: SceneObject, height: float, slot: int) -> Vec:
    """Where the tool point (the top of a held object `height` tall) goes to set it down on or in
    `dest`; the `slot`-th thing put into a container goes to its own place."""
    x, y, _ = dest.top
    if is_container(knowledge, dest):
        x += ((slot % 3) - 1) * SLOT[0]
        y += ((slot // 3) % 3 - 1) * SLOT[1]
        return (x, y, dest.lo[2] + height)
    return (x, y, dest.hi[2] + height)


class Cell:
    """The cell as a plan runs: the scene, the robot, its tool and held object, places used."""

    def __init__(self, scene: Scene, knowledge: Knowledge, tool: str | None = None,
                 held: str | None = None) -> None:
        self.scene, self.knowledge = scene, knowledge
        self.tool, self.held = tool, held
        self.placed: dict[str, int] = {}
        for o in scene.objects:  # things already put into a container take its places
            if scene.has(o.ref) and not self._same_body(o, scene.get(o.ref)):
                self.placed[o.ref] = self.placed.get(o.ref, 0) + 1
        robots = [o.name for o in scene.objects if knowledge.tree.is_a(o.cls, ROBOT)]
        if len(robots) > 1:
            raise ModelError(f"the cell has {len(robots)} robots ({', '.join(robots)}); "
                             "one robot is supported", scene.source)
        self.robot = robots[0] if robots else None

    # ------------------------------------------------------------------ objects
    def get(self, name: str, step: PlanStep | None = None) -> SceneObject:
        """Object `name` where the plan has put it so far."""
        if not self.scene.has(name):
            what = f"{step.text()}: " if step is not None else ""
            raise ModelError(f"{what}{name} is not in the scene, so it has no pose",
                             self.scene.source)
        return self.scene.get(name)

    def _same_body(self, a: SceneObject, b: SceneObject) -> bool:
        t = self.scene.tolerance
        return all(abs(x - y) <= t for x, y in zip(a.lo + a.hi, b.lo + b.hi, strict=True))

    def _group(self, name: str) -> set[str]:
        """`name`, every object posed relative to it, and every other name for the same body
        (a kit and the tray it is built on share one box), directly or through others."""
        group = {name}
        grew = True
        while grew:
            grew = False
            members = [self.scene.get(g) for g in group]
            for o in self.scene.objects:
                if o.name not in group and (o.ref in group or any(
                        self._same_body(o, m) for m in members)):
                    group.add(o.name)
                    grew = True
        return group

    def _move(self, names: set[str], d: Vec) -> None:
        if not names or d == (0.0, 0.0, 0.0):
            return
        objects = tuple(_shift(o, d) if o.name in names else o for o in self.scene.objects)
        self.scene = replace(self.scene, objects=objects)

    def _rest_on(self, name: str, dest: str) -> None:
        """From now on `name` is posed relative to `dest`, and moves with it."""
        objects = tuple(replace(o, ref=dest) if o.name == name else o for o in self.scene.objects)
        self.scene = replace(self.scene, objects=objects)

    def _carried(self) -> set[str]:
        carried = {self.robot} if self.robot is not None else set()
        for extra in (self.tool, self.held):
            if extra is not None:
                carried |= self._group(extra)
        return carried

    def _tool_point(self) -> Vec | None:
        return self.get(self.robot).bottom if self.robot is not None else None

    def _robot_to(self, point: Vec) -> None:
        """Move the robot (and what it carries) so its tool point (bottom centre) is there."""
        here = self._tool_point()
        if here is not None:
            self._move(self._carried(), sub(point, here))

    def vacuum(self) -> bool:
        """Whether the tool grasps by suction (also when no tool is known)."""
        if self.tool is None or not self.scene.has(self.tool):
            return True
        return self.knowledge.tree.is_a(self.scene.get(self.tool).cls, VACUUM_EFFECTOR)

    # ------------------------------------------------------------------ primitives
    def step(self, step: PlanStep, failure: str = "", number: int = 0) -> list[Command]:
        """Carry out `step`: its robot commands; the scene moves as they would move it.

        `failure` "drop" lands the held object beside its destination instead of in it.
        """
        domain = self.knowledge.domain
        ground = ground_step(domain, step)
        action, binding = ground.action, ground.binding
        out = [Command("Message", number, text=step.text())]
        kind = action.primitive.kind
        if kind == "none":
            return out
        target = self.get(binding[action.primitive.parameter], step)
        if kind == "pick":
            return out + self._pick(target, number)
        if kind == "place":
            return out + self._place(target, number, failure == "drop", step)
        if kind == "look":
            x, y, z = target.top
            self._robot_to((x, y, z + LOOK_HEIGHT))
            return [*out, Command("MoveTo", number, ToolPose((x, y, z + LOOK_HEIGHT)))]
        tools = [a for p, a in binding.items()
                 if domain.is_subtype(action.parameter_type(p), END_EFFECTOR)]
        return out + self._tool(kind, target, tools[0] if tools else None, number)

    def _pick(self, target: SceneObject, number: int) -> list[Command]:
        grasp = 1.0 if self.vacuum() else 0.0
        commands = _down_and_up(target.top, number, [Command("SetEndEffector", number,
                                                               setting=grasp)])
        self._robot_to(add(target.top, (0.0, 0.0, APPROACH)))
        self.held = target.name
        self._move(self._group(target.name),
                   sub(add(target.top, (0.0, 0.0, APPROACH)), target.top))
        return commands

    def _place(self, dest: SceneObject, number: int, drop: bool,
               step: PlanStep) -> list[Command]:
        held = self.get(self.held, step) if self.held is not None else None
        height = (held.hi[2] - held.lo[2]) if held is not None else 0.0
        slot = self.placed.get(dest.name, 0)
        self.placed[dest.name] = slot + 1
        point = place_point(self.knowledge, dest, height, slot)
        release = 0.0 if self.vacuum() else 1.0
        commands = _down_and_up(point, number, [Command("SetEndEffector", number,
                                                          setting=release)])
        if held is None:
            return commands
        x, y, top = point
        floor = top - height
        if drop:  # beside the destination, on whatever it stands on
            x = dest.hi[0] + DROP_ASIDE + (held.hi[0] - held.lo[0]) / 2
            floor = dest.lo[2]
        self._move(self._group(held.name), sub((x, y, floor), held.bottom))
        self._rest_on(held.name, dest.name)
        self.held = None
        self._robot_to(add(self.get(held.name).top, (0.0, 0.0, APPROACH)))
        return commands

    def _tool(self, kind: str, holder: SceneObject, tool: str | None,
              number: int) -> list[Command]:
        change = "CloseToolChanger" if kind == "tool-on" else "OpenToolChanger"
        commands = _down_and_up(holder.top, number, [Command(change, number)])
        if kind == "tool-on":
            self._robot_to(add(holder.top, (0.0, 0.0, APPROACH)))
            self.tool = tool
            point = self._tool_point()
            if tool is not None and point is not None:
                self._move(self._group(tool), sub(point, self.get(tool).bottom))
        elif self.tool is not None:
            worn, self.tool = self.tool, None
            self._move(self._group(worn), sub(holder.bottom, self.get(worn).bottom))
            self._robot_to(add(holder.top, (0.0, 0.0, APPROACH)))
        return commands
