"""Reading a CRCL program back: what `kitcomp commands` writes comes back command for command,
NIST's own example program reads, and a bad file is one line naming its line."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.errors import LoadError
from kitcomp.execution.crcl import program_xml
from kitcomp.loaders.crcl import parse_program, read_program
from kitcomp.model.commands import Command, ToolPose

from .conftest import EXAMPLE, ROOT

PLAN = ROOT / "tests" / "data" / "a2b2c1-plan.txt"
SCENE = EXAMPLE / "scenes" / "00-initial.json"
NIST_PROGRAM = ROOT / "tests" / "data" / "crcl" / "programExample.xml"


def test_the_program_kitcomp_writes_reads_back_command_for_command(
        runner: CliRunner, tmp_path: Path) -> None:
    from kitcomp import load_cell
    from kitcomp.execution.commands import plan_commands
    from kitcomp.pddl.plans import parse_plan_text

    out = tmp_path / "program.xml"
    result = runner.invoke(main, ["commands", str(PLAN), "--cell", str(EXAMPLE), "-o", str(out)])
    assert result.exit_code == 0, result.output + result.stderr
    steps = parse_plan_text(PLAN.read_text())
    written = plan_commands(steps, load_cell(EXAMPLE))
    # every kind, pose (as written: to the micrometre), setting, text and step
    assert read_program(out) == tuple(_rounded(c) for c in written)
    messages = [c for c in read_program(out) if c.kind == "Message"]
    assert [c.step for c in messages] == list(range(1, 26))
    assert messages[8].text == steps[8].text()


def _rounded(c: Command) -> Command:
    if c.pose is None:
        return c
    pose = ToolPose(*(tuple(round(v, 6) + 0.0 for v in vector)  # type: ignore[arg-type]
                      for vector in (c.pose.point, c.pose.x_axis, c.pose.z_axis)))
    return replace(c, pose=pose)


def _program(*middle: Command) -> bytes:
    return program_xml([Command("InitCanon"), *middle, Command("EndCanon")])


def test_points_are_read_in_metres_from_the_programs_length_unit() -> None:
    xml = _program(Command("SetLengthUnits", text="millimeter"),
                   Command("MoveTo", pose=ToolPose((100.0, -250.0, 900.0)), straight=True))
    move = parse_program(xml, Path("p.xml"))[2]
    assert move.pose is not None and move.pose.point == pytest.approx((0.1, -0.25, 0.9))
    assert move.straight and move.step == 0


def test_nists_example_program_reads_its_waypoints_as_motions() -> None:
    commands = read_program(NIST_PROGRAM)
    kinds = [c.kind for c in commands]
    assert kinds[0] == "InitCanon" and kinds[-1] == "EndCanon"
    text = NIST_PROGRAM.read_text()
    assert kinds.count("MoveTo") == text.count("<Waypoint>") + text.count("MoveToType")
    assert kinds.count("SetEndEffector") == text.count("SetEndEffectorType") == 13
    assert kinds.count("CloseToolChanger") == 2 and "SetTransSpeed" not in kinds
    first = next(c for c in commands if c.kind == "MoveTo")
    assert first.pose is not None and first.pose.point == (1.5, 1.0, 1.0)


GOOD_MOVE = ("<MiddleCommand xsi:type='MoveToType'><CommandID>2</CommandID>"
             "<MoveStraight>true</MoveStraight><EndPosition><Point><X>0</X><Y>0</Y><Z>1</Z>"
             "</Point><XAxis><I>1</I><J>0</J><K>0</K></XAxis><ZAxis><I>0</I><J>0</J><K>-1</K>"
             "</ZAxis></EndPosition></MiddleCommand>")


def _wrap(middle: str) -> bytes:
    return ("<?xml version='1.0'?><CRCLProgram "
            "xmlns:xsi='http://www.w3.org/2001/XMLSchema-instance'>"
            f"<InitCanon><CommandID>1</CommandID></InitCanon>\n{middle}\n"
            "<EndCanon><CommandID>9</CommandID></EndCanon></CRCLProgram>").encode()


@pytest.mark.parametrize(("data", "words"), [
    (_wrap(GOOD_MOVE.replace("<Z>1</Z>", "<Z>up</Z>")), "line 2: <Z>: 'up' is not a number"),
    (_wrap(GOOD_MOVE.replace("<K>-1</K>", "<K>-2</K>")), "is not a unit vector"),
    (_wrap(GOOD_MOVE.replace("<I>1</I><J>0</J><K>0</K>", "<I>0</I><J>0</J><K>1</K>")),
     "not at right angles"),
    (_wrap(GOOD_MOVE.replace("true", "maybe")), "'maybe' is not true or false"),
    (_wrap(GOOD_MOVE.replace("<CommandID>2</CommandID>", "")), "has no <CommandID>"),
    (_wrap(GOOD_MOVE.replace("MoveToType", "MoveScrewType")), "xsi:type 'MoveScrew'"),
    (_wrap("<MiddleCommand xsi:type='SetEndEffectorType'><CommandID>2</CommandID>"
           "<Setting>2</Setting></MiddleCommand>"), "2 is not a setting from 0 to 1"),
    (_wrap("<MiddleCommand xsi:type='SetLengthUnitsType'><CommandID>2</CommandID>"
           "<UnitName>furlong</UnitName></MiddleCommand>"), "length unit 'furlong'"),
    (_wrap(GOOD_MOVE).replace(b"<InitCanon><CommandID>1</CommandID></InitCanon>", b""),
     "starts with InitCanon"),
    (b"<Plan/>", "not a CRCL program"),
    (b"<?xml version='1.0'?><!DOCTYPE CRCLProgram [<!ENTITY a 'x'>]><CRCLProgram/>",
     "DOCTYPE"),
    (b"<?xml version='1.0'?><!DOCTYPE x SYSTEM 'http://example.org/x.dtd'><CRCLProgram/>",
     "external DTD"),
    (b"<CRCLProgram><InitCanon>", "not well-formed XML"),
])
def test_a_bad_program_is_one_line_naming_where(data: bytes, words: str) -> None:
    with pytest.raises(LoadError) as caught:
        parse_program(data, Path("program.xml"))
    message = caught.value.message()
    assert words in message and "program.xml" in message and "\n" not in message


def test_a_program_over_the_size_limit_is_not_read(tmp_path: Path) -> None:
    path = tmp_path / "program.xml"
    path.write_bytes(_wrap(GOOD_MOVE))
    with pytest.raises(LoadError, match="over the limit of 100"):
        read_program(path, max_bytes=100)
