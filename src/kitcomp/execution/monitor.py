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

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Protocol, runtime_checkable

from kitcomp.errors import KitcompError
from kitcomp.execution.checkpoints import CheckpointText
from kitcomp.execution.fmea import diagnose
from kitcomp.execution.records import SNAPSHOT, TWIN, PhaseRecord, Report, StepRecord
from kitcomp.execution.store import Checkpoint, Store
from kitcomp.execution.twin import TWIN_SOURCE
from kitcomp.model import Comparison, Compiled
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.numbers import Number, number_text
from kitcomp.model.plan import PlanResult, PlanStep
from kitcomp.model.scene import Scene, Stamp, plan_id
from kitcomp.model.semantics import Inapplicable, Semantics
from kitcomp.model.state import State
from kitcomp.model.text import sexp
from kitcomp.perception.checks import Check, action_literals, run_checks
from kitcomp.perception.evaluate import Evaluator
from kitcomp.perception.observe import observe
from kitcomp.progress import Progress, silent

Planner = Callable[[Compiled], PlanResult]
SceneSource = Callable[[int, Scene, PlanStep, "State"], Scene | None]


class Scenes(Protocol):
    """Where a run's scenes come from: the first one, then one after each step (None: not yet);
    a folder of snapshots (`Snapshots`) or the digital twin (kitcomp.execution.twin.Twin)."""

    def first(self, k: int = 0) -> Scene: ...

    def __call__(self, k: int, current: Scene, step: PlanStep, state: State) -> Scene | None:
        ...


@runtime_checkable
class Following(Protocol):
    """A source of scenes told which steps the run follows from now on: at the start, after a
    remedy or a re-plan (`number`: the plan's number, 1 the first; `index`: the step reached)."""

    def follow(self, number: int, steps: Sequence[PlanStep], index: int, scene: Scene,
               state: State) -> None: ...


def _failed(checks: list[Check]) -> list[dict[str, object]]:
    return [{"predicate": c.predicate, "args": list(c.args), "expected": c.expected}
            for c in checks if not c.ok]


def _phase(scene: Scene, checks: list[Check]) -> PhaseRecord:
    on = TWIN if scene.source == TWIN_SOURCE else SNAPSHOT
    return PhaseRecord(on, scene.source, _failed(checks))


#: The most steps one run carries out (remedies and re-planned steps included): recoveries that
#: do not converge stop there, and `--resume` goes on from the step reached.
MAX_STEPS = 10_000

#: How often one step may fail the same way from the same sensed state before the run stops.
REPEATS = 2


