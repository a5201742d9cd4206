"""The monitor: a failed run of a2b2c1 is detected, named, recovered from, and can resume."""

from __future__ import annotations

import json
import shutil
import sqlite3
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.model import Compiled
from kitcomp.model.plan import PlanResult

from .conftest import EXAMPLE, needs_java

RUN = EXAMPLE / "runs" / "part-dropped"


def _monitor(runner: CliRunner, scenes: Path, out: Path, *extra: str):
    return runner.invoke(main, ["monitor", str(EXAMPLE), "--scenes", str(scenes),
                                "--plan", str(RUN / "plan.txt"), "-o", str(out), *extra])


@pytest.mark.slow
@needs_java
def test_dropped_part_is_detected_named_and_recovered(runner: CliRunner, tmp_path: Path) -> None:
    result = _monitor(runner, RUN, tmp_path, "--simulate")
    assert result.exit_code == 0, result.output + result.stderr
    report = json.loads((tmp_path / "report.json").read_text())
    failed = [s for s in report["steps"] if not (s["post"]["ok"] and s["pre"]["ok"])]
    assert [s["number"] for s in failed] == [9]
    (step,) = failed
    assert (step["action"], step["args"]) == (
        "put-part", ["robot_1", "part_a_1", "kit_a2b2c1", "work_table_1", "part_a_tray"])
    assert step["post"]["failed"] == [
        {"predicate": "part-location-kit", "args": ["part_a_1", "kit_a2b2c1"], "expected": True}]
    assert step["post"]["checked_on"] == "snapshot"
    assert step["post"]["scene"].endswith("009-put-part.json")
    (mode,) = step["failure_modes"]
    assert (mode["name"], mode["rpn"]) == ("part-dropped", 64)
    assert step["decision"] == "re-planned"
    assert len(report["plans"]) == 2
    assert report["status"] == "goal-reached"
    # the snapshots end after step 9: the rest was checked on the digital twin's predictions
    assert {s["post"]["checked_on"] for s in report["steps"][9:]} == {"twin"}
    assert all(g["holds"] for g in report["goal"])
    assert any("kit-location-lbwk kit_a2b2c1 finished_kit_receiver" in g["condition"]
               for g in report["goal"])
    # the dropped part stays on the table; the new plan takes another part a
    assert all("part_a_1" not in step["args"] for step in report["plans"][1])
    assert "failure mode part-dropped" in (tmp_path / "report.txt").read_text()


@pytest.mark.slow
@needs_java
def test_a_run_stops_when_snapshots_run_out_and_resumes(runner: CliRunner, tmp_path: Path) -> None:
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    for snapshot in sorted(RUN.glob("*.json")):
        shutil.copy(snapshot, scenes)
    out = tmp_path / "out"
    first = _monitor(runner, scenes, out)
    assert first.exit_code == 1
    assert "status: waiting (no snapshot after step 10: waiting for a snapshot of step " \
        in first.output
    with sqlite3.connect(out / "world.sqlite") as db:
        assert db.execute("SELECT COUNT(*) FROM step").fetchone()[0] == 9
    second = _monitor(runner, scenes, out, "--resume", "--simulate")
    assert second.exit_code == 0, second.output
    assert "status: goal-reached" in second.output
    report = json.loads((out / "report.json").read_text())
    numbers = [s["number"] for s in report["steps"]]
    assert numbers == list(range(1, len(numbers) + 1))  # it went on where it stopped
    assert report["steps"][8]["failure_modes"][0]["name"] == "part-dropped"
    with sqlite3.connect(out / "world.sqlite") as db:
        assert db.execute("SELECT COUNT(*) FROM step").fetchone()[0] > 25


def test_bad_run_arguments(runner: CliRunner, tmp_path: Path) -> None:
    result = _monitor(runner, tmp_path / "missing", tmp_path / "out")
    assert result.exit_code == 2
    assert "not a folder of snapshots" in result.stderr


def _first_snapshots(tmp_path: Path, count: int) -> Path:
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    for snapshot in sorted(RUN.glob("*.json"))[:count]:
        shutil.copy(snapshot, scenes)
    return scenes


def test_the_report_ends_with_one_newline_as_text_and_as_json(runner: CliRunner,
                                                             tmp_path: Path) -> None:
    scenes = _first_snapshots(tmp_path, 3)
    text = _monitor(runner, scenes, tmp_path / "text")
    assert text.exit_code == 1, text.output + text.stderr
    assert text.stdout.endswith("\n") and not text.stdout.endswith("\n\n")
    assert text.stdout == (tmp_path / "text" / "report.txt").read_text()
    as_json = _monitor(runner, scenes, tmp_path / "json", "--json")
    assert as_json.exit_code == 1
    assert as_json.stdout.endswith("}\n")
    assert json.loads(as_json.stdout)["status"] == "waiting"


