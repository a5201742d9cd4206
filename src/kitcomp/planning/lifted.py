"""The lifted (counted) formulation: plan with interchangeable objects counted, then bind them.

kitcomp.planning.counting finds the class whose objects are counted, its groups of
interchangeable members and the variants of the actions over a member. The lifted model keeps
one token per group (its first member) and, per token and local-state pattern, a count
function: `(count-found-part-and-part-location-partstray part_a_1 part_a_tray part_a_tray)` is
how many members of part_a_1's group are in part_a_tray and located. A variant's precondition
asks for one member in its source local state; its effect moves that member to its target.
Facts over members that no action changes (`origin-part`, `endeffector-type-part`) stay
predicates over the tokens; a goal fact over a member (whose group is itself) becomes a count
kept by every variant that changes it. The lifted model is an ordinary `Compiled` value: its
PDDL comes from the one emitter (kitcomp.pddl.emit).

The counted model is exact for what it keeps: a lifted plan is bound by giving each step the
first member of its group that is in exactly the step's source local state, so binding cannot
fail. The pattern search may leave out variants an action has (when the action touches a
member fact whose other object it does not name), so a lifted "unsolvable" proves nothing: the
caller then plans the faithful problem.
"""

from __future__ import annotations

import itertools
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, replace

from kitcomp.errors import PlanningError
from kitcomp.model import soap
from kitcomp.model.kitting import KittingObject
from kitcomp.model.numbers import Number
from kitcomp.model.plan import PlanStep
from kitcomp.model.problem import Compiled, Problem
from kitcomp.model.semantics import GroundStep, Semantics
from kitcomp.model.state import State
from kitcomp.planning.counting import (
    Pattern,
    Variant,
    below,
    groups_of,
    local_predicates,
    local_state,
    member_class,
    variants,
)

#: The most count values the lifted problem may hold (beyond it, plan the faithful problem).
MAX_VALUES = 2_000_000


@dataclass(frozen=True)
class Abstraction:
    """The lifted model, and how its tokens and variants stand for members and actions."""

    model: Compiled                              # the faithful model
    lifted: Compiled                             # the counted one
    member_class: str                            # the class whose objects are counted
    groups: dict[str, tuple[str, ...]]           # token (first member) -> members
    token_of: dict[str, str]                     # member -> its token
    local: dict[str, int]                        # local predicate -> the member's position
    variants: dict[str, Variant]                 # lifted action -> its variant

    @property
    def parts(self) -> int:
        """How many members the groups hold."""
        return sum(len(m) for m in self.groups.values())


def _unique(base: str, taken: set[str]) -> str:
    name, n = base, 1
    while name in taken:
        n += 1
        name = f"{base}-{n}"
    taken.add(name)
    return name


@dataclass(frozen=True)
class _Names:
    counts: dict[Pattern, str]        # pattern -> its count function
    shadows: dict[str, str]           # goal predicate over members -> its count function


def abstraction(model: Compiled) -> Abstraction:
    """The lifted model of `model`; PlanningError when counting does not apply."""
    domain, problem = model.domain, model.problem
    cls = member_class(model)
    members = below(domain, cls)
    local = local_predicates(domain, members)
    groups = groups_of(problem, members)
    token_of = {m: token for token, ms in groups.items() for m in ms}
    initial = _local_states(problem.init, token_of, local)
    found = variants(domain, members, local, {p for p, _ in initial.values()})
    taken = {f.name for f in domain.functions} | {p.name for p in domain.predicates} | {
        a.name for a in domain.actions}
    patterns = sorted({p for v in found for p in (v.source, v.target)}
                      | {p for p, _ in initial.values()})
    names = _Names({p: _unique(f"count-{'-and-'.join(p) or 'none'}", taken) for p in patterns},
                   {g.atom.predicate: _unique(f"count-{g.atom.predicate}", taken)
                    for g in problem.goal if isinstance(g, soap.Literal)
                    and g.atom.predicate in local and set(g.atom.args) & set(token_of)})
    built = {v: act for v in found
             if (act := _lifted_action(domain.action(v.action), v, v.action, names, local))}
    named = _name_variants(list(built), taken)
    actions = [a for a in domain.actions if not any(p.type in members for p in a.parameters)]
    actions += [replace(built[v], name=name) for name, v in named.items()]
    named = {name: replace(v, name=name) for name, v in named.items()}
    count_defs = _count_functions(domain, cls, names, local)
    functions = [*domain.functions, *count_defs]
    lifted_domain = replace(
        domain, predicates=tuple(p for p in domain.predicates if p.name not in local),
        functions=tuple(sorted(functions, key=lambda f: f.name)),
        actions=tuple(sorted(actions, key=lambda a: a.name)))
    lifted_problem = _lifted_problem(model, groups, token_of, initial, names, local,
                                     {f.name: f.params[1:] for f in count_defs})
    return Abstraction(model, Compiled(lifted_domain, lifted_problem), cls, groups, token_of,
                       local, named)


