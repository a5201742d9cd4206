"""`kitcomp plan` as a script sees it: the plan on stdout, one status line, four exit codes."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import EXAMPLE

needs_java = pytest.mark.skipif(shutil.which("java") is None, reason="ENHSP needs Java 17+")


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


@needs_java
def test_timeout_exits_4(runner: CliRunner, tmp_path: Path) -> None:
    cell = tmp_path / "cell"
    runner.invoke(main, ["generate", "--parts-types", "5", "--parts-per-kit", "50", "--kits", "6",
                         "-o", str(cell)])
    result = runner.invoke(main, ["plan", str(cell), "--formulation", "faithful",
                                  "--timeout", "1"])
    assert result.exit_code == 4
    assert "timeout" in result.stderr and "unsolvable" not in result.stderr


def test_missing_java_exits_2(runner: CliRunner) -> None:
    result = runner.invoke(main, ["plan", str(EXAMPLE)], env={"PATH": "/nonexistent"})
    assert result.exit_code == 2
    assert "Java" in result.stderr and "install" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
