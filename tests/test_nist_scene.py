"""NIST's workstation geometry read faithfully: units, tolerance, vacuum effectors, the robot's
tool volume, and the location types as evidence weighed against the geometry."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.errors import ModelError
from kitcomp.loaders import load_knowledge
from kitcomp.loaders.scene import parse_scene, read_any_scene
from kitcomp.model.scene import Scene
from kitcomp.perception.evaluate import Evaluator

from .conftest import ROOT

NIST = ROOT / "tests" / "data" / "nist"
GEARBOX = NIST / "kittingInstancesInitGearBox.xml"
ON_EDGE = 15  # the gears, bases and tops stand on edge, crossing their trays' floors


@pytest.fixture(scope="module")
def gearbox() -> Scene:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_any_scene(GEARBOX)[0]


def _parts(scene: Scene) -> list[tuple[str, str]]:
    return [(o.name, o.ref) for o in scene.objects if o.cls == "Part"]


def test_lengths_are_in_metres_and_the_tolerance_fits_the_thinnest_object(gearbox: Scene) -> None:
    washer = gearbox.get("washer_1")
    thickness = washer.hi[2] - washer.lo[2]
    assert thickness == pytest.approx(0.000343)
    assert gearbox.tolerance == pytest.approx(0.25 * thickness)


def test_a_vacuum_effector_is_its_cup_and_length_behind_its_tool_point(gearbox: Scene) -> None:
    gripper, holder = gearbox.get("part_gripper"), gearbox.get("part_gripper_holder")
    assert gripper.hi[0] - gripper.lo[0] == pytest.approx(0.040)  # CupDiameter 40 mm
    assert gripper.lo[2] == pytest.approx(holder.lo[2])            # its cup on the holder
    assert gripper.hi[2] - gripper.lo[2] == pytest.approx(0.025)  # Length 25 mm, above it


def test_a_robot_without_a_shape_is_a_flange_on_its_end_effector(gearbox: Scene) -> None:
    robot, tool = gearbox.get("robot_1"), gearbox.get("tray_gripper")
    assert robot.lo[2] == pytest.approx(tool.hi[2])
    assert robot.lo[0] <= tool.lo[0] and robot.hi[0] >= tool.hi[0]


@pytest.mark.parametrize("ontology", ["kitcomp", "nist"])
def test_every_part_is_in_the_tray_its_pose_is_given_in(gearbox: Scene, ontology: str) -> None:
    files = [] if ontology == "kitcomp" else [NIST / "soapInstances.owl"]
    predicate, holder = {
        "kitcomp": ("part-location-partstray", "endeffector-location-endeffectorholder"),
        "nist": ("part-has-physicalLocation-refObject-partsTray",
                 "endEffector-has-physicalLocation-refObject-endEffectorHolder")}[ontology]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ev = Evaluator(load_knowledge(files), gearbox)
    parts = _parts(gearbox)
    assert len(parts) == 33
    assert [p for p, tray in parts if not ev.holds(predicate, (p, tray))] == []
    assert ev.holds(holder, ("part_gripper", "part_gripper_holder"))
    assert not ev.holds(holder, ("part_gripper", "tray_gripper_holder"))


def test_the_geometry_alone_finds_the_flat_parts_and_says_which_disagree(gearbox: Scene) -> None:
    ev = Evaluator(load_knowledge(), gearbox, "geometry")
    in_tray = [p for p, tray in _parts(gearbox) if ev.holds("part-location-partstray", (p, tray))]
    assert len(in_tray) == 33 - ON_EDGE
    assert all(p.startswith(("washer_", "shaft_")) for p in in_tray)
    disagreeing = {gearbox.names[d.a] for d in ev.disagreements()}
    assert len(disagreeing) == ON_EDGE and disagreeing.isdisjoint(in_tray)


def _run(*args: str) -> tuple[int, list[str], list[str]]:
    result = CliRunner().invoke(main, list(args))
    return result.exit_code, result.stdout.splitlines(), result.stderr.splitlines()


def test_check_predicates_lists_every_part_in_its_tray_with_a_warning_per_disagreement() -> None:
    code, out, err = _run("check-predicates", str(GEARBOX), "-v")  # -v: each warning
    assert code == 0
    assert sum(line.startswith("(part-location-partstray ") for line in out) == 33
    assert "(endeffector-location-endeffectorholder part_gripper part_gripper_holder)" in out
    declared = [ln for ln in err if "declared in" in ln]
    assert len(declared) == ON_EDGE
    assert declared[0] == (f"kitcomp: warning: {GEARBOX}: GearBox_base_1 is declared in "
                           "GearBox_base_tray by its location, but its geometry is not (RestsIn "
                           "nor ContainedIn nor PartiallyIn holds); the declaration wins")
    _, _, grouped = _run("check-predicates", str(GEARBOX))  # without -v: one line, counted
    assert [ln for ln in grouped if "declared in" in ln] == [
        f"{declared[0]} (and {ON_EDGE - 1} more like it; -v shows each)"]


def test_trust_geometry_lets_the_geometry_win() -> None:
    code, out, err = _run("check-predicates", str(GEARBOX), "--trust", "geometry", "-v")
    assert code == 0
    assert sum(line.startswith("(part-location-partstray ") for line in out) == 33 - ON_EDGE
    assert sum("the geometry wins" in ln for ln in err) == ON_EDGE


def test_explain_names_the_declaration_and_the_geometry() -> None:
    args = ["check-predicates", str(GEARBOX), "--predicate",
            "part-location-partstray large_gear_1 large_gear_tray", "--explain"]
    code, out, _ = _run(*args)
    assert code == 0
    text = "\n".join(out)
    assert ("RestsIn(large_gear_1, large_gear_tray): declared In large_gear_tray by the file; "
            "the geometry says no; the file wins") in text
    assert "NO  InContactWith" in text
    code, out, _ = _run(*args, "--trust", "geometry")
    assert code == 1
    assert "the geometry wins" in "\n".join(out)


def _json_scene(declared: list[dict[str, str]]) -> str:
    box = {"box": {"length": 0.2, "width": 0.2, "height": 0.05}}
    pose = {"point": [0, 0, 0.5], "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]}
    return json.dumps({"objects": [
        {"name": "tray", "class": "PartsTray", "pose": {"ref": "world", **pose}, "shape": box},
        {"name": "part", "class": "Part", "pose": {"ref": "world", **pose},
         "shape": {"cylinder": {"radius": 0.02, "height": 0.03, "base": 1.0}},
         "declared": declared},
    ]})


def test_a_json_scene_may_declare_too(tmp_path: Path) -> None:
    scene = parse_scene(_json_scene([{"relation": "In", "ref": "tray"}]))
    part = scene.get("part")
    assert part.lo[2] == pytest.approx(1.5)  # its base 1 m up its own Z axis
    ev = Evaluator(load_knowledge(), scene)
    assert ev.holds("part-location-partstray", ("part", "tray"))
    assert not Evaluator(load_knowledge(), scene, "geometry").holds(
        "part-location-partstray", ("part", "tray"))


def test_a_declaration_of_an_unknown_object_is_refused() -> None:
    with pytest.raises(ModelError) as error:
        parse_scene(_json_scene([{"relation": "In", "ref": "bin"}]), "s.json")
    assert error.value.message() == ("s.json $.objects[1].declared[0].ref (object part): declared "
                                     "in or on unknown object 'bin'")


def test_a_workstation_in_owl_is_a_scene_as_its_xml_twin_would_be() -> None:
    code, out, err = _run("check-predicates", str(NIST / "kittingInstancesInit1.owl"),
                          "--ontology", str(NIST / "soapInstances.owl"), "-v")
    assert code == 0
    for fact in ("(part-has-physicalLocation-refObject-partsTray part_a_1 part_a_tray)",
                 "(partsVessel-has-part part_c_tray part_c_1)",
                 "(kitTray-has-physicalLocation-refObject-lbwekt kit_tray_1 empty_kit_tray_supply)",
                 "(robot-has-endEffector robot_1 tray_gripper)",
                 "(endEffectorHolder-has-endEffector part_gripper_holder part_gripper)",
                 "(workTable-has-no-objectOnTable work_table_1)"):
        assert fact in out
    assert "(robot-has-no-endEffector robot_1)" not in out
    assert any("576 '//' comment lines skipped" in ln for ln in err)


def test_the_goal_geometry_shows_the_finished_kit() -> None:
    code, out, _ = _run("check-predicates", str(NIST / "kittingInstancesGoal1.owl"),
                        "--ontology", str(NIST / "soapInstances.owl"))
    assert code == 0
    assert "(kit-has-physicalLocation-refObject-lbwk kit_1 finished_kit_receiver)" in out
    assert sum(ln.startswith("(part-has-physicalLocation-refObject-kit ") for ln in out) == 4


def test_an_owl_file_without_geometry_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "empty.owl"
    path.write_text("Ontology(<http://example.org/empty>)\n", encoding="utf-8")
    code, _, err = _run("check-predicates", str(path))
    assert code == 2
    assert err[-1] == (f"kitcomp: {path}: no object of this file has a PrimaryLocation: it "
                       "describes no geometry")


def _init_owl_with(tmp_path: Path, old: str, new: str) -> Path:
    """NIST's init workstation in OWL with `old` replaced by `new` (once)."""
    text = (NIST / "kittingInstancesInit1.owl").read_text(encoding="utf-8")
    assert text.count(old) == 1, old
    path = tmp_path / "init.owl"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def test_a_class_whose_name_ends_in_individual_is_the_objects_class(tmp_path: Path) -> None:
    path = _init_owl_with(tmp_path, "ClassAssertion(ktw:KitTray :kit_tray_1)",
                          "ClassAssertion(ktw:KitTrayIndividual :kit_tray_1)")
    code, _, err = _run("check-predicates", str(path), "--ontology",
                        str(NIST / "soapInstances.owl"))
    assert code == 2
    assert "'KitTrayIndividual' is not a class of the Kitting ontology" in err[-1]
    assert "kit_tray_1" in err[-1]


