"""`kitcomp plan` as a script sees it: the plan on stdout, one status line, four exit codes."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import EXAMPLE, needs_java


@needs_java
def test_a2b2c1_plan_as_in_figure_3(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(main, ["plan", str(EXAMPLE), "-o", str(tmp_path), "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["status"] == "solved"
    assert set(doc["times"]) >= {"compile", "plan", "total"}
    actions = [s["action"] for s in doc["plan"]]
    assert actions[0] == "attach-eff" and actions[-1] == "put-kit"
    assert doc["plan"][-1]["args"] == ["robot_1", "kit_a2b2c1", "finished_kit_receiver"]
    lines = (tmp_path / "plan.txt").read_text().splitlines()
    assert lines[0] == "1 (attach-eff robot_1 tray_gripper tray_gripper_holder)"
    assert (tmp_path / "domain.pddl").exists() and (tmp_path / "plan.json").exists()
    assert "solved: 25 steps, validated" in result.stderr


@needs_java
def test_unsolvable_exits_1(runner: CliRunner, example_copy: Path) -> None:
    init = example_copy / "init.owl"
    text, n = re.subn(r'(init\.capacity-kit\.kit_a2b2c1\.part_c_tray"/>'
                      r'<Literal[^>]*>)1(</Literal>)', r"\g<1>9\2", init.read_text())
    assert n == 1
    init.write_text(text)
    result = runner.invoke(main, ["plan", str(example_copy), "--formulation", "faithful"])
    assert result.exit_code == 1
    assert result.stdout == ""
    assert "unsolvable" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.slow
@needs_java
def test_timeout_exits_4(runner: CliRunner, tmp_path: Path) -> None:
    cell = tmp_path / "cell"
    runner.invoke(main, ["generate", "--parts-types", "5", "--parts-per-kit", "50", "--kits", "6",
                         "-o", str(cell)])
    result = runner.invoke(main, ["plan", str(cell), "--formulation", "faithful",
                                  "--timeout", "1"])
    assert result.exit_code == 4
    assert "timeout" in result.stderr and "unsolvable" not in result.stderr


def test_missing_java_is_a_planner_error(runner: CliRunner) -> None:
    """No Java is no bad input: exit 5, the planner-error status (README's exit table), with a
    JSON error of kind "planning"."""
    result = runner.invoke(main, ["plan", str(EXAMPLE)], env={"PATH": "/nonexistent"})
    assert result.exit_code == 5
    assert "Java" in result.stderr and "install" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    result = runner.invoke(main, ["plan", str(EXAMPLE), "--json"], env={"PATH": "/nonexistent"})
    assert result.exit_code == 5
    assert json.loads(result.stdout)["error"]["kind"] == "planning"


@pytest.mark.parametrize("option", [["--formulation", "faithful"], ["--strategy", "whole"],
                                    ["--explain-init"], ["--trust", "geometry"]])
def test_domain_and_problem_refuse_the_options_of_a_cell(runner: CliRunner, tmp_path: Path,
                                                         option: list[str]) -> None:
    assert runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path)]).exit_code == 0
    result = runner.invoke(main, ["plan", "--domain", str(tmp_path / "domain.pddl"),
                                  "--problem", str(tmp_path / "problem.pddl"), *option])
    assert result.exit_code == 2
    assert result.stderr == (f"kitcomp: {option[0]}: for a cell's ontology files, not for "
                             "--domain and --problem\n")
    assert result.stdout == ""


def _planned(monkeypatch: pytest.MonkeyPatch, result: object) -> None:
    """Planning gives `result` (the planner's outcome, without running it)."""
    from kitcomp import planning

    monkeypatch.setattr(planning, "plan", lambda *args, **kwargs: result)


@pytest.mark.parametrize("status", ["timeout", "unsolvable", "error"])
def test_an_unsolved_plan_leaves_the_earlier_output_alone(runner: CliRunner, tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch,
                                                          status: str) -> None:
    from kitcomp.model.plan import PlanResult

    out = tmp_path / "out"
    out.mkdir()
    (out / "plan.txt").write_text("1 (attach-eff robot_1 tray_gripper tray_gripper_holder)\n")
    _planned(monkeypatch, PlanResult(status, planner="enhsp", message="no plan"))  # type: ignore[arg-type]
    result = runner.invoke(main, ["plan", str(EXAMPLE), "-o", str(out)])
    assert result.exit_code == {"timeout": 4, "unsolvable": 1, "error": 5}[status]
    assert (out / "plan.txt").read_text().startswith("1 (attach-eff robot_1")
    assert sorted(p.name for p in out.iterdir()) == ["plan.txt"]


def test_a_per_kit_fallback_is_summed_up_in_one_line(runner: CliRunner,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    from kitcomp.model.plan import PlanResult, PlanStep

    _planned(monkeypatch, PlanResult(
        "solved", (PlanStep("attach-eff", ("robot_1", "tray_gripper", "tray_gripper_holder")),),
        planner="enhsp", validator="kitcomp", strategy="whole",
        message="per-kit: the sub-problem of kit_2 (2 of 3) has no plan; whole: 1 step"))
    result = runner.invoke(main, ["plan", str(EXAMPLE)])
    assert result.exit_code == 0, result.stderr
    (line,) = result.stderr.splitlines()
    assert line.startswith("kitcomp: solved: 1 steps, validated by kitcomp; per-kit: the "
                           "sub-problem of kit_2 (2 of 3) has no plan; whole: 1 step (enhsp")


def test_plan_json_under_out_says_why_each_step_is_there(runner: CliRunner,
                                                         tmp_path: Path) -> None:
    """`plan -o OUT --json --explain-steps`: OUT/plan.json is the document printed, `why`
    included, whether or not --json is given."""
    for json_flag in (["--json"], []):
        out = tmp_path / f"out{len(json_flag)}"
        result = runner.invoke(main, ["plan", str(EXAMPLE), "-o", str(out), "--explain-steps",
                                      *json_flag])
        assert result.exit_code == 0, result.stderr
        doc = json.loads((out / "plan.json").read_text(encoding="utf-8"))
        assert [w["step"] for w in doc["why"]] == list(range(1, len(doc["plan"]) + 1))
        if json_flag:
            assert json.loads(result.stdout) == doc