def _local_states(atoms: Sequence[soap.Atom] | frozenset[soap.Atom], token_of: dict[str, str],
                  local: dict[str, int]) -> dict[str, tuple[Pattern, tuple[str, ...]]]:
    """Each member's local state in `atoms`."""
    facts: dict[str, list[soap.Atom]] = {m: [] for m in token_of}
    for atom in atoms:
        position = local.get(atom.predicate)
        if position is not None:
            facts[atom.args[position]].append(atom)
    return {m: local_state(fs, m, local) for m, fs in facts.items()}


def _name_variants(found: Sequence[Variant], taken: set[str]) -> dict[str, Variant]:
    by_action: dict[str, list[Variant]] = defaultdict(list)
    for v in sorted(found, key=lambda v: (v.action, v.source, v.target, v.source_args)):
        by_action[v.action].append(v)
    named: dict[str, Variant] = {}
    for action, vs in by_action.items():
        for k, v in enumerate(vs, start=1):
            name = action if len(vs) == 1 else _unique(f"{action}-{k}", taken)
            named[name] = v
    return named


def _count(names: _Names, pattern: Pattern, member: str, args: Sequence[str]) -> soap.FunctionTerm:
    return soap.FunctionTerm(names.counts[pattern], (member, *args))


def _lifted_action(a: soap.Action, v: Variant, name: str, names: _Names, local: dict[str, int]
                   ) -> soap.Action | None:
    """The variant as an action; None when it changes nothing."""
    def is_local(item: soap.Condition | soap.EffectItem) -> bool:
        return (isinstance(item, soap.Literal) and item.atom.predicate in local
                and v.member in item.atom.args)

    source = _count(names, v.source, v.member, v.source_args)
    target = _count(names, v.target, v.member, v.target_args)
    if source == target and any(is_local(e) for e in a.effect):
        return None     # the member's facts are as the step makes them already (looking for a
        #                 part found): left out, which can lose plans only (the faithful has them)
    pre: list[soap.Condition] = [c for c in a.precondition if not is_local(c)]
    pre.append(soap.Comparison(">=", source, 1))
    effect: list[soap.EffectItem] = [e for e in a.effect if not is_local(e)]
    if source != target:
        effect += [soap.NumericEffect("decrease", source, 1),
                   soap.NumericEffect("increase", target, 1)]
    for changes, update in ((v.added, "increase"), (v.deleted, "decrease")):
        effect += [soap.NumericEffect(update, soap.FunctionTerm(names.shadows[p], (v.member, *(
            (o,) if o else ()))), 1) for p, o in changes if p in names.shadows]
    if not effect:
        return None
    params = (*a.parameters, *(soap.Parameter(n, t) for n, t in v.extras))
    return soap.Action(name, params, tuple(sorted(set(pre), key=soap.condition_key)),
                       tuple(sorted(set(effect), key=soap.effect_key)), a.iri, a.comment)


def _count_functions(domain: soap.Domain, cls: str, names: _Names,
                     local: dict[str, int]) -> list[soap.FunctionDef]:
    def other(p: str) -> tuple[str, ...]:
        params = domain.predicate(p).params
        return () if len(params) == 1 else (params[1 - local[p]],)

    out = [soap.FunctionDef(fn, (cls, *(t for p in pattern for t in other(p))),
                            comment=f"How many of the token's members hold just: "
                                    f"{', '.join(pattern) or 'none of the changing facts'}.")
           for pattern, fn in names.counts.items()]
    out += [soap.FunctionDef(fn, (cls, *other(p)),
                             comment=f"For how many of the token's members {p} holds.")
            for p, fn in names.shadows.items()]
    return out


