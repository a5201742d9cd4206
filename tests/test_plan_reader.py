"""Plans written by other planners: read with unified-planning's reader, in order, any case."""

from __future__ import annotations

from pathlib import Path

import pytest

import kitcomp
from kitcomp.errors import LoadError
from kitcomp.loaders.plan import read_cell_plan
from kitcomp.model import Compiled, PlanStep

from .conftest import EXAMPLE

FIRST = PlanStep("attach-eff", ("robot_1", "tray_gripper", "tray_gripper_holder"))
SECOND = PlanStep("take-kit-tray", ("robot_1", "kit_tray_1", "empty_kit_tray_supply",
                                    "tray_gripper", "work_table_1"))


@pytest.fixture(scope="module")
def model() -> Compiled:
    return kitcomp.load(EXAMPLE)


def _read(tmp_path: Path, model: Compiled, text: str) -> tuple[PlanStep, ...]:
    path = tmp_path / "plan.txt"
    path.write_text(text)
    return read_cell_plan(path, model)


@pytest.mark.parametrize("text", [
    # upper case, as some planners print PDDL names
    "(ATTACH-EFF ROBOT_1 Tray_Gripper TRAY_GRIPPER_HOLDER)\n"
    "(TAKE-KIT-TRAY ROBOT_1 KIT_TRAY_1 EMPTY_KIT_TRAY_SUPPLY TRAY_GRIPPER WORK_TABLE_1)\n",
    # a timed plan: start times and durations are ignored, the order is kept
    "0.000: (attach-eff robot_1 tray_gripper tray_gripper_holder) [1.000]\n"
    "1.001: (take-kit-tray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper work_table_1)"
    " [1.000]\n",
    # the IPC form: steps, then a cost line
    "(attach-eff robot_1 tray_gripper tray_gripper_holder)\n"
    "(take-kit-tray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper work_table_1)\n"
    "; cost = 2 (unit cost)\n",
    # numbered as in seed Figure 3, with a comment after a step
    "1 (attach-eff robot_1 tray_gripper tray_gripper_holder) ; tool change\n\n"
    "2: (take-kit-tray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper work_table_1)\n",
])
def test_plans_of_other_planners_read_the_same(tmp_path: Path, model: Compiled,
                                                text: str) -> None:
    assert _read(tmp_path, model, text) == (FIRST, SECOND)


def test_order_is_kept_not_sorted(tmp_path: Path, model: Compiled) -> None:
    text = ("(take-kit-tray robot_1 kit_tray_1 empty_kit_tray_supply tray_gripper work_table_1)\n"
            "(attach-eff robot_1 tray_gripper tray_gripper_holder)\n")
    assert _read(tmp_path, model, text) == (SECOND, FIRST)


def test_plan_json_reads_back(tmp_path: Path, model: Compiled) -> None:
    import json

    path = tmp_path / "plan.json"
    path.write_text(json.dumps({"plan": [FIRST.to_json(), SECOND.to_json()]}))
    assert read_cell_plan(path, model) == (FIRST, SECOND)


@pytest.mark.parametrize(("text", "words"), [
    ("(attach-eff robot_1 tray_gripper tray_gripper_holder)\n(fly robot_1)\n",
     "line 2: no action 'fly'"),
    ("\n(put-kit-tray robot_1 kit_tray_1)\n", "line 2: put-kit-tray takes 3 arguments"),
    ("(put-kit-tray robot_1 kit_tray_1) ; the tray goes on the table\n",
     "put-kit-tray takes 3 arguments (?robot ?kittray ?worktable), not 2"),
    ("0.000: (put-kit-tray robot_1 kit_tray_1) [1.000]\n",
     "put-kit-tray takes 3 arguments (?robot ?kittray ?worktable), not 2"),
    ("0.000: (attach-eff robot_1 tray_gripper_holder tray_gripper) [1.000]\n",
     "argument 2 of attach-eff, tray_gripper_holder, is of type EndEffectorHolder"),
    ("(attach-eff robot_1 tray_gripper_holder tray_gripper)\n",
     "line 1: argument 2 of attach-eff, tray_gripper_holder, is of type EndEffectorHolder"),
    ("(attach-eff robot_9 tray_gripper tray_gripper_holder)\n",
     "line 1: robot_9 is not in the cell"),
    ("step one\n", "line 1: expected '(action arg ...)'"),
    ("; only a comment\n", "the plan has no steps"),
])
def test_bad_steps_name_their_line(tmp_path: Path, model: Compiled, text: str,
                                   words: str) -> None:
    with pytest.raises(LoadError) as caught:
        _read(tmp_path, model, text)
    assert words in caught.value.message()
    assert str(tmp_path / "plan.txt") in caught.value.message()
