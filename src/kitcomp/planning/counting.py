"""What the counted model counts: the class of interchangeable objects, its groups, and the
local states its members move through.

**The class.** Counting applies to a class C when every atom and every step names at most one
object of C (no predicate with two parameters of C or below, no action with two), no function
takes one, and no parameter is typed by a class above C (that could hold a member or not).
Such a class is found from the domain alone: among the classes that qualify, the one whose
objects fall into the fewest groups for their number (the most objects saved), then the one
with the most objects, then the most general one (groups of one member each when no class
saves anything: the counted model is then the faithful one, still exact). Part is one such
class in kitting; a Workpiece is one in machine tending.

**Groups.** Objects of C with the same class and the same initial facts up to their own name,
that the goal does not name, are interchangeable: a permutation of them maps the problem onto
itself. Each group is represented by a token (its first member).

**Local states.** A member's local state is the set of its facts over predicates some action
changes (`(part-location-partstray ?p part_a_tray)`, `(part-inspected ?p)`). The counted model
keeps, per token, how many members are in each local state: one function per *pattern* (the
predicates of a local state, each at most once), whose arguments are the token and the other
object of each two-place fact. An action on a member becomes one variant per pattern it applies
to, moving one member from its source local state to its target. Every fact that tells
members apart is part of the local state, so a flag such as `part-inspected` set by one action
and required by another is tracked with the member's location, and a lifted step can always be
bound to a member that is in exactly its source local state: binding cannot fail.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Container, Iterable, Sequence
from dataclasses import dataclass

from kitcomp.errors import PlanningError
from kitcomp.model import Action, Atom, Compiled, Domain, Literal, Problem
from kitcomp.model.kitting import natural_key

#: A pattern: the predicates of a local state, sorted, each at most once.
Pattern = tuple[str, ...]
_WHY = "the counted formulation does not apply"


@dataclass(frozen=True)
class Variant:
    """One lifted action: `action` applied to a member in local state `source`.

    Its parameters are the action's, then `extras` more (the other objects of source facts the
    action does not mention); `source_args`/`target_args` name, per binary predicate of the
    pattern in order, the parameter holding its other object."""

    name: str
    action: str
    member: str                          # the action's member parameter
    source: Pattern
    target: Pattern
    source_args: tuple[str, ...]
    target_args: tuple[str, ...]
    extras: tuple[tuple[str, str], ...]  # (parameter, type) added after the action's
    added: tuple[tuple[str, str | None], ...]    # (predicate, other-object parameter) made true
    deleted: tuple[tuple[str, str | None], ...]  # ... made false


def below(domain: Domain, cls: str) -> frozenset[str]:
    """`cls` and the declared classes below it."""
    return frozenset(domain.tree.below(cls) & {t.name for t in domain.types}) | {cls}


def _why_not(model: Compiled, cls: str) -> str:
    """Why counting cannot apply to `cls` ('' when it can). A parameter typed by a class above
    `cls` may hold a member only where nothing tracks it: a predicate no action changes (the
    same for every member of a group), a function with no value for a member (undefined in
    both models)."""
    domain, problem = model.domain, model.problem
    members = below(domain, cls)
    above = set(domain.ancestors(cls)) - members
    changed = domain.changed_predicates()
    member_names = {o.name for o in problem.objects if o.type in members}
    for p in domain.predicates:
        if sum(t in members for t in p.params) > 1:
            return f"predicate {p.name} relates two {cls} objects"
        if p.name in changed and any(t in above for t in p.params):
            return f"predicate {p.name}, which actions change, may take a {cls} object"
    for f in domain.functions:
        if any(t in members for t in f.params):
            return f"function {f.name} takes a {cls} object"
        if any(t in above for t in f.params) and any(
                term.function == f.name and member_names.intersection(term.args)
                for term, _ in problem.values):
            return f"function {f.name} has a value for a {cls} object"
    for a in domain.actions:
        if sum(p.type in members for p in a.parameters) > 1:
            return f"action {a.name} takes two {cls} objects"
    return ""


def member_facts(atoms: Iterable[Atom], members: Container[str]
                 ) -> dict[str, frozenset[tuple[str, tuple[str, ...]]]]:
    """The facts among `atoms` of each of `members` that has one, the member written "?" (the
    same facts up to the member's name are equal)."""
    found: dict[str, set[tuple[str, tuple[str, ...]]]] = defaultdict(set)
    for atom in atoms:
        for arg in atom.args:
            if arg in members:
                found[arg].add((atom.predicate, tuple("?" if a == arg else a for a in atom.args)))
    return {m: frozenset(f) for m, f in found.items()}


def groups_of(problem: Problem, members: frozenset[str]) -> dict[str, tuple[str, ...]]:
    """Objects of the classes `members` with the same class and initial facts up to their
    name, not named by the goal: token (first member) -> members."""
    names = [o.name for o in problem.objects if o.type in members]
    facts = member_facts(problem.init, set(names))
    named = {a for g in problem.goal if isinstance(g, Literal) for a in g.atom.args}
    by_signature: dict[tuple[object, ...], list[str]] = defaultdict(list)
    for name in names:
        signature: tuple[object, ...] = (problem.object_type(name),
                                         tuple(sorted(facts.get(name, ()))))
        if name in named:
            signature = (*signature, name)
        by_signature[signature].append(name)
    out = {}
    for found in by_signature.values():
        ordered = tuple(sorted(found, key=natural_key))
        out[ordered[0]] = ordered
    return out


def member_class(model: Compiled) -> str:
    """The class whose objects are counted (see the module's docstring); PlanningError when
    no class of two or more objects can be counted."""
    domain, problem = model.domain, model.problem
    best: tuple[tuple[int, int, int, str], str] | None = None
    reasons: list[str] = []
    for t in sorted(t.name for t in domain.types):
        members = below(domain, t)
        count = sum(o.type in members for o in problem.objects)
        if count < 2:
            continue
        why = _why_not(model, t)
        if why:
            reasons.append(why)
            continue
        saved = count - len(groups_of(problem, members))
        rank = (saved, count, -len(domain.ancestors(t)), t)
        if best is None or rank[:3] > best[0][:3]:
            best = (rank, t)
    if best is None:
        return _refuse(reasons)
    return best[1]


def _refuse(reasons: Sequence[str]) -> str:
    raise PlanningError(f"{_WHY}: no class of two or more objects can be counted"
                        + (f"; {reasons[0]}" if reasons else ""))


def local_predicates(domain: Domain, members: frozenset[str]) -> dict[str, int]:
    """Predicates over a member that some action changes -> the member's position."""
    changed = domain.changed_predicates()
    return {p.name: i for p in domain.predicates if p.name in changed
            for i, t in enumerate(p.params) if t in members}


def member_parameter(action: Action, members: frozenset[str]) -> str | None:
    """The action's parameter that takes a member, if any."""
    return next((p.name for p in action.parameters if p.type in members), None)


def local_state(atoms: Iterable[Atom], member: str, local: dict[str, int]
                ) -> tuple[Pattern, tuple[str, ...]]:
    """A member's local state as (pattern, other objects in the pattern's order);
    PlanningError when it holds one predicate twice (the pattern cannot say it)."""
    others: dict[str, str | None] = {}
    for atom in atoms:
        if atom.predicate in others:
            raise PlanningError(f"{_WHY}: {member} holds {atom.predicate} twice")
        others[atom.predicate] = _other(atom.args, local[atom.predicate])
    pattern = tuple(sorted(others))
    return pattern, tuple(o for p in pattern if (o := others[p]) is not None)


def _other(args: tuple[str, ...], position: int) -> str | None:
    rest = args[:position] + args[position + 1:]
    return rest[0] if rest else None


def variants(domain: Domain, members: frozenset[str], local: dict[str, int],
             start: Iterable[Pattern]) -> list[Variant]:
    """The variants of every action over a member, for the patterns reachable from `start`
    (a fixpoint over patterns; it may hold patterns no concrete state reaches, which costs
    only their variants)."""
    acting = [(a, m) for a in domain.actions if (m := member_parameter(a, members))]
    seen: set[Pattern] = set(start)
    todo = sorted(seen)
    found: list[Variant] = []
    while todo:
        pattern = todo.pop()
        for action, member in acting:
            v = _variant(domain, action, member, pattern, local)
            if v is None:
                continue
            found.append(v)
            if v.target not in seen:
                seen.add(v.target)
                todo.append(v.target)
    return found


def _local_literals(items: Iterable[object], member: str, local: dict[str, int]
                    ) -> list[tuple[Literal, str | None]]:
    return [(i, _other(i.atom.args, local[i.atom.predicate])) for i in items
            if isinstance(i, Literal) and i.atom.predicate in local and member in i.atom.args]


def _variant(domain: Domain, action: Action, member: str, pattern: Pattern,
             local: dict[str, int]) -> Variant | None:
    """`action` on a member in local state `pattern`, or None when it does not apply there."""
    bound: dict[str, str | None] = {}           # pattern predicate -> parameter of its other
    for lit, other in _local_literals(action.precondition, member, local):
        p = lit.atom.predicate
        if not lit.positive:
            if p not in pattern:
                continue
            if other is None:
                return None
            raise PlanningError(f"{_WHY}: action {action.name} needs (not ({p} ...)) of a "
                                "member whose local state may hold it for another object")
        if p not in pattern:
            return None
        _bind(bound, p, other, action)
    state: dict[str, str | None] = {}
    deleted: list[tuple[str, str | None]] = []
    added: list[tuple[str, str | None]] = []
    effects = _local_literals(action.effect, member, local)
    for lit, other in effects:
        if not lit.positive and lit.atom.predicate in pattern:
            _bind(bound, lit.atom.predicate, other, action)
    for lit, other in effects:
        p = lit.atom.predicate
        if lit.positive and p in pattern and not any(
                not e.positive and e.atom.predicate == p for e, _ in effects):
            _bind(bound, p, other, action)
    extras: list[tuple[str, str]] = []
    taken = {p.name for p in action.parameters}
    for p in pattern:
        if p not in bound:
            bound[p] = _extra(domain, p, local, extras, taken)
        state[p] = bound[p]
    for lit, other in effects:
        if not lit.positive and lit.atom.predicate in state:
            del state[lit.atom.predicate]
            deleted.append((lit.atom.predicate, other))
    gone = {d for d, _ in deleted}
    for lit, other in effects:
        p = lit.atom.predicate
        if lit.positive and (p not in state or p in gone):
            if p in {a for a, _ in added}:
                raise PlanningError(f"{_WHY}: action {action.name} makes the member's {p} "
                                    "true for two objects")
            state[p] = other
            added.append((p, other))
    target = tuple(sorted(state))
    return Variant(action.name, action.name, member, pattern, target,
                   _args(pattern, bound), _args(target, state), tuple(extras),
                   tuple(sorted(added, key=str)), tuple(sorted(deleted, key=str)))


def _bind(bound: dict[str, str | None], predicate: str, other: str | None,
          action: Action) -> None:
    if predicate in bound and bound[predicate] != other:
        raise PlanningError(f"{_WHY}: action {action.name} names two objects for the "
                            f"member's {predicate}")
    bound[predicate] = other


def _extra(domain: Domain, predicate: str, local: dict[str, int],
           extras: list[tuple[str, str]], taken: set[str]) -> str | None:
    params = domain.predicate(predicate).params
    if len(params) == 1:
        return None
    name, n = f"other-{len(extras) + 1}", len(extras) + 1
    while name in taken:
        n += 1
        name = f"other-{n}"
    taken.add(name)
    extras.append((name, params[1 - local[predicate]]))
    return name


def _args(pattern: Pattern, params: dict[str, str | None]) -> tuple[str, ...]:
    return tuple(a for p in pattern if (a := params[p]) is not None)
