"""What a planner or a validator cannot do with a problem, said plainly.

- unified-planning's validator refuses a problem whose initial state leaves a numeric value
  undefined (NIST's problem files do, for functions they never use): then the plan is kept and
  validated by kitcomp's own validator, and one warning line names the value.

Why a problem has no plan is said by kitcomp.planning.reasons.
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

from kitcomp.errors import warn
from kitcomp.model import Compiled
from kitcomp.planning.engine import undefined_values

#: How many undefined values a warning names before it says how many more there are.
SHOWN = 3
#: A validator's name ("kitcomp", "unified-planning", "both").
V = TypeVar("V", bound=str)


def validator_for_model(model: Compiled, validator: V) -> V:
    """`validator`, or "kitcomp" (with a warning) when unified-planning's would refuse."""
    if validator == "kitcomp":
        return validator
    return _instead(undefined_values(model), validator)


def validator_for_problem(problem: Any, validator: V) -> V:
    """As `validator_for_model`, for a problem unified-planning has read."""
    if validator == "kitcomp" or problem is None:
        return validator
    from kitcomp.planning.unified import undefined_numeric

    return _instead(undefined_numeric(problem), validator)


def _instead(undefined: list[str], validator: V) -> V:
    if not undefined:
        return validator
    more = f" and {len(undefined) - SHOWN} more" if len(undefined) > SHOWN else ""
    warn(f"unified-planning cannot validate a problem whose initial state leaves a numeric "
         f"value undefined ({', '.join(undefined[:SHOWN])}{more} has none); the plan is "
         "validated by kitcomp's own validator instead")
    return cast(V, "kitcomp")


