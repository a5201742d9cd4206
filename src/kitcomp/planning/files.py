"""PDDL files a user gives: read and checked once, before a planner sees them.

Bad PDDL is bad input: ENHSP would report it as a planner error (or crash on deep nesting), so
the files are read first, and an error names the file, the line and the column. kitcomp's own
reading (kitcomp.pddl.read) is kept for its validator and for saying why a problem has no plan
(kitcomp.planning.reasons); unified-planning gets the texts with the requirements they declare
and do not use dropped.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import KitcompError, PlanningError, warn
from kitcomp.loaders.depth import check_depth
from kitcomp.loaders.sniff import read_text
from kitcomp.model import Compiled
from kitcomp.pddl.requirements import drop_unused_requirements, unused_reason


@dataclass(frozen=True)
class PddlFiles:
    """A domain and a problem file: their paths, texts and kitcomp's reading (None when it was
    not asked for: unified-planning alone reads and validates them)."""

    domain: Path
    problem: Path
    texts: tuple[str, str]
    model: Compiled | None


def read_first(domain: Path, problem: Path, parse: bool = True) -> PddlFiles:
    """The files, depth-checked and (with `parse`) read by kitcomp's PDDL reader, which refuses
    what it cannot read (LoadError naming the file, line and column)."""
    texts = []
    for path in (domain, problem):
        if not path.is_file():
            raise PlanningError("no such PDDL file", str(path))
        data = read_text(path)
        check_depth(data, "pddl", path)
        try:
            texts.append(data.decode("utf-8"))
        except UnicodeDecodeError as e:
            raise PlanningError(f"not UTF-8 text (byte {e.start})", str(path)) from None
    files = PddlFiles(domain, problem, (texts[0], texts[1]), None)
    return PddlFiles(domain, problem, files.texts, model_of(files)) if parse else files


def texts_for_up(files: PddlFiles) -> tuple[str, str]:
    """The texts as unified-planning can read them: requirements the files declare and do not
    use are dropped, and one warning line says which."""
    kept, dropped = drop_unused_requirements(*files.texts)
    if dropped:
        warn(f"requirements {', '.join(dropped)} are declared but not used "
             f"({unused_reason(dropped)}); dropped before unified-planning reads the file",
             str(files.domain))
    return kept, files.texts[1]


def model_of(files: PddlFiles) -> Compiled:
    """kitcomp's reading of the files (read now when `read_first` was not asked to): LoadError
    naming the file, line and column when kitcomp's reader cannot read them."""
    if files.model is not None:
        return files.model
    from kitcomp.pddl.read import read_pddl

    return read_pddl(*files.texts, domain_where=str(files.domain),
                     problem_where=str(files.problem))


def readable(files: PddlFiles) -> Compiled | None:
    """kitcomp's reading of the files, or None when kitcomp's reader does not read them (and
    unified-planning alone was asked to)."""
    try:
        return model_of(files)
    except KitcompError:
        return None
