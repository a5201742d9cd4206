"""kitcomp check-models: ontologies/kitting.owl and schemas/kitting.xsd agree, and a broken copy
of either is reported difference by difference."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.tools.models_check import compare_models

from .conftest import ONTOLOGIES, ROOT

OWL = ONTOLOGIES / "kitting.owl"
XSD = ROOT / "schemas" / "kitting.xsd"
KIT = "https://kitcomp.org/ontologies/kitting#"


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    path.write_text(text.replace(old, new), encoding="utf-8")


def _remove_block(path: Path, start: str, end: str) -> None:
    text = path.read_text(encoding="utf-8")
    i = text.index(start)
    j = text.index(end, i) + len(end)
    path.write_text(text[:i] + text[j:], encoding="utf-8")


def test_the_shipped_pair_is_clean(runner: CliRunner) -> None:
    result = runner.invoke(main, ["check-models"])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert len(lines) == 1
    assert re.search(r"kitting\.owl and .*kitting\.xsd agree: 43 classes, \d+ attributes",
                     lines[0]), lines[0]


def test_the_library_finds_no_difference() -> None:
    report = compare_models(OWL, XSD)
    assert report.differences == ()
    assert report.classes == 43


@pytest.fixture
def broken_xsd(tmp_path: Path) -> Path:
    path = tmp_path / "kitting.xsd"
    shutil.copy(XSD, path)
    return path


@pytest.fixture
def broken_owl(tmp_path: Path) -> Path:
    path = tmp_path / "kitting.owl"
    shutil.copy(OWL, path)
    return path


def test_a_broken_schema_is_reported_difference_by_difference(
    runner: CliRunner, broken_xsd: Path
) -> None:
    # a class removed
    _remove_block(broken_xsd, '  <xs:complexType name="PartsBinType">', "</xs:complexType>\n")
    # an attribute with another type
    _edit(broken_xsd, '<xs:element name="Finished" type="xs:boolean" minOccurs="0">',
          '<xs:element name="Finished" type="xs:string" minOccurs="0">')
    # a cardinality changed: required → optional, single → many
    _edit(broken_xsd, '<xs:element name="Capacity" type="xs:positiveInteger" nillable="true">',
          '<xs:element name="Capacity" type="xs:positiveInteger" minOccurs="0">')
    _edit(broken_xsd, '<xs:element name="DesignName" type="k:NameRefType" nillable="true">',
          '<xs:element name="DesignName" type="k:NameRefType" maxOccurs="unbounded" '
          'nillable="true">')
    # an element only in the schema, a reference to another type, another base type
    _edit(broken_xsd, '<xs:element name="SerialNumber" type="xs:string" minOccurs="0">\n'
          '            <xs:annotation>\n              <xs:documentation>\n'
          '                The serial number that identifies one particular part.',
          '<xs:element name="Colour" type="xs:string" minOccurs="0"/>\n'
          '          <xs:element name="SerialNumber" type="xs:string" minOccurs="0">\n'
          '            <xs:annotation>\n              <xs:documentation>\n'
          '                The serial number that identifies one particular part.')
    _edit(broken_xsd, "<xs:appinfo><k:refersTo>KitTrayType</k:refersTo></xs:appinfo>\n"
          "            </xs:annotation>\n          </xs:element>\n"
          '          <xs:element name="PartName"',
          "<xs:appinfo><k:refersTo>PartsTrayType</k:refersTo></xs:appinfo>\n"
          "            </xs:annotation>\n          </xs:element>\n"
          '          <xs:element name="PartName"')
    text = broken_xsd.read_text(encoding="utf-8")
    start = text.index('<xs:complexType name="WorkTableType">')
    rest = text[start:].replace('base="k:BoxyObjectType"', 'base="k:SolidObjectType"', 1)
    broken_xsd.write_text(text[:start] + rest, encoding="utf-8")

    result = runner.invoke(main, ["check-models", "--xsd", str(broken_xsd)])
    assert result.exit_code == 1, result.output
    lines = result.stdout.splitlines()
    expected = [
        ("class PartsBin:", "no complexType PartsBinType in XSD"),
        ("attribute Kit.Finished:", "datatype boolean in OWL, string in XSD"),
        ("attribute LargeBoxWithKits.Capacity:", "at least 1 in OWL", "minOccurs 0 in XSD"),
        ("attribute Kit.Design:", "at most 1 in OWL", "maxOccurs unbounded in XSD"),
        ("attribute Part.Colour:", "no property hasPart_Colour in OWL"),
        ("attribute Kit.Tray:", "class KitTray in OWL, PartsTrayType in XSD"),
        ("class WorkTable:", "subclass of BoxyObject in OWL", "extends SolidObjectType"),
    ]
    for words in expected:
        assert any(all(w in line for w in words) for line in lines), (words, lines)
    assert lines[-1].startswith(f"{len(expected)} differences between ")
    assert len(lines) == len(expected) + 1, lines


def test_xsd_lines_are_named(broken_xsd: Path) -> None:
    _edit(broken_xsd, '<xs:element name="Finished" type="xs:boolean" minOccurs="0">',
          '<xs:element name="Finished" type="xs:decimal" minOccurs="0">')
    (difference,) = compare_models(OWL, broken_xsd).differences
    number = next(i for i, line in enumerate(broken_xsd.read_text().splitlines(), start=1)
                  if 'name="Finished"' in line)
    assert f"kitting.xsd line {number}" in difference


def test_a_broken_ontology_is_reported(broken_owl: Path) -> None:
    # a property removed, a functional property no longer functional, exactly 1 made at most 1
    _remove_block(broken_owl, '  <owl:DatatypeProperty rdf:about="#hasPart_SerialNumber">',
                  "</owl:DatatypeProperty>\n")
    text = broken_owl.read_text(encoding="utf-8")
    start = text.index('<owl:DatatypeProperty rdf:about="#hasKit_Finished">')
    end = text.index("</owl:DatatypeProperty>", start)
    block = text[start:end].replace(
        '<rdf:type rdf:resource="http://www.w3.org/2002/07/owl#FunctionalProperty"/>', "")
    broken_owl.write_text(text[:start] + block + text[end:], encoding="utf-8")
    _edit(broken_owl, '<owl:onProperty rdf:resource="#hasRobot_MaximumLoadWeight"/>\n'
          '        <owl:qualifiedCardinality rdf:datatype="http://www.w3.org/2001/XMLSchema#'
          'nonNegativeInteger">1</owl:qualifiedCardinality>',
          '<owl:onProperty rdf:resource="#hasRobot_MaximumLoadWeight"/>\n'
          '        <owl:maxQualifiedCardinality rdf:datatype="http://www.w3.org/2001/XMLSchema#'
          'nonNegativeInteger">1</owl:maxQualifiedCardinality>')
    differences = compare_models(broken_owl, XSD).differences
    assert len(differences) == 3, differences
    joined = "\n".join(differences)
    assert "attribute Part.SerialNumber: element of PartType in XSD" in joined
    assert "attribute Kit.Finished: at most unbounded in OWL" in joined
    assert "attribute Robot.MaximumLoadWeight: at least 0 in OWL" in joined


def test_a_class_only_in_the_ontology_and_a_misnamed_property(broken_owl: Path) -> None:
    _edit(broken_owl, '  <owl:Class rdf:about="#MechanicalComponent">',
          '  <owl:Class rdf:about="#Conveyor">\n'
          '    <rdfs:subClassOf rdf:resource="#SolidObject"/>\n  </owl:Class>\n\n'
          '  <owl:DatatypeProperty rdf:about="#conveyorSpeed">\n'
          '    <rdfs:domain rdf:resource="#Conveyor"/>\n  </owl:DatatypeProperty>\n\n'
          '  <owl:Class rdf:about="#MechanicalComponent">')
    joined = "\n".join(compare_models(broken_owl, XSD).differences)
    assert f"class Conveyor: in OWL (<{KIT}Conveyor>), no complexType ConveyorType" in joined
    assert "property conveyorSpeed: not named has<Class>_<Attribute>" in joined


def test_the_ontology_in_another_syntax_is_compared_the_same(tmp_path: Path) -> None:
    import rdflib

    turtle = tmp_path / "kitting.ttl"
    rdflib.Graph().parse(OWL, format="xml").serialize(turtle, format="turtle")
    assert compare_models(turtle, XSD).differences == ()


def test_the_object_list_needs_no_property_in_owl(broken_owl: Path) -> None:
    """Seed 4.1: the XML model's list of Object elements has no OWL counterpart."""
    _remove_block(broken_owl, '  <owl:ObjectProperty rdf:about="#hasKittingWorkstation_Object">',
                  "</owl:ObjectProperty>\n")
    assert compare_models(broken_owl, XSD).differences == ()


def test_a_missing_file_is_bad_input(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(main, ["check-models", "--xsd", str(tmp_path / "none.xsd")])
    assert result.exit_code == 2
    assert len(result.stderr.splitlines()) == 1
    assert str(tmp_path / "none.xsd") in result.stderr


def test_the_report_is_the_same_whatever_the_hash_seed() -> None:
    """Two runs on the SOAP ontology (many differences) print the same lines in the same order."""
    import os
    import subprocess
    import sys

    def run(seed: str) -> str:
        env = {**os.environ, "PYTHONHASHSEED": seed}
        done = subprocess.run([sys.executable, "-m", "kitcomp.cli", "check-models", "--owl",
                               str(ONTOLOGIES / "soap.owl")], capture_output=True, text=True,
                              env=env, check=False)
        assert done.returncode == 1, done.stderr
        return done.stdout

    first, second = run("1"), run("2")
    assert first.count("\n") > 10
    assert first == second
