"""From a plan of high-level actions to robot commands (seed 2.4), for a CRCL program.

The kinematic model of the cell (kitcomp.execution.kinematics) carries out each step from the
cell's geometry and says which motions, grasps, releases, tool changes, dwells and signals do it.
"""

from __future__ import annotations

from collections.abc import Sequence

from kitcomp.execution.kinematics import Kinematics
from kitcomp.execution.twin import start_scene
from kitcomp.model.cell import Cell
from kitcomp.model.commands import Command
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene


def plan_commands(steps: Sequence[PlanStep], cell: Cell, scene: Scene | None = None, *,
                  tool: str | None = None, held: str | None = None) -> list[Command]:
    """The CRCL commands that carry out `steps` in `cell`, from its initial geometry (`scene`:
    from this one instead, the robot wearing `tool` and holding `held`: a re-plan's start)."""
    model = Kinematics(cell, scene if scene is not None else start_scene(cell), tool, held)
    out = [Command("InitCanon"), Command("SetLengthUnits", text="meter")]
    for number, step in enumerate(steps, start=1):
        out += model.step(step, number=number)
    out.append(Command("EndCanon"))
    return out


def describe(command: Command) -> str:
    """One readable line for `command`."""
    if command.kind == "MoveTo" and command.pose is not None:
        x, y, z = command.pose.point
        how = "straight " if command.straight else ""
        return f"MoveTo {how}({x:.3f}, {y:.3f}, {z:.3f})"
    if command.kind == "SetEndEffector":
        return f"SetEndEffector {command.setting:g}"
    if command.kind == "Dwell":
        return f"Dwell {command.seconds:g} s"
    if command.text:
        return f"{command.kind} {command.text}"
    return command.kind
