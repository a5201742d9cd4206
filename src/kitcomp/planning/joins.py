"""The bindings of an action's parameters that its preconditions allow over a set of facts.

A precondition is a conjunctive query over the facts: its positive literals are joined, one at a
time, on hash indexes by the positions already bound, and a variable is projected away as soon
as no later literal needs it and the caller does not want it. Literals that share no variable
(once the fixed parameters are substituted) are evaluated apart, as separate components, so a
kit's conditions and a part's are not multiplied out: a take-part step for any of 200 kits stays
one row per part. Negative literals are not looked at (so the bindings over-approximate), and
a comparison is kept when the ranges of its sides allow it (`Facts.range`).

This is the grounding of the relaxed analysis (kitcomp.planning.relaxed) and of the chains of
missing supports (kitcomp.planning.supports): nothing is ground that no caller asks for.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

from kitcomp.model import Action, Atom, Comparison, Domain, FunctionTerm, Literal, Problem
from kitcomp.model.reason import Value
from kitcomp.model.state import compare

Row = tuple[str, ...]
#: A ground function term, as (function, arguments).
Term = tuple[str, Row]
INF = float("inf")
#: A range of values, lowest and highest: a value never reached lies outside it.
Range = tuple[Value, Value]
ANY: Range = (-INF, INF)


class Facts:
    """Ground atoms by predicate, with the indexes joins ask for, and a range of values per
    ground function term (a term the init leaves undefined may take any value)."""

    def __init__(self, atoms: Iterable[Atom], values: Iterable[tuple[FunctionTerm, Value]]
                 ) -> None:
        self.rel: dict[str, set[Row]] = {}
        self._indexes: dict[str, dict[tuple[int, ...], dict[Row, list[Row]]]] = {}
        for atom in atoms:
            self.add(atom.predicate, atom.args)
        self.ranges: dict[Term, Range] = {(t.function, t.args): (v, v) for t, v in values}

    def add(self, predicate: str, row: Row) -> bool:
        """Add a fact; whether it is new."""
        rows = self.rel.setdefault(predicate, set())
        if row in rows:
            return False
        rows.add(row)
        for positions, index in self._indexes.get(predicate, {}).items():
            index.setdefault(tuple(row[i] for i in positions), []).append(row)
        return True

    def holds(self, predicate: str, row: Row) -> bool:
        """Whether the fact is among these."""
        return row in self.rel.get(predicate, ())

    def size(self, predicate: str) -> int:
        """How many facts of `predicate` there are."""
        return len(self.rel.get(predicate, ()))

    def index(self, predicate: str, positions: tuple[int, ...]) -> dict[Row, list[Row]]:
        """The facts of `predicate` by their values at `positions` (kept up to date)."""
        by_pred = self._indexes.setdefault(predicate, {})
        found = by_pred.get(positions)
        if found is None:
            found = {}
            for row in self.rel.get(predicate, ()):
                found.setdefault(tuple(row[i] for i in positions), []).append(row)
            by_pred[positions] = found
        return found

    def matching(self, predicate: str, pattern: tuple[str | None, ...]) -> list[Row]:
        """The facts of `predicate` that agree with `pattern` where it names an object."""
        positions = tuple(i for i, x in enumerate(pattern) if x is not None)
        key = tuple(x for x in pattern if x is not None)
        return self.index(predicate, positions).get(key, [])

    def range(self, function: str, args: Row) -> Range:
        """The values the term may take."""
        return self.ranges.get((function, args), ANY)


def possible(comparator: str, left: Range, right: Range) -> bool:
    """Whether some values in the two ranges satisfy `left comparator right`."""
    if comparator == "=":
        return left[0] <= right[1] and right[0] <= left[1]
    if comparator in ("<", "<="):
        return compare(comparator, left[0], right[1])
    return compare(comparator, left[1], right[0])


@dataclass(frozen=True)
class Shape:
    """An action as a query: its positive precondition literals and comparisons over its
    parameters, and the objects each parameter may be bound to."""

    action: Action
    literals: tuple[tuple[str, Row], ...]
    comparisons: tuple[Comparison, ...]
    #: Parameters whose values must be checked against their type when a literal binds them
    #: (the predicate's type is broader than the parameter's).
    checked: frozenset[tuple[int, int]]
    pools: Mapping[str, frozenset[str]] = field(repr=False)

    @property
    def name(self) -> str:
        """The action's name."""
        return self.action.name


def objects_by_type(domain: Domain, problem: Problem) -> dict[str, frozenset[str]]:
    """Every type of the domain -> the problem's objects of it or below it."""
    pools: dict[str, set[str]] = {t.name: set() for t in domain.types}
    for o in problem.objects:
        for t in domain.ancestors(o.type):
            pools.setdefault(t, set()).add(o.name)
    return {t: frozenset(names) for t, names in pools.items()}


