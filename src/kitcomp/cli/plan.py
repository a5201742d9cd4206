"""kitcomp plan: compile, plan and validate."""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from kitcomp.cli.common import (
    EXPLAIN_INIT_OPTION,
    JSON_OPTION,
    PLAN_EXIT,
    TRUST_OPTION,
    Seconds,
    cell_command,
    echo_json,
    origin_lines,
    reported,
    split_paths,
)
from kitcomp.cli.feedback import progress_shown, say
from kitcomp.cli.outputs import OUTPUT, in_folder, refuse_overwrite
from kitcomp.cli.render import why_json, why_lines
from kitcomp.errors import KitcompError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from kitcomp.model.plan import PlanResult, PlanStep
    from kitcomp.model.problem import Compiled
    from kitcomp.pddl.names import Names
    from kitcomp.planning.justify import Link


@cell_command("plan")
@click.option("--domain", "domain_file", type=click.Path(path_type=Path),
              help="Plan this PDDL domain (with --problem) instead of ontologies.")
@click.option("--problem", "problem_file", type=click.Path(path_type=Path),
              help="PDDL problem for --domain.")
@click.option("--planner", default="enhsp", show_default=True,
              help="kitcomp's planners: enhsp (ENHSP run directly), enhsp-opt (ENHSP, optimal), "
                   "lpg (needs kitcomp[lpg]); or up:NAME, a unified-planning engine "
                   "(up:tamer, up:enhsp, ... where installed).")
@click.option("--configuration", "configuration", default=None,
              help="Planner configuration: an ENHSP preset such as sat-hmrphj or ENHSP flags "
                   "such as '-h hadd -s gbfs'; LPG flags; key=value pairs for up:NAME.")
@click.option("--formulation", type=click.Choice(["lifted", "faithful"]), default="lifted",
              show_default=True,
              help="lifted: plan with interchangeable parts counted, then bind concrete parts "
                   "and validate against the per-part problem; faithful: the per-part problem.")
@click.option("--strategy", type=click.Choice(["auto", "whole", "per-kit"]), default="auto",
              show_default=True,
              help="per-kit: plan a goal of independent kits one kit after the other, reusing "
                   "sub-plans by renaming (the whole problem if a kit fails); whole: the whole "
                   "problem at once; auto: per-kit from 3 kits on.")
@click.option("--validator", type=click.Choice(["kitcomp", "unified-planning", "both"]),
              default=None,
              help="Who validates the plan before it is printed: kitcomp's own validator (the "
                   "default; fast, names the failed step and condition), unified-planning's, or "
                   "both (they must agree).")
@click.option("--timeout", type=Seconds(), default=None,
              help="Seconds the planner may run (default: no limit).")
@click.option("-o", "--out", "out", type=OUTPUT,
              help="When solved, also write plan.txt, plan.json, domain.pddl and problem.pddl "
                   "here (and the lifted-domain.pddl and lifted-problem.pddl planned on); "
                   "otherwise an earlier plan there is left alone.")
@EXPLAIN_INIT_OPTION
@click.option("--explain-steps", is_flag=True,
              help="After the plan, say why each step is there: what it makes hold, and for "
                   "which later steps or the goal (steps that give nothing are named).")
