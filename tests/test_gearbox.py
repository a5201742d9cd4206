"""NIST's GearBox workstation (millimetres, SKUs with a box and an STL mesh; where the mesh
files are not there the boxes are used, with a warning) as the init of a plan with NIST's
SOAP, and a goal of kitcomp's in NIST's form: the workstation XML files, and their OWL twins
written by `kitcomp convert`, plan alike, compile to a valid CRCL program and reach the goal on
the twin."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import ROOT, needs_java

NIST = ROOT / "tests" / "data" / "nist"
GOAL = ROOT / "tests" / "data" / "gearbox" / "kittingInstancesGoalGearBox.xml"
SOAP = NIST / "soapInstances.owl"
CRCL_SCHEMA = ROOT / "schemas" / "crcl" / "CRCLProgramInstance.xsd"


def _write_meshes(init: Path) -> int:
    """An STL file (millimetres, as the workstation) for every SKU's ExternalShape of `init`,
    the solid its InternalShape describes; how many were written."""
    import trimesh
    from lxml import etree

    written = 0
    for sku in etree.parse(str(init)).iter("Sku"):
        external, internal = sku.find("ExternalShape"), sku.find("InternalShape")
        if external is None or internal is None:
            continue
        size = {e.tag: float(e.text or 0) for e in internal
                if e.tag in ("Length", "Width", "Height", "Diameter")}
        mesh = (trimesh.creation.cylinder(radius=size["Diameter"] / 2, height=size["Height"])
                if "Diameter" in size else
                trimesh.creation.box(extents=(size["Length"], size["Width"], size["Height"])))
        mesh.apply_translation((0, 0, size["Height"] / 2))
        target = init.parent / str(external.findtext("ModelFileName"))
        target.parent.mkdir(exist_ok=True)
        mesh.export(str(target))
        written += 1
    return written


def _cell(tmp: Path, form: str) -> tuple[Path, Path]:
    if form == "init1":
        return NIST / "kittingInstancesInit1.owl", NIST / "kittingInstancesGoal1.owl"
    for f in (NIST / "kittingInstancesInitGearBox.xml", NIST / "kittingWorkstation.xsd", GOAL):
        shutil.copy(f, tmp / f.name)
    init, goal = tmp / "kittingInstancesInitGearBox.xml", tmp / GOAL.name
    if form == "xml-meshes":
        assert _write_meshes(init) == 5  # two of GearBox's seven ExternalShapes are commented out
    if form in ("xml", "xml-meshes"):
        return init, goal
    owl = []
    for xml in (init, goal):
        out = xml.with_suffix(".owl")
        result = CliRunner().invoke(main, ["convert", str(xml), "-o", str(out), "-q"])
        assert result.exit_code == 0, result.stderr
        owl.append(out)
    return owl[0], owl[1]


def test_the_goal_file_is_a_workstation_whose_kit_holds_its_designs_parts(tmp_path: Path) -> None:
    out = tmp_path / "scene.json"
    result = CliRunner().invoke(main, ["convert", str(GOAL), "--to", "scene", "-o", str(out),
                                       "-q"])
    assert result.exit_code == 0, result.stderr
    objects = {o["name"]: o for o in json.loads(out.read_text())["objects"]}
    in_kit = sorted(n for n, o in objects.items() if o["pose"]["ref"] == "kit_GearBox_1")
    assert in_kit == ["GearBox_base_1", "GearBox_top_1", "kit_tray_1", "large_gear_1",
                      "medium_gear_1", "shaft_1", "shaft_2", "small_gear_1", "washer_1",
                      "washer_2", "washer_3", "washer_4"]


@needs_java
@pytest.mark.slow
@pytest.mark.parametrize(("form", "slots"), [("xml", 11), ("xml-meshes", 11), ("owl", 11),
                                             ("init1", 4)])
def test_nists_cells_plan_compile_to_crcl_and_reach_the_goal_on_the_twin(tmp_path: Path,
                                                                         form: str,
                                                                         slots: int) -> None:
    """GearBox in XML and in OWL, with its mesh files there (solids in millimetres, scaled) and
    not (the boxes), and NIST's Init1/Goal1."""
    init, goal = _cell(tmp_path, form)
    cell = [str(SOAP), "--init", str(init), "--goal", str(goal)]
    runner = CliRunner()
    out = tmp_path / "p"
    planned = runner.invoke(main, ["plan", *cell, "-o", str(out)])
    assert planned.exit_code == 0, planned.stderr
    if form in ("xml", "owl"):
        assert "not found; its InternalShape is used" in planned.stderr
    elif form == "xml-meshes":
        assert "mesh file" not in planned.stderr
    steps = (out / "plan.txt").read_text().splitlines()
    placed = [s for s in steps if "(place-part " in s]
    assert len(placed) == slots  # one part per slot of the kit design
    program = out / "program.xml"
    compiled = runner.invoke(main, ["commands", str(out / "plan.txt"), "--cell", *cell,
                                    "-o", str(program), "--schema", str(CRCL_SCHEMA)])
    assert compiled.exit_code == 0, compiled.stderr
    assert "valid against the schema" in compiled.stdout
    monitored = runner.invoke(main, ["monitor", *cell, "--twin", "--plan",
                                     str(out / "plan.txt"), "-o", str(tmp_path / "m"), "--json"])
    assert monitored.exit_code == 0, monitored.stdout[-2000:] + monitored.stderr
    report = json.loads(monitored.stdout)
    assert report["status"] == "goal-reached"
    assert report["goal"] and all(g["holds"] for g in report["goal"])
    # Every step holds on the twin as planned: CreateKit moves nothing, so the tray still on the
    # table after it is bookkeeping, not a failed effect that sends the monitor re-planning.
    failed = [(s["number"], s["action"]) for s in report["steps"]
              if not (s["pre"]["ok"] and s["post"]["ok"])]
    assert failed == [] and len(report["plans"]) == 1
