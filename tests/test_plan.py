"""The planning layer: statuses, validation, names, the lifted formulation."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from dataclasses import FrozenInstanceError, replace
from pathlib import Path

import pytest

import kitcomp
from kitcomp.errors import PlanningError
from kitcomp.model import Atom, Compiled, Literal, PlanResult, PlanStep
from kitcomp.model.soap import condition_key
from kitcomp.planning import ENHSP_DEFAULT, ENHSP_PRESETS, check_java, plan, plan_pddl, validate
from kitcomp.planning.enhsp_process import read_verdict
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import JAVA_MISSING, needs_java

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "a2b2c1"



FIGURE_3_KINDS = {"attach-eff", "take-kit-tray", "put-kit-tray", "create-kit", "remove-eff",
                  "look-for-part", "take-part", "put-part", "take-kit", "put-kit"}


@pytest.fixture(scope="module")
def a2b2c1() -> Compiled:
    return kitcomp.load(EXAMPLE)


@pytest.fixture(scope="module")
def a2b2c1_result(a2b2c1: Compiled) -> PlanResult:
    if JAVA_MISSING:
        pytest.skip(JAVA_MISSING)
    return plan(a2b2c1, formulation="faithful")


def _generated(tmp_path: Path, part_types: int, parts_per_kit: int, kits: int) -> Compiled:
    cell = tmp_path / f"cell_{part_types}_{parts_per_kit}_{kits}"
    write_cell(spec_for(part_types, parts_per_kit, kits), cell)
    return kitcomp.load(cell)


def _check_sensible(steps: tuple[PlanStep, ...], kits: set[str]) -> None:
    """Tray gripper first, trays before parts, each part looked for, taken and put; kits last."""
    assert steps[0] == PlanStep("attach-eff", ("robot_1", "tray_gripper", "tray_gripper_holder"))
    assert steps[-1].action == "put-kit" and steps[-1].args[-1] == "finished_kit_receiver"
    kinds = [s.action for s in steps]
    assert kinds.index("take-kit-tray") < kinds.index("put-kit-tray") < kinds.index("create-kit")
    assert kinds.index("create-kit") < kinds.index("take-part")
    for i, step in enumerate(steps):
        if step.action == "take-part":
            assert steps[i - 1] == PlanStep("look-for-part", (step.args[0], step.args[1],
                                                              step.args[2], step.args[3]))
            put = steps[i + 1]
            assert put.action == "put-part" and put.args[1] == step.args[1]
    assert {s.args[1] for s in steps if s.action == "put-kit"} == kits


# ---------------------------------------------------------------------------------------------
# values


def test_plan_step_and_result_values() -> None:
    step = PlanStep("attach-eff", ("robot_1", "tray_gripper", "tray_gripper_holder"))
    result = PlanResult("solved", (step,), "enhsp", "sat-hmrphj", {"plan": 1.5}, "ok")
    assert result.text() == "1 (attach-eff robot_1 tray_gripper tray_gripper_holder)\n"
    assert dict(result.times) == {"compile": 0.0, "plan": 1.5, "validate": 0.0}
    data = result.to_json()
    assert json.loads(json.dumps(data)) == data
    assert data["plan"] == [{"action": "attach-eff",
                             "args": ["robot_1", "tray_gripper", "tray_gripper_holder"]}]
    assert {"status", "plan", "planner", "configuration", "times"} <= set(data)
    with pytest.raises(FrozenInstanceError):
        result.status = "error"  # type: ignore[misc]
    with pytest.raises(TypeError):
        result.times["plan"] = 2.0  # type: ignore[index]
    with pytest.raises(ValueError):
        PlanResult("maybe")  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        PlanResult("timeout", (step,))
    assert PlanResult("unsolvable").text() == ""


def test_planning_is_not_imported_by_the_cli() -> None:
    code = ("import sys, kitcomp.cli, kitcomp.planning; "
            "print(any(m.startswith(('unified_planning', 'up_enhsp')) for m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == "False"


def test_missing_java_is_a_planning_error(monkeypatch: pytest.MonkeyPatch,
                                          tmp_path: Path, a2b2c1: Compiled) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))
    for call in (lambda: plan(a2b2c1),
                 lambda: plan_pddl(tmp_path / "d.pddl", tmp_path / "p.pddl")):
        with pytest.raises(PlanningError) as info:
            call()
        text = info.value.message()
        assert "java not found" in text and "Java 17" in text
        assert "apt-get install openjdk-17-jre-headless" in text


def test_old_java_is_a_planning_error(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    fake = tmp_path / "java"
    fake.write_text('#!/bin/sh\necho \'openjdk version "11.0.2" 2019-01-15\' >&2\n')
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(PlanningError, match=r"Java 11: the ENHSP planner needs Java 17"):
        check_java()


def test_bad_planner_or_configuration(a2b2c1: Compiled) -> None:
    if JAVA_MISSING:
        pytest.skip(JAVA_MISSING)
    with pytest.raises(PlanningError, match="unknown planner 'no-such-planner'"):
        plan(a2b2c1, planner="no-such-planner")
    with pytest.raises(PlanningError, match="no unified-planning oneshot planner named"):
        plan(a2b2c1, planner="up:no-such-planner")
    with pytest.raises(PlanningError, match="unknown ENHSP configuration 'sat-hmax'"):
        plan(a2b2c1, configuration="sat-hmax")
    with pytest.raises(PlanningError, match="unknown formulation"):
        plan(a2b2c1, formulation="magic")  # type: ignore[arg-type]
    assert ENHSP_DEFAULT in ENHSP_PRESETS


def test_enhsp_output_is_read_honestly() -> None:
    read = read_verdict
    search = read(True, "h(I):480.0\nProblem unsolvable\nMetric (Search):-1.0\n", "", 1.0)
    assert (search.status, search.proof) == ("unsolvable", "search")
    aibr = read(True, "Aibr Preprocessing\nProblem Detected as Unsolvable by AIBR during "
                "preprocessing\nUFX:false\nUnsolvable Problem\n", "", 1.0)
    assert (aibr.status, aibr.proof) == ("unsolvable", "preprocessing")
    # ENHSP prints "Unsolvable Problem" too when parsing or grounding throws: not a proof.
    thrown = read(True, "Grounding..\nUnsolvable Problem\n",
                  "SEVERE: null\njava.lang.RuntimeException: bad grounding\n\tat x.y(Z.java:1)\n",
                  1.0)
    assert thrown.status == "error" and "RuntimeException: bad grounding" in thrown.message
    crashed = read(False, "Grounding..\n", 'Exception in thread "main" '
                   "java.lang.OutOfMemoryError: Java heap space\n", 1.0)
    assert crashed.status == "error" and "OutOfMemoryError" in crashed.message
    silent = read(True, "Domain parsed\n", "", 1.0)
    assert silent.status == "error"


# ---------------------------------------------------------------------------------------------
# ENHSP runs


@needs_java
def test_a2b2c1_plan_is_valid_and_sensible(a2b2c1: Compiled, a2b2c1_result: PlanResult) -> None:
    result = a2b2c1_result
    assert result.status == "solved", result.message
    assert (result.planner, result.configuration) == ("enhsp", ENHSP_DEFAULT)
    assert {s.action for s in result.steps} == FIGURE_3_KINDS
    _check_sensible(result.steps, {"kit_a2b2c1"})
    puts = [s.args[1] for s in result.steps if s.action == "put-part"]
    assert sorted(p[:6] for p in puts) == ["part_a", "part_a", "part_b", "part_b", "part_c"]
    objects = {o.name for o in a2b2c1.problem.objects}
    assert all(a in objects for s in result.steps for a in s.args)
    lines = result.text().splitlines()
    assert lines[0] == "1 (attach-eff robot_1 tray_gripper tray_gripper_holder)"
    assert re.fullmatch(rf"{len(lines)} \(put-kit robot_1 kit_a2b2c1 finished_kit_receiver\)",
                        lines[-1])
    assert validate(a2b2c1, result.steps) is None
    assert all(result.times[k] >= 0 for k in ("compile", "plan", "validate"))
    assert result.times["plan"] > 0 and result.times["validate"] > 0


@needs_java
def test_tampered_plan_fails_validation(a2b2c1: Compiled, a2b2c1_result: PlanResult) -> None:
    steps = list(a2b2c1_result.steps)
    look = next(i for i, s in enumerate(steps) if s.action == "look-for-part")
    assert validate(a2b2c1, steps[:look] + steps[look + 1:]) is not None
    put = next(i for i, s in enumerate(steps) if s.action == "put-part")
    wrong = PlanStep("put-part", (steps[put].args[0], "part_c_4", *steps[put].args[2:]))
    assert validate(a2b2c1, [*steps[:put], wrong, *steps[put + 1:]]) is not None
    assert "goal not reached after step 24" in (validate(a2b2c1, steps[:-1]) or "")
    assert "not satisfied" in (validate(a2b2c1, steps[:-1], "unified-planning") or "")
    assert validate(a2b2c1, [PlanStep("fly", ("robot_1",))]) == \
        "step 1 (fly robot_1): the domain has no action fly"
    with pytest.raises(PlanningError, match="unknown name"):
        validate(a2b2c1, [PlanStep("fly", ("robot_1",))], "unified-planning")


@pytest.mark.slow
@needs_java
def test_unsolvable_goal(a2b2c1: Compiled) -> None:
    """The kit tray must become the kit and stay in its box: no relaxed reason or count says
    so (kitcomp.planning.reasons finds none), ENHSP's search proves it."""
    stays = Literal(Atom("kittray-location-lbwekt", ("kit_tray_1", "empty_kit_tray_supply")))
    model = replace(a2b2c1, problem=replace(a2b2c1.problem, goal=tuple(
        sorted((*a2b2c1.problem.goal, stays), key=condition_key))))
    result = plan(model, formulation="faithful")
    assert result.status == "unsolvable", result.message
    assert result.message == "ENHSP: Problem unsolvable"
    # the default prunes (helpful actions), so a complete search confirmed it
    assert result.configuration == f"{ENHSP_DEFAULT}, then -h hadd -s gbfs"
    assert not result.steps and result.text() == ""
    # the lifted problem proves nothing: the faithful one is planned with its own preset
    lifted = plan(model)
    assert lifted.status == "unsolvable", lifted.message
    assert lifted.message == ("lifted: ENHSP: Problem unsolvable; "
                              "faithful: ENHSP: Problem unsolvable")
    assert lifted.configuration.endswith(f"then {ENHSP_DEFAULT}, then -h hadd -s gbfs (faithful)")


