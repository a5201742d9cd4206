"""Who validates a plan before it is "solved": kitcomp's validator, unified-planning's, or both.

kitcomp's own (kitcomp.planning.validate, the default) reads back the PDDL text kitcomp writes
for a model, or reads a user's files; unified-planning's SequentialPlanValidator validates the
problem built from the model (kitcomp.planning.unified), or its reading of the files. With both,
a plan is valid only when both say so, and a disagreement is an error that quotes both.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

from kitcomp.errors import PlanningError
from kitcomp.model import Compiled, PlanStep
from kitcomp.pddl.names import Names
from kitcomp.planning import validate as own
from kitcomp.planning.files import PddlFiles, model_of

Validator = Literal["kitcomp", "unified-planning", "both"]
VALIDATORS: tuple[Validator, ...] = ("kitcomp", "unified-planning", "both")
#: The validator used when none is named.
DEFAULT_VALIDATOR: Validator = "kitcomp"


@dataclass(frozen=True)
class Checked:
    """A validation: None when the plan is valid, else why not; and the seconds it took, by
    phase ("validate"; with unified-planning also "up-build", and "up-validate" for both)."""

    why: str | None
    times: dict[str, float]


def validator_named(validator: str | None) -> Validator:
    """The validator named (the default for None); PlanningError for an unknown one."""
    chosen = DEFAULT_VALIDATOR if validator is None else validator
    for known in VALIDATORS:
        if chosen == known:
            return known
    raise PlanningError(f"unknown validator {chosen!r}: {', '.join(VALIDATORS)}")


def pddl_steps(steps: Sequence[PlanStep], names: Names) -> list[PlanStep]:
    """Steps (ontology names) under the PDDL's names."""
    return [PlanStep(names.actions.pddl(s.action), tuple(names.objects.pddl(a) for a in s.args))
            for s in steps]


def check_model(model: Compiled, steps: Sequence[PlanStep], validator: Validator,
                read: own.ReadBack | None = None, names: Names | None = None) -> Checked:
    """Validate steps (ontology names) against the model."""
    started = time.perf_counter()
    ours = theirs = None
    times: dict[str, float] = {}
    if validator in ("kitcomp", "both"):
        ours = own.validate(model, steps, read.of(model) if read else None)
        times["validate"] = time.perf_counter() - started
    if validator in ("unified-planning", "both"):
        from kitcomp.planning.unified import build_problem, validation_message

        started = time.perf_counter()
        names = names or Names(model)
        problem = build_problem(model, names)
        built = time.perf_counter()
        try:
            theirs = validation_message(problem, pddl_steps(steps, names))
        except PlanningError as e:  # a step unified-planning cannot build: invalid for both
            if validator != "both":
                raise
            theirs = e.message()
        times["up-build"] = built - started
        times["up-validate" if validator == "both" else "validate"] = time.perf_counter() - built
    return Checked(verdict(validator, ours, theirs), times)


def check_files(files: PddlFiles, up_problem: Any, steps: Sequence[PlanStep],
                validator: Validator) -> Checked:
    """Validate steps (the files' names) against kitcomp's reading of PDDL files and
    unified-planning's (`up_problem`), as `validator` says (kitcomp's reader refuses files it
    does not read, rather than let a plan pass unchecked)."""
    started = time.perf_counter()
    ours = own.check(model_of(files), steps) if validator != "unified-planning" else None
    theirs = None
    if validator != "kitcomp":
        from kitcomp.planning.unified import validation_message

        theirs = validation_message(up_problem, steps)
    return Checked(verdict(validator, ours, theirs), {"validate": time.perf_counter() - started})


def verdict(validator: Validator, ours: str | None, theirs: str | None) -> str | None:
    """The validators' joint verdict: None (valid) or why not."""
    if validator == "unified-planning":
        return theirs
    if validator == "kitcomp" or (ours is None) == (theirs is None):
        return ours
    return (f"the validators disagree: kitcomp says {ours or 'valid'}; unified-planning says "
            f"{theirs or 'valid'}")
