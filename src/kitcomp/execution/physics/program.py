"""A CRCL program as plan steps, and a program carried out on a twin step by step.

`kitcomp commands` writes each plan step as a Message (the step's text) followed by the step's
motions, grasps and tool changes; the reader (kitcomp.loaders.crcl) numbers the commands after
the n-th Message with step n. The commands before the first Message (InitCanon, the length
unit) are step 0, carried out before anything is sensed.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from kitcomp.errors import ModelError
from kitcomp.execution.physics.faults import Fault
from kitcomp.execution.physics.twin import StepLog
from kitcomp.model.commands import Command
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene, Stamp


class Twin(Protocol):
    """What drives a cell step by step and senses it: the physics twin is one. `tool` and
    `held`: the end effector the robot wears and the object it holds now (None: none)."""

    tool: str | None
    held: str | None

    def reset(self, scene: Scene) -> Scene:
        """Build the cell of `scene`; what it looks like at rest."""
        ...

    def run(self, commands: Sequence[Command], fault: Fault | None = None) -> StepLog:
        """Carry out one step's commands (with `fault`), then come to rest."""
        ...

    def snapshot(self, stamp: Stamp | None = None, noise: bool = True) -> Scene:
        """What the cell looks like now, stamped."""
        ...


@dataclass(frozen=True)
class ProgramStep:
    """The commands of one plan step: its number, its text (the Message), its commands."""

    number: int
    text: str
    commands: tuple[Command, ...]


def program_steps(commands: Sequence[Command]) -> list[ProgramStep]:
    """The program cut at its Messages: step 0 (what comes before the first), then one step per
    Message, in order; EndCanon belongs to none."""
    steps = [ProgramStep(0, "", ())]
    for c in commands:
        if c.kind == "Message":
            steps.append(ProgramStep(len(steps), c.text, (c,)))
        elif c.kind != "EndCanon":
            last = steps[-1]
            steps[-1] = ProgramStep(last.number, last.text, (*last.commands, c))
    return steps


def check_program(steps: Sequence[ProgramStep], plan: Sequence[PlanStep], source: str) -> None:
    """ModelError unless the program's steps are the plan's, in order (Message texts)."""
    texts = [s.text for s in steps[1:]]
    wanted = [p.text() for p in plan]
    for number, (have, want) in enumerate(zip(texts, wanted, strict=False), start=1):
        if have != want:
            raise ModelError(f"step {number} of the program is {have!r}, the plan's is "
                             f"{want!r}: not the program of this plan", source)
    if len(texts) != len(wanted):
        raise ModelError(f"the program has {len(texts)} steps, the plan {len(wanted)}", source)


def run_program(twin: Twin, scene: Scene, commands: Sequence[Command], plan: str,
                faults: Mapping[int, Fault] | None = None,
                ) -> Iterator[tuple[ProgramStep, Scene, StepLog]]:
    """Carry `commands` out on `twin` from `scene`: after each plan step, the step, the snapshot
    (stamped with `plan` and the step's number) and what happened. `faults` maps step numbers
    to the fault of that step."""
    faults = faults or {}
    twin.reset(scene)
    steps = program_steps(commands)
    twin.run(steps[0].commands)
    for step in steps[1:]:
        log = twin.run(step.commands, faults.get(step.number))
        yield step, twin.snapshot(Stamp(plan, step.number)), log
