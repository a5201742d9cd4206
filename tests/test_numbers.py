"""Numbers are exact end to end: read as written, kept as rationals, written exactly, compared
exactly by kitcomp's validator and the state, as unified-planning's exact validator compares
them; numbers a planner cannot hold are bad input at the file and IRI that holds them."""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

import pytest

import kitcomp
from kitcomp.model import Comparison, Compiled, FunctionTerm, PlanStep
from kitcomp.model.numbers import UnplannableNumber, exact, number_text, plannable, unholdable
from kitcomp.model.state import State
from kitcomp.pddl.emit import problem_text
from kitcomp.pddl.names import Names
from kitcomp.planning import unified
from kitcomp.planning.validate import validate
from tests.conftest import EXAMPLE, ONTOLOGIES, needs_java
from tests.refusals import invoke, nothing_in, refused

DECIMAL = "http://www.w3.org/2001/XMLSchema#decimal"
CAPACITY = "init.capacity-kit.kit_a2b2c1.{}"
IRI = "https://kitcomp.org/examples/a2b2c1#" + CAPACITY


@pytest.mark.parametrize(("written", "value", "text"), [
    ("0.1", Fraction(1, 10), "0.1"),
    ("0.30000000000000004", Fraction(30000000000000004, 10**17), "0.30000000000000004"),
    ("1234567", 1234567, "1234567"),
    ("-2.50", Fraction(-5, 2), "-2.5"),
    ("4.0", 4, "4"),
    ("1e-7", Fraction(1, 10**7), "0.0000001"),
    (".5", Fraction(1, 2), "0.5"),
])
def test_a_number_is_kept_as_written_and_written_back_exactly(
        written: str, value: Fraction | int, text: str) -> None:
    assert exact(written) == value and number_text(exact(written)) == text
    assert unholdable(exact(written)) == ""


def test_a_comparison_prints_its_number_exactly_not_rounded() -> None:
    """1234567 printed as 1.23457e+06 in messages (`:g`)."""
    c = Comparison("<", FunctionTerm("quantity-kit", ("kit_1", "tray_a")), 1234567)
    assert c.text() == "(< (quantity-kit kit_1 tray_a) 1234567)"
    assert Comparison("=", c.left, 0.30000000000000004).text().endswith(" 0.30000000000000004)")


@pytest.mark.parametrize(("written", "why"), [
    ("NaN", "'NaN' is not a finite number"),
    ("-INF", "'-INF' is not a finite number"),
    ("four", "'four' is not a number"),
    ("1e999999999", "beyond the largest number a planner holds"),
    ("1e5000", "'1e5000' is beyond the largest number a planner holds"),
    # past Python's 4,300 digits for int(): its ValueError told of sys.set_int_max_str_digits
    ("9" * 5000, "'99999999999999999999...99999999 \\(5000 characters\\)' is beyond the largest"),
    ("0." + "1" * 5000, "has more digits than a planner's numbers hold"),
    ("1e" + "9" * 5000, "is beyond the largest number a planner holds"),
    ("1e-" + "9" * 5000, "is closer to 0 than a planner's numbers reach"),
])
def test_what_is_no_finite_number_is_refused(written: str, why: str) -> None:
    with pytest.raises(ValueError, match=why):
        exact(written)


@pytest.mark.parametrize(("written", "why"), [
    ("1e400", "beyond the largest number a planner holds"),
    ("9" * 400, "beyond the largest number a planner holds"),
    ("1e-400", "closer to 0 than a planner's numbers reach"),
    ("0.30000000000000005", "it would plan with 0.30000000000000004"),
    ("12345678901234567", "it would plan with 12345678901234568"),
])
def test_a_number_a_double_cannot_hold_as_written_is_named(written: str, why: str) -> None:
    assert why in unholdable(exact(written))


@pytest.mark.parametrize(("written", "unholdable_", "message"), [
    ("abc", False, "'abc' is not a number"),
    ("nan", False, "'nan' is not a finite number"),
    ("1e400", True, "'1e400' is beyond the largest number a planner holds (about 1.8e308)"),
    ("1e-400", True, "'1e-400' is closer to 0 than a planner's numbers reach"),
])
def test_a_number_a_planner_cannot_take_says_which_kind_of_refusal_it_is(
        written: str, unholdable_: bool, message: str) -> None:
    with pytest.raises(UnplannableNumber) as refused_:
        plannable(written)
    assert refused_.value.unholdable is unholdable_
    assert str(refused_.value).startswith(message)
    assert (refused_.value.why in str(refused_.value)) if unholdable_ else not refused_.value.why
    assert plannable("0.3") == Fraction(3, 10)


