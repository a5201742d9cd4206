"""The typed model: a bad model cannot be built; names map to PDDL and back."""

from __future__ import annotations

import dataclasses
import re
from fractions import Fraction

import pytest

from kitcomp.model import (
    Action,
    Atom,
    Comparison,
    Compiled,
    Domain,
    FunctionDef,
    FunctionTerm,
    KittingClass,
    KittingObject,
    Literal,
    NumericEffect,
    Parameter,
    PredicateDef,
    Problem,
)
from kitcomp.pddl.names import NameMap, safe

ROBOT = Parameter("robot", "Robot")


def _action(**changes: object) -> Action:
    fields: dict[str, object] = {
        "name": "wave",
        "parameters": (ROBOT,),
        "precondition": (Literal(Atom("robot-empty", ("robot",))),),
        "effect": (Literal(Atom("robot-empty", ("robot",)), False),),
    }
    fields.update(changes)
    return Action(**fields)  # type: ignore[arg-type]


def test_values_are_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        _action().name = "other"  # type: ignore[misc]


def test_predicate_with_three_parameters_cannot_be_built() -> None:
    with pytest.raises(ValueError, match="at most 2"):
        PredicateDef("p", ("A", "B", "C"))


def test_comparison_sides_are_terms_or_numbers() -> None:
    total = FunctionTerm("total-cost", ())
    assert FunctionDef("total-cost", ()).params == ()
    c = Comparison("<=", total, 3)
    assert c.right == 3 and isinstance(c.right, int) and c.terms() == (total,)
    assert Comparison("<=", total, 0.1).right == Fraction(1, 10)  # exact, as written
    with pytest.raises(ValueError, match="a function term or a number"):
        Comparison("<", total, "3")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="a function term or a number"):
        Comparison("<", True, total)  # type: ignore[arg-type]


def test_action_cannot_use_a_variable_it_does_not_declare() -> None:
    with pytest.raises(ValueError, match=r"\?part, not one of its parameters"):
        _action(effect=(Literal(Atom("part-location-robot", ("part", "robot"))),))


def test_action_needs_an_effect() -> None:
    with pytest.raises(ValueError, match="no effect"):
        _action(effect=())


def test_action_parameters_are_unique() -> None:
    with pytest.raises(ValueError, match="repeats"):
        _action(parameters=(ROBOT, ROBOT))


def test_comparators_and_updates_are_checked() -> None:
    term = FunctionTerm("quantity-kit", ("kit", "tray"))
    with pytest.raises(ValueError, match="comparator"):
        Comparison("!=", term, term)
    with pytest.raises(ValueError, match="numeric update"):
        NumericEffect("multiply", term, 2)


def test_domain_sections_must_be_sorted_and_unique() -> None:
    robot = KittingClass("Robot", "urn:Robot", "SolidObject")
    solid = KittingClass("SolidObject", "urn:SolidObject")
    with pytest.raises(ValueError, match="sorted"):
        Domain("d", (solid, robot), (), (), ())
    domain = Domain("d", (robot, solid), (EMPTY,), (), (_action(),))
    assert domain.ancestors("Robot") == ("Robot", "SolidObject")
    assert domain.is_subtype("Robot", "SolidObject")
    assert not domain.is_subtype("SolidObject", "Robot")


EMPTY = PredicateDef("robot-empty", ("Robot",))
TYPES = (KittingClass("Robot", "urn:Robot"),)


@pytest.mark.parametrize(("predicates", "functions", "action", "said"), [
    ((), (), _action(), "action wave uses predicate robot-empty, which the domain does not "
     "declare"),
    ((PredicateDef("robot-empty", ("Robot", "Robot")),), (), _action(),
     "action wave uses predicate robot-empty with 1 argument(s); it takes 2"),
    ((EMPTY,), (), _action(effect=(NumericEffect("increase", FunctionTerm("waves", ("robot",)),
                                                 1),)),
     "action wave uses function waves, which the domain does not declare"),
    ((EMPTY,), (FunctionDef("waves", ()),),
     _action(precondition=(Comparison("<", FunctionTerm("waves", ("robot",)), 3),)),
     "action wave uses function waves with 1 argument(s); it takes 0"),
    ((PredicateDef("robot-empty", ("Gripper",)),), (), _action(),
     "predicate robot-empty takes a parameter of type Gripper, which the domain does not "
     "declare"),
])
def test_a_domain_cannot_use_what_it_does_not_declare(
        predicates: tuple[PredicateDef, ...], functions: tuple[FunctionDef, ...], action: Action,
        said: str) -> None:
    with pytest.raises(ValueError) as error:
        Domain("d", TYPES, predicates, functions, (action,))
    assert str(error.value) == said


def test_a_problem_cannot_name_objects_it_does_not_have() -> None:
    robot = KittingObject("robot_1", "Robot", "")
    goal = (Literal(Atom("robot-empty", ("robot_1",))),)
    with pytest.raises(ValueError, match=re.escape(
            "init fact (robot-empty robot_2) names robot_2, which is not an object of problem p")):
        Problem("p", "d", (robot,), (Atom("robot-empty", ("robot_2",)),), (), goal)
    with pytest.raises(ValueError, match=re.escape("goal condition (< (waves robot_9) 3) names")):
        Problem("p", "d", (robot,), (), (), (Comparison("<", FunctionTerm("waves", ("robot_9",)),
                                                          3),))
    problem = Problem("p", "d", (robot,), (Atom("robot-empty", ("robot_1",)),), (), goal)
    domain = Domain("d", TYPES, (EMPTY,), (), (_action(),))
    assert Compiled(domain, problem).problem is problem
    with pytest.raises(ValueError, match=r"init fact \(robot-empty robot_1\) uses predicate "
                       "robot-empty with 1 argument"):
        Compiled(dataclasses.replace(domain, predicates=(
            PredicateDef("robot-empty", ("Robot", "Robot")),), actions=()), problem)
    with pytest.raises(ValueError, match="object robot_1 is of type Robot, which domain d"):
        Compiled(dataclasses.replace(domain, types=(KittingClass("Arm", "urn:Arm"),),
                                     predicates=(), actions=()), problem)


def test_problem_needs_a_goal() -> None:
    with pytest.raises(ValueError, match="empty goal"):
        Problem("p", "d", (), (), (), ())


def test_safe_names_are_valid_pddl() -> None:
    assert safe("robot_1") == "robot_1"
    assert safe("1st robot") == "x1st_robot"
    assert safe("gripper#2") == "gripper_2"


def test_name_map_is_two_way_and_case_insensitive() -> None:
    names = NameMap(["Part_A", "part_a", "tray 1"])
    pddl = {names.pddl(n) for n in ("Part_A", "part_a", "tray 1")}
    assert len({p.lower() for p in pddl}) == 3
    for original in ("Part_A", "part_a", "tray 1"):
        assert names.original(names.pddl(original)) == original
        assert names.original(names.pddl(original).upper()) == original
