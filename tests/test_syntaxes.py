"""The same ontology in every accepted syntax gives an equal model and byte-identical PDDL."""

from __future__ import annotations

from pathlib import Path

import pytest

import kitcomp
from kitcomp.loaders.registry import syntax_of
from kitcomp.model import Compiled

from .conftest import EXAMPLE, ONTOLOGIES

FILES = {
    "kitting": ONTOLOGIES / "kitting.owl",
    "soap": ONTOLOGIES / "soap.owl",
    "init": EXAMPLE / "init.owl",
    "goal": EXAMPLE / "goal.owl",
}
SUFFIX = {"rdfxml": ".rdf", "owlxml": ".owx", "turtle": ".ttl", "ntriples": ".nt", "ofn": ".ofn"}


def _convert(source: Path, syntax: str, out: Path) -> Path:
    """`source` rewritten in `syntax` by a third-party serializer."""
    import pyhornedowl
    import rdflib

    target = out / f"{source.parent.name}-{source.stem}{SUFFIX[syntax]}"
    if syntax in ("ofn", "owlxml"):
        kind = "owl" if syntax_of(source) == "rdfxml" else "owx"
        onto = pyhornedowl.open_ontology_from_file(str(source), kind)
        target.write_text(onto.save_to_string("ofn" if syntax == "ofn" else "owx"))
        return target
    if syntax_of(source) == "owlxml":  # rdflib reads RDF only: go through RDF/XML first
        onto = pyhornedowl.open_ontology_from_file(str(source), "owx")
        graph = rdflib.Graph().parse(data=onto.save_to_string("owl"), format="xml")
    else:
        graph = rdflib.Graph().parse(source, format="xml")
    fmt = {"rdfxml": "xml", "turtle": "turtle", "ntriples": "nt"}[syntax]
    graph.serialize(target, format=fmt)
    return target


@pytest.fixture(scope="module")
def reference() -> Compiled:
    return kitcomp.load(EXAMPLE)


@pytest.mark.parametrize("syntax", sorted(SUFFIX))
def test_every_syntax_gives_the_same_model(
    syntax: str, reference: Compiled, tmp_path: Path
) -> None:
    converted = {name: _convert(path, syntax, tmp_path) for name, path in FILES.items()}
    for path in converted.values():
        assert syntax_of(path) == syntax
    model = kitcomp.load(
        ontologies=[converted["kitting"], converted["soap"]],
        init=converted["init"],
        goal=converted["goal"],
    )
    assert model == reference
    assert kitcomp.emit_domain(model) == kitcomp.emit_domain(reference)
    assert kitcomp.emit_problem(model) == kitcomp.emit_problem(reference)


def test_shipped_files_are_in_the_documented_syntaxes() -> None:
    assert syntax_of(FILES["kitting"]) == "rdfxml"
    assert syntax_of(FILES["soap"]) == "rdfxml"
    assert syntax_of(FILES["init"]) == "owlxml"
    assert syntax_of(FILES["goal"]) == "owlxml"
