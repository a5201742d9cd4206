"""The planner interface: what an engine is given, what it answers, what a problem needs.

An engine (`Engine`) solves a `Task` (a compiled model under its PDDL names, or the PDDL files
a user gave) with a `Config` it made from the user's configuration text, within a time limit,
and answers a `Verdict`: solved with a plan (steps under the PDDL's names), unsolvable (proven),
timeout or error. Engines are found by name in kitcomp.planning.registry; each says which
`Feature`s it supports, and a problem's `Needs` are computed once and checked against them
before the engine runs (`refusal`).

The flow around an engine (bind the plan to the faithful problem's objects, validate it) is
kitcomp.planning.flow; an engine only plans.
"""

from __future__ import annotations

import itertools
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Protocol

from kitcomp.model import Comparison, Compiled, FunctionTerm, NumericEffect, PlanStep, Status
from kitcomp.model import Literal as Lit
from kitcomp.pddl.names import Names

Formulation = Literal["faithful", "lifted"]

Feature = Literal["type-hierarchy", "negative-conditions", "numeric-fluents",
                  "numeric-equality", "numeric-updates", "undefined-values"]
#: Each feature in words, for refusals ("needs a type hierarchy").
FEATURES: dict[Feature, str] = {
    "type-hierarchy": "a type hierarchy",
    "negative-conditions": "negative conditions",
    "numeric-fluents": "numeric fluents",
    "numeric-equality": "numeric equality conditions",
    "numeric-updates": "increase and decrease effects",
    "undefined-values": "numeric values the init leaves undefined",
}
ALL_FEATURES: frozenset[Feature] = frozenset(FEATURES)


@dataclass(frozen=True)
class Needs:
    """The features a problem needs, each with one place that needs it."""

    where: dict[Feature, str] = field(default_factory=dict)

    @property
    def features(self) -> frozenset[Feature]:
        """The features needed."""
        return frozenset(self.where)


def undefined_values(model: Compiled) -> list[str]:
    """The function terms over the problem's objects that its init gives no value, as PDDL."""
    domain, problem = model.domain, model.problem
    given = {t for t, _ in problem.values}
    missing = []
    for f in domain.functions:
        pools = [[o.name for o in problem.objects if domain.is_subtype(o.type, p)]
                 for p in f.params]
        for args in itertools.product(*pools):
            term = FunctionTerm(f.name, args)
            if term not in given:
                missing.append(term.text())
    return missing



def needs(model: Compiled) -> Needs:
    """What planning `model` needs of an engine (computed from the model, in one pass)."""
    domain, problem = model.domain, model.problem
    where: dict[Feature, str] = {}
    sub = next((t for t in domain.types if t.parent is not None), None)
    if sub is not None:
        where["type-hierarchy"] = f"type {sub.name} is a {sub.parent}"
    conditions = [(f"action {a.name}", c) for a in domain.actions for c in a.precondition]
    conditions += [("the goal", g) for g in problem.goal]
    for place, c in conditions:
        if isinstance(c, Lit) and not c.positive:
            where.setdefault("negative-conditions", f"{place}: {c.text()}")
        elif isinstance(c, Comparison) and c.comparator == "=":
            where.setdefault("numeric-equality", f"{place}: {c.text()}")
    if domain.functions:
        where["numeric-fluents"] = f"function {domain.functions[0].name}"
    for a in domain.actions:
        for e in a.effect:
            if isinstance(e, NumericEffect) and e.update in ("increase", "decrease"):
                where.setdefault("numeric-updates", f"action {a.name}: {e.update}")
    undefined = undefined_values(model) if domain.functions else []
    if undefined:
        where["undefined-values"] = f"{undefined[0]} has no value"
    return Needs(where)


def refusal(engine: str, supported: frozenset[Feature], need: Needs) -> str:
    """'' when an engine supporting `supported` can plan a problem of `need`; else one line."""
    missing = sorted(need.features - supported)
    if not missing:
        return ""
    said = "; ".join(f"{FEATURES[f]} ({need.where[f]})" for f in missing)
    return f"planner {engine} cannot plan this problem: it needs {said}, which {engine} " \
           "does not support"


@dataclass(frozen=True)
class Task:
    """What an engine is asked to plan: a model under its PDDL names, and for a user's PDDL the
    files themselves (`files`: domain, problem), which an engine that reads PDDL plans as they
    are. `model` is None when kitcomp's reader does not read the files."""

    model: Compiled | None
    names: Names | None = None
    files: tuple[Path, Path] | None = None
    texts: tuple[str, str] | None = None   # the files' texts, when `files` is given


@dataclass(frozen=True)
class Config:
    """An engine's configuration, checked: what it runs with and how a summary names it.

    `complete`: an exhausted search proves the problem unsolvable. `faithful` is the
    configuration text to use when the faithful problem is planned after the lifted one (None:
    the engine's default for it)."""

    label: str
    args: tuple[str, ...] = ()
    complete: bool = True
    faithful: str | None = None


@dataclass(frozen=True)
class Verdict:
    """One engine run: its status, its plan (steps named as the planner wrote them), a message,
    the seconds it took and the configuration it ran (`label`)."""

    status: Status
    steps: tuple[PlanStep, ...]
    message: str
    seconds: float
    label: str


class Engine(Protocol):
    """A planner kitcomp can run (kitcomp.planning.registry names them)."""

    @property
    def name(self) -> str:
        """The name the registry knows it by."""

    def supports(self) -> frozenset[Feature]:
        """The features it can plan with."""

    def check(self) -> None:
        """PlannerUnavailable when it cannot run here (no Java, not installed)."""

    def configure(self, text: str | None, formulation: Formulation) -> Config:
        """The configuration `text` checked (PlanningError naming what is wrong), or the
        engine's default for the formulation when None."""

    def starting(self, config: Config) -> AbstractContextManager[None]:
        """A block in which the engine's process may already be starting for the first task it
        solves with `config` (ENHSP's JVM), so its start-up overlaps the caller's work."""

    def solve(self, task: Task, config: Config, timeout: float | None) -> Verdict:
        """Plan `task` within `timeout` seconds (None: no limit). Every outcome is a Verdict:
        "unsolvable" only when the engine proved it."""
