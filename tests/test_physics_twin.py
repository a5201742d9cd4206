"""The physics twin runs the a2b2c1 CRCL program in MuJoCo; kitcomp's own checks read its
snapshots as any other scene: what physics does (a part falls into the kit, onto the table, off
the cup) is what the checks find, and the failure modes they name."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

from kitcomp.cli import main
from kitcomp.errors import MissingExtra, ModelError
from kitcomp.execution.fmea import diagnose
from kitcomp.execution.physics import (
    Fault,
    PhysicsTwin,
    ProgramStep,
    check_program,
    parse_fault,
    plan_id,
    program_steps,
    run_program,
    scene_document,
)
from kitcomp.loaders import load_knowledge
from kitcomp.loaders.crcl import read_program
from kitcomp.loaders.scene import parse_scene, read_scene
from kitcomp.model.commands import Command, ToolPose
from kitcomp.model.knowledge import Knowledge
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene, Stamp
from kitcomp.model.soap import Atom, Literal
from kitcomp.pddl.plans import parse_plan_text
from kitcomp.perception.checks import Check, action_literals, run_checks
from kitcomp.perception.evaluate import Evaluator

from .conftest import EXAMPLE, JAVA_MISSING, ROOT

#: Its tests share costly module fixtures: they run on one core, so each fixture is made
#: once (make test: --dist loadgroup).
pytestmark = pytest.mark.xdist_group(__name__)

SCENE = EXAMPLE / "scenes" / "00-initial.json"
#: The seed's plan of the cell, for a machine without Java (the physics never skips).
SHIPPED_PLAN = ROOT / "tests" / "data" / "a2b2c1-plan.txt"
PUT_B = PlanStep("put-part", ("robot_1", "part_b_1", "kit_a2b2c1", "work_table_1",
                              "part_b_tray"))


@pytest.fixture(scope="module")
def knowledge() -> Knowledge:
    return load_knowledge()


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> tuple[list[PlanStep], list[ProgramStep]]:
    """The plan `kitcomp plan examples/a2b2c1` gives and the program `kitcomp commands` writes."""
    out = tmp_path_factory.mktemp("a2b2c1")
    runner = CliRunner()
    plan = SHIPPED_PLAN
    if JAVA_MISSING is None:
        done = runner.invoke(main, ["plan", str(EXAMPLE), "-o", str(out), "-q"])
        assert done.exit_code == 0, done.output + done.stderr
        plan = out / "plan.txt"
    done = runner.invoke(main, ["commands", str(plan), "--cell", str(EXAMPLE), "-o",
                                str(out / "program.xml")])
    assert done.exit_code == 0, done.output + done.stderr
    steps = parse_plan_text(plan.read_text())
    return steps, program_steps(read_program(out / "program.xml"))


def _run(knowledge: Knowledge, program: list[ProgramStep], upto: int,
         faults: dict[int, Fault] | None = None, **twin: float) -> PhysicsTwin:
    """A twin of the initial scene that has carried out steps 0 to `upto` of `program`."""
    machine = PhysicsTwin(knowledge, **twin)  # type: ignore[arg-type]
    machine.reset(read_scene(SCENE))
    for step in program[:upto + 1]:
        machine.run(step.commands, (faults or {}).get(step.number))
    return machine


def _check(knowledge: Knowledge, scene: Scene, predicate: str, *args: str) -> Check:
    return run_checks(Evaluator(knowledge, scene), [Literal(Atom(predicate, args))], True)[0]


def _relation(knowledge: Knowledge, scene: Scene, relation: str, a: str, b: str) -> bool:
    ev = Evaluator(knowledge, scene)
    formula = knowledge.spatial.relation(relation).formula
    return ev.value(formula, scene.index(a), scene.index(b))


@pytest.mark.slow
def test_the_whole_program_runs_and_every_step_checks_out(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    check_program(program, steps, "program.xml")
    plan = plan_id([s.text() for s in steps])
    before = PhysicsTwin(knowledge).reset(read_scene(SCENE))
    seen = 0
    for step, snapshot, log in run_program(PhysicsTwin(knowledge), read_scene(SCENE),
                                           [c for s in program for c in s.commands], plan):
        action = steps[step.number - 1]
        for phase, scene in (("pre", before), ("post", snapshot)):
            failed = [c for c in run_checks(Evaluator(knowledge, scene),
                                            action_literals(knowledge, action, phase), False)
                      if not c.ok]
            assert not failed, f"step {step.number} {action.text()} {phase}: {failed}"
        assert log.settled and snapshot.stamp == Stamp(plan, step.number)
        before, seen = snapshot, seen + 1
    assert seen == len(steps) == 25
    assert _check(knowledge, before, "kit-location-lbwk", "kit_a2b2c1",
                  "finished_kit_receiver").holds


@pytest.mark.slow
def test_a_part_released_5_cm_above_its_kit_slot_falls_into_the_kit(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    number = steps.index(PUT_B) + 1
    machine = _run(knowledge, program, number - 1)
    commands = list(program[number].commands)
    release = next(i for i, c in enumerate(commands) if c.kind == "SetEndEffector")
    down = commands[release - 1]
    assert down.kind == "MoveTo" and down.pose is not None and down.straight
    x, y, z = down.pose.point
    commands[release - 1] = replace(down, pose=replace(down.pose, point=(x, y, z + 0.05)))
    held = machine.snapshot().get("part_b_1")
    log = machine.run(commands)
    after = machine.snapshot()
    assert "released part_b_1" in log.events
    kit = after.get("kit_a2b2c1")
    assert held.lo[2] > kit.hi[2]  # it was held above the kit before the step
    assert after.get("part_b_1").lo[2] == pytest.approx(kit.lo[2], abs=2 * after.tolerance)
    placed = _check(knowledge, after, "part-location-kit", "part_b_1", "kit_a2b2c1")
    assert placed.ok and placed.holds, placed.explanation
    assert after.get("part_b_1").ref == "kit_a2b2c1"


@pytest.mark.slow
def test_a_part_released_above_the_table_beside_the_kit_lies_on_the_table(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    number = steps.index(PUT_B) + 1
    machine = _run(knowledge, program, number - 1)
    log = machine.run(program[number].commands, parse_fault("misplace:0.3"))
    after = machine.snapshot()
    assert "released part_b_1" in log.events
    part, kit = after.get("part_b_1"), after.get("kit_a2b2c1")
    assert part.lo[0] > kit.hi[0]  # beside the kit
    assert not _check(knowledge, after, "part-location-kit", "part_b_1", "kit_a2b2c1").holds
    assert _relation(knowledge, after, "OnTopWithContact", "part_b_1", "work_table_1")
    assert after.get("part_b_1").ref == "work_table_1"
    found = diagnose(knowledge, PUT_B, "post", run_checks(
        Evaluator(knowledge, after), action_literals(knowledge, PUT_B, "post"), False))
    assert [d.mode.name for d in found] == ["part-dropped"]


def test_a_drop_loses_the_part_mid_transfer_and_the_checks_name_part_dropped(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    number = steps.index(PUT_B) + 1
    machine = _run(knowledge, program, number - 1)
    start = machine.snapshot().get("part_b_1")
    log = machine.run(program[number].commands, parse_fault("drop"))
    after = machine.snapshot()
    assert any("dropped" in e for e in log.events) and log.settled
    part, kit = after.get("part_b_1"), after.get("kit_a2b2c1")
    # it fell partway between the parts tray and the kit, onto the table
    assert kit.hi[1] < part.lo[1] and part.hi[1] < start.lo[1]
    assert _relation(knowledge, after, "OnTopWithContact", "part_b_1", "work_table_1")
    checks = run_checks(Evaluator(knowledge, after), action_literals(knowledge, PUT_B, "post"),
                        False)
    assert [d.mode.name for d in diagnose(knowledge, PUT_B, "post", checks)] == ["part-dropped"]


def test_a_slip_leaves_the_part_behind_when_the_tool_lifts(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    take = PlanStep("take-part", ("robot_1", "part_b_1", "part_b_tray", "part_gripper",
                                  "work_table_1", "kit_a2b2c1"))
    number = steps.index(take) + 1
    machine = _run(knowledge, program, number - 1)
    log = machine.run(program[number].commands, parse_fault("slip"))
    after = machine.snapshot()
    assert log.events[0] == "grasped part_b_1" and "slipped" in log.events[1]
    assert _check(knowledge, after, "part-location-partstray", "part_b_1", "part_b_tray").holds
    checks = run_checks(Evaluator(knowledge, after), action_literals(knowledge, take, "post"),
                        False)
    assert [d.mode.name for d in diagnose(knowledge, take, "post", checks)] == \
        ["part-not-grasped"]


def test_a_tool_changer_that_does_not_lock_leaves_the_gripper_in_its_holder(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    attach = PlanStep("attach-eff", ("robot_1", "part_gripper", "part_gripper_holder"))
    number = steps.index(attach) + 1
    machine = _run(knowledge, program, number - 1)
    machine.run(program[number].commands, parse_fault("tool-not-attached"))
    after = machine.snapshot()
    assert _check(knowledge, after, "endeffector-location-endeffectorholder", "part_gripper",
                  "part_gripper_holder").holds
    checks = run_checks(Evaluator(knowledge, after), action_literals(knowledge, attach, "post"),
                        False)
    assert [d.mode.name for d in diagnose(knowledge, attach, "post", checks)] == \
        ["end-effector-not-attached"]


def test_pose_noise_moves_sensed_poses_by_about_its_size_and_repeats_with_its_seed(
        knowledge: Knowledge) -> None:
    import numpy as np

    def offsets(sigma: float, seed: int) -> np.ndarray:
        twin = PhysicsTwin(knowledge, pose_noise=sigma, seed=seed)
        twin.reset(read_scene(SCENE))
        exact, noisy = twin.snapshot(noise=False), twin.snapshot()
        return np.array([np.subtract(b.point, a.point) for a, b in zip(
            exact.objects, noisy.objects, strict=True) if a.name != "robot_1"])

    assert not offsets(0.0, 1).any()
    moved = offsets(0.001, 1)
    assert 0.0005 < float(np.sqrt((moved ** 2).mean())) < 0.002
    assert np.array_equal(moved, offsets(0.001, 1)) and not np.array_equal(moved,
                                                                          offsets(0.001, 2))


def test_a_snapshot_round_trips_through_scene_json(knowledge: Knowledge) -> None:
    twin = PhysicsTwin(knowledge)
    twin.reset(read_scene(SCENE))
    snapshot = twin.snapshot(Stamp("sha256:00000000000000ff", 3))
    doc = scene_document(snapshot, "after step 3")
    back = parse_scene(json.dumps(doc), "snapshot.json", known_classes=knowledge.class_names())
    assert back.stamp == snapshot.stamp and back.names == snapshot.names
    for a, b in zip(snapshot.objects, back.objects, strict=True):
        assert a.ref == b.ref and a.cls == b.cls
        assert max(abs(u - v) for u, v in zip(a.lo + a.hi, b.lo + b.hi, strict=True)) < 1e-5


def _box_scene(has_top: bool | None, mass: float | None) -> str:
    def obj(name: str, cls: str, ref: str, point: list[float], box: dict[str, object],
            **extra: object) -> dict[str, object]:
        return {"name": name, "class": cls, **extra, "shape": {"box": box},
                "pose": {"ref": ref, "point": point, "x_axis": [1, 0, 0], "z_axis": [0, 0, 1]}}

    box: dict[str, object] = {"length": 0.3, "width": 0.3, "height": 0.1}
    if has_top is not None:
        box["has_top"] = has_top
    part = {"mass": mass} if mass is not None else {}
    return json.dumps({"objects": [
        obj("table", "WorkTable", "world", [0, 0, 0], {"length": 1, "width": 1, "height": 0.7}),
        obj("crate", "BoxyObject", "table", [0, 0, 0.7], box),
        obj("robot_1", "Robot", "world", [0, 0, 1.0], {"length": 0.1, "width": 0.1,
                                                       "height": 0.1}),
        obj("part", "Part", "world", [0, 0, 0.85], {"length": 0.04, "width": 0.04,
                                                    "height": 0.02}, **part)]})


@pytest.mark.parametrize(("has_top", "relation"), [(False, "RestsIn"), (True, "OnTopWithContact"),
                                                   (None, "OnTopWithContact")])
def test_an_open_box_takes_a_falling_part_in_and_a_closed_one_on_top(
        knowledge: Knowledge, has_top: bool | None, relation: str) -> None:
    twin = PhysicsTwin(knowledge)
    after = twin.reset(parse_scene(_box_scene(has_top, None), "crate.json"))
    assert _relation(knowledge, after, relation, "part", "crate")
    assert after.get("part").ref == "crate"


def test_a_mass_from_the_file_is_the_bodys_mass(knowledge: Knowledge) -> None:
    twin = PhysicsTwin(knowledge)
    twin.reset(parse_scene(_box_scene(False, 0.25), "crate.json"))
    assert twin.engine.mass("part") == pytest.approx(0.25)
    twin.reset(parse_scene(_box_scene(False, None), "crate.json"))
    assert twin.engine.mass("part") == pytest.approx(0.04 * 0.04 * 0.02 * twin.settings.density)


def test_a_program_not_of_the_plan_is_refused(
        cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    steps, program = cell
    with pytest.raises(ModelError, match="step 2 of the program is"):
        check_program(program, [steps[0], steps[2], *steps[2:]], "program.xml")
    with pytest.raises(ModelError, match="the program has 25 steps, the plan 24"):
        check_program(program, steps[:-1], "program.xml")


def test_faults_are_read_from_their_text() -> None:
    assert parse_fault("misplace:0.1") == Fault("misplace", (0.1, 0.0, 0.0))
    assert parse_fault("misplace:0.05,-0.02").offset == (0.05, -0.02, 0.0)
    assert parse_fault("drop").text() == "drop"
    for bad, words in (("wobble", "unknown fault"), ("drop:3", "takes no value"),
                       ("misplace:far", "metres"), ("misplace:1,2,3,4", "one to three")):
        with pytest.raises(ValueError, match=words):
            parse_fault(bad)


def test_a_twin_without_the_sim_extra_says_which_to_install(
        knowledge: Knowledge, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "mujoco", None)
    with pytest.raises(MissingExtra) as caught:
        PhysicsTwin(knowledge).reset(read_scene(SCENE))
    assert caught.value.message() == ("the physics twin needs mujoco, which is not installed: "
                                      "pip install 'kitcomp[sim]'")


def test_a_cell_without_a_robot_is_refused(knowledge: Knowledge) -> None:
    doc = json.loads(_box_scene(False, None))
    doc["objects"] = [o for o in doc["objects"] if o["name"] != "robot_1"]
    with pytest.raises(ModelError, match="no robot"):
        PhysicsTwin(knowledge).reset(parse_scene(json.dumps(doc), "crate.json"))


def test_nothing_is_grasped_where_the_cup_touches_nothing(knowledge: Knowledge) -> None:
    twin = PhysicsTwin(knowledge)
    twin.reset(read_scene(SCENE))
    attach = [Command("MoveTo", 1, ToolPose((-0.8, 0.0, 1.0))),
              Command("MoveTo", 1, ToolPose((-0.8, 0.0, 0.9)), straight=True),
              Command("CloseToolChanger", 1),
              Command("MoveTo", 1, ToolPose((0.3, 0.3, 1.0))),
              Command("SetEndEffector", 1, setting=1.0)]
    log = twin.run(attach)
    assert log.events == ["took end effector tray_gripper", "the grasp found nothing under the cup"]
    assert twin.snapshot().get("tray_gripper").ref == "robot_1"


def test_the_twin_does_not_load_on_import(tmp_path: Path) -> None:
    import subprocess
    import sys

    code = ("import sys, kitcomp.execution.physics; "
            "print(sorted(m for m in ('mujoco', 'matplotlib') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, cwd=tmp_path)
    assert done.stdout.strip() == "[]"


# -- pictures ---------------------------------------------------------------------------------

def _near(image: object, anchor: tuple[float, float], wanted: object, radius: int = 6) -> bool:
    """Whether a pixel within `radius` of `anchor` has the colour `wanted` tells (a test)."""
    import numpy as np

    pixels = np.asarray(image, dtype=float)
    x, y = round(anchor[0]), round(anchor[1])
    patch = pixels[max(y - radius, 0):y + radius + 1, max(x - radius, 0):x + radius + 1]
    return bool(any(wanted(p) for row in patch for p in row))  # type: ignore[operator]


@pytest.mark.slow
def test_a_picture_shows_the_failed_part_highlighted_and_its_place_as_a_ghost(
        knowledge: Knowledge, cell: tuple[list[PlanStep], list[ProgramStep]]) -> None:
    from kitcomp import load_cell
    from kitcomp.execution.kinematics import Kinematics
    from kitcomp.execution.physics import NoRenderer, cell_png
    from kitcomp.execution.physics.render import View, render

    steps, program = cell
    number = steps.index(PUT_B) + 1
    machine = _run(knowledge, program, number - 1)
    planned = Kinematics(load_cell(EXAMPLE), machine.snapshot(), tool="part_gripper",
                         held="part_b_1")
    planned.step(PUT_B)
    ghost = planned.scene.get("part_b_1")
    machine.run(program[number].commands, parse_fault("drop"))
    after = machine.snapshot()
    try:
        shot = render(after, knowledge, highlight=("part_b_1",), ghosts=(ghost,),
                      view=View(focus=("part_b_1", "kit_a2b2c1")), size=(640, 480))
    except NoRenderer as e:
        pytest.skip(f"no OpenGL renderer here: {e.message()}")
    assert shot.image.shape == (480, 640, 3)
    assert set(shot.anchors) == {"part_b_1", "ghost_part_b_1"}
    assert _near(shot.image, shot.anchors["part_b_1"],
                 lambda p: p[0] > 1.5 * p[1] and p[2] > 1.5 * p[1])  # magenta: highlighted
    assert _near(shot.image, shot.anchors["ghost_part_b_1"],
                 lambda p: p[1] > p[0] + 20 and p[1] > p[2] + 10)  # green: the ghost
    png = cell_png(after, knowledge, highlight=("part_b_1", "kit_a2b2c1"), ghosts=(ghost,),
                   title="put-part: part-dropped", size=(640, 480))
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 20_000


def test_without_an_opengl_renderer_a_picture_is_one_line_saying_so(
        knowledge: Knowledge, monkeypatch: pytest.MonkeyPatch) -> None:
    import mujoco

    from kitcomp.execution.physics import NoRenderer
    from kitcomp.execution.physics.render import render

    def broken(*_: object) -> None:
        raise RuntimeError("Attempt to call an undefined function eglGetDisplay")

    monkeypatch.setattr(mujoco, "Renderer", broken)
    with pytest.raises(NoRenderer) as caught:
        render(read_scene(SCENE), knowledge)
    message = caught.value.message()
    assert message.startswith("no OpenGL renderer for 3-D pictures (Attempt to call")
    assert "MUJOCO_GL=egl or osmesa" in message and "\n" not in message


def test_labels_are_spread_a_line_apart_within_the_picture() -> None:
    import itertools

    from kitcomp.execution.physics.picture import spread

    out = spread([0.5, 0.5, 0.51, 0.52, 0.99, 1.0], 0.05, 0.05, 0.95)
    assert all(b - a >= 0.05 - 1e-12 for a, b in itertools.pairwise(out))
    assert out[0] >= 0.05 and out[-1] <= 0.95
    assert spread([0.1, 0.3], 0.05) == [0.1, 0.3]  # where they fit, where they were wanted


def test_twin_settings_refuse_what_cannot_be_simulated() -> None:
    from kitcomp.execution.physics import Settings

    for bad, words in (({"speed": 0.0}, "speed must be"), ({"timestep": float("inf")}, "timestep"),
                       ({"slip_factor": 1.0}, "more than 1")):
        with pytest.raises(ValueError, match=words):
            Settings(**bad)  # type: ignore[arg-type]
    assert Settings(speed=1.0).speed == 1.0
