"""kitcomp's own plan validator: a grounded simulator over PDDL text.

It reads the PDDL (kitcomp.pddl.read, the `pddl` package's parser), grounds each step's action
with the step's objects, checks the step's precondition in the state the plan has reached, applies
the effects, and checks the goal after the last step.

It is a second implementation of the step semantics on purpose. Everything else (the monitor, the
lifted binder, the per-kit planning, the explanations, the cell model) decides whether a step
applies through the one semantics, kitcomp.model.semantics; this validator shares none of that
code (only the model's values, and their text for messages), works on the PDDL text as a planner
reads it (lower-case names, its own tuples of strings for facts), so that a plan they agree on is
checked by something else. tests/test_semantics.py runs both on every example cell, on random
plans and on those plans broken at random, and sees them agree on the verdict, the failing step
and the reason; tests/test_validate.py shows this validator agreeing with unified-planning's
SequentialPlanValidator.

Semantics, as PDDL 2.1 and unified-planning have them:

* a step is checked against its action's parameter types (subtypes allowed) before anything else;
* all of a precondition is evaluated in the state before the step; a step reports every condition
  that fails;
* effects: deletions, then additions (an atom both deleted and added stays true); numeric updates
  are computed from the values before the step, several increases of one term add up, and an
  assign together with another update of the same term is a conflict;
* a numeric value the init does not define is undefined: a comparison on it is false (PDDL's
  rule), and increasing or decreasing it is an error. unified-planning refuses such problems
  outright; this validator checks them.

Numbers are exact rationals (kitcomp.model.numbers), as PDDL means them: 0.1 + 0.1 + 0.1 is 0.3.

Names are compared case-insensitively, as PDDL has them; messages use the plan's and the domain's
spelling: `step 12 (take-part robot_1 part_a_1 ...): precondition (found-part part_a_1
part_a_tray) is false`.
"""

from __future__ import annotations

import operator
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from kitcomp.model import (
    Action,
    Atom,
    Comparison,
    Compiled,
    FunctionTerm,
    Literal,
    Numeric,
    NumericEffect,
    PlanStep,
)
from kitcomp.model.numbers import Number
from kitcomp.pddl.names import Names

OBJECT = "object"

_Key = tuple[str, ...]                      # (predicate or function, object, ...), lower case
_Spec = tuple[str, tuple[int, ...]]         # name, and the parameter each argument takes
_Side = Number | _Spec
_COMPARE: dict[str, Callable[[Number, Number], bool]] = {
    "<": operator.lt, "<=": operator.le, "=": operator.eq, ">=": operator.ge, ">": operator.gt}


@dataclass(frozen=True)
class _Condition:
    """A precondition item with its arguments as parameter positions, and its PDDL text."""

    comparator: str                 # "" for a literal
    literal: _Spec | None
    positive: bool
    left: _Side
    right: _Side


@dataclass(frozen=True)
class _Schema:
    """An action, compiled: parameter types, precondition, effects as parameter positions."""

    name: str
    params: tuple[tuple[str, str], ...]     # (variable, type lower case)
    pre: tuple[_Condition, ...]
    delete: tuple[_Spec, ...]
    add: tuple[_Spec, ...]
    updates: tuple[tuple[str, _Spec, Number], ...]


def _spec(name: str, args: Sequence[str], positions: dict[str, int]) -> _Spec:
    return name.lower(), tuple(positions[a] for a in args)


def _side(side: Numeric, positions: dict[str, int]) -> _Side:
    if isinstance(side, FunctionTerm):
        return _spec(side.function, side.args, positions)
    return side


def _compile(action: Action) -> _Schema:
    positions = {p.name: i for i, p in enumerate(action.parameters)}
    pre = []
    for c in action.precondition:
        if isinstance(c, Literal):
            pre.append(_Condition("", _spec(c.atom.predicate, c.atom.args, positions),
                                  c.positive, 0, 0))
        else:
            pre.append(_Condition(c.comparator, None, True, _side(c.left, positions),
                                  _side(c.right, positions)))
    literals = [e for e in action.effect if isinstance(e, Literal)]
    updates = [e for e in action.effect if isinstance(e, NumericEffect)]
    return _Schema(
        action.name,
        tuple((p.name, p.type.lower()) for p in action.parameters),
        tuple(pre),
        tuple(_spec(e.atom.predicate, e.atom.args, positions) for e in literals
              if not e.positive),
        tuple(_spec(e.atom.predicate, e.atom.args, positions) for e in literals if e.positive),
        tuple((u.update, _spec(u.term.function, u.term.args, positions), u.value)
              for u in updates))


def _ground(spec: _Spec, args: tuple[str, ...]) -> _Key:
    return (spec[0], *(args[i] for i in spec[1]))


