"""A stock-keeping unit with both an internal shape (a box) and an external one (a mesh file) is
read alike from workstation XML and OWL, whatever the order of the two in the file: the mesh when
its file is there, scaled from the file's LengthUnit, else the box with one warning line."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.loaders.scene import read_any_scene
from kitcomp.model.scene import Scene, SceneObject

from .conftest import ROOT

NIST = ROOT / "tests" / "data" / "nist"
#: The mesh: a box 196 x 100 x 40 (the file's units), lower than the internal box's 47.5.
CORNERS = [(x, y, z) for x in (-98, 98) for y in (-50, 50) for z in (0, 40)]


def _stl(scale: float) -> str:
    c = [tuple(v * scale for v in p) for p in CORNERS]
    facets = [(c[0], c[1], c[2]), (c[3], c[4], c[5]), (c[6], c[7], c[0])]
    body = "".join("facet normal 0 0 0\nouter loop\n" + "".join(
        f"vertex {x:g} {y:g} {z:g}\n" for x, y, z in f) + "endloop\nendfacet\n" for f in facets)
    return f"solid m\n{body}endsolid m\n"


def _gearbox_xml(tmp: Path, external_first: bool) -> Path:
    """NIST's GearBox workstation (millimetres): its base's SKU has both shapes."""
    text = (NIST / "kittingInstancesInitGearBox.xml").read_text(encoding="utf-8")
    if external_first:
        sku = re.compile(r"(<InternalShape xsi:type=\"BoxyShapeType\">\s*<Name>shape_GearBox_base"
                         r"</Name>.*?</InternalShape>)(\s*)(<ExternalShape>.*?</ExternalShape>)",
                         re.S)
        text, n = sku.subn(r"\3\2\1", text)
        assert n == 1
    out = tmp / "gearbox.xml"
    out.write_text(text, encoding="utf-8")
    for schema in ("kittingWorkstation.xsd",):
        (tmp / schema).write_bytes((NIST / schema).read_bytes())
    return out


def _init1_owl(tmp: Path, external_first: bool, unit: str) -> Path:
    """NIST's Init1 workstation in OWL, part A's SKU given an external shape too."""
    text = (NIST / "kittingInstancesInit1.owl").read_text(encoding="utf-8")
    internal = ("ObjectPropertyAssertion(ktw:hasStockKeepingUnit_InternalShape\n"
                "                        :stock_keeping_unit_part_a :shape_part_a)\n")
    external = ("ObjectPropertyAssertion(ktw:hasStockKeepingUnit_ExternalShape "
                ":stock_keeping_unit_part_a :shape_part_a_stl)\n"
                "Declaration(NamedIndividual(:shape_part_a_stl))\n"
                "ClassAssertion(ktw:ExternalShape :shape_part_a_stl)\n"
                "DataPropertyAssertion(ktw:hasExternalShape_ModelFormatName :shape_part_a_stl "
                "\"STL\"^^xsd:string)\n"
                "DataPropertyAssertion(ktw:hasExternalShape_ModelFileName :shape_part_a_stl "
                "\"stlFiles/base_course_4894A.stl\"^^xsd:string)\n")
    assert text.count(internal) == 1
    text = text.replace(internal, external + internal if external_first else internal + external)
    text = text.replace('"meter"^^xsd:NMTOKEN', f'"{unit}"^^xsd:NMTOKEN')
    out = tmp / "init1.owl"
    out.write_text(text, encoding="utf-8")
    return out


def _extents(o: SceneObject) -> list[float]:
    return sorted(h - low for low, h in zip(o.lo, o.hi, strict=True))


def _read(path: Path) -> tuple[Scene, list[str]]:
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        scene, _ = read_any_scene(path)
    return scene, [str(w.message) for w in said]


FORMS = {
    # form: (file maker, object, unit scale, its internal box's height in metres)
    "xml": (lambda tmp, first: _gearbox_xml(tmp, first), "GearBox_base_1", 0.001, 0.0475),
    "owl-metre": (lambda tmp, first: _init1_owl(tmp, first, "meter"), "part_a_1", 1.0, 0.15),
    "owl-mm": (lambda tmp, first: _init1_owl(tmp, first, "millimeter"), "part_a_1", 0.001,
               0.15 * 0.001),
}


@pytest.mark.parametrize("external_first", [False, True])
@pytest.mark.parametrize("form", sorted(FORMS))
def test_the_mesh_is_used_when_its_file_is_there_scaled_from_the_length_unit(
        tmp_path: Path, form: str, external_first: bool) -> None:
    make, part, scale, _ = FORMS[form]
    cell = make(tmp_path, external_first)
    (tmp_path / "stlFiles").mkdir()
    # the mesh's coordinates are in the file's unit: millimetres for a millimetre workstation
    mesh_unit = 1.0 if scale == 0.001 else 0.001
    (tmp_path / "stlFiles" / "base_course_4894A.stl").write_text(_stl(mesh_unit))
    scene, said = _read(cell)
    o = scene.get(part)
    assert o.shape == "mesh"
    size = sorted(d * mesh_unit * scale for d in (196, 100, 40))
    assert _extents(o) == pytest.approx(size, rel=1e-9)
    assert not [w for w in said if "base_course_4894A.stl" in w]


@pytest.mark.parametrize("external_first", [False, True])
@pytest.mark.parametrize("form", sorted(FORMS))
def test_without_its_file_the_internal_shape_is_used_with_one_warning(
        tmp_path: Path, form: str, external_first: bool) -> None:
    make, part, _, box_height = FORMS[form]
    cell = make(tmp_path, external_first)
    scene, said = _read(cell)
    o = scene.get(part)
    assert o.shape == "box"
    assert any(e == pytest.approx(box_height, rel=1e-9) for e in _extents(o))
    missing = [w for w in said if "base_course_4894A.stl" in w]
    assert len(missing) == 1, said
    assert "not found; its InternalShape is used" in missing[0]
    assert str(tmp_path / "stlFiles" / "base_course_4894A.stl") in missing[0]


def test_the_command_line_says_the_missing_mesh_in_one_line(tmp_path: Path) -> None:
    cell = _init1_owl(tmp_path, True, "millimeter")
    result = CliRunner().invoke(main, ["convert", str(cell), "--to", "scene", "-o",
                                       str(tmp_path / "scene.json")])
    assert result.exit_code == 0, result.stderr
    lines = [ln for ln in result.stderr.splitlines() if "base_course_4894A.stl" in ln]
    assert lines == [f"kitcomp: warning: {cell}: stock_keeping_unit_part_a: mesh file "
                     f"{tmp_path / 'stlFiles' / 'base_course_4894A.stl'} not found; its "
                     "InternalShape is used"]