@TRUST_OPTION
@JSON_OPTION
@reported
def plan_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                 domain_file: Path | None, problem_file: Path | None, planner: str,
                 configuration: str | None, formulation: str, strategy: str,
                 validator: str | None,
                 timeout: float | None, out: Path | None, explain_init: bool,
                 explain_steps: bool, trust: str, as_json: bool) -> None:
    """Compile and plan: print a validated plan of high-level actions (seed Figure 3).

    Exit status: 0 solved (the plan was validated), 1 proven unsolvable, 2 bad input,
    4 time-out, 5 planner error. -o OUT is written only when the plan is solved.

    \b
      kitcomp plan examples/a2b2c1
      kitcomp plan examples/a2b2c1 -o build/a2b2c1 --json
      kitcomp plan --domain d.pddl --problem p.pddl
    """
    from kitcomp import planning
    from kitcomp.planning.checking import pddl_steps

    if (domain_file is None) != (problem_file is None):
        raise KitcompError("--domain and --problem go together")
    names = PLAN_FILES if domain_file is None else PLAN_FILES[:2]
    refuse_overwrite(in_folder(out, *names), paths, init, goal, domain_file, problem_file)
    if domain_file is not None and problem_file is not None:
        if paths or init or goal:
            raise KitcompError("give either ontology files / a cell, or --domain and --problem")
        _refuse_cell_options(click.get_current_context())
        read = _pddl_model(domain_file, problem_file) if explain_steps else None
        with progress_shown() as progress:
            progress("planning", None, None)
            result = planning.plan_pddl(domain_file, problem_file, planner, configuration,
                                        timeout, validator=validator)  # type: ignore[arg-type]
        model = None
    else:
        started = time.perf_counter()
        # the planner's JVM starts while the cell's modules are imported and its files read
        early = planning.starting(planner, configuration, formulation)  # type: ignore[arg-type]
        with early, progress_shown() as progress:
            from kitcomp.perception.cell import load_cell

            cell, ontologies = split_paths(paths)
            progress("compiling", None, None)
            loaded = load_cell(cell, ontologies, init, goal, trust=trust)
            model, origins = loaded.compiled, loaded.provenance.origins
            compile_seconds = time.perf_counter() - started
            if explain_init and not as_json:
                for line in origin_lines(origins):
                    click.echo(line)
            result = planning.plan(model, planner, configuration, timeout,
                                   formulation=formulation,  # type: ignore[arg-type]
                                   validator=validator,  # type: ignore[arg-type]
                                   strategy=strategy,  # type: ignore[arg-type]
                                   progress=progress)
        times = dict(result.times)
        times["compile"] = times.get("compile", 0.0) + compile_seconds
        result = replace(result, times=times)
    if domain_file is None:
        read = model
    why = _why(read, result) if explain_steps and read is not None else None
    doc = result.to_json() | ({"why": why_json(*why)} if why else {})
    pddl_names = _names(model)
    pddl_plan = tuple(pddl_steps(result.steps, pddl_names)) if pddl_names else result.steps
    if pddl_names is not None:
        doc["pddl_plan"] = [s.to_json() for s in pddl_plan]
    written = _write_plan(out, replace(result, steps=pddl_plan), doc, model, formulation) \
        if out and result.solved else []
    if as_json:
        echo_json(doc)
    else:
        for line in _renamed(result.steps, pddl_names):
            click.echo(line)
        click.echo(result.text(), nl=False)
        for line in why_lines(*why) if why else ():
            click.echo(line)
    say(_plan_summary(result))
    if written:
        say(f"kitcomp: {out}: {', '.join(p.name for p in written)} written")
    sys.exit(PLAN_EXIT[result.status])


#: What -o OUT may hold: the plan, then (for a cell) its PDDL and the lifted PDDL planned on.
PLAN_FILES = ("plan.txt", "plan.json", "domain.pddl", "problem.pddl", "lifted-domain.pddl",
              "lifted-problem.pddl")


def _names(model: Compiled | None) -> Names | None:
    from kitcomp.pddl.names import Names

    return Names(model) if model is not None else None


def _renamed(steps: Sequence[PlanStep], names: Names | None) -> list[str]:
    """A comment line before a printed plan whose names differ from the PDDL's: which names it
    uses, and the PDDL's for those."""
    if names is None:
        return []
    used = {a for s in steps for a in s.args}
    renamed = [(o, p) for o, p in names.objects.renamed() if o in used]
    renamed += [(o, p) for o, p in names.actions.renamed() if o in {s.action for s in steps}]
    if not renamed:
        return []
    said = ", ".join(f"{o} is {p}" for o, p in renamed)
    return [f"; the ontology's names; in the PDDL files (and -o OUT/plan.txt) {said}"]


