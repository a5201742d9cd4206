"""The emitter: golden files (reviewed against seed Figures 2, 4, 6), determinism, and parsers."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import kitcomp
from kitcomp.model import Compiled

from .conftest import EXAMPLE, ROOT

GOLDEN = ROOT / "tests" / "golden" / "a2b2c1"


@pytest.fixture(scope="module")
def model() -> Compiled:
    return kitcomp.load(EXAMPLE)


def test_domain_matches_reviewed_golden_file(model: Compiled) -> None:
    assert kitcomp.emit_domain(model) == (GOLDEN / "domain.pddl").read_text()


def test_problem_matches_reviewed_golden_file(model: Compiled) -> None:
    assert kitcomp.emit_problem(model) == (GOLDEN / "problem.pddl").read_text()


def test_lifted_model_matches_reviewed_golden_files(model: Compiled) -> None:
    from kitcomp.planning.lifted import abstraction

    lifted = abstraction(model).lifted
    golden = ROOT / "tests" / "golden" / "a2b2c1-lifted"
    assert kitcomp.emit_domain(lifted) == (golden / "domain.pddl").read_text()
    assert kitcomp.emit_problem(lifted) == (golden / "problem.pddl").read_text()


def test_a_count_no_member_can_be_in_has_no_value_unless_the_planner_needs_it(
        model: Compiled) -> None:
    from kitcomp.planning.lifted import abstraction

    left = dict(abstraction(model).lifted.problem.values)
    every = dict(abstraction(model, undefined=False).lifted.problem.values)
    assert set(left) < set(every)
    assert all(every[t] == 0 for t in set(every) - set(left))
    assert len(every) - len(left) == 24 + 6 + 6  # found and located, held, located
    assert all(t.args[1] == t.args[0].replace("_1", "_tray") for t in left
               if t.function == "count-part-location-partstray")


def test_output_is_byte_identical_across_loads(model: Compiled) -> None:
    again = kitcomp.load(EXAMPLE)
    assert kitcomp.emit_domain(again) == kitcomp.emit_domain(model)
    assert kitcomp.emit_problem(again) == kitcomp.emit_problem(model)


def _action(text: str, name: str) -> str:
    match = re.search(rf"\(:action {name}\n(.*?)\n\n", text + "\n\n", re.S)
    assert match, name
    return match.group(1)


def test_put_part_is_figure_4(model: Compiled) -> None:
    put_part = _action(kitcomp.emit_domain(model), "put-part")
    assert ":parameters (?robot - Robot ?part - Part ?kit - Kit ?worktable - WorkTable " \
           "?partstray - PartsTray)" in put_part
    assert "(< (quantity-kit ?kit ?partstray) (capacity-kit ?kit ?partstray))" in put_part
    assert "(increase (quantity-kit ?kit ?partstray) 1)" in put_part
    for line in ("(part-location-robot ?part ?robot)", "(robot-holds-part ?robot ?part)",
                 "(on-worktable-kit ?worktable ?kit)", "(origin-part ?part ?partstray)",
                 "(kit-location-worktable ?kit ?worktable)",
                 "(not (part-location-robot ?part ?robot))", "(part-not-searched)",
                 "(part-location-kit ?part ?kit)", "(robot-empty ?robot)"):
        assert line in put_part


def test_put_kit_tray_is_figure_2(model: Compiled) -> None:
    action = _action(kitcomp.emit_domain(model), "put-kit-tray")
    pre, eff = action.split(":effect")
    assert pre.count("\n      (") == 3
    assert eff.count("(not ") == 3
    assert "(on-worktable-kittray ?worktable ?kittray)" in eff


def test_goal_is_figure_6(model: Compiled) -> None:
    problem = kitcomp.emit_problem(model)
    goal = problem.split("(:goal", 1)[1]
    for tray in ("part_a_tray", "part_b_tray", "part_c_tray"):
        assert (f"(= (quantity-kit kit_a2b2c1 {tray}) (capacity-kit kit_a2b2c1 {tray}))"
                in goal)
    assert "(kit-location-lbwk kit_a2b2c1 finished_kit_receiver)" in goal
    assert "(= (capacity-kit kit_a2b2c1 part_a_tray) 2)" in problem
    assert "(= (quantity-partstray part_a_tray) 4)" in problem


def test_ten_actions_and_types_from_the_class_tree(model: Compiled) -> None:
    assert [a.name for a in model.domain.actions] == sorted([
        "attach-eff", "remove-eff", "take-kit-tray", "put-kit-tray", "create-kit",
        "look-for-part", "take-part", "put-part", "take-kit", "put-kit"])
    types = re.search(r"\(:types\n(.*?)\n  \)", kitcomp.emit_domain(model), re.S)
    assert types
    assert "WorkTable - BoxyObject" in types.group(1)
    assert "SolidObject - object" in types.group(1)


def test_types_are_declared_parents_first(model: Compiled) -> None:
    """A type is a child (declared) on an earlier line than the one where it is a parent."""
    types = re.search(r"\(:types\n(.*?)\n  \)", kitcomp.emit_domain(model), re.S)
    assert types
    declared = {"object"}
    for line in types.group(1).splitlines():
        children, parent = line.split(" - ")
        assert parent.strip() in declared, line
        declared.update(children.split())
    assert len(declared) == len(model.domain.types) + 1


def test_predicate_comments_come_from_rdfs_comment(model: Compiled) -> None:
    domain = kitcomp.emit_domain(model)
    expected = "    ; The Part is in the Kit.\n    (part-location-kit ?part - Part ?kit - Kit)"
    assert expected in domain


def test_unified_planning_reads_the_output(model: Compiled, tmp_path: Path) -> None:
    from unified_planning.io import PDDLReader

    domain, problem = kitcomp.write_pddl(model, tmp_path)
    parsed = PDDLReader().parse_problem(str(domain), str(problem))
    assert len(parsed.actions) == 10
    (goal,) = parsed.goals
    assert len(goal.args) == 4


def test_pddl_package_reads_the_output(model: Compiled, tmp_path: Path) -> None:
    import pddl

    domain, problem = kitcomp.write_pddl(model, tmp_path)
    assert len(pddl.parse_domain(domain).actions) == 10
    assert len(pddl.parse_problem(problem).objects) == len(model.problem.objects)
