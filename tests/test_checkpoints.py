"""The monitor's checkpoints: the text kept from step to step is the text of the whole document."""

from __future__ import annotations

import json

from kitcomp import load_cell
from kitcomp.execution.checkpoints import CheckpointText
from kitcomp.loaders.plan import read_cell_plan
from kitcomp.model.semantics import Semantics
from kitcomp.model.soap import Atom, FunctionTerm
from kitcomp.model.state import State

from .conftest import EXAMPLE, ROOT

PLAN = ROOT / "tests" / "data" / "a2b2c1-plan.txt"


def _document(plan, index, scene, state, status, message, plans) -> str:
    return json.dumps({"plan": [s.to_json() for s in plan], "index": index, "scene": scene,
                       "state": state.to_json(), "status": status, "message": message,
                       "plans": plans}, allow_nan=False)


def test_each_checkpoint_is_the_text_of_its_whole_document() -> None:
    cell = load_cell(EXAMPLE)
    steps = list(read_cell_plan(PLAN, cell.compiled))
    semantics = Semantics.of(cell.compiled)
    state = State.initial(cell.compiled.problem)
    texts = CheckpointText()
    plans = [[s.to_json() for s in steps]]
    plan, changed = steps, 0
    for index, step in enumerate(steps):
        ground = semantics.ground(step)
        state = semantics.successor(state, ground)
        if index == 9:  # a re-plan: another plan, one more in the run's plans
            plan = steps[index:]
            plans = [*plans, [s.to_json() for s in plan]]
        if index == 14:  # a resumed run: the same plans read back, new lists
            plans = json.loads(json.dumps(plans))
        if index == 17:  # an atom deleted and added again, a value undefined, a quoted name
            gone = min(state.atoms)
            state = state.child(deleted=[gone], added=[Atom("odd", ('a "b"', "\u00e9"))])
            state = state.child(added=[gone], values={min(state.values): None})
            changed += 1
        args = (plan, index + 1, index + 1, state, "waiting", f"step {index}", plans)
        assert texts.text(*args) == _document(*args)
    assert changed == 1
    done = (plan, 0, -1, state.child(values={FunctionTerm("f", ("x",)): 3}), "goal-reached",
            "the goal holds", plans)
    assert texts.text(*done) == _document(*done)
    assert texts.text([], 0, 3, State(), "failed", "", []) == _document([], 0, 3, State(),
                                                                         "failed", "", [])