@needs_java
def test_unreachable_goal_found_before_search(tmp_path: Path, a2b2c1: Compiled) -> None:
    from kitcomp.pddl.emit import domain_text, problem_text

    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain.write_text(domain_text(a2b2c1))
    problem.write_text(problem_text(a2b2c1).replace(
        "    (endeffector-type-kit tray_gripper kit_a2b2c1)\n", ""))
    result = plan_pddl(domain, problem)
    assert result.status == "unsolvable"
    assert "Unsolvable by AIBR" in result.message
    # and why (kitcomp.planning.reasons, once the planner has said it)
    assert result.reason is not None
    assert ("; no plan exists: (kit-location-lbwk kit_a2b2c1 finished_kit_receiver) can never "
            "hold") in result.message
    assert "needs (endeffector-type-kit ?endeffector kit_a2b2c1), which no action" in (
        result.message)


@pytest.mark.slow
@needs_java
def test_timeout_is_not_unsolvable(tmp_path: Path) -> None:
    model = _generated(tmp_path, 5, 50, 6)  # 300 parts, 6 kits: minutes for ENHSP
    result = plan(model, timeout=1, formulation="faithful")
    assert result.status == "timeout", result.message
    assert result.times["plan"] < 10
    assert result.message.startswith("no plan within 1 s")


