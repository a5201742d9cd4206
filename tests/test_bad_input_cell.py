"""A cell that cannot be what it says gets one line and exit 2: kit designs that cannot be built
in its geometry, primitives no ontology declares, scenes of another cell, broken mesh files,
references to objects that are not there."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from .conftest import EXAMPLE, ROOT
from .refusals import invoke, nothing_in, refused

POINT = ('<DataPropertyAssertion><DataProperty abbreviatedIRI="kit:hasPoint_{axis}"/>'
         '<NamedIndividual abbreviatedIRI="cell:{point}"/><Literal datatypeIRI='
         '"http://www.w3.org/2001/XMLSchema#decimal">{value}</Literal></DataPropertyAssertion>')
REF = ('<ObjectPropertyAssertion><ObjectProperty abbreviatedIRI="kit:hasPhysicalLocation_RefObject"'
       '/><NamedIndividual abbreviatedIRI="cell:{location}"/><NamedIndividual abbreviatedIRI='
       '"cell:{ref}"/></ObjectPropertyAssertion>')


def _edit(init: Path, pairs: list[tuple[str, str]]) -> None:
    text = init.read_text(encoding="utf-8")
    for old, new in pairs:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    init.write_text(text, encoding="utf-8")


def _point(point: str, axis: str, old: str, new: str) -> tuple[str, str]:
    return (POINT.format(axis=axis, point=point, value=old),
            POINT.format(axis=axis, point=point, value=new))


def _compile(cell: Path, tmp_path: Path) -> object:
    return invoke(["compile", cell, "-o", tmp_path / "out"])


def test_a_kit_design_slot_outside_its_kit_tray_is_refused(example_copy: Path,
                                                           tmp_path: Path) -> None:
    init = example_copy / "init.owl"
    _edit(init, [_point("slot_a2b2c1_a_1_point", "X", "-0.1", "-0.9")])
    result = _compile(example_copy, tmp_path)
    refused(result, init, None, ("slot slot_a2b2c1_a_1 of kit design kit_design_a2b2c1 lies "
                                 "outside kit tray kit_tray_1 (along x",))
    nothing_in(tmp_path / "out")


def test_two_objects_in_one_slot_are_refused(example_copy: Path, tmp_path: Path) -> None:
    init = example_copy / "init.owl"
    moved = []
    for part, x in (("part_a_1", "-0.105"), ("part_a_2", "-0.035")):
        location = f"{part}_location"
        moved += [(REF.format(location=location, ref="part_a_tray"),
                   REF.format(location=location, ref="kit_tray_1")),
                  _point(f"{part}_point", "X", x, "-0.1"),
                  _point(f"{part}_point", "Y", "0", "-0.05")]
    _edit(init, moved)
    result = _compile(example_copy, tmp_path)
    refused(result, init, None, ("two objects in one slot: part_a_1 and part_a_2 are both at "
                                 "slot slot_a2b2c1_a_1 of kit kit_a2b2c1",))


def test_a_primitive_kind_no_ontology_declares_is_refused(tmp_path: Path) -> None:
    soap = tmp_path / "soap.owl"
    text = (ROOT / "ontologies" / "soap.owl").read_text(encoding="utf-8")
    old = "<soap:hasAction_Primitive>pick kittray</soap:hasAction_Primitive>"
    assert text.count(old) == 1
    soap.write_text(text.replace(old, "<soap:hasAction_Primitive>inspect kittray"
                                      "</soap:hasAction_Primitive>"), encoding="utf-8")
    result = invoke(["compile", ROOT / "ontologies" / "kitting.owl", soap,
                     "--init", EXAMPLE / "init.owl", "--goal", EXAMPLE / "goal.owl",
                     "-o", tmp_path / "out"])
    assert result.exit_code == 2, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    assert "primitive 'inspect kittray': no ontology declares the primitive kind" in lines[0]
    nothing_in(tmp_path / "out")


def test_init_from_a_scene_that_gives_an_object_another_class_is_refused(tmp_path: Path) -> None:
    doc = json.loads((EXAMPLE / "scenes" / "00-initial.json").read_text(encoding="utf-8"))
    for o in doc["objects"]:
        if o["name"] == "part_a_1":
            o["class"] = "KitTray"
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(doc), encoding="utf-8")
    result = invoke(["compile", EXAMPLE, "--init-from-scene", scene, "-o", tmp_path / "out"])
    refused(result, scene, None, ("object part_a_1 is of class KitTray in the scene, but a Part "
                                  "in the init file",))
    nothing_in(tmp_path / "out")


WORKSTATION = EXAMPLE / "workstation.xml"
STATION_REF = "<RefObjectName>kitting_workstation_1</RefObjectName>"


def _station_ref(tmp_path: Path, ref: str) -> Path:
    text = WORKSTATION.read_text(encoding="utf-8")
    block = re.compile(r"(<Name>changing_station_1</Name>\s*<PrimaryLocation[^>]*>\s*"
                       r"<Name>[^<]*</Name>\s*)" + re.escape(STATION_REF))
    text, n = block.subn(rf"\1<RefObjectName>{ref}</RefObjectName>", text)
    assert n == 1
    out = tmp_path / "workstation.xml"
    out.write_text(text, encoding="utf-8")
    return out


def test_a_top_level_objects_reference_is_honoured(tmp_path: Path) -> None:
    out = tmp_path / "scene.json"
    result = invoke(["convert", _station_ref(tmp_path, "work_table_1"), "--to", "scene",
                     "-o", out])
    assert result.exit_code == 0, result.stderr
    objects = {o["name"]: o for o in json.loads(out.read_text())["objects"]}
    assert objects["changing_station_1"]["pose"]["ref"] == "work_table_1"


def test_a_top_level_reference_to_no_object_is_refused(tmp_path: Path) -> None:
    ws = _station_ref(tmp_path, "ghost")
    refused(invoke(["check-predicates", ws]), ws, None,
            ("(object changing_station_1): unknown reference object 'ghost'",))


TETRAHEDRON = "v 0 0 0\nv 0.05 0 0\nv 0 {y} 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"


@pytest.mark.parametrize(("y", "why"), [("inf", "is not a finite number"),
                                        ("nan", "is not a finite number"),
                                        ("1e300", "lies more than 1e+06 m from the mesh's")])
def test_a_mesh_vertex_not_finite_or_far_away_is_refused_in_one_line(tmp_path: Path, y: str,
                                                                      why: str) -> None:
    doc = json.loads((EXAMPLE / "scenes" / "00-initial.json").read_text(encoding="utf-8"))
    for o in doc["objects"]:
        if o["name"] == "part_c_4":
            o["shape"] = {"mesh": {"file": "part.obj"}}
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(doc), encoding="utf-8")
    (tmp_path / "part.obj").write_text(TETRAHEDRON.format(y=y), encoding="utf-8")
    result = invoke(["check-predicates", scene])
    refused(result, scene, None, (f"vertex 3 (0, {float(y):g}, 0) {why}",))
