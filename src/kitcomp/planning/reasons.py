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

A reason is a proof: the planner need not run (kitcomp.planning.plan skips it). The reason is
a value (kitcomp.model.reason) with its one line, `text()`, and its JSON, `to_json()`.
"""

from __future__ import annotations

import time

from kitcomp.model import Comparison, Compiled, Literal, PlanResult
from kitcomp.model.reason import Reason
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
    return bound_reason(Counter(relaxed), model.problem.goal)


def may_hold(facts: Facts, goal: Literal | Comparison) -> bool:
    """Whether the relaxed facts and ranges allow the goal condition."""
    if isinstance(goal, Literal):
        return not goal.positive or facts.holds(goal.atom.predicate, goal.atom.args)
    return allowed(facts, goal)


def proven_unsolvable(model: Compiled | None, planner: str, validator: str,
                      times: dict[str, float]) -> PlanResult | None:
    """"unsolvable" with its reason when one is found (the planner need not run); None when
    none is (or there is no model: files kitcomp does not read). The seconds spent go to
    `times["explain"]`."""
    if model is None:
        return None
    started = time.perf_counter()
    reason = explain_unsolvable(model)
    times["explain"] = time.perf_counter() - started
    if reason is None:
        return None
    return PlanResult("unsolvable", (), planner, "", times, f"no plan exists: {reason.text()}",
                      validator=validator, reason=reason)
