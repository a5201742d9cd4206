"""A per-kit faithful sub-problem keeps only the interchangeable objects its goal can use.

A kit's sub-problem sees every part still in the parts trays, but its goal moves only a few:
of each group of interchangeable objects (kitcomp.planning.counting), the sub-problem keeps the
first n members, where n is how far the goal's comparisons that name an object the group's
facts name must still move (`(= (quantity-kit kit_3 part_a_tray) (capacity-kit kit_3
part_a_tray))` at 0 of 10: 10 parts of part_a_tray), or how far all of them must move when
none names one. Members are interchangeable, so a plan using at most n of them exists when any
plan using at most n exists. The estimate is no bound: when the narrowed sub-problem has no
plan, the caller plans the sub-problem whole.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import replace
from fractions import Fraction

from kitcomp.errors import PlanningError
from kitcomp.model import Atom, Comparison, Compiled, FunctionTerm, Literal, PlanStep
from kitcomp.model.numbers import Number
from kitcomp.planning.counting import below, groups_of, member_class, member_facts


def narrowed(model: Compiled) -> Compiled:
    """`model` with each group of interchangeable objects cut to what its goal can use
    (`model` itself when nothing is cut or nothing is interchangeable)."""
    try:
        cls = member_class(model)
    except PlanningError:
        return model
    problem = model.problem
    values = dict(problem.values)
    gaps: list[tuple[set[str], int]] = []
    literals = 0
    for c in problem.goal:
        if isinstance(c, Literal):
            literals += 1
            continue
        gap = _gap(c, values)
        if gap:
            gaps.append(({a for t in c.terms() for a in t.args}, gap))
    total = sum(g for _, g in gaps) + literals
    facts: dict[str, set[str]] = {}
    for atom in problem.init:
        for a in atom.args:
            facts.setdefault(a, set()).update(atom.args)
    dropped: set[str] = set()
    for members in groups_of(problem, below(model.domain, cls)).values():
        seen = facts.get(members[0], set())
        need = sum(g for objects, g in gaps if objects & seen) or total
        dropped.update(members[max(need, 1):])
    if not dropped:
        return model
    return Compiled(model.domain, replace(
        problem, objects=tuple(o for o in problem.objects if o.name not in dropped),
        init=tuple(a for a in problem.init if not dropped.intersection(a.args))))


def _gap(c: Comparison, values: dict[FunctionTerm, Number]) -> int:
    """How far the comparison's sides are apart now (0 when a side is undefined)."""
    left = values.get(c.left) if isinstance(c.left, FunctionTerm) else c.left
    right = values.get(c.right) if isinstance(c.right, FunctionTerm) else c.right
    if left is None or right is None:
        return 0
    return math.ceil(abs(Fraction(left) - Fraction(right)))


class Substitutes:
    """Interchangeable objects put in for those a sub-plan used: the next kit of a design can
    take the previous kit's sub-plan with the parts still in the trays in place of the parts
    the previous kit took (each group of interchangeable objects, kitcomp.planning.counting,
    in its natural order). The caller simulates the result before it uses it; a substitution
    is a guess that the simulation confirms or refuses, never an assumption."""

    def __init__(self, model: Compiled) -> None:
        self.model = model
        self.group_of: dict[str, str] | None = None  # found at the first call: most plans
        self.members: dict[str, tuple[str, ...]] = {}  # reuse by shape and never call
        self.initial: dict[str, frozenset[tuple[str, tuple[str, ...]]]] = {}

    def _groups(self) -> dict[str, str]:
        if self.group_of is None:
            try:
                cls = member_class(self.model)
            except PlanningError:
                self.group_of = {}
                return self.group_of
            problem = self.model.problem
            self.members = groups_of(problem, below(self.model.domain, cls))
            self.group_of = {m: token for token, ms in self.members.items() for m in ms}
            self.initial = member_facts(problem.init, self.group_of)
        return self.group_of

    def __call__(self, steps: Sequence[PlanStep], atoms: Iterable[Atom]
                 ) -> tuple[PlanStep, ...] | None:
        """`steps` with the members they name replaced by members of the same groups whose
        facts in `atoms` are still their initial ones (None: not enough of them, or nothing to
        replace)."""
        group_of = self._groups()
        if not group_of:
            return None
        used: dict[str, list[str]] = {}
        for s in steps:
            for a in s.args:
                token = group_of.get(a)
                if token is not None and a not in used.setdefault(token, []):
                    used[token].append(a)
        now = member_facts(atoms, group_of)
        swap: dict[str, str] = {}
        for token, taken in used.items():
            fresh = [m for m in self.members[token] if now.get(m) == self.initial.get(m)]
            if len(fresh) < len(taken):
                return None
            swap.update(zip(taken, fresh, strict=False))
        if all(k == v for k, v in swap.items()):
            return None
        return tuple(PlanStep(s.action, tuple(swap.get(a, a) for a in s.args)) for s in steps)

