"""The twins on the command line: the physics twin as the monitor's and simulate's cell, each
plan of a monitored run with its CRCL program, 3-D pictures of failed steps, `kitcomp render`."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from kitcomp.cli.common import (
    JSON_OPTION,
    SCENE_OVERRIDE,
    TRUST_OPTION,
    cell_command,
    command_cell,
    echo_json,
    reported,
)
from kitcomp.cli.feedback import done
from kitcomp.cli.outputs import OUTPUT, refuse_overwrite
from kitcomp.errors import KitcompError, warn

if TYPE_CHECKING:
    from kitcomp.execution.monitor import Scenes
    from kitcomp.execution.physics import Fault
    from kitcomp.execution.physics.source import CommandsFor, PhysicsScenes, Ran
    from kitcomp.execution.records import Report, StepRecord
    from kitcomp.execution.store import Store
    from kitcomp.model.cell import Cell
    from kitcomp.model.commands import Command
    from kitcomp.model.plan import PlanStep
    from kitcomp.model.scene import Scene
    from kitcomp.model.state import State

#: The twins `--twin NAME` chooses: `--twin` alone is the kinematic one.
TWINS = ("kinematic", "mujoco")
#: A monitored run's physics twin as its last step left it (OUT/twin.json): where --resume
#: rebuilds the twin from.
TWIN_FILE = "twin.json"


def parse_fail(fail: str | None, twin: str) -> dict[int, Fault | str]:
    """`--fail STEP:KIND[:ARG]` as {step: fault}: the physics twin's faults (parse_fault), the
    kinematic twin's "drop"; KitcompError naming what is wrong."""
    if fail is None:
        return {}
    number, _, kind = fail.partition(":")
    if twin != "mujoco":
        if not number.isdigit() or kind != "drop":
            raise KitcompError(f"--fail {fail!r}: expected STEP:drop, e.g. 9:drop (the physics "
                               "twin, --twin mujoco, has more faults)")
        return {int(number): kind}
    from kitcomp.execution.physics import FAULTS, parse_fault

    if not number.isdigit() or int(number) < 1:
        raise KitcompError(f"--fail {fail!r}: expected STEP:KIND with STEP a plan step (1, 2, "
                           f"...) and KIND one of {', '.join(FAULTS)}, e.g. 9:drop")
    try:
        return {int(number): parse_fault(kind)}
    except ValueError as e:
        raise KitcompError(f"--fail {fail!r}: {e}") from None


def commands_for(cell: Cell) -> CommandsFor:
    """The CRCL commands of steps, as `kitcomp commands` makes them, from a scene."""
    from kitcomp.execution.commands import plan_commands

    def make(steps: Sequence[PlanStep], scene: Scene | None, tool: str | None,
             held: str | None) -> list[Command]:
        return plan_commands(steps, cell, scene, tool=tool, held=held)

    return make


def physics_scenes(cell: Cell, faults: dict[int, Any], pose_noise: float, out: Path,
                   resumed: Store | None = None) -> PhysicsScenes:
    """The physics twin of `cell` as the monitor's scenes: from the cell's own geometry, or
    (`resumed`: the stored run) from the twin kept in OUT/twin.json (`twin_files`)."""
    from kitcomp.execution.physics import PhysicsTwin
    from kitcomp.execution.physics.engine import load_mujoco
    from kitcomp.execution.physics.source import PhysicsScenes
    from kitcomp.execution.twin import start_scene

    load_mujoco("the physics twin (--twin mujoco)")  # one line, before anything is planned
    twin = PhysicsTwin(cell.knowledge, pose_noise=pose_noise)
    if resumed is None:
        return PhysicsScenes(twin, start_scene(cell), commands_for(cell), faults)
    start, steps = _kept_twin(cell, out / TWIN_FILE, resumed)
    return PhysicsScenes(twin, start, commands_for(cell), resumed=steps)


def twin_files(source: PhysicsScenes | None) -> dict[str, str]:
    """OUT/twin.json, the physics twin's cell where the run stands and the steps carried out
    (written with the report: a run killed before it cannot be resumed on the physics twin)."""
    from kitcomp.execution.physics import scene_document

    kept = source.kept() if source is not None else None
    if kept is None:
        return {}
    doc = {"steps": kept[1], "scene": scene_document(kept[0], "the physics twin's cell")}
    return {TWIN_FILE: json.dumps(doc, indent=1) + "\n"}


