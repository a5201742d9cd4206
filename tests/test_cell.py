"""One cell, one knowledge base: a2b2c1's init file holds its geometry, and a part type added to
it alone plans, compiles to CRCL and runs on the twin."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from benchmarks.variants import with_part_type_d
from click.testing import CliRunner

from kitcomp import load_cell
from kitcomp.cli import main
from kitcomp.loaders.scene import read_any_scene, read_scene

from .conftest import EXAMPLE, ROOT, needs_java

CRCL_SCHEMA = ROOT / "schemas" / "crcl" / "CRCLProgramInstance.xsd"  # NIST's, shipped
INITIAL = EXAMPLE / "scenes" / "00-initial.json"


def test_the_init_files_geometry_is_the_initial_scene(tmp_path: Path) -> None:
    out = tmp_path / "scene.json"
    result = CliRunner().invoke(main, ["convert", str(EXAMPLE / "init.owl"), "--to", "scene",
                                       "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    converted = read_scene(out)
    shipped = read_scene(INITIAL)
    assert converted.tolerance == shipped.tolerance
    assert sorted(converted.names) == sorted(shipped.names)
    for o in shipped.objects:
        c = converted.get(o.name)
        assert (c.cls, c.ref, c.shape) == (o.cls, o.ref, o.shape), o.name
        for a, b in zip(sum(c.transform, ()), sum(o.transform, ()), strict=True):
            assert abs(a - b) <= 1e-9, o.name
        assert max(abs(a - b) for a, b in zip(c.lo + c.hi, o.lo + o.hi, strict=True)) <= 1e-9


def test_the_xml_twin_of_the_init_file_has_the_same_geometry() -> None:
    owl, _ = read_any_scene(EXAMPLE / "init.owl")
    cell = load_cell(EXAMPLE / "xml")
    assert cell.scene is not None
    assert sorted((o.name, o.cls, o.lo, o.hi) for o in cell.scene.objects) == \
        sorted((o.name, o.cls, o.lo, o.hi) for o in owl.objects)


def test_the_cell_knows_its_kit_design_and_what_its_robot_can_do() -> None:
    cell = load_cell(EXAMPLE)
    design = cell.kitting.design_of("kit_a2b2c1")
    assert design is not None and design.tray_sku == "sku_kit_tray"
    assert sorted(s.sku for s in design.slots) == ["sku_part_a", "sku_part_a", "sku_part_b",
                                                   "sku_part_b", "sku_part_c"]
    assert cell.kitting.sku_of("part_c_3") == "sku_part_c"
    kinds = {k.name: k.operation for k in cell.knowledge.repertoire.kinds}
    assert kinds["dwell"] == "wait" and kinds["signal"] == "signal"
    assert cell.knowledge.is_container("Kit") and not cell.knowledge.is_container("WorkTable")
    assert cell.provenance.init.endswith("init.owl")


@pytest.fixture
def cell_with_d(tmp_path: Path) -> Path:
    return with_part_type_d(tmp_path / "a2b2c1d")


def test_part_type_d_added_to_the_init_file_alone_is_in_the_problem(cell_with_d: Path) -> None:
    problem = load_cell(cell_with_d).problem
    init = {a.text() for a in problem.init}
    assert {"(part-location-partstray part_d_1 part_d_tray)", "(origin-part part_d_2 part_d_tray)",
            "(endeffector-type-part part_gripper part_d_1)",
            "(partstray-not-empty part_d_tray)"} <= init
    values = {t.text(): v for t, v in problem.values}
    assert values["(capacity-kit kit_a2b2c1 part_d_tray)"] == 1
    assert values["(quantity-partstray part_d_tray)"] == 2
    assert values["(quantity-kit kit_a2b2c1 part_d_tray)"] == 0
    goal = {g.text() for g in problem.goal}
    assert "(= (quantity-kit kit_a2b2c1 part_d_tray) (capacity-kit kit_a2b2c1 part_d_tray))" \
        in goal


@needs_java
def test_part_type_d_plans_compiles_to_crcl_and_monitors(cell_with_d: Path,
                                                         tmp_path: Path) -> None:
    runner = CliRunner()
    out = tmp_path / "p"
    planned = runner.invoke(main, ["plan", str(cell_with_d), "-o", str(out), "-q"])
    assert planned.exit_code == 0, planned.stderr
    text = (out / "plan.txt").read_text()
    assert "(put-part robot_1 part_d_" in text
    program = tmp_path / "program.xml"
    compiled = runner.invoke(main, ["commands", str(out / "plan.txt"), "--cell", str(cell_with_d),
                                    "--schema", str(CRCL_SCHEMA), "-o", str(program)])
    assert compiled.exit_code == 0, compiled.stderr
    assert "valid against the schema" in compiled.stdout
    monitored = runner.invoke(main, ["monitor", str(cell_with_d), "--twin", "--plan",
                                     str(out / "plan.txt"), "-o", str(tmp_path / "m"), "--json"])
    assert monitored.exit_code == 0, monitored.stdout[-2000:] + monitored.stderr
    report = json.loads(monitored.stdout)
    assert report["status"] == "goal-reached"
    assert all(g["holds"] for g in report["goal"])


def test_a_part_without_geometry_that_a_step_moves_is_named_with_its_file(
        example_copy: Path, tmp_path: Path) -> None:
    init = example_copy / "init.owl"
    text = init.read_text(encoding="utf-8")
    located = next(line for line in text.splitlines(keepends=True)
                   if "hasSolidObject_PrimaryLocation" in line and "cell:part_a_1\"" in line)
    init.write_text(text.replace(located, ""), encoding="utf-8")  # part_a_1 has no pose now
    plan = tmp_path / "plan.txt"
    plan.write_text("1 (attach-eff robot_1 part_gripper part_gripper_holder)\n"
                    "2 (look-for-part robot_1 part_a_1 part_a_tray part_gripper)\n"
                    "3 (take-part robot_1 part_a_1 part_a_tray part_gripper work_table_1 "
                    "kit_a2b2c1)\n")
    result = CliRunner().invoke(main, ["commands", str(plan), "--cell", str(example_copy),
                                       "-o", str(tmp_path / "program.xml")])
    assert result.exit_code == 2
    assert result.stderr == (
        f"kitcomp: {init}: step 3 (take-part robot_1 part_a_1 part_a_tray part_gripper "
        "work_table_1 kit_a2b2c1): part_a_1 has no geometry in this cell (no pose and shape), "
        "so the robot cannot be sent to it\n")
    assert not (tmp_path / "program.xml").exists()
