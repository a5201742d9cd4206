"""The kitcomp command line. The only module that prints or exits.

Exit status: 0 success; 1 a checked predicate does not hold (check-predicates) or the goal is
proven unsolvable (plan); 2 bad input (one line on stderr: where, and what is wrong); 3 an
internal error (a bug: please report it; KITCOMP_DEBUG=1 shows the traceback); 4 the planner timed
out; 5 the planner failed.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from functools import wraps
from pathlib import Path
from typing import Any, TypeVar

import click

from kitcomp.errors import KitcompError, LoadError

EXIT_FAILED_CHECK = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3

F = TypeVar("F", bound=Callable[..., Any])


def _reported(func: F) -> F:
    """Run a command; turn kitcomp errors into one line and exit status 2."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except KitcompError as e:
            click.echo(f"kitcomp: {e.message()}", err=True)
            sys.exit(EXIT_BAD_INPUT)
        except click.exceptions.Exit:
            raise
        except Exception as e:  # a bug, not bad input: one line unless debugging
            if os.environ.get("KITCOMP_DEBUG"):
                raise
            click.echo(f"kitcomp: internal error ({type(e).__name__}: {e}); "
                       "run with KITCOMP_DEBUG=1 for details", err=True)
            sys.exit(EXIT_INTERNAL)

    return wrapper  # type: ignore[return-value]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="kitcomp")
def main() -> None:
    """Knowledge-driven robot kitting: ontologies → PDDL → plan → robot commands."""


_INIT_OPTION = click.option("--init", "init", type=click.Path(path_type=Path),
                            help="Init instance file.")
_GOAL_OPTION = click.option("--goal", "goal", type=click.Path(path_type=Path),
                            help="Goal instance file.")


def _split_paths(paths: tuple[Path, ...]) -> tuple[Path | None, list[Path]]:
    for p in paths:
        if not p.exists():
            raise LoadError("no such file or folder", str(p))
    folders = [p for p in paths if p.is_dir()]
    if len(folders) > 1:
        raise KitcompError(f"give one cell folder, not {len(folders)}")
    return (folders[0] if folders else None), [p for p in paths if not p.is_dir()]


@main.command("compile")
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@_INIT_OPTION
@_GOAL_OPTION
@click.option("--init-from-scene", "scene", type=click.Path(path_type=Path),
              help="Derive the init's spatial facts from this scene snapshot.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="Folder for domain.pddl and problem.pddl.")
@_reported
def compile_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                    scene: Path | None, out: Path) -> None:
    """Compile ontologies and init/goal files into PDDL domain and problem files.

    PATHS: a cell folder (holding init.* and goal.*) and/or ontology files; without
    ontology files the shipped Kitting, SOAP and FMEA ontologies are used.

    \b
      kitcomp compile examples/a2b2c1 -o build/a2b2c1
      kitcomp compile ontologies/kitting.owl ontologies/soap.owl \\
          --init examples/a2b2c1/init.owl --goal examples/a2b2c1/goal.owl -o out/
    """
    from kitcomp.api import write_pddl
    from kitcomp.loaders import load_cell_and_knowledge

    started = time.perf_counter()
    cell, ontologies = _split_paths(paths)
    model, knowledge = load_cell_and_knowledge(cell, ontologies, init, goal)
    if scene is not None:
        from kitcomp.check import Evaluator, init_from_scene

        ev = Evaluator(knowledge, _read_scene(scene, knowledge.class_names()))
        model, counts = init_from_scene(model, ev)
        click.echo(f"{scene}: {counts['from_scene']} spatial facts from the scene "
                   f"({counts['added']} not in the init file, {counts['dropped']} of the init "
                   f"file's no longer true); {counts['kept']} facts kept from the init file")
    domain_path, problem_path = write_pddl(model, out)
    d, p = model.domain, model.problem
    click.echo(f"{domain_path}: {len(d.actions)} actions, {len(d.predicates)} predicates, "
               f"{len(d.functions)} functions, {len(d.types)} types")
    click.echo(f"{problem_path}: {len(p.objects)} objects, {len(p.init)} facts, "
               f"{len(p.values)} numeric values, {len(p.goal)} goal conditions "
               f"({time.perf_counter() - started:.2f} s)")


PLAN_EXIT = {"solved": 0, "unsolvable": 1, "timeout": 4, "error": 5}


