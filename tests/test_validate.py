"""kitcomp's own validator (kitcomp.planning.validate) against unified-planning's, the reference.

The two agree on the plans the planner makes and on plans broken on purpose (a step dropped, two
steps swapped, an argument changed); kitcomp's also checks problems unified-planning refuses (a
numeric value the init leaves undefined) and names the step and the condition that failed.
"""

from __future__ import annotations

import importlib
import json
import random
from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

import kitcomp
from kitcomp.cli import main
from kitcomp.errors import LoadError, PlanningError
from kitcomp.model import Compiled, FunctionTerm, PlanStep
from kitcomp.pddl.emit import domain_text, problem_text
from kitcomp.pddl.names import Names
from kitcomp.pddl.read import read_pddl
from kitcomp.planning import plan, unified
from kitcomp.planning.validate import check, check_pddl, validate
from kitcomp.tools.generate import spec_for, write_cell
from tests.conftest import JAVA_MISSING

#: Its tests share costly module fixtures: they run on one core, so each fixture is made
#: once (make test: --dist loadgroup).
pytestmark = pytest.mark.xdist_group(__name__)

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "a2b2c1"
NIST = Path(__file__).resolve().parent / "data" / "nist"  # NIST's files, copied (README there)




class _Both:
    """Both validators on one model, each reading its problem once."""

    def __init__(self, model: Compiled) -> None:
        self.names = Names(model)
        self.pddl = read_pddl(domain_text(model, self.names), problem_text(model, self.names))
        self.up = unified.build_problem(model, self.names)

    def raw(self, steps: list[PlanStep]) -> list[PlanStep]:
        return [PlanStep(self.names.actions.pddl(s.action),
                         tuple(self.names.objects.pddl(a) for a in s.args)) for s in steps]

    def ours(self, steps: list[PlanStep]) -> str | None:
        return check(self.pddl, self.raw(steps))

    def reference(self, steps: list[PlanStep]) -> str | None:
        """unified-planning's verdict (None: valid); a step it cannot even build is invalid."""
        try:
            return unified.validation_message(
                self.up, self.raw(steps))
        except PlanningError as e:
            return str(e)


def _reference(model: Compiled, steps: list[PlanStep]) -> str | None:
    return _Both(model).reference(steps)


def _mutations(steps: tuple[PlanStep, ...], objects: list[str], seed: int,
               count: int) -> list[tuple[str, list[PlanStep]]]:
    """Broken variants of a plan: a step dropped, two neighbours swapped, an argument changed
    (to another object of any type), the last step dropped."""
    rng = random.Random(seed)
    out: list[tuple[str, list[PlanStep]]] = [("drop last", list(steps[:-1]))]
    for _ in range(count):
        i = rng.randrange(len(steps))
        out.append((f"drop {i + 1}", [s for j, s in enumerate(steps) if j != i]))
        j = rng.randrange(len(steps) - 1)
        swapped = list(steps)
        swapped[j], swapped[j + 1] = swapped[j + 1], swapped[j]
        out.append((f"swap {j + 1}", swapped))
        k = rng.randrange(len(steps))
        step = steps[k]
        if step.args:
            a = rng.randrange(len(step.args))
            other = rng.choice([o for o in objects if o != step.args[a]])
            args = (*step.args[:a], other, *step.args[a + 1:])
            changed = list(steps)
            changed[k] = PlanStep(step.action, args)
            out.append((f"argument {a + 1} of step {k + 1} -> {other}", changed))
    return out


