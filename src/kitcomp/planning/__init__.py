"""The planning layer: plan for a compiled model and return a validated plan.

    >>> from kitcomp import load
    >>> from kitcomp.planning import plan
    >>> result = plan(load("examples/a2b2c1"))
    >>> print(result.status)
    solved
    >>> print(result.text())          # 1 (attach-eff robot_1 tray_gripper tray_gripper_holder) ...

By default the *lifted* formulation is planned (kitcomp.planning.lifted: interchangeable parts
counted), its plan bound to concrete parts, and the bound plan validated against the faithful
(per-part) problem; `formulation="faithful"` plans the per-part problem as the seed shows it. Every
plan is validated before it is "solved"; an invalid plan is an "error". ENHSP is run on the PDDL
text that `kitcomp compile` writes (kitcomp.planning.enhsp); unified-planning is imported only to
validate (its problem is built from the model, kitcomp.planning.engine) or to run another engine.
"""

from __future__ import annotations

import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Literal

from kitcomp.errors import PlanningError
from kitcomp.model import Compiled, PlanResult, PlanStep, Status
from kitcomp.model.state import State
from kitcomp.pddl.emit import domain_text, problem_text
from kitcomp.pddl.names import Names
from kitcomp.planning import engine, enhsp, refusals
from kitcomp.planning import validate as own_validator
from kitcomp.planning.decompose import Split, plan_per_kit, split_goal
from kitcomp.planning.enhsp import (
    ENHSP_DEFAULT,
    ENHSP_LIFTED_DEFAULT,
    ENHSP_PRESETS,
    EngineConfig,
    check_java,
)
from kitcomp.planning.files import (
    PddlFiles,
    model_of,
    read_first,
    readable,
    texts_for_up,
)
from kitcomp.planning.lifted import Abstraction, BindError, abstraction, bind
from kitcomp.planning.reasons import explained, proven_unsolvable
from kitcomp.progress import Progress, reported, silent

__all__ = ["DEFAULT_VALIDATOR", "ENHSP_DEFAULT", "ENHSP_LIFTED_DEFAULT", "ENHSP_PRESETS",
           "VALIDATORS", "PlanResult", "PlanStep", "Status", "Validator", "check_java",
           "oneshot_planners", "plan", "plan_pddl", "validate"]

Formulation = Literal["faithful", "lifted"]
FORMULATIONS = ("lifted", "faithful")
Validator = Literal["kitcomp", "unified-planning", "both"]
#: kitcomp's own (kitcomp.planning.validate), unified-planning's SequentialPlanValidator, or
#: both (a plan is valid only when both say so; a disagreement is an error).
VALIDATORS: tuple[Validator, ...] = ("kitcomp", "unified-planning", "both")
#: The validator used when none is named (the test suite sets "both").
DEFAULT_VALIDATOR: Validator = "kitcomp"
Strategy = Literal["auto", "whole", "per-kit"]
STRATEGIES: tuple[Strategy, ...] = ("auto", "whole", "per-kit")
#: "auto" plans kit by kit from this many kits on; below it the whole problem is as fast
#: (docs/scale.md has the measurements).
PER_KIT_FROM = 3


def oneshot_planners() -> list[str]:
    """Names of the installed unified-planning oneshot planning engines."""
    return engine.oneshot_planners()


def _check_planner(planner: str) -> None:
    if planner in enhsp.ENGINES:
        check_java()
        enhsp.jar()
    else:
        engine.check_planner(planner)


