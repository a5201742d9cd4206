"""The lifted (counted) formulation: plan with interchangeable parts counted, then bind them back.

Parts (objects of kit:Part or a subclass) that have the same class and the same initial facts up
to their own name, and that the goal does not name, are interchangeable: part_a_1 ... part_a_50
of part_a_tray, say. The lifted problem keeps one token object per group of interchangeable parts
and turns every predicate over a part that an action changes into a count (how many parts of the
group it holds for): `(part-location-partstray ?part ?partstray)` becomes
`(>= (count-part-location-partstray ?part ?partstray) 1)` in a precondition and an
increase/decrease by 1 in an effect. Predicates over parts that no action changes
(`origin-part`, `endeffector-type-part`) stay as they are, over the tokens.

The planner's lifted plan is then bound to concrete parts by simulating the faithful problem:
each step that names a token takes the first part of that group for which the concrete action is
applicable. The bound plan is validated by unified-planning against the faithful (per-part)
problem; only a valid plan is "solved". Counting is an abstraction, not an equivalence, so a
lifted "unsolvable" or a plan that cannot be bound proves nothing: then the faithful problem is
planned with the time that is left.
"""

from __future__ import annotations

import io
import itertools
import re
import time
from collections import defaultdict
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from kitcomp.errors import PlanningError
from kitcomp.model import (
    Atom,
    Comparison,
    Compiled,
    Condition,
    EffectItem,
    FunctionTerm,
    Literal,
    NumericEffect,
    PlanResult,
    PlanStep,
)
from kitcomp.model.state import State, applicable, apply
from kitcomp.pddl.names import Names

if TYPE_CHECKING:
    from kitcomp.planning.run import _Config

PART_TYPE = "Part"


def _natural(name: str) -> tuple[object, ...]:
    """Sort key that puts part_a_2 before part_a_10."""
    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name))


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


# ---------------------------------------------------------------------------------------------
# the abstraction


@dataclass
class Abstraction:
    """The groups of interchangeable parts and the predicates that become counts."""

    model: Compiled
    names: Names
    part_types: frozenset[str]
    groups: dict[str, tuple[str, ...]]          # token (ontology name of first member) -> members
    token_of: dict[str, str]                    # part -> its token
    counted: dict[str, str]                     # predicate -> its count function's PDDL name
    part_param: dict[str, int]                  # action -> index of its part parameter
    size_function: str = "group-size"
    needs_size: bool = False
    action_extra_pre: dict[str, list[Atom]] = field(default_factory=dict)


def _part_positions(params: Sequence[str], part_types: frozenset[str]) -> list[int]:
    return [i for i, t in enumerate(params) if t in part_types]


def abstraction(model: Compiled) -> Abstraction:
    """Group the parts of `model`; PlanningError when the lifted formulation does not apply."""
    domain, problem = model.domain, model.problem
    part_types = frozenset(t.name for t in domain.types if domain.is_subtype(t.name, PART_TYPE))
    if not part_types:
        raise PlanningError("the lifted formulation needs a Part class; the domain has none")
    why = "the lifted formulation does not apply"
    for p in domain.predicates:
        if len(_part_positions(p.params, part_types)) > 1:
            raise PlanningError(f"{why}: predicate {p.name} relates two parts")
    for f in domain.functions:
        if _part_positions(f.params, part_types):
            raise PlanningError(f"{why}: function {f.name} is over parts")
    part_param: dict[str, int] = {}
    for a in domain.actions:
        positions = _part_positions([p.type for p in a.parameters], part_types)
        if len(positions) > 1:
            raise PlanningError(f"{why}: action {a.name} takes two parts")
        if positions:
            part_param[a.name] = positions[0]
    changed = {e.atom.predicate for a in domain.actions for e in a.effect
               if isinstance(e, Literal)}
    counted_preds = [p for p in domain.predicates
                     if p.name in changed and _part_positions(p.params, part_types)]

    parts = [o.name for o in problem.objects if o.type in part_types]
    part_set = set(parts)
    facts: dict[str, list[tuple[str, tuple[str, ...]]]] = defaultdict(list)
    for atom in problem.init:
        for arg in atom.args:
            if arg in part_set:
                facts[arg].append((atom.predicate,
                                   tuple("?" if a == arg else a for a in atom.args)))
    named_in_goal = {a for g in problem.goal if isinstance(g, Literal) for a in g.atom.args}
    by_signature: dict[tuple[object, ...], list[str]] = defaultdict(list)
    for part in parts:
        signature: tuple[object, ...] = (problem.object_type(part), tuple(sorted(facts[part])))
        if part in named_in_goal:
            signature = (*signature, part)
        by_signature[signature].append(part)
    groups: dict[str, tuple[str, ...]] = {}
    token_of: dict[str, str] = {}
    for members in by_signature.values():
        ordered = tuple(sorted(members, key=_natural))
        groups[ordered[0]] = ordered
        for m in ordered:
            token_of[m] = ordered[0]

    names = Names(model)
    taken = {names.functions.pddl(f.name).lower() for f in domain.functions}
    counted: dict[str, str] = {}
    for p in counted_preds:
        candidate, n = f"count-{names.predicates.pddl(p.name)}", 1
        while candidate.lower() in taken:
            n += 1
            candidate = f"count-{names.predicates.pddl(p.name)}-{n}"
        taken.add(candidate.lower())
        counted[p.name] = candidate
    size, n = "group-size", 1
    while size in taken:
        n += 1
        size = f"group-size-{n}"
    result = Abstraction(model, names, part_types, groups, token_of, counted, part_param, size)
    for a in domain.actions:
        pre = {c.atom for c in a.precondition if isinstance(c, Literal) and c.positive}
        result.action_extra_pre[a.name] = [
            e.atom for e in a.effect
            if isinstance(e, Literal) and not e.positive and e.atom.predicate in counted
            and e.atom not in pre]
        if any(isinstance(c, Literal) and not c.positive and c.atom.predicate in counted
               for c in a.precondition):
            result.needs_size = True
    return result


