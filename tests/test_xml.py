"""XML instance files in the kitcomp schemas: the a2b2c1 twin, bad input, workstation scenes,
and `kitcomp convert` round trips.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

import kitcomp
from kitcomp.cli import main
from kitcomp.loaders.registry import syntax_of
from kitcomp.loaders.scene import read_any_scene, read_scene
from kitcomp.model.scene import Scene
from kitcomp.tools.convert import owl_to_xml

from .conftest import EXAMPLE, ONTOLOGIES

XML_CELL = EXAMPLE / "xml"
WORKSTATION = EXAMPLE / "workstation.xml"
INITIAL = EXAMPLE / "scenes" / "00-initial.json"
PDDL = ("domain.pddl", "problem.pddl")
QUICK = 10.0
KIT_NS = "https://kitcomp.org/schemas/kitting"
SOAP_NS = "https://kitcomp.org/schemas/soap"
CELL = "https://kitcomp.org/examples/a2b2c1#"
NOISE = re.compile(r"Traceback|Error\(|Exception|lxml|etree|\\n")


def _run(runner: CliRunner, argv: list[str]) -> tuple[Result, float]:
    started = time.perf_counter()
    result = runner.invoke(main, argv, env={"KITCOMP_DEBUG": None})
    return result, time.perf_counter() - started


def _one_line(result: Result, file: Path, where: str | None, *words: str) -> str:
    """The refusal's form: status 2, one line naming `file` (and `where`) first, nothing else."""
    assert result.exit_code == 2, (result.exit_code, result.stderr, result.stdout)
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    line = lines[0]
    assert not NOISE.search(line), line
    assert line.startswith(f"kitcomp: {file}: "), line
    if where is not None:
        assert line.startswith(f"kitcomp: {file}: {where}: ") or \
            line.startswith(f"kitcomp: {file}: {where} "), line
    for word in words:
        assert word in line, (word, line)
    return line


def _line_of(path: Path, needle: str) -> str:
    for number, text in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if needle in text:
            return f"line {number}"
    raise AssertionError(f"{needle!r} not in {path}")


def _edit(path: Path, old: str, new: str, count: int = 1) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text, old
    path.write_text(text.replace(old, new, count), encoding="utf-8")


# ------------------------------------------------------------------ the a2b2c1 twin in XML


def test_the_xml_files_are_told_from_their_content() -> None:
    assert syntax_of(XML_CELL / "init.xml") == "kitxml"
    assert syntax_of(XML_CELL / "goal.xml") == "kitxml"
    assert syntax_of(WORKSTATION) == "kitxml"


def test_the_xml_twin_gives_the_same_model_and_pddl() -> None:
    owl = kitcomp.load(EXAMPLE)
    xml = kitcomp.load(XML_CELL)
    assert xml == owl
    assert kitcomp.emit_domain(xml) == kitcomp.emit_domain(owl)
    assert kitcomp.emit_problem(xml) == kitcomp.emit_problem(owl)


def test_compile_of_the_xml_folder_writes_byte_identical_pddl(
    runner: CliRunner, tmp_path: Path
) -> None:
    for cell, out in ((EXAMPLE, "owl"), (XML_CELL, "xml")):
        result = runner.invoke(main, ["compile", str(cell), "-o", str(tmp_path / out)])
        assert result.exit_code == 0, result.stderr
    for name in PDDL:
        assert (tmp_path / "xml" / name).read_bytes() == (tmp_path / "owl" / name).read_bytes()


@pytest.mark.parametrize("init, goal", [(XML_CELL / "init.xml", EXAMPLE / "goal.owl"),
                                        (EXAMPLE / "init.owl", XML_CELL / "goal.xml")])
def test_xml_and_owl_files_mix(init: Path, goal: Path) -> None:
    reference = kitcomp.load(EXAMPLE)
    mixed = kitcomp.load(ontologies=[ONTOLOGIES / "kitting.owl", ONTOLOGIES / "soap.owl"],
                         init=init, goal=goal)
    assert kitcomp.emit_problem(mixed) == kitcomp.emit_problem(reference)


@pytest.mark.skipif(shutil.which("java") is None, reason="the ENHSP planner needs Java")
def test_plan_takes_the_xml_twin_as_it_takes_the_owl_files(runner: CliRunner) -> None:
    xml = runner.invoke(main, ["plan", str(XML_CELL), "--timeout", "300"])
    owl = runner.invoke(main, ["plan", str(EXAMPLE), "--timeout", "300"])
    assert xml.exit_code == owl.exit_code == 0, xml.stderr
    assert xml.stdout == owl.stdout
    assert "(put-kit robot_1 kit_a2b2c1 finished_kit_receiver)" in xml.stdout