def test_state_values_go_to_json_and_back_exactly() -> None:
    term = FunctionTerm("quantity-kit", ("kit_1", "tray_a"))
    state = State((), {term: exact("0.30000000000000004") + exact("0.1")})
    doc = state.to_json()
    assert doc["values"] == [["quantity-kit", "kit_1", "tray_a", "0.40000000000000004"]]
    assert State.from_json(doc).values == state.values


# ------------------------------------------------------------- the reproductions of the issue


def _cell(tmp_path: Path, capacity_a: str) -> tuple[Path, Path, Path, Path]:
    """The example with put-part adding 0.1 to a kit's quantity and capacities
    `capacity_a` / 0.2 / 0.1: ontologies, init and goal files."""
    soap = (ONTOLOGIES / "soap.owl").read_text(encoding="utf-8")
    increase = (f'<soap:hasFunction_Update>increase</soap:hasFunction_Update>\n        '
                f'<soap:hasFunction_Value rdf:datatype="{DECIMAL}">1<')
    assert soap.count(increase) == 1
    (tmp_path / "soap.owl").write_text(soap.replace(increase, increase[:-2] + "0.1<"),
                                       encoding="utf-8")
    (tmp_path / "kitting.owl").write_bytes((ONTOLOGIES / "kitting.owl").read_bytes())
    init = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    for tray, value in (("part_a_tray", capacity_a), ("part_b_tray", "0.2"),
                        ("part_c_tray", "0.1")):
        init, n = re.subn(rf'({re.escape(CAPACITY.format(tray))}"/><Literal datatypeIRI='
                          rf'"{DECIMAL}">)[^<]*<', rf"\g<1>{value}<", init)
        assert n == 1
    (tmp_path / "init.owl").write_text(init, encoding="utf-8")
    (tmp_path / "goal.owl").write_bytes((EXAMPLE / "goal.owl").read_bytes())
    return tmp_path / "kitting.owl", tmp_path / "soap.owl", tmp_path / "init.owl", \
        tmp_path / "goal.owl"


def _model(files: tuple[Path, Path, Path, Path]) -> Compiled:
    return kitcomp.load(init=files[2], goal=files[3], ontologies=list(files[:2]))


def _three_a_parts() -> list[PlanStep]:
    """The example's plan with a third part A put into the kit (capacity 0.3: 3 x 0.1)."""
    steps = [PlanStep(*_words(line)) for line in
             (EXAMPLE / "runs" / "part-dropped" / "plan.txt").read_text().splitlines()
             if line.strip()]
    last_a = max(i for i, s in enumerate(steps) if s.action == "put-part" and "part_a_tray"
                 in s.args)
    robot, _, kit, table, tray = steps[last_a].args
    gripper = next(s.args[3] for s in steps if s.action == "take-part")
    extra = [PlanStep("look-for-part", (robot, "part_a_3", tray, gripper)),
             PlanStep("take-part", (robot, "part_a_3", tray, gripper, table, kit)),
             PlanStep("put-part", (robot, "part_a_3", kit, table, tray))]
    return [*steps[:last_a + 1], *extra, *steps[last_a + 1:]]


def _words(line: str) -> tuple[str, tuple[str, ...]]:
    words = line.split("(", 1)[1].rstrip(")").split()
    return words[0], tuple(words[1:])


@pytest.mark.parametrize(("capacity", "valid"), [("0.3", True), ("0.30000000000000004", False)])
def test_kitcomps_validator_agrees_with_unified_plannings_exact_one(
        capacity: str, valid: bool, tmp_path: Path) -> None:
    """Floats made the first valid (0.1 + 0.1 + 0.1 == 0.30000000000000004) and the second
    not; PDDL's (and unified-planning's) rationals say the opposite."""
    model = _model(_cell(tmp_path, capacity))
    steps = _three_a_parts()
    names = Names(model)
    up = unified.validation_message(unified.build_problem(model, names), [
        PlanStep(names.actions.pddl(s.action), tuple(names.objects.pddl(a) for a in s.args))
        for s in steps])
    ours = validate(model, steps)
    assert (up is None) == valid and (ours is None) == valid, (ours, up)
    if not valid:
        assert ours is not None and "goal not reached" in ours and "is 0.3," in ours


