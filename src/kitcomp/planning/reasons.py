"""Why a problem has no plan: `explain_unsolvable(model)` finds a reason when one can be found.

Three tests, in order, each sound (a reason is never found for a problem that has a plan):

1. Relaxed reachability (kitcomp.planning.relaxed): a goal atom outside the relaxed facts, or a
   goal comparison the relaxed ranges do not allow; the reason names the chain of missing
   supports (kitcomp.planning.supports).
2. Counting bounds (kitcomp.planning.bounds): a goal comparison whose term cannot move as far as
   the goal asks (a kit design asking 6 parts from a tray that holds 4).
3. Shared bounds (kitcomp.planning.shortfall): goal comparisons whose terms are moved by steps
   that use up the same facts (every kit's parts of one tray come from that tray), which
   together ask more than those facts allow.

A reason is a proof: the planner need not run. Planning looks first with `quick_reason` (the
counts and the goal conditions nothing can change, without the relaxation: a few passes over
the init, cheap on a problem that has a plan), and with the whole `explain_unsolvable` when
that finds something (for the best explanation) or when the planner says "unsolvable" or runs
out of time (`explained`). The reason is a value (kitcomp.model.reason) with its one line,
`text()`, and its JSON, `to_json()`.
"""

from __future__ import annotations

import time
from dataclasses import replace

from kitcomp.model import Comparison, Compiled, Literal, PlanResult
from kitcomp.model.reason import Reason, Span, Unreachable
from kitcomp.planning.bounds import Counter
from kitcomp.planning.joins import Facts, allowed
from kitcomp.planning.relaxed import relax
from kitcomp.planning.shortfall import bound_reason
from kitcomp.planning.supports import unreachable


def explain_unsolvable(model: Compiled) -> Reason | None:
    """Why `model` has no plan, or None when no reason is found (it may still have none)."""
    relaxed = relax(model)
    for goal in model.problem.goal:
        if not may_hold(relaxed.facts, goal):
            return unreachable(relaxed, goal)
    return bound_reason(Counter(model, relaxed.facts), model.problem.goal)


def quick_reason(model: Compiled) -> Reason | None:
    """A reason found without the relaxation: a goal atom no action adds and the init does not
    state, a goal comparison of values no action changes that does not hold, or a count."""
    counter = Counter(model)
    facts = Facts((), model.problem.values)
    for goal in model.problem.goal:
        if isinstance(goal, Literal):
            if goal.positive and goal.atom.predicate not in counter.adders and (
                    goal.atom.args not in counter.init.get(goal.atom.predicate, ())):
                return Unreachable(goal, (), "absent")
        elif not any(t.function in counter.movers for t in goal.terms()) and not allowed(
                facts, goal):
            return Unreachable(goal, (), "values",
                               tuple(Span(t, *facts.range(t.function, t.args))
                                     for t in goal.terms()))
    return bound_reason(counter, model.problem.goal)


def may_hold(facts: Facts, goal: Literal | Comparison) -> bool:
    """Whether the relaxed facts and ranges allow the goal condition."""
    if isinstance(goal, Literal):
        return not goal.positive or facts.holds(goal.atom.predicate, goal.atom.args)
    return allowed(facts, goal)


def proven_unsolvable(model: Compiled | None, planner: str, validator: str,
                      times: dict[str, float]) -> PlanResult | None:
    """"unsolvable" with its reason when `quick_reason` finds one (the planner need not run;
    the reason said is the whole analysis', when it finds one too); None when none is found
    (or there is no model: files kitcomp does not read). The seconds spent go to
    `times["explain"]`."""
    if model is None:
        return None
    started = time.perf_counter()
    reason = quick_reason(model)
    if reason is not None:
        reason = explain_unsolvable(model) or reason
    times["explain"] = time.perf_counter() - started
    if reason is None:
        return None
    return PlanResult("unsolvable", (), planner, "", times, f"no plan exists: {reason.text()}",
                      validator=validator, reason=reason)


def explained(result: PlanResult, model: Compiled | None) -> PlanResult:
    """`result`, with the reason when the planner said "unsolvable" or ran out of time and
    `explain_unsolvable` finds one (a time-out then becomes "unsolvable": the reason proves
    it); the seconds spent are added to `times["explain"]`."""
    if model is None or result.reason is not None or result.status not in ("unsolvable",
                                                                            "timeout"):
        return result
    started = time.perf_counter()
    reason = explain_unsolvable(model)
    times = dict(result.times)
    times["explain"] = times.get("explain", 0.0) + time.perf_counter() - started
    if reason is None:
        return replace(result, times=times)
    return replace(result, status="unsolvable", times=times, reason=reason,
                   message=f"{result.message}; no plan exists: {reason.text()}")