def _one_part_too_many(steps: tuple[PlanStep, ...], model: Compiled) -> list[PlanStep] | None:
    """The plan with one more part of a type put into a kit that already has all it needs of
    that type (the capacity comparison must fail), or None without a spare part."""
    used = {s.args[1] for s in steps if s.action == "look-for-part"}
    spare = {a.args[0]: a.args[1] for a in model.problem.init
             if a.predicate == "part-location-partstray" and a.args[0] not in used}
    for i, step in enumerate(steps):
        if step.action != "put-part" or not spare:
            continue
        robot, _part, kit, table, tray = step.args
        later = [s for s in steps[i + 1:] if s.action == "put-part" and s.args[4] == tray
                 and s.args[2] == kit]
        extra = next((p for p, t in sorted(spare.items()) if t == tray), None)
        if later or extra is None:
            continue
        gripper = next(s.args[3] for s in steps if s.action == "take-part")
        return [*steps[:i + 1],
                PlanStep("look-for-part", (robot, extra, tray, gripper)),
                PlanStep("take-part", (robot, extra, tray, gripper, table, kit)),
                PlanStep("put-part", (robot, extra, kit, table, tray)),
                *steps[i + 1:]]
    return None


@pytest.fixture(scope="module")
def a2b2c1() -> Compiled:
    return kitcomp.load(EXAMPLE)


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory,
            a2b2c1: Compiled) -> list[tuple[str, Compiled, tuple[PlanStep, ...]]]:
    """Plans the planner makes: a2b2c1 faithful and lifted, a generated two-kit cell."""
    if JAVA_MISSING:
        pytest.skip(JAVA_MISSING)
    cell = tmp_path_factory.mktemp("cells") / "two_kits"
    write_cell(replace(spec_for(3, 3, 2), stock=4), cell)  # spare parts in every tray
    two = kitcomp.load(cell)
    out = []
    for label, model, formulation in (("a2b2c1 faithful", a2b2c1, "faithful"),
                                      ("a2b2c1 lifted", a2b2c1, "lifted"),
                                      ("two kits lifted", two, "lifted")):
        result = plan(model, formulation=formulation)  # type: ignore[arg-type]
        assert result.solved, result.message
        out.append((label, model, result.steps))
    return out


@pytest.mark.slow
def test_agrees_with_unified_planning_on_the_planners_plans(
        planned: list[tuple[str, Compiled, tuple[PlanStep, ...]]]) -> None:
    for label, model, steps in planned:
        assert _reference(model, list(steps)) is None, label
        assert validate(model, steps) is None, label


@pytest.mark.slow
def test_agrees_with_unified_planning_on_broken_plans(
        planned: list[tuple[str, Compiled, tuple[PlanStep, ...]]]) -> None:
    disagreements = []
    invalid = 0
    for label, model, steps in planned:
        objects = [o.name for o in model.problem.objects]
        both = _Both(model)
        mutations = _mutations(steps, objects, seed=len(steps), count=12)
        extra = _one_part_too_many(steps, model)
        if extra is not None:
            mutations.append(("one part too many", extra))
            assert "[(quantity-kit" in str(both.ours(extra))
        for what, broken in mutations:
            ours, theirs = both.ours(broken), both.reference(broken)
            invalid += ours is not None
            if (ours is None) != (theirs is None):
                disagreements.append(f"{label}, {what}: kitcomp {ours!r}, "
                                     f"unified-planning {theirs!r}")
    assert not disagreements, "\n".join(disagreements)
    assert invalid > 50  # the mutations do break plans: the agreement is not on valid ones only


def test_messages_name_the_step_and_the_condition(
        planned: list[tuple[str, Compiled, tuple[PlanStep, ...]]]) -> None:
    _, model, steps = planned[0]
    take = next(i for i, s in enumerate(steps) if s.action == "take-part")
    dropped = [s for i, s in enumerate(steps) if i != take - 1]  # its look-for-part is gone
    why = validate(model, dropped)
    assert why is not None
    assert why.startswith(f"step {take} ({steps[take].action} ")
    part, tray = steps[take].args[1], steps[take].args[2]
    assert f"precondition (found-part {part} {tray}) is false" in why
    assert validate(model, steps[:-1]) == (
        f"goal not reached after step {len(steps) - 1}: "
        "(kit-location-lbwk kit_a2b2c1 finished_kit_receiver) is false")
    wrong = list(steps)
    wrong[0] = PlanStep(steps[0].action, (steps[0].args[1], steps[0].args[0], steps[0].args[2]))
    assert validate(model, wrong) == (
        f"step 1 ({' '.join((wrong[0].action, *wrong[0].args))}): argument 1 (?robot - Robot) "
        "is tray_gripper, of type EndEffector")