# ---------------------------------------------------------------------------------------------
# lifted PDDL text


class _Text:
    def __init__(self, ab: Abstraction, variables: bool) -> None:
        self.ab, self.n, self.variables = ab, ab.names, variables

    def arg(self, name: str) -> str:
        if self.variables:
            return f"?{name}"
        return self.n.objects.pddl(self.ab.token_of.get(name, name))

    def atom(self, atom: Atom) -> str:
        return f"({' '.join([self.n.predicates.pddl(atom.predicate), *map(self.arg, atom.args)])})"

    def count(self, atom: Atom) -> str:
        return f"({' '.join([self.ab.counted[atom.predicate], *map(self.arg, atom.args)])})"

    def term(self, term: FunctionTerm) -> str:
        return f"({' '.join([self.n.functions.pddl(term.function), *map(self.arg, term.args)])})"

    def condition(self, item: Condition, part_var: str | None = None) -> str:
        if isinstance(item, Comparison):
            return f"({item.comparator} {self.term(item.left)} {self.term(item.right)})"
        if item.atom.predicate in self.ab.counted:
            if item.positive:
                return f"(>= {self.count(item.atom)} 1)"
            if self.variables:
                assert part_var is not None
                return f"(< {self.count(item.atom)} ({self.ab.size_function} ?{part_var}))"
            return f"(< {self.count(item.atom)} 1)"
        return self.atom(item.atom) if item.positive else f"(not {self.atom(item.atom)})"

    def effect(self, item: EffectItem) -> str:
        if isinstance(item, NumericEffect):
            return f"({item.update} {self.term(item.term)} {_number(item.value)})"
        if item.atom.predicate in self.ab.counted:
            return f"({'increase' if item.positive else 'decrease'} {self.count(item.atom)} 1)"
        return self.atom(item.atom) if item.positive else f"(not {self.atom(item.atom)})"


def _and(items: Sequence[str], indent: str) -> str:
    if not items:
        return " (and)"
    return " (and" + "".join(f"\n{indent}{i}" for i in items) + ")"


def _params(pairs: Iterable[tuple[str, str]], names: Names) -> str:
    return " ".join(f"?{v} - {names.types.pddl(t)}" for v, t in pairs)


def _vars(types: Sequence[str]) -> list[str]:
    return [f"x{i}" for i in range(1, len(types) + 1)]


