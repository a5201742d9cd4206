"""Carrying out a plan: robot commands (CRCL), the digital twin, the execution monitor."""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from kitcomp.cli.common import (
    GOAL_OPTION,
    INIT_OPTION,
    SCENE_OVERRIDE,
    Seconds,
    cell_command,
    cell_options,
    command_cell,
    echo_json,
    load_plan,
    mesh_outside,
    planner_for,
    reported,
)
from kitcomp.cli.feedback import done, progress_shown, quiet, say
from kitcomp.cli.outputs import OUTPUT, in_folder, refuse_overwrite
from kitcomp.cli.render import report_table
from kitcomp.cli.report_page import report_html
from kitcomp.cli.twins import (
    TWINS,
    Programs,
    parse_fail,
    physics_picture,
    physics_scenes,
    plan_files,
    simulate_physics,
    stale_plan_file,
    twin_files,
)
from kitcomp.errors import KitcompError, LoadError

if TYPE_CHECKING:
    from collections.abc import Iterator, Sequence

    from kitcomp.execution.monitor import Scenes
    from kitcomp.execution.records import StepRecord
    from kitcomp.model import PlanStep
    from kitcomp.model.cell import Cell
    from kitcomp.model.knowledge import Knowledge

FAIL_OPTION = click.option(
    "--fail", "fail", metavar="STEP:KIND",
    help="Make this step of the plan fail on the twin: drop (the kinematic twin: the held "
         "object lands beside its destination); with --twin mujoco also misplace[:DX[,DY[,DZ]]]"
         ", slip, tool-not-attached (twin.md).")
POSE_NOISE_OPTION = click.option(
    "--pose-noise", "pose_noise", type=click.FloatRange(0.0, 1.0), metavar="M",
    help="With --twin mujoco: a sensor error of M metres (standard deviation, per axis) in "
         "each snapshot's positions.")


@cell_command("simulate")
@SCENE_OVERRIDE
@click.option("--plan", "plan_file", type=click.Path(path_type=Path),
              help="Run this plan (plan.txt or plan.json) instead of planning.")
@click.option("--twin", "twin", type=click.Choice(TWINS), default="kinematic",
              show_default=True,
              help="The twin: the kinematic model (objects set where the step puts them) or "
                   "MuJoCo's physics (the step's CRCL commands carried out; the sim extra).")
@FAIL_OPTION
@POSE_NOISE_OPTION
@click.option("--steps", "limit", type=click.IntRange(0), help="Stop after this many steps.")
@click.option("--timeout", type=Seconds(), default=None,
              help="Seconds the planner may run (without --plan).")
@click.option("-o", "--out", "out", type=OUTPUT, required=True,
              help="Folder for the snapshots (and plan.txt).")
