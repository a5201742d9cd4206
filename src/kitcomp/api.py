"""The small public API: load a cell, emit PDDL text, write PDDL files."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from kitcomp.model import Compiled
from kitcomp.perception.cell import load_cell

__all__ = ["emit_domain", "emit_problem", "load", "load_cell", "write_pddl"]


def load(
    cell: str | Path | None = None,
    *,
    ontologies: Sequence[str | Path] = (),
    init: str | Path | None = None,
    goal: str | Path | None = None,
    trust: str = "declared",
) -> Compiled:
    """Load ontologies and init/goal files into the typed model (the domain and problem of
    `load_cell`, which says more).

    `cell` is a folder holding `init.*` and `goal.*` (e.g. examples/a2b2c1); `init` and `goal`
    name the files directly. With no `ontologies`, the shipped Kitting, SOAP and FMEA ontologies
    are used. The problem's facts are what the files state and what their geometry implies; with
    NIST's SOAP ontology, whose init and goal files hold only geometry and data, it is derived
    from them (`trust`: where what a file declares and its geometry disagree, which wins:
    "declared" or "geometry"; see docs/ontology.md and docs/nist.md).
    """
    return load_cell(cell, ontologies=ontologies, init=init, goal=goal, trust=trust).compiled


def emit_domain(model: Compiled) -> str:
    """The PDDL domain text of a loaded model."""
    from kitcomp.pddl.emit import domain_text

    return domain_text(model)


def emit_problem(model: Compiled) -> str:
    """The PDDL problem text of a loaded model."""
    from kitcomp.pddl.emit import problem_text

    return problem_text(model)


def write_pddl(compiled: Compiled, out_dir: str | Path) -> tuple[Path, Path]:
    """Write domain.pddl and problem.pddl into `out_dir` atomically; return their paths."""
    from kitcomp.pddl.emit import write_files

    return write_files(compiled, Path(out_dir))
