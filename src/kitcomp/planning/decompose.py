"""Per-kit planning: a goal made of independent parts, planned one part after the other.

**Detection.** The goal splits when there is a type whose objects tie its conditions: every goal
condition (literal or comparison) names exactly one object of that type, so no condition ties two
of them. For kitting that is the kit: `(kit-location-lbwk kit_1 finished_kit_receiver)` and
`(= (quantity-kit kit_1 part_a_tray) (capacity-kit kit_1 part_a_tray))` name kit_1 and no other
kit. It is found from the goal's atoms and numeric conditions alone (among the types of the
objects the goal names, the one giving the most groups, then the most specific), never from
names. Groups are planned in the natural order of their key objects (kit_2 before kit_10).

**Sub-problems.** The state after one group's sub-plan is the init of the next one's
sub-problem, which keeps only the objects that group can touch: its key object, the objects the
initial state ties to it and to no other key (its kit tray), and the objects tied to no key or to
every key (robot, end effectors, parts trays, boxes, part tokens); facts over any other object
are left out. A sub-plan uses only kept objects, so it applies to the whole state just as it did
to the sub-problem's.

**Reuse.** Kits of the same design from the same state shape have the same sub-problem up to
renaming: the key object and the objects tied to it only are renamed to placeholders, and the
shape is the renamed facts and values of those objects, the facts of the shared objects and the
renamed sub-goal (shared numeric values, such as how many parts a tray still holds, are not part
of the shape). A sub-plan found for one shape is renamed for the next group of that shape and
simulated on that group's sub-problem before it is used. Failing that, the previous group's
sub-plan is tried with the interchangeable objects it used replaced by ones still untouched
(kitcomp.planning.narrowing.Substitutes: the faithful problem's next kit takes the next parts of
each tray), simulated the same way; if neither reaches the sub-goal there, the sub-problem is
planned.

The state is kept in buckets, one per set of key objects a fact may be seen by, so a group's
view of the state is built and written back in time proportional to its own size, and a group
whose sub-plan is reused costs no more than that. Only a group that is planned scans every
object (the shared ones, such as the parts in the parts trays, belong to its sub-problem).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from kitcomp.model import (
    Atom,
    Compiled,
    Condition,
    FunctionTerm,
    KittingObject,
    Literal,
    NumericEffect,
    PlanStep,
    Problem,
    Status,
)
from kitcomp.model.kitting import natural_key
from kitcomp.model.numbers import Number
from kitcomp.model.semantics import Followed, Semantics, follow, ground_atom, ground_condition
from kitcomp.model.state import State
from kitcomp.planning.narrowing import Substitutes
from kitcomp.progress import Progress, silent

#: Plans a sub-problem: status, steps (ontology names), message.
Solver = Callable[[Compiled], tuple[Status, Sequence[PlanStep], str]]
_Scope = frozenset[str]
_FAILED = {"unsolvable": "has no plan", "timeout": "was not solved in time", "error": "failed"}
_ALL: _Scope = frozenset({"*"})


def _objects(c: Condition) -> set[str]:
    if isinstance(c, Literal):
        return set(c.atom.args)
    return {a for t in c.terms() for a in t.args}


@dataclass(frozen=True)
class Split:
    """The goal's independent parts: per key object (a kit), its goal conditions."""

    key_type: str
    groups: tuple[tuple[str, tuple[Condition, ...]], ...]

    @property
    def keys(self) -> tuple[str, ...]:
        """The key objects, in planning order."""
        return tuple(k for k, _ in self.groups)


def split_goal(model: Compiled) -> Split | None:
    """The goal's parts per key object, or None when no type ties every condition to exactly
    one object (a condition relating two kits, a flag) or there is only one part."""
    domain, problem = model.domain, model.problem
    types = problem.type_map()
    named = {o for c in problem.goal for o in _objects(c)}
    candidates = sorted({a for o in named for a in domain.ancestors(types[o])})
    best: tuple[tuple[int, int, str], Split] | None = None
    for key_type in candidates:
        groups: dict[str, list[Condition]] = defaultdict(list)
        for c in problem.goal:
            keys = {o for o in _objects(c) if domain.is_subtype(types[o], key_type)}
            if len(keys) != 1:
                break
            groups[keys.pop()].append(c)
        else:
            if len(groups) < 2:
                continue
            rank = (len(groups), len(domain.ancestors(key_type)), key_type)
            if best is None or rank[:2] > best[0][:2]:
                ordered = tuple((k, tuple(groups[k])) for k in sorted(groups, key=natural_key))
                best = (rank, Split(key_type, ordered))
    return best[1] if best is not None else None