class _Simulator:
    """The state of one PDDL problem as a plan is followed."""

    def __init__(self, model: Compiled) -> None:
        domain, problem = model.domain, model.problem
        self.parents = {t.name.lower(): (t.parent or OBJECT).lower() for t in domain.types}
        self.objects = {o.name.lower(): o.type.lower() for o in problem.objects}
        self.spelling = {o.name.lower(): o.name for o in problem.objects}
        self.type_spelling = {t.name.lower(): t.name for t in domain.types}
        self.schemas = {a.name.lower(): _compile(a) for a in domain.actions}
        self.atoms: set[_Key] = {(a.predicate.lower(), *(x.lower() for x in a.args))
                                 for a in problem.init}
        self.values: dict[_Key, Number] = {
            (t.function.lower(), *(x.lower() for x in t.args)): v for t, v in problem.values}
        self._subtype: dict[tuple[str, str], bool] = {}

    # -- types

    def is_a(self, type_name: str, of: str) -> bool:
        key = (type_name, of)
        if key not in self._subtype:
            seen, current = set(), type_name
            while current not in seen and current != of and current != OBJECT:
                seen.add(current)
                current = self.parents.get(current, OBJECT)
            self._subtype[key] = current == of
        return self._subtype[key]

    # -- conditions

    def value(self, side: _Side, args: tuple[str, ...]) -> Number | None:
        if not isinstance(side, tuple):
            return side
        return self.values.get(_ground(side, args))

    def holds(self, c: _Condition, args: tuple[str, ...]) -> bool:
        if c.literal is not None:
            return (_ground(c.literal, args) in self.atoms) == c.positive
        left, right = self.value(c.left, args), self.value(c.right, args)
        return left is not None and right is not None and _COMPARE[c.comparator](left, right)

    def text(self, c: _Condition, args: tuple[str, ...]) -> str:
        """The ground condition as PDDL, with the values a comparison saw."""
        if c.literal is not None:
            key = _ground(c.literal, args)
            return Literal(Atom(key[0], self._names(key)), c.positive).text()
        seen: dict[FunctionTerm, Number | None] = {}
        sides: list[Numeric] = []
        for side in (c.left, c.right):
            if not isinstance(side, tuple):
                sides.append(side)
                continue
            term = self._term(side, args)
            seen[term] = self.value(side, args)
            sides.append(term)
        return Comparison(c.comparator, sides[0], sides[1]).seen_text(seen.__getitem__)

    def _names(self, key: _Key) -> tuple[str, ...]:
        return tuple(self.spelling.get(x, x) for x in key[1:])

    def _term(self, spec: _Spec, args: tuple[str, ...]) -> FunctionTerm:
        key = _ground(spec, args)
        return FunctionTerm(key[0], self._names(key))

    # -- steps

    def refuse(self, name: str, args: tuple[str, ...]) -> str | None:
        """Why a step cannot be an instance of its action, or None."""
        schema = self.schemas.get(name)
        if schema is None:
            return f"the domain has no action {name}"
        if len(args) != len(schema.params):
            return f"{schema.name} takes {len(schema.params)} arguments, not {len(args)}"
        for i, (arg, (variable, wanted)) in enumerate(zip(args, schema.params, strict=True),
                                                      start=1):
            have = self.objects.get(arg)
            if have is None:
                return f"argument {i} (?{variable}): the problem has no object {arg}"
            if not self.is_a(have, wanted):
                spell = self.type_spelling.get
                return (f"argument {i} (?{variable} - {spell(wanted, wanted)}) is "
                        f"{self.spelling[arg]}, of type {spell(have, have)}")
        return None

    def apply(self, schema: _Schema, args: tuple[str, ...]) -> str | None:
        """Apply the effects (precondition already checked); why not, or None."""
        new: dict[_Key, Number] = {}
        assigned: set[_Key] = set()
        for update, spec, amount in schema.updates:
            key = _ground(spec, args)
            if update == "assign":
                if key in new and (key not in assigned or new[key] != amount):
                    return f"conflicting effects on {self._term(spec, args).text()}"
                assigned.add(key)
                new[key] = amount
                continue
            if key in assigned:
                return f"conflicting effects on {self._term(spec, args).text()}"
            old = new.get(key, self.values.get(key))
            if old is None:
                effect = NumericEffect(update, self._term(spec, args), amount)
                return f"{effect.text()} changes an undefined value"
            new[key] = old + amount if update == "increase" else old - amount
        self.atoms.difference_update(_ground(s, args) for s in schema.delete)
        self.atoms.update(_ground(s, args) for s in schema.add)
        self.values.update(new)
        return None

    def step(self, name: str, args: tuple[str, ...]) -> str | None:
        """Follow one step; None, or what is wrong with it."""
        refused = self.refuse(name, args)
        if refused is not None:
            return refused
        schema = self.schemas[name]
        failed = [self.text(c, args) for c in schema.pre if not self.holds(c, args)]
        if failed:
            return "; ".join(f"precondition {text} is false" for text in failed)
        return self.apply(schema, args)


