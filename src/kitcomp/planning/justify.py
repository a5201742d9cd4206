"""Why each step of a plan is there: its causal links.

Following a valid plan from the init, every condition a step needs (its precondition) and every
goal condition was last made to hold by one earlier step, or holds from the init. That step
*gives* the condition *for* the later step (or the goal): a causal link. A step is credited only
for what it makes hold: a condition that held before it (a kit with room for a part before the
part went in, an atom added again) is not its doing. A step that gives nothing any later step
or the goal needs does no work in this plan, which is worth knowing before a robot spends time on
it.

A literal's giver is the last step that changed its atom; a comparison's, the last step after
which it held and before which it did not. Only the conditions some step or the goal needs are
followed, each through the steps that change its terms, so a plan of 30,000 steps stays linear.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from kitcomp.errors import PlanningError
from kitcomp.model import Atom, Comparison, Compiled, Condition, FunctionTerm, Literal, PlanStep
from kitcomp.model.semantics import GroundStep, Inapplicable, Semantics
from kitcomp.model.soap import NumericEffect
from kitcomp.model.state import State

#: The consumer of a goal condition.
GOAL = 0


@dataclass(frozen=True, order=True)
class Link:
    """Step `giver` (1-based) makes `condition` hold for step `taker` (GOAL: the goal)."""

    giver: int
    condition: str
    taker: int


class _Givers:
    """Which step last made each needed condition hold (0: it holds from the init)."""

    def __init__(self, state: State, needed: Iterable[Condition]) -> None:
        self.atoms: dict[Atom, int] = {}
        self.since: dict[Comparison, int | None] = {}  # None: does not hold now
        self.watch: dict[FunctionTerm, list[Comparison]] = defaultdict(list)
        for c in needed:
            if isinstance(c, Comparison) and c not in self.since:
                self.since[c] = 0 if state.satisfies(c) else None
                for term in c.terms():
                    self.watch[term].append(c)

    def of(self, c: Condition) -> int:
        """The step that last made `c` hold, 0 when it held from the init."""
        if isinstance(c, Literal):
            return self.atoms.get(c.atom, 0)
        return self.since.get(c) or 0

    def follow(self, number: int, state: State, g: GroundStep, semantics: Semantics) -> State:
        """The state after step `number`, noting what it made hold (or stop holding)."""
        effect = g.effect
        touched = {e.atom: state.holds(e.atom) for e in effect if isinstance(e, Literal)}
        watched = {c: state.satisfies(c) for e in effect if isinstance(e, NumericEffect)
                   for c in self.watch.get(e.term, ())}
        after = semantics.successor(state, g)
        self.atoms.update((a, number) for a, was in touched.items() if after.holds(a) != was)
        for c, was in watched.items():
            now = after.satisfies(c)
            if now != was:
                self.since[c] = number if now else None
        return after


def links(model: Compiled, steps: Sequence[PlanStep]) -> tuple[Link, ...]:
    """The causal links of `steps` (a plan valid for `model`), sorted; links from the init are
    left out. PlanningError when a step is no step of the domain (an unknown action or object,
    the wrong arity)."""
    semantics = Semantics.of(model)
    grounded: list[GroundStep] = []
    for number, step in enumerate(steps, start=1):
        g = semantics.ground(step)
        if isinstance(g, Inapplicable):
            raise PlanningError(f"step {number}: {g.text()}")
        grounded.append(g)
    state = State.initial(model.problem)
    givers = _Givers(state, [*(c for g in grounded for c in g.precondition),
                             *model.problem.goal])
    found: set[Link] = set()
    for number, g in enumerate(grounded, start=1):
        found |= {Link(giver, c.text(), number) for c in g.precondition
                  if (giver := givers.of(c))}
        state = givers.follow(number, state, g, semantics)
    found |= {Link(giver, c.text(), GOAL) for c in model.problem.goal if (giver := givers.of(c))}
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