def shape_of(action: Action, domain: Domain, types: Mapping[str, frozenset[str]]) -> Shape:
    """The query of `action`'s precondition."""
    literals = tuple((c.atom.predicate, c.atom.args) for c in action.precondition
                     if isinstance(c, Literal) and c.positive)
    checked = set()
    for i, (predicate, args) in enumerate(literals):
        declared = domain.find_predicate(predicate)
        for j, var in enumerate(args):
            wanted = action.parameter_type(var)
            if declared is None or not domain.is_subtype(declared.params[j], wanted):
                checked.add((i, j))
    pools = {p.name: types.get(p.type, frozenset()) for p in action.parameters}
    return Shape(action, literals, tuple(c for c in action.precondition
                                         if isinstance(c, Comparison)), frozenset(checked),
                 pools)


def term_vars(c: Comparison) -> set[str]:
    """The variables of a comparison's terms."""
    return {a for t in c.terms() for a in t.args}


def side_range(facts: Facts, side: FunctionTerm | Value,
               binding: Mapping[str, str] | None = None) -> Range:
    """The range of a comparison side under `binding` (of every variable it has; None: the
    side is ground)."""
    if isinstance(side, FunctionTerm):
        args = side.args if binding is None else tuple(binding[a] for a in side.args)
        return facts.range(side.function, args)
    return (side, side)


def allowed(facts: Facts, c: Comparison, binding: Mapping[str, str] | None = None) -> bool:
    """Whether the ranges allow comparison `c` under `binding` (None: `c` is ground)."""
    return possible(c.comparator, side_range(facts, c.left, binding),
                    side_range(facts, c.right, binding))


@dataclass(frozen=True)
class Part:
    """The bindings of one component: rows over `variables`."""

    variables: Row
    rows: frozenset[Row]


@dataclass(frozen=True)
class Bindings:
    """The bindings of an action's parameters: every combination of the parts' rows that the
    comparisons across parts allow."""

    parts: tuple[Part, ...]
    across: tuple[Comparison, ...]


def solve(shape: Shape, facts: Facts, fixed: Mapping[str, str], keep: Iterable[str]
          ) -> Bindings | None:
    """The bindings of the action's other parameters with `fixed` given, over `facts`: None when
    there is none; else a Part per component of the literals (the literals that share a free
    variable) that binds a variable of `keep`."""
    wanted = set(keep) - set(fixed)
    free_lits = []
    for i, (predicate, args) in enumerate(shape.literals):
        if all(a in fixed for a in args):
            if not facts.holds(predicate, tuple(fixed[a] for a in args)):
                return None
        else:
            free_lits.append(i)
    free_cmps = []
    for i, c in enumerate(shape.comparisons):
        if term_vars(c) <= set(fixed):
            if not allowed(facts, c, fixed):
                return None
        else:
            free_cmps.append(i)
            wanted |= term_vars(c) - set(fixed)
    groups, across = _components(shape, fixed, free_lits, free_cmps, wanted)
    parts = []
    for lits, cmps, variables in groups:
        kept = tuple(sorted(variables & wanted))
        rows = _join(shape, facts, fixed, lits, cmps, variables, kept)
        if not rows:
            return None
        if kept:
            parts.append(Part(kept, frozenset(rows)))
    return Bindings(tuple(parts), tuple(shape.comparisons[i] for i in across))


def rows_over(found: Bindings, facts: Facts, fixed: Mapping[str, str], out: Row
              ) -> Iterator[Row]:
    """Every binding of `out` (fixed or kept variables) that `found` allows."""
    combos: list[dict[str, str]] = [dict(fixed)]
    for part in found.parts:
        combos = [{**c, **dict(zip(part.variables, row, strict=True))}
                  for c in combos for row in part.rows]
    seen = set()
    for c in combos:
        if not all(allowed(facts, comparison, c) for comparison in found.across):
            continue
        row = tuple(c[v] for v in out)
        if row not in seen:
            seen.add(row)
            yield row


def _mentioned(shape: Shape, lits: tuple[int, ...], cmps: tuple[int, ...]) -> set[str]:
    found = {a for i in lits for a in shape.literals[i][1]}
    return found | {a for i in cmps for a in term_vars(shape.comparisons[i])}


Group = tuple[tuple[int, ...], tuple[int, ...], set[str]]


