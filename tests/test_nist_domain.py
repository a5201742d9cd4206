"""NIST's SOAP dialect: the domain compiled from NIST's soapClasses.owl + soapInstances.owl is the
domain NIST's own generator wrote from the same file (domain-kitting.pddl), action by action."""

from __future__ import annotations

import io
import warnings
from pathlib import Path
from typing import Any

import pytest

from kitcomp.loaders import load_knowledge
from kitcomp.model import Domain
from kitcomp.model.knowledge import Knowledge
from kitcomp.pddl.emit import write_domain
from kitcomp.pddl.names import Names

from .conftest import ROOT
from .refusals import invoke, nothing_in, refusal

#: Its tests share costly module fixtures: they run on one core, so each fixture is made
#: once (make test: --dist loadgroup).
pytestmark = pytest.mark.xdist_group(__name__)

NIST = ROOT / "tests" / "data" / "nist"
SOAP_FILES = [NIST / "soapClasses.owl", NIST / "soapInstances.owl",
              NIST / "kittingWorkstationClasses.owl"]


@pytest.fixture(scope="module")
def knowledge() -> Knowledge:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_knowledge(SOAP_FILES)


def _text(domain: Domain) -> str:
    out = io.StringIO()
    write_domain(domain, out, Names(domain))
    return out.getvalue()


def _parse(text: str) -> Any:
    from pddl.parser.domain import DomainParser

    return DomainParser()(text)


def _items(formula: Any) -> list[Any]:
    from pddl.logic.base import And

    return list(formula.operands) if isinstance(formula, And) else [formula]


def _normal(item: Any, position: dict[str, int]) -> tuple[object, ...]:
    """A condition or effect with variables replaced by their parameter's position, names in
    lower case (PDDL names are case-insensitive), numbers as floats."""
    from pddl.logic.base import Not
    from pddl.logic.functions import NumericFunction, NumericValue
    from pddl.logic.predicates import Predicate

    def arg(t: Any) -> object:
        if isinstance(t, NumericValue):
            return float(t.value)
        if isinstance(t, NumericFunction):
            return (str(t.name).lower(), tuple(position[str(v.name)] for v in t.terms))
        return position[str(t.name)]

    if isinstance(item, Not):
        return ("not", *_normal(item.argument, position))
    if isinstance(item, Predicate):
        return ("atom", str(item.name).lower(), tuple(arg(t) for t in item.terms))
    operands = getattr(item, "operands", None)
    if operands is None:
        operands = (item.function, item.value)  # increase / decrease
    return (type(item).__name__, tuple(arg(o) for o in operands))


def _actions(domain: Any) -> dict[str, dict[str, object]]:
    out = {}
    for action in domain.actions:
        position = {str(v.name): i for i, v in enumerate(action.parameters)}
        out[str(action.name).lower()] = {
            "parameter types": [sorted(str(t).lower() for t in v.type_tags)
                                for v in action.parameters],
            "precondition": sorted(map(str, (_normal(c, position)
                                             for c in _items(action.precondition)))),
            "effect": sorted(map(str, (_normal(e, position) for e in _items(action.effect)))),
        }
    return out


@pytest.fixture(scope="module")
def nists() -> dict[str, dict[str, object]]:
    return _actions(_parse((NIST / "domain-kitting.pddl").read_text(encoding="utf-8")))


@pytest.fixture(scope="module")
def ours(knowledge: Knowledge) -> dict[str, dict[str, object]]:
    return _actions(_parse(_text(knowledge.domain)))


def test_the_same_actions(ours: dict[str, Any], nists: dict[str, Any]) -> None:
    assert sorted(ours) == sorted(nists)
    assert len(ours) == 10


@pytest.mark.parametrize("action", ["attach-endeffector", "create-kit", "detach-endeffector",
                                    "look-for-part", "place-kit", "place-kittray", "place-part",
                                    "take-kit", "take-kittray", "take-part"])
def test_each_action_equals_nists(action: str, ours: dict[str, Any],
                                  nists: dict[str, Any]) -> None:
    assert ours[action] == nists[action]


