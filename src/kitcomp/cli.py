"""The kitcomp command line. The only module that prints or exits.

Exit status: 0 success; 2 bad input (one line on stderr: where, and what is wrong);
3 an internal error (a bug: please report it; KITCOMP_DEBUG=1 shows the traceback).
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, TypeVar

import click

from kitcomp.errors import KitcompError, LoadError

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
@click.option("--init", "init", type=click.Path(path_type=Path), help="Init instance file.")
@click.option("--goal", "goal", type=click.Path(path_type=Path), help="Goal instance file.")
@click.option("-o", "--out", "out", type=click.Path(path_type=Path), required=True,
              help="Folder for domain.pddl and problem.pddl.")
@_reported
def compile_command(paths: tuple[Path, ...], init: Path | None, goal: Path | None,
                    out: Path) -> None:
    """Compile ontologies and init/goal files into PDDL domain and problem files.

    PATHS: a cell folder (holding init.* and goal.*) and/or ontology files; without
    ontology files the shipped Kitting and SOAP ontologies are used.

    \b
      kitcomp compile examples/a2b2c1 -o build/a2b2c1
      kitcomp compile ontologies/kitting.owl ontologies/soap.owl \\
          --init examples/a2b2c1/init.owl --goal examples/a2b2c1/goal.owl -o out/
    """
    from kitcomp.api import load, write_pddl

    started = time.perf_counter()
    cell, ontologies = _split_paths(paths)
    model = load(cell, ontologies=ontologies, init=init, goal=goal)
    domain_path, problem_path = write_pddl(model, out)
    d, p = model.domain, model.problem
    click.echo(f"{domain_path}: {len(d.actions)} actions, {len(d.predicates)} predicates, "
               f"{len(d.functions)} functions, {len(d.types)} types")
    click.echo(f"{problem_path}: {len(p.objects)} objects, {len(p.init)} facts, "
               f"{len(p.values)} numeric values, {len(p.goal)} goal conditions "
               f"({time.perf_counter() - started:.2f} s)")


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


if __name__ == "__main__":
    main()