def test_the_shipped_twin_is_what_convert_writes() -> None:
    """examples/a2b2c1/xml holds exactly the converter's output: the two stay the same cell."""
    for name in ("init", "goal"):
        written = owl_to_xml(EXAMPLE / f"{name}.owl")
        shipped = (XML_CELL / f"{name}.xml").read_text(encoding="utf-8")
        assert written == shipped, f"examples/a2b2c1/xml/{name}.xml is not convert's output"


def test_the_twin_keeps_what_owl_leaves_unknown_as_nil() -> None:
    text = (XML_CELL / "init.xml").read_text(encoding="utf-8")
    robot = text[text.index("<Name>robot_1</Name>"):]
    robot = robot[: robot.index("</Object>")]
    assert '<MaximumLoadWeight xsi:nil="true"/>' in robot


def test_a_folder_with_an_owl_and_an_xml_init_is_ambiguous(
    runner: CliRunner, tmp_path: Path
) -> None:
    cell = tmp_path / "cell"
    cell.mkdir()
    for path in (EXAMPLE / "init.owl", XML_CELL / "init.xml", EXAMPLE / "goal.owl"):
        shutil.copy(path, cell / path.name)
    result, _ = _run(runner, ["compile", str(cell), "-o", str(tmp_path / "out")])
    _one_line(result, cell, None, "more than one init file", "init.owl", "init.xml")


def test_a_domain_file_in_xml_adds_actions(runner: CliRunner, tmp_path: Path) -> None:
    """A KittingDomain file read with the ontologies: its actions join the domain."""
    actions = tmp_path / "recount.xml"
    actions.write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<s:KittingDomain xmlns:s="{SOAP_NS}" xml:base="https://kitcomp.org/ontologies/soap">
  <Name>kitting-domain</Name>
  <Action>
    <Name>recount</Name>
    <ParameterList>
      <Name>recount.parameters</Name>
      <Parameter><Name>recount.robot</Name><Class>Robot</Class><Position>1</Position></Parameter>
    </ParameterList>
    <Precondition>
      <Name>recount.precondition</Name>
      <NotPredicate>
        <Name>recount.pre.not.robot-empty</Name>
        <Kind>robot-empty</Kind>
        <TargetParameterName>recount.robot</TargetParameterName>
      </NotPredicate>
    </Precondition>
    <Effect>
      <Name>recount.effect</Name>
      <Predicate><Name>recount.eff.part-not-searched</Name><Kind>part-not-searched</Kind></Predicate>
    </Effect>
  </Action>
