"""The one step semantics (kitcomp.model.semantics) against kitcomp's validator
(kitcomp.planning.validate), which is written apart from it on purpose: on every example cell,
on random plans (random walks of applicable steps) and on those plans broken at random, the two
agree on valid or invalid, on the failing step and on why it fails."""

from __future__ import annotations

import itertools
import random
import re
from collections.abc import Callable, Iterator
from dataclasses import replace
from functools import cache
from pathlib import Path

import pytest

import kitcomp
from kitcomp.model import Compiled, Literal, NumericEffect, PlanStep
from kitcomp.model.semantics import GroundStep, Refusal, Semantics, follow
from kitcomp.model.soap import Comparison, effect_key
from kitcomp.model.state import State
from kitcomp.pddl.read import read_pddl
from kitcomp.planning.lifted import abstraction
from kitcomp.planning.validate import check, read_back
from kitcomp.tools.generate import spec_for, write_cell
from tests.conftest import EXAMPLE

NIST = Path(__file__).resolve().parent / "data" / "nist"
WALKS = 12
#: The most argument tuples of one action tried per step of a walk.
TRIED = 400


def _generated() -> Compiled:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        write_cell(replace(spec_for(3, 3, 2), stock=4), Path(tmp) / "two_kits")
        return kitcomp.load(Path(tmp) / "two_kits")


def _undefined() -> Compiled:
    """The example with the count of part C's tray left undefined: take-part of a part C
    decreases an undefined value."""
    model = kitcomp.load(EXAMPLE)
    values = tuple((t, v) for t, v in model.problem.values
                   if not (t.function == "quantity-partstray" and "part_c_tray" in t.args))
    return Compiled(model.domain, replace(model.problem, values=values))


def _conflict() -> Compiled:
    """The example with put-part also assigning the kit's count: its effects conflict."""
    model = kitcomp.load(EXAMPLE)
    put = model.domain.action("put-part")
    increase = next(e for e in put.effect if isinstance(e, NumericEffect))
    effect = tuple(sorted((*put.effect, NumericEffect("assign", increase.term, 0)),
                          key=effect_key))
    actions = tuple(replace(a, effect=effect) if a is put else a for a in model.domain.actions)
    return Compiled(replace(model.domain, actions=actions), model.problem)


def _deleted_and_added() -> Compiled:
    """The example with put-part also deleting what it adds (robot-empty): it stays true."""
    model = kitcomp.load(EXAMPLE)
    put = model.domain.action("put-part")
    added = next(e for e in put.effect if isinstance(e, Literal) and e.positive
                 and e.atom.predicate == "robot-empty")
    effect = tuple(sorted((*put.effect, Literal(added.atom, False)), key=effect_key))
    actions = tuple(replace(a, effect=effect) if a is put else a for a in model.domain.actions)
    return Compiled(replace(model.domain, actions=actions), model.problem)


CELLS: dict[str, Callable[[], Compiled]] = {
    "a2b2c1, an atom deleted and added": _deleted_and_added,
    "a2b2c1, a value undefined": _undefined,
    "a2b2c1, conflicting effects": _conflict,
    "a2b2c1": lambda: kitcomp.load(EXAMPLE),
    "a2b2c1 XML": lambda: kitcomp.load(init=EXAMPLE / "xml" / "init.xml",
                                       goal=EXAMPLE / "xml" / "goal.xml"),
    "a2b2c1 lifted": lambda: abstraction(kitcomp.load(EXAMPLE)).lifted,
    "two kits": _generated,
    "NIST a2b2c1": lambda: kitcomp.load(init=NIST / "kittingInstancesInit1.owl",
                                        goal=NIST / "kittingInstancesGoal1.owl",
                                        ontologies=[NIST / "soapInstances.owl"]),
}


@cache
def _cell(name: str) -> Compiled:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return CELLS[name]()


def _nist_pddl() -> Compiled:
    return read_pddl((NIST / "domain-fluents.pddl").read_text(encoding="utf-8"),
                     (NIST / "problem-fluents-a2b2c1.pddl").read_text(encoding="utf-8"))