class _Run:
    """One planning request: the planner, its configuration and the time left."""

    def __init__(self, planner: str, configuration: str | None, timeout: float | None,
                 default: str, validator: Validator = DEFAULT_VALIDATOR,
                 read: own_validator.ReadBack | None = None) -> None:
        self.planner, self.timeout, self.validator = planner, timeout, validator
        self.read, self.progress = read, silent  # progress: hears of each phase, with counts
        self.started = time.perf_counter()
        self.text = configuration
        self.config: EngineConfig | None = None
        if planner in enhsp.ENGINES:
            self.config = enhsp.configure(planner, configuration, default)
        self.params = engine.parameters(planner, configuration) if self.config is None else {}

    def left(self) -> float | None:
        if self.timeout is None:
            return None
        return self.timeout - (time.perf_counter() - self.started)

    def said(self, message: str) -> str:
        """A planner's message, with a time-out named by the time the request was given."""
        if message.startswith("no plan within") and self.timeout is not None:
            return f"no plan within {self.timeout:g} s"
        return message

    def label(self) -> str:
        return self.config.label if self.config is not None else (self.text or "")

    def solve(self, model: Compiled, names: Names) -> tuple[Status, tuple[PlanStep, ...],
                                                            str, float, str]:
        """Plan `model`: status, raw steps (PDDL names), message, seconds, configuration run."""
        if self.config is not None:
            with tempfile.TemporaryDirectory(prefix="kitcomp-plan-") as tmp:
                domain, problem = Path(tmp, "domain.pddl"), Path(tmp, "problem.pddl")
                domain.write_text(domain_text(model, names), encoding="utf-8")
                problem.write_text(problem_text(model, names), encoding="utf-8")
                verdict, label = enhsp.solve(domain, problem, self.config, self.left())
            return (verdict.status, verdict.plan or (), self.said(verdict.message),
                    verdict.seconds, label)
        outcome = engine.solve(engine.build_problem(model, names), self.planner, self.params,
                               self.left())
        return (outcome.status, outcome.plan or (), self.said(outcome.message), outcome.seconds,
                self.label())


def _named(raw: Sequence[PlanStep], names: Names) -> list[PlanStep]:
    """Steps under the ontology's names."""
    return [PlanStep(names.actions.original(s.action),
                     tuple(names.objects.original(x) for x in s.args)) for s in raw]


def _check(model: Compiled, names: Names, steps: Sequence[PlanStep], times: dict[str, float],
           validator: Validator = DEFAULT_VALIDATOR,
           read: own_validator.ReadBack | None = None) -> str | None:
    """Validate against the model (None: valid, else why not); times are recorded."""
    started = time.perf_counter()
    ours = theirs = None
    if validator in ("kitcomp", "both"):
        ours = own_validator.validate(model, steps, read.of(model) if read else None)
        times["validate"] = time.perf_counter() - started
    if validator in ("unified-planning", "both"):
        started = time.perf_counter()
        problem = engine.build_problem(model, names)
        built = time.perf_counter()
        raw = [PlanStep(names.actions.pddl(s.action), tuple(names.objects.pddl(a) for a in s.args))
               for s in steps]
        try:
            theirs = engine.validation_message(problem, raw)
        except PlanningError as e:  # a step unified-planning cannot build: invalid for both
            if validator != "both":
                raise
            theirs = e.message()
        times["up-build"] = built - started
        times["up-validate" if validator == "both" else "validate"] = time.perf_counter() - built
    return _verdict(validator, ours, theirs)


def _verdict(validator: Validator, ours: str | None, theirs: str | None) -> str | None:
    if validator == "unified-planning":
        return theirs
    if validator == "kitcomp" or (ours is None) == (theirs is None):
        return ours
    return (f"the validators disagree: kitcomp says {ours or 'valid'}; unified-planning says "
            f"{theirs or 'valid'}")


def _faithful(model: Compiled, run: _Run, times: dict[str, float]) -> PlanResult:
    names = Names(model)
    status, raw, message, seconds, label = reported(run.progress, "planning (faithful)", 1,
                                                    lambda: run.solve(model, names))
    times["plan"] = times.get("plan", 0.0) + seconds
    if status != "solved":
        return PlanResult(status, (), run.planner, label, times, message)
    steps = _named(raw, names)
    why = reported(run.progress, "validating", len(steps),
                   lambda: _check(model, names, steps, times, run.validator, run.read))
    if why is not None:
        return PlanResult("error", (), run.planner, label, times,
                          f"the planner's plan does not validate: {why}",
                          validator=run.validator)
    return PlanResult("solved", tuple(steps), run.planner, label, times,
                      f"{len(steps)} steps, validated", validator=run.validator)


