"""The physics twin: a cell in MuJoCo that carries out robot commands, sensed after each step.

The robot's tool point is a mocap body driven along each MoveTo (motion.py); a CloseToolChanger
takes the end effector under it (its bottom on the tool point, in the tool volume) and an
OpenToolChanger lets it go into its holder; a SetEndEffector that grasps welds to the tool the
object whose top the cup touches, and one that releases lets it go. Gravity, contacts and
friction do the rest. A fault (faults.py) changes one step; `snapshot` says where everything is,
once the cell has come to rest (`settle`), with the pose noise of a sensor if asked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import ModelError
from kitcomp.execution.physics.engine import Engine
from kitcomp.execution.physics.faults import Fault
from kitcomp.execution.physics.mjcf import cell_mjcf, frame
from kitcomp.execution.physics.motion import Leg, path, samples
from kitcomp.execution.physics.roles import Roles, find_roles, floor_thickness
from kitcomp.execution.physics.settings import Settings
from kitcomp.execution.physics.snapshot import PHYSICS_SOURCE, Placer
from kitcomp.model.commands import Command, ToolPose
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import WORLD, Scene, SceneObject, Stamp
from kitcomp.model.vocabulary import PART, VACUUM_EFFECTOR

Mat = NDArray[np.float64]
GRAVITY = 9.81
#: The tool frame of a pose with X along world x and Z pointing down (CRCL's usual tool pose):
#: the robot's frame in the scene when the tool is so.
TOOL_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


@dataclass
class StepLog:
    """What happened in one step: events in order, simulated seconds, whether it came to rest."""

    events: list[str] = field(default_factory=list)
    seconds: float = 0.0
    settled: bool = True


def _rotation(pose: ToolPose) -> Mat:
    x, z = np.array(pose.x_axis, dtype=np.float64), np.array(pose.z_axis, dtype=np.float64)
    x, z = x / np.linalg.norm(x), z / np.linalg.norm(z)
    rotation: Mat = np.column_stack([x, np.cross(z, x), z]) @ TOOL_DOWN.T
    return rotation


class PhysicsTwin:
    """A cell in MuJoCo (see the module docstring). `reset` builds it from a scene."""

    def __init__(self, knowledge: Knowledge, settings: Settings | None = None, *,
                 pose_noise: float = 0.0, seed: int = 0) -> None:
        if not (pose_noise >= 0.0 and pose_noise < float("inf")):
            raise ValueError("pose noise is a length >= 0 (metres)")
        self.knowledge, self.settings = knowledge, settings or Settings()
        self.pose_noise, self.seed = pose_noise, seed
        self._engine: Engine | None = None

    # -- building ----------------------------------------------------------------------------------
    def reset(self, scene: Scene) -> Scene:
        """Build the cell of `scene`, let it come to rest, and return what it looks like."""
        s = self.settings
        self.scene0, self.floor = scene, floor_thickness(scene, s.wall)
        self.roles: Roles = find_roles(scene, self.knowledge, self.floor)
        if self.roles.robot is None:
            raise ModelError("the cell has no robot, so nothing carries a program out",
                             scene.source)
        parts = frozenset(o.name for o in scene.objects
                          if self.knowledge.tree.is_a(o.cls, PART))
        self._engine = Engine(cell_mjcf(scene.objects, self.roles, s, self.floor, parts))
        robot = scene.get(self.roles.robot)
        self.placers = {o.name: Placer(o, frame(scene.get(self.roles.body_of[o.name])))
                        for o in scene.objects if o.name != robot.name}
        start = np.eye(4)
        start[:3, 3] = robot.bottom
        self.robot_placer = Placer(robot, start)
        self.tool_pose = start
        self.outer = {b: self._outer(b) for b in set(self.roles.body_of.values())}
        self.tool: str | None = None
        self.held: str | None = None
        self.rng = np.random.default_rng(self.seed)
        for body in sorted(self.roles.carried):
            self.engine.hold(robot.name, body, not_touching=body not in self.roles.effectors)
            if body in self.roles.effectors:
                self.tool = body
            else:
                self.held = body
        self.settle()
        return self.snapshot()

    @property
    def engine(self) -> Engine:
        if self._engine is None:
            raise RuntimeError("reset the twin with a scene first")
        return self._engine

    def _outer(self, body: str) -> str:
        """The member of `body` that no other member is posed relative to (a kit, not its
        tray): what something resting on the body rests on."""
        members = self.roles.members(body)
        refs = {self.scene0.get(m).ref for m in members}
        outer = [m for m in members if m not in refs]
        return outer[0] if outer else body

    # -- carrying out commands ---------------------------------------------------------------------
    def run(self, commands: Sequence[Command], fault: Fault | None = None) -> StepLog:
        """Carry out `commands` (one plan step's), with `fault` if given, then come to rest."""
        log, start = StepLog(), self.engine.time
        drop_pending = fault is not None and fault.kind == "drop"
        for command in commands:
            if command.kind == "MoveTo" and command.pose is not None:
                drop_pending = self._move(command, fault, drop_pending, log)
            elif command.kind == "SetEndEffector" and command.setting is not None:
                self._set_end_effector(command.setting, log)
            elif command.kind == "CloseToolChanger":
                if fault is not None and fault.kind == "tool-not-attached":
                    log.events.append("the tool changer did not lock (fault)")
                else:
                    self._attach(log)
            elif command.kind == "OpenToolChanger" and self.tool is not None:
                self.engine.let_go(self.tool)
                log.events.append(f"let go of end effector {self.tool}")
                self.tool = None
        log.settled = self.settle()
        log.seconds = self.engine.time - start
        return log

    def _move(self, command: Command, fault: Fault | None, drop_pending: bool,
              log: StepLog) -> bool:
        assert command.pose is not None
        s, engine = self.settings, self.engine
        target = np.eye(4)
        target[:3, :3] = _rotation(command.pose)
        target[:3, 3] = command.pose.point
        if fault is not None and fault.kind == "misplace":
            target[:3, 3] += np.array(fault.offset)
        start = self.tool_pose.copy()
        legs = [Leg(a, b, s.speed, s.acceleration)
                for a, b in path(start[:3, 3], target[:3, 3], command.straight, self._travel())]
        drop_here = drop_pending and self.held is not None
        slip = fault is not None and fault.kind == "slip"
        turning = not np.allclose(start[:3, :3], target[:3, :3])
        pose = start.copy()
        for point, acc, share in samples(legs, engine.timestep):
            pose[:3, 3] = point
            if turning:
                pose[:3, :3] = engine.turn(start[:3, :3], target[:3, :3], share)
            engine.move_mocap(self.roles.robot or "", pose)
            engine.step()
            if drop_here and share >= 0.5 and self.held is not None:
                log.events.append(f"{self.held} dropped: the vacuum was lost (fault)")
                self._release()
                drop_here = drop_pending = False
            if slip and self.held is not None and self._slips(acc):
                log.events.append(f"{self.held} slipped out of the grasp as the tool "
                                  "accelerated (fault)")
                self._release()
        self.tool_pose = target
        engine.move_mocap(self.roles.robot or "", target)
        return drop_pending

    def _slips(self, acceleration: Mat) -> bool:
        """Whether the grasp, holding `slip_factor` times the weight, lets go at this
        acceleration of the tool (the held object needs m (a - g) from the cup)."""
        need = float(np.linalg.norm(acceleration - np.array([0.0, 0.0, -GRAVITY])))
        return need > self.settings.slip_factor * GRAVITY

    def _travel(self) -> float:
        """The height a joint move crosses the cell at: the clearance above the highest object
        the tool could hit, with what hangs below the tool point."""
        carried = {self.tool, self.held} - {None}
        now = {o.name: o for o in self.snapshot(noise=False).objects}
        top = max((o.hi[2] for n, o in now.items() if n != self.roles.robot
                   and self.roles.body_of[n] not in carried), default=0.0)
        bottoms = [o.lo[2] for n, o in now.items() if n != self.roles.robot
                   and self.roles.body_of[n] in carried]
        point = float(self.tool_pose[2, 3])
        hang = point - min(bottoms, default=point)
        return top + max(hang, 0.0) + self.settings.clearance

    # -- grasping and tool changes ---------------------------------------------------------------
    def _bounds(self, body: str) -> SceneObject:
        return self.placers[body].at(self.engine.pose(body), WORLD)

    def _set_end_effector(self, setting: float, log: StepLog) -> None:
        if self.tool is None:
            log.events.append("SetEndEffector with no end effector on the robot: nothing happens")
            return
        vacuum = self.knowledge.tree.is_a(self.scene0.get(self.tool).cls, VACUUM_EFFECTOR)
        if setting == (1.0 if vacuum else 0.0):
            self._grasp(log)
        elif self.held is not None:
            log.events.append(f"released {self.held}")
            self._release()

    def _grasp(self, log: StepLog) -> None:
        if self.held is not None:
            return
        cup = self._bounds(self.tool or "")
        x, y, z = cup.bottom
        t, reach = self.scene0.tolerance, self.settings.grasp_reach
        found = []
        for body in self.engine.bodies():
            if body == self.tool:
                continue
            o = self._bounds(body)
            if abs(o.hi[2] - z) <= reach and o.lo[0] - t <= x <= o.hi[0] + t \
                    and o.lo[1] - t <= y <= o.hi[1] + t:
                found.append((o.hi[2], body))
        if not found:
            log.events.append("the grasp found nothing under the cup")
            return
        self.held = max(found)[1]
        self.engine.hold(self.roles.robot or "", self.held, not_touching=True)
        log.events.append(f"grasped {self.held}")

    def _release(self) -> None:
        if self.held is not None:
            self.engine.let_go(self.held)
            self.held = None

    def _attach(self, log: StepLog) -> None:
        if self.tool is not None:
            return
        x, y, z = self.tool_pose[:3, 3]
        t, reach = self.scene0.tolerance, self.settings.attach_reach
        found = []
        for body in sorted(self.roles.effectors):
            o = self._bounds(body)
            if -t <= z - o.hi[2] <= reach and o.lo[0] <= x <= o.hi[0] and o.lo[1] <= y <= o.hi[1]:
                found.append((z - o.hi[2], body))
        if not found:
            log.events.append("the tool changer found no end effector under it")
            return
        tool = min(found)[1]
        mount = self.engine.pose(tool)
        mount[:3, 3] += np.array([x, y, z]) - np.array(self._bounds(tool).bottom)
        self.engine.set_pose(tool, mount)
        self.engine.hold(self.roles.robot or "", tool)
        self.tool = tool
        log.events.append(f"took end effector {tool}")

    # -- rest and sensing --------------------------------------------------------------------------
    def settle(self) -> bool:
        """Step until no free body moves (at most `settle_time`); whether it came to rest."""
        s, engine = self.settings, self.engine
        bodies, chunk = engine.bodies(), 5
        end, calm = engine.time + s.settle_time, 0
        while engine.time < end:
            engine.step(chunk)
            calm = calm + chunk if engine.speed(bodies) < s.rest_speed else 0
            if calm >= s.rest_steps:
                return True
        return False

    def snapshot(self, stamp: Stamp | None = None, noise: bool = True) -> Scene:
        """The cell as a sensor sees it now: every object where its body is, posed relative to
        what it rests on or hangs from, stamped with `stamp`; with the twin's pose noise unless
        `noise` is False."""
        engine, roles = self.engine, self.roles
        poses = {b: engine.pose(b) for b in set(roles.body_of.values()) if not roles.static(b)}
        refs = self._refs(poses)
        sigma = self.pose_noise if noise else 0.0
        jitter = {b: self.rng.normal(0.0, sigma, 3) for b in sorted(set(roles.body_of.values()))
                  } if sigma > 0.0 else {}
        objects = []
        for o in self.scene0.objects:
            if o.name == roles.robot:
                objects.append(self.robot_placer.at(engine.pose(o.name), o.ref))
                continue
            body = roles.body_of[o.name]
            at = poses.get(body, frame(self.scene0.get(body)))
            objects.append(self.placers[o.name].at(at, refs.get(o.name, o.ref),
                                                   jitter.get(body)))
        return Scene(tuple(objects), self.scene0.tolerance, source=PHYSICS_SOURCE, stamp=stamp)

    def _refs(self, poses: dict[str, Mat]) -> dict[str, str]:
        """What each moving object is posed relative to: the robot when it is held or worn,
        else what it rests in or on (`_support`), else the world."""
        roles = self.roles
        now = {n: self.placers[n].at(poses.get(roles.body_of[n], frame(self.scene0.get(
            roles.body_of[n]))), WORLD) for n in roles.body_of}
        held = set(self.engine.held())
        refs: dict[str, str] = {}
        for body in poses:
            if body in held:
                refs[body] = roles.robot or WORLD
            else:
                support = self._support(now[body], now, held)
                refs[body] = WORLD if support is None else self.outer[roles.body_of[support]]
        for name, body in roles.body_of.items():
            if name != body and body in poses:
                ref = self.scene0.get(name).ref
                refs[name] = ref if roles.body_of.get(ref) == body else body
        return _without_cycles(refs, self.scene0)

    def _support(self, o: SceneObject, now: dict[str, SceneObject],
                 held: set[str]) -> str | None:
        """What `o` rests on, by the geometry as the checks see it: the smallest open container
        whose floor it stands on, its footprint inside the container's; else the highest object
        whose top face it stands on, their footprints overlapping."""
        t, roles = self.scene0.tolerance, self.roles
        inside, on = [], []
        for name, c in now.items():
            body = roles.body_of[name]
            if body == roles.body_of[o.name] or body in held or name != body:
                continue
            footprint_in = all(c.lo[i] - t <= o.lo[i] and o.hi[i] <= c.hi[i] + t for i in (0, 1))
            if name in roles.open_top and footprint_in and \
                    c.lo[2] - t <= o.lo[2] <= c.lo[2] + self.floor + 2.0 * t:
                inside.append(((c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1]), name))
            elif abs(o.lo[2] - c.hi[2]) <= 2.0 * t and all(
                    c.lo[i] < o.hi[i] and o.lo[i] < c.hi[i] for i in (0, 1)):
                on.append((-c.hi[2], name))
        if inside:
            return min(inside)[1]
        return min(on)[1] if on else None


def _without_cycles(refs: dict[str, str], scene: Scene) -> dict[str, str]:
    """`refs`, an object whose chain of references comes back to it posed in the world."""
    def ref_of(name: str) -> str:
        return refs.get(name, scene.get(name).ref if scene.has(name) else WORLD)

    for name in sorted(refs):
        seen, here = {name}, ref_of(name)
        while here != WORLD:
            if here in seen:
                refs[name] = WORLD
                break
            seen.add(here)
            here = ref_of(here)
    return refs
