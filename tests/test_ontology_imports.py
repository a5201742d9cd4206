"""Ontologies that import others: every imported file is read on its own, whatever its name."""

from __future__ import annotations

from pathlib import Path

from .conftest import EXAMPLE, ONTOLOGIES
from .refusals import invoke

RDF = ('<?xml version="1.0"?>\n<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"'
       ' xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#"'
       ' xmlns:owl="http://www.w3.org/2002/07/owl#">\n{}\n</rdf:RDF>\n')
SOAP = "https://kitcomp.org/ontologies/soap#"
KIT = "https://kitcomp.org/ontologies/kitting#"


def _predicate_file(folder: Path, name: str, cls: str) -> None:
    """folder/extra.owl: an ontology of one predicate, its parameter type a restriction."""
    folder.mkdir()
    (folder / "extra.owl").write_text(RDF.format(f"""
<owl:Ontology rdf:about="https://example.org/{name}/extra"/>
<owl:Class rdf:about="https://example.org/{name}#{name}-is-clean">
  <rdfs:subClassOf><owl:Restriction>
    <owl:allValuesFrom rdf:resource="{KIT}{cls}"/>
    <owl:onProperty rdf:resource="{SOAP}hasPredicate_TargetParameter"/>
  </owl:Restriction></rdfs:subClassOf>
  <rdfs:subClassOf rdf:resource="{SOAP}Predicate"/>
</owl:Class>"""), encoding="utf-8")


def test_imports_of_files_with_one_name_in_two_folders_keep_their_own_restrictions(
        tmp_path: Path) -> None:
    _predicate_file(tmp_path / "a", "a", "KitTray")
    _predicate_file(tmp_path / "b", "b", "PartsTray")
    (tmp_path / "extra.owl").write_text(RDF.format("""
<owl:Ontology rdf:about="https://example.org/extra">
  <owl:imports rdf:resource="https://example.org/a/extra"/>
  <owl:imports rdf:resource="https://example.org/b/extra"/>
</owl:Ontology>"""), encoding="utf-8")
    (tmp_path / "catalog-v001.xml").write_text(
        '<catalog xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">\n'
        '  <uri name="https://example.org/a/extra" uri="a/extra.owl"/>\n'
        '  <uri name="https://example.org/b/extra" uri="b/extra.owl"/>\n</catalog>\n',
        encoding="utf-8")
    out = tmp_path / "out"
    result = invoke(["compile", ONTOLOGIES / "soap.owl", ONTOLOGIES / "fmea.owl",
                     tmp_path / "extra.owl", "--init", EXAMPLE / "init.owl",
                     "--goal", EXAMPLE / "goal.owl", "-o", out])
    assert result.exit_code == 0, result.stderr
    domain = (out / "domain.pddl").read_text(encoding="utf-8")
    assert "(a-is-clean ?kittray - KitTray)" in domain
    assert "(b-is-clean ?partstray - PartsTray)" in domain