@main.command("plan")
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@_INIT_OPTION
@_GOAL_OPTION
@click.option("--domain", "domain_file", type=click.Path(path_type=Path),
              help="Plan this PDDL domain (with --problem) instead of ontologies.")
@click.option("--problem", "problem_file", type=click.Path(path_type=Path),
              help="PDDL problem for --domain.")
@click.option("--planner", default="enhsp", show_default=True,
              help="A unified-planning oneshot engine (enhsp, enhsp-opt, ... if installed).")
@click.option("--configuration", "configuration", default=None,
              help="Planner configuration: an ENHSP preset such as sat-hmrphj, or flags.")
@click.option("--formulation", type=click.Choice(["lifted", "faithful"]), default="lifted",
              show_default=True,
              help="lifted: plan with interchangeable parts counted, then bind concrete parts "
                   "and validate against the per-part problem; faithful: the per-part problem.")
@click.option("--timeout", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Seconds the planner may run.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path),
              help="Also write plan.txt, plan.json, domain.pddl and problem.pddl here.")
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
@_reported
def plan_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                 domain_file: Path | None, problem_file: Path | None, planner: str,
                 configuration: str | None, formulation: str, timeout: float | None,
                 out: Path | None, as_json: bool) -> None:
    """Compile and plan: print a validated plan of high-level actions (seed Figure 3).

    Exit status: 0 solved (the plan was validated), 1 proven unsolvable, 2 bad input,
    4 time-out, 5 planner error.

    \b
      kitcomp plan examples/a2b2c1
      kitcomp plan examples/a2b2c1 -o build/a2b2c1 --json
      kitcomp plan --domain d.pddl --problem p.pddl
    """
    import json

    from kitcomp import planning

    if (domain_file is None) != (problem_file is None):
        raise KitcompError("--domain and --problem go together")
    if domain_file is not None and problem_file is not None:
        if paths or init or goal:
            raise KitcompError("give either ontology files / a cell, or --domain and --problem")
        result = planning.plan_pddl(domain_file, problem_file, planner, configuration, timeout)
        model = None
    else:
        from kitcomp.api import load

        started = time.perf_counter()
        cell, ontologies = _split_paths(paths)
        model = load(cell, ontologies=ontologies, init=init, goal=goal)
        compile_seconds = time.perf_counter() - started
        result = planning.plan(model, planner, configuration, timeout,
                               formulation=formulation)  # type: ignore[arg-type]
        times = dict(result.times)
        times["compile"] = times.get("compile", 0.0) + compile_seconds
        result = replace(result, times=times)
    if out is not None:
        _write_plan(out, result, model)
    if as_json:
        doc = result.to_json()
        times = dict(doc["times"])  # type: ignore[call-overload]
        times["total"] = round(sum(times.values()), 6)
        doc["times"] = times
        click.echo(json.dumps(doc, indent=2))
    else:
        click.echo(result.text(), nl=False)
    click.echo(_plan_summary(result), err=True)
    sys.exit(PLAN_EXIT[result.status])


def _plan_summary(result: Any) -> str:
    t = result.times
    timing = ", ".join(f"{k} {t[k]:.2f} s" for k in ("compile", "plan", "validate") if k in t)
    config = f" {result.configuration}" if result.configuration else ""
    if result.status == "solved":
        head = f"solved: {len(result.steps)} steps, validated"
    else:
        head = result.status + (f": {result.message}" if result.message else "")
    return f"kitcomp: {head} ({result.planner}{config}; {timing})"


def _write_plan(out: Path, result: Any, model: Any) -> None:
    import json

    from kitcomp.fileio import write_texts

    texts = {"plan.txt": result.text(), "plan.json": json.dumps(result.to_json(), indent=2) + "\n"}
    if model is not None:
        from kitcomp.pddl.emit import domain_text, problem_text
        from kitcomp.pddl.names import Names

        names = Names(model)
        texts["domain.pddl"] = domain_text(model, names)
        texts["problem.pddl"] = problem_text(model, names)
    write_texts(out, texts)


def _planner(planner: str, configuration: str | None, timeout: float | None) -> Any:
    from kitcomp import planning

    def run(model: Any) -> Any:
        return planning.plan(model, planner, configuration, timeout, formulation="lifted")

    return run