</s:KittingDomain>
""", encoding="utf-8")
    result = runner.invoke(main, ["compile", str(ONTOLOGIES / "kitting.owl"),
                                  str(ONTOLOGIES / "soap.owl"), str(actions),
                                  "--init", str(XML_CELL / "init.xml"),
                                  "--goal", str(XML_CELL / "goal.xml"),
                                  "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.stderr
    assert "11 actions" in result.stdout
    domain = (tmp_path / "out" / "domain.pddl").read_text()
    action = domain[domain.index("(:action recount"):]
    assert "(not (robot-empty ?robot))" in action
    assert "(part-not-searched)" in action


# ------------------------------------------------------------------ bad XML input, refused

@dataclass
class Bad:
    file: Path
    where: str | None
    words: tuple[str, ...]


Case = Callable[[Path], Bad]
CASES: dict[str, Case] = {}


def case(func: Case) -> Case:
    CASES[func.__name__.removeprefix("case_")] = func
    return func


_DECL = '<?xml version="1.0" encoding="UTF-8"?>\n'


@case
def case_not_well_formed(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>kitting-goal</Nmae>")
    return Bad(goal, _line_of(goal, "</Nmae>"), ("not well-formed XML", "tag mismatch"))


@case
def case_cut_short(cell: Path) -> Bad:
    init = cell / "init.xml"
    text = init.read_text(encoding="utf-8")
    init.write_text(text[: len(text) // 2], encoding="utf-8")
    return Bad(init, None, ("line ", "not well-formed XML"))


@case
def case_schema_invalid_value(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "<Comparator>=</Comparator>", "<Comparator>==</Comparator>")
    return Bad(goal, _line_of(goal, "<Comparator>==</Comparator>"),
               ("element <Comparator>", "'=='", "kitcomp XML schema"))


@case
def case_schema_invalid_number(cell: Path) -> Bad:
    init = cell / "init.xml"
    _edit(init, "<Value>2</Value>", "<Value>two</Value>")
    return Bad(init, _line_of(init, "<Value>two</Value>"),
               ("element <Value>", "'two'", "xs:decimal"))


@case
def case_schema_unknown_element(cell: Path) -> Bad:
    init = cell / "init.xml"
    _edit(init, "<SkuName>sku_part_a</SkuName>", "<Sku>sku_part_a</Sku>")
    return Bad(init, _line_of(init, "<Sku>sku_part_a</Sku>"),
               ("element <Sku>", "not expected"))


@case
def case_schema_missing_element(cell: Path) -> Bad:
    init = cell / "init.xml"
    text = init.read_text(encoding="utf-8")
    start = text.index("<Name>robot_1</Name>")
    block = text[start:text.index("</Object>", start)]
    init.write_text(text.replace(block, block.replace(
        '<MaximumLoadWeight xsi:nil="true"/>', "")), encoding="utf-8")
    return Bad(init, None, ("Missing child element", "MaximumLoadWeight"))


@case
def case_duplicate_name(cell: Path) -> Bad:
    init = cell / "init.xml"
    _edit(init, "<Name>part_a_2</Name>", "<Name>part_a_1</Name>")
    return Bad(init, None, ("part_a_1", "Duplicate"))


@case
def case_unknown_xsi_type(cell: Path) -> Bad:
    init = cell / "init.xml"
    _edit(init, 'xsi:type="k:RobotType"', 'xsi:type="k:AndroidType"')
    return Bad(init, _line_of(init, "k:AndroidType"), ("AndroidType",))


@case
def case_goal_names_an_unknown_object(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "<ReferenceParameterName>finished_kit_receiver</ReferenceParameterName>",
          "<ReferenceParameterName>finished_kit_reciever</ReferenceParameterName>")
    return Bad(goal, _line_of(goal, "<Predicate>"),
               (f"<{CELL}finished_kit_reciever>", "is not an object declared in the init file"))


@case
def case_external_entity(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, _DECL, _DECL + '<!DOCTYPE s:KittingGoal [<!ENTITY xxe SYSTEM '
          '"file:///etc/passwd">]>\n')
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>&xxe;</Name>")
    return Bad(goal, "line 2", ("entity 'xxe' is external", "not allowed"))


@case
def case_external_dtd(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, _DECL, _DECL + '<!DOCTYPE s:KittingGoal SYSTEM "http://example.com/evil.dtd">\n')
    return Bad(goal, "line 2", ("external DTD", "not allowed"))


def _laughs() -> str:
    entities = ['<!ENTITY lol "lol">'] + [
        f'<!ENTITY lol{i} "{("&lol" + (str(i - 1) if i > 1 else "") + ";") * 10}">'
        for i in range(1, 10)]
    return "<!DOCTYPE s:KittingGoal [\n" + "\n".join(entities) + "\n]>\n"


@case
def case_billion_laughs(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, _DECL, _DECL + _laughs())
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>&lol9;</Name>")
    return Bad(goal, _line_of(goal, "<!ENTITY lol1 "),
               ("entity 'lol1' refers to other entities", "not allowed"))


@case
def case_plain_internal_entity(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, _DECL, _DECL + '<!DOCTYPE s:KittingGoal [<!ENTITY g "kitting-goal">]>\n')
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>&g;</Name>")
    return Bad(goal, "line 2", ("DOCTYPE declaration", "no DTD and no entities"))


@case
def case_one_gigabyte(cell: Path) -> Bad:
    """A sparse 1 GB file: refused by its size, never read (truncate writes no data)."""
    goal = cell / "goal.xml"
    goal.unlink()
    with goal.open("wb") as f:
        f.write(_DECL.encode())
        f.truncate(1024 ** 3)
    return Bad(goal, None, ("file is 1073741824 bytes", "over the limit"))


@case
def case_nested_too_deep(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>kitting-goal</Name>\n" + "<a>" * 80
          + "</a>" * 80)
    return Bad(goal, _line_of(goal, "<a><a>"), ("nested 65 elements deep", "limit of 64"))


@case
def case_nested_past_the_parser_limit(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "<Name>kitting-goal</Name>", "<Name>kitting-goal</Name>\n" + "<a>" * 300
          + "</a>" * 300)
    return Bad(goal, _line_of(goal, "<a><a>"), ("nested more than 256 deep",))


@case
def case_another_namespace(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, f'xmlns:s="{SOAP_NS}"', 'xmlns:s="http://example.com/kitting"')
    return Bad(goal, _line_of(goal, "<s:KittingGoal"),
               ("in namespace http://example.com/kitting", "not in kitcomp's"))


@case
def case_unknown_root(cell: Path) -> Bad:
    goal = cell / "goal.xml"
    _edit(goal, "KittingGoal", "KittingGoals", count=2)
    return Bad(goal, None, ("XML root element <s:KittingGoals>", "neither rdf:RDF"))


@pytest.fixture
def xml_cell(tmp_path: Path) -> Path:
    cell = tmp_path / "cell"
    shutil.copytree(XML_CELL, cell)
    return cell


def _compile_argv(cell: Path) -> list[str]:
    return ["compile", "--init", str(cell / "init.xml"), "--goal", str(cell / "goal.xml"),
            "-o", str(cell.parent / "out")]


@pytest.mark.parametrize("name", list(CASES))
def test_bad_xml_is_refused_in_one_line(name: str, runner: CliRunner, xml_cell: Path) -> None:
    bad = CASES[name](xml_cell)
    result, seconds = _run(runner, _compile_argv(xml_cell))
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    _one_line(result, bad.file, bad.where or None, *bad.words)
    out = xml_cell.parent / "out"
    assert not out.exists() or not list(out.iterdir())
    assert seconds < QUICK, f"took {seconds:.1f} s"


@pytest.mark.parametrize("name", ["billion_laughs", "external_entity", "one_gigabyte",
                                  "schema_invalid_value"])
def test_a_real_process_prints_one_line(name: str, xml_cell: Path) -> None:
    bad = CASES[name](xml_cell)
    env = {k: v for k, v in os.environ.items() if k != "KITCOMP_DEBUG"}
    done = subprocess.run([sys.executable, "-m", "kitcomp.cli", *_compile_argv(xml_cell)],
                          capture_output=True, text=True, env=env, timeout=120, check=False)
    assert done.returncode == 2, done.stderr
    assert done.stdout == ""
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"kitcomp: {bad.file}: "), lines
    assert "Traceback" not in done.stderr


def test_the_one_gigabyte_file_is_sparse(xml_cell: Path) -> None:
    """The case must not write a gigabyte to disk."""
    CASES["one_gigabyte"](xml_cell)
    goal = xml_cell / "goal.xml"
    assert goal.stat().st_size == 1024 ** 3
    if hasattr(os.stat_result, "st_blocks"):
        assert goal.stat().st_blocks * 512 < 1024 * 1024


def test_an_entity_hidden_past_the_first_megabyte_is_still_refused(tmp_path: Path) -> None:
    """The DOCTYPE check before parsing reads the first MiB; the parser never expands entities
    and the loader refuses any DOCTYPE it finds."""
    from kitcomp.errors import LoadError
    from kitcomp.loaders.xml import parse_xml

    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    text = (XML_CELL / "goal.xml").read_text(encoding="utf-8")
    text = text.replace(_DECL, _DECL + "<!--" + "x" * 1_100_000 + "-->\n<!DOCTYPE s:KittingGoal "
                        f'[<!ENTITY xxe SYSTEM "file://{secret}">]>\n')
    path = tmp_path / "goal.xml"
    path.write_text(text.replace("<Name>kitting-goal</Name>", "<Name>&xxe;</Name>"))
    with pytest.raises(LoadError) as caught:
        parse_xml(path.read_bytes(), path)
    assert "line 3: DOCTYPE declaration" in str(caught.value)
    assert "TOPSECRET" not in str(caught.value)


# ------------------------------------------------------------------ workstation files as scenes


def _by_name(scene: Scene) -> dict[str, object]:
    return {o.name: o for o in scene.objects}


def _geometry(scene: Scene) -> dict[str, object]:
    """The objects without what the file declares besides the geometry."""
    from dataclasses import replace

    return {o.name: replace(o, declared=()) for o in scene.objects}


def test_the_workstation_file_is_the_initial_scene() -> None:
    xml, warnings = read_any_scene(WORKSTATION)
    json_scene = read_scene(INITIAL)
    assert _geometry(xml) == _by_name(json_scene)
    # the file's location types say more than the geometry: the trays are on the parts stand
    assert xml.get("part_b_tray").declared == (("On", "parts_stand"),)
    assert xml.tolerance == json_scene.tolerance
    assert warnings == ()  # in no namespace: NIST's format, read by element name as documented


def _output(runner: CliRunner, argv: list[str]) -> Result:
    result = runner.invoke(main, argv)
    assert result.exit_code in (0, 1), result.stderr
    return result


def test_check_predicates_reads_the_workstation_as_the_json_scene(runner: CliRunner) -> None:
    xml = _output(runner, ["check-predicates", str(WORKSTATION)])
    js = _output(runner, ["check-predicates", str(INITIAL)])
    assert xml.stdout.splitlines()[:-1] == js.stdout.splitlines()[:-1]
    assert xml.stdout.splitlines()[-1].replace(str(WORKSTATION), str(INITIAL)) == \
        js.stdout.splitlines()[-1]
    assert xml.stderr == ""  # no namespace: NIST's format, read as documented, every run silent
    assert js.stderr == ""


def test_a_workstation_in_a_foreign_namespace_is_read_with_a_warning(runner: CliRunner,
                                                                     tmp_path: Path) -> None:
    foreign = tmp_path / "workstation.xml"
    foreign.write_text(WORKSTATION.read_text(encoding="utf-8").replace(
        "<KittingWorkstation ", '<KittingWorkstation xmlns="urn:elsewhere" ', 1), "utf-8")
    xml = _output(runner, ["check-predicates", str(foreign)])
    (warning,) = xml.stderr.splitlines()
    assert warning.startswith(f"kitcomp: warning: {foreign}: ")
    assert "in namespace urn:elsewhere" in warning and "not validated" in warning


@pytest.mark.parametrize("argv", [
    ["--action", "attach-eff robot_1 tray_gripper tray_gripper_holder", "--phase", "pre"],
    ["--predicate", "part-location-partstray part_a_1 part_a_tray",
     "--predicate", "not kit-location-lbwk kit_a2b2c1 finished_kit_receiver", "--explain"],
])
def test_checks_on_the_workstation_match_the_json_scene(
    argv: list[str], runner: CliRunner
) -> None:
    xml = _output(runner, ["check-predicates", str(WORKSTATION), *argv, "--json"])
    js = _output(runner, ["check-predicates", str(INITIAL), *argv, "--json"])
    assert xml.exit_code == js.exit_code
    a, b = json.loads(xml.stdout), json.loads(js.stdout)
    a.pop("scene")
    b.pop("scene")
    assert a == b


def test_relations_on_the_workstation_match_the_json_scene(runner: CliRunner) -> None:
    xml = _output(runner, ["relations", str(WORKSTATION), "--json"])
    js = _output(runner, ["relations", str(INITIAL), "--json"])
    key = lambda r: (r["a"], r["b"])  # noqa: E731
    assert (sorted(json.loads(xml.stdout)["pairs"], key=key)
            == sorted(json.loads(js.stdout)["pairs"], key=key))


def _our_workstation(unit: str = "meter", scale: float = 1.0) -> str:
    """A small workstation in the kitcomp namespace: a table, a parts tray on it, a part in it."""
    def n(x: float) -> str:
        return repr(x * scale)

    def pose(name: str, ref: str, xyz: tuple[float, float, float], kind: str) -> str:
        return (f'<PrimaryLocation xsi:type="k:{kind}"><Name>{name}_pose</Name>'
                f"<RefObjectName>{ref}</RefObjectName>"
                f"<Point><Name>{name}_point</Name><X>{n(xyz[0])}</X><Y>{n(xyz[1])}</Y>"
                f"<Z>{n(xyz[2])}</Z></Point>"
                f"<XAxis><Name>{name}_x</Name><I>1</I><J>0</J><K>0</K></XAxis>"
                f"<ZAxis><Name>{name}_z</Name><I>0</I><J>0</J><K>1</K></ZAxis>"
                "</PrimaryLocation>")

    return f"""<?xml version="1.0" encoding="UTF-8"?>
