"""kitcomp compile: ontologies and init/goal files to PDDL."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click

from kitcomp.cli.common import (
    EXPLAIN_INIT_OPTION,
    cell_command,
    cell_options,
    echo_json,
    mesh_outside,
    origin_lines,
    read_scene_file,
    reported,
    split_paths,
)
from kitcomp.cli.feedback import done
from kitcomp.cli.outputs import OUTPUT, in_folder, refuse_overwrite
from kitcomp.errors import KitcompError, warn


@cell_command("compile")
@click.option("--init-from-scene", "scene", type=click.Path(path_type=Path),
              help="Derive the init's spatial facts from this scene snapshot.")
@click.option("--keep-unseen", is_flag=True,
              help="With --init-from-scene: keep the init file's spatial facts about objects "
                   "the snapshot does not show (default: drop them, and say which).")
@click.option("-o", "--out", "out", type=OUTPUT, required=True,
              help="Folder for domain.pddl and problem.pddl.")
@EXPLAIN_INIT_OPTION
@cell_options
@reported
def compile_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                    scene: Path | None, keep_unseen: bool, out: Path, explain_init: bool,
                    trust: str, as_json: bool) -> None:
    """Compile ontologies and init/goal files into PDDL domain and problem files.

    PATHS: a cell folder (holding init.* and goal.*) and/or ontology files; without
    ontology files the shipped Kitting, SOAP and FMEA ontologies are used. With NIST's SOAP
    files, whose init and goal hold only geometry and data, the problem is derived from them
    (--explain-init says where each fact came from; see nist.md in kitcomp's docs).

    \b
      kitcomp compile examples/a2b2c1 -o build/a2b2c1
      kitcomp compile ontologies/kitting.owl ontologies/soap.owl \\
          --init examples/a2b2c1/init.owl --goal examples/a2b2c1/goal.owl -o out/
    """
    from kitcomp.api import write_pddl
    from kitcomp.perception.cell import load_cell

    if keep_unseen and scene is None:
        raise KitcompError("--keep-unseen goes with --init-from-scene: it keeps the init file's "
                           "facts about objects the snapshot does not show")
    refuse_overwrite(in_folder(out, "domain.pddl", "problem.pddl"), paths, init, goal, scene)
    started = time.perf_counter()
    cell, ontologies = split_paths(paths)
    loaded = load_cell(cell, ontologies, init, goal, trust=trust, mesh_outside=mesh_outside())
    model, knowledge, origins = loaded.compiled, loaded.knowledge, loaded.provenance.origins
    counts: dict[str, Any] | None = None
    if scene is not None:
        from kitcomp.perception.evaluate import Evaluator
        from kitcomp.perception.observe import init_from_scene

        ev = Evaluator(knowledge, read_scene_file(scene, knowledge.class_names()))
        model, found, unseen = init_from_scene(model, ev, keep_unseen)
        if unseen:
            fate = "kept as the init file says" if keep_unseen else (
                "dropped (--keep-unseen keeps them)")
            warn(f"the snapshot does not show {len(unseen)} object(s) of the init file: "
                 f"{', '.join(unseen)}; their spatial facts are {fate}", str(scene))
        counts = {**found, "unseen": list(unseen)}
    domain_path, problem_path = write_pddl(model, out)
    d, p = model.domain, model.problem
    doc: dict[str, Any] = {
        "domain": {"file": str(domain_path), "actions": len(d.actions),
                   "predicates": len(d.predicates), "functions": len(d.functions),
                   "types": len(d.types)},
        "problem": {"file": str(problem_path), "objects": len(p.objects),
                    "facts": len(p.init), "values": len(p.values), "goal": len(p.goal)},
        "from_scene": None if counts is None else {"scene": str(scene), **counts},
        "seconds": round(time.perf_counter() - started, 6)}
    if explain_init:
        doc["derived"] = [{"item": o.item, "source": o.source} for o in origins]
    if as_json:
        echo_json(doc)
        return
    if explain_init:
        for line in origin_lines(origins):
            click.echo(line)
    if counts is not None:
        done(f"{scene}: {counts['from_scene']} spatial facts from the scene "
                   f"({counts['added']} not in the init file, {counts['dropped']} of the init "
                   f"file's no longer true); {counts['kept']} facts kept from the init file")
    done(f"{domain_path}: {len(d.actions)} actions, {len(d.predicates)} predicates, "
               f"{len(d.functions)} functions, {len(d.types)} types")
    done(f"{problem_path}: {len(p.objects)} objects, {len(p.init)} facts, "
               f"{len(p.values)} numeric values, {len(p.goal)} goal conditions "
               f"({doc['seconds']:.2f} s)")