def test_the_same_predicates_and_functions(knowledge: Knowledge) -> None:
    nist = _parse((NIST / "domain-kitting.pddl").read_text(encoding="utf-8"))
    theirs = {(str(p.name).lower(), tuple(str(sorted(v.type_tags)[0]).lower() for v in p.terms))
              for p in nist.predicates}
    assert {(p.name.lower(), tuple(t.lower() for t in p.params))
            for p in knowledge.domain.predicates} == theirs
    assert len(theirs) == 33
    functions = {(str(f.name).lower(), len(f.terms)) for f in nist.functions}
    assert {(f.name.lower(), len(f.params)) for f in knowledge.domain.functions} == functions
    assert knowledge.domain.function("part-found-flag").params == ()
    assert knowledge.domain.name == "kitting-domain"


def test_numeric_conditions_compare_with_constants_and_functions(knowledge: Knowledge) -> None:
    from kitcomp.model import Comparison, FunctionTerm

    take_part = knowledge.domain.action("take-part")
    assert Comparison(">", FunctionTerm("quantity-of-parts-in-partstray", ("partstray",)),
                      0.0) in take_part.precondition
    take_kit = knowledge.domain.action("take-kit")
    assert Comparison("=", FunctionTerm("current-quantity-of-parts-in-kit", ("kit",)),
                      FunctionTerm("final-quantity-of-parts-in-kit", ("kit",))
                      ) in take_kit.precondition


def test_the_emitted_domain_is_read_by_unified_planning(knowledge: Knowledge,
                                                        tmp_path: Path) -> None:
    from unified_planning.io import PDDLReader

    path = tmp_path / "domain.pddl"
    path.write_text(_text(knowledge.domain), encoding="utf-8")
    problem = PDDLReader().parse_problem(str(path))
    assert {a.name.lower() for a in problem.actions} == {
        "attach-endeffector", "create-kit", "detach-endeffector", "look-for-part", "place-kit",
        "place-kittray", "place-part", "take-kit", "take-kittray", "take-part"}


def _broken(tmp_path: Path, old: str, new: str, count: int = 1) -> list[Path]:
    """NIST's SOAP files with `old` replaced by `new` in soapInstances.owl (`count` times)."""
    import re

    text = (NIST / "soapInstances.owl").read_text(encoding="utf-8")
    changed, n = re.subn(old, new, text, count=count)
    assert n == count, old
    path = tmp_path / "soapInstances.owl"
    path.write_text(changed, encoding="utf-8")
    return [NIST / "soapClasses.owl", path, NIST / "kittingWorkstationClasses.owl"]


KTW = "http://www.nist.gov/el/ontologies/kittingWorkstationClasses.owl#"
BROKEN = {
    "an action with no parameter set": (
        r"ObjectPropertyAssertion\(soap:hasTakePart_ActionParameterSet\s+:take-part :\S+\)", "",
        6, f"<{KTW}take-part>: action take-part has no ActionParameterSet"),
    "a group whose relation is missing": (
        r"ObjectPropertyAssertion\(soap:hasSG1_PartHasRefObjectPartsTray_StateRelation\s+\S+ "
        r":PartiallyIn\)", "", 1,
        f"<{KTW}SG1_part-has-physicalLocation-refObject-partsTray>: predicate group links to 0 "
        "state relations; exactly 1 is needed"),
    "a group whose relation is no relation": (
        r"(hasSG1_PartHasRefObjectPartsTray_StateRelation\s+\S+ ):PartiallyIn\)",
        r"\1:Nowhere)", 1,
        f"<{KTW}SG1_part-has-physicalLocation-refObject-partsTray>: predicate group links to 0 "
        f"state relations (<{KTW}Nowhere> is no state relation)"),
    "an unparsable RCC8Set": (
        r'"X-EC or Y-EC or Z-EC"', '"X-EC or or Y-EC"', 1,
        f"<{KTW}InContactWith>: state relation InContactWith: RCC8Set 'X-EC or or Y-EC' cannot "
        "be read: unexpected 'or' at column 9"),
    "an RCC8Set test that is no test": (
        r'"X-EC or Y-EC or Z-EC"', '"X-EC or Y-Touching"', 1,
        "RCC8Set 'X-EC or Y-Touching' cannot be read: 'Y-Touching' at column 9 is not a test"),
    "a precondition member of a class named ...NamedIndividual": (
        r"ClassAssertion\(soap:F2DGreaterTakeKitTray :f2d-TakeKitTray\)",
        "ClassAssertion(soap:StrayNamedIndividual :f2d-TakeKitTray)", 1,
        f"links to <{KTW}f2d-TakeKitTray> (StrayNamedIndividual); a Precondition holds"),
    "a parameter type that is no class": (
        r'(hasActionParameterSet_ActionParameter :robot-TakePart\s+)"Robot"', r'\1"Robto"', 1,
        f"<{KTW}robot-TakePart>: parameter of action take-part: 'Robto' is no class of the "
        "Kitting ontology"),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(BROKEN))