<k:KittingWorkstation xmlns:k="{KIT_NS}" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Name>cell</Name>
  <PrimaryLocation xsi:nil="true"/>
  <AngleUnit>degree</AngleUnit>
  <LengthUnit>{unit}</LengthUnit>
  <WeightUnit>kilogram</WeightUnit>
  <WorkTableName>table</WorkTableName>
  <RobotName xsi:nil="true"/>
  <Object xsi:type="k:WorkTableType">
    <Name>table</Name>
    {pose("table", "cell", (0.0, 0.0, 0.0), "PoseOnlyLocationType")}
    <Length>{n(1.0)}</Length><Width>{n(0.8)}</Width><Height>{n(0.75)}</Height>
  </Object>
  <Object xsi:type="k:PartsTrayType">
    <Name>tray</Name>
    {pose("tray", "table", (0.1, 0.2, 0.75), "PoseLocationOnType")}
    <SkuName>sku_tray</SkuName>
  </Object>
  <Object xsi:type="k:PartType">
    <Name>part</Name>
    {pose("part", "tray", (0.05, 0.0, 0.0), "PoseLocationInType")}
    <SkuName>sku_part</SkuName>
  </Object>
  <Sku>
    <Name>sku_tray</Name>
    <Shape xsi:type="k:BoxyShapeType"><Name>tray_shape</Name>
      <Length>{n(0.3)}</Length><Width>{n(0.2)}</Width><Height>{n(0.05)}</Height></Shape>
    <Weight>0.5</Weight>
  </Sku>
  <Sku>
    <Name>sku_part</Name>
    <Shape xsi:type="k:CylindricalShapeType"><Name>part_shape</Name>
      <Diameter>{n(0.04)}</Diameter><Height>{n(0.03)}</Height></Shape>
    <Weight>0.1</Weight>
  </Sku>
