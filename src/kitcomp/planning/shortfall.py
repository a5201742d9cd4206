"""Goal comparisons that ask more than the counting bounds allow (kitcomp.planning.bounds).

`bound_reason` looks at each goal comparison between a moving term and a fixed value (a
number, or a term no action changes): when the term cannot reach the value it is a `Bound`.
Then at goal comparisons that each look reachable alone but are raised by steps using up the
same facts (every kit takes its parts of one tray from that tray): if together they ask more
than those facts allow, that is a `Bound` over all of them.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from kitcomp.model import Atom, Comparison, FunctionTerm, Literal, NumericEffect
from kitcomp.model.kitting import natural_key
from kitcomp.model.reason import Bound, Use
from kitcomp.planning.bounds import Counter, Mover, Reach
from kitcomp.planning.joins import Row, Shape, solve

FLIP = {"<": ">", "<=": ">=", "=": "=", ">=": "<=", ">": "<"}
#: The longest chain of used-up facts a reason names.
DEPTH = 8


@dataclass(frozen=True)
class Ask:
    """A goal comparison as a term that must reach a fixed value: `rising` or falling."""

    goal: Comparison
    reach: Reach
    target: float
    target_term: FunctionTerm | None
    rising: bool
    strict: bool

    def short(self) -> bool:
        """Whether the term cannot get there."""
        r = self.reach
        if self.rising:
            return r.high <= self.target if self.strict else r.high < self.target
        return r.low >= self.target if self.strict else r.low > self.target


def bound_reason(counter: Counter, goals: Iterable[Literal | Comparison]) -> Bound | None:
    """The first goal comparison out of reach, alone or with others that share what limits
    them; None when every one looks reachable."""
    asks = [a for g in goals if isinstance(g, Comparison) for a in [_ask(counter, g)] if a]
    for ask in asks:
        if ask.short():
            return _single(counter, ask)
    return _shared(counter, asks)


def _fixed_value(counter: Counter, side: FunctionTerm | float) -> float | None:
    if not isinstance(side, FunctionTerm):
        return side
    reach = counter.reach(side)
    if reach is None or reach.raising or reach.lowering:
        return None
    return reach.start


def _ask(counter: Counter, goal: Comparison) -> Ask | None:
    for term, other, comparator in ((goal.left, goal.right, goal.comparator),
                                    (goal.right, goal.left, FLIP[goal.comparator])):
        if not isinstance(term, FunctionTerm):
            continue
        reach = counter.reach(term)
        value = _fixed_value(counter, other)
        if reach is None or value is None or not (reach.raising or reach.lowering):
            continue
        if comparator == "=":
            if reach.start == value:
                return None
            rising = reach.start < value
        else:
            rising = comparator in (">", ">=")
        other_term = other if isinstance(other, FunctionTerm) else None
        return Ask(goal, reach, value, other_term, rising, comparator in ("<", ">"))
    return None


def _single(counter: Counter, ask: Ask) -> Bound:
    r = ask.reach
    movers = r.raising if ask.rising else r.lowering
    mover = max(movers, key=lambda m: counter.fires(m.shape, m.fixed) > 0)
    limit, supply, objects = _limit(counter, mover)
    return Bound((ask.goal,), (r.term,), (ask.target,), (r.start,), (ask.target_term,),
                 ask.target, r.high if ask.rising else r.low, ask.rising, mover.shape.name,
                 _step(mover), limit, supply, objects)


def _step(mover: Mover) -> float:
    return mover.amount if mover.update == "increase" else -mover.amount


def _shared(counter: Counter, asks: Sequence[Ask]) -> Bound | None:
    groups: dict[tuple[object, ...], list[tuple[Ask, Mover, int]]] = {}
    for ask in asks:
        only = _only_mover(ask)
        if only is None:
            continue
        for li in counter.uses[only.shape.name]:
            key = _supply_key(counter, only, li)
            if key is not None:
                groups.setdefault(key, []).append((ask, only, li))
    for members in groups.values():
        if len(members) < 2:
            continue
        ask0, mover, li = members[0]
        supply = counter.through(mover.shape, dict(mover.fixed), li)
        reachable = abs(_step(mover)) * supply
        needed = sum(abs(a.target - a.reach.start) for a, _, _ in members)
        if needed > reachable:
            limit, count, objects = _limit(counter, mover, li)
            asks_in = [a for a, _, _ in members]
            terms = tuple(a.reach.term for a in asks_in)
            return Bound(tuple(a.goal for a in asks_in), terms,
                         tuple(a.target for a in asks_in),
                         tuple(a.reach.start for a in asks_in),
                         tuple(a.target_term for a in asks_in), needed, reachable,
                         ask0.rising, mover.shape.name, _step(mover), limit, count, objects,
                         _over(counter, terms))
    return None


def _only_mover(ask: Ask) -> Mover | None:
    """The one action moving the term the way asked, when it is one and each of its steps
    moves one term of the function only (so a step counts for one goal)."""
    r = ask.reach
    movers, against = (r.raising, r.lowering) if ask.rising else (r.lowering, r.raising)
    if len(movers) != 1 or ask.strict or any(m.update == "assign" for m in (*movers, *against)):
        return None
    mover = movers[0]
    if mover.update == "assign":
        return None
    same = [e for e in mover.shape.action.effect
            if isinstance(e, NumericEffect) and e.term.function == r.term.function]
    return mover if len(same) == 1 else None


def _supply_key(counter: Counter, mover: Mover, li: int) -> tuple[object, ...] | None:
    """What names the facts the steps use up through literal `li` (the same for steps of
    different goals that draw on the same facts); None when no step can happen."""
    shape, fixed = mover.shape, dict(mover.fixed)
    args = shape.literals[li][1]
    free = sorted({a for a in args if a not in fixed})
    found = solve(shape, counter.facts, fixed, free, counter.cache)
    if found is None:
        return None
    part = found.part_of(free[0]) if free else None
    return (shape.name, li, mover.update, mover.amount,
            part.key if part is not None else None, tuple(fixed.get(a, "?") for a in args))


def _limit(counter: Counter, mover: Mover, li: int | None = None
           ) -> tuple[tuple[Use, ...], int, tuple[str, ...]]:
    """What limits the mover's steps: the facts used up at each link, how many of the last
    the init states, and the objects they differ by."""
    shape, fixed = mover.shape, dict(mover.fixed)
    if li is None:
        li = counter.fired(shape, mover.fixed)[1]
    uses: list[Use] = []
    groups: list[tuple[Shape, dict[str, str], int]] = [(shape, fixed, li)] if li is not None else []
    facts: list[Row] = []
    predicate = ""
    while groups and len(uses) < DEPTH:
        shape, _, li = groups[0]
        predicate, args = shape.literals[li]
        facts = sorted({f for s, fx, i in groups for f in counter.used(s, fx, i)})
        initially = sum((predicate, f) in counter.init for f in facts)
        uses.append(Use(shape.name, _pattern(predicate, args, facts), initially))
        groups = _next(counter, predicate, facts)
    root = [f for f in facts if (predicate, f) in counter.init]
    return tuple(uses), len(root), _objects(root)


def _next(counter: Counter, predicate: str, facts: list[Row]
          ) -> list[tuple[Shape, dict[str, str], int]]:
    """The commonest action whose steps make the facts hold again, with what they use up."""
    by_action: dict[str, list[tuple[Shape, dict[str, str], int]]] = {}
    for fact in facts:
        for shape, fixed in counter.adding(predicate, fact):
            times, li = counter.fired(shape, fixed)
            if times > 0 and li is not None:
                by_action.setdefault(shape.name, []).append((shape, dict(fixed), li))
    if not by_action:
        return []
    return max(sorted(by_action.items()), key=lambda kv: len(kv[1]))[1]


def _pattern(predicate: str, args: Row, facts: list[Row]) -> Atom:
    """The facts as one atom: an object where they all agree, else the parameter's name."""
    shown = [facts[0][j] if facts and all(f[j] == facts[0][j] for f in facts) else f"?{a}"
             for j, a in enumerate(args)]
    return Atom(predicate, tuple(shown))


def _objects(facts: list[Row]) -> tuple[str, ...]:
    """The objects the facts differ by (joined by '/' where they differ in several places)."""
    if not facts:
        return ()
    varying = [j for j in range(len(facts[0])) if any(f[j] != facts[0][j] for f in facts)]
    if not varying:
        return ()
    names = {"/".join(f[j] for j in varying) for f in facts}
    return tuple(sorted(names, key=natural_key))


def _over(counter: Counter, terms: tuple[FunctionTerm, ...]) -> str:
    """The type of the objects the terms differ by ('' when they differ in several places)."""
    varying = [j for j, a in enumerate(terms[0].args) if any(t.args[j] != a for t in terms)]
    if len(varying) != 1:
        return ""
    declared = counter.relaxed.model.domain.find_function(terms[0].function)
    return declared.params[varying[0]] if declared is not None else ""
