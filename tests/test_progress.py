"""Progress: library code reports phases to a callable; the command line shows them on stderr."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

import kitcomp
from kitcomp import planning
from kitcomp.cli import main

from .conftest import EXAMPLE, needs_java

SCENE = EXAMPLE / "scenes" / "00-initial.json"


class Recorder:
    def __init__(self) -> None:
        self.calls: list[tuple[str, int | None, int | None]] = []

    def __call__(self, phase: str, done: int | None = None, total: int | None = None) -> None:
        self.calls.append((phase, done, total))


@needs_java
def test_planning_reports_its_phases_to_the_callable() -> None:
    """Each phase with its count: it used to be one call, "planning (lifted) and validating",
    with no counts."""
    heard = Recorder()
    result = planning.plan(kitcomp.load(EXAMPLE), progress=heard)
    assert result.solved
    n = len(result.steps)
    assert heard.calls == [("planning (lifted)", 0, 1), ("planning (lifted)", 1, 1),
                           ("binding parts", 0, 1), ("binding parts", 1, 1),
                           ("validating", 0, n), ("validating", n, n)]


@pytest.mark.slow
@needs_java
def test_planning_per_kit_names_each_kit(runner: CliRunner, tmp_path: Path) -> None:
    cell = tmp_path / "cell"
    made = runner.invoke(main, ["generate", "--parts-types", "2", "--parts-per-kit", "2",
                                "--kits", "3", "-o", str(cell)])
    assert made.exit_code == 0, made.stderr
    heard = Recorder()
    result = planning.plan(kitcomp.load(cell), strategy="per-kit", progress=heard)
    assert result.solved
    kits = [(phase, done, total) for phase, done, total in heard.calls if total == 3]
    assert [k[0] for k in kits[:3]] == [f"planning {k}" for k in sorted(
        {o.name for o in kitcomp.load(cell).problem.objects if o.type == "Kit"})]
    assert [k[1:] for k in kits] == [(0, 3), (1, 3), (2, 3), (3, 3)]
    verbose = runner.invoke(main, ["plan", str(cell), "-v"])
    lines = [ln for ln in verbose.stderr.splitlines() if ln.startswith("kitcomp: planning")]
    assert lines[0].startswith(f"{'kitcomp: ' + kits[0][0]} (0/3) [")  # the kit, not "Kit"


@needs_java
def test_the_monitor_reports_steps_and_the_goal(tmp_path: Path) -> None:
    from kitcomp.cli.common import planner_for
    from kitcomp.execution.monitor import Snapshots, start_run
    from kitcomp.execution.store import Store
    from kitcomp.execution.twin import Twin
    from kitcomp.loaders.plan import read_cell_plan
    from kitcomp.loaders.scene import read_scene
    from kitcomp.perception.cell import load_cell

    run = EXAMPLE / "runs" / "part-dropped"
    cell = load_cell(EXAMPLE)
    model, knowledge = cell.compiled, cell.knowledge
    files = sorted(p for p in run.glob("*.json") if p.name != "plan.json")
    snapshots = Snapshots(files, lambda f: read_scene(f, knowledge.class_names()))
    snapshots.then = Twin(cell, snapshots.first())
    heard = Recorder()
    steps = list(read_cell_plan(run / "plan.txt", model))
    report = start_run(model, knowledge, planner_for("enhsp", None, 60), snapshots,
                       Store.create(tmp_path / "world.sqlite"), steps, heard)
    counted = [c for c in heard.calls if c[0] == "monitoring steps"]
    assert [c[1] for c in counted] == list(range(len(report.steps)))
    assert heard.calls[-1] == ("checking the goal", 0, len(model.problem.goal))


def test_the_library_is_silent_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    from kitcomp.progress import silent

    silent("planning", 1, 2)
    assert capsys.readouterr() == ("", "")


def test_progress_is_forced_onto_stderr(runner: CliRunner) -> None:
    result = runner.invoke(main, ["check-predicates", str(SCENE), "--progress"])
    assert result.exit_code == 0
    assert "relations of" in result.stderr and "0:00:0" in result.stderr  # phase, elapsed
    assert "relations of" not in result.stdout


def test_verbose_writes_phases_as_lines(runner: CliRunner) -> None:
    result = runner.invoke(main, ["-v", "check-predicates", str(SCENE)])
    assert result.exit_code == 0
    lines = [line for line in result.stderr.splitlines() if line.startswith("kitcomp: ")]
    assert lines[0].startswith("kitcomp: reading the ontologies and the scene [")
    assert any(line.startswith("kitcomp: relations of ") for line in lines)


def test_no_terminal_no_progress(runner: CliRunner) -> None:
    result = runner.invoke(main, ["check-predicates", str(SCENE)])
    assert result.exit_code == 0
    assert result.stderr == ""


@needs_java
@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_silences_all_but_errors(runner: CliRunner, where: str) -> None:
    args = ["plan", str(EXAMPLE), "--progress"]
    result = runner.invoke(main, ["-q", *args] if where == "before" else [*args, "-q"])
    assert result.exit_code == 0
    assert result.stderr == ""
    assert "(attach-eff robot_1" in result.stdout  # the result itself is still printed
    bad = runner.invoke(main, ["-q", "check-predicates", "missing.json"])
    assert bad.exit_code == 2 and bad.stderr.startswith("kitcomp: missing.json")


def test_quiet_drops_the_lines_that_only_say_what_was_written(runner: CliRunner,
                                                             tmp_path: Path) -> None:
    loud = runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path / "a")])
    assert "10 actions" in loud.stdout
    quiet = runner.invoke(main, ["compile", str(EXAMPLE), "-o", str(tmp_path / "b"), "-q"])
    assert quiet.exit_code == 0 and quiet.stdout == "" and quiet.stderr == ""
    assert (tmp_path / "b" / "domain.pddl").is_file()


def test_quiet_silences_scene_and_convert_warnings_and_the_commands_summary(
        runner: CliRunner, tmp_path: Path) -> None:
    workstation = tmp_path / "workstation.xml"  # in a foreign namespace: read with a warning
    workstation.write_text((EXAMPLE / "workstation.xml").read_text(encoding="utf-8").replace(
        "<KittingWorkstation ", '<KittingWorkstation xmlns="urn:elsewhere" ', 1), "utf-8")
    plan = Path(__file__).parent / "data" / "a2b2c1-plan.txt"
    args = ["commands", str(plan), "--cell", str(EXAMPLE), "--scene", str(workstation),
            "-o", str(tmp_path / "p.xml")]
    loud = runner.invoke(main, args)
    assert loud.exit_code == 0, loud.stderr
    assert "kitcomp: warning: " in loud.stderr
    assert f"{tmp_path / 'p.xml'}: CRCL program of " in loud.stdout
    quiet = runner.invoke(main, [*args, "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == ""
    assert ": CRCL program of " not in quiet.stdout
    assert "attach-eff robot_1" in quiet.stdout  # the program itself is still listed
    convert = ["convert", str(workstation), "-o", str(tmp_path / "scene.json")]
    assert "kitcomp: warning: " in runner.invoke(main, convert).stderr
    quiet = runner.invoke(main, ["-q", *convert])
    assert quiet.exit_code == 0 and quiet.stdout == "" and quiet.stderr == ""