def shared_condition(model: Compiled, split: Split) -> str:
    """Why planning `split` kit by kit is not sound: a goal condition of one key that names a
    fact or value no key names and some action changes (another key's steps may change it
    after the key's sub-plan reached it); '' when there is none."""
    changed = {(e.term.function if isinstance(e, NumericEffect) else e.atom.predicate)
               for a in model.domain.actions for e in a.effect}
    keys = set(split.keys)
    for key, goal in split.groups:
        for c in goal:
            named = [(c.atom.text(), c.atom.predicate, c.atom.args)] if isinstance(c, Literal) \
                else [(t.text(), t.function, t.args) for t in c.terms()]
            for text, name, args in named:
                if name in changed and not keys & set(args):
                    return (f"goal condition {c.text()} of {key} names {text}, which the "
                            f"steps of other {split.key_type} objects may change")
    return ""


# ---------------------------------------------------------------------------------------------
# scopes and the bucketed state


class _Scopes:
    """Which groups may see each object, and so each fact."""

    def __init__(self, model: Compiled, split: Split) -> None:
        domain, problem = model.domain, model.problem
        self.keys = {o.name for o in problem.objects
                     if domain.is_subtype(o.type, split.key_type)}
        goal_keys = set(split.keys)
        tied: dict[str, set[str]] = defaultdict(set)
        items: list[tuple[str, ...]] = [a.args for a in problem.init]
        items += [t.args for t, _ in problem.values]
        for args in items:
            ks = {a for a in args if a in self.keys}
            for a in args:
                if a not in self.keys:
                    tied[a] |= ks
        self.object_scope: dict[str, _Scope] = {}
        for o in problem.objects:
            if o.name in self.keys:
                self.object_scope[o.name] = frozenset({o.name})
            elif not tied[o.name] or goal_keys <= tied[o.name]:
                self.object_scope[o.name] = _ALL
            else:
                self.object_scope[o.name] = frozenset(tied[o.name] & goal_keys)
        partial = {s for s in self.object_scope.values() if s is not _ALL and len(s) > 1}
        self.scopes_of: dict[str, list[_Scope]] = {
            k: [_ALL, frozenset({k}), *sorted((s for s in partial if k in s), key=sorted)]
            for k in split.keys}
        self.own: dict[str, list[KittingObject]] = defaultdict(list)  # objects only k sees
        for o in problem.objects:
            scope = self.object_scope[o.name]
            if scope is not _ALL and len(scope) == 1 and o.name not in self.keys:
                self.own[next(iter(scope))].append(o)

    def seen(self, key: str, objects: Iterable[KittingObject]) -> list[KittingObject]:
        """The objects group `key` sees, in the problem's order."""
        return [o for o in objects
                if self.object_scope[o.name] is _ALL or key in self.object_scope[o.name]]

    def of(self, args: Iterable[str]) -> _Scope | None:
        """The groups that see a fact over `args` (`_ALL`: every group), or None: no group."""
        scope = _ALL
        for a in args:
            s = self.object_scope[a]
            if s is _ALL:
                continue
            scope = s if scope is _ALL else scope & s
            if not scope:
                return None
        return scope


class _Buckets:
    """The whole state, its facts grouped by the groups that see them."""

    def __init__(self, problem: Problem, scopes: _Scopes) -> None:
        self.scopes = scopes
        self.atoms: dict[_Scope, set[Atom]] = defaultdict(set)
        self.values: dict[_Scope, dict[FunctionTerm, Number]] = defaultdict(dict)
        self._file(problem.init, problem.values)

    def _file(self, atoms: Iterable[Atom], values: Iterable[tuple[FunctionTerm, Number]]) -> None:
        for atom in atoms:
            scope = self.scopes.of(atom.args)
            if scope is not None:
                self.atoms[scope].add(atom)
        for term, value in values:
            scope = self.scopes.of(term.args)
            if scope is not None:
                self.values[scope][term] = value

    def view(self, key: str) -> State:
        """The facts group `key` sees, as a state of their own."""
        atoms: set[Atom] = set()
        values: dict[FunctionTerm, Number] = {}
        for scope in self.scopes.scopes_of[key]:
            atoms |= self.atoms.get(scope, set())
            values.update(self.values.get(scope, {}))
        return State(atoms, values)

    def put_back(self, key: str, state: State) -> None:
        """Replace what group `key` sees by `state` (its view after its sub-plan)."""
        for scope in self.scopes.scopes_of[key]:
            self.atoms.pop(scope, None)
            self.values.pop(scope, None)
        self._file(state.atoms, state.values.items())


# ---------------------------------------------------------------------------------------------
# sub-problems, shapes and reuse


def _own(key: str, scopes: _Scopes, model: Compiled) -> _Renaming:
    """Placeholder names for the key and the objects tied to it only."""
    own = sorted(scopes.own[key], key=lambda o: (o.type, natural_key(o.name)))
    return _Renaming({key: "#0", **{o.name: f"#{i}" for i, o in enumerate(own, start=1)}})


