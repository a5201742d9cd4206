"""The monitor's checkpoint as JSON text, made in time proportional to what a step changed.

A checkpoint holds the plan followed, every plan of the run and the whole symbolic state. Made
afresh after each step, those documents of thousands of steps and atoms cost a 3,000-step run
more time than its checks did. `CheckpointText` writes the text `json.dumps` makes of the same
document (a test checks that) from what it kept of the one before: a plan's text while it is
the same list, each atom's text, the atoms in order (changed by what the step added and
deleted) and the values' text while they are the same.
"""

from __future__ import annotations

import bisect
import json
from collections.abc import Sequence
from typing import Any

from kitcomp.model.numbers import Number
from kitcomp.model.plan import PlanStep
from kitcomp.model.soap import Atom, FunctionTerm
from kitcomp.model.state import State

Key = tuple[str, ...]


def _dumps(value: Any) -> str:
    return json.dumps(value, allow_nan=False)


class CheckpointText:
    """The JSON text of successive checkpoints of one run (see the module docstring)."""

    def __init__(self) -> None:
        self._plan: tuple[Sequence[PlanStep], str] | None = None
        self._plans: list[tuple[list[dict[str, Any]], str]] = []
        self._atoms: frozenset[Atom] = frozenset()
        self._order: list[Key] = []  # the atoms' keys, sorted as State.to_json sorts them
        self._texts: dict[Key, str] = {}
        self._values: tuple[dict[FunctionTerm, Number], str] | None = None

    def text(self, plan: Sequence[PlanStep], index: int, scene: int, state: State,
             status: str, message: str, plans: list[list[dict[str, Any]]]) -> str:
        """`json.dumps` of {"plan", "index", "scene", "state", "status", "message", "plans"}."""
        return (f'{{"plan": {self._plan_text(plan)}, "index": {_dumps(index)}, '
                f'"scene": {_dumps(scene)}, "state": {self._state_text(state)}, '
                f'"status": {_dumps(status)}, "message": {_dumps(message)}, '
                f'"plans": {self._plans_text(plans)}}}')

    def _plan_text(self, plan: Sequence[PlanStep]) -> str:
        if self._plan is None or self._plan[0] is not plan:
            self._plan = (plan, _dumps([s.to_json() for s in plan]))
        return self._plan[1]

    def _plans_text(self, plans: list[list[dict[str, Any]]]) -> str:
        kept = self._plans
        for n, plan in enumerate(plans):
            if n == len(kept) or kept[n][0] is not plan:
                del kept[n:]
                kept.append((plan, _dumps(plan)))
        del kept[len(plans):]
        return f"[{', '.join(text for _, text in kept)}]"

    def _state_text(self, state: State) -> str:
        atoms = state.atoms
        for atom in self._atoms - atoms:
            key = (atom.predicate, *atom.args)
            del self._order[bisect.bisect_left(self._order, key)]
        for atom in atoms - self._atoms:
            key = (atom.predicate, *atom.args)
            if key not in self._texts:
                self._texts[key] = _dumps(list(key))
            bisect.insort(self._order, key)
        self._atoms = atoms
        values = state.values
        if self._values is None or self._values[0] != values:
            self._values = (values, _dumps(state.values_json()))
        atoms_text = ", ".join(map(self._texts.__getitem__, self._order))
        return (f'{{"atoms": [{atoms_text}], '
                f'"values": {self._values[1]}}}')