def _load_plan(plan_file: Path | None, model: Any, planner: Any) -> list[Any]:
    if plan_file is not None:
        from kitcomp.loaders.plan import read_plan

        return list(read_plan(plan_file))
    result = planner(model)
    if not result.solved:
        raise KitcompError(f"no plan to run: the planner says {result.status} {result.message}")
    return list(result.steps)


def _twin_for(scene: Any, knowledge: Any, state: Any) -> Any:
    from kitcomp.simulate import Twin

    held = [a.args[1] for a in state.atoms
            if a.predicate in ("robot-holds-part", "robot-holds-kittray", "robot-holds-kit")]
    tools = [a.args[1] for a in state.atoms if a.predicate == "robot-with-endeffector"]
    return Twin(scene, knowledge, tool=tools[0] if tools else None,
                held=held[0] if held else None)


@main.command("simulate")
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--scene", type=click.Path(path_type=Path), required=True,
              help="The initial snapshot of the cell.")
@click.option("--plan", "plan_file", type=click.Path(path_type=Path),
              help="Run this plan (plan.txt or plan.json) instead of planning.")
@click.option("--fail", "fail", metavar="STEP:drop",
              help="At this step, drop the held object beside its destination.")
@click.option("--steps", "limit", type=click.IntRange(0), help="Stop after this many steps.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="Folder for the snapshots (and plan.txt).")
@_reported
def simulate_command(paths: tuple[Path, ...], scene: Path, plan_file: Path | None,
                     fail: str | None, limit: int | None, out: Path) -> None:
    """Dry-run a plan on a digital twin and write the snapshot after each step."""
    import json

    from kitcomp.fileio import write_texts
    from kitcomp.loaders import load_cell_and_knowledge
    from kitcomp.loaders.scene import read_scene
    from kitcomp.monitor import initial_state
    from kitcomp.simulate import scene_json

    cell, ontologies = _split_paths(paths)
    model, knowledge = load_cell_and_knowledge(cell, ontologies, None, None)
    steps = _load_plan(plan_file, model, _planner("enhsp", None, None))
    fail_step, failure = _parse_fail(fail)
    twin = _twin_for(read_scene(scene, knowledge.class_names()), knowledge, initial_state(model))
    texts = {"000-initial.json": json.dumps(scene_json(twin.scene, "initial"), indent=1)}
    for number, step in enumerate(steps[:limit] if limit is not None else steps, start=1):
        twin.step(step, failure if number == fail_step else "")
        note = f"after {step.text()}" + (" (FAILED: dropped)" if number == fail_step else "")
        texts[f"{number:03d}-{step.action}.json"] = json.dumps(scene_json(twin.scene, note),
                                                             indent=1)
    texts["plan.txt"] = "".join(f"{i} {s.text()}\n" for i, s in enumerate(steps, start=1))
    write_texts(out, texts)
    click.echo(f"{out}: {len(texts) - 1} snapshots for {len(steps)} plan steps")


def _parse_fail(fail: str | None) -> tuple[int, str]:
    if fail is None:
        return 0, ""
    number, _, kind = fail.partition(":")
    if not number.isdigit() or kind != "drop":
        raise KitcompError(f"--fail {fail!r}: expected STEP:drop, e.g. 9:drop")
    return int(number), kind


@main.command("monitor")
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--scenes", "scenes_dir", type=click.Path(path_type=Path), required=True,
              help="Folder of snapshots in order: the initial one, then one after each step.")
@click.option("--plan", "plan_file", type=click.Path(path_type=Path),
              help="Run this plan instead of planning first.")
@click.option("--simulate", is_flag=True,
              help="When the snapshots run out, go on with the digital twin's predictions.")