class Monitor:
    """Runs a plan against snapshots; see the module docstring."""

    def __init__(self, model: Compiled, knowledge: Knowledge, planner: Planner,
                 scenes: SceneSource, store: Store, max_steps: int = MAX_STEPS,
                 progress: Progress = silent) -> None:
        self.model, self.knowledge, self.planner = model, knowledge, planner
        self.progress = progress
        self.scenes, self.store, self.max_steps = scenes, store, max_steps
        self.spatial = {d.name for d in knowledge.spatial.predicates}
        self.semantics = Semantics.of(model)
        self.report = Report()
        self._recovered_here = -1
        self._last: Evaluator | None = None
        #: How often each step failed from each sensed state (phase, step, atoms, values).
        self._failures: Counter[tuple[object, ...]] = Counter()
        self._texts = CheckpointText()

    def _check(self, scene: Scene, step: PlanStep, phase: str) -> list[Check]:
        return run_checks(self._evaluator(scene), action_literals(self.knowledge, step, phase),
                          False)

    def _evaluator(self, scene: Scene) -> Evaluator:
        """The truth tables of `scene`: a step's effects and the next step's preconditions are
        checked on the same scene, with the same tables, which the scene after takes over
        where the step did not move anything."""
        if self._last is None or self._last.scene is not scene:
            self._last = Evaluator(self.knowledge, scene, before=self._last)
        return self._last

    def _apply(self, state: State, step: PlanStep, failed: bool) -> State:
        """The state after `step`; after a failed one only its bookkeeping literals count."""
        g = self.semantics.ground(step)
        if isinstance(g, Inapplicable):  # the plan was checked against the cell: a bug
            raise KitcompError(f"{step.text()}: {g.text()}")
        if failed:
            return self.semantics.successor(
                state, g, keep=lambda a: a.predicate not in self.spatial, numeric=False)
        return self.semantics.successor(state, g)

    def _observed(self, state: State, scene: Scene) -> State:
        """`state` with the spatial facts `scene` shows in place of those it held."""
        atoms, _ = observe(self.model.problem, state.atoms, self._evaluator(scene))
        now = state.atoms
        return state.child(added=set(atoms) - now, deleted=now - set(atoms))

    def _replan(self, state: State) -> list[PlanStep] | None:
        problem = replace(self.model.problem, init=tuple(sorted(state.atoms)),
                          values=tuple(sorted(state.values.items())))
        self.progress("re-planning from the snapshot", None, None)
        result = self.planner(Compiled(self.model.domain, problem))
        if not result.solved:
            self.report.stop(result.status, f"re-planning: {result.message or result.status}")
            return None
        self.report.plans.append([s.to_json() for s in result.steps])
        return list(result.steps)

    def _checkpoint(self, plan: list[PlanStep], index: int, state: State, scene_index: int,
                    record: StepRecord | None) -> None:
        self.store.save(record, self._texts.text(plan, index, scene_index, state,
                                                 self.report.status, self.report.message,
                                                 self.report.plans))

    def run(self, plan: Sequence[PlanStep], scene: Scene, state: State,
            index: int = 0, scene_index: int = 0) -> Report:
        """Carry out `plan` from step `index`, the cell looking like `scene`."""
        steps = list(plan)
        if not self.report.plans:
            self.report.plans.append([s.to_json() for s in steps])
        self._follow(steps, index, scene, state)
        limit = len(self.report.steps) + self.max_steps  # steps of a resumed run's past excluded
        while index < len(steps) and len(self.report.steps) < limit:
            step = steps[index]
            self.progress("monitoring steps", len(self.report.steps), len(self.report.steps)
                          + len(steps) - index)
            record = StepRecord(len(self.report.steps) + 1, step)
            self.report.steps.append(record)
            pre = self._check(scene, step, "pre")
            record.pre = _phase(scene, pre)
            if record.pre.failed:
                if self._recovered_here == scene_index:
                    self.report.stop("failed", f"step {record.number} fails again")
                    record.decision, record.message = "stopped", "fails again after recovery"
                    return self._stop(scene, state, scene_index)
                self._recovered_here = scene_index
                state = self._observed(state, scene)
                new = self._recover(record, step, pre, "pre", state, steps, index)
                if new is None:
                    return self._stop(scene, state, scene_index)
                steps, index = new, 0
                self._checkpoint(steps, index, state, scene_index, record)
                self._follow(steps, index, scene, state)
                continue
            after = self.scenes(scene_index + 1, scene, step, state)
            if after is None:
                self.report.stop("waiting", f"no snapshot after step {record.number}: waiting "
                                 f"for a snapshot of step {index + 1} of plan "
                                 f"{len(self.report.plans)}")
                record.decision, record.message = "stopped", "waiting for the next snapshot"
                self.report.steps.pop()  # the step did not run; a resumed run starts with it
                self._checkpoint(steps, index, state, scene_index, None)
                self._goal(scene, state)
                return self.report
            scene, scene_index = after, scene_index + 1
            post = self._check(scene, step, "post")
            record.post = _phase(scene, post)
            if not record.post.failed:
                state = self._apply(state, step, failed=False)
                index += 1
                self._checkpoint(steps, index, state, scene_index, record)
                continue
            state = self._observed(self._apply(state, step, failed=True), scene)
            if self._again(step, "post", state):
                self.report.stop("failed", f"step {record.number} {step.text()} fails again "
                                 "from the same sensed state: recovering makes no progress")
                record.decision, record.message = "stopped", "fails again from the same state"
                return self._stop(scene, state, scene_index)
            new = self._recover(record, step, post, "post", state, steps, index + 1)
            if new is None:
                return self._stop(scene, state, scene_index)
            steps, index = new, 0
            self._checkpoint(steps, index, state, scene_index, record)
            self._follow(steps, index, scene, state)
        if index < len(steps):  # the step limit, not the plan's end: a resumed run goes on
            self.report.stop("failed", f"stopped after {self.max_steps} steps, the most one run "
                             "carries out (recoveries that do not converge?); --resume goes on")
            self._checkpoint(steps, index, state, scene_index, None)
            self._goal(scene, state)
            return self.report
        return self._finish(scene, state)

    def _again(self, step: PlanStep, phase: str, state: State) -> bool:
        """Whether `step` failed in `phase` from this very state REPEATS times already: the
        recoveries bring the cell back to where it was and the same failure follows, a loop
        that makes no progress (a physical failure may pass on a retry: a few are allowed)."""
        key = (phase, step.text(), state.atoms, frozenset(state.values.items()))
        self._failures[key] += 1
        return self._failures[key] > REPEATS

    def _follow(self, steps: list[PlanStep], index: int, scene: Scene, state: State) -> None:
        if isinstance(self.scenes, Following):
            self.scenes.follow(len(self.report.plans), steps, index, scene, state)

    def _recover(self, record: StepRecord, step: PlanStep, checks: list[Check], phase: str,
                 state: State, steps: list[PlanStep], rest: int) -> list[PlanStep] | None:
        """What to carry out after a failed step (a remedy, or a new plan from `state`, which
        holds what the snapshot shows); None when nothing can be."""
        found = diagnose(self.knowledge, step, phase, checks)
        record.failure_modes = [d.to_json() for d in found]
        remedy = next((d.remedy for d in found if d.remedy), ())
        if remedy:
            record.remedy = list(remedy)
            record.decision = "remedy"
            record.message = f"carry out the remedy of {found[0].mode.name}, then go on"
            return record.remedy + steps[rest:]
        new = self._replan(state)
        if new is None:
            record.decision, record.message = "stopped", "no new plan"
        else:
            record.decision, record.message = "re-planned", f"a new plan of {len(new)} steps"
        return new

    def _stop(self, scene: Scene, state: State, scene_index: int) -> Report:
        self.report.stop("failed", "the run stopped")
        self._checkpoint([], 0, state, scene_index, None)
        self._goal(scene, state)
        return self.report

    def _goal(self, scene: Scene, state: State) -> bool:
        """Report each goal condition, as the last snapshot (spatial facts) and the world model
        (the rest) have it; whether they all hold."""
        ev = self._evaluator(scene)
        self.report.goal = []
        for g in self.model.problem.goal:
            if isinstance(g, Comparison):
                holds = state.satisfies(g)
                left, right = state.side(g.left), state.side(g.right)
                text = f"{g.text()}: {_value(left)} {g.comparator} {_value(right)}"
            else:
                seen = ev.holds(g.atom.predicate, g.atom.args) if all(
                    a in ev.names for a in g.atom.args) else None
                value = seen if seen is not None else state.holds(g.atom)
                holds = value == g.positive
                how = "in the last snapshot" if seen is not None else "in the world model"
                text = f"{g.atom.text()} {how}"
            self.report.goal.append({"condition": text, "holds": holds})
        return all(item["holds"] for item in self.report.goal)

    def _finish(self, scene: Scene, state: State) -> Report:
        self.progress("checking the goal", 0, len(self.model.problem.goal))
        ok = self._goal(scene, state)
        self.report.status = "goal-reached" if ok else "goal-not-reached"
        self.report.message = ("the goal holds" if ok else
                               "the plan was carried out; the goal does not hold")
        self._checkpoint([], 0, state, -1, None)
        return self.report