# ------------------------------------------------------------------------- the two verdicts

#: The validator's words for each refusal.
_WORDS = {
    Refusal.UNKNOWN_ACTION: "the domain has no action",
    Refusal.ARITY: "arguments, not",
    Refusal.UNKNOWN_OBJECT: "the problem has no object",
    Refusal.WRONG_TYPE: ", of type ",
    Refusal.PRECONDITION: "precondition ",
    Refusal.UNDEFINED_VALUE: "changes an undefined value",
    Refusal.CONFLICT: "conflicting effects",
}
_STEP = re.compile(r"step (\d+) \(")


_READ: dict[int, tuple[Compiled, Compiled]] = {}


def _read_back(model: Compiled) -> Compiled:
    """The validator's reading of the PDDL kitcomp writes for `model` (read once per cell: a
    model that differs only by its goal shares its cell's reading, the goal replaced)."""
    base = next((m for m in map(_cell, CELLS) if m.domain is model.domain
                 and m.problem.objects is model.problem.objects), model)
    if id(base) not in _READ:
        names, parsed = read_back(base)
        assert all(names.objects.pddl(o.name) == o.name for o in base.problem.objects)
        assert all(names.predicates.pddl(p.name) == p.name for p in base.domain.predicates)
        _READ[id(base)] = base, parsed  # the cells' names are PDDL names already
    parsed = _READ[id(base)][1]
    return Compiled(parsed.domain, replace(parsed.problem, goal=model.problem.goal))


def _validator(model: Compiled, steps: list[PlanStep], pddl: bool) -> tuple[int | None, str]:
    """The validator's verdict: the failing step (0: the goal; None: valid) and its words."""
    why = check(model if pddl else _read_back(model), steps)
    if why is None:
        return None, ""
    found = _STEP.match(why)
    return (int(found.group(1)) if found else 0), why


def _semantics(model: Compiled, steps: list[PlanStep]) -> tuple[int | None, Refusal | None,
                                                                 list[str]]:
    """The one semantics' verdict: the failing step (0: the goal; None: valid), the refusal,
    and the false conditions (of the step, or of the goal)."""
    followed = follow(model, steps)
    if followed.refusal is not None:
        r = followed.refusal
        return followed.done + 1, r.reason, [c.text() for c in r.conditions]
    if followed.unmet:
        return 0, None, [c.text() for c in followed.unmet]
    return None, None, []


def _agree(model: Compiled, steps: list[PlanStep], label: str, pddl: bool = False) -> None:
    step, why = _validator(model, steps, pddl)
    ours, reason, false = _semantics(model, steps)
    assert step == ours, f"{label}: validator {why!r}; semantics: step {ours} {reason} {false}"
    if reason is not None:
        assert _WORDS[reason] in why, f"{label}: {reason} but the validator says {why!r}"
    for condition in false:  # the same conditions fail (the validator's names in lower case)
        assert _bare(condition) in why.lower(), f"{label}: {condition} not in {why!r}"


def _bare(condition: str) -> str:
    """A condition's text without the values a comparison saw."""
    return condition.split(" [", 1)[0].lower()


# ----------------------------------------------------------------------------- random plans


def _pools(model: Compiled) -> dict[str, list[str]]:
    domain = model.domain
    return {t: sorted(o.name for o in model.problem.objects if domain.is_subtype(o.type, t))
            for t in {p.type for a in domain.actions for p in a.parameters}}


def _applicable(semantics: Semantics, state: State, pools: dict[str, list[str]],
                rng: random.Random) -> Iterator[GroundStep]:
    """Steps that apply in `state`, in a random order of actions (at most TRIED argument tuples
    of each action)."""
    actions = list(semantics.domain.actions)
    rng.shuffle(actions)
    for action in actions:
        choices = [pools[p.type] for p in action.parameters]
        total = 1
        for c in choices:
            total *= len(c)
        tuples: Iterator[tuple[str, ...]] = (
            itertools.product(*choices) if total <= TRIED else
            (tuple(rng.choice(c) for c in choices) for _ in range(TRIED)))
        for args in tuples:
            g = semantics.ground(PlanStep(action.name, args))
            if isinstance(g, GroundStep) and semantics.applies(state, g):
                yield g
                break