@pytest.mark.slow
@needs_java
def test_planner_crash_is_an_error(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    model = _generated(tmp_path, 5, 50, 2)
    monkeypatch.setenv("JAVA_TOOL_OPTIONS", "-Xmx8m")
    result = plan(model, timeout=60, formulation="faithful")
    assert result.status == "error"
    assert "OutOfMemoryError" in result.message


@needs_java
def test_configuration_flags_and_pddl_files(tmp_path: Path, a2b2c1: Compiled) -> None:
    domain, problem = kitcomp.write_pddl(a2b2c1, tmp_path)
    result = plan_pddl(domain, problem, configuration="-h hadd -s gbfs")
    assert result.status == "solved", result.message
    assert result.configuration == "-h hadd -s gbfs"
    _check_sensible(result.steps, {"kit_a2b2c1"})


# ---------------------------------------------------------------------------------------------
# the lifted formulation


@needs_java
def test_lifted_a2b2c1(a2b2c1: Compiled) -> None:
    result = plan(a2b2c1, formulation="lifted")
    assert result.status == "solved", result.message
    assert "lifted: 12 parts in 3 groups" in result.configuration
    assert {s.action for s in result.steps} == FIGURE_3_KINDS
    _check_sensible(result.steps, {"kit_a2b2c1"})
    assert validate(a2b2c1, result.steps) is None
    puts = [s.args[1] for s in result.steps if s.action == "put-part"]
    assert sorted(puts) == ["part_a_1", "part_a_2", "part_b_1", "part_b_2", "part_c_1"]


@pytest.mark.slow
@needs_java
def test_lifted_scales(tmp_path: Path) -> None:
    model = _generated(tmp_path, 5, 20, 5)  # 100 parts in 5 kits
    result = plan(model, formulation="lifted", timeout=60)
    assert result.status == "solved", result.message
    kits = {o.name for o in model.problem.objects if o.type == "Kit"}
    _check_sensible(result.steps, kits)
    put = [s.args[1] for s in result.steps if s.action == "put-part"]
    assert len(put) == len(set(put)) == 100
    assert validate(model, result.steps) is None
