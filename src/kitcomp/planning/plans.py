"""Plan files as other planners write them, read with unified-planning's plan reader.

Accepted, line by line (steps keep their order):

* `(take-part robot_1 part_a_1 ...)`, in any letter case (PDDL names are case-insensitive);
* `1 (take-part ...)` and `1: (take-part ...)`, numbered as in seed Figure 3 and kitcomp's plan.txt;
* `0.000: (take-part ...) [1.000]`, a timed plan (times and durations are ignored);
* `; cost = 28 (unit cost)` and other comment lines, as IPC planners end their plans, and a
  comment after a step;
* plan.json as `kitcomp plan -o` writes it (`{"plan": [{"action": ..., "args": [...]}]}`).

Every step is checked against the domain and the objects of the cell or scene: a known action,
known objects, the right number and types of arguments. A step that fails names its line.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from kitcomp.errors import LoadError
from kitcomp.loaders.plan import plan_json_steps
from kitcomp.loaders.sniff import read_bytes
from kitcomp.model import Compiled, Domain, KittingObject, PlanStep
from kitcomp.model.classes import ClassTree
from kitcomp.model.scene import Scene

_NUMBERED = re.compile(r"^\s*\d+\s*[.:]?\s+(?=\()")
MAX_PLAN_BYTES = 64 * 1024 * 1024


def scene_objects(domain: Domain, tree: ClassTree, scene: Scene) -> list[KittingObject]:
    """The scene's objects as objects of the domain's types (nearest type above each class)."""
    types = {t.name for t in domain.types}
    found = []
    for o in scene.objects:
        typed = next((c for c in tree.ancestors(o.cls) if c in types), None)
        if typed is not None:
            found.append(KittingObject(o.name, typed, o.name))
    return sorted(found)


def read_plan(path: Path, domain: Domain, objects: Sequence[KittingObject],
              among: str = "the scene") -> tuple[PlanStep, ...]:
    """The steps of a plan file for `domain` over `objects` (those of `among`, as error messages
    say); LoadError naming the line."""
    data = read_bytes(path, limit=MAX_PLAN_BYTES)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise LoadError(f"not UTF-8 text (byte {e.start})", str(path)) from None
    if text.lstrip().startswith("{"):
        steps = plan_json_steps(text, str(path))
        lines = [(i, s.text()) for i, s in enumerate(steps, start=1)]
        where = "plan step"
    else:
        lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)]
        where = "line"
    read = _Reader(domain, objects, among)
    result = [step for n, line in lines
              if (step := read.step(line, f"{where} {n}", str(path))) is not None]
    if not result:
        raise LoadError("the plan has no steps", str(path))
    return tuple(result)


def read_cell_plan(path: Path, compiled: Compiled) -> tuple[PlanStep, ...]:
    """The steps of a plan file for a compiled cell."""
    return read_plan(path, compiled.domain, compiled.problem.objects, "the cell")


class _Reader:
    """unified-planning's plan reader, one line at a time, over a problem of the domain."""

    def __init__(self, domain: Domain, objects: Sequence[KittingObject], among: str) -> None:
        from unified_planning.io import PDDLReader

        from kitcomp.planning.unified import build_schema, environment

        self.domain, self.among = domain, among
        self.types = {o.name.lower(): o.type for o in objects}
        self.problem, self.names = build_schema(domain, objects)
        self.reader = PDDLReader(environment=environment())
        self.actions = {a.name.lower(): a for a in self.problem.actions}
        self.objects = {o.name.lower(): o for o in self.problem.all_objects}
        self.action: Any = None

    def _item(self, name: str) -> Any:
        """The action (first name on a line), then the objects, case-insensitively."""
        if self.action is None:
            self.action = self.actions.get(name.lower())
            if self.action is None:
                known = ", ".join(sorted(a.name for a in self.domain.actions))
                raise LoadError(f"no action {name!r} in the domain (it has {known})")
            return self.action
        found = self.objects.get(name.lower())
        if found is None:
            raise LoadError(f"{name} is not in {self.among}")
        return found

    def step(self, line: str, where: str, path: str) -> PlanStep | None:
        """The step on `line`, None for a blank or comment line."""
        body = line.split(";", 1)[0]
        if not body.strip():
            return None
        body = _NUMBERED.sub("", body, count=1)
        self.action = None
        try:
            plan = self.reader.parse_plan_string(self.problem, body, self._item)
        except LoadError as e:
            raise LoadError(f"{where}: {e.what}", path) from None
        except Exception as e:  # unified-planning: no step, wrong arity or argument types
            raise LoadError(f"{where}: {self._why(e, body, line)}", path) from None
        actions = getattr(plan, "actions", None)
        if actions is None:  # a timed plan: (start, action instance, duration)
            actions = [ai for _, ai, _ in plan.timed_actions]
        (instance,) = actions
        return PlanStep(self.names.actions.original(instance.action.name),
                        tuple(self.names.objects.original(p.object().name)
                              for p in instance.actual_parameters))

    def _why(self, error: Exception, body: str, line: str) -> str:
        shown = repr(line.strip()[:80])
        words = _step_words(body)
        if self.action is None or not words:
            return f"expected '(action arg ...)', got {shown}"
        action = self.domain.action(self.names.actions.original(self.action.name))
        if len(words) - 1 != len(action.parameters):
            params = " ".join(f"?{p.name}" for p in action.parameters)
            return (f"{action.name} takes {len(action.parameters)} arguments ({params}), "
                    f"not {len(words) - 1}: {shown}")
        types = {w: t for w in words[1:] if (t := self.types.get(w.lower())) is not None}
        return f"{self.domain.argument_problem(action, words[1:], types) or error}: {shown}"


def _step_words(body: str) -> list[str]:
    """The words inside a step's parentheses: `(take-part robot_1 part_a_1 ...)` (a timed
    step's `[duration]` after them left out)."""
    inside = body.split("(", 1)[-1].split(")", 1)[0] if "(" in body else ""
    return inside.split()