def test_comparisons_show_the_values_they_saw(a2b2c1: Compiled) -> None:
    steps = [PlanStep("put-part", ("robot_1", "part_a_1", "kit_a2b2c1", "work_table_1",
                                   "part_a_tray"))]
    full = dict(a2b2c1.problem.values)
    full[FunctionTerm("quantity-kit", ("kit_a2b2c1", "part_a_tray"))] = 2.0
    model = replace(a2b2c1, problem=replace(a2b2c1.problem, values=tuple(sorted(full.items()))))
    why = validate(model, steps)
    assert why is not None
    assert ("precondition (< (quantity-kit kit_a2b2c1 part_a_tray) (capacity-kit kit_a2b2c1 "
            "part_a_tray)) [(quantity-kit kit_a2b2c1 part_a_tray) is 2, (capacity-kit "
            "kit_a2b2c1 part_a_tray) is 2] is false") in why


@pytest.mark.slow
def test_an_undefined_value_makes_its_comparison_false(
        planned: list[tuple[str, Compiled, tuple[PlanStep, ...]]]) -> None:
    """unified-planning refuses a problem whose init leaves a numeric value undefined; kitcomp's
    validator follows PDDL: a comparison on it is false, changing it is an error."""
    _, model, steps = planned[0]
    capacity = FunctionTerm("capacity-kit", ("kit_a2b2c1", "part_c_tray"))
    values = tuple((t, v) for t, v in model.problem.values if t != capacity)
    undefined = replace(model, problem=replace(model.problem, values=values))
    assert _reference(undefined, list(steps)) is not None
    why = validate(undefined, steps)
    assert why is not None and "(capacity-kit kit_a2b2c1 part_c_tray) is undefined" in why
    put_c = next(i for i, s in enumerate(steps, 1) if s.action == "put-part"
                 and s.args[-1] == "part_c_tray")
    assert why.startswith(f"step {put_c} ")

    quantity = FunctionTerm("quantity-partstray", ("part_c_tray",))
    values = tuple((t, v) for t, v in model.problem.values if t != quantity)
    unknown = replace(model, problem=replace(model.problem, values=values))
    why = validate(unknown, steps)
    assert why is not None
    assert "(decrease (quantity-partstray part_c_tray) 1) changes an undefined value" in why


def test_reads_back_what_kitcomp_writes(a2b2c1: Compiled) -> None:
    names = Names(a2b2c1)
    back = read_pddl(domain_text(a2b2c1, names), problem_text(a2b2c1, names))
    assert back.domain.actions == a2b2c1.domain.actions
    assert back.domain.predicates == a2b2c1.domain.predicates
    assert back.domain.functions == a2b2c1.domain.functions
    assert [(t.name, t.parent) for t in back.domain.types] == \
        [(t.name, t.parent) for t in a2b2c1.domain.types]
    assert [(o.name, o.type) for o in back.problem.objects] == \
        [(o.name, o.type) for o in a2b2c1.problem.objects]
    assert back.problem.init == a2b2c1.problem.init
    assert back.problem.values == a2b2c1.problem.values
    assert back.problem.goal == a2b2c1.problem.goal


def test_a_goal_read_back_is_sorted_and_each_condition_once(a2b2c1: Compiled) -> None:
    """The problem's goal in another order, one condition written twice: the same goal."""
    names = Names(a2b2c1)
    text = problem_text(a2b2c1, names)
    head, goal = text.split("(:goal (and\n", 1)
    conditions = [ln.strip() for ln in goal.splitlines() if ln.strip().startswith("(")]
    conditions[-1] = conditions[-1].removesuffix("))")
    assert len(conditions) == len(a2b2c1.problem.goal) >= 2, goal
    shuffled = [*reversed(conditions), conditions[0]]
    changed = head + "(:goal (and\n    " + "\n    ".join(shuffled) + "))\n)\n"
    back = read_pddl(domain_text(a2b2c1, names), changed)
    assert back.problem.goal == a2b2c1.problem.goal