def _lifted(model: Compiled, ab: Abstraction, run: _Run, times: dict[str, float]) -> PlanResult:
    lifted_names = Names(ab.lifted)
    status, raw, message, seconds, ran = reported(run.progress, "planning (lifted)", 1,
                                                  lambda: run.solve(ab.lifted, lifted_names))
    label = f"{ran} (lifted: {ab.parts} parts in {len(ab.groups)} groups)"
    times["plan"] = seconds
    if status == "timeout":
        return PlanResult("timeout", (), run.planner, label, times, f"{message} (lifted)")
    if status != "solved":
        return _fallback(model, run, times, label, message or status)
    started = time.perf_counter()
    try:
        steps = reported(run.progress, "binding parts", 1, lambda: bind(
            ab, _named(raw, lifted_names), State.initial(model.problem)))
    except BindError as e:
        times["bind"] = time.perf_counter() - started
        return _fallback(model, run, times, label, str(e))
    times["bind"] = time.perf_counter() - started
    why_not = reported(run.progress, "validating", len(steps), lambda: _check(
        model, Names(model), steps, times, run.validator, run.read))
    if why_not is not None:
        return PlanResult("error", (), run.planner, label, times, "the bound plan does not "
                          f"validate against the faithful problem: {why_not}",
                          validator=run.validator)
    return PlanResult("solved", tuple(steps), run.planner, label, times,
                      f"{len(steps)} steps, bound to concrete parts and validated against the "
                      "faithful problem", validator=run.validator)


def _fallback(model: Compiled, run: _Run, times: dict[str, float], label: str,
              why: str) -> PlanResult:
    """The faithful problem, with its own preset and the time left, after the lifted one."""
    left = run.left()
    if left is not None and left <= 0:
        return PlanResult("timeout", (), run.planner, label, times,
                          f"lifted: {why}; no time left for the faithful problem")
    faithful = _Run(run.planner, None if run.config is not None else run.text, left,
                    ENHSP_DEFAULT, run.validator, run.read)
    faithful.progress = run.progress
    result = _faithful(model, faithful, times)
    return PlanResult(result.status, result.steps, run.planner,
                      f"{label}, then {result.configuration} (faithful)", result.times,
                      f"lifted: {why}; faithful: {result.message}", validator=result.validator)


def _per_kit(model: Compiled, ab: Abstraction | None, split: Split, run: _Run,
             times: dict[str, float], progress: Progress) -> PlanResult | str:
    """Plan kit by kit; the result, or why the whole problem must be planned instead."""
    target = ab.lifted if ab is not None else model

    def solve(sub: Compiled) -> tuple[Status, list[PlanStep], str]:
        names = Names(sub)
        status, raw, message, seconds, _ = run.solve(sub, names)
        times["planner"] = times.get("planner", 0.0) + seconds
        return status, _named(raw, names), message

    started = time.perf_counter()
    outcome = plan_per_kit(target, split, solve, progress)
    times["plan"] = time.perf_counter() - started
    if outcome.status != "solved":
        return outcome.message
    steps = outcome.steps
    label = run.label()
    if ab is not None:
        label += f" (lifted: {ab.parts} parts in {len(ab.groups)} groups)"
        started = time.perf_counter()
        try:
            steps = reported(progress, "binding parts", 1, lambda: tuple(bind(
                ab, steps, State.initial(model.problem))))
        except BindError as e:
            return str(e)
        times["bind"] = time.perf_counter() - started
    why = reported(progress, "validating", len(steps), lambda: _check(
        model, Names(model), steps, times, run.validator, run.read))
    if why is not None:
        return PlanResult("error", (), run.planner, label, times, "the per-kit plan does not "
                          f"validate against the faithful problem: {why}",
                          validator=run.validator, strategy="per-kit")
    return PlanResult("solved", steps, run.planner, label, times,
                      f"{len(steps)} steps, planned per {split.key_type} ({outcome.message}) "
                      "and validated against the faithful problem", validator=run.validator,
                      strategy="per-kit")


