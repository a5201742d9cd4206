"""Plans: the steps a planner returns, named as the ontology names them, and the outcome of a run.

A `PlanResult` has one of four statuses: "solved" (a plan, checked by unified-planning's validator
against the compiled problem), "unsolvable" (the planner proved there is no plan), "timeout" (the
time limit was hit before either) and "error" (anything else; `message` says what).
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal, TextIO

from kitcomp.model.reason import Reason
from kitcomp.model.text import PLAIN, Naming, sexp

Status = Literal["solved", "unsolvable", "timeout", "error"]
#: The one status enum of plans and monitored runs (docs/json.md). A plan is "solved",
#: "unsolvable", "timeout" or "error"; a run ends "goal-reached", "goal-not-reached" (the plan
#: was carried out, the goal does not hold), "failed" (a step failed and could not be
#: recovered), "waiting" (no snapshot after a step: `--resume` goes on), or with the status of
#: the re-planning that stopped it ("unsolvable", "timeout", "error").
RunStatus = Literal["solved", "unsolvable", "timeout", "error", "goal-reached",
                    "goal-not-reached", "failed", "waiting"]
STATUSES: tuple[Status, ...] = ("solved", "unsolvable", "timeout", "error")
_NOT_A_STEP = 'not a plan step: expected {"action": name, "args": [names]}'
TIME_KEYS = ("compile", "plan", "validate")


@dataclass(frozen=True, order=True)
class PlanStep:
    """One ground action of a plan: the action's name and its arguments (individual names)."""

    action: str
    args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.action:
            raise ValueError("a plan step needs an action name")
        object.__setattr__(self, "args", tuple(self.args))

    def text(self, names: Naming = PLAIN) -> str:
        """The step as PDDL prints it: `(take-part robot_1 part_a_1 ...)`."""
        return sexp(names.action(self.action), map(names.arg, self.args))

    def to_json(self) -> dict[str, object]:
        """`{"action": ..., "args": [...]}`: the one JSON form of a step (plan.json, the
        monitor's report and its stored runs)."""
        return {"action": self.action, "args": list(self.args)}

    @classmethod
    def from_json(cls, doc: object) -> PlanStep:
        """The step `to_json` wrote (other keys of `doc` are left alone); ValueError when
        `doc` is none."""
        if not isinstance(doc, dict):
            raise ValueError(_NOT_A_STEP)
        action, args = doc.get("action"), doc.get("args")
        if not isinstance(action, str) or not action or not isinstance(args, list) or not all(
                isinstance(a, str) and a for a in args):
            raise ValueError(_NOT_A_STEP)
        return cls(action, tuple(args))


@dataclass(frozen=True)
class PlanResult:
    """The outcome of one planner run.

    `steps` is empty unless `status` is "solved". `times` maps "compile", "plan" and "validate" to
    seconds (read-only). `configuration` is the planner configuration that was run. `validator`
    names the validator that checked the plan ("kitcomp", "unified-planning" or "both"), and
    `strategy` how the problem was planned ("whole", or "per-kit": one kit after the other).
    `reason` says why an "unsolvable" problem has no plan, when a reason was found
    (kitcomp.planning.reasons).
    """

    status: Status
    steps: tuple[PlanStep, ...] = ()
    planner: str = ""
    configuration: str = ""
    times: Mapping[str, float] = field(default_factory=dict, hash=False)
    message: str = ""
    validator: str = ""
    strategy: str = "whole"
    reason: Reason | None = None

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown plan status {self.status!r}")
        if self.reason is not None and self.status != "unsolvable":
            raise ValueError(f"a {self.status} result carries no reason for being unsolvable")
        object.__setattr__(self, "steps", tuple(self.steps))
        if self.status != "solved" and self.steps:
            raise ValueError(f"a {self.status} result carries no plan")
        times = {key: 0.0 for key in TIME_KEYS}
        times.update({str(k): float(v) for k, v in self.times.items()})
        object.__setattr__(self, "times", MappingProxyType(times))

    @property
    def solved(self) -> bool:
        """Whether the result holds a validated plan."""
        return self.status == "solved"

    def __len__(self) -> int:
        return len(self.steps)

    def text(self) -> str:
        """The plan as numbered lines, as in seed Figure 3: `1 (attach-eff robot_1 ...)`.

        Empty when there is no plan.
        """
        out = io.StringIO()
        self.write_text(out)
        return out.getvalue()

    def write_text(self, out: TextIO) -> None:
        """Write `text()` to a stream, a line at a time."""
        for i, step in enumerate(self.steps, start=1):
            out.write(f"{i} {step.text()}\n")

    def to_json(self) -> dict[str, object]:
        """A JSON-ready dict: status, plan (steps as {action, args}), planner, configuration,
        strategy, validator, times (seconds, with their "total"), message and reason (why it is
        unsolvable, as data, or null): the contract of schemas/plan.schema.json (docs/json.md)."""
        times = {key: round(value, 6) for key, value in self.times.items()}
        times["total"] = round(sum(self.times.values()), 6)
        return {
            "status": self.status,
            "plan": [step.to_json() for step in self.steps],
            "planner": self.planner,
            "configuration": self.configuration,
            "strategy": self.strategy,
            "validator": self.validator,
            "times": times,
            "message": self.message,
            "reason": self.reason.to_json() if self.reason is not None else None,
        }
