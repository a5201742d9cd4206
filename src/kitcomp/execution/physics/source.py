"""The physics twin as a monitor's source of scenes (`kitcomp monitor --twin mujoco`).

Each plan the monitor follows becomes a CRCL program (the caller's `commands`: the same
commands `kitcomp commands` writes, from the cell's geometry for the first plan and from the
sensed scene, with the tool worn and the object held, for a remedy or a re-plan). Each step the
monitor reaches is that program's step, carried out on the twin; the snapshot after it is
stamped with the plan and the step. A fault given for a step of the first plan happens there;
after a remedy or a re-plan the twin runs without faults.

A resumed run (`resumed`: the steps carried out before) rebuilds the twin from the cell as it
was after the last of them (`kept`: the cell without sensor noise, stamped with where the run
stands): poses, what is held and worn; velocities, contact forces and the sleep of
bodies at rest are not kept (the cell was at rest), nor the sensor noise's draws. Its programs
are made from that scene, and it runs without faults.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from kitcomp.errors import KitcompError, ModelError
from kitcomp.execution.physics.faults import Fault
from kitcomp.execution.physics.program import ProgramStep, Twin, check_program, program_steps
from kitcomp.execution.physics.twin import StepLog
from kitcomp.model.commands import Command
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene, Stamp, plan_id
from kitcomp.model.state import State

#: The commands of `steps` from `scene` (None: the cell's own geometry), the robot wearing
#: `tool` and holding `held`.
CommandsFor = Callable[[Sequence[PlanStep], Scene | None, str | None, str | None], list[Command]]


@dataclass(frozen=True)
class Program:
    """A CRCL program the twin was given: for plan `number`, from its step `index` on."""

    number: int
    index: int
    steps: tuple[PlanStep, ...]
    commands: tuple[Command, ...]


@dataclass(frozen=True)
class Ran:
    """One plan step carried out: plan `number`, its step `step`, the fault, the log, the
    snapshots before and after it, and the tool worn and the object held before it."""

    number: int
    step: int
    text: str
    fault: Fault | None
    log: StepLog
    before: Scene
    after: Scene
    tool: str | None
    held: str | None


class PhysicsScenes:
    """The monitor's scenes from a physics twin (see the module docstring)."""

    def __init__(self, twin: Twin, start: Scene, commands: CommandsFor,
                 faults: Mapping[int, Fault] | None = None, *,
                 resumed: int | None = None) -> None:
        self.twin, self.start, self.commands = twin, start, commands
        #: Steps carried out before this run went on from `start` (None: a new run).
        self.resumed = resumed
        self._stamp: Stamp | None = None
        self.faults = dict(faults or {}) if resumed is None else {}
        self.programs: list[Program] = []
        self.ran: list[Ran] = []
        self._steps: list[ProgramStep] = []
        self._at, self._index, self._plan, self._number = 0, 0, "", 0

    def first(self, k: int = 0) -> Scene:
        """The twin built from the start scene, at rest (`k` > 0, the scenes a resumed run has
        had: only when this is a resumed run's start)."""
        if k and self.resumed is None:
            raise KitcompError("the physics twin was not built from a resumed run's cell, so it "
                               "cannot go on with one: run it again without --resume")
        return self.twin.reset(self.start)

    @property
    def carried(self) -> int:
        """The steps the run has carried out on the twin, those before a resume included."""
        return (self.resumed or 0) + len(self.ran)

    def follow(self, number: int, steps: Sequence[PlanStep], index: int, scene: Scene,
               state: State) -> None:
        """Make the program of `steps` from `index`, from the scene the twin is in now."""
        rest = list(steps[index:])
        fresh = not self.programs and self.resumed is None  # from the cell's own geometry
        commands = self.commands(rest, None if fresh else scene, self.twin.tool, self.twin.held)
        program = program_steps(commands)
        check_program(program, rest, f"the program of plan {number}")
        self.twin.run(program[0].commands)
        self.programs.append(Program(number, index, tuple(steps), tuple(commands)))
        self._steps, self._at, self._index = program, 1, index
        self._plan, self._number = plan_id([s.text() for s in steps]), number
        if len(self.programs) > 1:
            self.faults = {}  # a fault is the first plan's, as the user gave it
        self._stamp = Stamp(self._plan, index)

    def __call__(self, k: int, current: Scene, step: PlanStep, state: State) -> Scene:
        if self._at >= len(self._steps) or self._steps[self._at].text != step.text():
            raise ModelError(f"the monitor carries out {step.text()}, which is not the next "
                             f"step of the twin's program (plan {self._number})")
        number = self._index + self._at
        fault = self.faults.get(number) if len(self.programs) == 1 else None
        carried = self.twin.tool, self.twin.held
        log = self.twin.run(self._steps[self._at].commands, fault)
        after = self.twin.snapshot(Stamp(self._plan, number))
        self.ran.append(Ran(self._number, number, step.text(), fault, log, current, after,
                            *carried))
        self._at += 1
        self._stamp = after.stamp
        return after

    def kept(self) -> tuple[Scene, int] | None:
        """The twin's cell now, without sensor noise, stamped with the step it follows (the
        plan and step where the run stands), and the steps carried out; None before the first
        program."""
        if self._stamp is None:
            return None
        return self.twin.snapshot(self._stamp, noise=False), self.carried

    def program_of(self, number: int) -> Program | None:
        """The first program plan `number` was given (its whole program, for the first plan)."""
        return next((p for p in self.programs if p.number == number), None)