def _components(shape: Shape, fixed: Mapping[str, str], lits: list[int], cmps: list[int],
                wanted: set[str]) -> tuple[list[Group], list[int]]:
    """The literals grouped by shared free variables, each group with the comparisons whose
    free variables all lie in it and its variables (a wanted variable no literal binds is a
    group of its own); and the comparisons across groups."""
    parent: dict[str, str] = {}

    def find(v: str) -> str:
        while parent.setdefault(v, v) != v:
            v = parent[v]
        return v

    for i in lits:
        roots = [find(v) for v in shape.literals[i][1] if v not in fixed]
        for r in roots[1:]:
            parent[find(r)] = find(roots[0])
    for v in wanted:
        find(v)
    groups: dict[str, tuple[list[int], list[int], set[str]]] = {}
    for v in parent:
        groups.setdefault(find(v), ([], [], set()))[2].add(v)
    for i in lits:
        root = find(next(a for a in shape.literals[i][1] if a not in fixed))
        groups[root][0].append(i)
    across = []
    for i in cmps:
        tops = {find(a) for a in term_vars(shape.comparisons[i]) if a not in fixed}
        if len(tops) == 1:
            groups[tops.pop()][1].append(i)
        else:
            across.append(i)
    return ([(tuple(ls), tuple(cs), vs) for ls, cs, vs in
             sorted(groups.values(), key=lambda g: (g[0], g[1], sorted(g[2])))], across)


def _join(shape: Shape, facts: Facts, fixed: Mapping[str, str], lits: tuple[int, ...],
          cmps: tuple[int, ...], variables: set[str], kept: Row) -> set[Row]:
    """The rows over `kept` of one component: its literals joined, smallest first and then
    by shared variables, its comparisons applied as soon as their variables are bound."""
    bound: list[str] = []
    rows: set[Row] = {()}
    todo = list(lits)
    pending = list(cmps)
    while todo:
        i = min(todo, key=lambda j: (-sum(a in bound for a in shape.literals[j][1]),
                                     facts.size(shape.literals[j][0]), j))
        todo.remove(i)
        bound, rows = _extend(shape, facts, fixed, i, bound, rows)
        rows, pending = _filter(shape, facts, fixed, bound, rows, pending)
        needed = set(kept) | _mentioned(shape, tuple(todo), tuple(pending))
        bound, rows = _project(bound, rows, needed)
        if not rows:
            return set()
    joined = _mentioned(shape, lits, ())
    for v in sorted(variables - joined - set(fixed)):  # bound by no literal: by its type
        rows = {(*r, o) for r in rows for o in shape.pools[v]}
        bound.append(v)
        rows, pending = _filter(shape, facts, fixed, bound, rows, pending)
    if tuple(bound) == kept:
        return rows
    at = [bound.index(v) for v in kept]
    return {tuple(r[k] for k in at) for r in rows}


def _extend(shape: Shape, facts: Facts, fixed: Mapping[str, str], i: int, bound: list[str],
            rows: set[Row]) -> tuple[list[str], set[Row]]:
    predicate, args = shape.literals[i]
    where = {v: k for k, v in enumerate(bound)}
    key_pos = tuple(j for j, a in enumerate(args) if a in fixed or a in where)
    index = facts.index(predicate, key_pos)
    new: list[str] = []
    new_pos: list[int] = []
    repeats: list[tuple[int, int]] = []
    for j, a in enumerate(args):
        if a in fixed or a in where:
            continue
        if a in new:
            repeats.append((j, new_pos[new.index(a)]))
        else:
            new.append(a)
            new_pos.append(j)
    checks = [(j, shape.pools[args[j]]) for j in new_pos if (i, j) in shape.checked]
    out: set[Row] = set()
    for row in rows:
        key = tuple(fixed[args[j]] if args[j] in fixed else row[where[args[j]]] for j in key_pos)
        for fact in index.get(key, ()):
            if any(fact[a] != fact[b] for a, b in repeats):
                continue
            if any(fact[j] not in pool for j, pool in checks):
                continue
            out.add(row + tuple(fact[j] for j in new_pos))
    return bound + new, out


def _filter(shape: Shape, facts: Facts, fixed: Mapping[str, str], bound: list[str],
            rows: set[Row], pending: list[int]) -> tuple[set[Row], list[int]]:
    ready = [i for i in pending if term_vars(shape.comparisons[i]) <= set(bound) | set(fixed)]
    if not ready:
        return rows, pending
    kept = set()
    for row in rows:
        binding = {**fixed, **dict(zip(bound, row, strict=True))}
        if all(allowed(facts, shape.comparisons[i], binding) for i in ready):
            kept.add(row)
    return kept, [i for i in pending if i not in ready]


def _project(bound: list[str], rows: set[Row], needed: set[str]) -> tuple[list[str], set[Row]]:
    keep = [k for k, v in enumerate(bound) if v in needed]
    if len(keep) == len(bound):
        return bound, rows
    return [bound[k] for k in keep], {tuple(r[k] for k in keep) for r in rows}
