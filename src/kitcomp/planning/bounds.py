"""How far a function term can move with the objects and actions there are: counting bounds.

A step *uses up* a fact when it needs it, deletes it and adds nothing of its predicate: after
the step the fact is false, so the steps that use up a fact happen at most as often as it holds
initially plus as often as some step makes it hold again. Steps are counted in groups, one
action with some parameters given: `fires` bounds how often a group can happen (through the
fact it uses up that gives the smallest bound), `holds` how often a fact can become true (its
init, plus how often each action that adds it can happen). A part leaves its tray once: a
take-part step uses up (part-location-partstray ?part ?tray), which no action adds, so take-part
happens at most once per part in a tray, and so does every put-part of that part.

A term then rises by at most the sum, over the steps that raise it, of their amount times how
often they can happen; a cycle (a fact that only steps needing it can make hold again) counts
as no bound. Only the relaxed facts (kitcomp.planning.relaxed) are counted, and only conditions
a real step must meet are used, so each bound holds for every plan: a goal beyond it cannot be
reached.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from kitcomp.model import FunctionTerm, Literal, NumericEffect
from kitcomp.planning.joins import INF, Cache, Part, Row, Shape, solve
from kitcomp.planning.relaxed import Relaxed

Fixed = tuple[tuple[str, str], ...]
Fact = tuple[str, Row]


@dataclass(frozen=True)
class Mover:
    """Steps of one action (parameters `fixed`) that change a term by `amount` each time
    (an assignment sets it to `amount`)."""

    shape: Shape
    fixed: Fixed
    update: str
    amount: float


@dataclass(frozen=True)
class Reach:
    """How far a term can move: its start, the most and least it can reach, and the steps that
    raise or lower it."""

    term: FunctionTerm
    start: float
    high: float
    low: float
    raising: tuple[Mover, ...]
    lowering: tuple[Mover, ...]


def consumed(shape: Shape) -> tuple[int, ...]:
    """The literals of the action's precondition that each of its steps uses up."""
    effects = shape.action.effect
    added = {e.atom.predicate for e in effects if isinstance(e, Literal) and e.positive}
    deleted = {(e.atom.predicate, e.atom.args) for e in effects
               if isinstance(e, Literal) and not e.positive}
    return tuple(i for i, lit in enumerate(shape.literals)
                 if lit in deleted and lit[0] not in added)