@click.option("--resume", is_flag=True, help="Go on from the run kept in OUT/world.sqlite.")
@click.option("--timeout", type=click.FloatRange(min=0, min_open=True), default=60.0,
              show_default=True, help="Seconds each (re-)planning may take.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="Folder for report.json, report.txt and the world model world.sqlite.")
@click.option("--json", "as_json", is_flag=True, help="Print the report as JSON.")
@_reported
def monitor_command(paths: tuple[Path, ...], scenes_dir: Path, plan_file: Path | None,
                    simulate: bool, resume: bool, timeout: float, out: Path,
                    as_json: bool) -> None:
    """Run a plan against snapshots: check before and after each step, name failures, recover.

    A failure mode's canned remedy is carried out next; where none exists the monitor re-plans
    from the snapshot. Exit status 0 when the goal is reached, 1 when the run stopped short.
    """
    import json

    from kitcomp.fileio import write_texts
    from kitcomp.loaders import load_cell_and_knowledge
    from kitcomp.loaders.scene import read_scene
    from kitcomp.model.plan import PlanStep
    from kitcomp.model.state import State
    from kitcomp.monitor import Monitor, StepRecord, Store, initial_state

    cell, ontologies = _split_paths(paths)
    model, knowledge = load_cell_and_knowledge(cell, ontologies, None, None)
    if not scenes_dir.is_dir():
        raise LoadError("not a folder of snapshots", str(scenes_dir))
    files = sorted(p for p in scenes_dir.iterdir()
                   if p.suffix == ".json" and p.name != "plan.json")
    if not files:
        raise LoadError("no snapshot (*.json) in this folder", str(scenes_dir))
    classes = knowledge.class_names()

    def snapshot(k: int, current: Any, step: Any, state: Any) -> Any:
        if k < len(files):
            return read_scene(files[k], classes)
        if not simulate:
            return None
        twin = _twin_for(current, knowledge, state)
        twin.step(step)
        return twin.scene

    out.mkdir(parents=True, exist_ok=True)
    store = Store(out / "world.sqlite")
    planner = _planner("enhsp", None, timeout)
    monitor = Monitor(model, knowledge, planner, snapshot, store)
    saved = store.last() if resume else None
    if saved is not None and saved["scene"] >= 0:
        steps = [PlanStep(s[0], tuple(s[1:])) for s in saved["plan"]]
        state = State.from_json(saved["state"])
        monitor.report.plans = saved["plans"]
        monitor.report.steps = [StepRecord.from_json(r) for r in store.records()]
        k = saved["scene"]
        scene = read_scene(files[min(k, len(files) - 1)], classes)
        report = monitor.run(steps, scene, state, saved["index"], k)
    else:
        steps = _load_plan(plan_file, model, planner)
        report = monitor.run(steps, read_scene(files[0], classes), initial_state(model))
    table = _report_table(report)
    write_texts(out, {"report.json": json.dumps(report.to_json(), indent=2) + "\n",
                      "report.txt": table})
    click.echo(json.dumps(report.to_json(), indent=2) if as_json else table, nl=not as_json)
    sys.exit(0 if report.status == "goal reached" else 1)


def _report_table(report: Any) -> str:
    lines = [f"{'step':>4}  {'action':<72} result"]
    for r in report.steps:
        if r.pre_failed:
            result = "PRE FAILED: " + ", ".join(r.pre_failed)
        elif r.post_failed:
            result = "FAILED: " + ", ".join(r.post_failed)
        else:
            result = "ok"
        lines.append(f"{r.number:>4}  {r.action:<72} {result}")
        for m in r.failure_modes:
            lines.append(f"{'':>6}failure mode {m['name']}: {m['description']} "
                         f"(S {m['severity']}, O {m['occurrence']}, D {m['detection']}, "
                         f"RPN {m['rpn']})")
        if r.decision != "done":
            lines.append(f"{'':>6}decision: {r.decision}")
    lines.append(f"status: {report.status}")
    for g in report.goal:
        lines.append(f"  {'ok ' if g['holds'] else 'NO '} {g['condition']}")
    return "\n".join(lines) + "\n"


@main.command("generate")
@click.option("--parts-types", "part_types", type=click.IntRange(1, 702), required=True,
              help="Number of part types (one parts tray each).")
@click.option("--parts-per-kit", "parts_per_kit", type=click.IntRange(1), required=True,
              help="Parts in one kit, spread evenly over the part types.")
@click.option("--kits", type=click.IntRange(1), default=1, show_default=True,
              help="Number of kits to build.")
@click.option("--stock", type=click.IntRange(0), default=0, show_default=True,
              help="Minimum parts per parts tray (default: exactly what the kits need).")
@click.option("--name", default="", help="Cell name (default: from the kit design).")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="Folder for init.owl and goal.owl.")
@_reported
def generate_command(part_types: int, parts_per_kit: int, kits: int, stock: int, name: str,
                     out: Path) -> None:
    """Write init and goal files for a generated kitting workcell of any size."""
    from dataclasses import replace

    from kitcomp.generate import spec_for, write_cell

    spec = replace(spec_for(part_types, parts_per_kit, kits, name), stock=stock)
    written = write_cell(spec, out)
    parts = sum(spec.tray_stock(n) for _, n in spec.per_kit)
    click.echo(f"{', '.join(map(str, written))}: {parts} parts, {kits} kit(s) of design "
               f"{spec.design}")


