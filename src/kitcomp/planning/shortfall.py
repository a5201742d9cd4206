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
from kitcomp.model.reason import Bound, Reason, Unreachable, Use, Value, magnitude
from kitcomp.planning.bounds import Counter, Key, Mover, Reach, Table
from kitcomp.planning.joins import Row, Shape

FLIP = {"<": ">", "<=": ">=", "=": "=", ">=": "<=", ">": "<"}
#: The longest chain of used-up facts a reason names.
DEPTH = 8


@dataclass(frozen=True)
class Ask:
    """A goal comparison as a term that must reach a fixed value: `rising` or falling."""

    goal: Comparison
    reach: Reach
    target: Value
    target_term: FunctionTerm | None
    rising: bool
    strict: bool

    def short(self) -> bool:
        """Whether the term cannot get there."""
        r = self.reach.span
        if self.rising:
            return r.high <= self.target if self.strict else r.high < self.target
        return r.low >= self.target if self.strict else r.low > self.target


def bound_reason(counter: Counter, goals: Iterable[Literal | Comparison]) -> Reason | None:
    """The first goal comparison out of reach, alone or with others that share what limits
    them; None when every one looks reachable."""
    asks = [a for g in goals if isinstance(g, Comparison) for a in [_ask(counter, g)] if a]
    for ask in asks:
        if ask.short():
            return _single(counter, ask)
    return _shared(counter, asks)


def _fixed_value(counter: Counter, side: FunctionTerm | Value) -> Value | None:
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


def _single(counter: Counter, ask: Ask) -> Reason:
    r = ask.reach
    movers = r.raising if ask.rising else r.lowering
    if not movers:
        return Unreachable(ask.goal, (), "unmoved", (r.span,), r.span.term, ask.rising)
    mover = max(movers, key=lambda m: counter.times(m) > 0)
    limit, supply, objects = _limit(counter, mover)
    return Bound((ask.goal,), (r.span.term,), (ask.target,), (r.start,), (ask.target_term,),
                 ask.target, r.span.high if ask.rising else r.span.low, ask.rising,
                 mover.shape.name, _step(mover), limit, supply, objects)


def _step(mover: Mover) -> Value:
    return mover.amount if mover.update == "increase" else -mover.amount


def _shared(counter: Counter, asks: Sequence[Ask]) -> Bound | None:
    """Asks whose steps all count the same facts (one row of the mover's table, the same for
    each of them) and that together need more than those facts allow."""
    groups: dict[tuple[object, ...], dict[FunctionTerm, Ask]] = {}
    movers: dict[tuple[object, ...], tuple[Mover, Key]] = {}
    for ask in asks:
        only = _only_mover(ask)
        table = counter.fires(only.shape, only.slots) if only is not None else None
        if only is None or table is None or not _need(ask):
            continue
        rows = table.matching(dict(only.fixed))
        if len(rows) != 1:
            continue
        key: tuple[object, ...] = (only.shape.name, only.slots, rows[0], only.update,
                                   only.amount, ask.rising)
        movers.setdefault(key, (only, rows[0]))
        group = groups.setdefault(key, {})
        term = ask.reach.span.term
        if term not in group or _need(ask) > _need(group[term]):
            group[term] = ask
    for key, members in groups.items():
        if len(members) < 2:
            continue
        mover, row = movers[key]
        table = counter.fires(mover.shape, mover.slots)
        assert table is not None
        reachable = magnitude(_step(mover)) * table.rows[row]
        needed = sum(_need(a) for a in members.values())
        if needed > reachable:
            asks_in = sorted(members.values(), key=lambda a: asks.index(a))
            limit, count, objects = _limit(counter, mover)
            terms = tuple(a.reach.span.term for a in asks_in)
            return Bound(tuple(a.goal for a in asks_in), terms,
                         tuple(a.target for a in asks_in),
                         tuple(a.reach.start for a in asks_in),
                         tuple(a.target_term for a in asks_in), needed, reachable,
                         asks_in[0].rising, mover.shape.name, _step(mover), limit, count,
                         objects, _over(counter, terms))
    return None


