"""One planning request, solve -> bind -> validate, for a compiled model or a user's PDDL files.

Every request goes through the same three steps: an engine solves a task (`solve`: its plan
comes back under the names the task uses), the plan is bound to the problem it answers (the
ontology's names; the lifted formulation's tokens bound to concrete parts; a user's files'
spelling), and the bound plan is validated against that problem (`validated`). What differs
between the formulations and strategies is only which task is solved and how its plan is bound
(kitcomp.planning.formulations).

Why a problem has no plan is looked for around the flow, before it (a proof means no planner
runs) and after an "unsolvable" or a time-out (kitcomp.planning.reasons: `proven_unsolvable`,
`explained`, called by kitcomp.planning.plan and plan_pddl).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

from kitcomp.errors import PlanningError
from kitcomp.model import Compiled, PlanResult, PlanStep, Status
from kitcomp.pddl.names import Names
from kitcomp.planning.checking import Checked, Validator, check_files, check_model
from kitcomp.planning.engine import Config, Engine, Needs, Task, Verdict, needs, refusal
from kitcomp.planning.files import PddlFiles
from kitcomp.planning.validate import ReadBack
from kitcomp.progress import Progress, reported, silent


def seconds_allowed(timeout: float | None) -> float | None:
    """A time limit as a request keeps it: None (no limit) for None, inf and any limit beyond
    what the operating system can wait for; PlanningError for one that is no positive number."""
    if timeout is None:
        return None
    try:
        value = float(timeout)
    except (TypeError, ValueError):
        raise PlanningError(f"timeout must be a number of seconds, not {timeout!r}") from None
    if math.isnan(value) or value <= 0:
        raise PlanningError(f"timeout must be a positive number of seconds (inf: no limit), "
                            f"not {timeout!r}")
    return None if value >= threading.TIMEOUT_MAX else value


@dataclass(frozen=True)
class Request:
    """One planning request: the engine, the configuration as given, the time it may take from
    `started`, who validates, and kitcomp's validator's reading begun in the background."""

    engine: Engine
    text: str | None
    timeout: float | None
    validator: Validator
    started: float
    read: ReadBack | None = None
    progress: Progress = silent

    def left(self) -> float | None:
        """Seconds left (None: no limit)."""
        if self.timeout is None:
            return None
        return self.timeout - (time.perf_counter() - self.started)

    def said(self, message: str) -> str:
        """A planner's message, with a time-out named by the time the request was given."""
        if message.startswith("no plan within") and self.timeout is not None:
            return f"no plan within {self.timeout:g} s"
        return message

    def result(self, status: Status, label: str, times: Mapping[str, float], message: str,
               steps: Sequence[PlanStep] = (), strategy: str = "whole") -> PlanResult:
        """A PlanResult of this request."""
        return PlanResult(status, tuple(steps), self.engine.name, label, times, message,
                          validator=self.validator, strategy=strategy)


def check_supported(engine: Engine, need: Needs) -> None:
    """PlanningError (one line) when `engine` cannot plan a problem of `need`."""
    refused = refusal(engine.name, engine.supports(), need)
    if refused:
        raise PlanningError(refused)


@dataclass(frozen=True)
class Solved:
    """What an engine gave for a task: its verdict, and its plan under the names of the problem
    it answers (a model's ontology names, or the spelling of a user's files)."""

    verdict: Verdict
    steps: tuple[PlanStep, ...]

    @property
    def times(self) -> dict[str, float]:
        """The planner's seconds."""
        return {"plan": self.verdict.seconds}


def solve(request: Request, config: Config, model: Compiled) -> Solved:
    """Solve `model` with the time left; the plan comes back under the model's names."""
    names = Names(model)
    verdict = request.engine.solve(Task(model, names), config, request.left())
    steps = tuple(PlanStep(names.actions.original(s.action),
                           tuple(names.objects.original(a) for a in s.args))
                  for s in verdict.steps)
    return Solved(replace(verdict, message=request.said(verdict.message)), steps)


def solve_files(request: Request, config: Config, files: PddlFiles) -> Solved:
    """Solve a user's PDDL files with the time left; the plan comes back spelled as the files
    spell their names, in whatever letter case the planner wrote them."""
    verdict = request.engine.solve(files.task(), config, request.left())
    steps = tuple(verdict.steps)
    if files.model is not None:
        actions = {a.name.lower(): a.name for a in files.model.domain.actions}
        objects = {o.name.lower(): o.name for o in files.model.problem.objects}
        steps = tuple(PlanStep(actions.get(s.action.lower(), s.action),
                               tuple(objects.get(a.lower(), a) for a in s.args)) for s in steps)
    return Solved(replace(verdict, message=request.said(verdict.message)), steps)


def unsolved(request: Request, found: Solved) -> PlanResult:
    """The result of a verdict with no plan (why no plan exists is looked for after the flow,
    kitcomp.planning.reasons.explained)."""
    verdict = found.verdict
    return request.result(verdict.status, verdict.label, found.times, verdict.message)


def validated(request: Request, model: Compiled, steps: Sequence[PlanStep], label: str,
              times: Mapping[str, float], invalid: str, solved: str,
              strategy: str = "whole") -> PlanResult:
    """Bound steps validated against the (faithful) model: "solved" with the message `solved`
    after the step count, or "error" saying `invalid` and why."""
    checked = reported(request.progress, "validating", len(steps), lambda: check_model(
        model, steps, request.validator, request.read))
    return judged(request, checked, steps, label, times, invalid, solved, strategy)


def judged(request: Request, checked: Checked, steps: Sequence[PlanStep], label: str,
           times: Mapping[str, float], invalid: str, solved: str,
           strategy: str = "whole") -> PlanResult:
    """A validation's result: "solved", or "error" saying `invalid` and why."""
    times = {**times, **checked.times}
    if checked.why is not None:
        return request.result("error", label, times, f"{invalid}: {checked.why}",
                              strategy=strategy)
    return request.result("solved", label, times, f"{len(steps)} steps, {solved}", steps,
                          strategy)


def plan_files(request: Request, config: Config, files: PddlFiles,
               up_problem: object) -> PlanResult:
    """A user's PDDL files: solve, spell the plan as the files do, validate it against them."""
    if files.model is not None:
        check_supported(request.engine, needs(files.model))
    found = solve_files(request, config, files)
    if found.verdict.status != "solved":
        return unsolved(request, found)
    checked = check_files(files, up_problem, found.steps, request.validator)
    return judged(request, checked, found.steps, found.verdict.label, found.times,
                  "the planner's plan does not validate", "validated")
