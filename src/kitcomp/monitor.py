"""The execution monitor (seed Figure 1's right half): plan, act, check, name failures, recover.

Before each plan step its preconditions are checked on the current snapshot, after it its
effects on the next one. A failure is named with the FMEA model; a failure mode's canned remedy
is carried out next, and where none exists the monitor re-plans from what the snapshot shows.
The symbolic state (facts and numbers) follows the verified steps; after a failed step the
snapshot's spatial facts replace the spatial ones, the step's other (bookkeeping) literal effects
are applied and its numeric effects are not (the part did not reach the kit, so it is not
counted). Everything is kept in an SQLite file so that a run can stop and resume.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from kitcomp.check import Check, Evaluator, action_literals, diagnose, observe, run_checks
from kitcomp.errors import KitcompError
from kitcomp.model import Comparison, Compiled, FunctionTerm
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanResult, PlanStep
from kitcomp.model.scene import Scene
from kitcomp.model.state import State, apply, comparison_holds

Planner = Callable[[Compiled], PlanResult]
SceneSource = Callable[[int, Scene, PlanStep, "State"], Scene | None]


@dataclass
class StepRecord:
    """What happened at one step of the run."""

    number: int
    action: str
    pre_failed: list[str] = field(default_factory=list)
    post_failed: list[str] = field(default_factory=list)
    failure_modes: list[dict[str, Any]] = field(default_factory=list)
    decision: str = "done"

    @classmethod
    def from_json(cls, doc: dict[str, Any]) -> StepRecord:
        return cls(doc["step"], doc["action"], doc["pre_failed"], doc["post_failed"],
                   doc["failure_modes"], doc["decision"])

    def to_json(self) -> dict[str, Any]:
        return {"step": self.number, "action": self.action, "pre_failed": self.pre_failed,
                "post_failed": self.post_failed, "failure_modes": self.failure_modes,
                "decision": self.decision}


@dataclass
class Report:
    """The whole run: every step, every new plan, and how it ended."""

    steps: list[StepRecord] = field(default_factory=list)
    plans: list[list[str]] = field(default_factory=list)
    status: str = "running"
    goal: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {"status": self.status, "steps": [s.to_json() for s in self.steps],
                "plans": self.plans, "goal": self.goal}


class Store:
    """The run in an SQLite file: the state after each step, and the step records."""

    def __init__(self, path: Path) -> None:
        try:
            self.db = sqlite3.connect(path)
            self.db.executescript(
                "CREATE TABLE IF NOT EXISTS checkpoint (seq INTEGER PRIMARY KEY, doc TEXT);"
                "CREATE TABLE IF NOT EXISTS step (seq INTEGER PRIMARY KEY, doc TEXT);")
        except sqlite3.Error as e:
            raise KitcompError(f"cannot open the world model database: {e}", str(path)) from None

    def save(self, record: StepRecord | None, checkpoint: dict[str, Any]) -> None:
        with self.db:
            if record is not None:
                doc = json.dumps(record.to_json())
                self.db.execute("INSERT INTO step (doc) VALUES (?)", (doc,))
            self.db.execute("INSERT INTO checkpoint (doc) VALUES (?)", (json.dumps(checkpoint),))

    def last(self) -> dict[str, Any] | None:
        row = self.db.execute("SELECT doc FROM checkpoint ORDER BY seq DESC LIMIT 1").fetchone()
        return json.loads(row[0]) if row else None

    def records(self) -> list[dict[str, Any]]:
        return [json.loads(r[0]) for r in self.db.execute("SELECT doc FROM step ORDER BY seq")]


def _text(step: PlanStep) -> str:
    return " ".join((step.action, *step.args))


def _failed(checks: list[Check]) -> list[str]:
    return [("" if c.expected else "not ") + " ".join((c.predicate, *c.args))
            for c in checks if not c.ok]


class Monitor:
    """Runs a plan against snapshots; see the module docstring."""

    def __init__(self, model: Compiled, knowledge: Knowledge, planner: Planner,
                 scenes: SceneSource, store: Store, max_steps: int = 10_000) -> None:
        self.model, self.knowledge, self.planner = model, knowledge, planner
        self.scenes, self.store, self.max_steps = scenes, store, max_steps
        self.spatial = {d.name for d in knowledge.spatial.predicates}
        self.report = Report()
        self._recovered_here = -1

    def _check(self, scene: Scene, step: PlanStep, phase: str) -> list[Check]:
        return run_checks(Evaluator(self.knowledge, scene),
                          action_literals(self.knowledge, _text(step), phase), False)

    def _apply(self, state: State, step: PlanStep, failed: bool) -> State:
        """The state after `step`; after a failed one only its bookkeeping literals count."""
        action = self.knowledge.domain.action(step.action)
        binding = dict(zip((p.name for p in action.parameters), step.args, strict=True))
        after = state.copy()
        if failed:
            apply(after, action, binding, keep=lambda a: a.predicate not in self.spatial,
                  numeric=False)
        else:
            apply(after, action, binding)
        return after

    def _replan(self, state: State) -> list[PlanStep] | None:
        problem = replace(self.model.problem, init=tuple(sorted(state.atoms)),
                          values=tuple(sorted(state.values.items())))
        result = self.planner(Compiled(self.model.domain, problem))
        if not result.solved:
            self.report.status = f"stopped: re-planning gave {result.status} {result.message}"
            return None
        self.report.plans.append([s.text() for s in result.steps])
        return list(result.steps)

    def _checkpoint(self, plan: list[PlanStep], index: int, state: State, scene_index: int,
                    record: StepRecord | None) -> None:
        self.store.save(record, {"plan": [[s.action, *s.args] for s in plan], "index": index,
                                 "scene": scene_index, "state": state.to_json(),
                                 "status": self.report.status, "plans": self.report.plans})

    def run(self, plan: Sequence[PlanStep], scene: Scene, state: State,
            index: int = 0, scene_index: int = 0) -> Report:
        """Carry out `plan` from step `index`, the cell looking like `scene`."""
        steps = list(plan)
        if not self.report.plans:
            self.report.plans.append([s.text() for s in steps])
        while index < len(steps) and len(self.report.steps) < self.max_steps:
            step = steps[index]
            record = StepRecord(len(self.report.steps) + 1, step.text())
            self.report.steps.append(record)
            pre = self._check(scene, step, "pre")
            record.pre_failed = _failed(pre)
            if record.pre_failed:
                if self._recovered_here == scene_index:
                    self.report.status = f"stopped: step {record.number} fails again"
                    record.decision = "stopped"
                    return self._stop([], state, scene_index)
                self._recovered_here = scene_index
                new = self._recover(record, step, pre, "pre", state, scene, steps, index)
                if new is None:
                    return self._stop([], state, scene_index)
                steps, index = new, 0
                self._checkpoint(steps, index, state, scene_index, record)
                continue
            after = self.scenes(scene_index + 1, scene, step, state)
            if after is None:
                self.report.status = f"stopped: no snapshot after step {record.number}"
                record.decision = "stopped: waiting for the next snapshot"
                self.report.steps.pop()  # the step did not run; a resumed run starts with it
                self._checkpoint(steps, index, state, scene_index, None)
                return self.report
            scene, scene_index = after, scene_index + 1
            post = self._check(scene, step, "post")
            record.post_failed = _failed(post)
            if not record.post_failed:
                state = self._apply(state, step, failed=False)
                index += 1
                self._checkpoint(steps, index, state, scene_index, record)
                continue
            state = self._apply(state, step, failed=True)
            new = self._recover(record, step, post, "post", state, scene, steps, index + 1)
            if new is None:
                return self._stop([], state, scene_index)
            steps, index = new, 0
            self._checkpoint(steps, index, state, scene_index, record)
        return self._finish(scene, state)

    def _recover(self, record: StepRecord, step: PlanStep, checks: list[Check], phase: str,
                 state: State, scene: Scene, steps: list[PlanStep],
                 rest: int) -> list[PlanStep] | None:
        found = diagnose(self.knowledge, _text(step), phase, checks)
        record.failure_modes = [d.to_json() for d in found]
        state.atoms, _ = observe(self.model.problem, state.atoms, Evaluator(self.knowledge, scene))
        remedy = next((d.remedy for d in found if d.remedy), ())
        if remedy:
            record.decision = "remedy: " + "; ".join(
                " ".join((a.predicate, *a.args)) for a in remedy)
            return [PlanStep(a.predicate, a.args) for a in remedy] + steps[rest:]
        new = self._replan(state)
        record.decision = (f"re-planned: {len(new)} steps" if new is not None
                           else "stopped: no new plan")
        return new

    def _stop(self, steps: list[PlanStep], state: State, scene_index: int) -> Report:
        if not self.report.status.startswith("stopped"):
            self.report.status = "stopped"
        self._checkpoint(steps, 0, state, scene_index, None)
        return self.report

    def _finish(self, scene: Scene, state: State) -> Report:
        ev = Evaluator(self.knowledge, scene)
        ok = True
        for g in self.model.problem.goal:
            if isinstance(g, Comparison):
                holds = comparison_holds(state, g)
                left, right = state.values.get(g.left, 0.0), state.values.get(g.right, 0.0)
                text = (f"({g.comparator} {_term(g.left)} {_term(g.right)}): "
                        f"{left:g} {g.comparator} {right:g}")
            else:
                seen = ev.holds(g.atom.predicate, g.atom.args) if all(
                    a in ev.names for a in g.atom.args) else None
                value = seen if seen is not None else (g.atom in state.atoms)
                holds = value == g.positive
                how = "in the last snapshot" if seen is not None else "in the world model"
                text = f"({' '.join((g.atom.predicate, *g.atom.args))}) {how}"
            ok &= holds
            self.report.goal.append({"condition": text, "holds": holds})
        self.report.status = "goal reached" if ok else "plan done, goal not reached"
        self._checkpoint([], 0, state, -1, None)
        return self.report


def _term(term: FunctionTerm) -> str:
    return f"({' '.join((term.function, *term.args))})"


def initial_state(model: Compiled) -> State:
    """The init of the problem as a symbolic state."""
    return State.initial(model.problem)
