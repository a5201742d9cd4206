"""Small random planning models and a breadth-first search that decides them, for checking that
kitcomp.planning.reasons never finds a reason where a plan exists."""

from __future__ import annotations

import itertools
import random
from collections import deque
from collections.abc import Iterator

from kitcomp.model import (
    Action,
    Atom,
    Comparison,
    Compiled,
    Domain,
    FunctionDef,
    FunctionTerm,
    KittingClass,
    KittingObject,
    Literal,
    NumericEffect,
    Parameter,
    PlanStep,
    PredicateDef,
    Problem,
)
from kitcomp.model.semantics import GroundStep, Semantics
from kitcomp.model.soap import condition_key, effect_key
from kitcomp.model.state import State

THING = "Thing"
PREDICATES = (PredicateDef("done", ()), PredicateDef("free", (THING,)),
              PredicateDef("held", (THING,)), PredicateDef("link", (THING, THING)),
              PredicateDef("ready", (THING,)))
FUNCTIONS = (FunctionDef("cap", (THING,)), FunctionDef("count", ()),
             FunctionDef("level", (THING,)))
OBJECTS = ("o1", "o2", "o3")
PARAMS = ("a", "b")


def _atom(rng: random.Random, params: tuple[str, ...]) -> Atom:
    p = rng.choice(PREDICATES)
    return Atom(p.name, tuple(rng.choice(params) for _ in p.params))


def _term(rng: random.Random, params: tuple[str, ...], changing: bool) -> FunctionTerm:
    f = rng.choice([f for f in FUNCTIONS if (f.name != "cap") == changing])
    return FunctionTerm(f.name, tuple(rng.choice(params) for _ in f.params))


def _action(rng: random.Random, name: str) -> Action:
    params = PARAMS[:rng.randint(1, 2)]
    pre: dict[Atom, bool] = {}
    for _ in range(rng.randint(1, 3)):
        pre.setdefault(_atom(rng, params), rng.random() < 0.8)
    conditions: list[Literal | Comparison] = [Literal(a, v) for a, v in pre.items()]
    if rng.random() < 0.4:
        right: FunctionTerm | float = (_term(rng, params, False) if rng.random() < 0.5
                                       else float(rng.randint(0, 3)))
        conditions.append(Comparison(rng.choice(("<", "<=", ">=", "=")),
                                     _term(rng, params, True), right))
    effects: dict[Atom, bool] = {}
    for atom, positive in pre.items():  # steps often use up what they need
        if positive and rng.random() < 0.5:
            effects[atom] = False
    for _ in range(rng.randint(1, 2)):
        effects.setdefault(_atom(rng, params), rng.random() < 0.7)
    items: list[Literal | NumericEffect] = [Literal(a, v) for a, v in effects.items()]
    if rng.random() < 0.6:
        update = rng.choice(("increase", "increase", "decrease", "assign"))
        items.append(NumericEffect(update, _term(rng, params, True), float(rng.randint(1, 2))))
    return Action(name, tuple(Parameter(p, THING) for p in params),
                  tuple(sorted(conditions, key=condition_key)),
                  tuple(sorted(items, key=effect_key)))


def _counting(rng: random.Random) -> list[Action]:
    """A take step that may use up (free ?a) and a put step that may use up (held ?a) and
    raise a level or the count: a supply the counting bounds look at, with random twists."""
    a, b = Parameter("a", THING), Parameter("b", THING)
    free, held = Atom("free", ("a",)), Atom("held", ("a",))
    take_effects: list[Literal | NumericEffect] = [Literal(held)]
    if rng.random() < 0.85:
        take_effects.append(Literal(free, False))
    put_effects: list[Literal | NumericEffect] = [
        NumericEffect("increase", rng.choice((FunctionTerm("level", ("b",)),
                                              FunctionTerm("count", ()))),
                      float(rng.choice((1, 1, 2))))]
    if rng.random() < 0.85:
        put_effects.append(Literal(held, False))
    if rng.random() < 0.2:
        put_effects.append(Literal(free))  # gives the supply back: no bound
    put_pre: list[Literal | Comparison] = [Literal(held)]
    if rng.random() < 0.5:
        put_pre.append(Literal(Atom("link", ("a", "b"))))
    return [Action("put", (a, b), tuple(sorted(put_pre, key=condition_key)),
                   tuple(sorted(put_effects, key=effect_key))),
            Action("take", (a,), (Literal(free),), tuple(sorted(take_effects, key=effect_key)))]


