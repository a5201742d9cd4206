"""Plan → robot commands → a CRCL program that NIST's schema accepts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main

from .conftest import EXAMPLE, ROOT

PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"
SCENE = EXAMPLE / "scenes" / "00-initial.json"
CRCL_SCHEMA = ROOT / "schemas" / "crcl" / "CRCLProgramInstance.xsd"  # NIST's, shipped
CRCL_EXAMPLE = ROOT / "tests" / "data" / "crcl" / "programExample.xml"


def _program(runner: CliRunner, tmp_path: Path, *extra: str) -> tuple[str, bytes]:
    out = tmp_path / "program.xml"
    result = runner.invoke(main, ["commands", str(PLAN), "--cell", str(EXAMPLE), "--scene",
                                  str(SCENE), "-o", str(out), *extra])
    assert result.exit_code == 0, result.output + result.stderr
    return result.output, out.read_bytes()


def test_a2b2c1_program_validates_against_the_crcl_schema(
    runner: CliRunner, tmp_path: Path
) -> None:
    output, _ = _program(runner, tmp_path, "--schema", str(CRCL_SCHEMA))
    assert "valid against the schema" in output


def test_validate_uses_the_shipped_crcl_schema(runner: CliRunner, tmp_path: Path) -> None:
    """`--validate` needs no schema file: NIST's is installed with kitcomp."""
    from kitcomp.resources import data_dir

    assert (data_dir("schemas") / "crcl" / "CRCLProgramInstance.xsd").is_file()
    output, _ = _program(runner, tmp_path, "--validate")
    assert "valid against the schema" in output
    doc = json.loads(runner.invoke(main, ["commands", str(PLAN), "--cell", str(EXAMPLE),
                                          "--scene", str(SCENE),
                                          "--validate", "--json"]).stdout)
    assert doc["valid"] is True


def test_nists_example_program_validates_and_a_broken_one_does_not(tmp_path: Path) -> None:
    from kitcomp.execution.crcl import validate_program

    example = CRCL_EXAMPLE.read_bytes()
    assert validate_program(example, CRCL_SCHEMA) == []
    broken = example.replace(b"InitCanon>", b"InitCanonical>")
    assert validate_program(broken, CRCL_SCHEMA) != []


def _commands_per_step(xml: bytes) -> dict[int, list[str]]:
    from lxml import etree

    root = etree.fromstring(xml)
    xsi = "{http://www.w3.org/2001/XMLSchema-instance}type"
    steps: dict[int, list[str]] = {}
    current = 0
    for node in root:
        kind = node.get(xsi, node.tag)
        if kind == "MessageType":  # each plan step starts with a Message naming it
            current += 1
            continue
        steps.setdefault(current, []).append(kind)
    return steps


def test_each_action_gets_its_motions_and_gripper_commands(
    runner: CliRunner, tmp_path: Path
) -> None:
    _, xml = _program(runner, tmp_path)
    per_step = _commands_per_step(xml)
    lines = [line.split(" ", 1)[1] for line in PLAN.read_text().splitlines()]
    for number, line in enumerate(lines, start=1):
        action = line.strip("()").split()[0]
        kinds = per_step.get(number, [])
        if action.startswith(("take-", "put-")):
            assert kinds.count("MoveToType") >= 1, line
            assert kinds.count("SetEndEffectorType") == 1, line
        if action == "attach-eff":
            assert kinds.count("CloseToolChangerType") == 1, line
        if action == "remove-eff":
            assert kinds.count("OpenToolChangerType") == 1, line
    assert xml.count(b"<InitCanon>") == 1 and xml.count(b"<EndCanon>") == 1


def test_vacuum_grasps_with_power_and_a_gripper_by_closing(
    runner: CliRunner, tmp_path: Path
) -> None:
    from lxml import etree

    def settings(xml: bytes) -> list[str]:
        root = etree.fromstring(xml)
        return [n.findtext("Setting") for n in root if n.findtext("Setting") is not None]

    _, vacuum = _program(runner, tmp_path)
    assert settings(vacuum)[:2] == ["1", "0"]  # take-kit-tray grasps, put-kit-tray releases
    doc = json.loads(SCENE.read_text())
    for o in doc["objects"]:
        if o["name"] == "tray_gripper":
            o["class"] = "GripperEffector"
    scene = tmp_path / "gripper.json"
    scene.write_text(json.dumps(doc))
    result = runner.invoke(main, ["commands", str(PLAN), "--cell", str(EXAMPLE), "--scene",
                                  str(scene), "-o", str(tmp_path / "g.xml")])
    assert result.exit_code == 0, result.stderr
    assert settings((tmp_path / "g.xml").read_bytes())[:2] == ["0", "1"]


def test_parts_go_into_the_kit_where_the_tray_was_put(runner: CliRunner, tmp_path: Path) -> None:
    output, _ = _program(runner, tmp_path)
    block = output.split("9 (put-part robot_1 part_b_1", 1)[1].split("\n10 ", 1)[0]
    # the kit tray went to the work table's top (z 0.75), so the part goes down to 0.75 + 0.02,
    # at the slot the kit design gives the first part B: (0, -0.05) on the tray
    assert "MoveTo straight (0.000, -0.050, 0.770)" in block


@pytest.mark.parametrize(("text", "words"), [
    ("1 (fly robot_1)\n", "no action 'fly'"),
    ("1 (put-kit-tray robot_1 kit_tray_1)\n", "takes 3 arguments"),
    ("1 (take-part robot_1 part_z_9 part_b_tray part_gripper work_table_1 kit_a2b2c1)\n",
     "part_z_9 is not in the cell"),
    ("hello\n", "line 1: expected '(action arg ...)'"),
])
def test_bad_plans_are_refused(runner: CliRunner, tmp_path: Path, text: str, words: str) -> None:
    plan = tmp_path / "plan.txt"
    plan.write_text(text)
    out = tmp_path / "program.xml"
    result = runner.invoke(main, ["commands", str(plan), "--cell", str(EXAMPLE), "--scene",
                                  str(SCENE), "-o", str(out)])
    assert result.exit_code == 2
    assert words in result.stderr
    assert not out.exists()
