"""The problem from geometry, as the seed intends: NIST's init and goal files hold only objects,
poses, shapes and SKUs; kitcomp derives the init's facts, the numbers and the goal, and plans."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.errors import ModelError
from kitcomp.model import Atom, Comparison, Compiled, FunctionTerm, Literal
from kitcomp.model.derivation import Origin
from kitcomp.perception.cell import load_cell

from .conftest import ROOT, needs_java

NIST = ROOT / "tests" / "data" / "nist"
SOAP = [NIST / "soapClasses.owl", NIST / "soapInstances.owl",
        NIST / "kittingWorkstationClasses.owl"]
INIT, GOAL = NIST / "kittingInstancesInit1.owl", NIST / "kittingInstancesGoal1.owl"
CELL = [*map(str, SOAP), "--init", str(INIT), "--goal", str(GOAL)]


@pytest.fixture(scope="module")
def derived() -> tuple[Compiled, tuple[Origin, ...]]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cell = load_cell(None, SOAP, INIT, GOAL)
    return cell.compiled, cell.provenance.origins


def test_the_objects_come_from_both_files(derived: tuple[Compiled, tuple[Origin, ...]]) -> None:
    problem = derived[0].problem
    types = problem.type_map()
    assert types["kit_1"] == "Kit"  # only the goal file has the kit to build
    assert types["part_gripper"] == "EndEffector"  # a VacuumEffectorSingleCup
    assert types["stock_keeping_unit_part_a"] == "StockKeepingUnit"
    assert "part_a_1_pose" not in types and "kitting_workstation_1" not in types


def test_the_init_facts_come_from_the_geometry_and_the_instances(
        derived: tuple[Compiled, tuple[Origin, ...]]) -> None:
    init = set(derived[0].problem.init)
    for fact in [  # from the geometry, through NIST's own spatial definitions
        ("part-has-physicalLocation-refObject-partsTray", "part_a_1", "part_a_tray"),
        ("partsVessel-has-part", "part_c_tray", "part_c_1"),
        ("kitTray-has-physicalLocation-refObject-lbwekt", "kit_tray_1", "empty_kit_tray_supply"),
        ("robot-has-endEffector", "robot_1", "tray_gripper"),
        ("endEffectorHolder-has-endEffector", "part_gripper_holder", "part_gripper"),
        ("workTable-has-no-objectOnTable", "work_table_1"),
        # from the instances, by the rules
        ("part-has-skuObject-sku", "part_b_1", "stock_keeping_unit_part_b"),
        ("endEffector-is-for-partSKU", "part_gripper", "stock_keeping_unit_part_c"),
        ("endEffector-is-for-kitTraySKU", "tray_gripper", "stock_keeping_unit_kit_tray"),
        ("kit-has-kitTray", "kit_1", "kit_tray_1"),
    ]:
        assert Atom(fact[0], fact[1:]) in init, fact
    assert Atom("robot-has-no-endEffector", ("robot_1",)) not in init
    assert not any(a.predicate in ("kit-exists", "part-is-found") for a in init)


def test_the_numbers_are_counted_and_read(derived: tuple[Compiled, tuple[Origin, ...]]) -> None:
    values = {(t.function, t.args): v for t, v in derived[0].problem.values}
    assert values[("quantity-of-parts-in-partstray", ("part_a_tray",))] == 2
    assert values[("quantity-of-parts-in-partstray", ("part_b_tray",))] == 1
    assert values[("capacity-of-parts-in-kit", ("stock_keeping_unit_part_a", "kit_1"))] == 2
    assert values[("capacity-of-parts-in-kit", ("stock_keeping_unit_part_c", "kit_1"))] == 1
    assert values[("final-quantity-of-parts-in-kit", ("kit_1",))] == 4
    assert values[("capacity-of-kits-in-lbwk", ("finished_kit_receiver",))] == 12
    assert values[("quantity-of-kittrays-in-lbwekt", ("empty_kit_tray_supply",))] == 1
    assert values[("part-found-flag", ())] == 1


def test_the_goal_is_what_the_goal_geometry_adds_and_the_kits_design(
        derived: tuple[Compiled, tuple[Origin, ...]]) -> None:
    goal = set(derived[0].problem.goal)
    assert Literal(Atom("kit-has-physicalLocation-refObject-lbwk",
                        ("kit_1", "finished_kit_receiver"))) in goal
    in_kit = {g for g in goal if isinstance(g, Literal)
              and g.atom.predicate == "part-has-physicalLocation-refObject-kit"}
    assert {g.atom.args[0] for g in in_kit} == {"part_a_1", "part_a_2", "part_b_1", "part_c_1"}
    sku = "stock_keeping_unit_part_b"
    assert Comparison("=", FunctionTerm("quantity-of-parts-in-kit", (sku, "kit_1")),
                      FunctionTerm("capacity-of-parts-in-kit", (sku, "kit_1"))) in goal
    assert len([g for g in goal if isinstance(g, Comparison)]) == 3  # a2 b1 c1


def test_every_derived_item_says_where_it_came_from(
        derived: tuple[Compiled, tuple[Origin, ...]]) -> None:
    problem, origins = derived[0].problem, derived[1]
    assert len(origins) == len(problem.init) + len(problem.values) + len(problem.goal)
    said = {o.item: o.source for o in origins}
    assert said["(partsVessel-has-part part_a_tray part_a_1)"].startswith(
        f"geometry of {INIT}")
    assert said["(kit-has-kitTray kit_1 kit_tray_1)"] == (
        "rule, nist-kitting.rules line 20: kit-has-kitTray(?k, ?t) :- goal:hasKit_KitTray(?k, ?t) "
        "(with ?k = kit_1, ?t = kit_tray_1)")
    assert said["(= (part-found-flag) 1)"].startswith("rule, nist-kitting.rules line")


def test_compile_explains_the_init_and_writes_the_problem(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["compile", *CELL, "-o", str(tmp_path), "--explain-init",
                                       "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["problem"]["goal"] == 9
    assert {"item": "(= (quantity-of-parts-in-partstray part_a_tray) 2)",
            "source": "rule, nist-kitting.rules line 24: counted 2: "
                      "quantity-of-parts-in-partstray(?t) = count ?p :- "
                      "partsVessel-has-part(?t, ?p)"} in doc["derived"]
    text = (tmp_path / "problem.pddl").read_text(encoding="utf-8")
    assert "(= (capacity-of-parts-in-kit stock_keeping_unit_part_a kit_1) 2)" in text


@needs_java
def test_plan_on_nists_own_files_is_solved_and_validated() -> None:
    result = CliRunner().invoke(main, ["plan", *CELL])
    assert result.exit_code == 0, result.output
    steps = result.stdout.splitlines()
    assert steps[-1].endswith("(place-kit robot_1 kit_1 tray_gripper finished_kit_receiver)")
    assert sum("(place-part robot_1 " in s for s in steps) == 4
    assert "solved:" in result.stderr and "validated" in result.stderr


def _rules(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "my.rules"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_rule_file_kitcomp_cannot_read_names_its_line(tmp_path: Path) -> None:
    from kitcomp.loaders.rules import read_rules

    path = _rules(tmp_path, "# a comment\npart-found-flag() = 1\n\nkit-exists(?k) :- \n")
    with pytest.raises(ModelError) as error:
        read_rules(path)
    assert error.value.message() == f"{path}: line 4: an empty body: kit-exists(?k) :-"


def test_a_rule_file_that_is_not_utf8_is_refused_not_damaged(tmp_path: Path) -> None:
    from kitcomp.errors import LoadError
    from kitcomp.loaders.rules import read_rules

    path = tmp_path / "my.rules"
    path.write_bytes("# Pièce\npart-found-flag() = 1\n".encode("latin-1"))
    with pytest.raises(LoadError) as error:
        read_rules(path)
    assert error.value.message() == f"{path}: not UTF-8 text (byte 4)"


def test_a_rule_file_with_a_byte_order_mark_is_read(tmp_path: Path) -> None:
    from kitcomp.loaders.rules import read_rules

    path = tmp_path / "my.rules"
    path.write_bytes("part-found-flag() = 1\n".encode("utf-8-sig"))
    assert len(read_rules(path)) == 1


def test_a_goal_with_nothing_to_achieve_is_refused(tmp_path: Path) -> None:
    from dataclasses import replace

    from kitcomp.loaders import read_cell_files
    from kitcomp.perception.cell import derive_problem

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        files = read_cell_files(None, SOAP, INIT, INIT)
    assert files.stated is None
    no_goal_rules = tuple(r for r in files.rules if r.kind != "goal")
    with pytest.raises(ModelError, match="nothing to achieve"):
        derive_problem(replace(files, rules=no_goal_rules))
