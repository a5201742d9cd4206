"""How far a function term can move with the objects and actions there are: counting bounds.

A step *uses up* a fact when it needs it, deletes it and adds nothing of its predicate: after
the step the fact is false, so the steps that use up a fact happen at most as often as it holds
initially plus as often as some step makes it hold again. A part leaves its tray once: take-part
uses up (part-location-partstray ?part ?tray), which no action adds, so take-part happens at most
once per part in a tray, and so does every put-part of that part.

The counts are tables, computed once per model from the init alone (no grounding of actions):
`holds(predicate)` says how often each fact can become true (the init, plus the rows of the
actions adding it), `fires(action, slots)` how often steps of an action can happen, by the
objects of some of its parameters (`None` in a row: the same for every object). Each action is
counted through one fact it uses up whose predicate is itself bounded (an order found once: a
predicate no action adds is bounded; an action is, through such a predicate; a predicate is
when every action adding it is); a cycle (robot-empty, which only steps needing it give back)
bounds nothing. A step must also meet its conditions on facts no action adds (origin-part,
endeffector-type-part): only the facts it could use up under them are counted.

A term then rises by at most its start (or the largest value assigned to it) plus, for each
action raising it, the amount times how often the action can happen. Every count is at least
what any plan can do, so a goal beyond it cannot be reached.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from kitcomp.model import Compiled, FunctionTerm, Literal, NumericEffect
from kitcomp.model.reason import Span, Value
from kitcomp.planning.joins import INF, Facts, Row, Shape, objects_by_type, shape_of

#: A row of a table: an object per slot, None for any object.
Key = tuple[str | None, ...]
Fixed = tuple[tuple[str, str], ...]
Layer = dict[Key, Value]


@dataclass
class Table:
    """How often steps of one action can happen, by the objects of `slots` (its parameters):
    each row counts the facts of the literal it uses up (`literal`), listed in `sources`."""

    slots: tuple[str, ...]
    literal: int
    rows: dict[Key, Value] = field(default_factory=dict)
    sources: dict[Key, list[Key]] = field(default_factory=dict)

    def matching(self, given: Mapping[str, str]) -> list[Key]:
        """The rows that count steps whose parameters are `given` (a slot not given only
        matches rows that hold for any object)."""
        choices = [(given[s], None) if s in given else (None,) for s in self.slots]
        return [k for k in itertools.product(*choices) if k in self.rows]

    def at(self, given: Mapping[str, str]) -> Value:
        """How often steps with parameters `given` (every slot) can happen."""
        return sum(self.rows[k] for k in self.matching(given))


@dataclass(frozen=True)
class Mover:
    """Steps of one action (parameters `fixed`) that change a term by `amount` each time
    (an assignment sets it to `amount`); `slots` are the parameters the term names."""

    shape: Shape
    fixed: Fixed
    update: str
    amount: Value
    slots: tuple[str, ...]


@dataclass(frozen=True)
class Reach:
    """How far a term can move: the least and the most it can reach (`span`, which names the
    term), where it starts, and the steps that raise or lower it."""

    span: Span
    start: Value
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
    """The counting tables of a model (memoised: build one per model). `ranges`, when given,
    are relaxed ranges (kitcomp.planning.relaxed) that also bound each term."""

    def __init__(self, model: Compiled, ranges: Facts | None = None) -> None:
        domain, problem = model.domain, model.problem
        self.model, self.ranges = model, ranges
        types = objects_by_type(domain, problem)
        self.shapes = tuple(shape_of(a, domain, types) for a in domain.actions)
        self.init: dict[str, set[Row]] = {}
        for atom in problem.init:
            self.init.setdefault(atom.predicate, set()).add(atom.args)
        self.values = dict(problem.values)
        self.adders: dict[str, list[tuple[Shape, Row]]] = {}
        self.movers: dict[str, list[tuple[Shape, NumericEffect]]] = {}
        for s in self.shapes:
            for e in s.action.effect:
                if isinstance(e, Literal) and e.positive:
                    self.adders.setdefault(e.atom.predicate, []).append((s, e.atom.args))
                elif isinstance(e, NumericEffect):
                    self.movers.setdefault(e.term.function, []).append((s, e))
        self.uses = {s.name: consumed(s) for s in self.shapes}
        self.via = self._order()
        self._fires: dict[tuple[str, tuple[str, ...]], Table | None] = {}
        self._holds: dict[str, list[Layer] | None] = {}
        self._index: dict[tuple[str, tuple[int, ...]], dict[Row, list[Row]]] = {}
        self._plans: dict[tuple[object, ...], list[Any]] = {}

    def _order(self) -> dict[str, int]:
        """For each action that can be counted, the literal it is counted through: one whose
        predicate is bounded, with the fewest actions below it."""
        rank = {p: 0 for s in self.shapes for p, _ in s.literals if p not in self.adders}
        via: dict[str, int] = {}
        changed = True
        while changed:
            changed = False
            for s in self.shapes:
                ranked = [i for i in self.uses[s.name] if s.literals[i][0] in rank]
                if s.name not in via and ranked:
                    via[s.name] = min(ranked, key=lambda i: (rank[s.literals[i][0]], i))
                    changed = True
            for p, adding in self.adders.items():
                if p not in rank and all(s.name in via for s, _ in adding):
                    rank[p] = 1 + max(rank[s.literals[via[s.name]][0]] for s, _ in adding)
                    changed = True
        return via

    def holds(self, predicate: str) -> list[Layer] | None:
        """How often each fact of `predicate` can become true, as layers whose values add up
        (the init's facts once each, then one layer per action adding it); None: unbounded."""
        if predicate in self._holds:
            return self._holds[predicate]
        layers: list[Layer] | None = [{row: 1 for row in self.init.get(predicate, ())}]
        for shape, args in self.adders.get(predicate, ()):
            slots = tuple(sorted(set(args)))
            table = self.fires(shape, slots)
            if table is None or layers is None:
                layers = None
                break
            at = [slots.index(a) for a in args]
            layer: Layer = {}
            for key, value in table.rows.items():
                mapped = tuple(key[k] for k in at)
                layer[mapped] = layer.get(mapped, 0) + value
            layers.append(layer)
        self._holds[predicate] = layers
        return layers

    def fires(self, shape: Shape, slots: tuple[str, ...]) -> Table | None:
        """How often steps of `shape` can happen, by the objects of `slots`; None: unbounded."""
        key = (shape.name, slots)
        if key not in self._fires:
            self._fires[key] = None
            li = self.via.get(shape.name)
            layers = self.holds(shape.literals[li][0]) if li is not None else None
            self._fires[key] = (self._count(shape, slots, li, layers)
                                if li is not None and layers is not None else None)
        return self._fires[key]

    def _count(self, shape: Shape, slots: tuple[str, ...], li: int,
               layers: list[Layer]) -> Table:
        args = shape.literals[li][1]
        filters = [i for i, (p, _) in enumerate(shape.literals)
                   if i != li and p not in self.adders]
        wanted = set(slots) | set(args)
        free = [v for v in dict.fromkeys(args) if v not in slots]
        table = Table(slots, li)
        for layer in layers:
            for fact, value in layer.items():
                if not value:
                    continue
                for b in self._allowed(shape, filters, _bind(shape, args, fact), wanted):
                    many = 1
                    for v in free:
                        many *= 1 if v in b else len(shape.pools[v])
                    row = tuple(b.get(s) for s in slots)
                    table.rows[row] = table.rows.get(row, 0) + value * many
                    table.sources.setdefault(row, []).append(tuple(b.get(a) for a in args))
        return table

    def _allowed(self, shape: Shape, filters: list[int], start: dict[str, str] | None,
                 wanted: set[str]) -> list[dict[str, str]]:
        """The bindings extending `start` that meet the conditions on facts no action adds,
        kept on the `wanted` variables (a condition binding nothing wanted is only checked)."""
        if start is None:
            return []
        found = [start]
        for step in self._steps(shape, tuple(filters), frozenset(start), frozenset(wanted)):
            index, key_at, new, grow = step
            out = []
            for b in found:
                facts = index.get(tuple(b[v] for v in key_at), ())
                if not grow:
                    if any(all(f[j] in shape.pools[v] for j, v in new) for f in facts):
                        out.append(b)
                    continue
                for f in facts:
                    if all(f[j] in shape.pools[v] for j, v in new):
                        grown = dict(b)
                        if all(grown.setdefault(v, f[j]) == f[j] for j, v in new):
                            out.append(grown)
            found = out
            if not found:
                break
        return found

    def _steps(self, shape: Shape, filters: tuple[int, ...], bound: frozenset[str],
               wanted: frozenset[str]) -> list[tuple[dict[Row, list[Row]], tuple[str, ...],
                                                     list[tuple[int, str]], bool]]:
        """The order the conditions are checked in, from the variables `bound`: each as the
        init's index by its bound positions, those variables, the new ones by position, and
        whether they are kept."""
        key = (shape.name, filters, bound, wanted)
        if key not in self._plans:
            steps = []
            todo, known = list(filters), set(bound)
            while todo:
                i = max(todo, key=lambda j: (sum(a in known for a in shape.literals[j][1]), -j))
                todo.remove(i)
                predicate, args = shape.literals[i]
                positions = tuple(j for j, a in enumerate(args) if a in known)
                new = [(j, a) for j, a in enumerate(args) if a not in known]
                later = {a for j in todo for a in shape.literals[j][1]}
                grow = any(a in wanted or a in later for _, a in new)
                steps.append((self._init_index(predicate, positions),
                              tuple(args[j] for j in positions), new, grow))
                if grow:
                    known |= {a for _, a in new}
            self._plans[key] = steps
        return self._plans[key]

    def _init_index(self, predicate: str, positions: tuple[int, ...]) -> dict[Row, list[Row]]:
        key = (predicate, positions)
        if key not in self._index:
            index: dict[Row, list[Row]] = {}
            for row in self.init.get(predicate, ()):
                index.setdefault(tuple(row[j] for j in positions), []).append(row)
            self._index[key] = index
        return self._index[key]

    def reach(self, term: FunctionTerm) -> Reach | None:
        """How far `term` can move (None: the init leaves it undefined)."""
        start = self.values.get(term)
        if start is None:
            return None
        high: Value = start
        low: Value = start
        up: Value = 0
        down: Value = 0
        raising: list[Mover] = []
        lowering: list[Mover] = []
        for shape, effect in self.movers.get(term.function, ()):
            fixed = unify(shape, effect.term.args, term.args)
            if fixed is None:
                continue
            slots = tuple(sorted(set(effect.term.args)))
            mover = Mover(shape, fixed, effect.update, effect.value, slots)
            if effect.update == "assign":
                high, low = max(high, effect.value), min(low, effect.value)
                (raising if effect.value > start else lowering).append(mover)
                continue
            step = effect.value if effect.update == "increase" else -effect.value
            if step == 0:
                continue
            times = self.times(mover)
            if step > 0:
                up += step * times if times else 0
                raising.append(mover)
            else:
                down += -step * times if times else 0
                lowering.append(mover)
        high, low = high + up, low - down
        if self.ranges is not None:
            low_r, high_r = self.ranges.range(term.function, term.args)
            high, low = min(high, high_r), max(low, low_r)
        return Reach(Span(term, low, high), start, tuple(raising), tuple(lowering))

    def times(self, mover: Mover) -> Value:
        """How often the mover's steps can happen."""
        table = self.fires(mover.shape, mover.slots)
        return INF if table is None else table.at(dict(mover.fixed))


def _bind(shape: Shape, args: Iterable[str], fact: Key,
          start: Mapping[str, str] | None = None) -> dict[str, str] | None:
    """`start` with the literal's variables bound to the fact's objects (None: they clash, or
    an object is not of its parameter's type); a None object binds nothing."""
    b = dict(start or {})
    for var, obj in zip(args, fact, strict=True):
        if obj is None:
            continue
        if b.setdefault(var, obj) != obj or obj not in shape.pools[var]:
            return None
    return b


def unify(shape: Shape, args: Row, row: Row) -> Fixed | None:
    """The parameters of `shape` that make the atom over `args` the fact `row` (None: none
    do, or an object is not of its parameter's type)."""
    fixed = _bind(shape, args, row)
    return None if fixed is None else tuple(sorted(fixed.items()))