@cell_options
@reported
def simulate_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                     scene: Path | None, plan_file: Path | None, twin: str, fail: str | None,
                     pose_noise: float | None, limit: int | None, timeout: float | None,
                     out: Path, trust: str, as_json: bool) -> None:
    """Dry-run a plan on a digital twin of the cell and write the snapshot after each step.

    CELL: a cell folder, or ontology files with --init and --goal, as for compile; the twin
    starts from the cell's own geometry (--scene: another snapshot instead).

    With --twin mujoco each step's CRCL commands (those `kitcomp commands` writes) run on the
    physics twin, and each snapshot is stamped with the plan and the step it follows.

    Exit status: 0 simulated, 2 bad input (the sim extra missing too); without --plan, 1 when
    the goal is proven unsolvable, 4 when the planner times out, 5 when it fails.

    \b
      kitcomp simulate cell --scene cell/scenes/00-initial.json -o run
      kitcomp simulate cell --scene cell/scenes/00-initial.json --plan plan.txt \\
          --fail 9:drop -o run
      kitcomp simulate cell --twin mujoco --fail 9:drop --pose-noise 0.001 -o run
      kitcomp monitor cell --scenes run --plan run/plan.txt -o report
    """
    import json

    from kitcomp.execution.physics.engine import load_mujoco
    from kitcomp.fileio import write_texts

    if plan_file is not None and timeout is not None:
        raise KitcompError("--timeout is for the planner; with --plan nothing is planned")
    _twin_options(twin, fail, pose_noise)
    earlier = [p for p in out.iterdir() if _is_snapshot(p.name)] if out.is_dir() else []
    refuse_overwrite([*in_folder(out, "plan.txt", "000-initial.json"), *earlier], paths, init,
                     goal, scene, plan_file)
    cell = command_cell(paths, init, goal, scene, trust)
    model = cell.compiled
    faults = parse_fail(fail, twin)
    if twin == "mujoco":
        load_mujoco("the physics twin (--twin mujoco)")  # one line, before anything is planned
    steps = load_plan(plan_file, model, planner_for("enhsp", None, timeout))
    fail_step, failure = next(iter(faults.items()), (0, ""))
    run_steps = len(steps) if limit is None else min(limit, len(steps))
    if fail is not None and not 1 <= fail_step <= run_steps:
        raise KitcompError(f"--fail {fail}: step {fail_step} is not one of the {run_steps} steps "
                           f"simulated (1 to {run_steps})")
    chosen = steps[:limit] if limit is not None else steps
    snapshots: list[dict[str, Any]] = []
    injected = ""
    if twin == "mujoco":
        runs, initial = simulate_physics(cell, steps, len(chosen), faults, pose_noise or 0.0)
    else:
        runs, initial, injected = _simulate_kinematic(cell, chosen, fail_step, fail or "",
                                                      str(failure), out)
    texts = {"000-initial.json": json.dumps(initial, indent=1)}
    for number, step, doc in runs:
        name = f"{number:03d}-{step.action}.json"
        texts[name] = json.dumps(doc, indent=1)
        snapshots.append({"number": number, **step.to_json(), "file": str(out / name),
                          "failure": str(failure) if number == fail_step else None})
    texts["plan.txt"] = "".join(f"{i} {s.text()}\n" for i, s in enumerate(steps, start=1))
    write_texts(out, texts, stale=_is_snapshot)  # an earlier run's snapshots go with it
    if as_json:
        echo_json({"out": str(out), "initial": str(out / "000-initial.json"),
                   "snapshots": snapshots, "plan": [s.to_json() for s in steps]})
        return
    if injected:
        say(injected)
    done(f"{out}: {len(texts) - 1} snapshots for {len(steps)} plan steps")


def _simulate_kinematic(cell: Cell, chosen: Sequence[PlanStep], fail_step: int, fail: str,
                        failure: str, out: Path
                        ) -> tuple[Iterator[tuple[int, PlanStep, dict[str, Any]]],
                                   dict[str, Any], str]:
    """The kinematic twin's run: each step's snapshot document, the initial one, and what the
    --fail drop did ('' when none was asked)."""
    from kitcomp.execution.twin import scene_json, simulate, start_scene, twin_for

    kinematic = twin_for(cell, start_scene(cell), cell.compiled.problem.init)
    initial = scene_json(kinematic.scene, "initial")
    ran: list[tuple[int, PlanStep, dict[str, Any]]] = []
    injected, held = "", kinematic.held
    for n, s, after in simulate(kinematic, chosen, fail_step, failure):
        if n == fail_step:
            injected = _dropped(fail, n, s, held, kinematic.held, out / f"{n:03d}-{s.action}.json")
        held = kinematic.held
        ran.append((n, s, scene_json(after, f"after {s.text()}" + (
            " (FAILED: dropped)" if n == fail_step else ""))))
    return iter(ran), initial, injected


def _dropped(fail: str, number: int, step: PlanStep, before: str | None, after: str | None,
             snapshot: Path) -> str:
    """What `--fail N:drop` did at step `number`, said for the user; KitcompError when the step
    put nothing down (the robot held nothing, or holds it still), so nothing could drop."""
    if before is None or after == before:
        raise KitcompError(f"--fail {fail}: step {number} {step.text()} puts nothing down; a "
                           "drop needs a step that puts down what the robot holds")
    return (f"kitcomp: step {number} {step.text()}: {before} dropped, as --fail {fail} asked; "
            f"{snapshot} shows where it fell")


def _is_snapshot(name: str) -> bool:
    """Whether `name` is one of the snapshots `simulate` writes (NNN-action.json)."""
    return re.fullmatch(r"\d{3}-[\w.-]+\.json", name) is not None


