"""Per-kit planning (kitcomp.planning.decompose): detection, sub-plans, reuse, fallback."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import TextIO

import pytest
from click.testing import CliRunner

import kitcomp
from kitcomp.cli import main
from kitcomp.model import Atom, Compiled, FunctionTerm, Literal, PlanStep
from kitcomp.planning import plan
from kitcomp.planning.decompose import split_goal
from kitcomp.planning.lifted import abstraction
from kitcomp.tools.generate import spec_for, write_cell
from tests.conftest import JAVA_MISSING

needs_java = pytest.mark.skipif(JAVA_MISSING is not None, reason=JAVA_MISSING or "")
KITS = ("kit_a1b1c1_1", "kit_a1b1c1_2", "kit_a1b1c1_3")


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three kits of one design (a1b1c1), one tray of stock each kit."""
    out = tmp_path_factory.mktemp("cells") / "three"
    write_cell(spec_for(3, 3, 3), out)
    return out


@pytest.fixture(scope="module")
def three(cell: Path) -> Compiled:
    return kitcomp.load(cell)


def _with_goal(model: Compiled, old: Literal, new: Literal) -> Compiled:
    goal = tuple(new if g == old else g for g in model.problem.goal)
    assert goal != model.problem.goal
    return replace(model, problem=replace(model.problem, goal=goal))


def _kit_of(step: PlanStep) -> str | None:
    return next((a for a in step.args if a in KITS), None)


def test_the_goal_splits_by_kit(three: Compiled) -> None:
    split = split_goal(three)
    assert split is not None and split.key_type == "Kit"
    assert split.keys == KITS
    for kit, goal in split.groups:
        assert len(goal) == 4  # in the receiver; one count per part type
        assert all(kit in str(g) for g in goal)
    lifted = split_goal(abstraction(three).lifted)
    assert lifted is not None and lifted.keys == KITS


def test_a_condition_tying_two_kits_does_not_split(three: Compiled) -> None:
    tie = Literal(Atom("kit-location-lbwk", (KITS[0], "finished_kit_receiver")))
    assert tie in three.problem.goal
    # a comparison that relates two kits: no type ties every condition to one object
    from kitcomp.model import Comparison

    two = Comparison("=", FunctionTerm("quantity-kit", (KITS[0], "part_a_tray")),
                     FunctionTerm("quantity-kit", (KITS[1], "part_a_tray")))
    model = replace(three, problem=replace(three.problem, goal=(*three.problem.goal, two)))
    assert split_goal(model) is None
    one = replace(three, problem=replace(three.problem, goal=tuple(
        g for g in three.problem.goal if KITS[0] in str(g))))
    assert split_goal(one) is None  # a single kit: nothing to split


@pytest.mark.slow
@needs_java
def test_per_kit_plans_two_sub_problems_and_reuses_the_third(three: Compiled) -> None:
    result = plan(three, strategy="per-kit", validator="both")
    assert result.solved, result.message
    assert result.strategy == "per-kit"
    assert "3 Kit sub-problems, 2 planned, 1 reused by renaming" in result.message
    # kit after kit: every step of a kit comes before the first step of the next
    order = [k for k in (_kit_of(s) for s in result.steps) if k is not None]
    assert order == sorted(order, key=KITS.index)
    # validated against the faithful problem, by both validators
    assert result.validator == "both" and result.times["validate"] > 0
    whole = plan(three, strategy="whole")
    assert whole.solved and whole.strategy == "whole"
    assert len(result.steps) <= len(whole.steps) * 1.05


@needs_java
def test_a_faithful_sub_plan_is_reused_with_the_parts_still_in_the_trays(three: Compiled) -> None:
    """Kit 2's sub-plan renamed for kit 3 would take parts already in kit 2 (its simulation
    fails); with the next parts of each tray put in for them it reaches kit 3's sub-goal, so
    kit 3 is not planned, and every part goes into one kit only."""
    result = plan(three, strategy="per-kit", formulation="faithful")
    assert result.solved, result.message   # validated against the faithful problem
    assert "3 Kit sub-problems, 2 planned, 1 reused" in result.message
    put = [s.args[1] for s in result.steps if s.action == "put-part"]
    assert len(put) == len(set(put)) == 9   # 3 kits of 3 parts


@pytest.mark.slow
@needs_java
def test_a_failed_sub_problem_falls_back_to_the_whole_problem(three: Compiled) -> None:
    """Kit 1 is to stay on the work table: planned first, it blocks the table for kit 2, whose
    sub-problem has no plan; the whole problem builds kits 2 and 3 first."""
    model = _with_goal(three, Literal(Atom("kit-location-lbwk", (KITS[0],
                                                                 "finished_kit_receiver"))),
                       Literal(Atom("kit-location-worktable", (KITS[0], "work_table_1"))))
    result = plan(model, strategy="per-kit")
    assert result.solved, result.message
    assert result.strategy == "whole"
    # each step of the fallback says its outcome, in order: counted, faithful, whole
    lifted, faithful, whole = result.message.split("; ")
    assert lifted.startswith(f"per-kit lifted: the sub-problem of {KITS[1]} (2 of 3) has no "
                             "plan: ENHSP: ")
    assert faithful.startswith(f"per-kit faithful: the sub-problem of {KITS[1]} (2 of 3) has "
                               "no plan: ENHSP: ")
    assert whole.startswith("whole: ")
    assert not any(s.action == "put-kit" and KITS[0] in s.args for s in result.steps)


@pytest.mark.slow
@needs_java
def test_strategy_in_json(runner: CliRunner, cell: Path) -> None:
    result = runner.invoke(main, ["plan", str(cell), "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["strategy"] == "per-kit"  # auto: three kits
    assert "planned per kit" in result.stderr
    whole = runner.invoke(main, ["plan", str(cell), "--json", "--strategy", "whole"])
    assert json.loads(whole.stdout)["strategy"] == "whole"
    assert runner.invoke(main, ["plan", str(cell), "--strategy", "kit"]).exit_code == 2


@needs_java
def test_plan_files_are_streamed_whole(runner: CliRunner, cell: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = runner.invoke(main, ["plan", str(cell), "-o", str(out), "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    lines = (out / "plan.txt").read_text(encoding="utf-8").splitlines()
    assert len(lines) == len(doc["plan"])
    assert lines[0] == "1 (" + " ".join([doc["plan"][0]["action"], *doc["plan"][0]["args"]]) + ")"
    assert json.loads((out / "plan.json").read_text(encoding="utf-8"))["plan"] == doc["plan"]
    assert (out / "problem.pddl").read_text(encoding="utf-8").startswith("(define (problem")
    assert sorted(p.name for p in out.iterdir()) == [
        "domain.pddl", "lifted-domain.pddl", "lifted-problem.pddl", "plan.json", "plan.txt",
        "problem.pddl"]


def test_a_writer_that_fails_leaves_no_file(tmp_path: Path) -> None:
    from kitcomp.errors import EmitError
    from kitcomp.fileio import write_texts

    def half(f: TextIO) -> None:
        f.write("1 (attach-eff robot_1 tray_gripper tray_gripper_holder)\n")
        raise OSError(28, "No space left on device")

    with pytest.raises(EmitError, match="No space left"):
        write_texts(tmp_path, {"plan.json": "{}\n", "plan.txt": half})
    assert list(tmp_path.iterdir()) == []
