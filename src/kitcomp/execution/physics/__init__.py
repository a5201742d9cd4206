"""The physics twin: a cell in MuJoCo that carries out a CRCL program and is sensed step by step.

    >>> twin = PhysicsTwin(knowledge)                      # mujoco from the `sim` extra
    >>> for step, snapshot, log in run_program(twin, scene, commands, plan_id(texts)):
    ...     checks = run_checks(Evaluator(knowledge, snapshot), ...)

`Twin` is what a monitor drives (reset from a scene, run one step's commands, take a
snapshot); `cell_png` draws a snapshot in 3-D for a report. See docs/twin.md.
"""

from __future__ import annotations

from kitcomp.execution.physics.faults import KINDS as FAULTS
from kitcomp.execution.physics.faults import Fault, parse_fault
from kitcomp.execution.physics.picture import cell_png
from kitcomp.execution.physics.program import (
    ProgramStep,
    Twin,
    check_program,
    program_steps,
    run_program,
)
from kitcomp.execution.physics.render import NoRenderer, View
from kitcomp.execution.physics.settings import Settings
from kitcomp.execution.physics.snapshot import PHYSICS_SOURCE, scene_document
from kitcomp.execution.physics.twin import PhysicsTwin, StepLog
from kitcomp.model.scene import plan_id

__all__ = ["FAULTS", "PHYSICS_SOURCE", "Fault", "NoRenderer", "PhysicsTwin", "ProgramStep",
           "Settings", "StepLog", "Twin", "View", "cell_png", "check_program", "parse_fault",
           "plan_id", "program_steps", "run_program", "scene_document"]
