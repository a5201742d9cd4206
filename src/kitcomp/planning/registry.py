"""The planners kitcomp runs, by name.

kitcomp's own engines run a planner directly on the PDDL text kitcomp writes: `enhsp` (ENHSP,
configurable; `enhsp-any` is the same engine under the name kitcomp has always accepted),
`enhsp-opt` (ENHSP with a fixed optimal configuration) and `lpg` (LPG-td, from the optional
up-lpg package). Any oneshot engine of unified-planning is `up:NAME` (`up:tamer`, `up:enhsp`):
unified-planning's own engines keep their names behind the prefix, so none is shadowed by
kitcomp's.

A new planner is one module with a class that follows kitcomp.planning.engine.Engine, and one
line in ENGINES.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext

from kitcomp.errors import KitcompError, PlanningError
from kitcomp.planning import enhsp, lpg
from kitcomp.planning.engine import Engine, Formulation

#: Prefix of unified-planning's engines: `up:tamer`.
UP = "up:"

ENGINES: dict[str, Callable[[], Engine]] = {
    "enhsp": lambda: enhsp.Enhsp("enhsp"),
    "enhsp-any": lambda: enhsp.Enhsp("enhsp-any"),
    "enhsp-opt": lambda: enhsp.Enhsp("enhsp-opt", fixed=enhsp.OPTIMAL),
    "lpg": lambda: lpg.Lpg(),
}


def engine(name: str) -> Engine:
    """The engine called `name`; PlanningError (one line, with the names known) when there is
    none."""
    made = ENGINES.get(name)
    if made is not None:
        return made()
    if name.startswith(UP) and len(name) > len(UP):
        from kitcomp.planning.unified import UnifiedEngine

        return UnifiedEngine(name[len(UP):])
    from kitcomp.planning.unified import oneshot_planners

    hint = f" (unified-planning's {name} is {UP}{name})" if name in oneshot_planners() else ""
    raise PlanningError(f"unknown planner {name!r}{hint}: kitcomp runs {', '.join(ENGINES)}, "
                        f"or {UP}NAME for an installed unified-planning engine")


def planners() -> list[str]:
    """The planner names: kitcomp's own, and unified-planning's installed oneshot engines as
    up:NAME."""
    from kitcomp.planning.unified import oneshot_planners

    return [*ENGINES, *(f"{UP}{n}" for n in oneshot_planners())]


def starting(planner: str = "enhsp", configuration: str | None = None,
             formulation: Formulation = "lifted") -> AbstractContextManager[None]:
    """A block in which the planner's process is already starting (ENHSP's JVM, for a small
    problem), for the first `plan()` inside it: the start-up overlaps the caller's work, such
    as reading the ontologies. Nothing is started for a request that cannot be made."""
    try:
        found = engine(planner)
        return found.starting(found.configure(configuration, formulation))
    except KitcompError:
        return nullcontext()