def _kept_twin(cell: Cell, path: Path, store: Store) -> tuple[Scene, int]:
    """The twin's cell kept in `path` and the steps carried out before it, checked to be where
    the stored run stands (the same count of steps carried out, the next step's plan and step)."""
    from kitcomp.errors import LoadError
    from kitcomp.loaders.scene.json import scene_from_doc
    from kitcomp.loaders.sniff import read_text
    from kitcomp.model.scene import plan_id

    saved = store.last()
    if saved.scene < 0:  # the run is over: resume_run says so
        from kitcomp.execution.twin import start_scene

        return start_scene(cell), 0
    if not path.is_file():
        raise LoadError("no physics twin kept beside the stored run (the run was not on the "
                        "physics twin, or was killed before it wrote its report): --restart "
                        "starts over", str(path))
    try:
        doc = json.loads(read_text(path))
        steps, scene_doc = doc["steps"], doc["scene"]
        if not isinstance(steps, int) or isinstance(steps, bool) or steps < 0:
            raise ValueError(f"'steps' is {steps!r}, not a count of steps")
    except (ValueError, TypeError, KeyError, RecursionError) as e:
        raise LoadError(f"not a kept physics twin ({e}); --restart starts over",
                        str(path)) from None
    scene = scene_from_doc(scene_doc, str(path), path.parent, cell.knowledge.class_names())
    carried = sum(r.post is not None for r in store.records())
    at = (plan_id([s.text() for s in saved.plan]), saved.index)
    stamp = (scene.stamp.plan, scene.stamp.step) if scene.stamp is not None else None
    if steps != carried or (saved.plan and stamp != at):
        raise LoadError(f"the kept physics twin is the cell after {steps} steps "
                        f"({_stamp_text(stamp)}), the stored run stands after {carried} "
                        f"({_stamp_text(at)}): they are not one run's; --restart starts over",
                        str(path))
    return scene, steps


def _stamp_text(stamp: tuple[str, int] | None) -> str:
    return "unstamped" if stamp is None else f"step {stamp[1]} of plan {stamp[0]}"


class Programs:
    """A monitor's scenes that also keep the CRCL program of each plan the run follows, made
    as `kitcomp commands` makes it (a re-plan's from the scene it starts on, the robot
    carrying what the symbolic state says)."""

    def __init__(self, cell: Cell, inner: Scenes, kept: int = 0) -> None:
        self.cell, self.inner = cell, inner
        self.programs: dict[int, list[Command] | str] = {}
        #: Plans whose programs are on disk already (a resumed run's earlier plans).
        self.kept = kept

    def first(self, k: int = 0) -> Scene:
        return self.inner.first(k)

    def __call__(self, k: int, current: Scene, step: PlanStep, state: State) -> Scene | None:
        return self.inner(k, current, step, state)

    def follow(self, number: int, steps: Sequence[PlanStep], index: int, scene: Scene,
               state: State) -> None:
        from kitcomp.execution.monitor import Following

        if isinstance(self.inner, Following):
            self.inner.follow(number, steps, index, scene, state)
        if number not in self.programs and number > self.kept:
            self.programs[number] = self._program(number, steps[index:], scene, state)

    def _program(self, number: int, steps: Sequence[PlanStep], scene: Scene,
                 state: State) -> list[Command] | str:
        from kitcomp.execution.physics.source import PhysicsScenes
        from kitcomp.execution.twin import carried_by

        if isinstance(self.inner, PhysicsScenes):
            ran = self.inner.program_of(number)
            return list(ran.commands) if ran is not None else "the twin was given none"
        tool, held = carried_by(self.cell, state.atoms)
        try:
            return commands_for(self.cell)(steps, scene if number > 1 else None, tool, held)
        except KitcompError as e:
            return e.message()


def _is_plan_file(name: str) -> bool:
    return re.fullmatch(r"plan-\d+\.(txt|xml)", name) is not None


