"""The one plan reader: plan files of any planner, and steps typed on the command line.

A plan file is text (kitcomp.pddl.plans: kitcomp's numbered lines, ENHSP's output, other
planners' with `;` comments and timed steps) or plan.json as `kitcomp plan -o` writes it
(`{"plan": [{"action": ..., "args": [...]}]}`). Names are matched to the domain's and the
objects' case-insensitively, as PDDL has them, and through the PDDL-safe names kitcomp writes
(kitcomp.pddl.names). Every step is checked against the domain and the objects of the cell or
scene with the one step semantics (kitcomp.model.semantics): a known action, the right number of
arguments, known objects of the right types. A step that fails names its line (for JSON, its
place in the plan).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from pathlib import Path

from kitcomp.errors import LoadError, ModelError
from kitcomp.loaders.sniff import read_bytes
from kitcomp.model import Compiled, Domain, KittingObject
from kitcomp.model.classes import ClassTree
from kitcomp.model.plan import PlanStep
from kitcomp.model.scene import Scene
from kitcomp.model.semantics import NotAnInstance, Semantics
from kitcomp.model.soap import Atom
from kitcomp.pddl.names import Names
from kitcomp.pddl.plans import plan_lines

MAX_PLAN_BYTES = 64 * 1024 * 1024
_NOT_A_PLAN = 'not a plan: expected {"plan": [{"action": ..., "args": [...]}]}'


def plan_json_steps(text: str, path: str) -> tuple[tuple[str, PlanStep], ...]:
    """The steps of plan.json text, in order, each with where it is (`plan step 3`)."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise LoadError(f"line {e.lineno}: not valid JSON ({e.msg})", path) from None
    except RecursionError:
        raise LoadError("not valid JSON: nested too deeply", path) from None
    plan = doc.get("plan") if isinstance(doc, dict) else None
    if not isinstance(plan, list):
        raise LoadError(_NOT_A_PLAN, path)
    steps = []
    for number, item in enumerate(plan, start=1):
        try:
            steps.append((f"plan step {number}", PlanStep.from_json(item)))
        except ValueError as e:
            raise LoadError(f"plan step {number}: {e}", path) from None
    return tuple(steps)


def _text_steps(text: str, path: str) -> tuple[tuple[str, PlanStep], ...]:
    try:
        return tuple((f"line {n}", step) for n, step in plan_lines(text))
    except ValueError as e:
        raise LoadError(str(e), path) from None


def read_plan(path: Path, domain: Domain, objects: Sequence[KittingObject],
              among: str = "the scene") -> tuple[PlanStep, ...]:
    """The steps of a plan file for `domain` over `objects` (those of `among`, as error messages
    say), named as the domain and the objects are; LoadError naming the line."""
    data = read_bytes(path, limit=MAX_PLAN_BYTES)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise LoadError(f"not UTF-8 text (byte {e.start})", str(path)) from None
    source = str(path)
    found = (plan_json_steps if text.lstrip().startswith("{") else _text_steps)(text, source)
    if not found:
        raise LoadError("the plan has no steps", source)
    return checked_steps(found, domain, objects, among, source)


def checked_steps(found: Iterable[tuple[str, PlanStep]], domain: Domain,
                  objects: Sequence[KittingObject], among: str, source: str
                  ) -> tuple[PlanStep, ...]:
    """Steps (each with where it is) named as the domain and the objects are, every one an
    instance of its action over `objects`; LoadError at the first that is not."""
    names = Names(domain, objects)
    semantics = Semantics(domain, {o.name: o.type for o in objects}, among)
    named = ((where, PlanStep(names.actions.original(step.action),
                              tuple(names.objects.original(a) for a in step.args)))
             for where, step in found)
    try:
        return semantics.instances(named)
    except NotAnInstance as e:
        raise LoadError(str(e), source) from None


def read_cell_plan(path: Path, compiled: Compiled) -> tuple[PlanStep, ...]:
    """The steps of a plan file for a compiled cell."""
    return read_plan(path, compiled.domain, compiled.problem.objects, "the cell")


def scene_objects(domain: Domain, tree: ClassTree, scene: Scene) -> list[KittingObject]:
    """The scene's objects as objects of the domain's types (nearest type above each class)."""
    types = {t.name for t in domain.types}
    found = []
    for o in scene.objects:
        typed = next((c for c in tree.ancestors(o.cls) if c in types), None)
        if typed is not None:
            found.append(KittingObject(o.name, typed, o.name))
    return sorted(found)


def parse_atom(text: str) -> Atom:
    """`name arg ...` or `(name arg ...)` (a predicate or a ground action, as typed) as an atom."""
    words = text.replace("(", " ").replace(")", " ").split()
    if not words:
        raise ModelError(f"empty predicate or action: {text!r}")
    return Atom(words[0], tuple(words[1:]))


def parse_step(text: str) -> PlanStep:
    """A ground action as typed on the command line: `name arg ...` or `(name arg ...)`."""
    atom = parse_atom(text)
    return PlanStep(atom.predicate, atom.args)