LENGTH = '''DataPropertyAssertion(ktw:hasBoxyShape_Length :shape_changing_station_base
                      "0.420000"^^xsd:decimal)'''


@pytest.mark.parametrize("seed", ["0", "1", "2", "3"])
def test_properties_of_one_local_name_are_read_in_iri_order_whatever_the_hash_seed(
        seed: str, tmp_path: Path) -> None:
    """Two Length values, in NIST's namespace and another: NIST's (its IRI sorts first) is read,
    in every process (string hashes change between processes)."""
    import os
    import subprocess
    import sys

    path = _init_owl_with(tmp_path, LENGTH, LENGTH + '''
DataPropertyAssertion(<urn:other#hasBoxyShape_Length> :shape_changing_station_base
                      "0.900000"^^xsd:decimal)''')
    code = ("import warnings; warnings.simplefilter('ignore')\n"
            "from kitcomp.loaders.scene import read_any_scene\n"
            f"o = read_any_scene({str(path)!r})[0].get('changing_station_1')\n"
            "print(round(max(h - lo for lo, h in zip(o.lo, o.hi)), 6))\n")
    env = {**os.environ, "PYTHONHASHSEED": seed}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=120, check=True)
    assert done.stdout.strip() == "0.5"  # its height; the length read is 0.42, not 0.9
