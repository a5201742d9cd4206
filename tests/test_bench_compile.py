"""The compile benchmark runs on the cells `kitcomp generate` writes."""

from __future__ import annotations

from pathlib import Path

from benchmarks.compile import main


def test_the_compile_benchmark_runs_and_compares_the_parsers(tmp_path: Path) -> None:
    """`kitcomp generate` writes RDF/XML; the benchmark opened the largest init file as OWL/XML
    and stopped make bench with a parse error at its end."""
    main(sizes=((2, 4, 2),), runs=1, results=tmp_path)
    text = (tmp_path / "compile.md").read_text()
    assert "| 8 | 2 |" in text
    assert "Parsing the 8-part init file as RDF/XML" in text
    assert "kitcomp's loader" in text and "rdflib takes" in text
