"""The command line itself: usage errors, time limits, closed pipes, PDDL and schema files,
names, a killed planner. Each is one line and exit status 2 (or, for a planner killed by a
signal, an honest planner error), never an internal error."""

from __future__ import annotations

import fnmatch
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import EXAMPLE, ONTOLOGIES
from .refusals import invoke, nothing_in, refused

SCENE = EXAMPLE / "scenes" / "00-initial.json"
RUN = EXAMPLE / "runs" / "part-dropped"
PLAN = Path(__file__).parent / "data" / "a2b2c1-plan.txt"
CRCL = Path(__file__).parents[1] / "schemas" / "crcl" / "CRCLProgramInstance.xsd"  # NIST's


@pytest.mark.parametrize(("argv", "line"), [
    (["compile", "--bogus"],
     "kitcomp compile: no such option '--bogus' (did you mean *?); "
     "see 'kitcomp compile --help'"),
    (["compile", EXAMPLE], "kitcomp compile: missing option '-o' / '--out'; "
     "see 'kitcomp compile --help'"),
    (["plans"], "kitcomp: no such command 'plans' (did you mean 'plan'?); see 'kitcomp --help'"),
    (["check-predicates"], "kitcomp check-predicates: missing argument 'SCENE'; "
     "see 'kitcomp check-predicates --help'"),
])
def test_a_usage_error_is_one_line(argv: list[object], line: str) -> None:
    result = invoke(argv)
    assert result.exit_code == 2
    assert result.stdout == ""
    (said,) = result.stderr.splitlines()
    assert fnmatch.fnmatchcase(said, line), said


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "0", "-1", "1e300", "soon"])
@pytest.mark.parametrize("command", ["plan", "monitor"])
def test_a_time_limit_must_be_a_number_of_seconds(command: str, value: str,
                                                  tmp_path: Path) -> None:
    argv = {"plan": ["plan", EXAMPLE], "monitor": ["monitor", EXAMPLE, "--scenes", RUN,
                                                   "--plan", RUN / "plan.txt", "-o",
                                                   tmp_path / "out"]}[command]
    result = invoke([*argv, "--timeout", value])
    assert result.exit_code == 2, result.stderr
    (line,) = result.stderr.splitlines()
    assert line.startswith(f"kitcomp {command}: invalid value for '--timeout'")
    nothing_in(tmp_path / "out")


