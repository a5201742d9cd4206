"""The planning layer: run a planner on a compiled model and return a validated plan.

    >>> from kitcomp import load
    >>> from kitcomp.planning import plan
    >>> result = plan(load("examples/a2b2c1"))
    >>> print(result.status)
    solved
    >>> print(result.text())          # 1 (attach-eff robot_1 tray_gripper tray_gripper_holder) ...

unified-planning and up-enhsp are imported only when a planner runs.
"""

from __future__ import annotations

from kitcomp.model.plan import PlanResult, PlanStep, Status
from kitcomp.planning.run import (
    ENHSP_DEFAULT,
    ENHSP_PRESETS,
    check_java,
    oneshot_planners,
    plan,
    plan_pddl,
    validate,
)

__all__ = [
    "ENHSP_DEFAULT",
    "ENHSP_PRESETS",
    "PlanResult",
    "PlanStep",
    "Status",
    "check_java",
    "oneshot_planners",
    "plan",
    "plan_pddl",
    "validate",
]