def lifted_domain_text(ab: Abstraction) -> str:
    """The lifted domain: counted part predicates, actions over group tokens."""
    from kitcomp.pddl.emit import requirements, write_types

    domain, n = ab.model.domain, ab.names
    out = io.StringIO()
    out.write(f"(define (domain {domain.name})\n")
    reqs = requirements(domain)
    if ":numeric-fluents" not in reqs:
        reqs += " :numeric-fluents"
    out.write(f"  (:requirements {reqs})\n")
    write_types(out, domain.types, n.types)
    out.write("  (:predicates\n")
    for p in domain.predicates:
        if p.name not in ab.counted:
            sig = _params(zip(_vars(p.params), p.params, strict=True), n)
            out.write(f"    ({n.predicates.pddl(p.name)}{' ' + sig if sig else ''})\n")
    out.write("  )\n  (:functions\n")
    for f in domain.functions:
        sig = _params(zip(_vars(f.params), f.params, strict=True), n)
        out.write(f"    ({n.functions.pddl(f.name)} {sig})\n")
    for p in domain.predicates:
        if p.name in ab.counted:
            sig = _params(zip(_vars(p.params), p.params, strict=True), n)
            out.write(f"    ({ab.counted[p.name]} {sig})\n")
    if ab.needs_size:
        out.write(f"    ({ab.size_function} ?x1 - {n.types.pddl(PART_TYPE)})\n")
    out.write("  )\n")
    w = _Text(ab, variables=True)
    for a in domain.actions:
        part_var = a.parameters[ab.part_param[a.name]].name if a.name in ab.part_param else None
        pre = [w.condition(c, part_var) for c in a.precondition]
        pre += [f"(>= {w.count(atom)} 1)" for atom in ab.action_extra_pre.get(a.name, [])]
        out.write(f"\n  (:action {n.actions.pddl(a.name)}\n")
        out.write(f"    :parameters ({_params(((p.name, p.type) for p in a.parameters), n)})\n")
        out.write(f"    :precondition{_and(pre, '      ')}\n")
        out.write(f"    :effect{_and([w.effect(e) for e in a.effect], '      ')})\n")
    out.write(")\n")
    return out.getvalue()


def _ground_terms(ab: Abstraction, predicate: str) -> Iterator[tuple[str, ...]]:
    """Every argument tuple of a counted predicate over the lifted objects."""
    domain, problem = ab.model.domain, ab.model.problem
    objects = [o for o in problem.objects
               if o.type not in ab.part_types or o.name in ab.groups]
    choices = []
    for t in domain.predicate(predicate).params:
        choices.append([o.name for o in objects if domain.is_subtype(o.type, t)])
    yield from itertools.product(*choices)


def lifted_problem_text(ab: Abstraction) -> str:
    """The lifted problem: the model's initial state and goal over group tokens."""
    problem, n = ab.model.problem, ab.names
    w = _Text(ab, variables=False)
    atoms, values = set(problem.init), dict(problem.values)
    out = io.StringIO()
    out.write(f"(define (problem {problem.name})\n  (:domain {problem.domain_name})\n")
    out.write("  (:objects\n")
    for o in problem.objects:
        if o.type not in ab.part_types or o.name in ab.groups:
            out.write(f"    {n.objects.pddl(o.name)} - {n.types.pddl(o.type)}\n")
    out.write("  )\n  (:init\n")
    counts: dict[tuple[str, tuple[str, ...]], int] = defaultdict(int)
    plain: set[str] = set()
    for atom in sorted(atoms):
        if atom.predicate in ab.counted:
            key = (atom.predicate, tuple(ab.token_of.get(a, a) for a in atom.args))
            counts[key] += 1
        else:
            plain.add(w.atom(atom))
    for text in sorted(plain):
        out.write(f"    {text}\n")
    for predicate in sorted(ab.counted):
        for args in _ground_terms(ab, predicate):
            count = counts.get((predicate, args), 0)
            out.write(f"    (= {w.count(Atom(predicate, args))} {count})\n")
    for term, value in sorted(values.items()):
        out.write(f"    (= {w.term(term)} {_number(value)})\n")
    if ab.needs_size:
        for token, members in sorted(ab.groups.items()):
            out.write(f"    (= ({ab.size_function} {n.objects.pddl(token)}) {len(members)})\n")
    out.write("  )\n  (:goal")
    out.write(_and([w.condition(c) for c in problem.goal], "    "))
    out.write(")\n)\n")
    return out.getvalue()


# ---------------------------------------------------------------------------------------------
# the faithful problem, simulated


class BindError(Exception):
    """A lifted step has no concrete part that makes it applicable."""