def _value(value: Number | None) -> str:
    return "undefined" if value is None else number_text(value)


def initial_state(model: Compiled) -> State:
    """The init of the problem as a symbolic state."""
    return State.initial(model.problem)


class Snapshots:
    """The snapshots of a run; with `then`, the scenes it gives after them (the digital twin's
    predictions).

    Unstamped snapshots are taken in file order. Stamped ones (`Scene.stamp`, as the twins write
    them) are bound to their steps: the one after step n of the plan followed is the one stamped
    with that plan's id and n, whatever its place among the files; after a remedy or a re-plan
    the steps are another plan's, and the old plan's snapshots are not used.
    """

    def __init__(self, files: Sequence[Path], read: Callable[[Path], Scene],
                 then: SceneSource | None = None) -> None:
        self.files, self.read, self.then = list(files), read, then
        self._stamps: dict[Stamp, Path] | None = None
        self._plan, self._step = "", 0

    def first(self, k: int = 0) -> Scene:
        """Snapshot `k` in file order (the last one when there are fewer)."""
        return self.read(self.files[min(k, len(self.files) - 1)])

    def follow(self, number: int, steps: Sequence[PlanStep], index: int, scene: Scene,
               state: State) -> None:
        """From now on the run carries out `steps` from `index`."""
        self._plan, self._step = plan_id([s.text() for s in steps]), index

    def stamped(self) -> dict[Stamp, Path]:
        """The stamped snapshots by their stamps (empty: none is stamped)."""
        if self._stamps is None:
            self._stamps = {}
            for f in self.files:
                stamp = self.read(f).stamp
                if stamp is not None:
                    self._stamps.setdefault(stamp, f)
        return self._stamps

    def __call__(self, k: int, current: Scene, step: PlanStep, state: State) -> Scene | None:
        stamps = self.stamped()
        if stamps:
            self._step += 1
            found = stamps.get(Stamp(self._plan, self._step)) if self._plan else None
            if found is not None:
                return self.read(found)
            if self.then is None:
                self._step -= 1  # not carried out: waiting for its snapshot
                return None
            return self.then(k, current, step, state)
        if k < len(self.files):
            return self.read(self.files[k])
        return self.then(k, current, step, state) if self.then is not None else None


