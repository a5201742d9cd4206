"""Failure modes (FMEA, seed 4.2.3): what can go wrong with an action, and how bad it is."""

from __future__ import annotations

from dataclasses import dataclass

from kitcomp.model.plan import PlanStep
from kitcomp.model.soap import Literal

PHASES = ("pre", "post")


@dataclass(frozen=True)
class FailureMode:
    """One failure mode of one action (the FMEA function).

    `revealed_by` are literals of the action's precondition (phase "pre") or effect ("post"),
    over its parameter names; the mode is revealed when every one of them is not as the action
    states it. `remedy` is a canned plan over the same parameter names (empty: re-plan).
    """

    name: str
    action: str
    phase: str
    description: str
    causes: tuple[str, ...]
    effects: tuple[str, ...]
    severity: int
    occurrence: int
    detection: int
    revealed_by: tuple[Literal, ...]
    remedy: tuple[PlanStep, ...] = ()

    def __post_init__(self) -> None:
        if self.phase not in PHASES:
            raise ValueError(f"phase {self.phase!r} is not pre or post")
        for label, value in (("severity", self.severity), ("occurrence", self.occurrence),
                             ("detection", self.detection)):
            if not 1 <= value <= 10:
                raise ValueError(f"{label} {value} is not between 1 and 10")

    @property
    def rpn(self) -> int:
        """The risk priority number: severity * occurrence * detection."""
        return self.severity * self.occurrence * self.detection

    def bound_remedy(self, binding: dict[str, str]) -> tuple[PlanStep, ...]:
        """The remedy with the failed action's arguments in place of its parameters."""
        return tuple(PlanStep(step.action, tuple(binding.get(a.lstrip("?"), a)
                                                 for a in step.args))
                     for step in self.remedy)