#: Options that shape compiling or planning a cell: --domain and --problem have no use for them.
CELL_ONLY = ("formulation", "strategy", "explain_init", "trust")


def _pddl_model(domain: Path, problem: Path) -> Compiled:
    """kitcomp's reading of PDDL files, for --explain-steps (read before planning: files it
    cannot read are refused before the planner runs)."""
    from kitcomp.planning.files import model_of, read_first

    return model_of(read_first(domain, problem))


def _why(model: Compiled, result: PlanResult) -> tuple[Sequence[PlanStep], Sequence[Link]]:
    """The solved plan's steps and their causal links (kitcomp.planning.justify)."""
    from kitcomp.planning.justify import links

    return result.steps, links(model, result.steps) if result.solved else ()


def _refuse_cell_options(ctx: click.Context) -> None:
    """KitcompError when an option only a cell uses was given with --domain and --problem."""
    from click.core import ParameterSource

    given = [p.opts[0] for p in ctx.command.params if p.name in CELL_ONLY
             and ctx.get_parameter_source(p.name) is ParameterSource.COMMANDLINE]
    if given:
        raise KitcompError(f"{', '.join(given)}: for a cell's ontology files, not for "
                           "--domain and --problem")


def _plan_summary(result: PlanResult) -> str:
    t = result.times
    timing = ", ".join(f"{k} {t[k]:.2f} s" for k in ("compile", "explain", "plan", "validate")
                       if t.get(k))
    config = f" {result.configuration}" if result.configuration else ""
    if result.reason is not None and not t.get("plan"):
        return f"kitcomp: {result.status}: {result.message} (proven before planning; {timing})"
    if result.status == "solved":
        way = ", planned per kit" if result.strategy == "per-kit" else ""
        head = f"solved: {len(result.steps)} steps{way}, validated by {result.validator}"
    else:
        head = result.status + (f": {result.message}" if result.message else "")
    if result.status == "solved" and result.message.startswith("per-kit: "):
        head += f"; {result.message}"  # per-kit failed; the whole problem was planned
    return f"kitcomp: {head} ({result.planner}{config}; {timing})"


def _write_plan(out: Path, pddl_plan: PlanResult, doc: dict[str, Any], model: Compiled | None,
                formulation: str) -> list[Path]:
    """plan.txt (`pddl_plan`: the plan under the PDDL's names, as the PDDL files beside it),
    plan.json (`doc`: the ontology's names and the PDDL's, and `why` with --explain-steps) and
    the PDDL, each streamed to its file as it is made; the files are swapped in as one set."""
    import contextlib
    import json
    from typing import TextIO

    from kitcomp.errors import PlanningError
    from kitcomp.fileio import Content, write_texts
    from kitcomp.pddl.emit import write_domain, write_problem
    from kitcomp.pddl.names import Names
    from kitcomp.planning import registry
    from kitcomp.planning.formulations import counted_for

    def plan_json(f: TextIO) -> None:
        json.dump(doc, f, indent=2)
        f.write("\n")

    def pddl(compiled: Compiled, prefix: str) -> dict[str, Content]:
        names = Names(compiled)
        return {f"{prefix}domain.pddl": lambda f: write_domain(compiled.domain, f, names),
                f"{prefix}problem.pddl": lambda f: write_problem(compiled.problem, f, names)}

    files: dict[str, Content] = {"plan.txt": pddl_plan.write_text, "plan.json": plan_json}
    if model is not None:
        files.update(pddl(model, ""))
        # no lifted files when counting does not apply: the faithful problem was planned
        with contextlib.suppress(PlanningError):
            if formulation == "lifted":  # as the planner was given it
                counted = counted_for(model, registry.engine(pddl_plan.planner))
                files.update(pddl(counted.lifted, "lifted-"))
    return write_texts(out, files)