def _twin_options(twin: str | None, fail: str | None, pose_noise: float | None) -> None:
    """--pose-noise goes with the physics twin, --fail with a twin."""
    if pose_noise is not None and twin != "mujoco":
        raise KitcompError("--pose-noise is the physics twin's sensor noise: give --twin mujoco")
    if fail is not None and twin is None:
        raise KitcompError("--fail makes a twin fail: give --twin (or --twin mujoco)")


#: What a monitored run writes into OUT (the world model is its own input with --resume).
MONITOR_FILES = ("report.json", "report.txt", "report.html")

#: goal reached 0; planner time-out 4 or error 5 when re-planning stopped the run; else 1.
MONITOR_EXIT = {"goal-reached": 0, "timeout": 4, "error": 5}


@cell_command("monitor")
@click.option("--scenes", "scenes_dir", type=click.Path(path_type=Path),
              help="Folder of snapshots in order: the initial one, then one after each step.")
@click.option("--twin", "twin", type=click.Choice(TWINS), is_flag=False,
              flag_value="kinematic", default=None, metavar="[mujoco]",
              help="Run the plan on a digital twin of the cell, step by step, from its own "
                   "geometry (instead of a folder of snapshots): --twin alone the kinematic "
                   "model, --twin mujoco the physics twin running each step's CRCL commands "
                   "(the sim extra).")
@FAIL_OPTION
@POSE_NOISE_OPTION
@SCENE_OVERRIDE
@click.option("--plan", "plan_file", type=click.Path(path_type=Path),
              help="Run this plan instead of planning first.")
@click.option("--simulate", is_flag=True,
              help="With --scenes: when the snapshots run out, go on with the digital twin's "
                   "predictions.")
@click.option("--resume", is_flag=True,
              help="Go on from the run kept in OUT/world.sqlite (a --plan must be its plan).")
@click.option("--restart", is_flag=True,
              help="Start a new run even with --resume, replacing the one kept in OUT.")
@click.option("--timeout", type=Seconds(), default=60.0,
              show_default=True, help="Seconds each (re-)planning may take.")
@click.option("-o", "--out", "out", type=OUTPUT, required=True,
              help="Folder for report.json, report.txt, report.html and the world model "
                   "world.sqlite.")
