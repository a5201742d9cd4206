"""The lifted (counted) formulation: plan with interchangeable parts counted, then bind them back.

Parts (objects of kit:Part or a subclass) that have the same class and the same initial facts up
to their own name, and that the goal does not name, are interchangeable: part_a_1 ... part_a_50
of part_a_tray, say. The lifted model keeps one token object per group of interchangeable parts
(its first member) and turns every predicate over a part that an action changes into a count of
the group's members it holds for: `(part-location-partstray ?part ?partstray)` becomes
`(>= (count-part-location-partstray ?part ?partstray) 1)` in a precondition and an
increase/decrease by 1 in an effect. Predicates over parts that no action changes
(`origin-part`, `endeffector-type-part`) stay as they are, over the tokens. The lifted model is
an ordinary `Compiled` value: its PDDL comes from the one emitter (kitcomp.pddl.emit).

The planner's lifted plan is then bound to concrete parts by simulating the faithful problem:
each step that names a token takes the first part of that group for which the concrete action is
applicable. Counting is an abstraction, not an equivalence, so a lifted "unsolvable" or a plan
that cannot be bound proves nothing: the caller then plans the faithful problem.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace

from kitcomp.errors import PlanningError
from kitcomp.model import (
    Action,
    Atom,
    Comparison,
    Compiled,
    Condition,
    Domain,
    EffectItem,
    FunctionDef,
    FunctionTerm,
    KittingObject,
    Literal,
    NumericEffect,
    PlanStep,
    Problem,
)
from kitcomp.model.kitting import natural_key
from kitcomp.model.numbers import Number
from kitcomp.model.semantics import GroundStep, Semantics
from kitcomp.model.soap import condition_key, effect_key
from kitcomp.model.state import State
from kitcomp.model.vocabulary import PART

SIZE_FUNCTION = "group-size"


@dataclass(frozen=True)
class Abstraction:
    """The lifted model, and how its tokens stand for groups of interchangeable parts."""

    model: Compiled                              # the faithful model
    lifted: Compiled                             # the counted one
    groups: dict[str, tuple[str, ...]]           # token (first member) -> members
    token_of: dict[str, str]                     # part -> its token
    counted: dict[str, str]                      # predicate -> its count function
    part_param: dict[str, int]                   # action -> index of its part parameter

    @property
    def parts(self) -> int:
        """How many parts the groups hold."""
        return sum(len(m) for m in self.groups.values())


def _part_positions(params: Sequence[str], part_types: frozenset[str]) -> list[int]:
    return [i for i, t in enumerate(params) if t in part_types]


def _check_applies(domain: Domain, part_types: frozenset[str]) -> dict[str, int]:
    """The part parameter of each action; PlanningError where counting does not apply."""
    why = "the lifted formulation does not apply"
    if not part_types:
        raise PlanningError(f"the lifted formulation needs a {PART} class; the domain has none")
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
    return part_param


def _groups(problem: Problem, part_types: frozenset[str]) -> dict[str, tuple[str, ...]]:
    """Parts with the same class and initial facts up to their name, not named by the goal."""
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
    groups = {}
    for members in by_signature.values():
        ordered = tuple(sorted(members, key=natural_key))
        groups[ordered[0]] = ordered
    return groups


def _unique(base: str, taken: set[str]) -> str:
    name, n = base, 1
    while name in taken:
        n += 1
        name = f"{base}-{n}"
    taken.add(name)
    return name


def abstraction(model: Compiled) -> Abstraction:
    """The lifted model of `model`; PlanningError when the lifted formulation does not apply."""
    domain, problem = model.domain, model.problem
    part_types = domain.tree.below(PART) & {t.name for t in domain.types}
    part_param = _check_applies(domain, frozenset(part_types))
    changed = {e.atom.predicate for a in domain.actions for e in a.effect
               if isinstance(e, Literal)}
    taken = {f.name for f in domain.functions} | {p.name for p in domain.predicates}
    counted = {p.name: _unique(f"count-{p.name}", taken) for p in domain.predicates
               if p.name in changed and _part_positions(p.params, frozenset(part_types))}
    groups = _groups(problem, frozenset(part_types))
    token_of = {m: token for token, members in groups.items() for m in members}
    size = _unique(SIZE_FUNCTION, taken)
    actions = tuple(_lifted_action(a, counted, part_param, size) for a in domain.actions)
    needs_size = any(isinstance(c, Literal) and not c.positive and c.atom.predicate in counted
                     for a in domain.actions if a.name in part_param for c in a.precondition)
    functions = [*domain.functions,
                 *(FunctionDef(counted[p.name], p.params,
                               comment=f"For how many of the token's parts {p.name} holds.")
                   for p in domain.predicates if p.name in counted)]
    if needs_size:
        functions.append(FunctionDef(size, (PART,), comment="How many parts the token stands for."))
    lifted_domain = replace(
        domain, predicates=tuple(p for p in domain.predicates if p.name not in counted),
        functions=tuple(sorted(functions, key=lambda f: f.name)), actions=actions)
    lifted_problem = _lifted_problem(model, groups, token_of, counted,
                                     size if needs_size else None)
    return Abstraction(model, Compiled(lifted_domain, lifted_problem), groups, token_of,
                       counted, part_param)


def _count(atom: Atom, counted: dict[str, str]) -> FunctionTerm:
    return FunctionTerm(counted[atom.predicate], atom.args)


def _lifted_action(a: Action, counted: dict[str, str], part_param: dict[str, int],
                   size: str) -> Action:
    part_var = a.parameters[part_param[a.name]].name if a.name in part_param else None
    pre: list[Condition] = []
    for c in a.precondition:
        if isinstance(c, Literal) and c.atom.predicate in counted:
            if c.positive:
                pre.append(Comparison(">=", _count(c.atom, counted), 1))
            elif part_var is not None:
                pre.append(Comparison("<", _count(c.atom, counted),
                                      FunctionTerm(size, (part_var,))))
            else:
                pre.append(Comparison("<", _count(c.atom, counted), 1))
        else:
            pre.append(c)
    held = {c.atom for c in a.precondition if isinstance(c, Literal) and c.positive}
    pre += [Comparison(">=", _count(e.atom, counted), 1) for e in a.effect
            if isinstance(e, Literal) and not e.positive and e.atom.predicate in counted
            and e.atom not in held]
    effect: list[EffectItem] = [
        NumericEffect("increase" if e.positive else "decrease", _count(e.atom, counted), 1)
        if isinstance(e, Literal) and e.atom.predicate in counted else e for e in a.effect]
    return Action(a.name, a.parameters, tuple(sorted(set(pre), key=condition_key)),
                  tuple(sorted(set(effect), key=effect_key)), a.iri, a.comment)


def _lifted_problem(model: Compiled, groups: dict[str, tuple[str, ...]],
                    token_of: dict[str, str], counted: dict[str, str],
                    size: str | None) -> Problem:
    problem = model.problem
    kept = [o for o in problem.objects if o.name not in token_of or o.name in groups]
    plain: set[Atom] = set()
    counts: dict[FunctionTerm, int] = defaultdict(int)
    for atom in problem.init:
        args = tuple(token_of.get(a, a) for a in atom.args)
        if atom.predicate in counted:
            counts[FunctionTerm(counted[atom.predicate], args)] += 1
        else:
            plain.add(Atom(atom.predicate, args))
    values: dict[FunctionTerm, Number] = dict(problem.values)
    for predicate, function in counted.items():
        for args in _ground_args(model.domain, kept, model.domain.predicate(predicate).params):
            values[FunctionTerm(function, args)] = counts.get(FunctionTerm(function, args), 0)
    if size is not None:
        for token, members in groups.items():
            values[FunctionTerm(size, (token,))] = len(members)
    goal = tuple(_lifted_goal(g, token_of, counted) for g in problem.goal)
    return replace(problem, objects=tuple(kept), init=tuple(sorted(plain)),
                   values=tuple(sorted(values.items())), goal=goal)


def _ground_args(domain: Domain, objects: Sequence[KittingObject],
                 params: tuple[str, ...]) -> list[tuple[str, ...]]:
    choices = [[o.name for o in objects if domain.is_subtype(o.type, t)] for t in params]
    return list(itertools.product(*choices))


def _lifted_goal(g: Literal | Comparison, token_of: dict[str, str],
                 counted: dict[str, str]) -> Literal | Comparison:
    if isinstance(g, Comparison):
        return g
    atom = Atom(g.atom.predicate, tuple(token_of.get(a, a) for a in g.atom.args))
    if atom.predicate not in counted:
        return Literal(atom, g.positive)
    return Comparison(">=" if g.positive else "<", _count(atom, counted), 1)


# ------------------------------------------------------------------------------------- binding


class BindError(Exception):
    """A lifted step has no concrete part that makes it applicable."""


def bind(ab: Abstraction, steps: Sequence[PlanStep], state: State | None = None
         ) -> list[PlanStep]:
    """Concrete steps for lifted steps (tokens for parts), followed from `state` (the faithful
    problem's init)."""
    domain = ab.model.domain
    semantics = Semantics(domain)
    state = state if state is not None else State.initial(ab.model.problem)
    bound: list[PlanStep] = []
    # where the last member bound by each action (and token) was: parts move through a group in
    # order, so the next applicable one is usually right after it
    last: dict[tuple[str, str], int] = {}
    for i, step in enumerate(steps, start=1):
        action = domain.action(step.action)
        position = ab.part_param.get(step.action)
        for k, concrete in _candidates(ab, step, position, last):
            g = GroundStep(PlanStep(step.action, concrete), action)
            if semantics.applies(state, g):
                state = semantics.successor(state, g)
                bound.append(g.step)
                if position is not None:
                    last[(step.action, step.args[position])] = k
                break
        else:
            raise BindError(f"lifted step {i} {step.text()} has no applicable concrete part")
    return bound


def _candidates(ab: Abstraction, step: PlanStep, position: int | None,
                last: dict[tuple[str, str], int]) -> Iterator[tuple[int, tuple[str, ...]]]:
    """The concrete argument tuples a lifted step may stand for, from the last one bound on."""
    args = step.args
    if position is None:
        yield 0, args
        return
    token = args[position]
    members = ab.groups.get(token, (token,))
    start = last.get((step.action, token), 0)
    for k in itertools.chain(range(start, len(members)), range(start)):
        yield k, (*args[:position], members[k], *args[position + 1:])