def bind(ab: Abstraction, steps: Sequence[tuple[str, tuple[str, ...]]],
         state: State) -> list[PlanStep]:
    """Concrete steps (ontology names) for lifted steps (ontology names, tokens for parts).

    `state` is advanced along the way.
    """
    domain = ab.model.domain
    bound: list[PlanStep] = []
    for i, (action_name, args) in enumerate(steps, start=1):
        action = domain.action(action_name)
        variables = [p.name for p in action.parameters]
        position = ab.part_param.get(action_name)
        options: Sequence[tuple[str, ...]] = [args]
        if position is not None:
            members = ab.groups.get(args[position], (args[position],))
            options = [(*args[:position], m, *args[position + 1:]) for m in members]
        for concrete in options:
            binding = dict(zip(variables, concrete, strict=True))
            if applicable(state, action, binding):
                apply(state, action, binding)
                bound.append(PlanStep(action_name, concrete))
                break
        else:
            raise BindError(f"lifted step {i} ({action_name} {' '.join(args)}) has no "
                            "applicable concrete part")
    return bound


# ---------------------------------------------------------------------------------------------
# planning


def _lifted_steps(up_plan: Any, ab: Abstraction) -> list[tuple[str, tuple[str, ...]]]:
    tokens = {ab.names.objects.pddl(t).lower(): t for t in ab.groups}
    steps = []
    for ai in up_plan.actions:
        args = []
        for p in ai.actual_parameters:
            name = p.object().name
            args.append(tokens.get(name.lower(), ab.names.objects.original(name)))
        steps.append((ab.names.actions.original(ai.action.name), tuple(args)))
    return steps


def plan_lifted(model: Compiled, planner: str, config: _Config,
                timeout: float | None) -> PlanResult:
    """Plan with the lifted formulation; see the module's docstring."""
    from kitcomp.planning import run

    started = time.perf_counter()
    ab = abstraction(model)
    texts = (lifted_domain_text(ab), lifted_problem_text(ab))
    prepared = run._Prepared(texts, run._read_pddl(*texts))
    faithful = run.prepare_model(model)
    compile_seconds = time.perf_counter() - started
    parts = sum(len(m) for m in ab.groups.values())

    outcome, ran = run.solve(prepared, planner, config, timeout)
    label = f"{ran} (lifted: {parts} parts in {len(ab.groups)} groups)"
    t0 = time.perf_counter()
    steps: list[PlanStep] = []
    why = ""
    if outcome.status == "solved":
        state = State.initial(model.problem)
        try:
            steps = bind(ab, _lifted_steps(outcome.plan, ab), state)
        except BindError as e:
            why = str(e)
    elif outcome.status == "timeout":
        return PlanResult("timeout", (), planner, label,
                          {"compile": compile_seconds, "plan": outcome.seconds},
                          f"{outcome.message} (lifted)")
    else:
        why = outcome.message
    plan_seconds = outcome.seconds + time.perf_counter() - t0
    if why:
        left = None if timeout is None else timeout - outcome.seconds
        result = _faithful_fallback(faithful, planner, config, left, compile_seconds,
                                    plan_seconds)
        return PlanResult(result.status, result.steps, planner,
                          f"{label}, then {result.configuration} (faithful)", result.times,
                          f"lifted: {why}; faithful: {result.message}")

    t0 = time.perf_counter()
    reason = run._validation_message(faithful.problem, run._up_plan(steps, faithful))
    times = {"compile": compile_seconds, "plan": plan_seconds,
             "validate": time.perf_counter() - t0}
    if reason is not None:
        return PlanResult("error", (), planner, label, times,
                          f"the bound plan does not validate against the faithful problem: "
                          f"{reason}")
    return PlanResult("solved", tuple(steps), planner, label, times,
                      f"{len(steps)} steps, bound to concrete parts and validated against the "
                      "faithful problem")


def _faithful_fallback(faithful: Any, planner: str, config: _Config, left: float | None,
                       compile_seconds: float, plan_seconds: float) -> PlanResult:
    from kitcomp.planning import run

    if left is not None and left <= 0:
        return PlanResult("timeout", (), planner, config.label,
                          {"compile": compile_seconds, "plan": plan_seconds},
                          "no time left for the faithful problem")
    result = run._run(faithful, compile_seconds, planner, config, left)
    times = dict(result.times)
    times["plan"] = times.get("plan", 0.0) + plan_seconds
    return PlanResult(result.status, result.steps, planner, result.configuration, times,
                      result.message)
