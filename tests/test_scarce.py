"""Every strategy gives the same verdict on scarce resources and goals over shared fluents:
fewer parts than the kits need, uneven kits, a goal comparison naming a fluent all kits change.

The cells have three kits, where "auto" plans per kit: the strategy only decides how the goal is
split (kitcomp.planning.formulations.strategy_split), so "auto" taking per-kit's split is auto
planning as per-kit does, and only "whole" and "per-kit" are planned; a variant whose goal does
not split soundly is planned whole by both, so it is planned once (the shared-fluent test plans
both, and reads per-kit's note)."""

from __future__ import annotations

import random
from dataclasses import replace

import pytest

import kitcomp
from kitcomp.model import Comparison, Compiled, FunctionTerm, PlanResult
from kitcomp.planning import plan
from kitcomp.planning.formulations import PER_KIT_FROM, strategy_split
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import needs_java

KITS = 3


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Compiled:
    out = tmp_path_factory.mktemp("cells") / "scarce"
    write_cell(spec_for(2, 2, KITS), out)        # 3 kits of a1b1: 3 parts in each tray
    return kitcomp.load(out)


def _shared(model: Compiled, kit: str, tray: str) -> Comparison:
    """`(>= (quantity-partstray TRAY) (quantity-kit KIT TRAY))`: the issue's shared-fluent goal."""
    return Comparison(">=", FunctionTerm("quantity-partstray", (tray,)),
                      FunctionTerm("quantity-kit", (kit, tray)))


def _variant(model: Compiled, rng: random.Random) -> Compiled:
    problem = model.problem
    kits = sorted(o.name for o in problem.objects if o.type == "Kit")
    trays = sorted(o.name for o in problem.objects if o.type == "PartsTray")
    values = dict(problem.values)
    for kit in kits:                                     # uneven kits
        for tray in trays:
            values[FunctionTerm("capacity-kit", (kit, tray))] = rng.randint(0, 2)
    parts = sorted(o.name for o in problem.objects if o.type == "Part")
    dropped = set(rng.sample(parts, rng.randint(0, 3)))  # fewer parts than the kits need
    for tray in trays:
        left = [a for a in problem.init if a.predicate == "part-location-partstray"
                and a.args[1] == tray and a.args[0] not in dropped]
        values[FunctionTerm("quantity-partstray", (tray,))] = len(left)
    goal = list(problem.goal)
    if rng.random() < 0.5:                               # a goal over a shared fluent
        goal.append(_shared(model, rng.choice(kits), rng.choice(trays)))
    return replace(model, problem=replace(
        problem, objects=tuple(o for o in problem.objects if o.name not in dropped),
        init=tuple(a for a in problem.init if not dropped.intersection(a.args)),
        values=tuple(sorted(values.items())), goal=tuple(goal)))


def _verdicts(model: Compiled, both: bool = False) -> dict[str, PlanResult]:
    """The verdicts of the strategies that plan differently: whole, and per-kit where the goal
    splits (or `both`); auto's is per-kit's (the same split)."""
    assert KITS >= PER_KIT_FROM
    split = strategy_split(model, "per-kit")[0]
    assert strategy_split(model, "auto")[0] == split
    strategies = ("whole", "per-kit") if both or split is not None else ("whole",)
    return {s: plan(model, strategy=s, timeout=60) for s in strategies}


@pytest.mark.slow
@needs_java
def test_the_shared_fluent_goal_has_one_verdict(base: Compiled) -> None:
    kits = sorted(o.name for o in base.problem.objects if o.type == "Kit")
    model = replace(base, problem=replace(base.problem, goal=(
        *base.problem.goal, _shared(base, kits[0], "part_a_tray"))))
    verdicts = _verdicts(model, both=True)
    assert {r.status for r in verdicts.values()} == {"unsolvable"}, {
        s: r.message for s, r in verdicts.items()}
    assert "per-kit: not sound, goal condition" in verdicts["per-kit"].message


@pytest.mark.slow
@needs_java
@pytest.mark.parametrize("seed", range(30))
def test_scarce_variants_have_one_verdict(base: Compiled, seed: int) -> None:
    model = _variant(base, random.Random(seed))
    verdicts = _verdicts(model)
    statuses = {r.status for r in verdicts.values()}
    assert len(statuses) == 1 and statuses <= {"solved", "unsolvable"}, {
        s: (r.status, r.message) for s, r in verdicts.items()}
