"""What can ever hold, from the initial state, when actions delete nothing (the delete
relaxation), with each numeric term's values kept as a range (interval relaxation).

An atom outside the relaxed facts holds in no state any plan reaches; a comparison the ranges
do not allow holds in none either: each says why a goal can never hold. The analysis is sound
because it only ever allows more: negative preconditions are taken to hold, an increase by a
positive amount may repeat without end (the range opens upwards), an assignment widens the range
to its value, and a term the init leaves undefined may take any value.

Only the facts some precondition or the goal asks about are made (part-location-kit of every
part in every kit is never built), and an action is evaluated again only when a fact or range it
looks at has changed.
"""

from __future__ import annotations

from dataclasses import dataclass

from kitcomp.model import Compiled, Literal, NumericEffect
from kitcomp.model.reason import Value
from kitcomp.planning.joins import (
    INF,
    Facts,
    Range,
    Row,
    Shape,
    objects_by_type,
    rows_over,
    shape_of,
    solve,
)


@dataclass
class Relaxed:
    """The relaxed facts and ranges of a model, and its actions as queries."""

    model: Compiled
    facts: Facts
    shapes: tuple[Shape, ...]


def relax(model: Compiled) -> Relaxed:
    """The relaxed facts and ranges reachable from the init of `model`."""
    domain, problem = model.domain, model.problem
    types = objects_by_type(domain, problem)
    shapes = tuple(shape_of(a, domain, types) for a in domain.actions)
    asked = {p for s in shapes for p, _ in s.literals}
    asked |= {g.atom.predicate for g in problem.goal if isinstance(g, Literal)}
    facts = Facts(problem.init, problem.values)
    readers: dict[str, set[int]] = {}
    for k, s in enumerate(shapes):
        for p, _ in s.literals:
            readers.setdefault(p, set()).add(k)
        for c in s.comparisons:
            for t in c.terms():
                readers.setdefault("=" + t.function, set()).add(k)
    dirty = set(range(len(shapes)))
    while dirty:
        changed: set[str] = set()
        for k in sorted(dirty):
            changed |= _fire(shapes[k], facts, asked)
        dirty = {k for name in changed for k in readers.get(name, ())}
    return Relaxed(model, facts, shapes)


def _fire(shape: Shape, facts: Facts, asked: set[str]) -> set[str]:
    """Apply every relaxed binding of the action once; the predicates and ("=" + name) the
    functions that changed."""
    adds = [(e.atom.predicate, e.atom.args) for e in shape.action.effect
            if isinstance(e, Literal) and e.positive and e.atom.predicate in asked]
    updates = [e for e in shape.action.effect if isinstance(e, NumericEffect)]
    out = tuple(sorted({a for _, args in adds for a in args}
                       | {a for u in updates for a in u.term.args}))
    if not adds and not updates:
        return set()
    found = solve(shape, facts, {}, out)
    if found is None:
        return set()
    changed: set[str] = set()
    at = {v: i for i, v in enumerate(out)}
    for row in rows_over(found, facts, {}, out):
        for predicate, args in adds:
            if facts.add(predicate, tuple(row[at[a]] for a in args)):
                changed.add(predicate)
        for u in updates:
            if _widen(facts, u, tuple(row[at[a]] for a in u.term.args)):
                changed.add("=" + u.term.function)
    return changed


def _widen(facts: Facts, update: NumericEffect, args: Row) -> bool:
    """Widen the term's range by what repeating `update` can reach; whether it changed."""
    key = (update.term.function, args)
    old = facts.ranges.get(key)
    if old is None:  # undefined in the init: any value already
        return False
    new = widened(old, update.update, update.value)
    if new == old:
        return False
    facts.ranges[key] = new
    return True


def widened(old: Range, update: str, value: Value) -> Range:
    """A range after an update applied any number of times."""
    lo, hi = old
    if update == "assign":
        return (min(lo, value), max(hi, value))
    step = value if update == "increase" else -value
    if step > 0:
        return (lo, INF)
    if step < 0:
        return (-INF, hi)
    return old

