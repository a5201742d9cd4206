"""Predicates on scene snapshots: check-predicates and the raw relations."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from kitcomp.cli.common import (
    EXIT_FAILED_CHECK,
    JSON_OPTION,
    MESH_OPTION,
    TRUST_OPTION,
    echo_json,
    read_scene_file,
    reported,
)
from kitcomp.cli.feedback import progress_shown, say
from kitcomp.cli.outputs import OUTPUT, refuse_overwrite
from kitcomp.cli.render import check_lines, diagnosis_lines, literal_text, relation_line


@click.command("check-predicates")
@click.argument("scene", type=click.Path(path_type=Path))
@click.option("--action", "action", metavar='"NAME ARG ..."',
              help="Check this ground action's preconditions (--phase pre) or effects (post).")
@click.option("--phase", type=click.Choice(["pre", "post"]), default="pre", show_default=True,
              help="With --action: check its preconditions (pre, before the step) or its "
                   "effects (post, after it).")
@click.option("--predicate", "predicates", multiple=True, metavar='"NAME ARG ..."',
              help="Check this predicate (repeatable); prefix 'not ' to expect it false.")
@click.option("--explain", is_flag=True, help="Say which relations held or failed, with gaps.")
@JSON_OPTION
@click.option("--ontology", "ontologies", multiple=True, type=click.Path(path_type=Path),
              help="Ontology file (repeatable; default: the shipped Kitting, SOAP and FMEA).")
@click.option("--plot", "plot", type=OUTPUT,
              help="Also draw the scene to this PNG, coloured by the checks (needs the plot "
                   "extra: pip install 'kitcomp[plot]').")
@TRUST_OPTION
@MESH_OPTION
@reported
def check_predicates_command(scene: Path, action: str | None, phase: str,
                             predicates: tuple[str, ...], explain: bool, as_json: bool,
                             ontologies: tuple[Path, ...], plot: Path | None,
                             trust: str) -> None:
    """Evaluate predicates on a scene snapshot through RCC8 and intermediate relations.

    Without --action or --predicate, every spatial predicate is evaluated for every binding of
    scene objects of the right classes, and the ones that hold are listed (exit 0). With them,
    exit status is 0 when every checked predicate is as expected, 1 when one is not.

    A workstation file's location types (PoseLocationIn, PoseLocationOn, ...) declare an object
    in or on another; where the geometry disagrees, a warning says so and --trust picks which
    wins (default: the declaration).

    \b
      kitcomp check-predicates scene.json
      kitcomp check-predicates scene.json --action "put-part robot_1 part_a_1 kit_a2b2c1 \\
          work_table_1 part_a_tray" --phase pre
      kitcomp check-predicates scene.json --predicate "part-location-kit part_a_1 kit_a2b2c1" \\
          --explain --json
    """
    from kitcomp.execution.fmea import diagnose
    from kitcomp.loaders import load_knowledge
    from kitcomp.perception.evaluate import Evaluator

    refuse_overwrite([plot] if plot is not None else [], scene, ontologies)
    with progress_shown() as progress:
        progress("reading the ontologies and the scene", None, None)
        knowledge = load_knowledge(ontologies)
        snapshot = read_scene_file(scene, knowledge.class_names())
        progress(f"relations of {len(snapshot.objects)} objects", None, None)
        ev = Evaluator(knowledge, snapshot, trust)
        ev.warn_disagreements()
        checks, looked, step = _checks(ev, action, phase, predicates,
                                       explain or plot is not None, progress)
    listing = action is None and not predicates
    if plot is not None:
        from kitcomp.perception.plot import plot_scene

        label = f"{scene.name}: {action} ({phase})" if action else scene.name
        plot_scene(snapshot, checks, plot, label)
        say(f"kitcomp: {plot}: the scene drawn, coloured by the checks")
    spatial = [c for c in checks if c.holds is not None]
    all_hold = all(c.ok for c in spatial)
    diagnoses = diagnose(knowledge, step, phase, checks) if step is not None else []
    if as_json:
        doc: dict[str, Any] = {
            "scene": str(scene), "ok": all_hold, "checks": [c.to_json() for c in checks],
            "action": step.to_json() if step is not None else None,
            "phase": phase if step is not None else None,
            "failure_modes": [d.to_json() for d in diagnoses],
            "bindings": looked if listing else None,
            "plot": str(plot) if plot is not None else None,
        }
        echo_json(doc)
    elif listing:
        for c in checks:
            click.echo(literal_text(c))
        click.echo(f"{len(checks)} of {looked} spatial predicate bindings hold in {scene}")
    else:
        for line in check_lines(checks, explain):
            click.echo(line)
        for line in diagnosis_lines(diagnoses, bool(action) and not all_hold):
            click.echo(line)
    if not listing and not all_hold:
        sys.exit(EXIT_FAILED_CHECK)


def _checks(ev: Any, action: str | None, phase: str, predicates: tuple[str, ...], explain: bool,
            progress: Any) -> tuple[list[Any], int, Any]:
    """The checks asked for (or every spatial fact when none is), bindings looked at, the step."""
    from kitcomp.loaders.plan import parse_atom, parse_step
    from kitcomp.model import Literal
    from kitcomp.perception.checks import action_literals, fact_checks, run_checks, spatial_facts

    listing = action is None and not predicates
    step = parse_step(action) if action is not None else None
    literals: list[Literal] = []
    if step is not None:
        literals += action_literals(ev.knowledge, step, phase)
    for text in predicates:
        negated = text.strip().startswith("not ")
        literals.append(Literal(parse_atom(text.strip()[4:] if negated else text), not negated))
    looked = 0
    if listing:
        progress("every spatial predicate on every binding", None, None)
        facts, looked = spatial_facts(ev)
        return fact_checks(ev, facts, explain), looked, None
    progress(f"checking {len(literals)} literals", None, None)
    return run_checks(ev, literals, explain), looked, step


@click.command("relations")
@click.argument("scene", type=click.Path(path_type=Path))
@click.option("--object", "only", multiple=True, help="Only pairs with this object (repeatable).")
@JSON_OPTION
@MESH_OPTION
@reported
def relations_command(scene: Path, only: tuple[str, ...], as_json: bool) -> None:
    """The raw layer: per-axis RCC8 relations and directions for every ordered pair.

    Each line: the two objects, the RCC8 relation of their extents along x, y and z, and the
    direction of the first from the second on each axis (+, - or =).

    \b
      kitcomp relations scene.json
      kitcomp relations scene.json --object part_a_1 --object kit_a2b2c1
      kitcomp relations workstation.xml --json
    """
    from kitcomp.perception.relations import pair_rows

    rows = pair_rows(read_scene_file(scene), only)
    if as_json:
        echo_json({"scene": str(scene), "pairs": list(rows)})
        return
    for r in rows:  # printed as they are computed
        click.echo(relation_line(r))