def _strategy(ab: Abstraction | None, model: Compiled, strategy: Strategy
              ) -> tuple[Split | None, str]:
    """The split to plan per kit (None: plan whole), and a note when per-kit was asked for but
    does not apply."""
    if strategy == "whole":
        return None, ""
    split = split_goal(ab.lifted if ab is not None else model)
    if split is None:
        return None, ("per-kit: the goal does not split into independent parts (a condition "
                      "ties two of them, or there is one)" if strategy == "per-kit" else "")
    if strategy == "auto" and len(split.groups) < PER_KIT_FROM:
        return None, ""
    return split, ""


def plan(
    model: Compiled,
    planner: str = "enhsp",
    configuration: str | None = None,
    timeout: float | None = None,
    *,
    formulation: Formulation = "lifted",
    validator: Validator | None = None,
    strategy: Strategy = "auto",
    progress: Progress = silent,
) -> PlanResult:
    """Plan for a compiled model and validate the plan against the model's (faithful) problem.

    `planner` is "enhsp" (the bundled ENHSP, run directly), "enhsp-opt", or any installed
    unified-planning oneshot engine (`oneshot_planners()`). For ENHSP, `configuration` is a preset
    (`ENHSP_PRESETS`) or ENHSP flags such as "-h hadd -s gbfs" (default: `ENHSP_LIFTED_DEFAULT`
    for the lifted problem, `ENHSP_DEFAULT` for the faithful one); for other engines, key=value
    parameters. `timeout` is in seconds for the whole request. Step names are the ontology's.

    With `formulation="lifted"` (the default) the counted problem is planned; when it has no
    plan, its plan cannot be bound, or counting does not apply to the domain, the faithful problem
    is planned with the time left and its own default configuration (the message says why).

    `strategy="per-kit"` plans a goal made of independent kits one kit after the other, reusing
    sub-plans by renaming (kitcomp.planning.decompose); when a kit's sub-problem fails, the whole
    problem is planned with the time left and the message says why. "whole" plans the whole
    problem; "auto" (the default) plans per kit from `PER_KIT_FROM` kits on. `progress` hears of
    each kit.

    Every plan is validated before it is "solved": by kitcomp's own validator (the default;
    kitcomp.planning.validate), by unified-planning's, or by both (`validator`).

    Raises PlanningError when the planner cannot run at all (no Java 17+, unknown planner or
    configuration); every planner outcome is a PlanResult.
    """
    chosen = refusals.validator_for_model(model, _check_validator(validator))
    result = explained(_plan(model, planner, configuration, timeout, formulation, chosen,
                             strategy, progress), model)
    return result if result.validator else replace(result, validator=chosen)


def _plan(model: Compiled, planner: str, configuration: str | None, timeout: float | None,
          formulation: Formulation, validator: Validator, strategy: Strategy,
          progress: Progress) -> PlanResult:
    if formulation not in FORMULATIONS:
        raise PlanningError(f"unknown formulation {formulation!r}: faithful or lifted")
    if strategy not in STRATEGIES:
        raise PlanningError(f"unknown strategy {strategy!r}: {', '.join(STRATEGIES)}")
    _check_planner(planner)
    started = time.perf_counter()
    times: dict[str, float] = {}
    ab = None
    default = ENHSP_DEFAULT if formulation == "faithful" else ENHSP_LIFTED_DEFAULT
    run = _Run(planner, configuration, timeout, default, validator)  # checks the configuration
    run.progress = progress
    if (proven := proven_unsolvable(model, planner, validator, times)) is not None:
        return proven
    if validator in ("kitcomp", "both"):
        run.read = own_validator.ReadBack(model)
    if formulation == "lifted":
        try:
            ab = abstraction(model)
        except PlanningError as e:
            times["compile"] = time.perf_counter() - started
            return _fallback(model, run, times, "lifted", str(e))
    split, note = _strategy(ab, model, strategy)
    times["compile"] = time.perf_counter() - started
    if split is not None:
        done = _per_kit(model, ab, split, run, times, progress)
        if isinstance(done, PlanResult):
            return done
        left = run.left()
        if left is not None and left <= 0:
            return PlanResult("timeout", (), planner, run.label(), times,
                              f"no plan within {timeout:g} s (per-kit: {done})",
                              validator=validator, strategy="per-kit")
        note = f"per-kit: {done}"
        times["per-kit"] = times.pop("plan", 0.0)
    result = _lifted(model, ab, run, times) if ab is not None else _faithful(model, run, times)
    if not note:
        return result
    return replace(result, message=f"{note}; whole: {result.message}")