def random_walk(model: Compiled, length: int, rng: random.Random) -> list[PlanStep]:
    """A plan of up to `length` steps, each applicable where it is taken."""
    semantics, state = Semantics.of(model), State.initial(model.problem)
    pools, steps = _pools(model), []
    for _ in range(length):
        found = list(itertools.islice(_applicable(semantics, state, pools, rng), 3))
        if not found:
            break
        g = rng.choice(found)
        steps.append(g.step)
        state = semantics.successor(state, g)
    return steps


def corruptions(model: Compiled, steps: list[PlanStep], rng: random.Random
                ) -> Iterator[tuple[str, list[PlanStep]]]:
    """`steps` broken in random ways: a step dropped, doubled, two swapped, an argument changed
    to any object (of any type), an unknown object or action, an argument more or less, a step
    of a random action with random objects put in."""
    if not steps:
        return
    names = [o.name for o in model.problem.objects]
    actions = [a.name for a in model.domain.actions]
    i = rng.randrange(len(steps))
    s = steps[i]

    def instead(*new: PlanStep, start: int = i, stop: int = i + 1) -> list[PlanStep]:
        return [*steps[:start], *new, *steps[stop:]]

    yield f"drop {i + 1}", instead()
    yield f"double {i + 1}", instead(s, s)
    if len(steps) > 1:
        j = rng.randrange(len(steps) - 1)
        yield f"swap {j + 1}", instead(steps[j + 1], steps[j], start=j, stop=j + 2)
    if s.args:
        a = rng.randrange(len(s.args))
        for other in (rng.choice(names), "ghost_1"):
            args = (*s.args[:a], other, *s.args[a + 1:])
            yield f"argument {a + 1} of {i + 1} -> {other}", instead(PlanStep(s.action, args))
        yield f"one argument less at {i + 1}", instead(PlanStep(s.action, s.args[:-1]))
    yield f"one argument more at {i + 1}", instead(PlanStep(s.action,
                                                            (*s.args, rng.choice(names))))
    yield f"unknown action at {i + 1}", instead(PlanStep("fly", s.args))
    action = model.domain.action(rng.choice(actions))
    extra = PlanStep(action.name, tuple(rng.choice(names) for _ in action.parameters))
    yield f"random {extra.text()} at {i + 1}", instead(extra, s)
    yield from _again_for_another(model, steps, rng)


def _again_for_another(model: Compiled, steps: list[PlanStep], rng: random.Random
                       ) -> Iterator[tuple[str, list[PlanStep]]]:
    """A few steps done again right after themselves, for another object of the same type (one
    part more into a kit than it holds, say)."""
    for _ in range(4):
        i = rng.randrange(len(steps))
        segment = steps[i:i + 3]
        named = sorted({a for s in segment for a in s.args})
        old = rng.choice(named) if named else None
        if old is None:
            return
        kind = model.problem.object_type(old)
        others = [o.name for o in model.problem.objects if o.type == kind and o.name != old]
        if others:
            new = rng.choice(others)
            again = [PlanStep(s.action, tuple(new if a == old else a for a in s.args))
                     for s in segment]
            end = i + len(segment)
            yield f"steps {i + 1}-{end} again for {new}", [*steps[:end], *again, *steps[end:]]


# ------------------------------------------------------------------------------------- tests


