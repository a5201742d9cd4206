"""Which task is solved for a model, and how its plan is bound: faithful, lifted, per kit.

* faithful: the per-part problem; its plan is the plan.
* lifted: the counted problem (kitcomp.planning.lifted); its plan is bound to concrete parts.
  When it has no plan, its plan cannot be bound, counting does not apply, or the engine cannot
  plan it, the faithful problem is planned with the time left and its own configuration
  (`fallback`), and the message says why.
* per kit: a goal of independent kits planned one kit after the other, sub-plans reused by
  renaming (kitcomp.planning.decompose), used only when the split is sound (no goal condition
  names a fluent no kit names). The order is per kit on the counted problem, then per kit on
  the faithful one (each kit's sub-problem narrowed, kitcomp.planning.narrowing), then the
  whole problem; each step that fails says why in one clause of the message.

Each plan is validated against the faithful problem (kitcomp.planning.flow.validated).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace
from typing import Literal

from kitcomp.errors import PlanningError
from kitcomp.model import Compiled, PlanResult, PlanStep, Status
from kitcomp.model.state import State
from kitcomp.planning.decompose import Split, plan_per_kit, shared_condition, split_goal
from kitcomp.planning.engine import Config, Engine, Formulation, needs, refusal
from kitcomp.planning.enhsp import ENHSP_PER_KIT_LIFTED
from kitcomp.planning.flow import Request, solve, unsolved, validated
from kitcomp.planning.lifted import Abstraction, BindError, abstraction, bind
from kitcomp.planning.narrowing import narrowed
from kitcomp.progress import Progress, reported

Strategy = Literal["auto", "whole", "per-kit"]
STRATEGIES: tuple[Strategy, ...] = ("auto", "whole", "per-kit")
FORMULATIONS: tuple[Formulation, ...] = ("lifted", "faithful")
#: "auto" plans kit by kit from this many kits on; below it the whole problem is as fast
#: (docs/scale.md has the measurements).
PER_KIT_FROM = 3
BOUND = "bound to concrete parts and validated against the faithful problem"


def check_choices(formulation: str, strategy: str) -> None:
    """PlanningError for an unknown formulation or strategy."""
    if formulation not in FORMULATIONS:
        raise PlanningError(f"unknown formulation {formulation!r}: faithful or lifted")
    if strategy not in STRATEGIES:
        raise PlanningError(f"unknown strategy {strategy!r}: {', '.join(STRATEGIES)}")


def faithful(request: Request, model: Compiled, config: Config) -> PlanResult:
    """The per-part problem: solve, validate."""
    found = reported(request.progress, "planning (faithful)", 1,
                     lambda: solve(request, config, model))
    if found.verdict.status != "solved":
        return unsolved(request, found)
    return validated(request, model, found.steps, found.verdict.label, found.times,
                     "the planner's plan does not validate", "validated")


def _label(ab: Abstraction, ran: str) -> str:
    return f"{ran} (lifted: {ab.parts} parts in {len(ab.groups)} groups)"


def lifted(request: Request, model: Compiled, ab: Abstraction, config: Config) -> PlanResult:
    """The counted problem: solve, bind parts, validate against the faithful problem."""
    found = reported(request.progress, "planning (lifted)", 1,
                     lambda: solve(request, config, ab.lifted))
    verdict, label, times = found.verdict, _label(ab, found.verdict.label), found.times
    if verdict.status == "timeout":
        return request.result("timeout", label, times, f"{verdict.message} (lifted)")
    if verdict.status != "solved":
        return fallback(request, model, config, times, label, verdict.message or verdict.status)
    started = time.perf_counter()
    try:
        steps = reported(request.progress, "binding parts", 1,
                         lambda: bind(ab, found.steps, State.initial(model.problem)))
    except BindError as e:
        times["bind"] = time.perf_counter() - started
        return fallback(request, model, config, times, label, str(e))
    times["bind"] = time.perf_counter() - started
    return validated(request, model, steps, label, times, "the bound plan does not validate "
                     "against the faithful problem", BOUND)


def fallback(request: Request, model: Compiled, config: Config, times: dict[str, float],
             label: str, why: str) -> PlanResult:
    """The faithful problem, with its own configuration and the time left, after the lifted
    one gave no plan (`why`)."""
    left = request.left()
    if left is not None and left <= 0:
        return request.result("timeout", label, times,
                              f"lifted: {why}; no time left for the faithful problem")
    result = faithful(request, model, request.engine.configure(config.faithful, "faithful"))
    merged = {k: times.get(k, 0.0) + result.times.get(k, 0.0) for k in {*times, *result.times}}
    return replace(result, configuration=f"{label}, then {result.configuration} (faithful)",
                   times=merged, message=f"lifted: {why}; faithful: {result.message}")


def strategy_split(model: Compiled, strategy: Strategy) -> tuple[Split | None, str]:
    """The split to plan per kit (None: plan whole), and a note when per-kit was asked for but
    does not apply or the split would not be sound."""
    if strategy == "whole":
        return None, ""
    split = split_goal(model)
    if split is None:
        return None, ("per-kit: the goal does not split into independent parts (a condition "
                      "ties two of them, or there is one)" if strategy == "per-kit" else "")
    shared = shared_condition(model, split)
    if shared:
        return None, f"per-kit: not sound, {shared}"
    if strategy == "auto" and len(split.groups) < PER_KIT_FROM:
        return None, ""
    return split, ""


def per_kit(request: Request, model: Compiled, ab: Abstraction | None, config: Config,
            progress: Progress) -> PlanResult | tuple[str, dict[str, float]]:
    """Plan kit by kit (the counted model when `ab` is given, else the faithful one, each
    kit's sub-problem narrowed to what it can use); the validated result, or why the next step
    of the fallback must be tried and the seconds spent."""
    target = ab.lifted if ab is not None else model
    split = split_goal(target)
    if split is None:
        return "the goal does not split", {}
    planner_seconds: list[float] = []

    def run(sub: Compiled) -> tuple[Status, Sequence[PlanStep], str]:
        found = solve(request, config, sub)
        planner_seconds.append(found.verdict.seconds)
        return found.verdict.status, found.steps, found.verdict.message

    def sub_solve(sub: Compiled) -> tuple[Status, Sequence[PlanStep], str]:
        narrow = sub if ab is not None else narrowed(sub)
        outcome = run(narrow)
        return run(sub) if outcome[0] == "unsolvable" and narrow is not sub else outcome

    started = time.perf_counter()
    outcome = plan_per_kit(target, split, sub_solve, progress)
    times = {"plan": time.perf_counter() - started, "planner": sum(planner_seconds)}
    failed = {"per-kit": times["plan"], "planner": times["planner"]}
    if outcome.status != "solved":
        return outcome.message, failed
    steps, label = outcome.steps, config.label
    if ab is not None:
        label = _label(ab, label)
        started = time.perf_counter()
        try:
            steps = reported(progress, "binding parts", 1, lambda: tuple(bind(
                ab, outcome.steps, State.initial(model.problem))))
        except BindError as e:
            return str(e), failed
        times["bind"] = time.perf_counter() - started
    result = validated(request, model, steps, label, times, "the per-kit plan does not "
                       "validate against the faithful problem", f"planned per "
                       f"{split.key_type} ({outcome.message}) and validated against the "
                       "faithful problem", strategy="per-kit")
    return result if result.status == "solved" else (result.message, failed)


def counted_for(model: Compiled, engine: Engine) -> Abstraction:
    """The counted model as `engine` is given it: the counts no member can be in are left
    without a value unless the engine needs every value stated (PlanningError when counting
    does not apply)."""
    return abstraction(model, "undefined-values" in engine.supports())


def _counted(request: Request, model: Compiled) -> tuple[Abstraction | None, str]:
    """The counted model, or why it cannot be planned."""
    try:
        ab = counted_for(model, request.engine)
    except PlanningError as e:
        return None, str(e)
    refused = refusal(request.engine.name, request.engine.supports(), needs(ab.lifted))
    return (None, refused) if refused else (ab, "")


def plan_model(request: Request, model: Compiled, formulation: Formulation,
               strategy: Strategy, progress: Progress) -> PlanResult:
    """Plan a model as `formulation` and `strategy` say: per kit on the counted model, then per
    kit on the faithful one, then the whole problem (see the module docstring)."""
    started = time.perf_counter()
    ab, config, notes = None, request.engine.configure(request.text, formulation), []
    faithful_config = config
    if formulation == "lifted":
        ab, why = _counted(request, model)
        faithful_config = request.engine.configure(config.faithful, "faithful")
        if ab is None:
            notes.append(f"lifted: {why}")
    split, note = strategy_split(model, strategy)
    notes += [note] if note else []
    spent = {"compile": time.perf_counter() - started}
    if split is not None:
        tries = [("lifted", ab, _per_kit_config(request, config))] if ab is not None else []
        for name, counted, cfg in [*tries, ("faithful", None, faithful_config)]:
            done = per_kit(request, model, counted, cfg, progress)
            if isinstance(done, PlanResult):
                return _noted(replace(done, times={**done.times, **spent}), notes)
            why, per_kit_times = done
            spent = {k: spent.get(k, 0.0) + per_kit_times.get(k, 0.0)
                     for k in {*spent, *per_kit_times}}
            notes.append(f"per-kit {name}: {why}")
            left = request.left()
            if left is not None and left <= 0:
                return request.result("timeout", config.label, spent,
                                      f"no plan within {request.timeout:g} s "
                                      f"({'; '.join(notes)})", strategy="per-kit")
    if ab is not None:
        result = lifted(request, model, ab, config)
    elif formulation == "lifted":
        result = faithful(request, model, faithful_config)
        result = replace(result, configuration=f"lifted, then {result.configuration} "
                                               "(faithful)")
    else:
        result = faithful(request, model, config)
    result = replace(result, times={**result.times, **spent})
    return _noted(result, notes, "whole: " if split is not None or notes else "")


def _per_kit_config(request: Request, config: Config) -> Config:
    """The configuration of the kits' counted sub-problems: ENHSP's per-kit default unless one
    was given."""
    if request.text is None and request.engine.name == "enhsp":
        return request.engine.configure(ENHSP_PER_KIT_LIFTED, "lifted")
    return config


def _noted(result: PlanResult, notes: Sequence[str], whole: str = "") -> PlanResult:
    if not notes:
        return result
    return replace(result, message=f"{'; '.join(notes)}; {whole}{result.message}")
