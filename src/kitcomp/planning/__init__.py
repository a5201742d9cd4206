"""The planning layer: plan for a compiled model (or PDDL files) and return a validated plan.

    >>> from kitcomp import load
    >>> from kitcomp.planning import plan
    >>> result = plan(load("examples/a2b2c1"))
    >>> print(result.status)
    solved
    >>> print(result.text())          # 1 (attach-eff robot_1 tray_gripper tray_gripper_holder) ...

Planners are engines found by name (kitcomp.planning.registry): kitcomp's own `enhsp` (ENHSP
run directly on the PDDL text kitcomp writes; the default), `enhsp-opt`, `lpg`, and every
installed unified-planning engine as `up:NAME`. By default the *lifted* formulation is planned
(interchangeable parts counted), its plan bound to concrete parts and validated against the
faithful (per-part) problem (kitcomp.planning.formulations); every plan is validated before it is
"solved" (kitcomp.planning.checking), and an invalid plan is an "error".
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from kitcomp.model import Compiled, PlanResult, PlanStep, Status
from kitcomp.planning import checking, refusals, registry
from kitcomp.planning.checking import DEFAULT_VALIDATOR, VALIDATORS, Validator
from kitcomp.planning.engine import Formulation, needs
from kitcomp.planning.enhsp import ENHSP_DEFAULT, ENHSP_LIFTED_DEFAULT, ENHSP_PRESETS
from kitcomp.planning.files import read_first, texts_for_up
from kitcomp.planning.flow import Request, check_supported, plan_files, seconds_allowed
from kitcomp.planning.formulations import PER_KIT_FROM, Strategy, check_choices, plan_model
from kitcomp.planning.java import check_java
from kitcomp.planning.reasons import explained, proven_unsolvable
from kitcomp.planning.registry import planners, starting
from kitcomp.planning.unified import oneshot_planners
from kitcomp.planning.validate import ReadBack
from kitcomp.progress import Progress, silent

__all__ = ["DEFAULT_VALIDATOR", "ENHSP_DEFAULT", "ENHSP_LIFTED_DEFAULT", "ENHSP_PRESETS",
           "PER_KIT_FROM", "VALIDATORS", "PlanResult", "PlanStep", "Status", "Validator",
           "check_java", "oneshot_planners", "plan", "plan_pddl", "planners", "starting",
           "validate"]


def _request(planner: str, configuration: str | None, timeout: float | None,
             validator: Validator) -> Request:
    """A request: the engine found, able to run here, the time limit checked."""
    limit = seconds_allowed(timeout)
    engine = registry.engine(planner)
    engine.check()
    return Request(engine, configuration, limit, validator, time.perf_counter())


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

    `planner` names an engine (`planners()`): "enhsp" (the bundled ENHSP, run directly),
    "enhsp-opt", "lpg", or "up:NAME" for a unified-planning engine. For ENHSP, `configuration` is
    a preset (`ENHSP_PRESETS`) or ENHSP flags such as "-h hadd -s gbfs" (default:
    `ENHSP_LIFTED_DEFAULT` for the lifted problem, `ENHSP_DEFAULT` for the faithful one); for
    unified-planning engines, key=value parameters. `timeout` is in seconds for the whole request
    (None or inf: no limit). Step names are the ontology's.

    `formulation="lifted"` (the default) plans the counted problem, then (when it gives no plan
    that binds) the faithful one with the time left and its own default configuration.
    `strategy`: "per-kit" plans independent kits one after the other, "whole" the whole problem,
    "auto" per kit from `PER_KIT_FROM` kits on. Every plan is validated before it is "solved",
    by kitcomp's own validator (the default), unified-planning's, or both (`validator`).

    PlanningError when the request cannot be planned as asked (an unknown planner, configuration,
    formulation or strategy; a time limit that is no positive number; a problem the planner does
    not support); PlannerUnavailable when the planner cannot run here (no Java 17+). Every
    planner outcome is a PlanResult.
    """
    check_choices(formulation, strategy)
    chosen = refusals.validator_for_model(model, checking.validator_named(validator))
    request = _request(planner, configuration, timeout, chosen)
    request.engine.configure(configuration, formulation)  # a bad one is refused first
    check_supported(request.engine, needs(model))
    times: dict[str, float] = {}
    if (proven := proven_unsolvable(model, request.engine.name, chosen, times)) is not None:
        return proven  # the planner need not run
    read = ReadBack(model) if chosen in ("kitcomp", "both") else None
    result = plan_model(replace(request, read=read, progress=progress), model, formulation,
                        strategy, progress)
    return explained(replace(result, times={**result.times, **times}), model)


def plan_pddl(
    domain_path: str | os.PathLike[str],
    problem_path: str | os.PathLike[str],
    planner: str = "enhsp",
    configuration: str | None = None,
    timeout: float | None = None,
    *,
    validator: Validator | None = None,
) -> PlanResult:
    """Plan for PDDL files and validate the plan against them (`validator` as for `plan`;
    kitcomp's reads the files with kitcomp.pddl.read, unified-planning's with its own reader).

    The files are read by kitcomp's reader before any planner runs: what they use without
    declaring is refused (LoadError naming the file and line). Step names are spelled as the
    files spell them.
    """
    chosen = checking.validator_named(validator)
    request = _request(planner, configuration, timeout, chosen)
    config = request.engine.configure(configuration, "faithful")
    started = time.perf_counter()
    files = read_first(Path(domain_path), Path(problem_path), chosen != "unified-planning")
    up_problem = None
    if chosen != "kitcomp":
        from kitcomp.planning.unified import read_pddl_texts

        up_problem = read_pddl_texts(*texts_for_up(*files.texts, str(files.domain)),
                                     (str(files.domain), str(files.problem)))
        chosen = refusals.validator_for_problem(up_problem, chosen)
    times = {"parse": time.perf_counter() - started}
    if (proven := proven_unsolvable(files.model, planner, chosen, times)) is not None:
        return proven
    result = plan_files(replace(request, validator=chosen), config, files, up_problem)
    return explained(replace(result, times={**result.times, **times}), files.model)


def validate(model: Compiled, steps: Sequence[PlanStep],
             validator: Validator | None = None) -> str | None:
    """Check a plan (ontology names) against the model's problem: None when it is valid, else
    the validator's reason (kitcomp's names the step and the failed condition). PlanningError
    when a step names an unknown action or object (unified-planning's validator)."""
    return checking.check_model(model, steps, checking.validator_named(validator)).why