def _need(ask: Ask) -> Value:
    """How far the term must move the way asked (0: it starts where the goal asks)."""
    gap = ask.target - ask.reach.start
    return max(gap if ask.rising else -gap, 0)


def _only_mover(ask: Ask) -> Mover | None:
    """The one action moving the term the way asked, when it is one and each of its steps
    moves one term of the function only (so a step counts for one goal)."""
    r = ask.reach
    movers, against = (r.raising, r.lowering) if ask.rising else (r.lowering, r.raising)
    if len(movers) != 1 or ask.strict or any(m.update == "assign" for m in (*movers, *against)):
        return None
    mover = movers[0]
    same = [e for e in mover.shape.action.effect
            if isinstance(e, NumericEffect) and e.term.function == r.span.term.function]
    return mover if len(same) == 1 else None


Level = tuple[Shape, Table, list[Key]]


def _limit(counter: Counter, mover: Mover) -> tuple[tuple[Use, ...], int, tuple[str, ...]]:
    """What limits the mover's steps: the facts used up at each link, how many of the last
    the init states, and the objects they differ by."""
    table = counter.fires(mover.shape, mover.slots)
    if table is None:
        return (), 0, ()
    level: Level | None = (mover.shape, table, table.matching(dict(mover.fixed)))
    uses: list[Use] = []
    facts: list[Key] = []
    predicate = ""
    while level is not None and len(uses) < DEPTH:
        shape, table, rows = level
        predicate, args = shape.literals[table.literal]
        facts = sorted({f for r in rows for f in table.sources.get(r, ())},
                       key=lambda f: tuple(x or "" for x in f))
        initial = counter.init.get(predicate, set())
        uses.append(Use(shape.name, _pattern(shape, predicate, args, facts),
                        sum(f in initial for f in facts)))
        level = _next(counter, predicate, facts)
    initial = counter.init.get(predicate, set())
    root = [f for f in facts if f in initial]
    return tuple(uses), len(root), _objects(root)


def _next(counter: Counter, predicate: str, facts: list[Key]) -> Level | None:
    """The action whose steps make most of the facts hold again, with its rows that count
    them."""
    best: Level | None = None
    for shape, args in counter.adders.get(predicate, ()):
        table = counter.fires(shape, tuple(sorted(set(args))))
        if table is None:
            continue
        rows = sorted({r for f in facts for r in table.matching(
            {a: o for a, o in zip(args, f, strict=True) if o is not None})
            if table.rows[r]}, key=lambda r: tuple(x or "" for x in r))
        if rows and (best is None or len(rows) > len(best[2])):
            best = (shape, table, rows)
    return best


def _pattern(shape: Shape, predicate: str, args: Row, facts: list[Key]) -> Atom:
    """The facts as one atom: an object where they all agree (or where the parameter has one
    object only), else the parameter's name."""
    shown = []
    for j, a in enumerate(args):
        seen = {f[j] for f in facts}
        if None in seen and len(shape.pools[a]) == 1:
            seen = set(shape.pools[a])
        shown.append(seen.pop() if len(seen) == 1 and None not in seen else f"?{a}")
    return Atom(predicate, tuple(str(x) for x in shown))


def _objects(facts: list[Key]) -> tuple[str, ...]:
    """The objects the facts differ by (joined by '/' where they differ in several places)."""
    if not facts:
        return ()
    varying = [j for j in range(len(facts[0])) if any(f[j] != facts[0][j] for f in facts)]
    if not varying:
        return ()
    names = {"/".join(f[j] or "?" for j in varying) for f in facts}
    return tuple(sorted(names, key=natural_key))


def _over(counter: Counter, terms: tuple[FunctionTerm, ...]) -> str:
    """The type of the objects the terms differ by ('' when they differ in several places)."""
    varying = [j for j, a in enumerate(terms[0].args) if any(t.args[j] != a for t in terms)]
    if len(varying) != 1:
        return ""
    declared = counter.model.domain.find_function(terms[0].function)
    return declared.params[varying[0]] if declared is not None else ""
