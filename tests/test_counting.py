"""Counting that is sound by construction (kitcomp.planning.counting, kitcomp.planning.lifted):
any class, flags that tell members apart, every lifted plan bindable."""

from __future__ import annotations

import itertools
import random
from dataclasses import replace
from pathlib import Path

import pytest
from benchmarks.inspection import INSPECT, with_inspection

import kitcomp
from kitcomp.model import Action, Atom, Compiled, Literal, Parameter, PlanStep, PredicateDef
from kitcomp.model.semantics import GroundStep, Semantics, follow
from kitcomp.model.soap import condition_key, effect_key
from kitcomp.model.state import State
from kitcomp.planning import plan, validate
from kitcomp.planning.lifted import abstraction, bind
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import EXAMPLE, needs_java


@pytest.fixture(scope="module")
def a2b2c1() -> Compiled:
    return kitcomp.load(EXAMPLE)


@pytest.fixture(scope="module")
def three_cell(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cells") / "three"
    write_cell(spec_for(2, 4, 3), out)           # 3 kits of 2 + 2 parts
    return out


@pytest.fixture(scope="module")
def three(three_cell: Path) -> Compiled:
    return kitcomp.load(three_cell)


def _renamed(model: Compiled, old: str, new: str) -> Compiled:
    """`model` with class `old` called `new` (a domain of its own, not kitting's Part)."""
    def rename(t: str) -> str:
        return new if t == old else t

    domain, problem = model.domain, model.problem
    types = tuple(sorted((replace(t, name=rename(t.name), parent=t.parent and rename(t.parent))
                          for t in domain.types), key=lambda t: t.name))
    return Compiled(replace(
        domain, types=types,
        predicates=tuple(replace(p, params=tuple(map(rename, p.params)))
                         for p in domain.predicates),
        actions=tuple(replace(a, parameters=tuple(replace(p, type=rename(p.type))
                                                   for p in a.parameters))
                      for a in domain.actions)),
        replace(problem, objects=tuple(replace(o, type=rename(o.type))
                                       for o in problem.objects)))


def test_the_counted_class_is_found_from_the_domain(a2b2c1: Compiled) -> None:
    ab = abstraction(a2b2c1)
    assert ab.member_class == "Part"
    assert sorted(ab.groups) == ["part_a_1", "part_b_1", "part_c_1"]
    assert set(ab.local) == {"found-part", "part-location-kit", "part-location-partstray",
                             "part-location-robot", "robot-holds-part"}
    widgets = abstraction(_renamed(a2b2c1, "Part", "Widget"))
    assert widgets.member_class == "Widget"
    assert widgets.groups == ab.groups


def test_one_part_of_each_kind_is_counted_one_by_one(a2b2c1: Compiled) -> None:
    """Nothing interchangeable: every group is one part, and binding gives each step its part."""
    ab = abstraction(a2b2c1)
    extra = {m for members in ab.groups.values() for m in members[1:]}
    problem = a2b2c1.problem
    model = replace(a2b2c1, problem=replace(
        problem, objects=tuple(o for o in problem.objects if o.name not in extra),
        init=tuple(a for a in problem.init if not extra.intersection(a.args))))
    single = abstraction(model)
    assert single.member_class == "Part"
    assert all(len(m) == 1 for m in single.groups.values())
    walked = _walk(single.lifted, random.Random(1), 40)
    assert follow(model, bind(single, walked)).refusal is None


@needs_java
def test_a_class_of_its_own_is_counted_and_planned_per_kit(three: Compiled) -> None:
    model = _renamed(three, "Part", "Workpiece")
    result = plan(model, timeout=120)
    assert result.solved, result.message
    assert result.strategy == "per-kit"
    assert "(lifted: 12 parts in 2 groups)" in result.configuration
    assert validate(model, result.steps) is None


# --------------------------------------------------------------------------------------------
# flags and guards: every lifted plan binds


def _flagged(model: Compiled, rng: random.Random) -> Compiled:
    """`model` with 1-3 flags over parts, actions that set or clear them (guarded by other
    flags, the part in its tray or in the robot) and guards on the part actions."""
    domain = model.domain
    flags = [f"flag-{k}" for k in range(rng.randint(1, 3))]
    actions = list(domain.actions)
    where = [Literal(Atom("part-location-partstray", ("part", "partstray"))),
             Literal(Atom("part-location-robot", ("part", "robot")))]
    for k, flag in enumerate(flags):
        for sets in (True, False) if rng.random() < 0.5 else (True,):
            guard = [rng.choice(where)]
            guard += [Literal(Atom(g, ("part",)), rng.random() < 0.6)
                      for g in flags if g != flag and rng.random() < 0.4]
            effect = [Literal(Atom(flag, ("part",)), sets)]
            actions.append(Action(
                f"{'set' if sets else 'clear'}-{k}", (Parameter("robot", "Robot"),
                                                      Parameter("part", "Part"),
                                                      Parameter("partstray", "PartsTray")),
                tuple(sorted(set(guard), key=condition_key)),
                tuple(sorted(effect, key=effect_key))))
    guarded = {"put-part", "take-part", "look-for-part"}
    out = []
    for a in actions:
        if a.name in guarded:
            extra = [Literal(Atom(f, ("part",)), rng.random() < 0.7) for f in flags
                     if rng.random() < 0.5]
            a = replace(a, precondition=tuple(sorted({*a.precondition, *extra},
                                                     key=condition_key)))
        out.append(a)
    predicates = [*domain.predicates, *(PredicateDef(f, ("Part",)) for f in flags)]
    return Compiled(replace(domain, predicates=tuple(sorted(predicates, key=lambda p: p.name)),
                            actions=tuple(sorted(out, key=lambda a: a.name))), model.problem)


def _applicable(model: Compiled, state: State) -> list[PlanStep]:
    semantics = Semantics.of(model)
    objects = model.problem.objects
    out = []
    for a in model.domain.actions:
        choices = [[o.name for o in objects if model.domain.is_subtype(o.type, p.type)]
                   for p in a.parameters]
        for args in itertools.product(*choices):
            g = semantics.ground(PlanStep(a.name, args))
            if isinstance(g, GroundStep) and semantics.applies(state, g):
                out.append(g.step)
    return out


def _walk(model: Compiled, rng: random.Random, steps: int) -> list[PlanStep]:
    """A random applicable step sequence of `model` (stops where nothing applies)."""
    semantics = Semantics.of(model)
    state, walked = State.initial(model.problem), []
    for _ in range(steps):
        choices = _applicable(model, state)
        if not choices:
            break
        step = rng.choice(choices)
        after = semantics.step(state, step)
        assert isinstance(after, State)
        state = after
        walked.append(step)
    return walked


@pytest.mark.parametrize("seed", range(12))
def test_every_lifted_step_sequence_binds(a2b2c1: Compiled, seed: int) -> None:
    """Random flags and guards; random walks through the counted model: each binds to
    concrete parts, and the bound steps apply one after the other in the faithful problem."""
    rng = random.Random(seed)
    model = _flagged(a2b2c1, rng)
    ab = abstraction(model)
    for _ in range(3):
        walked = _walk(ab.lifted, rng, 60)
        bound = bind(ab, walked)
        followed = follow(model, bound)
        assert followed.refusal is None, followed.refusal.text()
        assert followed.done == len(walked) == len(bound)


@needs_java
@pytest.mark.parametrize("seed", range(6))
def test_lifted_plans_of_flagged_domains_bind_and_validate(a2b2c1: Compiled, seed: int) -> None:
    """The planner's plans of the counted model (planned as it is, no fallback) bind and
    validate against the faithful problem."""
    rng = random.Random(100 + seed)
    model = _flagged(a2b2c1, rng)
    ab = abstraction(model)
    result = plan(ab.lifted, formulation="faithful", strategy="whole", timeout=30)
    assert result.status in ("solved", "unsolvable"), result.message
    if result.solved:
        assert validate(model, bind(ab, result.steps)) is None


@needs_java
def test_inspection_is_counted_and_binds(three_cell: Path) -> None:
    model = with_inspection(three_cell)          # the shipped inspection.owl on a new order
    result = plan(model, formulation="lifted", timeout=60)
    assert result.solved, result.message
    assert result.strategy == "per-kit"
    assert "(lifted: 12 parts in 2 groups)" in result.configuration   # counted, and bound
    assert ";" not in result.message                                   # no fallback
    inspected = [s.args[1] for s in result.steps if s.action == INSPECT]
    put = [s.args[1] for s in result.steps if s.action == "put-part"]
    assert sorted(inspected) == sorted(put)
    assert validate(model, result.steps) is None
