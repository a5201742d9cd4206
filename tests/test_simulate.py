"""The twin: a dry run of the whole a2b2c1 plan keeps every spatial condition true, step by step."""

from __future__ import annotations

from pathlib import Path

import pytest

from kitcomp import load_cell
from kitcomp.execution.fmea import diagnose
from kitcomp.execution.kinematics import Kinematics
from kitcomp.execution.twin import scene_json, start_scene
from kitcomp.loaders.plan import parse_step, read_cell_plan
from kitcomp.loaders.scene import parse_scene
from kitcomp.model.cell import Cell
from kitcomp.model.knowledge import Knowledge
from kitcomp.perception.checks import action_literals, run_checks
from kitcomp.perception.evaluate import Evaluator
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import EXAMPLE, needs_java

PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"


@pytest.fixture(scope="module")
def cell() -> Cell:
    return load_cell(EXAMPLE)


@pytest.fixture(scope="module")
def knowledge(cell: Cell) -> Knowledge:
    return cell.knowledge


def _plan(cell: Cell) -> tuple:
    return read_cell_plan(PLAN, cell.compiled)


def _twin(cell: Cell) -> Kinematics:
    return Kinematics(cell, start_scene(cell))


def _failures(knowledge: Knowledge, twin: Kinematics, text: str, phase: str) -> list[tuple]:
    literals = action_literals(knowledge, parse_step(text), phase)
    checks = run_checks(Evaluator(knowledge, twin.scene), literals, False)
    return [(c.predicate, c.args, c.expected) for c in checks if not c.ok]


def test_every_step_of_the_plan_checks_out_in_the_twin(cell: Cell, knowledge: Knowledge) -> None:
    twin = _twin(cell)
    for step in _plan(cell):
        text = " ".join((step.action, *step.args))
        assert _failures(knowledge, twin, text, "pre") == [], f"before {text}"
        twin.step(step)
        assert _failures(knowledge, twin, text, "post") == [], f"after {text}"
    ev = Evaluator(knowledge, twin.scene)
    assert ev.holds("kit-location-lbwk", ("kit_a2b2c1", "finished_kit_receiver"))
    for part in ("part_a_1", "part_a_2", "part_b_1", "part_b_2", "part_c_1"):
        assert ev.holds("part-location-kit", (part, "kit_a2b2c1")), part


def test_a_dropped_part_is_detected_and_named(cell: Cell, knowledge: Knowledge) -> None:
    twin = _twin(cell)
    steps = _plan(cell)
    for step in steps[:8]:
        twin.step(step)
    put = steps[8]
    twin.step(put, failure="drop")
    text = " ".join((put.action, *put.args))
    failed = _failures(knowledge, twin, text, "post")
    assert failed == [("part-location-kit", ("part_b_1", "kit_a2b2c1"), True)]
    step = parse_step(text)
    checks = run_checks(Evaluator(knowledge, twin.scene), action_literals(knowledge, step, "post"),
                        False)
    assert [d.mode.name for d in diagnose(knowledge, step, "post", checks)] == ["part-dropped"]


def test_snapshots_of_the_twin_read_back_the_same(cell: Cell) -> None:
    import json

    twin = _twin(cell)
    for step in _plan(cell)[:3]:
        twin.step(step)
    again = parse_scene(json.dumps(scene_json(twin.scene)), "twin.json")
    for a, b in zip(twin.scene.objects, again.objects, strict=True):
        assert a.name == b.name and a.lo == pytest.approx(b.lo) and a.hi == pytest.approx(b.hi)


def test_simulate_starts_from_a_workstation_xml_file(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from kitcomp.cli import main

    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["simulate", str(EXAMPLE), "--scene",
                                       str(EXAMPLE / "workstation.xml"), "--plan", str(PLAN),
                                       "--steps", "2", "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    assert sorted(p.name for p in out.glob("*.json")) == [
        "000-initial.json", "001-attach-eff.json", "002-take-kit-tray.json"]


@needs_java
def test_a_planner_time_out_in_simulate_exits_4_and_writes_nothing(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from kitcomp.cli import main

    out = tmp_path / "out"
    # a 54-part order: no planner, however warm its process, plans it within 0.01 s
    order = tmp_path / "order"
    write_cell(spec_for(3, 6, 3), order)
    result = CliRunner().invoke(main, ["simulate", str(order), "--timeout", "0.01",
                                       "-o", str(out)])
    assert result.exit_code == 4, result.stderr
    assert result.stderr.startswith("kitcomp: the planner timed out: no plan within 0.01 s")
    assert not out.exists()
    given = CliRunner().invoke(main, ["simulate", str(EXAMPLE), "--scene",
                                      str(EXAMPLE / "scenes" / "00-initial.json"), "--plan",
                                      str(PLAN), "--timeout", "5", "-o", str(out)])
    assert given.exit_code == 2
    assert given.stderr == "kitcomp: --timeout is for the planner; with --plan nothing is " \
        "planned\n"
