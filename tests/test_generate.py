"""kitcomp generate lays out a real workstation: every object posed and shaped, sizes that fit,
kit designs with their slots, and the problem derived from it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from kitcomp import load_cell
from kitcomp.cli import main
from kitcomp.geometry import RCC8, bounds_arrays, relations_between
from kitcomp.model.cell import Cell
from kitcomp.model.scene import WORLD, Scene
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import ROOT, needs_java

CRCL_SCHEMA = ROOT / "schemas" / "crcl" / "CRCLProgramInstance.xsd"  # NIST's, shipped
APART = (RCC8.DC, RCC8.EC)  # along one axis: the two do not share inside


def _cell(tmp_path: Path, types: int, per_kit: int, kits: int) -> Cell:
    folder = tmp_path / f"cell_{types}_{per_kit}_{kits}"
    write_cell(spec_for(types, per_kit, kits), folder)
    return load_cell(folder)


def _holders(scene: Scene, name: str) -> set[str]:
    """What `name` rests in or on: the objects its pose is relative to, and theirs."""
    found: set[str] = set()
    ref = scene.get(name).ref
    while ref != WORLD and ref not in found:
        found.add(ref)
        ref = scene.get(ref).ref
    return found


@pytest.mark.parametrize("size", [(1, 1, 1), (3, 6, 3), (5, 37, 4)])
def test_no_object_overlaps_another_unless_it_is_in_or_on_it(tmp_path: Path,
                                                              size: tuple[int, int, int]) -> None:
    scene = _cell(tmp_path, *size).scene
    assert scene is not None
    lo, hi = bounds_arrays(scene)
    codes = relations_between(lo, hi, lo, hi, scene.tolerance)
    # two objects share inside when no axis keeps them apart (DC or EC along it)
    shares = np.all(~np.isin(codes, [int(r) for r in APART]), axis=2)
    np.fill_diagonal(shares, False)
    held = {name: _holders(scene, name) for name in scene.names}
    bad = [(scene.names[i], scene.names[j]) for i, j in zip(*np.nonzero(shares), strict=True)
           if scene.names[j] not in held[scene.names[i]]
           and scene.names[i] not in held[scene.names[j]]]
    assert bad == []
    assert shares.any()  # parts are in their trays: the check sees containment


def test_the_workstation_has_every_role_and_a_slot_for_every_part(tmp_path: Path) -> None:
    cell = _cell(tmp_path, 3, 6, 3)
    scene = cell.scene
    assert scene is not None
    classes = {o.cls for o in scene.objects}
    assert {"WorkTable", "PartsTray", "Part", "KitTray", "Kit", "LargeBoxWithEmptyKitTrays",
            "LargeBoxWithKits", "EndEffectorChangingStation", "EndEffectorHolder", "Robot",
            "VacuumEffectorSingleCup", "VacuumEffectorMultiCup"} <= classes
    problem = cell.problem
    init = {a.text() for a in problem.init}
    assert sum(a.predicate == "part-location-partstray" for a in problem.init) == 18
    assert {"(kittray-location-lbwekt kit_tray_1 empty_kit_tray_supply)",
            "(endeffector-location-endeffectorholder part_gripper part_gripper_holder)",
            "(robot-with-no-endeffector robot_1)", "(worktable-empty work_table_1)"} <= init
    design = cell.kitting.design_of("kit_a2b2c2_1")
    assert design is not None and len(design.slots) == 6
    for order in cell.kitting.kits:
        tray = scene.get(order.tray)
        assert cell.kitting.design_of(order.kit) == design
        assert all(tray.lo[k] <= tray.hi[k] for k in range(3))


def test_a_generated_cell_derives_the_problem_its_files_once_stated(tmp_path: Path) -> None:
    """Counts, capacities and the goal of a generated cell, from its geometry and kit design."""
    problem = _cell(tmp_path, 2, 3, 2).problem
    values = {t.text(): v for t, v in problem.values}
    assert values["(capacity-kit kit_a2b1_1 part_a_tray)"] == 2
    assert values["(capacity-kit kit_a2b1_2 part_b_tray)"] == 1
    assert values["(quantity-partstray part_a_tray)"] == 4
    assert values["(quantity-kit kit_a2b1_2 part_a_tray)"] == 0
    assert len(problem.goal) == 2 + 2 * 2


@pytest.mark.slow
@needs_java
def test_a_generated_cell_plans_compiles_to_crcl_and_reaches_the_goal_on_the_twin(
        tmp_path: Path) -> None:
    runner = CliRunner()
    cell, plan = tmp_path / "g", tmp_path / "p"
    generated = runner.invoke(main, ["generate", "--parts-types", "3", "--parts-per-kit", "6",
                                     "--kits", "3", "-o", str(cell)])
    assert generated.exit_code == 0, generated.stderr
    planned = runner.invoke(main, ["plan", str(cell), "-o", str(plan), "-q"])
    assert planned.exit_code == 0, planned.stderr
    program = runner.invoke(main, ["commands", str(plan / "plan.txt"), "--cell", str(cell),
                                   "-o", str(plan / "program.xml"), "--schema",
                                   str(CRCL_SCHEMA)])
    assert program.exit_code == 0, program.stderr
    monitored = runner.invoke(main, ["monitor", str(cell), "--twin", "--plan",
                                     str(plan / "plan.txt"), "-o", str(tmp_path / "m"),
                                     "--json"])
    assert monitored.exit_code == 0, monitored.stdout[-1500:] + monitored.stderr
    report = json.loads(monitored.stdout)
    assert report["status"] == "goal-reached"
    assert len(report["plans"]) == 1  # every step checked out: no re-planning