def _literal_text(check: Any) -> str:
    atom = f"({' '.join((check.predicate, *check.args))})"
    return atom if check.expected else f"(not {atom})"


def _print_checks(checks: list[Any], explain: bool) -> None:
    from kitcomp.check import explanation_text

    for c in checks:
        status = "  -  " if c.holds is None else " ok  " if c.ok else "FAIL "
        note = c.explanation.split(":")[0] if c.holds is None else ("" if c.ok else
               f"expected {'true' if c.expected else 'false'}, is {str(c.holds).lower()}")
        click.echo(f"{status}{_literal_text(c):<60} {note}".rstrip())
        if explain and c.detail:
            text = explanation_text(c.detail, limit=99 if not c.ok else 1)
            for line in text.splitlines():
                click.echo(f"        {line}")
    spatial = [c for c in checks if c.holds is not None]
    failed = [c for c in spatial if not c.ok]
    click.echo(f"{len(spatial) - len(failed)} of {len(spatial)} spatial checks as expected"
               + (f"; {len(failed)} fail" if failed else ""))


def _print_diagnoses(diagnoses: list[Any], failed: bool) -> None:
    if failed and not diagnoses:
        click.echo("no known failure mode matches; re-plan from the scene")
    for d in diagnoses:
        m = d.mode
        click.echo(f"failure mode {m.name} of {m.action}: {m.description}")
        click.echo(f"    severity {m.severity}, occurrence {m.occurrence}, detection "
                   f"{m.detection}, RPN {m.rpn}")
        if m.causes:
            click.echo(f"    causes: {'; '.join(m.causes)}")
        if m.effects:
            click.echo(f"    effects: {'; '.join(m.effects)}")
        steps = "; ".join(f"({' '.join((s.predicate, *s.args))})" for s in d.remedy)
        click.echo(f"    remedy: {steps}" if steps else "    remedy: none known; re-plan")


@main.command("check-predicates")
@click.argument("scene", type=click.Path(path_type=Path))
@click.option("--action", "action", metavar='"NAME ARG ..."',
              help="Check this ground action's preconditions (--phase pre) or effects (post).")
@click.option("--phase", type=click.Choice(["pre", "post"]), default="pre", show_default=True)
@click.option("--predicate", "predicates", multiple=True, metavar='"NAME ARG ..."',
              help="Check this predicate (repeatable); prefix 'not ' to expect it false.")
@click.option("--explain", is_flag=True, help="Say which relations held or failed, with gaps.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--ontology", "ontologies", multiple=True, type=click.Path(path_type=Path),
              help="Ontology file (repeatable; default: the shipped Kitting, SOAP and FMEA).")
@click.option("--plot", "plot", type=click.Path(path_type=Path),
              help="Also draw the scene to this PNG, coloured by the checks.")
