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
from kitcomp.execution.physics.mjcf import cell_mjcf
from kitcomp.execution.physics.motion import Leg, path, samples
from kitcomp.execution.physics.roles import Roles, find_roles, floor_thickness
from kitcomp.execution.physics.sensing import Box, Sensor
from kitcomp.execution.physics.settings import Settings
from kitcomp.model.commands import Command, ToolPose
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.scene import Scene, Stamp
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
        self.robot: str = self.roles.robot
        parts = frozenset(o.name for o in scene.objects
                          if self.knowledge.tree.is_a(o.cls, PART))
        self._engine = Engine(cell_mjcf(scene.objects, self.roles, s, self.floor, parts))
        self.sensor = Sensor(scene, self.roles, self.floor, self.pose_noise, self.seed)
        self.tool_pose = self.sensor.tool_point.copy()
        self.tool: str | None = None
        self.held: str | None = None
        for body in sorted(self.roles.carried):
            self.engine.hold(self.robot, body, not_touching=body not in self.roles.effectors)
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

    # -- carrying out commands ---------------------------------------------------------------------
    def run(self, commands: Sequence[Command], fault: Fault | None = None) -> StepLog:
        """Carry out `commands` (one plan step's), with `fault` if given, then come to rest."""
        log, start = StepLog(), self.engine.time
        drop_pending = fault is not None and fault.kind == "drop"
        for command in commands:
            if command.kind == "MoveTo" and command.pose is not None:
                drop_pending = self._move(command.pose, command.straight, fault, drop_pending,
                                          log)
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

    def _move(self, to: ToolPose, straight: bool, fault: Fault | None, drop_pending: bool,
              log: StepLog) -> bool:
        """Drive the tool point to `to`; whether a drop fault is still to happen."""
        s, engine = self.settings, self.engine
        target = np.eye(4)
        target[:3, :3] = _rotation(to)
        target[:3, 3] = to.point
        if fault is not None and fault.kind == "misplace":
            target[:3, 3] += np.array(fault.offset)
        start = self.tool_pose.copy()
        legs = [Leg(a, b, s.speed, s.acceleration)
                for a, b in path(start[:3, 3], target[:3, 3], straight, self._travel())]
        drop_here = drop_pending and self.held is not None
        slip = fault is not None and fault.kind == "slip"
        turning = not np.allclose(start[:3, :3], target[:3, :3])
        pose = start.copy()
        for point, acc, share in samples(legs, engine.timestep):
            pose[:3, 3] = point
            if turning:
                pose[:3, :3] = engine.turn(start[:3, :3], target[:3, :3], share)
            engine.move_mocap(self.robot, pose)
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
        engine.move_mocap(self.robot, target)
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
        boxes = self._boxes()
        top = max([self.sensor.static_top, *(float(hi[2]) for b, (_, hi) in boxes.items()
                                             if b not in carried)])
        bottoms = [float(lo[2]) for b, (lo, _) in boxes.items() if b in carried]
        point = float(self.tool_pose[2, 3])
        hang = point - min(bottoms, default=point)
        return top + max(hang, 0.0) + self.settings.clearance

    # -- grasping and tool changes ---------------------------------------------------------------
    def _boxes(self, bodies: tuple[str, ...] | None = None) -> dict[str, Box]:
        """The world bounds of free bodies (all of them if not named)."""
        engine = self.engine
        return self.sensor.boxes({b: engine.pose(b) for b in (bodies or engine.bodies())})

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
        boxes = self._boxes()
        (lo, hi) = boxes[self.tool or ""]
        x, y, z = (lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, lo[2]
        t, reach = self.scene0.tolerance, self.settings.grasp_reach
        found = [(float(top[2]), body) for body, (low, top) in boxes.items()
                 if body != self.tool and abs(top[2] - z) <= reach
                 and low[0] - t <= x <= top[0] + t and low[1] - t <= y <= top[1] + t]
        if not found:
            log.events.append("the grasp found nothing under the cup")
            return
        self.held = max(found)[1]
        self.engine.hold(self.robot, self.held, not_touching=True)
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
        boxes = self._boxes(tuple(sorted(self.roles.effectors)))
        found = [(float(z - hi[2]), body) for body, (lo, hi) in boxes.items()
                 if -t <= z - hi[2] <= reach and lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]]
        if not found:
            log.events.append("the tool changer found no end effector under it")
            return
        tool = min(found)[1]
        mount = self.engine.pose(tool)
        lo, hi = boxes[tool]
        mount[:3, 3] += np.array([x - (lo[0] + hi[0]) / 2.0, y - (lo[1] + hi[1]) / 2.0, z - lo[2]])
        self.engine.set_pose(tool, mount)
        self.engine.hold(self.robot, tool)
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
        """The cell as a sensor sees it now (sensing.py), stamped with `stamp`; with the twin's
        pose noise unless `noise` is False."""
        engine = self.engine
        poses = {b: engine.pose(b) for b in engine.bodies()}
        return self.sensor.snapshot(poses, engine.pose(self.robot),
                                    set(engine.held()), stamp, noise)