def _lifted_problem(model: Compiled, groups: dict[str, tuple[str, ...]],
                    token_of: dict[str, str],
                    initial: dict[str, tuple[Pattern, tuple[str, ...]]], names: _Names,
                    local: dict[str, int], others: dict[str, tuple[str, ...]]) -> Problem:
    problem, domain = model.problem, model.domain
    kept = [o for o in problem.objects if o.name not in token_of or o.name in groups]
    plain = {soap.Atom(a.predicate, tuple(token_of.get(x, x) for x in a.args))
             for a in problem.init if a.predicate not in local}
    counts: dict[soap.FunctionTerm, int] = defaultdict(int)
    for member, (pattern, args) in initial.items():
        counts[_count(names, pattern, token_of[member], args)] += 1
    for atom in problem.init:
        if atom.predicate in names.shadows:
            counts[_shadow(names, atom, token_of, local)] += 1
    values: dict[soap.FunctionTerm, Number] = dict(problem.values)
    tokens = sorted(groups)
    for fn, params in others.items():
        for args in _ground_args(domain, kept, params):
            for token in tokens:
                term = soap.FunctionTerm(fn, (token, *args))
                values[term] = counts.get(term, 0)
        if len(values) > MAX_VALUES:
            raise PlanningError(f"the counted formulation does not apply: more than "
                                f"{MAX_VALUES:,} counts")
    goal = tuple(_lifted_goal(g, token_of, names, local) for g in problem.goal)
    return replace(problem, objects=tuple(kept), init=tuple(sorted(plain)),
                   values=tuple(sorted(values.items())), goal=goal)


def _shadow(names: _Names, atom: soap.Atom, token_of: dict[str, str],
            local: dict[str, int]) -> soap.FunctionTerm:
    position = local[atom.predicate]
    rest = atom.args[:position] + atom.args[position + 1:]
    return soap.FunctionTerm(names.shadows[atom.predicate], (token_of[atom.args[position]], *rest))


def _ground_args(domain: soap.Domain, objects: Sequence[KittingObject],
                 params: tuple[str, ...]) -> list[tuple[str, ...]]:
    choices = [[o.name for o in objects if domain.is_subtype(o.type, t)] for t in params]
    return list(itertools.product(*choices))


def _lifted_goal(g: soap.Literal | soap.Comparison, token_of: dict[str, str], names: _Names,
                 local: dict[str, int]) -> soap.Literal | soap.Comparison:
    if isinstance(g, soap.Comparison):
        return g
    if g.atom.predicate in names.shadows:
        term = _shadow(names, g.atom, token_of, local)
        return soap.Comparison(">=" if g.positive else "<", term, 1)
    args = tuple(token_of.get(a, a) for a in g.atom.args)
    return soap.Literal(soap.Atom(g.atom.predicate, args), g.positive)


# ------------------------------------------------------------------------------------- binding


class BindError(Exception):
    """A lifted step has no concrete member that makes it applicable."""


def bind(ab: Abstraction, steps: Sequence[PlanStep], state: State | None = None
         ) -> list[PlanStep]:
    """Concrete steps for lifted steps (tokens for members), followed from `state` (the
    faithful problem's init): each step takes the first member of its group in exactly its
    source local state."""
    domain = ab.model.domain
    semantics = Semantics(domain)
    state = state if state is not None else State.initial(ab.model.problem)
    pools: dict[tuple[str, Pattern, tuple[str, ...]], dict[str, None]] = defaultdict(dict)
    for member, (pattern, args) in sorted(_local_states(state.atoms, ab.token_of,
                                                        ab.local).items()):
        pools[(ab.token_of[member], pattern, args)][member] = None
    bound: list[PlanStep] = []
    for i, step in enumerate(steps, start=1):
        v = ab.variants.get(step.action)
        action = domain.action(v.action if v is not None else step.action)
        concrete = step
        if v is not None:
            binding = dict(zip([*(p.name for p in action.parameters), *(n for n, _ in v.extras)],
                               step.args, strict=True))
            token = binding[v.member]
            pool = pools.get((token, v.source, tuple(binding[a] for a in v.source_args)))
            if not pool:
                raise BindError(f"lifted step {i} {step.text()} has no member of {token}'s "
                                "group in its source state")
            member = next(iter(pool))
            del pool[member]
            pools[(token, v.target, tuple(binding[a] for a in v.target_args))][member] = None
            concrete = PlanStep(action.name, tuple(member if p.name == v.member
                                                   else binding[p.name]
                                                   for p in action.parameters))
        g = GroundStep(concrete, action)
        if not semantics.applies(state, g):
            raise BindError(f"lifted step {i} {step.text()}: {concrete.text()} does not apply")
        state = semantics.successor(state, g)
        bound.append(concrete)
    return bound