def plan_pddl(
    domain_path: str | os.PathLike[str],
    problem_path: str | os.PathLike[str],
    planner: str = "enhsp",
    configuration: str | None = None,
    timeout: float | None = None,
    *,
    validator: Validator | None = None,
) -> PlanResult:
    """Plan for PDDL files and validate the plan against them (`validator` as for `plan`; kitcomp's
    reads the files with kitcomp.pddl.read, unified-planning's with its own reader).

    Step names are the files' names as the planner writes them.
    """
    _check_planner(planner)
    validator = _check_validator(validator)
    run = _Run(planner, configuration, timeout, ENHSP_DEFAULT, validator)
    started = time.perf_counter()
    files = read_first(Path(domain_path), Path(problem_path), validator != "unified-planning")
    problem = None
    if run.config is None or validator != "kitcomp":
        problem = engine.read_pddl_texts(*texts_for_up(files),
                                         (str(files.domain), str(files.problem)))
        validator = refusals.validator_for_problem(problem, validator)
    times = {"parse": time.perf_counter() - started}
    read = readable(files)
    if (proven := proven_unsolvable(read, planner, validator, times)) is not None:
        return proven
    if run.config is not None:
        verdict, label = enhsp.solve(files.domain.resolve(), files.problem.resolve(),
                                     run.config, run.left())
    else:
        verdict, label = engine.solve(problem, planner, run.params, run.left()), run.label()
    times["plan"] = verdict.seconds
    message = run.said(verdict.message)
    if verdict.status != "solved":
        return explained(PlanResult(verdict.status, (), planner, label, times, message,
                                    validator=validator), read)
    raw = verdict.plan or ()
    started = time.perf_counter()
    why = _verdict(validator, _check_files(files, raw, validator),
                   engine.validation_message(problem, raw) if validator != "kitcomp" else None)
    times["validate"] = time.perf_counter() - started
    if why is not None:
        return PlanResult("error", (), planner, label, times,
                          f"the planner's plan does not validate: {why}", validator=validator)
    steps = tuple(raw)
    return PlanResult("solved", steps, planner, label, times, f"{len(steps)} steps, validated",
                      validator=validator)


def _check_files(files: PddlFiles, raw: Sequence[PlanStep], validator: Validator) -> str | None:
    """kitcomp's verdict on the plan, None when it is valid or kitcomp's validator is not used
    (when unified-planning's validator was asked for and refused the problem, kitcomp's reads
    the files now)."""
    if validator == "unified-planning":
        return None
    return own_validator.check(model_of(files), raw)


def _check_validator(validator: str | None) -> Validator:
    """The validator named (the default for None); PlanningError for an unknown one."""
    chosen = DEFAULT_VALIDATOR if validator is None else validator
    for known in VALIDATORS:
        if chosen == known:
            return known
    raise PlanningError(f"unknown validator {chosen!r}: {', '.join(VALIDATORS)}")


def validate(model: Compiled, steps: Sequence[PlanStep],
             validator: Validator | None = None) -> str | None:
    """Check a plan (ontology names) against the model's problem: None when it is valid, else
    the validator's reason (kitcomp's names the step and the failed condition). PlanningError
    when a step names an unknown action or object (unified-planning's validator)."""
    return _check(model, Names(model), steps, {}, _check_validator(validator))
