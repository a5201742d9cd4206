"""Triples kept from an earlier read (kitcomp.loaders.kept): a file read again gives the same
graph without being parsed, and nothing stale or damaged is ever read back."""

from __future__ import annotations

from pathlib import Path

import pytest

from kitcomp.errors import LoadError
from kitcomp.loaders import kept
from kitcomp.loaders.registry import read_graph
from tests.conftest import EXAMPLE, ONTOLOGIES

FILES = [*sorted(ONTOLOGIES.glob("*.owl")), EXAMPLE / "init.owl", EXAMPLE / "goal.owl"]


def _triples(path: Path, prefix: str = "b.") -> list[tuple[object, ...]]:
    graph = read_graph(path, prefix)
    return [(s, p, o, getattr(o, "lexical", None), type(getattr(o, "value", o)))
            for s, p, o in graph.triples()]


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("KITCOMP_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache" / "triples"


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_a_file_read_again_gives_the_same_triples_from_what_was_kept(
        path: Path, cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    first = _triples(path)
    assert len(list(cache.iterdir())) == 1
    monkeypatch.setattr("kitcomp.loaders.owlready.parse", _no_parse)
    assert _triples(path) == first  # literals' values, types and text as written too


def _no_parse(*_args: object) -> None:
    raise AssertionError("parsed again")


def test_another_blank_prefix_or_other_bytes_are_not_what_was_kept(
        cache: Path, tmp_path: Path) -> None:
    read_graph(ONTOLOGIES / "soap.owl", "g.")
    assert any(str(t[0]).startswith("_:h.") for t in _triples(ONTOLOGIES / "soap.owl", "h."))
    changed = tmp_path / "goal.owl"
    changed.write_bytes((EXAMPLE / "goal.owl").read_bytes().replace(b"kit_a2b2c1", b"kit_z"))
    read_graph(EXAMPLE / "goal.owl", "g.")
    assert any("kit_z" in str(t) for t in _triples(changed, "g."))
    assert len(list(cache.iterdir())) == 4


def test_a_damaged_kept_file_is_read_past(cache: Path) -> None:
    first = _triples(EXAMPLE / "goal.owl")
    for f in cache.iterdir():
        f.write_bytes(f.read_bytes()[:100])
    assert _triples(EXAMPLE / "goal.owl") == first


def test_a_file_that_cannot_be_read_is_refused_every_time(cache: Path, tmp_path: Path) -> None:
    bad = tmp_path / "bad.owl"
    bad.write_text('<?xml version="1.0"?><rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/'
                   '22-rdf-syntax-ns#"><rdf:Description rdf:about="x">')
    for _ in range(2):
        with pytest.raises(LoadError):
            read_graph(bad)
    assert not cache.exists() or not list(cache.iterdir())


def test_nothing_is_kept_with_the_cache_off(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("KITCOMP_CACHE", "off")
    assert kept.kept(b"<x/>", "rdfxml", "b.") is None
    kept.keep(b"<x/>", "rdfxml", "b.", [])  # no folder, no error


def test_at_most_max_kept_files_are_kept(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("kitcomp.kept.MAX_KEPT", 3)
    for i in range(5):
        kept.keep(f"<x{i}/>".encode(), "rdfxml", "b.", [("s", "p", "o")])
    assert len(list(cache.iterdir())) == 3
    assert kept.kept(b"<x4/>", "rdfxml", "b.") == [("s", "p", "o")]


def test_a_pddl_text_read_again_gives_the_same_model(cache: Path) -> None:
    from kitcomp.pddl.emit import domain_text, problem_text
    from kitcomp.pddl.names import Names
    from kitcomp.pddl.read import read_pddl
    from kitcomp.perception.cell import load_cell

    model = load_cell(EXAMPLE).compiled
    names = Names(model)
    texts = domain_text(model, names), problem_text(model, names)
    first = read_pddl(*texts)
    folder = cache.parent / "pddl"
    assert len(list(folder.iterdir())) == 1
    assert read_pddl(*texts) == first
    for f in folder.iterdir():
        f.write_bytes(b"damaged")
    assert read_pddl(*texts) == first
    with pytest.raises(LoadError, match=r"problem\.pddl"):
        read_pddl(texts[0], texts[1].replace("(:init", "(:init (no-such-predicate)", 1))
    assert len(list(folder.iterdir())) == 1


SCENE_CHECK = """
import sys
from kitcomp.errors import LoadError
from kitcomp.loaders.scene import read_scene
try:
    read_scene(sys.argv[1])
except LoadError as e:
    print(e.message())
"""


def test_the_scene_schemas_compiled_check_refuses_the_same_whether_kept_or_not(
        cache: Path, tmp_path: Path) -> None:
    import json
    import os
    import subprocess
    import sys

    doc = json.loads((EXAMPLE / "scenes" / "00-initial.json").read_text())
    doc["objects"][0]["shape"] = {"box": {"length": -1, "width": 1, "height": 1}}
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    env = dict(os.environ, KITCOMP_CACHE=str(cache.parent))

    def said() -> str:
        return subprocess.run([sys.executable, "-c", SCENE_CHECK, str(bad)], env=env,
                              capture_output=True, text=True, check=True).stdout

    first = said()
    assert "length" in first, first
    kept_files = list((cache.parent / "schema-code").iterdir())
    assert len(kept_files) == 1
    assert said() == first
    kept_files[0].write_bytes(b"\xe3damaged")
    assert said() == first


def test_nothing_larger_than_max_bytes_is_kept(cache: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("kitcomp.kept.MAX_BYTES", 100)
    kept.keep(b"<big/>", "rdfxml", "b.", [("s", "p", "o" * 200)])
    kept.keep(b"<small/>", "rdfxml", "b.", [("s", "p", "o")])
    assert kept.kept(b"<big/>", "rdfxml", "b.") is None
    assert kept.kept(b"<small/>", "rdfxml", "b.") == [("s", "p", "o")]


def test_what_is_made_from_a_large_text_is_not_kept(cache: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("kitcomp.kept.MAX_TEXT", 1000)
    read_graph(EXAMPLE / "goal.owl")  # 9 kB
    assert not cache.exists() or not list(cache.iterdir())


def test_triples_marshal_cannot_write_are_not_kept(cache: Path) -> None:
    import datetime

    from kitcomp.loaders.graph import Lit

    kept.keep(b"<x/>", "rdfxml", "b.", [("s", "p", Lit(datetime.date(2026, 1, 1)))])  # type: ignore[arg-type]
    assert kept.kept(b"<x/>", "rdfxml", "b.") is None
