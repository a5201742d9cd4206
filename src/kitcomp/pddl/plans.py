"""Plans as PDDL planners write them: one `(action arg ...)` per line.

Read line by line, steps in their order:

* `(take-part robot_1 part_a_1 ...)`, names as written (PDDL names are case-insensitive: the
  reader of a plan file, kitcomp.loaders.plan, matches them to the domain's);
* `1 (take-part ...)`, `1: (take-part ...)` and `1. (take-part ...)`, numbered as in seed
  Figure 3 and kitcomp's plan.txt;
* `0.000: (take-part ...) [1.000]`, a timed step as temporal planners and ENHSP's console print
  it (the time and the duration are ignored);
* `; cost = 28 (unit cost)` and other comments after `;`, alone on a line or after a step.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from kitcomp.model.plan import PlanStep

_STEP = re.compile(r"\s*(?:[0-9]+(?:\.[0-9]*)?\s*[.:]?\s*)?\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)"
                   r"\s*(?:\[[0-9.]+\])?\s*")


def plan_lines(text: str) -> Iterator[tuple[int, PlanStep]]:
    """The steps of a plan text with the number of the line each is on; ValueError naming the
    first line that is neither a step, nor blank, nor a comment."""
    for number, line in enumerate(text.splitlines(), start=1):
        body = line.split(";", 1)[0]
        if not body.strip():
            continue
        found = _STEP.fullmatch(body)
        if found is None:
            raise ValueError(f"line {number}: expected '(action arg ...)', got "
                             f"{line.strip()[:80]!r}")
        yield number, PlanStep(found.group(1), tuple(found.group(2).split()))


def parse_plan_text(text: str) -> list[PlanStep]:
    """The steps of a plan text (names as written); ValueError naming a line that is no step."""
    return [step for _, step in plan_lines(text)]