@needs_java
@pytest.mark.parametrize("as_json", [False, True])
def test_a_planner_time_out_before_the_run_exits_4(runner: CliRunner, tmp_path: Path,
                                                   as_json: bool) -> None:
    out = tmp_path / "out"
    result = runner.invoke(main, ["monitor", str(EXAMPLE), "--scenes", str(RUN), "-o", str(out),
                                  "--timeout", "0.01", *(["--json"] if as_json else [])])
    assert result.exit_code == 4, result.output + result.stderr
    (line,) = result.stderr.splitlines()
    assert line.startswith("kitcomp: the planner timed out: no plan within 0.01 s")
    if as_json:
        assert json.loads(result.stdout)["error"]["kind"] == "planning"
    assert not out.exists()


def test_a_run_that_reaches_the_step_limit_stops_and_resumes(tmp_path: Path) -> None:
    """The step limit is a stop (resumable), not the end of the plan: the run is "failed", not
    "goal-not-reached"; its report still lists the goal's conditions (they do not hold yet)."""
    from kitcomp import load_cell
    from kitcomp.execution.monitor import Snapshots, resumable, resume_run, start_run
    from kitcomp.execution.store import Store
    from kitcomp.loaders.plan import read_cell_plan
    from kitcomp.loaders.scene import read_scene

    cell = load_cell(EXAMPLE)
    model, knowledge = cell.compiled, cell.knowledge
    files = sorted(RUN.glob("0*.json"))
    snapshots = Snapshots(files, lambda f: read_scene(f, knowledge.class_names()))
    steps = read_cell_plan(RUN / "plan.txt", model)

    def no_planner(_: Compiled) -> PlanResult:
        raise AssertionError("the first steps need no re-planning")

    store = Store.create(tmp_path / "world.sqlite")
    report = start_run(model, knowledge, no_planner, snapshots, store, steps, max_steps=2)
    assert (report.status, len(report.steps)) == ("failed", 2)
    assert "stopped after 2 steps" in report.message
    goal = report.to_json()["goal"]  # it was [] for a run that stopped
    assert len(goal) == len(model.problem.goal)
    kit = next(g for g in goal if "kit-location-lbwk kit_a2b2c1" in g["condition"])
    assert kit["holds"] is False
    assert any(g["condition"].startswith("(= (quantity-kit") and g["holds"] is False
               for g in goal)
    store = Store.open(tmp_path / "world.sqlite")
    again = resume_run(model, knowledge, no_planner, snapshots, store,
                       resumable(model, store, None), max_steps=2)
    assert [r.step for r in again.steps] == list(steps[:4])


def test_a_step_that_fails_the_same_way_from_the_same_state_stops_the_run(tmp_path: Path) -> None:
    """A cell where nothing ever moves (every snapshot is the first): the first step's failure
    mode's remedy is the step again, which fails the same way; the monitor stops after a few
    identical failures, saying so, instead of looping to the step limit (10,000 steps)."""
    from kitcomp import load_cell
    from kitcomp.execution.monitor import REPEATS, start_run
    from kitcomp.execution.store import Store
    from kitcomp.loaders.plan import read_cell_plan
    from kitcomp.loaders.scene import read_scene
    from kitcomp.model.scene import Scene

    cell = load_cell(EXAMPLE)
    model, knowledge = cell.compiled, cell.knowledge
    first = read_scene(sorted(RUN.glob("0*.json"))[0], knowledge.class_names())
    steps = read_cell_plan(RUN / "plan.txt", model)

    class Frozen:
        def first(self, k: int = 0) -> Scene:
            return first

        def __call__(self, k: int, current: Scene, step: object, state: object) -> Scene:
            return current

    plans = []

    def same_plan(_: Compiled) -> PlanResult:
        plans.append(1)
        return PlanResult("solved", tuple(steps))

    store = Store.create(tmp_path / "world.sqlite")
    report = start_run(model, knowledge, same_plan, Frozen(), store, steps)
    assert report.status == "failed"
    assert "fails again from the same sensed state" in report.message
    assert steps[0].text() in report.message
    assert {r.step for r in report.steps} == {steps[0]}
    assert len(report.steps) == REPEATS + 1 and not plans
    assert [r.decision for r in report.steps] == ["remedy"] * REPEATS + ["stopped"]
