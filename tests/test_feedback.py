"""What the command line tells a person: where each output went (not under -q), the monitor's
table aligned whatever the length of its actions, and nothing but errors under -q."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.cli.render import report_table
from kitcomp.execution.records import PhaseRecord, Report, StepRecord
from kitcomp.loaders.plan import parse_step

from .conftest import EXAMPLE, needs_java

SCENE = EXAMPLE / "scenes" / "00-initial.json"
RUN = EXAMPLE / "runs" / "part-dropped"


def _record(number: int, text: str, on: str = "snapshot") -> StepRecord:
    phase = PhaseRecord(on, f"{number:03d}.json")
    return StepRecord(number, parse_step(text), phase, phase)


def test_the_monitor_table_stays_aligned_past_72_characters() -> None:
    long = "take-part robot_1 part_gripper_of_the_left_arm_1 part_a_tray_on_the_far_table " \
           "part_gripper work_table_1 kit_a2b2c1_of_order_12345"
    report = Report([_record(1, "attach-eff robot_1 tray_gripper tray_gripper_holder"),
                     _record(2, long, "twin"), _record(10, "put-kit robot_1 kit finished")],
                    status="goal-reached", message="the goal holds")
    rows = report_table(report).splitlines()[:4]
    assert len(f"({long})") > 72
    starts = {row.index(on) for row in rows for on in ("checked on", "snapshot", "twin")
              if on in row}
    assert len(starts) == 1, rows  # the third column starts at one place on every row
    assert rows[3].startswith("  10  (put-kit")


def test_check_predicates_says_where_the_picture_went(tmp_path: Path) -> None:
    png = tmp_path / "scene.png"
    result = CliRunner().invoke(main, ["check-predicates", str(SCENE), "--plot", str(png)])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.splitlines() == [f"kitcomp: {png}: the scene drawn, coloured by the "
                                          "checks"]
    assert png.stat().st_size > 10_000
    quiet = CliRunner().invoke(main, ["check-predicates", str(SCENE), "--plot", str(png), "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == ""


@pytest.mark.slow
@needs_java
def test_the_monitor_says_where_its_report_went_and_is_quiet_under_q(tmp_path: Path) -> None:
    out = tmp_path / "out"
    args = ["monitor", str(EXAMPLE), "--scenes", str(RUN), "--plan", str(RUN / "plan.txt"),
            "--simulate", "-o", str(out)]
    loud = CliRunner().invoke(main, args)
    assert loud.exit_code == 0, loud.stderr
    assert f"kitcomp: {out / 'report.html'}: the run's report" in loud.stderr
    assert loud.stdout.startswith("step  action")
    quiet = CliRunner().invoke(main, [*args, "-q"])
    assert quiet.exit_code == 0
    assert (quiet.stdout, quiet.stderr) == ("", "")
    assert (out / "report.txt").read_text(encoding="utf-8") == loud.stdout


@needs_java
def test_plan_says_where_its_files_went(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["plan", str(EXAMPLE), "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.splitlines()[-1] == (
        f"kitcomp: {out}: plan.txt, plan.json, domain.pddl, problem.pddl, lifted-domain.pddl, "
        "lifted-problem.pddl written")


def test_nists_warnings_are_one_line_per_kind_and_v_lists_each(tmp_path: Path) -> None:
    """Compiling NIST's files said 13 warning lines; the same check on many objects or files
    is now one line with a count."""
    nist = Path(__file__).parent / "data" / "nist"
    args = ["compile", str(nist / "soapInstances.owl"), "--init",
            str(nist / "kittingInstancesInit1.owl"), "--goal",
            str(nist / "kittingInstancesGoal1.owl"), "-o", str(tmp_path / "out")]
    each = CliRunner().invoke(main, [*args, "-v"])
    grouped = CliRunner().invoke(main, args)
    assert each.exit_code == grouped.exit_code == 0, grouped.stderr
    every = [ln for ln in each.stderr.splitlines() if ln.startswith("kitcomp: warning: ")]
    lines = grouped.stderr.splitlines()
    assert all(ln.startswith("kitcomp: warning: ") for ln in lines), lines
    assert len(every) == 13 and len(lines) == 4, lines
    counted = [int(ln.rsplit("(and ", 1)[1].split()[0]) + 1 if "more like it" in ln else 1
               for ln in lines]
    assert sum(counted) == len(every)
    assert sum("is declared in kit_1 by its location" in ln for ln in lines) == 1


PLAN = RUN / "plan.txt"


def test_simulate_says_what_the_failure_it_injected_did(tmp_path: Path) -> None:
    """`simulate --fail 9:drop` said only how many snapshots it wrote."""
    out = tmp_path / "run"
    args = ["simulate", str(EXAMPLE), "--scene", str(SCENE), "--plan", str(PLAN), "-o", str(out)]
    result = CliRunner().invoke(main, [*args, "--fail", "9:drop"])
    assert result.exit_code == 0, result.stderr
    step = PLAN.read_text(encoding="utf-8").splitlines()[8].split(" ", 1)[1]
    assert step.startswith("(put-part robot_1 part_a_1 ")
    assert result.stderr.splitlines() == [
        f"kitcomp: step 9 {step}: part_a_1 dropped, as --fail 9:drop asked; "
        f"{out / '009-put-part.json'} shows where it fell"]
    quiet = CliRunner().invoke(main, [*args, "--fail", "9:drop", "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == "" and quiet.stdout == ""


def test_simulate_refuses_a_drop_where_nothing_is_put_down(tmp_path: Path) -> None:
    """A drop injected into a step that puts nothing down changed nothing, yet its snapshot
    said "FAILED: dropped"."""
    out = tmp_path / "run"
    result = CliRunner().invoke(main, ["simulate", str(EXAMPLE), "--scene", str(SCENE), "--plan",
                                       str(PLAN), "--fail", "8:drop", "-o", str(out)])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        "kitcomp: --fail 8:drop: step 8 (take-part robot_1 part_a_1 part_a_tray part_gripper "
        "work_table_1 kit_a2b2c1) puts nothing down; a drop needs a step that puts down what "
        "the robot holds"]
    assert not out.exists()
