"""Why each step of a plan is there: its causal links.

Following a valid plan from the init, every condition a step needs (its precondition) and every
goal condition was last made so by one earlier step, or holds from the init. That step *gives*
the condition *for* the later step (or the goal): a causal link. A step that gives nothing any
later step or the goal needs does no work in this plan, which is worth knowing before a robot
spends time on it.

A literal's giver is the last step that added or deleted its atom; a comparison's, the last step
that changed one of its function terms (one link per such step).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass

from kitcomp.errors import PlanningError
from kitcomp.model import (
    Action,
    Compiled,
    Condition,
    Literal,
    NumericEffect,
    PlanStep,
)
from kitcomp.model.state import (
    Binding,
    State,
    apply,
    ground_atom,
    ground_condition,
    ground_term,
)

#: The consumer of a goal condition.
GOAL = 0


@dataclass(frozen=True, order=True)
class Link:
    """Step `giver` (1-based) makes `condition` hold for step `taker` (GOAL: the goal)."""

    giver: int
    condition: str
    taker: int


def _givers(c: Condition, atoms: dict[object, int], terms: dict[object, int]) -> set[int]:
    """The steps that last made the ground condition `c` what it is (0: the init)."""
    if isinstance(c, Literal):
        return {atoms.get(c.atom, 0)}
    return {terms.get(t, 0) for t in c.terms()} or {0}


def _follow(state: State, action: Action, binding: Binding, number: int,
            atoms: dict[object, int], terms: dict[object, int]) -> None:
    """Apply the step to `state`, marking step `number` as the giver of each atom and term it
    changes (only its own effects are looked at: a plan of 30,000 steps stays linear)."""
    touched = [ground_atom(e.atom, binding) for e in action.effect if isinstance(e, Literal)]
    was = {a: a in state.atoms for a in touched}
    counted = [ground_term(e.term, binding) for e in action.effect
               if isinstance(e, NumericEffect)]
    old = {t: state.values.get(t) for t in counted}
    apply(state, action, binding)
    atoms.update((a, number) for a in touched if (a in state.atoms) != was[a])
    terms.update((t, number) for t in counted if state.values.get(t) != old[t])


def links(model: Compiled, steps: Sequence[PlanStep]) -> tuple[Link, ...]:
    """The causal links of `steps` (a plan valid for `model`), sorted; links from the init are
    left out. PlanningError when a step names an unknown action or has the wrong arity."""
    atoms: dict[object, int] = {}
    terms: dict[object, int] = {}
    state = State.initial(model.problem)
    found: set[Link] = set()
    for number, step in enumerate(steps, start=1):
        try:
            action = model.domain.action(step.action)
        except KeyError:
            raise PlanningError(f"step {number}: no action {step.action!r} in the domain") from None
        if len(step.args) != len(action.parameters):
            raise PlanningError(f"step {number}: {step.action} takes {len(action.parameters)} "
                                f"arguments, not {len(step.args)}")
        binding = dict(zip((p.name for p in action.parameters), step.args, strict=True))
        for c in (ground_condition(c, binding) for c in action.precondition):
            found |= {Link(g, c.text(), number) for g in _givers(c, atoms, terms) if g}
        _follow(state, action, binding, number, atoms, terms)
    for c in model.problem.goal:
        found |= {Link(g, c.text(), GOAL) for g in _givers(c, atoms, terms) if g}
    return tuple(sorted(found))


def idle_steps(found: Sequence[Link], count: int) -> tuple[int, ...]:
    """The steps (1-based, of `count`) that give nothing a later step or the goal needs."""
    giving = {link.giver for link in found}
    return tuple(n for n in range(1, count + 1) if n not in giving)


def gives(found: Sequence[Link]) -> dict[int, list[tuple[str, list[int]]]]:
    """Per giving step: each condition it gives and the steps it is for (GOAL last), sorted."""
    per: dict[int, dict[str, list[int]]] = defaultdict(lambda: defaultdict(list))
    for link in found:
        per[link.giver][link.condition].append(link.taker)
    return {g: [(c, sorted(t, key=lambda n: (n == GOAL, n))) for c, t in sorted(cs.items())]
            for g, cs in sorted(per.items())}
