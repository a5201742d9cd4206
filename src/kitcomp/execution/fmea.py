"""Naming a failure (FMEA, seed 4.2.3): the failure modes of an action its failed checks reveal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from kitcomp.model.fmea import FailureMode
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanStep
from kitcomp.model.semantics import ground_step
from kitcomp.perception.checks import Check

Revealed = frozenset[tuple[str, tuple[str, ...], bool]]


@dataclass(frozen=True)
class Diagnosis:
    """A failure mode that the failed checks reveal, with its remedy bound to the action."""

    mode: FailureMode
    remedy: tuple[PlanStep, ...]

    def to_json(self) -> dict[str, Any]:
        """The JSON form used by `kitcomp check-predicates --json`."""
        m = self.mode
        return {
            "name": m.name, "function": m.action, "phase": m.phase,
            "description": m.description, "causes": list(m.causes), "effects": list(m.effects),
            "severity": m.severity, "occurrence": m.occurrence, "detection": m.detection,
            "rpn": m.rpn,
            "remedy": [s.to_json() for s in self.remedy],
        }


def diagnose(knowledge: Knowledge, step: PlanStep, phase: str,
             checks: list[Check]) -> list[Diagnosis]:
    """The failure modes of the step's action whose revealing literals all failed.

    When one revealed mode's literals include another's, only the more specific one is kept
    (a tray still held explains "not on the table" better than "dropped" does).
    """
    grounded = ground_step(knowledge.domain, step)
    action, binding = grounded.action, grounded.binding
    failed = {(c.predicate, c.args, c.expected) for c in checks if not c.ok}
    matched: list[tuple[FailureMode, Revealed]] = []
    for mode in knowledge.failure_modes_of(action.name, phase):
        ground = frozenset(
            (lit.atom.predicate, tuple(binding[a] for a in lit.atom.args), lit.positive)
            for lit in mode.revealed_by)
        if ground and ground <= failed:
            matched.append((mode, ground))
    kept = [m for m, g in matched if not any(g < other for _, other in matched)]
    kept.sort(key=lambda m: (-m.rpn, m.name))
    return [Diagnosis(m, m.bound_remedy(binding)) for m in kept]
