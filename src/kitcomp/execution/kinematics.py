"""One kinematic model of a cell: what each robot primitive does, as motions and as moved objects.

Each action's primitive (soap:hasAction_Primitive, "pick part", "place kit", "dwell 2", ...) names
a primitive kind the ontology declares, and the kind names one of the robot's operations; the
poses come from the cell's geometry. A step gives the robot commands that carry it out (seed 2.4)
and leaves the scene as they would:

* grasp: above the object, straight down to its top, grasp, straight up; the object hangs under
  the robot's tool point from then on;
* release: into a container (a class the ontology marks kit:isContainer) at the slot its kit
  design gives the part (NIST's PartRefAndPose: the slot's pose relative to the kit tray, turned
  as the slot says) or at the first free place on its floor; onto anything else, on top; down,
  release, up; the object rests there, posed relative to the destination (declared in it, as a
  PoseLocationIn would, or on it);
* attach / detach: down to the holder, close / open the tool changer, up; the end effector rides
  in the tool volume, or rests in its holder again;
* sense: the tool point goes above the object; wait: a Dwell; signal: a RunProgram naming the
  machine and the word.

A vacuum end effector grasps with SetEndEffector 1 (powered) and releases with 0; a gripper
closes (0) to grasp and opens (1) to release (CRCL's convention for two-state end effectors).
Whatever hangs from the robot, or is posed relative to a moved object (a kit on its tray), moves
with it. A failure can be injected: "drop" lands the held object beside its destination.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from itertools import product

from kitcomp.errors import ModelError
from kitcomp.model.cell import Cell, Slot
from kitcomp.model.commands import Command, ToolPose
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Matrix4, Scene, SceneObject
from kitcomp.model.semantics import ground_step
from kitcomp.model.vocabulary import END_EFFECTOR, ROBOT, VACUUM_EFFECTOR

Vec = tuple[float, float, float]
APPROACH = 0.10  # metres above a grasp or place point
LOOK_HEIGHT = 0.30  # metres above a tray to sense its parts
GAP = 0.01  # metres between things set down side by side in a container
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


def _apply(m: Matrix4, p: Sequence[float]) -> Vec:
    return (m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + m[0][3],
            m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + m[1][3],
            m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + m[2][3])


def _inverse_apply(m: Matrix4, p: Sequence[float]) -> Vec:
    d = sub(p, (m[0][3], m[1][3], m[2][3]))
    return (m[0][0] * d[0] + m[1][0] * d[1] + m[2][0] * d[2],
            m[0][1] * d[0] + m[1][1] * d[1] + m[2][1] * d[2],
            m[0][2] * d[0] + m[1][2] * d[1] + m[2][2] * d[2])


def _times(a: Matrix4, b: Matrix4) -> Matrix4:
    rows = [tuple(sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)) for i in range(4)]
    return (rows[0], rows[1], rows[2], rows[3])  # type: ignore[return-value]


def _slot_matrix(slot: Slot) -> Matrix4:
    x, z = slot.x_axis, slot.z_axis
    y = (z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0])
    p = slot.point
    return ((x[0], y[0], z[0], p[0]), (x[1], y[1], z[1], p[1]), (x[2], y[2], z[2], p[2]),
            (0.0, 0.0, 0.0, 1.0))


def _corners(lo: Vec, hi: Vec) -> list[Vec]:
    return [(a, b, c) for a, b, c in product((lo[0], hi[0]), (lo[1], hi[1]), (lo[2], hi[2]))]


def _bounds(points: list[Vec]) -> tuple[Vec, Vec]:
    return ((min(p[0] for p in points), min(p[1] for p in points), min(p[2] for p in points)),
            (max(p[0] for p in points), max(p[1] for p in points), max(p[2] for p in points)))


def posed(o: SceneObject, transform: Matrix4) -> SceneObject:
    """`o` given a new world transform: its bounds turned and moved with it (its own box is
    read back from its world bounds, exactly so for the quarter turns kitting poses use)."""
    lo, hi = _bounds([_inverse_apply(o.transform, c) for c in _corners(o.lo, o.hi)])
    world_lo, world_hi = _bounds([_apply(transform, c) for c in _corners(lo, hi)])
    return replace(o, transform=transform, lo=world_lo, hi=world_hi)


def _overlap(a_lo: Sequence[float], a_hi: Sequence[float], b: SceneObject, gap: float) -> bool:
    return all(a_lo[k] < b.hi[k] + gap and b.lo[k] - gap < a_hi[k] for k in range(2))


def is_container(knowledge: Knowledge, o: SceneObject) -> bool:
    """Whether things are put into `o` (a kit, a box, a tray) rather than onto it: its class is
    one the ontology marks a container (kit:isContainer)."""
    return knowledge.is_container(o.cls)


class Kinematics:
    """The cell as a plan runs: the scene, the robot, its tool and held object."""

    def __init__(self, cell: Cell, scene: Scene, tool: str | None = None,
                 held: str | None = None) -> None:
        self.cell = cell
        self.knowledge = cell.knowledge
        self.tool, self.held = tool, held
        self._base = scene
        self._objects = {o.name: o for o in scene.objects}
        self._children: dict[str, set[str]] = {}
        for o in scene.objects:
            self._children.setdefault(o.ref, set()).add(o.name)
        self._built: Scene | None = scene
        #: A kit and the tray it is built on: one body while they share one box.
        self._bodies: dict[str, set[str]] = {}
        for order in cell.kitting.kits:
            if order.kit in self._objects and order.tray in self._objects:
                self._bodies.setdefault(order.kit, set()).add(order.tray)
                self._bodies.setdefault(order.tray, set()).add(order.kit)
        robots = [o.name for o in scene.objects if self.knowledge.tree.is_a(o.cls, ROBOT)]
        if len(robots) > 1:
            raise ModelError(f"the cell has {len(robots)} robots ({', '.join(robots)}); "
                             "one robot is supported", scene.source)
        self.robot = robots[0] if robots else None

    @property
    def scene(self) -> Scene:
        """The scene as the plan has left it so far."""
        if self._built is None:
            self._built = replace(self._base, objects=tuple(self._objects.values()))
        return self._built

    # ------------------------------------------------------------------ objects
    def get(self, name: str, step: PlanStep | None = None, number: int = 0) -> SceneObject:
        """Object `name` where the plan has put it so far."""
        found = self._objects.get(name)
        if found is None:
            what = f"step {number} {step.text()}: " if step is not None and number else (
                f"{step.text()}: " if step is not None else "")
            source = self.cell.scene.source if self.cell.scene is not None else \
                self.cell.provenance.init
            raise ModelError(f"{what}{name} has no geometry in this cell (no pose and shape), "
                             "so the robot cannot be sent to it", source)
        return found

    def _same_body(self, a: SceneObject, b: SceneObject) -> bool:
        t = self._base.tolerance
        return all(abs(x - y) <= t for x, y in zip(a.lo + a.hi, b.lo + b.hi, strict=True))

    def _group(self, name: str) -> set[str]:
        """`name`, every object posed relative to it, and the object it is posed on or the kit
        or tray it is built with when both are one body (a kit and its tray share one box),
        through each other."""
        group, todo = {name}, [name]
        while todo:
            o = self._objects[todo.pop()]
            near = set(self._children.get(o.name, ()))
            for other in (o.ref, *self._bodies.get(o.name, ())):
                body = self._objects.get(other)
                if body is not None and self._same_body(o, body):
                    near.add(other)
            for n in near - group:
                group.add(n)
                todo.append(n)
        return group

    def _update(self, changed: dict[str, SceneObject]) -> None:
        for name, o in changed.items():
            before = self._objects[name]
            if before.ref != o.ref:
                self._children.get(before.ref, set()).discard(name)
                self._children.setdefault(o.ref, set()).add(name)
            self._objects[name] = o
        if changed:
            self._built = None

    def _move(self, names: set[str], d: Vec) -> None:
        """Shift `names` by `d`; what one of them was declared in or on stays behind, so the
        declaration goes (unless that moves too)."""
        if names and d != (0.0, 0.0, 0.0):
            moved = {}
            for n in names:
                o = _shift(self._objects[n], d)
                kept = tuple(pair for pair in o.declared if pair[1] in names)
                moved[n] = replace(o, declared=kept) if kept != o.declared else o
            self._update(moved)

    def _rest(self, name: str, dest: str, how: str | None) -> None:
        """From now on `name` is posed relative to `dest` (in it, on it, or only beside it), and
        moves with it."""
        declared = ((how, dest),) if how is not None else ()
        self._update({name: replace(self._objects[name], ref=dest, declared=declared)})

    def _carried(self) -> set[str]:
        carried = {self.robot} if self.robot is not None else set()
        for extra in (self.tool, self.held):
            if extra is not None:
                carried |= self._group(extra)
        return carried

    def _tool_point(self) -> Vec | None:
        """Where the robot grasps and releases: the bottom of its tool volume, or of the end
        effector it wears when that hangs below it (NIST's effectors, whose frame is the tool
        point at the cups' ends)."""
        if self.robot is None:
            return None
        point = self.get(self.robot).bottom
        tool = self._objects.get(self.tool) if self.tool is not None else None
        if tool is not None and tool.lo[2] < point[2]:
            return (tool.bottom[0], tool.bottom[1], tool.lo[2])
        return point

    def _robot_to(self, point: Vec) -> None:
        """Move the robot (and what it carries) so its tool point (bottom centre) is there."""
        here = self._tool_point()
        if here is not None:
            self._move(self._carried(), sub(point, here))

    def vacuum(self) -> bool:
        """Whether the tool grasps by suction (also when no tool is known)."""
        tool = self._objects.get(self.tool) if self.tool is not None else None
        return tool is None or self.knowledge.tree.is_a(tool.cls, VACUUM_EFFECTOR)

    def is_container(self, o: SceneObject) -> bool:
        """Whether things are put into `o` (a kit, a box, a tray) rather than onto it."""
        return is_container(self.knowledge, o)

    # ------------------------------------------------------------------ primitives
    def step(self, step: PlanStep, failure: str = "", number: int = 0) -> list[Command]:
        """Carry out `step`: its robot commands; the scene moves as they would move it.

        `failure` "drop" lands the held object beside its destination instead of in it.
        """
        domain = self.knowledge.domain
        ground = ground_step(domain, step)
        action, binding = ground.action, ground.binding
        out = [Command("Message", number, text=step.text())]
        primitive = action.primitive
        operation = self.knowledge.repertoire.operation(primitive)
        if operation == "wait":
            return [*out, Command("Dwell", number, seconds=float(primitive.values[0]))]
        if operation == "signal":
            machine = binding.get(primitive.parameter, primitive.parameter)
            return [*out, Command("RunProgram", number,
                                  text=" ".join(["signal", machine, *primitive.values]))]
        if operation == "none" or not primitive.parameter:
            return out
        target = self.get(binding[primitive.parameter], step, number)
        if operation == "grasp":
            return out + self._pick(target, number)
        if operation == "release":
            return out + self._place(target, number, failure == "drop", step)
        if operation == "sense":
            x, y, z = target.top
            self._robot_to((x, y, z + LOOK_HEIGHT))
            return [*out, Command("MoveTo", number, ToolPose((x, y, z + LOOK_HEIGHT)))]
        tools = [a for p, a in binding.items()
                 if domain.is_subtype(action.parameter_type(p), END_EFFECTOR)]
        return out + self._tool(operation, target, tools[0] if tools else None, number, step)

    def _pick(self, target: SceneObject, number: int) -> list[Command]:
        grasp = 1.0 if self.vacuum() else 0.0
        lifted = self._group(target.name)
        rise = self._clearance(target, lifted)
        above = ToolPose((target.top[0], target.top[1], target.top[2] + APPROACH))
        lift = ToolPose((target.top[0], target.top[1], target.top[2] + rise))
        commands = [Command("MoveTo", number, above),
                    Command("MoveTo", number, ToolPose(target.top), straight=True),
                    Command("SetEndEffector", number, setting=grasp),
                    Command("MoveTo", number, lift, straight=True)]
        self._robot_to(lift.point)
        self.held = target.name
        self._move(lifted, (0.0, 0.0, rise))
        # it hangs from the robot now, held by its tool: a file would say its location is in it
        self._rest(target.name, self.robot or target.ref, None)
        holder = self.tool if self.tool is not None else self.robot
        if holder is not None:
            self._update({target.name: replace(self._objects[target.name],
                                               declared=(("In", holder),))})
        return commands

    def _mount(self, tool: str, step: PlanStep) -> None:
        """Put `tool` on the robot: into its tool volume, bottoms together, or hanging under it,
        touching: the first way under which the step's spatial effects hold as the ontology
        defines them (kitcomp's MountedOn takes both; NIST's robot-has-endEffector only a tool
        that touches the robot from outside)."""
        from kitcomp.perception.checks import action_literals, run_checks
        from kitcomp.perception.evaluate import Evaluator

        robot, worn = self.get(self.robot or tool), self.get(tool)
        group = self._group(tool)
        inside = sub(robot.bottom, worn.bottom)
        under = sub((robot.bottom[0], robot.bottom[1], robot.lo[2]),
                    (worn.top[0], worn.top[1], worn.hi[2]))
        effects = [lit for lit in action_literals(self.knowledge, step, "post")
                   if tool in lit.atom.args]
        before = dict(self._objects)
        for shift in (inside, under):
            self._move(group, shift)
            checks = run_checks(Evaluator(self.knowledge, self.scene), effects, False)
            if all(c.ok for c in checks):
                return
            self._objects = dict(before)
            self._built = None
        self._move(group, inside)

    def _clearance(self, target: SceneObject, lifted: set[str]) -> float:
        """How far `target` goes up once grasped: APPROACH, or out of what it stands in (the
        walls of a deep box) and APPROACH more."""
        top = target.lo[2]
        for o in self._objects.values():
            if o.name not in lifted and o.lo[2] < target.hi[2] and o.hi[2] > target.lo[2] \
                    and _overlap(target.lo, target.hi, o, 0.0):
                top = max(top, o.hi[2])
        return max(APPROACH, top - target.lo[2] + APPROACH)

    def _place(self, dest: SceneObject, number: int, drop: bool,
               step: PlanStep) -> list[Command]:
        held = self.get(self.held, step, number) if self.held is not None else None
        release = 0.0 if self.vacuum() else 1.0
        if held is None:
            return _down_and_up(dest.top, number, [Command("SetEndEffector", number,
                                                             setting=release)])
        inside = self.is_container(dest)
        placed = self._placement(held, dest) if inside and not drop else None
        if placed is None:
            x, y = self._free_place(held, dest) if inside and not drop else dest.top[:2]
            floor = dest.lo[2] if inside else dest.hi[2]
            if drop:  # beside the destination, on whatever it stands on
                x = dest.hi[0] + DROP_ASIDE + (held.hi[0] - held.lo[0]) / 2
                floor = dest.lo[2]
            self._move(self._group(held.name), sub((x, y, floor), held.bottom))
        else:
            self._update({held.name: placed})
        self._rest(held.name, dest.name, None if drop else ("In" if inside else "On"))
        top = self._objects[held.name].top
        commands = _down_and_up(top, number, [Command("SetEndEffector", number,
                                                      setting=release)])
        self.held = None
        self._robot_to(add(top, (0.0, 0.0, APPROACH)))
        return commands

    def _placement(self, held: SceneObject, dest: SceneObject) -> SceneObject | None:
        """`held` at the first free slot of `dest`'s kit design for its SKU, if there is one."""
        kitting = self.cell.kitting
        order = kitting.kit(dest.name) or next(
            (k for k in kitting.kits if k.tray == dest.name), None)
        design = kitting.design_of(order.kit) if order is not None else None
        sku = kitting.sku_of(held.name)
        if order is None or design is None or sku is None:
            return None
        frame = self._objects.get(order.tray, dest)
        tol = self._base.tolerance
        # What sits in the kit, not the kit itself: a kit posed on its tray has its origin at
        # the tray's, the middle slot of an odd grid of slots.
        body = {held.name, order.kit, order.tray}
        taken = [self._objects[n].point for ref in (order.kit, order.tray)
                 for n in self._children.get(ref, ()) if n not in body]
        for slot in design.slots:
            at = _apply(frame.transform, slot.point)
            if slot.sku == sku and not any(
                    abs(p[0] - at[0]) <= tol and abs(p[1] - at[1]) <= tol for p in taken):
                return posed(held, _times(frame.transform, _slot_matrix(slot)))
        return None

    def _free_place(self, held: SceneObject, dest: SceneObject) -> tuple[float, float]:
        """The centre of the first free place on `dest`'s floor for `held`, row by row (its
        centre when none is free: on top of what is there). What already stands in `dest`
        takes its place; only `dest` itself (and a kit built on it, one box) does not."""
        size = (held.hi[0] - held.lo[0], held.hi[1] - held.lo[1])
        tol = self._base.tolerance
        body = {n for n in self._group(dest.name)
                if self._same_body(self._objects[n], dest)} | self._group(held.name)
        floor = [o for o in self._objects.values() if o.name not in body
                 and abs(o.lo[2] - dest.lo[2]) <= tol and _overlap(dest.lo, dest.hi, o, 0.0)]
        steps = [max(int((dest.hi[k] - dest.lo[k] - GAP) // (size[k] + GAP)), 0)
                 for k in range(2)]
        for j, i in product(range(steps[1]), range(steps[0])):
            lo = (dest.lo[0] + GAP + i * (size[0] + GAP), dest.lo[1] + GAP + j * (size[1] + GAP))
            hi = (lo[0] + size[0], lo[1] + size[1])
            if not any(_overlap(lo, hi, o, GAP / 2) for o in floor):
                return (lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0
        return dest.top[0], dest.top[1]

    def _tool(self, operation: str, holder: SceneObject, tool: str | None,
              number: int, step: PlanStep) -> list[Command]:
        change = "CloseToolChanger" if operation == "attach" else "OpenToolChanger"
        commands = _down_and_up(holder.top, number, [Command(change, number)])
        if operation == "attach":
            self._robot_to(add(holder.top, (0.0, 0.0, APPROACH)))
            if tool is not None and self.robot is not None:
                self._rest(tool, self.robot, None)
                self._mount(tool, step)
            self.tool = tool
        elif self.tool is not None:
            worn, self.tool = self.tool, None
            self._move(self._group(worn), sub(holder.bottom, self.get(worn).bottom))
            self._rest(worn, holder.name, "In")  # left in the holder, as a file would say
            self._robot_to(add(holder.top, (0.0, 0.0, APPROACH)))
        return commands