def start_run(model: Compiled, knowledge: Knowledge, planner: Planner, snapshots: Scenes,
              store: Store, steps: Sequence[PlanStep], progress: Progress = silent, *,
              max_steps: int = MAX_STEPS) -> Report:
    """A new run of `steps` (checked against the cell before) from the first snapshot."""
    monitor = Monitor(model, knowledge, planner, snapshots, store, max_steps, progress)
    return monitor.run(steps, snapshots.first(), initial_state(model))


def resumable(model: Compiled, store: Store, given: Sequence[PlanStep] | None,
              given_source: str = "") -> Checkpoint:
    """The checkpoint of the run kept in `store`, checked to be one of this cell that is not
    over; `given`: the plan the user named again, which must be the stored run's first plan
    (read from `given_source`)."""
    saved = store.last()
    _check_stored(model, saved, str(store.path))
    if saved.scene < 0:
        raise KitcompError(f"the stored run is over ({saved.status}): nothing to resume; run "
                           "without --resume to start a new one", str(store.path))
    if given is not None and saved.plans and [s.to_json() for s in given] != saved.plans[0]:
        differ = next((n for n, (a, b) in enumerate(zip(
            [s.to_json() for s in given], saved.plans[0], strict=False), start=1) if a != b),
            min(len(given), len(saved.plans[0])) + 1)
        raise KitcompError(f"not the plan of the stored run (they differ at step {differ}); "
                           "give --restart to start over with this plan", given_source)
    return saved


def resume_run(model: Compiled, knowledge: Knowledge, planner: Planner, snapshots: Scenes,
               store: Store, saved: Checkpoint, progress: Progress = silent, *,
               max_steps: int = MAX_STEPS) -> Report:
    """Go on with the run kept in `store` from its checkpoint `saved` (see `resumable`)."""
    monitor = Monitor(model, knowledge, planner, snapshots, store, max_steps, progress)
    monitor.report.plans = saved.plans
    monitor.report.status, monitor.report.message = "waiting", ""
    monitor.report.steps = store.records()
    return monitor.run(saved.plan, snapshots.first(saved.scene), saved.state, saved.index,
                       saved.scene)


def _check_stored(model: Compiled, saved: Checkpoint, source: str) -> None:
    """The stored plan and state speak of the cell's actions, predicates and objects."""
    domain = model.domain
    semantics = Semantics.of(model)
    for number, step in enumerate(saved.plan, start=1):
        g = semantics.ground(step)
        if isinstance(g, Inapplicable):
            raise KitcompError(f"the world model is damaged: step {number} of its plan, "
                               f"{step.text()}: {g.text()}; start again without --resume", source)
    types = semantics.objects or {}
    terms = [("predicate", a.predicate, a.args) for a in saved.state.atoms]
    terms += [("function", t.function, t.args) for t in saved.state.values]
    for kind, name, args in terms:
        if domain.misuse(kind, name, len(args)) or not all(a in types for a in args):
            raise KitcompError(f"the world model is damaged: its state holds {sexp(name, args)}, "
                               "which is not a fact of this cell; start again without --resume",
                               source)
