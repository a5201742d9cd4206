"""One JSON contract: every command's --json output validates against its schema in schemas/."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from click.testing import CliRunner
from referencing import Registry, Resource

from kitcomp.cli import main

from .conftest import EXAMPLE, JAVA_MISSING, ROOT

SCHEMAS = ROOT / "schemas"
SCENES = EXAMPLE / "scenes"
RUN = EXAMPLE / "runs" / "part-dropped"
PUT_B = "put-part robot_1 part_b_1 kit_a2b2c1 work_table_1 part_b_tray"
JAVA = JAVA_MISSING is None


def _registry() -> Registry:
    docs = [json.loads(p.read_text()) for p in sorted(SCHEMAS.glob("*.schema.json"))]
    return Registry().with_resources(
        (d["$id"], Resource.from_contents(d)) for d in docs)  # type: ignore[arg-type]


REGISTRY = _registry()


def validate(doc: Any, command: str) -> None:
    schema = json.loads((SCHEMAS / f"{command}.schema.json").read_text())
    jsonschema.Draft202012Validator(schema, registry=REGISTRY).validate(doc)


def _json(runner: CliRunner, args: list[str], code: int = 0) -> Any:
    result = runner.invoke(main, [*args, "--json"])
    assert result.exit_code == code, result.output + result.stderr
    return json.loads(result.stdout)


def test_every_schema_is_a_valid_schema() -> None:
    for path in sorted(SCHEMAS.glob("*.schema.json")):
        jsonschema.Draft202012Validator.check_schema(json.loads(path.read_text()))


def test_every_command_has_json() -> None:
    missing = [name for name, command in main.commands.items()
               if not any(p.name == "as_json" for p in command.params)]
    assert missing == []
    assert {p.stem.removesuffix(".schema") for p in SCHEMAS.glob("*.schema.json")} >= set(
        main.commands)


def test_compile_generate_convert_example_check_models(runner: CliRunner,
                                                       tmp_path: Path) -> None:
    validate(_json(runner, ["compile", str(EXAMPLE), "-o", str(tmp_path / "c")]), "compile")
    doc = _json(runner, ["compile", str(EXAMPLE), "-o", str(tmp_path / "s"),
                         "--init-from-scene", str(SCENES / "06-after-put-part-b.json")])
    validate(doc, "compile")
    assert doc["from_scene"]["added"] >= 1
    if any(p.name == "explain_init" for p in main.commands["compile"].params):
        validate(_json(runner, ["compile", str(EXAMPLE), "-o", str(tmp_path / "x"),
                                "--explain-init"]), "compile")
    doc = _json(runner, ["generate", "--parts-types", "2", "--parts-per-kit", "2", "-o",
                         str(tmp_path / "g")])
    validate(doc, "generate")
    assert [Path(f).name for f in doc["files"]] == ["init.owl", "goal.owl", "catalog-v001.xml"]
    validate(_json(runner, ["convert", str(EXAMPLE / "init.owl"), "-o",
                            str(tmp_path / "init.xml")]), "convert")
    validate(_json(runner, ["example"]), "example")
    validate(_json(runner, ["example", "a2b2c1", "-o", str(tmp_path / "e")]), "example")
    validate(_json(runner, ["check-models"]), "check-models")


def test_check_predicates_and_relations(runner: CliRunner, tmp_path: Path) -> None:
    failed = _json(runner, ["check-predicates", str(SCENES / "90-failed-part-dropped.json"),
                            "--action", PUT_B, "--phase", "post", "--explain"], code=1)
    validate(failed, "check-predicates")
    assert failed["ok"] is False
    assert failed["action"] == {"action": "put-part", "args": PUT_B.split()[1:]}
    assert [m["name"] for m in failed["failure_modes"]] == ["part-dropped"]
    assert any(c["explanation"] for c in failed["checks"])
    listing = _json(runner, ["check-predicates", str(SCENES / "00-initial.json")])
    validate(listing, "check-predicates")
    assert listing["bindings"] > len(listing["checks"]) > 0
    doc = _json(runner, ["relations", str(SCENES / "00-initial.json"), "--object", "part_a_1"])
    validate(doc, "relations")


def test_commands_and_simulate(runner: CliRunner, tmp_path: Path) -> None:
    doc = _json(runner, ["commands", str(RUN / "plan.txt"), "--cell", str(EXAMPLE), "--scene",
                         str(SCENES / "00-initial.json"), "-o", str(tmp_path / "p.xml")])
    validate(doc, "commands")
    assert doc["steps"][0]["action"] == "attach-eff"
    doc = _json(runner, ["simulate", str(EXAMPLE), "--scene", str(SCENES / "00-initial.json"),
                         "--plan", str(RUN / "plan.txt"), "--steps", "3", "-o",
                         str(tmp_path / "sim")])
    validate(doc, "simulate")
    assert [s["number"] for s in doc["snapshots"]] == [1, 2, 3]


@pytest.mark.slow
@pytest.mark.skipif(not JAVA, reason="the planner needs Java")
def test_plan_and_monitor(runner: CliRunner, tmp_path: Path) -> None:
    doc = _json(runner, ["plan", str(EXAMPLE), "-o", str(tmp_path / "plan")])
    validate(doc, "plan")
    validate(json.loads((tmp_path / "plan" / "plan.json").read_text()), "plan")
    assert doc["status"] == "solved" and doc["plan"][0] == {
        "action": "attach-eff", "args": ["robot_1", "tray_gripper", "tray_gripper_holder"]}
    report = _json(runner, ["monitor", str(EXAMPLE), "--scenes", str(RUN), "--plan",
                            str(RUN / "plan.txt"), "--simulate", "-o", str(tmp_path / "m")])
    validate(report, "monitor")
    validate(json.loads((tmp_path / "m" / "report.json").read_text()), "monitor")
    assert report["status"] == "goal-reached"


@pytest.mark.parametrize(("args", "kind"), [
    (["compile", "no/such/cell", "-o", "out"], "load"),
    (["check-predicates", "missing.json"], "load"),
    (["plan", "--domain", "d.pddl"], "input"),
    (["check-predicates", str(SCENES / "00-initial.json"), "--action", "fly robot_1"], "model"),
    (["example", "nope", "-o", "x"], "input"),
])
def test_bad_input_under_json_is_a_json_error(runner: CliRunner, tmp_path: Path,
                                              args: list[str], kind: str) -> None:
    result = runner.invoke(main, [*args, "--json"])
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    validate(doc, "error")
    assert doc["error"]["kind"] == kind
    line = result.stderr.strip()
    assert line.startswith("kitcomp: ") and "\n" not in line
    assert doc["error"]["what"] in line


def test_a_json_error_names_the_file_and_line(runner: CliRunner, tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [\n  {"name": "a",}\n]}\n')
    doc = json.loads(runner.invoke(main, ["check-predicates", str(bad), "--json"]).stdout)
    validate(doc, "error")
    assert doc["error"]["file"] == str(bad)
    assert doc["error"]["where"].startswith("line 2")