@cell_options
@reported
def monitor_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                    scenes_dir: Path | None, twin: str | None, fail: str | None,
                    pose_noise: float | None, scene: Path | None,
                    plan_file: Path | None, simulate: bool, resume: bool, restart: bool,
                    timeout: float, out: Path, trust: str, as_json: bool) -> None:
    """Run a plan on the cell: check before and after each step, name failures, recover.

    CELL: a cell folder, or ontology files with --init and --goal, as for compile. The scenes
    come from a folder of snapshots (--scenes) or from the digital twin of the cell (--twin),
    which carries out each step from the cell's own geometry (--scene: another start).

    A failure mode's canned remedy is carried out next; where none exists the monitor re-plans
    from the snapshot. Exit status 0 when the goal is reached, 1 when the run stopped short
    (or the goal is proven unsolvable), 2 bad input, 4 when the planner timed out and 5 when it
    failed (planning first, or re-planning).
    The whole plan is checked against the cell before its first step. The world model is kept
    in OUT/world.sqlite; --resume goes on with it (refused when there is none, when it is
    damaged, or when --plan names another plan: --restart starts over with that plan).

    \b
      kitcomp monitor cell --scenes cell/runs/part-dropped \\
          --plan cell/runs/part-dropped/plan.txt --simulate -o out
      kitcomp monitor cell --scenes snapshots -o out            # plans first
      kitcomp monitor cell --scenes snapshots -o out --resume   # goes on where it stopped
    """
    import json

    from kitcomp.execution.monitor import resumable, resume_run, start_run
    from kitcomp.execution.store import Store
    from kitcomp.fileio import ensure_folder, write_texts
    from kitcomp.loaders.plan import read_cell_plan

    if (scenes_dir is None) == (twin is None):
        raise KitcompError("give --scenes DIR (a folder of snapshots) or --twin (the digital "
                           "twin of the cell), one of them")
    if simulate and twin:
        raise KitcompError("--simulate goes with --scenes: with --twin every scene is the "
                           "twin's")
    _twin_options(twin, fail, pose_noise)
    if fail is not None and twin != "mujoco":
        raise KitcompError("--fail in a monitored run goes with the physics twin: give "
                           "--twin mujoco (or record a failing run with simulate --fail)")
    if fail is not None and resume and not restart:
        raise KitcompError("--fail goes with a new run: a resumed run on the physics twin runs "
                           "without faults (--restart starts over)")
    files = _snapshot_files(scenes_dir) if scenes_dir is not None else []
    refuse_overwrite(in_folder(out, *MONITOR_FILES), paths, init, goal, scene, plan_file, files)
    cell = command_cell(paths, init, goal, scene, trust)
    model, knowledge = cell.compiled, cell.knowledge
    faults = parse_fail(fail, twin or "")
    stored = Store.open(out / "world.sqlite") if resume and not restart else None
    physics = physics_scenes(cell, faults, pose_noise or 0.0, out, stored) \
        if twin == "mujoco" else None
    scenes = Programs(cell, physics or _scenes(cell, files, simulate),
                      len(stored.last().plans) if stored is not None and physics else 0)
    classes = knowledge.class_names()
    # the whole plan and the stored run are checked before the re-planner's process starts
    given = list(read_cell_plan(plan_file, model)) if plan_file is not None else None
    saved = resumable(model, stored, given, str(plan_file)) if stored is not None else None
    planner = planner_for("enhsp", None, timeout, again=True)
    with progress_shown() as progress:
        if stored is not None and saved is not None:
            store = stored
            report = resume_run(model, knowledge, planner, scenes, store, saved, progress)
        else:
            steps = given if given is not None else load_plan(None, model, planner)
            store = Store.create(ensure_folder(out) / "world.sqlite")
            report = start_run(model, knowledge, planner, scenes, store, steps, progress)
    table = report_table(report)
    name = " ".join(str(p) for p in paths) or str(init or "cell")
    def picture(r: StepRecord) -> tuple[list[bytes], str]:
        drawn = physics_picture(r, physics, cell, report) if physics is not None else None
        return drawn if drawn is not None else _step_picture(r, knowledge, classes)

    page = report_html(report, f"kitcomp monitor: {name}", picture)
    write_texts(out, {"report.json": json.dumps(report.to_json(), indent=2) + "\n",
                      "report.txt": table, "report.html": page,
                      **plan_files(report, scenes.programs), **twin_files(physics)},
                stale=stale_plan_file(len(report.plans), physics is not None))
    if as_json:
        echo_json(report.to_json())
    elif not quiet():  # -q: the table is in report.txt
        click.echo(table, nl=False)
    say(f"kitcomp: {out / 'report.html'}: the run's report (and report.txt, report.json; the "
        "world model in world.sqlite)")
    sys.exit(MONITOR_EXIT.get(report.status, 1))


def _snapshot_files(scenes_dir: Path) -> list[Path]:
    """The snapshots (*.json) of a folder, in order; LoadError when there are none."""
    if not scenes_dir.is_dir():
        raise LoadError("not a folder of snapshots", str(scenes_dir))
    files = sorted(p for p in scenes_dir.iterdir()
                   if p.suffix == ".json" and p.name != "plan.json")
    if not files:
        raise LoadError("no snapshot (*.json) in this folder", str(scenes_dir))
    return files


def _scenes(cell: Cell, files: list[Path], simulate: bool) -> Scenes:
    """The run's scenes: the twin's (no files), or the snapshots (then the twin's, `simulate`)."""
    from kitcomp.execution.monitor import Snapshots
    from kitcomp.execution.twin import Twin
    from kitcomp.loaders.scene import read_scene

    if not files:
        return Twin(cell)
    classes, outside = cell.knowledge.class_names(), mesh_outside()
    snapshots = Snapshots(files, lambda f: read_scene(f, classes, mesh_outside=outside))
    if simulate:
        snapshots.then = Twin(cell, snapshots.first())
    return snapshots