def _reached(model: Compiled, steps: list[PlanStep], rng: random.Random) -> Compiled:
    """`model` with a goal that `steps` reach: a few facts and values of the state after them."""
    state = follow(model, steps).state
    atoms = sorted(state.atoms)
    goal: list[Literal | Comparison] = [Literal(a) for a in rng.sample(atoms, min(3, len(atoms)))]
    goal += [Comparison("=", t, v) for t, v in rng.sample(sorted(state.values.items()),
                                                           min(2, len(state.values)))]
    return Compiled(model.domain, replace(model.problem, goal=tuple(goal)))


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CELLS))
def test_the_empty_plan_and_random_walks_agree(name: str) -> None:
    """Each walk is judged against the cell's goal (which it seldom reaches) and against a goal
    it reaches (then valid for both); its corruptions against the second."""
    model = _cell(name)
    rng = random.Random(f"walks {name}")
    _agree(model, [], f"{name}: the empty plan")
    for walk in range(WALKS):
        steps = random_walk(model, rng.randrange(1, 40), rng)
        assert steps, f"{name}: no step applies in the init"
        _agree(model, steps, f"{name}: walk {walk}")
        reached = _reached(model, steps, rng)
        assert _semantics(reached, steps)[0] is None
        _agree(reached, steps, f"{name}: walk {walk}, its own goal")
        for label, broken in corruptions(model, steps, rng):
            _agree(reached, broken, f"{name}: walk {walk}, {label}")


def test_nists_hand_written_pddl_agrees_read_as_pddl() -> None:
    """NIST's problem leaves numeric values undefined: effects on them are refused by both."""
    model = _nist_pddl()
    rng = random.Random("nist pddl")
    for walk in range(WALKS):
        steps = random_walk(model, rng.randrange(1, 30), rng)
        _agree(model, steps, f"walk {walk}", pddl=True)
        for label, broken in corruptions(model, steps, rng):
            _agree(model, broken, f"walk {walk}, {label}", pddl=True)


SEED_CELLS = ["a2b2c1", "a2b2c1 XML", "a2b2c1, an atom deleted and added",
              "a2b2c1, a value undefined", "a2b2c1, conflicting effects"]


def _seed_plan() -> list[PlanStep]:
    """The seed's plan (Figure 3, all 25 steps)."""
    return [PlanStep(*_words(line)) for line in
            (EXAMPLE / "runs" / "part-dropped" / "plan.txt").read_text().splitlines()
            if line.strip()]


@pytest.mark.parametrize("name", SEED_CELLS)
def test_the_seeds_plan_step_after_step(name: str) -> None:
    """Every prefix of the seed's plan, and the plan with its last part left out, on the cells
    it is a plan for (and fails in, for those broken on purpose)."""
    model = _cell(name)
    plan = _seed_plan()
    for end in range(len(plan) + 1):
        _agree(model, plan[:end], f"{name}: the seed's plan to step {end}")
    last = max(i for i, s in enumerate(plan) if s.action == "put-part")
    _agree(model, plan[:last - 2] + plan[last + 1:], f"{name}: a part left out")
    if name in ("a2b2c1", "a2b2c1 XML", "a2b2c1, an atom deleted and added"):
        assert follow(model, plan).reached
    rng = random.Random(f"seed plan {name}")
    for _ in range(WALKS):
        for label, broken in corruptions(model, plan, rng):
            _agree(model, broken, f"{name}: the seed's plan, {label}")


def _words(line: str) -> tuple[str, tuple[str, ...]]:
    words = line.split("(", 1)[1].rstrip(")").split()
    return words[0], tuple(words[1:])


@pytest.mark.parametrize(("name", "reason"), [("a2b2c1, a value undefined",
                                               Refusal.UNDEFINED_VALUE),
                                              ("a2b2c1, conflicting effects", Refusal.CONFLICT)])
def test_a_numeric_effect_that_cannot_be_made_is_refused_as_data(name: str,
                                                                 reason: Refusal) -> None:
    """Both refuse the first take-part of part C (a value left undefined) or the first
    put-part (conflicting effects), for that reason."""
    model = _cell(name)
    plan = _seed_plan()
    refused = follow(model, plan).refusal
    assert refused is not None and refused.reason is reason
    assert refused.effect is not None and refused.effect.term.text() in refused.text()
    if reason is Refusal.UNDEFINED_VALUE:
        assert "part_c_tray" in refused.step.args
