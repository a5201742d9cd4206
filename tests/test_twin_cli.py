"""The physics twin on the command line: a monitored run on it (a drop named, a re-plan, the goal
reached), every plan on disk with the CRCL program the twin ran, a stopped run resumed on a twin
rebuilt from its last step, a recorded run whose snapshots are bound to their steps by their
stamps, pictures, and one line when mujoco is missing."""

from __future__ import annotations

import base64
import importlib.util
import json
import re
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from kitcomp.cli import main

from .conftest import JAVA_MISSING, needs_java

# not imported here: MuJoCo picks its OpenGL back end when first imported (kitcomp picks EGL);
# the tests share costly module fixtures: they run on one core, so each fixture is made once
# (make test: --dist loadgroup)
pytestmark = [pytest.mark.skipif(importlib.util.find_spec("mujoco") is None,
                                 reason="the physics twin needs the sim extra (kitcomp[sim])"),
              pytest.mark.xdist_group(__name__)]

PNG = b"\x89PNG\r\n\x1a\n"


def _kitcomp(*args: object) -> Result:
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.fixture(scope="module")
def planned(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """`kitcomp example a2b2c1 -o c && kitcomp plan c -o p`: the cell and its plan."""
    if JAVA_MISSING is not None:
        pytest.skip(JAVA_MISSING)  # the monitor re-plans with ENHSP
    here = tmp_path_factory.mktemp("twin-cli")
    cell, plans = here / "c", here / "p"
    for args in (("example", "a2b2c1", "-o", cell), ("plan", cell, "-o", plans, "-q")):
        done = _kitcomp(*args)
        assert done.exit_code == 0, done.output + done.stderr
    return cell, plans / "plan.txt"


@pytest.fixture(scope="module")
def monitored(planned: tuple[Path, Path]) -> tuple[Path, Result]:
    """`kitcomp monitor c --twin mujoco --fail 9:drop --plan p/plan.txt -o m`."""
    cell, plan = planned
    out = cell.parent / "m"
    return out, _kitcomp("monitor", cell, "--twin", "mujoco", "--fail", "9:drop", "--plan", plan,
                         "-o", out, "--json")


def plan_step(monitored: tuple[Path, Result], n: int) -> str:
    """Step `n` of the first plan of the monitored run, as plan-1.txt has it."""
    line = (monitored[0] / "plan-1.txt").read_text().splitlines()[n - 1]
    return line.split(" ", 1)[1]


def _modes(report: dict[str, object]) -> list[str]:
    steps = report["steps"]
    assert isinstance(steps, list)
    return [m["name"] for s in steps for m in s["failure_modes"]]


@pytest.mark.slow
def test_a_drop_on_the_physics_twin_is_named_re_planned_and_the_goal_reached(
        monitored: tuple[Path, Result]) -> None:
    out, done = monitored
    assert done.exit_code == 0, done.output + done.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "goal-reached" and all(g["holds"] for g in report["goal"])
    step9 = report["steps"][8]
    planned_9 = plan_step(monitored, 9)
    assert step9["action"] == "put-part" and planned_9.startswith("(put-part ")
    assert planned_9.split()[2] == step9["args"][1]
    assert [m["name"] for m in step9["failure_modes"]] == ["part-dropped"]
    assert step9["decision"] == "re-planned"
    assert set(_modes(report)) == {"part-dropped"}
    assert all(s["post"]["scene"] == "(physics twin)" for s in report["steps"] if s["post"])
    # the kit went to the receiver on the twin: the last snapshot shows it
    assert any("kit-location-lbwk" in g["condition"] and "last snapshot" in g["condition"]
               for g in report["goal"])


@pytest.mark.slow
def test_every_plan_of_the_run_is_on_disk_with_the_program_the_twin_ran(
        planned: tuple[Path, Path], monitored: tuple[Path, Result]) -> None:
    cell, plan = planned
    out, done = monitored
    assert done.exit_code == 0, done.output + done.stderr
    report = json.loads((out / "report.json").read_text())
    assert len(report["plans"]) >= 2
    for number, steps in enumerate(report["plans"], start=1):
        lines = (out / f"plan-{number}.txt").read_text().splitlines()
        assert [line.split(" ", 1)[1] for line in lines] == [
            "(" + " ".join([s["action"], *s["args"]]) + ")" for s in steps]
        program = (out / f"plan-{number}.xml").read_text()
        messages = re.findall(r"<Message>(.*?)</Message>", program)
        assert messages == [line.split(" ", 1)[1] for line in lines]
    written = cell.parent / "program.xml"
    done = _kitcomp("commands", plan, "--cell", cell, "-o", written)
    assert done.exit_code == 0, done.output + done.stderr
    assert (out / "plan-1.xml").read_bytes() == written.read_bytes()
    # the re-plan starts where the drop left the robot: part gripper on, nothing held
    second = (out / "plan-2.xml").read_text()
    assert "CloseToolChanger" not in second.split("</Message>")[0]


@pytest.mark.slow
def test_the_report_shows_3d_pictures_of_the_failed_step(
        monitored: tuple[Path, Result]) -> None:
    out, _ = monitored
    page = (out / "report.html").read_text()
    figure = page[page.index('<figure id="step-9">'):].split("</figure>")[0]
    if "2-D:" in figure:
        pytest.skip("no OpenGL renderer here: " + figure.split("2-D:")[1][:120])
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', figure)
    assert len(images) == 2  # before and after the failed step
    assert all(base64.b64decode(i).startswith(PNG) for i in images)
    assert "part-dropped" in figure


@needs_java
@pytest.mark.slow
def test_a_recorded_physics_run_stops_waiting_for_the_new_plans_snapshots(
        planned: tuple[Path, Path]) -> None:
    cell, plan = planned
    run, out = cell.parent / "run", cell.parent / "mon"
    done = _kitcomp("simulate", cell, "--twin", "mujoco", "--plan", plan, "--fail", "9:drop",
                    "--pose-noise", "0.001", "-o", run)
    assert done.exit_code == 0, done.output + done.stderr
    stamps = [json.loads(f.read_text())["stamp"] for f in sorted(run.glob("0*.json"))]
    assert [s["step"] for s in stamps] == list(range(26))
    assert len({s["plan"] for s in stamps}) == 1
    # stamped snapshots are found by their stamps, not by their order among the files
    fifth = next(run.glob("005-*.json"))
    fifth.rename(run / "zz-after-5.json")
    done = _kitcomp("monitor", cell, "--scenes", run, "--plan", plan, "-o", out, "--json")
    assert done.exit_code == 1, done.output + done.stderr
    report = json.loads(done.stdout)
    assert set(_modes(report)) == {"part-dropped"}
    assert [s["action"] for s in report["steps"][:9]] == [
        line.split()[1].lstrip("(") for line in plan.read_text().splitlines()[:9]]
    assert report["status"] == "waiting"
    assert report["message"].endswith("waiting for a snapshot of step 1 of plan 2")
    assert all(not s["post"]["failed"] for s in report["steps"][:8])
    again = _kitcomp("monitor", cell, "--scenes", run, "--plan", plan, "-o", out, "--resume",
                     "--json")
    assert again.exit_code == 1, again.output + again.stderr
    resumed = json.loads(again.stdout)
    assert resumed["status"] == "waiting" and set(_modes(resumed)) == {"part-dropped"}
    assert resumed["message"].endswith("of plan 2")


@pytest.mark.slow
@needs_java
def test_a_stopped_physics_run_resumes_on_a_twin_rebuilt_from_its_last_step(
        planned: tuple[Path, Path], monkeypatch: pytest.MonkeyPatch) -> None:
    """A run stopped after 12 steps (the most one run carries out, made 12 here) goes on with
    --resume on a twin rebuilt from OUT/twin.json: the goal is reached, every step checked out,
    and plan-1.xml is still the whole program `kitcomp commands` writes."""
    from kitcomp.execution import monitor

    cell, plan = planned
    out = cell.parent / "stopped"
    monkeypatch.setitem(monitor.start_run.__kwdefaults__, "max_steps", 12)
    done = _kitcomp("monitor", cell, "--twin", "mujoco", "--plan", plan, "-o", out, "--json")
    report = json.loads(done.stdout)
    assert (done.exit_code, report["status"], len(report["steps"])) == (1, "failed", 12)
    kept = json.loads((out / "twin.json").read_text())
    assert kept["steps"] == 12 and kept["scene"]["stamp"]["step"] == 12
    first = (out / "plan-1.xml").read_bytes()
    again = _kitcomp("monitor", cell, "--twin", "mujoco", "--plan", plan, "-o", out, "--resume",
                     "--json")
    assert again.exit_code == 0, again.output + again.stderr
    resumed = json.loads(again.stdout)
    assert resumed["status"] == "goal-reached" and _modes(resumed) == []
    assert len(resumed["steps"]) == len(plan.read_text().splitlines())
    assert len(resumed["plans"]) == 1
    assert all(s["post"]["scene"] == "(physics twin)" for s in resumed["steps"])
    assert json.loads((out / "twin.json").read_text())["steps"] == len(resumed["steps"])
    assert (out / "plan-1.xml").read_bytes() == first
    # a run on the kinematic twin in the same folder leaves no physics twin behind
    monkeypatch.undo()
    done = _kitcomp("monitor", cell, "--twin", "--plan", plan, "-o", out, "-q")
    assert done.exit_code == 0 and not (out / "twin.json").exists(), done.stderr


@needs_java
def test_a_resume_is_refused_in_one_line_when_the_kept_twin_is_not_the_stored_runs(
        planned: tuple[Path, Path], monkeypatch: pytest.MonkeyPatch) -> None:
    from kitcomp.execution import monitor

    cell, plan = planned
    out = cell.parent / "mismatch"
    monkeypatch.setitem(monitor.start_run.__kwdefaults__, "max_steps", 3)
    done = _kitcomp("monitor", cell, "--twin", "mujoco", "--plan", plan, "-o", out)
    assert done.exit_code == 1, done.output + done.stderr
    kept = json.loads((out / "twin.json").read_text())
    for doc, words in (({**kept, "steps": 2}, "after 2 steps (step 3 of plan sha256:"),
                       ({**kept, "steps": "3"}, "not a count of steps"),
                       (None, "no physics twin kept beside the stored run")):
        (out / "twin.json").unlink(missing_ok=True)
        if doc is not None:
            (out / "twin.json").write_text(json.dumps(doc))
        again = _kitcomp("monitor", cell, "--twin", "mujoco", "--plan", plan, "-o", out,
                         "--resume")
        lines = again.stderr.strip().splitlines()
        assert again.exit_code == 2 and len(lines) == 1 and words in lines[0], again.stderr
        assert "twin.json" in lines[0] and "--restart starts over" in lines[0]


def test_without_mujoco_the_physics_twin_is_one_line_and_exit_2(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from .conftest import EXAMPLE

    monkeypatch.setitem(sys.modules, "mujoco", None)
    for args in (("monitor", EXAMPLE, "--twin", "mujoco", "-o", tmp_path / "m"),
                 ("simulate", EXAMPLE, "--twin", "mujoco", "-o", tmp_path / "r"),
                 ("render", EXAMPLE, "-o", tmp_path / "cell.png")):
        done = _kitcomp(*args)
        assert done.exit_code == 2, done.output
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and "needs mujoco, which is not installed" in lines[0]
        assert "pip install 'kitcomp[sim]'" in lines[0]
    assert not any(tmp_path.iterdir())


def test_twin_options_that_do_not_go_together_are_refused(tmp_path: Path) -> None:
    from .conftest import EXAMPLE

    for args, words in (
            (("--twin", "--pose-noise", "0.01"), "--pose-noise is the physics twin's"),
            (("--twin", "--fail", "9:drop"), "goes with the physics twin"),
            (("--twin", "mujoco", "--fail", "9:wobble"), "unknown fault"),
            (("--twin", "mujoco", "--fail", "x:drop"), "STEP:KIND"),
            (("--twin", "mujoco", "--resume"), "no run to resume"),
            (("--twin", "mujoco", "--resume", "--fail", "9:drop"), "--fail goes with a new run")):
        done = _kitcomp("monitor", EXAMPLE, *args, "-o", tmp_path / "m")
        assert done.exit_code == 2 and words in done.stderr, (args, done.stderr)
    assert not (tmp_path / "m").exists()


@pytest.mark.slow
def test_render_draws_a_cell_as_a_png(tmp_path: Path) -> None:
    from .conftest import EXAMPLE

    out = tmp_path / "cell.png"
    done = _kitcomp("render", EXAMPLE, "--highlight", "part_b_1", "--size", "320", "240",
                    "-o", out)
    if done.exit_code == 2 and "renderer" in done.stderr:
        pytest.skip(f"no OpenGL renderer here: {done.stderr.strip()}")
    assert done.exit_code == 0, done.output + done.stderr
    assert out.read_bytes().startswith(PNG)
    from .test_json_contract import validate

    doc = json.loads(_kitcomp("render", EXAMPLE, "-o", tmp_path / "j.png", "--json").stdout)
    validate(doc, "render")
    assert doc["file"] == str(tmp_path / "j.png") and doc["width"] == 1200
    bad = _kitcomp("render", EXAMPLE, "--highlight", "nothing_1", "-o", tmp_path / "x.png")
    assert bad.exit_code == 2 and "nothing_1" in bad.stderr
