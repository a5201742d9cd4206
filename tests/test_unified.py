"""The unified-planning problem is built from the model, and is what the emitted PDDL says.

unified-planning's PDDL reader on `kitcomp compile`'s text and the problem built straight from
the typed model must agree: the same fluents, actions (parameters, preconditions, effects),
objects, initial values and goal, so the planner and the validator see exactly what is written.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import kitcomp
from kitcomp.model import Compiled
from kitcomp.pddl.emit import domain_text, problem_text
from kitcomp.planning import unified
from kitcomp.planning.lifted import abstraction
from kitcomp.tools.generate import spec_for, write_cell

from .conftest import EXAMPLE


def _flat(expressions: Any) -> list[Any]:
    out: list[Any] = []
    for e in expressions:
        out += _flat(e.args) if e.is_and() else [e]
    return out


def _summary(p: Any) -> dict[str, list[Any]]:
    def low(x: object) -> str:
        return str(x).lower()

    return {
        "fluents": sorted((low(f.name), low(f.type), tuple(low(s.type) for s in f.signature))
                          for f in p.fluents),
        "actions": sorted((low(a.name), tuple((low(x.name), low(x.type)) for x in a.parameters),
                           tuple(sorted(low(c) for c in _flat(a.preconditions))),
                           tuple(sorted(low(e) for e in a.effects))) for a in p.actions),
        "objects": sorted((low(o.name), low(o.type)) for o in p.all_objects),
        "init": sorted((low(k), low(v)) for k, v in p.explicit_initial_values.items()),
        "goals": sorted(low(g) for g in _flat(p.goals)),
    }


def _cells(tmp: Path) -> dict[str, Compiled]:
    write_cell(spec_for(3, 6, 2), tmp / "generated")
    a2b2c1, generated = kitcomp.load(EXAMPLE), kitcomp.load(tmp / "generated")
    return {"a2b2c1": a2b2c1, "a2b2c1 lifted": abstraction(a2b2c1).lifted,
            "generated": generated, "generated lifted": abstraction(generated).lifted}


@pytest.fixture(scope="module")
def cells(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Compiled]:
    return _cells(tmp_path_factory.mktemp("cells"))


@pytest.mark.parametrize("name", ["a2b2c1", "a2b2c1 lifted", "generated", "generated lifted"])
def test_built_problem_equals_the_emitted_text(cells: dict[str, Compiled], name: str) -> None:
    from unified_planning.io import PDDLReader

    model = cells[name]
    built = unified.build_problem(model)
    read = PDDLReader(environment=unified.environment()).parse_problem_string(
        domain_text(model), problem_text(model))
    ours, theirs = _summary(built), _summary(read)
    for key in ours:
        assert ours[key] == theirs[key], f"{name}: {key} differ"
    assert len(ours["actions"]) == len(model.domain.actions)
    assert len(ours["init"]) == len(model.problem.init) + len(model.problem.values)
