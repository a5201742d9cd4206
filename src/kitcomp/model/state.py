"""A symbolic planning state (true atoms and numeric values) and how ground actions change it.

The lifted planner's binder and the execution monitor both follow a plan on this state.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from kitcomp.model.numbers import Number, exact, number_text
from kitcomp.model.problem import Problem
from kitcomp.model.soap import (
    Action,
    Atom,
    Comparison,
    Condition,
    FunctionTerm,
    Literal,
    Numeric,
    NumericEffect,
)

Binding = dict[str, str]


@dataclass
class State:
    """True atoms and the values of numeric terms."""

    atoms: set[Atom]
    values: dict[FunctionTerm, Number]

    @classmethod
    def initial(cls, problem: Problem) -> State:
        """The init of `problem`."""
        return cls(set(problem.init), dict(problem.values))

    def copy(self) -> State:
        """An independent copy."""
        return State(set(self.atoms), dict(self.values))

    def to_json(self) -> dict[str, Any]:
        """Sorted lists: atoms as [predicate, args...], values as [function, args..., value]; a
        value is a JSON number when whole, else its exact decimal as a string ("0.3")."""
        return {"atoms": sorted([a.predicate, *a.args] for a in self.atoms),
                "values": [[t.function, *t.args, v if isinstance(v, int) else number_text(v)]
                           for t, v in sorted(self.values.items())]}

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> State:
        """The state `to_json` wrote."""
        return cls({Atom(a[0], tuple(a[1:])) for a in doc["atoms"]},
                   {FunctionTerm(v[0], tuple(v[1:-1])): exact(v[-1]) for v in doc["values"]})


def ground_atom(atom: Atom, binding: Binding) -> Atom:
    """`atom` with its variables replaced by the objects they are bound to."""
    return Atom(atom.predicate, tuple(binding[a] for a in atom.args))


def ground_term(term: FunctionTerm, binding: Binding) -> FunctionTerm:
    """`term` with its variables replaced by the objects they are bound to."""
    return FunctionTerm(term.function, tuple(binding[a] for a in term.args))


def ground_condition(c: Condition, binding: Binding) -> Condition:
    """`c` with its variables replaced by the objects they are bound to."""
    if isinstance(c, Literal):
        return Literal(ground_atom(c.atom, binding), c.positive)
    sides = [ground_term(s, binding) if isinstance(s, FunctionTerm) else s
             for s in (c.left, c.right)]
    return Comparison(c.comparator, sides[0], sides[1])


def compare(comparator: str, left: Number, right: Number) -> bool:
    """`left comparator right` for the PDDL comparators."""
    return {"<": left < right, "<=": left <= right, "=": left == right, ">=": left >= right,
            ">": left > right}[comparator]


def side_value(state: State, side: Numeric, binding: Binding | None = None) -> Number | None:
    """The value of a comparison side: a constant, or a term's value (None when undefined)."""
    if not isinstance(side, FunctionTerm):
        return side
    return state.values.get(ground_term(side, binding) if binding is not None else side)


def comparison_holds(state: State, c: Comparison, binding: Binding | None = None) -> bool:
    """Whether comparison `c` (ground, or ground under `binding`) holds; unknown terms fail."""
    left = side_value(state, c.left, binding)
    right = side_value(state, c.right, binding)
    return left is not None and right is not None and compare(c.comparator, left, right)


def applicable(state: State, action: Action, binding: Binding) -> bool:
    """Whether the action's precondition holds under `binding`."""
    for c in action.precondition:
        if isinstance(c, Literal):
            if (ground_atom(c.atom, binding) in state.atoms) != c.positive:
                return False
        elif not comparison_holds(state, c, binding):
            return False
    return True


def apply(state: State, action: Action, binding: Binding, *,
          keep: Callable[[Atom], bool] | None = None, numeric: bool = True) -> None:
    """Change `state` by the action's effects: deletions, then additions, then numeric updates.

    `keep` selects the literal effects to apply (default all); `numeric=False` skips updates.
    """
    literals = [(ground_atom(e.atom, binding), e.positive)
                for e in action.effect if isinstance(e, Literal)]
    chosen = [(a, positive) for a, positive in literals if keep is None or keep(a)]
    state.atoms.difference_update(a for a, positive in chosen if not positive)
    state.atoms.update(a for a, positive in chosen if positive)
    if numeric:
        _update(state, (e for e in action.effect if isinstance(e, NumericEffect)), binding)


def _update(state: State, updates: Iterable[NumericEffect], binding: Binding) -> None:
    for u in updates:
        term = ground_term(u.term, binding)
        old = state.values.get(term, 0)
        state.values[term] = {"increase": old + u.value, "decrease": old - u.value,
                              "assign": u.value}[u.update]
