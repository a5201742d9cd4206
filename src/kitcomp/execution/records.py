"""What a monitored run records: one record per step, and the report of the whole run.

The JSON forms are the contract of `schemas/monitor.schema.json` (docs/json.md): plan steps as
`{"action", "args"}`, failed checks as `{"predicate", "args", "expected"}`, a status from the one
status enum of plans and runs (`kitcomp.model.plan.STATUSES`) and free text only in `message`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from kitcomp.model.plan import PlanStep, RunStatus

#: Where a phase was checked: on a sensed snapshot (a file) or on the digital twin's prediction.
SNAPSHOT, TWIN = "snapshot", "twin"


@dataclass
class PhaseRecord:
    """The check of one phase (pre or post) of a step: where it was made and what failed."""

    checked_on: str
    scene: str
    failed: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {"checked_on": self.checked_on, "scene": self.scene, "ok": not self.failed,
                "failed": self.failed}

    @classmethod
    def from_json(cls, doc: dict[str, Any] | None) -> PhaseRecord | None:
        return None if doc is None else cls(doc["checked_on"], doc["scene"], doc["failed"])


@dataclass
class StepRecord:
    """What happened at one step of the run.

    `decision` is "done" (checked and carried on), "remedy" (a failure mode's canned remedy comes
    next: `remedy`), "re-planned" (a new plan from the snapshot) or "stopped"; `message` says more.
    """

    number: int
    step: PlanStep
    pre: PhaseRecord | None = None
    post: PhaseRecord | None = None
    failure_modes: list[dict[str, Any]] = field(default_factory=list)
    decision: str = "done"
    message: str = ""
    remedy: list[PlanStep] = field(default_factory=list)

    @property
    def action(self) -> str:
        """The step as PDDL prints it."""
        return self.step.text()

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> StepRecord:
        return cls(doc["number"], PlanStep.from_json(doc),
                   PhaseRecord.from_json(doc["pre"]), PhaseRecord.from_json(doc["post"]),
                   doc["failure_modes"], doc["decision"], doc["message"],
                   [PlanStep.from_json(s) for s in doc["remedy"]])

    def to_json(self) -> dict[str, Any]:
        return {"number": self.number, **self.step.to_json(),
                "pre": self.pre.to_json() if self.pre else None,
                "post": self.post.to_json() if self.post else None,
                "failure_modes": self.failure_modes, "decision": self.decision,
                "message": self.message, "remedy": [s.to_json() for s in self.remedy]}


@dataclass
class Report:
    """The whole run: every step, every plan followed, and how it ended."""

    steps: list[StepRecord] = field(default_factory=list)
    plans: list[list[dict[str, Any]]] = field(default_factory=list)
    status: RunStatus = "waiting"
    message: str = ""
    goal: list[dict[str, Any]] = field(default_factory=list)

    def stop(self, status: RunStatus, message: str) -> None:
        """End the run with `status`, unless an earlier stop already said why."""
        if self.status == "waiting" and not self.message:
            self.status, self.message = status, message

    def to_json(self) -> dict[str, Any]:
        return {"status": self.status, "message": self.message,
                "steps": [s.to_json() for s in self.steps], "plans": self.plans,
                "goal": self.goal}
