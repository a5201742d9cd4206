"""A cell re-tasked by its ontology alone: the SOAP core apart from the kitting domain, the
kitting domain's failure modes kept with it, and the shipped examples built on the core (an
inspection step added to kitting; machine tending), each planned, compiled to CRCL, simulated
and monitored on the twin as `make demo` does."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
from click.testing import CliRunner

import kitcomp
from kitcomp.cli import main
from kitcomp.errors import KitcompWarning
from kitcomp.loaders import load_knowledge, read_graph
from kitcomp.loaders import vocab as v
from kitcomp.tools.example import write_example

from .conftest import ONTOLOGIES, ROOT, needs_java

EXAMPLES = ROOT / "examples"
KITTING_ACTIONS = {"attach-eff", "remove-eff", "take-kit-tray", "put-kit-tray", "create-kit",
                   "look-for-part", "take-part", "put-part", "take-kit", "put-kit"}
TENDING_ACTIONS = {"pick-raw", "load-machine", "start-cycle", "run-cycle", "unload-machine",
                   "drop-in-bin"}


def test_the_soap_core_holds_no_action() -> None:
    graph = read_graph(ONTOLOGIES / "soap-core.owl", "c.")
    assert graph.instances(v.ACTION) == []
    assert sorted(a.name for a in load_knowledge().domain.actions) == sorted(KITTING_ACTIONS)


def test_a_domain_on_the_core_alone_compiles_with_no_kitting_action(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["compile", str(EXAMPLES / "machine-tending"),
                                       "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    domain = (tmp_path / "domain.pddl").read_text(encoding="utf-8")
    assert {a for a in TENDING_ACTIONS if f"(:action {a}\n" in domain} == TENDING_ACTIONS
    assert [a for a in KITTING_ACTIONS if f"(:action {a}\n" in domain] == []
    assert "quantity-partstray" not in domain and "(:functions" not in domain


def test_the_failure_modes_stay_with_the_kitting_domain_when_ontologies_are_given() -> None:
    given = load_knowledge([ONTOLOGIES / "kitting.owl", ONTOLOGIES / "soap.owl"])
    assert given.failure_modes == load_knowledge().failure_modes != ()
    inspection = kitcomp.load_cell(EXAMPLES / "inspection")
    assert inspection.knowledge.failure_modes == given.failure_modes
    assert kitcomp.load_cell(EXAMPLES / "machine-tending").knowledge.failure_modes == ()


def test_failure_modes_that_do_not_fit_the_actions_are_said_in_a_warning(tmp_path: Path) -> None:
    soap = (ONTOLOGIES / "soap.owl").read_text(encoding="utf-8")
    declared = ('soap#put-kit">\n        <rdf:type '
                'rdf:resource="https://kitcomp.org/ontologies/soap#Action"/>')
    assert soap.count(declared) == 1
    (tmp_path / "soap.owl").write_text(soap.replace(declared, 'soap#put-kit">'), "utf-8")
    with pytest.warns(KitcompWarning, match="fmea.owl: its failure modes do not fit"):
        knowledge = load_knowledge([ONTOLOGIES / "kitting.owl", tmp_path / "soap.owl"])
    assert "put-kit" not in {a.name for a in knowledge.domain.actions}
    assert knowledge.failure_modes == ()


def _run(args: list[str]) -> str:
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, (args, result.output)
    return result.output


@pytest.mark.slow
@needs_java
@pytest.mark.parametrize("name", ["inspection", "machine-tending"])
def test_a_shipped_example_plans_compiles_simulates_and_is_monitored(
        name: str, tmp_path: Path) -> None:
    cell = tmp_path / name
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the copy resolves its own domain: no warning
        write_example(name, cell)
        kitcomp.load_cell(cell)
    out = tmp_path / "plan"
    _run(["plan", str(cell), "-o", str(out)])
    plan = out / "plan.txt"
    steps = plan.read_text(encoding="utf-8")
    new = "inspect-part" if name == "inspection" else "run-cycle"
    assert f"({new} " in steps
    program = tmp_path / "program.xml"
    _run(["commands", str(plan), "--cell", str(cell), "--validate", "-o", str(program)])
    crcl = program.read_text(encoding="utf-8")
    if name == "machine-tending":
        assert "Dwell" in crcl and "RunProgram" in crcl
    _run(["simulate", str(cell), "--plan", str(plan), "-o", str(tmp_path / "run")])
    assert len(list((tmp_path / "run").glob("*.json"))) == len(steps.splitlines()) + 1
    report = _run(["monitor", str(cell), "--twin", "--plan", str(plan),
                   "-o", str(tmp_path / "m")])
    assert "goal-reached" in report


def test_kitcomp_example_offers_the_new_examples(tmp_path: Path) -> None:
    listed = _run(["example"])
    assert {"a2b2c1", "inspection", "machine-tending"} <= set(listed.split())
    cell = tmp_path / "cell"
    _run(["example", "machine-tending", "-o", str(cell)])
    catalog = (cell / "catalog-v001.xml").read_text(encoding="utf-8")
    assert 'uri="machine-tending.owl"' in catalog and "soap-core.owl" in catalog