class Counter:
    """Counting bounds over the relaxed facts of a model (memoised: build one per model)."""

    def __init__(self, relaxed: Relaxed) -> None:
        self.relaxed = relaxed
        self.facts = relaxed.facts
        self.cache: Cache = {}
        self.init = {(a.predicate, a.args) for a in relaxed.model.problem.init}
        self.values = dict(relaxed.model.problem.values)
        self.adders: dict[str, list[tuple[Shape, Row]]] = {}
        self.movers: dict[str, list[tuple[Shape, NumericEffect]]] = {}
        self.uses = {s.name: consumed(s) for s in relaxed.shapes}
        for s in relaxed.shapes:
            for e in s.action.effect:
                if isinstance(e, Literal) and e.positive:
                    self.adders.setdefault(e.atom.predicate, []).append((s, e.atom.args))
                elif isinstance(e, NumericEffect):
                    self.movers.setdefault(e.term.function, []).append((s, e))
        self._fires: dict[tuple[str, Fixed], tuple[float, int | None]] = {}
        self._holds: dict[Fact, float] = {}
        self._sums: dict[tuple[object, ...], float] = {}
        self._busy: set[object] = set()

    def fires(self, shape: Shape, fixed: Fixed) -> float:
        """At most how often steps of `shape` with parameters `fixed` can happen."""
        return self.fired(shape, fixed)[0]

    def fired(self, shape: Shape, fixed: Fixed) -> tuple[float, int | None]:
        """`fires`, and the used-up literal that gives the bound (None: no step can happen, or
        nothing bounds them)."""
        key = (shape.name, fixed)
        if key in self._fires:
            return self._fires[key]
        if key in self._busy:
            return INF, None
        self._busy.add(key)
        best: tuple[float, int | None] = (INF, None)
        for li in self.uses[shape.name]:
            total = self.through(shape, dict(fixed), li)
            if total < best[0]:
                best = (total, li)
            if total == 0:
                break
        self._busy.discard(key)
        self._fires[key] = best
        return best

    def used(self, shape: Shape, fixed: Mapping[str, str], li: int) -> list[Row]:
        """The facts of literal `li` that steps of `shape` (parameters `fixed`) can use up."""
        found = self._part(shape, fixed, li)
        return [] if found is None else self._facts(shape, fixed, li, found[1])

    def _part(self, shape: Shape, fixed: Mapping[str, str], li: int
              ) -> tuple[tuple[object, ...], Part | None] | None:
        """The component binding literal `li`'s free parameters, and what names the facts it
        gives (None: no step can happen)."""
        args = shape.literals[li][1]
        free = sorted({a for a in args if a not in fixed})
        found = solve(shape, self.facts, fixed, free, self.cache)
        if found is None:
            return None
        part = found.part_of(free[0]) if free else None
        key = (li, part.key if part is not None else None,
               tuple(fixed.get(a, "?") for a in args))
        return key, part

    @staticmethod
    def _facts(shape: Shape, fixed: Mapping[str, str], li: int, part: Part | None
               ) -> list[Row]:
        args = shape.literals[li][1]
        if part is None:
            return [tuple(fixed[a] for a in args)]
        at = {v: k for k, v in enumerate(part.variables)}
        return sorted({tuple(fixed[a] if a in fixed else row[at[a]] for a in args)
                       for row in part.rows})

    def through(self, shape: Shape, fixed: Mapping[str, str], li: int) -> float:
        """How often the steps can happen, counted through the facts of literal `li`: as
        often as those facts can become true, in all."""
        found = self._part(shape, fixed, li)
        if found is None:
            return 0
        key, part = found
        if key in self._sums:
            return self._sums[key]
        predicate = shape.literals[li][0]
        total: float = 0
        for fact in self._facts(shape, fixed, li, part):
            total += self.holds(predicate, fact)
            if total == INF:
                break
        self._sums[key] = total
        return total

    def holds(self, predicate: str, row: Row) -> float:
        """At most how often the fact can become true (holding in the init counts once)."""
        fact = (predicate, row)
        if fact in self._holds:
            return self._holds[fact]
        if fact in self._busy:
            return INF
        self._busy.add(fact)
        total: float = 1 if fact in self.init else 0
        for shape, fixed in self.adding(predicate, row):
            total += self.fires(shape, fixed)
            if total == INF:
                break
        self._busy.discard(fact)
        self._holds[fact] = total
        return total

    def adding(self, predicate: str, row: Row) -> Iterator[tuple[Shape, Fixed]]:
        """The groups of steps that would add the fact: an action, its parameters given."""
        for shape, args in self.adders.get(predicate, ()):
            fixed = unify(shape, args, row)
            if fixed is not None:
                yield shape, fixed

    def reach(self, term: FunctionTerm) -> Reach | None:
        """How far `term` can move (None: the init leaves it undefined)."""
        start = self.values.get(term)
        if start is None:
            return None
        high = low = start
        up: float = 0
        down: float = 0
        raising: list[Mover] = []
        lowering: list[Mover] = []
        for shape, effect in self.movers.get(term.function, ()):
            fixed = unify(shape, effect.term.args, term.args)
            if fixed is None:
                continue
            mover = Mover(shape, fixed, effect.update, effect.value)
            if effect.update == "assign":
                high, low = max(high, effect.value), min(low, effect.value)
                (raising if effect.value > start else lowering).append(mover)
                continue
            step = effect.value if effect.update == "increase" else -effect.value
            if step == 0:
                continue
            times = self.fires(shape, fixed)
            if step > 0:
                up += step * times if times else 0
                raising.append(mover)
            else:
                down += -step * times if times else 0
                lowering.append(mover)
        low_r, high_r = self.facts.range(term.function, term.args)
        return Reach(term, start, min(high + up, high_r), max(low - down, low_r),
                     tuple(raising), tuple(lowering))


def unify(shape: Shape, args: Row, row: Row) -> Fixed | None:
    """The parameters of `shape` that make the atom over `args` the fact `row` (None: none
    do, or an object is not of its parameter's type)."""
    fixed: dict[str, str] = {}
    for var, obj in zip(args, row, strict=True):
        if fixed.setdefault(var, obj) != obj or obj not in shape.pools[var]:
            return None
    return tuple(sorted(fixed.items()))
