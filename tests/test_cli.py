"""The command line: compile and generate as a user runs them, and start-up that stays light."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from urllib.parse import unquote

from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import EXAMPLE, ONTOLOGIES

HEAVY = ("owlready2", "rdflib", "pyhornedowl", "unified_planning", "numpy", "trimesh", "lxml")


def test_help_imports_no_heavy_library() -> None:
    code = ("import sys; from kitcomp.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            f"print([m for m in {HEAVY!r} if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_import_kitcomp_loads_the_api_when_first_used() -> None:
    """`import kitcomp` (every command imports it) costs no loader: `kitcomp plan` starts its
    planner's JVM before the cell's modules are imported."""
    code = ("import sys, kitcomp\n"
            "before = [m for m in ('kitcomp.api', 'numpy') if m in sys.modules]\n"
            f"model = kitcomp.load({str(EXAMPLE)!r})\n"
            "from kitcomp import emit_domain\n"
            "print(before, 'kitcomp.api' in sys.modules, emit_domain(model)[:8])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[] True (define"


def test_compile_a_cell_folder(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert "10 actions" in result.output
    assert "26 objects" in result.output
    assert (tmp_path / "out" / "domain.pddl").read_text().startswith(
        "(define (domain kitting-domain)")
    assert "(define (problem kitting-problem)" in (tmp_path / "out" / "problem.pddl").read_text()


def test_compile_named_files_gives_the_same_pddl(runner: CliRunner, tmp_path: Path) -> None:
    runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path / "a")])
    result = runner.invoke(main, [
        "compile", str(ONTOLOGIES / "kitting.owl"), str(ONTOLOGIES / "soap.owl"),
        "--init", str(EXAMPLE / "init.owl"), "--goal", str(EXAMPLE / "goal.owl"),
        "-o", str(tmp_path / "b")])
    assert result.exit_code == 0, result.output
    for name in ("domain.pddl", "problem.pddl"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_compile_needs_an_output_folder(runner: CliRunner) -> None:
    result = runner.invoke(main, ["compile", str(EXAMPLE)])
    assert result.exit_code == 2
    assert "--out" in result.stderr


def test_generated_cell_compiles(runner: CliRunner, tmp_path: Path) -> None:
    cell = tmp_path / "cell"
    result = runner.invoke(main, ["generate", "--parts-types", "3", "--parts-per-kit", "6",
                                  "--kits", "2", "-o", str(cell)])
    assert result.exit_code == 0, result.output
    assert "12 parts, 2 kit(s) of design a2b2c2" in result.output
    result = runner.invoke(main, ["compile", str(cell), "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    problem = (tmp_path / "out" / "problem.pddl").read_text()
    assert "kit_a2b2c2_1 kit_a2b2c2_2 - Kit" in problem
    assert "(kit-location-lbwk kit_a2b2c2_2 finished_kit_receiver)" in problem
    assert "(= (quantity-partstray part_c_tray) 4)" in problem


def _ontology_iri(path: Path) -> str:
    owl, rdf = "http://www.w3.org/2002/07/owl#", "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
    element = ET.parse(path).getroot().find(f"{{{owl}}}Ontology")
    assert element is not None, path
    return element.attrib[f"{{{rdf}}}about"]


def test_generated_cell_opens_offline_in_protege(runner: CliRunner, tmp_path: Path) -> None:
    """catalog-v001.xml maps every import of init and goal, and what soap imports, to a file."""
    cell = tmp_path / "deep" / "cell"
    result = runner.invoke(main, ["generate", "--parts-types", "2", "--parts-per-kit", "2",
                                  "-o", str(cell)])
    assert result.exit_code == 0, result.output
    catalog = ET.parse(cell / "catalog-v001.xml").getroot()
    entries = {e.attrib["name"]: (cell / unquote(e.attrib["uri"])).resolve()
               for e in catalog.iter("{urn:oasis:names:tc:entity:xmlns:xml:catalog}uri")}
    owl = "{http://www.w3.org/2002/07/owl#}"
    imports = {i.text for name in ("init.owl", "goal.owl")
               for i in ET.parse(cell / name).getroot().iter(f"{owl}Import")}
    imports.add("https://kitcomp.org/ontologies/kitting")  # soap.owl's own import
    assert imports <= set(entries)
    for iri, path in entries.items():
        assert path.is_file(), path
        assert _ontology_iri(path) == iri


def test_written_files_are_readable_by_others(runner: CliRunner, tmp_path: Path) -> None:
    runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path)])
    assert (tmp_path / "domain.pddl").stat().st_mode & 0o044 == 0o044
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
