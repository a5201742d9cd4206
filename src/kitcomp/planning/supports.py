"""The chain of missing supports of a goal condition the relaxation rules out.

A goal atom outside the relaxed facts (kitcomp.planning.relaxed) has no action that can add it:
each action that would add it needs a condition that cannot hold either. `unreachable` follows
such conditions down to one that no action makes hold and the init does not state, and names
each link: NIST's a2b2c1 problem asks parts in the kit, put-part would add them but needs
(part-location-robot ?part ?robot), and take-part would make that hold but needs
(partstray-has-part ?partstray ?part), which nothing adds. A goal comparison the ranges rule out
is followed the same way from the actions that would move its terms.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from kitcomp.model import Atom, Comparison, FunctionTerm, Literal, NumericEffect
from kitcomp.model.reason import Need, Span, Unreachable
from kitcomp.planning.joins import Facts, Shape, allowed, side_range, solve
from kitcomp.planning.relaxed import Relaxed

#: The longest chain of missing supports looked for.
DEPTH = 8
Chain = tuple[tuple[Need, ...], str]


def unreachable(relaxed: Relaxed, goal: Literal | Comparison) -> Unreachable:
    """Why the relaxation rules `goal` out (a positive literal or a comparison it rules out)."""
    if isinstance(goal, Literal):
        chain, end = _chain(relaxed, goal.atom, [])
        return Unreachable(goal, chain, end)
    facts = relaxed.facts
    spans = tuple(Span(t, *facts.range(t.function, t.args)) for t in goal.terms())
    moves = _wanted_moves(facts, goal)
    for term, rising in moves:
        movers = [(s, f) for s, f in _movers(relaxed, term, rising)
                  if solve(s, facts, f, ()) is None]
        if movers:
            chain, end = _through(relaxed, movers, [])
            return Unreachable(goal, chain, end, spans, term, rising)
    if not moves:
        return Unreachable(goal, (), "values", spans)
    return Unreachable(goal, (), "unmoved", spans, *moves[0])


def _wanted_moves(facts: Facts, goal: Comparison) -> list[tuple[FunctionTerm, bool]]:
    """Which way each term of the comparison would have to move for it to hold."""
    left, right = side_range(facts, goal.left), side_range(facts, goal.right)
    if goal.comparator in ("<", "<="):
        left_up = False
    elif goal.comparator in (">", ">="):
        left_up = True
    else:
        left_up = left[1] < right[0]
    found = []
    if isinstance(goal.left, FunctionTerm):
        found.append((goal.left, left_up))
    if isinstance(goal.right, FunctionTerm):
        found.append((goal.right, not left_up))
    return found


def _movers(relaxed: Relaxed, term: FunctionTerm, rising: bool
            ) -> Iterator[tuple[Shape, dict[str, str]]]:
    """The steps that would move `term` the way asked, by action."""
    low, high = relaxed.facts.range(term.function, term.args)
    for shape in relaxed.shapes:
        for e in shape.action.effect:
            if not isinstance(e, NumericEffect) or e.term.function != term.function:
                continue
            fixed = _given(shape, e.term.args, term.args)
            if fixed is None:
                continue
            if e.update == "assign":
                way = e.value > high if rising else e.value < low
            else:
                step = e.value if e.update == "increase" else -e.value
                way = step > 0 if rising else step < 0
            if way:
                yield shape, fixed
                break


def _adders(relaxed: Relaxed, atom: Atom) -> Iterator[tuple[Shape, dict[str, str]]]:
    """The actions that would add a fact like `atom` (`?name`: any object), with the
    parameters it gives."""
    for shape in relaxed.shapes:
        for e in shape.action.effect:
            if isinstance(e, Literal) and e.positive and e.atom.predicate == atom.predicate:
                fixed = _given(shape, e.atom.args, atom.args)
                if fixed is not None:
                    yield shape, fixed
                    break


def _given(shape: Shape, variables: tuple[str, ...], args: tuple[str, ...]
           ) -> dict[str, str] | None:
    """The parameters that `args` give the action's `variables` (None: they cannot)."""
    fixed: dict[str, str] = {}
    for var, obj in zip(variables, args, strict=True):
        if obj.startswith("?"):
            continue
        if fixed.setdefault(var, obj) != obj or obj not in shape.pools[var]:
            return None
    return fixed


def _blocked(relaxed: Relaxed, shape: Shape, fixed: Mapping[str, str]
             ) -> Atom | Comparison | None:
    """A precondition of the steps that holds for none of them: a literal (`?name` for a
    parameter not given), a comparison no values allow, or None (each can hold, never all)."""
    facts = relaxed.facts
    for predicate, args in shape.literals:
        if not facts.matching(predicate, tuple(fixed.get(a) for a in args)):
            return Atom(predicate, tuple(fixed.get(a, f"?{a}") for a in args))
    for c in shape.comparisons:
        if all(a in fixed for t in c.terms() for a in t.args) and not allowed(facts, c, fixed):
            sides = [FunctionTerm(s.function, tuple(fixed[a] for a in s.args))
                     if isinstance(s, FunctionTerm) else s for s in (c.left, c.right)]
            return Comparison(c.comparator, sides[0], sides[1])
    return None


def _chain(relaxed: Relaxed, atom: Atom, seen: list[Atom]) -> Chain:
    """The missing supports of `atom` (which no relaxed fact matches), and how they end."""
    if atom in seen:
        return (), "cycle"
    if len(seen) >= DEPTH:
        return (), "deep"
    adders = list(_adders(relaxed, atom))
    if not adders:
        return (), "absent"
    return _through(relaxed, adders, [*seen, atom])


def _through(relaxed: Relaxed, actions: list[tuple[Shape, dict[str, str]]],
             seen: list[Atom]) -> Chain:
    """The chain through the first of `actions` (none of which can happen) that ends in a
    condition nothing makes hold, else through the first."""
    names = [s.name for s, _ in actions]
    first: Chain | None = None
    for shape, fixed in actions:
        others = tuple(sorted(set(names) - {shape.name}))
        blocked = _blocked(relaxed, shape, fixed)
        if isinstance(blocked, Atom):
            rest, end = _chain(relaxed, blocked, seen)
            found: Chain = ((Need(shape.name, Literal(blocked), others), *rest), end)
        else:
            found = ((Need(shape.name, blocked, others),), "values" if blocked else "together")
        if found[1] == "absent":
            return found
        first = first or found
    assert first is not None, "no action to follow"
    return first