def test_the_problem_file_writes_the_numbers_as_written(tmp_path: Path) -> None:
    text = problem_text(_model(_cell(tmp_path, "0.30000000000000004")))
    assert "(capacity-kit kit_a2b2c1 part_a_tray) 0.30000000000000004)" in text
    assert "(capacity-kit kit_a2b2c1 part_c_tray) 0.1)" in text


@needs_java
@pytest.mark.parametrize(("capacity", "code"), [("0.3", 0), ("0.30000000000000004", 5)])
def test_plan_gives_the_exact_verdict(capacity: str, code: int, tmp_path: Path) -> None:
    """Exit 0 with a plan unified-planning rejects, and exit 5 on a solvable problem, before."""
    files = _cell(tmp_path, capacity)
    result = invoke(["plan", *files[:2], "--init", files[2], "--goal", files[3]])
    assert result.exit_code == code, result.stderr
    if code == 5:
        assert "does not validate" in result.stderr


# --------------------------------------------------------------------------- bad numbers

HUGE = "9" * 400


@pytest.mark.parametrize(("written", "said"), [
    ("NaN", "'NaN' is not a finite number"),
    ("INF", "'INF' is not a finite number"),
    ("1e400", "'1e400' is beyond the largest number a planner holds"),
    (HUGE, "(400 characters)' is beyond the largest number a planner holds"),
    ("1e-400", "'1e-400' is closer to 0 than a planner's numbers reach"),
    ("0.30000000000000005", "has more digits than a planner's numbers hold"),
])
def test_a_number_no_planner_holds_is_bad_input_in_owl(written: str, said: str,
                                                       tmp_path: Path) -> None:
    files = _cell(tmp_path, written)
    out = tmp_path / "out"
    line = refused(invoke(["compile", *files[:2], "--init", files[2], "--goal", files[3],
                           "-o", out]), files[2], f"<{IRI.format('part_a_tray')}>", (said,))
    assert "hasFunction_Value" in line
    nothing_in(out)


@pytest.mark.parametrize(("written", "said"), [
    (HUGE, "is beyond the largest number a planner holds"),
    ("0.30000000000000005", "it would plan with 0.30000000000000004"),
    ("INF", "'INF' is not a valid value"),
])
def test_a_number_no_planner_holds_is_bad_input_in_an_xml_value(written: str, said: str,
                                                                tmp_path: Path) -> None:
    text = (EXAMPLE / "xml" / "init.xml").read_text(encoding="utf-8")
    good = "<ReferenceParameterName>part_a_tray</ReferenceParameterName>\n    <Value>2</Value>"
    assert good in text
    init = tmp_path / "init.xml"
    init.write_text(text.replace(good, good.replace(">2<", f">{written}<"), 1), encoding="utf-8")
    out = tmp_path / "out"
    refused(invoke(["compile", "--init", init, "--goal", EXAMPLE / "xml" / "goal.xml",
                    "-o", out]), init, None, (said,))
    nothing_in(out)


@needs_java
def test_a_number_no_planner_holds_in_pddl_is_bad_input(tmp_path: Path) -> None:
    """A 400-digit integer in --problem was an OverflowError (exit 3)."""
    model = kitcomp.load(EXAMPLE)
    names = Names(model)
    from kitcomp.pddl.emit import domain_text

    domain, problem = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    domain.write_text(domain_text(model, names), encoding="utf-8")
    text = problem_text(model, names)
    assert "part_a_tray) 2)" in text
    problem.write_text(text.replace("part_a_tray) 2)", f"part_a_tray) {HUGE})", 1),
                       encoding="utf-8")
    refused(invoke(["plan", "--domain", domain, "--problem", problem]), problem, None,
            ("is beyond the largest number a planner holds",))


@pytest.mark.parametrize("written", ["NaN", "1e400"])
def test_a_number_no_planner_holds_in_an_action_is_bad_input(written: str,
                                                             tmp_path: Path) -> None:
    """NaN in put-part's increase planned to exit 1 "unsolvable"."""
    files = _cell(tmp_path, "0.3")
    soap = files[1].read_text(encoding="utf-8")
    assert soap.count(">0.1<") == 1
    files[1].write_text(soap.replace(">0.1<", f">{written}<"), encoding="utf-8")
    out = tmp_path / "out"
    refused(invoke(["compile", *files[:2], "--init", files[2], "--goal", files[3], "-o", out]),
            files[1], "<https://kitcomp.org/ontologies/soap#put-part.eff.increase.quantity-kit>",
            (f"hasFunction_Value {written!r}",))
    nothing_in(out)