def plan_files(report: Report, programs: dict[int, list[Command] | str]) -> dict[str, Any]:
    """OUT/plan-N.txt for each plan of the run, and plan-N.xml, its CRCL program, where known
    (a resumed run knows the programs of the plans it made)."""
    from kitcomp.execution.crcl import program_xml
    from kitcomp.model.plan import PlanStep

    texts: dict[str, Any] = {}
    for number, plan in enumerate(report.plans, start=1):
        steps = [PlanStep.from_json(s) for s in plan]
        texts[f"plan-{number}.txt"] = "".join(f"{i} {s.text()}\n"
                                              for i, s in enumerate(steps, start=1))
        program = programs.get(number)
        if isinstance(program, list):
            texts[f"plan-{number}.xml"] = program_xml(program)
        elif program is not None:
            warn(f"no CRCL program for plan {number}: {program}", f"plan-{number}.xml")
    return texts


def stale_plan_file(plans: int, physics: bool = False) -> Any:
    """Whether a file of OUT is a plan file of an earlier, longer run (plan-N with N > plans),
    or (not `physics`) the physics twin an earlier run kept."""
    def stale(name: str) -> bool:
        if name == TWIN_FILE:
            return not physics
        return _is_plan_file(name) and int(name[5:].split(".")[0]) > plans
    return stale


def physics_picture(record: StepRecord, source: PhysicsScenes, cell: Cell,
                    report: Report) -> tuple[list[bytes], str] | None:
    """The 3-D pictures of a failed step on the physics twin: the cell before and after it,
    the objects of the failed checks highlighted and named, where they should be as ghosts.
    None when the step is not the twin's; the 2-D view (one line why) where no renderer is."""
    from kitcomp.errors import MissingExtra
    from kitcomp.execution.physics import NoRenderer, cell_png

    ran = _ran_of(record, source, report)
    if ran is None:
        return None
    phase = "pre" if record.pre is not None and record.pre.failed else "post"
    names = _failed_objects(record, ran.after if phase == "post" else ran.before)
    ghosts = _ghosts(cell, ran, record.step, names) if phase == "post" else []
    caption = _caption(record, phase)
    shots = []
    try:
        for scene, when in ((ran.before, "before"), (ran.after, "after")):
            if phase == "pre" and when == "after":
                continue
            title = f"step {record.number}: {record.action} ({when})"
            shots.append(cell_png(scene, cell.knowledge, highlight=names,
                                  ghosts=ghosts if when == "after" else (), title=title,
                                  caption=caption))
    except (NoRenderer, MissingExtra) as e:
        warn(f"{e.message()}; the report shows the 2-D views", "report.html")
        flat = _flat(record, ran.after if phase == "post" else ran.before, cell, phase)
        return flat[0], f"{flat[1]} (2-D: {e.message()})"
    return shots, caption


def _ran_of(record: StepRecord, source: PhysicsScenes, report: Report) -> Ran | None:
    """What the twin did for `record`: steps that were carried out are the twin's runs in
    order; one refused before it ran is drawn on the scene before (the last run's after)."""
    carried = [r for r in report.steps if r.post is not None]
    before = source.resumed or 0  # steps a resumed run carried out on an earlier twin
    if record.post is not None:
        i = carried.index(record) - before
        return source.ran[i] if 0 <= i < len(source.ran) else None
    earlier = len([r for r in carried if r.number < record.number]) - before
    if earlier <= 0 or earlier > len(source.ran):
        return None
    last = source.ran[earlier - 1]
    from dataclasses import replace

    return replace(last, before=last.after)


def _failed_objects(record: StepRecord, scene: Scene) -> list[str]:
    failed = [f for p in (record.pre, record.post) if p is not None for f in p.failed]
    return sorted({a for f in failed for a in f["args"] if scene.has(a)})


def _ghosts(cell: Cell, ran: Ran, step: PlanStep, names: Sequence[str]) -> list[Any]:
    """Where the kinematic model puts `names` after `step` from the scene before it."""
    from kitcomp.execution.kinematics import Kinematics

    try:
        model = Kinematics(cell, ran.before, ran.tool, ran.held)
        model.step(step)
    except KitcompError:
        return []
    return [model.scene.get(n) for n in names
            if model.scene.has(n) and model.scene.get(n).lo != ran.after.get(n).lo]


def _caption(record: StepRecord, phase: str) -> str:
    from kitcomp.cli.render import failed_literals

    checked = record.pre if phase == "pre" else record.post
    failed = "; ".join(failed_literals(checked.failed)) if checked is not None else ""
    modes = ", ".join(m["name"] for m in record.failure_modes)
    return f"{phase}: {failed}" + (f" ({modes})" if modes else "")