class _Renaming(dict[str, str]):
    """Names to rename, every other name kept (a binding for kitcomp.model.semantics)."""

    def __missing__(self, name: str) -> str:
        return name


def _rename_args(args: tuple[str, ...], names: _Renaming) -> tuple[str, ...]:
    return tuple(names[a] for a in args)


def _shape(view: State, own: _Renaming, goal: Sequence[Condition],
           scopes: _Scopes) -> tuple[object, ...]:
    atoms = frozenset(ground_atom(a, own) for a in view.atoms)
    values = frozenset((FunctionTerm(t.function, _rename_args(t.args, own)), v)
                       for t, v in view.values.items() if scopes.of(t.args) is not _ALL)
    return atoms, values, tuple(ground_condition(c, own) for c in goal)


def _renamed(steps: Sequence[PlanStep], names: _Renaming) -> tuple[PlanStep, ...] | None:
    """`steps` with every placeholder replaced by its object; None if one has none."""
    out = []
    for s in steps:
        args = _rename_args(s.args, names)
        if any(a.startswith("#") for a in args):
            return None
        out.append(PlanStep(s.action, args))
    return tuple(out)


def sub_model(model: Compiled, view: State, goal: Sequence[Condition],
              objects: Sequence[KittingObject]) -> Compiled:
    """The sub-problem: `objects`, the facts of `view`, the sub-goal."""
    problem = Problem(model.problem.name, model.problem.domain_name, tuple(objects),
                      tuple(sorted(view.atoms)), tuple(sorted(view.values.items())),
                      tuple(goal))
    return Compiled(model.domain, problem)


@dataclass(frozen=True)
class PerKit:
    """The outcome of per-kit planning."""

    status: Status
    steps: tuple[PlanStep, ...]
    message: str
    planned: int            # sub-problems given to the planner
    reused: int             # sub-plans reused by renaming
    failed: str = ""        # the key object whose sub-problem failed


def plan_per_kit(model: Compiled, split: Split, solve: Solver,
                 progress: Progress = silent) -> PerKit:
    """Plan the groups of `split` one after the other (see the module's docstring)."""
    scopes = _Scopes(model, split)
    buckets = _Buckets(model.problem, scopes)
    semantics = Semantics.of(model)
    cache: dict[tuple[object, ...], tuple[PlanStep, ...]] = {}
    substitutes = Substitutes(model)
    previous: tuple[PlanStep, ...] = ()   # the last sub-plan, its key's objects as placeholders
    steps: list[PlanStep] = []
    planned = reused = 0
    total = len(split.groups)
    for i, (key, goal) in enumerate(split.groups, start=1):
        progress(f"planning {key}", i - 1, total)  # the kit's name: "planning kit_3 (2/20)"
        view = buckets.view(key)
        own = _own(key, scopes, model)
        mine = _Renaming({p: n for n, p in own.items()})
        shape = _shape(view, own, goal, scopes)
        cached = cache.get(shape)
        trial = _trial(model, view, None if cached is None else _renamed(cached, mine),
                       goal, semantics)
        if trial is None and previous and (last := _renamed(previous, mine)) is not None:
            trial = _trial(model, view, substitutes(last, view.atoms), goal, semantics)
        solved_here = trial is None
        if trial is not None:
            reused += 1
        else:
            status, found, message = solve(sub_model(model, view, goal,
                                                     scopes.seen(key, model.problem.objects)))
            planned += 1
            if status != "solved":
                return PerKit(status, (), f"the sub-problem of {key} ({i} of {total}) "
                              f"{_FAILED[status]}: {message}", planned, reused, key)
            trial = _trial(model, view, tuple(found), goal, semantics)
            if trial is None:
                return PerKit("error", (), f"the plan of {key}'s sub-problem ({i} of {total}) "
                              "does not reach its sub-goal", planned, reused, key)
        sub_steps, followed = trial
        previous = tuple(PlanStep(s.action, _rename_args(s.args, own)) for s in sub_steps)
        if solved_here:
            cache[shape] = previous
        buckets.put_back(key, followed.state)
        steps.extend(sub_steps)
    progress(f"planned {total} sub-problems, one per {split.key_type}", total, total)
    return PerKit("solved", tuple(steps), f"{total} {split.key_type} sub-problems, {planned} "
                  f"planned, {reused} reused by renaming", planned, reused)


def _trial(model: Compiled, view: State, steps: tuple[PlanStep, ...] | None,
           goal: Sequence[Condition], semantics: Semantics
           ) -> tuple[tuple[PlanStep, ...], Followed] | None:
    """`steps` followed from `view`, when every one applies and they reach the sub-goal (a
    sub-plan reused by renaming is simulated so before it is used); else None. `view` is a
    state, so a trial that fails leaves nothing to undo."""
    if steps is None:
        return None
    followed = follow(model, steps, view, goal, semantics)
    return (steps, followed) if followed.reached else None
