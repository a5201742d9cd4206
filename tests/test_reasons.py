"""Why a problem has no plan (kitcomp.planning.reasons): the capacity slip, a goal no action can
reach, NIST's a2b2c1 problem, shared supplies; and no reason for any problem that has a plan."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import pytest
from benchmarks.reasons import with_part_d
from benchmarks.variants import state_capacity

import kitcomp
from kitcomp.errors import PlanningError
from kitcomp.model import Atom, Comparison, Compiled, FunctionTerm, Literal, PlanResult
from kitcomp.model.reason import Bound, Unreachable
from kitcomp.planning.files import read_first
from kitcomp.planning.lifted import abstraction
from kitcomp.planning.reasons import explain_unsolvable, explained, quick_reason
from kitcomp.resources import data_dir, examples
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import EXAMPLE, ROOT
from .random_models import random_model, solvable, supply_model

NIST = ROOT / "tests" / "data" / "nist"


def test_the_capacity_slip_names_the_kit_the_tray_and_both_numbers(tmp_path: Path) -> None:
    model = kitcomp.load(with_part_d(tmp_path / "cell"))
    assert model.problem.object_type("part_d_4") == "Part"
    reason = explain_unsolvable(model)
    assert isinstance(reason, Bound)
    assert reason.text().startswith(
        "capacity-kit kit_a2b2c1 part_d_tray is 6; quantity-kit kit_a2b2c1 part_d_tray can "
        "reach at most 4: put-part adds 1 for each (part-location-robot ?part robot_1) it uses "
        "up, take-part makes that hold once for each (part-location-partstray ?part "
        "part_d_tray), and the init has 4 (part_d_1, part_d_2, part_d_3, part_d_4)")
    assert (reason.needed, reason.reachable, reason.rising) == (6, 4, True)
    assert reason.terms == (FunctionTerm("quantity-kit", ("kit_a2b2c1", "part_d_tray")),)
    assert reason.target_terms == (FunctionTerm("capacity-kit", ("kit_a2b2c1", "part_d_tray")),)
    assert [u.action for u in reason.limit] == ["put-part", "take-part"]
    assert reason.objects == ("part_d_1", "part_d_2", "part_d_3", "part_d_4")
    doc = reason.to_json()
    assert (doc["kind"], doc["needed"], doc["reachable"], doc["supply"]) == ("bound", 6, 4, 4)
    assert doc["limit"][1] == {"action": "take-part", "initially": 4,
                               "uses": "(part-location-partstray ?part part_d_tray)"}


def test_as_many_as_the_tray_holds_is_no_slip(tmp_path: Path) -> None:
    assert explain_unsolvable(kitcomp.load(with_part_d(tmp_path / "cell", 4, 4))) is None


def _without_kit_gripping(model: Compiled) -> Compiled:
    gone = Atom("endeffector-type-kit", ("tray_gripper", "kit_a2b2c1"))
    return replace(model, problem=replace(model.problem, init=tuple(
        a for a in model.problem.init if a != gone)))


def test_a_goal_no_action_can_reach_names_its_missing_support() -> None:
    reason = explain_unsolvable(_without_kit_gripping(kitcomp.load(EXAMPLE)))
    assert isinstance(reason, Unreachable)
    assert reason.goal == Literal(Atom("kit-location-lbwk", ("kit_a2b2c1",
                                                            "finished_kit_receiver")))
    assert [(n.action, n.condition.text() if n.condition else None) for n in reason.chain] == [
        ("put-kit", "(kit-location-robot kit_a2b2c1 ?robot)"),
        ("take-kit", "(endeffector-type-kit ?endeffector kit_a2b2c1)")]
    assert reason.end == "absent"
    assert reason.text() == (
        "(kit-location-lbwk kit_a2b2c1 finished_kit_receiver) can never hold: put-kit would "
        "make it hold but needs (kit-location-robot kit_a2b2c1 ?robot); take-kit would make "
        "that hold but needs (endeffector-type-kit ?endeffector kit_a2b2c1), which no action "
        "makes hold and the init does not state")


def test_a_reason_needing_the_relaxation_is_found_after_the_planner() -> None:
    """The quick check before planning does not relax; once the planner says unsolvable, or
    runs out of time, the whole analysis does, and a proof turns a time-out into unsolvable."""
    model = _without_kit_gripping(kitcomp.load(EXAMPLE))
    assert quick_reason(model) is None
    for status, said in (("unsolvable", "ENHSP: Problem unsolvable"),
                         ("timeout", "no plan within 1 s")):
        result = explained(PlanResult(status, (), "enhsp", "", {"plan": 1.0}, said), model)
        assert result.status == "unsolvable" and isinstance(result.reason, Unreachable)
        assert result.message.startswith(f"{said}; no plan exists: (kit-location-lbwk ")
        assert result.times["explain"] > 0
    error = PlanResult("error", (), "enhsp", "", {}, "the JVM was killed")
    assert explained(error, model) is error  # a crash proves nothing: nothing is looked for
    assert explained(PlanResult("timeout"), kitcomp.load(EXAMPLE)).status == "timeout"


def test_nists_a2b2c1_problem_is_explained() -> None:
    files = read_first(NIST / "domain-fluents.pddl", NIST / "problem-fluents-a2b2c1.pddl")
    assert files.model is not None
    reason = explain_unsolvable(files.model)
    assert isinstance(reason, Unreachable)
    assert reason.goal.text() == ("(= (quantity-kit kit_a2b2c1 part_a_tray) "
                                  "(capacity-kit kit_a2b2c1 part_a_tray))")
    assert [s.text() for s in reason.spans] == [
        "(quantity-kit kit_a2b2c1 part_a_tray) is always 0",
        "(capacity-kit kit_a2b2c1 part_a_tray) is always 2"]
    assert reason.moves == FunctionTerm("quantity-kit", ("kit_a2b2c1", "part_a_tray"))
    last = reason.chain[-1]
    assert (last.action, last.condition, reason.end) == (
        "take-part", Literal(Atom("partstray-has-part", ("?partstray", "?part"))), "absent")
    assert "which no action makes hold and the init does not state" in reason.text()


def _generated(tmp_path: Path, part_types: int, per_kit: int, kits: int) -> Path:
    cell = tmp_path / f"cell_{part_types}_{per_kit}_{kits}"
    write_cell(spec_for(part_types, per_kit, kits), cell)
    return cell


def test_kits_asking_more_than_their_shared_tray_holds(tmp_path: Path) -> None:
    """Each of 3 kits alone could get its 2 parts A (the tray holds 6); asking 3 for one kit
    asks 7 of the tray in all."""
    cell = _generated(tmp_path, 2, 4, 3)
    state_capacity(cell / "init.owl", "kit_a2b2_2", "part_a_tray", 3)
    reason = explain_unsolvable(kitcomp.load(cell))
    assert isinstance(reason, Bound)
    assert (reason.needed, reason.reachable, reason.supply) == (7, 6, 6)
    assert [t.args for t in reason.terms] == [(f"kit_a2b2_{i}", "part_a_tray")
                                              for i in (1, 2, 3)]
    assert reason.text().startswith(
        "capacity-kit ?kit part_a_tray asks 7 in all over 3 Kits (2 each, 3 for kit_a2b2_2); "
        "quantity-kit ?kit part_a_tray can rise by at most 6 in all: put-part adds 1")


def test_a_goal_met_from_the_start_asks_nothing_of_a_shared_supply() -> None:
    """Three objects are free once: the levels can rise by 3 in all. Level o1 starts at 2 and
    is asked at least 1 (nothing more to do); o2 and o3 ask 2 and 1: solvable."""
    def level(o: str) -> FunctionTerm:
        return FunctionTerm("level", (o,))

    model = supply_model({"o1": 2.0}, [Comparison(">=", level("o1"), 1.0),
                                       Comparison("=", level("o2"), 2.0),
                                       Comparison("=", level("o3"), 1.0)])
    assert solvable(model)
    assert explain_unsolvable(model) is None and quick_reason(model) is None
    short = supply_model({"o1": 2.0}, [Comparison(">=", level("o1"), 1.0),
                                       Comparison("=", level("o2"), 2.0),
                                       Comparison("=", level("o3"), 2.0)])
    assert solvable(short) is False
    reason = quick_reason(short)
    assert isinstance(reason, Bound)
    assert (reason.needed, reason.reachable, len(reason.goals)) == (4, 3, 2)


def _solvable_cells(tmp_path: Path) -> list[tuple[str, Compiled]]:
    cells = [(name, kitcomp.load(data_dir("examples") / name)) for name in examples()]
    cells.append(("a2b2c1 xml", kitcomp.load(init=EXAMPLE / "xml" / "init.xml",
                                              goal=EXAMPLE / "xml" / "goal.xml")))
    soap = [NIST / "soapClasses.owl", NIST / "soapInstances.owl",
            NIST / "kittingWorkstationClasses.owl"]
    with warnings.catch_warnings():  # NIST's quirks, each said in one warning line
        warnings.simplefilter("ignore")
        cells.append(("nist init1", kitcomp.load(ontologies=soap,
                                                  init=NIST / "kittingInstancesInit1.owl",
                                                  goal=NIST / "kittingInstancesGoal1.owl")))
    for size in ((3, 6, 1), (5, 50, 2), (5, 10, 6), (1, 1, 1), (26, 26, 1)):
        cells.append((f"generated {size}", kitcomp.load(_generated(tmp_path, *size))))
    cells.append(("as many as held", kitcomp.load(with_part_d(tmp_path / "d", 4, 4))))
    return cells


@pytest.mark.slow
def test_no_reason_for_any_cell_that_has_a_plan(tmp_path: Path) -> None:
    """Every shipped and generated cell has a plan (the planning tests find them): neither it
    nor its lifted (counted) formulation gets a reason."""
    for name, model in _solvable_cells(tmp_path):
        try:
            lifted = abstraction(model).lifted
        except PlanningError:  # no counted formulation (machine-tending has no Part class)
            lifted = None
        for way in (explain_unsolvable, quick_reason):
            assert way(model) is None, name
            assert lifted is None or way(lifted) is None, f"{name}, lifted"


@pytest.mark.slow
@pytest.mark.parametrize("counting", [False, True])
def test_never_a_reason_where_a_search_finds_a_plan(counting: bool) -> None:
    """Random models decided by a complete search: every one with a plan gets no reason, and
    the reasons found (on models the search proves unsolvable) are many."""
    found = {True: 0, False: 0}
    for seed in range(150):
        model = random_model(seed, counting)
        reason = explain_unsolvable(model)
        quick = quick_reason(model)
        verdict = solvable(model)
        if verdict:
            assert reason is None and quick is None, (seed, (reason or quick).text())
        elif verdict is False:
            found[reason is not None] += 1
        if reason is not None:
            assert reason.text() and reason.to_json()["text"] == reason.text()
    assert found[True] > 2 * found[False]


@pytest.mark.slow
@pytest.mark.parametrize("counting", [False, True])
def test_never_a_reason_where_a_search_finds_a_plan_many(counting: bool) -> None:
    """2,000 more random models: only a model given a reason can break the rule, so only those
    are searched, within 2,000 states (on seeds 150-750 every verdict is the one 20,000 give)."""
    searched = 0
    for seed in range(150, 2150):
        model = random_model(seed, counting)
        if explain_unsolvable(model) is None and quick_reason(model) is None:
            continue
        searched += 1
        assert not solvable(model, limit=2_000), seed
    assert searched > 500
