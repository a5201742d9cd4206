"""NIST's PDDL as input: requirements declared and not used, numeric values left undefined, and
a problem that is truly unsolvable, said so with its reason."""

from __future__ import annotations

import json
import warnings
from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.errors import KitcompWarning
from kitcomp.model import KittingObject
from kitcomp.pddl.requirements import drop_unused_requirements

from .conftest import ROOT, needs_java

NIST = ROOT / "tests" / "data" / "nist"
SOAP = [NIST / "soapClasses.owl", NIST / "soapInstances.owl",
        NIST / "kittingWorkstationClasses.owl"]
INIT, GOAL = NIST / "kittingInstancesInit1.owl", NIST / "kittingInstancesGoal1.owl"


def test_unused_requirements_are_dropped_and_positions_kept() -> None:
    domain = (NIST / "domain-fluents.pddl").read_text(encoding="utf-8")
    problem = (NIST / "problem-fluents-a2b2c1.pddl").read_text(encoding="utf-8")
    kept, dropped = drop_unused_requirements(domain, problem)
    assert dropped == [":derived-predicates", ":action-costs"]
    assert len(kept) == len(domain) and kept.count("\n") == domain.count("\n")
    assert ":derived-predicates" not in kept and ":fluents" in kept and ":typing" in kept


def test_used_requirements_stay() -> None:
    domain = ("(define (domain d) (:requirements :strips :action-costs :derived-predicates)\n"
              "(:functions (total-cost)) (:derived (p) (q)))")
    assert drop_unused_requirements(domain, "") == (domain, [])
    assert drop_unused_requirements("(define (domain d))", "") == ("(define (domain d))", [])


def _plan(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, ["plan", *args])
    return result.exit_code, result.stdout, result.stderr


@needs_java
def test_nists_hand_written_problem_is_truly_unsolvable_and_says_why() -> None:
    code, _, err = _plan("--domain", str(NIST / "domain-fluents.pddl"),
                         "--problem", str(NIST / "problem-fluents-a2b2c1.pddl"),
                         "--validator", "both")
    assert code == 1
    lines = err.splitlines()
    assert (f"kitcomp: warning: {NIST / 'domain-fluents.pddl'}: requirements "
            ":derived-predicates, :action-costs are declared but not used (no derived "
            "predicate, no action cost); dropped before unified-planning reads the file") in lines
    assert lines[-1].startswith("kitcomp: unsolvable: no plan exists: (= (quantity-kit "
                                "kit_a2b2c1 part_a_tray) (capacity-kit kit_a2b2c1 part_a_tray)) "
                                "can never hold")
    assert ("take-part would make that hold but needs (partstray-has-part ?partstray ?part), "
            "which no action makes hold and the init does not state") in lines[-1]


def _spare_box_problem(tmp_path: Path) -> Path:
    """The problem kitcomp derives from Init1/Goal1, with one more box of kits: its count and
    capacity are left undefined, as NIST's problem files leave values they never use."""
    assert CliRunner().invoke(main, ["compile", *map(str, SOAP), "--init", str(INIT),
                                     "--goal", str(GOAL), "-o", str(tmp_path)]).exit_code == 0
    path = tmp_path / "problem.pddl"
    text = path.read_text(encoding="utf-8").replace(
        "finished_kit_receiver - LargeBoxWithKits", "finished_kit_receiver spare_box - "
        "LargeBoxWithKits")
    path.write_text(text, encoding="utf-8")
    return path


def test_files_are_read_by_kitcomp_even_for_unified_planning_alone(tmp_path: Path) -> None:
    """kitcomp's reader reads the files before any planner runs, whoever validates; a construct
    outside its subset is left to unified-planning's reader, and kitcomp's validator, needed
    later, refuses the files then."""
    from kitcomp.errors import LoadError
    from kitcomp.planning.files import model_of, read_first

    domain, problem = NIST / "domain-kitting.pddl", _spare_box_problem(tmp_path)
    assert read_first(domain, problem, need_model=False).model == read_first(domain,
                                                                             problem).model
    either = tmp_path / "either.pddl"
    either.write_text(domain.read_text(encoding="utf-8").replace(
        "?kit - Kit", "?kit - (either Kit KitTray)", 1), encoding="utf-8")
    later = read_first(either, problem, need_model=False)
    assert later.model is None
    with pytest.raises(LoadError, match="more than one type"):
        model_of(later)


@pytest.mark.slow
@needs_java
@pytest.mark.parametrize("validator", ["both", "unified-planning"])
def test_an_undefined_numeric_value_is_validated_by_kitcomp_instead(tmp_path: Path,
                                                                    validator: str) -> None:
    problem = _spare_box_problem(tmp_path)
    code, out, err = _plan("--domain", str(NIST / "domain-kitting.pddl"), "--problem",
                           str(problem), "--validator", validator, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert (doc["status"], doc["validator"]) == ("solved", "kitcomp")
    said = [ln for ln in err.splitlines() if "undefined" in ln]
    assert said == ["kitcomp: warning: unified-planning cannot validate a problem whose initial "
                    "state leaves a numeric value undefined ((capacity-of-kits-in-lbwk "
                    "spare_box), (quantity-of-kits-in-lbwk spare_box) has none); the plan is "
                    "validated by kitcomp's own validator instead"]


def test_a_model_with_an_undefined_value_is_validated_by_kitcomp(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from kitcomp.perception.cell import load_cell
    from kitcomp.planning import refusals

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = load_cell(None, SOAP, INIT, GOAL).compiled
    objects = tuple(sorted((*model.problem.objects,
                            KittingObject("spare_box", "LargeBoxWithKits", "spare_box")),
                           key=lambda o: o.name))
    spare = replace(model, problem=replace(model.problem, objects=objects))
    assert refusals.validator_for_model(model, "both") == "both"
    with pytest.warns(KitcompWarning, match=r"\(capacity-of-kits-in-lbwk spare_box\)"):
        assert refusals.validator_for_model(spare, "both") == "kitcomp"