def _step_picture(record: StepRecord, knowledge: Knowledge, classes: set[str]
                  ) -> tuple[list[bytes], str]:
    """The picture of a failed step on the scene it failed on, and what failed."""
    from kitcomp.execution.twin import TWIN_SOURCE
    from kitcomp.loaders.scene import read_scene
    from kitcomp.perception.checks import action_literals, run_checks
    from kitcomp.perception.evaluate import Evaluator
    from kitcomp.perception.plot import caption, scene_png

    phase = "pre" if record.pre is not None and record.pre.failed else "post"
    checked = record.pre if phase == "pre" else record.post
    if checked is None or checked.scene == TWIN_SOURCE or not Path(checked.scene).is_file():
        return [], f"checked on the digital twin ({phase}); no snapshot to draw"
    try:
        scene = read_scene(Path(checked.scene), classes, mesh_outside=mesh_outside())
        checks = run_checks(Evaluator(knowledge, scene),
                            action_literals(knowledge, record.step, phase), True)
        return [scene_png(scene, checks, f"step {record.number}: {record.action} ({phase})")], \
            caption(checks)
    except KitcompError as e:  # kitcomp[plot] missing, say: the page goes without the picture
        return [], e.message()


@click.command("commands")
@click.argument("plan_file", metavar="PLAN", type=click.Path(path_type=Path))
@click.option("--cell", "paths", multiple=True, type=click.Path(path_type=Path),
              help="The cell: a cell folder, or an ontology file (repeatable) with --init and "
                   "--goal, as compile takes them.")
@INIT_OPTION
@GOAL_OPTION
@SCENE_OVERRIDE
@click.option("-o", "--out", "out", type=OUTPUT,
              help="Write the CRCL program (XML) here.")
@click.option("--validate", is_flag=True,
              help="Validate the program against NIST's CRCL schema (CRCLProgramInstance.xsd, "
                   "installed with kitcomp).")
@click.option("--schema", type=click.Path(path_type=Path),
              help="Validate the program against this CRCL schema file instead.")
@cell_options
@reported
def commands_command(plan_file: Path, paths: tuple[Path, ...], init: Path | None,
                     goal: Path | None, scene: Path | None, out: Path | None, validate: bool,
                     schema: Path | None, trust: str, as_json: bool) -> None:
    """Turn a plan (plan.txt or plan.json) into robot commands: a CRCL program.

    Each action becomes the motions, grasps, tool changes, dwells and signals of its robot
    primitive (soap:hasAction_Primitive), at the poses of the cell's own geometry (--scene:
    another snapshot's).

    \b
      kitcomp commands plan.txt --cell examples/a2b2c1 -o program.xml --validate
      kitcomp commands plan.txt --cell soapInstances.owl --init init.owl --goal goal.owl
    """
    from kitcomp.execution.commands import describe, plan_commands
    from kitcomp.execution.crcl import program_xml, validate_program
    from kitcomp.fileio import write_bytes
    from kitcomp.loaders.plan import read_cell_plan

    if not paths and init is None and goal is None:
        raise KitcompError("give the cell: --cell FOLDER, or --cell ONTOLOGY... with --init "
                           "and --goal")
    if validate and schema is None:
        from kitcomp.resources import data_dir

        schema = data_dir("schemas") / "crcl" / "CRCLProgramInstance.xsd"
    refuse_overwrite([out] if out is not None else [], plan_file, paths, init, goal, scene,
                     schema)
    cell = command_cell(paths, init, goal, scene, trust)
    steps = read_cell_plan(plan_file, cell.compiled)
    commands = plan_commands(steps, cell)
    xml = program_xml(commands)
    if schema is not None:
        errors = validate_program(xml, schema)
        if errors:
            raise KitcompError(f"the CRCL program does not validate: {errors[0]}", str(schema))
    if out is not None:
        write_bytes(out, xml)
    if as_json:
        echo_json({"plan": str(plan_file), "steps": [s.to_json() for s in steps],
                   "commands": [{"number": n, "step": c.step, "kind": c.kind,
                                 "text": describe(c)} for n, c in enumerate(commands, start=1)],
                   "program": str(out) if out is not None else None,
                   "valid": True if schema is not None else None})
        return
    current = -1
    for number, command in enumerate(commands, start=1):
        if command.step != current and command.step:
            click.echo(f"{command.step} {steps[command.step - 1].text()}")
            current = command.step
        if command.kind != "Message":
            click.echo(f"    {number:>4} {describe(command)}")
    if out is not None:
        valid = ", valid against the schema" if schema is not None else ""
        done(f"{out}: CRCL program of {len(commands)} commands for {len(steps)} "
             f"plan steps{valid}")
