"""PDDL a user gives (`plan --domain D --problem P`): read by kitcomp's reader against its own
domain before any planner runs, so what it uses without declaring is bad input (exit 2, the
file and the line), never a planner error or an "unsolvable"; legal PDDL in any letter case is
planned; configurations are refused before a planner runs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from .conftest import EXAMPLE, needs_java
from .refusals import invoke, nothing_in, refused


@pytest.fixture
def pddl(tmp_path: Path) -> tuple[Path, Path]:
    out = tmp_path / "pddl"
    assert invoke(["compile", EXAMPLE, "-o", out]).exit_code == 0
    return out / "domain.pddl", out / "problem.pddl"


def _changed(path: Path, old: str, new: str, tmp_path: Path) -> tuple[Path, int]:
    """A copy of `path` with `old` replaced by `new`, and the line of the last line of `new`
    that is not in `old`."""
    text = path.read_text(encoding="utf-8")
    assert old in text, old
    changed = text.replace(old, new, 1)
    copy = tmp_path / f"changed-{path.name}"
    copy.write_text(changed, encoding="utf-8")
    added = [ln for ln in new.splitlines() if ln not in old.splitlines()][-1]
    return copy, changed[:changed.index(added)].count("\n") + 1


@pytest.mark.parametrize(("old", "new", "said"), [
    ("(:goal (and\n", "(:goal (and\n    (banana kit_a2b2c1)\n",
     "goal condition (banana kit_a2b2c1) uses predicate banana, which the domain does not "
     "declare"),
    ("robot_1 - Robot", "robot_1 - Robott",
     "object robot_1 is of type Robott, which the domain does not declare"),
    ("(:init\n", "(:init\n    (robot-empty robot_9)\n",
     "init fact (robot-empty robot_9) names robot_9, which is not an object of the problem"),
    ("(:init\n", "(:init\n    (robot-empty robot_1 robot_1)\n",
     "uses predicate robot-empty with 2 arguments; it takes 1"),
])
def test_what_a_problem_does_not_declare_is_bad_input(pddl: tuple[Path, Path], tmp_path: Path,
                                                      old: str, new: str, said: str) -> None:
    domain, problem = pddl
    bad, line = _changed(problem, old, new, tmp_path)
    for validator in ("kitcomp", "unified-planning"):
        result = invoke(["plan", "--domain", domain, "--problem", bad, "--validator", validator,
                         "-o", tmp_path / "out"])
        refused(result, bad, f"line {line}", (said,))
        nothing_in(tmp_path / "out")


def test_a_problem_without_objects_names_what_it_uses(pddl: tuple[Path, Path],
                                                      tmp_path: Path) -> None:
    domain, problem = pddl
    text = problem.read_text(encoding="utf-8")
    start = text.index("  (:objects")
    bad = tmp_path / "no-objects.pddl"
    bad.write_text(text[:start] + text[text.index("  (:init"):], encoding="utf-8")
    result = invoke(["plan", "--domain", domain, "--problem", bad])
    line = refused(result, bad, None, ("which is not an object of the problem (it has no "
                                       ":objects)",))
    assert re.search(r": line \d+: init fact", line)


def test_a_domain_action_over_an_undeclared_predicate_is_bad_input(
        pddl: tuple[Path, Path], tmp_path: Path) -> None:
    domain, problem = pddl
    bad, line = _changed(domain, "(robot-empty ?robot)", "(robot-empty-ish ?robot)",
                         tmp_path)
    refused(invoke(["plan", "--domain", bad, "--problem", problem]), bad, f"line {line}",
            ("uses predicate robot-empty-ish, which the domain does not declare",))


@pytest.mark.parametrize(("written", "said"), [
    ("9" * 400, "beyond the largest number a planner holds"),
    # the reader took it as a double (0.30000000000000004), not as written
    ("0.30000000000000005", "has more digits than a planner's numbers hold"),
    ("9" * 5000, "beyond the largest number a planner holds"),
])
def test_a_number_no_planner_holds_is_bad_input(pddl: tuple[Path, Path], written: str,
                                                said: str, tmp_path: Path) -> None:
    domain, problem = pddl
    text = problem.read_text(encoding="utf-8")
    found = re.search(r"\(= \(capacity-kit [^)]*\) (\d+)\)", text)
    assert found
    bad = tmp_path / "huge.pddl"
    bad.write_text(text[:found.start(1)] + written + text[found.end(1):], encoding="utf-8")
    result = invoke(["plan", "--domain", domain, "--problem", bad])
    refused(result, bad, f"line {text[:found.start(1)].count(chr(10)) + 1}", (said,))



@needs_java
def test_upper_case_pddl_is_pddl(pddl: tuple[Path, Path], tmp_path: Path) -> None:
    domain, problem = pddl
    upper = {}
    for path in (domain, problem):
        text = path.read_text(encoding="utf-8")
        text = re.sub(r"\((define|domain|and|not|increase)\b", lambda m: f"({m[1].upper()}",
                      text)
        text = re.sub(r":[a-z-]+", lambda m: m[0].upper(), text)
        upper[path.name] = tmp_path / f"upper-{path.name}"
        upper[path.name].write_text(text, encoding="utf-8")
    assert "(DEFINE (DOMAIN" in upper["domain.pddl"].read_text(encoding="utf-8")
    result = invoke(["plan", "--domain", upper["domain.pddl"], "--problem",
                     upper["problem.pddl"], "--json"])
    assert result.exit_code == 0, result.stderr
    doc = json.loads(result.stdout)
    assert doc["status"] == "solved"
    assert doc["plan"][0] == {"action": "attach-eff",
                              "args": ["robot_1", "tray_gripper", "tray_gripper_holder"]}


@pytest.mark.parametrize(("configuration", "said"), [
    (["--configuration", "-h blah"], "-h takes aibr"),
    (["--configuration", "--bogus"], "--bogus: not an ENHSP flag kitcomp passes on"),
    (["--configuration", "-h"], "-h needs a value"),
    (["--configuration", "-planner sat-bogus"], "-planner takes sat-hmrp"),
    (["--configuration", "sat-bogus"], "unknown ENHSP configuration 'sat-bogus'"),
    (["--planner", "tamer"], "unknown planner 'tamer'"),
])
def test_a_bad_configuration_is_refused_before_the_planner_runs(
        pddl: tuple[Path, Path], configuration: list[str], said: str) -> None:
    domain, problem = pddl
    for args in (["plan", EXAMPLE], ["plan", "--domain", domain, "--problem", problem]):
        result = invoke([*args, *configuration])
        assert result.exit_code == 2, result.stderr
        assert result.stdout == ""
        (line,) = result.stderr.splitlines()
        assert said in line, line