def test_bad_input_in_nists_dialect_is_one_error_naming_the_iri(case: str,
                                                                tmp_path: Path) -> None:
    from kitcomp.errors import ModelError

    old, new, count, expected = BROKEN[case]
    files = _broken(tmp_path, old, new, count)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ModelError) as error:
            load_knowledge(files)
    assert expected in error.value.message()
    assert "\n" not in error.value.message()


@pytest.mark.parametrize(("prop", "value", "datatype", "said"), [
    ("hasFunctionToDecimalBool_DecimalNumber", "NaN", "decimal", "'NaN' is not a finite number"),
    ("hasFunctionToDecimalBool_DecimalNumber", "1e400", "double",
     "'1e400' is beyond the largest number a planner holds"),
    ("hasActionParameterSet_ActionParameterPosition", "INF", "double",
     "'INF' is not a finite number"),
])
def test_a_number_that_is_not_finite_is_refused_naming_the_iri(
        prop: str, value: str, datatype: str, said: str, tmp_path: Path) -> None:
    files = _broken(tmp_path, rf"(DataPropertyAssertion\(soap:{prop} (:\S+)\s+)\"[^\"]*\"\S+\)",
                    rf'\1"{value}"^^xsd:{datatype})')
    out = tmp_path / "out"
    result = invoke(["compile", *files, "--init", NIST / "kittingInstancesInit1.owl",
                     "--goal", NIST / "kittingInstancesGoal1.owl", "-o", out])
    errors = "".join(ln for ln in result.stderr.splitlines(keepends=True)
                     if not ln.startswith("kitcomp: warning: "))  # NIST's comment lines, imports
    line = refusal(errors, result.stdout, result.exit_code, files[1], None,
                   (f"{prop} {said}",))
    assert f"<{KTW}" in line
    nothing_in(out)


