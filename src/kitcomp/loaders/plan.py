"""Plans as kitcomp writes them in JSON, and atoms or ground actions as typed on the command line.

Plan text files are read by unified-planning's plan reader (`kitcomp.planning.plans`)."""

from __future__ import annotations

import json

from kitcomp.errors import LoadError, ModelError
from kitcomp.model.plan import PlanStep
from kitcomp.model.soap import Atom


def plan_json_steps(text: str, path: str) -> tuple[PlanStep, ...]:
    """The steps of plan.json text: `{"plan": [{"action": ..., "args": [...]}]}`, in order."""
    try:
        doc = json.loads(text)
        steps = tuple(PlanStep(str(s["action"]), tuple(map(str, s["args"])))
                      for s in doc["plan"])
    except json.JSONDecodeError as e:
        raise LoadError(f"line {e.lineno}: not valid JSON ({e.msg})", path) from None
    except RecursionError:
        raise LoadError("not valid JSON: nested too deeply", path) from None
    except (KeyError, TypeError, ValueError):
        raise LoadError('not a plan: expected {"plan": [{"action": ..., "args": [...]}]}',
                        path) from None
    if not steps:
        raise LoadError("the plan has no steps", path)
    return steps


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
