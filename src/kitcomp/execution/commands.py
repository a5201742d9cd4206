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


def plan_commands(steps: Sequence[PlanStep], cell: Cell) -> list[Command]:
    """The CRCL commands that carry out `steps` in `cell`, from its initial geometry."""
    model = Kinematics(cell, start_scene(cell))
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