def _flat(record: StepRecord, scene: Scene, cell: Cell, phase: str) -> tuple[list[bytes], str]:
    from kitcomp.perception.checks import action_literals, run_checks
    from kitcomp.perception.evaluate import Evaluator
    from kitcomp.perception.plot import caption, scene_png

    try:
        checks = run_checks(Evaluator(cell.knowledge, scene),
                            action_literals(cell.knowledge, record.step, phase), True)
        title = f"step {record.number}: {record.action} ({phase})"
        return [scene_png(scene, checks, title)], caption(checks)
    except KitcompError as e:
        return [], e.message()


@cell_command("render")
@SCENE_OVERRIDE
@click.option("--highlight", multiple=True, metavar="OBJECT",
              help="Draw this object in colour and name it (repeatable).")
@click.option("--size", nargs=2, type=click.IntRange(16, 2000), default=(1200, 800),
              show_default=True, metavar="W H", help="The picture's size in pixels.")
@click.option("-o", "--out", "out", type=OUTPUT, required=True, help="The PNG file to write.")
@TRUST_OPTION
@JSON_OPTION
@reported
def render_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                   scene: Path | None, highlight: tuple[str, ...], size: tuple[int, int],
                   out: Path, trust: str, as_json: bool) -> None:
    """Draw a cell in 3-D (MuJoCo's offscreen renderer) as a PNG.

    CELL: a cell folder, or ontology files with --init and --goal, as for compile; its own
    geometry is drawn (--scene: a snapshot instead). Needs the extras sim and plot; headless,
    MUJOCO_GL=egl (the default without a display) or osmesa. Exit status 0 drawn, 2 bad input
    or no renderer (one line says why).

    \b
      kitcomp render examples/a2b2c1 -o cell.png
      kitcomp render examples/a2b2c1 --scene run/009-put-part.json --highlight part_b_1 -o s.png
    """
    from kitcomp.execution.physics import NoRenderer, cell_png
    from kitcomp.execution.twin import start_scene
    from kitcomp.fileio import write_bytes

    refuse_overwrite([out], paths, init, goal, scene)
    cell = command_cell(paths, init, goal, scene, trust)
    drawn = start_scene(cell)
    unknown = [n for n in highlight if not drawn.has(n)]
    if unknown:
        raise KitcompError(f"--highlight {unknown[0]}: no such object in the cell's geometry")
    try:
        png = cell_png(drawn, cell.knowledge, highlight=highlight, size=size,
                       title=" ".join(str(p) for p in paths) or str(init or "cell"))
    except ValueError as e:
        raise KitcompError(f"--size {size[0]} {size[1]}: {e}") from None
    except NoRenderer as e:
        raise KitcompError(f"{e.message()}; nothing drawn") from None
    write_bytes(out, png)
    if as_json:
        echo_json({"file": str(out), "width": size[0], "height": size[1],
                   "highlight": list(highlight)})
        return
    done(f"{out}: the cell in 3-D, {size[0]} x {size[1]} pixels")


def simulate_physics(cell: Cell, steps: Sequence[PlanStep], count: int,
                     faults: dict[int, Any], pose_noise: float
                     ) -> tuple[Iterator[tuple[int, PlanStep, dict[str, Any]]], dict[str, Any]]:
    """The first `count` steps of `steps` on the physics twin of `cell`: (number, step,
    scene.json) after each, lazily; and the initial scene.json. Each snapshot is stamped."""
    from kitcomp.execution.physics import PhysicsTwin, program_steps, scene_document
    from kitcomp.execution.twin import start_scene
    from kitcomp.model.scene import Stamp, plan_id

    program = program_steps(commands_for(cell)(steps, None, None, None))
    plan = plan_id([s.text() for s in steps])
    twin = PhysicsTwin(cell.knowledge, pose_noise=pose_noise)
    twin.reset(start_scene(cell))
    twin.run(program[0].commands)
    initial = scene_document(twin.snapshot(Stamp(plan, 0)), "initial")

    def runs() -> Iterator[tuple[int, PlanStep, dict[str, Any]]]:
        for step in program[1:count + 1]:
            fault = faults.get(step.number)
            log = twin.run(step.commands, fault)
            note = f"after {step.text}" + (f" (FAILED: {fault.text()})" if fault else "")
            if not log.settled:
                note += " (not at rest)"
            yield step.number, steps[step.number - 1], scene_document(
                twin.snapshot(Stamp(plan, step.number)), note)

    return runs(), initial
