"""PDDL files: a user's, read and checked once before a planner sees them; kitcomp's, written
for a planner that reads files.

Bad PDDL is bad input: ENHSP would report it as a planner error, a crash or even "unsolvable"
(a goal over a predicate nothing declares), so the files are read by kitcomp's reader
(kitcomp.pddl.read) first, and an error names the file, the line and what is wrong. Files that
are well formed but use constructs outside the subset kitcomp reads still go to the planner when
unified-planning alone validates (`read_first(..., need_model=False)`). kitcomp's reading
also says why a problem has no plan (kitcomp.planning.reasons).

Planners that read files get kitcomp's text for a model, or the user's files as they are (with
their keywords lower-cased first when they are not: `DEFINE` is PDDL, and ENHSP refuses it).
unified-planning gets the texts with the requirements they declare and do not use dropped.
"""

from __future__ import annotations

import contextlib
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from kitcomp.errors import PlanningError, warn
from kitcomp.model import Compiled
from kitcomp.pddl.requirements import drop_unused_requirements, unused_reason
from kitcomp.planning.engine import Task


@dataclass(frozen=True)
class PddlFiles:
    """A domain and a problem file: their paths, texts and kitcomp's reading (None when kitcomp's
    reader does not read a construct they use and unified-planning alone validates them)."""

    domain: Path
    problem: Path
    texts: tuple[str, str]
    model: Compiled | None

    def task(self) -> Task:
        """The files as a planner's task."""
        return Task(self.model, None, (self.domain, self.problem), self.texts)


def read_first(domain: Path, problem: Path, need_model: bool = True) -> PddlFiles:
    """The files, depth-checked and read by kitcomp's PDDL reader, which refuses what it cannot
    read and what the files use without declaring (LoadError naming the file and line). A
    construct outside kitcomp's subset is refused only with `need_model`."""
    from kitcomp.loaders.depth import check_depth
    from kitcomp.loaders.sniff import read_text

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
    from kitcomp.pddl.read import Unsupported, read_pddl

    try:
        model = read_pddl(texts[0], texts[1], domain_where=str(domain),
                          problem_where=str(problem))
    except Unsupported:
        if need_model:
            raise
        model = None
    return PddlFiles(domain, problem, (texts[0], texts[1]), model)


def model_of(files: PddlFiles) -> Compiled:
    """kitcomp's reading of the files; the reader's LoadError when it does not read them."""
    if files.model is not None:
        return files.model
    from kitcomp.pddl.read import read_pddl

    return read_pddl(*files.texts, domain_where=str(files.domain),
                     problem_where=str(files.problem))


def texts_for_up(domain: str, problem: str, where: str) -> tuple[str, str]:
    """PDDL texts as unified-planning reads them: keywords in lower case, and requirements the
    files declare and do not use dropped, with one warning line saying which."""
    from kitcomp.pddl.read import normal_case

    kept, dropped = drop_unused_requirements(normal_case(domain), normal_case(problem))
    if dropped:
        warn(f"requirements {', '.join(dropped)} are declared but not used "
             f"({unused_reason(dropped)}); dropped before unified-planning reads the file",
             where)
    return kept, normal_case(problem)


@contextlib.contextmanager
def written(task: Task) -> Iterator[tuple[Path, Path]]:
    """The task as a domain and a problem file, for a planner that reads files: a user's files
    as they are (copies with lower-case keywords where they need them), kitcomp's text for a
    model (in a folder removed afterwards)."""
    from kitcomp.pddl.read import normal_case

    if task.files is not None and task.texts is not None:
        texts = tuple(normal_case(t) for t in task.texts)
        if texts == task.texts:
            yield task.files[0].resolve(), task.files[1].resolve()
            return
    else:
        from kitcomp.pddl.emit import domain_text, problem_text

        assert task.model is not None and task.names is not None
        texts = (domain_text(task.model, task.names), problem_text(task.model, task.names))
    with tempfile.TemporaryDirectory(prefix="kitcomp-plan-") as tmp:
        domain, problem = Path(tmp, "domain.pddl"), Path(tmp, "problem.pddl")
        domain.write_text(texts[0], encoding="utf-8")
        problem.write_text(texts[1], encoding="utf-8")
        yield domain, problem
