"""Reasons where users see them: `kitcomp plan` says why in one line, --json carries the reason
as data, and a proven reason means the planner is not run."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from benchmarks.reasons import CAPACITY, big_slip, with_part_d
from click.testing import CliRunner

import kitcomp
from kitcomp.cli import main
from kitcomp.model.reason import Bound
from kitcomp.planning import plan

from .conftest import ROOT, needs_java
from .test_json_contract import validate

NIST = ROOT / "tests" / "data" / "nist"


@needs_java
def test_plan_says_why_in_one_line_and_as_data(runner: CliRunner, tmp_path: Path) -> None:
    cell = with_part_d(tmp_path / "cell")
    result = runner.invoke(main, ["plan", str(cell)])
    assert result.exit_code == 1 and result.stdout == ""
    line = result.stderr.splitlines()[-1]
    assert line.startswith("kitcomp: unsolvable: no plan exists: capacity-kit kit_a2b2c1 "
                           "part_d_tray is 6; quantity-kit kit_a2b2c1 part_d_tray can reach "
                           "at most 4: ")
    assert "(proven before planning; compile " in line
    result = runner.invoke(main, ["plan", str(cell), "--json", "-o", str(tmp_path / "out")])
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    validate(doc, "plan")
    assert doc["status"] == "unsolvable" and doc["times"]["plan"] == 0
    assert doc["reason"]["kind"] == "bound"
    assert (doc["reason"]["needed"], doc["reason"]["reachable"]) == (6, 4)
    assert doc["message"] == f"no plan exists: {doc['reason']['text']}"
    assert not (tmp_path / "out").exists()


@needs_java
def test_nists_problem_is_explained_as_data(runner: CliRunner) -> None:
    result = runner.invoke(main, ["plan", "--domain", str(NIST / "domain-fluents.pddl"),
                                  "--problem", str(NIST / "problem-fluents-a2b2c1.pddl"),
                                  "--json"])
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    validate(doc, "plan")
    reason = doc["reason"]
    assert (reason["kind"], reason["end"]) == ("unreachable", "absent")
    assert reason["chain"][-1] == {"action": "take-part",
                                   "needs": "(partstray-has-part ?partstray ?part)",
                                   "others": []}


@needs_java
def test_a_solved_plan_carries_no_reason(runner: CliRunner, tmp_path: Path) -> None:
    cell = with_part_d(tmp_path / "cell", 4, 2)
    result = runner.invoke(main, ["plan", str(cell), "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["status"] == "solved" and doc["reason"] is None
    assert doc["times"]["explain"] < doc["times"]["plan"] + 1


@needs_java
def test_a_proven_reason_skips_the_planner(example_copy: Path) -> None:
    """A kit design asking 9 parts C where the tray holds 4: ENHSP took seconds to prove it
    (searching every state); the count proves it before any search."""
    init = example_copy / "init.owl"
    text, n = re.subn(CAPACITY.format(kit="kit_a2b2c1", tray="part_c_tray"), r"\g<1>9<",
                      init.read_text(encoding="utf-8"))
    assert n == 1
    init.write_text(text, encoding="utf-8")
    for formulation in ("lifted", "faithful"):
        result = plan(kitcomp.load(example_copy), formulation=formulation)  # type: ignore
        assert result.status == "unsolvable" and isinstance(result.reason, Bound)
        assert result.message.startswith("no plan exists: capacity-kit kit_a2b2c1 part_c_tray "
                                         "is 9; quantity-kit kit_a2b2c1 part_c_tray can reach "
                                         "at most 4")
        assert result.times["plan"] == 0 and result.configuration == ""


@pytest.mark.slow
def test_the_slip_in_a_2000_part_order_is_explained(tmp_path: Path) -> None:
    """40 kits of 50 parts, each tray holding what the kits need: one kit asking one part more
    asks 201 of a tray that holds 200 (benchmarks/reasons.py times the 10,000-part order)."""
    cell = big_slip(tmp_path / "big", kits=40)
    from kitcomp.planning.reasons import explain_unsolvable

    reason = explain_unsolvable(kitcomp.load(cell))
    assert isinstance(reason, Bound)
    assert (reason.needed, reason.reachable, len(reason.goals)) == (201, 200, 40)
    assert reason.text().startswith("capacity-kit ?kit part_c_tray asks 201 in all over 40 "
                                    "Kits (5 each, 6 for kit_a5b5c5d5e5f5g5h5i5j5_7)")
