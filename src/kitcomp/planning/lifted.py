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

    def held(self, function: str) -> Pattern:
        """The local predicates a count function's members hold (its arguments after the token
        are their other objects, in this order)."""
        found = [p for p, fn in self.counts.items() if fn == function]
        found += [(p,) for p, fn in self.shadows.items() if fn == function]
        return found[0]


def abstraction(model: Compiled, undefined: bool = True) -> Abstraction:
    """The lifted model of `model`; PlanningError when counting does not apply. With
    `undefined`, a count no member can ever be counted in (a part found in another type's
    tray) is left without a value: the problem is smaller (a kit of the 10,000-part order: 9 kB
    instead of 114 kB, so ENHSP runs with its small-problem options); without, every count has
    one, for a planner that needs every value stated."""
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
                                     {f.name: f.params[1:] for f in count_defs}, undefined)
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
                    local: dict[str, int], others: dict[str, tuple[str, ...]],
                    undefined: bool) -> Problem:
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
    can = _can_hold(model, token_of, local, kept) if undefined else None
    arity = {p: len(domain.predicate(p).params) for p in local}
    for fn, params in others.items():
        held = names.held(fn)
        for args in _ground_args(domain, kept, params):
            for token in tokens:
                term = soap.FunctionTerm(fn, (token, *args))
                if term in counts or _may_hold(can, held, arity, token, args):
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


#: Per local predicate, the (token, other object) pairs it can ever hold for a member of the
#: token's group (None for a unary predicate's other object).
CanHold = dict[str, set[tuple[str, str | None]]]


def _can_hold(model: Compiled, token_of: dict[str, str], local: dict[str, int],
              kept: Sequence[KittingObject]) -> CanHold | None:
    """What each local predicate can ever hold, over-approximated: what the init states, and
    what an action adds for the objects that its preconditions over facts no action changes
    allow (origin-part names the one tray a part can be found in). Members of one group have
    the same such facts, so the token stands for them. None (no bound) where an action adds a
    local fact of an object that is not one of its parameters, or between two members."""
    domain, problem = model.domain, model.problem
    can: CanHold = defaultdict(set)
    for atom in problem.init:
        if atom.predicate in local:
            position = local[atom.predicate]
            other = atom.args[1 - position] if len(atom.args) == 2 else None
            can[atom.predicate].add((token_of[atom.args[position]], other))
    changed = domain.changed_predicates()
    static = {a for a in problem.init if a.predicate not in changed}
    candidates = _Candidates(domain, token_of, kept, local)
    adding = [(action, e.atom) for action in domain.actions for e in action.effect
              if isinstance(e, soap.Literal) and e.positive and e.atom.predicate in local]
    size = -1
    while size != sum(len(v) for v in can.values()):    # until nothing more can hold
        size = sum(len(v) for v in can.values())
        for action, atom in adding:
            pairs = _added(action, atom, candidates, static, changed, can)
            if pairs is None:
                return None
            can[atom.predicate] |= pairs
    return can


@dataclass(frozen=True)
class _Candidates:
    """The tokens and the other objects of the lifted problem, by type."""

    domain: soap.Domain
    token_of: dict[str, str]
    kept: Sequence[KittingObject]
    local: dict[str, int]

    def of(self, type_name: str, tokens: bool) -> list[str]:
        return [o.name for o in self.kept if (o.name in self.token_of) == tokens
                and self.domain.is_subtype(o.type, type_name)]


def _added(action: soap.Action, atom: soap.Atom, candidates: _Candidates,
           static: set[soap.Atom], changed: frozenset[str], can: CanHold
           ) -> set[tuple[str, str | None]] | None:
    """The (token, other) pairs `action` can add the local `atom` for, under its preconditions
    that name only the atom's parameters: over static facts as the init states them, over
    local facts as `can` has them so far (None: not bounded)."""
    types = {p.name: p.type for p in action.parameters}
    if any(a not in types for a in atom.args):
        return None
    position = candidates.local[atom.predicate]
    member = atom.args[position]
    other = atom.args[1 - position] if len(atom.args) == 2 else None
    others: list[str | None] = [None]
    if other is not None:
        if candidates.of(types[other], tokens=True):
            return None     # a fact between two members: not bounded here
        others = list(candidates.of(types[other], tokens=False))
    checks = [c.atom for c in action.precondition if isinstance(c, soap.Literal)
              and c.positive and set(c.atom.args) <= {member, other}
              and (c.atom.predicate not in changed or c.atom.predicate in candidates.local)]
    found: set[tuple[str, str | None]] = set()
    for token in candidates.of(types[member], tokens=True):
        for o in others:
            binding = {member: token}
            if other is not None and o is not None:
                binding[other] = o
            if all(_holds(c, binding, static, can, candidates.local) for c in checks):
                found.add((token, o))
    return found


def _holds(condition: soap.Atom, binding: dict[str, str], static: set[soap.Atom],
           can: CanHold, local: dict[str, int]) -> bool:
    args = tuple(binding[x] for x in condition.args)
    if condition.predicate not in local:
        return soap.Atom(condition.predicate, args) in static
    position = local[condition.predicate]
    other = args[1 - position] if len(args) == 2 else None
    return (args[position], other) in can.get(condition.predicate, set())


def _may_hold(can: CanHold | None, held: Pattern, arity: dict[str, int], token: str,
              args: tuple[str, ...]) -> bool:
    """Whether members of `token`'s group can hold `held` with the other objects `args` (one
    per binary predicate, in order)."""
    if can is None:
        return True
    rest = iter(args)
    for predicate in held:
        other = next(rest) if arity[predicate] == 2 else None
        if (token, other) not in can.get(predicate, set()):
            return False
    return True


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