@_reported
def check_predicates_command(scene: Path, action: str | None, phase: str,
                             predicates: tuple[str, ...], explain: bool, as_json: bool,
                             ontologies: tuple[Path, ...], plot: Path | None) -> None:
    """Evaluate predicates on a scene snapshot through RCC8 and intermediate relations.

    Without --action or --predicate, every spatial predicate is evaluated for every binding of
    scene objects of the right classes, and the ones that hold are listed (exit 0). With them,
    exit status is 0 when every checked predicate is as expected, 1 when one is not.

    \b
      kitcomp check-predicates scene.json
      kitcomp check-predicates scene.json --action "put-part robot_1 part_a_1 kit_a2b2c1 \\
          work_table_1 part_a_tray" --phase pre
      kitcomp check-predicates scene.json --predicate "part-location-kit part_a_1 kit_a2b2c1" \\
          --explain --json
    """
    import json

    from kitcomp import check
    from kitcomp.loaders import load_knowledge
    from kitcomp.model import Literal

    knowledge = load_knowledge(ontologies)
    snapshot = _read_scene(scene, knowledge.class_names())
    ev = check.Evaluator(knowledge, snapshot)
    listing = action is None and not predicates
    literals: list[Literal] = []
    if action is not None:
        literals += check.action_literals(knowledge, action, phase)
    for text in predicates:
        negated = text.strip().startswith("not ")
        atom = check.parse_atom(text.strip()[4:] if negated else text)
        literals.append(Literal(atom, not negated))
    if listing:
        literals = check.all_bindings(ev)
    checks = check.run_checks(ev, literals, explain)
    if plot is not None:
        from kitcomp.plot import plot_scene

        shown = [c for c in checks if c.holds] if listing else checks
        label = f"{scene.name}: {action} ({phase})" if action else scene.name
        plot_scene(snapshot, shown, plot, label)
    spatial = [c for c in checks if c.holds is not None]
    all_hold = all(c.ok for c in spatial)
    diagnoses = check.diagnose(knowledge, action, phase, checks) if action else []
    if as_json:
        doc: dict[str, Any] = {"scene": str(scene), "checks": [c.to_json() for c in checks],
                               "all_hold": all_hold}
        if action is not None:
            doc.update(action=action, phase=phase,
                       failure_modes=[d.to_json() for d in diagnoses])
        click.echo(json.dumps(doc, indent=2))
    elif listing:
        held = [c for c in checks if c.holds]
        for c in held:
            click.echo(_literal_text(c))
        click.echo(f"{len(held)} of {len(checks)} spatial predicate bindings hold in {scene}")
    else:
        _print_checks(checks, explain)
        _print_diagnoses(diagnoses, bool(action) and not all_hold)
    if not listing and not all_hold:
        sys.exit(EXIT_FAILED_CHECK)


@main.command("relations")
@click.argument("scene", type=click.Path(path_type=Path))
@click.option("--object", "only", multiple=True, help="Only pairs with this object (repeatable).")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON list.")
@_reported
def relations_command(scene: Path, only: tuple[str, ...], as_json: bool) -> None:
    """The raw layer: per-axis RCC8 relations and directions for every ordered pair."""
    import json

    from kitcomp.geometry import RCC8, Direction, bounds_arrays, directions, relations

    snapshot = _read_scene(scene)
    for name in only:
        if name not in snapshot.names:
            raise LoadError(f"no object {name!r} in the scene", str(scene))
    lo, hi = bounds_arrays(snapshot)
    codes = relations(lo, hi, snapshot.tolerance)
    dirs = directions(lo, hi, snapshot.tolerance)
    rows: list[dict[str, Any]] = []
    for i, a in enumerate(snapshot.names):
        for j, b in enumerate(snapshot.names):
            if i == j or (only and a not in only and b not in only):
                continue
            rel = {axis: RCC8(int(codes[i, j, k])).name for k, axis in enumerate("xyz")}
            way = {axis: Direction(int(dirs[i, j, k])).name.title() for k, axis in enumerate("xyz")}
            rows.append({"a": a, "b": b, **rel, "directions": way})
    if as_json:
        click.echo(json.dumps(rows, indent=2))
        return
    for r in rows:
        signs = "".join({"Plus": "+", "Minus": "-", "Same": "="}[r["directions"][ax]]
                        for ax in "xyz")
        click.echo(f"{r['a']:<24} {r['b']:<24} x={r['x']:<5} y={r['y']:<5} z={r['z']:<5} "
                   f"{signs}")


@main.command("commands")
@click.argument("plan_file", metavar="PLAN", type=click.Path(path_type=Path))
@click.option("--scene", type=click.Path(path_type=Path), required=True,
              help="Scene snapshot with the poses of the cell's objects.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path),
              help="Write the CRCL program (XML) here.")
@click.option("--schema", type=click.Path(path_type=Path),
              help="Validate the program against this CRCL schema (CRCLProgramInstance.xsd).")
@click.option("--ontology", "ontologies", multiple=True, type=click.Path(path_type=Path),
              help="Ontology file (repeatable; default: the shipped ones).")