def test_kitcomp_compile_writes_nists_domain(tmp_path: Path,
                                             nists: dict[str, dict[str, object]]) -> None:
    """The command a user runs: its domain.pddl is NIST's generator's, action by action."""
    from click.testing import CliRunner

    from kitcomp.cli import main

    result = CliRunner().invoke(main, ["compile", *map(str, SOAP_FILES),
                                       "--init", str(NIST / "kittingInstancesInit1.owl"),
                                       "--goal", str(NIST / "kittingInstancesGoal1.owl"),
                                       "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    written = _actions(_parse((tmp_path / "domain.pddl").read_text(encoding="utf-8")))
    assert written == nists


def _compile(tmp_path: Path, soap: list[Path], name: str) -> tuple[str, str, str]:
    from click.testing import CliRunner

    from kitcomp.cli import main

    out = tmp_path / name
    result = CliRunner().invoke(main, ["compile", *map(str, soap),
                                       "--init", str(NIST / "kittingInstancesInit1.owl"),
                                       "--goal", str(NIST / "kittingInstancesGoal1.owl"),
                                       "-o", str(out)])
    assert result.exit_code == 0, result.output
    return ((out / "domain.pddl").read_text(encoding="utf-8"),
            (out / "problem.pddl").read_text(encoding="utf-8"), result.stderr)


def test_nists_soap_xml_twin_is_the_same_model(tmp_path: Path) -> None:
    """soapInstances.xml (root SOAP), read through NIST's soap.xsd, gives the very domain.pddl
    (and problem.pddl) that soapInstances.owl gives."""
    domain, problem, err = _compile(tmp_path, [NIST / "soapInstances.xml"], "xml")
    assert (domain, problem) == _compile(tmp_path, [NIST / "soapInstances.owl"], "owl")[:2]
    assert (f"kitcomp: warning: {NIST / 'soapInstances.xml'}: schemaLocation "
            "../xmlSchemas/soap.xsd does not exist here; read soap.xsd beside the file instead"
            ) in err.splitlines()


def test_nists_soap_xml_without_its_schema_is_refused(tmp_path: Path) -> None:
    import shutil

    from click.testing import CliRunner

    from kitcomp.cli import main

    copy = tmp_path / "soapInstances.xml"
    shutil.copy(NIST / "soapInstances.xml", copy)
    result = CliRunner().invoke(main, ["compile", str(copy),
                                       "--init", str(NIST / "kittingInstancesInit1.owl"),
                                       "--goal", str(NIST / "kittingInstancesGoal1.owl"),
                                       "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == (
        f"kitcomp: {copy}: NIST's SOAP XML is read through its schema; neither its "
        "schemaLocation (../xmlSchemas/soap.xsd) nor soap.xsd beside it is found")
    assert not (tmp_path / "out").exists()


def _soap_xml_compile(soap: Path, out: Path) -> Any:
    return invoke(["compile", soap, "--init", NIST / "kittingInstancesInit1.owl",
                   "--goal", NIST / "kittingInstancesGoal1.owl", "-o", out])


def test_nists_soap_schema_is_read_within_the_size_limit(tmp_path: Path) -> None:
    import shutil

    from kitcomp.loaders.sniff import MAX_FILE_BYTES

    copy = tmp_path / "soapInstances.xml"
    shutil.copy(NIST / "soapInstances.xml", copy)
    with (tmp_path / "soap.xsd").open("wb") as f:  # sparse: takes no room on the disk
        f.truncate(MAX_FILE_BYTES + 1)
    out = tmp_path / "out"
    result = _soap_xml_compile(copy, out)
    errors = [ln for ln in result.stderr.splitlines() if not ln.startswith("kitcomp: warning:")]
    assert result.exit_code == 2
    assert errors == [f"kitcomp: {tmp_path / 'soap.xsd'}: file is {MAX_FILE_BYTES + 1} bytes, "
                      f"over the limit of {MAX_FILE_BYTES}"]
    nothing_in(out)


def test_nameless_elements_on_one_line_stay_apart(tmp_path: Path) -> None:
    """NIST's SOAP XML on one line, two parameter sets without a Name: each is its own."""
    import re
    import shutil

    text = (NIST / "soapInstances.xml").read_text(encoding="utf-8")
    text, n = re.subn(r"(<ActionParameterSet>)\s*<Name>[^<]*</Name>", r"\1", text, count=2)
    assert n == 2
    one_line = re.sub(r">\s+<", "><", text)
    assert one_line.count("\n") < 10  # the root element's attributes; then one line
    (tmp_path / "soapInstances.xml").write_text(one_line, encoding="utf-8")
    shutil.copy(NIST / "soap.xsd", tmp_path)
    shutil.copy(NIST / "kittingWorkstation.xsd", tmp_path)
    result = _soap_xml_compile(tmp_path / "soapInstances.xml", tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    expected, _, _ = _compile(tmp_path, [NIST / "soapInstances.xml"], "as-nist-wrote-it")
    assert (tmp_path / "out" / "domain.pddl").read_text(encoding="utf-8") == expected


@pytest.mark.parametrize("case", ["a parameter type that is no class",
                                  "an unparsable RCC8Set"])
def test_bad_input_in_nists_dialect_exits_2_with_one_line(case: str, tmp_path: Path) -> None:
    from click.testing import CliRunner

    from kitcomp.cli import main

    old, new, count, expected = BROKEN[case]
    files = _broken(tmp_path, old, new, count)
    result = CliRunner().invoke(main, ["compile", *map(str, files),
                                       "--init", str(NIST / "kittingInstancesInit1.owl"),
                                       "--goal", str(NIST / "kittingInstancesGoal1.owl"),
                                       "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    errors = [ln for ln in result.stderr.splitlines() if not ln.startswith("kitcomp: warning")]
    assert len(errors) == 1 and expected in errors[0]
    assert "Traceback" not in result.output