def random_model(seed: int, counting: bool = False) -> Compiled:
    """A model of 2 to 4 actions over three objects, with a random init and goal (`counting`:
    with a take and a put step that use up a supply)."""
    rng = random.Random(seed)
    actions = tuple(sorted([*(_action(rng, f"act{i}") for i in range(rng.randint(
        0 if counting else 2, 2 if counting else 4))), *(_counting(rng) if counting else [])],
        key=lambda act: act.name))
    domain = Domain("random", (KittingClass(THING, "t"),), PREDICATES, FUNCTIONS, actions)
    ground = [Atom(p.name, args) for p in PREDICATES
              for args in itertools.product(OBJECTS, repeat=len(p.params))]
    init = tuple(sorted(a for a in ground if rng.random() < 0.3))
    values = {FunctionTerm("count", ()): 0.0}
    for o in OBJECTS:
        values[FunctionTerm("cap", (o,))] = float(rng.randint(0, 3))
        if rng.random() < 0.9:
            values[FunctionTerm("level", (o,))] = float(rng.randint(0, 1))
    added = [Atom(e.atom.predicate, tuple(rng.choice(OBJECTS) for _ in e.atom.args))
             for a in actions for e in a.effect if isinstance(e, Literal) and e.positive]
    goal: list[Literal | Comparison] = []
    if counting:  # one or two levels (sharing the supply), or the count
        levels = rng.sample(OBJECTS, rng.randint(1, 2))
        terms = ([FunctionTerm("count", ())] if rng.random() < 0.3 else
                 [FunctionTerm("level", (o,)) for o in levels])
        goal += [Comparison(rng.choice(("=", ">=")), t, float(rng.randint(0, 3))) for t in terms]
    if rng.random() < (0.3 if counting else 0.7):
        goal.append(Literal(rng.choice(added if added and rng.random() < 0.7 else ground)))
    if not goal or (not counting and rng.random() < 0.6):
        o = rng.choice(OBJECTS)
        goal.append(Comparison(rng.choice(("=", ">=", "<=")), FunctionTerm("level", (o,)),
                               FunctionTerm("cap", (o,)) if rng.random() < 0.5
                               else float(rng.randint(0, 4))))
    if not counting and rng.random() < 0.3:
        goal.append(Comparison(">=", FunctionTerm("count", ()), float(rng.randint(1, 3))))
    problem = Problem("p", "random", tuple(KittingObject(o, THING, o) for o in OBJECTS), init,
                      tuple(sorted(values.items())), tuple(sorted(set(goal), key=condition_key)))
    return Compiled(domain, problem)


def supply_model(starts: dict[str, float], goal: list[Comparison]) -> Compiled:
    """Every object free once; take uses up (free ?a) and gives (held ?a); put uses up
    (held ?a) and raises (level ?b) by 1: the levels rise by 3 in all, at most."""
    a, b = Parameter("a", THING), Parameter("b", THING)
    free, held = Atom("free", ("a",)), Atom("held", ("a",))
    actions = (Action("put", (a, b), (Literal(held),),
                      (Literal(held, False), NumericEffect("increase",
                                                           FunctionTerm("level", ("b",)), 1.0))),
               Action("take", (a,), (Literal(free),), (Literal(free, False), Literal(held))))
    domain = Domain("supply", (KittingClass(THING, "t"),), PREDICATES, FUNCTIONS, actions)
    values = {FunctionTerm("level", (o,)): starts.get(o, 0.0) for o in OBJECTS}
    problem = Problem("p", "supply", tuple(KittingObject(o, THING, o) for o in OBJECTS),
                      tuple(Atom("free", (o,)) for o in OBJECTS), tuple(sorted(values.items())),
                      tuple(sorted(goal, key=condition_key)))
    return Compiled(domain, problem)


def _steps(model: Compiled) -> Iterator[GroundStep]:
    for action in model.domain.actions:
        for args in itertools.product(OBJECTS, repeat=len(action.parameters)):
            yield GroundStep(PlanStep(action.name, args), action)


def _reached(model: Compiled, state: State) -> bool:
    return not state.unmet(model.problem.goal)


def solvable(model: Compiled, depth: int = 8, limit: int = 20_000) -> bool | None:
    """True when a plan of at most `depth` steps exists, False when every reachable state was
    seen and none reaches the goal, None when the search stopped before knowing."""
    start = State.initial(model.problem)
    key = (frozenset(start.atoms), tuple(sorted(start.values.items())))
    queue = deque([(start, 0)])
    seen = {key}
    steps = list(_steps(model))
    semantics = Semantics(model.domain)
    cut = False
    while queue:
        state, d = queue.popleft()
        if _reached(model, state):
            return True
        if d == depth:
            cut = True
            continue
        for g in steps:
            if not semantics.applies(state, g):
                continue
            child = semantics.successor(state, g)
            key = (frozenset(child.atoms), tuple(sorted(child.values.items())))
            if key not in seen:
                if len(seen) >= limit:
                    return None
                seen.add(key)
                queue.append((child, d + 1))
    return None if cut else False