</k:KittingWorkstation>
"""


def _same_as_json() -> Scene:
    doc = {"objects": [
        {"name": "table", "class": "WorkTable",
         "pose": {"ref": "world", "point": [0, 0, 0], "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]},
         "shape": {"box": {"length": 1.0, "width": 0.8, "height": 0.75}}},
        {"name": "tray", "class": "PartsTray",
         "pose": {"ref": "table", "point": [0.1, 0.2, 0.75], "x_axis": [1, 0, 0],
                  "z_axis": [0, 0, 1]},
         "shape": {"box": {"length": 0.3, "width": 0.2, "height": 0.05}},
         "declared": [{"relation": "On", "ref": "table"}]},
        {"name": "part", "class": "Part",
         "pose": {"ref": "tray", "point": [0.05, 0, 0], "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]},
         "shape": {"cylinder": {"radius": 0.02, "height": 0.03}},
         "declared": [{"relation": "In", "ref": "tray"}]},
    ]}
    from kitcomp.loaders.scene import parse_scene

    return parse_scene(json.dumps(doc))


def test_a_workstation_in_our_namespace_is_validated_and_read_without_warning(
    tmp_path: Path,
) -> None:
    path = tmp_path / "ws.xml"
    path.write_text(_our_workstation(), encoding="utf-8")
    scene, warnings = read_any_scene(path)
    assert warnings == ()
    assert _by_name(scene) == _by_name(_same_as_json())


def test_a_workstation_in_millimetres_is_read_in_metres(tmp_path: Path) -> None:
    path = tmp_path / "ws.xml"
    path.write_text(_our_workstation("millimeter", 1000.0), encoding="utf-8")
    scene, _ = read_any_scene(path)
    expected = _by_name(_same_as_json())
    for name, obj in _by_name(scene).items():
        assert obj.lo == pytest.approx(expected[name].lo)  # type: ignore[attr-defined]
        assert obj.hi == pytest.approx(expected[name].hi)  # type: ignore[attr-defined]


def test_a_workstation_in_our_namespace_must_match_the_schema(
    runner: CliRunner, tmp_path: Path
) -> None:
    path = tmp_path / "ws.xml"
    path.write_text(_our_workstation().replace("<SkuName>sku_part</SkuName>", ""),
                    encoding="utf-8")
    result, _ = _run(runner, ["check-predicates", str(path)])
    _one_line(result, path, None, "element <Object>", "Missing child element", "SkuName")


def test_a_workstation_in_another_namespace_is_read_with_one_warning(
    runner: CliRunner, tmp_path: Path
) -> None:
    path = tmp_path / "nist.xml"
    text = WORKSTATION.read_text(encoding="utf-8").replace(
        "<KittingWorkstation xmlns:xsi", '<KittingWorkstation xmlns="http://example.org/nist"'
        " xmlns:xsi")
    path.write_text(text, encoding="utf-8")
    scene, warnings = read_any_scene(path)
    assert _geometry(scene) == _by_name(read_scene(INITIAL))
    result = runner.invoke(main, ["relations", str(path), "--object", "robot_1"])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.splitlines() == [f"kitcomp: warning: {warnings[0]}"]
    assert "in namespace http://example.org/nist" in warnings[0]


def _broken_workstation(tmp_path: Path, old: str, new: str) -> Path:
    path = tmp_path / "ws.xml"
    text = WORKSTATION.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize("old, new, needle, words", [
    ("<RefObjectName>part_a_tray</RefObjectName>", "<RefObjectName>part_a_tary</RefObjectName>",
     "part_a_tary", ("(object part_a_1)", "unknown reference object 'part_a_tary'")),
    ("<X>-0.9</X>", "<X>-0,9</X>", "-0,9", ("(object changing_station_1)", "not a number")),
    ("<Length>1.0</Length><Width>0.8</Width>", "<Length>-1.0</Length><Width>0.8</Width>",
     "<Length>-1.0", ("(object work_table_1)", "greater than 0")),
    ('<Object xsi:type="BoxyObjectType">', '<Object xsi:type="BoxyThingType">', "BoxyThing",
     ("'BoxyThing' is not a class of the Kitting ontology",)),
    ("<XAxis><Name>robot_1_x_axis</Name><I>1.0</I>", "<XAxis><Name>robot_1_x_axis</Name><I>2.0</I>",
     "<I>2.0</I>", ("(object robot_1)", "not a unit vector")),
    ("<InternalShape xsi:type=\"BoxyShapeType\">\n        <Name>shape_part_gripper_holder</Name>",
     "<Outline xsi:type=\"BoxyShapeType\">\n        <Name>shape_part_gripper_holder</Name>",
     "<EndEffectorHolder>", ("(object part_gripper_holder)", "has no shape")),
])
def test_scene_errors_name_the_line_and_object(
    old: str, new: str, needle: str, words: tuple[str, ...], runner: CliRunner, tmp_path: Path
) -> None:
    if "Outline" in new:
        old_end = "</InternalShape>\n      <EndEffector xsi:type"
        path = _broken_workstation(tmp_path, old, new)
        text = path.read_text(encoding="utf-8").replace(
            old_end, "</Outline>\n      <EndEffector xsi:type", 1)
        path.write_text(text, encoding="utf-8")
    else:
        path = _broken_workstation(tmp_path, old, new)
    result, _ = _run(runner, ["check-predicates", str(path)])
    assert result.exit_code == 2
    lines = [ln for ln in result.stderr.splitlines() if "warning" not in ln]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"kitcomp: {path}: {_line_of(path, needle)}"), lines[0]
    for word in words:
        assert word in lines[0], (word, lines[0])


_WS_DECL = '<?xml version="1.0" encoding="UTF-8"?>\n'


@pytest.mark.parametrize("doctype, where, words", [
    (_laughs().replace("s:KittingGoal", "KittingWorkstation"), "line 4",
     ("entity 'lol1' refers to other entities",)),
    ('<!DOCTYPE KittingWorkstation [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n', "line 2",
     ("entity 'x' is external",)),
    ('<!DOCTYPE KittingWorkstation [<!ENTITY x "work_table_1">]>\n', "line 2",
     ("DOCTYPE declaration",)),
])
def test_a_workstation_file_with_entities_is_refused(
    doctype: str, where: str, words: tuple[str, ...], runner: CliRunner, tmp_path: Path
) -> None:
    path = tmp_path / "ws.xml"
    path.write_text(WORKSTATION.read_text(encoding="utf-8").replace(_WS_DECL, _WS_DECL + doctype),
                    encoding="utf-8")
    result, seconds = _run(runner, ["check-predicates", str(path)])
    _one_line(result, path, where, *words)
    assert seconds < QUICK


def test_a_one_gigabyte_workstation_file_is_refused_unread(
    runner: CliRunner, tmp_path: Path
) -> None:
    path = tmp_path / "ws.xml"
    with path.open("wb") as f:
        f.write(_WS_DECL.encode())
        f.truncate(1024 ** 3)
    result, seconds = _run(runner, ["check-predicates", str(path)])
    _one_line(result, path, None, "file is 1073741824 bytes", "over the limit")
    assert seconds < QUICK


def test_a_scene_from_an_init_file_is_refused(runner: CliRunner) -> None:
    result, _ = _run(runner, ["relations", str(XML_CELL / "init.xml")])
    _one_line(result, XML_CELL / "init.xml", None, "root element <KittingInit>",
              "kitting workstation file")


# ------------------------------------------------------------------ kitcomp convert


def _compile(runner: CliRunner, init: Path, goal: Path, out: Path) -> dict[str, bytes]:
    result = runner.invoke(main, ["compile", "--init", str(init), "--goal", str(goal),
                                  "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    return {name: (out / name).read_bytes() for name in PDDL}


def test_convert_owl_to_xml_compiles_to_the_same_pddl(runner: CliRunner, tmp_path: Path) -> None:
    for name in ("init", "goal"):
        result = runner.invoke(main, ["convert", str(EXAMPLE / f"{name}.owl"),
                                      "-o", str(tmp_path / f"{name}.xml")])
        assert result.exit_code == 0, result.stderr
        assert "kitcomp XML" in result.stdout
    assert _compile(runner, tmp_path / "init.xml", tmp_path / "goal.xml", tmp_path / "x") == \
        _compile(runner, EXAMPLE / "init.owl", EXAMPLE / "goal.owl", tmp_path / "o")


def test_convert_xml_to_owl_compiles_to_the_same_pddl(runner: CliRunner, tmp_path: Path) -> None:
    for name in ("init", "goal"):
        result = runner.invoke(main, ["convert", str(XML_CELL / f"{name}.xml"),
                                      "-o", str(tmp_path)])
        assert result.exit_code == 0, result.stderr
        assert syntax_of(tmp_path / f"{name}.owl") == "owlxml"
    assert _compile(runner, tmp_path / "init.owl", tmp_path / "goal.owl", tmp_path / "o") == \
        _compile(runner, XML_CELL / "init.xml", XML_CELL / "goal.xml", tmp_path / "x")


def test_convert_round_trip_owl_xml_owl_xml_is_stable(runner: CliRunner, tmp_path: Path) -> None:
    """init.owl → XML → OWL → XML gives the XML of the first conversion again (but for the
    comments: rdfs:comment becomes an XML comment, which is not read back)."""
    steps = [(EXAMPLE / "init.owl", tmp_path / "a.xml"), (tmp_path / "a.xml", tmp_path / "b.owl"),
             (tmp_path / "b.owl", tmp_path / "c.xml")]
    for source, out in steps:
        assert runner.invoke(main, ["convert", str(source), "-o", str(out)]).exit_code == 0
    def body(path: Path) -> list[str]:
        return [ln for ln in path.read_text().splitlines()[3:] if "<!--" not in ln]

    assert body(tmp_path / "a.xml") == body(tmp_path / "c.xml")


def test_convert_workstation_to_scene_json_checks_the_same(
    runner: CliRunner, tmp_path: Path
) -> None:
    out = tmp_path / "scene.json"
    result = runner.invoke(main, ["convert", str(WORKSTATION), "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    assert "scene snapshot" in result.stdout
    assert result.stderr == ""
    converted = _output(runner, ["check-predicates", str(out)])
    original = _output(runner, ["check-predicates", str(INITIAL)])
    assert converted.stdout.splitlines()[:-1] == original.stdout.splitlines()[:-1]
    assert _geometry(read_scene(out)) == _by_name(read_scene(INITIAL))


def test_convert_refuses_what_the_schema_cannot_hold(runner: CliRunner, tmp_path: Path) -> None:
    init = tmp_path / "init.owl"
    text = (EXAMPLE / "init.owl").read_text(encoding="utf-8")
    init.write_text(text.replace("</Ontology>", '<DataPropertyAssertion><DataProperty '
                                 'abbreviatedIRI="kit:hasRobot_Colour"/><NamedIndividual '
                                 'abbreviatedIRI="cell:robot_1"/><Literal>red</Literal>'
                                 "</DataPropertyAssertion>\n</Ontology>"), encoding="utf-8")
    out = tmp_path / "init.xml"
    result, _ = _run(runner, ["convert", str(init), "-o", str(out)])
    _one_line(result, init, None, f"<{CELL}robot_1>", "hasRobot_Colour",
              "no element in the XML schema")
    assert not out.exists()


def test_convert_refuses_a_file_already_in_the_format(runner: CliRunner, tmp_path: Path) -> None:
    result, _ = _run(runner, ["convert", str(XML_CELL / "init.xml"), "--to", "xml",
                              "-o", str(tmp_path / "x.xml")])
    _one_line(result, XML_CELL / "init.xml", None, "already XML")
    result, _ = _run(runner, ["convert", str(INITIAL), "-o", str(tmp_path / "x.xml")])
    _one_line(result, INITIAL, None, "scene snapshot (JSON)")
