"""Why each step is there: the causal links of a plan, and steps that do no work."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp import load
from kitcomp.cli import main
from kitcomp.errors import PlanningError
from kitcomp.loaders.plan import read_cell_plan
from kitcomp.model import Compiled, PlanStep
from kitcomp.model.semantics import GroundStep, Semantics
from kitcomp.model.state import State
from kitcomp.planning.justify import GOAL, Link, idle_steps, links

from .conftest import EXAMPLE, needs_java
from .test_json_contract import validate

PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"


@pytest.fixture(scope="module")
def cell() -> tuple[Compiled, tuple[PlanStep, ...]]:
    model = load(EXAMPLE)
    return model, tuple(read_cell_plan(PLAN, model))


def test_every_step_of_the_seed_plan_works_for_a_later_step_or_the_goal(
        cell: tuple[Compiled, tuple[PlanStep, ...]]) -> None:
    model, steps = cell
    found = links(model, steps)
    assert idle_steps(found, len(steps)) == ()
    first = steps[0]  # attach-eff robot_1 tray_gripper tray_gripper_holder
    assert Link(1, f"(robot-with-endeffector robot_1 {first.args[1]})", 2) in found
    goal = [link for link in found if link.taker == GOAL]
    assert len({link.condition for link in goal}) == len(model.problem.goal)
    assert all(link.giver < link.taker for link in found if link.taker != GOAL)


def test_a_step_that_gives_nothing_is_found(
        cell: tuple[Compiled, tuple[PlanStep, ...]]) -> None:
    model, steps = cell
    last = steps[-1]  # put-kit: the tray gripper is still on the robot
    holder = next(s.args[2] for s in steps if s.action == "attach-eff"
                  and s.args[1] == "tray_gripper")
    extra = PlanStep("remove-eff", ("robot_1", "tray_gripper", holder))
    found = links(model, (*steps, extra))
    assert idle_steps(found, len(steps) + 1) == (len(steps) + 1,)
    assert last.action == "put-kit"


def test_a_step_is_credited_only_for_what_it_makes_hold(
        cell: tuple[Compiled, tuple[PlanStep, ...]]) -> None:
    """put-part (step 9) was credited with (< (quantity-kit ...) (capacity-kit ...)) "for 12",
    which held before step 9: the kit had room for part_b_2 from the start."""
    model, steps = cell
    found = links(model, steps)
    assert not [link for link in found if link.condition.startswith("(<")]
    semantics = Semantics.of(model)
    states = [State.initial(model.problem)]
    conditions = {c.text(): c for c in model.problem.goal}
    for step in steps:
        g = semantics.ground(step)
        assert isinstance(g, GroundStep)
        conditions.update((c.text(), c) for c in g.precondition)
        states.append(semantics.successor(states[-1], g))
    for link in found:  # false before the step that gives it, true after it
        c = conditions[link.condition]
        assert not states[link.giver - 1].satisfies(c) and states[link.giver].satisfies(c), link


def test_an_unknown_action_is_refused(cell: tuple[Compiled, tuple[PlanStep, ...]]) -> None:
    model, _ = cell
    with pytest.raises(PlanningError, match="step 1: no action 'fly'"):
        links(model, (PlanStep("fly", ("robot_1",)),))


@needs_java
def test_plan_explains_its_steps_and_stays_a_plan(tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(main, ["plan", str(EXAMPLE), "--explain-steps"])
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    why = [line for line in lines if line.startswith(";")]
    steps = [line for line in lines if not line.startswith(";")]
    assert len(why) == len(steps) + 1
    assert why[-1].startswith(f"; {len(steps)} put-kit: (kit-location-lbwk ")
    assert why[-1].endswith("for the goal")
    plan = tmp_path / "plan.txt"
    plan.write_text(result.stdout, encoding="utf-8")
    model = load(EXAMPLE)
    assert len(read_cell_plan(plan, model)) == len(steps)
    doc = json.loads(runner.invoke(main, ["plan", str(EXAMPLE), "--explain-steps",
                                          "--json"]).stdout)
    validate(doc, "plan")
    assert [w["step"] for w in doc["why"]] == list(range(1, len(steps) + 1))
    assert doc["why"][-1]["gives"][0]["for"] == ["goal"]


@needs_java
def test_pddl_files_given_by_the_user_are_explained_too(tmp_path: Path) -> None:
    runner = CliRunner()
    assert runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path)]).exit_code == 0
    result = runner.invoke(main, ["plan", "--domain", str(tmp_path / "domain.pddl"),
                                  "--problem", str(tmp_path / "problem.pddl"),
                                  "--explain-steps"])
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    steps = [line for line in lines if not line.startswith(";")]
    why = [line for line in lines if line.startswith("; ") and line[2].isdigit()]
    assert len(why) == len(steps) > 0
    assert "nothing a later step" not in result.stdout