def _crowded(path: Path, extra: int) -> Path:
    doc = json.loads(SCENE.read_text(encoding="utf-8"))
    part = next(o for o in doc["objects"] if o["class"] == "Part")
    for i in range(extra):
        doc["objects"].append({**part, "name": f"x{i}", "pose": {
            "ref": "world", "point": [(i % 30) * 0.1, 5 + (i // 30) * 0.1, 0],
            "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]}})
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


@pytest.mark.parametrize("command", ["relations", "relations --object part_a_1"])
def test_a_closed_pipe_ends_the_command_quietly(command: str, tmp_path: Path) -> None:
    """`kitcomp ... | head -1` with more output than a pipe holds: the reader goes away; the
    command ends with the status a shell gives a tool SIGPIPE ended, and nothing on stderr."""
    argv = [*command.split(), _crowded(tmp_path / "crowded.json", 300 if "--" not in command
                                       else 3000)]
    env = {k: v for k, v in os.environ.items() if k != "KITCOMP_DEBUG"}
    proc = subprocess.Popen([sys.executable, "-c", "import sys\nfrom kitcomp.cli import main\n"
                             "sys.stdout.reconfigure(line_buffering=True)\nmain()",
                             *map(str, argv)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=env)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141, err
    assert err == ""


def test_pddl_errors_name_the_file_and_line(tmp_path: Path) -> None:
    good = tmp_path / "good"
    assert invoke(["compile", EXAMPLE, "-o", good]).exit_code == 0
    cut = tmp_path / "cut.pddl"
    text = (good / "domain.pddl").read_text(encoding="utf-8")
    cut.write_text(text[: len(text) // 2], encoding="utf-8")
    refused(invoke(["plan", "--domain", cut, "--problem", good / "problem.pddl"]), cut,
            None, ("line ", "the file ends here"))
    refused(invoke(["plan", "--domain", good / "domain.pddl", "--problem", cut]), cut,
            "line 1, column 10", ("unexpected 'domain'",))
    deep = tmp_path / "deep.pddl"
    deep.write_text("(define (domain x) (:requirements :strips) (:predicates (p)) (:action a "
                    ":parameters () :precondition " + "(not " * 20_000 + "(p)"
                    + ")" * 20_000 + " :effect (p)))", encoding="utf-8")
    refused(invoke(["plan", "--domain", deep, "--problem", good / "problem.pddl"]), deep,
            "line 1", ("nested more than 256 levels deep",))


def test_unified_planning_names_the_file_at_fault(tmp_path: Path) -> None:
    """With unified-planning alone validating, a problem that uses an undeclared type is the
    problem's fault, said in one line with its line: kitcomp's reader reads the files first."""
    good = tmp_path / "good"
    assert invoke(["compile", EXAMPLE, "-o", good]).exit_code == 0
    bad = tmp_path / "typo.pddl"
    bad.write_text((good / "problem.pddl").read_text(encoding="utf-8")
                   .replace("robot_1 - Robot", "robot_1 - Robott"), encoding="utf-8")
    result = invoke(["plan", "--domain", good / "domain.pddl", "--problem", bad,
                     "--validator", "unified-planning", "-o", tmp_path / "out"])
    line = next(n for n, text in enumerate(bad.read_text(encoding="utf-8").splitlines(), 1)
                if "Robott" in text)
    refused(result, bad, f"line {line}", ("object robot_1 is of type Robott",
                                          "which the domain does not declare"))
    nothing_in(tmp_path / "out")


def test_a_time_out_on_pddl_files_names_the_time_asked_for(tmp_path: Path) -> None:
    good = tmp_path / "good"
    assert invoke(["compile", EXAMPLE, "-o", good]).exit_code == 0
    result = invoke(["plan", "--domain", good / "domain.pddl", "--problem",
                     good / "problem.pddl", "--timeout", "0.3"])
    assert result.exit_code == 4
    assert "no plan within 0.3 s" in result.stderr


def test_a_killed_planner_is_an_error_that_says_so(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """A JVM killed by a signal: exit 5 naming the signal; never "unsolvable"."""
    fake = tmp_path / "bin"
    fake.mkdir()
    java = fake / "java"
    java.write_text('#!/bin/sh\nfor a in "$@"; do [ "$a" = -version ] && '
                    '{ echo \'openjdk version "17.0.9"\' >&2; exit 0; }; done\n'
                    "kill -9 $$\n", encoding="utf-8")
    java.chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake}{os.pathsep}{os.environ['PATH']}")
    from kitcomp.planning.java import java_major

    java_major.cache_clear()
    result = invoke(["plan", EXAMPLE, "--json"])
    java_major.cache_clear()
    assert result.exit_code == 5, result.stderr
    assert "killed by SIGKILL" in result.stderr
    assert "unsolvable" not in result.stderr


def test_a_schema_that_is_no_schema_is_refused() -> None:
    owl = ONTOLOGIES / "kitting.owl"
    line = next(f"line {n}" for n, text in enumerate(
        owl.read_text(encoding="utf-8").splitlines(), start=1) if "<rdf:RDF" in text)
    refused(invoke(["check-models", "--xsd", owl]), owl, line,
            ("root element is <rdf:RDF>", "not an XML Schema"))
    refused(invoke(["commands", PLAN, "--cell", EXAMPLE, "--scene", SCENE, "--schema", owl]),
            owl, line, ("not an XML Schema",))


def test_the_crcl_schema_still_validates(tmp_path: Path) -> None:
    result = invoke(["commands", PLAN, "--cell", EXAMPLE, "--scene", SCENE, "--schema", CRCL,
                     "-o", tmp_path / "program.xml"])
    assert result.exit_code == 0, result.stderr
    assert "valid against the schema" in result.stdout


@pytest.mark.parametrize("option", ["check-models --xsd", "commands --schema"])
def test_a_schema_over_the_size_limit_is_not_read(option: str, tmp_path: Path) -> None:
    huge = tmp_path / "huge.xsd"
    with huge.open("wb") as f:
        f.truncate(600 * 1024 * 1024)  # sparse: 600 MB that take no disk
    command, flag = option.split()
    argv = ["check-models", flag, huge] if command == "check-models" else [
        "commands", PLAN, "--cell", EXAMPLE, "--scene", SCENE, flag, huge]
    refused(invoke(argv), huge, None, ("over the limit of 536870912",))


@pytest.mark.parametrize("name", ['a b<>&"', "x/y", "1cell", "", " "])
def test_a_cell_name_must_be_a_plain_name(name: str, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = invoke(["generate", "--parts-types", "1", "--parts-per-kit", "1", "--name", name,
                     "-o", out])
    if name == "":
        assert result.exit_code == 0  # the default name
        return
    assert result.exit_code == 2, result.stderr
    assert result.stderr.startswith(f"kitcomp: --name {name!r}: a cell name is a letter")
    nothing_in(out)


def test_an_iri_with_an_empty_fragment_names_nothing(example_copy: Path) -> None:
    init = example_copy / "init.owl"
    text = init.read_text(encoding="utf-8")
    init.write_text(text.replace('abbreviatedIRI="cell:kit_tray_1"', 'abbreviatedIRI="cell:"'),
                    encoding="utf-8")
    out = example_copy.parent / "out"
    refused(invoke(["compile", example_copy, "-o", out]), init,
            "<https://kitcomp.org/examples/a2b2c1#>", ("empty fragment",))
    nothing_in(out)


@pytest.mark.skipif(shutil.which("sh") is None, reason="needs a shell")
def test_the_installed_script_reports_usage_in_one_line() -> None:
    script = Path(sys.executable).with_name("kitcomp")
    done = subprocess.run([str(script), "compile", "--bogus"], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 2
    (said,) = done.stderr.splitlines()
    assert fnmatch.fnmatchcase(said, "kitcomp compile: no such option '--bogus' (did you mean *"
                               "'--out'*?); see 'kitcomp compile --help'"), said


@pytest.mark.parametrize("sizes", [["--parts-per-kit", "100000000", "--kits", "100000"],
                                   ["--parts-per-kit", "1", "--stock", "1000000000000"]])
def test_a_cell_too_large_to_read_back_is_not_generated(sizes: list[str], tmp_path: Path) -> None:
    """1e13 parts made the machine kill the process (out of memory)."""
    out = tmp_path / "out"
    result = invoke(["generate", "--parts-types", "1", *sizes, "-o", out])
    assert result.exit_code == 2, result.stderr
    assert "more than the 100,000 a generated cell may have" in result.stderr
    nothing_in(out)


@pytest.mark.parametrize(("argv", "option"), [
    (["compile", EXAMPLE, "-o", ""], "'-o' / '--out'"),
    (["plan", EXAMPLE, "-o", " "], "'-o' / '--out'"),
    (["check-predicates", SCENE, "--plot", ""], "'--plot'"),
    (["convert", EXAMPLE / "init.owl", "-o", ""], "'-o' / '--out'"),
])
def test_an_empty_output_path_is_refused(argv: list[object], option: str,
                                         tmp_path: Path) -> None:
    """`-o ""` is no path at all; it used to write into the current folder."""
    result = subprocess.run([sys.executable, "-m", "kitcomp.cli", *map(str, argv)],
                            capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    (line,) = result.stderr.splitlines()
    assert f"invalid value for {option}: an empty path names no file or folder" in line
    assert list(tmp_path.iterdir()) == []


def test_a_scene_error_under_json_names_the_file(tmp_path: Path) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text('{"objects": [1]}', encoding="utf-8")
    for command in ("check-predicates", "relations"):
        result = invoke([command, scene, "--json"])
        assert result.exit_code == 2
        error = json.loads(result.stdout)["error"]
        assert (error["file"], error["where"]) == (str(scene), "$.objects[0]"), error


def test_convert_says_what_nists_soap_xml_is() -> None:
    soap = Path(__file__).parent / "data" / "nist" / "soapInstances.xml"
    for out in ("x.owl", "x.json"):
        line = refused(invoke(["convert", soap, "-o", out]), soap, None,
                       ("NIST's SOAP XML", "a domain, not an instance file",
                        "compile and plan read this file as it is"))
        assert "already" not in line


def test_no_java_is_a_planner_error_as_the_readme_says(tmp_path: Path) -> None:
    """A missing Java was kind "planning" with exit 2 under --json, while the README's table
    gave 5 for a planner that cannot run here: both are 5 now, and the README says so."""
    env = {**os.environ, "PATH": str(tmp_path)}  # no java on it
    for extra in ([], ["--json"]):
        done = subprocess.run([sys.executable, "-m", "kitcomp.cli", "plan", str(EXAMPLE),
                               *extra], capture_output=True, text=True, env=env, timeout=300)
        assert done.returncode == 5, done.stderr
        assert done.stderr.splitlines()[-1].startswith("kitcomp: java not found: the ENHSP "
                                                       "planner needs Java 17")
    assert json.loads(done.stdout)["error"]["kind"] == "planning"
    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    assert "`5` planner error (or a planner that cannot run here, such as no Java 17)" in readme