@_reported
def commands_command(plan_file: Path, scene: Path, out: Path | None, schema: Path | None,
                     ontologies: tuple[Path, ...]) -> None:
    """Turn a plan (plan.txt or plan.json) into robot commands: a CRCL program.

    Each action becomes the motions and gripper or tool-changer commands of its robot primitive
    (soap:hasAction_Primitive), at the poses of the scene.
    """
    from kitcomp.commands import describe, plan_commands
    from kitcomp.crcl import program_xml, validate_program
    from kitcomp.fileio import write_bytes
    from kitcomp.loaders import load_knowledge
    from kitcomp.loaders.plan import read_plan

    knowledge = load_knowledge(ontologies)
    steps = read_plan(plan_file)
    commands = plan_commands(steps, _read_scene(scene, knowledge.class_names()), knowledge)
    xml = program_xml(commands)
    if schema is not None:
        errors = validate_program(xml, schema)
        if errors:
            raise KitcompError(f"the CRCL program does not validate: {errors[0]}", str(schema))
    current = -1
    for number, command in enumerate(commands, start=1):
        if command.step != current and command.step:
            click.echo(f"{command.step} {steps[command.step - 1].text()}")
            current = command.step
        if command.kind != "Message":
            click.echo(f"    {number:>4} {describe(command)}")
    if out is not None:
        write_bytes(out, xml)
        valid = ", valid against the schema" if schema is not None else ""
        click.echo(f"{out}: CRCL program of {len(commands)} commands for {len(steps)} "
                   f"plan steps{valid}")


def _read_scene(path: Path, known_classes: set[str] | None = None) -> Any:
    """A scene.json or workstation XML file as a Scene; its warnings go to stderr."""
    from kitcomp.loaders.scene import read_any_scene

    snapshot, warnings = read_any_scene(path, known_classes)
    for warning in warnings:
        click.echo(f"kitcomp: warning: {warning}", err=True)
    return snapshot


@main.command("check-models")
@click.option("--owl", "owl", type=click.Path(path_type=Path),
              help="Kitting ontology (default: the shipped ontologies/kitting.owl).")
@click.option("--xsd", "xsd", type=click.Path(path_type=Path),
              help="Kitting XML Schema (default: the shipped schemas/kitting.xsd).")
@_reported
def check_models_command(owl: Path | None, xsd: Path | None) -> None:
    """Compare the Kitting ontology (OWL) with its XML Schema twin.

    Classes map to complexTypes named <Class>Type, OWL properties has<Class>_<Attribute> to
    elements <Attribute> (or <Attribute>Name, a reference by Name) of that type; functional
    properties to maxOccurs 1, cardinality restrictions to minOccurs. Lists every class or
    attribute in one model and not the other, or with another parent, type or cardinality.
    Exit status 0 when the two agree, 1 when a difference is listed.
    """
    from kitcomp.models_check import compare_models

    report = compare_models(owl, xsd)
    for difference in report.differences:
        click.echo(difference)
    click.echo(report.summary())
    if report.differences:
        sys.exit(EXIT_FAILED_CHECK)


@main.command("convert")
@click.argument("source", type=click.Path(path_type=Path))
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="File to write (or a folder: the source's name with the new suffix).")
@click.option("--to", "to", type=click.Choice(["xml", "owl", "scene"]),
              help="Format to write (default: from the output's suffix, else the other one of "
                   "OWL and XML).")
@click.option("--ontology", "ontologies", multiple=True, type=click.Path(path_type=Path),
              help="Ontology file (repeatable; default: the shipped Kitting, SOAP and FMEA).")
@_reported
def convert_command(source: Path, out: Path, to: str | None,
                    ontologies: tuple[Path, ...]) -> None:
    """Write an instance file in the other format: OWL <-> XML, or XML -> scene.json.

    \b
      kitcomp convert examples/a2b2c1/init.owl -o init.xml
      kitcomp convert examples/a2b2c1/xml/goal.xml -o goal.owl
      kitcomp convert examples/a2b2c1/workstation.xml -o scene.json
    """
    from kitcomp.convert import convert, target_format
    from kitcomp.fileio import write_texts

    if not source.exists():
        raise LoadError("no such file", str(source))
    fmt = target_format(source, out, to)
    if out.is_dir():
        out = out / (source.stem + {"xml": ".xml", "owl": ".owl", "scene": ".json"}[fmt])
    text, warnings = convert(source, fmt, ontologies)
    for warning in warnings:
        click.echo(f"kitcomp: warning: {warning}", err=True)
    written = write_texts(out.parent, {out.name: text})[0]
    label = {"xml": "kitcomp XML", "owl": "OWL/XML", "scene": "scene snapshot (JSON)"}[fmt]
    click.echo(f"{written}: {label}, from {source}")


if __name__ == "__main__":
    main()