def _goal(sim: _Simulator, goal: Sequence[Literal | Comparison]) -> list[str]:
    """The goal conditions that do not hold, as text."""
    failed = []
    for g in goal:
        if isinstance(g, Literal):
            args = tuple(a.lower() for a in g.atom.args)
            c = _Condition("", (g.atom.predicate.lower(), tuple(range(len(args)))), g.positive,
                           0, 0)
        else:
            args, sides = _goal_sides(g)
            c = _Condition(g.comparator, None, True, sides[0], sides[1])
        if not sim.holds(c, args):
            failed.append(sim.text(c, args))
    return failed


def _goal_sides(g: Comparison) -> tuple[tuple[str, ...], tuple[_Side, _Side]]:
    """A ground comparison as one over positions into a tuple of its objects."""
    args: list[str] = []
    sides: list[_Side] = []
    for side in (g.left, g.right):
        if isinstance(side, FunctionTerm):
            start = len(args)
            args.extend(a.lower() for a in side.args)
            sides.append((side.function.lower(), tuple(range(start, len(args)))))
        else:
            sides.append(side)
    return tuple(args), (sides[0], sides[1])


def check(model: Compiled, steps: Sequence[PlanStep]) -> str | None:
    """Validate steps (PDDL names) against a model read from PDDL (kitcomp.pddl.read): None when
    the plan is valid, else the first failing step and its failed conditions, or the goal
    conditions that do not hold after the last step."""
    sim = _Simulator(model)
    for i, step in enumerate(steps, start=1):
        why = sim.step(step.action.lower(), tuple(a.lower() for a in step.args))
        if why is not None:
            return f"step {i} {step.text()}: {why}"
    failed = _goal(sim, model.problem.goal)
    if failed:
        after = f"after step {len(steps)}" if steps else "in the initial state"
        return f"goal not reached {after}: " + "; ".join(f"{t} is false" for t in failed)
    return None


def check_pddl(domain_text: str, problem_text: str, steps: Sequence[PlanStep], *,
               domain_where: str = "domain.pddl", problem_where: str = "problem.pddl"
               ) -> str | None:
    """Validate steps (PDDL names) against PDDL text: None when valid, else why not.

    LoadError when the text cannot be read (kitcomp.pddl.read).
    """
    from kitcomp.pddl.read import read_pddl

    return check(read_pddl(domain_text, problem_text, domain_where=domain_where,
                           problem_where=problem_where), steps)


def read_back(model: Compiled) -> tuple[Names, Compiled]:
    """The PDDL that kitcomp writes for `model` (kitcomp.pddl.emit), read back
    (kitcomp.pddl.read), with the names that map the model's names to the text's."""
    from kitcomp.pddl.emit import domain_text, problem_text
    from kitcomp.pddl.read import read_pddl

    names = Names(model)
    return names, read_pddl(domain_text(model, names), problem_text(model, names),
                            domain_where="domain.pddl", problem_where="problem.pddl")


class ReadBack:
    """`read_back(model)`, begun in a thread as a planning request starts: the caller then only
    waits for the planner (another process), so the reading overlaps the search instead of
    following it. The thread is a daemon: a request that ends without validating (a time-out,
    a planner error) does not wait for it."""

    def __init__(self, model: Compiled) -> None:
        self.model = model
        self._done: list[tuple[Names, Compiled]] = []
        self._failed: list[BaseException] = []
        self._thread = threading.Thread(target=self._read, name="kitcomp-read-back", daemon=True)
        self._thread.start()

    def _read(self) -> None:
        try:
            self._done.append(read_back(self.model))
        except BaseException as e:  # handed to the caller, raised where it waits
            self._failed.append(e)

    def of(self, model: Compiled) -> tuple[Names, Compiled] | None:
        """The reading, when it is of `model` (its error raised here)."""
        if model is not self.model:
            return None
        self._thread.join()
        if self._failed:
            raise self._failed[0]
        return self._done[0]


def validate(model: Compiled, steps: Sequence[PlanStep],
             read: tuple[Names, Compiled] | None = None) -> str | None:
    """Validate steps (ontology names) against the PDDL that kitcomp writes for `model`: the text
    is emitted and read back (or `read`, what `read_back(model)` gave), and the steps are renamed
    as the text names them. None when valid, else why not."""
    names, parsed = read if read is not None else read_back(model)
    return check(parsed, [PlanStep(names.actions.pddl(s.action),
                                   tuple(names.objects.pddl(a) for a in s.args))
                          for s in steps])


__all__ = ["ReadBack", "check", "check_pddl", "read_back", "validate"]
