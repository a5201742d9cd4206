"""A scene after a step takes over the tables of the scene before (perception.evaluate's
`before`): every relation, check and monitored report is the same as with fresh tables."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from kitcomp import load_cell
from kitcomp.cli import main
from kitcomp.execution.monitor import Monitor
from kitcomp.execution.twin import start_scene, twin_for
from kitcomp.loaders.plan import read_cell_plan
from kitcomp.model.scene import Scene
from kitcomp.perception.checks import action_literals, run_checks
from kitcomp.perception.evaluate import Evaluator

from .conftest import EXAMPLE, ROOT, needs_java

PLAN = ROOT / "tests" / "data" / "a2b2c1-plan.txt"
RUN = EXAMPLE / "runs" / "part-dropped"


def _same_tables(ev: Evaluator, fresh: Evaluator) -> None:
    every = ev.every
    assert np.array_equal(ev.codes_between(every, every), fresh.codes_between(every, every))
    assert np.array_equal(ev.directions_between(every, every),
                          fresh.directions_between(every, every))
    assert ev.declarations == fresh.declarations


@pytest.mark.parametrize("drop", [0, 9])
def test_tables_taken_over_step_by_step_are_the_tables_of_each_scene(drop: int) -> None:
    cell = load_cell(EXAMPLE)
    knowledge = cell.knowledge
    steps = list(read_cell_plan(PLAN, cell.compiled))
    twin = twin_for(cell, start_scene(cell), cell.compiled.problem.init)
    before: Evaluator | None = None
    scenes: list[Scene] = []
    taken = 0
    for number, step in enumerate(steps, start=1):
        twin.step(step, "drop" if number == drop else "", number)
        scene = twin.scene
        scenes.append(scene)
        ev, fresh = Evaluator(knowledge, scene, before=before), Evaluator(knowledge, scene)
        taken += ev.tracking
        literals = action_literals(knowledge, step, "post")
        if number < len(steps):
            literals += action_literals(knowledge, steps[number], "pre")
        assert run_checks(ev, literals, False) == run_checks(fresh, literals, False)
        if number % 3 == 0:  # now and then the whole tables, which the next scene updates
            _same_tables(ev, fresh)
        if before is not None:  # what gave its tables up still answers for its own scene
            _same_tables(before, Evaluator(knowledge, before.scene))
        before = ev
    assert len({s.get("part_a_1").lo for s in scenes}) > 2  # parts moved
    assert len(steps) > taken > len(steps) / 2  # most steps took over; a few moved too much


def _fresh_tables(self: Monitor, scene: Scene) -> Evaluator:
    if self._last is None or self._last.scene is not scene:
        self._last = Evaluator(self.knowledge, scene)
    return self._last


def _report(runner: CliRunner, args: list[str]) -> dict[str, object]:
    done = runner.invoke(main, [*args, "--json"])
    assert done.exit_code == 0, done.stdout[-1500:] + done.stderr
    report: dict[str, object] = json.loads(done.stdout)
    return report


@pytest.mark.slow
@needs_java
def test_monitored_reports_are_the_reports_of_fresh_tables(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    runner = CliRunner()
    cell, plan = tmp_path / "g", tmp_path / "p"
    generated = runner.invoke(main, ["generate", "--parts-types", "3", "--parts-per-kit", "6",
                                     "--kits", "3", "-o", str(cell)])
    assert generated.exit_code == 0, generated.stderr
    assert runner.invoke(main, ["plan", str(cell), "-o", str(plan), "-q"]).exit_code == 0
    runs = {"generated": ["monitor", str(cell), "--twin", "--plan", str(plan / "plan.txt")],
            "dropped": ["monitor", str(EXAMPLE), "--scenes", str(RUN), "--simulate", "--plan",
                        str(RUN / "plan.txt")]}
    taken_over = {name: _report(runner, [*args, "-o", str(tmp_path / f"{name}-1")])
                  for name, args in runs.items()}
    monkeypatch.setattr(Monitor, "_evaluator", _fresh_tables)
    fresh = {name: _report(runner, [*args, "-o", str(tmp_path / f"{name}-2")])
             for name, args in runs.items()}
    assert taken_over == fresh
    assert [len(r["plans"]) for r in fresh.values()] == [1, 2]  # type: ignore[arg-type]


@pytest.mark.parametrize("limit", [1 << 23, 64])
def test_questions_sharing_their_tables_get_the_answers_of_questions_asked_alone(
        monkeypatch: pytest.MonkeyPatch, limit: int) -> None:
    """Every spatial predicate of every binding of the a2b2c1 cell, asked of one evaluator (the
    questions share their subformulas' tables; with a small limit they start again often)."""
    from kitcomp.perception import evaluate
    from kitcomp.perception.checks import all_bindings

    monkeypatch.setattr(evaluate, "ASKED_ENTRIES", limit)
    cell = load_cell(EXAMPLE)
    scene = start_scene(cell)
    shared = Evaluator(cell.knowledge, scene)
    literals = all_bindings(shared)
    answers = [shared.holds(lit.atom.predicate, lit.atom.args) for lit in literals]
    again = [shared.holds(lit.atom.predicate, lit.atom.args) for lit in reversed(literals)]
    alone = [Evaluator(cell.knowledge, scene).holds(lit.atom.predicate, lit.atom.args)
             for lit in literals]
    assert answers == alone == again[::-1]
    assert len(literals) > 100 and 0 < sum(bool(a) for a in answers) < len(answers)