def test_reads_nist_numeric_domain() -> None:
    """NIST's hand-written numeric domain (`:fluents`, comments after type names) is read."""
    domain = NIST / "domain-fluents.pddl"
    problem = NIST / "problem-fluents-a2b2c1.pddl"
    d, p = domain.read_text(), problem.read_text()
    attach = PlanStep("attach-endeffector", ("robot_1", "tray_gripper", "tray_gripper_holder",
                                             "changing_station_1"))
    take = PlanStep("take-kittray", ("robot_1", "kit_tray_1", "empty_kit_tray_supply",
                                     "tray_gripper", "work_table_1"))
    why = check_pddl(d, p, [attach, take])
    assert why is not None and why.startswith("goal not reached after step 2: ")
    assert check_pddl(d, p, [take, attach]) == (
        "step 1 (take-kittray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper "
        "work_table_1): precondition (endeffector-location-robot tray_gripper robot_1) is false; "
        "precondition (robot-empty robot_1) is false; precondition (robot-with-endeffector "
        "robot_1 tray_gripper) is false")


def test_unknown_names_and_bad_text() -> None:
    model = kitcomp.load(EXAMPLE)
    names = Names(model)
    d, p = domain_text(model, names), problem_text(model, names)
    assert check_pddl(d, p, [PlanStep("fly", ("robot_1",))]) == \
        "step 1 (fly robot_1): the domain has no action fly"
    assert check_pddl(d, p, [PlanStep("attach-eff", ("robot_1",))]) == \
        "step 1 (attach-eff robot_1): attach-eff takes 3 arguments, not 1"
    assert check_pddl(d, p, [PlanStep("attach-eff", ("robot_9", "tray_gripper", "x"))]) == \
        ("step 1 (attach-eff robot_9 tray_gripper x): argument 1 (?robot): the problem has "
         "no object robot_9")
    with pytest.raises(LoadError, match=r"^problem.pddl: line \d+, column \d+: not PDDL"):
        check_pddl(d, p.replace("(:init", "(:init (", 1), [])
    with pytest.raises(LoadError, match="unsupported condition"):
        check_pddl(d.replace(":typing", ":typing :disjunctive-preconditions").replace(
            "(kit-kittray ?kit ?kittray)",
            "(or (kit-kittray ?kit ?kittray) (worktable-empty ?worktable))"), p, [])


@pytest.mark.skipif(JAVA_MISSING is not None, reason=JAVA_MISSING or "")
def test_both_validators_must_agree(monkeypatch: pytest.MonkeyPatch, a2b2c1: Compiled) -> None:
    own = importlib.import_module("kitcomp.planning.validate")  # the module, not the function
    monkeypatch.setattr(own, "validate", lambda model, steps, read=None: "step 3 (x): looks wrong")
    result = plan(a2b2c1, validator="both")
    assert result.status == "error"
    assert result.message.endswith("the validators disagree: kitcomp says step 3 (x): looks "
                                   "wrong; unified-planning says valid")


@pytest.mark.skipif(JAVA_MISSING is not None, reason=JAVA_MISSING or "")
def test_the_validator_is_named_in_json(runner: CliRunner) -> None:
    for validator in ("kitcomp", "unified-planning"):
        result = runner.invoke(main, ["plan", str(EXAMPLE), "--json", "--validator", validator])
        assert result.exit_code == 0, result.output
        doc = json.loads(result.stdout)
        assert doc["validator"] == validator and doc["status"] == "solved"
        assert doc["times"]["validate"] > 0
        assert f"validated by {validator}" in result.stderr
    bad = runner.invoke(main, ["plan", str(EXAMPLE), "--validator", "val"])
    assert bad.exit_code == 2
